#include "vtkCheckedXMLUnstructuredGridReader.h"

#include "hcsFileChecks.h"
#include "hcsVtuPreCheck.h"

#include <vtkObjectFactory.h>

#include <string>

vtkStandardNewMacro(vtkCheckedXMLUnstructuredGridReader);

//------------------------------------------------------------------------------------------------
std::string vtkCheckedXMLUnstructuredGridReader::Check() const
{
  // Only files: an input string has no file header to check before VTK parses it.
  if (!this->FileName || this->ReadFromInputString)
  {
    return {};
  }
  const std::string path = this->FileName;
  // A FIFO would block in open(): refused before the header check opens anything.
  std::string problem = hcs::CheckInputFile(path);
  if (problem.empty())
  {
    problem = hcs::PreCheckVtu(path);
  }
  return problem.empty() ? problem : "'" + path + "' " + problem;
}

//------------------------------------------------------------------------------------------------
int vtkCheckedXMLUnstructuredGridReader::ReadXMLInformation()
{
  const std::string problem = this->Check();
  this->JustReported = problem;
  if (!problem.empty())
  {
    vtkErrorMacro(<< problem);
    return 0;
  }
  return this->Superclass::ReadXMLInformation();
}

//------------------------------------------------------------------------------------------------
int vtkCheckedXMLUnstructuredGridReader::RequestData(vtkInformation* request,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  const std::string problem = this->Check();
  const bool reported = !problem.empty() && problem == this->JustReported;
  this->JustReported.clear(); // a later data request alone says it again
  if (!problem.empty())
  {
    if (!reported)
    {
      vtkErrorMacro(<< problem);
    }
    return 0;
  }
  return this->Superclass::RequestData(request, inputVector, outputVector);
}

//------------------------------------------------------------------------------------------------
void vtkCheckedXMLUnstructuredGridReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
