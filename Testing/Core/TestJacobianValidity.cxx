// The validity certificate (hcsJacobianValidity.h) and its Bernstein-Bezier algebra
// (hcsBezierSpace.h), against references computed independently: polynomials in monomial form,
// closed-form determinants of affine and trilinear maps, a hexahedron that is positive at its
// corners and 27 Gauss points but negative inside (checked with this file's own trilinear map),
// and dense sampling of the determinant of random elements of every type.
#include "hcsBezierSpace.h"
#include "hcsDistortion.h"
#include "hcsDistortionTestUtilities.h"
#include "hcsJacobianValidity.h"
#include "hcsReferenceElement.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <utility>
#include <vector>

using namespace hcs;
using hcs::testing::AllElementTypes;

namespace
{

// ---- Bernstein algebra ---------------------------------------------------------------------

// A random polynomial of the space in monomial form: per factor, monomials x^a with |a| <= n.
struct MonomialPolynomial
{
  std::vector<SimplexFactor> Factors;
  std::vector<std::vector<std::vector<int>>> Exponents; // per factor, the monomials
  std::vector<double> Coefficients;                     // tensor products, factor 0 fastest

  double operator()(const double* x) const
  {
    std::vector<std::size_t> counts;
    std::size_t total = 1;
    for (const auto& e : Exponents)
    {
      counts.push_back(e.size());
      total *= e.size();
    }
    double value = 0.0;
    for (std::size_t k = 0; k < total; ++k)
    {
      double term = Coefficients[k];
      std::size_t rest = k;
      int offset = 0;
      for (std::size_t f = 0; f < Factors.size(); ++f)
      {
        const std::vector<int>& a = Exponents[f][rest % counts[f]];
        rest /= counts[f];
        for (int j = 0; j < Factors[f].Dimension; ++j)
        {
          term *= std::pow(x[offset + j], a[static_cast<std::size_t>(j)]);
        }
        offset += Factors[f].Dimension;
      }
      value += term;
    }
    return value;
  }
};

MonomialPolynomial RandomPolynomial(const std::vector<SimplexFactor>& factors, std::mt19937& rng)
{
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  MonomialPolynomial p;
  p.Factors = factors;
  std::size_t total = 1;
  for (const SimplexFactor& f : factors)
  {
    std::vector<std::vector<int>> monomials;
    for (int a = 0; a <= f.Degree; ++a)
    {
      for (int b = 0; b <= (f.Dimension > 1 ? f.Degree - a : 0); ++b)
      {
        for (int c = 0; c <= (f.Dimension > 2 ? f.Degree - a - b : 0); ++c)
        {
          std::vector<int> e{ a };
          if (f.Dimension > 1)
          {
            e.push_back(b);
          }
          if (f.Dimension > 2)
          {
            e.push_back(c);
          }
          monomials.push_back(e);
        }
      }
    }
    total *= monomials.size();
    p.Exponents.push_back(monomials);
  }
  for (std::size_t k = 0; k < total; ++k)
  {
    p.Coefficients.push_back(uniform(rng));
  }
  return p;
}

// A uniformly random point of the tensor-product domain.
std::vector<double> RandomDomainPoint(const BezierSpace& space, std::mt19937& rng)
{
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::vector<double> x;
  for (int f = 0; f < space.NumberOfFactors(); ++f)
  {
    const int d = space.Factor(f).Dimension;
    for (;;)
    {
      double y[3] = { uniform(rng), uniform(rng), uniform(rng) };
      double sum = 0.0;
      for (int j = 0; j < d; ++j)
      {
        sum += y[j];
      }
      if (d == 1 || sum <= 1.0)
      {
        x.insert(x.end(), y, y + d);
        break;
      }
    }
  }
  return x;
}

const std::vector<std::vector<SimplexFactor>>& TestSpaces()
{
  static const std::vector<std::vector<SimplexFactor>> spaces = { { { 1, 0 } },
    { { 1, 1 } },
    { { 1, 4 } },
    { { 1, 7 } },
    { { 2, 0 } },
    { { 2, 2 } },
    { { 2, 5 } },
    { { 3, 0 } },
    { { 3, 3 } },
    { { 3, 6 } },
    { { 1, 2 }, { 1, 2 } },
    { { 1, 2 }, { 1, 2 }, { 1, 2 } },
    { { 1, 5 }, { 1, 3 }, { 1, 1 } },
    { { 2, 1 }, { 1, 2 } },
    { { 2, 4 }, { 1, 5 } },
    { { 1, 3 }, { 2, 2 } } };
  return spaces;
}

TEST(BezierSpace, CoefficientsFromSamplesReproduceMonomialPolynomials)
{
  std::mt19937 rng(3);
  for (const auto& factors : TestSpaces())
  {
    const BezierSpace space(factors);
    const MonomialPolynomial p = RandomPolynomial(factors, rng);
    const int n = space.NumberOfCoefficients();
    std::vector<double> samples(static_cast<std::size_t>(n)), c(samples.size()), s(samples.size());
    for (int k = 0; k < n; ++k)
    {
      samples[static_cast<std::size_t>(k)] = p(space.LatticePoint(k));
    }
    space.CoefficientsFromSamples(samples.data(), c.data(), s.data());
    for (int trial = 0; trial < 20; ++trial)
    {
      const std::vector<double> x = RandomDomainPoint(space, rng);
      EXPECT_NEAR(space.Evaluate(c.data(), x.data()), p(x.data()), 1e-10)
        << "space with " << factors.size() << " factors, first of degree " << factors[0].Degree;
    }
  }
}

TEST(BezierSpace, BasisIsAPartitionOfUnityAndVertexCoefficientsAreValues)
{
  std::mt19937 rng(5);
  for (const auto& factors : TestSpaces())
  {
    const BezierSpace space(factors);
    const int n = space.NumberOfCoefficients();
    const std::vector<double> ones(static_cast<std::size_t>(n), 1.0);
    for (int trial = 0; trial < 10; ++trial)
    {
      const std::vector<double> x = RandomDomainPoint(space, rng);
      EXPECT_NEAR(space.Evaluate(ones.data(), x.data()), 1.0, 1e-12);
    }
    // Vertex coefficients are the values at the vertices, for a random polynomial.
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    std::vector<double> c(static_cast<std::size_t>(n));
    for (double& v : c)
    {
      v = uniform(rng);
    }
    int vertices = 0;
    for (int k = 0; k < n; ++k)
    {
      if (space.IsVertex(k))
      {
        ++vertices;
        EXPECT_NEAR(
          space.Evaluate(c.data(), space.LatticePoint(k)), c[static_cast<std::size_t>(k)], 1e-12);
      }
    }
    int expected = 1; // product of the factors' vertex counts (a constant factor: one)
    for (const SimplexFactor& f : factors)
    {
      expected *= f.Degree == 0 ? 1 : f.Dimension + 1;
    }
    EXPECT_EQ(vertices, expected);
  }
}

TEST(BezierSpace, ChildCoefficientsDescribeThePolynomialOnTheChild)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (const auto& factors : TestSpaces())
  {
    const BezierSpace space(factors);
    const int n = space.NumberOfCoefficients();
    const int d = space.Dimension();
    std::vector<double> c(static_cast<std::size_t>(n)), child(c.size()), scratch(c.size());
    for (double& v : c)
    {
      v = uniform(rng);
    }
    for (int f = 0; f < space.NumberOfFactors(); ++f)
    {
      double volume = 0.0;
      for (int k = 0; k < space.NumberOfChildren(f); ++k)
      {
        space.ChildCoefficients(f, k, c.data(), child.data());
        for (int trial = 0; trial < 5; ++trial)
        {
          const std::vector<double> mu = RandomDomainPoint(space, rng);
          std::vector<double> x(static_cast<std::size_t>(d));
          space.ChildPoint(f, k, mu.data(), x.data());
          EXPECT_NEAR(
            space.Evaluate(child.data(), mu.data()), space.Evaluate(c.data(), x.data()), 1e-11);
        }
        // The child's share of the domain: |det| of its affine map (columns: images of e_j).
        Eigen::MatrixXd A(d, d);
        std::vector<double> origin(static_cast<std::size_t>(d)), zero(origin.size(), 0.0);
        space.ChildPoint(f, k, zero.data(), origin.data());
        for (int j = 0; j < d; ++j)
        {
          std::vector<double> e(static_cast<std::size_t>(d), 0.0), image(e.size());
          e[static_cast<std::size_t>(j)] = 1.0;
          space.ChildPoint(f, k, e.data(), image.data());
          for (int r = 0; r < d; ++r)
          {
            A(r, j) = image[static_cast<std::size_t>(r)] - origin[static_cast<std::size_t>(r)];
          }
        }
        volume += std::abs(A.determinant());
      }
      // Children of equal share that add up to the parent (2^d of the factor's dimension).
      EXPECT_NEAR(volume, 1.0, 1e-12);
      EXPECT_EQ(space.NumberOfChildren(f), 1 << space.Factor(f).Dimension);
    }
  }
}

// SplitFactor (de Casteljau for segments, all children at once) gives ChildCoefficients (the
// precomputed restriction matrices) child by child, up to rounding (the matrices of degree 11
// come from an inverted Bernstein-Vandermonde matrix and carry about 1e-12 of it; de Casteljau
// averages do not).
TEST(BezierSpace, SplitFactorGivesEveryChildsCoefficients)
{
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<std::vector<SimplexFactor>> spaces = TestSpaces();
  spaces.push_back({ { 1, 11 }, { 1, 11 }, { 1, 11 } }); // an order-4 hexahedron's det J
  spaces.push_back({ { 2, 10 }, { 1, 11 } });            // an order-4 wedge's
  for (const auto& factors : spaces)
  {
    const BezierSpace space(factors);
    const int n = space.NumberOfCoefficients();
    std::vector<double> c(static_cast<std::size_t>(n)), child(c.size()), scratch(c.size());
    for (double& v : c)
    {
      v = uniform(rng);
    }
    for (int f = 0; f < space.NumberOfFactors(); ++f)
    {
      std::vector<double> children(static_cast<std::size_t>(n * space.NumberOfChildren(f)));
      space.SplitFactor(f, c.data(), children.data(), scratch.data());
      for (int k = 0; k < space.NumberOfChildren(f); ++k)
      {
        space.ChildCoefficients(f, k, c.data(), child.data());
        for (int m = 0; m < n; ++m)
        {
          ASSERT_NEAR(children[static_cast<std::size_t>(k * n + m)],
            child[static_cast<std::size_t>(m)],
            1e-10)
            << "factor " << f << " child " << k << " coefficient " << m;
        }
      }
    }
  }
}

// The convex-hull property: the smallest coefficient bounds the polynomial from below, and the
// bounds of the children are at least as tight.
TEST(BezierSpace, CoefficientsBoundThePolynomialAndSubdivisionTightensTheBound)
{
  std::mt19937 rng(11);
  for (const auto& factors : TestSpaces())
  {
    const BezierSpace space(factors);
    const MonomialPolynomial p = RandomPolynomial(factors, rng);
    const int n = space.NumberOfCoefficients();
    std::vector<double> samples(static_cast<std::size_t>(n)), c(samples.size()), s(samples.size());
    for (int k = 0; k < n; ++k)
    {
      samples[static_cast<std::size_t>(k)] = p(space.LatticePoint(k));
    }
    space.CoefficientsFromSamples(samples.data(), c.data(), s.data());
    const double bound = *std::min_element(c.begin(), c.end());
    double childBound = HUGE_VAL; // the best split's (one factor at a time, as the certificate)
    std::vector<double> child(c.size());
    for (int f = 0; f < space.NumberOfFactors(); ++f)
    {
      double split = HUGE_VAL;
      for (int k = 0; k < space.NumberOfChildren(f); ++k)
      {
        space.ChildCoefficients(f, k, c.data(), child.data());
        split = std::min(split, *std::min_element(child.begin(), child.end()));
      }
      EXPECT_GE(split, bound - 1e-12);
      childBound = std::min(childBound, split);
    }
    EXPECT_GE(childBound, bound - 1e-12);
    for (int trial = 0; trial < 200; ++trial)
    {
      const std::vector<double> x = RandomDomainPoint(space, rng);
      EXPECT_GE(p(x.data()), childBound - 1e-10);
    }
  }
}

// ---- element certificates ------------------------------------------------------------------

// Every family with the orders 1..maximum it has (pyramids are linear only).
std::vector<std::pair<ElementType, int>> FamiliesAndOrders(int maximum)
{
  std::vector<std::pair<ElementType, int>> list;
  for (const ElementType type : AllElementTypes)
  {
    for (int order = 1; order <= (type == ElementType::Pyramid ? 1 : maximum); ++order)
    {
      list.emplace_back(type, order);
    }
  }
  return list;
}

// det J of the ideal element in master coordinates (sign-corrected): the ideal has unit measure,
// so it is 1 / (measure of the master element); the pyramid's is det J = (1 - t)^2 P with
// measure P / 3.
double IdealMasterDeterminant(ElementType type)
{
  switch (type)
  {
    case ElementType::Triangle:
      return 2.0;
    case ElementType::Quadrilateral:
      return 1.0;
    case ElementType::Tetrahedron:
      return 6.0;
    case ElementType::Hexahedron:
      return 1.0;
    case ElementType::Wedge:
      return 2.0;
    case ElementType::Pyramid:
      return 3.0;
  }
  return 0.0;
}

TEST(JacobianValidity, AffineImagesOfTheIdealElementHaveTheirClosedFormDeterminant)
{
  std::mt19937 rng(13);
  std::normal_distribution<double> normal;
  for (const auto& [type, order] : FamiliesAndOrders(3))
  {
    SCOPED_TRACE(std::string(ElementTypeName(type)) + " of order " + std::to_string(order));
    const ReferenceElement& ref = ReferenceElement::Get(type, order);
    const JacobianValidity& validity = JacobianValidity::Get(type, order);
    const int dim = ref.Dimension();
    for (int trial = 0; trial < 20; ++trial)
    {
      Eigen::MatrixXd A(dim, dim);
      for (int k = 0; k < dim * dim; ++k)
      {
        A(k) = normal(rng);
      }
      const std::vector<double> Y = hcs::testing::IdealNodes(ref);
      const std::vector<double> X =
        hcs::testing::Transform(Y, dim, A, 1.0, Eigen::VectorXd::Zero(dim));
      const JacobianCertificate certificate = validity.Certify(X.data());
      const double expected = A.determinant() * IdealMasterDeterminant(type);
      // The coefficients carry the rounding of the samples times the transform's amplification.
      const double tolerance =
        std::max(1e-9, 1e-14 * validity.Space().SampleAmplification()) * std::abs(expected);
      if (expected > 0.0)
      {
        EXPECT_EQ(certificate.Verdict, JacobianVerdict::Valid) << ElementTypeName(type);
        EXPECT_NEAR(certificate.LowerBound, expected, tolerance);
        EXPECT_NEAR(certificate.MinimumValue, expected, tolerance);
        EXPECT_EQ(certificate.Subdomains, 1);
      }
      else
      {
        EXPECT_EQ(certificate.Verdict, JacobianVerdict::Inverted) << ElementTypeName(type);
        EXPECT_NEAR(certificate.MinimumValue, expected, tolerance);
      }
    }
  }
}

// The unit cube with z = t (1 + a r s): det J = 1 + a r s in closed form, smallest at r = s = 1.
TEST(JacobianValidity, BilinearlyTaperedHexahedronHasItsClosedFormBound)
{
  const ReferenceElement& ref = ReferenceElement::Get(ElementType::Hexahedron);
  for (const double a : { 3.0, 0.5, -0.5, -0.99, -1.0, -1.5 })
  {
    std::vector<double> X(24);
    for (int i = 0; i < 8; ++i)
    {
      const double* m = ref.MasterNodes() + 3 * i;
      X[3 * i] = m[0];
      X[3 * i + 1] = m[1];
      X[3 * i + 2] = m[2] * (1.0 + a * m[0] * m[1]);
    }
    const JacobianCertificate certificate =
      JacobianValidity::Get(ElementType::Hexahedron).Certify(X.data());
    const double minimum = std::min(1.0, 1.0 + a);
    EXPECT_EQ(
      certificate.Verdict, minimum > 0.0 ? JacobianVerdict::Valid : JacobianVerdict::Inverted)
      << "a = " << a;
    EXPECT_NEAR(certificate.MinimumValue, minimum, 1e-12) << "a = " << a;
    if (minimum > 0.0)
    {
      EXPECT_NEAR(certificate.LowerBound, minimum, 1e-12) << "a = " << a;
    }
  }
}

// This file's own trilinear hexahedron: x(r,s,t) = sum of corner positions times the products
// of r or 1-r, s or 1-s, t or 1-t (VTK order), and det J from the closed-form partial
// derivatives.
double TrilinearDeterminant(const double* X, double r, double s, double t)
{
  const int corners[8][3] = { { 0, 0, 0 },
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
      corners[i][0] ? r : 1 - r, corners[i][1] ? s : 1 - s, corners[i][2] ? t : 1 - t
    };
    const double g[3] = {
      corners[i][0] ? 1.0 : -1.0, corners[i][1] ? 1.0 : -1.0, corners[i][2] ? 1.0 : -1.0
    };
    const Eigen::Vector3d x(X[3 * i], X[3 * i + 1], X[3 * i + 2]);
    J.col(0) += g[0] * f[1] * f[2] * x;
    J.col(1) += f[0] * g[1] * f[2] * x;
    J.col(2) += f[0] * f[1] * g[2] * x;
  }
  return J.determinant();
}

TEST(JacobianValidity, HexahedronPositiveAtCornersAndGaussPointsButNegativeInsideIsInverted)
{
  // Found by a random search; the properties are checked here, not assumed. det J is
  // negative along the middle of the edge from node 3 to node 7.
  const std::vector<double> X = { -0.673,
    0.476,
    -0.33,
    1.289,
    -0.588,
    0.012,
    1.203,
    0.121,
    -0.534,
    0.811,
    0.906,
    0.651,
    0.07,
    -0.212,
    0.845,
    0.88,
    -0.047,
    1.204,
    1.002,
    1.458,
    1.001,
    -0.293,
    1.168,
    0.885 };
  const double gauss[3] = { 0.5 - 0.5 * std::sqrt(0.6), 0.5, 0.5 + 0.5 * std::sqrt(0.6) };
  double positive = HUGE_VAL;
  for (const double r : { 0.0, 1.0 })
  {
    for (const double s : { 0.0, 1.0 })
    {
      for (const double t : { 0.0, 1.0 })
      {
        positive = std::min(positive, TrilinearDeterminant(X.data(), r, s, t));
      }
    }
  }
  for (const double r : gauss)
  {
    for (const double s : gauss)
    {
      for (const double t : gauss)
      {
        positive = std::min(positive, TrilinearDeterminant(X.data(), r, s, t));
      }
    }
  }
  ASSERT_GT(positive, 0.0) << "the example must be positive at the corners and Gauss points";
  ASSERT_LT(TrilinearDeterminant(X.data(), 0.0, 1.0, 0.4), 0.0);

  const ReferenceElement& ref = ReferenceElement::Get(ElementType::Hexahedron);
  const JacobianCertificate certificate =
    JacobianValidity::Get(ElementType::Hexahedron).Certify(X.data());
  EXPECT_EQ(certificate.Verdict, JacobianVerdict::Inverted);
  EXPECT_LT(certificate.MinimumValue, 0.0);
  // The quality measure follows the certificate (its own samples are all positive).
  EXPECT_GT(ElementMinimumDeterminant(ref, X.data()), 0.0);
  const ElementQuality quality = EvaluateElementQuality(ref, X.data());
  EXPECT_TRUE(quality.Inverted);
  EXPECT_EQ(quality.Quality, 0.0);
}

// Positive at the 27 points of the lattice {0, 1/2, 1}^3 the certificate samples (and at the
// Gauss points), negative along the edge from node 1 to node 5 near t = 0.72: only the
// subdivision can find it.
TEST(JacobianValidity, HexahedronPositiveAtEveryLatticePointIsFoundInvertedBySubdivision)
{
  const std::vector<double> X = { -0.276,
    0.352,
    -0.028,
    0.72,
    -0.045,
    0.441,
    1.675,
    1.036,
    0.035,
    -0.381,
    1.252,
    -0.022,
    0.191,
    -0.047,
    1.076,
    1.024,
    0.585,
    0.522,
    0.639,
    0.814,
    1.054,
    -0.068,
    0.877,
    1.279 };
  for (const double r : { 0.0, 0.5, 1.0 })
  {
    for (const double s : { 0.0, 0.5, 1.0 })
    {
      for (const double t : { 0.0, 0.5, 1.0 })
      {
        ASSERT_GT(TrilinearDeterminant(X.data(), r, s, t), 0.0) << r << " " << s << " " << t;
      }
    }
  }
  ASSERT_LT(TrilinearDeterminant(X.data(), 1.0, 0.0, 0.725), 0.0);
  const JacobianCertificate certificate =
    JacobianValidity::Get(ElementType::Hexahedron).Certify(X.data());
  EXPECT_EQ(certificate.Verdict, JacobianVerdict::Inverted);
  EXPECT_GT(certificate.Subdomains, 1);
  EXPECT_LT(certificate.MinimumValue, 0.0);
  EXPECT_GE(certificate.MinimumValue, TrilinearDeterminant(X.data(), 1.0, 0.0, 0.725) * 1.2);
}

// p(r, s, t) = (3 r - 1)^2 + eps on the hexahedron's space: positive samples at r = 0, 1/2, 1
// for eps > -1/4, but negative Bezier coefficients; the minimum eps is at r = 1/3, never a
// dyadic subdomain vertex. Three answers: proved after subdivision, found inverted after
// subdivision, undecided within rounding of 0.
TEST(JacobianValidity, SubdivisionDecidesOrGivesUpHonestly)
{
  const JacobianValidity& validity = JacobianValidity::Get(ElementType::Hexahedron);
  const BezierSpace& space = validity.Space();
  auto certify = [&](double eps)
  {
    std::vector<double> samples(static_cast<std::size_t>(space.NumberOfCoefficients()));
    for (int k = 0; k < space.NumberOfCoefficients(); ++k)
    {
      const double r = space.LatticePoint(k)[0];
      samples[static_cast<std::size_t>(k)] = (3 * r - 1) * (3 * r - 1) + eps;
    }
    return validity.CertifySamples(samples.data());
  };
  const JacobianCertificate valid = certify(1e-3);
  EXPECT_EQ(valid.Verdict, JacobianVerdict::Valid);
  EXPECT_GT(valid.Subdomains, 1);
  EXPECT_GT(valid.LowerBound, 0.0);
  EXPECT_LE(valid.LowerBound, 1e-3);

  const JacobianCertificate inverted = certify(-1e-3);
  EXPECT_EQ(inverted.Verdict, JacobianVerdict::Inverted);
  EXPECT_GT(inverted.Subdomains, 1);
  EXPECT_LT(inverted.MinimumValue, 0.0);
  EXPECT_GE(inverted.MinimumValue, -1e-3);

  // Within the margin of 0 from above, or so little below 0 that the nearest dyadic points are
  // still positive after the maximum number of splits.
  for (const double eps : { 1e-14, -1e-20 })
  {
    const JacobianCertificate undecided = certify(eps);
    EXPECT_EQ(undecided.Verdict, JacobianVerdict::Undecided) << eps;
    EXPECT_GT(undecided.MinimumValue, 0.0);
    EXPECT_LE(undecided.LowerBound, 1e-12 * 4.0);
  }
}

// det J of any element type at a master point from the reference element's shape functions.
double MasterDeterminant(const ReferenceElement& ref, const double* X, const double* xi)
{
  const int d = ref.Dimension();
  std::vector<double> dN(static_cast<std::size_t>(ref.NumberOfNodes() * d));
  ref.EvaluateShapeFunctions(xi, nullptr, dN.data());
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
  J.topLeftCorner(d, d).setZero();
  for (int i = 0; i < ref.NumberOfNodes(); ++i)
  {
    for (int r = 0; r < d; ++r)
    {
      for (int c = 0; c < d; ++c)
      {
        J(r, c) += X[i * d + r] * dN[static_cast<std::size_t>(i * d + c)];
      }
    }
  }
  return J.determinant();
}

// +1, or -1 when the ideal element itself has det J < 0 in master coordinates (VTK's wedge).
double IdealSign(const ReferenceElement& ref)
{
  const double centre[3] = { 0.25, 0.25, 0.25 };
  return MasterDeterminant(ref, hcs::testing::IdealNodes(ref).data(), centre) < 0.0 ? -1.0 : 1.0;
}

// Dense samples of the master element (the pyramid without its apex, where det J = 0 always).
std::vector<std::array<double, 3>> DensePoints(ElementType type)
{
  std::vector<std::array<double, 3>> points;
  const int n = 16;
  const int dim = ElementDimension(type);
  for (int a = 0; a <= n; ++a)
  {
    for (int b = 0; b <= n; ++b)
    {
      for (int c = 0; c <= (dim == 3 ? n : 0); ++c)
      {
        const double r = double(a) / n, s = double(b) / n, t = double(c) / n;
        const bool simplex = type == ElementType::Triangle || type == ElementType::Tetrahedron;
        if ((simplex && r + s + t > 1.0 + 1e-12) ||
            (type == ElementType::Wedge && r + s > 1.0 + 1e-12) ||
            (type == ElementType::Pyramid && t > 0.95))
        {
          continue;
        }
        points.push_back({ r, s, t });
      }
    }
  }
  return points;
}

TEST(JacobianValidity, AgreesWithDenseSamplingOnRandomElementsOfEveryType)
{
  std::mt19937 rng(17);
  for (const auto& [type, order] : FamiliesAndOrders(2))
  {
    SCOPED_TRACE(std::string(ElementTypeName(type)) + " of order " + std::to_string(order));
    const ReferenceElement& ref = ReferenceElement::Get(type, order);
    const JacobianValidity& validity = JacobianValidity::Get(type, order);
    const auto points = DensePoints(type);
    const double sign = IdealSign(ref);
    int counts[3] = { 0, 0, 0 };
    int subdivided = 0;
    int hiddenInversions = 0; // inverted, but positive at every quadrature point and corner
    for (const double amplitude : { 0.15, 0.5, 1.5 })
    {
      for (int trial = 0; trial < 100; ++trial)
      {
        const std::vector<double> X = hcs::testing::PerturbedElement(ref, amplitude, rng);
        const JacobianCertificate certificate = validity.Certify(X.data());
        double dense = HUGE_VAL;
        double scale = 0.0;
        for (const auto& xi : points)
        {
          // VTK's pyramid: det J = (1 - t)^2 P(r, s); compare P (the apex is excluded).
          const double value = sign * MasterDeterminant(ref, X.data(), xi.data()) /
                               (type == ElementType::Pyramid ? (1 - xi[2]) * (1 - xi[2]) : 1.0);
          dense = std::min(dense, value);
          scale = std::max(scale, std::abs(value));
        }
        ++counts[static_cast<int>(certificate.Verdict)];
        subdivided += certificate.Subdomains > 1 ? 1 : 0;
        if (certificate.Verdict == JacobianVerdict::Valid)
        {
          // Proved: no point of the cell is non-positive, and the bound is below every value.
          EXPECT_GT(dense, 0.0) << ElementTypeName(type);
          EXPECT_LE(certificate.LowerBound, dense * (1 + 1e-9)) << ElementTypeName(type);
        }
        else
        {
          // A non-positive value was found (or the minimum is within rounding of 0): dense
          // sampling must see a value near or below 0 too.
          EXPECT_LT(dense, 0.05 * scale) << ElementTypeName(type);
          hiddenInversions += ElementMinimumDeterminant(ref, X.data()) > 0.0 ? 1 : 0;
        }
        EXPECT_LE(certificate.LowerBound, certificate.MinimumValue);
      }
    }
    std::cout << ElementTypeName(type) << " of order " << order << ": valid " << counts[0]
              << ", inverted " << counts[1] << ", undecided " << counts[2] << ", subdivided "
              << subdivided << ", inverted but positive at the quadrature points and corners "
              << hiddenInversions << "\n";
    EXPECT_GT(counts[0], 20) << ElementTypeName(type);
    EXPECT_GT(counts[1], 10) << ElementTypeName(type);
    EXPECT_LE(counts[2], 4) << ElementTypeName(type);
  }
}

} // namespace
