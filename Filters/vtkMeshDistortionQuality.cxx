#include "vtkMeshDistortionQuality.h"

#include "hcsControllerCommunicator.h"
#include "hcsGridConversion.h"
#include "hcsMeshQuality.h"
#include "hcsPieceQuality.h"

#include <vtkCellData.h>
#include <vtkDataSetAttributes.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkMultiProcessController.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkMeshDistortionQuality);
vtkCxxSetObjectMacro(vtkMeshDistortionQuality, Controller, vtkMultiProcessController);

namespace
{

constexpr double NaN = std::numeric_limits<double>::quiet_NaN();

// Order of the statistics components / table columns (the columns of the paper's Table 1).
constexpr std::array<const char*, 7> StatisticsNames = { "Count",
  "Inverted",
  "Minimum",
  "Maximum",
  "Mean",
  "StandardDeviation",
  "MinimumScaledJacobian" };

// A set without cells has no minimum, mean... : NaN rather than a misleading 0.
std::array<double, 7> StatisticsValues(const hcs::QualityStatistics& s)
{
  if (s.Count == 0)
  {
    return { 0.0, 0.0, NaN, NaN, NaN, NaN, NaN };
  }
  return { static_cast<double>(s.Count),
    static_cast<double>(s.Inverted),
    s.Minimum,
    s.Maximum,
    s.Mean,
    s.StandardDeviation,
    s.MinimumScaledJacobian };
}

vtkSmartPointer<vtkDoubleArray> StatisticsArray(const std::string& name,
  const hcs::QualityStatistics& s)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name.c_str());
  array->SetNumberOfComponents(static_cast<int>(StatisticsNames.size()));
  for (std::size_t k = 0; k < StatisticsNames.size(); ++k)
  {
    array->SetComponentName(static_cast<vtkIdType>(k), StatisticsNames[k]);
  }
  const std::array<double, 7> values = StatisticsValues(s);
  array->InsertNextTuple(values.data());
  return array;
}

vtkSmartPointer<vtkDoubleArray> CellArray(const char* name, vtkIdType n, double value)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfTuples(n);
  array->Fill(value);
  return array;
}

// Diagonal of the bounding box of the nodes of the 2D cells: the length the plane distance is
// compared with (3D cells of a mixed grid do not tell how flat the surface part is).
double SurfaceBoundingBoxDiagonal(const hcs::MeshView& mesh)
{
  double lo[3] = { std::numeric_limits<double>::infinity(),
    std::numeric_limits<double>::infinity(),
    std::numeric_limits<double>::infinity() };
  double hi[3] = { -lo[0], -lo[1], -lo[2] };
  bool any = false;
  for (long long c = 0; c < mesh.NumberOfCells; ++c)
  {
    if (hcs::ElementDimension(mesh.Types[c]) != 2)
    {
      continue;
    }
    for (long long k = mesh.Offsets[c]; k < mesh.Offsets[c + 1]; ++k)
    {
      const double* p = mesh.Points + 3 * mesh.Connectivity[k];
      for (int d = 0; d < 3; ++d)
      {
        lo[d] = std::min(lo[d], p[d]);
        hi[d] = std::max(hi[d], p[d]);
      }
      any = true;
    }
  }
  if (!any)
  {
    return 0.0;
  }
  return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                   (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

} // namespace

vtkMeshDistortionQuality::vtkMeshDistortionQuality()
{
  this->SetNumberOfOutputPorts(2);
  this->SetProgressText("Mesh Distortion Quality"); // ParaView's progress bar: the menu label
  this->SetController(vtkMultiProcessController::GetGlobalController());
}

vtkMeshDistortionQuality::~vtkMeshDistortionQuality()
{
  this->SetController(nullptr);
}

void vtkMeshDistortionQuality::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Delta: " << this->Delta << "\n";
  os << indent << "CellDimension: " << this->CellDimension << "\n";
  os << indent << "Controller: " << this->Controller << "\n";
}

int vtkMeshDistortionQuality::FillOutputPortInformation(int port, vtkInformation* info)
{
  if (port == 1)
  {
    info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkTable");
    return 1;
  }
  return this->Superclass::FillOutputPortInformation(port, info);
}

int vtkMeshDistortionQuality::RequestData(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::GetData(inputVector[0], 0);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  vtkTable* table = vtkTable::GetData(outputVector, 1);
  if (!input || !output || !table)
  {
    vtkErrorMacro("Missing input or output data object.");
    return 0;
  }
  this->UpdateProgress(0.0);

  // Shallow copy: the new arrays go to the output's own attribute containers, the input is
  // never touched.
  output->ShallowCopy(input);
  const vtkIdType numberOfCells = input->GetNumberOfCells();
  // The other ranks' cells count in the statistics and the 2D frame (collective).
  hcs::ControllerCommunicator communicator(this->Controller);
  hcs::MeshPiece ranks;
  ranks.Communicator = &communicator;
  const hcs::PieceCollectives collectives(communicator.NumberOfPieces() > 1 ? &ranks : nullptr);

  const hcs::GridCells cells =
    hcs::ExtractCells(input, this->CellDimension == 1 ? 0 : this->CellDimension);
  if (!cells.Unsupported.empty())
  {
    vtkWarningMacro(
      "Cells of unsupported type get NaN quality: " << hcs::DescribeUnsupportedCells(cells) << ".");
  }
  if (cells.InvalidPointIds > 0)
  {
    vtkWarningMacro(<< cells.InvalidPointIds
                    << " cells reference point ids outside the grid (a corrupt input): they get "
                       "NaN quality.");
  }
  const std::vector<double> points =
    input->GetPoints() ? hcs::PointsAsDoubles(input->GetPoints()) : std::vector<double>();

  hcs::MeshView mesh;
  mesh.Types = cells.Types.data();
  mesh.Offsets = cells.Offsets.data();
  mesh.Connectivity = cells.Connectivity.data();
  mesh.NumberOfCells = static_cast<long long>(cells.Types.size());
  mesh.Points = points.data();
  mesh.NumberOfPoints = static_cast<long long>(points.size() / 3);

  // Ghost cells (copies of other ranks' cells) are measured but not counted.
  std::vector<unsigned char> counted(cells.CellIds.size(), 1);
  if (vtkUnsignedCharArray* ghosts = input->GetCellGhostArray())
  {
    for (std::size_t i = 0; i < cells.CellIds.size(); ++i)
    {
      counted[i] =
        (ghosts->GetValue(cells.CellIds[i]) & vtkDataSetAttributes::DUPLICATECELL) ? 0 : 1;
    }
  }
  bool has2D = std::any_of(cells.Types.begin(),
    cells.Types.end(),
    [](hcs::ElementType type) { return hcs::ElementDimension(type) == 2; });
  has2D = collectives.Maximum(has2D ? 1.0 : 0.0) > 0.0;
  if (has2D)
  {
    // One frame for the whole surface part keeps flipped cells detectable; a curved surface has
    // no such frame and each cell is then measured in its own plane.
    hcs::PiecePlanarFrame(mesh, counted.data(), collectives, mesh.Frame);
    const double tolerance = 1e-6 * collectives.Maximum(SurfaceBoundingBoxDiagonal(mesh));
    if (hcs::PieceMaximumPlaneDistance(mesh, mesh.Frame, collectives) > tolerance)
    {
      mesh.PerCellPlanarFrames = true;
      vtkWarningMacro("The 2D cells do not lie in one plane: each is measured in its own plane, "
                      "so inverted 2D cells cannot be detected on a curved surface mesh.");
    }
  }

  const hcs::MeshQuality quality = hcs::EvaluateMeshQuality(mesh, this->Delta);
  this->UpdateProgress(0.8);
  // A measured cell whose quality is NaN (a point that is not finite, or so far out that the
  // Jacobian overflows) must not pass for a result: the statistics would hide it.
  long long undefined = 0;
  for (std::size_t i = 0; i < cells.CellIds.size(); ++i)
  {
    undefined += counted[i] && std::isnan(quality.Quality[i]);
  }
  undefined = collectives.Sum(undefined);
  if (undefined > 0 && communicator.Piece() == 0) // once, not once per rank
  {
    vtkWarningMacro(<< undefined
                    << " cells have no defined quality (NaN): a point coordinate that is not "
                       "finite, or too large for the cell to be measured.");
  }

  auto qualityArray = CellArray("Quality", numberOfCells, NaN);
  auto distortionArray = CellArray("Distortion", numberOfCells, NaN);
  auto scaledJacobianArray = CellArray("MinimumScaledJacobian", numberOfCells, NaN);
  vtkNew<vtkUnsignedCharArray> invertedArray;
  invertedArray->SetName("Inverted");
  invertedArray->SetNumberOfTuples(numberOfCells);
  invertedArray->Fill(0);
  for (std::size_t i = 0; i < cells.CellIds.size(); ++i)
  {
    const vtkIdType c = cells.CellIds[i];
    qualityArray->SetValue(c, quality.Quality[i]);
    distortionArray->SetValue(c, quality.Distortion[i]);
    scaledJacobianArray->SetValue(c, quality.MinimumScaledJacobian[i]);
    invertedArray->SetValue(c, quality.Inverted[i]);
  }
  vtkCellData* cellData = output->GetCellData();
  // The active scalars: ParaView colours the output by Quality, as after its own Mesh Quality.
  cellData->SetScalars(qualityArray);
  cellData->AddArray(distortionArray);
  cellData->AddArray(invertedArray);
  cellData->AddArray(scaledJacobianArray);

  // Statistics from the per-cell values written above, so that the table always describes the
  // Quality array (with Delta > 0 as well).
  std::array<std::vector<double>, hcs::NumberOfElementTypes + 1> typeQuality, typeScaledJacobian;
  std::array<std::vector<unsigned char>, hcs::NumberOfElementTypes + 1> typeInverted;
  for (std::size_t i = 0; i < cells.Types.size(); ++i)
  {
    // Per type, and all cells in the last entry.
    for (const int t : { static_cast<int>(cells.Types[i]), hcs::NumberOfElementTypes })
    {
      if (counted[i])
      {
        typeQuality[t].push_back(quality.Quality[i]);
        typeScaledJacobian[t].push_back(quality.MinimumScaledJacobian[i]);
        typeInverted[t].push_back(quality.Inverted[i]);
      }
    }
  }
  std::vector<std::string> rowNames;
  std::vector<hcs::QualityStatistics> rows;
  for (int t = 0; t <= hcs::NumberOfElementTypes; ++t)
  {
    // Every rank computes every row: the types present anywhere have rows everywhere.
    const hcs::QualityStatistics row = hcs::PieceQualityStatistics(typeQuality[t].data(),
      typeScaledJacobian[t].data(),
      typeInverted[t].data(),
      static_cast<long long>(typeQuality[t].size()),
      collectives);
    if (row.Count == 0 && t < hcs::NumberOfElementTypes)
    {
      continue;
    }
    rowNames.emplace_back(t < hcs::NumberOfElementTypes
                            ? hcs::ElementTypeName(static_cast<hcs::ElementType>(t))
                            : "All");
    rows.push_back(row);
  }

  vtkFieldData* fieldData = output->GetFieldData();
  for (std::size_t r = 0; r < rows.size(); ++r)
  {
    const std::string prefix = r + 1 == rows.size() ? std::string("AllCells") : rowNames[r];
    fieldData->AddArray(StatisticsArray(prefix + "QualityStatistics", rows[r]));
  }

  // The table's rows on one rank only: ParaView shows the ranks' tables one after the other.
  const bool tableRows = communicator.Piece() == 0;
  vtkNew<vtkStringArray> typeColumn;
  typeColumn->SetName("CellType");
  for (std::size_t r = 0; tableRows && r < rowNames.size(); ++r)
  {
    typeColumn->InsertNextValue(rowNames[r]);
  }
  table->AddColumn(typeColumn);
  for (std::size_t k = 0; k < StatisticsNames.size(); ++k)
  {
    vtkNew<vtkDoubleArray> column;
    column->SetName(StatisticsNames[k]);
    for (std::size_t r = 0; tableRows && r < rows.size(); ++r)
    {
      column->InsertNextValue(StatisticsValues(rows[r])[k]);
    }
    table->AddColumn(column);
  }

  this->UpdateProgress(1.0);
  return 1;
}
