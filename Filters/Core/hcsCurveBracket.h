// The interval a curve node may move in: between its neighbours along the curve.
//
// Why: a curve node moves in its parameter t only, one node at a time. A long step can carry it
// past the next node on the curve, reversing their order; the cells between them are then
// folded, and undoing the fold would need the two nodes to pass through each other, through a
// degenerate cell, which the objective's barrier forbids. The mesh is stuck in a tangled local
// minimum (this happened on the paper's Fig. 1 quad mesh). Keeping each node strictly between
// its neighbours' current parameters prevents the swap; a node whose neighbours are already on
// one side (an input that is swapped) is left free so it can find its way back.
//
// Why a floor besides the margin: the regularised distortion of an inverted cell falls as the
// cell shrinks, so the objective can pull a node towards its neighbour visit after visit; with
// the margin alone each visit may close 99 % of the gap, and after a few visits the two nodes
// share a parameter to the last digit: a degenerate cell that no later visit can open (seen on
// the stress campaign's fig1, toy block and lofted block). A floor relative to the input gap is
// scale-free and fixed for the run, so no sequence of visits can drive a gap below it.
#pragma once

#include "hcsGeometryModel.h"
#include "hcsSmoothingMesh.h"

#include <vector>

namespace hcs
{

class CurveBrackets
{
public:
  /// For every curve node (dimension 1) of `nodes`: the nodes joined to it by a cell edge that
  /// lie on the same curve, and the CAD vertices joined to it that are an end of its edge (their
  /// parameter: each end of the range they coincide with, within 1e-4 of the model size).
  static CurveBrackets Build(const SmoothingMesh& mesh,
    const SmoothingTopology& topology,
    const GeometryModel& geometry,
    const std::vector<long long>& nodes);

  /// The range node n may move in from parameter t: the edge's range narrowed to lie strictly
  /// inside (by `margin` of each gap) the nearest neighbour parameters below and above t, and
  /// never closer to either than `floor` times their gap on the input mesh (a node already
  /// closer may only move away from it: the range then ends at t on that side). With
  /// a single known neighbour, the edge's end bounds the other side. With two or more all on
  /// one side (a swapped input), or none, the edge's range itself. For a periodic edge the
  /// result is an unwrapped, non-periodic interval around t (wrap the solution back).
  ParameterRange Bracket(long long n,
    double t,
    const double* nodeParameters,
    const ParameterRange& edge,
    double margin = 0.01,
    double floor = 0.05) const;

private:
  struct Neighbour
  {
    long long Node = -1;    ///< curve node, or -1 for a CAD vertex with a fixed parameter
    double Parameter = 0.0; ///< the vertex's parameter on the edge (when Node == -1)
    double InputGap = 0.0;  ///< |parameter difference| to the node on the input mesh
  };
  static void AddOnce(std::vector<Neighbour>& list, const Neighbour& neighbour);
  std::vector<long long> Offsets_; ///< per mesh node, into Neighbours_ (empty ranges if none)
  std::vector<Neighbour> Neighbours_;
};

} // namespace hcs
