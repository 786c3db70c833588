#include "hcsDistortion.h"

#include "hcsJacobianValidity.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hcs
{

namespace
{

constexpr double Infinity = std::numeric_limits<double>::infinity();

// phi(e) of one point's e = eta* - 1: e^2 / 2 (Eq. 5) or |e|^p / p (DistortionPenalty).
inline double PointPenalty(double e, double exponent)
{
  if (exponent == 2.0)
  {
    return 0.5 * e * e;
  }
  double first, second;
  return DistortionPenalty(e, exponent, first, second);
}

template<int N>
double ObjectiveImpl(const ReferenceElement& ref, const double* X, double delta, double exponent)
{
  double f = 0.0;
  for (int q = 0; q < ref.NumberOfQuadraturePoints(); ++q)
  {
    const double eta = PointwiseDistortion<N>(QuadratureJacobian<N>(ref, X, q), delta);
    if (!std::isfinite(eta))
    {
      return Infinity;
    }
    f += ref.Weight(q) * PointPenalty(eta - 1.0, exponent);
  }
  // Lagrange elements: the node samples (linear elements have none).
  for (int s = 0; s < ref.NumberOfSamplePoints(); ++s)
  {
    const double eta = PointwiseDistortion<N>(SampleJacobian<N>(ref, X, s), delta);
    if (!std::isfinite(eta))
    {
      return Infinity;
    }
    f += ref.SampleWeight(s) * PointPenalty(eta - 1.0, exponent);
  }
  return f;
}

template<int N>
double NodeDerivativesImpl(const ReferenceElement& ref,
  const double* X,
  int a,
  double delta,
  double* gradient,
  double* hessian,
  double exponent)
{
  using Vector = Eigen::Matrix<double, N, 1>;
  Eigen::Map<Vector> g(gradient);
  Eigen::Map<Eigen::Matrix<double, N, N, Eigen::RowMajor>> H(hessian);
  g.setZero();
  H.setZero();
  double f = 0.0;
  bool finite = true;
  for (int q = 0; q < ref.NumberOfQuadraturePoints() && finite; ++q)
  {
    const Eigen::Map<const Vector> b(ref.IdealGradients(q) + a * N);
    finite = AccumulateNodeDerivatives<N>(
      QuadratureJacobian<N>(ref, X, q), b, ref.Weight(q), delta, exponent, f, g, H);
  }
  // Lagrange elements: the node samples (linear elements have none).
  for (int s = 0; s < ref.NumberOfSamplePoints() && finite; ++s)
  {
    const Eigen::Map<const Vector> b(ref.SampleIdealGradients(s) + a * N);
    finite = AccumulateNodeDerivatives<N>(
      SampleJacobian<N>(ref, X, s), b, ref.SampleWeight(s), delta, exponent, f, g, H);
  }
  if (!finite)
  {
    g.setZero();
    H.setZero();
    return Infinity;
  }
  return f;
}

// The determinants at the corner frames and (Lagrange elements) at the nodes, folded into
// `minimum`: the part of the minimum determinant that does not come from quadrature points.
template<int N>
double MinimumFrameDeterminant(const ReferenceElement& ref, const double* X, double minimum)
{
  for (int k = 0; k < ref.NumberOfCornerFrames(); ++k)
  {
    minimum = std::min(minimum, CornerJacobian<N>(ref, X, k).determinant());
  }
  // Lagrange elements: the nodes too (linear elements have no sample points).
  for (int s = 0; s < ref.NumberOfSamplePoints(); ++s)
  {
    minimum = std::min(minimum, SampleJacobian<N>(ref, X, s).determinant());
  }
  return minimum;
}

template<int N>
double MinimumDeterminantImpl(const ReferenceElement& ref, const double* X)
{
  double minimum = Infinity;
  for (int q = 0; q < ref.NumberOfQuadraturePoints(); ++q)
  {
    minimum = std::min(minimum, QuadratureJacobian<N>(ref, X, q).determinant());
  }
  return MinimumFrameDeterminant<N>(ref, X, minimum);
}

// The quality needs S_q twice, for the minimum determinant and for the distortion sum: an
// element with few quadrature points (every linear one) keeps them from the first for the
// second. Why: the step guard evaluates the quality of every cell around a node at each
// accepted trial, a third of a visit's time on tetrahedra (Documentation/performance.md).
constexpr int KeptQuadraturePoints = 16;

template<int N>
struct QuadratureJacobians
{
  Eigen::Matrix<double, N, N> S[KeptQuadraturePoints];
  double Determinant[KeptQuadraturePoints];
  bool Kept = false; // false: too many points, recomputed where needed
};

// MinimumDeterminantImpl, keeping S_q and det S_q in `kept` when they fit (same values).
template<int N>
double MinimumDeterminantKeeping(const ReferenceElement& ref,
  const double* X,
  QuadratureJacobians<N>& kept)
{
  const int points = ref.NumberOfQuadraturePoints();
  kept.Kept = points <= KeptQuadraturePoints;
  if (!kept.Kept)
  {
    return MinimumDeterminantImpl<N>(ref, X);
  }
  double minimum = Infinity;
  for (int q = 0; q < points; ++q)
  {
    kept.S[q] = QuadratureJacobian<N>(ref, X, q);
    kept.Determinant[q] = kept.S[q].determinant();
    minimum = std::min(minimum, kept.Determinant[q]);
  }
  return MinimumFrameDeterminant<N>(ref, X, minimum);
}

// sum_q W_q eta(S_q)^2 (delta = 0), from the kept S_q when there are; eta as PointwiseDistortion.
template<int N>
double SquaredDistortion(const ReferenceElement& ref,
  const double* X,
  const QuadratureJacobians<N>& kept)
{
  double sum = 0.0;
  for (int q = 0; q < ref.NumberOfQuadraturePoints(); ++q)
  {
    double eta;
    if (kept.Kept)
    {
      double P;
      eta = DistortionDeterminantPower<N>(kept.Determinant[q], 0.0, P)
              ? kept.S[q].squaredNorm() * P / N
              : Infinity;
    }
    else
    {
      eta = PointwiseDistortion<N>(QuadratureJacobian<N>(ref, X, q), 0.0);
    }
    sum += ref.Weight(q) * eta * eta;
  }
  return sum;
}

template<int N>
double MinimumScaledJacobianImpl(const ReferenceElement& ref, const double* X)
{
  double minimum = Infinity;
  for (int k = 0; k < ref.NumberOfCornerFrames(); ++k)
  {
    const CornerFrame& frame = ref.GetCornerFrame(k);
    const Eigen::Map<const Eigen::Matrix<double, N, 1>> x0(X + frame.Node * N);
    Eigen::Matrix<double, N, N> E;
    double lengths = 1.0;
    for (int j = 0; j < N; ++j)
    {
      E.col(j) = Eigen::Map<const Eigen::Matrix<double, N, 1>>(X + frame.Neighbors[j] * N) - x0;
      lengths *= E.col(j).norm();
    }
    // A collapsed edge gives 0 (degenerate), not NaN.
    const double scaled = lengths > 0.0 ? E.determinant() / lengths : 0.0;
    minimum = std::min(minimum, scaled / frame.IdealScaledJacobian);
  }
  // Lagrange elements: at every node, the tangent vectors along the corner frames' edge
  // directions, S E_ideal (the frame's edges themselves for a straight-sided element).
  for (int s = 0; s < ref.NumberOfSamplePoints(); ++s)
  {
    const Eigen::Matrix<double, N, N> S = SampleJacobian<N>(ref, X, s);
    for (int k = 0; k < ref.NumberOfSampleFrames(); ++k)
    {
      const Eigen::Map<const Eigen::Matrix<double, N, N, Eigen::RowMajor>> edges(
        ref.SampleFrameEdges(k));
      const Eigen::Matrix<double, N, N> E = S * edges;
      double lengths = 1.0;
      for (int j = 0; j < N; ++j)
      {
        lengths *= E.col(j).norm();
      }
      const double scaled = lengths > 0.0 ? E.determinant() / lengths : 0.0;
      minimum = std::min(minimum, scaled / ref.SampleFrameIdealScaledJacobian(k));
    }
  }
  return minimum;
}

// The certificate of an element whose sampled determinants are all positive; the types whose
// samples include the points that decide (JacobianValidity::SamplesDecide) need none.
JacobianVerdict CertifyPositiveSamples(const ReferenceElement& ref, const double* X)
{
  // A linear simplex has a constant determinant: one positive sample decides. Said here, not
  // only by the certificate's SamplesDecide, because its lookup cost 2 % of a tetrahedral run
  // (the step guard asks at every accepted trial for every cell around the node).
  if (ref.Order() == 1 &&
      (ref.Type() == ElementType::Tetrahedron || ref.Type() == ElementType::Triangle))
  {
    return JacobianVerdict::Valid;
  }
  const JacobianValidity& validity = JacobianValidity::Get(ref.Type(), ref.Order());
  return validity.SamplesDecide() ? JacobianVerdict::Valid : validity.Certify(X).Verdict;
}

template<int N>
ElementQuality QualityImpl(const ReferenceElement& ref, const double* X)
{
  ElementQuality result;
  QuadratureJacobians<N> kept;
  result.MinimumDeterminant = MinimumDeterminantKeeping<N>(ref, X, kept);
  result.MinimumScaledJacobian = MinimumScaledJacobianImpl<N>(ref, X);
  result.Validity =
    result.MinimumDeterminant > 0.0 ? CertifyPositiveSamples(ref, X) : JacobianVerdict::Inverted;
  result.Inverted = result.Validity != JacobianVerdict::Valid;
  if (result.Inverted)
  {
    result.Distortion = Infinity;
    result.Quality = 0.0;
    return result;
  }
  // ||1||_e = 1 for the unit-measure ideal element (sum of weights is 1).
  result.Distortion = std::sqrt(SquaredDistortion<N>(ref, X, kept));
  result.Quality = 1.0 / result.Distortion;
  return result;
}

template<int N>
double ProvedQualityImpl(const ReferenceElement& ref, const double* X)
{
  QuadratureJacobians<N> kept;
  if (!(MinimumDeterminantKeeping<N>(ref, X, kept) > 0.0) ||
      CertifyPositiveSamples(ref, X) != JacobianVerdict::Valid)
  {
    return 0.0;
  }
  return 1.0 / std::sqrt(SquaredDistortion<N>(ref, X, kept));
}

template<int N>
double DistortionImpl(const ReferenceElement& ref, const double* X, double delta)
{
  // Unregularised: an element inverted anywhere is inverted (as in QualityImpl).
  if (!(delta > 0.0) && (!(MinimumDeterminantImpl<N>(ref, X) > 0.0) ||
                          CertifyPositiveSamples(ref, X) != JacobianVerdict::Valid))
  {
    return Infinity;
  }
  double sum = 0.0;
  for (int q = 0; q < ref.NumberOfQuadraturePoints(); ++q)
  {
    const double eta = PointwiseDistortion<N>(QuadratureJacobian<N>(ref, X, q), delta);
    sum += ref.Weight(q) * eta * eta;
  }
  return std::sqrt(sum);
}

template<int N>
double MeasureImpl(const ReferenceElement& ref, const double* X)
{
  double measure = 0.0;
  for (int q = 0; q < ref.NumberOfQuadraturePoints(); ++q)
  {
    measure += ref.Weight(q) * QuadratureJacobian<N>(ref, X, q).determinant();
  }
  return measure;
}

template<int N>
void CornerDistortionsImpl(const ReferenceElement& ref, const double* X, double* values)
{
  for (int k = 0; k < ref.NumberOfCornerFrames(); ++k)
  {
    values[k] = PointwiseDistortion<N>(CornerJacobian<N>(ref, X, k), 0.0);
  }
}

} // namespace

double ElementObjective(const ReferenceElement& ref, const double* X, double delta, double exponent)
{
  return ref.Dimension() == 2 ? ObjectiveImpl<2>(ref, X, delta, exponent)
                              : ObjectiveImpl<3>(ref, X, delta, exponent);
}

double ElementObjectiveNodeDerivatives(const ReferenceElement& ref,
  const double* X,
  int a,
  double delta,
  double* gradient,
  double* hessian,
  double exponent)
{
  return ref.Dimension() == 2
           ? NodeDerivativesImpl<2>(ref, X, a, delta, gradient, hessian, exponent)
           : NodeDerivativesImpl<3>(ref, X, a, delta, gradient, hessian, exponent);
}

double ProvedQuality(const ReferenceElement& ref, const double* X)
{
  return ref.Dimension() == 2 ? ProvedQualityImpl<2>(ref, X) : ProvedQualityImpl<3>(ref, X);
}

ElementQuality EvaluateElementQuality(const ReferenceElement& ref, const double* X)
{
  return ref.Dimension() == 2 ? QualityImpl<2>(ref, X) : QualityImpl<3>(ref, X);
}

double ElementDistortion(const ReferenceElement& ref, const double* X, double delta)
{
  return ref.Dimension() == 2 ? DistortionImpl<2>(ref, X, delta) : DistortionImpl<3>(ref, X, delta);
}

double ElementMinimumDeterminant(const ReferenceElement& ref, const double* X)
{
  return ref.Dimension() == 2 ? MinimumDeterminantImpl<2>(ref, X)
                              : MinimumDeterminantImpl<3>(ref, X);
}

double ElementMeasure(const ReferenceElement& ref, const double* X)
{
  return ref.Dimension() == 2 ? MeasureImpl<2>(ref, X) : MeasureImpl<3>(ref, X);
}

void CornerDistortions(const ReferenceElement& ref, const double* X, double* values)
{
  if (ref.Dimension() == 2)
  {
    CornerDistortionsImpl<2>(ref, X, values);
  }
  else
  {
    CornerDistortionsImpl<3>(ref, X, values);
  }
}

} // namespace hcs
