#include "hcsBezierSpace.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace hcs
{

namespace
{

// Segment factors up to this degree are split in a local array (an order-6 hexahedron's det J
// has degree 17 per direction).
constexpr int MaximumSegmentDegree = 31;

double Factorial(int n)
{
  double f = 1.0;
  for (int k = 2; k <= n; ++k)
  {
    f *= k;
  }
  return f;
}

// Multi-indices (a_1..a_d) with sum <= n, in lexicographic order of (a_d, ..., a_1).
std::vector<std::vector<int>> SimplexIndices(int d, int n)
{
  std::vector<std::vector<int>> indices;
  std::vector<int> a(static_cast<std::size_t>(d), 0);
  while (true)
  {
    int sum = 0;
    for (const int v : a)
    {
      sum += v;
    }
    if (sum <= n)
    {
      indices.push_back(a);
    }
    int j = 0;
    while (j < d && ++a[static_cast<std::size_t>(j)] > n)
    {
      a[static_cast<std::size_t>(j)] = 0;
      ++j;
    }
    if (j == d)
    {
      break;
    }
  }
  return indices;
}

// Vertices (Cartesian, d doubles each) of the children of one regular subdivision of the unit
// d-simplex: the segment into halves, the triangle into its four midpoint triangles, the
// tetrahedron into four corner tetrahedra and the four of its inner octahedron (split along the
// diagonal between the midpoints of edges 02 and 13).
std::vector<std::vector<std::array<double, 3>>> SimplexChildren(int d)
{
  using P = std::array<double, 3>;
  auto mid = [](const P& a, const P& b) {
    return P{ 0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2]) };
  };
  if (d == 1)
  {
    const P a{ 0, 0, 0 }, b{ 1, 0, 0 }, m{ 0.5, 0, 0 };
    return { { a, m }, { m, b } };
  }
  if (d == 2)
  {
    const P p0{ 0, 0, 0 }, p1{ 1, 0, 0 }, p2{ 0, 1, 0 };
    const P m01 = mid(p0, p1), m12 = mid(p1, p2), m02 = mid(p0, p2);
    return { { p0, m01, m02 }, { m01, p1, m12 }, { m02, m12, p2 }, { m12, m02, m01 } };
  }
  const P p0{ 0, 0, 0 }, p1{ 1, 0, 0 }, p2{ 0, 1, 0 }, p3{ 0, 0, 1 };
  const P m01 = mid(p0, p1), m02 = mid(p0, p2), m03 = mid(p0, p3);
  const P m12 = mid(p1, p2), m13 = mid(p1, p3), m23 = mid(p2, p3);
  return { { p0, m01, m02, m03 },
    { m01, p1, m12, m13 },
    { m02, m12, p2, m23 },
    { m03, m13, m23, p3 },
    { m02, m13, m01, m12 },
    { m02, m13, m12, m23 },
    { m02, m13, m23, m03 },
    { m02, m13, m03, m01 } };
}

// Cartesian lattice point of multi-index a (degree 0: the centroid).
std::array<double, 3> SimplexLatticePoint(int d, int n, const std::vector<int>& a)
{
  std::array<double, 3> x{ 0, 0, 0 };
  for (int j = 0; j < d; ++j)
  {
    x[static_cast<std::size_t>(j)] =
      n > 0 ? static_cast<double>(a[static_cast<std::size_t>(j)]) / n : 1.0 / (d + 1);
  }
  return x;
}

} // namespace

double BernsteinSimplex(int dimension, int degree, const int* index, const double* x)
{
  double lambda0 = 1.0;
  int a0 = degree;
  double value = Factorial(degree);
  for (int j = 0; j < dimension; ++j)
  {
    lambda0 -= x[j];
    a0 -= index[j];
    value *= std::pow(x[j], index[j]) / Factorial(index[j]);
  }
  return value * std::pow(lambda0, a0) / Factorial(a0);
}

BezierSpace::FactorData BezierSpace::MakeFactor(const SimplexFactor& shape)
{
  if (shape.Dimension < 1 || shape.Dimension > 3 || shape.Degree < 0)
  {
    throw std::invalid_argument("BezierSpace: a factor is a 1-, 2- or 3-simplex of degree >= 0");
  }
  FactorData f;
  f.Shape = shape;
  const int d = shape.Dimension;
  const int n = shape.Degree;
  f.Indices = SimplexIndices(d, n);
  f.Count = static_cast<int>(f.Indices.size());
  // V(k, m) = B_m(x_k): samples = V c, so c = V^-1 samples.
  Eigen::MatrixXd V(f.Count, f.Count);
  for (int k = 0; k < f.Count; ++k)
  {
    const auto x = SimplexLatticePoint(d, n, f.Indices[static_cast<std::size_t>(k)]);
    for (int m = 0; m < f.Count; ++m)
    {
      V(k, m) = BernsteinSimplex(d, n, f.Indices[static_cast<std::size_t>(m)].data(), x.data());
    }
  }
  const Eigen::MatrixXd inverse = V.inverse();
  auto store = [&](const Eigen::MatrixXd& M)
  {
    std::vector<double> values(static_cast<std::size_t>(f.Count * f.Count));
    for (int r = 0; r < f.Count; ++r)
    {
      for (int c = 0; c < f.Count; ++c)
      {
        values[static_cast<std::size_t>(r * f.Count + c)] = M(r, c);
      }
    }
    return values;
  };
  f.FromSamples = store(inverse);
  // Child coefficients = V^-1 E c with E(k, m) = B_m(child vertex map of lattice point k).
  const auto children = SimplexChildren(d);
  f.NumberOfChildren = static_cast<int>(children.size());
  for (const auto& vertices : children)
  {
    f.ChildVertices.emplace_back();
    for (const auto& vertex : vertices)
    {
      f.ChildVertices.back().insert(
        f.ChildVertices.back().end(), vertex.begin(), vertex.begin() + d);
    }
    Eigen::MatrixXd E(f.Count, f.Count);
    for (int k = 0; k < f.Count; ++k)
    {
      const auto xi = SimplexLatticePoint(d, n, f.Indices[static_cast<std::size_t>(k)]);
      std::array<double, 3> x = vertices[0];
      for (int j = 0; j < d; ++j)
      {
        for (int c = 0; c < d; ++c)
        {
          x[static_cast<std::size_t>(c)] +=
            xi[static_cast<std::size_t>(j)] *
            (vertices[static_cast<std::size_t>(j + 1)][static_cast<std::size_t>(c)] -
              vertices[0][static_cast<std::size_t>(c)]);
        }
      }
      for (int m = 0; m < f.Count; ++m)
      {
        E(k, m) = BernsteinSimplex(d, n, f.Indices[static_cast<std::size_t>(m)].data(), x.data());
      }
    }
    f.Childs.push_back(store(inverse * E));
  }
  return f;
}

BezierSpace::BezierSpace(const std::vector<SimplexFactor>& factors)
{
  if (factors.empty() || factors.size() > 3)
  {
    throw std::invalid_argument("BezierSpace: one to three factors");
  }
  for (const SimplexFactor& shape : factors)
  {
    Factors_.push_back(MakeFactor(shape));
    const FactorData& added = Factors_.back();
    double norm = 0.0;
    for (int r = 0; r < added.Count; ++r)
    {
      double row = 0.0;
      for (int c = 0; c < added.Count; ++c)
      {
        row += std::abs(added.FromSamples[static_cast<std::size_t>(r * added.Count + c)]);
      }
      norm = std::max(norm, row);
    }
    Amplification_ *= norm;
    Dimension_ += shape.Dimension;
    Strides_.push_back(Count_);
    Count_ *= Factors_.back().Count;
  }
  if (Dimension_ > 3)
  {
    throw std::invalid_argument("BezierSpace: dimension at most 3");
  }
  Points_.resize(static_cast<std::size_t>(Count_ * Dimension_));
  IsVertex_.resize(static_cast<std::size_t>(Count_));
  int vertices = 0;
  for (int k = 0; k < Count_; ++k)
  {
    bool vertex = true;
    int offset = 0;
    for (std::size_t f = 0; f < Factors_.size(); ++f)
    {
      const FactorData& factor = Factors_[f];
      const int local = (k / Strides_[f]) % factor.Count;
      const std::vector<int>& a = factor.Indices[static_cast<std::size_t>(local)];
      const auto x = SimplexLatticePoint(factor.Shape.Dimension, factor.Shape.Degree, a);
      int sum = 0;
      bool single = true; // all of the degree in one barycentric index
      for (int j = 0; j < factor.Shape.Dimension; ++j)
      {
        Points_[static_cast<std::size_t>(k * Dimension_ + offset + j)] =
          x[static_cast<std::size_t>(j)];
        sum += a[static_cast<std::size_t>(j)];
        single = single && (a[static_cast<std::size_t>(j)] == 0 ||
                             a[static_cast<std::size_t>(j)] == factor.Shape.Degree);
      }
      single = single && (sum == 0 || sum == factor.Shape.Degree);
      // A constant factor's coefficient is its value everywhere, at the vertices too.
      vertex = vertex && (factor.Shape.Degree == 0 || single);
      offset += factor.Shape.Dimension;
    }
    IsVertex_[static_cast<std::size_t>(k)] = vertex ? 1 : 0;
    vertices += vertex ? 1 : 0;
    if (vertex)
    {
      Vertices_.push_back(k);
    }
  }
  SamplesAreCoefficients_ = Count_ == 1 || vertices == Count_;
}

void BezierSpace::ApplyAlongFactor(int f,
  const std::vector<double>& M,
  const double* x,
  double* y) const
{
  const int n = Factors_[static_cast<std::size_t>(f)].Count;
  const int stride = Strides_[static_cast<std::size_t>(f)];
  const int block = stride * n;
  if (stride > 1)
  {
    // Rows of `stride` consecutive doubles: y_r = sum_c M(r, c) x_c row by row, the inner loop
    // contiguous (vectorised), instead of one strided fiber at a time.
    for (int outer = 0; outer < Count_; outer += block)
    {
      for (int r = 0; r < n; ++r)
      {
        double* row = y + outer + r * stride;
        std::fill(row, row + stride, 0.0);
        for (int c = 0; c < n; ++c)
        {
          const double m = M[static_cast<std::size_t>(r * n + c)];
          const double* source = x + outer + c * stride;
          for (int inner = 0; inner < stride; ++inner)
          {
            row[inner] += m * source[inner];
          }
        }
      }
    }
    return;
  }
  for (int outer = 0; outer < Count_; outer += block)
  {
    for (int inner = 0; inner < stride; ++inner)
    {
      const int base = outer + inner;
      for (int r = 0; r < n; ++r)
      {
        double sum = 0.0;
        for (int c = 0; c < n; ++c)
        {
          sum += M[static_cast<std::size_t>(r * n + c)] * x[base + c * stride];
        }
        y[base + r * stride] = sum;
      }
    }
  }
}

void BezierSpace::CoefficientsFromSamples(const double* samples,
  double* coefficients,
  double* scratch) const
{
  // One factor after the other; the steps alternate between the output and the scratch so that
  // the last one writes the output.
  const int factors = NumberOfFactors();
  const double* source = samples;
  for (int f = 0; f < factors; ++f)
  {
    double* target = ((factors - f) % 2 == 1) ? coefficients : scratch;
    ApplyAlongFactor(f, Factors_[static_cast<std::size_t>(f)].FromSamples, source, target);
    source = target;
  }
}

void BezierSpace::ChildCoefficients(int f,
  int child,
  const double* coefficients,
  double* childCoefficients) const
{
  const FactorData& factor = Factors_[static_cast<std::size_t>(f)];
  ApplyAlongFactor(
    f, factor.Childs[static_cast<std::size_t>(child)], coefficients, childCoefficients);
}

void BezierSpace::SplitFactor(int f,
  const double* coefficients,
  double* children,
  double* scratch) const
{
  const FactorData& factor = Factors_[static_cast<std::size_t>(f)];
  if (factor.Shape.Dimension != 1)
  {
    for (int child = 0; child < factor.NumberOfChildren; ++child)
    {
      ApplyAlongFactor(f,
        factor.Childs[static_cast<std::size_t>(child)],
        coefficients,
        children + static_cast<std::size_t>(child) * static_cast<std::size_t>(Count_));
    }
    return;
  }
  // de Casteljau at 1/2 along axis f, all fibers of a block together (the inner index runs
  // over `stride` consecutive doubles): after round r, work[0] is the r-th coefficient of the
  // left half and work[n - r] the (n - r)-th of the right half.
  const int n = factor.Shape.Degree;
  const int stride = Strides_[static_cast<std::size_t>(f)];
  const int block = stride * (n + 1);
  double* left = children;
  double* right = children + Count_;
  if (stride == 1)
  {
    // Contiguous fibers: one at a time in a small local array.
    double w[MaximumSegmentDegree + 1];
    if (n <= MaximumSegmentDegree)
    {
      for (int outer = 0; outer < Count_; outer += block)
      {
        std::copy(coefficients + outer, coefficients + outer + block, w);
        left[outer] = w[0];
        right[outer + n] = w[n];
        for (int r = 1; r <= n; ++r)
        {
          for (int i = 0; i <= n - r; ++i)
          {
            w[i] = 0.5 * (w[i] + w[i + 1]);
          }
          left[outer + r] = w[0];
          right[outer + n - r] = w[n - r];
        }
      }
      return;
    }
  }
  for (int outer = 0; outer < Count_; outer += block)
  {
    double* work = scratch + outer;
    std::copy(coefficients + outer, coefficients + outer + block, work);
    std::copy(work, work + stride, left + outer);
    std::copy(work + n * stride, work + block, right + outer + n * stride);
    for (int r = 1; r <= n; ++r)
    {
      for (int i = 0; i <= n - r; ++i)
      {
        double* a = work + i * stride;
        const double* b = a + stride;
        for (int inner = 0; inner < stride; ++inner)
        {
          a[inner] = 0.5 * (a[inner] + b[inner]);
        }
      }
      std::copy(work, work + stride, left + outer + r * stride);
      std::copy(
        work + (n - r) * stride, work + (n - r + 1) * stride, right + outer + (n - r) * stride);
    }
  }
}

void BezierSpace::ChildPoint(int f, int child, const double* childPoint, double* parentPoint) const
{
  std::copy(childPoint, childPoint + Dimension_, parentPoint);
  int offset = 0;
  for (int g = 0; g < f; ++g)
  {
    offset += Factors_[static_cast<std::size_t>(g)].Shape.Dimension;
  }
  const FactorData& factor = Factors_[static_cast<std::size_t>(f)];
  const int d = factor.Shape.Dimension;
  const std::vector<double>& v = factor.ChildVertices[static_cast<std::size_t>(child)];
  for (int c = 0; c < d; ++c)
  {
    double x = v[static_cast<std::size_t>(c)];
    for (int j = 0; j < d; ++j)
    {
      x += childPoint[offset + j] *
           (v[static_cast<std::size_t>((j + 1) * d + c)] - v[static_cast<std::size_t>(c)]);
    }
    parentPoint[offset + c] = x;
  }
}

double BezierSpace::Evaluate(const double* coefficients, const double* point) const
{
  double value = 0.0;
  for (int k = 0; k < Count_; ++k)
  {
    double basis = 1.0;
    int offset = 0;
    for (std::size_t f = 0; f < Factors_.size(); ++f)
    {
      const FactorData& factor = Factors_[f];
      const int local = (k / Strides_[f]) % factor.Count;
      basis *= BernsteinSimplex(factor.Shape.Dimension,
        factor.Shape.Degree,
        factor.Indices[static_cast<std::size_t>(local)].data(),
        point + offset);
      offset += factor.Shape.Dimension;
    }
    value += coefficients[k] * basis;
  }
  return value;
}

} // namespace hcs
