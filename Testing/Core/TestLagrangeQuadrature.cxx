// The Gauss-Jacobi and the high-order element rules against closed-form integrals: each rule
// must integrate every monomial up to the degree of its element's Jacobian determinant
// exactly, and a Gauss rule with n points must fail at degree 2n (so that the test would see a
// rule with too few points).
#include "hcsQuadrature.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace
{
using namespace hcs;

double Factorial(int n)
{
  return std::tgamma(n + 1.0);
}

// int over the unit simplex of x^a y^b (z^c) = a! b! c! / (a + b + c + n)!.
double SimplexMonomial(int dim, int a, int b, int c)
{
  return Factorial(a) * Factorial(b) * Factorial(c) / Factorial(a + b + c + dim);
}

double Integrate(const QuadratureRule& rule, int a, int b, int c)
{
  double sum = 0.0;
  for (int q = 0; q < rule.NumberOfPoints(); ++q)
  {
    const double* x = &rule.Points[q * rule.Dimension];
    double f = std::pow(x[0], a);
    if (rule.Dimension > 1)
      f *= std::pow(x[1], b);
    if (rule.Dimension > 2)
      f *= std::pow(x[2], c);
    sum += rule.Weights[q] * f;
  }
  return sum;
}

TEST(LagrangeQuadrature, GaussJacobiIsExactToDegreeTwoNMinusOneAndNoFurther)
{
  for (double alpha : { 0.0, 1.0, 2.0, 0.5 })
  {
    for (int n = 1; n <= 12; ++n)
    {
      const QuadratureRule rule = GaussJacobiUnitInterval(n, alpha);
      for (int k = 0; k <= 2 * n; ++k)
      {
        // int_0^1 (1 - x)^alpha x^k dx = Beta(k + 1, alpha + 1).
        const double exact =
          std::tgamma(k + 1.0) * std::tgamma(alpha + 1.0) / std::tgamma(k + alpha + 2.0);
        double sum = 0.0;
        for (int q = 0; q < n; ++q)
        {
          EXPECT_GT(rule.Weights[q], 0.0);
          EXPECT_GT(rule.Points[q], 0.0);
          EXPECT_LT(rule.Points[q], 1.0);
          sum += rule.Weights[q] * std::pow(rule.Points[q], k);
        }
        if (k <= 2 * n - 1)
        {
          EXPECT_NEAR(sum, exact, 1e-14 * (1 + exact))
            << "n " << n << " k " << k << " alpha " << alpha;
        }
        else if (n <= 6)
        {
          // The error at degree 2n is int w pi_n^2 (pi_n the monic orthogonal polynomial): it
          // shrinks like 16^-n, below rounding beyond a few points.
          EXPECT_GT(std::abs(sum - exact), 1e-12 * exact) << "n " << n << " exact at 2n";
        }
      }
    }
  }
}

TEST(LagrangeQuadrature, GaussLegendreBeyondFivePointsAgreesWithTheClosedForms)
{
  // n = 1..5 are written out; the general Golub-Welsch path must give the same rules.
  for (int n = 1; n <= 5; ++n)
  {
    const QuadratureRule closed = GaussLegendreUnitInterval(n);
    const QuadratureRule general = GaussJacobiUnitInterval(n, 0.0);
    for (int q = 0; q < n; ++q)
    {
      EXPECT_NEAR(closed.Points[q], general.Points[q], 1e-15);
      EXPECT_NEAR(closed.Weights[q], general.Weights[q], 1e-15);
    }
  }
  EXPECT_EQ(GaussLegendreUnitInterval(9).NumberOfPoints(), 9);
}

TEST(LagrangeQuadrature, ElementRulesIntegrateTheDeterminantDegreeExactly)
{
  const ElementType families[] = { ElementType::Triangle,
    ElementType::Quadrilateral,
    ElementType::Tetrahedron,
    ElementType::Hexahedron,
    ElementType::Wedge };
  for (ElementType type : families)
  {
    for (int p = 2; p <= MaximumLagrangeOrder; ++p)
    {
      SCOPED_TRACE(std::string(ElementTypeName(type)) + " order " + std::to_string(p));
      const QuadratureRule rule = LagrangeQuadrature(type, p);
      const DeterminantDegree degree = JacobianDeterminantDegree(type, p);
      const int dim = rule.Dimension;
      const int top = std::max(degree.Total, degree.PerDirection);
      for (int a = 0; a <= top; ++a)
        for (int b = 0; b <= top; ++b)
          for (int c = 0; c <= (dim == 3 ? top : 0); ++c)
          {
            double exact = 0.0;
            bool covered = false;
            switch (type)
            {
              case ElementType::Triangle:
                covered = a + b <= degree.Total;
                exact = SimplexMonomial(2, a, b, 0);
                break;
              case ElementType::Tetrahedron:
                covered = a + b + c <= degree.Total;
                exact = SimplexMonomial(3, a, b, c);
                break;
              case ElementType::Quadrilateral:
                covered = a <= degree.PerDirection && b <= degree.PerDirection;
                exact = 1.0 / ((a + 1.0) * (b + 1.0));
                break;
              case ElementType::Hexahedron:
                covered =
                  a <= degree.PerDirection && b <= degree.PerDirection && c <= degree.PerDirection;
                exact = 1.0 / ((a + 1.0) * (b + 1.0) * (c + 1.0));
                break;
              case ElementType::Wedge:
                covered = a + b <= degree.Total && c <= degree.PerDirection;
                exact = SimplexMonomial(2, a, b, 0) / (c + 1.0);
                break;
              case ElementType::Pyramid:
                break;
            }
            if (covered)
            {
              EXPECT_NEAR(Integrate(rule, a, b, c), exact, 1e-14)
                << "monomial " << a << " " << b << " " << c;
            }
          }
    }
  }
}

TEST(LagrangeQuadrature, DeterminantDegreesOfTheFamilies)
{
  // det of the Jacobian: n factors of degree p - 1 (simplex); per direction one factor of
  // degree p - 1 and n - 1 of degree p (tensor product).
  EXPECT_EQ(JacobianDeterminantDegree(ElementType::Triangle, 4).Total, 6);
  EXPECT_EQ(JacobianDeterminantDegree(ElementType::Tetrahedron, 4).Total, 9);
  EXPECT_EQ(JacobianDeterminantDegree(ElementType::Quadrilateral, 4).PerDirection, 7);
  EXPECT_EQ(JacobianDeterminantDegree(ElementType::Hexahedron, 4).PerDirection, 11);
  EXPECT_EQ(JacobianDeterminantDegree(ElementType::Wedge, 4).Total, 10);
  EXPECT_EQ(JacobianDeterminantDegree(ElementType::Wedge, 4).PerDirection, 11);
  // Order 1 keeps the linear default rules.
  EXPECT_EQ(LagrangeQuadrature(ElementType::Hexahedron, 1).NumberOfPoints(),
    DefaultQuadrature(ElementType::Hexahedron).NumberOfPoints());
}

} // namespace
