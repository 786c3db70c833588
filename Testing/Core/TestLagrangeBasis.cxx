// Lagrange shape functions of every family and order against their defining properties and
// against finite differences: nodal interpolation (N_i(x_j) = delta_ij), exact reproduction of
// the family's polynomial space, gradients, and the lattice itself (VTK's node order is checked
// against VTK's cells in Testing/VTK/TestLagrangeCells).
#include "hcsLagrangeBasis.h"
#include "hcsReferenceElement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <string>

namespace
{
using namespace hcs;

const ElementType Families[] = { ElementType::Triangle,
  ElementType::Quadrilateral,
  ElementType::Tetrahedron,
  ElementType::Hexahedron,
  ElementType::Wedge };

// A random point of the master element.
std::array<double, 3> RandomMasterPoint(ElementType type, std::mt19937& rng)
{
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::array<double, 3> x = { unit(rng), unit(rng), unit(rng) };
  auto simplex = [&](int dim)
  {
    double sum = 0.0;
    for (int c = 0; c < dim; ++c)
      sum += x[c];
    if (sum > 1.0)
    {
      for (int c = 0; c < dim; ++c)
        x[c] *= 0.999 / sum * unit(rng);
    }
  };
  if (type == ElementType::Triangle || type == ElementType::Wedge)
    simplex(2);
  if (type == ElementType::Tetrahedron)
    simplex(3);
  return x;
}

// Whether the monomial r^a s^b t^c lies in the family's space of order p.
bool InSpace(ElementType type, int p, int a, int b, int c)
{
  switch (type)
  {
    case ElementType::Triangle:
      return c == 0 && a + b <= p;
    case ElementType::Tetrahedron:
      return a + b + c <= p;
    case ElementType::Quadrilateral:
      return c == 0 && a <= p && b <= p;
    case ElementType::Hexahedron:
      return a <= p && b <= p && c <= p;
    case ElementType::Wedge:
      return a + b <= p && c <= p;
    case ElementType::Pyramid:
      return false;
  }
  return false;
}

TEST(LagrangeBasis, LatticeHasTheNodeCountOfTheFamilyAndStartsWithTheLinearVertices)
{
  for (ElementType type : Families)
  {
    for (int p = 1; p <= MaximumLagrangeOrder; ++p)
    {
      SCOPED_TRACE(std::string(ElementTypeName(type)) + " order " + std::to_string(p));
      const auto lattice = LagrangeLattice(type, p);
      ASSERT_EQ(static_cast<int>(lattice.size()), LagrangeNodeCount(type, p));
      EXPECT_EQ(LagrangeOrderFromNodeCount(type, static_cast<int>(lattice.size())), p);
      std::set<std::array<int, 3>> unique(lattice.begin(), lattice.end());
      EXPECT_EQ(unique.size(), lattice.size()) << "a lattice point appears twice";
      const ReferenceElement& linear = ReferenceElement::Get(type);
      const int dim = linear.Dimension();
      for (int v = 0; v < linear.NumberOfNodes(); ++v)
      {
        for (int c = 0; c < dim; ++c)
        {
          EXPECT_EQ(
            lattice[v][c], static_cast<int>(std::lround(linear.MasterNodes()[v * dim + c] * p)))
            << "vertex " << v;
        }
      }
    }
  }
}

TEST(LagrangeBasis, ShapeFunctionsInterpolateTheNodes)
{
  for (ElementType type : Families)
  {
    for (int p = 1; p <= MaximumLagrangeOrder; ++p)
    {
      const LagrangeBasis basis(type, p);
      const int n = basis.NumberOfNodes();
      std::vector<double> N(n);
      double xi[3];
      double worst = 0.0;
      for (int j = 0; j < n; ++j)
      {
        basis.MasterNode(j, xi);
        basis.Evaluate(xi, N.data(), nullptr);
        for (int i = 0; i < n; ++i)
        {
          worst = std::max(worst, std::abs(N[i] - (i == j ? 1.0 : 0.0)));
        }
      }
      EXPECT_LT(worst, 1e-11) << ElementTypeName(type) << " order " << p;
    }
  }
}

TEST(LagrangeBasis, ReproducesEveryPolynomialOfItsSpace)
{
  std::mt19937 rng(5);
  for (ElementType type : Families)
  {
    for (int p = 1; p <= 5; ++p)
    {
      const LagrangeBasis basis(type, p);
      const int n = basis.NumberOfNodes();
      const int dim = basis.Dimension();
      std::vector<double> N(n), dN(n * dim);
      double worst = 0.0;
      for (int trial = 0; trial < 20; ++trial)
      {
        const auto x = RandomMasterPoint(type, rng);
        basis.Evaluate(x.data(), N.data(), dN.data());
        for (int a = 0; a <= p; ++a)
          for (int b = 0; b <= p; ++b)
            for (int c = 0; c <= (dim == 3 ? p : 0); ++c)
            {
              if (!InSpace(type, p, a, b, c))
                continue;
              // Interpolant of the monomial and of its gradient vs the closed forms.
              auto f = [&](const double* y) {
                return std::pow(y[0], a) * std::pow(y[1], b) * (dim == 3 ? std::pow(y[2], c) : 1.0);
              };
              double value = 0.0;
              double gradient[3] = { 0, 0, 0 };
              for (int i = 0; i < n; ++i)
              {
                double xi[3] = { 0, 0, 0 };
                basis.MasterNode(i, xi);
                value += N[i] * f(xi);
                for (int k = 0; k < dim; ++k)
                  gradient[k] += dN[i * dim + k] * f(xi);
              }
              worst = std::max(worst, std::abs(value - f(x.data())));
              const int e[3] = { a, b, c };
              for (int k = 0; k < dim; ++k)
              {
                double exact = e[k] == 0 ? 0.0 : e[k] * std::pow(x[k], e[k] - 1);
                for (int m = 0; m < dim; ++m)
                  exact *= m == k ? 1.0 : std::pow(x[m], e[m]);
                worst = std::max(worst, std::abs(gradient[k] - exact));
              }
            }
      }
      EXPECT_LT(worst, 1e-9) << ElementTypeName(type) << " order " << p;
    }
  }
}

TEST(LagrangeBasis, GradientsMatchFiniteDifferences)
{
  std::mt19937 rng(6);
  for (ElementType type : Families)
  {
    for (int p = 1; p <= MaximumLagrangeOrder; ++p)
    {
      const LagrangeBasis basis(type, p);
      const int n = basis.NumberOfNodes();
      const int dim = basis.Dimension();
      std::vector<double> dN(n * dim), plus(n), minus(n);
      double worst = 0.0;
      for (int trial = 0; trial < 5; ++trial)
      {
        const auto x = RandomMasterPoint(type, rng);
        basis.Evaluate(x.data(), nullptr, dN.data());
        const double h = 1e-6;
        for (int k = 0; k < dim; ++k)
        {
          auto xp = x, xm = x;
          xp[k] += h;
          xm[k] -= h;
          basis.Evaluate(xp.data(), plus.data(), nullptr);
          basis.Evaluate(xm.data(), minus.data(), nullptr);
          for (int i = 0; i < n; ++i)
          {
            worst = std::max(worst, std::abs((plus[i] - minus[i]) / (2 * h) - dN[i * dim + k]));
          }
        }
      }
      // Shape functions of order 6 have derivatives of order 100: relative 1e-7.
      EXPECT_LT(worst, 1e-5) << ElementTypeName(type) << " order " << p;
    }
  }
}

TEST(LagrangeBasis, OrderOneIsTheLinearElement)
{
  std::mt19937 rng(7);
  for (ElementType type : Families)
  {
    const LagrangeBasis basis(type, 1);
    const ReferenceElement& linear = ReferenceElement::Get(type);
    const int n = linear.NumberOfNodes();
    const int dim = linear.Dimension();
    ASSERT_EQ(basis.NumberOfNodes(), n);
    std::vector<double> N1(n), dN1(n * dim), N2(n), dN2(n * dim);
    for (int trial = 0; trial < 10; ++trial)
    {
      const auto x = RandomMasterPoint(type, rng);
      basis.Evaluate(x.data(), N1.data(), dN1.data());
      linear.EvaluateShapeFunctions(x.data(), N2.data(), dN2.data());
      for (int i = 0; i < n; ++i)
      {
        EXPECT_NEAR(N1[i], N2[i], 1e-14);
        for (int k = 0; k < dim; ++k)
          EXPECT_NEAR(dN1[i * dim + k], dN2[i * dim + k], 1e-14);
      }
    }
  }
}

TEST(LagrangeBasis, OneDimensionalPolynomialsAreTheClosedForms)
{
  // Order 2 on {0, 1/2, 1}: L0 = (2x - 1)(x - 1), L1 = 4x(1 - x), L2 = x(2x - 1).
  for (double x : { -0.3, 0.0, 0.2, 0.5, 0.9, 1.4 })
  {
    double L[3], dL[3];
    LagrangePolynomials1D(2, x, L, dL);
    EXPECT_NEAR(L[0], (2 * x - 1) * (x - 1), 1e-15);
    EXPECT_NEAR(L[1], 4 * x * (1 - x), 1e-15);
    EXPECT_NEAR(L[2], x * (2 * x - 1), 1e-15);
    EXPECT_NEAR(dL[0], 4 * x - 3, 1e-14);
    EXPECT_NEAR(dL[1], 4 - 8 * x, 1e-14);
    EXPECT_NEAR(dL[2], 4 * x - 1, 1e-14);
  }
}

} // namespace
