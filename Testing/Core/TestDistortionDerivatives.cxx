// Closed-form derivatives of the point-wise distortion and of the element objective checked
// against central finite differences, on valid and inverted elements, with delta > 0.
#include "hcsDistortion.h"
#include "hcsDistortionTestUtilities.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <type_traits>

using namespace hcs;
using namespace hcs::testing;

namespace
{

// |a - b| <= tolerance * max(|b|, floor) component-wise on the vector norm scale.
template<typename A, typename B>
void ExpectRelativelyClose(const A& analytic, const B& numeric, double tolerance, const char* what)
{
  const double scale = std::max(numeric.norm(), 1e-8);
  EXPECT_LE((analytic - numeric).norm(), tolerance * scale) << what << "\nanalytic:\n"
                                                            << analytic << "\nnumeric:\n"
                                                            << numeric;
}

// Fourth-order central difference of a scalar function of one variable:
// (-f(x + 2h) + 8 f(x + h) - 8 f(x - h) + f(x - 2h)) / (12 h), truncation error O(h^4).
// f returns a double or a concrete Eigen matrix; the result is evaluated (no expression
// template referring to temporaries).
template<typename F>
auto CentralDifference(const F& f, double h)
{
  using Result = std::decay_t<decltype(f(0.0))>;
  const Result p2 = f(2 * h), p1 = f(h), m1 = f(-h), m2 = f(-2 * h);
  const Result derivative = (8.0 * (p1 - m1) - (p2 - m2)) / (12.0 * h);
  return derivative;
}

template<int N>
void CheckPointwise(const Eigen::Matrix<double, N, N>& S, double delta)
{
  Eigen::Matrix<double, N, N> gradient;
  Eigen::Matrix<double, N * N, N * N> hessian;
  const double value = PointwiseDistortionDerivatives<N>(S, delta, gradient, hessian);
  EXPECT_NEAR(value, PointwiseDistortion<N>(S, delta), 1e-13 * std::abs(value));
  // The step must be small against both |S| and the scale on which h(sigma) bends,
  // r = sqrt(sigma^2 + 4 delta^2), as seen through d sigma / dS = cof(S).
  const double r = std::sqrt(S.determinant() * S.determinant() + 4 * delta * delta);
  const double h = 1e-3 * std::min(S.norm(), r / Cofactor<N>(S).norm());
  Eigen::Matrix<double, N, N> numericGradient;
  Eigen::Matrix<double, N * N, N * N> numericHessian;
  for (int k = 0; k < N * N; ++k)
  {
    auto shifted = [&](double t)
    {
      Eigen::Matrix<double, N, N> St = S;
      St(k / N, k % N) += t;
      return St;
    };
    numericGradient(k / N, k % N) =
      CentralDifference([&](double t) { return PointwiseDistortion<N>(shifted(t), delta); }, h);
    const Eigen::Matrix<double, N, N> column = CentralDifference(
      [&](double t)
      {
        Eigen::Matrix<double, N, N> g;
        Eigen::Matrix<double, N * N, N * N> unused;
        PointwiseDistortionDerivatives<N>(shifted(t), delta, g, unused);
        return g;
      },
      h);
    for (int j = 0; j < N * N; ++j)
    {
      numericHessian(j, k) = column(j / N, j % N);
    }
  }
  ExpectRelativelyClose(gradient, numericGradient, 1e-6, "pointwise gradient");
  ExpectRelativelyClose(hessian, numericHessian, 1e-6, "pointwise Hessian");
  // Symmetry of the closed-form Hessian.
  EXPECT_LE((hessian - hessian.transpose()).norm(), 1e-12 * hessian.norm());
}

template<int N>
Eigen::Matrix<double, N, N> RandomMatrix(std::mt19937& rng, double sign)
{
  std::normal_distribution<double> normal;
  for (;;)
  {
    Eigen::Matrix<double, N, N> S;
    for (int i = 0; i < N * N; ++i)
    {
      S(i) = normal(rng);
    }
    if (S.determinant() * sign > 0.05)
    {
      return S;
    }
  }
}

void CheckElement(const ReferenceElement& ref, const std::vector<double>& X0, double delta)
{
  const int dim = ref.Dimension();
  // Step relative to the element size (length of edge 0-1; the measure of a tangled element
  // may vanish).
  double size = 0.0;
  for (int k = 0; k < dim; ++k)
  {
    size += (X0[k] - X0[dim + k]) * (X0[k] - X0[dim + k]);
  }
  const double h = 1e-4 * std::sqrt(size);
  for (int a = 0; a < ref.NumberOfNodes(); ++a)
  {
    double gradient[3], hessian[9];
    const double value =
      ElementObjectiveNodeDerivatives(ref, X0.data(), a, delta, gradient, hessian);
    ASSERT_TRUE(std::isfinite(value));
    EXPECT_NEAR(value, ElementObjective(ref, X0.data(), delta), 1e-12 * std::abs(value));
    Eigen::VectorXd g = Eigen::Map<Eigen::VectorXd>(gradient, dim);
    Eigen::MatrixXd H =
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        hessian, dim, dim);
    Eigen::VectorXd numericG(dim);
    Eigen::MatrixXd numericH(dim, dim);
    for (int k = 0; k < dim; ++k)
    {
      auto shifted = [&](double t)
      {
        std::vector<double> Xt = X0;
        Xt[a * dim + k] += t;
        return Xt;
      };
      numericG[k] = CentralDifference(
        [&](double t) { return ElementObjective(ref, shifted(t).data(), delta); }, h);
      numericH.col(k) = CentralDifference(
        [&](double t)
        {
          double gt[3], unused[9];
          ElementObjectiveNodeDerivatives(ref, shifted(t).data(), a, delta, gt, unused);
          return Eigen::VectorXd(Eigen::Map<Eigen::VectorXd>(gt, dim));
        },
        h);
    }
    SCOPED_TRACE(std::string(ElementTypeName(ref.Type())) + " node " + std::to_string(a));
    ExpectRelativelyClose(g, numericG, 1e-6, "element gradient");
    ExpectRelativelyClose(H, numericH, 1e-6, "element Hessian");
  }
}

} // namespace

TEST(DistortionDerivatives, PointwiseMatchesFiniteDifferences)
{
  std::mt19937 rng(11);
  for (int trial = 0; trial < 100; ++trial)
  {
    for (double sign : { 1.0, -1.0 })
    {
      for (double delta : { 1e-2, 0.3 })
      {
        CheckPointwise<2>(RandomMatrix<2>(rng, sign), delta);
        CheckPointwise<3>(RandomMatrix<3>(rng, sign), delta);
      }
    }
    // delta = 0 on valid matrices (the unregularised measure is smooth there).
    CheckPointwise<2>(RandomMatrix<2>(rng, 1.0), 0.0);
    CheckPointwise<3>(RandomMatrix<3>(rng, 1.0), 0.0);
  }
}

TEST(DistortionDerivatives, PointwiseAtSingularMatrixWithRegularization)
{
  // det S = 0 exactly: finite and differentiable when delta > 0.
  Eigen::Matrix3d S;
  S << 1, 2, 3, 4, 5, 6, 7, 8, 9;
  ASSERT_NEAR(S.determinant(), 0.0, 1e-12);
  CheckPointwise<3>(S, 0.1);
  Eigen::Matrix2d S2;
  S2 << 1, 2, 2, 4;
  CheckPointwise<2>(S2, 0.1);
}

TEST(DistortionDerivatives, ElementNodeDerivativesMatchFiniteDifferencesOnValidElements)
{
  std::mt19937 rng(12);
  for (ElementType type : AllElementTypes)
  {
    const ReferenceElement& ref = ReferenceElement::Get(type);
    for (int trial = 0; trial < 10; ++trial)
    {
      const std::vector<double> X = RandomElement(ref, false, rng);
      // delta relative to the element's measure (det S scales like size^dim).
      const double measure = ElementMeasure(ref, X.data());
      CheckElement(ref, X, 1e-2 * measure);
      CheckElement(ref, X, 0.0);
    }
  }
}

TEST(DistortionDerivatives, ElementNodeDerivativesMatchFiniteDifferencesOnInvertedElements)
{
  std::mt19937 rng(13);
  for (ElementType type : AllElementTypes)
  {
    const ReferenceElement& ref = ReferenceElement::Get(type);
    for (int trial = 0; trial < 10; ++trial)
    {
      const std::vector<double> X = RandomElement(ref, true, rng);
      // delta relative to the element's size^dim (det S scales like size^dim), with the size
      // taken from an edge since the signed measure of a tangled element may vanish.
      const int dim = ref.Dimension();
      double edge = 0.0;
      for (int k = 0; k < dim; ++k)
      {
        edge += (X[k] - X[dim + k]) * (X[k] - X[dim + k]);
      }
      CheckElement(ref, X, 0.1 * std::pow(edge, 0.5 * dim));
    }
  }
}

TEST(DistortionDerivatives, NodeDerivativesDoNotDependOnOtherNodesBeingMovedConsistently)
{
  // The sum over nodes of the node gradients of a translation-invariant objective is zero.
  std::mt19937 rng(14);
  for (ElementType type : AllElementTypes)
  {
    const ReferenceElement& ref = ReferenceElement::Get(type);
    const int dim = ref.Dimension();
    const std::vector<double> X = RandomElement(ref, true, rng);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double norm = 0.0;
    for (int a = 0; a < ref.NumberOfNodes(); ++a)
    {
      double g[3] = { 0, 0, 0 }, H[9];
      ElementObjectiveNodeDerivatives(ref, X.data(), a, 0.1, g, H);
      for (int k = 0; k < dim; ++k)
      {
        sum[k] += g[k];
        norm += std::abs(g[k]);
      }
    }
    EXPECT_LE(sum.norm(), 1e-10 * norm) << ElementTypeName(type);
  }
}
