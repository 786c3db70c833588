#include "hcsMeshState.h"

#include "hcsDistortion.h"
#include "hcsReferenceElement.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace hcs
{

namespace
{

// Largest element: a Lagrange hexahedron of the highest order, 3 coordinates per node.
constexpr int MaximumElementCoordinates = 3 * MaximumElementNodeCount;
// Cells per block of the parallel evaluation: fixed, so the sums do not depend on the threads.
constexpr long long BlockSize = 1024;

// The sums and extrema of one block of cells.
struct Partial
{
  ExactSum Objective;
  double MinimumDeterminant = std::numeric_limits<double>::infinity();
  double MinimumQuality = std::numeric_limits<double>::infinity();
  ExactSum SumQuality;
  ExactSum SumMeasure;
  double MinimumRelativeDeterminant = std::numeric_limits<double>::infinity();
  long long Inverted = 0;
  long long Cells = 0;
};

void EvaluateBlock(const SmoothingTopology& topology,
  const LocalObjective& objective,
  bool withObjective,
  const MeshPiece* piece,
  long long first,
  long long end,
  Partial& p,
  CellStates* cells)
{
  double X[MaximumElementCoordinates];
  for (long long c = first; c < end; ++c)
  {
    const ReferenceElement& ref = *topology.CellReference[static_cast<std::size_t>(c)];
    objective.GatherCell(c, -1, nullptr, X);
    const ElementQuality quality = EvaluateElementQuality(ref, X);
    const double reference = topology.CellReferenceMeasure[static_cast<std::size_t>(c)];
    if (cells != nullptr)
    {
      // Every cell the piece holds: the step guard of an owned node reads its ghost cells too.
      const auto i = static_cast<std::size_t>(c);
      cells->Valid[i] = quality.Inverted ? 0 : 1;
      cells->Quality[i] = quality.Quality;
    }
    if (piece && !piece->OwnsCell(c))
    {
      continue; // its owner counts it
    }
    ++p.Cells;
    // A cell not proved valid is folded somewhere (or undecided): its determinant's minimum
    // over the cell is <= 0 even when every sample of the rule is positive (a fold between the
    // samples). Counted at most 0, so that such a cell keeps the automatic delta of a tangled
    // mesh (theory-smoother.md section 4) and its barrier finite.
    const double relative = quality.MinimumDeterminant / reference;
    p.MinimumRelativeDeterminant =
      std::min(p.MinimumRelativeDeterminant, quality.Inverted ? std::min(relative, 0.0) : relative);
    p.MinimumDeterminant = std::min(p.MinimumDeterminant, quality.MinimumDeterminant);
    p.MinimumQuality = std::min(p.MinimumQuality, quality.Quality);
    p.SumQuality.Add(quality.Quality);
    p.Inverted += quality.Inverted ? 1 : 0;
    p.SumMeasure.Add(std::abs(ElementMeasure(ref, X)));
    if (withObjective)
    {
      p.Objective += ElementObjective(ref, X, objective.CellDelta(c), objective.Exponent());
    }
  }
}

} // namespace

// Merges the pieces' partial states into the whole mesh's (identity in a serial run).
void MergePieces(const PieceCollectives& collectives, Partial& total)
{
  collectives.Sum(total.Objective);
  collectives.Sum(total.SumQuality);
  collectives.Sum(total.SumMeasure);
  std::int64_t counts[2] = { total.Inverted, total.Cells };
  collectives.SumIntegers(counts, 2);
  total.Inverted = counts[0];
  total.Cells = counts[1];
  double minima[3] = {
    total.MinimumDeterminant, total.MinimumQuality, total.MinimumRelativeDeterminant
  };
  collectives.Minimum(minima, 3);
  total.MinimumDeterminant = minima[0];
  total.MinimumQuality = minima[1];
  total.MinimumRelativeDeterminant = minima[2];
}

MeshState EvaluateMeshState(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const LocalObjective& objective,
  bool withObjective,
  ThreadArena& arena,
  CellStates* cells,
  const PieceCollectives& collectives)
{
  if (cells != nullptr)
  {
    const auto n = static_cast<std::size_t>(mesh.NumberOfCells());
    cells->Valid.resize(n);
    cells->Quality.resize(n);
  }
  const long long count = mesh.NumberOfCells();
  const long long blocks = (count + BlockSize - 1) / BlockSize;
  std::vector<Partial> partials(static_cast<std::size_t>(blocks));
  arena.ParallelFor(blocks,
    1,
    [&](std::ptrdiff_t first, std::ptrdiff_t last, int /*thread*/)
    {
      for (std::ptrdiff_t b = first; b < last; ++b)
      {
        EvaluateBlock(topology,
          objective,
          withObjective,
          collectives.Piece(),
          b * BlockSize,
          std::min(count, (b + 1) * BlockSize),
          partials[static_cast<std::size_t>(b)],
          cells);
      }
    });
  Partial total;
  for (const Partial& p : partials)
  {
    total.Objective.Add(p.Objective);
    total.MinimumDeterminant = std::min(total.MinimumDeterminant, p.MinimumDeterminant);
    total.MinimumQuality = std::min(total.MinimumQuality, p.MinimumQuality);
    total.SumQuality.Add(p.SumQuality);
    total.SumMeasure.Add(p.SumMeasure);
    total.MinimumRelativeDeterminant =
      std::min(total.MinimumRelativeDeterminant, p.MinimumRelativeDeterminant);
    total.Inverted += p.Inverted;
    total.Cells += p.Cells;
  }
  MergePieces(collectives, total);
  MeshState state;
  state.Objective = total.Objective.Value();
  state.Inverted = total.Inverted;
  if (total.Cells > 0)
  {
    const auto cellCount = static_cast<double>(total.Cells);
    state.MinimumDeterminant = total.MinimumDeterminant;
    state.MinimumRelativeDeterminant = total.MinimumRelativeDeterminant;
    state.MinimumQuality = total.MinimumQuality;
    state.MeanQuality = total.SumQuality.Value() / cellCount;
    const double mean = total.SumMeasure.Value() / cellCount;
    state.ReferenceDeterminant = mean > 0.0 ? mean : 1.0;
  }
  return state;
}

} // namespace hcs
