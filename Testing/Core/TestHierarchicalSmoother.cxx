// Algorithm 1 on whole meshes: tangled structured meshes of the unit square (quads) and the
// unit cube (hexahedra, tetrahedra) with every non-vertex node randomised on its CAD entity must
// come out untangled with near-ideal quality; vertices never move; fixed-boundary mode leaves
// the boundary alone; frozen nodes stay; the objective never increases for a fixed delta; the
// progress callback is called often and can abort.
//
// Inversion is checked independently of the distortion library: signed corner areas / volumes
// (cross and triple products of the element edges at every corner).
#include "TestHierarchicalSmootherGeometry.h"

#include "hcsHierarchicalSmoother.h"
#include "hcsSmoothingMesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <iostream>
#include <sstream>

namespace
{

using hcs_test::AnalyticModel;
using hcs_test::Vec3;

Vec3 Sub(const double* a, const double* b)
{
  return { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
}
Vec3 Cross(const Vec3& a, const Vec3& b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}
double Dot(const Vec3& a, const Vec3& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Smallest signed corner measure of a cell: z-component of the corner cross products for quads
// (counter-clockwise positive), corner triple products for hexahedra and tetrahedra (VTK order).
double MinimumCornerMeasure(const hcs::SmoothingMesh& mesh, long long c)
{
  const long long* n = mesh.CellConnectivity.data() + mesh.CellOffsets[static_cast<std::size_t>(c)];
  auto P = [&](int a) { return mesh.Points.data() + 3 * n[a]; };
  double minimum = HUGE_VAL;
  switch (mesh.CellTypes[static_cast<std::size_t>(c)])
  {
    case hcs::ElementType::Quadrilateral:
      for (int a = 0; a < 4; ++a)
      {
        const Vec3 e1 = Sub(P((a + 1) % 4), P(a));
        const Vec3 e2 = Sub(P((a + 3) % 4), P(a));
        minimum = std::min(minimum, Cross(e1, e2)[2]);
      }
      break;
    case hcs::ElementType::Tetrahedron:
      minimum = Dot(Cross(Sub(P(1), P(0)), Sub(P(2), P(0))), Sub(P(3), P(0)));
      break;
    case hcs::ElementType::Hexahedron:
    {
      // Corner a: edges to its three neighbours ordered so the ideal corner is right-handed.
      const int corners[8][4] = { { 0, 1, 3, 4 },
        { 1, 2, 0, 5 },
        { 2, 3, 1, 6 },
        { 3, 0, 2, 7 },
        { 4, 7, 5, 0 },
        { 5, 4, 6, 1 },
        { 6, 5, 7, 2 },
        { 7, 6, 4, 3 } };
      for (const auto& k : corners)
      {
        const double v =
          Dot(Cross(Sub(P(k[1]), P(k[0])), Sub(P(k[2]), P(k[0]))), Sub(P(k[3]), P(k[0])));
        minimum = std::min(minimum, v);
      }
      break;
    }
    default:
      ADD_FAILURE() << "unexpected cell type in test mesh";
  }
  return minimum;
}

long long CountInverted(const hcs::SmoothingMesh& mesh)
{
  long long inverted = 0;
  for (long long c = 0; c < mesh.NumberOfCells(); ++c)
  {
    inverted += MinimumCornerMeasure(mesh, c) <= 0.0 ? 1 : 0;
  }
  return inverted;
}

// Every curve/surface node lies exactly where its parameters say, and the parameters are in
// the entity's range.
void ExpectNodesOnTheirEntities(const hcs::SmoothingMesh& mesh, const AnalyticModel& model)
{
  for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
  {
    const auto i = static_cast<std::size_t>(n);
    const double* p = mesh.Points.data() + 3 * n;
    const double* q = mesh.NodeParameters.data() + 2 * n;
    if (mesh.NodeDimension[i] == 1)
    {
      const Vec3 x = model.CurvePoint(mesh.NodeTag[i], q[0]);
      ASSERT_EQ(std::memcmp(x.data(), p, sizeof(x)), 0) << "curve node " << n;
      ASSERT_GE(q[0], 0.0);
      ASSERT_LE(q[0], 1.0);
    }
    else if (mesh.NodeDimension[i] == 2 && mesh.Dimension == 3)
    {
      const Vec3 x = model.SurfacePoint(mesh.NodeTag[i], q[0], q[1]);
      ASSERT_EQ(std::memcmp(x.data(), p, sizeof(x)), 0) << "surface node " << n;
      ASSERT_TRUE(model.SurfaceContains(mesh.NodeTag[i], q[0], q[1]));
    }
  }
}

void ExpectSameNodes(const hcs::SmoothingMesh& before,
  const hcs::SmoothingMesh& after,
  const std::function<bool(long long)>& select,
  const char* what)
{
  long long compared = 0;
  for (long long n = 0; n < before.NumberOfNodes(); ++n)
  {
    if (!select(n))
    {
      continue;
    }
    ++compared;
    ASSERT_EQ(
      std::memcmp(before.Points.data() + 3 * n, after.Points.data() + 3 * n, 3 * sizeof(double)), 0)
      << what << " node " << n << " moved";
    ASSERT_EQ(std::memcmp(before.NodeParameters.data() + 2 * n,
                after.NodeParameters.data() + 2 * n,
                2 * sizeof(double)),
      0)
      << what << " node " << n << " changed parameters";
  }
  EXPECT_GT(compared, 0) << "no " << what << " node to compare";
}

bool IsVertex(const hcs::SmoothingMesh& mesh, long long n)
{
  return mesh.NodeDimension[static_cast<std::size_t>(n)] == 0;
}

TEST(HierarchicalSmoother, TangledQuadMeshOnUnitSquareIsUntangled)
{
  const AnalyticModel model = hcs_test::MakeUnitSquareModel();
  const int n = 10;
  hcs::SmoothingMesh mesh = hcs_test::MakeSquareQuadMesh(n);
  hcs_test::RandomizeOnEntities(mesh, model, 1.0 / n, 0.45, 0.0, 0.9, 11);
  const hcs::SmoothingMesh input = mesh;
  ASSERT_GT(CountInverted(mesh), 10);

  const hcs::HierarchicalSmoother smoother(&model, hcs::SmootherOptions{});
  const hcs::SmootherResult result = smoother.Run(mesh);
  ASSERT_TRUE(result.Message.empty()) << result.Message;
  EXPECT_TRUE(result.Converged);
  EXPECT_FALSE(result.Aborted);
  ASSERT_GE(result.History.size(), 2u);
  EXPECT_EQ(result.History.front().Sweep, 0);
  EXPECT_GT(result.History.front().InvertedCount, 10);
  EXPECT_EQ(result.History.back().InvertedCount, 0);
  EXPECT_EQ(CountInverted(mesh), 0);
  // The optimum of a square split into squares is the uniform grid (quality 1).
  EXPECT_GT(result.History.back().MinimumQuality, 0.9);
  EXPECT_GT(result.History.back().MeanQuality, 0.98);
  ExpectSameNodes(
    input, mesh, [&](long long k) { return IsVertex(mesh, k); }, "vertex");
  ExpectNodesOnTheirEntities(mesh, model);
  for (long long k = 0; k < mesh.NumberOfNodes(); ++k)
  {
    EXPECT_EQ(mesh.Points[3 * static_cast<std::size_t>(k) + 2], 0.0); // stays in the plane
  }
}

TEST(HierarchicalSmoother, TangledHexMeshOfUnitCubeIsUntangled)
{
  const AnalyticModel model = hcs_test::MakeUnitCubeModel();
  const int n = 4;
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(n);
  hcs_test::RandomizeOnEntities(mesh, model, 1.0 / n, 0.45, 0.45, 0.9, 5);
  const hcs::SmoothingMesh input = mesh;
  ASSERT_GT(CountInverted(mesh), 10);

  // Algorithm 1 as printed: every node in every sweep (the active set is tested on its own).
  hcs::SmootherOptions options;
  options.ActiveSetFraction = 0.0;
  const hcs::HierarchicalSmoother smoother(&model, options);
  const hcs::SmootherResult result = smoother.Run(mesh);
  ASSERT_TRUE(result.Message.empty()) << result.Message;
  EXPECT_TRUE(result.Converged);
  EXPECT_EQ(result.History.back().InvertedCount, 0);
  EXPECT_EQ(CountInverted(mesh), 0);
  EXPECT_GT(result.History.back().MinimumQuality, 0.95);
  EXPECT_GT(result.History.back().MeanQuality, 0.99);
  ExpectSameNodes(
    input, mesh, [&](long long k) { return IsVertex(mesh, k); }, "vertex");
  ExpectNodesOnTheirEntities(mesh, model);
  for (const hcs::SweepRecord& r : result.History)
  {
    std::cout << "sweep " << r.Sweep << " objective " << r.Objective << " delta " << r.Delta
              << " displacement " << r.MaximumDisplacement << " inverted " << r.InvertedCount
              << " min/mean quality " << r.MinimumQuality << " / " << r.MeanQuality << "\n";
  }
  // Every sweep visited every non-vertex node.
  const long long free = mesh.NumberOfNodes() - 8;
  for (std::size_t s = 1; s < result.History.size(); ++s)
  {
    EXPECT_EQ(result.History[s].NodeVisits, free);
  }
}

TEST(HierarchicalSmoother, TangledTetMeshOfUnitCubeIsUntangled)
{
  const AnalyticModel model = hcs_test::MakeUnitCubeModel();
  const int n = 3;
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(n, true);
  const hcs::SmoothingMesh structured = mesh;
  hcs_test::RandomizeOnEntities(mesh, model, 1.0 / n, 0.4, 0.4, 0.7, 3);
  ASSERT_GT(CountInverted(mesh), 5);
  const hcs::HierarchicalSmoother smoother(&model, hcs::SmootherOptions{});
  const hcs::SmootherResult result = smoother.Run(mesh);
  ASSERT_TRUE(result.Message.empty()) << result.Message;
  EXPECT_EQ(CountInverted(mesh), 0);
  EXPECT_EQ(result.History.back().InvertedCount, 0);
  ExpectNodesOnTheirEntities(mesh, model);
  // Kuhn tetrahedra are not regular, so the optimum is not known in closed form; the smoothed
  // mesh must at least be no worse than the structured one it was randomised from, at 5%.
  hcs::SmoothingMesh reference = structured;
  hcs::SmootherOptions none;
  none.MaximumSweeps = 0;
  const hcs::SmootherResult original = hcs::HierarchicalSmoother(&model, none).Run(reference);
  EXPECT_GT(result.History.back().MeanQuality, 0.95 * original.History.front().MeanQuality);
}

TEST(HierarchicalSmoother, ObjectiveNeverIncreasesForFixedDelta)
{
  const AnalyticModel model = hcs_test::MakeUnitCubeModel();
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(4);
  hcs_test::RandomizeOnEntities(mesh, model, 0.25, 0.45, 0.45, 0.9, 21);
  hcs::SmootherOptions options;
  options.Delta = 1e-3; // cells of volume 1/64 ~ 0.016: a strong regularisation
  options.MaximumSweeps = 30;
  const hcs::SmootherResult result = hcs::HierarchicalSmoother(&model, options).Run(mesh);
  // A strong fixed delta still untangles this mesh; the message is empty exactly when the run
  // both converged and untangled.
  ASSERT_GE(result.History.size(), 3u) << result.Message;
  EXPECT_TRUE(result.Untangled) << result.Message;
  EXPECT_EQ(CountInverted(mesh), 0);
  EXPECT_EQ(result.Message.empty(), result.Converged && result.Untangled) << result.Message;
  for (std::size_t s = 1; s < result.History.size(); ++s)
  {
    EXPECT_EQ(result.History[s].Delta, 1e-3);
    EXPECT_LE(result.History[s].Objective, result.History[s - 1].Objective)
      << "sweep " << s << " increased the objective";
  }
  EXPECT_LT(result.History.back().Objective, 0.1 * result.History.front().Objective);
}

TEST(HierarchicalSmoother, AutomaticDeltaShrinksOnceUntangled)
{
  const AnalyticModel model = hcs_test::MakeUnitSquareModel();
  hcs::SmoothingMesh mesh = hcs_test::MakeSquareQuadMesh(8);
  hcs_test::RandomizeOnEntities(mesh, model, 1.0 / 8, 0.4, 0.0, 0.9, 2);
  const hcs::SmootherResult result =
    hcs::HierarchicalSmoother(&model, hcs::SmootherOptions{}).Run(mesh);
  ASSERT_GE(result.History.size(), 2u);
  ASSERT_GT(result.History.front().InvertedCount, 0);
  // Tangled input: a noticeable delta; valid output: a negligible one.
  EXPECT_GT(result.History.front().Delta, 1e3 * result.History.back().Delta);
  EXPECT_EQ(result.History.back().InvertedCount, 0);
}

TEST(HierarchicalSmoother, FixedBoundaryModeLeavesBoundaryUntouched)
{
  const AnalyticModel model = hcs_test::MakeUnitCubeModel();
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(4);
  // Boundary mildly perturbed (the interior can still be untangled), interior tangled.
  hcs_test::RandomizeOnEntities(mesh, model, 0.25, 0.25, 0.25, 0.9, 8);
  const hcs::SmoothingMesh input = mesh;
  hcs::SmootherOptions options;
  options.SmoothCurves = false;
  options.SmoothSurfaces = false;
  const hcs::SmootherResult fixed = hcs::HierarchicalSmoother(&model, options).Run(mesh);
  ASSERT_TRUE(fixed.Message.empty()) << fixed.Message;
  ExpectSameNodes(
    input, mesh, [&](long long k) { return input.NodeDimension[std::size_t(k)] < 3; }, "boundary");
  bool interiorMoved = false;
  for (long long k = 0; k < mesh.NumberOfNodes(); ++k)
  {
    interiorMoved =
      interiorMoved || (input.NodeDimension[std::size_t(k)] == 3 &&
                         input.Points[3 * std::size_t(k)] != mesh.Points[3 * std::size_t(k)]);
  }
  EXPECT_TRUE(interiorMoved);
  EXPECT_EQ(CountInverted(mesh), 0);

  // Same input, hierarchical: the boundary moves too and the mesh gets better (the point of
  // the paper).
  hcs::SmoothingMesh free = input;
  const hcs::SmootherResult hierarchical =
    hcs::HierarchicalSmoother(&model, hcs::SmootherOptions{}).Run(free);
  EXPECT_GT(hierarchical.History.back().MeanQuality, fixed.History.back().MeanQuality + 0.01);
  EXPECT_GT(hierarchical.History.back().MinimumQuality, fixed.History.back().MinimumQuality);
}

TEST(HierarchicalSmoother, FrozenNodesNeverMove)
{
  const AnalyticModel model = hcs_test::MakeUnitCubeModel();
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(4);
  hcs_test::RandomizeOnEntities(mesh, model, 0.25, 0.3, 0.3, 0.3, 4);
  mesh.Frozen.assign(static_cast<std::size_t>(mesh.NumberOfNodes()), 0);
  for (std::size_t k = 0; k < mesh.Frozen.size(); k += 7)
  {
    mesh.Frozen[k] = 1;
  }
  const hcs::SmoothingMesh input = mesh;
  const hcs::SmootherResult result =
    hcs::HierarchicalSmoother(&model, hcs::SmootherOptions{}).Run(mesh);
  ASSERT_TRUE(result.Message.empty()) << result.Message;
  ExpectSameNodes(
    input, mesh, [&](long long k) { return input.Frozen[std::size_t(k)] != 0; }, "frozen");
  EXPECT_LT(result.History.back().Objective, result.History.front().Objective);
}

TEST(HierarchicalSmoother, ProgressIsReportedOftenAndCanAbort)
{
  const AnalyticModel model = hcs_test::MakeUnitCubeModel();
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(6);
  hcs_test::RandomizeOnEntities(mesh, model, 1.0 / 6, 0.45, 0.45, 0.9, 9);
  const hcs::SmoothingMesh input = mesh;

  // A full run: progress at least once per 1000 visits, fractions in [0, 1], ending at 1.
  {
    hcs::SmoothingMesh copy = input;
    long long calls = 0;
    double last = -1.0;
    bool monotone = true;
    const hcs::SmootherResult result =
      hcs::HierarchicalSmoother(&model, hcs::SmootherOptions{})
        .Run(copy,
          [&](double fraction)
          {
            ++calls;
            monotone = monotone && fraction >= last && fraction >= 0.0 && fraction <= 1.0;
            last = fraction;
            return true;
          });
    long long visits = 0;
    for (const auto& record : result.History)
    {
      visits += record.NodeVisits;
    }
    EXPECT_GE(calls, visits / 1000);
    EXPECT_TRUE(monotone);
    EXPECT_EQ(last, 1.0);
  }

  // Abort at the second call (the first in sweep 1): no sweep completes, nodes are each either
  // moved or untouched and every boundary node is still on its entity.
  int calls = 0;
  const hcs::SmootherResult aborted = hcs::HierarchicalSmoother(&model, hcs::SmootherOptions{})
                                        .Run(mesh, [&](double) { return ++calls < 2; });
  EXPECT_TRUE(aborted.Aborted);
  EXPECT_FALSE(aborted.Converged);
  EXPECT_FALSE(aborted.Message.empty());
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(aborted.History.size(), 1u);
  ExpectNodesOnTheirEntities(mesh, model);
  ExpectSameNodes(
    input, mesh, [&](long long k) { return IsVertex(mesh, k); }, "vertex");
  EXPECT_NE(std::memcmp(input.Points.data(), mesh.Points.data(), input.Points.size() * 8), 0);
}

TEST(HierarchicalSmoother, PlanarMeshWithoutGeometryMovesInItsPlane)
{
  // Fixed boundary, no geometry: interior nodes of a 2D mesh move in the plane. The mesh is
  // mirrored (clockwise cells): the frame must take the cells' orientation as positive.
  hcs::SmoothingMesh mesh = hcs_test::MakeSquareQuadMesh(6);
  for (long long c = 0; c < mesh.NumberOfCells(); ++c)
  {
    long long* q = mesh.CellConnectivity.data() + 4 * c;
    std::swap(q[1], q[3]);
  }
  const AnalyticModel model = hcs_test::MakeUnitSquareModel();
  hcs_test::RandomizeOnEntities(mesh, model, 1.0 / 6, 0.0, 0.0, 0.8, 17);
  const hcs::SmoothingMesh input = mesh;
  long long positive = 0;
  for (long long c = 0; c < mesh.NumberOfCells(); ++c)
  {
    positive += MinimumCornerMeasure(mesh, c) > 0.0 ? 1 : 0;
  }
  ASSERT_LT(positive, mesh.NumberOfCells()); // some cells are tangled (here: positive)

  hcs::SmootherOptions options;
  options.SmoothCurves = false;
  options.SmoothSurfaces = false;
  const hcs::SmootherResult result = hcs::HierarchicalSmoother(nullptr, options).Run(mesh);
  ASSERT_TRUE(result.Message.empty()) << result.Message;
  EXPECT_EQ(result.History.back().InvertedCount, 0);
  for (long long c = 0; c < mesh.NumberOfCells(); ++c)
  {
    EXPECT_LT(MinimumCornerMeasure(mesh, c), 0.0) << "cell " << c; // all clockwise again
  }
  ExpectSameNodes(
    input, mesh, [&](long long k) { return input.NodeDimension[std::size_t(k)] < 2; }, "boundary");
}

TEST(HierarchicalSmoother, InvalidInputsAreReportedWithoutTouchingTheMesh)
{
  const AnalyticModel model = hcs_test::MakeUnitSquareModel();
  hcs::SmoothingMesh mesh = hcs_test::MakeSquareQuadMesh(3);
  const hcs::SmoothingMesh input = mesh;
  // Curve nodes to smooth but no geometry.
  hcs::SmootherResult result = hcs::HierarchicalSmoother(nullptr, hcs::SmootherOptions{}).Run(mesh);
  EXPECT_FALSE(result.Message.empty());
  EXPECT_FALSE(result.Converged);
  EXPECT_EQ(mesh.Points, input.Points);
  // A tag the geometry does not have.
  mesh.NodeTag[1] = 99;
  result = hcs::HierarchicalSmoother(&model, hcs::SmootherOptions{}).Run(mesh);
  EXPECT_NE(result.Message.find("99"), std::string::npos) << result.Message;
  EXPECT_EQ(mesh.Points, input.Points);
  // A curve node whose parameter lies outside its edge's range: no step could start there, so
  // it must be an error, not a node left frozen without a word.
  mesh = input;
  long long curveNode = -1;
  for (long long k = 0; k < mesh.NumberOfNodes() && curveNode < 0; ++k)
  {
    curveNode = mesh.NodeDimension[static_cast<std::size_t>(k)] == 1 ? k : -1;
  }
  ASSERT_GE(curveNode, 0);
  mesh.NodeParameters[2 * static_cast<std::size_t>(curveNode)] = 1.5;
  const hcs::SmoothingMesh outOfRange = mesh;
  result = hcs::HierarchicalSmoother(&model, hcs::SmootherOptions{}).Run(mesh);
  EXPECT_NE(result.Message.find("outside the range"), std::string::npos) << result.Message;
  EXPECT_NE(result.Message.find("node " + std::to_string(curveNode)), std::string::npos)
    << result.Message;
  EXPECT_TRUE(result.History.empty());
  EXPECT_EQ(mesh.Points, outOfRange.Points);
  // The message gives every digit and the range: a parameter just past an end must not print as
  // the end itself.
  const int curveTag = mesh.NodeTag[static_cast<std::size_t>(curveNode)];
  const hcs::ParameterRange edge = model.CurveRange(curveTag);
  mesh = input;
  mesh.NodeParameters[2 * static_cast<std::size_t>(curveNode)] =
    edge.Min - 1e-5 * (edge.Max - edge.Min);
  result = hcs::HierarchicalSmoother(&model, hcs::SmootherOptions{}).Run(mesh);
  std::ostringstream range;
  range.precision(17);
  range << "[" << edge.Min << ", " << edge.Max << "]";
  EXPECT_NE(result.Message.find(range.str()), std::string::npos) << result.Message;
  // Past an end by round-off only (a file written with 16 digits): in range, the node smooths.
  for (const double end : { edge.Min, edge.Max })
  {
    mesh = input;
    const double t = end == edge.Min ? std::nextafter(std::nextafter(end, -1e300), -1e300)
                                     : std::nextafter(std::nextafter(end, 1e300), 1e300);
    mesh.NodeParameters[2 * static_cast<std::size_t>(curveNode)] = t;
    model.CurveD2(curveTag, t, mesh.Points.data() + 3 * curveNode, nullptr, nullptr);
    result = hcs::HierarchicalSmoother(&model, hcs::SmootherOptions{}).Run(mesh);
    EXPECT_EQ(result.Message.find("outside the range"), std::string::npos) << result.Message;
    EXPECT_FALSE(result.History.empty());
  }
  // Broken connectivity.
  mesh = input;
  mesh.CellConnectivity[5] = 1000;
  result = hcs::HierarchicalSmoother(&model, hcs::SmootherOptions{}).Run(mesh);
  EXPECT_FALSE(result.Message.empty());
  // A volume cell in a 2D mesh.
  mesh = input;
  mesh.CellTypes[0] = hcs::ElementType::Tetrahedron;
  result = hcs::HierarchicalSmoother(&model, hcs::SmootherOptions{}).Run(mesh);
  EXPECT_FALSE(result.Message.empty());
}

// The unit cube meshed with tetrahedra graded geometrically towards the origin: edge lengths
// from about 4e-4 to 0.5 in every direction (cell volumes over ten orders of magnitude), every
// node kept on its entity. Valid, but far from ideal.
hcs::SmoothingMesh MakeGradedCubeMesh(int n, double ratio)
{
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(n, true);
  auto grade = [ratio](double t) { return (std::pow(ratio, t) - 1.0) / (ratio - 1.0); };
  for (long long k = 0; k < mesh.NumberOfNodes(); ++k)
  {
    const auto i = static_cast<std::size_t>(k);
    for (int a = 0; a < 3; ++a)
    {
      mesh.Points[3 * i + a] = grade(mesh.Points[3 * i + a]);
    }
    // The unit cube's curves and faces are parameterized by the coordinates themselves.
    const int parameters = mesh.NodeDimension[i] == 1 ? 1 : mesh.NodeDimension[i] == 2 ? 2 : 0;
    for (int a = 0; a < parameters; ++a)
    {
      mesh.NodeParameters[2 * i + a] = grade(mesh.NodeParameters[2 * i + a]);
    }
  }
  return mesh;
}

// A valid input must come back valid and no worse: no inverted cell and a minimum quality at
// least the input's after every sweep.
void ExpectValidAndNoWorse(const hcs::SmootherResult& result, const hcs::SmoothingMesh& mesh)
{
  ASSERT_GE(result.History.size(), 2u) << result.Message;
  EXPECT_EQ(result.InitialInverted, 0);
  EXPECT_EQ(CountInverted(mesh), 0);
  EXPECT_TRUE(result.Untangled) << result.Message;
  for (const hcs::SweepRecord& sweep : result.History)
  {
    EXPECT_EQ(sweep.InvertedCount, 0) << "sweep " << sweep.Sweep;
    EXPECT_GE(sweep.MinimumQuality, result.History.front().MinimumQuality)
      << "sweep " << sweep.Sweep;
  }
}

TEST(HierarchicalSmoother, ValidGradedMeshStaysValidAndNoWorse)
{
  // The automatic delta must measure each cell against its own size: measured against the mean
  // cell, the tiny cells near the origin look tangled, delta exceeds their determinant and their
  // barrier is gone. The regularization alone (guard off) must keep them valid.
  const AnalyticModel model = hcs_test::MakeUnitCubeModel();
  for (const bool guard : { false, true })
  {
    hcs::SmoothingMesh mesh = MakeGradedCubeMesh(8, 1e4);
    ExpectNodesOnTheirEntities(mesh, model);
    ASSERT_EQ(CountInverted(mesh), 0);
    hcs::SmootherOptions options;
    options.MaximumSweeps = 40;
    options.GuaranteeValidity = guard;
    const hcs::SmootherResult result = hcs::HierarchicalSmoother(&model, options).Run(mesh);
    SCOPED_TRACE(guard ? "guarded" : "unguarded");
    ExpectValidAndNoWorse(result, mesh);
    EXPECT_GT(result.History.back().MeanQuality, result.History.front().MeanQuality);
    ExpectNodesOnTheirEntities(mesh, model);
  }
}

TEST(HierarchicalSmoother, GuardKeepsAValidMeshValidWithoutABarrier)
{
  // A fixed delta far above the tiny cells' determinants removes their barrier: the objective
  // alone then folds cells (checked, so the case stays hard). The validity guard must not let it.
  const AnalyticModel model = hcs_test::MakeUnitCubeModel();
  hcs::SmootherOptions options;
  options.MaximumSweeps = 30;
  options.Delta = 1e-4;
  options.GuaranteeValidity = false;
  hcs::SmoothingMesh unguarded = MakeGradedCubeMesh(8, 1e4);
  const hcs::SmootherResult plain = hcs::HierarchicalSmoother(&model, options).Run(unguarded);
  EXPECT_GT(CountInverted(unguarded), 0) << "the unguarded run no longer folds cells";
  EXPECT_FALSE(plain.Untangled);
  options.GuaranteeValidity = true;
  hcs::SmoothingMesh mesh = MakeGradedCubeMesh(8, 1e4);
  const hcs::SmootherResult result = hcs::HierarchicalSmoother(&model, options).Run(mesh);
  ExpectValidAndNoWorse(result, mesh);
  long long rejected = 0;
  for (const hcs::SweepRecord& sweep : result.History)
  {
    rejected += sweep.RejectedSteps;
  }
  EXPECT_GT(rejected, 0);
}

TEST(HierarchicalSmoother, ConvergedButStillInvertedIsNotASuccess)
{
  // delta = 0: the objective is infinite on inverted cells, so nothing can untangle them and the
  // nodes stop moving: converged, but not untangled, and the message must say so.
  const AnalyticModel model = hcs_test::MakeUnitSquareModel();
  hcs::SmoothingMesh mesh = hcs_test::MakeSquareQuadMesh(6);
  hcs_test::RandomizeOnEntities(mesh, model, 1.0 / 6, 0.4, 0.0, 0.9, 5);
  const long long tangled = CountInverted(mesh);
  ASSERT_GT(tangled, 0);
  hcs::SmootherOptions options;
  options.Delta = 0.0;
  const hcs::SmootherResult result = hcs::HierarchicalSmoother(&model, options).Run(mesh);
  ASSERT_GE(result.History.size(), 2u) << result.Message;
  EXPECT_EQ(result.InitialInverted, tangled);
  EXPECT_EQ(result.FinalInverted, CountInverted(mesh));
  EXPECT_GT(result.FinalInverted, 0);
  EXPECT_LE(result.FinalInverted, result.InitialInverted);
  EXPECT_FALSE(result.Untangled);
  EXPECT_NE(result.Message.find("inverted"), std::string::npos) << result.Message;
  // The automatic delta untangles the same input: Untangled follows the mesh, not the options.
  hcs::SmoothingMesh again = hcs_test::MakeSquareQuadMesh(6);
  hcs_test::RandomizeOnEntities(again, model, 1.0 / 6, 0.4, 0.0, 0.9, 5);
  const hcs::SmootherResult automatic =
    hcs::HierarchicalSmoother(&model, hcs::SmootherOptions{}).Run(again);
  EXPECT_TRUE(automatic.Untangled) << automatic.Message;
  EXPECT_EQ(CountInverted(again), 0);
  EXPECT_EQ(automatic.FinalInverted, 0);
}

TEST(HierarchicalSmoother, ValidMeshIsAlreadyConverged)
{
  // The structured cube is optimal: one sweep, no visible motion, quality 1.
  const AnalyticModel model = hcs_test::MakeUnitCubeModel();
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(3);
  const hcs::SmoothingMesh input = mesh;
  const hcs::SmootherResult result =
    hcs::HierarchicalSmoother(&model, hcs::SmootherOptions{}).Run(mesh);
  EXPECT_TRUE(result.Converged);
  EXPECT_EQ(result.History.size(), 2u);
  EXPECT_NEAR(result.History.back().MinimumQuality, 1.0, 1e-9);
  for (std::size_t k = 0; k < mesh.Points.size(); ++k)
  {
    EXPECT_NEAR(mesh.Points[k], input.Points[k], 1e-6);
  }
}

} // namespace
