#include "hcsCertificateRule.h"

#include "hcsJacobianValidity.h"
#include "hcsReferenceElement.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>

namespace hcs
{

namespace
{

constexpr double Infinity = std::numeric_limits<double>::infinity();

// Closed Newton-Cotes weight of lattice coordinate a of a simplex factor (its multi-index sum
// is the degree), on the unit segment or triangle; 0 when no such rule is tabulated.
double NewtonCotesWeight(const SimplexFactor& factor, double coordinate)
{
  if (factor.Dimension == 1 && factor.Degree == 1)
  {
    return 0.5;
  }
  if (factor.Dimension == 1 && factor.Degree == 2)
  {
    return coordinate == 0.5 ? 4.0 / 6.0 : 1.0 / 6.0; // Simpson
  }
  if (factor.Dimension == 2 && factor.Degree == 1)
  {
    return 1.0 / 6.0; // the triangle's vertices
  }
  return 0.0;
}

bool KeepsDefaultRule(ElementType type, const BezierSpace& space)
{
  if (type == ElementType::Pyramid || space.SamplesAreCoefficients())
  {
    return true;
  }
  for (int f = 0; f < space.NumberOfFactors(); ++f)
  {
    if (NewtonCotesWeight(space.Factor(f), 0.0) == 0.0)
    {
      return true;
    }
  }
  return false;
}

// Adds a point with a weight, merged with an equal point already there.
void AddPoint(QuadratureRule& rule, const double* x, double weight)
{
  const int d = rule.Dimension;
  for (int q = 0; q < rule.NumberOfPoints(); ++q)
  {
    const double* p = &rule.Points[static_cast<std::size_t>(q * d)];
    double distance = 0.0;
    for (int c = 0; c < d; ++c)
    {
      distance = std::max(distance, std::abs(p[c] - x[c]));
    }
    if (distance < 1e-14)
    {
      rule.Weights[static_cast<std::size_t>(q)] += weight;
      return;
    }
  }
  rule.Points.insert(rule.Points.end(), x, x + d);
  rule.Weights.push_back(weight);
}

} // namespace

QuadratureRule CertificateQuadrature(ElementType type)
{
  const QuadratureRule standard = DefaultQuadrature(type);
  const BezierSpace space = JacobianDeterminantSpace(type);
  if (KeepsDefaultRule(type, space))
  {
    return standard;
  }
  QuadratureRule rule;
  rule.Dimension = standard.Dimension;
  for (int q = 0; q < standard.NumberOfPoints(); ++q)
  {
    AddPoint(rule,
      &standard.Points[static_cast<std::size_t>(q * rule.Dimension)],
      0.5 * standard.Weights[static_cast<std::size_t>(q)]);
  }
  for (int k = 0; k < space.NumberOfCoefficients(); ++k)
  {
    // Factor after factor: the lattice point's coordinates of factor f start at `offset`.
    const double* x = space.LatticePoint(k);
    double weight = 0.5;
    int offset = 0;
    for (int f = 0; f < space.NumberOfFactors(); ++f)
    {
      weight *= NewtonCotesWeight(space.Factor(f), x[offset]);
      offset += space.Factor(f).Dimension;
    }
    AddPoint(rule, x, weight);
  }
  return rule;
}

const ReferenceElement& CertificateReference(ElementType type, int order)
{
  if (order != 1)
  {
    return ReferenceElement::Get(type, order);
  }
  static std::array<std::unique_ptr<ReferenceElement>, NumberOfElementTypes> elements;
  static std::array<std::once_flag, NumberOfElementTypes> built;
  const auto t = static_cast<std::size_t>(type);
  std::call_once(built[t],
    [&]()
    {
      const BezierSpace space = JacobianDeterminantSpace(type);
      if (!KeepsDefaultRule(type, space))
      {
        elements[t] = std::make_unique<ReferenceElement>(type, 1, CertificateQuadrature(type));
      }
    });
  return elements[t] ? *elements[t] : ReferenceElement::Get(type);
}

namespace
{

// det S at master point xi: det D(phi_P) / det D(phi_I) (the ideal's sign corrects VTK's wedge).
double DeterminantAt(const ReferenceElement& ref, const double* X, const double* xi)
{
  constexpr int MaximumNodes = 8;
  double dN[3 * MaximumNodes];
  ref.EvaluateShapeFunctions(xi, nullptr, dN);
  Eigen::Matrix3d physical = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d ideal = Eigen::Matrix3d::Zero();
  for (int i = 0; i < ref.NumberOfNodes(); ++i)
  {
    for (int r = 0; r < 3; ++r)
    {
      for (int c = 0; c < 3; ++c)
      {
        physical(r, c) += X[3 * i + r] * dN[3 * i + c];
        ideal(r, c) += ref.IdealNodes()[3 * i + r] * dN[3 * i + c];
      }
    }
  }
  return physical.determinant() / ideal.determinant();
}

// The master point clamped into the element: the wedge's triangle r + s <= 1, the pyramid's
// t below its apex (a degenerate point of the map).
void ClampToMaster(ElementType type, double* xi)
{
  for (int c = 0; c < 3; ++c)
  {
    xi[c] = std::min(1.0, std::max(0.0, xi[c]));
  }
  if (type == ElementType::Wedge && xi[0] + xi[1] > 1.0)
  {
    const double excess = 0.5 * (xi[0] + xi[1] - 1.0);
    xi[0] -= excess;
    xi[1] -= excess;
  }
  if (type == ElementType::Pyramid)
  {
    xi[2] = std::min(xi[2], 1.0 - 1.0 / 64.0);
  }
}

} // namespace

double FindFoldWitness(const ReferenceElement& rule, const double* X, double xi[3])
{
  const ElementType type = rule.Type();
  const bool volume =
    type == ElementType::Hexahedron || type == ElementType::Wedge || type == ElementType::Pyramid;
  if (!volume || rule.Order() != 1)
  {
    return Infinity;
  }
  for (int q = 0; q < rule.NumberOfQuadraturePoints(); ++q)
  {
    if (!(DeterminantAt(rule, X, rule.QuadraturePoint(q)) > 0.0))
    {
      return Infinity; // the rule sees the fold already
    }
  }
  constexpr int Grid = 8;
  double best = Infinity;
  double point[3];
  for (int i = 0; i <= Grid; ++i)
  {
    for (int j = 0; j <= Grid; ++j)
    {
      for (int k = 0; k <= Grid; ++k)
      {
        point[0] = double(i) / Grid;
        point[1] = double(j) / Grid;
        point[2] = double(k) / Grid;
        ClampToMaster(type, point);
        const double value = DeterminantAt(rule, X, point);
        if (value < best)
        {
          best = value;
          std::copy(point, point + 3, xi);
        }
      }
    }
  }
  double step = 0.5 / Grid;
  for (int level = 0; level < 3; ++level, step *= 0.5)
  {
    const double centre[3] = { xi[0], xi[1], xi[2] };
    for (int offset = 0; offset < 27; ++offset)
    {
      point[0] = centre[0] + step * (offset % 3 - 1);
      point[1] = centre[1] + step * (offset / 3 % 3 - 1);
      point[2] = centre[2] + step * (offset / 9 - 1);
      ClampToMaster(type, point);
      const double value = DeterminantAt(rule, X, point);
      if (value < best)
      {
        best = value;
        std::copy(point, point + 3, xi);
      }
    }
  }
  return best;
}

std::unique_ptr<ReferenceElement> WitnessReference(ElementType type, const double xi[3])
{
  QuadratureRule rule = CertificateQuadrature(type);
  double measure = 0.0;
  for (double& w : rule.Weights)
  {
    measure += w;
    w *= 1.0 - WitnessShare;
  }
  AddPoint(rule, xi, WitnessShare * measure);
  return std::make_unique<ReferenceElement>(type, 1, rule);
}

} // namespace hcs
