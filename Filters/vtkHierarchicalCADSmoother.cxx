#include "vtkHierarchicalCADSmoother.h"

#include "vtkDataSet.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkTable.h"
#include "vtkUnstructuredGrid.h"

#include <fstream>

vtkStandardNewMacro(vtkHierarchicalCADSmoother);

vtkHierarchicalCADSmoother::vtkHierarchicalCADSmoother()
{
  this->SetNumberOfOutputPorts(2);
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "CADEntityDimension");
  this->SetInputArrayToProcess(1, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "CADEntityTag");
  this->SetInputArrayToProcess(
    2, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "CADParametricCoordinates");
}

vtkHierarchicalCADSmoother::~vtkHierarchicalCADSmoother()
{
  this->SetCADFileName(nullptr);
}

int vtkHierarchicalCADSmoother::FillInputPortInformation(int, vtkInformation* info)
{
  // Accept any data set so that a wrong type gets this filter's own explanation in RequestData
  // rather than the executive's generic one.
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}

int vtkHierarchicalCADSmoother::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 0 ? "vtkUnstructuredGrid" : "vtkTable");
  return 1;
}

int vtkHierarchicalCADSmoother::RequestData(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  vtkDataObject* inputObject = vtkDataObject::GetData(inputVector[0], 0);
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::SafeDownCast(inputObject);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  if (!input)
  {
    vtkErrorMacro("The input must be a vtkUnstructuredGrid, got "
                  << (inputObject ? inputObject->GetClassName() : "nothing")
                  << ". Convert it first (e.g. vtkAppendFilter, or ParaView's Merge Blocks).");
    return 0;
  }
  if (!this->CADFileName || !*this->CADFileName)
  {
    vtkErrorMacro("No CAD file: set CADFileName to the STEP, IGES or BREP model of the mesh.");
    return 0;
  }
  if (!std::ifstream(this->CADFileName).good())
  {
    vtkErrorMacro("Cannot open the CAD file '" << this->CADFileName << "'.");
    return 0;
  }
  output->ShallowCopy(input);
  return 1;
}

void vtkHierarchicalCADSmoother::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "CADFileName: " << (this->CADFileName ? this->CADFileName : "(none)") << "\n";
  os << indent << "Tolerance: " << this->Tolerance << "\n";
  os << indent << "MaximumSweeps: " << this->MaximumSweeps << "\n";
  os << indent << "AutomaticDelta: " << this->AutomaticDelta << "\n";
  os << indent << "Delta: " << this->Delta << "\n";
  os << indent << "SmoothCurves: " << this->SmoothCurves << "\n";
  os << indent << "SmoothSurfaces: " << this->SmoothSurfaces << "\n";
  os << indent << "SmoothVolume: " << this->SmoothVolume << "\n";
  os << indent << "ReprojectInvalidParameters: " << this->ReprojectInvalidParameters << "\n";
}
