// Issue 11's "the gear and the propeller, elevated to p = 2, come out valid and improved": the
// paper's high-order pipeline (section 6.2) on the industrial examples of Table 1, through the
// VTK classes as ParaView and hcsmooth --order 2 run it. The linear mesh is smoothed, raised to
// quadratic Lagrange cells with the new boundary nodes on the CAD model, then smoothed again as a
// curved mesh. Each step is measured by the quality filter (the certificate's Inverted array),
// and every boundary node is checked against OpenCASCADE directly.

#include "hcsHighOrderTestUtilities.h"

#include <gtest/gtest.h>

#include <vtkCell.h>
#include <vtkCellType.h>

#include <string>

namespace
{
using namespace hcs_test;

/// The linear mesh `msh` smoothed, elevated to order 2 and smoothed again; prints the columns and
/// checks that the linear and the curved results are valid and that the curved smoothing raised
/// both the minimum and the mean of the elevated mesh. curvedSweeps > 0 caps the curved smoothing
/// (the default: the smoother's own limit, so the run ends converged).
void CheckQuadraticPipeline(const std::string& msh,
  const std::string& stepName,
  int curvedSweeps = 0)
{
  const std::string step = DataPath(stepName);
  auto input = ReadMesh(DataPath(msh), step);
  ASSERT_TRUE(input);
  const OCCTReference reference(step);
  ASSERT_TRUE(reference.IsLoaded());
  const double tolerance = 1e-9 * reference.ModelSize();

  const SmoothingRun linear = Smooth(input, step, false);
  ASSERT_TRUE(linear.Ok) << linear.LastError;
  auto elevated = Elevate(linear.Grid, step, 2);
  ASSERT_TRUE(elevated);
  const GridSnapshot elevatedBefore(elevated);
  const SmoothingRun curved = Smooth(elevated, step, false, curvedSweeps);

  const QualitySummary inputQuality = Summarize(WithQuality(input));
  const QualitySummary linearQuality = Summarize(linear.Grid);
  const QualitySummary elevatedQuality = Summarize(WithQuality(elevated));
  const QualitySummary curvedQuality = Summarize(curved.Grid);
  PrintTableHeader("the high-order pipeline at p = 2, " + msh);
  PrintTableRow("linear input", inputQuality);
  PrintTableRow("linear, smoothed", linearQuality, linear.Seconds);
  PrintTableRow("elevated to p = 2", elevatedQuality);
  PrintTableRow("p = 2, smoothed", curvedQuality, curved.Seconds);
  ASSERT_TRUE(curved.Ok) << curved.LastError;

  for (const std::string& violation : OutputContractViolations(elevated, curved))
  {
    ADD_FAILURE() << violation;
  }
  {
    SCOPED_TRACE("the cells are quadratic Lagrange cells");
    ASSERT_EQ(curved.Grid->GetNumberOfCells(), input->GetNumberOfCells());
    for (vtkIdType c = 0; c < curved.Grid->GetNumberOfCells(); ++c)
    {
      const int type = curved.Grid->GetCellType(c);
      ASSERT_TRUE(type == VTK_LAGRANGE_TETRAHEDRON || type == VTK_LAGRANGE_HEXAHEDRON ||
                  type == VTK_LAGRANGE_WEDGE)
        << "cell " << c << " has type " << type;
      ASSERT_GT(
        curved.Grid->GetCell(c)->GetNumberOfPoints(), input->GetCell(c)->GetNumberOfPoints())
        << "cell " << c;
    }
  }
  {
    // The elevated mesh may fold where a cell is thin against its curved boundary (the issue
    // asks for the result to be valid, which is the curved smoothing's work).
    SCOPED_TRACE("the linear and the curved result valid, the curved one improved");
    ASSERT_TRUE(linearQuality.Valid && elevatedQuality.Valid && curvedQuality.Valid);
    EXPECT_EQ(linearQuality.Inverted, 0);
    EXPECT_EQ(curvedQuality.Inverted, 0);
    EXPECT_GT(curvedQuality.Minimum, elevatedQuality.Minimum);
    EXPECT_GT(curvedQuality.Mean, elevatedQuality.Mean);
  }
  {
    SCOPED_TRACE("the new nodes on the CAD model, before and after the curved smoothing");
    for (const std::string& violation :
      CADPlacementViolations(reference, elevated, tolerance, true))
    {
      ADD_FAILURE() << "elevated: " << violation;
    }
    for (const std::string& violation :
      CADPlacementViolations(reference, curved.Grid, tolerance, true))
    {
      ADD_FAILURE() << "smoothed: " << violation;
    }
    EXPECT_EQ(CountMovedVertexNodes(elevated, curved.Grid), 0);
    EXPECT_TRUE(GridSnapshot(elevated) == elevatedBefore) << "the filter modified its input";
  }
}

} // namespace

// The gear's 16,272 hexahedra tangled by randomized nodes (14,026 inverted), 27-node
// hexahedra after the elevation, on planes, cylinders and the gear teeth's curved faces.
TEST(HighOrderGearPropeller, RandomizedGearAtOrderTwo)
{
  CheckQuadraticPipeline("gear_half_randomized.msh", "gear_half.step");
}

// The propeller's 107,871 tetrahedra, 10-node tetrahedra after the elevation, on the twisted
// B-spline blades, their planar tip caps and the hub. The blade's trailing edge is the seam of
// its side surface and turns faster than the mesh resolves: the elevated mesh folds there (92
// cells) and the curved smoothing untangles it. The tip caps meet the tip's closed curve in
// triangles with all three corners on the curve, at its seam vertex (the elevation's
// CornerCandidates, hcsDegreeElevation.cxx).
// The curved smoothing is capped at 12 sweeps to keep the test within ctest's timeout: the
// converged run (hcsmooth --order 2, 42 sweeps, more than 10 minutes on this 2-core machine
// under load) has no inverted cell left from its 4th sweep on, and its 12th sweep is already
// above the elevated mesh's minimum and mean (0.560 and 0.8945; converged: 0.568 and 0.895).
TEST(HighOrderGearPropeller, PropellerAtOrderTwo)
{
  CheckQuadraticPipeline("propeller.msh", "propeller.step", 12);
}
