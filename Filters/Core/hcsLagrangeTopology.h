// Where the nodes of a Lagrange element sit on its linear element: at a vertex, inside an edge,
// inside a face, or inside the cell; and with which weights of the linear vertices.
//
// Why: degree elevation shares the nodes of an edge or face between the cells around it and
// places them on the CAD entity of that edge or face; the smoother brackets a node on a CAD
// curve between its neighbours along the element edge. Both need, for each node of the
// element, the smallest linear sub-entity that contains it. It is found from the linear shape
// functions at the node: the vertices with a nonzero weight span the node's host entity.
// Integer weights (the linear weights times p^3, exact for every family) make a node's
// identity independent of the cell it is seen from: two cells sharing a face see the same
// (vertex, weight) pairs for each node of that face.
#pragma once

#include "hcsElementType.h"

#include <array>
#include <vector>

namespace hcs
{

/// The vertices of face f of a linear 3D element in VTK's order (vtkTetra, vtkHexahedron,
/// vtkWedge faces); a 2D element has one face, itself. Count: 3 or 4 vertices.
struct LinearFace
{
  int Count = 0;
  std::array<int, 4> Vertices = { 0, 0, 0, 0 };
};
std::vector<LinearFace> LinearElementFaces(ElementType type);

struct LagrangeNodeHost
{
  /// Dimension of the host entity: 0 vertex, 1 edge, 2 face (the interior of a 2D element is
  /// its face), 3 cell interior.
  int Dimension = 0;
  /// Index of the vertex, of the edge (ElementEdges order) or of the face (LinearElementFaces);
  /// 0 for a cell interior.
  int Index = 0;
  /// Weight of each linear vertex at the node times p^3 (integers; they sum to p^3).
  std::array<int, 8> Weights = { 0, 0, 0, 0, 0, 0, 0, 0 };
};

/// The element's node hosts and edge chains, computed once per family and order.
class LagrangeTopology
{
public:
  /// Shared, immutable topology of a family and order (order 1 too). Thread-safe.
  static const LagrangeTopology& Get(ElementType type, int order);

  LagrangeTopology(ElementType type, int order);

  ElementType Type() const { return Type_; }
  int Order() const { return Order_; }
  int NumberOfNodes() const { return static_cast<int>(Hosts_.size()); }
  int NumberOfVertices() const { return ElementNodeCount(Type_); }
  const LagrangeNodeHost& Host(int node) const { return Hosts_[static_cast<std::size_t>(node)]; }

  /// For linear edge e (ElementEdges order, from its first to its second vertex): the local
  /// nodes along it, both vertices included (p + 1 nodes), in order along the edge.
  const std::vector<int>& EdgeChain(int e) const { return Chains_[static_cast<std::size_t>(e)]; }
  int NumberOfEdges() const { return static_cast<int>(Chains_.size()); }

private:
  ElementType Type_;
  int Order_;
  std::vector<LagrangeNodeHost> Hosts_;
  std::vector<std::vector<int>> Chains_;
};

} // namespace hcs
