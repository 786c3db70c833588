// Everything the distortion measure needs to know about one element type, precomputed once:
// the master element, the ideal element, and at every quadrature point the gradients of the
// shape functions with respect to IDEAL coordinates together with the normalised weights.
//
// Why ideal-coordinate gradients: the distortion uses S = D(phi_P) * D(phi_I)^-1. With
// D(phi_P) = sum_i x_i (grad_xi N_i)^T, we get S = sum_i x_i b_i^T where
// b_i = D(phi_I)^-T grad_xi N_i is the gradient of N_i with respect to the ideal coordinates.
// Storing b_i per quadrature point makes the hot loop a single small matrix product and keeps
// one code path for every element type, including high-order Lagrange elements later (they
// only need more nodes and more quadrature points here).
//
// Conventions (documented in Documentation/theory-distortion.md):
// - Node order is VTK's for every type. Master coordinates are VTK's parametric coordinates
//   (unit simplex / unit square / unit cube; VTK's wedge and degenerate-hexahedron pyramid).
// - The ideal element is the regular element of the type (equilateral triangle, square,
//   regular tetrahedron, cube, prism with all nine edges equal, pyramid with all eight edges
//   equal) laid out in VTK's node order, so that an element in VTK's canonical orientation has
//   det S > 0 (for VTK's wedge this means det D(phi_I) < 0 in master coordinates; the sign
//   cancels in S).
// - The ideal element is scaled to UNIT MEASURE (area 1 or volume 1), and the weights are
//   W_q = w_q |det D(phi_I)(xi_q)| normalised so that sum_q W_q = 1 exactly. Hence integrals
//   over the ideal element are plain weighted sums, ||1||_e = 1, and det S at a point equals
//   the ratio (physical measure)/(ideal measure) there, i.e. it has units of length^n.
#pragma once

#include "hcsElementType.h"

#include <vector>

namespace hcs
{

/// A corner of the element described by the edges leaving one node: the edge matrix
/// E = [x_n1 - x_node, x_n2 - x_node (, x_n3 - x_node)] (columns) maps the ideal corner edges
/// to the physical ones, so S_corner = E_physical * E_ideal^-1 is the "corner Jacobian" in the
/// same units as S. Used for the inversion test (det S_corner > 0 at every corner), for the
/// minimum scaled Jacobian, and for the per-corner relation to Verdict's quad/hex shape.
/// Neighbours are ordered so that det E_ideal > 0. A pyramid apex has four corner frames
/// (its four edges taken three consecutive at a time); every other node has one.
struct CornerFrame
{
  int Node = 0;
  int Neighbors[3] = { 0, 0, 0 };
  /// E_ideal^-1, Dimension x Dimension, row-major.
  double IdealEdgeInverse[9] = { 0, 0, 0, 0, 0, 0, 0, 0, 0 };
  /// det(E_ideal) / product of the column norms of E_ideal (the ideal scaled Jacobian).
  double IdealScaledJacobian = 1.0;
};

class ReferenceElement
{
public:
  /// The shared, immutable reference element of a type with its default quadrature rule.
  /// Thread-safe (function-local static initialisation).
  static const ReferenceElement& Get(ElementType type);

  ElementType Type() const { return Type_; }
  int Dimension() const { return Dimension_; }
  int NumberOfNodes() const { return NumberOfNodes_; }
  int NumberOfQuadraturePoints() const { return NumberOfQuadraturePoints_; }

  /// Master coordinates of quadrature point q (Dimension doubles).
  const double* QuadraturePoint(int q) const { return &QuadraturePoints_[q * Dimension_]; }
  /// Normalised weight W_q (sum over q is 1): w_q |det D(phi_I)| / ideal measure.
  double Weight(int q) const { return Weights_[q]; }
  /// Shape-function gradients in master coordinates at q: node-major, [i * Dimension + c].
  const double* MasterGradients(int q) const
  {
    return &MasterGradients_[q * NumberOfNodes_ * Dimension_];
  }
  /// D(phi_I)^-1 at quadrature point q, Dimension x Dimension, row-major.
  const double* IdealInverseJacobian(int q) const
  {
    return &IdealInverseJacobians_[q * Dimension_ * Dimension_];
  }
  /// Shape-function gradients in IDEAL coordinates at q, b_i = D(phi_I)^-T grad_xi N_i:
  /// node-major, [i * Dimension + c]. S = sum_i x_i b_i^T.
  const double* IdealGradients(int q) const
  {
    return &IdealGradients_[q * NumberOfNodes_ * Dimension_];
  }

  /// Coordinates of the ideal element's nodes (unit measure), node-major, VTK order.
  const double* IdealNodes() const { return IdealNodes_.data(); }
  /// Master (parametric) coordinates of the nodes, node-major, VTK order.
  const double* MasterNodes() const { return MasterNodes_.data(); }

  int NumberOfCornerFrames() const { return static_cast<int>(CornerFrames_.size()); }
  const CornerFrame& GetCornerFrame(int k) const { return CornerFrames_[k]; }

  /// Shape functions and their master gradients at an arbitrary master point (for tests and
  /// for evaluating S at corners of non-simplicial elements). N: NumberOfNodes doubles (may be
  /// null); dN: NumberOfNodes * Dimension doubles, node-major.
  void EvaluateShapeFunctions(const double* xi, double* N, double* dN) const;

  /// Builds a reference element from scratch (Get() caches one per type).
  explicit ReferenceElement(ElementType type);

private:
  ElementType Type_;
  int Dimension_ = 0;
  int NumberOfNodes_ = 0;
  int NumberOfQuadraturePoints_ = 0;
  std::vector<double> QuadraturePoints_;
  std::vector<double> Weights_;
  std::vector<double> MasterGradients_;
  std::vector<double> IdealInverseJacobians_;
  std::vector<double> IdealGradients_;
  std::vector<double> IdealNodes_;
  std::vector<double> MasterNodes_;
  std::vector<CornerFrame> CornerFrames_;
};

} // namespace hcs
