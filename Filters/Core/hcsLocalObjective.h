// The local objective f_v of Eq. (7): the sum of the element objectives of the cells around one
// node, as a function of that node's position only (all other nodes held where they are).
//
// The node solvers minimise f_v composed with a parameterization (identity for interior
// nodes, a curve for edge nodes, a surface for face nodes). To keep the chain rule in one place,
// f_v is always exposed as a function of the node's xyz position with its xyz gradient and
// Hessian, whatever the mesh dimension:
// - volume meshes evaluate elements directly in xyz;
// - planar 2D meshes evaluate elements in the in-plane coordinates y = P^T (x - o) of one
//   orthonormal PlanarFrame of the mesh (P = [U V], 3x2); then grad_x f = P grad_y f and H_x = P
//   H_y P^T, so a curve or surface chain rule applied to the xyz derivatives equals the same chain
//   rule applied to the projected derivatives (P^T gamma', P^T phi_u, ...).
#pragma once

#include "hcsPlanarFrame.h"
#include "hcsSmoothingMesh.h"

#include <memory>

namespace hcs
{

class CellCertificateCache;
class CellJacobianCache;

/// Evaluates f_v and its derivatives for any node of a mesh. Holds pointers only: the working
/// coordinates are owned by the caller and may change between calls (Gauss-Seidel). Lagrange
/// cells are evaluated from their S at the quadrature points, stored and brought up to date
/// with the working coordinates at each call (hcsCellJacobianCache.h): calls that run
/// concurrently must not share a Lagrange cell, as the smoother's colouring guarantees.
class LocalObjective
{
public:
  /// coordinates: mesh.Dimension doubles per node, the element coordinates (xyz for volume
  /// meshes, in-plane coordinates of `plane` for 2D meshes). `plane` is used only when
  /// mesh.Dimension == 2. All referenced objects must outlive this object.
  LocalObjective(const SmoothingMesh& mesh,
    const SmoothingTopology& topology,
    const double* coordinates,
    const PlanarFrame* plane);

  /// One delta for every cell (units of det S); forgets per-cell deltas.
  void SetDelta(double delta)
  {
    Delta_ = delta;
    CellDeltas_ = nullptr;
  }
  /// One delta per cell (NumberOfCells() doubles, owned by the caller, may change between
  /// sweeps): the scale-free regularization measures each cell against its own size.
  void SetCellDeltas(const double* deltas) { CellDeltas_ = deltas; }
  /// The delta of the one-delta mode (meaningless with per-cell deltas).
  double Delta() const { return Delta_; }
  /// The delta cell `cell` is evaluated with.
  double CellDelta(long long cell) const
  {
    return CellDeltas_ != nullptr ? CellDeltas_[static_cast<std::size_t>(cell)] : Delta_;
  }
  /// The reference element (its quadrature rule) each cell's objective is evaluated with:
  /// NumberOfCells() pointers owned by the caller, or null for the topology's CellReference.
  /// The smoother gives cells not proved valid the certificate's rule (hcsCertificateRule.h).
  void SetCellRules(const ReferenceElement* const* rules) { CellRules_ = rules; }
  /// The reference element of cell `cell`'s objective.
  const ReferenceElement& CellRule(long long cell) const
  {
    const auto c = static_cast<std::size_t>(cell);
    return CellRules_ != nullptr ? *CellRules_[c] : *Topology_->CellReference[c];
  }
  /// The scale of the untangling penalty of each cell (hcsDeterminantPenalty.h): NumberOfCells()
  /// doubles owned by the caller, 0 for a cell without it; null: no cell has it. The smoother
  /// gives it to the Lagrange cells the certificate does not prove valid.
  void SetCellPenaltyScales(const double* scales) { PenaltyScales_ = scales; }
  /// True when some cell may have a penalty (the scales were set).
  bool HasPenalties() const { return PenaltyScales_ != nullptr; }
  /// The penalty scale of cell `cell` (0: no penalty).
  double CellPenaltyScale(long long cell) const
  {
    return PenaltyScales_ != nullptr ? PenaltyScales_[static_cast<std::size_t>(cell)] : 0.0;
  }
  /// The penalty of cell `cell` with its local node a at y (element coordinates; a < 0: none
  /// replaced), and when gradient is not null its gradient and Hessian in y ADDED to gradient
  /// (Dimension) and hessian (Dimension^2). 0 for a cell without a penalty.
  double CellPenalty(long long cell,
    int a,
    const double* y,
    double* gradient,
    double* hessian) const;
  /// The power p of the element objective (ElementObjective): 2 is the paper's Eq. 5.
  void SetExponent(double exponent) { Exponent_ = exponent; }
  double Exponent() const { return Exponent_; }

  /// f_v with node `node` moved to xyz position x (other nodes at the working coordinates).
  double Value(long long node, const double x[3]) const;

  /// f_v, its xyz gradient (3) and xyz Hessian (3x3 row-major) at position x.
  double Derivatives(long long node,
    const double x[3],
    double gradient[3],
    double hessian[9]) const;

  /// The mesh-dimension coordinates of a position (xyz, or its in-plane projection).
  void ToElementCoordinates(const double x[3], double* y) const;

  /// Sum of the element objectives of all cells at the working coordinates (the global f).
  double GlobalValue() const;

  /// Fills X (node-major element coordinates) for cell `cell`, replacing the node of local index
  /// `a` (if a >= 0) by y. Returns the number of nodes (X must hold Dimension doubles per node:
  /// up to 3 * MaximumElementNodeCount for Lagrange cells).
  int GatherCell(long long cell, int a, const double* y, double* X) const;

  int ElementCoordinateDimension() const { return Dimension_; }

  /// xyz gradient and Hessian from the derivatives in element coordinates (g, H: Dimension and
  /// Dimension^2 doubles): a copy for volume meshes, grad_x = P g and H_x = P H P^T for planar
  /// ones.
  void LiftDerivatives(const double* g,
    const double* H,
    double gradient[3],
    double hessian[9]) const;

  /// The stored Jacobians of the Lagrange cells (null for a linear mesh).
  const CellJacobianCache* JacobianCache() const { return Cache_.get(); }
  /// True when cell `cell`'s objective comes from the stored Jacobians: a Lagrange cell with its
  /// default rule. A cell given a rule of its own (a fold's witness, hcsLagrangeFoldWitness.h)
  /// is evaluated from its nodes with that rule.
  bool UsesStoredJacobians(long long cell) const;
  /// The stored Jacobians at the validity certificate's points (hcsCellCertificateCache.h),
  /// for the step guard; null for a linear mesh.
  const CellCertificateCache* CertificateCache() const { return Certificates_.get(); }

  const SmoothingMesh& Mesh() const { return *Mesh_; }
  const SmoothingTopology& Topology() const { return *Topology_; }
  /// The working coordinates, ElementCoordinateDimension() doubles per node.
  const double* Coordinates() const { return Coordinates_; }

private:
  // The penalties of the cells around `node` at y (gradient and Hessian added when g != null).
  double NodePenalty(long long node, const double* y, double* g, double* H) const;

  const SmoothingMesh* Mesh_;
  const SmoothingTopology* Topology_;
  const double* Coordinates_;
  const PlanarFrame* Plane_;
  int Dimension_;
  double Delta_ = 0.0;
  const double* CellDeltas_ = nullptr;
  const ReferenceElement* const* CellRules_ = nullptr;
  double Exponent_ = 2.0;
  const double* PenaltyScales_ = nullptr;
  /// S at the quadrature points of the Lagrange cells (null for a linear mesh): a visit then
  /// costs the cells' quadrature points, not points times nodes (hcsCellJacobianCache.h).
  std::shared_ptr<const CellJacobianCache> Cache_;
  std::shared_ptr<const CellCertificateCache> Certificates_;
};

} // namespace hcs
