// NodeStencil, the per-visit form of the local objective f_v (hcsNodeStencil.h), against the
// direct evaluation of LocalObjective (gather the cells, form S, sum the element objectives) and
// against central finite differences of its own value: every element type, 2D and 3D, trial
// points next to the stencil's centre (the warm-started cube root) and far from it (the general
// path), with a negligible, a large and no regularization, and inverted trial points.
#include "TestHierarchicalSmootherGeometry.h"

#include "hcsCertificateRule.h"
#include "hcsLocalObjective.h"
#include "hcsNodeStencil.h"
#include "hcsPlanarFrame.h"
#include "hcsReferenceElement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace
{

// One element of `type` in a mesh of its own: the ideal element scaled by `scale`, moved ten sizes
// away from the origin (the stencil works relative to the node, LocalObjective in absolute
// coordinates: both stay accurate to about a digit less than double precision) and jittered.
hcs::SmoothingMesh SingleElement(hcs::ElementType type,
  double scale,
  std::mt19937& rng,
  int order = 1)
{
  const hcs::ReferenceElement& ref = hcs::ReferenceElement::Get(type, order);
  std::uniform_real_distribution<double> jitter(-0.15, 0.15);
  hcs::SmoothingMesh mesh;
  mesh.Dimension = ref.Dimension();
  const double offset[3] = { 12.0 * scale, -7.0 * scale, 3.0 * scale };
  for (int a = 0; a < ref.NumberOfNodes(); ++a)
  {
    for (int k = 0; k < 3; ++k)
    {
      const double ideal = k < ref.Dimension() ? ref.IdealNodes()[ref.Dimension() * a + k] : 0.0;
      const double noise = k < ref.Dimension() ? jitter(rng) : 0.0;
      mesh.Points.push_back(
        offset[k] * (k < ref.Dimension() ? 1.0 : 0.0) + scale * (ideal + noise));
    }
    mesh.CellConnectivity.push_back(a);
    mesh.NodeDimension.push_back(mesh.Dimension);
    mesh.NodeTag.push_back(1);
    mesh.NodeParameters.insert(mesh.NodeParameters.end(), { 0.0, 0.0 });
  }
  mesh.CellOffsets = { 0, ref.NumberOfNodes() };
  mesh.CellTypes = { type };
  return mesh;
}

struct Problem
{
  hcs::SmoothingMesh Mesh;
  hcs::SmoothingTopology Topology;
  hcs::PlanarFrame Frame;
  std::vector<double> Plane;
  std::unique_ptr<hcs::LocalObjective> Objective;

  Problem(hcs::SmoothingMesh mesh, double delta)
    : Mesh(std::move(mesh))
  {
    Topology = hcs::SmoothingTopology::Build(Mesh);
    const double* coordinates = Mesh.Points.data();
    if (Mesh.Dimension == 2)
    {
      // A tilted plane through the mesh's own plane z = 0 would not do: the frame must contain
      // the nodes, so use the plane itself with a rotated in-plane basis.
      Frame = hcs::PlanarFrame::FromNormal(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 2, 0));
      Plane.resize(2 * static_cast<std::size_t>(Mesh.NumberOfNodes()));
      for (long long n = 0; n < Mesh.NumberOfNodes(); ++n)
      {
        Frame.Project(Mesh.Points.data() + 3 * n, Plane.data() + 2 * n);
      }
      coordinates = Plane.data();
    }
    Objective = std::make_unique<hcs::LocalObjective>(
      Mesh, Topology, coordinates, Mesh.Dimension == 2 ? &Frame : nullptr);
    Objective->SetDelta(delta);
  }
};

// Compares the stencil of `node` with LocalObjective at points x0 + t * direction.
void CompareAlongLine(const Problem& p, long long node, double size, std::mt19937& rng)
{
  const double* x0 = p.Mesh.Points.data() + 3 * node;
  const hcs::NodeStencil stencil(*p.Objective, node, x0);
  std::normal_distribution<double> normal;
  double direction[3] = { normal(rng), normal(rng), p.Mesh.Dimension == 3 ? normal(rng) : 0.0 };
  const double length = std::sqrt(
    direction[0] * direction[0] + direction[1] * direction[1] + direction[2] * direction[2]);
  for (double t : { 0.0, 1e-6, 1e-3, 3e-3, 0.05, 0.3, 0.8 })
  {
    SCOPED_TRACE(t);
    double x[3];
    for (int k = 0; k < 3; ++k)
    {
      x[k] = x0[k] + t * size * direction[k] / length;
    }
    const double direct = p.Objective->Value(node, x);
    const double value = stencil.Value(x);
    double g[3], H[9], gd[3], Hd[9];
    const double both = stencil.Derivatives(x, g, H);
    const double directBoth = p.Objective->Derivatives(node, x, gd, Hd);
    if (!std::isfinite(direct))
    {
      EXPECT_FALSE(std::isfinite(value));
      EXPECT_FALSE(std::isfinite(both));
      continue;
    }
    // f = 1/2 sum W (eta - 1)^2 with eta ~ 1 computed to ~1e-15 in both: the absolute error is
    // ~1e-15 |eta - 1| near the ideal, the relative one ~1e-15 far from it.
    const double tolerance = 1e-12 * (std::abs(direct) + 1.0);
    EXPECT_NEAR(value, direct, tolerance);
    EXPECT_NEAR(both, directBoth, tolerance);
    double scale = 0.0;
    for (int k = 0; k < 9; ++k)
    {
      scale = std::max(scale, std::abs(Hd[k]));
    }
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_NEAR(g[k], gd[k], 1e-10 * (std::abs(gd[k]) + scale * size));
    }
    for (int k = 0; k < 9; ++k)
    {
      EXPECT_NEAR(H[k], Hd[k], 1e-10 * scale);
    }
  }
}

TEST(NodeStencil, MatchesLocalObjectiveOnEveryElementType)
{
  std::mt19937 rng(11);
  using T = hcs::ElementType;
  for (const T type :
    { T::Triangle, T::Quadrilateral, T::Tetrahedron, T::Hexahedron, T::Wedge, T::Pyramid })
  {
    SCOPED_TRACE(hcs::ElementTypeName(type));
    for (const double scale : { 1.0, 1e-3 })
    {
      for (const double relativeDelta : { 1e-9, 0.3, 0.0 })
      {
        SCOPED_TRACE(relativeDelta);
        const Problem p(SingleElement(type, scale, rng),
          relativeDelta * std::pow(scale, hcs::ElementDimension(type)));
        for (long long node = 0; node < p.Mesh.NumberOfNodes(); ++node)
        {
          CompareAlongLine(p, node, scale, rng);
        }
      }
    }
  }
}

// Lagrange cells take the generic path with their node samples (LocalObjective evaluates them
// through its stored Jacobians, hcsCellJacobianCache.h: an independent code path).
TEST(NodeStencil, MatchesLocalObjectiveOnLagrangeElements)
{
  std::mt19937 rng(13);
  using T = hcs::ElementType;
  for (const T type : { T::Triangle, T::Quadrilateral, T::Tetrahedron, T::Hexahedron, T::Wedge })
  {
    for (int order = 2; order <= 3; ++order)
    {
      SCOPED_TRACE(std::string(hcs::ElementTypeName(type)) + " order " + std::to_string(order));
      for (const double relativeDelta : { 1e-9, 0.0 })
      {
        const Problem p(SingleElement(type, 1.0, rng, order), relativeDelta);
        for (long long node = 0; node < p.Mesh.NumberOfNodes(); node += 3)
        {
          CompareAlongLine(p, node, 1.0 / order, rng);
        }
      }
    }
  }
}

TEST(NodeStencil, MatchesLocalObjectiveOnJitteredMeshes)
{
  std::mt19937 rng(5);
  for (const bool tetrahedra : { true, false })
  {
    SCOPED_TRACE(tetrahedra ? "tetrahedra" : "hexahedra");
    const int n = 4;
    hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(n, tetrahedra);
    std::uniform_real_distribution<double> jitter(-0.2 / n, 0.2 / n);
    for (double& x : mesh.Points)
    {
      x += jitter(rng);
    }
    const Problem p(std::move(mesh), 1e-9 / (n * n * n));
    for (long long node = 0; node < p.Mesh.NumberOfNodes(); node += 7)
    {
      CompareAlongLine(p, node, 1.0 / n, rng);
    }
  }
}

// The stencil's own derivatives against central differences of its value (independent of
// LocalObjective's closed forms).
TEST(NodeStencil, DerivativesMatchFiniteDifferences)
{
  std::mt19937 rng(2);
  const int n = 3;
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(n, true);
  std::uniform_real_distribution<double> jitter(-0.2 / n, 0.2 / n);
  for (double& x : mesh.Points)
  {
    x += jitter(rng);
  }
  const Problem p(std::move(mesh), 1e-3 / (n * n * n));
  const long long node = (1LL * (n + 1) + 1) * (n + 1) + 1;
  const double* x0 = p.Mesh.Points.data() + 3 * node;
  const hcs::NodeStencil stencil(*p.Objective, node, x0);
  const double x[3] = { x0[0] + 0.02, x0[1] - 0.01, x0[2] + 0.015 };
  double g[3], H[9];
  stencil.Derivatives(x, g, H);
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i)
  {
    double xp[3] = { x[0], x[1], x[2] };
    double xm[3] = { x[0], x[1], x[2] };
    xp[i] += h;
    xm[i] -= h;
    EXPECT_NEAR(
      g[i], (stencil.Value(xp) - stencil.Value(xm)) / (2 * h), 1e-6 * (1 + std::abs(g[i])));
    double gp[3], gm[3], unused[9];
    stencil.Derivatives(xp, gp, unused);
    stencil.Derivatives(xm, gm, unused);
    for (int j = 0; j < 3; ++j)
    {
      EXPECT_NEAR(H[3 * i + j], (gp[j] - gm[j]) / (2 * h), 1e-5 * (1 + std::abs(H[3 * i + j])));
    }
  }
}

// Delta = 0 and a trial point that inverts a cell: +inf, as ElementObjective gives.
TEST(NodeStencil, InvertedTrialIsInfinite)
{
  std::mt19937 rng(3);
  const Problem p(SingleElement(hcs::ElementType::Tetrahedron, 1.0, rng), 0.0);
  const double* x0 = p.Mesh.Points.data();
  const hcs::NodeStencil stencil(*p.Objective, 0, x0);
  // Node 0 moved through the opposite face: the tetrahedron turns inside out.
  double x[3];
  for (int k = 0; k < 3; ++k)
  {
    const double centroid =
      (p.Mesh.Points[3 + k] + p.Mesh.Points[6 + k] + p.Mesh.Points[9 + k]) / 3.0;
    x[k] = x0[k] + 2.0 * (centroid - x0[k]);
  }
  EXPECT_EQ(p.Objective->Value(0, x), std::numeric_limits<double>::infinity());
  EXPECT_EQ(stencil.Value(x), std::numeric_limits<double>::infinity());
  double g[3], H[9];
  EXPECT_EQ(stencil.Derivatives(x, g, H), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isfinite(stencil.Value(x0)));
}

// More terms than fit inline (a node with many cells): the overflow storage gives the same values.
TEST(NodeStencil, ManyTermsUseTheOverflowStorage)
{
  std::mt19937 rng(4);
  const int n = 2;
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(n, false);
  std::uniform_real_distribution<double> jitter(-0.1 / n, 0.1 / n);
  for (double& x : mesh.Points)
  {
    x += jitter(rng);
  }
  // The centre node of 2 x 2 x 2 hexahedra has 8 cells of 16 quadrature points; duplicate the
  // cells twice more to pass InlineTerms.
  const std::size_t cells = mesh.CellTypes.size();
  for (int copy = 0; copy < 2; ++copy)
  {
    for (std::size_t c = 0; c < cells; ++c)
    {
      mesh.CellConnectivity.insert(mesh.CellConnectivity.end(),
        mesh.CellConnectivity.begin() + mesh.CellOffsets[c],
        mesh.CellConnectivity.begin() + mesh.CellOffsets[c + 1]);
      mesh.CellOffsets.push_back(static_cast<long long>(mesh.CellConnectivity.size()));
      mesh.CellTypes.push_back(mesh.CellTypes[c]);
    }
  }
  const Problem p(std::move(mesh), 1e-9);
  const long long centre = (1LL * (n + 1) + 1) * (n + 1) + 1;
  ASSERT_GT(
    hcs::NodeStencil(*p.Objective, centre, p.Mesh.Points.data() + 3 * centre).NumberOfTerms(),
    hcs::NodeStencil::InlineTerms);
  CompareAlongLine(p, centre, 1.0 / n, rng);
}

} // namespace

// Cells evaluated with another rule (the certificate's, hcsCertificateRule.h): the stencil
// follows the objective's per-cell rules, and its derivatives match finite differences.
TEST(NodeStencil, FollowsTheObjectivesCellRules)
{
  std::mt19937 rng(5);
  const int n = 2;
  hcs::SmoothingMesh mesh = hcs_test::MakeCubeMesh(n);
  std::uniform_real_distribution<double> jitter(-0.25 / n, 0.25 / n);
  for (double& x : mesh.Points)
  {
    x += jitter(rng);
  }
  Problem p(std::move(mesh), 1e-3 / (n * n * n));
  std::vector<const hcs::ReferenceElement*> rules(static_cast<std::size_t>(p.Mesh.NumberOfCells()),
    &hcs::CertificateReference(hcs::ElementType::Hexahedron));
  const double xi[3] = { 0.9, 0.3, 0.0 };
  const auto witness = hcs::WitnessReference(hcs::ElementType::Hexahedron, xi);
  rules[0] = witness.get();
  p.Objective->SetCellRules(rules.data());
  const long long node = (1LL * (n + 1) + 1) * (n + 1) + 1; // the centre: 8 cells
  const double* x0 = p.Mesh.Points.data() + 3 * node;
  const hcs::NodeStencil stencil(*p.Objective, node, x0);
  EXPECT_EQ(stencil.NumberOfTerms(), 7 * 35 + 36);
  const double x[3] = { x0[0] + 0.03, x0[1] - 0.02, x0[2] + 0.01 };
  const double value = p.Objective->Value(node, x);
  EXPECT_NEAR(stencil.Value(x), value, 1e-12 * value);
  p.Objective->SetCellRules(nullptr);
  EXPECT_GT(std::abs(p.Objective->Value(node, x) - value), 1e-9 * value); // the rules matter
  p.Objective->SetCellRules(rules.data());
  double g[3], H[9];
  stencil.Derivatives(x, g, H);
  const double h = 1e-6;
  for (int i = 0; i < 3; ++i)
  {
    double xp[3] = { x[0], x[1], x[2] };
    double xm[3] = { x[0], x[1], x[2] };
    xp[i] += h;
    xm[i] -= h;
    EXPECT_NEAR(
      g[i], (stencil.Value(xp) - stencil.Value(xm)) / (2 * h), 1e-6 * (1 + std::abs(g[i])));
    double gp[3], gm[3], unused[9];
    stencil.Derivatives(xp, gp, unused);
    stencil.Derivatives(xm, gm, unused);
    for (int j = 0; j < 3; ++j)
    {
      EXPECT_NEAR(H[3 * i + j], (gp[j] - gm[j]) / (2 * h), 1e-5 * (1 + std::abs(H[3 * i + j])));
    }
  }
}
