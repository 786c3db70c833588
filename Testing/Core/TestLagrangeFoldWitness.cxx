// The fold's witness of Lagrange cells (hcsLagrangeFoldWitness.h): found where closed forms put
// the minimum of det J, its value the determinant of the interpolated map there (finite
// differences of the positions, not the shape-function gradients the search uses), and the
// blended rule a consistent rule (an affine cell has the same objective with it).
#include "hcsCertificateRule.h"
#include "hcsDistortion.h"
#include "hcsJacobianValidity.h"
#include "hcsLagrangeFoldWitness.h"
#include "hcsReferenceElement.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <vector>

using namespace hcs;

namespace
{

using Map = std::function<Eigen::Vector3d(const Eigen::Vector3d&)>;

// The nodes of an order-p cell placed by a polynomial map of the cell's space: the Lagrange
// interpolant is then the map itself, and so is its Jacobian.
std::vector<double> NodesOf(const ReferenceElement& ref, const Map& map)
{
  const int dim = ref.Dimension();
  std::vector<double> X;
  for (int i = 0; i < ref.NumberOfNodes(); ++i)
  {
    Eigen::Vector3d xi = Eigen::Vector3d::Zero();
    for (int c = 0; c < dim; ++c)
    {
      xi(c) = ref.MasterNodes()[dim * i + c];
    }
    const Eigen::Vector3d x = map(xi);
    X.insert(X.end(), x.data(), x.data() + dim);
  }
  return X;
}

// det of the Jacobian of the interpolated map at xi by central differences of the positions
// sum_i N_i(xi) x_i (shape-function values only), sign-corrected like the certificate.
double DeterminantByDifferences(const ReferenceElement& ref, const double* X, const double* xi)
{
  const int dim = ref.Dimension();
  std::vector<double> N(static_cast<std::size_t>(ref.NumberOfNodes()));
  auto position = [&](const double* at)
  {
    ref.EvaluateShapeFunctions(at, N.data(), nullptr);
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int i = 0; i < ref.NumberOfNodes(); ++i)
    {
      for (int c = 0; c < dim; ++c)
      {
        x(c) += N[static_cast<std::size_t>(i)] * X[dim * i + c];
      }
    }
    return x;
  };
  const double h = 1e-6;
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
  for (int c = 0; c < dim; ++c)
  {
    double plus[3] = { xi[0], xi[1], dim == 3 ? xi[2] : 0.0 };
    double minus[3] = { xi[0], xi[1], dim == 3 ? xi[2] : 0.0 };
    plus[c] += h;
    minus[c] -= h;
    const Eigen::Vector3d d = (position(plus) - position(minus)) / (2 * h);
    for (int r = 0; r < dim; ++r)
    {
      J(r, c) = d(r);
    }
  }
  return JacobianValidity::Get(ref.Type(), ref.Order()).Orientation() * J.determinant();
}

double SmallestLatticeSample(const ReferenceElement& ref, const double* X)
{
  const JacobianValidity& validity = JacobianValidity::Get(ref.Type(), ref.Order());
  std::vector<double> samples(static_cast<std::size_t>(validity.NumberOfSamples()));
  validity.Samples(X, samples.data());
  return *std::min_element(samples.begin(), samples.end());
}

} // namespace

// z = zeta ((xi - 0.3)^2 - 0.005): det J negative only in a band around xi = 0.3, between the
// objective's samples of an order-2 hexahedron (nodes at 0, 1/2, 1, Gauss points at 0.113,
// 0.5, 0.887) and between the certificate's lattice points (k / 5).
TEST(LagrangeFoldWitness, FindsTheClosedFormMinimumBetweenTheSamples)
{
  const ReferenceElement& ref = ReferenceElement::Get(ElementType::Hexahedron, 2);
  const std::vector<double> X = NodesOf(ref,
    [](const Eigen::Vector3d& p)
    {
      const double g = (p(0) - 0.3) * (p(0) - 0.3) - 0.005;
      return Eigen::Vector3d(p(0), p(1), p(2) * g);
    });
  ASSERT_GT(ElementMinimumDeterminant(ref, X.data()), 0.0) << "the objective must be blind";
  ASSERT_GT(SmallestLatticeSample(ref, X.data()), 0.0);
  double xi[3] = { -1, -1, -1 };
  const double value = FindLagrangeFoldWitness(ref, X.data(), xi);
  EXPECT_NEAR(value, -0.005, 1e-4);
  EXPECT_NEAR(xi[0], 0.3, 0.01);
  EXPECT_NEAR(value, DeterminantByDifferences(ref, X.data(), xi), 1e-8);
}

// A cell whose own samples see the fold (det J = 1 - 8 xi (1 - xi) is -1 at the nodes
// xi = 1/2) gets no witness.
TEST(LagrangeFoldWitness, NoWitnessWhenTheSamplesSeeTheFold)
{
  const ReferenceElement& ref = ReferenceElement::Get(ElementType::Hexahedron, 2);
  const std::vector<double> X = NodesOf(ref,
    [](const Eigen::Vector3d& p)
    { return Eigen::Vector3d(p(0), p(1), p(2) * (1 - 8 * p(0) * (1 - p(0)))); });
  double xi[3] = { -1, -1, -1 };
  EXPECT_EQ(FindLagrangeFoldWitness(ref, X.data(), xi), std::numeric_limits<double>::infinity());
  EXPECT_EQ(xi[0], -1);
}

// A cubic tetrahedron with z = zeta (1 + gamma xi eta): det J = 1 + gamma xi eta, smallest at
// xi = eta = 1/2, zeta = 0, on an edge of the simplex (the search must stay inside it), negative
// there and positive at the nodes (xi eta <= 2/9 at the nodes of order 3).
TEST(LagrangeFoldWitness, StaysInsideTheSimplexOfACubicTetrahedron)
{
  const ReferenceElement& ref = ReferenceElement::Get(ElementType::Tetrahedron, 3);
  const double gamma = -4.3;
  const std::vector<double> X = NodesOf(ref,
    [&](const Eigen::Vector3d& p)
    { return Eigen::Vector3d(p(0), p(1), p(2) * (1 + gamma * p(0) * p(1))); });
  ASSERT_GT(ElementMinimumDeterminant(ref, X.data()), 0.0) << "the objective must be blind";
  double xi[3] = { -1, -1, -1 };
  const double value = FindLagrangeFoldWitness(ref, X.data(), xi);
  EXPECT_LT(value, 0.0);
  EXPECT_NEAR(value, DeterminantByDifferences(ref, X.data(), xi), 1e-8);
  EXPECT_LE(xi[0] + xi[1] + xi[2], 1.0 + 1e-12);
  EXPECT_GE(std::min({ xi[0], xi[1], xi[2] }), 0.0);
  EXPECT_NEAR(xi[0], 0.5, 0.03);
  EXPECT_NEAR(xi[1], 0.5, 0.03);
  EXPECT_NEAR(xi[2], 0.0, 0.03);
  // The ideal's orientation scales det J by a positive constant: the closed form at xi.
  const double identity = DeterminantByDifferences(
    ref, NodesOf(ref, [](const Eigen::Vector3d& p) { return p; }).data(), xi);
  EXPECT_NEAR(value / identity, 1 + gamma * xi[0] * xi[1], 1e-6);
}

// Random curved cells of every family: the witness is a point of the element whose determinant
// is the returned value and no larger than any lattice sample.
TEST(LagrangeFoldWitness, ValueIsTheDeterminantAtTheWitnessForEveryFamily)
{
  std::mt19937 random(11);
  std::uniform_real_distribution<double> noise(-0.05, 0.05);
  for (ElementType type : { ElementType::Triangle,
         ElementType::Quadrilateral,
         ElementType::Tetrahedron,
         ElementType::Hexahedron,
         ElementType::Wedge })
  {
    for (int order = 2; order <= 4; ++order)
    {
      const ReferenceElement& ref = ReferenceElement::Get(type, order);
      std::vector<double> X(
        ref.IdealNodes(), ref.IdealNodes() + ref.NumberOfNodes() * ref.Dimension());
      for (double& x : X)
      {
        x += noise(random) / (order * order); // curved, positive at the samples
      }
      double xi[3] = { 0, 0, 0 };
      const double value = FindLagrangeFoldWitness(ref, X.data(), xi);
      ASSERT_LT(value, std::numeric_limits<double>::infinity())
        << "type " << int(type) << " order " << order << " min det "
        << ElementMinimumDeterminant(ref, X.data());
      EXPECT_LE(value, SmallestLatticeSample(ref, X.data()))
        << "type " << int(type) << " order " << order;
      EXPECT_NEAR(value, DeterminantByDifferences(ref, X.data(), xi), 1e-6 * (1 + std::abs(value)))
        << "type " << int(type) << " order " << order;
    }
  }
  double xi[3] = { 0, 0, 0 };
  const ReferenceElement& linear = ReferenceElement::Get(ElementType::Hexahedron);
  const std::vector<double> X(linear.IdealNodes(), linear.IdealNodes() + 24);
  EXPECT_EQ(FindLagrangeFoldWitness(linear, X.data(), xi), std::numeric_limits<double>::infinity());
}

// The blended rule: one more point, the witness, with WitnessShare of the weight; an affine cell
// (the same S everywhere) has the same objective with it as with the default rule.
TEST(LagrangeFoldWitness, BlendedRuleIsConsistent)
{
  const double xi[3] = { 0.3, 0.2, 0.1 };
  const std::vector<double> A = { 1.2, 0.3, -0.1, 0.1, 0.8, 0.2, 0.05, -0.2, 1.1 };
  for (ElementType type : { ElementType::Tetrahedron, ElementType::Hexahedron, ElementType::Wedge })
  {
    const ReferenceElement& standard = ReferenceElement::Get(type, 3);
    const auto blended = LagrangeWitnessReference(type, 3, xi);
    ASSERT_EQ(blended->NumberOfQuadraturePoints(), standard.NumberOfQuadraturePoints() + 1);
    const int last = blended->NumberOfQuadraturePoints() - 1;
    for (int c = 0; c < 3; ++c)
    {
      EXPECT_EQ(blended->QuadraturePoint(last)[c], xi[c]);
    }
    EXPECT_NEAR(blended->Weight(last), WitnessShare, 1e-14);
    EXPECT_EQ(blended->NumberOfSamplePoints(), standard.NumberOfSamplePoints());
    std::vector<double> X;
    for (int i = 0; i < standard.NumberOfNodes(); ++i)
    {
      const Eigen::Map<const Eigen::Matrix3d> M(A.data());
      const Eigen::Vector3d x =
        M * Eigen::Map<const Eigen::Vector3d>(standard.IdealNodes() + 3 * i);
      X.insert(X.end(), x.data(), x.data() + 3);
    }
    const double expected = ElementObjective(standard, X.data(), 1e-3);
    EXPECT_NEAR(ElementObjective(*blended, X.data(), 1e-3), expected, 1e-12 * expected);
  }
}
