// vtkGmshCADMeshReader against independent references: counts, classification and element
// geometry are recomputed in the test with direct gmsh API queries; node orderings are checked
// by comparing VTK's interpolation of each cell with gmsh's own evaluation of the element at
// non-nodal reference points (a wrong permutation interpolates the same nodes differently);
// Jacobians of the degree-4 meshes come from finite differences of VTK's EvaluateLocation and
// are compared with gmsh's nodal Jacobian determinants.
#include "vtkGmshCADMeshReader.h"

#include "hcsMshElementTypes.h"

#include <gtest/gtest.h>

#include <vtkCell.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkGenericCell.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkMeshQuality.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <gmsh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <sys/stat.h>

namespace
{

std::string Data(const std::string& name)
{
  return std::string(HCS_DATA_DIR) + "/" + name;
}

std::string Output(const std::string& name)
{
  return std::string(HCS_TEST_OUTPUT_DIR) + "/" + name;
}

/// Counts ErrorEvent / WarningEvent of an object (and keeps the last error text).
class EventCounter : public vtkCommand
{
public:
  static EventCounter* New() { return new EventCounter; }
  void Execute(vtkObject*, unsigned long event, void* data) override
  {
    if (event == vtkCommand::ErrorEvent)
    {
      ++this->Errors;
      this->LastError = data ? static_cast<const char*>(data) : "";
    }
    else if (event == vtkCommand::WarningEvent)
    {
      ++this->Warnings;
    }
  }
  int Errors = 0;
  int Warnings = 0;
  std::string LastError;
};

struct ReadResult
{
  vtkSmartPointer<vtkUnstructuredGrid> Grid;
  int Errors = 0;
  int Warnings = 0;
  std::string LastError;
};

ReadResult Read(const std::string& mesh, const std::string& cad = "", int dimension = -1)
{
  vtkNew<vtkGmshCADMeshReader> reader;
  vtkNew<EventCounter> counter;
  reader->AddObserver(vtkCommand::ErrorEvent, counter);
  reader->AddObserver(vtkCommand::WarningEvent, counter);
  reader->SetFileName(mesh.c_str());
  if (!cad.empty())
  {
    reader->SetCADFileName(cad.c_str());
  }
  reader->SetElementDimension(dimension);
  reader->Update();
  ReadResult result;
  result.Grid = reader->GetOutput();
  result.Errors = counter->Errors;
  result.Warnings = counter->Warnings;
  result.LastError = counter->LastError;
  return result;
}

/// The test's own gmsh session: the same global gmsh the reader uses (the reader clears it
/// before each read, so the test re-opens its file after every reader call).
void OpenInGmsh(const std::string& path)
{
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::clear();
  gmsh::open(path);
}

struct GmshCounts
{
  int Dimension = -1;
  std::size_t Elements = 0;
  std::set<std::size_t> UsedNodes;
};

GmshCounts CountWithGmsh(const std::string& path, int dimension = -1)
{
  OpenInGmsh(path);
  GmshCounts counts;
  for (int dim = 3; dim >= 1; --dim)
  {
    if (dimension >= 0 && dim != dimension)
    {
      continue;
    }
    std::vector<int> types;
    std::vector<std::vector<std::size_t>> tags, nodes;
    gmsh::model::mesh::getElements(types, tags, nodes, dim, -1);
    std::size_t n = 0;
    for (const auto& t : tags)
    {
      n += t.size();
    }
    if (n > 0)
    {
      counts.Dimension = dim;
      counts.Elements = n;
      for (const auto& block : nodes)
      {
        counts.UsedNodes.insert(block.begin(), block.end());
      }
      break;
    }
  }
  return counts;
}

/// Node classification of every node, straight from gmsh: tag -> (dim, entity, params).
struct GmshNode
{
  int Dimension = -1;
  int Entity = 0;
  std::array<double, 3> X{};
  std::vector<double> Parameters;
};

std::map<std::size_t, GmshNode> ClassificationWithGmsh()
{
  std::map<std::size_t, GmshNode> nodes;
  for (int dim = 0; dim <= 3; ++dim)
  {
    gmsh::vectorpair entities;
    gmsh::model::getEntities(entities, dim);
    for (const auto& e : entities)
    {
      std::vector<std::size_t> tags;
      std::vector<double> coord, par;
      gmsh::model::mesh::getNodes(tags, coord, par, dim, e.second, false, true);
      for (std::size_t i = 0; i < tags.size(); ++i)
      {
        GmshNode& node = nodes[tags[i]];
        node.Dimension = dim;
        node.Entity = e.second;
        node.X = { coord[3 * i], coord[3 * i + 1], coord[3 * i + 2] };
        if (par.size() == tags.size() * static_cast<std::size_t>(dim))
        {
          node.Parameters.assign(par.begin() + dim * i, par.begin() + dim * (i + 1));
        }
      }
    }
  }
  return nodes;
}

void ExpectMatchesGmsh(const std::string& name, int expectedVTKType, int dimension = -1)
{
  SCOPED_TRACE(name);
  const ReadResult r = Read(Data(name), "", dimension);
  ASSERT_EQ(r.Errors, 0) << r.LastError;
  const GmshCounts counts = CountWithGmsh(Data(name), dimension);
  ASSERT_GT(counts.Elements, 0u);
  EXPECT_EQ(static_cast<std::size_t>(r.Grid->GetNumberOfCells()), counts.Elements);
  EXPECT_EQ(static_cast<std::size_t>(r.Grid->GetNumberOfPoints()), counts.UsedNodes.size());
  for (vtkIdType c = 0; c < r.Grid->GetNumberOfCells(); ++c)
  {
    ASSERT_EQ(r.Grid->GetCellType(c), expectedVTKType) << "cell " << c;
  }

  const auto nodes = ClassificationWithGmsh();
  auto* dim = vtkIntArray::SafeDownCast(r.Grid->GetPointData()->GetArray("CADEntityDimension"));
  auto* tag = vtkIntArray::SafeDownCast(r.Grid->GetPointData()->GetArray("CADEntityTag"));
  auto* par =
    vtkDataArray::SafeDownCast(r.Grid->GetPointData()->GetArray("CADParametricCoordinates"));
  auto* gtag = vtkIdTypeArray::SafeDownCast(r.Grid->GetPointData()->GetArray("GmshNodeTag"));
  ASSERT_TRUE(dim && tag && par && gtag);
  ASSERT_EQ(par->GetNumberOfComponents(), 2);
  ASSERT_TRUE(r.Grid->GetCellData()->GetArray("GmshElementType"));
  std::set<std::size_t> seen;
  for (vtkIdType i = 0; i < r.Grid->GetNumberOfPoints(); ++i)
  {
    const std::size_t t = static_cast<std::size_t>(gtag->GetValue(i));
    ASSERT_TRUE(seen.insert(t).second) << "node tag " << t << " twice";
    ASSERT_TRUE(counts.UsedNodes.count(t)) << "node " << t << " is not used by an element";
    const GmshNode& g = nodes.at(t);
    ASSERT_EQ(dim->GetValue(i), g.Dimension) << "node " << t;
    ASSERT_EQ(tag->GetValue(i), g.Entity) << "node " << t;
    double x[3];
    r.Grid->GetPoint(i, x);
    for (int k = 0; k < 3; ++k)
    {
      ASSERT_EQ(x[k], g.X[k]) << "node " << t;
    }
    for (int k = 0; k < 2; ++k)
    {
      const double expected = k < static_cast<int>(g.Parameters.size()) ? g.Parameters[k] : 0.0;
      ASSERT_EQ(par->GetComponent(i, k), expected) << "node " << t << " parameter " << k;
    }
  }
}

// ---- counts and classification ---------------------------------------------------------------

TEST(GmshCADMeshReader, LinearMeshesMatchGmsh)
{
  ExpectMatchesGmsh("tiny_box.msh", VTK_HEXAHEDRON);
  ExpectMatchesGmsh("tiny_box_tet.msh", VTK_TETRA);
  ExpectMatchesGmsh("fig1_face.msh", VTK_QUAD);
  ExpectMatchesGmsh("fig1_face_tri.msh", VTK_TRIANGLE);
  ExpectMatchesGmsh("gear_half.msh", VTK_HEXAHEDRON);
  ExpectMatchesGmsh("gear_half_randomized.msh", VTK_HEXAHEDRON);
  ExpectMatchesGmsh("toy_block.msh", VTK_HEXAHEDRON);
  ExpectMatchesGmsh("propeller.msh", VTK_TETRA); // binary MSH
}

TEST(GmshCADMeshReader, HighOrderMeshesMatchGmsh)
{
  ExpectMatchesGmsh("toy_arch_p4.msh", VTK_LAGRANGE_HEXAHEDRON);
  ExpectMatchesGmsh("toy_block_p4.msh", VTK_LAGRANGE_HEXAHEDRON);
  const ReadResult r = Read(Data("toy_arch_p4.msh"));
  ASSERT_GT(r.Grid->GetNumberOfCells(), 0);
  EXPECT_EQ(r.Grid->GetCell(0)->GetNumberOfPoints(), 125);
}

TEST(GmshCADMeshReader, ElementDimensionSelectsBoundaryElements)
{
  // The transfinite box file also holds the quads of its faces.
  ExpectMatchesGmsh("tiny_box.msh", VTK_QUAD, 2);
  const ReadResult r = Read(Data("tiny_box.msh"), "", 2);
  EXPECT_EQ(r.Grid->GetNumberOfCells(), 24); // 6 faces x 2 x 2
}

TEST(GmshCADMeshReader, ParametersEvaluateOnTheCADThroughGmsh)
{
  // Independent of the OCCT layer: gmsh evaluates each curve/surface node's parameters on the
  // STEP model and must find the node's position.
  const std::pair<const char*, const char*> cases[] = { { "gear_half_randomized.msh",
                                                          "gear_half.step" },
    { "toy_arch_p4.msh", "toy_arch.step" },
    { "fig1_face.msh", "fig1_face.step" } };
  for (const auto& c : cases)
  {
    SCOPED_TRACE(c.first);
    const ReadResult r = Read(Data(c.first));
    ASSERT_EQ(r.Errors, 0);
    OpenInGmsh(Data(c.second));
    auto* dim = vtkIntArray::SafeDownCast(r.Grid->GetPointData()->GetArray("CADEntityDimension"));
    auto* tag = vtkIntArray::SafeDownCast(r.Grid->GetPointData()->GetArray("CADEntityTag"));
    auto* par = r.Grid->GetPointData()->GetArray("CADParametricCoordinates");
    double worst = 0;
    for (vtkIdType i = 0; i < r.Grid->GetNumberOfPoints(); ++i)
    {
      const int d = dim->GetValue(i);
      if (d != 1 && d != 2)
      {
        continue;
      }
      std::vector<double> p = { par->GetComponent(i, 0) };
      if (d == 2)
      {
        p.push_back(par->GetComponent(i, 1));
      }
      std::vector<double> x;
      gmsh::model::getValue(d, tag->GetValue(i), p, x);
      double y[3];
      r.Grid->GetPoint(i, y);
      worst = std::max(worst, std::hypot(x[0] - y[0], x[1] - y[1], x[2] - y[2]));
    }
    EXPECT_LT(worst, 1e-9);
  }
}

// ---- node ordering -----------------------------------------------------------------------------

/// gmsh reference point -> VTK parametric point of the same family (written out here again,
/// deliberately not shared with the reader).
std::array<double, 3> ToVTKReference(int vtkType, const double* g)
{
  switch (vtkType)
  {
    case VTK_QUAD:
    case VTK_LAGRANGE_QUADRILATERAL:
      return { (g[0] + 1) / 2, (g[1] + 1) / 2, 0 };
    case VTK_HEXAHEDRON:
    case VTK_LAGRANGE_HEXAHEDRON:
      return { (g[0] + 1) / 2, (g[1] + 1) / 2, (g[2] + 1) / 2 };
    default: // simplices use the unit simplex in both
      return { g[0], g[1], g[2] };
  }
}

/// For every cell: VTK's EvaluateLocation at random reference points equals gmsh's mapping of
/// the same element at the same points. Returns the largest distance relative to the cell size.
double WorstInterpolationMismatch(const std::string& path,
  int gmshType,
  int points,
  int dimension = -1)
{
  const ReadResult r = Read(path, "", dimension);
  EXPECT_EQ(r.Errors, 0);
  OpenInGmsh(path);
  std::string ename;
  int edim, order, nn, nprim;
  std::vector<double> local;
  gmsh::model::mesh::getElementProperties(gmshType, ename, edim, order, nn, local, nprim);
  // Random points inside the reference element (gmsh coordinates).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<double> ref;
  const bool simplex = ename.rfind("Tri", 0) == 0 || ename.rfind("Tet", 0) == 0;
  for (int k = 0; k < points; ++k)
  {
    double g[3] = { 0, 0, 0 };
    if (simplex)
    {
      double a = u01(rng), b = u01(rng), c = edim == 3 ? u01(rng) : 0.0;
      const double s = a + b + c + u01(rng) + 1e-3;
      g[0] = a / s;
      g[1] = b / s;
      g[2] = c / s;
    }
    else
    {
      for (int d = 0; d < edim; ++d)
      {
        g[d] = 2 * u01(rng) - 1;
      }
    }
    ref.insert(ref.end(), g, g + 3);
  }
  std::vector<double> jac, det, coord;
  gmsh::model::mesh::getJacobians(gmshType, ref, jac, det, coord);
  std::vector<int> types;
  std::vector<std::size_t> etags, enodes;
  gmsh::model::mesh::getElementsByType(gmshType, etags, enodes);
  std::map<std::size_t, std::size_t> position;
  for (std::size_t e = 0; e < etags.size(); ++e)
  {
    position[etags[e]] = e;
  }
  auto* cellTag = vtkIdTypeArray::SafeDownCast(r.Grid->GetCellData()->GetArray("GmshElementTag"));
  EXPECT_NE(cellTag, nullptr);
  if (!cellTag)
  {
    return 1e300;
  }
  double worst = 0;
  vtkNew<vtkGenericCell> cell;
  std::vector<double> weights(1000);
  for (vtkIdType c = 0; c < r.Grid->GetNumberOfCells(); ++c)
  {
    r.Grid->GetCell(c, cell);
    const std::size_t e = position.at(static_cast<std::size_t>(cellTag->GetValue(c)));
    const double size = std::sqrt(cell->GetLength2());
    for (int k = 0; k < points; ++k)
    {
      const auto pc = ToVTKReference(r.Grid->GetCellType(c), &ref[3 * k]);
      double x[3];
      int subId = 0;
      cell->EvaluateLocation(subId, const_cast<double*>(pc.data()), x, weights.data());
      const double* g = &coord[3 * (e * points + k)];
      worst = std::max(worst, std::hypot(x[0] - g[0], x[1] - g[1], x[2] - g[2]) / size);
    }
  }
  return worst;
}

TEST(GmshCADMeshReader, NodeOrderingMatchesGmshGeometry)
{
  EXPECT_LT(WorstInterpolationMismatch(Data("toy_arch_p4.msh"), 93, 6), 1e-9); // 125-node hex
  EXPECT_LT(
    WorstInterpolationMismatch(Data("toy_block_p4.msh"), 93, 6), 1e-9);     // tangled, same rule
  EXPECT_LT(WorstInterpolationMismatch(Data("gear_half.msh"), 5, 4), 1e-9); // 8-node hex
  EXPECT_LT(WorstInterpolationMismatch(Data("fig1_face.msh"), 3, 4), 1e-9); // quad
  EXPECT_LT(WorstInterpolationMismatch(Data("fig1_face_tri.msh"), 2, 4), 1e-9); // triangle
  EXPECT_LT(WorstInterpolationMismatch(Data("tiny_box_tet.msh"), 4, 4), 1e-9);  // tet
}

TEST(GmshCADMeshReader, HigherOrderTrianglesAndTetsKeepGmshGeometry)
{
  // Degree-3 simplices have edge, face (and no) interior nodes whose orderings differ between
  // gmsh and VTK: write them from the box with gmsh and check the interpolation.
  OpenInGmsh(Data("tiny_box.step"));
  gmsh::option::setNumber("Mesh.MeshSizeMin", 0.6);
  gmsh::option::setNumber("Mesh.MeshSizeMax", 0.6);
  gmsh::option::setNumber("Mesh.SaveAll", 1);
  gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
  gmsh::model::mesh::generate(3);
  gmsh::model::mesh::setOrder(3);
  const std::string path = Output("tiny_box_tet_p3.msh");
  gmsh::write(path);
  const ReadResult r = Read(path);
  ASSERT_EQ(r.Errors, 0) << r.LastError;
  ASSERT_GT(r.Grid->GetNumberOfCells(), 0);
  EXPECT_EQ(r.Grid->GetCellType(0), VTK_LAGRANGE_TETRAHEDRON);
  EXPECT_EQ(r.Grid->GetCell(0)->GetNumberOfPoints(), 20);
  const ReadResult faces = Read(path, "", 2);
  ASSERT_EQ(faces.Errors, 0);
  EXPECT_EQ(faces.Grid->GetCellType(0), VTK_LAGRANGE_TRIANGLE);
  // Random reference points are not nodes, so a wrong permutation of the edge/face nodes would
  // show even on straight-sided elements.
  EXPECT_LT(WorstInterpolationMismatch(path, 29, 6), 1e-9);    // 20-node tet
  EXPECT_LT(WorstInterpolationMismatch(path, 21, 6, 2), 1e-9); // 10-node triangle
}

TEST(GmshCADMeshReader, PyramidsKeepGmshNodeOrderAndVolume)
{
  // Gmsh puts pyramids between a hex-meshed box and a tet-meshed one glued to it. Their apex is
  // (0,0,1) in both references, but VTK's pyramid is a collapsed cube: the reader used to find no
  // gmsh node for VTK's apex and refused the mesh.
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::clear();
  gmsh::model::add("hex_tet");
  gmsh::model::occ::addBox(0, 0, 0, 1, 1, 1, 1);
  gmsh::model::occ::addBox(1, 0, 0, 1.05, 1, 1, 2);
  gmsh::vectorpair glued;
  std::vector<gmsh::vectorpair> map;
  gmsh::model::occ::fragment({ { 3, 1 } }, { { 3, 2 } }, glued, map);
  gmsh::model::occ::synchronize();
  gmsh::vectorpair boundary;
  gmsh::model::getBoundary({ { 3, 1 } }, boundary, false, false, false);
  gmsh::vectorpair curves;
  gmsh::model::getBoundary(boundary, curves, false, false, false);
  for (const auto& c : curves)
  {
    gmsh::model::mesh::setTransfiniteCurve(c.second, 4);
  }
  for (const auto& f : boundary)
  {
    gmsh::model::mesh::setTransfiniteSurface(f.second);
    gmsh::model::mesh::setRecombine(2, f.second);
  }
  gmsh::model::mesh::setTransfiniteVolume(1);
  gmsh::option::setNumber("Mesh.MeshSizeMax", 0.3);
  gmsh::option::setNumber("Mesh.SaveParametric", 1);
  gmsh::option::setNumber("Mesh.MshFileVersion", 4.1);
  gmsh::model::mesh::generate(3);
  const std::string path = Output("hex_tet_pyramids.msh");
  gmsh::write(path);
  const std::string brep = Output("hex_tet_pyramids.brep");
  gmsh::write(brep);

  const ReadResult r = Read(path, brep);
  ASSERT_EQ(r.Errors, 0) << r.LastError;
  OpenInGmsh(path);
  std::vector<std::size_t> tags, nodes;
  gmsh::model::mesh::getElementsByType(7, tags, nodes); // 5-node pyramids
  ASSERT_GT(tags.size(), 0u);
  // gmsh's volume of each pyramid: its Jacobian determinant integrated by gmsh's own quadrature.
  std::vector<double> points, weights, jacobians, determinants, coordinates;
  gmsh::model::mesh::getIntegrationPoints(7, "Gauss4", points, weights);
  gmsh::model::mesh::getJacobians(7, points, jacobians, determinants, coordinates);
  // gmsh 4.8's pyramid weights add up to 16/9, not the volume 4/3 of its reference pyramid (base
  // [-1,1]^2, height 1): rescaled to integrate a constant exactly.
  const double sum = std::accumulate(weights.begin(), weights.end(), 0.0);
  for (double& w : weights)
  {
    w *= (4.0 / 3.0) / sum;
  }
  std::map<std::size_t, double> gmshVolume;
  std::map<std::size_t, std::vector<std::size_t>> gmshNodes;
  for (std::size_t e = 0; e < tags.size(); ++e)
  {
    for (std::size_t q = 0; q < weights.size(); ++q)
    {
      gmshVolume[tags[e]] += weights[q] * determinants[e * weights.size() + q];
    }
    gmshNodes[tags[e]].assign(nodes.begin() + 5 * e, nodes.begin() + 5 * (e + 1));
  }
  auto* cellTag = vtkIdTypeArray::SafeDownCast(r.Grid->GetCellData()->GetArray("GmshElementTag"));
  auto* nodeTag = vtkIdTypeArray::SafeDownCast(r.Grid->GetPointData()->GetArray("GmshNodeTag"));
  ASSERT_TRUE(cellTag && nodeTag);
  std::size_t pyramids = 0;
  double total = 0.0;
  for (vtkIdType c = 0; c < r.Grid->GetNumberOfCells(); ++c)
  {
    vtkCell* cell = r.Grid->GetCell(c);
    const double volume = cell->GetCellType() == VTK_PYRAMID ? vtkMeshQuality::PyramidVolume(cell)
                          : cell->GetCellType() == VTK_TETRA ? vtkMeshQuality::TetVolume(cell)
                                                             : vtkMeshQuality::HexVolume(cell);
    total += volume;
    if (cell->GetCellType() != VTK_PYRAMID)
    {
      continue;
    }
    ++pyramids;
    const std::size_t tag = static_cast<std::size_t>(cellTag->GetValue(c));
    ASSERT_TRUE(gmshVolume.count(tag)) << "cell " << c;
    // Verdict's volume (positive: not inverted) against gmsh's, and VTK's node order is gmsh's.
    EXPECT_GT(volume, 0.0) << "cell " << c;
    EXPECT_NEAR(volume, gmshVolume[tag], 1e-12) << "cell " << c;
    for (int k = 0; k < 5; ++k)
    {
      EXPECT_EQ(static_cast<std::size_t>(nodeTag->GetValue(cell->GetPointId(k))), gmshNodes[tag][k])
        << "cell " << c << " node " << k;
    }
  }
  EXPECT_EQ(pyramids, tags.size());
  EXPECT_NEAR(total, 1.0 + 1.05, 1e-9); // the two boxes
}

// ---- Jacobians of the degree-4 meshes ----------------------------------------------------------

/// Per cell: the smallest Jacobian determinant over the VTK nodes of the cell, by central finite
/// differences of EvaluateLocation in VTK's parametric space.
std::vector<double> NodalJacobiansByFiniteDifferences(vtkUnstructuredGrid* grid)
{
  std::vector<double> worst(grid->GetNumberOfCells(), 1e300);
  vtkNew<vtkGenericCell> cell;
  std::vector<double> weights(1000);
  const double h = 1e-5;
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    grid->GetCell(c, cell);
    const double* pcs = cell->GetParametricCoords();
    for (vtkIdType n = 0; n < cell->GetNumberOfPoints(); ++n)
    {
      double J[3][3];
      for (int d = 0; d < 3; ++d)
      {
        double a[3] = { pcs[3 * n], pcs[3 * n + 1], pcs[3 * n + 2] };
        double b[3] = { a[0], a[1], a[2] };
        a[d] += h;
        b[d] -= h;
        double xa[3], xb[3];
        int subId = 0;
        cell->EvaluateLocation(subId, a, xa, weights.data());
        cell->EvaluateLocation(subId, b, xb, weights.data());
        for (int k = 0; k < 3; ++k)
        {
          J[k][d] = (xa[k] - xb[k]) / (2 * h);
        }
      }
      const double det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) -
                         J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
                         J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
      worst[c] = std::min(worst[c], det);
    }
  }
  return worst;
}

/// gmsh's own nodal determinants, per element tag.
std::map<std::size_t, double> NodalJacobiansByGmsh(const std::string& path, int gmshType)
{
  OpenInGmsh(path);
  std::string ename;
  int edim, order, nn, nprim;
  std::vector<double> local, jac, det, coord;
  gmsh::model::mesh::getElementProperties(gmshType, ename, edim, order, nn, local, nprim);
  gmsh::model::mesh::getJacobians(gmshType, local, jac, det, coord);
  std::vector<std::size_t> etags, enodes;
  gmsh::model::mesh::getElementsByType(gmshType, etags, enodes);
  std::map<std::size_t, double> out;
  for (std::size_t e = 0; e < etags.size(); ++e)
  {
    double m = 1e300;
    for (int k = 0; k < nn; ++k)
    {
      m = std::min(m, det[e * nn + k]);
    }
    out[etags[e]] = m;
  }
  return out;
}

void CompareNodalJacobians(const std::string& name, int& invalidCells)
{
  const ReadResult r = Read(Data(name));
  ASSERT_EQ(r.Errors, 0);
  const std::vector<double> fd = NodalJacobiansByFiniteDifferences(r.Grid);
  const auto ref = NodalJacobiansByGmsh(Data(name), 93);
  auto* cellTag = vtkIdTypeArray::SafeDownCast(r.Grid->GetCellData()->GetArray("GmshElementTag"));
  ASSERT_NE(cellTag, nullptr);
  invalidCells = 0;
  for (vtkIdType c = 0; c < r.Grid->GetNumberOfCells(); ++c)
  {
    // gmsh's reference hex is [-1,1]^3, VTK's [0,1]^3: determinants differ by 2^3.
    const double g = 8.0 * ref.at(static_cast<std::size_t>(cellTag->GetValue(c)));
    EXPECT_NEAR(fd[c], g, 1e-5 * std::abs(g) + 1e-9) << name << " cell " << c;
    invalidCells += fd[c] <= 0 ? 1 : 0;
  }
}

TEST(GmshCADMeshReader, DegreeFourValidMeshHasPositiveNodalJacobians)
{
  int invalid = -1;
  CompareNodalJacobians("toy_arch_p4.msh", invalid);
  EXPECT_EQ(invalid, 0);
}

TEST(GmshCADMeshReader, DegreeFourTangledMeshIsDetected)
{
  int invalid = -1;
  CompareNodalJacobians("toy_block_p4.msh", invalid);
  EXPECT_GT(invalid, 0);
}

// ---- CAD validation ----------------------------------------------------------------------------

TEST(GmshCADMeshReader, ValidatesAgainstTheCADModel)
{
  const std::pair<const char*, const char*> cases[] = { { "tiny_box.msh", "tiny_box.step" },
    { "fig1_face.msh", "fig1_face.step" },
    { "gear_half.msh", "gear_half.step" },
    { "gear_half_randomized.msh", "gear_half.step" },
    { "toy_arch_p4.msh", "toy_arch.step" },
    { "propeller.msh", "propeller.step" } };
  for (const auto& c : cases)
  {
    const ReadResult r = Read(Data(c.first), Data(c.second));
    EXPECT_EQ(r.Errors, 0) << c.first << ": " << r.LastError;
    EXPECT_GT(r.Grid->GetNumberOfCells(), 0) << c.first;
  }
}

TEST(GmshCADMeshReader, RejectsTheWrongCADModel)
{
  const ReadResult r = Read(Data("fig1_face.msh"), Data("tiny_box.step"));
  EXPECT_GE(r.Errors, 1);
  EXPECT_EQ(r.Grid->GetNumberOfCells(), 0);
  const ReadResult missing = Read(Data("fig1_face.msh"), Data("no_such_model.step"));
  EXPECT_GE(missing.Errors, 1);
  EXPECT_EQ(missing.Grid->GetNumberOfCells(), 0);
}

TEST(GmshCADMeshReader, MissingParametersAreComputedFromTheCAD)
{
  // The same mesh written without parametric coordinates.
  OpenInGmsh(Data("toy_arch.msh"));
  gmsh::option::setNumber("Mesh.SaveParametric", 0);
  gmsh::option::setNumber("Mesh.SaveAll", 1);
  const std::string path = Output("toy_arch_noparam.msh");
  gmsh::write(path);
  gmsh::option::setNumber("Mesh.SaveParametric", 1);

  const ReadResult bare = Read(path);
  EXPECT_EQ(bare.Errors, 0);
  EXPECT_GE(bare.Warnings, 1); // parameters missing, no CAD to compute them
  const ReadResult withCAD = Read(path, Data("toy_arch.step"));
  EXPECT_EQ(withCAD.Errors, 0) << withCAD.LastError;
  EXPECT_GE(withCAD.Warnings, 1); // computed by projection
  const ReadResult original = Read(Data("toy_arch.msh"));
  ASSERT_EQ(withCAD.Grid->GetNumberOfPoints(), original.Grid->GetNumberOfPoints());
  auto* a = withCAD.Grid->GetPointData()->GetArray("CADParametricCoordinates");
  auto* b = original.Grid->GetPointData()->GetArray("CADParametricCoordinates");
  auto* dim =
    vtkIntArray::SafeDownCast(original.Grid->GetPointData()->GetArray("CADEntityDimension"));
  int compared = 0;
  for (vtkIdType i = 0; i < a->GetNumberOfTuples(); ++i)
  {
    // Plane and extrusion parametrisations are unique, so projection recovers the stored values.
    if (dim->GetValue(i) == 1 || dim->GetValue(i) == 2)
    {
      ++compared;
      EXPECT_NEAR(a->GetComponent(i, 0), b->GetComponent(i, 0), 1e-6) << i;
      EXPECT_NEAR(a->GetComponent(i, 1), b->GetComponent(i, 1), 1e-6) << i;
    }
  }
  EXPECT_GT(compared, 0);
}

// ---- bad inputs --------------------------------------------------------------------------------

void WriteFile(const std::string& path, const std::string& content)
{
  std::ofstream out(path, std::ios::binary);
  out << content;
}

void ExpectFailure(const std::string& path, const std::string& what)
{
  const ReadResult r = Read(path);
  EXPECT_GE(r.Errors, 1) << what;
  std::cout << "  [" << what << "] " << r.LastError << "\n";
  EXPECT_EQ(r.Grid->GetNumberOfPoints(), 0) << what;
  EXPECT_EQ(r.Grid->GetNumberOfCells(), 0) << what;
}

TEST(GmshCADMeshReader, BadInputsGiveErrorsNotCrashes)
{
  ExpectFailure(Data("does_not_exist.msh"), "missing file");
  ExpectFailure("", "empty file name");
  const std::string garbage = Output("garbage.msh");
  WriteFile(garbage, "this is not a mesh\n1 2 3\n");
  ExpectFailure(garbage, "text garbage");
  const std::string binary = Output("binary_garbage.msh");
  std::string bytes;
  for (int i = 0; i < 4096; ++i)
  {
    bytes.push_back(static_cast<char>((i * 7919) & 0xff));
  }
  WriteFile(binary, bytes);
  ExpectFailure(binary, "binary garbage");
  ExpectFailure(Data("tiny_box.step"), "a STEP file, not a mesh");

  // A valid header with broken content, and a file cut in the middle of its node section.
  const std::string broken = Output("broken_sections.msh");
  WriteFile(broken, "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\nfoo bar\n$EndNodes\n");
  ExpectFailure(broken, "broken sections");
  std::ifstream in(Data("tiny_box.msh"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string truncated = Output("truncated.msh");
  WriteFile(truncated, text.substr(0, text.find("$EndNodes") / 2));
  ExpectFailure(truncated, "truncated file");

  // The reader still works afterwards (gmsh state recovered).
  const ReadResult ok = Read(Data("tiny_box.msh"));
  EXPECT_EQ(ok.Errors, 0) << ok.LastError;
  EXPECT_EQ(ok.Grid->GetNumberOfCells(), 8);
}

TEST(GmshCADMeshReader, CanReadFile)
{
  EXPECT_TRUE(vtkGmshCADMeshReader::CanReadFile(Data("tiny_box.msh").c_str()));
  EXPECT_TRUE(vtkGmshCADMeshReader::CanReadFile(Data("propeller.msh").c_str()));
  EXPECT_FALSE(vtkGmshCADMeshReader::CanReadFile(Data("tiny_box.step").c_str()));
  EXPECT_FALSE(vtkGmshCADMeshReader::CanReadFile(Data("nothing.msh").c_str()));
  EXPECT_FALSE(vtkGmshCADMeshReader::CanReadFile(nullptr));
}

} // namespace

// ---- what gmsh must never see ------------------------------------------------------------------

namespace
{
/// The reader's error for `path`, which must be a refusal before gmsh read anything.
std::string ExpectRefusedBeforeGmsh(const std::string& path)
{
  const ReadResult r = Read(path);
  EXPECT_EQ(r.Errors, 1) << path;
  EXPECT_NE(r.LastError.find("checked before gmsh reads it"), std::string::npos)
    << path << ": " << r.LastError;
  EXPECT_EQ(r.Grid->GetNumberOfCells(), 0) << path;
  return r.LastError;
}

std::string TestingData(const std::string& name)
{
  return std::string(HCS_TESTING_DATA_DIR) + "/" + name;
}
} // namespace

TEST(GmshCADMeshReader, RegressionSetOfGmshCrashers)
{
  // Each file crashes libgmsh 4.8 or corrupts its heap when read without the pre-scan (see
  // make_crashers.py); expected.txt gives the section and the words the refusal must name.
  std::ifstream manifest(TestingData("msh_crashers/expected.txt"));
  ASSERT_TRUE(manifest.good());
  std::string line;
  int checked = 0;
  while (std::getline(manifest, line))
  {
    if (line.empty() || line[0] == '#')
    {
      continue;
    }
    const std::size_t tab = line.find('\t');
    ASSERT_NE(tab, std::string::npos) << line;
    const std::string file = line.substr(0, tab);
    const std::string expected = line.substr(tab + 1);
    const std::string error = ExpectRefusedBeforeGmsh(TestingData("msh_crashers/" + file));
    EXPECT_NE(error.find(expected), std::string::npos) << file << ": " << error;
    std::cout << "  [" << file << "] " << error.substr(error.find("): ") + 3);
    ++checked;
  }
  EXPECT_GE(checked, 10);
  // gmsh was never left half-way: a good file still reads.
  const ReadResult ok = Read(Data("tiny_box.msh"));
  EXPECT_EQ(ok.Errors, 0) << ok.LastError;
  EXPECT_EQ(ok.Grid->GetNumberOfCells(), 8);
}

TEST(GmshCADMeshReader, ScriptDisguisedAsMeshIsNotRun)
{
  // gmsh reads a file whose first line is not $MeshFormat as a .geo script, and .geo scripts
  // run shell commands (System). A leading blank line must not be enough to get there.
  const std::string marker = Output("script_was_run");
  std::remove(marker.c_str());
  const std::string path = Output("disguised_script.msh");
  WriteFile(path, "\n$MeshFormat\n;\nSystem \"touch " + marker + "\";\n");
  const ReadResult r = Read(path);
  EXPECT_GE(r.Errors, 1);
  EXPECT_FALSE(std::ifstream(marker).good()) << "gmsh ran the file as a script";
  EXPECT_FALSE(vtkGmshCADMeshReader::CanReadFile(path.c_str()));
}

TEST(GmshCADMeshReader, SpecialFilesAreRefusedWithoutOpeningThem)
{
  // A FIFO would block open() forever; a directory is no mesh.
  const std::string fifo = Output("mesh_fifo.msh");
  std::remove(fifo.c_str());
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const ReadResult fromFifo = Read(fifo);
  EXPECT_EQ(fromFifo.Errors, 1);
  EXPECT_NE(fromFifo.LastError.find("not a regular file"), std::string::npos) << fromFifo.LastError;
  EXPECT_FALSE(vtkGmshCADMeshReader::CanReadFile(fifo.c_str()));
  std::remove(fifo.c_str());
  const ReadResult fromDirectory = Read(std::string(HCS_DATA_DIR));
  EXPECT_NE(fromDirectory.LastError.find("is a directory"), std::string::npos)
    << fromDirectory.LastError;
  // gmsh chooses its reader by the extension first: a mesh named .stl would go to its STL
  // reader, .gz to a shell command.
  const std::string renamed = Output("tiny_box_mesh.gz");
  std::ifstream in(Data("tiny_box.msh"), std::ios::binary);
  WriteFile(renamed, std::string(std::istreambuf_iterator<char>(in), {}));
  const ReadResult fromRenamed = Read(renamed);
  EXPECT_NE(fromRenamed.LastError.find("must end in .msh"), std::string::npos)
    << fromRenamed.LastError;
}

TEST(GmshCADMeshReader, PreScanNamesTheSectionAndLine)
{
  std::ifstream in(Data("tiny_box.msh"));
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);)
  {
    lines.push_back(l);
  }
  // Change one token of one line (1-based line number) and read the result.
  auto edited = [&](std::size_t lineNumber, int token, const std::string& value)
  {
    std::vector<std::string> copy = lines;
    std::istringstream fields(copy[lineNumber - 1]);
    std::vector<std::string> tokens{ std::istream_iterator<std::string>(fields), {} };
    tokens[static_cast<std::size_t>(token)] = value;
    std::string joined;
    for (const auto& t : tokens)
    {
      joined += (joined.empty() ? "" : " ") + t;
    }
    copy[lineNumber - 1] = joined;
    std::string text;
    for (const auto& l : copy)
    {
      text += l + "\n";
    }
    const std::string path = Output("prescan_edit.msh");
    WriteFile(path, text);
    return ExpectRefusedBeforeGmsh(path);
  };
  const std::size_t nodes =
    static_cast<std::size_t>(std::find(lines.begin(), lines.end(), "$Nodes") - lines.begin()) + 1;
  const std::size_t elements =
    static_cast<std::size_t>(std::find(lines.begin(), lines.end(), "$Elements") - lines.begin()) +
    1;
  // The header's total, a node tag, a coordinate, a block's element type, an element's node.
  const std::string total = edited(nodes + 1, 1, "20");
  EXPECT_NE(total.find("$Nodes, line "), std::string::npos) << total;
  EXPECT_NE(total.find("the 20 nodes the header announces"), std::string::npos) << total;
  EXPECT_NE(edited(nodes + 3, 0, "-0").find("node tag"), std::string::npos);
  EXPECT_NE(edited(nodes + 4, 1, "nan").find("not a finite number"), std::string::npos);
  EXPECT_NE(edited(elements + 2, 2, "76").find("element type 76"), std::string::npos);
  const std::string unknownNode = edited(lines.size() - 1, 2, "99");
  EXPECT_NE(
    unknownNode.find("$Elements, line " + std::to_string(lines.size() - 1)), std::string::npos)
    << unknownNode;
  EXPECT_NE(unknownNode.find("uses node 99"), std::string::npos) << unknownNode;
}

TEST(GmshCADMeshReader, PreScanElementTypesMatchGmsh)
{
  // The pre-scan's table of node counts and dimensions against gmsh's own element properties.
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", 0);
  int compared = 0;
  for (int type = -2; type <= 200; ++type)
  {
    const hcs::MshElementType* entry = hcs::FindMshElementType(type);
    std::string name;
    int dim = 0, order = 0, numNodes = 0, numPrimary = 0;
    std::vector<double> local;
    try
    {
      gmsh::model::mesh::getElementProperties(type, name, dim, order, numNodes, local, numPrimary);
    }
    catch (...)
    {
      // gmsh knows no such type, or cannot build its basis (some high-order prisms).
      EXPECT_TRUE(!entry || (type >= 90 && type <= 117)) << type;
      continue;
    }
    if (entry)
    {
      EXPECT_EQ(entry->Nodes, numNodes) << type << " " << name;
      EXPECT_EQ(entry->Dimension, dim) << type << " " << name;
      ++compared;
    }
  }
  EXPECT_GE(compared, 100);
}
