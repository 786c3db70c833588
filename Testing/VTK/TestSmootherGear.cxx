// The paper's gear example (Sec. 6.1.1, Table 1) through the VTK filter: the half-gear hex mesh
// with every non-vertex node moved at random on its CAD entity (13856 of 16272 hexes inverted)
// must come back untangled, at least as good as the original mesh smoothed with its boundary
// fixed, with every curve and surface node on its entity. The CAD checks use an OpenCASCADE
// reference read from the STEP file on its own (hcsSmootherTestUtilities.h).
//
// All checks share one run of each smoothing: CTest runs every test case in its own process, so
// they are one test case.
#include "hcsPaperExampleChecks.h"

#include <gtest/gtest.h>

#include <string>

namespace
{
using namespace hcs_test;

TEST(SmootherGear, RandomizedMeshUntangledOnTheCADModel)
{
  const std::string step = DataPath("gear_half.step");
  auto original = ReadMesh(DataPath("gear_half.msh"), step);
  auto randomized = ReadMesh(DataPath("gear_half_randomized.msh"), step);
  ASSERT_TRUE(original);
  ASSERT_TRUE(randomized);
  const OCCTReference reference(step);
  ASSERT_TRUE(reference.IsLoaded());
  const double tolerance = 1e-9 * reference.ModelSize();

  {
    SCOPED_TRACE("the premise and the reference");
    // Tangled by corner Jacobians, independently of the quality filter.
    EXPECT_EQ(CountInvertedByCornerJacobians(original), 0);
    EXPECT_GT(CountInvertedByCornerJacobians(randomized), randomized->GetNumberOfCells() / 2);
    // The reference resolves far below the tolerance: the input nodes (gmsh's, on the model to
    // rounding) measure well under it.
    const CADDeviation input = reference.PositionDeviation(randomized);
    EXPECT_EQ(input.BadTags, 0);
    EXPECT_LE(input.Maximum[1], 0.1 * tolerance) << "curve node " << input.Worst[1];
    EXPECT_LE(input.Maximum[2], 0.1 * tolerance) << "surface node " << input.Worst[2];
  }

  const GridSnapshot randomizedBefore(randomized);
  const SmoothingRun fixed = Smooth(original, step, true);
  const SmoothingRun hierarchical = Smooth(randomized, step, false);
  const QualitySummary originalQuality = Summarize(WithQuality(original));
  const QualitySummary randomizedQuality = Summarize(WithQuality(randomized));
  const QualitySummary fixedQuality = Summarize(fixed.Grid);
  const QualitySummary hierarchicalQuality = Summarize(hierarchical.Grid);
  PrintTableHeader("Table 1, gear (gear_half.msh, gear_half_randomized.msh)");
  PrintTableRow("original", originalQuality);
  PrintTableRow("randomized", randomizedQuality);
  PrintTableRow("original, fixed boundary", fixedQuality, fixed.Seconds);
  PrintTableRow("randomized, hierarchical", hierarchicalQuality, hierarchical.Seconds);
  PrintSweeps(fixed, hierarchical);
  ASSERT_TRUE(fixed.Ok) << fixed.LastError;
  ASSERT_TRUE(hierarchical.Ok) << hierarchical.LastError;

  ExpectOutputContracts(original, fixed, randomized, hierarchical);

  {
    SCOPED_TRACE("quality: Table 1");
    ASSERT_TRUE(hierarchicalQuality.Valid);
    ASSERT_TRUE(fixedQuality.Valid);
    EXPECT_EQ(hierarchicalQuality.Inverted, 0);
    EXPECT_EQ(CountInvertedByCornerJacobians(hierarchical.Grid), 0);
    EXPECT_GE(hierarchicalQuality.Minimum, fixedQuality.Minimum);
    EXPECT_GE(hierarchicalQuality.Mean, fixedQuality.Mean);
  }

  ExpectNodesOnTheModel(
    reference, tolerance, true, original, fixed, randomized, hierarchical, randomizedBefore);

  {
    SCOPED_TRACE("history");
    const std::vector<double> inverted = HistoryColumn(hierarchical.History, "InvertedCount");
    ASSERT_GE(inverted.size(), 2u);
    EXPECT_EQ(inverted.front(), static_cast<double>(randomizedQuality.Inverted));
    EXPECT_EQ(inverted.back(), 0.0);
    for (std::size_t r = 1; r < inverted.size(); ++r)
    {
      EXPECT_LE(inverted[r], inverted[r - 1]) << "InvertedCount rises at sweep " << r;
    }
    const std::vector<double> visits = HistoryColumn(hierarchical.History, "NodeVisits");
    for (std::size_t r = 1; r < visits.size(); ++r)
    {
      EXPECT_GT(visits[r], 0.0) << "sweep " << r;
    }
  }
}

} // namespace
