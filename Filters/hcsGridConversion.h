// Conversion between a vtkUnstructuredGrid and the flat cell arrays of the core (hcs::MeshView,
// hcs::SmoothingMesh), shared by the quality filter and the smoother so that both see exactly
// the same cells in the same order.
#pragma once

#include "hcsElementType.h"

#include <vtkType.h>

#include <map>
#include <string>
#include <vector>

class vtkPoints;
class vtkUnstructuredGrid;

namespace hcs
{

/// The supported cells of a grid as CSR arrays, with the grid cell each one came from. The
/// number of nodes of a cell gives its order (hcs::CellOrder): linear cells, or VTK Lagrange
/// cells of order 2..MaximumLagrangeOrder with the same order in every direction.
struct GridCells
{
  std::vector<ElementType> Types;
  std::vector<long long> Offsets{ 0 }; ///< Types.size() + 1 entries
  std::vector<long long> Connectivity; ///< point ids of the grid, VTK node order
  std::vector<vtkIdType> CellIds;      ///< the grid cell of each entry
  /// Cells left out because their type is not supported: VTK cell type id -> count.
  std::map<int, long long> Unsupported;
  /// Cells left out because their dimension was not the requested one.
  long long OtherDimension = 0;
  /// Cells left out because they reference a point id outside the grid (a corrupt file).
  long long InvalidPointIds = 0;
};

/// Gathers the linear triangles, quads, tetrahedra, hexahedra, wedges and pyramids of `grid`,
/// and its Lagrange triangles, quadrilaterals, tetrahedra, hexahedra and wedges (VTK node
/// order, orders 2..MaximumLagrangeOrder; a cell whose point count is no complete element, or
/// whose HigherOrderDegrees cell array gives different orders per direction, is unsupported).
/// With dimension 2 or 3 only cells of that dimension are gathered (the others are counted in
/// OtherDimension; unsupported cells of any dimension land in Unsupported); with 0 all are.
GridCells ExtractCells(vtkUnstructuredGrid* grid, int dimension = 0);

/// Highest dimension among the grid's cells (0 for a grid without cells or only vertices).
int HighestCellDimension(vtkUnstructuredGrid* grid);

/// "12 VTK_QUADRATIC_TETRA, 3 VTK_POLYHEDRON": the unsupported cells of `cells`, for messages.
std::string DescribeUnsupportedCells(const GridCells& cells);

/// The points as 3 doubles each, whatever the precision of `points`.
std::vector<double> PointsAsDoubles(vtkPoints* points);

} // namespace hcs
