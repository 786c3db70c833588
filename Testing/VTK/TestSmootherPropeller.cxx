// The paper's propeller example (Sec. 6.1.2, Table 1) through the VTK filter: a valid tet mesh
// whose thin blades constrain the quality. Smoothing only the interior nodes (boundary fixed) is
// the paper's "initial" mesh; the hierarchical smoother, which also slides the curve and surface
// nodes on the CAD model, must reach a higher minimum and mean quality, with no inverted tet and
// every curve/surface node on its entity (OpenCASCADE reference, hcsSmootherTestUtilities.h).
//
// Both smoothings are run once and shared by all checks, hence one test case; the wall times
// are printed because this is the largest mesh of the suite.
#include "hcsPaperExampleChecks.h"

#include <gtest/gtest.h>

#include <string>

namespace
{
using namespace hcs_test;

TEST(SmootherPropeller, HierarchicalBeatsFixedBoundary)
{
  const std::string step = DataPath("propeller.step");
  auto input = ReadMesh(DataPath("propeller.msh"), step);
  ASSERT_TRUE(input);
  const OCCTReference reference(step);
  ASSERT_TRUE(reference.IsLoaded());
  const double tolerance = 1e-9 * reference.ModelSize();

  const GridSnapshot inputBefore(input);
  const SmoothingRun fixed = Smooth(input, step, true);
  const SmoothingRun hierarchical = Smooth(input, step, false);
  const QualitySummary inputQuality = Summarize(WithQuality(input));
  const QualitySummary fixedQuality = Summarize(fixed.Grid);
  const QualitySummary hierarchicalQuality = Summarize(hierarchical.Grid);
  PrintTableHeader("Table 1, propeller (propeller.msh)");
  PrintTableRow("input", inputQuality);
  PrintTableRow("fixed boundary (paper: initial)", fixedQuality, fixed.Seconds);
  PrintTableRow("hierarchical (paper: smoothed)", hierarchicalQuality, hierarchical.Seconds);
  PrintSweeps(fixed, hierarchical);
  ASSERT_TRUE(fixed.Ok) << fixed.LastError;
  ASSERT_TRUE(hierarchical.Ok) << hierarchical.LastError;

  ExpectOutputContracts(input, fixed, input, hierarchical);

  {
    SCOPED_TRACE("quality: Table 1");
    ASSERT_TRUE(fixedQuality.Valid);
    ASSERT_TRUE(hierarchicalQuality.Valid);
    EXPECT_EQ(fixedQuality.Inverted, 0);
    EXPECT_EQ(hierarchicalQuality.Inverted, 0);
    EXPECT_EQ(CountInvertedByCornerJacobians(hierarchical.Grid), 0);
    EXPECT_GT(hierarchicalQuality.Minimum, fixedQuality.Minimum);
    EXPECT_GT(hierarchicalQuality.Mean, fixedQuality.Mean);
  }

  ExpectNodesOnTheModel(reference, tolerance, true, input, fixed, input, hierarchical, inputBefore);
}

} // namespace
