// Quadrature rules on VTK's master elements (parametric coordinates).
//
// Default rules (degree = highest total polynomial degree integrated exactly):
// - Triangle, tetrahedron: 1-point centroid rule (degree 1). For LINEAR simplices S is
//   constant, so the distortion integrands are constant and the rule is exact.
// - Quadrilateral: 2 x 2 Gauss-Legendre blended with the 4 corners (half the weight each).
// - Hexahedron: 2 x 2 x 2 Gauss-Legendre blended with the 8 corners (half the weight each).
// - Wedge: 3-point interior triangle rule (points (1/6, 1/6), (2/3, 1/6), (1/6, 2/3)) x 2-point
//   Gauss-Legendre in t, blended with the 6 corners (half the weight each).
//   The blends integrate exactly every function of degree <= 1 in each variable (hence the
//   ideal measure). Why the corners: a quad or hex folded at one corner keeps positive
//   determinants at all Gauss points; an objective sampled there only is blind to the fold,
//   while the inversion test (corners + quadrature points) reports it.
// - Pyramid (VTK's degenerate-hexahedron map of the unit cube): 2 x 2 x 2 Gauss-Legendre on the
//   unit cube (r, s, t); |det D(phi)| contains the factor (1 - t)^2 which the rule integrates
//   exactly, so the ideal pyramid's measure is exact. (Its apex is a degenerate point of the
//   map, so it cannot carry a corner sample.)
// For the bilinear/trilinear/prismatic/pyramidal maps the distortion integrand is rational,
// so no rule is exact: the chosen rules integrate the ideal measure exactly and are the usual
// compromise for optimisation (the smoother evaluates elements millions of times). The inversion
// test also checks the corner frames (see CornerFrame in hcsReferenceElement.h).
//
// Lagrange elements of order p >= 2 (LagrangeQuadrature): Gauss rules exact for every
// polynomial of the degree of the element's Jacobian determinant, so that the physical measure
// of a curved element is integrated exactly (JacobianDeterminantDegree below):
// - quadrilateral / hexahedron: n x n (x n) Gauss-Legendre points, n = ceil((d + 1) / 2) with
//   d = 2p - 1 / 3p - 1 per direction;
// - triangle / tetrahedron: the collapsed (Duffy) product rule x = u, y = v (1 - u),
//   z = w (1 - u)(1 - v), whose Jacobian (1 - u)^(n-1) (1 - v)^(n-2) is absorbed in Gauss-Jacobi
//   weights (1 - u)^2, (1 - v)^1 (Gauss-Legendre in the last direction), n points per direction
//   for the total degree d = 2(p - 1) / 3(p - 1);
// - wedge: the collapsed triangle rule for the total degree 3p - 2 in (r, s) times
//   Gauss-Legendre for the degree 3p - 1 in t.
// No corner samples: the integral is the paper's, the inversion test is done separately.
#pragma once

#include "hcsElementType.h"

#include <vector>

namespace hcs
{

struct QuadratureRule
{
  int Dimension = 0;
  std::vector<double> Points;  // node-major, Dimension doubles per point, master coordinates
  std::vector<double> Weights; // sum = measure of the master element
  int NumberOfPoints() const { return static_cast<int>(Weights.size()); }
};

/// Gauss-Legendre rule with n points on [0, 1] (n >= 1; n = 1..5 from closed forms, larger n by
/// GaussJacobiUnitInterval(n, 0)).
QuadratureRule GaussLegendreUnitInterval(int n);

/// Gauss-Jacobi rule with n points (n >= 1) on [0, 1] for the weight (1 - x)^alpha (alpha > -1):
/// sum_i w_i f(x_i) = int_0^1 (1 - x)^alpha f(x) dx for every polynomial f of degree <= 2n - 1.
/// Nodes from the eigenvalues of the Jacobi matrix (Golub-Welsch) polished by Newton steps on
/// the orthonormal polynomial, weights from the Christoffel function 1 / sum_k p_k(x_i)^2.
QuadratureRule GaussJacobiUnitInterval(int n, double alpha);

/// The default rule of an element type (listed above).
QuadratureRule DefaultQuadrature(ElementType type);

/// Degree of the Jacobian determinant of a Lagrange element of order p: the total degree for
/// triangles and tetrahedra (n (p - 1)), the degree in each direction for quadrilaterals and
/// hexahedra (n p - 1); for the wedge, Total = 3p - 2 in (r, s) and PerDirection = 3p - 1 in t.
struct DeterminantDegree
{
  int Total = 0;
  int PerDirection = 0;
};
DeterminantDegree JacobianDeterminantDegree(ElementType type, int order);

/// The rule of a Lagrange element of order p >= 2 (listed above), exact for polynomials of the
/// degree of its Jacobian determinant. Order 1 gives DefaultQuadrature(type).
QuadratureRule LagrangeQuadrature(ElementType type, int order);

} // namespace hcs
