#include "hcsGridConversion.h"

#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCellTypes.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <sstream>

namespace hcs
{

namespace
{
// A Lagrange cell of the same order in every direction (VTK's HigherOrderDegrees cell array,
// when present, may give a tensor-product cell one order per direction).
bool IsotropicOrder(vtkDataArray* degrees, vtkIdType c, int dimension)
{
  if (!degrees || degrees->GetNumberOfComponents() < dimension)
  {
    return true;
  }
  for (int k = 1; k < dimension; ++k)
  {
    if (degrees->GetComponent(c, k) != degrees->GetComponent(c, 0))
    {
      return false;
    }
  }
  return true;
}
} // namespace

GridCells ExtractCells(vtkUnstructuredGrid* grid, int dimension)
{
  GridCells cells;
  const vtkIdType n = grid->GetNumberOfCells();
  vtkDataArray* degrees = grid->GetCellData()->GetArray("HigherOrderDegrees");
  cells.Types.reserve(static_cast<std::size_t>(n));
  cells.CellIds.reserve(static_cast<std::size_t>(n));
  cells.Offsets.reserve(static_cast<std::size_t>(n) + 1);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < n; ++c)
  {
    const int vtkType = grid->GetCellType(c);
    ElementType type;
    const bool lagrange = LagrangeElementTypeFromVTKCellType(vtkType, type);
    if (!lagrange && !ElementTypeFromVTKCellType(vtkType, type))
    {
      // Vertices and lines are no elements of the objective: carried along, not reported.
      const int cellDimension = vtkCellTypes::GetDimension(static_cast<unsigned char>(vtkType));
      if (cellDimension >= 2 && (dimension == 0 || cellDimension == dimension))
      {
        ++cells.Unsupported[vtkType];
      }
      else
      {
        ++cells.OtherDimension;
      }
      continue;
    }
    if (dimension != 0 && ElementDimension(type) != dimension)
    {
      ++cells.OtherDimension;
      continue;
    }
    grid->GetCellPoints(c, ids);
    const bool complete = lagrange ? CellOrder(type, ids->GetNumberOfIds()) > 0 &&
                                       IsotropicOrder(degrees, c, ElementDimension(type))
                                   : ids->GetNumberOfIds() == ElementNodeCount(type);
    if (!complete)
    {
      ++cells.Unsupported[vtkType];
      continue;
    }
    bool idsValid = true;
    for (vtkIdType i = 0; i < ids->GetNumberOfIds(); ++i)
    {
      idsValid = idsValid && ids->GetId(i) >= 0 && ids->GetId(i) < grid->GetNumberOfPoints();
    }
    if (!idsValid)
    {
      ++cells.InvalidPointIds;
      continue;
    }
    for (vtkIdType i = 0; i < ids->GetNumberOfIds(); ++i)
    {
      cells.Connectivity.push_back(static_cast<long long>(ids->GetId(i)));
    }
    cells.Types.push_back(type);
    cells.CellIds.push_back(c);
    cells.Offsets.push_back(static_cast<long long>(cells.Connectivity.size()));
  }
  return cells;
}

int HighestCellDimension(vtkUnstructuredGrid* grid)
{
  int highest = 0;
  vtkUnsignedCharArray* types = grid->GetDistinctCellTypesArray();
  for (vtkIdType i = 0; types && i < types->GetNumberOfTuples(); ++i)
  {
    const int d = vtkCellTypes::GetDimension(types->GetValue(i));
    highest = d > highest ? d : highest;
  }
  return highest;
}

namespace
{
// VTK 9.2's vtkCellTypes::GetClassNameFromTypeId swaps the names of types 69 and 70 (and of the
// Bezier 76 and 77): it calls VTK_LAGRANGE_TRIANGLE "vtkLagrangeQuadrilateral".
const char* CellClassName(int type)
{
  switch (type)
  {
    case VTK_LAGRANGE_TRIANGLE:
      return "vtkLagrangeTriangle";
    case VTK_LAGRANGE_QUADRILATERAL:
      return "vtkLagrangeQuadrilateral";
    case VTK_BEZIER_TRIANGLE:
      return "vtkBezierTriangle";
    case VTK_BEZIER_QUADRILATERAL:
      return "vtkBezierQuadrilateral";
    default:
      return vtkCellTypes::GetClassNameFromTypeId(type);
  }
}
} // namespace

std::string DescribeUnsupportedCells(const GridCells& cells)
{
  std::ostringstream out;
  const char* separator = "";
  for (const auto& [type, count] : cells.Unsupported)
  {
    const char* name = CellClassName(type);
    out << separator << count << ' ' << (name ? name : "unknown") << " (type " << type << ')';
    separator = ", ";
  }
  return out.str();
}

std::vector<double> PointsAsDoubles(vtkPoints* points)
{
  std::vector<double> xyz(static_cast<std::size_t>(3 * points->GetNumberOfPoints()));
  vtkDataArray* data = points->GetData();
  for (vtkIdType p = 0; p < points->GetNumberOfPoints(); ++p)
  {
    for (int k = 0; k < 3; ++k)
    {
      xyz[static_cast<std::size_t>(3 * p + k)] = data->GetComponent(p, k);
    }
  }
  return xyz;
}

} // namespace hcs
