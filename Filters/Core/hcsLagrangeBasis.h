// Complete Lagrange elements of every family and order, in VTK's node order.
//
// Nodes sit on the equispaced lattice of the master element (VTK's parametric coordinates:
// unit simplex, unit square / cube, unit wedge): node n has integer lattice coordinates
// (i, j, k) and master coordinates (i, j, k) / p. The order of the nodes is VTK's
// (vtkLagrangeTriangle, ...Quadrilateral, ...Tetra, ...Hexahedron, ...Wedge of VTK 9.2), which
// Testing/VTK checks point by point against VTK's own cells:
//   all families   vertices first (as the linear cell), then the nodes inside the edges (each
//                  edge from its first to its second vertex, edges in the linear cell's order,
//                  except that the hexahedron's vertical edges come 0-4, 1-5, 2-6, 3-7 and the
//                  quadrilateral's third edge runs 3 -> 2), then inside the faces, then inside
//                  the cell;
//   triangle       interior: the triangle of order p - 3 inside, recursively;
//   tetrahedron    faces (0,1,3), (2,3,1), (0,3,2), (0,2,1), each an order p - 3 triangle whose
//                  first corner is next to the first listed vertex; interior: the order p - 4
//                  tetrahedron inside, recursively;
//   quad, hex      faces and interior in lexicographic order (first index fastest); hex faces
//                  i = 0, i = p, j = 0, j = p, k = 0, k = p;
//   wedge          faces: the two triangles (rows of the triangle lattice, first index
//                  fastest), then the quadrilaterals (0,1,4,3), (1,2,5,4), (2,0,3,5), each along
//                  its bottom edge fastest; interior: triangle rows fastest, then the layers.
// Shape functions: products of 1D Lagrange polynomials on equispaced points for the tensor
// directions, Silvester's products of barycentric factors for the simplices, and the product
// of the two for the wedge.
#pragma once

#include "hcsElementType.h"

#include <array>
#include <vector>

namespace hcs
{

/// Integer lattice coordinates of the nodes of the element (VTK order). The third coordinate is
/// 0 for the 2D families. Supports every family but the pyramid, orders 1..MaximumLagrangeOrder
/// (order 1: the linear element's nodes).
std::vector<std::array<int, 3>> LagrangeLattice(ElementType type, int order);

/// Values and derivatives of the 1D Lagrange polynomials of order p on the equispaced points
/// j / p of [0, 1] at x: L[j], dL[j] for j = 0..p (either may be null).
void LagrangePolynomials1D(int p, double x, double* L, double* dL);

/// The shape functions of one Lagrange element.
class LagrangeBasis
{
public:
  LagrangeBasis(ElementType type, int order);

  ElementType Type() const { return Type_; }
  int Order() const { return Order_; }
  int Dimension() const { return Dimension_; }
  int NumberOfNodes() const { return static_cast<int>(Lattice_.size()); }
  const std::vector<std::array<int, 3>>& Lattice() const { return Lattice_; }

  /// Master coordinates of node n (Dimension doubles).
  void MasterNode(int n, double* xi) const;

  /// Shape functions N (NumberOfNodes doubles, may be null) and their master gradients dN
  /// (node-major, NumberOfNodes * Dimension doubles, may be null) at master point xi.
  void Evaluate(const double* xi, double* N, double* dN) const;

private:
  void EvaluateSimplex(const double* xi, double* N, double* dN) const;
  void EvaluateTensor(const double* xi, double* N, double* dN) const;
  void EvaluateWedge(const double* xi, double* N, double* dN) const;

  ElementType Type_;
  int Order_;
  int Dimension_;
  std::vector<std::array<int, 3>> Lattice_;
  /// Wedge only: for each node, the index of its (i, j) in the triangle basis of the same order.
  std::vector<int> WedgeTriangleIndex_;
  std::vector<std::array<int, 3>> TriangleLattice_;
};

} // namespace hcs
