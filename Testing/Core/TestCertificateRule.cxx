// The objective's rule for cells the certificate does not prove valid (hcsCertificateRule.h):
// exact for the polynomials it must integrate (closed forms), the certificate's lattice among
// its points, the fold's witness found where a brute-force scan finds the determinant negative,
// and the element objective's derivatives with these rules against finite differences.
#include "hcsCertificateRule.h"
#include "hcsDistortion.h"
#include "hcsHierarchicalSmoother.h"
#include "hcsJacobianValidity.h"
#include "hcsReferenceElement.h"
#include "hcsRegularization.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

using namespace hcs;

namespace
{

// Integral of r^a s^b t^c over the master element: the unit cube, or VTK's wedge (the triangle
// r, s >= 0, r + s <= 1 times t in [0, 1]); a, b, c in {0, 1}, a + b <= 1 on the triangle.
double MonomialIntegral(ElementType type, int a, int b, int c)
{
  const double t = 1.0 / (c + 1);
  if (type == ElementType::Hexahedron)
  {
    return t / ((a + 1) * (b + 1));
  }
  return (a + b == 0 ? 0.5 : 1.0 / 6.0) * t;
}

TEST(CertificateRule, IntegratesTheBilinearMonomialsExactly)
{
  for (ElementType type : { ElementType::Hexahedron, ElementType::Wedge })
  {
    const QuadratureRule rule = CertificateQuadrature(type);
    for (int a = 0; a <= 1; ++a)
    {
      for (int b = 0; b <= 1; ++b)
      {
        for (int c = 0; c <= 1; ++c)
        {
          if (type == ElementType::Wedge && a + b > 1)
          {
            continue;
          }
          double sum = 0.0;
          for (int q = 0; q < rule.NumberOfPoints(); ++q)
          {
            const double* x = &rule.Points[static_cast<std::size_t>(3 * q)];
            sum += rule.Weights[static_cast<std::size_t>(q)] * std::pow(x[0], a) *
                   std::pow(x[1], b) * std::pow(x[2], c);
          }
          EXPECT_NEAR(sum, MonomialIntegral(type, a, b, c), 1e-14)
            << ElementTypeName(type) << " r^" << a << " s^" << b << " t^" << c;
        }
      }
    }
  }
}

TEST(CertificateRule, SamplesEveryPointOfTheCertificate)
{
  for (ElementType type : { ElementType::Hexahedron, ElementType::Wedge })
  {
    const QuadratureRule rule = CertificateQuadrature(type);
    const BezierSpace space = JacobianDeterminantSpace(type);
    // Default points plus the lattice, the shared corners once: 16 + 27 - 8, 12 + 9 - 6.
    EXPECT_EQ(rule.NumberOfPoints(), type == ElementType::Hexahedron ? 35 : 15);
    for (int k = 0; k < space.NumberOfCoefficients(); ++k)
    {
      const double* x = space.LatticePoint(k);
      bool found = false;
      for (int q = 0; q < rule.NumberOfPoints() && !found; ++q)
      {
        const double* p = &rule.Points[static_cast<std::size_t>(3 * q)];
        found = std::abs(p[0] - x[0]) + std::abs(p[1] - x[1]) + std::abs(p[2] - x[2]) < 1e-14;
      }
      EXPECT_TRUE(found) << ElementTypeName(type) << " lattice point " << k;
    }
  }
  // The types whose samples decide keep their rule.
  for (ElementType type :
    { ElementType::Triangle, ElementType::Quadrilateral, ElementType::Tetrahedron })
  {
    EXPECT_EQ(&CertificateReference(type), &ReferenceElement::Get(type));
  }
}

// det D(phi) of a trilinear hexahedron at master point (r, s, t), written out from the
// trilinear map (independent of the reference element's shape functions).
double TrilinearDeterminant(const std::vector<double>& X, double r, double s, double t)
{
  const int corner[8][3] = { { 0, 0, 0 },
    { 1, 0, 0 },
    { 1, 1, 0 },
    { 0, 1, 0 },
    { 0, 0, 1 },
    { 1, 0, 1 },
    { 1, 1, 1 },
    { 0, 1, 1 } };
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 8; ++i)
  {
    const double f[3] = {
      corner[i][0] ? r : 1 - r, corner[i][1] ? s : 1 - s, corner[i][2] ? t : 1 - t
    };
    const double d[3] = {
      corner[i][0] ? 1.0 : -1.0, corner[i][1] ? 1.0 : -1.0, corner[i][2] ? 1.0 : -1.0
    };
    const double grad[3] = { d[0] * f[1] * f[2], f[0] * d[1] * f[2], f[0] * f[1] * d[2] };
    for (int row = 0; row < 3; ++row)
    {
      for (int col = 0; col < 3; ++col)
      {
        J(row, col) += X[static_cast<std::size_t>(3 * i + row)] * grad[col];
      }
    }
  }
  return J.determinant();
}

// A unit cube with jittered corners that is positive at every point of the certificate rule but
// negative somewhere on a fine grid (the stall of issue 8: a cell the objective cannot see).
std::vector<double> BlindFoldedHexahedron()
{
  const ReferenceElement& rule = CertificateReference(ElementType::Hexahedron);
  const double* master = ReferenceElement::Get(ElementType::Hexahedron).MasterNodes();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.6, 0.6);
  for (int trial = 0; trial < 200000; ++trial)
  {
    std::vector<double> X(master, master + 24);
    for (double& x : X)
    {
      x += jitter(rng);
    }
    bool blind = true;
    for (int q = 0; q < rule.NumberOfQuadraturePoints() && blind; ++q)
    {
      const double* p = rule.QuadraturePoint(q);
      blind = TrilinearDeterminant(X, p[0], p[1], p[2]) > 0.0;
    }
    double minimum = 1.0;
    for (int i = 0; i <= 20 && blind; ++i)
    {
      for (int j = 0; j <= 20; ++j)
      {
        for (int k = 0; k <= 20; ++k)
        {
          minimum = std::min(minimum, TrilinearDeterminant(X, i / 20.0, j / 20.0, k / 20.0));
        }
      }
    }
    if (blind && minimum < -1e-3)
    {
      return X;
    }
  }
  return {};
}

TEST(CertificateRule, FindsTheFoldTheRuleCannotSee)
{
  const std::vector<double> X = BlindFoldedHexahedron();
  ASSERT_EQ(X.size(), 24u) << "no blind folded hexahedron found";
  const ReferenceElement& rule = CertificateReference(ElementType::Hexahedron);
  // The certificate agrees that the cell is not valid.
  EXPECT_NE(JacobianValidity::Get(ElementType::Hexahedron).Certify(X.data()).Verdict,
    JacobianVerdict::Valid);
  double xi[3] = { -1, -1, -1 };
  const double witness = FindFoldWitness(rule, X.data(), xi);
  ASSERT_LT(witness, 0.0);
  for (double c : xi)
  {
    EXPECT_GE(c, 0.0);
    EXPECT_LE(c, 1.0);
  }
  // det S = det D(phi_P) / det D(phi_I); the ideal cube of unit volume has det D(phi_I) = 1.
  EXPECT_NEAR(witness, TrilinearDeterminant(X, xi[0], xi[1], xi[2]), 1e-12);
  // A cell the rule already sees folded needs no witness.
  std::vector<double> inverted(X); // the cell mirrored in x: negative where X is positive
  for (int i = 0; i < 8; ++i)
  {
    inverted[static_cast<std::size_t>(3 * i)] = -X[static_cast<std::size_t>(3 * i)];
  }
  EXPECT_EQ(FindFoldWitness(rule, inverted.data(), xi), std::numeric_limits<double>::infinity());
}

TEST(CertificateRule, WitnessRuleKeepsTheIdealMeasureAndSeesTheFold)
{
  const std::vector<double> X = BlindFoldedHexahedron();
  ASSERT_EQ(X.size(), 24u);
  double xi[3];
  ASSERT_LT(FindFoldWitness(CertificateReference(ElementType::Hexahedron), X.data(), xi), 0.0);
  const auto witness = WitnessReference(ElementType::Hexahedron, xi);
  const ReferenceElement& standard = ReferenceElement::Get(ElementType::Hexahedron);
  // The same ideal element (unit volume), the weights a partition of it.
  for (int i = 0; i < 24; ++i)
  {
    EXPECT_NEAR(witness->IdealNodes()[i], standard.IdealNodes()[i], 1e-14);
  }
  double sum = 0.0;
  double minimum = std::numeric_limits<double>::infinity();
  for (int q = 0; q < witness->NumberOfQuadraturePoints(); ++q)
  {
    sum += witness->Weight(q);
    const double* p = witness->QuadraturePoint(q);
    minimum = std::min(minimum, TrilinearDeterminant(X, p[0], p[1], p[2]));
  }
  EXPECT_NEAR(sum, 1.0, 1e-14);
  EXPECT_LT(minimum, 0.0); // the witness rule samples the fold
}

// Fourth-order central differences of the element objective and of its analytic gradient.
void ExpectDerivativesMatchFiniteDifferences(const ReferenceElement& ref,
  const std::vector<double>& X0,
  double delta)
{
  const double h = 1e-5;
  for (int a = 0; a < ref.NumberOfNodes(); ++a)
  {
    double g[3], H[9];
    ElementObjectiveNodeDerivatives(ref, X0.data(), a, delta, g, H);
    for (int k = 0; k < 3; ++k)
    {
      auto shifted = [&](double t)
      {
        std::vector<double> X = X0;
        X[static_cast<std::size_t>(3 * a + k)] += t;
        return X;
      };
      auto value = [&](double t) { return ElementObjective(ref, shifted(t).data(), delta); };
      const double numeric =
        (8.0 * (value(h) - value(-h)) - (value(2 * h) - value(-2 * h))) / (12.0 * h);
      EXPECT_NEAR(g[k], numeric, 1e-6 * std::max(1.0, std::abs(numeric))) << "node " << a;
      double gp[3], gm[3], unused[9];
      ElementObjectiveNodeDerivatives(ref, shifted(h).data(), a, delta, gp, unused);
      ElementObjectiveNodeDerivatives(ref, shifted(-h).data(), a, delta, gm, unused);
      for (int j = 0; j < 3; ++j)
      {
        const double column = (gp[j] - gm[j]) / (2 * h);
        EXPECT_NEAR(H[3 * j + k], column, 1e-5 * std::max(1.0, std::abs(column))) << "node " << a;
      }
    }
  }
}

TEST(CertificateRule, ObjectiveDerivativesMatchFiniteDifferences)
{
  const std::vector<double> X = BlindFoldedHexahedron();
  ASSERT_EQ(X.size(), 24u);
  double xi[3];
  ASSERT_LT(FindFoldWitness(CertificateReference(ElementType::Hexahedron), X.data(), xi), 0.0);
  const auto witness = WitnessReference(ElementType::Hexahedron, xi);
  // The folded cell itself (delta keeps the objective finite at the negative points).
  ExpectDerivativesMatchFiniteDifferences(CertificateReference(ElementType::Hexahedron), X, 0.05);
  ExpectDerivativesMatchFiniteDifferences(*witness, X, 0.05);
  // A valid wedge with the certificate rule.
  const ReferenceElement& wedge = CertificateReference(ElementType::Wedge);
  std::vector<double> W(wedge.IdealNodes(), wedge.IdealNodes() + 18);
  W[0] += 0.1;
  W[10] -= 0.07;
  ExpectDerivativesMatchFiniteDifferences(wedge, W, 1e-3);
}

// A cell folded between the samples of its rule is tangled: the automatic delta is that of a
// tangled mesh (at least Escobar's epsilon), not the 1e-9 of a valid one, whose barrier the fold
// could not cross. A mesh of the one blind cell (every node a CAD vertex), sweep 0 only: the
// history's Delta is the relative delta the first sweep would use.
TEST(CertificateRule, FoldBetweenTheSamplesKeepsTheDeltaOfATangledMesh)
{
  const std::vector<double> X = BlindFoldedHexahedron();
  ASSERT_EQ(X.size(), 24u) << "no blind folded hexahedron found";
  SmoothingMesh mesh;
  mesh.Dimension = 3;
  mesh.Points = X;
  for (long long n = 0; n < 8; ++n)
  {
    mesh.NodeDimension.push_back(0);
    mesh.NodeTag.push_back(static_cast<int>(n) + 1);
    mesh.NodeParameters.insert(mesh.NodeParameters.end(), { 0.0, 0.0 });
    mesh.CellConnectivity.push_back(n);
  }
  mesh.CellOffsets = { 0, 8 };
  mesh.CellTypes = { ElementType::Hexahedron };
  SmootherOptions options;
  options.MaximumSweeps = 0;
  const SmootherResult result = HierarchicalSmoother(nullptr, options).Run(mesh);
  ASSERT_TRUE(result.Message.find("inverted") != std::string::npos || result.Message.empty())
    << result.Message;
  ASSERT_EQ(result.History.size(), 1u);
  EXPECT_EQ(result.History[0].InvertedCount, 1);
  EXPECT_GE(result.History[0].Delta, AutomaticDeltaOptions().Epsilon);
}

} // namespace
