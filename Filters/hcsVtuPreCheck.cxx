#include "hcsVtuPreCheck.h"

#include <algorithm>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace hcs
{

namespace
{
/// The value of attribute `name` in the text of one tag, or "" (and `found` false).
std::string Attribute(const std::string& tag, const std::string& name, bool& found)
{
  const std::regex pattern("\\s" + name + "\\s*=\\s*\"([^\"]*)\"");
  std::smatch match;
  found = std::regex_search(tag, match, pattern);
  return found ? match[1].str() : std::string();
}

int LineOf(const std::string& text, std::size_t offset)
{
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + offset, '\n'));
}

const std::set<std::string>& NumericTypes()
{
  static const std::set<std::string> types = {
    "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64", "Float32", "Float64"
  };
  return types;
}

/// VTK's reader loops over the components of an array looking for ComponentName<i>
/// attributes before it allocates anything: with NumberOfComponents="4294967296" it is still
/// busy after minutes (found by Testing/Fuzz). No mesh array has this many components.
constexpr long long MaximumComponents = 1 << 16;

bool ComponentCountIsSane(const std::string& text)
{
  static const std::regex integer("\\s*\\+?[0-9]{1,9}\\s*");
  if (!std::regex_match(text, integer))
  {
    return false;
  }
  const long long value = std::stoll(text);
  return value >= 1 && value <= MaximumComponents;
}

/// The XML part of the file: everything before the raw appended data (or the whole file).
std::string ReadHeader(const std::string& path, bool& ok)
{
  std::ifstream file(path, std::ios::binary);
  ok = static_cast<bool>(file);
  std::string text;
  char buffer[1 << 16];
  while (file && text.size() < (std::size_t(64) << 20))
  {
    file.read(buffer, sizeof buffer);
    text.append(buffer, static_cast<std::size_t>(file.gcount()));
    const std::size_t appended = text.find("<AppendedData");
    if (appended != std::string::npos)
    {
      text.resize(appended);
      break;
    }
  }
  return text;
}
} // namespace

std::string PreCheckVtu(const std::string& path)
{
  bool ok = false;
  const std::string header = ReadHeader(path, ok);
  if (!ok)
  {
    return "cannot be opened";
  }
  const std::size_t root = header.find("<VTKFile");
  if (root == std::string::npos)
  {
    return "is not a VTK XML file (no <VTKFile> element)";
  }
  bool found = false;
  const std::string rootTag = header.substr(root, header.find('>', root) - root);
  const std::string fileType = Attribute(rootTag, "type", found);
  if (fileType != "UnstructuredGrid")
  {
    return "is not a VTK XML unstructured grid (<VTKFile type=\"" + fileType + "\">, line " +
           std::to_string(LineOf(header, root)) + ")";
  }
  // Every data array: a vtkDataArray (<DataArray>) must have a numeric type, a generic array
  // (<Array>, field data) a numeric type or String.
  const std::regex element("<(DataArray|Array)\\b[^>]*>");
  for (auto it = std::sregex_iterator(header.begin(), header.end(), element);
       it != std::sregex_iterator();
       ++it)
  {
    const std::string tag = it->str();
    const std::string kind = (*it)[1].str();
    const std::string type = Attribute(tag, "type", found);
    const std::string name = Attribute(tag, "Name", found);
    const std::string components = Attribute(tag, "NumberOfComponents", found);
    if (found && !ComponentCountIsSane(components))
    {
      std::ostringstream message;
      message << "has a <" << kind << "> '" << name << "' with NumberOfComponents=\"" << components
              << "\" (line " << LineOf(header, static_cast<std::size_t>(it->position()))
              << "): it must be an integer in [1, " << MaximumComponents << "]";
      return message.str();
    }
    const bool numeric = NumericTypes().count(type) > 0;
    if (!numeric && !(kind == "Array" && type == "String"))
    {
      std::ostringstream message;
      message << "has a <" << kind << "> '" << name << "' of type '" << type << "' (line "
              << LineOf(header, static_cast<std::size_t>(it->position())) << "): "
              << (kind == "DataArray" ? "a DataArray must have a numeric type"
                                      : "an Array must be numeric or String");
      return message.str();
    }
  }
  return {};
}

} // namespace hcs
