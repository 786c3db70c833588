// The smoother's run summary (the panel's "Last Run Summary") and the stage of a node
// (SmoothingStage), on hand-made results whose text and values follow from the definitions.
#include "hcsHierarchicalSmoother.h"
#include "hcsNodeMotion.h"
#include "hcsRunSummary.h"

#include <gtest/gtest.h>

namespace
{
hcs::SweepRecord Row(int sweep, long long inverted, double seconds)
{
  hcs::SweepRecord record;
  record.Sweep = sweep;
  record.InvertedCount = inverted;
  record.Seconds = seconds;
  return record;
}
} // namespace

TEST(RunSummary, TakesTheFirstAndLastRowsOfTheHistory)
{
  hcs::SmootherResult result;
  result.Converged = true;
  result.History = { Row(0, 120, 0.0), Row(1, 7, 0.4), Row(2, 0, 0.9) };
  const hcs::RunSummary summary = hcs::SummarizeRun(result);
  EXPECT_TRUE(summary.Ran);
  EXPECT_TRUE(summary.Converged);
  EXPECT_EQ(summary.Sweeps, 2);
  EXPECT_EQ(summary.InvertedBefore, 120);
  EXPECT_EQ(summary.InvertedAfter, 0);
  EXPECT_DOUBLE_EQ(summary.Seconds, 0.9);
  EXPECT_TRUE(summary.Untangled());
}

TEST(RunSummary, DescribesEachOutcome)
{
  hcs::RunSummary summary;
  EXPECT_EQ(hcs::DescribeRun(summary, false), "Not run yet.");
  EXPECT_EQ(hcs::DescribeRun(summary, true), "The last run failed: the Output Messages say why.");

  summary.Ran = true;
  summary.Converged = true;
  summary.Sweeps = 12;
  summary.Seconds = 9.84;
  summary.InvertedBefore = 13861;
  summary.CADFileName = "/data/part/gear_half.step";
  summary.CADFromUpstream = true;
  EXPECT_EQ(hcs::DescribeRun(summary, false),
    "Converged after 12 sweeps in 9.8 s\n"
    "Untangled: 13861 inverted cells before, 0 after\n"
    "CAD: gear_half.step (from the input)");

  summary.Converged = false;
  summary.Sweeps = 1;
  summary.InvertedBefore = 3;
  summary.InvertedAfter = 1;
  summary.CADFromUpstream = false;
  EXPECT_FALSE(summary.Untangled());
  EXPECT_EQ(hcs::DescribeRun(summary, false),
    "Not converged after 1 sweep in 9.8 s\n"
    "Still tangled: 1 inverted cell (3 before)\n"
    "CAD: gear_half.step");

  summary.Aborted = true;
  summary.InvertedBefore = summary.InvertedAfter = 0;
  EXPECT_EQ(hcs::DescribeRun(summary, false),
    "Aborted after 1 sweep in 9.8 s\n"
    "No inverted cells, before or after\n"
    "CAD: gear_half.step");
}

TEST(NodeMotion, StageFollowsTheCADDimension)
{
  using hcs::SmoothingStage;
  EXPECT_EQ(hcs::StageOfNode(0, 3), SmoothingStage::None);
  EXPECT_EQ(hcs::StageOfNode(1, 3), SmoothingStage::Curves);
  EXPECT_EQ(hcs::StageOfNode(2, 3), SmoothingStage::Surfaces);
  EXPECT_EQ(hcs::StageOfNode(3, 3), SmoothingStage::Volume);
  // A planar 2D mesh: its face's nodes are the interior, moved with SmoothVolume.
  EXPECT_EQ(hcs::StageOfNode(1, 2), SmoothingStage::Curves);
  EXPECT_EQ(hcs::StageOfNode(2, 2), SmoothingStage::Volume);
}
