#include "hcsGridConversion.h"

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

GridCells ExtractCells(vtkUnstructuredGrid* grid, int dimension)
{
  GridCells cells;
  const vtkIdType n = grid->GetNumberOfCells();
  cells.Types.reserve(static_cast<std::size_t>(n));
  cells.CellIds.reserve(static_cast<std::size_t>(n));
  cells.Offsets.reserve(static_cast<std::size_t>(n) + 1);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < n; ++c)
  {
    const int vtkType = grid->GetCellType(c);
    ElementType type;
    if (!ElementTypeFromVTKCellType(vtkType, type))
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
    if (ids->GetNumberOfIds() != ElementNodeCount(type))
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

std::string DescribeUnsupportedCells(const GridCells& cells)
{
  std::ostringstream out;
  const char* separator = "";
  for (const auto& [type, count] : cells.Unsupported)
  {
    const char* name = vtkCellTypes::GetClassNameFromTypeId(type);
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
