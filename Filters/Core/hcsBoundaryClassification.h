// Is every node on the boundary of the mesh classified on the CAD model's boundary?
//
// Why: a node of the mesh boundary (a node of a face that belongs to one volume cell only, or
// of an edge that belongs to one cell of a planar 2D mesh) lies on the geometry's boundary, so
// it must be a CAD vertex, curve or surface node. Classified as interior (dimension 3, or 2 in
// a planar mesh) it would move freely in space and leave the CAD surface (a cylinder's surface
// node marked interior ended at radius 1.044 instead of 1), silently. That is an input error,
// reported before the run with the node's index.
//
// Frozen nodes (ghost nodes of a distributed piece, pinned nodes) are exempt, and so are the
// copies of other pieces' nodes on a piece of a distributed mesh: the boundary of a piece is
// not the boundary of the mesh (the outer nodes of its ghost layer lie on it), and each node is
// checked by its owner, which holds all its cells.
#pragma once

#include "hcsMeshPiece.h"
#include "hcsSmoothingMesh.h"

#include <cstddef>
#include <string>

namespace hcs
{

/// Empty when every unfrozen node on a boundary face (volume mesh) or boundary edge (planar
/// mesh) has a dimension below the mesh's; otherwise one line naming the first such node, the
/// smallest cell with a boundary face (or edge) through it and how many nodes are affected. The
/// mesh must pass ValidateSmoothingMesh. Cost: the cells' faces sorted in passes, each pass the
/// faces whose smallest corner lies in one range of nodes, at most facesPerPass faces (24 bytes
/// each; 0: 2^21 faces, 48 MiB, or 3/4 of a face per cell if more, at most about eight passes) or
/// the faces of one node; the result does not depend on the passes.
std::string CheckBoundaryClassification(const SmoothingMesh& mesh,
  const MeshPiece* piece = nullptr,
  std::size_t facesPerPass = 0);

} // namespace hcs
