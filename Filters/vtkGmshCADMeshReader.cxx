#include "vtkGmshCADMeshReader.h"

#include "hcsFileChecks.h"
#include "hcsMshPreScan.h"
#include "hcsNodeClassification.h"
#include "hcsOCCTModel.h"

#include "vtkCell.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkGenericCell.h"
#include "vtkHigherOrderHexahedron.h"
#include "vtkHigherOrderQuadrilateral.h"
#include "vtkHigherOrderWedge.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkSmartPointer.h"
#include "vtkStringArray.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <gmsh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

vtkStandardNewMacro(vtkGmshCADMeshReader);

namespace
{

// Gmsh keeps one global state per process: every use goes through this mutex, and it is
// initialized once (never finalized: other code in the process may still use it).
std::mutex& GmshMutex()
{
  static std::mutex mutex;
  return mutex;
}

void EnsureGmshInitialized()
{
  static bool initialized = false;
  if (initialized)
  {
    return;
  }
  // No configuration files: a user's ~/.gmshrc must not change how meshes are read.
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::option::setNumber("General.Verbosity", 1);
  // Errors must not throw out of gmsh::open: an exception thrown mid-read leaves gmsh's
  // "busy opening a file" flag set and every later open is silently ignored. Errors are
  // collected with the logger instead (see OpenWithGmsh); exceptions are still caught.
  gmsh::option::setNumber("General.AbortOnError", 0);
  initialized = true;
}

/// Gmsh reports errors by throwing its last message (a std::string), sometimes an int.
std::string DescribeCurrentException()
{
  try
  {
    throw;
  }
  catch (const std::string& message)
  {
    return message.empty() ? std::string("gmsh error") : message;
  }
  catch (const std::bad_alloc&)
  {
    return "out of memory (a mesh too large for this process, or a corrupt file with absurd "
           "sizes)";
  }
  catch (const std::exception& e)
  {
    return e.what();
  }
  catch (int code)
  {
    return "gmsh error code " + std::to_string(code);
  }
  catch (...)
  {
    return "unknown gmsh error";
  }
}

/// How one gmsh element type becomes a VTK cell: the VTK type and, for each VTK local node, the
/// gmsh local node it takes.
struct CellMapping
{
  int VTKType = VTK_EMPTY_CELL;
  int Dimension = 0;
  std::vector<int> VTKToGmsh;
};

enum class Family
{
  Line,
  Triangle,
  Quadrilateral,
  Tetrahedron,
  Hexahedron,
  Prism,
  Pyramid,
  Unsupported
};

Family FamilyFromName(const std::string& name)
{
  auto starts = [&name](const char* prefix)
  { return name.compare(0, std::strlen(prefix), prefix) == 0; };
  if (starts("Line"))
    return Family::Line;
  if (starts("Triangle"))
    return Family::Triangle;
  if (starts("Quadrilateral"))
    return Family::Quadrilateral;
  if (starts("Tetrahedron"))
    return Family::Tetrahedron;
  if (starts("Hexahedron"))
    return Family::Hexahedron;
  if (starts("Prism"))
    return Family::Prism;
  if (starts("Pyramid"))
    return Family::Pyramid;
  return Family::Unsupported;
}

/// Number of nodes of the complete Lagrange element of the family and order: gmsh also has
/// incomplete (serendipity) elements, which have no VTK Lagrange counterpart.
int CompleteNodeCount(Family family, int p)
{
  switch (family)
  {
    case Family::Line:
      return p + 1;
    case Family::Triangle:
      return (p + 1) * (p + 2) / 2;
    case Family::Quadrilateral:
      return (p + 1) * (p + 1);
    case Family::Tetrahedron:
      return (p + 1) * (p + 2) * (p + 3) / 6;
    case Family::Hexahedron:
      return (p + 1) * (p + 1) * (p + 1);
    case Family::Prism:
      return (p + 1) * (p + 1) * (p + 2) / 2;
    case Family::Pyramid:
      return p == 1 ? 5 : -1;
    default:
      return -1;
  }
}

int VTKTypeOf(Family family, int order)
{
  const bool linear = order == 1;
  switch (family)
  {
    case Family::Line:
      return linear ? VTK_LINE : VTK_LAGRANGE_CURVE;
    case Family::Triangle:
      return linear ? VTK_TRIANGLE : VTK_LAGRANGE_TRIANGLE;
    case Family::Quadrilateral:
      return linear ? VTK_QUAD : VTK_LAGRANGE_QUADRILATERAL;
    case Family::Tetrahedron:
      return linear ? VTK_TETRA : VTK_LAGRANGE_TETRAHEDRON;
    case Family::Hexahedron:
      return linear ? VTK_HEXAHEDRON : VTK_LAGRANGE_HEXAHEDRON;
    case Family::Prism:
      return linear ? VTK_WEDGE : VTK_LAGRANGE_WEDGE;
    case Family::Pyramid:
      return linear ? VTK_PYRAMID : VTK_EMPTY_CELL;
    default:
      return VTK_EMPTY_CELL;
  }
}

/// Maps a point of gmsh's reference element to VTK's parametric space of the same family. Gmsh
/// uses [-1,1] for the tensor-product directions (line, quad, hex, prism axis, pyramid base)
/// and the unit simplex otherwise; VTK uses [0,1] throughout.
void GmshToVTKReference(Family family, const double g[3], double r[3])
{
  auto unit = [](double x) { return 0.5 * (x + 1.0); };
  r[0] = g[0];
  r[1] = g[1];
  r[2] = g[2];
  switch (family)
  {
    case Family::Line:
      r[0] = unit(g[0]);
      r[1] = r[2] = 0.0;
      break;
    case Family::Quadrilateral:
      r[0] = unit(g[0]);
      r[1] = unit(g[1]);
      r[2] = 0.0;
      break;
    case Family::Triangle:
      r[2] = 0.0;
      break;
    case Family::Hexahedron:
      r[0] = unit(g[0]);
      r[1] = unit(g[1]);
      r[2] = unit(g[2]);
      break;
    case Family::Prism:
      r[2] = unit(g[2]);
      break;
    case Family::Pyramid:
      r[0] = unit(g[0]);
      r[1] = unit(g[1]);
      break;
    default:
      break;
  }
}

/// Where VTK parametric point `r` lies in the reference element itself. Only the pyramid
/// differs: VTK's is a cube collapsed at t = 1, so every (r, s, 1) is the apex, and vtkPyramid
/// lists its apex as (0, 0, 1); gmsh's pyramid is geometric, apex above the base centre. The
/// base coordinates shrink towards the centre with height.
void VTKReferenceToGeometric(Family family, const double r[3], double x[3])
{
  const double shrink = family == Family::Pyramid ? 1.0 - r[2] : 1.0;
  x[0] = 0.5 + (r[0] - 0.5) * shrink;
  x[1] = 0.5 + (r[1] - 0.5) * shrink;
  x[2] = r[2];
}

/// Builds the mapping of one gmsh element type by matching reference node positions. Needs an
/// initialized gmsh (caller holds the mutex).
bool BuildCellMapping(int gmshType, CellMapping& mapping, std::string& error)
{
  std::string name;
  int dim = 0, order = 0, numNodes = 0, numPrimary = 0;
  std::vector<double> local;
  gmsh::model::mesh::getElementProperties(gmshType, name, dim, order, numNodes, local, numPrimary);
  const Family family = FamilyFromName(name);
  if (family == Family::Unsupported)
  {
    error = "unsupported gmsh element '" + name + "' (type " + std::to_string(gmshType) + ")";
    return false;
  }
  if (CompleteNodeCount(family, order) != numNodes)
  {
    error =
      "gmsh element '" + name + "' (type " + std::to_string(gmshType) +
      ") is incomplete (serendipity) or a high-order pyramid: no VTK Lagrange cell matches it";
    return false;
  }
  const int vtkType = VTKTypeOf(family, order);
  const std::size_t stride =
    local.size() == 3u * numNodes ? 3 : (local.size() == std::size_t(dim) * numNodes ? dim : 0);
  if (stride == 0 || vtkType == VTK_EMPTY_CELL)
  {
    error = "unexpected reference element data for gmsh element '" + name + "'";
    return false;
  }

  std::unique_ptr<vtkCell, void (*)(vtkCell*)> cell(
    vtkGenericCell::InstantiateCell(vtkType), [](vtkCell* c) { c->Delete(); });
  if (!cell)
  {
    error = "VTK cannot instantiate cell type " + std::to_string(vtkType);
    return false;
  }
  // Tensor-product VTK Lagrange cells may have a different order per direction, so they must be
  // told the order; simplices and curves infer it from the number of points.
  if (auto* hex = vtkHigherOrderHexahedron::SafeDownCast(cell.get()))
  {
    hex->SetOrder(order, order, order);
  }
  else if (auto* quad = vtkHigherOrderQuadrilateral::SafeDownCast(cell.get()))
  {
    quad->SetOrder(order, order);
  }
  else if (auto* wedge = vtkHigherOrderWedge::SafeDownCast(cell.get()))
  {
    wedge->SetOrder(order, order, order, numNodes);
  }
  cell->PointIds->SetNumberOfIds(numNodes);
  cell->Points->SetNumberOfPoints(numNodes);
  for (int i = 0; i < numNodes; ++i)
  {
    cell->PointIds->SetId(i, i);
    cell->Points->SetPoint(i, 0.0, 0.0, 0.0);
  }
  cell->Initialize();
  const double* vtkPC = cell->GetParametricCoords();
  if (!vtkPC || cell->GetNumberOfPoints() != numNodes)
  {
    error = "VTK cell type " + std::to_string(vtkType) + " has no parametric coordinates for " +
            std::to_string(numNodes) + " points";
    return false;
  }

  std::vector<std::array<double, 3>> gmshPC(numNodes);
  for (int i = 0; i < numNodes; ++i)
  {
    double g[3] = { 0.0, 0.0, 0.0 };
    for (std::size_t c = 0; c < stride && c < 3; ++c)
    {
      g[c] = local[i * stride + c];
    }
    GmshToVTKReference(family, g, gmshPC[i].data());
  }
  mapping.VTKType = vtkType;
  mapping.Dimension = dim;
  mapping.VTKToGmsh.assign(numNodes, -1);
  std::vector<bool> taken(numNodes, false);
  // Reference node spacing is at least 1/order, so a tolerance far below it is unambiguous.
  const double tolerance = 1e-6 / std::max(order, 1);
  for (int v = 0; v < numNodes; ++v)
  {
    double x[3];
    VTKReferenceToGeometric(family, vtkPC + 3 * v, x);
    for (int g = 0; g < numNodes; ++g)
    {
      const double d = std::abs(x[0] - gmshPC[g][0]) + std::abs(x[1] - gmshPC[g][1]) +
                       std::abs(x[2] - gmshPC[g][2]);
      if (d < tolerance)
      {
        if (taken[g] || mapping.VTKToGmsh[v] != -1)
        {
          error = "ambiguous node matching for gmsh element '" + name + "'";
          return false;
        }
        taken[g] = true;
        mapping.VTKToGmsh[v] = g;
      }
    }
    if (mapping.VTKToGmsh[v] == -1)
    {
      error = "VTK node " + std::to_string(v) + " of cell type " + std::to_string(vtkType) +
              " has no gmsh counterpart in element '" + name + "'";
      return false;
    }
  }
  return true;
}

/// Cached per gmsh element type (caller holds the gmsh mutex).
const CellMapping* MappingFor(int gmshType, std::string& error)
{
  static std::map<int, CellMapping> cache;
  auto it = cache.find(gmshType);
  if (it != cache.end())
  {
    return &it->second;
  }
  CellMapping mapping;
  if (!BuildCellMapping(gmshType, mapping, error))
  {
    return nullptr;
  }
  return &cache.emplace(gmshType, std::move(mapping)).first->second;
}

struct NodeRecord
{
  std::size_t Tag = 0;
  double X[3] = { 0, 0, 0 };
  int Dimension = 0;
  int EntityTag = 0;
  double Parameters[2] = { 0, 0 };
  bool HasParameters = false;
};

struct ElementBlock
{
  int GmshType = 0;
  int EntityTag = 0;
  std::vector<std::size_t> Tags;
  std::vector<std::size_t> Nodes;
};

struct GmshMesh
{
  std::vector<NodeRecord> Nodes;
  std::vector<ElementBlock> Blocks;
  int Dimension = -1;
};

/// Reads the current gmsh model: all nodes (with classification) and the element blocks of the
/// requested dimension (-1: highest present).
bool ExtractMesh(int requestedDim, GmshMesh& mesh, std::string& error)
{
  for (int dim = 0; dim <= 3; ++dim)
  {
    gmsh::vectorpair entities;
    gmsh::model::getEntities(entities, dim);
    for (const auto& entity : entities)
    {
      std::vector<std::size_t> tags;
      std::vector<double> coord, par;
      gmsh::model::mesh::getNodes(tags, coord, par, dim, entity.second, false, true);
      // Parameters exist only where the file stored them (curves and surfaces).
      const bool hasPar = (dim == 1 || dim == 2) && par.size() == tags.size() * dim;
      for (std::size_t i = 0; i < tags.size(); ++i)
      {
        NodeRecord node;
        node.Tag = tags[i];
        std::copy(coord.begin() + 3 * i, coord.begin() + 3 * i + 3, node.X);
        node.Dimension = dim;
        node.EntityTag = entity.second;
        if (hasPar)
        {
          node.HasParameters = true;
          for (int c = 0; c < dim; ++c)
          {
            node.Parameters[c] = par[dim * i + c];
          }
        }
        mesh.Nodes.push_back(node);
      }
    }
  }

  int target = requestedDim;
  if (target < 0)
  {
    for (int dim = 3; dim >= 1 && target < 0; --dim)
    {
      std::vector<int> types;
      std::vector<std::vector<std::size_t>> etags, enodes;
      gmsh::model::mesh::getElements(types, etags, enodes, dim, -1);
      for (const auto& block : etags)
      {
        if (!block.empty())
        {
          target = dim;
        }
      }
    }
    if (target < 0)
    {
      error = "the file contains no elements of dimension 1, 2 or 3";
      return false;
    }
  }
  mesh.Dimension = target;
  gmsh::vectorpair entities;
  gmsh::model::getEntities(entities, target);
  for (const auto& entity : entities)
  {
    std::vector<int> types;
    std::vector<std::vector<std::size_t>> etags, enodes;
    gmsh::model::mesh::getElements(types, etags, enodes, target, entity.second);
    for (std::size_t b = 0; b < types.size(); ++b)
    {
      if (etags[b].empty())
      {
        continue;
      }
      ElementBlock block;
      block.GmshType = types[b];
      block.EntityTag = entity.second;
      block.Tags = std::move(etags[b]);
      block.Nodes = std::move(enodes[b]);
      mesh.Blocks.push_back(std::move(block));
    }
  }
  if (mesh.Blocks.empty())
  {
    error = "the file contains no elements of dimension " + std::to_string(target);
    return false;
  }
  return true;
}

/// gmsh::open with its error messages collected; returns false with the first error.
bool OpenWithGmsh(const char* path, std::string& error)
{
  gmsh::logger::start();
  gmsh::open(path);
  std::vector<std::string> log;
  gmsh::logger::get(log);
  gmsh::logger::stop();
  for (const std::string& line : log)
  {
    if (line.compare(0, 5, "Error") == 0)
    {
      error = line;
      return false;
    }
  }
  return true;
}

/// Options that keep gmsh on the code paths the pre-scan checks (hcsMshPreScan.h): no MSH 2
/// periodicity pass, no discrete parametrizations, no topology or partition reconstruction.
void SetReadOptions()
{
  gmsh::option::setNumber("General.AbortOnError", 0);
  gmsh::option::setNumber("Mesh.IgnorePeriodicity", 1);
  gmsh::option::setNumber("Mesh.IgnoreParametrization", 1);
  gmsh::option::setNumber("Mesh.CreateTopologyMsh2", 0);
  gmsh::option::setNumber("Mesh.PartitionConvertMsh2", 0);
  gmsh::option::setNumber("Mesh.SwitchElementTags", 0);
}

using BlockList = std::vector<std::pair<const CellMapping*, const ElementBlock*>>;

/// gmsh::open, ExtractMesh and the cell mappings, under the gmsh mutex, gmsh cleared before
/// and after. Only for a file the pre-scan accepted.
bool ReadWithGmsh(const char* path,
  int elementDimension,
  GmshMesh& mesh,
  BlockList& blocks,
  std::string& error)
{
  std::lock_guard<std::mutex> lock(GmshMutex());
  bool ok = false;
  try
  {
    EnsureGmshInitialized();
    SetReadOptions();
    gmsh::clear();
    ok = OpenWithGmsh(path, error) && ExtractMesh(elementDimension, mesh, error);
    for (std::size_t b = 0; ok && b < mesh.Blocks.size(); ++b)
    {
      const CellMapping* mapping = MappingFor(mesh.Blocks[b].GmshType, error);
      ok = mapping != nullptr;
      blocks.emplace_back(mapping, &mesh.Blocks[b]);
    }
  }
  catch (...)
  {
    error = "gmsh: " + DescribeCurrentException();
    ok = false;
  }
  try
  {
    gmsh::clear();
  }
  catch (...)
  {
  }
  return ok;
}

/// The output points: the nodes the elements use, in gmsh's entity order, with their
/// classification arrays. `pointId` maps mesh.Nodes to point ids (-1: unused).
struct PointArrays
{
  vtkNew<vtkPoints> Points;
  vtkNew<vtkIntArray> Dimension;
  vtkNew<vtkIntArray> EntityTag;
  vtkNew<vtkDoubleArray> Parameters;
  vtkNew<vtkIdTypeArray> NodeTag;
  std::unordered_map<std::size_t, std::size_t> NodeIndex; ///< gmsh tag -> mesh.Nodes index
  std::vector<vtkIdType> PointId;                         ///< mesh.Nodes index -> point id
  long long MissingParameters = 0;
};

bool IndexNodes(const GmshMesh& mesh, const BlockList& blocks, PointArrays& out, std::string& error)
{
  out.NodeIndex.reserve(mesh.Nodes.size());
  for (std::size_t i = 0; i < mesh.Nodes.size(); ++i)
  {
    if (!out.NodeIndex.emplace(mesh.Nodes[i].Tag, i).second)
    {
      error = "node " + std::to_string(mesh.Nodes[i].Tag) + " is classified on two entities";
      return false;
    }
  }
  out.PointId.assign(mesh.Nodes.size(), -1);
  for (const auto& entry : blocks)
  {
    for (std::size_t tag : entry.second->Nodes)
    {
      auto it = out.NodeIndex.find(tag);
      if (it == out.NodeIndex.end())
      {
        error = "an element uses node " + std::to_string(tag) + ", which is not in the file";
        return false;
      }
      out.PointId[it->second] = 0;
    }
  }
  vtkIdType next = 0;
  for (auto& id : out.PointId)
  {
    id = id == 0 ? next++ : -1;
  }
  return true;
}

void FillPoints(const GmshMesh& mesh, PointArrays& out)
{
  const vtkIdType n = static_cast<vtkIdType>(
    std::count_if(out.PointId.begin(), out.PointId.end(), [](vtkIdType id) { return id >= 0; }));
  out.Points->SetDataTypeToDouble();
  out.Points->SetNumberOfPoints(n);
  out.Dimension->SetName("CADEntityDimension");
  out.Dimension->SetNumberOfTuples(n);
  out.EntityTag->SetName("CADEntityTag");
  out.EntityTag->SetNumberOfTuples(n);
  out.Parameters->SetName("CADParametricCoordinates");
  out.Parameters->SetNumberOfComponents(2);
  out.Parameters->SetNumberOfTuples(n);
  out.NodeTag->SetName("GmshNodeTag");
  out.NodeTag->SetNumberOfTuples(n);
  for (std::size_t i = 0; i < mesh.Nodes.size(); ++i)
  {
    const vtkIdType id = out.PointId[i];
    if (id < 0)
    {
      continue;
    }
    const NodeRecord& node = mesh.Nodes[i];
    out.Points->SetPoint(id, node.X);
    out.Dimension->SetValue(id, node.Dimension);
    out.EntityTag->SetValue(id, node.EntityTag);
    out.Parameters->SetTypedTuple(id, node.Parameters);
    out.NodeTag->SetValue(id, static_cast<vtkIdType>(node.Tag));
    if ((node.Dimension == 1 || node.Dimension == 2) && !node.HasParameters)
    {
      ++out.MissingParameters;
    }
  }
}

/// The cells of the blocks, in VTK node order, with the gmsh element arrays.
void FillCells(const BlockList& blocks, const PointArrays& points, vtkUnstructuredGrid* grid)
{
  vtkIdType numberOfCells = 0;
  vtkIdType connectivitySize = 0;
  for (const auto& entry : blocks)
  {
    numberOfCells += static_cast<vtkIdType>(entry.second->Tags.size());
    connectivitySize += static_cast<vtkIdType>(entry.second->Nodes.size());
  }
  vtkNew<vtkUnsignedCharArray> types;
  types->SetNumberOfTuples(numberOfCells);
  vtkNew<vtkCellArray> cells;
  cells->AllocateExact(numberOfCells, connectivitySize);
  vtkNew<vtkIntArray> elementType;
  elementType->SetName("GmshElementType");
  elementType->SetNumberOfTuples(numberOfCells);
  vtkNew<vtkIdTypeArray> elementTag;
  elementTag->SetName("GmshElementTag");
  elementTag->SetNumberOfTuples(numberOfCells);
  vtkNew<vtkIntArray> elementEntity;
  elementEntity->SetName("GmshEntityTag");
  elementEntity->SetNumberOfTuples(numberOfCells);
  vtkIdType cellId = 0;
  std::vector<vtkIdType> ids;
  for (const auto& [mapping, block] : blocks)
  {
    const std::size_t n = mapping->VTKToGmsh.size();
    ids.resize(n);
    for (std::size_t e = 0; e < block->Tags.size(); ++e)
    {
      const std::size_t* gmshNodes = block->Nodes.data() + e * n;
      for (std::size_t v = 0; v < n; ++v)
      {
        ids[v] = points.PointId[points.NodeIndex.at(gmshNodes[mapping->VTKToGmsh[v]])];
      }
      cells->InsertNextCell(static_cast<vtkIdType>(n), ids.data());
      types->SetValue(cellId, static_cast<unsigned char>(mapping->VTKType));
      elementType->SetValue(cellId, block->GmshType);
      elementTag->SetValue(cellId, static_cast<vtkIdType>(block->Tags[e]));
      elementEntity->SetValue(cellId, block->EntityTag);
      ++cellId;
    }
  }
  grid->SetCells(types, cells);
  grid->GetCellData()->AddArray(elementType);
  grid->GetCellData()->AddArray(elementTag);
  grid->GetCellData()->AddArray(elementEntity);
}

bool HasExtension(const std::string& path, const char* extension)
{
  const std::size_t n = std::strlen(extension);
  if (path.size() < n)
  {
    return false;
  }
  std::string tail = path.substr(path.size() - n);
  std::transform(tail.begin(), tail.end(), tail.begin(), ::tolower);
  return tail == extension;
}

} // namespace

//------------------------------------------------------------------------------------------------
vtkGmshCADMeshReader::vtkGmshCADMeshReader()
{
  this->SetNumberOfInputPorts(0);
  this->SetProgressText("Gmsh CAD Mesh Reader"); // ParaView's progress bar: the menu label
  this->SetController(vtkMultiProcessController::GetGlobalController());
}

vtkGmshCADMeshReader::~vtkGmshCADMeshReader()
{
  this->SetFileName(nullptr);
  this->SetCADFileName(nullptr);
  this->SetController(nullptr);
}

bool vtkGmshCADMeshReader::CanReadFile(const char* path)
{
  // Never open anything but a regular file: ParaView asks this of any *.msh the user picks, and
  // opening a FIFO would block the GUI. gmsh itself recognizes a mesh by its first line.
  if (!path || !hcs::CheckInputFile(path).empty())
  {
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  char first[11] = {};
  in.read(first, sizeof first);
  return in.gcount() == sizeof first && std::memcmp(first, "$MeshFormat", sizeof first) == 0;
}

//------------------------------------------------------------------------------------------------
bool vtkGmshCADMeshReader::CheckFile()
{
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No FileName set.");
    return false;
  }
  const std::string problem = hcs::CheckInputFile(this->FileName);
  if (!problem.empty())
  {
    vtkErrorMacro("Cannot read mesh file '" << this->FileName << "': it " << problem << ".");
    return false;
  }
  // gmsh picks its reader by the first line: without "$MeshFormat" there it would run the file
  // as a .geo script. Some extensions (.step, .stl, .gz, ...) also send it to other readers.
  if (!CanReadFile(this->FileName))
  {
    vtkErrorMacro(
      "'" << this->FileName << "' is not a Gmsh mesh file (its first line is not $MeshFormat).");
    return false;
  }
  if (!HasExtension(this->FileName, ".msh"))
  {
    vtkErrorMacro("'" << this->FileName
                      << "': a Gmsh mesh file must end in .msh (gmsh chooses its reader by the "
                         "extension).");
    return false;
  }
  const hcs::MshPreScanReport scan = hcs::PreScanMsh(this->FileName);
  if (!scan.Valid)
  {
    vtkErrorMacro("'" << this->FileName << "' is not a valid MSH file (checked before gmsh reads "
                      << "it): " << scan.Error << ".");
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------------------------
int vtkGmshCADMeshReader::ReadWholeMesh(vtkInformation*,
  vtkInformationVector**,
  vtkInformationVector* outputVector)
{
  if (!this->CheckFile())
  {
    return 0;
  }
  GmshMesh mesh;
  BlockList blocks;
  PointArrays points;
  std::string error;
  if (!ReadWithGmsh(this->FileName, this->ElementDimension, mesh, blocks, error) ||
      !IndexNodes(mesh, blocks, points, error))
  {
    vtkErrorMacro("'" << this->FileName << "': " << error << ".");
    return 0;
  }
  FillPoints(mesh, points);
  if (!this->ValidateClassification(points.Points,
        points.Dimension->GetPointer(0),
        points.EntityTag->GetPointer(0),
        points.Parameters->GetPointer(0),
        points.MissingParameters))
  {
    return 0;
  }
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  output->SetPoints(points.Points);
  FillCells(blocks, points, output);
  output->GetPointData()->AddArray(points.Dimension);
  output->GetPointData()->AddArray(points.EntityTag);
  output->GetPointData()->AddArray(points.Parameters);
  output->GetPointData()->AddArray(points.NodeTag);
  if (this->CADFileName && *this->CADFileName)
  {
    // Downstream, the smoother uses it when its own CAD file name is empty.
    vtkNew<vtkStringArray> cadFile;
    cadFile->SetName("CADFileName");
    cadFile->InsertNextValue(this->CADFileName);
    output->GetFieldData()->AddArray(cadFile);
  }
  return 1;
}

//------------------------------------------------------------------------------------------------
bool vtkGmshCADMeshReader::ValidateClassification(vtkPoints* points,
  int* dimension,
  int* entityTag,
  double* parameters,
  long long missingParameters)
{
  if (!this->CADFileName || !*this->CADFileName)
  {
    if (missingParameters > 0)
    {
      vtkWarningMacro("'" << this->FileName << "' stores no parametric coordinates for "
                          << missingParameters
                          << " curve/surface nodes (write it with Mesh.SaveParametric = 1); "
                             "they are (0,0) in CADParametricCoordinates.");
    }
    return true;
  }
  std::string cadError;
  std::unique_ptr<hcs::OCCTModel> model = hcs::OCCTModel::Load(this->CADFileName, cadError);
  if (!model)
  {
    vtkErrorMacro("Cannot load CAD model '" << this->CADFileName << "': " << cadError);
    return false;
  }
  const vtkIdType n = points->GetNumberOfPoints();
  std::vector<double> xyz(static_cast<std::size_t>(3 * n));
  for (vtkIdType i = 0; i < n; ++i)
  {
    points->GetPoint(i, xyz.data() + 3 * i);
  }
  const hcs::NodeClassificationReport report = hcs::ValidateNodeClassification(*model,
    xyz.data(),
    n,
    dimension,
    entityTag,
    parameters,
    missingParameters > 0,
    hcs::InvalidParameterPolicy::Fail,
    this->CADRelativeTolerance);
  if (!report.Valid)
  {
    vtkErrorMacro("The nodes of '" << this->FileName << "' do not match the CAD model '"
                                   << this->CADFileName << "': " << report.Summary());
    return false;
  }
  if (missingParameters > 0)
  {
    vtkWarningMacro("'" << this->FileName << "' stores no parametric coordinates for "
                        << missingParameters
                        << " curve/surface nodes: they were computed by projection on '"
                        << this->CADFileName << "'.");
  }
  return true;
}

//------------------------------------------------------------------------------------------------
void vtkGmshCADMeshReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "CADFileName: " << (this->CADFileName ? this->CADFileName : "(none)") << "\n";
  os << indent << "ElementDimension: " << this->ElementDimension << "\n";
  os << indent << "CADRelativeTolerance: " << this->CADRelativeTolerance << "\n";
}
