// The discrete harmonic extension of a Lagrange element: values at the nodes inside the
// element from the values at its boundary nodes.
//
// Degree elevation curves the boundary of an element (its edges on CAD curves, its faces on CAD
// surfaces) and must place the nodes inside consistently: interpolating them on the straight
// element would leave a curved boundary face hanging over straight interior layers and fold
// the element. The extension minimises the Dirichlet energy int |grad d|^2 of the displacement
// d = x_curved - x_straight over the ideal element, given d on the boundary nodes: with the
// stiffness matrix K_ij = int grad N_i . grad N_j split into interior (I) and boundary (B) rows
// and columns, d_I = -K_II^-1 K_IB d_B. It is linear, reproduces d = 0 and every displacement
// the element's space can represent with harmonic components (in particular affine ones), and
// is a smooth blend of the boundary displacement inside. Used per face (2D elements) and per
// cell (3D elements).
#pragma once

#include "hcsElementType.h"

#include <vector>

namespace hcs
{

class HarmonicExtension
{
public:
  /// The shared operator of a family and order >= 2. Thread-safe.
  static const HarmonicExtension& Get(ElementType type, int order);

  HarmonicExtension(ElementType type, int order);

  /// Local node indices (VTK order) of the boundary nodes (on a vertex, edge, or for 3D
  /// elements a face) and of the interior nodes.
  const std::vector<int>& BoundaryNodes() const { return Boundary_; }
  const std::vector<int>& InteriorNodes() const { return Interior_; }

  /// values: `components` doubles per local node (node-major). Overwrites the interior nodes'
  /// values with the extension of the boundary nodes' values.
  void Extend(double* values, int components) const;

private:
  std::vector<int> Boundary_;
  std::vector<int> Interior_;
  /// Interior x boundary, row-major: d_I = Operator_ d_B.
  std::vector<double> Operator_;
};

} // namespace hcs
