// The element objective with an exponent p (f_e = 1/p sum_q W_q |eta*_q - 1|^p, the minimum-quality
// option of SmootherOptions::DistortionExponent): its closed-form node derivatives against
// central finite differences on every element type, valid and inverted, the value against the
// sum written out from the point-wise measure, p = 2 against the paper's objective bit for bit,
// and NodeStencil with an exponent against LocalObjective and against its own finite
// differences.
#include "TestHierarchicalSmootherGeometry.h"

#include "hcsDistortion.h"
#include "hcsDistortionTestUtilities.h"
#include "hcsHierarchicalSmoother.h"
#include "hcsLocalObjective.h"
#include "hcsNodeStencil.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace hcs;
using namespace hcs::testing;

namespace
{

constexpr double Exponents[] = { 3.0, 4.0, 7.5 };

// 1/p sum_q W_q |eta*(S_q) - 1|^p from the point-wise measure (no DistortionPenalty).
double WrittenOut(const ReferenceElement& ref, const double* X, double delta, double p)
{
  double f = 0.0;
  for (int q = 0; q < ref.NumberOfQuadraturePoints(); ++q)
  {
    const double eta = ref.Dimension() == 2
                         ? PointwiseDistortion<2>(QuadratureJacobian<2>(ref, X, q), delta)
                         : PointwiseDistortion<3>(QuadratureJacobian<3>(ref, X, q), delta);
    f += ref.Weight(q) * std::pow(std::abs(eta - 1.0), p) / p;
  }
  return f;
}

// Central difference of the value (gradient) and of the gradient (Hessian) at node a, coordinate
// k, against the closed forms; tolerance relative to the largest entry.
void CheckNode(const ReferenceElement& ref,
  const std::vector<double>& X0,
  int a,
  double delta,
  double p)
{
  const int dim = ref.Dimension();
  double g[3], H[9];
  const double f = ElementObjectiveNodeDerivatives(ref, X0.data(), a, delta, g, H, p);
  ASSERT_TRUE(std::isfinite(f));
  EXPECT_NEAR(f, ElementObjective(ref, X0.data(), delta, p), 1e-12 * std::abs(f));
  double gScale = 1e-12, hScale = 1e-12;
  for (int k = 0; k < dim; ++k)
  {
    gScale = std::max(gScale, std::abs(g[k]));
    for (int j = 0; j < dim; ++j)
    {
      hScale = std::max(hScale, std::abs(H[dim * k + j]));
    }
  }
  double size = 0.0;
  for (int k = 0; k < dim; ++k)
  {
    size += (X0[k] - X0[dim + k]) * (X0[k] - X0[dim + k]);
  }
  const double h = 1e-5 * std::sqrt(size);
  for (int k = 0; k < dim; ++k)
  {
    auto at = [&](double t)
    {
      std::vector<double> X = X0;
      X[a * dim + k] += t;
      return X;
    };
    const std::vector<double> p1 = at(h), m1 = at(-h), p2 = at(2 * h), m2 = at(-2 * h);
    auto value = [&](const std::vector<double>& X)
    { return ElementObjective(ref, X.data(), delta, p); };
    const double numeric = (8.0 * (value(p1) - value(m1)) - (value(p2) - value(m2))) / (12.0 * h);
    EXPECT_NEAR(g[k], numeric, 1e-6 * gScale) << "gradient " << k;
    double gp1[3], gm1[3], gp2[3], gm2[3], unused[9];
    ElementObjectiveNodeDerivatives(ref, p1.data(), a, delta, gp1, unused, p);
    ElementObjectiveNodeDerivatives(ref, m1.data(), a, delta, gm1, unused, p);
    ElementObjectiveNodeDerivatives(ref, p2.data(), a, delta, gp2, unused, p);
    ElementObjectiveNodeDerivatives(ref, m2.data(), a, delta, gm2, unused, p);
    for (int j = 0; j < dim; ++j)
    {
      const double column = (8.0 * (gp1[j] - gm1[j]) - (gp2[j] - gm2[j])) / (12.0 * h);
      EXPECT_NEAR(H[dim * j + k], column, 1e-6 * hScale) << "Hessian " << j << "," << k;
    }
  }
}

} // namespace

TEST(DistortionExponent, NodeDerivativesMatchFiniteDifferences)
{
  std::mt19937 rng(31);
  for (const ElementType type : AllElementTypes)
  {
    const ReferenceElement& ref = ReferenceElement::Get(type);
    SCOPED_TRACE(ElementTypeName(type));
    for (const bool inverted : { false, true })
    {
      const std::vector<double> X = RandomElement(ref, inverted, rng);
      const double measure = std::abs(ElementMeasure(ref, X.data()));
      const double delta = (inverted ? 0.3 : 1e-3) * measure;
      for (const double p : Exponents)
      {
        SCOPED_TRACE(p);
        for (int a = 0; a < ref.NumberOfNodes(); ++a)
        {
          CheckNode(ref, X, a, delta, p);
        }
      }
    }
  }
}

TEST(DistortionExponent, ValueIsThePowerSumAndTwoIsThePapersObjective)
{
  std::mt19937 rng(7);
  for (const ElementType type : AllElementTypes)
  {
    const ReferenceElement& ref = ReferenceElement::Get(type);
    SCOPED_TRACE(ElementTypeName(type));
    const std::vector<double> X = RandomElement(ref, false, rng);
    const double delta = 1e-3 * ElementMeasure(ref, X.data());
    for (const double p : Exponents)
    {
      const double f = ElementObjective(ref, X.data(), delta, p);
      EXPECT_NEAR(f, WrittenOut(ref, X.data(), delta, p), 1e-12 * f);
    }
    // p = 2, given explicitly, is the default objective, to the bit.
    EXPECT_EQ(ElementObjective(ref, X.data(), delta, 2.0), ElementObjective(ref, X.data(), delta));
    double g2[3], H2[9], g[3], H[9];
    const double f2 = ElementObjectiveNodeDerivatives(ref, X.data(), 0, delta, g2, H2, 2.0);
    const double f = ElementObjectiveNodeDerivatives(ref, X.data(), 0, delta, g, H);
    EXPECT_EQ(f2, f);
    for (int k = 0; k < 9 && k < ref.Dimension() * ref.Dimension(); ++k)
    {
      EXPECT_EQ(H2[k], H[k]);
    }
    // A higher power weights a distorted element's points more: |e|^p / p of the worst point
    // grows with p once |e| > 1, so the ranking of elements changes; at least the value must
    // differ from p = 2.
    EXPECT_NE(ElementObjective(ref, X.data(), delta, 4.0), f);
  }
}

// The stencil of a visit with an exponent: equal to LocalObjective (gather and evaluate the cells)
// with the same exponent, and its derivatives equal to central differences of its own value.
TEST(DistortionExponent, NodeStencilMatchesLocalObjectiveAndFiniteDifferences)
{
  std::mt19937 rng(13);
  for (const bool tetrahedra : { true, false })
  {
    SCOPED_TRACE(tetrahedra ? "tetrahedra" : "hexahedra");
    const int n = 3;
    SmoothingMesh mesh = hcs_test::MakeCubeMesh(n, tetrahedra);
    std::uniform_real_distribution<double> jitter(-0.25 / n, 0.25 / n);
    for (double& x : mesh.Points)
    {
      x += jitter(rng);
    }
    const SmoothingTopology topology = SmoothingTopology::Build(mesh);
    LocalObjective objective(mesh, topology, mesh.Points.data(), nullptr);
    objective.SetDelta(1e-4 / (n * n * n));
    const long long node = (1LL * (n + 1) + 1) * (n + 1) + 1; // interior
    const double* x0 = mesh.Points.data() + 3 * node;
    for (const double p : Exponents)
    {
      SCOPED_TRACE(p);
      objective.SetExponent(p);
      const NodeStencil stencil(objective, node, x0);
      const double x[3] = { x0[0] + 0.03 / n, x0[1] - 0.02 / n, x0[2] + 0.01 / n };
      double g[3], H[9], gd[3], Hd[9];
      const double f = stencil.Derivatives(x, g, H);
      const double fd = objective.Derivatives(node, x, gd, Hd);
      EXPECT_NEAR(f, fd, 1e-11 * fd);
      EXPECT_NEAR(stencil.Value(x), objective.Value(node, x), 1e-11 * fd);
      double scale = 0.0;
      for (int k = 0; k < 9; ++k)
      {
        scale = std::max(scale, std::abs(Hd[k]));
      }
      for (int k = 0; k < 3; ++k)
      {
        EXPECT_NEAR(g[k], gd[k], 1e-10 * scale / n);
      }
      for (int k = 0; k < 9; ++k)
      {
        EXPECT_NEAR(H[k], Hd[k], 1e-10 * scale);
      }
      const double h = 1e-6 / n;
      for (int i = 0; i < 3; ++i)
      {
        double xp[3] = { x[0], x[1], x[2] };
        double xm[3] = { x[0], x[1], x[2] };
        xp[i] += h;
        xm[i] -= h;
        EXPECT_NEAR(g[i], (stencil.Value(xp) - stencil.Value(xm)) / (2 * h), 1e-6 * scale / n);
        double gp[3], gm[3], unused[9];
        stencil.Derivatives(xp, gp, unused);
        stencil.Derivatives(xm, gm, unused);
        for (int j = 0; j < 3; ++j)
        {
          EXPECT_NEAR(H[3 * i + j], (gp[j] - gm[j]) / (2 * h), 1e-5 * scale);
        }
      }
    }
  }
}

TEST(DistortionExponent, SmootherRejectsExponentsOutsideItsRange)
{
  const hcs_test::AnalyticModel model = hcs_test::MakeUnitCubeModel();
  for (const double p : { 1.5, 65.0, std::nan("") })
  {
    SmoothingMesh mesh = hcs_test::MakeCubeMesh(2);
    const SmoothingMesh input = mesh;
    SmootherOptions options;
    options.DistortionExponent = p;
    const SmootherResult result = HierarchicalSmoother(&model, options).Run(mesh);
    EXPECT_TRUE(result.History.empty());
    EXPECT_NE(result.Message.find("DistortionExponent"), std::string::npos) << result.Message;
    EXPECT_EQ(mesh.Points, input.Points);
  }
}
