// The distortion measure and quality: invariance, the regular elements, closed forms.
#include "hcsDistortion.h"
#include "hcsDistortionTestUtilities.h"
#include "hcsJacobianValidity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace hcs;
using namespace hcs::testing;

TEST(Distortion, RegularElementsHaveUnitQualityAtAnyPositionRotationAndScale)
{
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> logScale(-6.0, 6.0);
  std::uniform_real_distribution<double> offset(-1e3, 1e3);
  for (ElementType type : AllElementTypes)
  {
    const ReferenceElement& ref = ReferenceElement::Get(type);
    const int dim = ref.Dimension();
    for (int trial = 0; trial < 200; ++trial)
    {
      // Translations up to 1000 element sizes: far enough to matter, near enough that the
      // edge vectors keep 13 digits.
      const double scale = std::pow(10.0, logScale(rng));
      Eigen::VectorXd t(dim);
      for (int k = 0; k < dim; ++k)
      {
        t[k] = scale * offset(rng);
      }
      const std::vector<double> X =
        Transform(IdealNodes(ref), dim, RandomRotation(dim, rng), scale, t);
      const ElementQuality quality = EvaluateElementQuality(ref, X.data());
      ASSERT_FALSE(quality.Inverted) << ElementTypeName(type);
      EXPECT_NEAR(quality.Quality, 1.0, 1e-12) << ElementTypeName(type) << " scale " << scale;
      EXPECT_NEAR(quality.Distortion, 1.0, 1e-12);
      EXPECT_NEAR(quality.MinimumScaledJacobian, 1.0, 1e-12);
      EXPECT_NEAR(quality.MinimumDeterminant / std::pow(scale, dim), 1.0, 1e-11);
      // The objective vanishes for the ideal shape (eta = 1 everywhere).
      EXPECT_NEAR(ElementObjective(ref, X.data(), 0.0), 0.0, 1e-20);
    }
  }
}

TEST(Distortion, ReflectedElementsAreInverted)
{
  std::mt19937 rng(2);
  for (ElementType type : AllElementTypes)
  {
    const ReferenceElement& ref = ReferenceElement::Get(type);
    const int dim = ref.Dimension();
    Eigen::MatrixXd mirror = Eigen::MatrixXd::Identity(dim, dim);
    mirror(0, 0) = -1.0;
    const std::vector<double> X = Transform(
      IdealNodes(ref), dim, mirror * RandomRotation(dim, rng), 2.0, Eigen::VectorXd::Zero(dim));
    const ElementQuality quality = EvaluateElementQuality(ref, X.data());
    EXPECT_TRUE(quality.Inverted) << ElementTypeName(type);
    EXPECT_EQ(quality.Quality, 0.0);
    EXPECT_TRUE(std::isinf(quality.Distortion));
    EXPECT_NEAR(quality.MinimumScaledJacobian, -1.0, 1e-12);
    EXPECT_TRUE(std::isinf(ElementObjective(ref, X.data(), 0.0)));
    EXPECT_TRUE(std::isfinite(ElementObjective(ref, X.data(), 0.1)));
  }
}

// The quality of a cell from its definition, piece by piece: proved valid (positive at every
// quadrature point, corner frame and, by the full certificate, everywhere), then
// 1 / sqrt(sum_q W_q eta(S_q)^2). EvaluateElementQuality and ProvedQuality keep S_q between the
// determinant test and the sum, and skip the certificate of linear simplices: the same numbers.
TEST(Distortion, QualityEqualsItsDefinitionBitForBit)
{
  std::mt19937 rng(11);
  for (ElementType type : AllElementTypes)
  {
    for (int order : { 1, 2 })
    {
      if (order == 2 && type == ElementType::Pyramid)
      {
        continue; // no Lagrange pyramids
      }
      const ReferenceElement& ref = ReferenceElement::Get(type, order);
      for (int k = 0; k < 200; ++k)
      {
        const std::vector<double> X = PerturbedElement(ref, k % 2 == 0 ? 0.25 : 0.6, rng);
        double minimum = ElementMinimumDeterminant(ref, X.data());
        const bool valid =
          minimum > 0.0 &&
          JacobianValidity::Get(type, order).Certify(X.data()).Verdict == JacobianVerdict::Valid;
        double sum = 0.0;
        for (int q = 0; q < ref.NumberOfQuadraturePoints(); ++q)
        {
          const double eta =
            ref.Dimension() == 2
              ? PointwiseDistortion<2>(QuadratureJacobian<2>(ref, X.data(), q), 0.0)
              : PointwiseDistortion<3>(QuadratureJacobian<3>(ref, X.data(), q), 0.0);
          sum += ref.Weight(q) * eta * eta;
        }
        const double expected = valid ? 1.0 / std::sqrt(sum) : 0.0;
        const ElementQuality quality = EvaluateElementQuality(ref, X.data());
        EXPECT_EQ(quality.Quality, expected) << ElementTypeName(type) << order << " " << k;
        EXPECT_EQ(quality.MinimumDeterminant, minimum)
          << ElementTypeName(type) << order << " " << k;
        EXPECT_EQ(ProvedQuality(ref, X.data()), expected)
          << ElementTypeName(type) << order << " " << k;
      }
    }
  }
}

TEST(Distortion, QualityIsAtMostOneAndScaleInvariant)
{
  std::mt19937 rng(3);
  for (ElementType type : AllElementTypes)
  {
    const ReferenceElement& ref = ReferenceElement::Get(type);
    for (int trial = 0; trial < 200; ++trial)
    {
      std::vector<double> X = RandomElement(ref, false, rng);
      const ElementQuality a = EvaluateElementQuality(ref, X.data());
      EXPECT_LE(a.Quality, 1.0 + 1e-14);
      EXPECT_GT(a.Quality, 0.0);
      EXPECT_LE(a.MinimumScaledJacobian, 1.0 + 1e-14);
      for (double& x : X)
      {
        x *= 37.5;
      }
      const ElementQuality b = EvaluateElementQuality(ref, X.data());
      EXPECT_NEAR(a.Quality, b.Quality, 1e-12);
      EXPECT_NEAR(a.MinimumScaledJacobian, b.MinimumScaledJacobian, 1e-12);
    }
  }
}

TEST(Distortion, TetrahedronMatchesClosedForm)
{
  // Independent reference: S = A W^-1 with A the edges from node 0 and W those of the regular
  // tetrahedron of unit edge; eta = |S|^2 / (3 det(S)^(2/3)) is invariant to W's size.
  std::mt19937 rng(4);
  const ReferenceElement& ref = ReferenceElement::Get(ElementType::Tetrahedron);
  Eigen::Matrix3d W;
  W.col(0) << 1, 0, 0;
  W.col(1) << 0.5, std::sqrt(3.0) / 2, 0;
  W.col(2) << 0.5, std::sqrt(3.0) / 6, std::sqrt(2.0 / 3.0);
  for (int trial = 0; trial < 500; ++trial)
  {
    const std::vector<double> X = RandomElement(ref, false, rng, 0.5);
    Eigen::Matrix3d A;
    for (int j = 0; j < 3; ++j)
    {
      for (int r = 0; r < 3; ++r)
      {
        A(r, j) = X[3 * (j + 1) + r] - X[r];
      }
    }
    const Eigen::Matrix3d S = A * W.inverse();
    const double eta = S.squaredNorm() / (3.0 * std::cbrt(S.determinant() * S.determinant()));
    EXPECT_NEAR(EvaluateElementQuality(ref, X.data()).Quality, 1.0 / eta, 1e-12);
    // Measure = tet volume det(A) / 6.
    EXPECT_NEAR(ElementMeasure(ref, X.data()) / (A.determinant() / 6.0), 1.0, 1e-12);
  }
}

TEST(Distortion, TriangleMatchesConditionNumberClosedForm)
{
  // For triangles eta = |S|^2 / (2 det S) = (l0^2 + l1^2 + l2^2) / (4 sqrt(3) area).
  std::mt19937 rng(5);
  const ReferenceElement& ref = ReferenceElement::Get(ElementType::Triangle);
  for (int trial = 0; trial < 500; ++trial)
  {
    const std::vector<double> X = RandomElement(ref, false, rng, 0.5);
    auto sq = [&](int i, int j)
    { return std::pow(X[2 * i] - X[2 * j], 2) + std::pow(X[2 * i + 1] - X[2 * j + 1], 2); };
    const double area = 0.5 * ((X[2] - X[0]) * (X[5] - X[1]) - (X[4] - X[0]) * (X[3] - X[1]));
    const double eta = (sq(0, 1) + sq(1, 2) + sq(2, 0)) / (4.0 * std::sqrt(3.0) * area);
    EXPECT_NEAR(EvaluateElementQuality(ref, X.data()).Distortion, eta, 1e-11 * eta);
  }
}

TEST(Distortion, CornerJacobianEqualsShapeFunctionJacobianAtCorners)
{
  // For quads, hexes, tets, triangles and the wedge, S at a master corner computed from the
  // shape functions equals the corner-frame S (edges). This ties the per-corner measure (used
  // for the Verdict relation) to the quadrature path.
  std::mt19937 rng(6);
  for (ElementType type : { ElementType::Triangle,
         ElementType::Quadrilateral,
         ElementType::Tetrahedron,
         ElementType::Hexahedron,
         ElementType::Wedge })
  {
    const ReferenceElement& ref = ReferenceElement::Get(type);
    const int dim = ref.Dimension();
    const int n = ref.NumberOfNodes();
    std::vector<double> dN(n * dim);
    for (int trial = 0; trial < 50; ++trial)
    {
      const std::vector<double> X = RandomElement(ref, false, rng);
      std::vector<double> corner(ref.NumberOfCornerFrames());
      CornerDistortions(ref, X.data(), corner.data());
      for (int k = 0; k < ref.NumberOfCornerFrames(); ++k)
      {
        const int node = ref.GetCornerFrame(k).Node;
        ref.EvaluateShapeFunctions(ref.MasterNodes() + node * dim, nullptr, dN.data());
        // S = D(phi_P) D(phi_I)^-1 at the corner.
        Eigen::MatrixXd JP = Eigen::MatrixXd::Zero(dim, dim), JI = JP;
        for (int i = 0; i < n; ++i)
        {
          for (int r = 0; r < dim; ++r)
          {
            for (int c = 0; c < dim; ++c)
            {
              JP(r, c) += X[i * dim + r] * dN[i * dim + c];
              JI(r, c) += ref.IdealNodes()[i * dim + r] * dN[i * dim + c];
            }
          }
        }
        const Eigen::MatrixXd S = JP * JI.inverse();
        const double eta = S.squaredNorm() / (dim * std::pow(S.determinant(), 2.0 / dim));
        EXPECT_NEAR(corner[k], eta, 1e-10 * eta) << ElementTypeName(type) << " corner " << k;
      }
    }
  }
}

TEST(Distortion, DistortionIsL2NormOfPointwiseMeasure)
{
  // eta_e^2 = sum_q W_q eta(S_q)^2 with the point-wise eta from its own template.
  std::mt19937 rng(7);
  for (ElementType type : { ElementType::Quadrilateral,
         ElementType::Hexahedron,
         ElementType::Wedge,
         ElementType::Pyramid })
  {
    const ReferenceElement& ref = ReferenceElement::Get(type);
    const std::vector<double> X = RandomElement(ref, false, rng);
    double sum = 0.0, weights = 0.0;
    for (int q = 0; q < ref.NumberOfQuadraturePoints(); ++q)
    {
      double eta;
      if (ref.Dimension() == 2)
      {
        eta = PointwiseDistortion<2>(QuadratureJacobian<2>(ref, X.data(), q), 0.0);
      }
      else
      {
        eta = PointwiseDistortion<3>(QuadratureJacobian<3>(ref, X.data(), q), 0.0);
      }
      EXPECT_GE(eta, 1.0 - 1e-14);
      sum += ref.Weight(q) * eta * eta;
      weights += ref.Weight(q);
    }
    EXPECT_NEAR(EvaluateElementQuality(ref, X.data()).Distortion, std::sqrt(sum / weights), 1e-12);
  }
}

TEST(Distortion, PointwiseDistortionBasicValues)
{
  // eta(c R) = 1; eta(diag(a, 1/a)) = (a^2 + a^-2) / 2; eta(diag(2, 1, 1)) = 6 / (3 * 2^(2/3)).
  Eigen::Matrix2d S2;
  S2 << 3.0, 0.0, 0.0, 1.0 / 3.0;
  EXPECT_NEAR(PointwiseDistortion<2>(S2, 0.0), (9.0 + 1.0 / 9.0) / 2.0, 1e-14);
  Eigen::Matrix3d S3 = Eigen::Matrix3d::Identity();
  S3(0, 0) = 2.0;
  EXPECT_NEAR(PointwiseDistortion<3>(S3, 0.0), 6.0 / (3.0 * std::pow(2.0, 2.0 / 3.0)), 1e-14);
  EXPECT_TRUE(std::isinf(PointwiseDistortion<3>(-S3, 0.0)));
  EXPECT_TRUE(std::isinf(PointwiseDistortion<2>(Eigen::Matrix2d::Zero(), 0.0)));
}

TEST(Distortion, RegularisedElementDistortion)
{
  std::mt19937 rng(8);
  for (ElementType type : AllElementTypes)
  {
    const ReferenceElement& ref = ReferenceElement::Get(type);
    const std::vector<double> valid = RandomElement(ref, false, rng);
    EXPECT_DOUBLE_EQ(ElementDistortion(ref, valid.data(), 0.0),
      EvaluateElementQuality(ref, valid.data()).Distortion);
    // h(sigma) > sigma, so the regularised distortion is smaller on valid elements.
    EXPECT_LT(ElementDistortion(ref, valid.data(), 1e-2 * ElementMeasure(ref, valid.data())),
      ElementDistortion(ref, valid.data(), 0.0));
    const std::vector<double> inverted = RandomElement(ref, true, rng);
    EXPECT_TRUE(std::isinf(ElementDistortion(ref, inverted.data(), 0.0)));
    EXPECT_TRUE(std::isfinite(ElementDistortion(ref, inverted.data(), 1e-3)));
  }
}
