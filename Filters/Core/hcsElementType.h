// Element types the distortion measure supports, and their mapping from VTK cell type ids.
// The ids are plain ints so that the core stays free of VTK headers; the values are the ones
// of vtkCellType.h (VTK_TRIANGLE = 5, VTK_QUAD = 9, VTK_TETRA = 10, VTK_HEXAHEDRON = 12,
// VTK_WEDGE = 13, VTK_PYRAMID = 14; VTK_LAGRANGE_TRIANGLE = 69 .. VTK_LAGRANGE_WEDGE = 73)
// and are checked against VTK in Testing/VTK.
//
// An element is a family (ElementType) and a polynomial order: order 1 is the linear element
// of the family, order p >= 2 the complete Lagrange element of VTK (equispaced nodes, VTK's
// node order, see hcsLagrangeBasis.h). Pyramids are linear only.
#pragma once

#include <cstdint>

namespace hcs
{

enum class ElementType : std::uint8_t
{
  Triangle,
  Quadrilateral,
  Tetrahedron,
  Hexahedron,
  Wedge,
  Pyramid
};

/// Number of element types (for per-type tables such as quality statistics).
constexpr int NumberOfElementTypes = 6;

/// Topological dimension: 2 for triangles and quadrilaterals, 3 otherwise.
constexpr int ElementDimension(ElementType type)
{
  return (type == ElementType::Triangle || type == ElementType::Quadrilateral) ? 2 : 3;
}

/// Number of nodes of the linear element.
constexpr int ElementNodeCount(ElementType type)
{
  switch (type)
  {
    case ElementType::Triangle:
      return 3;
    case ElementType::Quadrilateral:
      return 4;
    case ElementType::Tetrahedron:
      return 4;
    case ElementType::Hexahedron:
      return 8;
    case ElementType::Wedge:
      return 6;
    case ElementType::Pyramid:
      return 5;
  }
  return 0;
}

/// Human-readable name ("Triangle", "Quadrilateral", ...), used for statistics array names.
constexpr const char* ElementTypeName(ElementType type)
{
  switch (type)
  {
    case ElementType::Triangle:
      return "Triangle";
    case ElementType::Quadrilateral:
      return "Quadrilateral";
    case ElementType::Tetrahedron:
      return "Tetrahedron";
    case ElementType::Hexahedron:
      return "Hexahedron";
    case ElementType::Wedge:
      return "Wedge";
    case ElementType::Pyramid:
      return "Pyramid";
  }
  return "Unknown";
}

/// VTK cell type id of an element type.
constexpr int VTKCellTypeFromElementType(ElementType type)
{
  switch (type)
  {
    case ElementType::Triangle:
      return 5;
    case ElementType::Quadrilateral:
      return 9;
    case ElementType::Tetrahedron:
      return 10;
    case ElementType::Hexahedron:
      return 12;
    case ElementType::Wedge:
      return 13;
    case ElementType::Pyramid:
      return 14;
  }
  return 0;
}

/// Maps a VTK cell type id of a LINEAR cell to an element type. Returns false (and leaves `out`
/// untouched) for any other cell type (Lagrange cells: LagrangeElementTypeFromVTKCellType).
inline bool ElementTypeFromVTKCellType(int vtkType, ElementType& out)
{
  switch (vtkType)
  {
    case 5:
      out = ElementType::Triangle;
      return true;
    case 9:
      out = ElementType::Quadrilateral;
      return true;
    case 10:
      out = ElementType::Tetrahedron;
      return true;
    case 12:
      out = ElementType::Hexahedron;
      return true;
    case 13:
      out = ElementType::Wedge;
      return true;
    case 14:
      out = ElementType::Pyramid;
      return true;
    default:
      return false;
  }
}

/// Highest Lagrange order the core supports. The quadrature of a degree-p hexahedron has
/// ceil(3p/2)^3 points and the reference element stores (p+1)^3 gradients at each of them; at
/// order 6 that is 729 points and 6 MB, beyond it the tables grow past any practical use.
constexpr int MaximumLagrangeOrder = 6;

/// The largest number of nodes of a supported element: the hexahedron of the highest order
/// (buffers for one element's coordinates are sized by it).
constexpr int MaximumElementNodeCount =
  (MaximumLagrangeOrder + 1) * (MaximumLagrangeOrder + 1) * (MaximumLagrangeOrder + 1);

/// Number of nodes of the element of a family and order (order 1: ElementNodeCount). 0 for a
/// pyramid of order > 1 or an order outside 1..MaximumLagrangeOrder.
constexpr int LagrangeNodeCount(ElementType type, int order)
{
  if (order == 1)
  {
    return ElementNodeCount(type);
  }
  if (order < 1 || order > MaximumLagrangeOrder)
  {
    return 0;
  }
  const int p = order;
  switch (type)
  {
    case ElementType::Triangle:
      return (p + 1) * (p + 2) / 2;
    case ElementType::Quadrilateral:
      return (p + 1) * (p + 1);
    case ElementType::Tetrahedron:
      return (p + 1) * (p + 2) * (p + 3) / 6;
    case ElementType::Hexahedron:
      return (p + 1) * (p + 1) * (p + 1);
    case ElementType::Wedge:
      return (p + 1) * (p + 1) * (p + 2) / 2;
    case ElementType::Pyramid:
      return 0;
  }
  return 0;
}

/// The order whose complete Lagrange element of the family has `count` nodes, or 0 if none
/// (VTK's 7-node triangle, 15-node tetrahedron and 21-node wedge are not complete elements).
constexpr int LagrangeOrderFromNodeCount(ElementType type, int count)
{
  for (int p = 1; p <= MaximumLagrangeOrder; ++p)
  {
    if (LagrangeNodeCount(type, p) == count)
    {
      return p;
    }
  }
  return 0;
}

/// The order of a cell of a family with `count` nodes: 1 for the linear element, p for the
/// complete Lagrange element of order p, 0 when no element of the family has that many nodes.
/// (The node count determines the order: it grows strictly with p in every family.)
constexpr int CellOrder(ElementType type, long long count)
{
  return count > 0 && count < 100000 ? LagrangeOrderFromNodeCount(type, static_cast<int>(count))
                                     : 0;
}

/// VTK cell type id of the Lagrange cell of a family (VTK_LAGRANGE_TRIANGLE = 69, ...,
/// VTK_LAGRANGE_WEDGE = 73, VTK_LAGRANGE_PYRAMID = 74).
constexpr int VTKLagrangeCellTypeFromElementType(ElementType type)
{
  switch (type)
  {
    case ElementType::Triangle:
      return 69;
    case ElementType::Quadrilateral:
      return 70;
    case ElementType::Tetrahedron:
      return 71;
    case ElementType::Hexahedron:
      return 72;
    case ElementType::Wedge:
      return 73;
    case ElementType::Pyramid:
      return 74;
  }
  return 0;
}

/// Maps a VTK Lagrange cell type id (69..73) to its family. Returns false for any other id,
/// including VTK_LAGRANGE_PYRAMID (no high-order pyramid is supported).
inline bool LagrangeElementTypeFromVTKCellType(int vtkType, ElementType& out)
{
  switch (vtkType)
  {
    case 69:
      out = ElementType::Triangle;
      return true;
    case 70:
      out = ElementType::Quadrilateral;
      return true;
    case 71:
      out = ElementType::Tetrahedron;
      return true;
    case 72:
      out = ElementType::Hexahedron;
      return true;
    case 73:
      out = ElementType::Wedge;
      return true;
    default:
      return false;
  }
}

} // namespace hcs
