// The colouring of a stage's nodes that every partition of the mesh agrees on.
//
// Why: Gauss-Seidel visits the colours one after the other, so the colouring decides the
// result. For a run on any number of pieces to reproduce the serial run bit for bit, the
// colouring must be a function of the mesh alone, not of how it is split. It is the greedy
// colouring of hcsNodeColouring.h taken in the order of decreasing priority, where a node's
// priority is a fixed bijective mix of its global id (in a serial run, its index).
//
// Why mixed ids: on a piece, a node can take its colour once its higher-priority neighbours
// have theirs, some of which live on other pieces; the pieces then exchange the new colours of
// their interface nodes and go on (Jones and Plassmann's parallel form of the greedy colouring,
// which gives exactly the greedy result). With priorities that look random, chains of nodes
// waiting on each other across pieces are short and a few rounds suffice; in the order of the
// ids as a mesher numbers them, the pieces would wait on each other for hundreds of rounds.
#pragma once

#include "hcsMeshPiece.h"
#include "hcsSmoothingMesh.h"

#include <cstdint>
#include <vector>

namespace hcs
{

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

/// The priority of a node of global id `id` (a bijection of the 64-bit integers).
std::uint64_t ColouringPriority(long long id);

/// Colours a stage: `nodes` are the piece's owned nodes of the stage (the whole stage in a
/// serial run). No two nodes of a colour share a cell, over the whole mesh. `nodeColour` (one
/// entry per mesh node) receives the colour of each stage node the piece holds, owned or copy;
/// other entries are left as they are. Collective over the pieces. `nodeIds` (one per mesh
/// node) are the ids the priorities mix: by default the piece's global ids, or in a serial run
/// the node indices; a run on a renumbered mesh passes the ids from before the renumbering.
/// Each colour lists its nodes in ascending index (memory order: the order of the visits
/// within a colour does not change the result).
StageColouring ColourStage(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const std::vector<long long>& nodes,
  const PieceCollectives& collectives,
  std::vector<int>& nodeColour,
  const std::vector<long long>* nodeIds = nullptr);

} // namespace hcs
