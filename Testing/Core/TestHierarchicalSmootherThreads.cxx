// The parallel sweep: nodes of one colour share no cell, and the colours are visited in the same
// order whatever the thread count, so 1, 2 and 3 threads must give bit-identical nodes and
// history; with a model that cannot be cloned the curve and surface stages run serially and the
// result is still the same.
#include "TestHierarchicalSmootherGeometry.h"

#include "hcsHierarchicalSmoother.h"

#include <gtest/gtest.h>

#include <cstring>

namespace
{

hcs::SmootherResult RunWith(const hcs_test::AnalyticModel& model,
  hcs::SmoothingMesh& mesh,
  int threads)
{
  hcs::SmootherOptions options;
  options.Threads = threads;
  options.MaximumSweeps = 15;
  return hcs::HierarchicalSmoother(&model, options).Run(mesh);
}

void ExpectIdentical(const hcs::SmoothingMesh& a,
  const hcs::SmootherResult& ra,
  const hcs::SmoothingMesh& b,
  const hcs::SmootherResult& rb)
{
  ASSERT_EQ(a.Points.size(), b.Points.size());
  EXPECT_EQ(std::memcmp(a.Points.data(), b.Points.data(), a.Points.size() * sizeof(double)), 0);
  EXPECT_EQ(
    std::memcmp(
      a.NodeParameters.data(), b.NodeParameters.data(), a.NodeParameters.size() * sizeof(double)),
    0);
  ASSERT_EQ(ra.History.size(), rb.History.size());
  for (std::size_t s = 0; s < ra.History.size(); ++s)
  {
    EXPECT_EQ(ra.History[s].Objective, rb.History[s].Objective) << "sweep " << s;
    EXPECT_EQ(ra.History[s].MovedNodes, rb.History[s].MovedNodes) << "sweep " << s;
  }
}

} // namespace

TEST(HierarchicalSmootherThreads, ResultDoesNotDependOnTheThreadCount)
{
  for (const bool tetrahedra : { false, true })
  {
    SCOPED_TRACE(tetrahedra ? "tetrahedra" : "hexahedra");
    hcs_test::AnalyticModel model = hcs_test::MakeUnitCubeModel();
    const int n = 8; // colours of a few dozen nodes: the parallel loops really split
    hcs::SmoothingMesh input = hcs_test::MakeCubeMesh(n, tetrahedra);
    hcs_test::RandomizeOnEntities(input, model, 1.0 / n, 0.45, 0.45, 0.9, 17);

    hcs::SmoothingMesh serial = input;
    const hcs::SmootherResult serialResult = RunWith(model, serial, 1);
    ASSERT_FALSE(serialResult.History.empty()) << serialResult.Message;
    EXPECT_EQ(serialResult.History.back().InvertedCount, 0);

    model.ThreadSafeClones = true; // curve and surface stages in parallel too
    for (const int threads : { 2, 3 })
    {
      SCOPED_TRACE(threads);
      hcs::SmoothingMesh parallel = input;
      const hcs::SmootherResult result = RunWith(model, parallel, threads);
      ExpectIdentical(serial, serialResult, parallel, result);
    }
    model.ThreadSafeClones = false; // no clones: geometry stages fall back to serial
    hcs::SmoothingMesh fallback = input;
    const hcs::SmootherResult fallbackResult = RunWith(model, fallback, 2);
    ExpectIdentical(serial, serialResult, fallback, fallbackResult);
  }
}
