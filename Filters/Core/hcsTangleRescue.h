// The rescue of a stalled untangling: the nodes around the cells left inverted are placed again
// by a convex-combination (Tutte) map, and the sweeps resume from there.
//
// Why: a node visit moves one node while every other stays put, and the step guard
// (hcsStepGuard.h) never lets the number of inverted cells around it grow. Where the randomizer
// (or a mesh generator) reversed the order of a row of nodes on a face, undoing it needs two
// nodes to pass through each other, through a degenerate cell, which no single visit may do: the
// sweeps stop with a few cells inverted, a local minimum of the Gauss-Seidel iteration (the toy
// block's top face, the lofted block; Documentation/stress-campaign.md). A convex-combination
// map moves every node of the patch at once: each free node goes to the mean of its neighbours,
// the nodes around the patch staying fixed. In a plane (a face's (u, v)) with a convex outer
// boundary this is Tutte's embedding, fold-free whatever the starting positions (Floater's
// convex-combination theorem): the reversed rows are unfolded. Inside a volume it is the
// discrete harmonic map, which has no such guarantee but places interior nodes inside the hull
// of their neighbours, which is what an interior node left outside the solid needs.
//
// What moves: the free nodes of the patch, i.e. the nodes whose cells all lie within `Rings`
// rings of cells around the cells not proved valid (Rings = 1: every node of an inverted cell),
// that the caller lets move (the smoother: its curve, surface and interior stage nodes; CAD
// vertices and frozen nodes never move). In the smoother's order: curve nodes first, curve by
// curve in t, their neighbours the curve nodes of the curve joined to them by a cell edge and
// the CAD vertices ending it (a reversed chain comes back in order between its fixed ends); then
// the surface nodes of a volume mesh face by face in (u, v), their neighbours being the corners
// joined to them by an edge of a boundary facet on their face (curve and vertex corners
// projected onto the face, where the curve nodes now are), then evaluated on the surface; last
// the interior nodes in xyz with the new boundary positions. The interior nodes of a
// planar mesh are placed in their face's (u, v) when the geometry knows the face, else in xyz
// (a convex combination of points of the plane stays in the plane). A node whose new (u, v)
// leaves its trimmed face stays where it was. Periodic parameters are unwrapped around the first
// free node of the face. Linear cells only: a patch touching a Lagrange cell is not rescued.
//
// The map can make things worse (a concave patch boundary, a volume patch): the caller keeps
// the best state it has seen and returns it (theory-smoother.md, section 4).
#pragma once

#include "hcsGeometryModel.h"
#include "hcsSmoothingMesh.h"

#include <vector>

namespace hcs
{

struct TangleRescueOptions
{
  /// Rings of cells around the inverted cells whose nodes are free (>= 1).
  int Rings = 1;
};

struct TangleRescueReport
{
  long long PatchCells = 0;    ///< cells within the rings
  long long MovedCurve = 0;    ///< curve nodes placed in t
  long long MovedSurface = 0;  ///< surface nodes placed in (u, v)
  long long MovedInterior = 0; ///< interior nodes placed in xyz (or in a planar mesh's plane)
};

/// The cells within `rings` rings (cells sharing a node) of the cells with cellValid == 0:
/// 1 per cell inside.
std::vector<unsigned char> TanglePatchCells(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const std::vector<unsigned char>& cellValid,
  int rings);

/// Re-embeds the free nodes of the patch around the cells with cellValid == 0 (see above) in
/// place: mesh.Points and, for nodes placed in (u, v), mesh.NodeParameters. movable: per node,
/// nonzero when the rescue may move it. geometry may be null (then no node moves in (u, v)).
TangleRescueReport RescueTangle(SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const GeometryModel* geometry,
  const std::vector<unsigned char>& cellValid,
  const std::vector<unsigned char>& movable,
  const TangleRescueOptions& options = TangleRescueOptions());

} // namespace hcs
