// The MSH element types the pre-scan accepts, with their dimension and node count: the
// pre-scan must know how many node tags follow an element before gmsh reads it.
#pragma once

namespace hcs
{

struct MshElementType
{
  int Type = 0;      ///< gmsh's MSH element type number
  int Dimension = 0; ///< 0 point, 1 line, 2 triangle/quadrilateral, 3 volume
  int Nodes = 0;     ///< node tags per element
};

/// The type, or null for a type the pre-scan does not accept: unknown numbers and gmsh's special
/// elements (polygons, polyhedra, border/child/Xfem elements, one-node "order 0" elements,
/// trihedra), which meshes of a CAD model do not contain.
const MshElementType* FindMshElementType(int type);

} // namespace hcs
