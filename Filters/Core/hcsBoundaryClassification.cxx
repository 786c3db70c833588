#include "hcsBoundaryClassification.h"

#include "hcsLagrangeTopology.h"

#include <algorithm>
#include <array>
#include <sstream>
#include <vector>

namespace hcs
{

namespace
{

// The faces of a linear volume cell (local node indices, -1 pads a triangle), or the edges of a
// 2D cell; the orientation does not matter here.
using LocalFace = std::array<int, 4>;

std::vector<LocalFace> LocalFaces(ElementType type)
{
  switch (type)
  {
    case ElementType::Tetrahedron:
      return { { 0, 1, 3, -1 }, { 1, 2, 3, -1 }, { 2, 0, 3, -1 }, { 0, 2, 1, -1 } };
    case ElementType::Hexahedron:
      return { { 0, 4, 7, 3 },
        { 1, 2, 6, 5 },
        { 0, 1, 5, 4 },
        { 3, 7, 6, 2 },
        { 0, 3, 2, 1 },
        { 4, 5, 6, 7 } };
    case ElementType::Wedge:
      return { { 0, 1, 2, -1 }, { 3, 5, 4, -1 }, { 0, 3, 4, 1 }, { 1, 4, 5, 2 }, { 2, 5, 3, 0 } };
    case ElementType::Pyramid:
      return { { 0, 3, 2, 1 }, { 0, 1, 4, -1 }, { 1, 2, 4, -1 }, { 2, 3, 4, -1 }, { 3, 0, 4, -1 } };
    case ElementType::Triangle:
    case ElementType::Quadrilateral:
    {
      int count = 0;
      const int(*edges)[2] = ElementEdges(type, count);
      std::vector<LocalFace> faces;
      for (int e = 0; e < count; ++e)
      {
        faces.push_back({ edges[e][0], edges[e][1], -1, -1 });
      }
      return faces;
    }
  }
  return {};
}

// A face by its sorted global corner nodes (-1 first for fewer than four), the cell it came
// from and its index in LocalFaces of that cell's type.
struct FaceKey
{
  std::array<long long, 4> Nodes;
  long long Cell;
  int Local;
};

// The nodes of a Lagrange cell of order > 1 that lie on one of its linear faces (or edges, for
// a 2D cell) besides the corners: its edge and face nodes there. A node lies on the face when
// every linear vertex it depends on (a nonzero weight of its host) is a corner of the face.
std::vector<long long> HighOrderFaceNodes(const SmoothingMesh& mesh,
  long long cell,
  const LocalFace& face)
{
  const auto c = static_cast<std::size_t>(cell);
  const ElementType type = mesh.CellTypes[c];
  const long long count = mesh.CellOffsets[c + 1] - mesh.CellOffsets[c];
  const int order = CellOrder(type, count);
  std::vector<long long> nodes;
  if (order <= 1)
  {
    return nodes;
  }
  const LagrangeTopology& shape = LagrangeTopology::Get(type, order);
  const long long* cellNodes = mesh.CellConnectivity.data() + mesh.CellOffsets[c];
  for (int k = 0; k < shape.NumberOfNodes(); ++k)
  {
    const LagrangeNodeHost& host = shape.Host(k);
    if (host.Dimension == 0)
    {
      continue; // a corner: already one of the face's nodes
    }
    bool onFace = true;
    for (int v = 0; v < 8 && onFace; ++v)
    {
      onFace = host.Weights[static_cast<std::size_t>(v)] == 0 ||
               std::find(face.begin(), face.end(), v) != face.end();
    }
    if (onFace)
    {
      nodes.push_back(cellNodes[k]);
    }
  }
  return nodes;
}

} // namespace

std::string CheckBoundaryClassification(const SmoothingMesh& mesh, const MeshPiece* piece)
{
  std::vector<FaceKey> faces;
  for (long long c = 0; c < mesh.NumberOfCells(); ++c)
  {
    const long long* nodes =
      mesh.CellConnectivity.data() + mesh.CellOffsets[static_cast<std::size_t>(c)];
    const std::vector<LocalFace> local = LocalFaces(mesh.CellTypes[static_cast<std::size_t>(c)]);
    for (int f = 0; f < static_cast<int>(local.size()); ++f)
    {
      FaceKey key{ { -1, -1, -1, -1 }, c, f };
      for (int k = 0; k < 4; ++k)
      {
        const int corner = local[static_cast<std::size_t>(f)][static_cast<std::size_t>(k)];
        key.Nodes[static_cast<std::size_t>(k)] = corner < 0 ? -1 : nodes[corner];
      }
      std::sort(key.Nodes.begin(), key.Nodes.end());
      faces.push_back(key);
    }
  }
  std::sort(faces.begin(),
    faces.end(),
    [](const FaceKey& a, const FaceKey& b) { return a.Nodes < b.Nodes; });
  std::vector<unsigned char> reported(static_cast<std::size_t>(mesh.NumberOfNodes()), 0);
  long long count = 0;
  long long firstNode = -1;
  long long firstCell = -1;
  for (std::size_t f = 0; f < faces.size();)
  {
    std::size_t next = f + 1;
    while (next < faces.size() && faces[next].Nodes == faces[f].Nodes)
    {
      ++next;
    }
    if (next - f == 1) // a face of one cell: on the boundary of the mesh
    {
      // Its corners, and the edge and face nodes of a Lagrange cell on it.
      std::vector<long long> onFace(faces[f].Nodes.begin(), faces[f].Nodes.end());
      const ElementType type = mesh.CellTypes[static_cast<std::size_t>(faces[f].Cell)];
      const std::vector<long long> more = HighOrderFaceNodes(
        mesh, faces[f].Cell, LocalFaces(type)[static_cast<std::size_t>(faces[f].Local)]);
      onFace.insert(onFace.end(), more.begin(), more.end());
      for (long long node : onFace)
      {
        const auto n = static_cast<std::size_t>(node);
        if (node < 0 || reported[n] != 0 || mesh.IsFrozen(node) ||
            (piece && !piece->OwnsNode(node)) || mesh.NodeDimension[n] < mesh.Dimension)
        {
          continue;
        }
        reported[n] = 1;
        if (count++ == 0 || node < firstNode)
        {
          firstNode = node;
          firstCell = faces[f].Cell;
        }
      }
    }
    f = next;
  }
  if (count == 0)
  {
    return {};
  }
  std::ostringstream message;
  message << "node " << firstNode << " is classified as interior (CADEntityDimension "
          << mesh.Dimension << ") but lies on the boundary of the mesh ("
          << (mesh.Dimension == 3 ? "a face" : "an edge") << " of cell " << firstCell
          << " belongs to no other cell); a boundary node must be classified on a CAD "
          << (mesh.Dimension == 3 ? "surface, curve or vertex" : "curve or vertex") << " (" << count
          << " such node" << (count > 1 ? "s" : "") << ")";
  return message.str();
}

} // namespace hcs
