// The state of a whole mesh at the smoother's working coordinates, in one pass over the cells:
// the global objective, the smallest determinant and the typical cell measure (the inputs of
// the automatic delta), and the quality statistics of the sweep history.
#pragma once

#include "hcsLocalObjective.h"
#include "hcsParallel.h"
#include "hcsSmoothingMesh.h"

namespace hcs
{

struct MeshState
{
  double Objective = 0.0;            ///< sum of the element objectives (with the objective's delta)
  double MinimumDeterminant = 0.0;   ///< smallest ElementMinimumDeterminant
  double ReferenceDeterminant = 1.0; ///< mean |ElementMeasure| of the cells (1 if not positive)
  double MinimumQuality = 0.0;       ///< inverted cells count as quality 0
  double MeanQuality = 0.0;
  long long Inverted = 0;
};

/// Evaluates every cell at the objective's working coordinates. The objective sum is computed
/// only when `withObjective` is set. Cells are summed in fixed blocks, in block order, so the
/// result is bit-identical for any number of threads of `arena`.
MeshState EvaluateMeshState(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const LocalObjective& objective,
  bool withObjective,
  ThreadArena& arena);

} // namespace hcs
