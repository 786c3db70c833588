// Lagrange reference elements and the distortion of curved elements, against closed forms:
// - a straight-sided element of order p is its linear element: the same S everywhere, and for
//   affine elements the same distortion, quality and objective;
// - curved elements whose map is a known polynomial have their determinant and measure;
// - the ideal Lagrange element (moved, rotated, scaled) has quality 1;
// - node derivatives of the element objective match finite differences for every family and
//   order 2..4, on valid and tangled curved elements;
// - an element folded between its corners (a mid-edge node pushed across) is inverted.
#include "hcsDistortion.h"
#include "hcsDistortionTestUtilities.h"
#include "hcsLagrangeBasis.h"
#include "hcsReferenceElement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <string>

namespace
{
using namespace hcs;
using namespace hcs::testing;

const ElementType Families[] = { ElementType::Triangle,
  ElementType::Quadrilateral,
  ElementType::Tetrahedron,
  ElementType::Hexahedron,
  ElementType::Wedge };

using Map = std::function<Eigen::Vector3d(const double* xi)>;

// Node coordinates of the Lagrange element whose nodes are F(master node).
std::vector<double> NodesOfMap(const ReferenceElement& ref, const Map& F)
{
  const int dim = ref.Dimension();
  std::vector<double> X;
  for (int n = 0; n < ref.NumberOfNodes(); ++n)
  {
    const Eigen::Vector3d x = F(ref.MasterNodes() + n * dim);
    for (int c = 0; c < dim; ++c)
      X.push_back(x[c]);
  }
  return X;
}

// The linear element's map x(xi) = sum_i N_i(xi) X_i.
Map LinearMap(const ReferenceElement& linear, const std::vector<double>& X)
{
  return [&linear, X](const double* xi)
  {
    const int dim = linear.Dimension();
    std::vector<double> N(linear.NumberOfNodes());
    linear.EvaluateShapeFunctions(xi, N.data(), nullptr);
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int i = 0; i < linear.NumberOfNodes(); ++i)
      for (int c = 0; c < dim; ++c)
        x[c] += N[i] * X[i * dim + c];
    return x;
  };
}

std::string Name(const ReferenceElement& ref)
{
  return std::string(ElementTypeName(ref.Type())) + " order " + std::to_string(ref.Order());
}

TEST(LagrangeElement, WeightsAreNormalisedAndTheIdealElementHasQualityOne)
{
  std::mt19937 rng(1);
  for (ElementType type : Families)
  {
    for (int p = 2; p <= 4; ++p)
    {
      const ReferenceElement& ref = ReferenceElement::Get(type, p);
      SCOPED_TRACE(Name(ref));
      EXPECT_EQ(ref.Order(), p);
      EXPECT_EQ(ref.NumberOfSamplePoints(), ref.NumberOfNodes());
      double sum = 0.0;
      for (int q = 0; q < ref.NumberOfQuadraturePoints(); ++q)
      {
        EXPECT_GT(ref.Weight(q), 0.0);
        sum += ref.Weight(q);
      }
      EXPECT_NEAR(sum, 1.0, 1e-14);
      const int dim = ref.Dimension();
      const std::vector<double> ideal = IdealNodes(ref);
      EXPECT_NEAR(ElementMeasure(ref, ideal.data()), 1.0, 1e-13);
      for (int trial = 0; trial < 3; ++trial)
      {
        Eigen::VectorXd t = Eigen::VectorXd::Random(dim) * 10.0;
        const std::vector<double> X = Transform(ideal, dim, RandomRotation(dim, rng), 0.37, t);
        const ElementQuality quality = EvaluateElementQuality(ref, X.data());
        EXPECT_FALSE(quality.Inverted);
        EXPECT_NEAR(quality.Quality, 1.0, 1e-12);
        EXPECT_NEAR(quality.MinimumScaledJacobian, 1.0, 1e-12);
        EXPECT_NEAR(ElementObjective(ref, X.data(), 0.0), 0.0, 1e-20);
      }
    }
  }
}

TEST(LagrangeElement, StraightSidedElementIsItsLinearElement)
{
  std::mt19937 rng(2);
  for (ElementType type : Families)
  {
    const ReferenceElement& linear = ReferenceElement::Get(type);
    const int dim = linear.Dimension();
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
      idealInverse(linear.IdealInverseJacobian(0), dim, dim);
    for (int p = 2; p <= 4; ++p)
    {
      const ReferenceElement& ref = ReferenceElement::Get(type, p);
      SCOPED_TRACE(Name(ref));
      for (int trial = 0; trial < 5; ++trial)
      {
        const std::vector<double> Xlinear = RandomElement(linear, false, rng);
        const std::vector<double> X = NodesOfMap(ref, LinearMap(linear, Xlinear));
        // S of the linear element at the quadrature points of the Lagrange element.
        std::vector<double> dN(linear.NumberOfNodes() * dim);
        double scale = 0.0;
        for (double x : Xlinear)
          scale = std::max(scale, std::abs(x));
        for (int q = 0; q < ref.NumberOfQuadraturePoints(); ++q)
        {
          linear.EvaluateShapeFunctions(ref.QuadraturePoint(q), nullptr, dN.data());
          Eigen::MatrixXd Slinear = Eigen::MatrixXd::Zero(dim, dim);
          for (int i = 0; i < linear.NumberOfNodes(); ++i)
          {
            const Eigen::VectorXd g =
              idealInverse.transpose() * Eigen::Map<const Eigen::VectorXd>(&dN[i * dim], dim);
            Slinear += Eigen::Map<const Eigen::VectorXd>(&Xlinear[i * dim], dim) * g.transpose();
          }
          Eigen::MatrixXd S(dim, dim);
          if (dim == 2)
            S = QuadratureJacobian<2>(ref, X.data(), q);
          else
            S = QuadratureJacobian<3>(ref, X.data(), q);
          EXPECT_LT((S - Slinear).norm(), 1e-11 * scale * (1.0 + Slinear.norm()));
        }
      }
      // Affine elements: S is constant, every exact rule gives the same distortion.
      const std::vector<double> ideal = IdealNodes(linear);
      Eigen::MatrixXd A =
        Eigen::MatrixXd::Identity(dim, dim) + 0.3 * Eigen::MatrixXd::Random(dim, dim);
      if (A.determinant() < 0)
        A.col(0) *= -1.0;
      std::vector<double> Xaffine = Transform(ideal, dim, A, 2.5, Eigen::VectorXd::Ones(dim));
      const std::vector<double> X = NodesOfMap(ref, LinearMap(linear, Xaffine));
      const ElementQuality a = EvaluateElementQuality(linear, Xaffine.data());
      const ElementQuality b = EvaluateElementQuality(ref, X.data());
      EXPECT_NEAR(a.Distortion, b.Distortion, 1e-12 * a.Distortion);
      EXPECT_NEAR(a.MinimumScaledJacobian, b.MinimumScaledJacobian, 1e-12);
      EXPECT_NEAR(ElementMeasure(linear, Xaffine.data()), ElementMeasure(ref, X.data()), 1e-12);
      // The objective adds the node samples with total weight NodeObjectiveWeight (S is the
      // same at every point of an affine element).
      EXPECT_NEAR((1.0 + ReferenceElement::NodeObjectiveWeight) *
                    ElementObjective(linear, Xaffine.data(), 0.01),
        ElementObjective(ref, X.data(), 0.01),
        1e-12);
    }
  }
}

// Curved elements with a polynomial map F of degree <= p: their Lagrange interpolant is F, so
// det S at every quadrature point is det DF / det D(phi_I), and the measure is int det DF.
struct CurvedCase
{
  ElementType Type;
  int Order;
  Map F;
  std::function<double(const double*)> Determinant; // det DF
  double Measure;                                   // int over the master element of det DF
};

TEST(LagrangeElement, CurvedElementsHaveTheirKnownDeterminantAndMeasure)
{
  const double a = 0.4, b = 0.9, c = 0.7;
  const std::vector<CurvedCase> cases = {
    // x = (r + a r s, s): det = 1 + a s; int over the triangle = 1/2 + a/6.
    { ElementType::Triangle,
      2,
      [=](const double* x) { return Eigen::Vector3d(x[0] + a * x[0] * x[1], x[1], 0); },
      [=](const double* x) { return 1 + a * x[1]; },
      0.5 + a / 6 },
    // x = (r, s (1 + a r^2)) on the square: det = 1 + a r^2, area 1 + a/3.
    { ElementType::Quadrilateral,
      2,
      [=](const double* x) { return Eigen::Vector3d(x[0], x[1] * (1 + a * x[0] * x[0]), 0); },
      [=](const double* x) { return 1 + a * x[0] * x[0]; },
      1 + a / 3 },
    // x = (r, s, t + b r s t): det = 1 + b r s, volume 1/6 + b/120.
    { ElementType::Tetrahedron,
      3,
      [=](const double* x) { return Eigen::Vector3d(x[0], x[1], x[2] + b * x[0] * x[1] * x[2]); },
      [=](const double* x) { return 1 + b * x[0] * x[1]; },
      1.0 / 6 + b / 120 },
    // x = (r, s, t (1 + c r (1 - r))): det = 1 + c r (1 - r), volume 1 + c/6.
    { ElementType::Hexahedron,
      2,
      [=](const double* x)
      { return Eigen::Vector3d(x[0], x[1], x[2] * (1 + c * x[0] * (1 - x[0]))); },
      [=](const double* x) { return 1 + c * x[0] * (1 - x[0]); },
      1 + c / 6 },
    // A p = 4 hex with a quartic bulge: x = (r, s, t + c t r^2 s^2), det = 1 + c r^2 s^2.
    { ElementType::Hexahedron,
      4,
      [=](const double* x)
      { return Eigen::Vector3d(x[0], x[1], x[2] + c * x[2] * x[0] * x[0] * x[1] * x[1]); },
      [=](const double* x) { return 1 + c * x[0] * x[0] * x[1] * x[1]; },
      1 + c / 9 },
    // x = (r, s, t + c t^2 r): det = 1 + 2 c t r, volume 1/2 + c/6 (VTK's positive wedge is
    // its master element: (3, 4, 5) on the side the normal of (0, 1, 2) points to).
    { ElementType::Wedge,
      2,
      [=](const double* x) { return Eigen::Vector3d(x[0], x[1], x[2] + c * x[2] * x[2] * x[0]); },
      [=](const double* x) { return 1 + 2 * c * x[2] * x[0]; },
      0.5 + c / 6 },
  };
  for (const CurvedCase& test : cases)
  {
    const ReferenceElement& ref = ReferenceElement::Get(test.Type, test.Order);
    SCOPED_TRACE(Name(ref));
    const int dim = ref.Dimension();
    const std::vector<double> X = NodesOfMap(ref, test.F);
    // det D(phi_I) of the straight-sided ideal (constant).
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
      ideal(ref.IdealJacobian(), dim, dim);
    const double idealDeterminant = ideal.determinant();
    for (int q = 0; q < ref.NumberOfQuadraturePoints(); ++q)
    {
      const double det = dim == 2 ? QuadratureJacobian<2>(ref, X.data(), q).determinant()
                                  : QuadratureJacobian<3>(ref, X.data(), q).determinant();
      EXPECT_NEAR(det * idealDeterminant, test.Determinant(ref.QuadraturePoint(q)), 1e-12);
    }
    for (int s = 0; s < ref.NumberOfSamplePoints(); ++s)
    {
      const double det = dim == 2 ? SampleJacobian<2>(ref, X.data(), s).determinant()
                                  : SampleJacobian<3>(ref, X.data(), s).determinant();
      EXPECT_NEAR(det * idealDeterminant, test.Determinant(ref.MasterNodes() + s * dim), 1e-11);
    }
    // ElementMeasure integrates det S over the unit ideal: the physical measure.
    EXPECT_NEAR(ElementMeasure(ref, X.data()), test.Measure, 1e-13);
    EXPECT_FALSE(EvaluateElementQuality(ref, X.data()).Inverted);
  }
}

TEST(LagrangeElement, NodeDerivativesMatchFiniteDifferences)
{
  std::mt19937 rng(3);
  for (ElementType type : Families)
  {
    for (int p = 2; p <= 4; ++p)
    {
      const ReferenceElement& ref = ReferenceElement::Get(type, p);
      SCOPED_TRACE(Name(ref));
      const int dim = ref.Dimension();
      for (const bool inverted : { false, true })
      {
        // Node noise of a fraction of the node spacing (1 / p of an edge).
        const std::vector<double> X =
          RandomElement(ref, inverted, rng, (inverted ? 0.6 : 0.15) / p);
        double size = 0.0;
        for (int k = 0; k < dim; ++k)
          size += (X[k] - X[dim + k]) * (X[k] - X[dim + k]);
        size = std::sqrt(size);
        const double delta = inverted ? 0.1 * std::pow(size, dim) : 0.0;
        const double h = 1e-4 * size / p;
        // A vertex, the first edge node, and the last node (a face or interior node); the
        // paper's objective and the exponent option (DistortionPenalty on every point). Not
        // the exponent on the inverted element: there f ~ eta^4 ~ 1e8 and the differences of f
        // lose the digits that the comparison needs.
        const std::vector<double> exponents =
          inverted ? std::vector<double>{ 2.0 } : std::vector<double>{ 2.0, 4.0 };
        for (const double e : exponents)
          for (int a : { 0, ElementNodeCount(type), ref.NumberOfNodes() - 1 })
          {
            SCOPED_TRACE("exponent " + std::to_string(e));
            double g[3], H[9];
            const double f = ElementObjectiveNodeDerivatives(ref, X.data(), a, delta, g, H, e);
            ASSERT_TRUE(std::isfinite(f));
            EXPECT_NEAR(f, ElementObjective(ref, X.data(), delta, e), 1e-12 * f);
            Eigen::VectorXd numericG(dim);
            Eigen::MatrixXd numericH(dim, dim);
            for (int k = 0; k < dim; ++k)
            {
              auto moved = [&](double t)
              {
                std::vector<double> Xt = X;
                Xt[a * dim + k] += t;
                return Xt;
              };
              auto gradientAt = [&](double t)
              {
                double gt[3], unused[9];
                ElementObjectiveNodeDerivatives(ref, moved(t).data(), a, delta, gt, unused, e);
                return Eigen::VectorXd(Eigen::Map<Eigen::VectorXd>(gt, dim));
              };
              auto valueAt = [&](double t)
              { return ElementObjective(ref, moved(t).data(), delta, e); };
              // Fourth-order central differences.
              numericG[k] =
                (8.0 * (valueAt(h) - valueAt(-h)) - (valueAt(2 * h) - valueAt(-2 * h))) / (12 * h);
              numericH.col(k) = (8.0 * (gradientAt(h) - gradientAt(-h)) -
                                  (gradientAt(2 * h) - gradientAt(-2 * h))) /
                                (12 * h);
            }
            const Eigen::Map<const Eigen::VectorXd> analyticG(g, dim);
            const Eigen::Map<
              const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>
              analyticH(H, dim, dim);
            EXPECT_LE((analyticG - numericG).norm(), 1e-6 * std::max(numericG.norm(), 1e-8))
              << "node " << a << " gradient " << analyticG.transpose() << " vs "
              << numericG.transpose();
            EXPECT_LE((analyticH - numericH).norm(), 1e-6 * std::max(numericH.norm(), 1e-8))
              << "node " << a << " Hessian\n"
              << analyticH << "\nvs\n"
              << numericH;
          }
      }
    }
  }
}

TEST(LagrangeElement, FoldBetweenTheCornersIsInverted)
{
  // A straight quadratic quadrilateral / hexahedron with one mid-edge node pushed across the
  // element: every corner Jacobian of the linear element is still positive, the curved element
  // is folded near that edge.
  for (ElementType type : { ElementType::Quadrilateral,
         ElementType::Hexahedron,
         ElementType::Triangle,
         ElementType::Tetrahedron,
         ElementType::Wedge })
  {
    const ReferenceElement& ref = ReferenceElement::Get(type, 2);
    SCOPED_TRACE(Name(ref));
    std::vector<double> X = IdealNodes(ref);
    const int dim = ref.Dimension();
    const int mid = ElementNodeCount(type); // the node inside edge 0 (vertices 0 and 1)
    const int v0 = 0;
    const int v2 = ElementNodeCount(type) - 1; // a vertex off edge 0
    ASSERT_FALSE(EvaluateElementQuality(ref, X.data()).Inverted);
    for (int c = 0; c < dim; ++c)
    {
      // Push the mid-edge node beyond the opposite side.
      X[mid * dim + c] += 1.6 * (X[v2 * dim + c] - X[v0 * dim + c]);
    }
    const ElementQuality quality = EvaluateElementQuality(ref, X.data());
    EXPECT_TRUE(quality.Inverted);
    EXPECT_EQ(quality.Quality, 0.0);
    EXPECT_LE(quality.MinimumScaledJacobian, 0.0);
  }
}

TEST(LagrangeElement, ReferenceElementsAreSharedAndOrderOneIsLinear)
{
  EXPECT_EQ(&ReferenceElement::Get(ElementType::Hexahedron, 1),
    &ReferenceElement::Get(ElementType::Hexahedron));
  EXPECT_EQ(&ReferenceElement::Get(ElementType::Hexahedron, 3),
    &ReferenceElement::Get(ElementType::Hexahedron, 3));
  EXPECT_THROW(ReferenceElement::Get(ElementType::Pyramid, 2), std::invalid_argument);
  EXPECT_THROW(ReferenceElement::Get(ElementType::Tetrahedron, MaximumLagrangeOrder + 1),
    std::invalid_argument);
  EXPECT_EQ(ReferenceElement::Get(ElementType::Hexahedron, 4).NumberOfQuadraturePoints(), 216);
  EXPECT_EQ(ReferenceElement::Get(ElementType::Hexahedron, 4).NumberOfNodes(), 125);
}

} // namespace
