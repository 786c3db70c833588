// A structural check of a VTK XML unstructured grid (.vtu) before VTK's reader sees it.
// VTK 9.2's vtkXMLUnstructuredGridReader dereferences a null array when a <DataArray> of the
// piece has a non-numeric type (e.g. type="String" on a point array in appended mode: SIGSEGV)
// loops for minutes over an absurd NumberOfComponents and allocates whatever a count claims,
// found by Testing/Fuzz. This check reads only the XML header (up to <AppendedData>), refuses
// what the reader cannot take, and leaves the parsing to VTK.
#pragma once

#include <string>

namespace hcs
{

/// Empty when `path` looks like a .vtu VTK can read safely; otherwise what is wrong, naming the
/// element and its line. Reads at most the XML header of the file.
std::string PreCheckVtu(const std::string& path);

} // namespace hcs
