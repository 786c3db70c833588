#include "hcsJacobianValidity.h"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

namespace hcs
{

namespace
{

constexpr double Infinity = std::numeric_limits<double>::infinity();
// Coefficient counts up to this live on the stack (every linear type: at most 27).
constexpr int SmallSpace = 64;

double Determinant(const double* J, int dimension)
{
  if (dimension == 2)
  {
    return J[0] * J[3] - J[1] * J[2];
  }
  return J[0] * (J[4] * J[8] - J[5] * J[7]) - J[1] * (J[3] * J[8] - J[5] * J[6]) +
         J[2] * (J[3] * J[7] - J[4] * J[6]);
}

// The pending subdomains of the subdivision, smallest bound on top.
struct Pending
{
  int Depth;
  std::size_t Offset; // into the coefficient pool
};

// Four independent minima: one running minimum is a chain of dependent comparisons, and the
// subdivision of an order-4 hexahedron takes the minimum of 1728 coefficients per child.
double Minimum(const double* values, int n)
{
  double m[4] = { Infinity, Infinity, Infinity, Infinity };
  int k = 0;
  for (; k + 4 <= n; k += 4)
  {
    for (int j = 0; j < 4; ++j)
    {
      m[j] = std::min(m[j], values[k + j]);
    }
  }
  for (; k < n; ++k)
  {
    m[0] = std::min(m[0], values[k]);
  }
  return std::min(std::min(m[0], m[1]), std::min(m[2], m[3]));
}

} // namespace

BezierSpace JacobianDeterminantSpace(ElementType type, int order)
{
  const int p = order;
  if (p < 1 || (p > 1 && type == ElementType::Pyramid))
  {
    throw std::invalid_argument("JacobianDeterminantSpace: no " +
                                std::string(ElementTypeName(type)) + " of order " +
                                std::to_string(order));
  }
  // Each column of D(phi) loses one degree in its own direction (tensor families) or one total
  // degree (simplices); the determinant multiplies the columns.
  switch (type)
  {
    case ElementType::Triangle:
      return BezierSpace({ { 2, 2 * (p - 1) } });
    case ElementType::Tetrahedron:
      return BezierSpace({ { 3, 3 * (p - 1) } });
    case ElementType::Quadrilateral:
      return BezierSpace({ { 1, 2 * p - 1 }, { 1, 2 * p - 1 } });
    case ElementType::Hexahedron:
      return BezierSpace({ { 1, 3 * p - 1 }, { 1, 3 * p - 1 }, { 1, 3 * p - 1 } });
    case ElementType::Wedge:
      return BezierSpace({ { 2, 3 * p - 2 }, { 1, 3 * p - 1 } });
    case ElementType::Pyramid:
      return BezierSpace({ { 1, 2 }, { 1, 2 } });
  }
  throw std::invalid_argument("JacobianDeterminantSpace: unknown element type");
}

JacobianValidity::JacobianValidity(const ReferenceElement& ref, BezierSpace space)
  : Space_(std::move(space))
  , Dimension_(ref.Dimension())
  , Nodes_(ref.NumberOfNodes())
{
  if (Space_.Dimension() > Dimension_)
  {
    throw std::invalid_argument("JacobianValidity: space of higher dimension than the element");
  }
  // The ideal element's orientation: S = D(phi_P) D(phi_I)^-1 has the sign of det D(phi_P)
  // times that of det D(phi_I), which is constant over the element.
  Orientation_ =
    Eigen::Map<const Eigen::MatrixXd>(ref.IdealInverseJacobian(0), Dimension_, Dimension_)
          .determinant() < 0.0
      ? -1.0
      : 1.0;
  const int samples = Space_.NumberOfCoefficients();
  Gradients_.resize(static_cast<std::size_t>(samples * Nodes_ * Dimension_));
  for (int k = 0; k < samples; ++k)
  {
    double xi[3] = { 0.0, 0.0, 0.0 };
    std::copy(Space_.LatticePoint(k), Space_.LatticePoint(k) + Space_.Dimension(), xi);
    ref.EvaluateShapeFunctions(
      xi, nullptr, Gradients_.data() + static_cast<std::size_t>(k * Nodes_ * Dimension_));
  }
}

const JacobianValidity& JacobianValidity::Get(ElementType type, int order)
{
  const auto t = static_cast<std::size_t>(type);
  if (t >= static_cast<std::size_t>(NumberOfElementTypes) || order < 1 ||
      order > MaximumLagrangeOrder)
  {
    throw std::invalid_argument("JacobianValidity::Get: unknown element type or order");
  }
  // Built on first use, like the reference elements: a linear run never pays for the
  // high-order tables.
  static std::array<std::array<std::unique_ptr<JacobianValidity>, MaximumLagrangeOrder + 1>,
    NumberOfElementTypes>
    certificates;
  static std::array<std::array<std::once_flag, MaximumLagrangeOrder + 1>, NumberOfElementTypes>
    built;
  const auto p = static_cast<std::size_t>(order);
  std::call_once(built[t][p],
    [&]()
    {
      certificates[t][p] = std::make_unique<JacobianValidity>(
        ReferenceElement::Get(type, order), JacobianDeterminantSpace(type, order));
    });
  return *certificates[t][p];
}

void JacobianValidity::Samples(const double* X, double* samples) const
{
  const int d = Dimension_;
  for (int k = 0; k < NumberOfSamples(); ++k)
  {
    const double* dN = Gradients_.data() + static_cast<std::size_t>(k * Nodes_ * d);
    double J[9] = { 0, 0, 0, 0, 0, 0, 0, 0, 0 }; // J(r, c) = sum_i x_i(r) dN_i/dxi_c
    for (int i = 0; i < Nodes_; ++i)
    {
      for (int r = 0; r < d; ++r)
      {
        for (int c = 0; c < d; ++c)
        {
          J[r * d + c] += X[i * d + r] * dN[i * d + c];
        }
      }
    }
    samples[k] = Orientation_ * Determinant(J, d);
  }
}

JacobianCertificate JacobianValidity::Certify(const double* X, const ValidityOptions& options) const
{
  const int n = NumberOfSamples();
  double small[SmallSpace];
  std::vector<double> large;
  double* samples = small;
  if (n > SmallSpace)
  {
    large.resize(static_cast<std::size_t>(n));
    samples = large.data();
  }
  Samples(X, samples);
  return CertifySamples(samples, options);
}

JacobianCertificate JacobianValidity::CertifySamples(const double* samples,
  const ValidityOptions& options) const
{
  const int n = NumberOfSamples();
  JacobianCertificate result;
  result.Subdomains = 1;
  double scale = 0.0;
  result.MinimumValue = Infinity;
  for (int k = 0; k < n; ++k)
  {
    result.MinimumValue = std::min(result.MinimumValue, samples[k]);
    scale = std::max(scale, std::abs(samples[k]));
  }
  if (!(result.MinimumValue > 0.0)) // also NaN
  {
    result.Verdict = JacobianVerdict::Inverted;
    result.LowerBound = result.MinimumValue;
    return result;
  }
  if (SamplesDecide())
  {
    result.Verdict = JacobianVerdict::Valid;
    result.LowerBound = result.MinimumValue;
    return result;
  }
  // The rounding of the samples (a few ulps of the largest) amplified by the transform: a
  // coefficient below that could have either sign. Negligible for the linear types (the
  // hexahedron's amplification is 27), decisive at high polynomial degree.
  const double rounding =
    16.0 * std::numeric_limits<double>::epsilon() * Space_.SampleAmplification();
  const double margin = std::max(options.RelativeMargin, rounding) * scale;
  double small[2 * SmallSpace];
  std::vector<double> large;
  double* coefficients = small;
  if (n > SmallSpace)
  {
    large.resize(static_cast<std::size_t>(2 * n));
    coefficients = large.data();
  }
  Space_.CoefficientsFromSamples(samples, coefficients, coefficients + n);
  const double lowest = Minimum(coefficients, n);
  if (lowest > margin)
  {
    result.Verdict = JacobianVerdict::Valid;
    result.LowerBound = lowest;
    return result;
  }
  // The pool of pending subdomains' coefficients, a stack (each step replaces its top block by
  // the children still open).
  std::vector<double> pool(coefficients, coefficients + n);
  return Subdivide(pool, margin, options, result);
}

// Adaptive subdivision of the root coefficients pool[0, n): each step splits ONE factor of the
// pending subdomain with the smallest bound, the factor whose children have the largest
// smallest coefficient (a determinant that varies along one direction only is refined along
// that direction, not in all three); proved children are dropped, the others examined next.
JacobianCertificate JacobianValidity::Subdivide(std::vector<double>& pool,
  double margin,
  const ValidityOptions& options,
  JacobianCertificate result) const
{
  const int n = NumberOfSamples();
  const int factors = Space_.NumberOfFactors();
  int largest = 0;
  for (int f = 0; f < factors; ++f)
  {
    largest = std::max(largest, Space_.NumberOfChildren(f));
  }
  std::vector<double> candidates(static_cast<std::size_t>(factors * largest * n));
  std::vector<double> minima(static_cast<std::size_t>(factors * largest));
  std::vector<double> scratch(static_cast<std::size_t>(n));
  std::vector<Pending> stack{ { 0, 0 } };
  std::vector<std::pair<double, int>> order;
  double lower = Infinity; // over the proved leaves and the ones given up
  bool undecided = false;
  while (!stack.empty())
  {
    const Pending top = stack.back();
    stack.pop_back();
    if (top.Depth >= options.MaximumDepth ||
        result.Subdomains + factors * largest > options.MaximumSubdomains)
    {
      undecided = true;
      lower = std::min(lower, Minimum(pool.data() + top.Offset, n));
      continue;
    }
    int best = 0;
    double bestBound = -Infinity;
    for (int f = 0; f < factors; ++f)
    {
      double* split = candidates.data() + static_cast<std::size_t>(f * largest * n);
      Space_.SplitFactor(f, pool.data() + top.Offset, split, scratch.data());
      double bound = Infinity;
      for (int child = 0; child < Space_.NumberOfChildren(f); ++child)
      {
        const double* c = split + static_cast<std::size_t>(child * n);
        ++result.Subdomains;
        for (const int k : Space_.Vertices())
        {
          result.MinimumValue = std::min(result.MinimumValue, c[k]);
        }
        const double m = Minimum(c, n);
        minima[static_cast<std::size_t>(f * largest + child)] = m;
        if (!(result.MinimumValue > 0.0))
        {
          result.Verdict = JacobianVerdict::Inverted;
          result.LowerBound = std::min(lower, m);
          return result;
        }
        bound = std::min(bound, m);
      }
      if (bound > bestBound)
      {
        bestBound = bound;
        best = f;
      }
    }
    order.clear();
    for (int child = 0; child < Space_.NumberOfChildren(best); ++child)
    {
      const double m = minima[static_cast<std::size_t>(best * largest + child)];
      if (m > margin)
      {
        lower = std::min(lower, m);
        continue;
      }
      order.emplace_back(m, child);
    }
    // Largest bound pushed first: the smallest is examined next.
    std::sort(
      order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    // The top was the last block of the pool (a stack): its children take its place.
    pool.resize(top.Offset);
    for (const auto& entry : order)
    {
      const double* c =
        candidates.data() + static_cast<std::size_t>((best * largest + entry.second) * n);
      stack.push_back({ top.Depth + 1, pool.size() });
      pool.insert(pool.end(), c, c + n);
    }
  }
  result.Verdict = undecided ? JacobianVerdict::Undecided : JacobianVerdict::Valid;
  result.LowerBound = lower;
  return result;
}

bool IsCertifiedValid(const ReferenceElement& ref, const double* X)
{
  return JacobianValidity::Get(ref.Type(), ref.Order()).Certify(X).Verdict ==
         JacobianVerdict::Valid;
}

} // namespace hcs
