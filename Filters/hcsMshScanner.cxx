#include "hcsMshScanner.h"

#include "hcsMshElementTypes.h"

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace hcs
{

//------------------------------------------------------------------------------------------------
bool MshScanner::NextSectionLine(std::string& line, std::size_t bufferSize)
{
  while (line.empty() || line[0] != '$')
  {
    if (!this->Source_.GetLine(line, bufferSize) || this->Source_.Eof())
    {
      break;
    }
  }
  return !this->Source_.Eof();
}

std::string MshScanner::SectionName(const std::string& line)
{
  const std::string tail = line.size() > 1 ? line.substr(1) : std::string();
  return tail.substr(0, tail.find('\0'));
}

bool MshScanner::StartsWith(const std::string& text, const char* prefix)
{
  return text.compare(0, std::strlen(prefix), prefix) == 0;
}

//------------------------------------------------------------------------------------------------
int MshTagSet::Finish()
{
  if (this->Tags_.empty())
  {
    return 0;
  }
  const auto [low, high] = std::minmax_element(this->Tags_.begin(), this->Tags_.end());
  this->Minimum_ = *low;
  this->Maximum_ = *high;
  // A bitmap costs Maximum/8 bytes: use it while that stays within a few bytes per tag.
  if (static_cast<std::uint64_t>(this->Maximum_) <= 64 * this->Tags_.size() + (1u << 20))
  {
    this->Bitmap_.assign(static_cast<std::size_t>(this->Maximum_) + 1, false);
    for (const int tag : this->Tags_)
    {
      if (this->Bitmap_[static_cast<std::size_t>(tag)])
      {
        return tag;
      }
      this->Bitmap_[static_cast<std::size_t>(tag)] = true;
    }
    return 0;
  }
  std::sort(this->Tags_.begin(), this->Tags_.end());
  const auto twice = std::adjacent_find(this->Tags_.begin(), this->Tags_.end());
  return twice == this->Tags_.end() ? 0 : *twice;
}

bool MshTagSet::Contains(long long tag) const
{
  if (tag < this->Minimum_ || tag > this->Maximum_ || this->Tags_.empty())
  {
    return false;
  }
  if (!this->Bitmap_.empty())
  {
    return this->Bitmap_[static_cast<std::size_t>(tag)];
  }
  return std::binary_search(this->Tags_.begin(), this->Tags_.end(), static_cast<int>(tag));
}

//------------------------------------------------------------------------------------------------
std::string MshScanner::Where() const
{
  return this->Binary_ ? "byte " + std::to_string(this->Source_.Offset())
                       : "line " + std::to_string(this->TokenLine_);
}

void MshScanner::Fail(const std::string& message) const
{
  throw MshScanError(this->Section_ + ", " + this->Where() + ": " + message);
}

void MshScanner::BeginSection(const std::string& name)
{
  this->Section_ = name;
  this->TokenLine_ = this->Source_.Line();
  if (!this->SeenSections_.insert(name).second)
  {
    this->Fail("the section appears twice (gmsh would merge or overwrite the first one)");
  }
}

void MshScanner::CheckFits(std::uint64_t count, std::uint64_t bytes, const char* what) const
{
  if (count > this->Source_.Remaining() / std::max<std::uint64_t>(bytes, 1))
  {
    this->Fail(std::to_string(count) + " " + what + " cannot fit in the " +
               std::to_string(this->Source_.Remaining()) + " bytes left in the file");
  }
}

//------------------------------------------------------------------------------------------------
std::string MshScanner::NextToken(const char* what)
{
  std::string token;
  if (!this->Source_.Token(token, this->TokenLine_))
  {
    this->TokenLine_ = this->Source_.Line();
    this->Fail(std::string("the file ends where ") + what + " should be");
  }
  return token;
}

std::uint64_t MshScanner::AsciiUnsigned(const char* what)
{
  const std::string token = this->NextToken(what);
  std::uint64_t value = 0;
  for (const char c : token)
  {
    const unsigned digit = static_cast<unsigned>(c - '0');
    if (digit > 9 || value > (std::numeric_limits<std::uint64_t>::max() - digit) / 10)
    {
      this->Fail(std::string(what) + " must be a non-negative integer, got '" + token + "'");
    }
    value = 10 * value + digit;
  }
  return value;
}

long long MshScanner::AsciiInteger(const char* what)
{
  const std::string token = this->NextToken(what);
  const bool negative = token[0] == '-';
  const std::size_t first = negative ? 1 : 0;
  long long value = 0;
  bool valid = token.size() > first && token.size() - first <= 10;
  for (std::size_t i = first; valid && i < token.size(); ++i)
  {
    valid = std::isdigit(static_cast<unsigned char>(token[i])) != 0;
    value = 10 * value + (token[i] - '0');
  }
  value = negative ? -value : value;
  if (!valid || value < INT_MIN || value > INT_MAX)
  {
    this->Fail(std::string(what) + " must be an integer of type int, got '" + token + "'");
  }
  return value;
}

double MshScanner::AsciiReal(const char* what)
{
  const std::string token = this->NextToken(what);
  char* end = nullptr;
  const double value = std::strtod(token.c_str(), &end);
  if (end != token.c_str() + token.size())
  {
    this->Fail(std::string(what) + " must be a number, got '" + token + "'");
  }
  return value;
}

std::uint64_t MshScanner::BinarySize(const char* what)
{
  std::uint64_t value = 0;
  if (!this->Source_.Read(&value, sizeof value))
  {
    this->Fail(std::string("the file ends where ") + what + " should be");
  }
  return value;
}

int MshScanner::BinaryInt(const char* what)
{
  std::int32_t value = 0;
  if (!this->Source_.Read(&value, sizeof value))
  {
    this->Fail(std::string("the file ends where ") + what + " should be");
  }
  return value;
}

double MshScanner::BinaryReal(const char* what)
{
  double value = 0.0;
  if (!this->Source_.Read(&value, sizeof value))
  {
    this->Fail(std::string("the file ends where ") + what + " should be");
  }
  return value;
}

//------------------------------------------------------------------------------------------------
std::uint64_t MshScanner::Count(const char* what, std::uint64_t limit)
{
  const std::uint64_t value = this->Binary_ ? this->BinarySize(what) : this->AsciiUnsigned(what);
  if (value > limit)
  {
    this->Fail(
      std::string(what) + " is " + std::to_string(value) + ", more than " + std::to_string(limit));
  }
  return value;
}

int MshScanner::Int(const char* what, long long minimum, long long maximum)
{
  const long long value = this->Binary_ ? this->BinaryInt(what) : this->AsciiInteger(what);
  if (value < minimum || value > maximum)
  {
    this->Fail(std::string(what) + " is " + std::to_string(value) + ", not in [" +
               std::to_string(minimum) + ", " + std::to_string(maximum) + "]");
  }
  return static_cast<int>(value);
}

int MshScanner::SizeTag(const char* what)
{
  const std::uint64_t value = this->Binary_ ? this->BinarySize(what) : this->AsciiUnsigned(what);
  if (value < 1 || value > static_cast<std::uint64_t>(INT_MAX))
  {
    // gmsh 4.8 looks nodes up with an int: larger tags index memory before its node table.
    this->Fail(std::string(what) + " is " + std::to_string(value) +
               ", not in [1, 2147483647] (gmsh 4.8 indexes tags with int)");
  }
  return static_cast<int>(value);
}

double MshScanner::Real(const char* what, bool mustBeFinite)
{
  const double value = this->Binary_ ? this->BinaryReal(what) : this->AsciiReal(what);
  if (mustBeFinite && !std::isfinite(value))
  {
    this->Fail(std::string(what) + " is not a finite number");
  }
  return value;
}

std::string MshScanner::RestOfLine(std::size_t bufferSize, const char* what)
{
  std::string line;
  this->Source_.GetLine(line, bufferSize);
  if (line.size() + 1 == bufferSize && line.back() != '\n' && !this->Source_.Eof())
  {
    this->Fail(std::string("the line of ") + what + " is longer than the " +
               std::to_string(bufferSize - 1) + " characters gmsh 4.8 reads at once");
  }
  return line;
}

std::vector<long long> MshScanner::IntegerList(const std::string& text, const char* what)
{
  // gmsh reads these lists with sscanf("%d %[0-9- ]"): only digits, '-' and spaces between the
  // numbers; anything else would end its list early.
  std::vector<long long> values;
  std::size_t i = text.find_first_not_of(" \t");
  const std::size_t end = text.find_last_not_of(" \t\r\n");
  while (i != std::string::npos && end != std::string::npos && i <= end)
  {
    const std::size_t stop = std::min(text.find(' ', i), end + 1);
    const std::string token = text.substr(i, stop - i);
    const bool negative = token[0] == '-';
    bool valid = token.size() > (negative ? 1u : 0u);
    long long value = 0;
    for (std::size_t k = negative ? 1 : 0; valid && k < token.size(); ++k)
    {
      valid = std::isdigit(static_cast<unsigned char>(token[k])) != 0;
      value = std::min(10 * value + (token[k] - '0'), 1LL << 40); // saturates; checked below
    }
    value = negative ? -value : value;
    if (!valid)
    {
      this->Fail(std::string(what) + ": '" + token + "' is not an integer (or not separated by " +
                 "spaces)");
    }
    if (value < INT_MIN || value > INT_MAX)
    {
      this->Fail(std::string(what) + ": " + token + " is outside the range of int, in which " +
                 "gmsh 4.8 reads it");
    }
    values.push_back(value);
    i = text.find_first_not_of(' ', stop);
  }
  return values;
}

//------------------------------------------------------------------------------------------------
const MshElementType& MshScanner::ElementType(int type) const
{
  const MshElementType* known = FindMshElementType(type);
  if (!known)
  {
    this->Fail("element type " + std::to_string(type) +
               " is not a point, line, triangle, quadrilateral, tetrahedron, hexahedron, prism "
               "or pyramid type of gmsh");
  }
  return *known;
}

void MshScanner::RequireEntity(int dim, int tag, const char* what) const
{
  if (!this->Entities_.count({ dim, tag }))
  {
    static const char* const names[] = { "point", "curve", "surface", "volume" };
    this->Fail(std::string(what) + " refers to " + names[dim] + " " + std::to_string(tag) +
               ", which neither $Entities nor $Nodes defines");
  }
}

void MshScanner::FinishNodes()
{
  if (const int twice = this->Nodes_.Finish())
  {
    this->Fail("node tag " + std::to_string(twice) + " appears twice");
  }
  this->NodesDone_ = true;
}

void MshScanner::FinishElements()
{
  if (const int twice = this->Elements_.Finish())
  {
    this->Fail("element tag " + std::to_string(twice) + " appears twice");
  }
}

void MshScanner::CheckNodeReference(long long tag, long long element) const
{
  if (!this->NodesDone_ || !this->Nodes_.Contains(tag))
  {
    this->Fail(
      (element > 0 ? "element " + std::to_string(element) : std::string("a periodic link")) +
      " uses node " + std::to_string(tag) + ", which the $Nodes section " +
      (this->NodesDone_ ? "does not define" : "has not defined yet"));
  }
}

} // namespace hcs
