#include "hcsQuadrature.h"

#include <cmath>
#include <stdexcept>

namespace hcs
{

QuadratureRule GaussLegendreUnitInterval(int n)
{
  // Nodes and weights on [-1, 1], mapped to [0, 1] below.
  std::vector<double> x, w;
  switch (n)
  {
    case 1:
      x = { 0.0 };
      w = { 2.0 };
      break;
    case 2:
      x = { -1.0 / std::sqrt(3.0), 1.0 / std::sqrt(3.0) };
      w = { 1.0, 1.0 };
      break;
    case 3:
      x = { -std::sqrt(0.6), 0.0, std::sqrt(0.6) };
      w = { 5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0 };
      break;
    case 4:
    {
      const double a = std::sqrt(3.0 / 7.0 - 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
      const double b = std::sqrt(3.0 / 7.0 + 2.0 / 7.0 * std::sqrt(6.0 / 5.0));
      const double wa = (18.0 + std::sqrt(30.0)) / 36.0;
      const double wb = (18.0 - std::sqrt(30.0)) / 36.0;
      x = { -b, -a, a, b };
      w = { wb, wa, wa, wb };
      break;
    }
    case 5:
    {
      const double a = std::sqrt(5.0 - 2.0 * std::sqrt(10.0 / 7.0)) / 3.0;
      const double b = std::sqrt(5.0 + 2.0 * std::sqrt(10.0 / 7.0)) / 3.0;
      const double wa = (322.0 + 13.0 * std::sqrt(70.0)) / 900.0;
      const double wb = (322.0 - 13.0 * std::sqrt(70.0)) / 900.0;
      x = { -b, -a, 0.0, a, b };
      w = { wb, wa, 128.0 / 225.0, wa, wb };
      break;
    }
    default:
      throw std::invalid_argument("GaussLegendreUnitInterval: 1 to 5 points");
  }
  QuadratureRule rule;
  rule.Dimension = 1;
  for (int i = 0; i < n; ++i)
  {
    rule.Points.push_back(0.5 * (x[i] + 1.0));
    rule.Weights.push_back(0.5 * w[i]);
  }
  return rule;
}

namespace
{

QuadratureRule TensorRule(int dimension, int n)
{
  const QuadratureRule line = GaussLegendreUnitInterval(n);
  QuadratureRule rule;
  rule.Dimension = dimension;
  const int nk = dimension == 3 ? n : 1;
  for (int k = 0; k < nk; ++k)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int i = 0; i < n; ++i)
      {
        rule.Points.push_back(line.Points[i]);
        rule.Points.push_back(line.Points[j]);
        double weight = line.Weights[i] * line.Weights[j];
        if (dimension == 3)
        {
          rule.Points.push_back(line.Points[k]);
          weight *= line.Weights[k];
        }
        rule.Weights.push_back(weight);
      }
    }
  }
  return rule;
}

} // namespace

namespace
{
// Half the weight on the Gauss points, half on the corners of the unit square / cube. Both rules
// integrate multilinear functions exactly, so the blend does too (ideal measure exact), and the
// corners make the objective see what the inversion test sees: a quadrilateral or hexahedron
// folded at one corner has positive determinants at all Gauss points, so a Gauss-only objective
// is blind to it and the smoother would stop there.
QuadratureRule WithCorners(QuadratureRule gauss, int dimension)
{
  for (double& w : gauss.Weights)
  {
    w *= 0.5;
  }
  const int corners = 1 << dimension;
  for (int c = 0; c < corners; ++c)
  {
    for (int d = 0; d < dimension; ++d)
    {
      gauss.Points.push_back((c >> d) & 1 ? 1.0 : 0.0);
    }
    gauss.Weights.push_back(0.5 / corners);
  }
  return gauss;
}

// The same blend for the wedge: its 6 corners carry half of the measure 1/2.
QuadratureRule WithWedgeCorners(QuadratureRule interior)
{
  for (double& w : interior.Weights)
  {
    w *= 0.5;
  }
  const double corners[6][3] = {
    { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 0, 1 }, { 0, 1, 1 }
  };
  for (const auto& c : corners)
  {
    interior.Points.insert(interior.Points.end(), { c[0], c[1], c[2] });
    interior.Weights.push_back(0.25 / 6.0);
  }
  return interior;
}
} // namespace

QuadratureRule DefaultQuadrature(ElementType type)
{
  QuadratureRule rule;
  switch (type)
  {
    case ElementType::Triangle:
      rule.Dimension = 2;
      rule.Points = { 1.0 / 3.0, 1.0 / 3.0 };
      rule.Weights = { 0.5 };
      return rule;
    case ElementType::Tetrahedron:
      rule.Dimension = 3;
      rule.Points = { 0.25, 0.25, 0.25 };
      rule.Weights = { 1.0 / 6.0 };
      return rule;
    case ElementType::Quadrilateral:
      return WithCorners(TensorRule(2, 2), 2);
    case ElementType::Hexahedron:
      return WithCorners(TensorRule(3, 2), 3);
    case ElementType::Pyramid:
      return TensorRule(3, 2);
    case ElementType::Wedge:
    {
      const QuadratureRule line = GaussLegendreUnitInterval(2);
      const double triangle[3][2] = {
        { 1.0 / 6.0, 1.0 / 6.0 }, { 2.0 / 3.0, 1.0 / 6.0 }, { 1.0 / 6.0, 2.0 / 3.0 }
      };
      rule.Dimension = 3;
      for (int k = 0; k < 2; ++k)
      {
        for (const auto& p : triangle)
        {
          rule.Points.insert(rule.Points.end(), { p[0], p[1], line.Points[k] });
          rule.Weights.push_back(line.Weights[k] / 6.0);
        }
      }
      return WithWedgeCorners(rule);
    }
  }
  return rule;
}

} // namespace hcs
