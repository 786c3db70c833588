#include "hcsSmoothingMesh.h"

#include "hcsReferenceElement.h"

#include <array>
#include <cmath>
#include <sstream>

namespace hcs
{

namespace
{
// VTK node order (vtkTriangle, vtkQuad, vtkTetra, vtkHexahedron, vtkWedge, vtkPyramid).
constexpr int TriangleEdges[3][2] = { { 0, 1 }, { 1, 2 }, { 2, 0 } };
constexpr int QuadEdges[4][2] = { { 0, 1 }, { 1, 2 }, { 2, 3 }, { 3, 0 } };
constexpr int TetraEdges[6][2] = { { 0, 1 }, { 1, 2 }, { 2, 0 }, { 0, 3 }, { 1, 3 }, { 2, 3 } };
constexpr int HexEdges[12][2] = { { 0, 1 },
  { 1, 2 },
  { 2, 3 },
  { 3, 0 },
  { 4, 5 },
  { 5, 6 },
  { 6, 7 },
  { 7, 4 },
  { 0, 4 },
  { 1, 5 },
  { 2, 6 },
  { 3, 7 } };
constexpr int WedgeEdges[9][2] = { { 0, 1 },
  { 1, 2 },
  { 2, 0 },
  { 3, 4 },
  { 4, 5 },
  { 5, 3 },
  { 0, 3 },
  { 1, 4 },
  { 2, 5 } };
constexpr int PyramidEdges[8][2] = { { 0, 1 },
  { 1, 2 },
  { 2, 3 },
  { 3, 0 },
  { 0, 4 },
  { 1, 4 },
  { 2, 4 },
  { 3, 4 } };
} // namespace

double IdealMeanEdgeLength(ElementType type)
{
  // Built once per type.
  static const std::array<double, NumberOfElementTypes> lengths = []()
  {
    std::array<double, NumberOfElementTypes> values{};
    for (int t = 0; t < NumberOfElementTypes; ++t)
    {
      const ReferenceElement& ref = ReferenceElement::Get(static_cast<ElementType>(t));
      int count = 0;
      const int(*edges)[2] = ElementEdges(ref.Type(), count);
      const int d = ref.Dimension();
      double sum = 0.0;
      for (int e = 0; e < count; ++e)
      {
        double squared = 0.0;
        for (int k = 0; k < d; ++k)
        {
          const double delta =
            ref.IdealNodes()[edges[e][0] * d + k] - ref.IdealNodes()[edges[e][1] * d + k];
          squared += delta * delta;
        }
        sum += std::sqrt(squared);
      }
      values[static_cast<std::size_t>(t)] = sum / count;
    }
    return values;
  }();
  return lengths[static_cast<std::size_t>(type)];
}

const int (*ElementEdges(ElementType type, int& count))[2]
{
  switch (type)
  {
    case ElementType::Triangle:
      count = 3;
      return TriangleEdges;
    case ElementType::Quadrilateral:
      count = 4;
      return QuadEdges;
    case ElementType::Tetrahedron:
      count = 6;
      return TetraEdges;
    case ElementType::Hexahedron:
      count = 12;
      return HexEdges;
    case ElementType::Wedge:
      count = 9;
      return WedgeEdges;
    case ElementType::Pyramid:
      count = 8;
      return PyramidEdges;
  }
  count = 0;
  return nullptr;
}

std::string ValidateSmoothingMesh(const SmoothingMesh& mesh)
{
  std::ostringstream error;
  if (mesh.Dimension != 2 && mesh.Dimension != 3)
  {
    error << "mesh dimension is " << mesh.Dimension << ", expected 2 or 3";
    return error.str();
  }
  if (mesh.Points.size() % 3 != 0)
  {
    return "Points must hold 3 coordinates per node";
  }
  const auto nodes = static_cast<std::size_t>(mesh.NumberOfNodes());
  const auto cells = static_cast<std::size_t>(mesh.NumberOfCells());
  if (mesh.NodeDimension.size() != nodes || mesh.NodeTag.size() != nodes ||
      mesh.NodeParameters.size() != 2 * nodes)
  {
    return "NodeDimension, NodeTag need one entry per node and NodeParameters two";
  }
  if (!mesh.Frozen.empty() && mesh.Frozen.size() != nodes)
  {
    return "Frozen must be empty or hold one entry per node";
  }
  if (mesh.CellOffsets.size() != cells + 1 || mesh.CellOffsets.front() != 0 ||
      mesh.CellOffsets.back() != static_cast<long long>(mesh.CellConnectivity.size()))
  {
    return "CellOffsets must hold NumberOfCells + 1 entries from 0 to the connectivity size";
  }
  for (std::size_t c = 0; c < cells; ++c)
  {
    const ElementType type = mesh.CellTypes[c];
    const long long count = mesh.CellOffsets[c + 1] - mesh.CellOffsets[c];
    if (CellOrder(type, count) == 0)
    {
      error << "cell " << c << " (" << ElementTypeName(type) << ") has " << count << " nodes";
      return error.str();
    }
    if (ElementDimension(type) != mesh.Dimension)
    {
      error << "cell " << c << " (" << ElementTypeName(type) << ") is not of the mesh dimension "
            << mesh.Dimension;
      return error.str();
    }
    for (long long k = mesh.CellOffsets[c]; k < mesh.CellOffsets[c + 1]; ++k)
    {
      const long long node = mesh.CellConnectivity[static_cast<std::size_t>(k)];
      if (node < 0 || node >= static_cast<long long>(nodes))
      {
        error << "cell " << c << " references node " << node << " out of range";
        return error.str();
      }
    }
  }
  for (std::size_t n = 0; n < nodes; ++n)
  {
    if (mesh.NodeDimension[n] < 0 || mesh.NodeDimension[n] > 3)
    {
      error << "node " << n << " has CAD entity dimension " << mesh.NodeDimension[n];
      return error.str();
    }
    for (int k = 0; k < 3; ++k)
    {
      if (!std::isfinite(mesh.Points[3 * n + k]))
      {
        error << "node " << n << " has a non-finite coordinate";
        return error.str();
      }
    }
  }
  return {};
}

SmoothingTopology SmoothingTopology::Build(const SmoothingMesh& mesh)
{
  SmoothingTopology topology;
  const auto nodes = static_cast<std::size_t>(mesh.NumberOfNodes());
  const auto cells = static_cast<std::size_t>(mesh.NumberOfCells());

  // Counting sort of the connectivity by node: two passes, no per-node containers.
  topology.NodeCellOffsets.assign(nodes + 1, 0);
  for (const long long node : mesh.CellConnectivity)
  {
    ++topology.NodeCellOffsets[static_cast<std::size_t>(node) + 1];
  }
  for (std::size_t n = 0; n < nodes; ++n)
  {
    topology.NodeCellOffsets[n + 1] += topology.NodeCellOffsets[n];
  }
  topology.NodeCells.resize(mesh.CellConnectivity.size());
  topology.NodeLocalIndex.resize(mesh.CellConnectivity.size());
  std::vector<long long> fill(topology.NodeCellOffsets.begin(), topology.NodeCellOffsets.end() - 1);
  for (std::size_t c = 0; c < cells; ++c)
  {
    for (long long k = mesh.CellOffsets[c]; k < mesh.CellOffsets[c + 1]; ++k)
    {
      const auto node =
        static_cast<std::size_t>(mesh.CellConnectivity[static_cast<std::size_t>(k)]);
      const auto slot = static_cast<std::size_t>(fill[node]++);
      topology.NodeCells[slot] = static_cast<long long>(c);
      topology.NodeLocalIndex[slot] = static_cast<std::uint16_t>(k - mesh.CellOffsets[c]);
    }
  }
  for (std::size_t n = 0; n < nodes; ++n)
  {
    const auto valence =
      static_cast<int>(topology.NodeCellOffsets[n + 1] - topology.NodeCellOffsets[n]);
    topology.MaximumValence = valence > topology.MaximumValence ? valence : topology.MaximumValence;
  }

  topology.CellReference.resize(cells);
  for (std::size_t c = 0; c < cells; ++c)
  {
    topology.CellReference[c] = &ReferenceElement::Get(mesh.CellTypes[c],
      CellOrder(mesh.CellTypes[c], mesh.CellOffsets[c + 1] - mesh.CellOffsets[c]));
  }

  // Local size: mean length of the edges of the cells around each node (edges shared by two
  // cells count twice, which only weights the mean; the scale is what matters).
  std::vector<double> sum(nodes, 0.0);
  std::vector<int> count(nodes, 0);
  double totalLength = 0.0;
  long long totalEdges = 0;
  for (std::size_t c = 0; c < cells; ++c)
  {
    int edgeCount = 0;
    const int(*edges)[2] = ElementEdges(mesh.CellTypes[c], edgeCount);
    const long long* cellNodes = mesh.CellConnectivity.data() + mesh.CellOffsets[c];
    double cellSum = 0.0;
    for (int e = 0; e < edgeCount; ++e)
    {
      const double* p = mesh.Points.data() + 3 * cellNodes[edges[e][0]];
      const double* q = mesh.Points.data() + 3 * cellNodes[edges[e][1]];
      cellSum += std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                           (p[2] - q[2]) * (p[2] - q[2]));
    }
    // Every node of the cell (the nodes of a Lagrange cell too: the size is the element's).
    const auto nodeCount = static_cast<int>(mesh.CellOffsets[c + 1] - mesh.CellOffsets[c]);
    totalLength += cellSum;
    totalEdges += edgeCount;
    for (int a = 0; a < nodeCount; ++a)
    {
      const auto node = static_cast<std::size_t>(cellNodes[a]);
      sum[node] += cellSum;
      count[node] += edgeCount;
    }
  }
  const double meanLength = totalEdges > 0 ? totalLength / static_cast<double>(totalEdges) : 1.0;
  const double fallback = meanLength > 0.0 ? meanLength : 1.0;
  topology.LocalSize.resize(nodes);
  for (std::size_t n = 0; n < nodes; ++n)
  {
    const double size = count[n] > 0 ? sum[n] / count[n] : 0.0;
    topology.LocalSize[n] = size > 0.0 ? size : fallback;
  }
  ComputeCellReferenceMeasures(mesh, topology);
  return topology;
}

void ComputeCellReferenceMeasures(const SmoothingMesh& mesh, SmoothingTopology& topology)
{
  const auto cells = static_cast<std::size_t>(mesh.NumberOfCells());
  topology.CellReferenceMeasure.resize(cells);
  for (std::size_t c = 0; c < cells; ++c)
  {
    const ElementType type = mesh.CellTypes[c];
    const long long* cellNodes = mesh.CellConnectivity.data() + mesh.CellOffsets[c];
    double size = 0.0;
    const int corners = ElementNodeCount(type);
    for (int a = 0; a < corners; ++a)
    {
      size += topology.LocalSize[static_cast<std::size_t>(cellNodes[a])];
    }
    const double relative = size / corners / IdealMeanEdgeLength(type);
    topology.CellReferenceMeasure[c] =
      ElementDimension(type) == 2 ? relative * relative : relative * relative * relative;
  }
}

} // namespace hcs
