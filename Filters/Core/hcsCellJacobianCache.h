// S at the quadrature points (and node samples, see ReferenceElement::SampleWeight) of every
// Lagrange cell, kept in step with the working coordinates, so that a node visit evaluates its
// cells at the cost of their quadrature points and not of their quadrature points times their
// nodes.
//
// Why: S_q = sum_i x_i b_{q,i}^T costs Q * n outer products per cell evaluation, Q * n = 27 000
// for a hexahedron of order 4 (216 points, 125 nodes), and a node visit evaluates its cells a
// dozen times with only its own node moving. Moving node a by u changes S_q by the rank-one
// matrix u b_{q,a}^T (the closed forms of hcsDistortion.h rest on the same fact), so with S_q of
// the current coordinates stored, a trial position costs Q rank-one updates. The stored S_q
// follow the mesh: before a cell is evaluated, the nodes that moved since its S_q were computed
// (compared with a copy of the coordinates they were computed from) are added as rank-one
// updates, and after as many updates as the cell has nodes S_q are recomputed from scratch, so
// rounding cannot accumulate.
//
// Thread safety: a const method writes the entries of the cell it evaluates. The smoother's
// colouring keeps two concurrent visits out of each other's cells, which is what makes this
// safe; the objective of one cell must not be evaluated by two threads at once.
#pragma once

#include "hcsSmoothingMesh.h"

#include <vector>

namespace hcs
{
class ReferenceElement;
}

namespace hcs
{

class CellJacobianCache
{
public:
  /// dimension: the element coordinate dimension (3, or 2 for planar meshes in their frame).
  CellJacobianCache(const SmoothingMesh& mesh, const SmoothingTopology& topology, int dimension);

  /// True when the mesh has Lagrange cells (of order >= 2).
  bool Empty() const { return Cells_ == 0; }
  /// True when cell c is cached: a Lagrange cell.
  bool Covers(long long c) const { return Slot_[static_cast<std::size_t>(c)] >= 0; }

  /// ElementObjective of cached cell c with its local node a at y (element coordinates) and the
  /// other nodes at `coordinates` (dimension doubles per mesh node); exponent as there.
  double Value(long long c,
    int a,
    const double* y,
    const double* coordinates,
    double delta,
    double exponent = 2.0) const;

  /// ElementObjectiveNodeDerivatives of cached cell c with respect to node a at y.
  double Derivatives(long long c,
    int a,
    const double* y,
    const double* coordinates,
    double delta,
    double* gradient,
    double* hessian,
    double exponent = 2.0) const;

  /// Brings cached cell c's S to `coordinates` now (what every use of the cell does first). The
  /// smoother calls it for the cells of a node as soon as the node moves, so that the updates a
  /// cell receives, and when it is recomputed from scratch, depend on the order of the moves
  /// only, not on when the cell is next evaluated: the same on every piece of a distributed run.
  void Follow(long long c, const double* coordinates) const { Refresh(c, coordinates); }

  /// For a node stencil (hcsNodeStencil.h): brings cell c's S to `coordinates` and returns
  /// them, row-major Dimension x Dimension per point, the quadrature points first and then the
  /// node samples (Points(c) in all).
  const double* CurrentJacobians(long long c, const double* coordinates) const;
  int Points(long long c) const;
  /// b_{q,a} of local node a at every point (Dimension doubles per point, points as above).
  const double* NodeGradients(long long c, int a) const;
  /// The objective weight of every point (points as above).
  const double* Weights(long long c) const;

private:
  // Brings S_q of cell c (slot s) to `coordinates`; returns the slot's S and node copy.
  void Refresh(long long c, const double* coordinates) const;
  template<int N>
  double ValueImpl(long long c, int a, const double* y, double delta, double exponent) const;
  template<int N>
  double DerivativesImpl(long long c,
    int a,
    const double* y,
    double delta,
    double exponent,
    double* g,
    double* H) const;

  // Per reference element: the gradients node-major, [a][point][d] over the quadrature points
  // and then the node samples, and the weights of those points. A visit of node a streams
  // through its row instead of striding through IdealGradients(q).
  struct Tables
  {
    int Points = 0;
    std::vector<double> Gradients;
    std::vector<double> Weights;
  };
  static Tables MakeTables(const ReferenceElement& ref);
  const Tables& CellTables(long long c) const;

  const SmoothingMesh* Mesh_;
  const SmoothingTopology* Topology_;
  int Dimension_;
  long long Cells_ = 0;
  std::vector<Tables> Tables_;
  std::vector<int> CellTables_;               ///< per slot: index into Tables_
  std::vector<long long> Slot_;               ///< per cell: its slot, -1 for linear cells
  std::vector<std::size_t> JacobianOffset_;   ///< per slot: start of its S_q (Q * d * d)
  std::vector<std::size_t> CoordinateOffset_; ///< per slot: start of its node copy (n * d)
  mutable std::vector<double> Jacobians_;
  mutable std::vector<double> Coordinates_;
  mutable std::vector<int> Updates_; ///< per slot: rank-one updates since the last recompute
};

} // namespace hcs
