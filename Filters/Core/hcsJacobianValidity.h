// The validity certificate of an element: is its Jacobian determinant positive everywhere in
// the cell, not only at the sampled points?
//
// Why: the determinant of a trilinear hexahedron, a wedge or a pyramid is a polynomial of
// degree > 1; positive values at the corners and at the Gauss points prove nothing about the
// interior (a hexahedron can be positive at its 8 corners and 27 Gauss points and negative
// inside). The determinant of an element of degree p is a polynomial in the master coordinates
// of a known degree, so its Bernstein-Bezier coefficients (hcsBezierSpace.h) bound it from
// below over the whole cell:
//   - every coefficient > 0 (relative margin)   -> Valid: det J > 0 everywhere;
//   - some value of det J <= 0 (a lattice point, or a vertex of a subdomain) -> Inverted;
//   - otherwise the domain is split and the children are examined (adaptive subdivision,
//     smallest bound first), up to a depth and a number of subdomains; when the limit is hit
//     the answer is Undecided.
// Undecided means "not proved valid": the determinant is positive at every point looked at,
// but its minimum is within rounding of 0 relative to its largest value. It counts as INVERTED
// everywhere in this project (quality arrays, inverted counts, the smoother's guarantee), so
// "valid" always means proved valid.
//
// Cost: linear triangles and tetrahedra have a constant determinant (one sample decides the
// sign exactly) and bilinear quadrilaterals one of tensor degree (1,1) whose coefficients are
// its corner values; SamplesDecide() says so and callers can skip the certificate when their
// samples include those points. The others (hexahedra 27 samples, wedges 9, pyramids 9) pay
// one determinant per sample and one small tensor product; subdivision happens only for
// elements whose bound is inconclusive.
//
// Element families and orders: JacobianDeterminantSpace() gives the Bezier space of each
// (Lagrange cells of order p: hexahedron three segments of degree 3p-1, quadrilateral two of
// 2p-1, tetrahedron one 3-simplex of degree 3(p-1), triangle one 2-simplex of 2(p-1), wedge a
// triangle of degree 3p-2 times a segment of degree 3p-1), the ReferenceElement the shape
// functions; everything else is generic. A new family needs only those two.
#pragma once

#include "hcsBezierSpace.h"
#include "hcsElementType.h"
#include "hcsReferenceElement.h"

#include <vector>

namespace hcs
{

enum class JacobianVerdict : unsigned char
{
  Valid,    ///< det J > 0 in the whole cell (proved by the Bezier bound)
  Inverted, ///< det J <= 0 at some point of the cell (a sampled value)
  Undecided ///< neither proved within the limits: counts as inverted
};

struct ValidityOptions
{
  /// Splits at most along one branch of the subdivision (each halves one factor).
  int MaximumDepth = 30;
  /// Subdomains examined at most, the root included.
  int MaximumSubdomains = 2048;
  /// A coefficient is positive when it exceeds this times the largest |sample| (or the
  /// rounding of the samples amplified by the sample-to-coefficient transform, if larger):
  /// below it rounding could hide its sign.
  double RelativeMargin = 1e-12;
};

struct JacobianCertificate
{
  JacobianVerdict Verdict = JacobianVerdict::Undecided;
  /// Smallest value of det J found (a lattice sample or a subdomain vertex): an upper bound of
  /// the minimum over the cell. Units: det J in master coordinates, sign-corrected so that the
  /// ideal element is positive.
  double MinimumValue = 0.0;
  /// Proved lower bound of det J over the cell (min over the examined leaves of their smallest
  /// coefficient); same units. > 0 exactly when Valid.
  double LowerBound = 0.0;
  int Subdomains = 0; ///< 1 when the root coefficients decided
};

/// The Bezier space of the Jacobian determinant of an element of a family and order, in the
/// coordinates of its master element. Linear: triangle and tetrahedron constant, quadrilateral
/// (1,1), hexahedron (2,2,2), wedge (triangle degree 1) x (segment degree 2), pyramid (2,2) on the
/// base (VTK's pyramid map has det J = (1 - t)^2 P(r, s), and (1 - t)^2 > 0 inside the cell).
/// Order p: triangle 2(p-1), tetrahedron 3(p-1), quadrilateral 2p-1 and hexahedron 3p-1 per
/// direction, wedge (triangle 3p-2) x (segment 3p-1). std::invalid_argument for a pyramid of
/// order > 1 or an order < 1.
BezierSpace JacobianDeterminantSpace(ElementType type, int order = 1);

class JacobianValidity
{
public:
  /// The shared certificate of a family and order (built on first use, thread-safe), for
  /// elements of ReferenceElement::Get(type, order).
  static const JacobianValidity& Get(ElementType type, int order = 1);

  /// Samples det J of elements of `ref` at the lattice points of `space`. A space of lower
  /// dimension than the element samples the face of the master element where the remaining
  /// master coordinates are 0 (the pyramid's base: see JacobianDeterminantSpace).
  JacobianValidity(const ReferenceElement& ref, BezierSpace space);

  const BezierSpace& Space() const { return Space_; }
  int NumberOfSamples() const { return Space_.NumberOfCoefficients(); }

  /// True when the samples alone decide the sign (constant determinant, or every coefficient
  /// a vertex value).
  bool SamplesDecide() const { return Space_.SamplesAreCoefficients(); }

  /// det J (sign-corrected) at the lattice points for node coordinates X (node-major,
  /// Dimension doubles per node, as everywhere in the core).
  void Samples(const double* X, double* samples) const;

  /// The master shape-function gradients at lattice point k (node-major, Dimension doubles per
  /// node): J = sum_i x_i dN_i^T there. For callers that keep J per point (rank-one updates).
  const double* SampleGradients(int k) const
  {
    return Gradients_.data() + static_cast<std::size_t>(k * Nodes_ * Dimension_);
  }
  /// The sign that makes det J of the ideal element positive (Samples() multiply by it).
  double Orientation() const { return Orientation_; }

  /// The certificate of an element with node coordinates X.
  JacobianCertificate Certify(const double* X, const ValidityOptions& options = {}) const;

  /// The certificate of a polynomial given by its lattice samples (Samples()).
  JacobianCertificate CertifySamples(const double* samples,
    const ValidityOptions& options = {}) const;

private:
  JacobianCertificate Subdivide(std::vector<double>& pool,
    double margin,
    const ValidityOptions& options,
    JacobianCertificate result) const;

  BezierSpace Space_;
  int Dimension_;
  int Nodes_;
  double Orientation_; ///< +1, or -1 when the ideal element has det D(phi_I) < 0 (VTK's wedge)
  std::vector<double> Gradients_; ///< per sample, master shape-function gradients (node-major)
};

/// True when the element is proved valid. Cheap for the types whose samples decide.
bool IsCertifiedValid(const ReferenceElement& ref, const double* X);

} // namespace hcs
