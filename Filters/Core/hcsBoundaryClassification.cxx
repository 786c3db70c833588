#include "hcsBoundaryClassification.h"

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

// A face by its sorted global nodes (-1 first for fewer than four) and the cell it came from.
struct FaceKey
{
  std::array<long long, 4> Nodes;
  long long Cell;
};

} // namespace

std::string CheckBoundaryClassification(const SmoothingMesh& mesh, const MeshPiece* piece)
{
  std::vector<FaceKey> faces;
  for (long long c = 0; c < mesh.NumberOfCells(); ++c)
  {
    const long long* nodes =
      mesh.CellConnectivity.data() + mesh.CellOffsets[static_cast<std::size_t>(c)];
    for (const LocalFace& local : LocalFaces(mesh.CellTypes[static_cast<std::size_t>(c)]))
    {
      FaceKey key{ { -1, -1, -1, -1 }, c };
      for (int k = 0; k < 4; ++k)
      {
        key.Nodes[static_cast<std::size_t>(k)] =
          local[static_cast<std::size_t>(k)] < 0 ? -1 : nodes[local[static_cast<std::size_t>(k)]];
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
      for (long long node : faces[f].Nodes)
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
