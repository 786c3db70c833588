// The active set (SmootherOptions::ActiveSetFraction): after the first sweep only the nodes whose
// neighbourhood moved are visited, and the run still stops only after a full sweep that moved no
// node by the tolerance, where full means every node but those settled on their current local
// problem. The reference is the same run without the active set (Algorithm 1 as printed: every
// node in every sweep): both must converge to the same quality (to the 0.002 the performance
// issue allows), the active set with fewer visits; and the stopping rule must hold as printed:
// one more sweep over every node, from the result, moves none by the tolerance.
#include "TestHierarchicalSmootherGeometry.h"

#include "hcsHierarchicalSmoother.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{

hcs::SmootherResult Smooth(const hcs_test::AnalyticModel& model,
  hcs::SmoothingMesh& mesh,
  double fraction,
  int sweeps = hcs::SmootherOptions{}.MaximumSweeps)
{
  hcs::SmootherOptions options;
  options.ActiveSetFraction = fraction;
  options.MaximumSweeps = sweeps;
  options.Threads = 2;
  return hcs::HierarchicalSmoother(&model, options).Run(mesh);
}

long long TotalVisits(const hcs::SmootherResult& result)
{
  long long visits = 0;
  for (std::size_t s = 1; s < result.History.size(); ++s)
  {
    visits += result.History[s].NodeVisits;
  }
  return visits;
}

// Nodes every full sweep visits: all but the 8 CAD vertices of the cube.
long long FreeNodes(const hcs::SmoothingMesh& mesh)
{
  return mesh.NumberOfNodes() - 8;
}

} // namespace

TEST(HierarchicalSmootherActiveSet, SameQualityAsEveryNodeEverySweepWithFewerVisits)
{
  for (const bool tetrahedra : { false, true })
  {
    SCOPED_TRACE(tetrahedra ? "tetrahedra" : "hexahedra");
    const hcs_test::AnalyticModel model = hcs_test::MakeUnitCubeModel();
    const int n = 7;
    hcs::SmoothingMesh input = hcs_test::MakeCubeMesh(n, tetrahedra);
    hcs_test::RandomizeOnEntities(input, model, 1.0 / n, 0.3, 0.3, 0.6, 23);

    hcs::SmoothingMesh plain = input;
    const hcs::SmootherResult reference = Smooth(model, plain, 0.0);
    hcs::SmoothingMesh active = input;
    const hcs::SmootherResult result = Smooth(model, active, 1.0);
    ASSERT_TRUE(reference.Converged) << reference.Message;
    ASSERT_TRUE(result.Converged) << result.Message;

    // Without the active set every sweep is full.
    for (std::size_t s = 1; s < reference.History.size(); ++s)
    {
      EXPECT_TRUE(reference.History[s].FullSweep);
      EXPECT_EQ(reference.History[s].NodeVisits, FreeNodes(input));
    }
    // With it: the first sweep visits every node, the last is full and judges the stopping
    // rule, and full sweeps after the first skip the settled nodes (so do the others).
    const double tolerance = hcs::SmootherOptions{}.Tolerance;
    const hcs::SweepRecord& last = result.History.back();
    EXPECT_TRUE(result.History[1].FullSweep);
    EXPECT_EQ(result.History[1].NodeVisits, FreeNodes(input));
    EXPECT_TRUE(last.FullSweep);
    EXPECT_LT(last.MaximumDisplacement, tolerance);
    bool skipped = false;
    bool skippedInFull = false;
    for (std::size_t s = 1; s < result.History.size(); ++s)
    {
      const hcs::SweepRecord& r = result.History[s];
      EXPECT_LE(r.NodeVisits, FreeNodes(input)) << "sweep " << s;
      skipped = skipped || r.NodeVisits < FreeNodes(input);
      skippedInFull = skippedInFull || (r.FullSweep && r.NodeVisits < FreeNodes(input));
    }
    EXPECT_TRUE(skipped);
    EXPECT_TRUE(skippedInFull);
    EXPECT_LT(TotalVisits(result), TotalVisits(reference));

    // The stopping rule as printed: a sweep over every node, from either result, moves none by
    // the tolerance (a new run: its first sweep is full, without the active set).
    for (const hcs::SmoothingMesh* smoothed : { &plain, &active })
    {
      hcs::SmoothingMesh again = *smoothed;
      const hcs::SmootherResult check = Smooth(model, again, 0.0, 1);
      ASSERT_EQ(check.History.size(), 2u);
      EXPECT_EQ(check.History[1].NodeVisits, FreeNodes(input));
      EXPECT_LT(check.History[1].MaximumDisplacement, tolerance)
        << (smoothed == &plain ? "every node" : "active set");
    }

    EXPECT_EQ(last.InvertedCount, 0);
    EXPECT_NEAR(last.MinimumQuality, reference.History.back().MinimumQuality, 2e-3);
    EXPECT_NEAR(last.MeanQuality, reference.History.back().MeanQuality, 2e-3);
  }
}

// One interior node displaced in an otherwise ideal mesh: after the first sweep has put it back,
// only the few nodes around it are visited again; the far ones are skipped.
TEST(HierarchicalSmootherActiveSet, OnlyTheNeighbourhoodOfAMoveIsRevisited)
{
  const hcs_test::AnalyticModel model = hcs_test::MakeUnitCubeModel();
  const int n = 10;
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(n);
  // The node nearest the centre, moved by a third of an edge.
  long long centre = 0;
  double best = HUGE_VAL;
  for (long long k = 0; k < mesh.NumberOfNodes(); ++k)
  {
    const double* x = mesh.Points.data() + 3 * k;
    const double d = std::hypot(x[0] - 0.45, x[1] - 0.45, x[2] - 0.45);
    if (d < best)
    {
      best = d;
      centre = k;
    }
  }
  ASSERT_EQ(mesh.NodeDimension[static_cast<std::size_t>(centre)], 3);
  mesh.Points[3 * static_cast<std::size_t>(centre)] += 0.3 / n;

  const hcs::SmootherResult result = Smooth(model, mesh, 1.0);
  ASSERT_TRUE(result.Converged) << result.Message;
  ASSERT_GE(result.History.size(), 3u);
  EXPECT_EQ(result.History[1].NodeVisits, FreeNodes(mesh));
  // The first sweep moves the nodes up to two rings around the centre by more than the
  // tolerance; they activate the nodes up to three rings away: at most 7^3 of the grid's 11^3.
  EXPECT_GT(result.History[2].NodeVisits, 0);
  EXPECT_LE(result.History[2].NodeVisits, 343);
  EXPECT_FALSE(result.History[2].FullSweep);
}
