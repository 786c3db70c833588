#include "vtkCADDegreeElevation.h"

#include "hcsClassificationArrays.h"
#include "hcsDegreeElevation.h"
#include "hcsGridConversion.h"
#include "hcsNodeClassification.h"
#include "hcsOCCTModel.h"
#include "hcsSmoothingMesh.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkIdList.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>

vtkStandardNewMacro(vtkCADDegreeElevation);

namespace
{
// The output grid's point data: the classification of every node, and every other input
// point array interpolated at the new nodes from their sources.
void WritePointData(vtkUnstructuredGrid* input,
  const hcs::DegreeElevationResult& elevated,
  const char* names[3],
  vtkUnstructuredGrid* output)
{
  const hcs::SmoothingMesh& mesh = elevated.Mesh;
  const vtkIdType nodes = mesh.NumberOfNodes();
  vtkPointData* in = input->GetPointData();
  vtkPointData* out = output->GetPointData();
  out->InterpolateAllocate(in, nodes);
  vtkNew<vtkIdList> ids;
  std::vector<double> weights;
  for (vtkIdType n = 0; n < nodes; ++n)
  {
    ids->Reset();
    weights.clear();
    for (long long k = elevated.SourceOffsets[n]; k < elevated.SourceOffsets[n + 1]; ++k)
    {
      ids->InsertNextId(static_cast<vtkIdType>(elevated.SourceNodes[k]));
      weights.push_back(elevated.SourceWeights[k]);
    }
    out->InterpolatePoint(in, n, ids, weights.data());
  }
  for (int k = 0; k < 3; ++k)
  {
    out->RemoveArray(names[k]);
  }
  vtkNew<vtkIntArray> dimension;
  vtkNew<vtkIntArray> tag;
  vtkNew<vtkDoubleArray> parameters;
  dimension->SetName(names[0]);
  tag->SetName(names[1]);
  parameters->SetName(names[2]);
  parameters->SetNumberOfComponents(2);
  dimension->SetNumberOfTuples(nodes);
  tag->SetNumberOfTuples(nodes);
  parameters->SetNumberOfTuples(nodes);
  for (vtkIdType n = 0; n < nodes; ++n)
  {
    dimension->SetValue(n, mesh.NodeDimension[static_cast<std::size_t>(n)]);
    tag->SetValue(n, mesh.NodeTag[static_cast<std::size_t>(n)]);
    parameters->SetTypedComponent(n, 0, mesh.NodeParameters[static_cast<std::size_t>(2 * n)]);
    parameters->SetTypedComponent(n, 1, mesh.NodeParameters[static_cast<std::size_t>(2 * n + 1)]);
  }
  out->AddArray(dimension);
  out->AddArray(tag);
  out->AddArray(parameters);
}

// The output cells: each elevated cell as its Lagrange cell, the others (vertices, lines) as
// they were, in the input's order.
void WriteCells(vtkUnstructuredGrid* input,
  const hcs::GridCells& cells,
  const hcs::SmoothingMesh& mesh,
  vtkUnstructuredGrid* output)
{
  std::vector<long long> elevatedIndex(static_cast<std::size_t>(input->GetNumberOfCells()), -1);
  for (std::size_t i = 0; i < cells.CellIds.size(); ++i)
  {
    elevatedIndex[static_cast<std::size_t>(cells.CellIds[i])] = static_cast<long long>(i);
  }
  output->Allocate(input->GetNumberOfCells());
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
  {
    const long long i = elevatedIndex[static_cast<std::size_t>(c)];
    if (i < 0)
    {
      input->GetCellPoints(c, ids);
      output->InsertNextCell(input->GetCellType(c), ids);
      continue;
    }
    ids->Reset();
    for (long long k = mesh.CellOffsets[static_cast<std::size_t>(i)];
         k < mesh.CellOffsets[static_cast<std::size_t>(i) + 1];
         ++k)
    {
      ids->InsertNextId(static_cast<vtkIdType>(mesh.CellConnectivity[static_cast<std::size_t>(k)]));
    }
    output->InsertNextCell(
      hcs::VTKLagrangeCellTypeFromElementType(mesh.CellTypes[static_cast<std::size_t>(i)]), ids);
  }
}
} // namespace

vtkCADDegreeElevation::vtkCADDegreeElevation()
{
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "CADEntityDimension");
  this->SetInputArrayToProcess(1, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "CADEntityTag");
  this->SetInputArrayToProcess(
    2, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "CADParametricCoordinates");
}

vtkCADDegreeElevation::~vtkCADDegreeElevation()
{
  this->SetCADFileName(nullptr);
}

int vtkCADDegreeElevation::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
  return 1;
}

vtkDataArray* vtkCADDegreeElevation::ClassificationArray(int index,
  const char* conventionalName,
  vtkInformationVector** inputVector)
{
  if (vtkDataArray* selected = this->GetInputArrayToProcess(index, inputVector))
  {
    return selected;
  }
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::GetData(inputVector[0], 0);
  return input ? input->GetPointData()->GetArray(conventionalName) : nullptr;
}

int vtkCADDegreeElevation::RequestData(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::GetData(inputVector[0], 0);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  if (!input || !output)
  {
    vtkErrorMacro("Missing input or output data object.");
    return 0;
  }
  if (!this->CADFileName || !*this->CADFileName || !std::ifstream(this->CADFileName).good())
  {
    vtkErrorMacro("Cannot open the CAD file '" << (this->CADFileName ? this->CADFileName : "")
                                               << "': set CADFileName to the STEP, IGES or BREP "
                                                  "model of the mesh.");
    return 0;
  }
  this->UpdateProgress(0.0);
  if (input->GetNumberOfCells() == 0)
  {
    output->ShallowCopy(input);
    return 1;
  }

  // ---- classification ---------------------------------------------------------------------
  vtkDataArray* arrays[3] = { this->ClassificationArray(0, "CADEntityDimension", inputVector),
    this->ClassificationArray(1, "CADEntityTag", inputVector),
    this->ClassificationArray(2, "CADParametricCoordinates", inputVector) };
  if (!arrays[0] || !arrays[1] || arrays[0]->GetNumberOfComponents() != 1 ||
      arrays[1]->GetNumberOfComponents() != 1 ||
      (arrays[2] && arrays[2]->GetNumberOfComponents() != 2))
  {
    vtkErrorMacro("The input needs the point arrays CADEntityDimension and CADEntityTag (one "
                  "component) and optionally CADParametricCoordinates (two): read the mesh with "
                  "the Gmsh CAD Mesh Reader.");
    return 0;
  }
  hcs::SmoothingMesh mesh;
  std::string error;
  if (!hcs::ClassificationToIntegers(arrays[0], mesh.NodeDimension, error) ||
      !hcs::ClassificationToIntegers(arrays[1], mesh.NodeTag, error))
  {
    vtkErrorMacro("Invalid CAD classification: " << error << ".");
    return 0;
  }
  const vtkIdType points = input->GetNumberOfPoints();
  mesh.NodeParameters.assign(static_cast<std::size_t>(2 * points), 0.0);
  for (vtkIdType p = 0; arrays[2] && p < points; ++p)
  {
    mesh.NodeParameters[static_cast<std::size_t>(2 * p)] = arrays[2]->GetComponent(p, 0);
    mesh.NodeParameters[static_cast<std::size_t>(2 * p + 1)] = arrays[2]->GetComponent(p, 1);
  }
  mesh.Points = hcs::PointsAsDoubles(input->GetPoints());

  // ---- cells --------------------------------------------------------------------------------
  hcs::GridCells cells = hcs::ExtractCells(input, 0);
  if (!cells.Unsupported.empty() || cells.InvalidPointIds > 0)
  {
    vtkErrorMacro("The input has cells that cannot be elevated: "
                  << (cells.InvalidPointIds > 0 ? "point ids outside the grid"
                                                : hcs::DescribeUnsupportedCells(cells))
                  << ". Linear triangles, quadrilaterals, tetrahedra, hexahedra and wedges are.");
    return 0;
  }
  mesh.Dimension = hcs::HighestCellDimension(input);
  mesh.CellTypes = std::move(cells.Types);
  mesh.CellOffsets = std::move(cells.Offsets);
  mesh.CellConnectivity = std::move(cells.Connectivity);

  // ---- CAD model, validation, elevation -------------------------------------------------------
  std::unique_ptr<hcs::OCCTModel> model = hcs::OCCTModel::Load(this->CADFileName, error);
  if (!model)
  {
    vtkErrorMacro("Cannot use the CAD file '" << this->CADFileName << "': " << error);
    return 0;
  }
  const hcs::NodeClassificationReport report = hcs::ValidateNodeClassification(*model,
    mesh.Points.data(),
    points,
    mesh.NodeDimension.data(),
    mesh.NodeTag.data(),
    mesh.NodeParameters.data(),
    arrays[2] == nullptr,
    this->ReprojectInvalidParameters ? hcs::InvalidParameterPolicy::Reproject
                                     : hcs::InvalidParameterPolicy::Fail);
  if (!report.Valid)
  {
    vtkErrorMacro(
      "The mesh does not match the CAD model '" << this->CADFileName << "': " << report.Summary());
    return 0;
  }
  this->UpdateProgress(0.2);
  hcs::DegreeElevationOptions options;
  options.Order = this->Order;
  const hcs::DegreeElevationResult elevated = hcs::ElevateDegree(mesh, *model, options);
  if (!elevated.Message.empty())
  {
    vtkErrorMacro("Cannot elevate the mesh: " << elevated.Message << ".");
    return 0;
  }
  this->UpdateProgress(0.9);

  // ---- output -------------------------------------------------------------------------------
  vtkNew<vtkPoints> outputPoints;
  outputPoints->SetDataTypeToDouble();
  outputPoints->SetNumberOfPoints(elevated.Mesh.NumberOfNodes());
  std::copy(elevated.Mesh.Points.begin(),
    elevated.Mesh.Points.end(),
    vtkDoubleArray::SafeDownCast(outputPoints->GetData())->GetPointer(0));
  output->SetPoints(outputPoints);
  WriteCells(input, cells, elevated.Mesh, output);
  const char* names[3] = { arrays[0]->GetName() ? arrays[0]->GetName() : "CADEntityDimension",
    arrays[1]->GetName() ? arrays[1]->GetName() : "CADEntityTag",
    arrays[2] && arrays[2]->GetName() ? arrays[2]->GetName() : "CADParametricCoordinates" };
  WritePointData(input, elevated, names, output);
  output->GetCellData()->PassData(input->GetCellData());
  output->GetFieldData()->PassData(input->GetFieldData());
  this->UpdateProgress(1.0);
  return 1;
}

void vtkCADDegreeElevation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "CADFileName: " << (this->CADFileName ? this->CADFileName : "(none)") << "\n";
  os << indent << "Order: " << this->Order << "\n";
  os << indent << "ReprojectInvalidParameters: " << this->ReprojectInvalidParameters << "\n";
}
