// What the high-order tests through the VTK classes share: a linear mesh raised by
// vtkCADDegreeElevation onto its CAD model, as ParaView and hcsmooth --order run it.
#pragma once

#include "hcsSmootherTestUtilities.h"
#include "vtkCADDegreeElevation.h"

#include <iostream>
#include <string>

namespace hcs_test
{

/// `linear` raised to Lagrange cells of `order` with the new nodes on the model of `step`; a copy
/// owned by the caller. Null (and the reason printed) when the elevation fails or reports an
/// error.
inline vtkSmartPointer<vtkUnstructuredGrid> Elevate(vtkUnstructuredGrid* linear,
  const std::string& step,
  int order)
{
  vtkNew<vtkCADDegreeElevation> elevation;
  vtkNew<ErrorCounter> errors;
  elevation->AddObserver(vtkCommand::ErrorEvent, errors);
  elevation->SetInputData(linear);
  elevation->SetCADFileName(step.c_str());
  elevation->SetOrder(order);
  if (!elevation->Update(0, nullptr) || errors->Count > 0)
  {
    std::cerr << "elevation failed: " << errors->Last << "\n";
    return nullptr;
  }
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->DeepCopy(elevation->GetOutputDataObject(0));
  return grid;
}

} // namespace hcs_test
