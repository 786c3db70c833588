#include "hcsQuadrature.h"

#include <Eigen/Eigenvalues>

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
      if (n < 1)
      {
        throw std::invalid_argument("GaussLegendreUnitInterval: at least one point");
      }
      return GaussJacobiUnitInterval(n, 0.0);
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

namespace
{
// Recurrence of the orthonormal Jacobi polynomials on [-1, 1] for the weight
// (1 - x)^alpha (1 + x)^beta: x p_k = b_(k+1) p_(k+1) + a_k p_k + b_k p_(k-1).
double JacobiA(int k, double alpha, double beta)
{
  const double s = 2.0 * k + alpha + beta;
  if (k == 0)
  {
    return (beta - alpha) / (alpha + beta + 2.0);
  }
  return (beta * beta - alpha * alpha) / (s * (s + 2.0));
}

double JacobiB(int k, double alpha, double beta)
{
  const double s = 2.0 * k + alpha + beta;
  if (k == 1)
  {
    // The general formula's (s - 1) factor cancels against k + alpha + beta here; written out to
    // stay finite for alpha + beta = -1.
    return std::sqrt(4.0 * (1.0 + alpha) * (1.0 + beta) / ((s * s) * (s + 1.0)));
  }
  return std::sqrt(
    4.0 * k * (k + alpha) * (k + beta) * (k + alpha + beta) / (s * s * (s + 1.0) * (s - 1.0)));
}

// p_0 .. p_n at x (orthonormal, p_0 = 1 / sqrt(mu0)) and the derivative of p_n.
void OrthonormalJacobi(int n,
  double alpha,
  double beta,
  double mu0,
  double x,
  std::vector<double>& p,
  double& derivative)
{
  p.assign(static_cast<std::size_t>(n) + 1, 0.0);
  std::vector<double> dp(static_cast<std::size_t>(n) + 1, 0.0);
  p[0] = 1.0 / std::sqrt(mu0);
  for (int k = 0; k < n; ++k)
  {
    const double a = JacobiA(k, alpha, beta);
    const double bNext = JacobiB(k + 1, alpha, beta);
    const double previous = k > 0 ? p[static_cast<std::size_t>(k) - 1] : 0.0;
    const double dPrevious = k > 0 ? dp[static_cast<std::size_t>(k) - 1] : 0.0;
    const double b = k > 0 ? JacobiB(k, alpha, beta) : 0.0;
    const auto i = static_cast<std::size_t>(k);
    p[i + 1] = ((x - a) * p[i] - b * previous) / bNext;
    dp[i + 1] = (p[i] + (x - a) * dp[i] - b * dPrevious) / bNext;
  }
  derivative = dp[static_cast<std::size_t>(n)];
}
} // namespace

QuadratureRule GaussJacobiUnitInterval(int n, double alpha)
{
  if (n < 1 || !(alpha > -1.0))
  {
    throw std::invalid_argument("GaussJacobiUnitInterval: n >= 1 and alpha > -1");
  }
  const double beta = 0.0;
  // mu0 = int_-1^1 (1 - x)^alpha dx = 2^(alpha + 1) / (alpha + 1).
  const double mu0 = std::pow(2.0, alpha + 1.0) / (alpha + 1.0);
  Eigen::MatrixXd jacobi = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k)
  {
    jacobi(k, k) = JacobiA(k, alpha, beta);
    if (k + 1 < n)
    {
      jacobi(k, k + 1) = jacobi(k + 1, k) = JacobiB(k + 1, alpha, beta);
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(jacobi, Eigen::EigenvaluesOnly);
  QuadratureRule rule;
  rule.Dimension = 1;
  std::vector<double> p;
  for (int i = 0; i < n; ++i)
  {
    double x = solver.eigenvalues()(i);
    double derivative = 0.0;
    for (int step = 0; step < 3; ++step)
    {
      OrthonormalJacobi(n, alpha, beta, mu0, x, p, derivative);
      if (derivative != 0.0)
      {
        x -= p[static_cast<std::size_t>(n)] / derivative;
      }
    }
    OrthonormalJacobi(n, alpha, beta, mu0, x, p, derivative);
    double christoffel = 0.0;
    for (int k = 0; k < n; ++k)
    {
      christoffel += p[static_cast<std::size_t>(k)] * p[static_cast<std::size_t>(k)];
    }
    // x in [-1, 1] -> (1 + x) / 2 in [0, 1]; (1 - x)^alpha dx = 2^(alpha + 1) (1 - u)^alpha du.
    rule.Points.push_back(0.5 * (1.0 + x));
    rule.Weights.push_back(std::pow(0.5, alpha + 1.0) / christoffel);
  }
  return rule;
}

DeterminantDegree JacobianDeterminantDegree(ElementType type, int order)
{
  const int p = order;
  DeterminantDegree degree;
  switch (type)
  {
    case ElementType::Triangle:
      degree.Total = 2 * (p - 1);
      break;
    case ElementType::Tetrahedron:
      degree.Total = 3 * (p - 1);
      break;
    case ElementType::Quadrilateral:
      degree.PerDirection = 2 * p - 1;
      break;
    case ElementType::Hexahedron:
      degree.PerDirection = 3 * p - 1;
      break;
    case ElementType::Wedge:
      degree.Total = 3 * p - 2;
      degree.PerDirection = 3 * p - 1;
      break;
    case ElementType::Pyramid:
      break;
  }
  return degree;
}

namespace
{
// Points for degree d: 2n - 1 >= d.
int PointsForDegree(int degree)
{
  return degree < 1 ? 1 : (degree + 2) / 2;
}

// The collapsed rule on the unit triangle (dimension 2) or tetrahedron (dimension 3).
QuadratureRule CollapsedSimplexRule(int dimension, int degree)
{
  const int n = PointsForDegree(degree);
  const QuadratureRule first = GaussJacobiUnitInterval(n, dimension - 1.0);
  const QuadratureRule second =
    dimension == 3 ? GaussJacobiUnitInterval(n, 1.0) : GaussLegendreUnitInterval(n);
  const QuadratureRule third = GaussLegendreUnitInterval(n);
  QuadratureRule rule;
  rule.Dimension = dimension;
  const int nk = dimension == 3 ? n : 1;
  for (int i = 0; i < n; ++i)
  {
    for (int j = 0; j < n; ++j)
    {
      for (int k = 0; k < nk; ++k)
      {
        const double u = first.Points[static_cast<std::size_t>(i)];
        const double v = second.Points[static_cast<std::size_t>(j)];
        double weight =
          first.Weights[static_cast<std::size_t>(i)] * second.Weights[static_cast<std::size_t>(j)];
        rule.Points.push_back(u);
        rule.Points.push_back(v * (1.0 - u));
        if (dimension == 3)
        {
          const double w = third.Points[static_cast<std::size_t>(k)];
          rule.Points.push_back(w * (1.0 - u) * (1.0 - v));
          weight *= third.Weights[static_cast<std::size_t>(k)];
        }
        rule.Weights.push_back(weight);
      }
    }
  }
  return rule;
}
} // namespace

QuadratureRule LagrangeQuadrature(ElementType type, int order)
{
  if (order <= 1)
  {
    return DefaultQuadrature(type);
  }
  const DeterminantDegree degree = JacobianDeterminantDegree(type, order);
  switch (type)
  {
    case ElementType::Triangle:
      return CollapsedSimplexRule(2, degree.Total);
    case ElementType::Tetrahedron:
      return CollapsedSimplexRule(3, degree.Total);
    case ElementType::Quadrilateral:
      return TensorRule(2, PointsForDegree(degree.PerDirection));
    case ElementType::Hexahedron:
      return TensorRule(3, PointsForDegree(degree.PerDirection));
    case ElementType::Wedge:
    {
      const QuadratureRule triangle = CollapsedSimplexRule(2, degree.Total);
      const QuadratureRule line = GaussLegendreUnitInterval(PointsForDegree(degree.PerDirection));
      QuadratureRule rule;
      rule.Dimension = 3;
      for (int k = 0; k < line.NumberOfPoints(); ++k)
      {
        for (int q = 0; q < triangle.NumberOfPoints(); ++q)
        {
          rule.Points.insert(rule.Points.end(),
            { triangle.Points[2 * static_cast<std::size_t>(q)],
              triangle.Points[2 * static_cast<std::size_t>(q) + 1],
              line.Points[static_cast<std::size_t>(k)] });
          rule.Weights.push_back(triangle.Weights[static_cast<std::size_t>(q)] *
                                 line.Weights[static_cast<std::size_t>(k)]);
        }
      }
      return rule;
    }
    case ElementType::Pyramid:
      break;
  }
  throw std::invalid_argument("LagrangeQuadrature: no high-order pyramid");
}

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
