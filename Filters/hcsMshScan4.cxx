// MSH 4.1: the sections in the order and with the reads of gmsh 4.8's GModel::_readMSH4.
#include "hcsMshScanner.h"

#include "hcsMshElementTypes.h"

#include <algorithm>
#include <climits>
#include <cstring>

namespace hcs
{

namespace
{
constexpr long long MaximumDimension = 3;
} // namespace

//------------------------------------------------------------------------------------------------
void MshScanner::Scan4()
{
  std::string str = "x";
  while (true)
  {
    if (!this->NextSectionLine(str, 1024))
    {
      break;
    }
    const std::string name = SectionName(str);
    const std::string end = "End" + name;
    const std::string title = "$" + name.substr(0, name.find_first_of("\r\n"));
    if (StartsWith(name, "MeshFormat"))
    {
      this->BeginSection("$MeshFormat");
      this->Format(1024);
    }
    else if (StartsWith(name, "PhysicalNames"))
    {
      this->BeginSection("$PhysicalNames");
      this->PhysicalNames4();
    }
    else if (StartsWith(name, "Entities"))
    {
      this->BeginSection("$Entities");
      this->Entities4();
    }
    else if (StartsWith(name, "PartitionedEntities") || StartsWith(name, "GhostElements"))
    {
      this->Refuse(title, "partitioned meshes are not read: save the mesh unpartitioned");
    }
    else if (StartsWith(name, "Nodes"))
    {
      this->BeginSection("$Nodes");
      this->Nodes4();
    }
    else if (StartsWith(name, "Elements"))
    {
      this->BeginSection("$Elements");
      this->Elements4();
    }
    else if (StartsWith(name, "Periodic"))
    {
      this->BeginSection("$Periodic");
      this->Periodic4();
    }
    else if (StartsWith(name, "NodeData") || StartsWith(name, "ElementData") ||
             StartsWith(name, "ElementNodeData"))
    {
      this->Refuse(title, "post-processing data is not read: save the mesh without views");
    }
    // Like gmsh: skip to the line that starts (after its first character) with End<name>.
    while (SectionName(str).compare(0, end.size(), end) != 0)
    {
      if (!this->Source_.GetLine(str, 1024) || this->Source_.Eof())
      {
        break;
      }
    }
    str = "a";
  }
}

void MshScanner::Refuse(const std::string& section, const char* why)
{
  this->Section_ = section;
  this->TokenLine_ = this->Source_.Line() - 1;
  this->Fail(why);
}

//------------------------------------------------------------------------------------------------
void MshScanner::Format(std::size_t lineBuffer)
{
  // PreScanMsh checked the version line already; gmsh reads it again, and the binary 1.
  std::string line;
  this->Source_.GetLine(line, lineBuffer);
  if (this->Binary_)
  {
    this->BinaryInt("the binary one");
  }
}

void MshScanner::PhysicalNames4()
{
  std::string line;
  this->Source_.GetLine(line, 1024);
  this->TokenLine_ = this->Source_.Line() - 1;
  const std::vector<long long> count = this->IntegerList(line, "the number of names");
  if (count.size() != 1 || count[0] < 0)
  {
    this->Fail("the line after $PhysicalNames must hold the number of names");
  }
  this->CheckFits(static_cast<std::uint64_t>(count[0]), 6, "physical names");
  const bool binary = this->Binary_;
  this->Binary_ = false; // names are text in binary files too
  for (long long i = 0; i < count[0]; ++i)
  {
    // gmsh indexes an array of four with the dimension.
    this->Int("the dimension of a physical name", 0, MaximumDimension);
    this->Int("the tag of a physical name", INT_MIN, INT_MAX);
    this->RestOfLine(256, "a physical name");
  }
  this->Binary_ = binary;
}

//------------------------------------------------------------------------------------------------
void MshScanner::Entities4()
{
  std::uint64_t counts[4];
  std::uint64_t total = 0;
  for (auto& count : counts)
  {
    count = this->Count("the number of entities", 1u << 24);
    total += count;
  }
  this->CheckFits(total, this->Binary_ ? 28 : 8, "entities");
  // gmsh's line buffer for an entity: max(4096, 128 x the number of entities).
  const int strl =
    std::max<int>(4096, static_cast<int>(std::min<std::uint64_t>(total, 1u << 24)) * 128);
  for (int dim = 0; dim <= 3; ++dim)
  {
    for (std::uint64_t i = 0; i < counts[dim]; ++i)
    {
      this->Entity4(dim, strl);
    }
  }
}

void MshScanner::Entity4(int dim, int strl)
{
  const int tag = this->Int("an entity tag", 1, INT_MAX);
  for (int k = 0; k < (dim > 0 ? 6 : 3); ++k)
  {
    this->Real("a bounding box coordinate", false);
  }
  if (!this->Entities_.insert({ dim, tag }).second)
  {
    this->Fail("entity " + std::to_string(tag) + " of dimension " + std::to_string(dim) +
               " is declared twice");
  }
  if (this->Binary_)
  {
    for (int list = 0; list < (dim > 0 ? 2 : 1); ++list)
    {
      const std::uint64_t n = this->Count("the number of physical or bounding tags", INT_MAX);
      this->CheckFits(n, 4, "tags");
      for (std::uint64_t k = 0; k < n; ++k)
      {
        this->Int("a physical or bounding tag", -INT_MAX, INT_MAX);
      }
    }
    return;
  }
  const std::vector<long long> values =
    this->IntegerList(this->RestOfLine(static_cast<std::size_t>(strl), "an entity"),
      "the physical and bounding tags of an entity");
  // numPhysicals tags... [numBounding tags...]
  const std::size_t physicals = values.empty() ? 0 : static_cast<std::size_t>(values[0]);
  bool valid = !values.empty() && values[0] >= 0 && values.size() >= 1 + physicals;
  if (valid && dim > 0)
  {
    const std::size_t at = 1 + physicals;
    valid = at < values.size() && values[at] >= 0 &&
            values.size() == at + 1 + static_cast<std::size_t>(values[at]);
  }
  else if (valid)
  {
    valid = values.size() == 1 + physicals;
  }
  if (!valid || std::find(values.begin(), values.end(), INT_MIN) != values.end())
  {
    this->Fail("entity " + std::to_string(tag) +
               ": the counts of physical and bounding tags do not match the tags that follow");
  }
}

//------------------------------------------------------------------------------------------------
void MshScanner::Nodes4()
{
  const std::uint64_t blocks = this->Count("the number of node blocks", INT_MAX);
  const std::uint64_t total = this->Count("the number of nodes", INT_MAX);
  const std::uint64_t minimum = this->Count("the smallest node tag", INT_MAX);
  const std::uint64_t maximum = this->Count("the largest node tag", INT_MAX);
  this->CheckFits(blocks, this->Binary_ ? 20 : 8, "node blocks");
  this->CheckFits(total, this->Binary_ ? 32 : 8, "nodes");
  this->AnnouncedNodes_ = total;
  std::uint64_t left = total;
  for (std::uint64_t b = 0; b < blocks; ++b)
  {
    this->NodeBlock4(left);
  }
  if (left != 0)
  {
    // gmsh would leave that many entries of its node table uninitialized, then use them.
    this->Fail("the header announces " + std::to_string(total) + " nodes, the blocks hold " +
               std::to_string(total - left));
  }
  this->FinishNodes();
  if (total > 0 && (this->Nodes_.Minimum() != static_cast<long long>(minimum) ||
                     this->Nodes_.Maximum() != static_cast<long long>(maximum)))
  {
    this->Fail("the header gives node tags " + std::to_string(minimum) + ".." +
               std::to_string(maximum) + ", the blocks hold " +
               std::to_string(this->Nodes_.Minimum()) + ".." +
               std::to_string(this->Nodes_.Maximum()));
  }
}

void MshScanner::NodeBlock4(std::uint64_t& left)
{
  const int dim = this->Int("the entity dimension of a node block", 0, MaximumDimension);
  const int tag = this->Int("the entity tag of a node block", 1, INT_MAX);
  const int parametric = this->Int("the parametric flag of a node block", 0, 1);
  const std::uint64_t n = this->Count("the number of nodes in a block", INT_MAX);
  if (n > left)
  {
    // gmsh would write the extra nodes past the end of its node table.
    this->Fail("a block of " + std::to_string(n) + " nodes overflows the " +
               std::to_string(this->AnnouncedNodes_) + " nodes the header announces");
  }
  left -= n;
  this->CheckFits(n, this->Binary_ ? 32 : 8, "nodes");
  this->Entities_.insert({ dim, tag }); // gmsh creates a discrete entity if none exists
  for (std::uint64_t i = 0; i < n; ++i)
  {
    this->Nodes_.Add(this->SizeTag("a node tag"));
  }
  const int values = 3 + (parametric ? dim : 0);
  for (std::uint64_t i = 0; i < n; ++i)
  {
    for (int k = 0; k < values; ++k)
    {
      this->Real(k < 3 ? "a node coordinate" : "a node parameter", true);
    }
  }
}

//------------------------------------------------------------------------------------------------
void MshScanner::Elements4()
{
  const std::uint64_t blocks = this->Count("the number of element blocks", INT_MAX);
  const std::uint64_t total = this->Count("the number of elements", INT_MAX);
  const std::uint64_t minimum = this->Count("the smallest element tag", INT_MAX);
  const std::uint64_t maximum = this->Count("the largest element tag", INT_MAX);
  this->CheckFits(blocks, this->Binary_ ? 20 : 8, "element blocks");
  this->CheckFits(total, this->Binary_ ? 16 : 4, "elements");
  this->AnnouncedElements_ = total;
  std::uint64_t left = total;
  for (std::uint64_t b = 0; b < blocks; ++b)
  {
    this->ElementBlock4(left);
  }
  if (left != 0)
  {
    this->Fail("the header announces " + std::to_string(total) + " elements, the blocks hold " +
               std::to_string(total - left));
  }
  this->FinishElements();
  if (total > 0 && (this->Elements_.Minimum() != static_cast<long long>(minimum) ||
                     this->Elements_.Maximum() != static_cast<long long>(maximum)))
  {
    this->Fail("the header gives element tags " + std::to_string(minimum) + ".." +
               std::to_string(maximum) + ", the blocks hold " +
               std::to_string(this->Elements_.Minimum()) + ".." +
               std::to_string(this->Elements_.Maximum()));
  }
}

void MshScanner::ElementBlock4(std::uint64_t& left)
{
  const int dim = this->Int("the entity dimension of an element block", 0, MaximumDimension);
  const int tag = this->Int("the entity tag of an element block", 1, INT_MAX);
  const MshElementType& type = this->ElementType(this->Int("an element type", INT_MIN, INT_MAX));
  const std::uint64_t n = this->Count("the number of elements in a block", INT_MAX);
  if (n > left)
  {
    this->Fail("a block of " + std::to_string(n) + " elements overflows the " +
               std::to_string(this->AnnouncedElements_) + " elements the header announces");
  }
  left -= n;
  this->RequireEntity(dim, tag, "an element block");
  if (type.Dimension != dim)
  {
    this->Fail("elements of type " + std::to_string(type.Type) + " have dimension " +
               std::to_string(type.Dimension) + ", their block's entity " + std::to_string(dim));
  }
  this->CheckFits(
    n, (this->Binary_ ? 8 : 2) * (1 + static_cast<std::uint64_t>(type.Nodes)), "elements");
  for (std::uint64_t e = 0; e < n; ++e)
  {
    const int element = this->SizeTag("an element tag");
    this->Elements_.Add(element);
    if (this->Binary_)
    {
      for (int k = 0; k < type.Nodes; ++k)
      {
        this->CheckNodeReference(this->SizeTag("a node tag of an element"), element);
      }
      continue;
    }
    // gmsh reads the element's nodes from the rest of its line, with a buffer of 10000.
    const std::vector<long long> nodes =
      this->IntegerList(this->RestOfLine(10000, "an element"), "the nodes of an element");
    if (nodes.size() != static_cast<std::size_t>(type.Nodes))
    {
      this->Fail("element " + std::to_string(element) + " of type " + std::to_string(type.Type) +
                 " must list " + std::to_string(type.Nodes) + " nodes on its line, it lists " +
                 std::to_string(nodes.size()));
    }
    for (const long long node : nodes)
    {
      this->CheckNodeReference(node, element);
    }
  }
}

//------------------------------------------------------------------------------------------------
void MshScanner::Periodic4()
{
  const std::uint64_t links = this->Count("the number of periodic links", INT_MAX);
  this->CheckFits(links, this->Binary_ ? 28 : 8, "periodic links");
  for (std::uint64_t l = 0; l < links; ++l)
  {
    const int dim = this->Int("the dimension of a periodic link", 0, 2);
    const int slave = this->Int("the entity of a periodic link", 1, INT_MAX);
    const int master = this->Int("the source entity of a periodic link", 1, INT_MAX);
    // gmsh skips a link with an unknown entity without reading the rest of it.
    this->RequireEntity(dim, slave, "a periodic link");
    this->RequireEntity(dim, master, "a periodic link");
    const std::uint64_t affine = this->Count("the number of affine coefficients", 16);
    if (affine != 0 && affine != 16)
    {
      this->Fail("a periodic transformation has 16 coefficients, not " + std::to_string(affine));
    }
    for (std::uint64_t k = 0; k < affine; ++k)
    {
      this->Real("an affine coefficient", true);
    }
    const std::uint64_t pairs = this->Count("the number of periodic node pairs", INT_MAX);
    this->CheckFits(pairs, this->Binary_ ? 16 : 4, "periodic node pairs");
    for (std::uint64_t p = 0; p < 2 * pairs; ++p)
    {
      this->CheckNodeReference(this->SizeTag("a periodic node"), 0);
    }
  }
}

} // namespace hcs
