#include "hcsVtuPreCheck.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

namespace hcs
{

namespace
{
// Why no std::regex here: libstdc++'s matcher recurses once per character of a match, so a
// corrupt file with a tag megabytes long could overflow the stack in the very check meant to
// stop it, and its std::function internals raise -Wmaybe-uninitialized under the sanitizers.
// The grammar checked is small enough to scan by hand.

bool IsBlank(char c)
{
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

bool IsWordCharacter(char c)
{
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
}

/// The value of attribute `name` (blank before it, `name = "value"`) in the text of one tag,
/// or "" (and `found` false).
std::string Attribute(const std::string& tag, const std::string& name, bool& found)
{
  found = false;
  for (std::size_t at = tag.find(name, 1); at != std::string::npos; at = tag.find(name, at + 1))
  {
    if (!IsBlank(tag[at - 1]))
    {
      continue;
    }
    std::size_t k = at + name.size();
    while (k < tag.size() && IsBlank(tag[k]))
    {
      ++k;
    }
    if (k >= tag.size() || tag[k++] != '=')
    {
      continue;
    }
    while (k < tag.size() && IsBlank(tag[k]))
    {
      ++k;
    }
    const std::size_t close = k < tag.size() && tag[k] == '"' ? tag.find('"', k + 1) : tag.npos;
    if (close != std::string::npos)
    {
      found = true;
      return tag.substr(k + 1, close - k - 1);
    }
  }
  return {};
}

/// The digits of `text` when it is a plain non-negative integer (blanks around it and a '+'
/// allowed), otherwise "".
std::string PlainIntegerDigits(const std::string& text)
{
  std::size_t begin = 0;
  std::size_t end = text.size();
  while (begin < end && IsBlank(text[begin]))
  {
    ++begin;
  }
  while (end > begin && IsBlank(text[end - 1]))
  {
    --end;
  }
  begin += begin < end && text[begin] == '+' ? 1 : 0;
  const bool digits = begin < end && std::all_of(text.begin() + static_cast<std::ptrdiff_t>(begin),
                                       text.begin() + static_cast<std::ptrdiff_t>(end),
                                       [](char c) { return c >= '0' && c <= '9'; });
  return digits ? text.substr(begin, end - begin) : std::string();
}

/// One element start tag of the header: `<DataArray ...>`, `<Array ...>` or `<Piece ...>`.
struct ElementTag
{
  std::size_t Position = std::string::npos; // of its '<'; npos: no more
  std::size_t Length = 0;                   // through its '>'
  std::string Name;
};

/// The first such tag at or after `from`.
ElementTag NextElementTag(const std::string& header, std::size_t from)
{
  for (std::size_t at = header.find('<', from); at != std::string::npos;
       at = header.find('<', at + 1))
  {
    for (const char* name : { "DataArray", "Array", "Piece" })
    {
      const std::size_t end = at + 1 + std::char_traits<char>::length(name);
      if (header.compare(at + 1, end - at - 1, name) != 0 ||
          (end < header.size() && IsWordCharacter(header[end])))
      {
        continue;
      }
      const std::size_t close = header.find('>', end);
      if (close == std::string::npos)
      {
        return {};
      }
      return { at, close + 1 - at, name };
    }
  }
  return {};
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
  const std::string digits = PlainIntegerDigits(text);
  if (digits.empty() || digits.size() > 9)
  {
    return false;
  }
  const long long value = std::stoll(digits);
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

/// The most values a file of this size can hold, however written: ASCII takes two bytes a value,
/// raw binary one at least, and no compressor VTK offers (zlib: 1032:1 at most, LZ4, LZMA) comes
/// near 8192:1. A count beyond it is corrupt; VTK would try to allocate it first (a count of
/// 1e11 in an 8 kB file aborted VTK 9.2's reader under a 4 GiB memory limit, found by the
/// fuzzer).
double MostValues(const std::string& path)
{
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  return 8192.0 * static_cast<double>(std::max<std::streamoff>(file.tellg(), 0));
}

/// A count attribute as a number: -1 when it is not a plain non-negative integer, a huge value
/// when it has more digits than any count.
double Count(const std::string& text)
{
  const std::string digits = PlainIntegerDigits(text);
  if (digits.empty())
  {
    return -1;
  }
  return digits.size() > 18 ? 1e300 : static_cast<double>(std::stoll(digits));
}

/// The raw appended data of a file (after the '_' that follows <AppendedData>), where the
/// compression header of each appended array is, and how it is written.
struct AppendedData
{
  std::string Path;
  std::streamoff Start = -1; // -1: no appended data
  std::streamoff FileSize = 0;
  bool Base64 = false;
  bool Compressed = false;
  bool BigEndian = false;
  int WordSize = 4; // header_type UInt32 or UInt64
};

AppendedData FindAppendedData(const std::string& path,
  std::size_t headerSize,
  const std::string& rootTag)
{
  AppendedData data;
  data.Path = path;
  bool found = false;
  data.Compressed = !Attribute(rootTag, "compressor", found).empty();
  data.BigEndian = Attribute(rootTag, "byte_order", found) == "BigEndian";
  data.WordSize = Attribute(rootTag, "header_type", found) == "UInt64" ? 8 : 4;
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  data.FileSize = std::max<std::streamoff>(file.tellg(), 0);
  file.seekg(static_cast<std::streamoff>(headerSize));
  std::string tag;
  std::getline(file, tag, '>');
  if (tag.rfind("<AppendedData", 0) == 0 && file.ignore(data.FileSize, '_'))
  {
    data.Base64 = Attribute(tag, "encoding", found) == "base64";
    data.Start = file.tellg();
  }
  return data;
}

/// Decodes base64 text (stops at the first character that is not base64).
std::string DecodeBase64(const std::string& text)
{
  static const std::string alphabet =
    "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string bytes;
  unsigned bits = 0;
  int count = 0;
  for (const char c : text)
  {
    const std::size_t value = alphabet.find(c);
    if (value == std::string::npos)
    {
      break;
    }
    bits = (bits << 6) | static_cast<unsigned>(value);
    count += 6;
    if (count >= 8)
    {
      count -= 8;
      bytes.push_back(static_cast<char>((bits >> count) & 0xFF));
    }
  }
  return bytes;
}

/// The first three words of the compression header of the array at `offset` of the appended
/// data (number of blocks, block size, last block size), or an empty vector if unreadable.
std::vector<double> CompressionHeader(const AppendedData& data, std::streamoff offset)
{
  std::ifstream file(data.Path, std::ios::binary);
  file.seekg(data.Start + offset);
  const int bytes = 3 * data.WordSize;
  std::string raw(static_cast<std::size_t>(data.Base64 ? (bytes + 2) / 3 * 4 : bytes), '\0');
  file.read(&raw[0], static_cast<std::streamsize>(raw.size()));
  raw.resize(static_cast<std::size_t>(std::max<std::streamsize>(file.gcount(), 0)));
  if (data.Base64)
  {
    raw = DecodeBase64(raw);
  }
  std::vector<double> words;
  for (int w = 0; (w + 1) * data.WordSize <= static_cast<int>(raw.size()) && w < 3; ++w)
  {
    double value = 0;
    for (int b = 0; b < data.WordSize; ++b)
    {
      const int at = w * data.WordSize + (data.BigEndian ? b : data.WordSize - 1 - b);
      value = value * 256 + static_cast<unsigned char>(raw[static_cast<std::size_t>(at)]);
    }
    words.push_back(value);
  }
  return words.size() == 3 ? words : std::vector<double>();
}

/// VTK 9.2's parser sizes its block table from the header's block count before it checks
/// anything: a corrupt count made it fill gigabytes for a minute (found by the fuzzer). The
/// header lists one compressed size per block, so the count is bounded by the file size, and
/// the uncompressed size by what a compressor can expand (MostValues).
std::string CheckCompressionHeader(const std::string& tag, const AppendedData& data)
{
  bool found = false;
  const double offset = Count(Attribute(tag, "offset", found));
  if (!data.Compressed || data.Start < 0 || Attribute(tag, "format", found) != "appended")
  {
    return {};
  }
  if (offset < 0 || data.Start + offset + 3 * data.WordSize > data.FileSize)
  {
    return "its offset is past the end of the file";
  }
  const std::vector<double> words = CompressionHeader(data, static_cast<std::streamoff>(offset));
  const double size = static_cast<double>(data.FileSize);
  if (words.empty() || words[0] * data.WordSize > size ||
      words[0] * std::max(words[1], words[2]) > 8192.0 * size)
  {
    return "its compression header is corrupt (more blocks or bytes than the file can hold)";
  }
  return {};
}

/// What is wrong with one tag: the element as the message names it and why; empty when fine.
struct Problem
{
  std::string Subject;
  std::string Reason;
};

/// The 0-terminated strings of an ASCII string array's text (its values are the characters'
/// codes): VTK 9.2's reader stores each one in the next tuple without checking the count, so a
/// text with more strings than tuples writes past the array (found by the fuzzer).
long long AsciiStrings(const std::string& text)
{
  long long strings = 0;
  std::istringstream tokens(text);
  for (std::string token; tokens >> token;)
  {
    strings += token == "0";
  }
  return strings;
}

/// What is wrong with a <DataArray> or <Array> tag. `inPiece`: the array belongs to the data
/// of a <Piece> (points, cells, point or cell data), where VTK's reader takes any array element
/// for a vtkDataArray; `text`: the characters up to the next element (an ASCII array's values).
Problem CheckArray(const std::string& tag,
  const std::string& kind,
  bool inPiece,
  const std::string& text,
  double mostValues,
  const AppendedData& data)
{
  bool found = false;
  const std::string type = Attribute(tag, "type", found);
  const std::string what = "a <" + kind + "> '" + Attribute(tag, "Name", found) + "'";
  const std::string components = Attribute(tag, "NumberOfComponents", found);
  if (found && !ComponentCountIsSane(components))
  {
    return { what + " with NumberOfComponents=\"" + components + "\"",
      "it must be an integer in [1, " + std::to_string(MaximumComponents) + "]" };
  }
  const double width = found ? Count(components) : 1.0;
  const std::string tuples = Attribute(tag, "NumberOfTuples", found);
  if (found && (Count(tuples) < 0 || Count(tuples) * width > mostValues))
  {
    return { what + " with NumberOfTuples=\"" + tuples + "\"",
      "not a count, or more values than the file can hold" };
  }
  // A vtkDataArray (<DataArray>, or any array of a piece) must have a numeric type, a generic
  // array (<Array> of the field data) a numeric type or String.
  const bool dataArray = kind == "DataArray" || inPiece;
  if (NumericTypes().count(type) == 0 && !(!dataArray && type == "String"))
  {
    return { what + " of type '" + type + "'",
      kind == "DataArray" ? "a DataArray must have a numeric type"
      : inPiece           ? "an array of a piece's data must have a numeric type"
                          : "an Array must be numeric or String" };
  }
  const double declared = found ? Count(tuples) * width : width;
  if (type == "String" && Attribute(tag, "format", found) == "ascii" &&
      static_cast<double>(AsciiStrings(text)) > declared)
  {
    return { what + " with " + std::to_string(AsciiStrings(text)) + " strings",
      "more strings than its NumberOfTuples x NumberOfComponents (" +
        std::to_string(static_cast<long long>(declared)) + ")" };
  }
  const std::string compression = CheckCompressionHeader(tag, data);
  if (!compression.empty())
  {
    return { what, compression };
  }
  return {};
}

/// What is wrong with the point and cell counts of a <Piece> tag.
Problem CheckPiece(const std::string& tag, double mostValues)
{
  for (const char* name : { "NumberOfPoints", "NumberOfCells" })
  {
    bool found = false;
    const std::string count = Attribute(tag, name, found);
    if (found && (Count(count) < 0 || Count(count) > mostValues))
    {
      return { std::string("a <Piece> with ") + name + "=\"" + count + "\"",
        "not a count, or more than the file can hold" };
    }
  }
  return {};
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
  const double values = MostValues(path);
  const AppendedData appended = FindAppendedData(path, header.size(), rootTag);
  std::size_t pieceEnd = 0; // end of the <Piece> element the search is in, 0 outside
  for (ElementTag tag = NextElementTag(header, 0); tag.Position != std::string::npos;
       tag = NextElementTag(header, tag.Position + tag.Length))
  {
    const std::size_t at = tag.Position;
    const int line = LineOf(header, at);
    if (tag.Name == "Piece")
    {
      pieceEnd = std::min(header.find("</Piece>", at), header.size());
    }
    const std::size_t textStart = at + tag.Length;
    const std::string text =
      header.substr(textStart, std::min(header.find('<', textStart), header.size()) - textStart);
    const std::string tagText = header.substr(at, tag.Length);
    const Problem problem =
      tag.Name == "Piece" ? CheckPiece(tagText, values)
                          : CheckArray(tagText, tag.Name, at < pieceEnd, text, values, appended);
    if (!problem.Subject.empty())
    {
      return "has " + problem.Subject + " (line " + std::to_string(line) + "): " + problem.Reason;
    }
  }
  return {};
}

} // namespace hcs
