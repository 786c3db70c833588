// The state of a whole mesh at the smoother's working coordinates, in one pass over the cells:
// the global objective, the inputs of the automatic delta (the smallest determinant relative to
// each cell's own size), the proved validity and quality of every cell (the step guard's
// starting point), and the statistics of the sweep history.
#pragma once

#include "hcsLocalObjective.h"
#include "hcsMeshPiece.h"
#include "hcsParallel.h"
#include "hcsSmoothingMesh.h"

#include <vector>

namespace hcs
{

struct MeshState
{
  double Objective = 0.0;          ///< sum of the element objectives (with the objective's deltas)
  double MinimumDeterminant = 0.0; ///< smallest ElementMinimumDeterminant
  /// Smallest ElementMinimumDeterminant / SmoothingTopology::CellReferenceMeasure, a cell not
  /// proved valid counting at most 0: the scale-free "how tangled".
  double MinimumRelativeDeterminant = 0.0;
  double ReferenceDeterminant = 1.0; ///< mean |ElementMeasure| of the cells (1 if not positive)
  double MinimumQuality = 0.0;       ///< cells not proved valid count as quality 0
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

} // namespace hcs
