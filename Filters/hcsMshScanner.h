// The walk of hcsMshPreScan: one scanner per file, mirroring gmsh 4.8's _readMSH4 (hcsMshScan4.cxx)
// and _readMSH2 (hcsMshScan2.cxx) section by section. Private to the pre-scan.
#pragma once

#include "hcsMshSource.h"

#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace hcs
{

struct MshElementType;

/// The first problem found; PreScanMsh turns it into the report.
struct MshScanError : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/// The tags of one kind (nodes or elements), for duplicates and references.
class MshTagSet
{
public:
  void Add(int tag) { this->Tags_.push_back(tag); }
  /// Indexes the tags; returns a tag that appears twice, or 0.
  int Finish();
  bool Contains(long long tag) const;
  std::size_t Size() const { return this->Tags_.size(); }
  bool Empty() const { return this->Tags_.empty(); }
  int Minimum() const { return this->Minimum_; }
  int Maximum() const { return this->Maximum_; }

private:
  std::vector<int> Tags_;    ///< sorted by Finish() unless the bitmap is used
  std::vector<bool> Bitmap_; ///< tag -> present, when the tags are dense enough
  int Minimum_ = 0;
  int Maximum_ = 0;
};

class MshScanner
{
public:
  MshScanner(MshSource& source, bool binary)
    : Source_(source)
    , Binary_(binary)
  {
  }
  /// Both throw MshScanError for the first problem.
  void Scan4();
  void Scan2();

  std::uint64_t NodeCount() const { return this->Nodes_.Size(); }
  std::uint64_t ElementCount() const { return this->Elements_.Size(); }

private:
  // ---- shared (hcsMshScanner.cxx) ----
  [[noreturn]] void Fail(const std::string& message) const;
  /// gmsh's section loop: lines read with fgets(buffer of `bufferSize`) up to the next one that
  /// starts with '$', left in `line`; false at the end of the file.
  bool NextSectionLine(std::string& line, std::size_t bufferSize);
  /// What gmsh compares of such a line: the C string that starts at its second byte
  /// (strncmp(&str[1], ...), which stops at a NUL).
  static std::string SectionName(const std::string& line);
  static bool StartsWith(const std::string& text, const char* prefix);
  std::string Where() const;
  /// Enters section `name` (for messages); refuses a second section of that kind.
  void BeginSection(const std::string& name);
  std::string NextToken(const char* what);
  std::uint64_t AsciiUnsigned(const char* what);
  long long AsciiInteger(const char* what);
  double AsciiReal(const char* what);
  std::uint64_t BinarySize(const char* what);
  int BinaryInt(const char* what);
  double BinaryReal(const char* what);
  /// A count stored as size_t (binary) or an unsigned token (ASCII), at most `limit`.
  std::uint64_t Count(const char* what, std::uint64_t limit);
  /// An int (binary) or an integer token in [minimum, maximum].
  int Int(const char* what, long long minimum, long long maximum);
  /// A node or element tag stored as size_t / unsigned token: must be in [1, 2^31 - 1].
  int SizeTag(const char* what);
  double Real(const char* what, bool mustBeFinite);
  /// The rest of the current line, read as gmsh reads it with fgets(buffer of `bufferSize`);
  /// refused when longer than the buffer (gmsh would read it as two lines).
  std::string RestOfLine(std::size_t bufferSize, const char* what);
  /// Integers separated by spaces, as gmsh's sscanf("%d %[0-9- ]") loops read them.
  std::vector<long long> IntegerList(const std::string& text, const char* what);
  /// Refuses `count` items of at least `bytes` bytes each that cannot fit in the bytes left.
  void CheckFits(std::uint64_t count, std::uint64_t bytes, const char* what) const;
  const MshElementType& ElementType(int type) const;
  void RequireEntity(int dim, int tag, const char* what) const;
  void FinishNodes();
  void FinishElements();
  void CheckNodeReference(long long tag, long long element) const;

  // ---- MSH 4.1 (hcsMshScan4.cxx) ----
  void Format(std::size_t lineBuffer);
  void PhysicalNames4();
  void Entities4();
  void Entity4(int dim, int strl);
  void Nodes4();
  void NodeBlock4(std::uint64_t& left);
  void Elements4();
  void ElementBlock4(std::uint64_t& left);
  void Periodic4();
  void Refuse(const std::string& section, const char* why);

  // ---- MSH 2.2 (hcsMshScan2.cxx) ----
  void PhysicalNames2();
  void Nodes2(bool parametric);
  void Node2(bool parametric);
  void Elements2();
  void AsciiElement2();
  void BinaryElementBlock2(long long& left);
  void Element2(int number,
    const MshElementType& type,
    const long long* tags,
    const long long* nodes);
  long long CountLine2(const char* what);

  MshSource& Source_;
  bool Binary_;
  std::string Section_ = "$MeshFormat";
  std::set<std::string> SeenSections_;
  long long TokenLine_ = 1;
  std::set<std::pair<int, int>> Entities_; ///< (dim, tag) of $Entities and of node blocks
  MshTagSet Nodes_;
  MshTagSet Elements_;
  bool NodesDone_ = false;
  std::uint64_t AnnouncedNodes_ = 0;    ///< the $Nodes header's total (MSH 4.1)
  std::uint64_t AnnouncedElements_ = 0; ///< the $Elements header's total (MSH 4.1)
};

} // namespace hcs
