#include "hcsLagrangeBasis.h"

#include <stdexcept>
#include <string>

namespace hcs
{

namespace
{

using Point = std::array<int, 3>;

Point Add(const Point& a, const Point& b, int scale = 1)
{
  return { a[0] + scale * b[0], a[1] + scale * b[1], a[2] + scale * b[2] };
}

// The points strictly inside the segment from a to b (m intervals, step (b - a) / m).
void AppendSegmentInterior(std::vector<Point>& out, const Point& a, const Point& b, int m)
{
  const Point step = { (b[0] - a[0]) / m, (b[1] - a[1]) / m, (b[2] - a[2]) / m };
  for (int s = 1; s < m; ++s)
  {
    out.push_back(Add(a, step, s));
  }
}

// VTK's recursive triangle of order m with first corner p0 and steps e1, e2 (the other
// corners are p0 + m e1 and p0 + m e2): corners, edge nodes (0-1, 1-2, 2-0), then the order
// m - 3 triangle inside.
void AppendRecursiveTriangle(std::vector<Point>& out,
  const Point& p0,
  const Point& e1,
  const Point& e2,
  int m)
{
  if (m < 0)
  {
    return;
  }
  if (m == 0)
  {
    out.push_back(p0);
    return;
  }
  const Point p1 = Add(p0, e1, m);
  const Point p2 = Add(p0, e2, m);
  out.push_back(p0);
  out.push_back(p1);
  out.push_back(p2);
  AppendSegmentInterior(out, p0, p1, m);
  AppendSegmentInterior(out, p1, p2, m);
  AppendSegmentInterior(out, p2, p0, m);
  AppendRecursiveTriangle(out, Add(Add(p0, e1), e2), e1, e2, m - 3);
}

// VTK's recursive tetrahedron of order m with first corner p0 and steps e[0..2].
void AppendRecursiveTetrahedron(std::vector<Point>& out,
  const Point& p0,
  const std::array<Point, 3>& e,
  int m)
{
  if (m < 0)
  {
    return;
  }
  if (m == 0)
  {
    out.push_back(p0);
    return;
  }
  const Point v[4] = { p0, Add(p0, e[0], m), Add(p0, e[1], m), Add(p0, e[2], m) };
  for (const Point& corner : v)
  {
    out.push_back(corner);
  }
  constexpr int edges[6][2] = { { 0, 1 }, { 1, 2 }, { 2, 0 }, { 0, 3 }, { 1, 3 }, { 2, 3 } };
  for (const auto& edge : edges)
  {
    AppendSegmentInterior(out, v[edge[0]], v[edge[1]], m);
  }
  // Each face's interior is a triangle of order m - 3 whose first corner is next to the first
  // listed vertex and whose steps point to the other two.
  constexpr int faces[4][3] = { { 0, 1, 3 }, { 2, 3, 1 }, { 0, 3, 2 }, { 0, 2, 1 } };
  for (const auto& face : faces)
  {
    const Point& a = v[face[0]];
    const Point ab = {
      (v[face[1]][0] - a[0]) / m, (v[face[1]][1] - a[1]) / m, (v[face[1]][2] - a[2]) / m
    };
    const Point ac = {
      (v[face[2]][0] - a[0]) / m, (v[face[2]][1] - a[1]) / m, (v[face[2]][2] - a[2]) / m
    };
    AppendRecursiveTriangle(out, Add(Add(a, ab), ac), ab, ac, m - 3);
  }
  AppendRecursiveTetrahedron(out, Add(Add(Add(p0, e[0]), e[1]), e[2]), e, m - 4);
}

// Rows of the triangle lattice strictly inside (i, j >= 1, i + j <= p - 1), first index
// fastest, at height k: the wedge's triangle faces and layers.
void AppendTriangleRows(std::vector<Point>& out, int p, int k)
{
  for (int j = 1; j < p; ++j)
  {
    for (int i = 1; i + j < p; ++i)
    {
      out.push_back({ i, j, k });
    }
  }
}

std::vector<Point> QuadrilateralLattice(int p)
{
  std::vector<Point> out = { { 0, 0, 0 }, { p, 0, 0 }, { p, p, 0 }, { 0, p, 0 } };
  AppendSegmentInterior(out, { 0, 0, 0 }, { p, 0, 0 }, p);
  AppendSegmentInterior(out, { p, 0, 0 }, { p, p, 0 }, p);
  AppendSegmentInterior(out, { 0, p, 0 }, { p, p, 0 }, p);
  AppendSegmentInterior(out, { 0, 0, 0 }, { 0, p, 0 }, p);
  for (int j = 1; j < p; ++j)
  {
    for (int i = 1; i < p; ++i)
    {
      out.push_back({ i, j, 0 });
    }
  }
  return out;
}

std::vector<Point> HexahedronLattice(int p)
{
  std::vector<Point> out;
  for (const int k : { 0, p })
  {
    for (const Point& c :
      { Point{ 0, 0, k }, Point{ p, 0, k }, Point{ p, p, k }, Point{ 0, p, k } })
    {
      out.push_back(c);
    }
  }
  for (const int k : { 0, p })
  {
    AppendSegmentInterior(out, { 0, 0, k }, { p, 0, k }, p);
    AppendSegmentInterior(out, { p, 0, k }, { p, p, k }, p);
    AppendSegmentInterior(out, { 0, p, k }, { p, p, k }, p);
    AppendSegmentInterior(out, { 0, 0, k }, { 0, p, k }, p);
  }
  for (const Point& c : { Point{ 0, 0, 0 }, Point{ p, 0, 0 }, Point{ p, p, 0 }, Point{ 0, p, 0 } })
  {
    AppendSegmentInterior(out, c, { c[0], c[1], p }, p);
  }
  // Faces normal to i, then j, then k; within a face the lower free index runs fastest.
  for (const int i : { 0, p })
  {
    for (int k = 1; k < p; ++k)
      for (int j = 1; j < p; ++j)
        out.push_back({ i, j, k });
  }
  for (const int j : { 0, p })
  {
    for (int k = 1; k < p; ++k)
      for (int i = 1; i < p; ++i)
        out.push_back({ i, j, k });
  }
  for (const int k : { 0, p })
  {
    for (int j = 1; j < p; ++j)
      for (int i = 1; i < p; ++i)
        out.push_back({ i, j, k });
  }
  for (int k = 1; k < p; ++k)
    for (int j = 1; j < p; ++j)
      for (int i = 1; i < p; ++i)
        out.push_back({ i, j, k });
  return out;
}

std::vector<Point> WedgeLattice(int p)
{
  std::vector<Point> out;
  for (const int k : { 0, p })
  {
    for (const Point& c : { Point{ 0, 0, k }, Point{ p, 0, k }, Point{ 0, p, k } })
    {
      out.push_back(c);
    }
  }
  for (const int k : { 0, p })
  {
    AppendSegmentInterior(out, { 0, 0, k }, { p, 0, k }, p);
    AppendSegmentInterior(out, { p, 0, k }, { 0, p, k }, p);
    AppendSegmentInterior(out, { 0, p, k }, { 0, 0, k }, p);
  }
  for (const Point& c : { Point{ 0, 0, 0 }, Point{ p, 0, 0 }, Point{ 0, p, 0 } })
  {
    AppendSegmentInterior(out, c, { c[0], c[1], p }, p);
  }
  AppendTriangleRows(out, p, 0);
  AppendTriangleRows(out, p, p);
  // Quadrilateral faces (0,1,4,3), (1,2,5,4), (2,0,3,5): along the bottom edge fastest.
  const Point bottom[3][2] = {
    { { 0, 0, 0 }, { p, 0, 0 } }, { { p, 0, 0 }, { 0, p, 0 } }, { { 0, p, 0 }, { 0, 0, 0 } }
  };
  for (const auto& edge : bottom)
  {
    for (int k = 1; k < p; ++k)
    {
      std::vector<Point> row;
      AppendSegmentInterior(row, edge[0], edge[1], p);
      for (Point& q : row)
      {
        q[2] = k;
        out.push_back(q);
      }
    }
  }
  for (int k = 1; k < p; ++k)
  {
    AppendTriangleRows(out, p, k);
  }
  return out;
}

} // namespace

std::vector<std::array<int, 3>> LagrangeLattice(ElementType type, int order)
{
  if (order < 1 || order > MaximumLagrangeOrder || type == ElementType::Pyramid)
  {
    throw std::invalid_argument("LagrangeLattice: no Lagrange " +
                                std::string(ElementTypeName(type)) + " of order " +
                                std::to_string(order));
  }
  const int p = order;
  std::vector<Point> out;
  switch (type)
  {
    case ElementType::Triangle:
      AppendRecursiveTriangle(out, { 0, 0, 0 }, { 1, 0, 0 }, { 0, 1, 0 }, p);
      break;
    case ElementType::Quadrilateral:
      out = QuadrilateralLattice(p);
      break;
    case ElementType::Tetrahedron:
      AppendRecursiveTetrahedron(
        out, { 0, 0, 0 }, { Point{ 1, 0, 0 }, Point{ 0, 1, 0 }, Point{ 0, 0, 1 } }, p);
      break;
    case ElementType::Hexahedron:
      out = HexahedronLattice(p);
      break;
    case ElementType::Wedge:
      out = WedgeLattice(p);
      break;
    case ElementType::Pyramid:
      break;
  }
  return out;
}

void LagrangePolynomials1D(int p, double x, double* L, double* dL)
{
  // L_j(x) = prod_{m != j} (p x - m) / (j - m); its derivative by the product rule, each term
  // leaving one factor out (no division by (p x - m), which may vanish).
  for (int j = 0; j <= p; ++j)
  {
    double value = 1.0;
    double derivative = 0.0;
    for (int m = 0; m <= p; ++m)
    {
      if (m == j)
      {
        continue;
      }
      const double factor = (p * x - m) / (j - m);
      const double slope = static_cast<double>(p) / (j - m);
      derivative = derivative * factor + value * slope;
      value *= factor;
    }
    if (L)
    {
      L[j] = value;
    }
    if (dL)
    {
      dL[j] = derivative;
    }
  }
}

LagrangeBasis::LagrangeBasis(ElementType type, int order)
  : Type_(type)
  , Order_(order)
  , Dimension_(ElementDimension(type))
  , Lattice_(LagrangeLattice(type, order))
{
  if (type == ElementType::Wedge)
  {
    TriangleLattice_ = LagrangeLattice(ElementType::Triangle, order);
    for (const Point& node : Lattice_)
    {
      int index = -1;
      for (std::size_t t = 0; t < TriangleLattice_.size(); ++t)
      {
        if (TriangleLattice_[t][0] == node[0] && TriangleLattice_[t][1] == node[1])
        {
          index = static_cast<int>(t);
        }
      }
      WedgeTriangleIndex_.push_back(index);
    }
  }
}

void LagrangeBasis::MasterNode(int n, double* xi) const
{
  for (int c = 0; c < Dimension_; ++c)
  {
    xi[c] =
      static_cast<double>(Lattice_[static_cast<std::size_t>(n)][static_cast<std::size_t>(c)]) /
      Order_;
  }
}

void LagrangeBasis::Evaluate(const double* xi, double* N, double* dN) const
{
  switch (Type_)
  {
    case ElementType::Triangle:
    case ElementType::Tetrahedron:
      EvaluateSimplex(xi, N, dN);
      return;
    case ElementType::Quadrilateral:
    case ElementType::Hexahedron:
      EvaluateTensor(xi, N, dN);
      return;
    case ElementType::Wedge:
      EvaluateWedge(xi, N, dN);
      return;
    case ElementType::Pyramid:
      return;
  }
}

namespace
{
// Silvester's factor l_a(lambda) = prod_{m < a} (p lambda - m) / (m + 1) and its derivative,
// for a = 0..p.
void SilvesterFactors(int p, double lambda, double* l, double* dl)
{
  l[0] = 1.0;
  dl[0] = 0.0;
  for (int a = 1; a <= p; ++a)
  {
    const double factor = (p * lambda - (a - 1)) / a;
    dl[a] = dl[a - 1] * factor + l[a - 1] * (static_cast<double>(p) / a);
    l[a] = l[a - 1] * factor;
  }
}
} // namespace

void LagrangeBasis::EvaluateSimplex(const double* xi, double* N, double* dN) const
{
  const int dim = Dimension_;
  const int p = Order_;
  // Barycentric coordinates: lambda_0 = 1 - sum xi, lambda_c = xi_(c-1).
  double lambda[4];
  lambda[0] = 1.0;
  for (int c = 0; c < dim; ++c)
  {
    lambda[c + 1] = xi[c];
    lambda[0] -= xi[c];
  }
  double l[4][MaximumLagrangeOrder + 1];
  double dl[4][MaximumLagrangeOrder + 1];
  for (int k = 0; k <= dim; ++k)
  {
    SilvesterFactors(p, lambda[k], l[k], dl[k]);
  }
  for (std::size_t n = 0; n < Lattice_.size(); ++n)
  {
    int alpha[4];
    alpha[0] = p;
    for (int c = 0; c < dim; ++c)
    {
      alpha[c + 1] = Lattice_[n][static_cast<std::size_t>(c)];
      alpha[0] -= alpha[c + 1];
    }
    double value = 1.0;
    for (int k = 0; k <= dim; ++k)
    {
      value *= l[k][alpha[k]];
    }
    if (N)
    {
      N[n] = value;
    }
    if (dN)
    {
      // dN/dlambda_k: the product with factor k differentiated (no division).
      double dLambda[4];
      for (int k = 0; k <= dim; ++k)
      {
        double product = dl[k][alpha[k]];
        for (int m = 0; m <= dim; ++m)
        {
          product *= m == k ? 1.0 : l[m][alpha[m]];
        }
        dLambda[k] = product;
      }
      for (int c = 0; c < dim; ++c)
      {
        dN[n * static_cast<std::size_t>(dim) + static_cast<std::size_t>(c)] =
          dLambda[c + 1] - dLambda[0];
      }
    }
  }
}

void LagrangeBasis::EvaluateTensor(const double* xi, double* N, double* dN) const
{
  const int dim = Dimension_;
  const int p = Order_;
  double L[3][MaximumLagrangeOrder + 1];
  double dL[3][MaximumLagrangeOrder + 1];
  for (int c = 0; c < dim; ++c)
  {
    LagrangePolynomials1D(p, xi[c], L[c], dL[c]);
  }
  for (std::size_t n = 0; n < Lattice_.size(); ++n)
  {
    const Point& node = Lattice_[n];
    double value = 1.0;
    for (int c = 0; c < dim; ++c)
    {
      value *= L[c][node[static_cast<std::size_t>(c)]];
    }
    if (N)
    {
      N[n] = value;
    }
    if (dN)
    {
      for (int c = 0; c < dim; ++c)
      {
        double product = 1.0;
        for (int m = 0; m < dim; ++m)
        {
          const int index = node[static_cast<std::size_t>(m)];
          product *= m == c ? dL[m][index] : L[m][index];
        }
        dN[n * static_cast<std::size_t>(dim) + static_cast<std::size_t>(c)] = product;
      }
    }
  }
}

void LagrangeBasis::EvaluateWedge(const double* xi, double* N, double* dN) const
{
  const int p = Order_;
  // The triangle basis of the same order in (r, s) (Silvester's products) times the 1D basis
  // in t.
  double T[(MaximumLagrangeOrder + 1) * (MaximumLagrangeOrder + 2) / 2];
  double dT[(MaximumLagrangeOrder + 1) * (MaximumLagrangeOrder + 2)];
  const double lambda[3] = { 1.0 - xi[0] - xi[1], xi[0], xi[1] };
  double l[3][MaximumLagrangeOrder + 1];
  double dl[3][MaximumLagrangeOrder + 1];
  for (int k = 0; k < 3; ++k)
  {
    SilvesterFactors(p, lambda[k], l[k], dl[k]);
  }
  for (std::size_t n = 0; n < TriangleLattice_.size(); ++n)
  {
    const int a1 = TriangleLattice_[n][0];
    const int a2 = TriangleLattice_[n][1];
    const int a0 = p - a1 - a2;
    T[n] = l[0][a0] * l[1][a1] * l[2][a2];
    const double d0 = dl[0][a0] * l[1][a1] * l[2][a2];
    dT[2 * n] = l[0][a0] * dl[1][a1] * l[2][a2] - d0;
    dT[2 * n + 1] = l[0][a0] * l[1][a1] * dl[2][a2] - d0;
  }
  double L[MaximumLagrangeOrder + 1];
  double dL[MaximumLagrangeOrder + 1];
  LagrangePolynomials1D(p, xi[2], L, dL);
  for (std::size_t n = 0; n < Lattice_.size(); ++n)
  {
    const auto t = static_cast<std::size_t>(WedgeTriangleIndex_[n]);
    const int k = Lattice_[n][2];
    if (N)
    {
      N[n] = T[t] * L[k];
    }
    if (dN)
    {
      dN[3 * n] = dT[2 * t] * L[k];
      dN[3 * n + 1] = dT[2 * t + 1] * L[k];
      dN[3 * n + 2] = T[t] * dL[k];
    }
  }
}

} // namespace hcs
