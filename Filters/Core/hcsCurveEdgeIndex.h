// Which mesh edges lie on a CAD curve, and with which end parameters.
//
// A mesh edge lies along curve c when its two end nodes are consecutive among the mesh nodes on
// c, ordered by their parameter (the CAD vertices at the curve's ends included, at the range
// end they coincide with). Two nodes of c that are not consecutive are joined by a chord
// through the domain, not by a piece of the curve. The order along the curve is the truth the
// parameters give, independent of the cells; for a periodic curve it is cyclic, and the pair
// across the seam gets its second parameter unwrapped by a period so that t runs from the first
// node to the second without jumping.
#pragma once

#include "hcsGeometryModel.h"

#include <map>
#include <utility>
#include <vector>

namespace hcs
{

struct CurveEdge
{
  int Curve = 0;       ///< CAD curve tag
  double First = 0.0;  ///< parameter at the edge's first node (as asked: node a of Find(a, b))
  double Second = 0.0; ///< parameter at its second node, unwrapped to run continuously from First
};

class CurveEdgeIndex
{
public:
  /// points: 3 per node; dimension, tag, parameters: the CAD classification (2 parameters per
  /// node). CAD-vertex nodes (dimension 0) are matched to the curve ends they coincide with
  /// within `tolerance`.
  static CurveEdgeIndex Build(const GeometryModel& geometry,
    const double* points,
    long long numberOfNodes,
    const int* dimension,
    const int* tag,
    const double* parameters,
    double tolerance);

  /// The curves along which nodes a and b are consecutive (usually none or one; a closed curve
  /// meshed with a single interior node, or two curves joining the same two vertices with no
  /// node between, give two).
  std::vector<CurveEdge> Find(long long a, long long b) const;

private:
  struct Entry
  {
    int Curve;
    double Low;  ///< parameter of the node with the smaller index
    double High; ///< parameter of the node with the larger index (unwrapped)
  };
  std::multimap<std::pair<long long, long long>, Entry> Pairs_;
};

} // namespace hcs
