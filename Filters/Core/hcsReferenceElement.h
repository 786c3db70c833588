// Everything the distortion measure needs to know about one element type, precomputed once:
// the master element, the ideal element, and at every quadrature point the gradients of the
// shape functions with respect to IDEAL coordinates together with the normalised weights.
//
// Why ideal-coordinate gradients: the distortion uses S = D(phi_P) * D(phi_I)^-1. With
// D(phi_P) = sum_i x_i (grad_xi N_i)^T, we get S = sum_i x_i b_i^T where
// b_i = D(phi_I)^-T grad_xi N_i is the gradient of N_i with respect to the ideal coordinates.
// Storing b_i per quadrature point makes the hot loop a single small matrix product and keeps
// one code path for every element type and order: a Lagrange element of order p >= 2 only has
// more nodes (hcsLagrangeBasis.h) and more quadrature points (LagrangeQuadrature).
//
// Conventions (documented in Documentation/theory-distortion.md):
// - Node order is VTK's for every type. Master coordinates are VTK's parametric coordinates
//   (unit simplex / unit square / unit cube; VTK's wedge and degenerate-hexahedron pyramid).
// - The ideal element is the regular element of the type (equilateral triangle, square,
//   regular tetrahedron, cube, prism with all nine edges equal, pyramid with all eight edges
//   equal) laid out in VTK's node order, so that an element in VTK's canonical orientation (the
//   one of its parametric coordinates, of Verdict's positive volume and of gmsh's elements) has
//   det S > 0.
// - The ideal element is scaled to UNIT MEASURE (area 1 or volume 1), and the weights are
//   W_q = w_q |det D(phi_I)(xi_q)| normalised so that sum_q W_q = 1 exactly. Hence integrals
//   over the ideal element are plain weighted sums, ||1||_e = 1, and det S at a point equals
//   the ratio (physical measure)/(ideal measure) there, i.e. it has units of length^n.
// - Order p >= 2: the ideal element is the straight-sided ideal of its family (the linear
//   ideal's map evaluated at the Lagrange nodes), so D(phi_I) is the linear ideal's, and S is
//   the curved element's Jacobian per unit ideal length. Such elements have no corner frames
//   (chords between vertices say nothing about a curved element); instead the Jacobian is also
//   sampled at every node (SampleIdealGradients), where the inversion test and the minimum
//   scaled Jacobian (along the linear corner frames' directions) look at it.
#pragma once

#include "hcsElementType.h"

#include <memory>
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

class LagrangeBasis;
struct QuadratureRule;

class ReferenceElement
{
public:
  /// The shared, immutable reference element of a type with its default quadrature rule.
  /// Thread-safe (function-local static initialisation).
  static const ReferenceElement& Get(ElementType type);
  /// The shared reference element of a family and order (order 1: Get(type); order >= 2: the
  /// Lagrange element with LagrangeQuadrature, built on first use). Thread-safe. Throws
  /// std::invalid_argument for an order outside 1..MaximumLagrangeOrder or a high-order
  /// pyramid.
  static const ReferenceElement& Get(ElementType type, int order);

  ElementType Type() const { return Type_; }
  /// Polynomial order: 1 for the linear elements, p for Lagrange elements.
  int Order() const { return Order_; }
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

  /// Points where S is sampled besides the quadrature points, for the inversion test and the
  /// minimum scaled Jacobian: none for linear elements (they use corner frames), every node
  /// for Lagrange elements (sample s is node s).
  int NumberOfSamplePoints() const { return NumberOfSamplePoints_; }
  /// Weight of sample s in the element OBJECTIVE (not in the distortion, quality or measure,
  /// which are the exact integral): NodeObjectiveWeight / nodes for Lagrange elements. Why: the
  /// barrier of the regularised distortion must act wherever the inversion test looks, as the
  /// corner samples of the linear rules do; without it a node can sit at a dip of det S between
  /// the quadrature points, inverted and unseen by the objective (this left one hexahedron of
  /// the tangled toy_block_p4 inverted at an edge node).
  double SampleWeight(int /*s*/) const { return SampleWeight_; }
  /// The total objective weight of the node samples of a Lagrange element, relative to the
  /// unit weight of the quadrature rule.
  static constexpr double NodeObjectiveWeight = 0.1;
  /// Ideal-coordinate gradients at sample s, laid out as IdealGradients(q).
  const double* SampleIdealGradients(int s) const
  {
    return &SampleIdealGradients_[s * NumberOfNodes_ * Dimension_];
  }
  /// D(phi_I) of a Lagrange element (constant: its ideal is straight-sided), Dimension x
  /// Dimension, row-major. Empty for linear elements.
  const double* IdealJacobian() const { return IdealJacobian_.data(); }
  /// The corner frames of the linear element of the family, as directions: for frame k, the
  /// ideal edge matrix E_ideal (columns = ideal edges from the corner to its neighbours,
  /// row-major) and its scaled Jacobian. At a sample point, S E_ideal holds the curved
  /// element's tangent vectors along those edge directions: for a straight-sided element at a
  /// vertex they ARE the linear corner frame's edges, so the minimum scaled Jacobian of a
  /// straight Lagrange element is its linear element's. Lagrange elements only.
  int NumberOfSampleFrames() const { return static_cast<int>(SampleFrameIdealScaled_.size()); }
  const double* SampleFrameEdges(int k) const
  {
    return &SampleFrameEdges_[static_cast<std::size_t>(k * Dimension_ * Dimension_)];
  }
  double SampleFrameIdealScaledJacobian(int k) const
  {
    return SampleFrameIdealScaled_[static_cast<std::size_t>(k)];
  }

  /// Shape functions and their master gradients at an arbitrary master point (for tests and
  /// for evaluating S at corners of non-simplicial elements). N: NumberOfNodes doubles (may be
  /// null); dN: NumberOfNodes * Dimension doubles, node-major.
  void EvaluateShapeFunctions(const double* xi, double* N, double* dN) const;

  /// Builds a reference element from scratch (Get() caches one per type and order).
  explicit ReferenceElement(ElementType type, int order = 1);
  /// The same element with another quadrature rule (master coordinates, weights summing to the
  /// master measure); the rule must integrate the ideal element's |det D(phi_I)| exactly, since
  /// it scales the ideal to unit measure (hcsCertificateRule.h builds one).
  ReferenceElement(ElementType type, int order, const QuadratureRule& rule);
  ~ReferenceElement();
  ReferenceElement(ReferenceElement&&) noexcept;
  ReferenceElement(const ReferenceElement&) = delete;
  ReferenceElement& operator=(const ReferenceElement&) = delete;

private:
  void BuildSamples();

  ElementType Type_;
  int Order_ = 1;
  std::unique_ptr<LagrangeBasis> Basis_; ///< order >= 2 only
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
  int NumberOfSamplePoints_ = 0;
  double SampleWeight_ = 0.0;
  std::vector<double> SampleIdealGradients_;
  std::vector<double> IdealJacobian_;
  std::vector<double> SampleFrameEdges_;
  std::vector<double> SampleFrameIdealScaled_;
};

} // namespace hcs
