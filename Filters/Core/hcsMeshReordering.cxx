#include "hcsMeshReordering.h"

#include "hcsHilbertCurve.h"

#include <cstddef>
#include <utility>

namespace hcs
{

namespace
{

// out[i] = in[order[i] * width + k]: the per-node (or per-cell) array in the new order.
template<class T>
void Gather(std::vector<T>& values, const std::vector<long long>& order, int width)
{
  if (values.empty())
  {
    return;
  }
  std::vector<T> permuted(values.size());
  for (std::size_t i = 0; i < order.size(); ++i)
  {
    const auto from = static_cast<std::size_t>(order[i]) * width;
    for (int k = 0; k < width; ++k)
    {
      permuted[i * width + k] = values[from + k];
    }
  }
  values = std::move(permuted);
}

// The inverse of Gather: out[order[i] * width + k] = in[i * width + k].
template<class T>
void Scatter(std::vector<T>& values, const std::vector<long long>& order, int width)
{
  if (values.empty())
  {
    return;
  }
  std::vector<T> permuted(values.size());
  for (std::size_t i = 0; i < order.size(); ++i)
  {
    const auto to = static_cast<std::size_t>(order[i]) * width;
    for (int k = 0; k < width; ++k)
    {
      permuted[to + k] = values[i * width + k];
    }
  }
  values = std::move(permuted);
}

// Cells in the order `cells` (cells[i] = old index of new cell i), with node indices mapped by
// `nodeMap` (nodeMap[index in the input] = index in the output).
void PermuteCells(SmoothingMesh& mesh,
  const std::vector<long long>& cells,
  const std::vector<long long>& nodeMap)
{
  std::vector<long long> offsets(mesh.CellOffsets.size());
  std::vector<long long> connectivity(mesh.CellConnectivity.size());
  std::vector<ElementType> types(mesh.CellTypes.size());
  long long next = 0;
  for (std::size_t i = 0; i < cells.size(); ++i)
  {
    const auto c = static_cast<std::size_t>(cells[i]);
    offsets[i] = next;
    types[i] = mesh.CellTypes[c];
    for (long long k = mesh.CellOffsets[c]; k < mesh.CellOffsets[c + 1]; ++k)
    {
      const auto node =
        static_cast<std::size_t>(mesh.CellConnectivity[static_cast<std::size_t>(k)]);
      connectivity[static_cast<std::size_t>(next++)] = nodeMap[node];
    }
  }
  offsets.back() = next;
  mesh.CellOffsets = std::move(offsets);
  mesh.CellConnectivity = std::move(connectivity);
  mesh.CellTypes = std::move(types);
}

void PermuteNodeArrays(SmoothingMesh& mesh, const std::vector<long long>& order, bool gather)
{
  auto apply = [&](auto& values, int width)
  { gather ? Gather(values, order, width) : Scatter(values, order, width); };
  apply(mesh.Points, 3);
  apply(mesh.NodeParameters, 2);
  apply(mesh.NodeDimension, 1);
  apply(mesh.NodeTag, 1);
  apply(mesh.Frozen, 1);
}

std::vector<double> CellCentroids(const SmoothingMesh& mesh)
{
  const long long cells = mesh.NumberOfCells();
  std::vector<double> centroids(3 * static_cast<std::size_t>(cells), 0.0);
  for (long long c = 0; c < cells; ++c)
  {
    const auto first = mesh.CellOffsets[static_cast<std::size_t>(c)];
    const auto last = mesh.CellOffsets[static_cast<std::size_t>(c) + 1];
    double* centroid = centroids.data() + 3 * c;
    for (long long k = first; k < last; ++k)
    {
      const double* p = mesh.Points.data() + 3 * mesh.CellConnectivity[static_cast<std::size_t>(k)];
      for (int i = 0; i < 3; ++i)
      {
        centroid[i] += p[i] / static_cast<double>(last - first);
      }
    }
  }
  return centroids;
}

} // namespace

MeshReordering::Boxes MeshReordering::BoundingBoxes(const SmoothingMesh& mesh)
{
  Boxes boxes;
  PointBounds(mesh.Points.data(), mesh.NumberOfNodes(), boxes.NodeLower, boxes.NodeUpper);
  const std::vector<double> centroids = CellCentroids(mesh);
  PointBounds(centroids.data(), mesh.NumberOfCells(), boxes.CellLower, boxes.CellUpper);
  return boxes;
}

MeshReordering MeshReordering::Compute(const SmoothingMesh& mesh)
{
  return Compute(mesh, BoundingBoxes(mesh));
}

MeshReordering MeshReordering::Compute(const SmoothingMesh& mesh, const Boxes& boxes)
{
  MeshReordering reordering;
  const long long nodes = mesh.NumberOfNodes();
  reordering.OldNode_ = HilbertOrder(mesh.Points.data(), nodes, boxes.NodeLower, boxes.NodeUpper);
  reordering.NewNode_.resize(static_cast<std::size_t>(nodes));
  for (long long i = 0; i < nodes; ++i)
  {
    reordering
      .NewNode_[static_cast<std::size_t>(reordering.OldNode_[static_cast<std::size_t>(i)])] = i;
  }
  const std::vector<double> centroids = CellCentroids(mesh);
  reordering.OldCell_ =
    HilbertOrder(centroids.data(), mesh.NumberOfCells(), boxes.CellLower, boxes.CellUpper);
  return reordering;
}

void MeshReordering::Apply(SmoothingMesh& mesh) const
{
  PermuteCells(mesh, OldCell_, NewNode_);
  PermuteNodeArrays(mesh, OldNode_, true);
}

void MeshReordering::Restore(SmoothingMesh& mesh) const
{
  // Cell i of the reordered mesh is cell OldCell_[i] of the original: put it back there.
  std::vector<long long> newCell(OldCell_.size());
  for (std::size_t i = 0; i < OldCell_.size(); ++i)
  {
    newCell[static_cast<std::size_t>(OldCell_[i])] = static_cast<long long>(i);
  }
  PermuteCells(mesh, newCell, OldNode_);
  PermuteNodeArrays(mesh, OldNode_, false);
}

} // namespace hcs
