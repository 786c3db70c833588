// The hierarchical smoother on Lagrange meshes:
// - the local objective of a Lagrange cell, evaluated from its stored S at the quadrature
//   points (hcsCellJacobianCache.h), equals the direct evaluation from gathered coordinates,
//   also after other nodes moved (rank-one updates) and after many moves (recomputation);
// - elevated meshes of the cube and of the hollow cylinder, randomised on their entities
//   until tangled, lose at least three quarters of their inverted cells (by the Bezier
//   certificate; untangling is not guaranteed for high order, theory-high-order.md section 6),
//   with every curve and surface node on its entity (closed forms), the nodes along each
//   element edge on a curve kept in order, CAD vertices fixed, the same result for 1 and 2
//   threads;
// - distorted but valid elevated meshes stay valid and improve their minimum and mean;
// - at order 4, where the step guard certifies trials from stored Jacobians with a small
//   subdivision budget (hcsCellCertificateCache.h, hcsStepGuard.cxx): a valid distorted mesh
//   stays valid (checked from scratch with the full certificate after every sweep) with its
//   minimum never below the input's, a tangled one never gains an inverted cell, and the
//   results do not depend on the thread count.
#include "hcsHighOrderTestModels.h"

#include "hcsDegreeElevation.h"
#include "hcsDistortion.h"
#include "hcsHierarchicalSmoother.h"
#include "hcsLagrangeTopology.h"
#include "hcsLocalObjective.h"
#include "hcsMeshQuality.h"
#include "hcsReferenceElement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace
{
using hcs::ElementType;
using hcs_test::AnalyticModel;
using hcs_test::Vec3;
using namespace hcs_highorder_test;

hcs::SmoothingMesh Elevated(const hcs::SmoothingMesh& linear, const AnalyticModel& model, int p)
{
  hcs::DegreeElevationOptions options;
  options.Order = p;
  hcs::DegreeElevationResult result = hcs::ElevateDegree(linear, model, options);
  EXPECT_TRUE(result.Message.empty()) << result.Message;
  return result.Mesh;
}

// f_v of node n at x from gathered coordinates and ElementObjective: the reference.
double DirectValue(const hcs::SmoothingMesh& mesh,
  const hcs::SmoothingTopology& topology,
  long long n,
  const double* x,
  double delta,
  double exponent,
  double* gradient,
  double* hessian)
{
  double value = 0.0;
  for (int k = 0; k < 3; ++k)
    gradient[k] = 0.0;
  for (int k = 0; k < 9; ++k)
    hessian[k] = 0.0;
  for (long long k = topology.NodeCellOffsets[n]; k < topology.NodeCellOffsets[n + 1]; ++k)
  {
    const long long c = topology.NodeCells[k];
    const int a = topology.NodeLocalIndex[k];
    std::vector<double> X;
    for (long long i = mesh.CellOffsets[c]; i < mesh.CellOffsets[c + 1]; ++i)
    {
      const double* p =
        i - mesh.CellOffsets[c] == a ? x : mesh.Points.data() + 3 * mesh.CellConnectivity[i];
      X.insert(X.end(), p, p + 3);
    }
    double g[3], H[9];
    value += hcs::ElementObjectiveNodeDerivatives(
      *topology.CellReference[c], X.data(), a, delta, g, H, exponent);
    for (int m = 0; m < 3; ++m)
      gradient[m] += g[m];
    for (int m = 0; m < 9; ++m)
      hessian[m] += H[m];
  }
  return value;
}

TEST(HierarchicalSmootherLagrange, StoredJacobiansGiveTheDirectObjective)
{
  const AnalyticModel model = CubeModel();
  std::mt19937 rng(3);
  for (const bool tetrahedra : { false, true })
  {
    for (int p = 2; p <= 4; ++p)
    {
      SCOPED_TRACE(
        std::string(tetrahedra ? "tetrahedra" : "hexahedra") + " order " + std::to_string(p));
      hcs::SmoothingMesh mesh = Elevated(hcs_test::MakeCubeMesh(2, tetrahedra), model, p);
      const hcs::SmoothingTopology topology = hcs::SmoothingTopology::Build(mesh);
      const hcs::LocalObjective objective(mesh, topology, mesh.Points.data(), nullptr);
      std::uniform_real_distribution<double> noise(-0.02, 0.02);
      std::uniform_int_distribution<long long> pick(0, mesh.NumberOfNodes() - 1);
      for (int round = 0; round < 200; ++round)
      {
        // Move some node (the stored S must follow), then compare at a trial position.
        const long long moved = pick(rng);
        for (int k = 0; k < 3; ++k)
          mesh.Points[3 * moved + k] += noise(rng);
        const long long n = pick(rng);
        double x[3];
        for (int k = 0; k < 3; ++k)
          x[k] = mesh.Points[3 * n + k] + noise(rng);
        const double delta = round % 2 ? 1e-3 : 0.0;
        // The paper's objective, and the exponent option every fourth round.
        const double exponent = round % 4 >= 2 ? 4.0 : 2.0;
        double g[3], H[9], gd[3], Hd[9];
        auto withDelta = objective;
        withDelta.SetDelta(delta);
        withDelta.SetExponent(exponent);
        const double value = withDelta.Derivatives(n, x, g, H);
        const double direct = DirectValue(mesh, topology, n, x, delta, exponent, gd, Hd);
        if (!std::isfinite(direct))
        {
          ASSERT_FALSE(std::isfinite(value)); // delta = 0 at an inverted point
          continue;
        }
        ASSERT_NEAR(value, direct, 1e-11 * (1.0 + std::abs(direct))) << "round " << round;
        ASSERT_NEAR(withDelta.Value(n, x), direct, 1e-11 * (1.0 + std::abs(direct)));
        for (int k = 0; k < 3; ++k)
          ASSERT_NEAR(g[k], gd[k], 1e-9 * (1.0 + std::abs(gd[k])));
        for (int k = 0; k < 9; ++k)
          ASSERT_NEAR(H[k], Hd[k], 1e-8 * (1.0 + std::abs(Hd[k])));
      }
    }
  }
}

hcs::MeshView View(const hcs::SmoothingMesh& mesh)
{
  hcs::MeshView view;
  view.Types = mesh.CellTypes.data();
  view.Offsets = mesh.CellOffsets.data();
  view.Connectivity = mesh.CellConnectivity.data();
  view.NumberOfCells = mesh.NumberOfCells();
  view.Points = mesh.Points.data();
  view.NumberOfPoints = mesh.NumberOfNodes();
  return view;
}

// Largest |x - entity(parameters)| over the curve and surface nodes (closed forms of the model).
double LargestClassificationError(const AnalyticModel& model, const hcs::SmoothingMesh& mesh)
{
  double largest = 0.0;
  for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
  {
    const double* x = mesh.Points.data() + 3 * n;
    const double* q = mesh.NodeParameters.data() + 2 * n;
    Vec3 p;
    if (mesh.NodeDimension[n] == 1)
      p = model.CurvePoint(mesh.NodeTag[n], q[0]);
    else if (mesh.NodeDimension[n] == 2)
      p = model.SurfacePoint(mesh.NodeTag[n], q[0], q[1]);
    else
      continue;
    largest = std::max(largest, std::hypot(x[0] - p[0], x[1] - p[1], x[2] - p[2]));
  }
  return largest;
}

// Nodes of every cell edge on a curve, in their order along the edge, must have monotone
// parameters (a node that jumped past its neighbour folds the edge). Counts the edges that
// do not (periodic parameters unwrapped against the first node).
long long CountFoldedCurveEdges(const hcs::SmoothingMesh& mesh, double period)
{
  long long folded = 0;
  for (long long c = 0; c < mesh.NumberOfCells(); ++c)
  {
    const long long* nodes = mesh.CellConnectivity.data() + mesh.CellOffsets[c];
    const hcs::LagrangeTopology& shape = hcs::LagrangeTopology::Get(mesh.CellTypes[c],
      hcs::CellOrder(mesh.CellTypes[c], mesh.CellOffsets[c + 1] - mesh.CellOffsets[c]));
    for (int e = 0; e < shape.NumberOfEdges(); ++e)
    {
      const std::vector<int>& chain = shape.EdgeChain(e);
      int tag = -1;
      bool onCurve = true;
      for (std::size_t i = 1; i + 1 < chain.size(); ++i)
      {
        const long long n = nodes[chain[i]];
        onCurve = onCurve && mesh.NodeDimension[n] == 1 && (tag < 0 || tag == mesh.NodeTag[n]);
        tag = mesh.NodeTag[n];
      }
      if (!onCurve || chain.size() < 4)
        continue;
      // Interior nodes of the chain only (the ends may be CAD vertices at either range end).
      double previous = mesh.NodeParameters[2 * nodes[chain[1]]];
      int sign = 0;
      for (std::size_t i = 2; i + 1 < chain.size(); ++i)
      {
        double t = mesh.NodeParameters[2 * nodes[chain[i]]];
        if (period > 0.0)
          t += period * std::round((previous - t) / period);
        const int s = t > previous ? 1 : -1;
        if (sign != 0 && s != sign)
        {
          ++folded;
          break;
        }
        sign = s;
        previous = t;
      }
    }
  }
  return folded;
}

// Moves the nodes of an elevated cube mesh on their entities: curve nodes in t, face nodes in
// (u, v), interior nodes in xyz, by up to `amplitude` node spacings.
void RandomizeCube(hcs::SmoothingMesh& mesh,
  const AnalyticModel& model,
  double spacing,
  double amplitude,
  unsigned seed)
{
  hcs_test::RandomizeOnEntities(mesh, model, spacing, amplitude, amplitude, amplitude, seed);
}

// The same on the hollow cylinder: circles and cylinder angles wrap across their seam.
void RandomizeCylinder(hcs::SmoothingMesh& mesh,
  const AnalyticModel& model,
  double dt,
  double dz,
  double amplitude,
  unsigned seed)
{
  std::mt19937 random(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto wrap = [](double t) { return t < 0 ? t + 2 * M_PI : (t >= 2 * M_PI ? t - 2 * M_PI : t); };
  auto clamp = [](double x, double lo, double hi) { return std::min(hi, std::max(lo, x)); };
  for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
  {
    double* p = mesh.Points.data() + 3 * n;
    double* q = mesh.NodeParameters.data() + 2 * n;
    const int tag = mesh.NodeTag[n];
    Vec3 x{ p[0], p[1], p[2] };
    if (mesh.NodeDimension[n] == 1)
    {
      q[0] = tag <= 4 ? wrap(q[0] + amplitude * dt * unit(random))
                      : clamp(q[0] + amplitude * dz * unit(random), 0.02, 0.98);
      x = model.CurvePoint(tag, q[0]);
    }
    else if (mesh.NodeDimension[n] == 2 && tag <= 2)
    {
      q[0] = wrap(q[0] + amplitude * dt * unit(random));
      q[1] = clamp(q[1] + amplitude * dz * unit(random), 0.02, 0.98);
      x = model.SurfacePoint(tag, q[0], q[1]);
    }
    else if (mesh.NodeDimension[n] == 2)
    {
      const double r =
        clamp(std::hypot(q[0], q[1]) + amplitude * dz * unit(random), Inner + 0.02, Outer - 0.02);
      const double t = std::atan2(q[1], q[0]) + amplitude * dt * unit(random);
      q[0] = r * std::cos(t);
      q[1] = r * std::sin(t);
      x = model.SurfacePoint(tag, q[0], q[1]);
    }
    else if (mesh.NodeDimension[n] == 3)
    {
      for (int k = 0; k < 3; ++k)
        x[k] += amplitude * dz * unit(random);
    }
    std::copy(x.begin(), x.end(), p);
  }
}

// Smooths `mesh` with `threads` threads; checks the result and returns it.
hcs::SmoothingMesh SmoothAndCheck(const hcs::SmoothingMesh& tangled,
  const AnalyticModel& model,
  int threads,
  double period,
  bool tangledInput = true)
{
  hcs::SmoothingMesh mesh = tangled;
  hcs::SmootherOptions options;
  options.Threads = threads;
  options.MaximumSweeps = 100;
  const hcs::HierarchicalSmoother smoother(&model, options);
  const hcs::SmootherResult result = smoother.Run(mesh);
  EXPECT_TRUE(result.Message.empty() || result.Converged) << result.Message;
  const hcs::MeshQuality before = hcs::EvaluateMeshQuality(View(tangled));
  const hcs::MeshQuality after = hcs::EvaluateMeshQuality(View(mesh));
  std::printf("  %s: inverted %lld -> %lld, min %.3f -> %.3f, mean %.3f -> %.3f, %zu sweeps\n",
    threads == 1 ? "1 thread " : "2 threads",
    before.Overall.Inverted,
    after.Overall.Inverted,
    before.Overall.Minimum,
    after.Overall.Minimum,
    before.Overall.Mean,
    after.Overall.Mean,
    result.History.size() - 1);
  if (tangledInput)
  {
    // Tangled input: every cell ends proved valid. Without the fold's witness 2 to 9 cells
    // stayed (a fold between the objective's samples that the certificate finds); with it but
    // without the untangling penalty after a stall, the order-3 hexahedral cube kept 1
    // (theory-high-order.md, section 6).
    EXPECT_GT(before.Overall.Inverted, 0) << "the randomised mesh must be tangled";
    EXPECT_EQ(after.Overall.Inverted, 0);
  }
  else
  {
    // A valid, distorted input stays valid and gets better everywhere.
    EXPECT_EQ(before.Overall.Inverted, 0);
    EXPECT_EQ(after.Overall.Inverted, 0);
    EXPECT_GT(after.Overall.Minimum, before.Overall.Minimum);
  }
  EXPECT_GT(after.Overall.Mean, before.Overall.Mean);
  EXPECT_LT(LargestClassificationError(model, mesh), 1e-12 * model.ModelSize());
  EXPECT_EQ(CountFoldedCurveEdges(mesh, period), 0);
  long long movedVertices = 0;
  for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
  {
    for (int k = 0; k < 3 && mesh.NodeDimension[n] == 0; ++k)
    {
      movedVertices += mesh.Points[3 * n + k] != tangled.Points[3 * n + k] ? 1 : 0;
    }
  }
  EXPECT_EQ(movedVertices, 0);
  return mesh;
}

TEST(HierarchicalSmootherLagrange, TangledElevatedCubeIsUntangledOnItsEntities)
{
  const AnalyticModel model = CubeModel();
  for (const bool tetrahedra : { false, true })
  {
    for (int p = 2; p <= 3; ++p)
    {
      SCOPED_TRACE(
        std::string(tetrahedra ? "tetrahedra" : "hexahedra") + " order " + std::to_string(p));
      const int n = 3;
      hcs::SmoothingMesh mesh = Elevated(hcs_test::MakeCubeMesh(n, tetrahedra), model, p);
      RandomizeCube(mesh, model, 1.0 / (n * p), 0.5, 11u + static_cast<unsigned>(p));
      std::printf("cube %s p = %d:\n", tetrahedra ? "tetrahedra" : "hexahedra", p);
      const hcs::SmoothingMesh one = SmoothAndCheck(mesh, model, 1, 0.0);
      const hcs::SmoothingMesh two = SmoothAndCheck(mesh, model, 2, 0.0);
      EXPECT_TRUE(one.Points == two.Points) << "the result depends on the thread count";
    }
  }
}

TEST(HierarchicalSmootherLagrange, TangledElevatedHollowCylinderIsUntangledAcrossItsSeams)
{
  const AnalyticModel model = HollowCylinderModel();
  for (int p = 2; p <= 3; ++p)
  {
    SCOPED_TRACE("order " + std::to_string(p));
    const int NR = 2, NT = 12, NZ = 2;
    hcs::SmoothingMesh mesh = Elevated(HollowCylinderMesh(NR, NT, NZ), model, p);
    RandomizeCylinder(mesh, model, 2 * M_PI / (NT * p), 1.0 / (NZ * p), 0.5, 5u);
    std::printf("hollow cylinder p = %d:\n", p);
    SmoothAndCheck(mesh, model, 1, 2 * M_PI);
  }
}

TEST(HierarchicalSmootherLagrange, DistortedValidElevatedMeshesStayValidAndImprove)
{
  const AnalyticModel cube = CubeModel();
  for (int p = 2; p <= 3; ++p)
  {
    SCOPED_TRACE("order " + std::to_string(p));
    const int n = 3;
    hcs::SmoothingMesh mesh = Elevated(hcs_test::MakeCubeMesh(n, false), cube, p);
    RandomizeCube(mesh, cube, 1.0 / (n * p), 0.12, 7u);
    std::printf("distorted cube hexahedra p = %d:\n", p);
    SmoothAndCheck(mesh, cube, 2, 0.0, false);
  }
  const AnalyticModel cylinder = HollowCylinderModel();
  hcs::SmoothingMesh mesh = Elevated(HollowCylinderMesh(2, 12, 2), cylinder, 2);
  RandomizeCylinder(mesh, cylinder, 2 * M_PI / 24, 1.0 / 4, 0.12, 9u);
  std::printf("distorted hollow cylinder p = 2:\n");
  SmoothAndCheck(mesh, cylinder, 2, 2 * M_PI, false);
}

// Smooths sweep by sweep (one sweep per run, the output of one the input of the next) and
// checks the guard's promise from scratch after each: the number of cells not proved valid
// never grows, and a valid mesh keeps its minimum.
std::vector<hcs::MeshQuality> SweepBySweep(hcs::SmoothingMesh& mesh,
  const AnalyticModel& model,
  int threads,
  int sweeps)
{
  std::vector<hcs::MeshQuality> qualities{ hcs::EvaluateMeshQuality(View(mesh)) };
  hcs::SmootherOptions options;
  options.Threads = threads;
  options.MaximumSweeps = 1;
  const hcs::HierarchicalSmoother smoother(&model, options);
  for (int sweep = 0; sweep < sweeps; ++sweep)
  {
    smoother.Run(mesh);
    qualities.push_back(hcs::EvaluateMeshQuality(View(mesh)));
    const hcs::MeshQuality& before = qualities[qualities.size() - 2];
    const hcs::MeshQuality& after = qualities.back();
    EXPECT_LE(after.Overall.Inverted, before.Overall.Inverted) << "sweep " << sweep;
    if (before.Overall.Inverted == 0)
    {
      EXPECT_GE(after.Overall.Minimum, before.Overall.Minimum) << "sweep " << sweep;
    }
  }
  return qualities;
}

TEST(HierarchicalSmootherLagrange, OrderFourGuardKeepsItsPromiseWithStoredCertificates)
{
  const AnalyticModel cube = CubeModel();
  const int n = 2, p = 4;
  for (const double amplitude : { 0.05, 0.12 })
  {
    SCOPED_TRACE("amplitude " + std::to_string(amplitude));
    hcs::SmoothingMesh input = Elevated(hcs_test::MakeCubeMesh(n, false), cube, p);
    RandomizeCube(input, cube, 1.0 / (n * p), amplitude, 17u);
    hcs::SmoothingMesh one = input, two = input;
    const std::vector<hcs::MeshQuality> q = SweepBySweep(one, cube, 1, 3);
    SweepBySweep(two, cube, 2, 3);
    std::printf("cube hexahedra p = 4, amplitude %.2f: inverted %lld -> %lld, min %.3f -> %.3f, "
                "mean %.3f -> %.3f\n",
      amplitude,
      q.front().Overall.Inverted,
      q.back().Overall.Inverted,
      q.front().Overall.Minimum,
      q.back().Overall.Minimum,
      q.front().Overall.Mean,
      q.back().Overall.Mean);
    if (amplitude < 0.1)
    {
      EXPECT_EQ(q.front().Overall.Inverted, 0) << "the distorted mesh must be valid";
      EXPECT_GT(q.back().Overall.Mean, q.front().Overall.Mean);
    }
    else
    {
      EXPECT_GT(q.front().Overall.Inverted, 0) << "the randomised mesh must be tangled";
      EXPECT_LT(q.back().Overall.Inverted, q.front().Overall.Inverted);
    }
    EXPECT_TRUE(one.Points == two.Points) << "the result depends on the thread count";
  }
}

} // namespace
