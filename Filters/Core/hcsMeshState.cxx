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
  double MinimumQuality = std::numeric_limits<double>::infinity();
  ExactSum SumQuality;
  double MinimumRelativeDeterminant = std::numeric_limits<double>::infinity();
  long long Inverted = 0;
  long long Cells = 0;
};

// One cell's share of the mesh state.
struct CellTerms
{
  bool Valid = false;
  double Quality = 0.0;
  /// Its minimum determinant over its reference measure, at most 0 when not proved valid.
  double RelativeDeterminant = 0.0;
  double Objective = 0.0;
};

CellTerms EvaluateCell(const SmoothingTopology& topology,
  const LocalObjective& objective,
  bool withObjective,
  long long c)
{
  double X[MaximumElementCoordinates];
  const ReferenceElement& ref = *topology.CellReference[static_cast<std::size_t>(c)];
  objective.GatherCell(c, -1, nullptr, X);
  const ElementQuality quality = EvaluateElementQuality(ref, X);
  CellTerms terms;
  terms.Valid = !quality.Inverted;
  terms.Quality = quality.Quality;
  // A cell not proved valid is folded somewhere (or undecided): its determinant's minimum
  // over the cell is <= 0 even when every sample of the rule is positive (a fold between the
  // samples). Counted at most 0, so that such a cell keeps the automatic delta of a tangled
  // mesh (theory-smoother.md section 4) and its barrier finite.
  const double relative =
    quality.MinimumDeterminant / topology.CellReferenceMeasure[static_cast<std::size_t>(c)];
  terms.RelativeDeterminant = quality.Inverted ? std::min(relative, 0.0) : relative;
  if (withObjective)
  {
    terms.Objective = ElementObjective(ref, X, objective.CellDelta(c), objective.Exponent());
  }
  return terms;
}

void Accumulate(const CellTerms& terms, bool withObjective, Partial& p)
{
  ++p.Cells;
  p.MinimumRelativeDeterminant = std::min(p.MinimumRelativeDeterminant, terms.RelativeDeterminant);
  p.MinimumQuality = std::min(p.MinimumQuality, terms.Quality);
  p.SumQuality.Add(terms.Quality);
  p.Inverted += terms.Valid ? 0 : 1;
  if (withObjective)
  {
    p.Objective += terms.Objective;
  }
}

// Cells [first, end): evaluated, or, when `cache` is given and holds a cell's terms, read from
// it (its validity and quality from `cells`).
void EvaluateBlock(const SmoothingTopology& topology,
  const LocalObjective& objective,
  bool withObjective,
  const MeshPiece* piece,
  long long first,
  long long end,
  Partial& p,
  CellStates* cells,
  unsigned char* stale,
  double* cachedObjective,
  double* cachedRelative)
{
  for (long long c = first; c < end; ++c)
  {
    const auto i = static_cast<std::size_t>(c);
    CellTerms terms;
    if (stale == nullptr || stale[i] != 0)
    {
      terms = EvaluateCell(topology, objective, withObjective, c);
      if (cells != nullptr)
      {
        // Every cell the piece holds: the step guard of an owned node reads its ghost cells too.
        cells->Valid[i] = terms.Valid ? 1 : 0;
        cells->Quality[i] = terms.Quality;
      }
      if (stale != nullptr)
      {
        stale[i] = 0;
        cachedObjective[i] = terms.Objective;
        cachedRelative[i] = terms.RelativeDeterminant;
      }
    }
    else
    {
      terms.Valid = cells->Valid[i] != 0;
      terms.Quality = cells->Quality[i];
      terms.Objective = cachedObjective[i];
      terms.RelativeDeterminant = cachedRelative[i];
    }
    if (!piece || piece->OwnsCell(c))
    {
      Accumulate(terms, withObjective, p); // a cell the piece does not own: its owner counts it
    }
  }
}

// Merges the pieces' partial states into the whole mesh's (identity in a serial run).
void MergePieces(const PieceCollectives& collectives, Partial& total)
{
  collectives.Sum(total.Objective);
  collectives.Sum(total.SumQuality);
  std::int64_t counts[2] = { total.Inverted, total.Cells };
  collectives.SumIntegers(counts, 2);
  total.Inverted = counts[0];
  total.Cells = counts[1];
  double minima[2] = { total.MinimumQuality, total.MinimumRelativeDeterminant };
  collectives.Minimum(minima, 2);
  total.MinimumQuality = minima[0];
  total.MinimumRelativeDeterminant = minima[1];
}

// Every cell in blocks of BlockSize (the same blocks for any thread count), the blocks' sums
// merged exactly in block order, then over the pieces.
MeshState Evaluate(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const LocalObjective& objective,
  bool withObjective,
  ThreadArena& arena,
  CellStates* cells,
  const PieceCollectives& collectives,
  unsigned char* stale,
  double* cachedObjective,
  double* cachedRelative)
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
          cells,
          stale,
          cachedObjective,
          cachedRelative);
      }
    });
  Partial total;
  for (const Partial& p : partials)
  {
    total.Objective.Add(p.Objective);
    total.MinimumQuality = std::min(total.MinimumQuality, p.MinimumQuality);
    total.SumQuality.Add(p.SumQuality);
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
    state.MinimumRelativeDeterminant = total.MinimumRelativeDeterminant;
    state.MinimumQuality = total.MinimumQuality;
    state.MeanQuality = total.SumQuality.Value() / static_cast<double>(total.Cells);
  }
  return state;
}

} // namespace

MeshState EvaluateMeshState(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const LocalObjective& objective,
  bool withObjective,
  ThreadArena& arena,
  CellStates* cells,
  const PieceCollectives& collectives)
{
  return Evaluate(
    mesh, topology, objective, withObjective, arena, cells, collectives, nullptr, nullptr, nullptr);
}

MeshState EvaluateMeshState(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const LocalObjective& objective,
  ThreadArena& arena,
  CellStates& cells,
  MeshStateCache& cache,
  const PieceCollectives& collectives)
{
  // A cell whose states were never written is stale (the cache starts so), hence `cells` is
  // complete where it is read.
  return Evaluate(mesh,
    topology,
    objective,
    true,
    arena,
    &cells,
    collectives,
    cache.Stale_.data(),
    cache.Objective_.data(),
    cache.RelativeDeterminant_.data());
}

} // namespace hcs
