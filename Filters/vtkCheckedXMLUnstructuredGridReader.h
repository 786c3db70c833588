/**
 * @class vtkCheckedXMLUnstructuredGridReader
 * @brief VTK's .vtu reader behind a structural check of the file's XML header.
 *
 * VTK 9.2's vtkXMLUnstructuredGridReader crashes, hangs or aborts on some corrupt files (a
 * non-numeric array type, an absurd NumberOfComponents, counts or compression headers larger than
 * the file: Testing/Data/vtu_crashers, found by Testing/Fuzz), and in ParaView that takes the
 * whole session down. This reader runs the same check as hcsmooth (hcsVtuPreCheck) before VTK
 * parses anything and fails the request with the check's message, naming the element and line;
 * files that pass are read by VTK's reader unchanged, with all its options.
 */
#pragma once

#include "hcsFiltersModule.h" // for export macro
#include "vtkXMLUnstructuredGridReader.h"

#include <string>

class HCSFILTERS_EXPORT vtkCheckedXMLUnstructuredGridReader : public vtkXMLUnstructuredGridReader
{
public:
  static vtkCheckedXMLUnstructuredGridReader* New();
  vtkTypeMacro(vtkCheckedXMLUnstructuredGridReader, vtkXMLUnstructuredGridReader);
  void PrintSelf(ostream& os, vtkIndent indent) override;

protected:
  vtkCheckedXMLUnstructuredGridReader() = default;
  ~vtkCheckedXMLUnstructuredGridReader() override = default;

  /// Where VTK's reader first parses the file (information and data requests alike).
  int ReadXMLInformation() override;
  /// ParaView asks for data even after the information request failed, and VTK's reader then
  /// reads a parser it never built: a refused file stops here too.
  int RequestData(vtkInformation* request,
    vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  /// The check's verdict on FileName: empty when the file may go to VTK's reader.
  std::string Check() const;

private:
  /// The refusal the information request just reported: the data request that follows it
  /// fails without saying it a second time (ParaView's output window showed it twice).
  std::string JustReported;

  vtkCheckedXMLUnstructuredGridReader(const vtkCheckedXMLUnstructuredGridReader&) = delete;
  void operator=(const vtkCheckedXMLUnstructuredGridReader&) = delete;
};
