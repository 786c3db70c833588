// Checks shared by the paper's examples run through the VTK filter (TestSmootherGear,
// TestSmootherPropeller, TestSmootherToyBlock). Each smooths a mesh twice, once with the
// boundary fixed (the classic smoother the paper compares with) and once hierarchically, and
// holds both runs to the same contract; the quality comparisons differ per example and stay in
// the tests.
#pragma once

#include "hcsSmootherTestUtilities.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace hcs_test
{

/// The sweeps and the final message of both runs, printed under the example's table.
inline void PrintSweeps(const SmoothingRun& fixed, const SmoothingRun& hierarchical)
{
  std::printf("fixed: %lld sweeps (%s); hierarchical: %lld sweeps (%s)\n",
    FieldInteger(fixed.Grid, "SmootherSweeps"),
    FieldString(fixed.Grid, "SmootherMessage").c_str(),
    FieldInteger(hierarchical.Grid, "SmootherSweeps"),
    FieldString(hierarchical.Grid, "SmootherMessage").c_str());
}

/// One failure for every point of the filter's output contract that either run violates.
inline void ExpectOutputContracts(vtkUnstructuredGrid* fixedInput,
  const SmoothingRun& fixed,
  vtkUnstructuredGrid* hierarchicalInput,
  const SmoothingRun& hierarchical)
{
  SCOPED_TRACE("output contract");
  for (const std::string& violation : OutputContractViolations(fixedInput, fixed))
  {
    ADD_FAILURE() << "fixed: " << violation;
  }
  for (const std::string& violation : OutputContractViolations(hierarchicalInput, hierarchical))
  {
    ADD_FAILURE() << "hierarchical: " << violation;
  }
}

/// Every curve and surface node of the hierarchical run on its CAD entity within `tolerance`
/// (and its parameters' image on the node, with `withParameters`), no CAD vertex moved by either
/// run, and the hierarchical run's input as `before` recorded it.
inline void ExpectNodesOnTheModel(const OCCTReference& reference,
  double tolerance,
  bool withParameters,
  vtkUnstructuredGrid* fixedInput,
  const SmoothingRun& fixed,
  vtkUnstructuredGrid* hierarchicalInput,
  const SmoothingRun& hierarchical,
  const GridSnapshot& before)
{
  SCOPED_TRACE("nodes on the CAD model");
  for (const std::string& violation :
    CADPlacementViolations(reference, hierarchical.Grid, tolerance, withParameters))
  {
    ADD_FAILURE() << violation;
  }
  EXPECT_EQ(CountMovedVertexNodes(hierarchicalInput, hierarchical.Grid), 0);
  EXPECT_EQ(CountMovedVertexNodes(fixedInput, fixed.Grid), 0);
  EXPECT_TRUE(GridSnapshot(hierarchicalInput) == before) << "the filter modified its input";
}

} // namespace hcs_test
