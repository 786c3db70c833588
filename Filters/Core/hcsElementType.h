// Element types the distortion measure supports, and their mapping from VTK cell type ids.
// The ids are plain ints so that the core stays free of VTK headers; the values are the ones
// of vtkCellType.h (VTK_TRIANGLE = 5, VTK_QUAD = 9, VTK_TETRA = 10, VTK_HEXAHEDRON = 12,
// VTK_WEDGE = 13, VTK_PYRAMID = 14) and are checked against VTK in Testing/VTK.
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

/// Maps a VTK cell type id to an element type. Returns false (and leaves `out` untouched) for
/// any other cell type, including quadratic and Lagrange cells, which are not supported yet.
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

} // namespace hcs
