// The colouring of a stage's nodes that every partition of the mesh agrees on.
//
// Why: Gauss-Seidel visits the colours one after the other, so the colouring decides the
// result. For a run on any number of pieces to reproduce the serial run bit for bit, the
// colouring must be a function of the mesh alone, not of how it is split. It is the greedy
// colouring of hcsNodeColouring.h taken in a fixed order of the nodes, ColouringRank: the
// smoother passes the Hilbert keys of the node positions through the whole mesh's box, ties
// broken by global id. That is the order in which the serial smoother colours its renumbered
// mesh (hcsMeshReordering.h), so a partitioned run gives the very result of a serial run, and
// the one the serial smoother gave before it knew of pieces (the colouring order decides which
// local minimum a tangled mesh reaches: Fig. 1's triangles untangle well in the curve's order,
// and badly in a random one).
//
// On pieces (Jones and Plassmann's parallel form of the greedy colouring, which gives exactly
// the greedy result): a node takes its colour once all its neighbours earlier in the order have
// theirs; some live on other pieces, so the pieces colour what they can, exchange the colours
// of their interface nodes and go on, round after round. A node waits on a count of earlier
// neighbours still uncoloured, so a round costs the work of the nodes it colours (not a scan of
// all that wait) plus one exchange of the interface nodes' states. In the curve's order the
// chains of nodes waiting on each other cross the interfaces many times: the colouring takes
// many rounds (tens to thousands, see Documentation/distributed.md), once per run.
#pragma once

#include "hcsMeshPiece.h"
#include "hcsSmoothingMesh.h"

#include <cstdint>
#include <vector>

namespace hcs
{

/// A node's place in the colouring order (smaller: coloured earlier). The same for a node and
/// its copies on every piece.
struct ColouringRank
{
  std::uint64_t Key = 0; ///< e.g. the Hilbert key of the node's position
  long long Id = 0;      ///< global id (in a serial run, the id the node had in the input)
  bool operator<(const ColouringRank& other) const
  {
    return Key != other.Key ? Key < other.Key : Id < other.Id;
  }
};

struct StageColouring
{
  /// The owned nodes of each colour. Every piece has the same number of colours (some may be
  /// empty on a piece): the pieces step through the colours together.
  std::vector<std::vector<long long>> Colours;
  /// Number of nodes of each colour over all pieces.
  std::vector<long long> GlobalSizes;
  /// Exchange rounds the distributed colouring took (0 in a serial run); -1 when it stalled
  /// because the pieces disagree on the global ids (then there are no colours).
  int Rounds = 0;
};

/// Colours a stage: `nodes` are the piece's owned nodes of the stage (the whole stage in a
/// serial run). No two nodes of a colour share a cell, over the whole mesh. `nodeColour` (one
/// entry per mesh node) receives the colour of each stage node the piece holds, owned or copy;
/// other entries are left as they are. Collective over the pieces. `ranks` (one per mesh node)
/// give the order; by default key 0 and the piece's global ids (in a serial run, the node
/// indices). Each colour lists its nodes in ascending index (memory order: the order of the
/// visits within a colour does not change the result).
StageColouring ColourStage(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const std::vector<long long>& nodes,
  const PieceCollectives& collectives,
  std::vector<int>& nodeColour,
  const std::vector<ColouringRank>* ranks = nullptr);

} // namespace hcs
