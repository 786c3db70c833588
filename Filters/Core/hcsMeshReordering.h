// Renumbering a mesh for memory locality while it is smoothed, and putting it back afterwards.
//
// Why: a node visit reads the cells around its node, their connectivity and the coordinates of
// their nodes. Mesh generators number nodes entity by entity and cells front by front, so those
// reads land all over memory; on a million-cell mesh most of them miss the cache, and a sweep
// spends more time waiting for memory than computing. Numbering nodes along a Hilbert curve
// through their positions, and cells by the Hilbert key of their centroid, puts the data of
// neighbouring nodes and cells next to each other.
//
// The smoother renumbers the caller's mesh in place (no second copy of a large mesh) and
// restores the caller's numbering before it returns: connectivity, types and every per-node
// array come back bit for bit, with the new positions and parameters in their original slots.
#pragma once

#include "hcsSmoothingMesh.h"

#include <vector>

namespace hcs
{

class MeshReordering
{
public:
  /// The boxes the Hilbert curves run through: of the nodes, and of the cell centroids.
  struct Boxes
  {
    double NodeLower[3];
    double NodeUpper[3];
    double CellLower[3];
    double CellUpper[3];
  };
  /// The boxes of `mesh` itself.
  static Boxes BoundingBoxes(const SmoothingMesh& mesh);

  /// The Hilbert orders of the nodes and cells of `mesh` (which must pass
  /// ValidateSmoothingMesh), through the mesh's own boxes.
  static MeshReordering Compute(const SmoothingMesh& mesh);
  /// Through given boxes. Why: on a piece of a distributed mesh, through the boxes of the whole
  /// mesh, any two cells come in the same relative order on every piece and in the serial run
  /// (ties keep the input order, which the pieces agree on), so the cells around a node are
  /// summed in one order everywhere and the result stays bit-identical to the serial run's.
  static MeshReordering Compute(const SmoothingMesh& mesh, const Boxes& boxes);

  /// Renumbers `mesh` (the mesh Compute() was given) into the new order.
  void Apply(SmoothingMesh& mesh) const;
  /// Back to the original numbering: the inverse of Apply().
  void Restore(SmoothingMesh& mesh) const;

  /// NewNode[old] = new index of node `old`; OldNode[new] = its original index.
  const std::vector<long long>& NewNodeIndices() const { return NewNode_; }
  const std::vector<long long>& OldNodeIndices() const { return OldNode_; }
  const std::vector<long long>& OldCellIndices() const { return OldCell_; }

private:
  std::vector<long long> NewNode_;
  std::vector<long long> OldNode_;
  std::vector<long long> OldCell_;
};

/// Applies a MeshReordering on construction and restores the mesh on destruction, so that every
/// way out of the smoother (success, invalid input found late, abort) gives the caller's
/// numbering back.
class ScopedMeshReordering
{
public:
  explicit ScopedMeshReordering(SmoothingMesh& mesh)
    : ScopedMeshReordering(mesh, MeshReordering::BoundingBoxes(mesh))
  {
  }
  ScopedMeshReordering(SmoothingMesh& mesh, const MeshReordering::Boxes& boxes)
    : Mesh_(mesh)
    , Reordering_(MeshReordering::Compute(mesh, boxes))
  {
    Reordering_.Apply(Mesh_);
  }
  ~ScopedMeshReordering() { Reordering_.Restore(Mesh_); }
  ScopedMeshReordering(const ScopedMeshReordering&) = delete;
  ScopedMeshReordering& operator=(const ScopedMeshReordering&) = delete;

  const MeshReordering& Reordering() const { return Reordering_; }

private:
  SmoothingMesh& Mesh_;
  MeshReordering Reordering_;
};

} // namespace hcs
