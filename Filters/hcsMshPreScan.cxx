#include "hcsMshPreScan.h"

#include "hcsMshScanner.h"
#include "hcsMshSource.h"

#include <sstream>
#include <vector>

namespace hcs
{

namespace
{
/// The version line after $MeshFormat: "4.1 0 8" (ASCII) or "4.1 1 8" (binary), or 2.2. gmsh
/// would read other versions with other rules (MSH 3, 4.0) that the pre-scan does not mirror.
bool ReadFormat(MshSource& source, MshPreScanReport& report)
{
  std::string header, line;
  source.GetLine(header, 256);
  if (header.compare(0, 11, "$MeshFormat") != 0)
  {
    report.Error = "$MeshFormat, line 1: the file must start with $MeshFormat";
    return false;
  }
  source.GetLine(line, 256);
  std::istringstream fields(line);
  std::string version, type, size, extra;
  fields >> version >> type >> size;
  if (!(fields >> extra).fail() || (version != "4.1" && version != "2.2") ||
      (type != "0" && type != "1") || size != "8")
  {
    report.Error = "$MeshFormat, line 2: '" + line.substr(0, line.find_first_of("\r\n")) +
                   "' is not '4.1 0 8', '4.1 1 8', '2.2 0 8' or '2.2 1 8' (the MSH versions "
                   "read: save the mesh as MSH 4.1 or 2.2)";
    return false;
  }
  report.Version = version == "4.1" ? 4.1 : 2.2;
  report.Binary = type == "1";
  if (report.Binary)
  {
    int one = 0;
    if (!source.Read(&one, sizeof one) || one != 1)
    {
      report.Error = "$MeshFormat, line 3: the binary file does not start with the integer 1 in "
                     "this machine's byte order";
      return false;
    }
  }
  return true;
}
} // namespace

MshPreScanReport PreScanMsh(const std::string& path)
{
  MshPreScanReport report;
  MshSource source;
  if (!source.Open(path, report.Error) || !ReadFormat(source, report))
  {
    return report;
  }
  source.Rewind();
  MshScanner scanner(source, report.Binary);
  try
  {
    if (report.Version > 4.0)
    {
      scanner.Scan4();
    }
    else
    {
      scanner.Scan2();
    }
  }
  catch (const MshScanError& error)
  {
    report.Error = error.what();
    return report;
  }
  catch (const std::bad_alloc&)
  {
    report.Error = "not enough memory to check the node and element tags";
    return report;
  }
  report.Nodes = scanner.NodeCount();
  report.Elements = scanner.ElementCount();
  report.Valid = true;
  return report;
}

} // namespace hcs
