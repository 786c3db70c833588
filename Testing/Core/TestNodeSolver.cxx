// Per-node solvers: chain-rule derivatives in t and (u,v) against central finite differences,
// and convergence to optima known by symmetry (curve node on a circle, surface node on a
// cylinder across the periodic seam, surface node on a sphere across its pole, interior nodes),
// trimming, and the never-increasing objective.
#include "TestHierarchicalSmootherGeometry.h"

#include "hcsLocalObjective.h"
#include "hcsNodeSolver.h"
#include "hcsPlanarFrame.h"
#include "hcsSmoothingMesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

namespace
{

using hcs_test::AnalyticModel;
using hcs_test::Vec3;

// A small mesh around one node with everything a solver needs. Held by unique_ptr because the
// objective points into the mesh, topology and frame.
struct LocalProblem
{
  hcs::SmoothingMesh Mesh;
  hcs::SmoothingTopology Topology;
  hcs::PlanarFrame Frame;
  std::vector<double> PlaneCoordinates;
  std::unique_ptr<hcs::LocalObjective> Objective;

  long long AddNode(const Vec3& p, int dimension, int tag, double a = 0.0, double b = 0.0)
  {
    Mesh.Points.insert(Mesh.Points.end(), p.begin(), p.end());
    Mesh.NodeDimension.push_back(dimension);
    Mesh.NodeTag.push_back(tag);
    Mesh.NodeParameters.insert(Mesh.NodeParameters.end(), { a, b });
    return Mesh.NumberOfNodes() - 1;
  }
  const double* Point(long long n) const { return Mesh.Points.data() + 3 * n; }
  double Volume(const std::vector<long long>& t) const
  {
    const double* p0 = Point(t[0]);
    double e[3][3];
    for (int j = 0; j < 3; ++j)
    {
      for (int k = 0; k < 3; ++k)
      {
        e[j][k] = Point(t[static_cast<std::size_t>(j) + 1])[k] - p0[k];
      }
    }
    return e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
           e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
           e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
  }
  void AddCell(hcs::ElementType type, std::vector<long long> nodes)
  {
    if (Mesh.CellOffsets.empty())
    {
      Mesh.CellOffsets.push_back(0);
    }
    if (type == hcs::ElementType::Tetrahedron && Volume(nodes) < 0.0)
    {
      std::swap(nodes[1], nodes[2]); // positive orientation at the construction position
    }
    Mesh.CellConnectivity.insert(Mesh.CellConnectivity.end(), nodes.begin(), nodes.end());
    Mesh.CellOffsets.push_back(static_cast<long long>(Mesh.CellConnectivity.size()));
    Mesh.CellTypes.push_back(type);
  }
  // Call after the last cell (and after every change of another node's position).
  void Finish(double delta, const Vec3& normal = { 0, 0, 1 })
  {
    ASSERT_EQ(hcs::ValidateSmoothingMesh(Mesh), "");
    Topology = hcs::SmoothingTopology::Build(Mesh);
    const double* coordinates = Mesh.Points.data();
    if (Mesh.Dimension == 2)
    {
      Frame = hcs::PlanarFrame::FromNormal(Eigen::Vector3d(normal[0], normal[1], normal[2]));
      PlaneCoordinates.resize(2 * static_cast<std::size_t>(Mesh.NumberOfNodes()));
      for (long long n = 0; n < Mesh.NumberOfNodes(); ++n)
      {
        Frame.Project(Point(n), PlaneCoordinates.data() + 2 * n);
      }
      coordinates = PlaneCoordinates.data();
    }
    Objective = std::make_unique<hcs::LocalObjective>(
      Mesh, Topology, coordinates, Mesh.Dimension == 2 ? &Frame : nullptr);
    Objective->SetDelta(delta);
  }
  void Commit(long long node, const hcs::NodeSolveResult& r)
  {
    std::copy(r.Position, r.Position + 3, Mesh.Points.data() + 3 * node);
    Mesh.NodeParameters[2 * static_cast<std::size_t>(node)] = r.Parameters[0];
    Mesh.NodeParameters[2 * static_cast<std::size_t>(node) + 1] = r.Parameters[1];
    if (Mesh.Dimension == 2)
    {
      Frame.Project(Point(node), PlaneCoordinates.data() + 2 * node);
    }
  }
};

double Distance(const double* a, const Vec3& b)
{
  return std::sqrt(
    (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

Vec3 Scaled(const Vec3& a, double s)
{
  return { a[0] * s, a[1] * s, a[2] * s };
}
Vec3 Add(const Vec3& a, const Vec3& b)
{
  return { a[0] + b[0], a[1] + b[1], a[2] + b[2] };
}

// ---- configurations ------------------------------------------------------------------------

// Node 0 on a circle (xy plane, radius 1) at t0 inside four tetrahedra.
std::unique_ptr<LocalProblem> CircleTetProblem(const AnalyticModel& model, double t0)
{
  auto problem = std::make_unique<LocalProblem>();
  const Vec3 radial{ std::cos(t0), std::sin(t0), 0.0 };
  problem->AddNode(model.CurvePoint(1, t0), 1, 1, t0);
  const long long a = problem->AddNode(model.CurvePoint(1, t0 - 0.5), 0, 1);
  const long long b = problem->AddNode(model.CurvePoint(1, t0 + 0.7), 0, 2);
  const long long up = problem->AddNode(Add(Scaled(radial, 0.6), { 0.1, 0.0, 0.5 }), 3, 1);
  const long long down = problem->AddNode(Add(Scaled(radial, 0.5), { 0.0, 0.1, -0.45 }), 3, 1);
  problem->AddCell(hcs::ElementType::Tetrahedron, { 0, a, b, up });
  problem->AddCell(hcs::ElementType::Tetrahedron, { 0, b, a, down });
  problem->AddCell(hcs::ElementType::Tetrahedron, { 0, a, up, down });
  problem->AddCell(hcs::ElementType::Tetrahedron, { 0, b, up, down });
  return problem;
}

// Node 0 on surface 1 of `model` at (u0, v0), surrounded by a ring of `ringCount` nodes at
// angular radius `ring` around the surface point `center` (a point of a sphere of radius 1
// centred at the origin or of a cylinder of radius 1 around z), and one node inside. Cells:
// tetrahedra (node, ring_k, ring_k+1, inner).
std::unique_ptr<LocalProblem> RingProblem(const std::vector<Vec3>& ringPoints,
  const Vec3& inner,
  const Vec3& start,
  double u0,
  double v0)
{
  auto problem = std::make_unique<LocalProblem>();
  problem->AddNode(start, 2, 1, u0, v0);
  std::vector<long long> ring;
  for (const Vec3& p : ringPoints)
  {
    ring.push_back(problem->AddNode(p, 2, 1));
  }
  const long long center = problem->AddNode(inner, 3, 1);
  for (std::size_t k = 0; k < ring.size(); ++k)
  {
    problem->AddCell(
      hcs::ElementType::Tetrahedron, { 0, ring[k], ring[(k + 1) % ring.size()], center });
  }
  return problem;
}

// Cylinder of radius 1 around z: optimum of node 0 at (1, 0, 0) (u = 0, the seam) by the
// reflections y -> -y and z -> -z.
std::unique_ptr<LocalProblem> CylinderProblem(const AnalyticModel& model, double u0, double v0)
{
  const double a = 0.5;
  const double b = 0.45;
  const std::vector<Vec3> ring = { model.SurfacePoint(1, a, 0.0),
    model.SurfacePoint(1, 0.0, b),
    model.SurfacePoint(1, 2.0 * M_PI - a, 0.0),
    model.SurfacePoint(1, 0.0, -b) };
  return RingProblem(ring, { 0.55, 0.0, 0.0 }, model.SurfacePoint(1, u0, v0), u0, v0);
}

// Unit sphere: a ring of five nodes at angular radius 0.35 around the direction d of latitude
// pi/2 - 0.1 (so the ring encloses the north pole) and an inner node on d: by the five-fold
// rotation about d the optimum of node 0 is on d.
Vec3 SphereDirection(double u, double v)
{
  return { std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v) };
}
std::unique_ptr<LocalProblem> SphereProblem(Vec3& optimum, double u0, double v0)
{
  const double uc = 0.7;
  const double vc = 0.5 * M_PI - 0.1;
  const Eigen::Vector3d d(SphereDirection(uc, vc).data());
  const Eigen::Vector3d e1 = d.unitOrthogonal();
  const Eigen::Vector3d e2 = d.cross(e1);
  const double alpha = 0.35;
  std::vector<Vec3> ring;
  for (int k = 0; k < 5; ++k)
  {
    const double theta = 2.0 * M_PI * k / 5.0;
    const Eigen::Vector3d p =
      std::cos(alpha) * d + std::sin(alpha) * (std::cos(theta) * e1 + std::sin(theta) * e2);
    ring.push_back({ p(0), p(1), p(2) });
  }
  optimum = { d(0), d(1), d(2) };
  return RingProblem(ring, Scaled(optimum, 0.6), SphereDirection(u0, v0), u0, v0);
}

AnalyticModel CircleModel()
{
  AnalyticModel model;
  model.Curves.push_back(hcs_test::MakeCircle({ 0, 0, 0 }, 1.0));
  return model;
}
AnalyticModel CylinderModel()
{
  AnalyticModel model;
  model.Surfaces.push_back(hcs_test::MakeCylinder(1.0, -1.0, 1.0));
  return model;
}
AnalyticModel SphereModel()
{
  AnalyticModel model;
  model.Surfaces.push_back(hcs_test::MakeSphere(1.0));
  return model;
}

// Repeated visits (a one-node Gauss-Seidel) until the node stops moving.
template<class SolveOnce>
int SolveUntilStill(LocalProblem& problem, SolveOnce solve, int maximumVisits = 100)
{
  for (int visit = 0; visit < maximumVisits; ++visit)
  {
    const hcs::NodeSolveResult r = solve();
    EXPECT_LE(r.FinalValue, r.InitialValue);
    if (!r.Moved)
    {
      return visit;
    }
    problem.Commit(0, r);
  }
  return maximumVisits;
}

hcs::NewtonOptions Options()
{
  hcs::NewtonOptions options;
  options.MaximumIterations = 4;
  options.StepTolerance = 1e-12;
  return options;
}

// ---- chain rule against finite differences -------------------------------------------------

TEST(NodeSolver, CurveChainRuleMatchesFiniteDifferences)
{
  const AnalyticModel model = CircleModel();
  for (const double t0 : { 0.3, 2.0, 5.9 })
  {
    auto problem = CircleTetProblem(model, t0);
    problem->Finish(0.05);
    const hcs::LocalObjective& f = *problem->Objective;
    for (const double t : { t0, t0 + 0.2, t0 - 0.35 })
    {
      double d1 = 0.0;
      double d2 = 0.0;
      const double value = hcs::CurveObjectiveDerivatives(f, model, 1, 0, t, d1, d2);
      auto ft = [&](double s) { return f.Value(0, model.CurvePoint(1, s).data()); };
      const double h = 1e-4;
      const double fd1 = (ft(t + h) - ft(t - h)) / (2 * h);
      const double fd2 = (ft(t + h) - 2 * ft(t) + ft(t - h)) / (h * h);
      EXPECT_NEAR(value, ft(t), 1e-12 * std::abs(value));
      EXPECT_NEAR(d1, fd1, 1e-6 * (1 + std::abs(d1))) << "t = " << t;
      EXPECT_NEAR(d2, fd2, 1e-4 * (1 + std::abs(d2))) << "t = " << t;
    }
  }
}

TEST(NodeSolver, CurveChainRuleInTiltedPlanarMeshMatchesFiniteDifferences)
{
  // A 2D mesh in a tilted plane: the element evaluation projects with the mesh frame and the
  // xyz derivatives are lifted back, so the t-derivatives must still match.
  const Eigen::Vector3d n = Eigen::Vector3d(1.0, 2.0, 3.0).normalized();
  const Eigen::Vector3d e1 = n.unitOrthogonal();
  const Eigen::Vector3d e2 = n.cross(e1);
  const Vec3 c{ 0.3, -0.2, 0.1 };
  AnalyticModel model;
  model.Curves.push_back(
    hcs_test::MakeCircleInPlane(c, { e1(0), e1(1), e1(2) }, { e2(0), e2(1), e2(2) }, 1.0));
  auto inPlane = [&](double x, double y)
  {
    const Eigen::Vector3d p = Eigen::Vector3d(c.data()) + x * e1 + y * e2;
    return Vec3{ p(0), p(1), p(2) };
  };
  LocalProblem problem;
  problem.Mesh.Dimension = 2;
  const double t0 = 0.4;
  problem.AddNode(model.CurvePoint(1, t0), 1, 1, t0);
  const long long a = problem.AddNode(model.CurvePoint(1, t0 - 0.6), 0, 1);
  const long long b = problem.AddNode(model.CurvePoint(1, t0 + 0.5), 0, 2);
  const long long i1 = problem.AddNode(inPlane(0.5, 0.1), 2, 1);
  const long long i2 = problem.AddNode(inPlane(0.45, 0.5), 2, 1);
  problem.AddCell(hcs::ElementType::Triangle, { i1, a, 0 });
  problem.AddCell(hcs::ElementType::Quadrilateral, { i1, 0, b, i2 });
  problem.Finish(0.02, { n(0), n(1), n(2) });
  const hcs::LocalObjective& f = *problem.Objective;
  for (const double t : { t0, t0 + 0.15, t0 - 0.2 })
  {
    double d1 = 0.0;
    double d2 = 0.0;
    hcs::CurveObjectiveDerivatives(f, model, 1, 0, t, d1, d2);
    auto ft = [&](double s) { return f.Value(0, model.CurvePoint(1, s).data()); };
    const double h = 1e-4;
    EXPECT_NEAR(d1, (ft(t + h) - ft(t - h)) / (2 * h), 1e-6 * (1 + std::abs(d1)));
    EXPECT_NEAR(d2, (ft(t + h) - 2 * ft(t) + ft(t - h)) / (h * h), 1e-4 * (1 + std::abs(d2)));
  }
  // The lifted xyz gradient itself: matches finite differences in all three directions (its
  // normal component is zero because the projection ignores the normal offset).
  const Vec3 x0 = model.CurvePoint(1, t0 + 0.1);
  double g[3];
  double H[9];
  f.Derivatives(0, x0.data(), g, H);
  for (int k = 0; k < 3; ++k)
  {
    const double h = 1e-6;
    Vec3 xp = x0;
    Vec3 xm = x0;
    xp[static_cast<std::size_t>(k)] += h;
    xm[static_cast<std::size_t>(k)] -= h;
    EXPECT_NEAR(
      g[k], (f.Value(0, xp.data()) - f.Value(0, xm.data())) / (2 * h), 1e-6 * (1 + std::abs(g[k])));
  }
  const double normalComponent = g[0] * n(0) + g[1] * n(1) + g[2] * n(2);
  EXPECT_NEAR(normalComponent, 0.0, 1e-12 * (1 + std::abs(g[0]) + std::abs(g[1])));
}

void CheckSurfaceChainRule(const AnalyticModel& model,
  const hcs::LocalObjective& f,
  double u,
  double v)
{
  double g[2];
  double H[4];
  hcs::SurfaceObjectiveDerivatives(f, model, 1, 0, u, v, g, H);
  auto fuv = [&](double a, double b) { return f.Value(0, model.SurfacePoint(1, a, b).data()); };
  const double h = 1e-5;
  const double fdu = (fuv(u + h, v) - fuv(u - h, v)) / (2 * h);
  const double fdv = (fuv(u, v + h) - fuv(u, v - h)) / (2 * h);
  EXPECT_NEAR(g[0], fdu, 1e-6 * (1 + std::abs(g[0]))) << "(u,v) = " << u << "," << v;
  EXPECT_NEAR(g[1], fdv, 1e-6 * (1 + std::abs(g[1]))) << "(u,v) = " << u << "," << v;
  // Hessian: central differences of the analytic gradient (independent of the Hessian code).
  double gp[2];
  double gm[2];
  double unused[4];
  const double k = 1e-6;
  hcs::SurfaceObjectiveDerivatives(f, model, 1, 0, u + k, v, gp, unused);
  hcs::SurfaceObjectiveDerivatives(f, model, 1, 0, u - k, v, gm, unused);
  const double huu = (gp[0] - gm[0]) / (2 * k);
  const double hvu = (gp[1] - gm[1]) / (2 * k);
  hcs::SurfaceObjectiveDerivatives(f, model, 1, 0, u, v + k, gp, unused);
  hcs::SurfaceObjectiveDerivatives(f, model, 1, 0, u, v - k, gm, unused);
  const double huv = (gp[0] - gm[0]) / (2 * k);
  const double hvv = (gp[1] - gm[1]) / (2 * k);
  const double scale = 1 + std::abs(H[0]) + std::abs(H[3]);
  EXPECT_NEAR(H[0], huu, 1e-5 * scale);
  EXPECT_NEAR(H[1], huv, 1e-5 * scale);
  EXPECT_NEAR(H[2], hvu, 1e-5 * scale);
  EXPECT_NEAR(H[3], hvv, 1e-5 * scale);
  EXPECT_DOUBLE_EQ(H[1], H[2]);
}

TEST(NodeSolver, SurfaceChainRuleOnCylinderMatchesFiniteDifferences)
{
  const AnalyticModel model = CylinderModel();
  auto problem = CylinderProblem(model, 0.2, 0.1);
  problem->Finish(0.05);
  for (const auto& uv : { std::pair{ 0.2, 0.1 }, std::pair{ 6.1, -0.2 }, std::pair{ 0.0, 0.0 } })
  {
    CheckSurfaceChainRule(model, *problem->Objective, uv.first, uv.second);
  }
}

TEST(NodeSolver, SurfaceChainRuleOnSphereMatchesFiniteDifferences)
{
  const AnalyticModel model = SphereModel();
  Vec3 optimum;
  auto problem = SphereProblem(optimum, 1.0, 1.3);
  problem->Finish(0.05);
  // Generic points and points near the pole, where phi_u is nearly zero.
  for (const auto& uv :
    { std::pair{ 1.0, 1.3 }, std::pair{ 0.5, 1.5 }, std::pair{ 3.0, 0.5 * M_PI - 1e-3 } })
  {
    CheckSurfaceChainRule(model, *problem->Objective, uv.first, uv.second);
  }
}

// ---- convergence to optima known by symmetry -----------------------------------------------

// 2D disk sector: node 0 on the unit circle between two vertices at angles -a and a and an
// interior node at (r, 0): the reflection y -> -y makes t = 0 the optimum.
std::unique_ptr<LocalProblem> DiskSectorProblem(const AnalyticModel& model, double t0)
{
  auto problem = std::make_unique<LocalProblem>();
  problem->Mesh.Dimension = 2;
  const double a = 0.6;
  problem->AddNode(model.CurvePoint(1, t0), 1, 1, t0);
  const long long lower = problem->AddNode(model.CurvePoint(1, 2 * M_PI - a), 0, 1);
  const long long upper = problem->AddNode(model.CurvePoint(1, a), 0, 2);
  const long long inner = problem->AddNode({ 0.5, 0.0, 0.0 }, 2, 1, 0.5, 0.0);
  problem->AddCell(hcs::ElementType::Triangle, { inner, lower, 0 });
  problem->AddCell(hcs::ElementType::Triangle, { inner, 0, upper });
  problem->Finish(1e-6);
  return problem;
}

TEST(NodeSolver, CurveNodeOnCircleConvergesToSymmetricOptimum)
{
  const AnalyticModel model = CircleModel();
  // The symmetric point is a strict minimum of f(gamma(t)) (checked independently).
  {
    auto problem = DiskSectorProblem(model, 0.0);
    auto ft = [&](double s) { return problem->Objective->Value(0, model.CurvePoint(1, s).data()); };
    const double h = 1e-3;
    ASSERT_GT(ft(h) + ft(-h) - 2 * ft(0), 0.0);
    ASSERT_NEAR(ft(h), ft(-h), 1e-12);
  }
  for (const double t0 : { 0.35, -0.3 + 2 * M_PI, 0.05 })
  {
    auto problem = DiskSectorProblem(model, t0);
    const hcs::ParameterRange range = model.CurveRange(1);
    const int visits = SolveUntilStill(*problem,
      [&]
      {
        return hcs::SolveCurveNode(*problem->Objective,
          model,
          1,
          range,
          0,
          problem->Point(0),
          problem->Mesh.NodeParameters[0],
          0.5,
          Options());
      });
    EXPECT_LT(visits, 100);
    EXPECT_LT(Distance(problem->Point(0), { 1.0, 0.0, 0.0 }), 1e-6) << "start t = " << t0;
    // The parameter stays in the periodic range [0, 2 pi) and evaluates to the node.
    const double t = problem->Mesh.NodeParameters[0];
    EXPECT_GE(t, 0.0);
    EXPECT_LT(t, 2 * M_PI);
    EXPECT_LT(Distance(problem->Point(0), model.CurvePoint(1, t)), 1e-14);
  }
}

TEST(NodeSolver, SurfaceNodeOnCylinderConvergesAcrossTheSeam)
{
  const AnalyticModel model = CylinderModel();
  {
    // Independent check that (1, 0, 0) is a critical point: finite-difference gradient ~ 0.
    auto problem = CylinderProblem(model, 0.0, 0.0);
    problem->Finish(1e-6);
    auto f = [&](double u, double v)
    { return problem->Objective->Value(0, model.SurfacePoint(1, u, v).data()); };
    const double h = 1e-5;
    ASSERT_NEAR((f(h, 0) - f(-h, 0)) / (2 * h), 0.0, 1e-8);
    ASSERT_NEAR((f(0, h) - f(0, -h)) / (2 * h), 0.0, 1e-8);
  }
  // Start on the other side of the seam (u just below 2 pi) and on this side.
  for (const auto& start : { std::pair{ 2 * M_PI - 0.3, 0.15 }, std::pair{ 0.25, -0.1 } })
  {
    auto problem = CylinderProblem(model, start.first, start.second);
    problem->Finish(1e-6);
    const hcs::ParameterRange ur = model.SurfaceURange(1);
    const hcs::ParameterRange vr = model.SurfaceVRange(1);
    bool crossed = false;
    const int visits = SolveUntilStill(*problem,
      [&]
      {
        const hcs::NodeSolveResult r = hcs::SolveSurfaceNode(*problem->Objective,
          model,
          1,
          ur,
          vr,
          0,
          problem->Point(0),
          problem->Mesh.NodeParameters[0],
          problem->Mesh.NodeParameters[1],
          0.5,
          Options());
        crossed = crossed || (r.Moved && std::abs(r.Parameters[0] - start.first) > M_PI);
        return r;
      });
    EXPECT_LT(visits, 100);
    EXPECT_LT(Distance(problem->Point(0), { 1.0, 0.0, 0.0 }), 1e-6);
    const double u = problem->Mesh.NodeParameters[0];
    const double v = problem->Mesh.NodeParameters[1];
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 2 * M_PI);
    EXPECT_LT(Distance(problem->Point(0), model.SurfacePoint(1, u, v)), 1e-14);
    (void)crossed; // the optimum u = 0 is the seam itself: either side is a valid end
  }
}

TEST(NodeSolver, SurfaceNodeOnSphereConvergesAcrossThePole)
{
  const AnalyticModel model = SphereModel();
  // Starts: on the far side of the pole (u differs by 2.5 rad), and close by.
  for (const auto& start :
    { std::pair{ 0.7 + 2.5, 0.5 * M_PI - 0.15 }, std::pair{ 0.9, 0.5 * M_PI - 0.25 } })
  {
    Vec3 optimum;
    auto problem = SphereProblem(optimum, start.first, start.second);
    problem->Finish(1e-6);
    const hcs::ParameterRange ur = model.SurfaceURange(1);
    const hcs::ParameterRange vr = model.SurfaceVRange(1);
    const int visits = SolveUntilStill(
      *problem,
      [&]
      {
        return hcs::SolveSurfaceNode(*problem->Objective,
          model,
          1,
          ur,
          vr,
          0,
          problem->Point(0),
          problem->Mesh.NodeParameters[0],
          problem->Mesh.NodeParameters[1],
          0.3,
          Options());
      },
      200);
    EXPECT_LT(visits, 200);
    EXPECT_LT(Distance(problem->Point(0), optimum), 1e-6)
      << "start (" << start.first << ", " << start.second << ")";
    const double v = problem->Mesh.NodeParameters[1];
    EXPECT_LE(v, 0.5 * M_PI);
  }
}

TEST(NodeSolver, VolumeNodeConvergesToCenterOfSymmetricHexBlock)
{
  // 2 x 2 x 2 hexahedra of the unit cube; the centre node displaced. Cubic symmetry: optimum at
  // the centre.
  LocalProblem problem;
  auto id = [](int i, int j, int k) { return static_cast<long long>((k * 3 + j) * 3 + i); };
  for (int k = 0; k < 3; ++k)
  {
    for (int j = 0; j < 3; ++j)
    {
      for (int i = 0; i < 3; ++i)
      {
        problem.AddNode({ 0.5 * i, 0.5 * j, 0.5 * k }, (i == 1 && j == 1 && k == 1) ? 3 : 0, 1);
      }
    }
  }
  for (int k = 0; k < 2; ++k)
  {
    for (int j = 0; j < 2; ++j)
    {
      for (int i = 0; i < 2; ++i)
      {
        problem.AddCell(hcs::ElementType::Hexahedron,
          { id(i, j, k),
            id(i + 1, j, k),
            id(i + 1, j + 1, k),
            id(i, j + 1, k),
            id(i, j, k + 1),
            id(i + 1, j, k + 1),
            id(i + 1, j + 1, k + 1),
            id(i, j + 1, k + 1) });
      }
    }
  }
  const long long centre = id(1, 1, 1);
  // Displace far enough to invert some cells: the regularised objective must pull it back.
  double* p = problem.Mesh.Points.data() + 3 * centre;
  p[0] = 0.95;
  p[1] = 0.1;
  p[2] = 0.7;
  // Untangle with a large delta, then converge with a negligible one: with delta > 0 the
  // regularised distortion of the ideal cube is slightly below 1, which moves the minimiser of
  // (eta* - 1)^2 off the centre by O(delta / det S).
  problem.Finish(0.05);
  for (int visit = 0; visit < 10; ++visit)
  {
    const hcs::NodeSolveResult r =
      hcs::SolveVolumeNode(*problem.Objective, centre, problem.Point(centre), 0.5, Options());
    ASSERT_LE(r.FinalValue, r.InitialValue);
    std::copy(r.Position, r.Position + 3, problem.Mesh.Points.data() + 3 * centre);
  }
  problem.Objective->SetDelta(1e-12);
  int visits = 0;
  for (; visits < 100; ++visits)
  {
    const hcs::NodeSolveResult r =
      hcs::SolveVolumeNode(*problem.Objective, centre, problem.Point(centre), 0.5, Options());
    ASSERT_LE(r.FinalValue, r.InitialValue);
    if (!r.Moved)
    {
      break;
    }
    std::copy(r.Position, r.Position + 3, problem.Mesh.Points.data() + 3 * centre);
  }
  EXPECT_LT(visits, 100);
  EXPECT_LT(Distance(problem.Point(centre), { 0.5, 0.5, 0.5 }), 1e-6);
}

TEST(NodeSolver, PlaneNodeConvergesToCenterInTiltedPlane)
{
  // 2 x 2 quadrilaterals in a tilted plane, no face geometry: the centre moves in the plane.
  const Eigen::Vector3d n = Eigen::Vector3d(0.0, 1.0, 1.0).normalized();
  const hcs::PlanarFrame axes = hcs::PlanarFrame::FromNormal(n);
  LocalProblem problem;
  problem.Mesh.Dimension = 2;
  auto at = [&](double x, double y)
  {
    const Eigen::Vector3d q = axes.Lift(x, y);
    return Vec3{ q(0), q(1), q(2) };
  };
  for (int j = 0; j < 3; ++j)
  {
    for (int i = 0; i < 3; ++i)
    {
      problem.AddNode(at(i, j), (i == 1 && j == 1) ? 2 : 0, 1);
    }
  }
  auto id = [](int i, int j) { return static_cast<long long>(j * 3 + i); };
  for (int j = 0; j < 2; ++j)
  {
    for (int i = 0; i < 2; ++i)
    {
      problem.AddCell(hcs::ElementType::Quadrilateral,
        { id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1) });
    }
  }
  const Vec3 start = at(1.7, 0.2);
  std::copy(start.begin(), start.end(), problem.Mesh.Points.data() + 3 * 4);
  problem.Finish(1e-12, { n(0), n(1), n(2) });
  for (int visit = 0; visit < 100; ++visit)
  {
    const hcs::NodeSolveResult r =
      hcs::SolvePlaneNode(*problem.Objective, problem.Frame, 4, problem.Point(4), 1.0, Options());
    ASSERT_LE(r.FinalValue, r.InitialValue);
    if (!r.Moved)
    {
      break;
    }
    problem.Commit(4, r);
  }
  EXPECT_LT(Distance(problem.Point(4), at(1.0, 1.0)), 1e-6);
}

TEST(NodeSolver, SurfaceNodeStaysInsideTrimmedFace)
{
  // Plane z = 0 with (u,v) = (x,y), trimmed to u <= 0.5. The node's unconstrained optimum is at
  // u = 0.6 (centre of a symmetric 2 x 2 quad patch), outside the face: it must stop inside,
  // approaching the trimming boundary.
  AnalyticModel model;
  model.Surfaces.push_back(
    hcs_test::MakePlane({ 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, -2, 2, -2, 2));
  model.Surfaces.back().Contains = [](double u, double v)
  { return u <= 0.5 && u >= -2 && v >= -2 && v <= 2; };
  LocalProblem problem;
  problem.Mesh.Dimension = 2;
  for (int j = 0; j < 3; ++j)
  {
    for (int i = 0; i < 3; ++i)
    {
      const double x = 0.1 + 0.5 * i;
      const double y = -0.5 + 0.5 * j;
      const bool centre = i == 1 && j == 1;
      problem.AddNode({ centre ? 0.2 : x, centre ? 0.1 : y, 0.0 },
        centre ? 2 : 0,
        1,
        centre ? 0.2 : x,
        centre ? 0.1 : y);
    }
  }
  auto id = [](int i, int j) { return static_cast<long long>(j * 3 + i); };
  for (int j = 0; j < 2; ++j)
  {
    for (int i = 0; i < 2; ++i)
    {
      problem.AddCell(hcs::ElementType::Quadrilateral,
        { id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1) });
    }
  }
  problem.Finish(1e-6);
  const hcs::ParameterRange ur = model.SurfaceURange(1);
  const hcs::ParameterRange vr = model.SurfaceVRange(1);
  for (int visit = 0; visit < 60; ++visit)
  {
    const hcs::NodeSolveResult r = hcs::SolveSurfaceNode(*problem.Objective,
      model,
      1,
      ur,
      vr,
      4,
      problem.Point(4),
      problem.Mesh.NodeParameters[8],
      problem.Mesh.NodeParameters[9],
      0.5,
      Options());
    ASSERT_LE(r.FinalValue, r.InitialValue);
    if (!r.Moved)
    {
      break;
    }
    ASSERT_TRUE(model.SurfaceContains(1, r.Parameters[0], r.Parameters[1]));
    problem.Commit(4, r);
  }
  EXPECT_LE(problem.Mesh.NodeParameters[8], 0.5);
  EXPECT_GT(problem.Mesh.NodeParameters[8], 0.45);
  EXPECT_NEAR(problem.Mesh.NodeParameters[9], 0.0, 1e-3);
}

TEST(NodeSolver, SurfaceNodeOutsideTrimmedFaceMovesBackInside)
{
  // Plane z = 0 trimmed to u <= 0.8; the node starts at u = 0.95, outside the face (the overhang
  // of a tangled mesh), and its optimum, the patch centre u = 0.6, is inside. It must get there
  // rather than freeze where it starts.
  AnalyticModel model;
  model.Surfaces.push_back(
    hcs_test::MakePlane({ 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, -2, 2, -2, 2));
  model.Surfaces.back().Contains = [](double u, double v)
  { return u <= 0.8 && u >= -2 && v >= -2 && v <= 2; };
  LocalProblem problem;
  problem.Mesh.Dimension = 2;
  for (int j = 0; j < 3; ++j)
  {
    for (int i = 0; i < 3; ++i)
    {
      const double x = 0.1 + 0.5 * i;
      const double y = -0.5 + 0.5 * j;
      const bool centre = i == 1 && j == 1;
      problem.AddNode({ centre ? 0.95 : x, centre ? 0.1 : y, 0.0 },
        centre ? 2 : 0,
        1,
        centre ? 0.95 : x,
        centre ? 0.1 : y);
    }
  }
  auto id = [](int i, int j) { return static_cast<long long>(j * 3 + i); };
  for (int j = 0; j < 2; ++j)
  {
    for (int i = 0; i < 2; ++i)
    {
      problem.AddCell(hcs::ElementType::Quadrilateral,
        { id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1) });
    }
  }
  problem.Finish(1e-6);
  ASSERT_FALSE(model.SurfaceContains(1, 0.95, 0.1));
  const hcs::ParameterRange ur = model.SurfaceURange(1);
  const hcs::ParameterRange vr = model.SurfaceVRange(1);
  for (int visit = 0; visit < 60; ++visit)
  {
    const hcs::NodeSolveResult r = hcs::SolveSurfaceNode(*problem.Objective,
      model,
      1,
      ur,
      vr,
      4,
      problem.Point(4),
      problem.Mesh.NodeParameters[8],
      problem.Mesh.NodeParameters[9],
      0.5,
      Options());
    ASSERT_LE(r.FinalValue, r.InitialValue);
    if (!r.Moved)
    {
      break;
    }
    problem.Commit(4, r);
  }
  EXPECT_NEAR(problem.Mesh.NodeParameters[8], 0.6, 1e-4);
  EXPECT_NEAR(problem.Mesh.NodeParameters[9], 0.0, 1e-4);
  EXPECT_TRUE(model.SurfaceContains(1, problem.Mesh.NodeParameters[8], 0.0));
}

// ---- the objective never increases ---------------------------------------------------------

// A visit evaluates f_v through its NodeStencil (hcsNodeStencil.h): algebraically the same
// function as LocalObjective, rounded differently, hence equal to a relative 1e-12.
void ExpectSameObjective(double visit, double direct)
{
  EXPECT_NEAR(visit, direct, 1e-12 * std::abs(direct));
}

TEST(NodeSolver, VisitNeverIncreasesObjectiveOnRandomConfigurations)
{
  std::mt19937 random(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const AnalyticModel cylinder = CylinderModel();
  const AnalyticModel circle = CircleModel();
  int moved = 0;
  for (int trial = 0; trial < 200; ++trial)
  {
    const double delta = trial % 2 == 0 ? 1e-3 : 0.1;
    // Surface node on the cylinder with a jittered ring (often tangled).
    {
      const double u0 = 0.5 * unit(random);
      const double v0 = 0.4 * unit(random);
      auto problem = CylinderProblem(cylinder, u0 < 0 ? u0 + 2 * M_PI : u0, v0);
      for (std::size_t k = 3; k < problem->Mesh.Points.size(); ++k)
      {
        problem->Mesh.Points[k] += 0.3 * unit(random);
      }
      problem->Finish(delta);
      const hcs::NodeSolveResult r = hcs::SolveSurfaceNode(*problem->Objective,
        cylinder,
        1,
        cylinder.SurfaceURange(1),
        cylinder.SurfaceVRange(1),
        0,
        problem->Point(0),
        problem->Mesh.NodeParameters[0],
        problem->Mesh.NodeParameters[1],
        0.5,
        Options());
      ASSERT_LE(r.FinalValue, r.InitialValue);
      ExpectSameObjective(r.InitialValue, problem->Objective->Value(0, problem->Point(0)));
      if (r.Moved)
      {
        ++moved;
        ASSERT_LT(r.FinalValue, r.InitialValue);
        ExpectSameObjective(r.FinalValue, problem->Objective->Value(0, r.Position));
        const Vec3 x = cylinder.SurfacePoint(1, r.Parameters[0], r.Parameters[1]);
        ASSERT_EQ(Distance(r.Position, x), 0.0);
        ASSERT_GE(r.Parameters[0], 0.0);
        ASSERT_LT(r.Parameters[0], 2 * M_PI);
        ASSERT_LE(std::abs(r.Parameters[1]), 1.0);
      }
    }
    // Curve node on the circle.
    {
      const double t0 = 3.0 + 2.0 * unit(random);
      auto problem = CircleTetProblem(circle, t0);
      for (std::size_t k = 3; k < problem->Mesh.Points.size(); ++k)
      {
        problem->Mesh.Points[k] += 0.3 * unit(random);
      }
      problem->Finish(delta);
      const hcs::NodeSolveResult r = hcs::SolveCurveNode(*problem->Objective,
        circle,
        1,
        circle.CurveRange(1),
        0,
        problem->Point(0),
        t0,
        0.5,
        Options());
      ASSERT_LE(r.FinalValue, r.InitialValue);
      if (r.Moved)
      {
        ++moved;
        ASSERT_LT(r.FinalValue, r.InitialValue);
        ExpectSameObjective(r.FinalValue, problem->Objective->Value(0, r.Position));
        ASSERT_EQ(Distance(r.Position, circle.CurvePoint(1, r.Parameters[0])), 0.0);
      }
      else
      {
        ASSERT_EQ(Distance(r.Position, circle.CurvePoint(1, t0)), 0.0);
      }
    }
  }
  EXPECT_GT(moved, 200); // the test exercises real moves, not only rejections
}

TEST(NodeSolver, WrapPeriodic)
{
  const hcs::ParameterRange periodic{ 0.0, 2 * M_PI, true };
  EXPECT_DOUBLE_EQ(hcs::WrapPeriodic(periodic, 2 * M_PI + 0.5), 0.5);
  EXPECT_NEAR(hcs::WrapPeriodic(periodic, -0.5), 2 * M_PI - 0.5, 1e-15);
  EXPECT_DOUBLE_EQ(hcs::WrapPeriodic(periodic, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(hcs::WrapPeriodic(periodic, 2 * M_PI), 0.0);
  const hcs::ParameterRange shifted{ -1.0, 3.0, true };
  EXPECT_NEAR(hcs::WrapPeriodic(shifted, 3.5), -0.5, 1e-15);
  EXPECT_NEAR(hcs::WrapPeriodic(shifted, -9.0), -1.0, 1e-15);
  const hcs::ParameterRange bounded{ 0.0, 1.0, false };
  EXPECT_DOUBLE_EQ(hcs::WrapPeriodic(bounded, 1.5), 1.5);
}

} // namespace
