// Quadrature rules on VTK's master elements (parametric coordinates).
//
// Default rules (degree = highest total polynomial degree integrated exactly):
// - Triangle, tetrahedron: 1-point centroid rule (degree 1). For LINEAR simplices S is
//   constant, so the distortion integrands are constant and the rule is exact.
// - Quadrilateral: 2 x 2 Gauss-Legendre (degree 3 in each direction).
// - Hexahedron: 2 x 2 x 2 Gauss-Legendre (degree 3 in each direction).
// - Wedge: 3-point interior triangle rule (degree 2; points (1/6, 1/6), (2/3, 1/6), (1/6, 2/3),
//   weights 1/6) x 2-point Gauss-Legendre in t (degree 3).
// - Pyramid (VTK's degenerate-hexahedron map of the unit cube): 2 x 2 x 2 Gauss-Legendre on the
//   unit cube (r, s, t); |det D(phi)| contains the factor (1 - t)^2 which the rule integrates
//   exactly, so the ideal pyramid's measure is exact.
// For the bilinear/trilinear/prismatic/pyramidal maps the distortion integrand is rational,
// so no rule is exact: the chosen rules integrate the ideal measure exactly and are the usual
// compromise for optimisation (the smoother evaluates elements millions of times). None of the
// points lies on the boundary, so the inversion test complements them with the corners (see
// CornerFrame in hcsReferenceElement.h).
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
