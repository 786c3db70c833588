// The Hilbert numbering of nodes and cells (hcsHilbertCurve.h, hcsMeshReordering.h): the curve
// visits the cells of a grid face-neighbour after face-neighbour, the reordering is a
// permutation of nodes and cells that keeps the mesh the same mesh, restoring gives the caller's
// mesh back bit for bit, and the smoother leaves the caller's numbering untouched.
#include "TestHierarchicalSmootherGeometry.h"

#include "hcsHierarchicalSmoother.h"
#include "hcsHilbertCurve.h"
#include "hcsMeshReordering.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <random>
#include <set>
#include <vector>

namespace
{

// The centres of the 8 x 8 x 8 sub-cubes of the unit cube: a Hilbert curve through them (the
// finer curve restricted to the sub-cubes visits them in the order of the coarse curve) must
// step from each sub-cube to a face neighbour, and visit all of them once.
TEST(HilbertCurve, ConsecutivePointsAreFaceNeighbours)
{
  const int n = 8;
  std::vector<double> points;
  for (int k = 0; k < n; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        points.insert(points.end(), { (i + 0.5) / n, (j + 0.5) / n, (k + 0.5) / n });
      }
    }
  }
  const std::vector<long long> order = hcs::HilbertOrder(points.data(), n * n * n);
  ASSERT_EQ(order.size(), static_cast<std::size_t>(n * n * n));
  std::set<long long> seen(order.begin(), order.end());
  EXPECT_EQ(seen.size(), order.size());
  for (std::size_t s = 1; s < order.size(); ++s)
  {
    const long long a = order[s - 1];
    const long long b = order[s];
    const int steps = std::abs(int(a % n) - int(b % n)) +
                      std::abs(int(a / n % n) - int(b / n % n)) +
                      std::abs(int(a / (n * n)) - int(b / (n * n)));
    EXPECT_EQ(steps, 1) << "step " << s;
  }
}

hcs::SmoothingMesh JitteredMesh(bool tetrahedra)
{
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(4, tetrahedra);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  for (double& x : mesh.Points)
  {
    x += jitter(rng);
  }
  mesh.Frozen.assign(static_cast<std::size_t>(mesh.NumberOfNodes()), 0);
  for (std::size_t n = 0; n < mesh.Frozen.size(); n += 5)
  {
    mesh.Frozen[n] = 1;
  }
  return mesh;
}

// The cells as sets of node positions (what "the same mesh" means whatever the numbering).
std::multiset<std::vector<double>> CellsByPosition(const hcs::SmoothingMesh& mesh)
{
  std::multiset<std::vector<double>> cells;
  for (long long c = 0; c < mesh.NumberOfCells(); ++c)
  {
    std::vector<double> key{ static_cast<double>(mesh.CellTypes[static_cast<std::size_t>(c)]) };
    for (long long k = mesh.CellOffsets[static_cast<std::size_t>(c)];
         k < mesh.CellOffsets[static_cast<std::size_t>(c) + 1];
         ++k)
    {
      const long long node = mesh.CellConnectivity[static_cast<std::size_t>(k)];
      key.insert(key.end(), mesh.Points.begin() + 3 * node, mesh.Points.begin() + 3 * node + 3);
    }
    cells.insert(key);
  }
  return cells;
}

TEST(MeshReordering, SameMeshInANewNumberingAndBackBitForBit)
{
  for (const bool tetrahedra : { false, true })
  {
    const hcs::SmoothingMesh original = JitteredMesh(tetrahedra);
    hcs::SmoothingMesh mesh = original;
    const hcs::MeshReordering reordering = hcs::MeshReordering::Compute(mesh);
    reordering.Apply(mesh);
    ASSERT_EQ(hcs::ValidateSmoothingMesh(mesh), "");
    EXPECT_NE(mesh.CellConnectivity, original.CellConnectivity); // it did renumber
    EXPECT_EQ(CellsByPosition(mesh), CellsByPosition(original));
    for (long long n = 0; n < original.NumberOfNodes(); ++n)
    {
      const auto i = static_cast<std::size_t>(n);
      const auto j = static_cast<std::size_t>(reordering.NewNodeIndices()[i]);
      EXPECT_EQ(mesh.NodeDimension[j], original.NodeDimension[i]);
      EXPECT_EQ(mesh.NodeTag[j], original.NodeTag[i]);
      EXPECT_EQ(mesh.Frozen[j], original.Frozen[i]);
      EXPECT_EQ(mesh.NodeParameters[2 * j], original.NodeParameters[2 * i]);
      EXPECT_EQ(mesh.Points[3 * j + 2], original.Points[3 * i + 2]);
    }
    reordering.Restore(mesh);
    EXPECT_EQ(mesh.Points, original.Points);
    EXPECT_EQ(mesh.CellConnectivity, original.CellConnectivity);
    EXPECT_EQ(mesh.CellOffsets, original.CellOffsets);
    EXPECT_EQ(mesh.CellTypes, original.CellTypes);
    EXPECT_EQ(mesh.NodeParameters, original.NodeParameters);
    EXPECT_EQ(mesh.NodeDimension, original.NodeDimension);
    EXPECT_EQ(mesh.NodeTag, original.NodeTag);
    EXPECT_EQ(mesh.Frozen, original.Frozen);
  }
}

// The smoother works on the renumbered mesh and hands the caller's numbering back: same
// connectivity, frozen and vertex nodes bit for bit where they were, moved nodes still on their
// entities (the curve and surface parameters follow their nodes).
TEST(MeshReordering, SmootherKeepsTheCallersNumbering)
{
  const hcs_test::AnalyticModel model = hcs_test::MakeUnitCubeModel();
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(5, true);
  hcs_test::RandomizeOnEntities(mesh, model, 0.2, 0.4, 0.4, 0.8, 3);
  mesh.Frozen.assign(static_cast<std::size_t>(mesh.NumberOfNodes()), 0);
  mesh.Frozen[17] = 1;
  const hcs::SmoothingMesh input = mesh;
  hcs::SmootherOptions options;
  options.MaximumSweeps = 5;
  const hcs::SmootherResult result = hcs::HierarchicalSmoother(&model, options).Run(mesh);
  ASSERT_GT(result.History.size(), 1u) << result.Message;
  EXPECT_EQ(mesh.CellConnectivity, input.CellConnectivity);
  EXPECT_EQ(mesh.CellOffsets, input.CellOffsets);
  EXPECT_EQ(mesh.CellTypes, input.CellTypes);
  EXPECT_EQ(mesh.NodeDimension, input.NodeDimension);
  EXPECT_EQ(mesh.NodeTag, input.NodeTag);
  EXPECT_EQ(mesh.Frozen, input.Frozen);
  long long moved = 0;
  for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
  {
    const auto i = static_cast<std::size_t>(n);
    const bool same = std::equal(
      mesh.Points.begin() + 3 * n, mesh.Points.begin() + 3 * n + 3, input.Points.begin() + 3 * n);
    if (mesh.NodeDimension[i] == 0 || mesh.Frozen[i])
    {
      EXPECT_TRUE(same) << "node " << n;
    }
    moved += same ? 0 : 1;
    const double* p = mesh.Points.data() + 3 * n;
    const double* q = mesh.NodeParameters.data() + 2 * n;
    if (mesh.NodeDimension[i] == 1)
    {
      const hcs_test::Vec3 x = model.CurvePoint(mesh.NodeTag[i], q[0]);
      EXPECT_NEAR(
        std::abs(x[0] - p[0]) + std::abs(x[1] - p[1]) + std::abs(x[2] - p[2]), 0.0, 1e-12);
    }
    else if (mesh.NodeDimension[i] == 2)
    {
      const hcs_test::Vec3 x = model.SurfacePoint(mesh.NodeTag[i], q[0], q[1]);
      EXPECT_NEAR(
        std::abs(x[0] - p[0]) + std::abs(x[1] - p[1]) + std::abs(x[2] - p[2]), 0.0, 1e-12);
    }
  }
  EXPECT_GT(moved, mesh.NumberOfNodes() / 2);
}

} // namespace
