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

/// Gauss-Legendre rule with n points on [0, 1] (n = 1..5).
QuadratureRule GaussLegendreUnitInterval(int n);

/// The default rule of an element type (listed above).
QuadratureRule DefaultQuadrature(ElementType type);

} // namespace hcs
