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

// Visits the distinct nodes sharing a cell with a node (itself excluded).
class Neighbours
{
public:
  Neighbours(const SmoothingMesh& mesh, const SmoothingTopology& topology)
    : Mesh_(mesh)
    , Topology_(topology)
    , Stamp_(static_cast<std::size_t>(mesh.NumberOfNodes()), -1)
  {
  }

  template<class Visit>
  void ForEach(long long n, Visit visit)
  {
    ++Pass_;
    const auto i = static_cast<std::size_t>(n);
    for (long long k = Topology_.NodeCellOffsets[i]; k < Topology_.NodeCellOffsets[i + 1]; ++k)
    {
      const auto cell = static_cast<std::size_t>(Topology_.NodeCells[static_cast<std::size_t>(k)]);
      for (long long a = Mesh_.CellOffsets[cell]; a < Mesh_.CellOffsets[cell + 1]; ++a)
      {
        const long long m = Mesh_.CellConnectivity[static_cast<std::size_t>(a)];
        if (m != n && Stamp_[static_cast<std::size_t>(m)] != Pass_)
        {
          Stamp_[static_cast<std::size_t>(m)] = Pass_;
          visit(m);
        }
      }
    }
  }

private:
  const SmoothingMesh& Mesh_;
  const SmoothingTopology& Topology_;
  std::vector<long long> Stamp_;
  long long Pass_ = 0;
};

// Jones-Plassmann rounds. A waiting owned node is ready when none of its neighbours earlier in
// the order waits; each round colours the ready nodes (and those they release), then refreshes
// the copies' states, whose new colours release more. With every neighbour earlier in the order
// coloured first, a node takes the smallest colour they leave free: the sequential greedy
// colour. Returns the rounds, or -1 when a round coloured nothing anywhere: with consistent
// global ids the earliest waiting node is always ready, so that only happens when the pieces
// disagree on the ids (rather than waiting forever).
int ColourInRounds(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const std::vector<long long>& owned,
  const std::vector<ColouringRank>& rank,
  const PieceCollectives& collectives,
  std::vector<int>& state)
{
  collectives.CopyToGhosts(state);
  const auto count = static_cast<std::size_t>(mesh.NumberOfNodes());
  Neighbours neighbours(mesh, topology);
  std::vector<int> earlier(count, 0); // neighbours earlier in the order still waiting
  std::vector<long long> ready;
  for (const long long n : owned)
  {
    neighbours.ForEach(n,
      [&](long long m)
      {
        const auto j = static_cast<std::size_t>(m);
        earlier[static_cast<std::size_t>(n)] +=
          state[j] == Waiting && rank[j] < rank[static_cast<std::size_t>(n)] ? 1 : 0;
      });
    if (earlier[static_cast<std::size_t>(n)] == 0)
    {
      ready.push_back(n);
    }
  }
  const MeshPiece& piece = *collectives.Piece();
  std::vector<long long> waitingCopies;
  for (std::size_t m = 0; m < count; ++m)
  {
    if (state[m] == Waiting && !piece.OwnsNode(static_cast<long long>(m)))
    {
      waitingCopies.push_back(static_cast<long long>(m));
    }
  }
  // Node n now has its colour: its later waiting owned neighbours have one fewer to wait on.
  auto release = [&](long long n)
  {
    neighbours.ForEach(n,
      [&](long long m)
      {
        const auto j = static_cast<std::size_t>(m);
        if (state[j] == Waiting && piece.OwnsNode(m) &&
            rank[static_cast<std::size_t>(n)] < rank[j] && --earlier[j] == 0)
        {
          ready.push_back(m);
        }
      });
  };
  std::vector<long long> usedBy; // usedBy[c] == n: colour c is taken by a neighbour of n
  long long waiting = static_cast<long long>(owned.size());
  int rounds = 0;
  for (long long left = collectives.Sum(waiting); left > 0;)
  {
    while (!ready.empty())
    {
      const long long n = ready.back();
      ready.pop_back();
      neighbours.ForEach(n,
        [&](long long m)
        {
          const int c = state[static_cast<std::size_t>(m)];
          if (c >= 0)
          {
            usedBy.resize(std::max(usedBy.size(), static_cast<std::size_t>(c) + 1), -1);
            usedBy[static_cast<std::size_t>(c)] = n;
          }
        });
      std::size_t c = 0;
      while (c < usedBy.size() && usedBy[c] == n)
      {
        ++c;
      }
      state[static_cast<std::size_t>(n)] = static_cast<int>(c);
      --waiting;
      release(n);
    }
    collectives.CopyToGhosts(state);
    ++rounds;
    std::size_t kept = 0;
    for (const long long m : waitingCopies)
    {
      if (state[static_cast<std::size_t>(m)] >= 0)
      {
        release(m);
      }
      else
      {
        waitingCopies[kept++] = m;
      }
    }
    waitingCopies.resize(kept);
    const long long before = left;
    left = collectives.Sum(waiting);
    if (left == before && left > 0)
    {
      return -1;
    }
  }
  return rounds;
}

} // namespace

StageColouring ColourStage(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const std::vector<long long>& nodes,
  const PieceCollectives& collectives,
  std::vector<int>& nodeColour,
  const std::vector<ColouringRank>* ranks)
{
  const MeshPiece* piece = collectives.Piece();
  const auto count = static_cast<std::size_t>(mesh.NumberOfNodes());
  std::vector<ColouringRank> byId;
  if (!ranks)
  {
    byId.resize(count);
    for (std::size_t n = 0; n < count; ++n)
    {
      byId[n].Id = piece ? piece->NodeGlobalIds[n] : static_cast<long long>(n);
    }
  }
  const std::vector<ColouringRank>& rank = ranks ? *ranks : byId;
  std::vector<long long> order = nodes;
  std::sort(order.begin(),
    order.end(),
    [&rank](long long a, long long b)
    { return rank[static_cast<std::size_t>(a)] < rank[static_cast<std::size_t>(b)]; });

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
    result.Rounds = ColourInRounds(mesh, topology, order, rank, collectives, state);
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
