// The state of a whole mesh at the smoother's working coordinates, in one pass over the cells:
// the global objective, the inputs of the automatic delta (the smallest determinant relative to
// each cell's own size), the proved validity and quality of every cell (the step guard's
// starting point), and the statistics of the sweep history.
#pragma once

#include "hcsLocalObjective.h"
#include "hcsMeshPiece.h"
#include "hcsParallel.h"
#include "hcsSmoothingMesh.h"

#include <algorithm>
#include <vector>

namespace hcs
{

struct MeshState
{
  double Objective = 0.0; ///< sum of the element objectives (with the objective's deltas)
  /// Smallest ElementMinimumDeterminant / SmoothingTopology::CellReferenceMeasure, a cell not
  /// proved valid counting at most 0: the scale-free "how tangled".
  double MinimumRelativeDeterminant = 0.0;
  double MinimumQuality = 0.0; ///< cells not proved valid count as quality 0
  double MeanQuality = 0.0;
  long long Inverted = 0; ///< cells not proved valid (hcsJacobianValidity.h)
};

/// Per cell, at the working coordinates: proved validity and quality. The smoother keeps them
/// between visits (hcsStepGuard.h); a visit reads and writes only the entries of its node's
/// cells, so visits of nodes that share no cell may run concurrently.
struct CellStates
{
  std::vector<unsigned char> Valid; ///< 1 when proved valid (hcsJacobianValidity.h)
  std::vector<double> Quality;      ///< 1 / eta_e, 0 when not proved valid
};

/// Every cell's terms of the last evaluation with the objective (its objective and relative
/// determinant; its validity and quality are in CellStates), so that the next evaluates again
/// only the cells that changed since: after an active-set sweep, the cells around the nodes that
/// moved. The caller says what changed: a cell's nodes (MarkCellsOf, after every move of a node,
/// including a ghost copy's), or the objective of every cell (Invalidate: new deltas, nodes moved
/// by something else than a visit). Visits of nodes that share no cell may mark concurrently.
class MeshStateCache
{
public:
  explicit MeshStateCache(long long cells)
    : Stale_(static_cast<std::size_t>(cells), 1)
    , Objective_(static_cast<std::size_t>(cells))
    , RelativeDeterminant_(static_cast<std::size_t>(cells))
  {
  }
  void Invalidate() { std::fill(Stale_.begin(), Stale_.end(), 1); }
  void MarkCellsOf(const SmoothingTopology& topology, long long node)
  {
    const auto i = static_cast<std::size_t>(node);
    for (long long k = topology.NodeCellOffsets[i]; k < topology.NodeCellOffsets[i + 1]; ++k)
    {
      Stale_[static_cast<std::size_t>(topology.NodeCells[static_cast<std::size_t>(k)])] = 1;
    }
  }

private:
  friend MeshState EvaluateMeshState(const SmoothingMesh&,
    const SmoothingTopology&,
    const LocalObjective&,
    ThreadArena&,
    CellStates&,
    MeshStateCache&,
    const PieceCollectives&);
  std::vector<unsigned char> Stale_;
  std::vector<double> Objective_;
  std::vector<double> RelativeDeterminant_;
};

/// Evaluates every cell at the objective's working coordinates. The objective sum is computed
/// only when `withObjective` is set; `cells` (optional) receives the per-cell states (of every
/// cell the piece holds). The sums are exact (hcsExactSum.h), rounded once, so the result is
/// bit-identical for any number of threads of `arena` and, for a piece of a distributed mesh,
/// for any partition: a piece sums the cells it owns and the state is that of the whole mesh, on
/// every piece (collective).
MeshState EvaluateMeshState(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const LocalObjective& objective,
  bool withObjective,
  ThreadArena& arena,
  CellStates* cells = nullptr,
  const PieceCollectives& collectives = PieceCollectives(nullptr));

/// The same with the objective, evaluating only the cells `cache` holds stale (and keeping their
/// new terms); the others' terms come from the cache and `cells`. Bit-identical to the above:
/// the same terms, summed exactly.
MeshState EvaluateMeshState(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const LocalObjective& objective,
  ThreadArena& arena,
  CellStates& cells,
  MeshStateCache& cache,
  const PieceCollectives& collectives = PieceCollectives(nullptr));

} // namespace hcs
