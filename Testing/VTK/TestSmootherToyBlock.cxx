// The paper's toy solid (Sec. 6.2, Table 2, linear rows): 104 hexahedra with curved faces, 12 of
// them inverted. The hierarchical smoother must give a valid mesh with a higher minimum and mean
// quality and a lower deviation than the input, every curve/surface node on its entity
// (OpenCASCADE reference), and CAD vertices untouched.
#include "hcsPaperExampleChecks.h"

#include <gtest/gtest.h>

#include <string>

namespace
{
using namespace hcs_test;

TEST(SmootherToyBlock, LinearHexMeshUntangledOnItsCurvedFaces)
{
  const std::string step = DataPath("toy_block.step");
  auto input = ReadMesh(DataPath("toy_block.msh"), step);
  ASSERT_TRUE(input);
  const OCCTReference reference(step);
  ASSERT_TRUE(reference.IsLoaded());
  const double tolerance = 1e-9 * reference.ModelSize();

  const GridSnapshot inputBefore(input);
  const SmoothingRun fixed = Smooth(input, step, true);
  const SmoothingRun hierarchical = Smooth(input, step, false);
  ASSERT_TRUE(fixed.Ok) << fixed.LastError;
  ASSERT_TRUE(hierarchical.Ok) << hierarchical.LastError;
  const QualitySummary inputQuality = Summarize(WithQuality(input));
  const QualitySummary fixedQuality = Summarize(fixed.Grid);
  const QualitySummary hierarchicalQuality = Summarize(hierarchical.Grid);
  PrintTableHeader("Table 2, toy block, linear (toy_block.msh)");
  PrintTableRow("input", inputQuality);
  PrintTableRow("fixed boundary", fixedQuality, fixed.Seconds);
  PrintTableRow("hierarchical", hierarchicalQuality, hierarchical.Seconds);

  ExpectOutputContracts(input, fixed, input, hierarchical);
  ASSERT_TRUE(inputQuality.Valid && hierarchicalQuality.Valid && fixedQuality.Valid);
  EXPECT_EQ(inputQuality.Count, 104);
  EXPECT_EQ(CountInvertedByCornerJacobians(input), 12);
  EXPECT_EQ(hierarchicalQuality.Inverted, 0);
  EXPECT_EQ(CountInvertedByCornerJacobians(hierarchical.Grid), 0);
  EXPECT_GT(hierarchicalQuality.Minimum, inputQuality.Minimum);
  EXPECT_GT(hierarchicalQuality.Mean, inputQuality.Mean);
  EXPECT_LT(hierarchicalQuality.StandardDeviation, inputQuality.StandardDeviation);
  EXPECT_GT(hierarchicalQuality.Minimum, fixedQuality.Minimum);
  EXPECT_GT(hierarchicalQuality.Mean, fixedQuality.Mean);

  ExpectNodesOnTheModel(
    reference, tolerance, false, input, fixed, input, hierarchical, inputBefore);
}
} // namespace

// A randomized toy block of Testing/Data/stall smoothed with the defaults: untangled (by the
// certificate and, independently of it, by Verdict-like corner Jacobians), a minimum above 0.3,
// the output contract, every boundary node on the CAD.
void ExpectStallUntangled(const std::string& file, const std::string& title)
{
  const std::string step = DataPath("toy_block.step");
  auto input = ReadMesh(std::string(HCS_TESTING_DATA_DIR) + "/stall/" + file, step);
  ASSERT_TRUE(input);
  const OCCTReference reference(step);
  ASSERT_TRUE(reference.IsLoaded());
  const SmoothingRun run = Smooth(input, step, false);
  ASSERT_TRUE(run.Ok) << run.LastError;
  const QualitySummary before = Summarize(WithQuality(input));
  const QualitySummary after = Summarize(run.Grid);
  PrintTableHeader(title);
  PrintTableRow("input", before);
  PrintTableRow("hierarchical", after, run.Seconds);
  EXPECT_GT(before.Inverted, 50);
  EXPECT_EQ(after.Inverted, 0);
  EXPECT_EQ(CountInvertedByCornerJacobians(run.Grid), 0);
  EXPECT_GT(after.Minimum, 0.3);
  for (const std::string& violation : OutputContractViolations(input, run))
  {
    ADD_FAILURE() << violation;
  }
  for (const std::string& violation :
    CADPlacementViolations(reference, run.Grid, 1e-9 * reference.ModelSize(), false))
  {
    ADD_FAILURE() << violation;
  }
}

// A stall of issue 8 (Testing/Data/stall/README.md): the toy block randomized at 1.2 element
// sizes. The smoother used to stop with 2 hexahedra inverted along an edge, positive at every
// point its objective sampled; with the certificate's points in the objective of the cells the
// certificate refuses (hcsCertificateRule.h), the block comes back untangled.
TEST(SmootherToyBlock, RandomizedStallIsUntangled)
{
  ExpectStallUntangled(
    "toy_block_s1_a1.2.msh", "toy block randomized at 1.2 element sizes, seed 1");
}

// A stall of issue 8 the sweeps cannot undo (Testing/Data/stall/README.md): the toy block
// randomized at 1.2 element sizes, seed 4. The sweeps end after MaximumSweeps with 1 hexahedron
// inverted on the top face, where the spline turns over within one element and a row of surface
// nodes stays out of order; the rescue of the stalled untangling (hcsTangleRescue.h) places the
// nodes around it by a convex-combination map and the sweeps resume: untangled.
TEST(SmootherToyBlock, StallOfAReversedRowIsRescued)
{
  ExpectStallUntangled(
    "toy_block_s4_a1.2.msh", "toy block randomized at 1.2 element sizes, seed 4");
}
