// The regularised algebraic shape distortion of the paper (Eq. 1-4) and the element objective
// the smoother minimises (Eq. 5/7), with closed-form first and second derivatives.
//
// Point-wise, for S = D(phi_P) D(phi_I)^-1 (n x n, n = 2 or 3), sigma = det S:
//   eta*(S) = |S|^2 / (n h(sigma)^(2/n)),  h from hcsRegularization.h (delta = 0: Eq. 1).
// eta = 1 exactly when S is a scaled rotation (the element is an ideal element moved, rotated
// and scaled); eta >= 1 otherwise; eta -> infinity as sigma -> 0+ when delta = 0.
//
// Element level (ideal element of unit measure, normalised weights W_q, hcsReferenceElement.h):
//   distortion   eta_e = ||eta||_e / ||1||_e = sqrt(sum_q W_q eta(S_q)^2)   (delta = 0, Eq. 4)
//   quality      q_e   = 1 / eta_e, and q_e = 0 for an inverted element
//   objective    f_e   = 1/2 ||eta* - 1||_e^2 = 1/2 sum_q W_q (eta*(S_q) - 1)^2  (Eq. 5/7)
//   or, with an exponent p > 2 (an option beyond the paper), f_e = 1/p sum_q W_q |eta* - 1|^p:
//   Eq. 5 trades the worst elements for the sum of squares; a higher power weights them more,
//   so the minimum quality rises at some cost in the mean (Documentation/performance.md).
//
// Derivatives with respect to node a: S_q = sum_i x_i b_{q,i}^T, so moving x_a by u changes
// S_q by the RANK-ONE matrix u b^T (b = b_{q,a}); the determinant is then affine in u
// (matrix determinant lemma), and with s = S b, c = cof(S) b, F = |S|^2, P = h^(-2/n):
//   grad_u eta = (2 P s + F P' c) / n
//   hess_u eta = (2 |b|^2 P I + 2 P' (s c^T + c s^T) + F P'' c c^T) / n.
// That is why the node derivatives cost about as much as the value.
#pragma once

#include "hcsJacobianValidity.h"
#include "hcsReferenceElement.h"
#include "hcsRegularization.h"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace hcs
{

// ---- point-wise measure (templates so the hot loops inline them; N = 2 or 3) ----------------

/// Cofactor matrix of S (cof(S) = det(S) S^-T, but defined for singular S): d det / dS.
template<int N>
Eigen::Matrix<double, N, N> Cofactor(const Eigen::Matrix<double, N, N>& S);

/// P(sigma) = h(sigma)^(-2/n) and its first two derivatives, computed without cancellation.
/// Returns false (outputs +inf) when h = 0 (delta = 0 and sigma <= 0).
template<int N>
bool DistortionDeterminantFactor(double sigma, double delta, double& P, double& dP, double& d2P);

/// P(sigma) alone (DistortionDeterminantFactor without the derivatives: no division for
/// sigma >= 0). Returns false (P = +inf) when h = 0.
template<int N>
bool DistortionDeterminantPower(double sigma, double delta, double& P);

/// eta*(S) (Eq. 2; Eq. 1 when delta = 0). +inf when delta = 0 and det S <= 0.
template<int N>
double PointwiseDistortion(const Eigen::Matrix<double, N, N>& S, double delta);

/// eta*(S), its gradient d eta / dS (N x N) and Hessian d2 eta / dS dS (N^2 x N^2, indices
/// r * N + c of S(r, c)), in closed form. Values are +inf when delta = 0 and det S <= 0.
template<int N>
double PointwiseDistortionDerivatives(const Eigen::Matrix<double, N, N>& S,
  double delta,
  Eigen::Matrix<double, N, N>& gradient,
  Eigen::Matrix<double, N * N, N * N>& hessian);

/// One point's share of the element objective's derivatives with respect to node a (the
/// closed forms above): S at the point, b the node's ideal gradient there, w the point's weight;
/// adds w phi(eta* - 1) to f and its node gradient and Hessian to g and H. False (and nothing
/// added) when the point is inverted with delta = 0.
template<int N>
bool AccumulateNodeDerivatives(const Eigen::Matrix<double, N, N>& S,
  const Eigen::Map<const Eigen::Matrix<double, N, 1>>& b,
  double w,
  double delta,
  double exponent,
  double& f,
  Eigen::Map<Eigen::Matrix<double, N, 1>>& g,
  Eigen::Map<Eigen::Matrix<double, N, N, Eigen::RowMajor>>& H);

/// S at quadrature point q of the reference element for node coordinates X (node-major,
/// Dimension doubles per node).
template<int N>
Eigen::Matrix<double, N, N> QuadratureJacobian(const ReferenceElement& ref, const double* X, int q);

/// S at corner frame k (S_corner = E_physical E_ideal^-1, see CornerFrame).
template<int N>
Eigen::Matrix<double, N, N> CornerJacobian(const ReferenceElement& ref, const double* X, int k);

/// S at sample point s of a Lagrange element (its node s, see NumberOfSamplePoints).
template<int N>
Eigen::Matrix<double, N, N> SampleJacobian(const ReferenceElement& ref, const double* X, int s);

// ---- element level: the API the smoother calls ---------------------------------------------

/// X: node coordinates of one element, node-major, ElementDimension(type) doubles per node
/// (2D elements take in-plane coordinates), VTK node order. delta in units of det S.
/// Returns f_e = 1/2 sum_q W_q (eta*(S_q) - 1)^2; +inf if delta = 0 and some det S_q <= 0.
/// exponent p >= 2: f_e = 1/p sum_q W_q |eta*(S_q) - 1|^p (p = 2 is exactly Eq. 5).
/// Lagrange elements add their node samples: + sum_s w_s phi(eta*(S_s) - 1) with
/// w_s = ReferenceElement::SampleWeight (see there why).
double ElementObjective(const ReferenceElement& ref,
  const double* X,
  double delta,
  double exponent = 2.0);

/// Value of the element objective and its gradient (dim) and Hessian (dim x dim, row-major)
/// with respect to the coordinates of local node `a`. No heap allocation.
/// gradient/hessian may not be null. If the value is +inf (delta = 0 and an inverted point),
/// gradient and hessian are filled with zeros.
double ElementObjectiveNodeDerivatives(const ReferenceElement& ref,
  const double* X,
  int a,
  double delta,
  double* gradient,
  double* hessian,
  double exponent = 2.0);

/// The penalty of one point's distortion, phi(e) = |e|^p / p of e = eta* - 1, with phi'(e) and
/// phi''(e), for p > 2 (p = 2 is e^2 / 2, written out where it is used).
inline double DistortionPenalty(double e, double p, double& first, double& second)
{
  const double m = std::abs(e);
  const double power = m > 0.0 ? std::pow(m, p - 2.0) : 0.0; // |e|^(p-2)
  first = e * power;
  second = (p - 1.0) * power;
  return m * m * power / p;
}

struct ElementQuality
{
  /// eta_e with delta = 0 (Eq. 4); +inf for an inverted element.
  double Distortion;
  /// 1 / eta_e in [0, 1]; 0 for an inverted element.
  double Quality;
  /// Not proved valid: det J <= 0 somewhere in the cell, or undecided (Validity != Valid).
  bool Inverted;
  /// The validity certificate (hcsJacobianValidity.h): Inverted at once when a quadrature
  /// point or corner frame has det S <= 0, otherwise the Bezier bound of det J over the cell.
  JacobianVerdict Validity;
  /// Minimum over corner frames of det(E) / prod |E columns|, divided by the same value of the
  /// ideal element: 1 for the ideal, negative at an inverted corner. For tetrahedra this is
  /// Verdict's tet scaled Jacobian; for quadrilaterals and hexahedra Verdict's corner scaled
  /// Jacobian (Verdict's hex metric additionally checks the centre). For a Lagrange element:
  /// the same ratio for the tangent vectors along the corner frames' edge directions at every
  /// node (equal to the linear element's for a straight-sided element).
  double MinimumScaledJacobian;
  /// ElementMinimumDeterminant().
  double MinimumDeterminant;
};

/// Quality of one element with the unregularised measure (delta = 0).
ElementQuality EvaluateElementQuality(const ReferenceElement& ref, const double* X);

/// EvaluateElementQuality(ref, X).Quality without the rest: 1 / eta_e for an element proved
/// valid, 0 otherwise (the smoother's step guard asks it for every admitted trial).
double ProvedQuality(const ReferenceElement& ref, const double* X);

/// Element distortion with the regularised point-wise measure, sqrt(sum_q W_q eta*(S_q)^2)
/// (Eq. 4 with Eq. 2). delta = 0 gives ElementQuality::Distortion for valid elements (+inf for
/// inverted ones); delta > 0 gives a finite value for every element, useful to rank inverted
/// elements. Units of delta: those of det S.
double ElementDistortion(const ReferenceElement& ref, const double* X, double delta);

/// Minimum of det S over the quadrature points and the corner frames (Lagrange elements: the
/// quadrature points and the nodes), in units of det S
/// (length^n: physical measure per unit ideal measure; for an ideal-shaped element of measure
/// V it is V). Compare it with ElementMeasure() for a scale-free value; feed the mesh minimum
/// to AutomaticDelta() together with a reference determinant.
double ElementMinimumDeterminant(const ReferenceElement& ref, const double* X);

/// Signed measure of the element, sum_q W_q det S_q (the physical area/volume for the default
/// rules, exact for linear simplices, bilinear quads, trilinear hexes). Units of det S.
double ElementMeasure(const ReferenceElement& ref, const double* X);

/// Point-wise unregularised distortion eta(S_corner) at every corner frame, into `values`
/// (NumberOfCornerFrames() doubles, +inf at inverted corners). For quadrilaterals and
/// hexahedra, 1 / (max over corners) equals Verdict's quad/hex "shape"; for triangles and
/// tetrahedra the corner Jacobian equals S and 1 / eta is Verdict's "shape".
void CornerDistortions(const ReferenceElement& ref, const double* X, double* values);

// ---- template implementations ----------------------------------------------------------------

template<>
inline Eigen::Matrix<double, 2, 2> Cofactor<2>(const Eigen::Matrix<double, 2, 2>& S)
{
  Eigen::Matrix<double, 2, 2> C;
  C << S(1, 1), -S(1, 0), -S(0, 1), S(0, 0);
  return C;
}

template<>
inline Eigen::Matrix<double, 3, 3> Cofactor<3>(const Eigen::Matrix<double, 3, 3>& S)
{
  // Row i of cof(S) is the cross product of the other two rows (cyclically): d det / d row_i.
  Eigen::Matrix<double, 3, 3> C;
  C.row(0) = S.row(1).cross(S.row(2));
  C.row(1) = S.row(2).cross(S.row(0));
  C.row(2) = S.row(0).cross(S.row(1));
  return C;
}

/// h^(-1/3) for h > 0, to a few ulps. Why not 1 / std::cbrt: the 3D distortion needs it at
/// every quadrature point of every evaluation, and glibc's cbrt was the single most expensive
/// call of a smoothing sweep. An exponent-halving bit estimate (about 3 % off) and four
/// Newton steps y <- y (4 - h y^3) / 3 (quadratic convergence: 3e-2, 1e-3, 1e-6, 1e-12, ulps)
/// cost a dozen multiplications. Subnormal and huge h take the library path.
inline double InverseCubeRoot(double h)
{
  if (!(h > 1e-300 && h < 1e300))
  {
    return 1.0 / std::cbrt(h);
  }
  std::uint64_t bits;
  std::memcpy(&bits, &h, sizeof bits);
  bits = 0x553ef0ff289dd796ULL - bits / 3;
  double y;
  std::memcpy(&y, &bits, sizeof y);
  for (int k = 0; k < 4; ++k)
  {
    y *= (4.0 - h * y * y * y) * (1.0 / 3.0);
  }
  return y;
}

template<int N>
inline bool DistortionDeterminantFactor(double sigma,
  double delta,
  double& P,
  double& dP,
  double& d2P)
{
  const double r = std::sqrt(sigma * sigma + 4.0 * delta * delta);
  // h without cancellation: (sigma + r) / 2 when sigma >= 0, 2 delta^2 / (r - sigma) otherwise.
  const double h = sigma >= 0.0 ? 0.5 * (sigma + r) : 2.0 * delta * delta / (r - sigma);
  if (!(h > 0.0))
  {
    P = dP = d2P = std::numeric_limits<double>::infinity();
    return false;
  }
  constexpr double p = -2.0 / N;
  if constexpr (N == 2)
  {
    P = 1.0 / h;
  }
  else
  {
    const double c = InverseCubeRoot(h);
    P = c * c;
  }
  // P = h^p, h' = h / r, so P' = p P / r and P'' = p P (p - sigma / r) / r^2: no cancellation,
  // and with delta = 0 (r = sigma) these reduce to the derivatives of sigma^p.
  const double invR = 1.0 / r;
  dP = p * P * invR;
  d2P = p * P * (p - sigma * invR) * invR * invR;
  return true;
}

template<int N>
inline bool DistortionDeterminantPower(double sigma, double delta, double& P)
{
  const double r = std::sqrt(sigma * sigma + 4.0 * delta * delta);
  const double h = sigma >= 0.0 ? 0.5 * (sigma + r) : 2.0 * delta * delta / (r - sigma);
  if (!(h > 0.0))
  {
    P = std::numeric_limits<double>::infinity();
    return false;
  }
  if constexpr (N == 2)
  {
    P = 1.0 / h;
  }
  else
  {
    const double c = InverseCubeRoot(h);
    P = c * c;
  }
  return true;
}

template<int N>
inline double PointwiseDistortion(const Eigen::Matrix<double, N, N>& S, double delta)
{
  double P;
  if (!DistortionDeterminantPower<N>(S.determinant(), delta, P))
  {
    return std::numeric_limits<double>::infinity();
  }
  return S.squaredNorm() * P / N;
}

template<int N>
inline double PointwiseDistortionDerivatives(const Eigen::Matrix<double, N, N>& S,
  double delta,
  Eigen::Matrix<double, N, N>& gradient,
  Eigen::Matrix<double, N * N, N * N>& hessian)
{
  double P, dP, d2P;
  if (!DistortionDeterminantFactor<N>(S.determinant(), delta, P, dP, d2P))
  {
    const double inf = std::numeric_limits<double>::infinity();
    gradient.setConstant(inf);
    hessian.setConstant(inf);
    return inf;
  }
  const double F = S.squaredNorm();
  const Eigen::Matrix<double, N, N> C = Cofactor<N>(S);
  gradient = (2.0 * P * S + F * dP * C) / N;
  for (int r = 0; r < N; ++r)
  {
    for (int c = 0; c < N; ++c)
    {
      for (int s = 0; s < N; ++s)
      {
        for (int d = 0; d < N; ++d)
        {
          // Second derivative of det S: eps_rs eps_cd (2D); sum_mp eps_rsm eps_cdp S_mp (3D).
          double d2sigma = 0.0;
          if constexpr (N == 2)
          {
            if (r != s && c != d)
            {
              d2sigma = ((r < s) == (c < d)) ? 1.0 : -1.0;
            }
          }
          else
          {
            if (r != s && c != d)
            {
              const int m = 3 - r - s;
              const int q = 3 - c - d;
              const double er = ((s - r + 3) % 3 == 1) ? 1.0 : -1.0; // eps_{r s m}
              const double ec = ((d - c + 3) % 3 == 1) ? 1.0 : -1.0; // eps_{c d q}
              d2sigma = er * ec * S(m, q);
            }
          }
          const double value = ((r == s && c == d) ? 2.0 * P : 0.0) +
                               2.0 * dP * (S(r, c) * C(s, d) + C(r, c) * S(s, d)) +
                               F * d2P * C(r, c) * C(s, d) + F * dP * d2sigma;
          hessian(r * N + c, s * N + d) = value / N;
        }
      }
    }
  }
  return F * P / N;
}

template<int N>
inline bool AccumulateNodeDerivatives(const Eigen::Matrix<double, N, N>& S,
  const Eigen::Map<const Eigen::Matrix<double, N, 1>>& b,
  double w,
  double delta,
  double exponent,
  double& f,
  Eigen::Map<Eigen::Matrix<double, N, 1>>& g,
  Eigen::Map<Eigen::Matrix<double, N, N, Eigen::RowMajor>>& H)
{
  using Vector = Eigen::Matrix<double, N, 1>;
  using Matrix = Eigen::Matrix<double, N, N>;
  double P, dP, d2P;
  if (!DistortionDeterminantFactor<N>(S.determinant(), delta, P, dP, d2P))
  {
    return false;
  }
  // Moving node a by u changes S by u b^T: see the header for the closed forms.
  const double F = S.squaredNorm();
  const Vector s = S * b;
  const Vector c = Cofactor<N>(S) * b;
  const double eta = F * P / N;
  const Vector gradEta = (2.0 * P * s + F * dP * c) / N;
  Matrix hessEta = (2.0 * P * b.squaredNorm() / N) * Matrix::Identity();
  hessEta.noalias() += (2.0 * dP / N) * (s * c.transpose() + c * s.transpose());
  hessEta.noalias() += (F * d2P / N) * (c * c.transpose());
  const double e = eta - 1.0;
  if (exponent == 2.0)
  {
    f += 0.5 * w * e * e;
    g += (w * e) * gradEta;
    H += w * (gradEta * gradEta.transpose() + e * hessEta);
  }
  else
  {
    double first, second;
    f += w * DistortionPenalty(e, exponent, first, second);
    g += (w * first) * gradEta;
    H += w * (second * gradEta * gradEta.transpose() + first * hessEta);
  }
  return true;
}

template<int N>
inline Eigen::Matrix<double, N, N> QuadratureJacobian(const ReferenceElement& ref,
  const double* X,
  int q)
{
  const double* B = ref.IdealGradients(q);
  const int nodes = ref.NumberOfNodes();
  Eigen::Matrix<double, N, N> S = Eigen::Matrix<double, N, N>::Zero();
  for (int i = 0; i < nodes; ++i)
  {
    const Eigen::Map<const Eigen::Matrix<double, N, 1>> x(X + i * N);
    const Eigen::Map<const Eigen::Matrix<double, 1, N>> b(B + i * N);
    S.noalias() += x * b;
  }
  return S;
}

template<int N>
inline Eigen::Matrix<double, N, N> SampleJacobian(const ReferenceElement& ref,
  const double* X,
  int s)
{
  const double* B = ref.SampleIdealGradients(s);
  const int nodes = ref.NumberOfNodes();
  Eigen::Matrix<double, N, N> S = Eigen::Matrix<double, N, N>::Zero();
  for (int i = 0; i < nodes; ++i)
  {
    const Eigen::Map<const Eigen::Matrix<double, N, 1>> x(X + i * N);
    const Eigen::Map<const Eigen::Matrix<double, 1, N>> b(B + i * N);
    S.noalias() += x * b;
  }
  return S;
}

template<int N>
inline Eigen::Matrix<double, N, N> CornerJacobian(const ReferenceElement& ref,
  const double* X,
  int k)
{
  const CornerFrame& frame = ref.GetCornerFrame(k);
  const Eigen::Map<const Eigen::Matrix<double, N, 1>> x0(X + frame.Node * N);
  Eigen::Matrix<double, N, N> E;
  for (int j = 0; j < N; ++j)
  {
    E.col(j) = Eigen::Map<const Eigen::Matrix<double, N, 1>>(X + frame.Neighbors[j] * N) - x0;
  }
  const Eigen::Map<const Eigen::Matrix<double, N, N, Eigen::RowMajor>> inverse(
    frame.IdealEdgeInverse);
  return E * inverse;
}

} // namespace hcs
