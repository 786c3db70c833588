// MSH 2.2: the sections in the order and with the reads of gmsh 4.8's GModel::_readMSH2.
#include "hcsMshScanner.h"

#include "hcsMshElementTypes.h"

#include <climits>
#include <cstring>

namespace hcs
{

//------------------------------------------------------------------------------------------------
void MshScanner::Scan2()
{
  std::string str = "XXX";
  while (true)
  {
    if (!this->NextSectionLine(str, 256))
    {
      break;
    }
    const std::string name = SectionName(str);
    const std::string title = "$" + name.substr(0, name.find_first_of("\r\n"));
    if (StartsWith(name, "MeshFormat"))
    {
      this->BeginSection("$MeshFormat");
      this->Format(256);
    }
    else if (StartsWith(name, "PhysicalNames"))
    {
      this->BeginSection("$PhysicalNames");
      this->PhysicalNames2();
    }
    else if (StartsWith(name, "NO") || StartsWith(name, "Nodes") ||
             StartsWith(name, "ParametricNodes"))
    {
      this->BeginSection("$Nodes");
      this->Nodes2(StartsWith(name, "ParametricNodes"));
    }
    else if (StartsWith(name, "ELM") || StartsWith(name, "Elements"))
    {
      this->BeginSection("$Elements");
      this->Elements2();
    }
    else if (StartsWith(name, "NodeData") || StartsWith(name, "ElementData") ||
             StartsWith(name, "ElementNodeData"))
    {
      this->Refuse(title, "post-processing data is not read: save the mesh without views");
    }
    // Like gmsh: skip to the next line that starts with '$'.
    do
    {
      if (!this->Source_.GetLine(str, 256) || this->Source_.Eof())
      {
        break;
      }
    } while (str.empty() || str[0] != '$');
  }
}

/// The count on the line after a section header: gmsh reads it with fgets and sscanf("%d").
long long MshScanner::CountLine2(const char* what)
{
  std::string line;
  this->Source_.GetLine(line, 256);
  this->TokenLine_ = this->Source_.Line() - 1;
  const std::vector<long long> count = this->IntegerList(line, what);
  if (count.size() != 1 || count[0] < 0)
  {
    this->Fail(std::string("the line after the section header must hold ") + what);
  }
  return count[0];
}

//------------------------------------------------------------------------------------------------
void MshScanner::PhysicalNames2()
{
  const long long count = this->CountLine2("the number of names");
  this->CheckFits(static_cast<std::uint64_t>(count), 6, "physical names");
  const bool binary = this->Binary_;
  this->Binary_ = false; // names are text in binary files too
  for (long long i = 0; i < count; ++i)
  {
    this->Int("the dimension of a physical name", 0, 3);
    this->Int("the tag of a physical name", INT_MIN, INT_MAX);
    this->RestOfLine(256, "a physical name");
  }
  this->Binary_ = binary;
}

//------------------------------------------------------------------------------------------------
void MshScanner::Nodes2(bool parametric)
{
  const long long count = this->CountLine2("the number of nodes");
  this->CheckFits(static_cast<std::uint64_t>(count), this->Binary_ ? 28 : 8, "nodes");
  for (long long i = 0; i < count; ++i)
  {
    this->Node2(parametric);
  }
  this->FinishNodes();
}

void MshScanner::Node2(bool parametric)
{
  this->Nodes_.Add(this->Int("a node tag", 1, INT_MAX));
  for (int k = 0; k < 3; ++k)
  {
    this->Real("a node coordinate", true);
  }
  if (!parametric)
  {
    return;
  }
  // $ParametricNodes: the entity the node is on, then its parameters on a curve or surface.
  const int dim = this->Int("the entity dimension of a node", 0, 3);
  this->Int("the entity tag of a node", INT_MIN, INT_MAX);
  for (int k = 0; k < (dim == 1 || dim == 2 ? dim : 0); ++k)
  {
    this->Real("a node parameter", true);
  }
}

//------------------------------------------------------------------------------------------------
void MshScanner::Elements2()
{
  long long left = this->CountLine2("the number of elements");
  this->CheckFits(static_cast<std::uint64_t>(left), this->Binary_ ? 16 : 8, "elements");
  if (!this->Binary_)
  {
    for (; left > 0; --left)
    {
      this->AsciiElement2();
    }
  }
  while (left > 0)
  {
    this->BinaryElementBlock2(left);
  }
  this->FinishElements();
}

void MshScanner::AsciiElement2()
{
  const int number = this->Int("an element number", 1, INT_MAX);
  const MshElementType& type = this->ElementType(this->Int("an element type", INT_MIN, INT_MAX));
  // Two tags (physical, elementary): more would make gmsh read partitions, ghost partitions or
  // parent elements, which meshes of a CAD model do not have.
  this->Int("the number of element tags", 2, 2);
  const long long tags[2] = { this->Int("a physical tag", 0, INT_MAX),
    this->Int("an elementary tag", 1, INT_MAX) };
  std::vector<long long> nodes(static_cast<std::size_t>(type.Nodes));
  for (auto& node : nodes)
  {
    node = this->Int("a node of an element", INT_MIN, INT_MAX);
  }
  this->Element2(number, type, tags, nodes.data());
}

void MshScanner::BinaryElementBlock2(long long& left)
{
  const MshElementType& type = this->ElementType(this->Int("an element type", INT_MIN, INT_MAX));
  const int count = this->Int("the number of elements of a block", 1, left);
  this->Int("the number of element tags", 2, 2);
  left -= count;
  this->CheckFits(static_cast<std::uint64_t>(count),
    4 * (3 + static_cast<std::uint64_t>(type.Nodes)),
    "elements");
  std::vector<long long> nodes(static_cast<std::size_t>(type.Nodes));
  for (int e = 0; e < count; ++e)
  {
    const int number = this->Int("an element number", 1, INT_MAX);
    const long long tags[2] = { this->Int("a physical tag", 0, INT_MAX),
      this->Int("an elementary tag", 1, INT_MAX) };
    for (auto& node : nodes)
    {
      node = this->Int("a node of an element", INT_MIN, INT_MAX);
    }
    this->Element2(number, type, tags, nodes.data());
  }
}

void MshScanner::Element2(int number,
  const MshElementType& type,
  const long long* /*tags*/,
  const long long* nodes)
{
  this->Elements_.Add(number);
  for (int k = 0; k < type.Nodes; ++k)
  {
    this->CheckNodeReference(nodes[k], number);
  }
}

} // namespace hcs
