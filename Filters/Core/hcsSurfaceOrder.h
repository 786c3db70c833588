// Surface nodes keep the order of their neighbours on a face, as curve nodes do on a curve
// (hcsCurveBracket.h): a visit of a surface node never folds a boundary facet around it in the
// face's (u, v).
//
// Why: a surface node moves in (u, v), one node at a time. While the cells around it are
// inverted, the step guard (hcsStepGuard.h) only keeps their number from growing, so a long step
// can carry the node across the edge between two of its neighbours on the face: the facets of
// the mesh boundary between them fold over (two nodes have swapped places), and the cells on
// them stay inverted, since undoing the fold needs the node to pass back through a degenerate
// facet. Keeping every facet that is in order in order prevents the swap.
//
// What is checked: the facets of a node are the faces of its cells that lie on the mesh boundary
// (in no other cell) and whose corners are all on its face (surface nodes of the same face, or
// curve and vertex nodes). A facet is in order when the area at each of its corners in (u, v),
// the cross product of its two edges there in the cell's outward order, has the face's
// orientation: the majority over the face's facets on the input mesh (the outward normal of a
// solid's boundary points along phi_u x phi_v or against it on the whole face). In (u, v), not in
// space: a facet may span a region where the surface turns by more than a right angle (an
// overhang meshed by one element), where no normal tells its order but (u, v) does. The curve
// and vertex corners get their (u, v) on the face by projection, once per sweep for those that
// moved (UpdateBoundaryCorners); periodic parameters are taken the nearer way round from the
// moving node (a facet across a seam); a facet with a corner at a degenerate point of the
// parameterization (a pole, |phi_u x phi_v| <= 1e-6 |phi_u| |phi_v|) or whose projection failed
// is not checked, and neither is a visit of a node at a pole.
//
// A facet folded at the start of a visit is free: the node may unfold it (as a curve node whose
// neighbours are both on one side is left free).
#pragma once

#include "hcsGeometryModel.h"
#include "hcsMeshPiece.h"
#include "hcsSmoothingMesh.h"

#include <array>
#include <cstdint>
#include <vector>

namespace hcs
{

class SurfaceOrder
{
public:
  /// The boundary facets around every surface node (dimension 2) of `nodes` in a volume mesh
  /// (Dimension 3; a planar mesh has none: its cells are its facets, which the step guard
  /// checks), the (u, v) of their curve and vertex corners, and the orientation of every face,
  /// voted over all pieces (each facet votes once: on the piece owning its surface corner of
  /// smallest global id). Collective.
  static SurfaceOrder Build(const SmoothingMesh& mesh,
    const SmoothingTopology& topology,
    const GeometryModel& geometry,
    const std::vector<long long>& nodes,
    const PieceCollectives& collectives);

  /// Projects the curve and vertex corners that moved since their last projection onto their
  /// faces (before every surface stage: the curve stage moved them).
  void UpdateBoundaryCorners(const double* points, const GeometryModel& geometry);

  /// A facet around a node: its corners in the cell's outward order, 3 or 4; for each, -1 for a
  /// surface node of the face (its own parameters), else its entry among the boundary corners.
  struct Facet
  {
    int Count = 0;
    std::array<long long, 4> Corners = { -1, -1, -1, -1 };
    std::array<int, 4> Boundary = { -1, -1, -1, -1 };
  };

  /// Node n has facets to keep in order.
  bool HasFacets(long long n) const { return FacetsBegin(n) != FacetsEnd(n); }

  /// The facets around node n (none for a node that is not a surface node of the list).
  const Facet* FacetsBegin(long long n) const;
  const Facet* FacetsEnd(long long n) const;

  /// +1 or -1: the sign of the (u, v) area of the outward-ordered facets of face `tag`; 0 when
  /// the face has no facets or the vote is tied (the face is then not checked).
  int FaceOrientation(int tag) const;

  /// The (u, v) of the facet's corner c with node n at q, the others at `parameters` (the mesh's
  /// NodeParameters) or their projection, periodic ones the nearer way round from q. False when
  /// the corner has no usable (u, v) (projection failed, or a pole).
  bool CornerParameters(const Facet& facet,
    int c,
    long long n,
    const double q[2],
    const double* parameters,
    const ParameterRange ranges[2],
    double uv[2]) const;

  /// The facet is checkable (every corner has a usable (u, v)) and, with node n at q, the area
  /// at each corner times `orientation` is positive.
  bool InOrder(const Facet& facet,
    long long n,
    const double q[2],
    const double* parameters,
    const ParameterRange ranges[2],
    int orientation) const;

private:
  struct BoundaryCorner
  {
    long long Node = -1;
    int Tag = 0;                   ///< the face
    double Point[3] = { 0, 0, 0 }; ///< where it was last projected from
    double UV[2] = { 0, 0 };
    bool Usable = false; ///< projected, and not at a pole
    bool Projected = false;
  };
  std::vector<long long> Offsets_; ///< per mesh node, into Facets_ (empty ranges if none)
  std::vector<Facet> Facets_;
  std::vector<BoundaryCorner> Corners_;
  std::vector<int> Orientation_; ///< per face tag (index 0 unused)
};

/// The order rule of one surface node visit: the facets in order at the start stay in order.
class SurfaceOrderCheck
{
public:
  /// du, dv: phi_u and phi_v of face `tag` at the node's stored (u, v). The check is empty
  /// (admits everything) when the face's orientation is unknown or the node at a pole
  /// (|phi_u x phi_v| <= 1e-6 |phi_u| |phi_v|). `order` and `parameters` (the mesh's
  /// NodeParameters, the node at its stored ones) must outlive the check.
  SurfaceOrderCheck(const SurfaceOrder& order,
    const double* parameters,
    long long node,
    int tag,
    const ParameterRange& uRange,
    const ParameterRange& vRange,
    const double du[3],
    const double dv[3]);

  /// True when moving the node to parameters q keeps every facet that was in order in order.
  bool Admits(const double q[2]) const;

  /// Facets around the node that the check holds in order.
  int CheckedFacets() const { return Checked_; }

private:
  bool Held(std::size_t k) const { return k < 64 ? ((Mask_ >> k) & 1u) != 0 : Extra_[k - 64] != 0; }

  const SurfaceOrder& Order_;
  const double* Parameters_;
  long long Node_;
  ParameterRange Ranges_[2];
  int Orientation_ = 0;
  const SurfaceOrder::Facet* Begin_ = nullptr;
  const SurfaceOrder::Facet* End_ = nullptr;
  int Checked_ = 0;
  /// The facets in order at the start: bits of the first 64, then (rare) one byte each; a visit
  /// allocates nothing unless its node has more than 64 facets.
  std::uint64_t Mask_ = 0;
  std::vector<unsigned char> Extra_;
};

} // namespace hcs
