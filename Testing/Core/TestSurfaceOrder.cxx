// SurfaceOrder: a surface node keeps its boundary facets in order (hcsSurfaceOrder.h). On the
// unit cube's hex and tet meshes every surface node finds its boundary facets, all in order, and
// every face gets an orientation; a trial that carries a face node past its neighbour, which
// the step guard alone admits while the cells around the node are inverted, is refused, and a
// short one is admitted; on a ring of hexes around a cylinder the facets across the seam of the
// periodic face are checked like the others; at a pole the check is empty.
#include "TestHierarchicalSmootherGeometry.h"

#include "hcsLocalObjective.h"
#include "hcsMeshState.h"
#include "hcsParallel.h"
#include "hcsStepGuard.h"
#include "hcsSurfaceOrder.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
// The unit cube's planes with their closed-form projections (the order check projects the
// facets' curve and vertex corners onto the face).
hcs_test::AnalyticModel CubeModel()
{
  hcs_test::AnalyticModel model = hcs_test::MakeUnitCubeModel();
  for (hcs_test::AnalyticSurface& surface : model.Surfaces)
  {
    double o[3];
    double e1[3];
    double e2[3];
    double unused[3];
    surface.Evaluate(0.0, 0.0, o, e1, e2, unused, unused, unused);
    surface.Project = [o, e1, e2](const double* p, double& u, double& v)
    {
      u = (p[0] - o[0]) * e1[0] + (p[1] - o[1]) * e1[1] + (p[2] - o[2]) * e1[2];
      v = (p[0] - o[0]) * e2[0] + (p[1] - o[1]) * e2[1] + (p[2] - o[2]) * e2[2];
      return true;
    };
  }
  return model;
}

hcs::SurfaceOrderCheck MakeCheck(const hcs::SurfaceOrder& order,
  const hcs::GeometryModel& model,
  const hcs::SmoothingMesh& mesh,
  long long n)
{
  const int tag = mesh.NodeTag[static_cast<std::size_t>(n)];
  const double* uv = mesh.NodeParameters.data() + 2 * n;
  double du[3];
  double dv[3];
  model.SurfaceD2(tag, uv[0], uv[1], nullptr, du, dv, nullptr, nullptr, nullptr);
  return hcs::SurfaceOrderCheck(order,
    mesh.NodeParameters.data(),
    n,
    tag,
    model.SurfaceURange(tag),
    model.SurfaceVRange(tag),
    du,
    dv);
}

std::vector<long long> SurfaceNodes(const hcs::SmoothingMesh& mesh)
{
  std::vector<long long> nodes;
  for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
  {
    if (mesh.NodeDimension[static_cast<std::size_t>(n)] == 2)
    {
      nodes.push_back(n);
    }
  }
  return nodes;
}

void ExpectEveryFacetInOrder(bool tetrahedra)
{
  const hcs_test::AnalyticModel model = CubeModel();
  const hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(3, tetrahedra);
  const hcs::SmoothingTopology topology = hcs::SmoothingTopology::Build(mesh);
  const std::vector<long long> nodes = SurfaceNodes(mesh);
  ASSERT_FALSE(nodes.empty());
  const hcs::SurfaceOrder order =
    hcs::SurfaceOrder::Build(mesh, topology, model, nodes, hcs::PieceCollectives(nullptr));
  for (int tag = 1; tag <= 6; ++tag)
  {
    EXPECT_NE(order.FaceOrientation(tag), 0) << "face " << tag;
  }
  for (const long long n : nodes)
  {
    const long long facets = order.FacetsEnd(n) - order.FacetsBegin(n);
    // A face node of the structured hex mesh is a corner of 4 quads; of the Kuhn tets, of the
    // 2 triangles of each of those quads that it is a corner of (at least 3 in all).
    if (tetrahedra)
    {
      EXPECT_GE(facets, 3) << "node " << n;
    }
    else
    {
      EXPECT_EQ(facets, 4) << "node " << n;
    }
    const hcs::SurfaceOrderCheck check = MakeCheck(order, model, mesh, n);
    EXPECT_EQ(check.CheckedFacets(), facets) << "node " << n << ": all in order on a valid mesh";
    EXPECT_TRUE(check.Admits(mesh.NodeParameters.data() + 2 * n));
  }
}
} // namespace

TEST(SurfaceOrder, EveryBoundaryFacetOfACubeHexMeshIsFoundInOrder)
{
  ExpectEveryFacetInOrder(false);
}

TEST(SurfaceOrder, EveryBoundaryFacetOfACubeTetMeshIsFoundInOrder)
{
  ExpectEveryFacetInOrder(true);
}

// The face node at the centre of z = 0 of a 4 x 4 x 4 hex cube, with the interior node above it
// pushed below the face: its 4 cells are inverted, so the step guard (an untangling visit: their
// number must not grow) admits any trial; carrying the node past its neighbour at x = 0.75 folds
// two facets, which the order check refuses.
TEST(SurfaceOrder, GuardRefusesAStepPastANeighbourOnTheFace)
{
  const int n = 4;
  const hcs_test::AnalyticModel model = CubeModel();
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(n);
  auto id = [n](int i, int j, int k)
  { return (static_cast<long long>(k) * (n + 1) + j) * (n + 1) + i; };
  const long long node = id(2, 2, 0);
  ASSERT_EQ(mesh.NodeDimension[static_cast<std::size_t>(node)], 2);
  mesh.Points[3 * id(2, 2, 1) + 2] = -0.5;
  const hcs::SmoothingTopology topology = hcs::SmoothingTopology::Build(mesh);
  const hcs::SurfaceOrder order = hcs::SurfaceOrder::Build(
    mesh, topology, model, SurfaceNodes(mesh), hcs::PieceCollectives(nullptr));

  hcs::LocalObjective objective(mesh, topology, mesh.Points.data(), nullptr);
  objective.SetDelta(1e-3);
  hcs::ThreadArena arena(1);
  hcs::CellStates states;
  hcs::EvaluateMeshState(mesh, topology, objective, false, arena, &states);
  hcs::StepGuard guard(objective, topology, states, hcs::GuardRules{}, node);
  ASSERT_FALSE(guard.Guarded()) << "the cells around the node are inverted";

  // Face 5 (z = 0) has u = x, v = y.
  const double past[3] = { 0.9, 0.5, 0.0 }; // beyond the neighbour at x = 0.75
  const double pastUV[2] = { 0.9, 0.5 };
  const double short_[3] = { 0.6, 0.5, 0.0 }; // between the node and its neighbour
  const double shortUV[2] = { 0.6, 0.5 };
  EXPECT_TRUE(guard.Admits(past, pastUV)) << "without the order check the guard admits the swap";

  const hcs::SurfaceOrderCheck check = MakeCheck(order, model, mesh, node);
  ASSERT_EQ(check.CheckedFacets(), 4);
  guard.RequireOrder(&check);
  EXPECT_FALSE(guard.Admits(past, pastUV)) << "the node would pass its neighbour on the face";
  EXPECT_TRUE(guard.Admits(short_, shortUV));
  EXPECT_FALSE(guard.Admits(short_)) << "a trial without its (u, v) cannot be checked";
}

// A ring of 12 hexes around the cylinder r = 1, 0 <= z <= 1, between r = 0.8 and r = 1, two
// layers high: the outer nodes of the middle row are surface nodes of the periodic face (u the
// angle), the others curve or interior nodes. The node at u = 0, on the seam, has neighbours at
// u = 2 pi - 2 pi / 12 (stored near 2 pi) and u = 2 pi / 12: a step across the seam that stays
// short of the neighbour is admitted, one past it refused, as on any other node.
TEST(SurfaceOrder, FacetsAcrossTheSeamOfACylinder)
{
  hcs_test::AnalyticModel model;
  model.Size = 2.0;
  model.Surfaces.push_back(hcs_test::MakeCylinder(1.0, 0.0, 1.0));
  model.Surfaces.back().Project = [](const double* p, double& u, double& v)
  {
    u = std::atan2(p[1], p[0]);
    u = u < 0.0 ? u + 2.0 * M_PI : u;
    v = p[2];
    return true;
  };
  model.Curves.push_back(hcs_test::MakeCircle({ 0, 0, 0 }, 1.0));
  const int ring = 12;
  const double step = 2.0 * M_PI / ring;
  hcs::SmoothingMesh mesh;
  mesh.Dimension = 3;
  auto id = [](int a, int k, int r) { return (static_cast<long long>(a) * 3 + k) * 2 + r; };
  for (int a = 0; a < ring; ++a)
  {
    for (int k = 0; k < 3; ++k)
    {
      for (int r = 0; r < 2; ++r)
      {
        const double radius = r == 0 ? 0.8 : 1.0;
        const double angle = a * step;
        mesh.Points.insert(
          mesh.Points.end(), { radius * std::cos(angle), radius * std::sin(angle), 0.5 * k });
        const bool surface = r == 1 && k == 1;
        mesh.NodeDimension.push_back(r == 0 ? 3 : (surface ? 2 : 1));
        mesh.NodeTag.push_back(1);
        mesh.NodeParameters.insert(mesh.NodeParameters.end(),
          { surface ? (a == 0 ? 0.0 : angle) : 0.0, surface ? 0.5 : 0.0 });
      }
    }
  }
  mesh.CellOffsets.push_back(0);
  for (int a = 0; a < ring; ++a)
  {
    const int b = (a + 1) % ring;
    for (int k = 0; k < 2; ++k)
    {
      // Positive: r, angle, z as the local x, y, z.
      const long long h[8] = { id(a, k, 0),
        id(a, k, 1),
        id(b, k, 1),
        id(b, k, 0),
        id(a, k + 1, 0),
        id(a, k + 1, 1),
        id(b, k + 1, 1),
        id(b, k + 1, 0) };
      mesh.CellConnectivity.insert(mesh.CellConnectivity.end(), h, h + 8);
      mesh.CellOffsets.push_back(static_cast<long long>(mesh.CellConnectivity.size()));
      mesh.CellTypes.push_back(hcs::ElementType::Hexahedron);
    }
  }
  const hcs::SmoothingTopology topology = hcs::SmoothingTopology::Build(mesh);
  const hcs::SurfaceOrder order = hcs::SurfaceOrder::Build(
    mesh, topology, model, SurfaceNodes(mesh), hcs::PieceCollectives(nullptr));
  ASSERT_NE(order.FaceOrientation(1), 0);
  const long long seam = id(0, 1, 1);
  ASSERT_EQ(order.FacetsEnd(seam) - order.FacetsBegin(seam), 4);
  const hcs::SurfaceOrderCheck check = MakeCheck(order, model, mesh, seam);
  EXPECT_EQ(check.CheckedFacets(), 4) << "the facets across the seam are in order too";
  // Trials in (u, v), stored wrapped into [0, 2 pi) as the solver stores them.
  auto at = [](double angle) {
    return std::array<double, 2>{ angle < 0.0 ? angle + 2.0 * M_PI : angle, 0.5 };
  };
  EXPECT_TRUE(check.Admits(at(-0.5 * step).data())) << "across the seam, short of the neighbour";
  EXPECT_TRUE(check.Admits(at(0.5 * step).data()));
  EXPECT_FALSE(check.Admits(at(-1.5 * step).data())) << "past the neighbour across the seam";
  EXPECT_FALSE(check.Admits(at(1.5 * step).data())) << "past the neighbour at u = 2 pi / 12";
}

// At a pole phi_u vanishes and the normal with it: the check holds nothing.
TEST(SurfaceOrder, NoCheckAtAPole)
{
  const hcs_test::AnalyticModel model = CubeModel();
  const hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(2);
  const hcs::SmoothingTopology topology = hcs::SmoothingTopology::Build(mesh);
  const hcs::SurfaceOrder order = hcs::SurfaceOrder::Build(
    mesh, topology, model, SurfaceNodes(mesh), hcs::PieceCollectives(nullptr));
  const long long node = SurfaceNodes(mesh).front();
  const int tag = mesh.NodeTag[static_cast<std::size_t>(node)];
  const double du[3] = { 0.0, 0.0, 0.0 };
  const double dv[3] = { 0.0, 1.0, 0.0 };
  const hcs::SurfaceOrderCheck check(order,
    mesh.NodeParameters.data(),
    node,
    tag,
    model.SurfaceURange(tag),
    model.SurfaceVRange(tag),
    du,
    dv);
  EXPECT_EQ(check.CheckedFacets(), 0);
  const double far[2] = { 5.0, 5.0 };
  EXPECT_TRUE(check.Admits(far));
}
