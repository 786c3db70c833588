#include "hcsGlobalColouring.h"

#include "hcsNodeColouring.h"

#include <algorithm>

namespace hcs
{

namespace
{

// Node states of the distributed colouring besides a colour (>= 0).
constexpr int NotInStage = -1;
constexpr int Waiting = -2;

// The smallest colour none of the coloured neighbours of node n has, or -1 when a neighbour of
// higher priority is still waiting (n must wait for it).
int FreeColour(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  long long n,
  const std::vector<int>& state,
  const std::vector<std::uint64_t>& priority,
  std::vector<long long>& usedBy)
{
  const auto i = static_cast<std::size_t>(n);
  for (long long k = topology.NodeCellOffsets[i]; k < topology.NodeCellOffsets[i + 1]; ++k)
  {
    const auto cell = static_cast<std::size_t>(topology.NodeCells[static_cast<std::size_t>(k)]);
    for (long long a = mesh.CellOffsets[cell]; a < mesh.CellOffsets[cell + 1]; ++a)
    {
      const auto m = static_cast<std::size_t>(mesh.CellConnectivity[static_cast<std::size_t>(a)]);
      const int c = state[m];
      if (c == Waiting && m != i && priority[m] > priority[i])
      {
        return -1;
      }
      if (c >= 0)
      {
        if (static_cast<std::size_t>(c) >= usedBy.size())
        {
          usedBy.resize(static_cast<std::size_t>(c) + 1, -1);
        }
        usedBy[static_cast<std::size_t>(c)] = n;
      }
    }
  }
  std::size_t c = 0;
  while (c < usedBy.size() && usedBy[c] == n)
  {
    ++c;
  }
  return static_cast<int>(c);
}

// Jones-Plassmann rounds: colour every owned node whose higher-priority neighbours are all
// coloured, in decreasing priority, then refresh the copies' states; until no piece waits.
// Returns the number of rounds, or -1 when a round coloured nothing anywhere: with consistent
// global ids the node of highest priority still waiting is always ready, so that only happens
// when the pieces disagree on the ids (rather than waiting forever).
int ColourInRounds(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  std::vector<long long> waiting,
  const std::vector<std::uint64_t>& priority,
  const PieceCollectives& collectives,
  std::vector<int>& state)
{
  std::vector<long long> usedBy;
  std::vector<long long> still;
  int rounds = 0;
  collectives.CopyToGhosts(state);
  long long before = -1;
  for (long long left = collectives.Sum(static_cast<long long>(waiting.size())); left > 0;
       left = collectives.Sum(static_cast<long long>(waiting.size())))
  {
    if (left == before)
    {
      return -1;
    }
    before = left;
    still.clear();
    for (const long long n : waiting)
    {
      const int c = FreeColour(mesh, topology, n, state, priority, usedBy);
      if (c < 0)
      {
        still.push_back(n);
      }
      else
      {
        state[static_cast<std::size_t>(n)] = c;
      }
    }
    waiting.swap(still);
    collectives.CopyToGhosts(state);
    ++rounds;
  }
  return rounds;
}

} // namespace

std::uint64_t ColouringPriority(long long id)
{
  // The finalizer of SplitMix64: odd multiplications and xor-shifts, each invertible.
  std::uint64_t z = static_cast<std::uint64_t>(id) + 0x9E3779B97F4A7C15ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

StageColouring ColourStage(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const std::vector<long long>& nodes,
  const PieceCollectives& collectives,
  std::vector<int>& nodeColour,
  const std::vector<long long>* nodeIds)
{
  const MeshPiece* piece = collectives.Piece();
  const auto count = static_cast<std::size_t>(mesh.NumberOfNodes());
  std::vector<std::uint64_t> priority(count);
  for (std::size_t n = 0; n < count; ++n)
  {
    const long long id = nodeIds ? (*nodeIds)[n]
                         : piece ? piece->NodeGlobalIds[n]
                                 : static_cast<long long>(n);
    priority[n] = ColouringPriority(id);
  }
  std::vector<long long> order = nodes;
  std::sort(order.begin(),
    order.end(),
    [&priority](long long a, long long b)
    { return priority[static_cast<std::size_t>(a)] > priority[static_cast<std::size_t>(b)]; });

  StageColouring result;
  if (!piece)
  {
    result.Colours = ColourIndependentNodes(mesh, topology, order);
  }
  else
  {
    std::vector<int> state(count, NotInStage);
    for (const long long n : order)
    {
      state[static_cast<std::size_t>(n)] = Waiting;
    }
    result.Rounds = ColourInRounds(mesh, topology, order, priority, collectives, state);
    int colours = 0;
    for (int& c : state)
    {
      c = result.Rounds < 0 ? NotInStage : c; // stalled: no colours at all
    }
    for (std::size_t n = 0; n < count; ++n)
    {
      colours = std::max(colours, state[n] + 1);
      if (state[n] >= 0)
      {
        nodeColour[n] = state[n];
      }
    }
    result.Colours.resize(static_cast<std::size_t>(collectives.Maximum(colours)));
    for (const long long n : order)
    {
      const int c = state[static_cast<std::size_t>(n)];
      if (c >= 0)
      {
        result.Colours[static_cast<std::size_t>(c)].push_back(n);
      }
    }
  }
  std::vector<std::int64_t> sizes;
  for (std::size_t c = 0; c < result.Colours.size(); ++c)
  {
    std::sort(result.Colours[c].begin(), result.Colours[c].end());
    sizes.push_back(static_cast<std::int64_t>(result.Colours[c].size()));
    for (const long long n : result.Colours[c])
    {
      nodeColour[static_cast<std::size_t>(n)] = static_cast<int>(c);
    }
  }
  collectives.SumIntegers(sizes.data(), static_cast<int>(sizes.size()));
  result.GlobalSizes.assign(sizes.begin(), sizes.end());
  return result;
}

} // namespace hcs
