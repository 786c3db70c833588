// The mesh state from the cells that changed (MeshStateCache): after some nodes moved and their
// cells were marked, the state and every cell's validity and quality must equal, bit for bit,
// those of a fresh evaluation of every cell (the reference), with any number of threads; so
// must they after the objective's deltas changed and the cache was invalidated.
#include "TestHierarchicalSmootherGeometry.h"

#include "hcsMeshState.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace
{

void ExpectSameState(const hcs::MeshState& a, const hcs::MeshState& b)
{
  EXPECT_EQ(a.Objective, b.Objective);
  EXPECT_EQ(a.MinimumRelativeDeterminant, b.MinimumRelativeDeterminant);
  EXPECT_EQ(a.MinimumQuality, b.MinimumQuality);
  EXPECT_EQ(a.MeanQuality, b.MeanQuality);
  EXPECT_EQ(a.Inverted, b.Inverted);
}

void ExpectSameCells(const hcs::CellStates& a, const hcs::CellStates& b)
{
  ASSERT_EQ(a.Valid.size(), b.Valid.size());
  long long differ = 0;
  for (std::size_t c = 0; c < a.Valid.size(); ++c)
  {
    differ += (a.Valid[c] != b.Valid[c] || a.Quality[c] != b.Quality[c]) ? 1 : 0;
  }
  EXPECT_EQ(differ, 0);
}

} // namespace

TEST(MeshStateCache, SameStateAsEveryCellAfterSomeNodesMoved)
{
  for (const bool tetrahedra : { false, true })
  {
    for (const int threads : { 1, 2 })
    {
      SCOPED_TRACE(std::string(tetrahedra ? "tetrahedra" : "hexahedra") + ", " +
                   std::to_string(threads) + " threads");
      const hcs_test::AnalyticModel model = hcs_test::MakeUnitCubeModel();
      const int n = 12; // 1728 hexahedra or 8640 tetrahedra: several blocks of the evaluation
      hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(n, tetrahedra);
      hcs_test::RandomizeOnEntities(mesh, model, 1.0 / n, 0.2, 0.2, 0.4, 5);
      const hcs::SmoothingTopology topology = hcs::SmoothingTopology::Build(mesh);
      hcs::LocalObjective objective(mesh, topology, mesh.Points.data(), nullptr);
      objective.SetDelta(1e-4);
      hcs::ThreadArena arena(threads);

      hcs::MeshStateCache cache(mesh.NumberOfCells());
      hcs::CellStates cached;
      hcs::CellStates fresh;
      ExpectSameState(hcs::EvaluateMeshState(mesh, topology, objective, arena, cached, cache),
        hcs::EvaluateMeshState(mesh, topology, objective, true, arena, &fresh));
      ExpectSameCells(cached, fresh);

      // Rounds of moves of a few interior nodes, by up to an element size (some fold cells).
      std::mt19937 random(17);
      std::uniform_int_distribution<long long> pick(0, mesh.NumberOfNodes() - 1);
      std::uniform_real_distribution<double> unit(-1.0, 1.0);
      for (int round = 0; round < 4; ++round)
      {
        for (int moves = 0; moves < 20; ++moves)
        {
          const long long node = pick(random);
          if (mesh.NodeDimension[static_cast<std::size_t>(node)] != 3)
          {
            continue;
          }
          for (int k = 0; k < 3; ++k)
          {
            mesh.Points[static_cast<std::size_t>(3 * node + k)] += unit(random) / n;
          }
          cache.MarkCellsOf(topology, node);
        }
        const hcs::MeshState reference =
          hcs::EvaluateMeshState(mesh, topology, objective, true, arena, &fresh);
        ExpectSameState(
          hcs::EvaluateMeshState(mesh, topology, objective, arena, cached, cache), reference);
        ExpectSameCells(cached, fresh);
        EXPECT_GT(reference.Inverted, 0) << "round " << round << ": the moves fold no cell";
      }

      // A new delta: every cell's objective changes.
      objective.SetDelta(1e-2);
      cache.Invalidate();
      ExpectSameState(hcs::EvaluateMeshState(mesh, topology, objective, arena, cached, cache),
        hcs::EvaluateMeshState(mesh, topology, objective, true, arena, &fresh));
    }
  }
}
