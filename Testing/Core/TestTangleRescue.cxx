// The rescue of a stalled untangling (hcsTangleRescue.h), alone and inside the smoother.
//
// References: on a structured grid of the unit square or cube with its boundary where the grid
// has it, the uniform grid is the convex-combination (Tutte) map of every node inside, since each
// of its nodes is the mean of its grid neighbours (4 in a face, 6 in the volume, 2 on an edge):
// the rescue of a patch covering the grid must return it exactly, whatever the tangle. Inside
// the smoother: a run that untangles without it is the same bit for bit, and the state returned
// is never worse than where the sweeps ended. (The stall it is for, on the toy block's curved
// faces: TestSmootherToyBlock.)
#include "TestHierarchicalSmootherGeometry.h"
#include "hcsHierarchicalSmoother.h"
#include "hcsJacobianValidity.h"
#include "hcsReferenceElement.h"
#include "hcsTangleRescue.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace
{

using hcs_test::AnalyticModel;

// Proved validity of every cell (the certificate), coordinates in the mesh's dimension.
std::vector<unsigned char> CellValidity(const hcs::SmoothingMesh& mesh)
{
  std::vector<unsigned char> valid(static_cast<std::size_t>(mesh.NumberOfCells()));
  for (std::size_t c = 0; c < valid.size(); ++c)
  {
    std::vector<double> X;
    for (long long a = mesh.CellOffsets[c]; a < mesh.CellOffsets[c + 1]; ++a)
    {
      const double* p = mesh.Points.data() + 3 * mesh.CellConnectivity[static_cast<std::size_t>(a)];
      X.insert(X.end(), p, p + mesh.Dimension);
    }
    valid[c] =
      hcs::IsCertifiedValid(hcs::ReferenceElement::Get(mesh.CellTypes[c]), X.data()) ? 1 : 0;
  }
  return valid;
}

long long CountInvalid(const std::vector<unsigned char>& valid)
{
  long long invalid = 0;
  for (const unsigned char v : valid)
  {
    invalid += v == 0 ? 1 : 0;
  }
  return invalid;
}

// The model's planar faces with their closed-form projection (the rescue projects the curve
// and vertex corners of a face onto it): (u, v) = the coordinates along phi_u and phi_v.
AnalyticModel WithPlaneProjections(AnalyticModel model)
{
  for (hcs_test::AnalyticSurface& surface : model.Surfaces)
  {
    double o[3];
    double du[3];
    double dv[3];
    double second[3];
    surface.Evaluate(0.0, 0.0, o, du, dv, second, second, second);
    const hcs_test::Vec3 origin{ o[0], o[1], o[2] };
    const hcs_test::Vec3 e1{ du[0], du[1], du[2] };
    const hcs_test::Vec3 e2{ dv[0], dv[1], dv[2] };
    surface.Project = [origin, e1, e2](const double* p, double& u, double& v)
    {
      u = v = 0.0;
      for (std::size_t k = 0; k < 3; ++k)
      {
        u += (p[k] - origin[k]) * e1[k];
        v += (p[k] - origin[k]) * e2[k];
      }
      return true;
    };
  }
  return model;
}

// Mirrors x -> 1 - x for the face nodes (dimension 2) in the plane z = zc whose y is k / n with
// k in 1..rows: each of those rows of nodes is reversed, parameters with them (u = x on the
// unit square's face and on the unit cube's top face).
void ReverseRows(hcs::SmoothingMesh& mesh, const AnalyticModel& model, int n, int rows, double zc)
{
  for (long long k = 0; k < mesh.NumberOfNodes(); ++k)
  {
    const auto i = static_cast<std::size_t>(k);
    double* p = mesh.Points.data() + 3 * k;
    const long row = std::lround(p[1] * n);
    if (mesh.NodeDimension[i] != 2 || std::abs(p[2] - zc) > 1e-12 || row < 1 || row > rows)
    {
      continue;
    }
    p[0] = 1.0 - p[0];
    mesh.NodeParameters[2 * i] = 1.0 - mesh.NodeParameters[2 * i];
    const hcs_test::Vec3 x = model.SurfacePoint(
      mesh.NodeTag[i], mesh.NodeParameters[2 * i], mesh.NodeParameters[2 * i + 1]);
    ASSERT_NEAR(x[0], p[0], 1e-15);
  }
}

std::vector<unsigned char> Everything(const hcs::SmoothingMesh& mesh)
{
  return std::vector<unsigned char>(static_cast<std::size_t>(mesh.NumberOfNodes()), 1);
}

void ExpectSamePoints(const hcs::SmoothingMesh& a, const hcs::SmoothingMesh& b, double tolerance)
{
  ASSERT_EQ(a.Points.size(), b.Points.size());
  for (std::size_t k = 0; k < a.Points.size(); ++k)
  {
    EXPECT_NEAR(a.Points[k], b.Points[k], tolerance) << "coordinate " << k;
  }
  for (std::size_t k = 0; k < a.NodeParameters.size(); ++k)
  {
    EXPECT_NEAR(a.NodeParameters[k], b.NodeParameters[k], tolerance) << "parameter " << k;
  }
}

TEST(TangleRescue, PatchGrowsByRingsOfCells)
{
  const hcs::SmoothingMesh mesh = hcs_test::MakeSquareQuadMesh(7);
  const hcs::SmoothingTopology topology = hcs::SmoothingTopology::Build(mesh);
  std::vector<unsigned char> valid(49, 1);
  valid[3 * 7 + 3] = 0; // the middle cell
  auto count = [&](int rings)
  {
    const std::vector<unsigned char> patch = hcs::TanglePatchCells(mesh, topology, valid, rings);
    return 49 - CountInvalid(patch); // the cells inside
  };
  EXPECT_EQ(count(0), 1);
  EXPECT_EQ(count(1), 9);  // the 3 x 3 block around it
  EXPECT_EQ(count(2), 25); // 5 x 5
  EXPECT_EQ(count(4), 49); // the whole 7 x 7 mesh
}

TEST(TangleRescue, ReversedRowsOfAPlanarMeshGiveTheUniformGrid)
{
  const int n = 6;
  const AnalyticModel model = WithPlaneProjections(hcs_test::MakeUnitSquareModel());
  const hcs::SmoothingMesh grid = hcs_test::MakeSquareQuadMesh(n);
  hcs::SmoothingMesh mesh = grid;
  ReverseRows(mesh, model, n, 3, 0.0);
  const std::vector<unsigned char> valid = CellValidity(mesh);
  ASSERT_GT(CountInvalid(valid), 0);
  const hcs::SmoothingTopology topology = hcs::SmoothingTopology::Build(mesh);
  hcs::TangleRescueOptions options;
  options.Rings = n; // every node inside the square is free
  const hcs::TangleRescueReport report =
    hcs::RescueTangle(mesh, topology, &model, valid, Everything(mesh), options);
  EXPECT_GT(report.MovedSurface, 0); // the face's nodes, in (u, v)
  EXPECT_LE(report.MovedSurface, (n - 1) * (n - 1));
  EXPECT_LE(report.MovedCurve, 4 * (n - 1)); // already evenly spaced, to rounding
  ExpectSamePoints(mesh, grid, 1e-13);
  EXPECT_EQ(CountInvalid(CellValidity(mesh)), 0);
}

TEST(TangleRescue, ReversedRowsOfAFaceOfAHexMeshGiveTheUniformGrid)
{
  const int n = 4;
  const AnalyticModel model = WithPlaneProjections(hcs_test::MakeUnitCubeModel());
  const hcs::SmoothingMesh grid = hcs_test::MakeCubeMesh(n);
  hcs::SmoothingMesh mesh = grid;
  ReverseRows(mesh, model, n, 2, 1.0); // the top face
  // An interior node thrown out of the cube and a curve node past its neighbour, too.
  const long long inner = (2 * (n + 1) + 2) * (n + 1) + 2;
  mesh.Points[3 * inner + 2] = 1.6;
  const long long onEdge = 1; // (1, 0, 0): on the edge along x at y = z = 0
  ASSERT_EQ(mesh.NodeDimension[onEdge], 1);
  mesh.NodeParameters[2 * onEdge] = 0.6;
  mesh.Points[3 * onEdge] = 0.6;
  const std::vector<unsigned char> valid = CellValidity(mesh);
  ASSERT_GT(CountInvalid(valid), 0);
  const hcs::SmoothingTopology topology = hcs::SmoothingTopology::Build(mesh);
  hcs::TangleRescueOptions options;
  options.Rings = n;
  const hcs::TangleRescueReport report =
    hcs::RescueTangle(mesh, topology, &model, valid, Everything(mesh), options);
  EXPECT_GT(report.MovedSurface, 0); // nodes already where the map puts them do not count
  EXPECT_LE(report.MovedSurface, 6 * (n - 1) * (n - 1));
  EXPECT_GT(report.MovedInterior, 0);
  EXPECT_LE(report.MovedInterior, (n - 1) * (n - 1) * (n - 1));
  ExpectSamePoints(mesh, grid, 1e-13);
}

TEST(TangleRescue, OnlyFreeNodesMove)
{
  const int n = 6;
  const AnalyticModel model = WithPlaneProjections(hcs_test::MakeUnitCubeModel());
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(n);
  ReverseRows(mesh, model, n, 2, 1.0);
  const hcs::SmoothingMesh before = mesh;
  const std::vector<unsigned char> valid = CellValidity(mesh);
  const hcs::SmoothingTopology topology = hcs::SmoothingTopology::Build(mesh);
  // The curve nodes may not move; one ring of cells around the inverted ones.
  std::vector<unsigned char> movable = Everything(mesh);
  for (std::size_t k = 0; k < movable.size(); ++k)
  {
    movable[k] = mesh.NodeDimension[k] >= 2 ? 1 : 0;
  }
  const std::vector<unsigned char> patch = hcs::TanglePatchCells(mesh, topology, valid, 1);
  hcs::RescueTangle(mesh, topology, &model, valid, movable, hcs::TangleRescueOptions());
  long long moved = 0;
  for (long long k = 0; k < mesh.NumberOfNodes(); ++k)
  {
    const auto i = static_cast<std::size_t>(k);
    bool free = movable[i] != 0;
    for (long long c = topology.NodeCellOffsets[i]; c < topology.NodeCellOffsets[i + 1]; ++c)
    {
      free = free &&
             patch[static_cast<std::size_t>(topology.NodeCells[static_cast<std::size_t>(c)])] != 0;
    }
    const bool same = std::equal(
      mesh.Points.begin() + 3 * k, mesh.Points.begin() + 3 * k + 3, before.Points.begin() + 3 * k);
    if (!free)
    {
      EXPECT_TRUE(same) << "node " << k << " is not free but moved";
    }
    moved += same ? 0 : 1;
  }
  EXPECT_GT(moved, 0);
}

// A run that untangles without the rescue never calls it: the same result bit for bit.
TEST(TangleRescue, RunsThatUntangleAloneAreUnchanged)
{
  const int n = 4;
  const AnalyticModel model = WithPlaneProjections(hcs_test::MakeUnitCubeModel());
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(n);
  hcs_test::RandomizeOnEntities(mesh, model, 1.0 / n, 0.45, 0.45, 0.9, 5);
  hcs::SmoothingMesh same = mesh;
  hcs::SmootherOptions off;
  off.RescueRounds = 0;
  const hcs::SmootherResult a = hcs::HierarchicalSmoother(&model, off).Run(mesh);
  const hcs::SmootherResult b = hcs::HierarchicalSmoother(&model, {}).Run(same);
  ASSERT_GT(a.InitialInverted, 0);
  ASSERT_TRUE(a.Untangled);
  EXPECT_EQ(mesh.Points, same.Points);
  EXPECT_EQ(mesh.NodeParameters, same.NodeParameters);
  EXPECT_EQ(a.History.size(), b.History.size());
}

// The best state seen is returned: however a round goes (one sweep after each rescue here, too
// few to repair what it disturbs), never more inverted cells than when the sweeps ended, nor
// than the input. A coarse tolerance makes the sweeps converge, hence stall, after one sweep.
TEST(TangleRescue, NeverWorseThanWhereTheSweepsEnded)
{
  const int n = 4;
  const AnalyticModel model = WithPlaneProjections(hcs_test::MakeUnitCubeModel());
  int tangled = 0;
  for (unsigned seed = 1; seed <= 10; ++seed)
  {
    hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(n);
    hcs_test::RandomizeOnEntities(mesh, model, 1.0 / n, 0.45, 0.45, 0.9, seed);
    hcs::SmoothingMesh other = mesh;
    hcs::SmootherOptions off;
    off.Tolerance = 1e3;
    off.RescueRounds = 0;
    const hcs::SmootherResult ended = hcs::HierarchicalSmoother(&model, off).Run(mesh);
    if (ended.FinalInverted == 0)
    {
      continue; // untangled in one sweep: nothing to rescue
    }
    ++tangled;
    hcs::SmootherOptions brief = off;
    brief.RescueRounds = 3;
    brief.RescueSweeps = 1;
    const hcs::SmootherResult result = hcs::HierarchicalSmoother(&model, brief).Run(other);
    EXPECT_GT(result.History.size(), ended.History.size()) << "seed " << seed << ": no rescue";
    EXPECT_LE(result.FinalInverted, ended.FinalInverted) << "seed " << seed;
    EXPECT_LE(result.FinalInverted, result.InitialInverted);
    EXPECT_EQ(result.FinalInverted, result.History.back().InvertedCount);
    EXPECT_EQ(CountInvalid(CellValidity(other)), result.FinalInverted) << "seed " << seed;
  }
  EXPECT_GT(tangled, 2) << "too few seeds left tangled by one sweep to test anything";
}

// No stall, no rescue: MaximumSweeps = 0 measures only, and a budget of sweeps that ends while
// the inverted count still falls is the caller's choice.
TEST(TangleRescue, ABudgetOfSweepsIsNoStall)
{
  const int n = 4;
  const AnalyticModel model = WithPlaneProjections(hcs_test::MakeUnitCubeModel());
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(n);
  hcs_test::RandomizeOnEntities(mesh, model, 1.0 / n, 0.45, 0.45, 0.9, 5);
  for (const int sweeps : { 0, 1 })
  {
    hcs::SmoothingMesh copy = mesh;
    hcs::SmootherOptions budget;
    budget.MaximumSweeps = sweeps;
    const hcs::SmootherResult result = hcs::HierarchicalSmoother(&model, budget).Run(copy);
    ASSERT_GT(result.FinalInverted, 0) << sweeps << " sweeps";
    EXPECT_EQ(result.History.size(), static_cast<std::size_t>(sweeps) + 1);
    if (sweeps == 0)
    {
      EXPECT_EQ(copy.Points, mesh.Points);
    }
  }
}

} // namespace
