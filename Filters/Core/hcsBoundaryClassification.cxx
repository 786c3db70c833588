#include "hcsBoundaryClassification.h"

#include "hcsLagrangeTopology.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <vector>

namespace hcs
{

namespace
{

// The faces of a linear volume cell (local node indices, -1 pads a triangle), or the edges of a
// 2D cell; the orientation does not matter here. A fixed table per type: the check reads it once
// per cell and must not allocate there.
using LocalFace = std::array<int, 4>;

struct FaceTable
{
  int Count = 0;
  LocalFace Faces[6];
};

FaceTable LocalFaces(ElementType type)
{
  FaceTable table;
  auto add = [&table](std::initializer_list<LocalFace> faces)
  {
    for (const LocalFace& face : faces)
    {
      table.Faces[table.Count++] = face;
    }
  };
  switch (type)
  {
    case ElementType::Tetrahedron:
      add({ { 0, 1, 3, -1 }, { 1, 2, 3, -1 }, { 2, 0, 3, -1 }, { 0, 2, 1, -1 } });
      break;
    case ElementType::Hexahedron:
      add({ { 0, 4, 7, 3 },
        { 1, 2, 6, 5 },
        { 0, 1, 5, 4 },
        { 3, 7, 6, 2 },
        { 0, 3, 2, 1 },
        { 4, 5, 6, 7 } });
      break;
    case ElementType::Wedge:
      add({ { 0, 1, 2, -1 }, { 3, 5, 4, -1 }, { 0, 3, 4, 1 }, { 1, 4, 5, 2 }, { 2, 5, 3, 0 } });
      break;
    case ElementType::Pyramid:
      add({ { 0, 3, 2, 1 }, { 0, 1, 4, -1 }, { 1, 2, 4, -1 }, { 2, 3, 4, -1 }, { 3, 0, 4, -1 } });
      break;
    case ElementType::Triangle:
    case ElementType::Quadrilateral:
    {
      int count = 0;
      const int(*edges)[2] = ElementEdges(type, count);
      for (int e = 0; e < count; ++e)
      {
        add({ { edges[e][0], edges[e][1], -1, -1 } });
      }
      break;
    }
  }
  return table;
}

// A face by its sorted global corner nodes (-1 first for fewer than four), the cell it came
// from and its index in that cell's FaceTable (a boundary face's Lagrange nodes are found from
// them). Index: 32 bits when the mesh has fewer than 2^31 nodes and cells (24 bytes a face
// instead of 48).
template<class Index>
struct FaceKey
{
  std::array<Index, 4> Nodes;
  Index Cell;
  int Local;
};

// Calls visit(key, smallest corner) for every face of every cell, in cell order.
template<class Index, class Visit>
void ForEachFace(const SmoothingMesh& mesh, const FaceTable* tables, const Visit& visit)
{
  for (long long c = 0; c < mesh.NumberOfCells(); ++c)
  {
    const long long* nodes =
      mesh.CellConnectivity.data() + mesh.CellOffsets[static_cast<std::size_t>(c)];
    const FaceTable& table = tables[static_cast<int>(mesh.CellTypes[static_cast<std::size_t>(c)])];
    for (int f = 0; f < table.Count; ++f)
    {
      FaceKey<Index> key{ {}, static_cast<Index>(c), f };
      int size = 0;
      for (std::size_t k = 0; k < 4; ++k)
      {
        const int local = table.Faces[f][k];
        key.Nodes[k] = local < 0 ? Index(-1) : static_cast<Index>(nodes[local]);
        size += local < 0 ? 0 : 1;
      }
      std::sort(key.Nodes.begin(), key.Nodes.end());
      visit(key, static_cast<std::size_t>(key.Nodes[static_cast<std::size_t>(4 - size)]));
    }
  }
}

// The nodes of a Lagrange cell of order > 1 that lie on one of its linear faces (or edges, for
// a 2D cell) besides the corners: its edge and face nodes there. A node lies on the face when
// every linear vertex it depends on (a nonzero weight of its host) is a corner of the face.
// Appends them to `nodes`.
void AppendHighOrderFaceNodes(const SmoothingMesh& mesh,
  long long cell,
  const LocalFace& face,
  std::vector<long long>& nodes)
{
  const auto c = static_cast<std::size_t>(cell);
  const ElementType type = mesh.CellTypes[c];
  const long long count = mesh.CellOffsets[c + 1] - mesh.CellOffsets[c];
  const int order = CellOrder(type, count);
  if (order <= 1)
  {
    return;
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
}

// What the check found: the misclassified nodes counted once each, the smallest of them and the
// smallest cell with a boundary face through it (the same whatever the passes).
struct Finding
{
  std::vector<unsigned char> Reported;
  long long Count = 0;
  long long FirstNode = -1;
  long long FirstCell = -1;

  void Add(long long node, long long cell)
  {
    if (FirstNode < 0 || node < FirstNode)
    {
      FirstNode = node;
      FirstCell = cell;
    }
    else if (node == FirstNode)
    {
      FirstCell = std::min(FirstCell, cell);
    }
    unsigned char& seen = Reported[static_cast<std::size_t>(node)];
    Count += seen == 0 ? 1 : 0;
    seen = 1;
  }
};

// Why passes: the faces of a large mesh sorted at once took more memory than the mesh itself
// (3.9M faces of 40 bytes on the 1M-tet propeller, the smoother's transient peak). A face and
// its twin have the same smallest corner, so the faces can be paired one range of smallest
// corners at a time; each pass holds at most facesPerPass faces (or the faces of one node).
template<class Index>
Finding Check(const SmoothingMesh& mesh, const MeshPiece* piece, std::size_t facesPerPass)
{
  FaceTable tables[NumberOfElementTypes];
  for (int t = 0; t < NumberOfElementTypes; ++t)
  {
    tables[t] = LocalFaces(static_cast<ElementType>(t));
  }
  const auto nodeCount = static_cast<std::size_t>(mesh.NumberOfNodes());
  std::vector<std::uint32_t> facesOfNode(nodeCount, 0); // faces by their smallest corner
  ForEachFace<Index>(
    mesh, tables, [&](const FaceKey<Index>&, std::size_t smallest) { ++facesOfNode[smallest]; });

  Finding finding;
  finding.Reported.assign(nodeCount, 0);
  std::vector<FaceKey<Index>> faces;
  std::vector<long long> onFace;
  for (std::size_t low = 0; low < nodeCount;)
  {
    std::size_t high = low;
    std::size_t size = 0;
    while (high < nodeCount && (high == low || size + facesOfNode[high] <= facesPerPass))
    {
      size += facesOfNode[high++];
    }
    faces.clear();
    faces.reserve(size);
    ForEachFace<Index>(mesh,
      tables,
      [&](const FaceKey<Index>& key, std::size_t smallest)
      {
        if (smallest >= low && smallest < high)
        {
          faces.push_back(key);
        }
      });
    std::sort(faces.begin(),
      faces.end(),
      [](const FaceKey<Index>& a, const FaceKey<Index>& b) { return a.Nodes < b.Nodes; });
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
        const auto cell = static_cast<long long>(faces[f].Cell);
        const FaceTable& table =
          tables[static_cast<int>(mesh.CellTypes[static_cast<std::size_t>(cell)])];
        onFace.assign(faces[f].Nodes.begin(), faces[f].Nodes.end());
        AppendHighOrderFaceNodes(mesh, cell, table.Faces[faces[f].Local], onFace);
        for (long long node : onFace)
        {
          if (node >= 0 && !mesh.IsFrozen(node) && !(piece && !piece->OwnsNode(node)) &&
              mesh.NodeDimension[static_cast<std::size_t>(node)] >= mesh.Dimension)
          {
            finding.Add(node, cell);
          }
        }
      }
      f = next;
    }
    low = high;
  }
  return finding;
}

} // namespace

std::string CheckBoundaryClassification(const SmoothingMesh& mesh,
  const MeshPiece* piece,
  std::size_t facesPerPass)
{
  if (facesPerPass == 0)
  {
    // 2^21 faces (48 MiB of 32-bit keys), or 3/4 of a face per cell for very large meshes (at
    // most about eight passes).
    const auto cells = static_cast<std::size_t>(mesh.NumberOfCells());
    facesPerPass = std::max<std::size_t>(std::size_t(1) << 21, 6 * cells / 8);
  }
  const long long small = std::numeric_limits<std::int32_t>::max();
  const Finding finding = mesh.NumberOfNodes() < small && mesh.NumberOfCells() < small
                            ? Check<std::int32_t>(mesh, piece, facesPerPass)
                            : Check<long long>(mesh, piece, facesPerPass);
  if (finding.Count == 0)
  {
    return {};
  }
  std::ostringstream message;
  message << "node " << finding.FirstNode << " is classified as interior (CADEntityDimension "
          << mesh.Dimension << ") but lies on the boundary of the mesh ("
          << (mesh.Dimension == 3 ? "a face" : "an edge") << " of cell " << finding.FirstCell
          << " belongs to no other cell); a boundary node must be classified on a CAD "
          << (mesh.Dimension == 3 ? "surface, curve or vertex" : "curve or vertex") << " ("
          << finding.Count << " such node" << (finding.Count > 1 ? "s" : "") << ")";
  return message.str();
}

} // namespace hcs
