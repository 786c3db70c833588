// The Jacobians of every Lagrange cell at the lattice points of its validity certificate
// (hcsJacobianValidity.h), kept in step with the working coordinates, so that the step guard
// certifies a trial position of one node at the cost of its lattice points, not of its lattice
// points times its nodes.
//
// Why: the guard (hcsStepGuard.h) certifies the cells around a node on every trial the line
// search would accept. For a hexahedron of order 4 the certificate samples det J at 12^3 = 1728
// points, each J a sum over the 125 nodes: 2 million multiply-adds per cell and trial, most of
// the run time of an order-4 smoothing. Moving node a by u changes J at lattice point k by the
// rank-one matrix u g_{k,a}^T (g: master shape-function gradients), so with J_k of the current
// coordinates stored, a trial costs one 3x3 update and determinant per point. The stored J_k
// follow the mesh as the objective's S do (hcsCellJacobianCache.h): before a cell is used, the
// nodes that moved since its J_k were computed (compared with a copy of the coordinates) are
// added as rank-one updates, and after as many updates as the cell has nodes J_k are computed
// again from scratch, so rounding cannot pile up.
//
// Memory: 9 doubles per lattice point (124 KiB for an order-4 hexahedron). The cells beyond
// a budget (MaximumBytes) are not stored; the guard certifies them from their coordinates.
//
// Thread safety: a const method writes the entries of the cell it reads. The smoother's
// colouring keeps two concurrent visits out of each other's cells.
#pragma once

#include "hcsJacobianValidity.h"
#include "hcsSmoothingMesh.h"

#include <cstddef>
#include <vector>

namespace hcs
{

class CellJacobianCache;

class CellCertificateCache
{
public:
  /// Budget of the stored Jacobians; cells beyond it are not covered.
  static constexpr std::size_t MaximumBytes = std::size_t(1) << 30;

  /// dimension: the element coordinate dimension (3, or 2 for planar meshes in their frame).
  CellCertificateCache(const SmoothingMesh& mesh, const SmoothingTopology& topology, int dimension);

  /// True when no cell is stored (a linear mesh).
  bool Empty() const { return Cells_ == 0; }
  /// True when cell c is stored: a Lagrange cell within the budget.
  bool Covers(long long c) const { return Slot_[static_cast<std::size_t>(c)] >= 0; }

  /// det J (sign-corrected, as JacobianValidity::Samples) at the lattice points of covered cell
  /// c with its local node a at y (element coordinates; a < 0: no node replaced) and the other
  /// nodes at `coordinates` (dimension doubles per mesh node).
  void Samples(long long c,
    int a,
    const double* y,
    const double* coordinates,
    double* samples) const;

  /// Samples() with node a (>= 0) at y, and the gradient of each sample with respect to y
  /// (dimension doubles per point): det J_k is affine in y, gradient = orientation cof(J_k)
  /// g_{k,a} (the rank-one change of moving node a). For the untangling penalty
  /// (hcsDeterminantPenalty.h).
  void SamplesAndNodeGradients(long long c,
    int a,
    const double* y,
    const double* coordinates,
    double* samples,
    double* gradients) const;

  /// Brings covered cell c's J_k to `coordinates` now (as CellJacobianCache::Follow, and why).
  void Follow(long long c, const double* coordinates) const { Refresh(c, coordinates); }

  /// The certificate of covered cell c with node a at y (as Samples).
  JacobianCertificate Certify(long long c,
    int a,
    const double* y,
    const double* coordinates,
    const ValidityOptions& options) const;

private:
  // Brings J_k of cell c (slot s) to `coordinates`.
  void Refresh(long long c, const double* coordinates) const;

  // Per certificate (family and order): the gradients node-major, [a][k][d].
  struct Tables
  {
    const JacobianValidity* Validity = nullptr;
    std::vector<double> Gradients;
  };
  const Tables& CellTables(long long c) const;

  const SmoothingMesh* Mesh_;
  int Dimension_;
  long long Cells_ = 0;
  std::vector<Tables> Tables_;
  std::vector<int> CellTables_;               ///< per slot: index into Tables_
  std::vector<long long> Slot_;               ///< per cell: its slot, -1 when not stored
  std::vector<std::size_t> JacobianOffset_;   ///< per slot: start of its J_k (K * d * d)
  std::vector<std::size_t> CoordinateOffset_; ///< per slot: start of its node copy (n * d)
  mutable std::vector<double> Jacobians_;
  mutable std::vector<double> Coordinates_;
  mutable std::vector<int> Updates_; ///< per slot: rank-one updates since the last recompute
};

/// The proof the step guard asks for a Lagrange cell: its verdict and, when proved valid, its
/// quality 1 / eta_e (ProvedQuality() of hcsDistortion.h; 0 otherwise).
struct CellProof
{
  double Quality = 0.0;
  JacobianVerdict Verdict = JacobianVerdict::Undecided;
};

/// ProvedQuality() of cell c (covered by both caches, reference element `ref`) with its local
/// node a (mesh node `node`) at y and the other nodes at `coordinates`, from the stored S
/// (quadrature points and nodes) and the stored J (certificate lattice) plus the rank-one
/// change of node a: the same tests (det S > 0 at the quadrature points and nodes, then the
/// certificate with `options`).
CellProof ProveCachedCell(const CellJacobianCache& jacobians,
  const CellCertificateCache& certificates,
  const ReferenceElement& ref,
  long long c,
  int a,
  long long node,
  const double* y,
  const double* coordinates,
  const ValidityOptions& options);

} // namespace hcs
