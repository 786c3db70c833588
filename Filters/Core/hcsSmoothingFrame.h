// The one plane frame in which the smoother evaluates a planar 2D mesh (see hcsPlanarFrame.h for
// why one frame per mesh, not one per cell).
#pragma once

#include "hcsGeometryModel.h"
#include "hcsMeshPiece.h"
#include "hcsPlanarFrame.h"
#include "hcsSmoothingMesh.h"

namespace hcs
{

/// Origin: the centroid of the nodes of the cells. Normal: phi_u x phi_v of the face at the first
/// face node (smallest global id) where it is not degenerate (the CAD face is the truth), else
/// the summed vector areas of the cells, else +z; then flipped if that makes more cells
/// positive. geometry may be null. The sums are exact, so a piece of a distributed mesh gets
/// the whole mesh's frame, bit for bit (collective).
PlanarFrame MakeSmoothingFrame(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const GeometryModel* geometry,
  const PieceCollectives& collectives = PieceCollectives(nullptr));

} // namespace hcs
