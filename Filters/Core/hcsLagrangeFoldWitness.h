// The fold's witness of a Lagrange cell that the validity certificate does not prove valid: the
// master point where its Jacobian determinant is smallest, added to the cell's objective rule.
//
// Why: the objective of an order-p cell samples det S at its quadrature points and nodes
// (hcsReferenceElement.h), the certificate at the (3p)^3 lattice points of the determinant's
// Bezier space and below (hcsJacobianValidity.h). A curved cell can be positive at every point
// of the objective and negative at a lattice point: the step guard then refuses to call it
// valid while the objective, blind to the fold, has no gradient that would remove it. On the
// elevated toy block 5 hexahedra stayed so after 19 sweeps (det J about -1 % of its median at a
// lattice point, positive on the 341 samples of the objective). The linear cells had the same
// stall and the same cure (hcsCertificateRule.h): the point where the determinant is smallest
// joins the rule,
//   rule = (1 - WitnessShare) LagrangeQuadrature + WitnessShare (witness point, master measure),
// chosen again before every sweep (the fold moves as the nodes move), so the barrier of the
// regularised distortion acts where the certificate looks. The node samples stay as they are.
// The blend still integrates constants exactly, and det D(phi_I) is constant for Lagrange cells,
// so the ideal measure, delta and the scale are unchanged.
//
// Cost: one cell's lattice samples (1728 determinants at p = 4) plus 81 point evaluations per
// cell not proved valid and per sweep; the cell's objective is then evaluated from its nodes
// instead of the stored Jacobians (it has a rule of its own).
#pragma once

#include "hcsElementType.h"

#include <memory>

namespace hcs
{

class ReferenceElement;

/// The smoother gives witnesses to Lagrange cells of orders 2 to this one. Why not higher: on
/// randomised order-4 cubes (TestHierarchicalSmootherLagrange, OrderFourGuard...) the witness
/// made things worse, 8 inverted cells staying 8 and collapsing where 3 sweeps without it leave
/// 1; the cause is not understood yet (theory-high-order.md, section 6).
constexpr int MaximumLagrangeWitnessOrder = 3;

/// For a Lagrange cell (ref of order >= 2, X: Dimension coordinates per node) positive at every
/// quadrature point and node of ref: the master point where det J (sign-corrected so that the
/// ideal element is positive, master units) is smallest, from the certificate's lattice samples
/// and three finer 3^d searches around the best one, into xi (Dimension doubles). Returns that
/// value; +inf (xi untouched) for a linear ref or a cell whose samples already see a fold (its
/// objective has the barrier there; a heavily tangled cell does not need a point that would
/// dominate its objective, and its fold would move every sweep).
double FindLagrangeFoldWitness(const ReferenceElement& ref, const double* X, double xi[3]);

/// The Lagrange reference element of `type` and `order` whose quadrature is blended with the
/// witness point xi (above); its node samples are those of ReferenceElement::Get(type, order).
std::unique_ptr<ReferenceElement> LagrangeWitnessReference(ElementType type,
  int order,
  const double xi[3]);

} // namespace hcs
