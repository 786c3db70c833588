// Independent sets of nodes for the parallel Gauss-Seidel sweep.
//
// Why: a node visit reads the cells around its node and writes only that node. Two nodes that
// share no cell can therefore be visited in any order, or at the same time, with the same
// result. A greedy colouring of the graph "two nodes share a cell" splits a stage's nodes into
// such sets; visiting the colours one after the other is still Gauss-Seidel (every visit sees
// the latest positions of the nodes of the earlier colours), and the order, hence the result, is
// the same for any number of threads.
#pragma once

#include "hcsSmoothingMesh.h"

#include <vector>

namespace hcs
{

/// Greedy colouring of `nodes` in list order: nodes of one colour share no cell, and keep the
/// order of `nodes` within their colour.
std::vector<std::vector<long long>> ColourIndependentNodes(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const std::vector<long long>& nodes);

} // namespace hcs
