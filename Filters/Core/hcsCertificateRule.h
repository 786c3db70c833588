// The objective's rule for a cell that the validity certificate does not prove valid: the
// default quadrature blended with the lattice of the certificate itself.
//
// Why: the objective of a hexahedron samples det J at its 8 corners and 8 Gauss points, the
// certificate (hcsJacobianValidity.h) at the 27 lattice points of the determinant's Bezier
// space (corners, edge midpoints, face centres, centre). A cell folded at an edge midpoint is
// positive at all 16 points of the objective and negative at a point the certificate sees: the
// step guard refuses to call it valid while the objective, blind to the fold, has no gradient
// that would remove it, and untangling stalls with the cell left inverted. For such cells the
// smoother minimises the objective with this rule, which samples the distortion at the
// certificate's points too:
//   rule = 1/2 default rule + 1/2 lattice rule,
// the lattice rule being the tensor product of closed Newton-Cotes rules on the lattice of each
// simplex factor of the space (segment of degree 2: Simpson 1/6, 4/6, 1/6; triangle of degree 1:
// its vertices, 1/6 each). Both halves integrate every polynomial of degree <= 1 per variable
// exactly, hence the ideal element's measure: the blend is another consistent discretisation of
// the same integral (Eq. 5), so a cell proved valid again is minimised with the default rule
// without a jump in what "ideal" means. Coinciding points (the corners) are merged.
//
// Types whose samples already decide the sign (triangle, tetrahedron, quadrilateral: their
// certificate's points are among the default rule's), pyramids (their determinant lattice is on
// the base face, where a volume rule cannot put weight) and Lagrange elements keep their rule:
// CertificateReference() returns ReferenceElement::Get(type, order) for them (a Lagrange cell
// blind to its fold gets the witness of hcsLagrangeFoldWitness.h instead).
//
// The fold between the points. A cell can also be positive at every point of that rule and
// still negative somewhere (a quadratic determinant along an edge, positive at both ends and at
// the midpoint, dips below 0 near one end). For such a cell the smoother also samples the point
// where its determinant is smallest, the fold's witness, found by a search over the master
// element (FindFoldWitness): the cell's rule becomes
//   (1 - WitnessShare) CertificateQuadrature + WitnessShare (witness point, master measure),
// which still integrates constants exactly (the ideal measure, hence delta and the scale, are
// unchanged). The witness is chosen before each sweep, like the deltas.
#pragma once

#include "hcsElementType.h"
#include "hcsQuadrature.h"

#include <memory>

namespace hcs
{

class ReferenceElement;

/// The blended rule above, or the default rule of the type when it has no other.
QuadratureRule CertificateQuadrature(ElementType type);

/// The shared reference element of a linear type with CertificateQuadrature() (built on first
/// use, thread-safe); ReferenceElement::Get(type, order) for the types that keep their rule.
const ReferenceElement& CertificateReference(ElementType type, int order = 1);

/// The share of a cell's rule given to its fold's witness.
constexpr double WitnessShare = 0.25;

/// For a linear volume cell (hexahedron, wedge, pyramid; X: 3 coordinates per node) positive at
/// every point of `rule`'s quadrature: the master point where det S is smallest (a grid of 9
/// points per direction, then three finer 3 x 3 x 3 searches around the best one) into xi.
/// Returns that smallest det S, +inf when the cell is not such a cell (xi untouched).
double FindFoldWitness(const ReferenceElement& rule, const double* X, double xi[3]);

/// The reference element of `type` (linear) with CertificateQuadrature() blended with the
/// witness point xi (above).
std::unique_ptr<ReferenceElement> WitnessReference(ElementType type, const double xi[3]);

} // namespace hcs
