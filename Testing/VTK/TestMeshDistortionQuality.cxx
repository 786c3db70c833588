// vtkMeshDistortionQuality against independent references: Verdict (through vtkMeshQuality)
// for the shape and scaled-Jacobian metrics, closed forms for regular and inverted elements,
// statistics recomputed here from the per-cell arrays, and the inverted counts of the Data
// meshes recomputed here from signed corner areas.
//
// The exact relations to Verdict that are checked (eta = point-wise distortion):
//  - tetrahedron, triangle: S is constant, and 1 / eta(S) IS Verdict's shape (the mean ratio),
//    so the filter's Quality equals Verdict's shape;
//  - quadrilateral, hexahedron: Verdict's shape is min over corners k of 1 / eta(S_k) with the
//    corner Jacobian S_k (hcs::CornerDistortions), i.e. 1 / max_k eta(S_k); the filter's
//    Quality integrates eta over Gauss points instead and has no exact relation to it;
//  - scaled Jacobian: for valid tetrahedra and quadrilaterals MinimumScaledJacobian equals
//    Verdict's; for hexahedra Verdict also takes the centre frame (the principal axes), so
//    Verdict = min(MinimumScaledJacobian, centre value); for inverted tetrahedra Verdict divides
//    the (negative) determinant by the LARGEST corner edge-length product, the filter takes the
//    minimum over corners, i.e. divides by the SMALLEST one.
#include "vtkGmshCADMeshReader.h"
#include "vtkMeshDistortionQuality.h"

#include "../Core/hcsDistortionTestUtilities.h"
#include "hcsDistortion.h"
#include "hcsElementType.h"
#include "hcsReferenceElement.h"

#include <gtest/gtest.h>

#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdList.h>
#include <vtkMeshQuality.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

using hcs::ElementType;
using hcs::ReferenceElement;

namespace
{

const char* const StatisticsNames[7] = { "Count",
  "Inverted",
  "Minimum",
  "Maximum",
  "Mean",
  "StandardDeviation",
  "MinimumScaledJacobian" };

/// Counts the warnings of an object.
class WarningCounter : public vtkCommand
{
public:
  static WarningCounter* New() { return new WarningCounter; }
  void Execute(vtkObject*, unsigned long event, void* data) override
  {
    if (event == vtkCommand::WarningEvent)
    {
      ++this->Warnings;
      this->Last = data ? static_cast<const char*>(data) : "";
    }
  }
  int Warnings = 0;
  std::string Last;
};

/// A cell with its own nodes: VTK type and 3 doubles per node.
struct Cell
{
  int VTKType;
  std::vector<double> Points;
};

vtkSmartPointer<vtkUnstructuredGrid> MakeGrid(const std::vector<Cell>& cells)
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  grid->Allocate(static_cast<vtkIdType>(cells.size()));
  for (const Cell& cell : cells)
  {
    vtkNew<vtkIdList> ids;
    for (std::size_t i = 0; i < cell.Points.size() / 3; ++i)
    {
      ids->InsertNextId(points->InsertNextPoint(&cell.Points[3 * i]));
    }
    grid->InsertNextCell(cell.VTKType, ids);
  }
  grid->SetPoints(points);
  return grid;
}

/// 3D nodes of an element from its core coordinates; 2D elements are placed in the plane
/// through `origin` spanned by the first two columns of `rotation`.
std::vector<double> Embed(const std::vector<double>& X,
  int dim,
  const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity(),
  const Eigen::Vector3d& origin = Eigen::Vector3d::Zero())
{
  if (dim == 3)
  {
    return X;
  }
  std::vector<double> P;
  for (std::size_t i = 0; i < X.size() / 2; ++i)
  {
    const Eigen::Vector3d p = origin + rotation * Eigen::Vector3d(X[2 * i], X[2 * i + 1], 0.0);
    P.insert(P.end(), { p[0], p[1], p[2] });
  }
  return P;
}

Eigen::Matrix3d RandomRotation3(std::mt19937& rng)
{
  return hcs::testing::RandomRotation(3, rng);
}

struct FilterResult
{
  vtkSmartPointer<vtkUnstructuredGrid> Mesh;
  vtkSmartPointer<vtkTable> Table;
  int Warnings = 0;
  std::string LastWarning;
};

FilterResult RunFilter(vtkUnstructuredGrid* grid, double delta = 0.0)
{
  vtkNew<vtkMeshDistortionQuality> filter;
  vtkNew<WarningCounter> counter;
  filter->AddObserver(vtkCommand::WarningEvent, counter);
  filter->SetInputData(grid);
  filter->SetDelta(delta);
  filter->Update();
  FilterResult result;
  result.Mesh = vtkUnstructuredGrid::SafeDownCast(filter->GetOutputDataObject(0));
  result.Table = vtkTable::SafeDownCast(filter->GetOutputDataObject(1));
  result.Warnings = counter->Warnings;
  result.LastWarning = counter->Last;
  return result;
}

std::vector<double> CellValues(vtkDataSet* grid, const char* name)
{
  vtkDataArray* array = grid->GetCellData()->GetArray(name);
  EXPECT_NE(array, nullptr) << name;
  std::vector<double> values;
  if (array)
  {
    for (vtkIdType c = 0; c < array->GetNumberOfTuples(); ++c)
    {
      values.push_back(array->GetComponent(c, 0));
    }
  }
  return values;
}

/// Verdict's metric through vtkMeshQuality (configured by `configure`), per cell.
template<typename Configure>
std::vector<double> VerdictQuality(vtkUnstructuredGrid* grid, Configure configure)
{
  vtkNew<vtkMeshQuality> quality;
  quality->SetInputData(grid);
  configure(quality.Get());
  quality->Update();
  return CellValues(vtkDataSet::SafeDownCast(quality->GetOutput()), "Quality");
}

/// Random valid element of the reference with a random distortion amplitude up to
/// `maximumAmplitude` (large amplitudes reach poor elements; the rejection sampling of
/// RandomElement needs a reasonable chance of a valid element, hence the per-type bound).
std::vector<double> RandomValid(const ReferenceElement& ref,
  std::mt19937& rng,
  double maximumAmplitude = 0.35)
{
  std::uniform_real_distribution<double> amplitude(0.02, maximumAmplitude);
  return hcs::testing::RandomElement(ref, false, rng, amplitude(rng));
}

/// The ideal element (unit measure) with every coordinate perturbed by up to `amplitude`, no
/// similarity transform, valid or inverted as asked: for tests whose parameters (Delta) are in
/// absolute units of det S.
std::vector<double> UnitScaleElement(const ReferenceElement& ref,
  bool inverted,
  double amplitude,
  std::mt19937& rng)
{
  std::uniform_real_distribution<double> noise(-amplitude, amplitude);
  for (;;)
  {
    std::vector<double> X = hcs::testing::IdealNodes(ref);
    for (double& x : X)
    {
      x += noise(rng);
    }
    if ((hcs::ElementMinimumDeterminant(ref, X.data()) > 0.0) != inverted)
    {
      return X;
    }
  }
}

/// The 3D points of cell c of a grid (3 doubles per node).
std::vector<double> CellPoints(vtkUnstructuredGrid* grid, vtkIdType c)
{
  vtkNew<vtkIdList> ids;
  grid->GetCellPoints(c, ids);
  std::vector<double> P;
  for (vtkIdType i = 0; i < ids->GetNumberOfIds(); ++i)
  {
    double p[3];
    grid->GetPoint(ids->GetId(i), p);
    P.insert(P.end(), { p[0], p[1], p[2] });
  }
  return P;
}

Eigen::Vector3d Node(const std::vector<double>& P, int i)
{
  return Eigen::Vector3d(P[3 * i], P[3 * i + 1], P[3 * i + 2]);
}

/// Scaled Jacobian of the hexahedron's centre frame (the principal axes, each the sum of the
/// four parallel edges), computed from the node coordinates.
double HexCentreScaledJacobian(const std::vector<double>& P)
{
  auto x = [&](int i) { return Node(P, i); };
  const Eigen::Vector3d a = (x(1) - x(0)) + (x(2) - x(3)) + (x(5) - x(4)) + (x(6) - x(7));
  const Eigen::Vector3d b = (x(3) - x(0)) + (x(2) - x(1)) + (x(7) - x(4)) + (x(6) - x(5));
  const Eigen::Vector3d c = (x(4) - x(0)) + (x(5) - x(1)) + (x(6) - x(2)) + (x(7) - x(3));
  return a.normalized().dot(b.normalized().cross(c.normalized()));
}

/// Statistics recomputed from per-cell values: the cells of `cellType` (all supported ones
/// with cellType < 0).
std::vector<double> ExpectedStatistics(vtkUnstructuredGrid* grid, int cellType)
{
  const std::vector<double> q = CellValues(grid, "Quality");
  const std::vector<double> sj = CellValues(grid, "MinimumScaledJacobian");
  const std::vector<double> inv = CellValues(grid, "Inverted");
  std::vector<double> selected;
  double inverted = 0.0;
  double minSJ = std::numeric_limits<double>::infinity();
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    hcs::ElementType type;
    const bool supported = hcs::ElementTypeFromVTKCellType(grid->GetCellType(c), type);
    if (!supported || (cellType >= 0 && grid->GetCellType(c) != cellType))
    {
      continue;
    }
    selected.push_back(q[c]);
    inverted += inv[c];
    minSJ = std::min(minSJ, sj[c]);
  }
  const double n = static_cast<double>(selected.size());
  double mean = 0.0;
  for (double v : selected)
  {
    mean += v / n;
  }
  double variance = 0.0;
  for (double v : selected)
  {
    variance += (v - mean) * (v - mean) / n;
  }
  return { n,
    inverted,
    *std::min_element(selected.begin(), selected.end()),
    *std::max_element(selected.begin(), selected.end()),
    mean,
    std::sqrt(variance),
    minSJ };
}

std::vector<double> StatisticsFromFieldData(vtkUnstructuredGrid* grid, const std::string& name)
{
  vtkDataArray* array = grid->GetFieldData()->GetArray(name.c_str());
  EXPECT_NE(array, nullptr) << name;
  std::vector<double> values;
  if (!array)
  {
    return values;
  }
  EXPECT_EQ(array->GetNumberOfComponents(), 7);
  EXPECT_EQ(array->GetNumberOfTuples(), 1);
  for (int k = 0; k < 7; ++k)
  {
    EXPECT_STREQ(array->GetComponentName(k), StatisticsNames[k]);
    values.push_back(array->GetComponent(0, k));
  }
  return values;
}

} // namespace

// (a) Quality of linear tetrahedra IS Verdict's tet shape; (c) MinimumScaledJacobian IS
// Verdict's tet scaled Jacobian for valid tetrahedra.
TEST(MeshDistortionQuality, TetrahedraMatchVerdictShapeAndScaledJacobian)
{
  std::mt19937 rng(101);
  const ReferenceElement& ref = ReferenceElement::Get(ElementType::Tetrahedron);
  std::vector<Cell> cells;
  for (int e = 0; e < 1000; ++e)
  {
    cells.push_back({ VTK_TETRA, RandomValid(ref, rng, 0.7) });
  }
  // Flattened tetrahedra (apex lowered towards the base, down to slivers) at random similarity
  // transforms: the poor end of the quality range.
  std::uniform_real_distribution<double> height(0.01, 1.0);
  for (int e = 0; e < 200; ++e)
  {
    std::vector<double> Y = hcs::testing::IdealNodes(ref);
    Y[3 * 3 + 2] *= height(rng); // nodes 0, 1, 2 lie in z = 0
    Eigen::VectorXd t = Eigen::VectorXd::Random(3) * 10.0;
    cells.push_back(
      { VTK_TETRA, hcs::testing::Transform(Y, 3, hcs::testing::RandomRotation(3, rng), 2.5, t) });
  }
  auto grid = MakeGrid(cells);
  const FilterResult result = RunFilter(grid);
  EXPECT_EQ(result.Warnings, 0);
  const std::vector<double> quality = CellValues(result.Mesh, "Quality");
  const std::vector<double> sj = CellValues(result.Mesh, "MinimumScaledJacobian");
  const std::vector<double> shape =
    VerdictQuality(grid, [](vtkMeshQuality* m) { m->SetTetQualityMeasureToShape(); });
  const std::vector<double> verdictSJ =
    VerdictQuality(grid, [](vtkMeshQuality* m) { m->SetTetQualityMeasureToScaledJacobian(); });
  ASSERT_EQ(quality.size(), cells.size());
  ASSERT_EQ(shape.size(), cells.size());
  double lowest = 1.0;
  for (std::size_t c = 0; c < cells.size(); ++c)
  {
    EXPECT_NEAR(quality[c], shape[c], 1e-10) << "tet " << c;
    EXPECT_NEAR(sj[c], verdictSJ[c], 1e-10) << "tet " << c;
    lowest = std::min(lowest, quality[c]);
  }
  // The sample must reach well-distorted tetrahedra for the comparison to mean something.
  EXPECT_LT(lowest, 0.3);
}

// (c) For inverted tetrahedra the filter divides the determinant by the smallest corner
// edge-length product, Verdict by the largest: recompute both here.
TEST(MeshDistortionQuality, InvertedTetrahedronScaledJacobian)
{
  std::mt19937 rng(102);
  const ReferenceElement& ref = ReferenceElement::Get(ElementType::Tetrahedron);
  std::vector<Cell> cells;
  for (int e = 0; e < 200; ++e)
  {
    cells.push_back({ VTK_TETRA, hcs::testing::RandomElement(ref, true, rng) });
  }
  auto grid = MakeGrid(cells);
  const FilterResult result = RunFilter(grid);
  const std::vector<double> sj = CellValues(result.Mesh, "MinimumScaledJacobian");
  const std::vector<double> verdictSJ =
    VerdictQuality(grid, [](vtkMeshQuality* m) { m->SetTetQualityMeasureToScaledJacobian(); });
  for (std::size_t c = 0; c < cells.size(); ++c)
  {
    const std::vector<double>& P = cells[c].Points;
    const double det =
      (Node(P, 1) - Node(P, 0)).dot((Node(P, 2) - Node(P, 0)).cross(Node(P, 3) - Node(P, 0)));
    ASSERT_LT(det, 0.0);
    double smallest = std::numeric_limits<double>::infinity();
    double largest = 0.0;
    for (int k = 0; k < 4; ++k)
    {
      double product = 1.0;
      for (int j = 0; j < 4; ++j)
      {
        if (j != k)
        {
          product *= (Node(P, j) - Node(P, k)).norm();
        }
      }
      smallest = std::min(smallest, product);
      largest = std::max(largest, product);
    }
    EXPECT_NEAR(sj[c], std::sqrt(2.0) * det / smallest, 1e-10);
    EXPECT_NEAR(verdictSJ[c], std::sqrt(2.0) * det / largest, 1e-10);
    EXPECT_LE(sj[c], verdictSJ[c] + 1e-12);
  }
}

// (b) Triangles in a random plane of 3D space: Quality = 1 / eta = Verdict's triangle shape.
TEST(MeshDistortionQuality, TrianglesMatchVerdictShape)
{
  std::mt19937 rng(103);
  const ReferenceElement& ref = ReferenceElement::Get(ElementType::Triangle);
  const Eigen::Matrix3d rotation = RandomRotation3(rng);
  const Eigen::Vector3d origin(3.0, -7.0, 11.0);
  std::vector<Cell> cells;
  for (int e = 0; e < 1000; ++e)
  {
    cells.push_back({ VTK_TRIANGLE, Embed(RandomValid(ref, rng, 0.7), 2, rotation, origin) });
  }
  auto grid = MakeGrid(cells);
  const FilterResult result = RunFilter(grid);
  EXPECT_EQ(result.Warnings, 0) << result.LastWarning;
  const std::vector<double> quality = CellValues(result.Mesh, "Quality");
  const std::vector<double> shape =
    VerdictQuality(grid, [](vtkMeshQuality* m) { m->SetTriangleQualityMeasureToShape(); });
  const std::vector<double> verdictSJ =
    VerdictQuality(grid, [](vtkMeshQuality* m) { m->SetTriangleQualityMeasureToScaledJacobian(); });
  const std::vector<double> sj = CellValues(result.Mesh, "MinimumScaledJacobian");
  for (std::size_t c = 0; c < cells.size(); ++c)
  {
    EXPECT_NEAR(quality[c], shape[c], 1e-10) << "triangle " << c;
    EXPECT_NEAR(sj[c], verdictSJ[c], 1e-10) << "triangle " << c;
  }
}

// (b, c) Quadrilaterals: Verdict's shape = min over corners of 1 / eta(S_corner) from
// hcs::CornerDistortions; Verdict's scaled Jacobian = MinimumScaledJacobian (planar quads).
TEST(MeshDistortionQuality, QuadrilateralCornersMatchVerdict)
{
  std::mt19937 rng(104);
  const ReferenceElement& ref = ReferenceElement::Get(ElementType::Quadrilateral);
  const Eigen::Matrix3d rotation = RandomRotation3(rng);
  const Eigen::Vector3d origin(-2.0, 5.0, 1.0);
  std::vector<Cell> cells;
  std::vector<std::vector<double>> planar;
  for (int e = 0; e < 1000; ++e)
  {
    planar.push_back(RandomValid(ref, rng, 0.5));
    cells.push_back({ VTK_QUAD, Embed(planar.back(), 2, rotation, origin) });
  }
  auto grid = MakeGrid(cells);
  const FilterResult result = RunFilter(grid);
  EXPECT_EQ(result.Warnings, 0) << result.LastWarning;
  const std::vector<double> sj = CellValues(result.Mesh, "MinimumScaledJacobian");
  const std::vector<double> shape =
    VerdictQuality(grid, [](vtkMeshQuality* m) { m->SetQuadQualityMeasureToShape(); });
  const std::vector<double> verdictSJ =
    VerdictQuality(grid, [](vtkMeshQuality* m) { m->SetQuadQualityMeasureToScaledJacobian(); });
  ASSERT_EQ(ref.NumberOfCornerFrames(), 4);
  for (std::size_t c = 0; c < cells.size(); ++c)
  {
    double eta[4];
    hcs::CornerDistortions(ref, planar[c].data(), eta);
    const double worst = *std::max_element(eta, eta + 4);
    EXPECT_NEAR(1.0 / worst, shape[c], 1e-10) << "quad " << c;
    EXPECT_NEAR(sj[c], verdictSJ[c], 1e-10) << "quad " << c;
  }
}

// (b, c) Hexahedra: Verdict's shape = min over corners of 1 / eta(S_corner); Verdict's scaled
// Jacobian = min(MinimumScaledJacobian, centre-frame scaled Jacobian). (On valid random
// hexahedra the centre frame was never found below the corners, 0 of 36000 in a separate
// sampling, so in practice Verdict's value is the corner minimum.)
TEST(MeshDistortionQuality, HexahedronCornersMatchVerdict)
{
  std::mt19937 rng(105);
  const ReferenceElement& ref = ReferenceElement::Get(ElementType::Hexahedron);
  std::vector<Cell> cells;
  for (int e = 0; e < 1000; ++e)
  {
    cells.push_back({ VTK_HEXAHEDRON, RandomValid(ref, rng) });
  }
  auto grid = MakeGrid(cells);
  const FilterResult result = RunFilter(grid);
  const std::vector<double> sj = CellValues(result.Mesh, "MinimumScaledJacobian");
  const std::vector<double> shape =
    VerdictQuality(grid, [](vtkMeshQuality* m) { m->SetHexQualityMeasureToShape(); });
  const std::vector<double> verdictSJ =
    VerdictQuality(grid, [](vtkMeshQuality* m) { m->SetHexQualityMeasureToScaledJacobian(); });
  ASSERT_EQ(ref.NumberOfCornerFrames(), 8);
  for (std::size_t c = 0; c < cells.size(); ++c)
  {
    double eta[8];
    hcs::CornerDistortions(ref, cells[c].Points.data(), eta);
    const double worst = *std::max_element(eta, eta + 8);
    EXPECT_NEAR(1.0 / worst, shape[c], 1e-10) << "hex " << c;
    const double centre = HexCentreScaledJacobian(cells[c].Points);
    EXPECT_NEAR(std::min(sj[c], centre), verdictSJ[c], 1e-10) << "hex " << c;
  }
}

// Orientation of wedges and pyramids is VTK's: Verdict's volume is positive exactly for the cells
// the filter calls valid. The cells of vtkWedge's and vtkPyramid's parametric coordinates (also
// gmsh's reference prism and pyramid) are valid, their mirror images inverted; so are random
// valid cells and their mirror images.
TEST(MeshDistortionQuality, WedgeAndPyramidOrientationIsVerdicts)
{
  std::vector<Cell> cells;
  cells.push_back({ VTK_WEDGE, { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 0, 1, 1 } });
  cells.push_back({ VTK_WEDGE, { 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 1, 1, 1, 0, 1 } });
  cells.push_back({ VTK_PYRAMID, { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 0.5, 1 } });
  cells.push_back({ VTK_PYRAMID, { 0, 0, 0, 0, 1, 0, 1, 1, 0, 1, 0, 0, 0.5, 0.5, 1 } });
  std::mt19937 rng(111);
  for (ElementType type : { ElementType::Wedge, ElementType::Pyramid })
  {
    for (int e = 0; e < 200; ++e)
    {
      // Valid ones, and mirror images of valid ones (inverted everywhere: a partly inverted
      // cell may still have a positive Verdict volume).
      std::vector<double> X =
        hcs::testing::RandomElement(ReferenceElement::Get(type), false, rng, 0.2);
      for (std::size_t k = 0; e % 2 == 1 && k < X.size(); k += 3)
      {
        X[k] = -X[k];
      }
      cells.push_back({ hcs::VTKCellTypeFromElementType(type), X });
    }
  }
  auto grid = MakeGrid(cells);
  const FilterResult result = RunFilter(grid);
  const std::vector<double> inverted = CellValues(result.Mesh, "Inverted");
  const std::vector<double> wedgeVolume =
    VerdictQuality(grid, [](vtkMeshQuality* m) { m->SetWedgeQualityMeasureToVolume(); });
  const std::vector<double> pyramidVolume =
    VerdictQuality(grid, [](vtkMeshQuality* m) { m->SetPyramidQualityMeasureToVolume(); });
  ASSERT_EQ(inverted.size(), cells.size());
  EXPECT_EQ(inverted[0], 0.0) << "vtkWedge's parametric wedge";
  EXPECT_EQ(inverted[1], 1.0) << "its mirror image";
  EXPECT_EQ(inverted[2], 0.0) << "vtkPyramid's parametric pyramid";
  EXPECT_EQ(inverted[3], 1.0) << "its mirror image";
  for (std::size_t c = 0; c < cells.size(); ++c)
  {
    const double volume = cells[c].VTKType == VTK_WEDGE ? wedgeVolume[c] : pyramidVolume[c];
    EXPECT_EQ(volume > 0.0, inverted[c] == 0.0) << "cell " << c << " Verdict volume " << volume;
  }
}

// (d) A regular element of each type at a random position, rotation and scale has Quality 1,
// Distortion 1 and MinimumScaledJacobian 1.
TEST(MeshDistortionQuality, RegularElementsHaveQualityOne)
{
  std::mt19937 rng(106);
  std::uniform_real_distribution<double> logScale(-3.0, 3.0);
  std::uniform_real_distribution<double> offset(-50.0, 50.0);
  for (ElementType type : hcs::testing::AllElementTypes)
  {
    const ReferenceElement& ref = ReferenceElement::Get(type);
    const int dim = ref.Dimension();
    const Eigen::Matrix3d plane = RandomRotation3(rng);
    // One scale per grid, as in a real mesh: mixing sizes 1e-3 and 1e3 in one planar frame
    // would only measure the rounding of the projection.
    const double scale = std::pow(10.0, logScale(rng));
    std::vector<Cell> cells;
    for (int e = 0; e < 20; ++e)
    {
      Eigen::VectorXd t(dim);
      for (int k = 0; k < dim; ++k)
      {
        t[k] = scale * offset(rng);
      }
      const std::vector<double> X = hcs::testing::Transform(
        hcs::testing::IdealNodes(ref), dim, hcs::testing::RandomRotation(dim, rng), scale, t);
      cells.push_back({ hcs::VTKCellTypeFromElementType(type), Embed(X, dim, plane) });
    }
    auto grid = MakeGrid(cells);
    const FilterResult result = RunFilter(grid);
    EXPECT_EQ(result.Warnings, 0) << result.LastWarning;
    const std::vector<double> quality = CellValues(result.Mesh, "Quality");
    const std::vector<double> distortion = CellValues(result.Mesh, "Distortion");
    const std::vector<double> sj = CellValues(result.Mesh, "MinimumScaledJacobian");
    const std::vector<double> inverted = CellValues(result.Mesh, "Inverted");
    for (std::size_t c = 0; c < cells.size(); ++c)
    {
      EXPECT_NEAR(quality[c], 1.0, 1e-12) << hcs::ElementTypeName(type) << ' ' << c;
      EXPECT_NEAR(distortion[c], 1.0, 1e-12) << hcs::ElementTypeName(type) << ' ' << c;
      EXPECT_NEAR(sj[c], 1.0, 1e-12) << hcs::ElementTypeName(type) << ' ' << c;
      EXPECT_EQ(inverted[c], 0.0);
    }
  }
}

// (e) Inverted tetrahedron (apex mirrored through the base) and hexahedron (a top node pushed
// through the opposite face), plus random inverted elements of every 3D type.
TEST(MeshDistortionQuality, InvertedCellsAreFlagged)
{
  std::vector<Cell> cells;
  cells.push_back({ VTK_TETRA, { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0.2, 0.2, -0.5 } });
  cells.push_back({ VTK_HEXAHEDRON,
    { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 0.1, 0.1, -0.2, 0, 1, 1 } });
  std::mt19937 rng(107);
  for (ElementType type :
    { ElementType::Tetrahedron, ElementType::Hexahedron, ElementType::Wedge, ElementType::Pyramid })
  {
    for (int e = 0; e < 10; ++e)
    {
      cells.push_back({ hcs::VTKCellTypeFromElementType(type),
        hcs::testing::RandomElement(ReferenceElement::Get(type), true, rng) });
    }
  }
  auto grid = MakeGrid(cells);
  const FilterResult result = RunFilter(grid);
  const std::vector<double> quality = CellValues(result.Mesh, "Quality");
  const std::vector<double> distortion = CellValues(result.Mesh, "Distortion");
  const std::vector<double> inverted = CellValues(result.Mesh, "Inverted");
  const std::vector<double> sj = CellValues(result.Mesh, "MinimumScaledJacobian");
  for (std::size_t c = 0; c < cells.size(); ++c)
  {
    EXPECT_EQ(inverted[c], 1.0) << c;
    EXPECT_EQ(quality[c], 0.0) << c;
    EXPECT_TRUE(std::isinf(distortion[c]) && distortion[c] > 0.0) << c;
  }
  // The two hand-made cells are inverted at a corner: negative scaled Jacobian.
  EXPECT_LT(sj[0], 0.0);
  EXPECT_LT(sj[1], 0.0);
  vtkUnsignedCharArray* flags =
    vtkUnsignedCharArray::SafeDownCast(result.Mesh->GetCellData()->GetArray("Inverted"));
  EXPECT_NE(flags, nullptr);
}

// (f) Unsupported cells get NaN with one warning naming them; lines and vertices get NaN
// silently; statistics (field data and table) equal those recomputed from the cell arrays.
TEST(MeshDistortionQuality, UnsupportedCellsAndStatistics)
{
  std::mt19937 rng(108);
  std::vector<Cell> cells;
  const ReferenceElement& tet = ReferenceElement::Get(ElementType::Tetrahedron);
  const ReferenceElement& hex = ReferenceElement::Get(ElementType::Hexahedron);
  for (int e = 0; e < 30; ++e)
  {
    cells.push_back({ VTK_TETRA, hcs::testing::RandomElement(tet, e % 7 == 3, rng) });
  }
  // A quadratic tetrahedron: the corners of a tet plus edge midpoints.
  {
    const std::vector<double> X = RandomValid(tet, rng);
    std::vector<double> P = X;
    const int edges[6][2] = { { 0, 1 }, { 1, 2 }, { 2, 0 }, { 0, 3 }, { 1, 3 }, { 2, 3 } };
    for (const auto& edge : edges)
    {
      for (int k = 0; k < 3; ++k)
      {
        P.push_back(0.5 * (X[3 * edge[0] + k] + X[3 * edge[1] + k]));
      }
    }
    cells.push_back({ VTK_QUADRATIC_TETRA, P });
  }
  for (int e = 0; e < 12; ++e)
  {
    cells.push_back({ VTK_HEXAHEDRON, hcs::testing::RandomElement(hex, e % 5 == 1, rng) });
  }
  cells.push_back({ VTK_LINE, { 0, 0, 0, 1, 1, 1 } });
  cells.push_back({ VTK_VERTEX, { 2, 2, 2 } });
  auto grid = MakeGrid(cells);
  const vtkIdType quadraticId = 30;
  const vtkIdType lineId = 43;
  const vtkIdType vertexId = 44;
  ASSERT_EQ(grid->GetCellType(quadraticId), VTK_QUADRATIC_TETRA);
  ASSERT_EQ(grid->GetCellType(lineId), VTK_LINE);

  const FilterResult result = RunFilter(grid);
  EXPECT_EQ(result.Warnings, 1);
  EXPECT_NE(result.LastWarning.find("QuadraticTetra"), std::string::npos) << result.LastWarning;
  EXPECT_EQ(result.LastWarning.find("Line"), std::string::npos) << result.LastWarning;
  for (const char* name : { "Quality", "Distortion", "MinimumScaledJacobian" })
  {
    const std::vector<double> values = CellValues(result.Mesh, name);
    ASSERT_EQ(values.size(), cells.size());
    for (vtkIdType c = 0; c < static_cast<vtkIdType>(cells.size()); ++c)
    {
      const bool unsupported = c == quadraticId || c == lineId || c == vertexId;
      const bool inverted = CellValues(result.Mesh, "Inverted")[c] != 0.0;
      if (unsupported)
      {
        EXPECT_TRUE(std::isnan(values[c])) << name << ' ' << c;
      }
      else if (std::string(name) != "Distortion" || !inverted)
      {
        EXPECT_TRUE(std::isfinite(values[c])) << name << ' ' << c;
      }
    }
  }
  const std::vector<double> inverted = CellValues(result.Mesh, "Inverted");
  EXPECT_EQ(inverted[quadraticId], 0.0);
  EXPECT_EQ(inverted[lineId], 0.0);

  const std::map<std::string, int> rows = {
    { "Tetrahedron", VTK_TETRA }, { "Hexahedron", VTK_HEXAHEDRON }, { "All", -1 }
  };
  vtkTable* table = result.Table;
  ASSERT_NE(table, nullptr);
  ASSERT_EQ(table->GetNumberOfRows(), 3);
  ASSERT_EQ(table->GetNumberOfColumns(), 8);
  vtkStringArray* typeColumn = vtkStringArray::SafeDownCast(table->GetColumnByName("CellType"));
  ASSERT_NE(typeColumn, nullptr);
  EXPECT_EQ(typeColumn->GetValue(0), "Tetrahedron");
  EXPECT_EQ(typeColumn->GetValue(1), "Hexahedron");
  EXPECT_EQ(typeColumn->GetValue(2), "All");
  for (vtkIdType r = 0; r < 3; ++r)
  {
    const std::string row = typeColumn->GetValue(r);
    const std::vector<double> expected = ExpectedStatistics(result.Mesh, rows.at(row));
    const std::vector<double> stored = StatisticsFromFieldData(
      result.Mesh, (row == "All" ? std::string("AllCells") : row) + "QualityStatistics");
    ASSERT_EQ(stored.size(), 7u);
    for (int k = 0; k < 7; ++k)
    {
      EXPECT_NEAR(stored[k], expected[k], 1e-12) << row << ' ' << StatisticsNames[k];
      vtkDataArray* column = vtkDataArray::SafeDownCast(table->GetColumnByName(StatisticsNames[k]));
      ASSERT_NE(column, nullptr) << StatisticsNames[k];
      EXPECT_EQ(column->GetComponent(r, 0), stored[k]) << row << ' ' << StatisticsNames[k];
    }
  }
  // The counts themselves, to make sure the recomputation selected the right cells.
  EXPECT_EQ(ExpectedStatistics(result.Mesh, VTK_TETRA)[0], 30.0);
  EXPECT_EQ(ExpectedStatistics(result.Mesh, VTK_TETRA)[1], 4.0);
  EXPECT_EQ(ExpectedStatistics(result.Mesh, VTK_HEXAHEDRON)[1], 3.0);
  EXPECT_EQ(result.Mesh->GetFieldData()->GetArray("WedgeQualityStatistics"), nullptr);
}

// (g) The input is not modified: same arrays, same points, same cells.
TEST(MeshDistortionQuality, InputUnchanged)
{
  std::mt19937 rng(109);
  std::vector<Cell> cells;
  for (int e = 0; e < 10; ++e)
  {
    cells.push_back(
      { VTK_TETRA, RandomValid(ReferenceElement::Get(ElementType::Tetrahedron), rng) });
  }
  auto grid = MakeGrid(cells);
  vtkNew<vtkDoubleArray> pointArray;
  pointArray->SetName("Marker");
  pointArray->SetNumberOfTuples(grid->GetNumberOfPoints());
  pointArray->Fill(3.0);
  grid->GetPointData()->AddArray(pointArray);
  vtkNew<vtkDoubleArray> fieldArray;
  fieldArray->SetName("Note");
  fieldArray->InsertNextValue(1.0);
  grid->GetFieldData()->AddArray(fieldArray);
  std::vector<double> pointsBefore;
  for (vtkIdType p = 0; p < grid->GetNumberOfPoints(); ++p)
  {
    double x[3];
    grid->GetPoint(p, x);
    pointsBefore.insert(pointsBefore.end(), { x[0], x[1], x[2] });
  }
  vtkPoints* pointsObject = grid->GetPoints();

  const FilterResult result = RunFilter(grid, 1e-3);
  EXPECT_EQ(grid->GetCellData()->GetNumberOfArrays(), 0);
  EXPECT_EQ(grid->GetPointData()->GetNumberOfArrays(), 1);
  EXPECT_EQ(grid->GetFieldData()->GetNumberOfArrays(), 1);
  EXPECT_EQ(grid->GetNumberOfCells(), 10);
  EXPECT_EQ(grid->GetPoints(), pointsObject);
  ASSERT_EQ(3 * grid->GetNumberOfPoints(), static_cast<vtkIdType>(pointsBefore.size()));
  for (vtkIdType p = 0; p < grid->GetNumberOfPoints(); ++p)
  {
    double x[3];
    grid->GetPoint(p, x);
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_EQ(x[k], pointsBefore[3 * p + k]);
    }
  }
  // The output carries the input's arrays plus the new ones.
  EXPECT_EQ(result.Mesh->GetCellData()->GetNumberOfArrays(), 4);
  EXPECT_NE(result.Mesh->GetPointData()->GetArray("Marker"), nullptr);
  EXPECT_NE(result.Mesh->GetFieldData()->GetArray("Note"), nullptr);
  EXPECT_NE(result.Mesh->GetFieldData()->GetArray("TetrahedronQualityStatistics"), nullptr);
  EXPECT_NE(result.Mesh->GetFieldData()->GetArray("AllCellsQualityStatistics"), nullptr);
}

// (h) Delta > 0: inverted cells get a finite Distortion equal to the closed form of the
// regularized distortion (1-point rule of the tetrahedron), Quality stays 0.
TEST(MeshDistortionQuality, RegularizedDistortionOfInvertedCells)
{
  std::mt19937 rng(110);
  const ReferenceElement& ref = ReferenceElement::Get(ElementType::Tetrahedron);
  std::vector<Cell> cells;
  for (int e = 0; e < 20; ++e)
  {
    // Edges of the unit-volume tetrahedron are about 2 long: inverting needs large noise.
    const bool invert = e % 2 == 0;
    cells.push_back({ VTK_TETRA, UnitScaleElement(ref, invert, invert ? 1.5 : 0.3, rng) });
  }
  for (int e = 0; e < 5; ++e)
  {
    cells.push_back({ VTK_HEXAHEDRON,
      UnitScaleElement(ReferenceElement::Get(ElementType::Hexahedron), true, 0.6, rng) });
  }
  auto grid = MakeGrid(cells);
  const double delta = 0.05;
  const FilterResult regularized = RunFilter(grid, delta);
  const FilterResult plain = RunFilter(grid, 0.0);
  const std::vector<double> distortion = CellValues(regularized.Mesh, "Distortion");
  const std::vector<double> quality = CellValues(regularized.Mesh, "Quality");
  const std::vector<double> inverted = CellValues(regularized.Mesh, "Inverted");
  const std::vector<double> plainDistortion = CellValues(plain.Mesh, "Distortion");

  // Ideal edge matrix of the tetrahedron: S = E_physical E_ideal^-1 for a linear tet.
  const double* Y = ref.IdealNodes();
  Eigen::Matrix3d idealEdges;
  for (int j = 0; j < 3; ++j)
  {
    for (int r = 0; r < 3; ++r)
    {
      idealEdges(r, j) = Y[3 * (j + 1) + r] - Y[r];
    }
  }
  for (std::size_t c = 0; c < cells.size(); ++c)
  {
    EXPECT_TRUE(std::isfinite(distortion[c]) && distortion[c] > 0.0) << c;
    if (inverted[c] != 0.0)
    {
      EXPECT_EQ(quality[c], 0.0) << c;
      EXPECT_TRUE(std::isinf(plainDistortion[c])) << c;
    }
    else
    {
      // Regularization only lowers the determinant factor's denominator slightly: h > sigma.
      EXPECT_LE(distortion[c], plainDistortion[c] * (1.0 + 1e-12)) << c;
      EXPECT_NEAR(quality[c], 1.0 / distortion[c], 1e-14) << c;
    }
    if (cells[c].VTKType != VTK_TETRA)
    {
      continue;
    }
    const std::vector<double>& P = cells[c].Points;
    Eigen::Matrix3d edges;
    for (int j = 0; j < 3; ++j)
    {
      edges.col(j) = Node(P, j + 1) - Node(P, 0);
    }
    const Eigen::Matrix3d S = edges * idealEdges.inverse();
    const double sigma = S.determinant();
    // h(sigma) of Eq. 2; for sigma < 0 in the form without cancellation.
    const double r = std::sqrt(sigma * sigma + 4.0 * delta * delta);
    const double h = sigma >= 0.0 ? 0.5 * (sigma + r) : 2.0 * delta * delta / (r - sigma);
    const double eta = S.squaredNorm() / (3.0 * std::pow(h, 2.0 / 3.0));
    EXPECT_NEAR(distortion[c], eta, 1e-9 * eta) << c;
  }
}

// Planar triangles in a random plane, one of them flipped: the mesh frame detects it, no
// warning. The same cells wrapped on a cylinder: per-cell frames with one warning.
TEST(MeshDistortionQuality, PlanarAndCurvedSurfaces)
{
  std::mt19937 rng(111);
  const Eigen::Matrix3d rotation = RandomRotation3(rng);
  const Eigen::Vector3d origin(1.0, 2.0, 3.0);
  // A structured n x n grid of triangles on [0, 1]^2, the first triangle flipped.
  const int n = 6;
  std::vector<Cell> flat, curved;
  auto planePoint = [&](double u, double v) { return Embed({ u, v }, 2, rotation, origin); };
  auto cylinderPoint = [&](double u, double v) {
    return std::vector<double>{ std::cos(u), std::sin(u), v };
  };
  for (int i = 0; i < n; ++i)
  {
    for (int j = 0; j < n; ++j)
    {
      const double u0 = double(i) / n, u1 = double(i + 1) / n;
      const double v0 = double(j) / n, v1 = double(j + 1) / n;
      const double tris[2][6] = { { u0, v0, u1, v0, u1, v1 }, { u0, v0, u1, v1, u0, v1 } };
      for (int t = 0; t < 2; ++t)
      {
        std::vector<double> P, Q;
        int order[3] = { 0, 1, 2 };
        if (i == 0 && j == 0 && t == 0)
        {
          std::swap(order[1], order[2]);
        }
        for (int k : order)
        {
          const std::vector<double> p = planePoint(tris[t][2 * k], tris[t][2 * k + 1]);
          const std::vector<double> q = cylinderPoint(tris[t][2 * k], tris[t][2 * k + 1]);
          P.insert(P.end(), p.begin(), p.end());
          Q.insert(Q.end(), q.begin(), q.end());
        }
        flat.push_back({ VTK_TRIANGLE, P });
        curved.push_back({ VTK_TRIANGLE, Q });
      }
    }
  }
  const FilterResult planar = RunFilter(MakeGrid(flat));
  EXPECT_EQ(planar.Warnings, 0) << planar.LastWarning;
  const std::vector<double> planarInverted = CellValues(planar.Mesh, "Inverted");
  for (std::size_t c = 0; c < flat.size(); ++c)
  {
    EXPECT_EQ(planarInverted[c], c == 0 ? 1.0 : 0.0) << c;
  }
  EXPECT_EQ(StatisticsFromFieldData(planar.Mesh, "TriangleQualityStatistics")[1], 1.0);

  const FilterResult surface = RunFilter(MakeGrid(curved));
  EXPECT_EQ(surface.Warnings, 1);
  EXPECT_NE(surface.LastWarning.find("curved"), std::string::npos) << surface.LastWarning;
  const std::vector<double> quality = CellValues(surface.Mesh, "Quality");
  for (std::size_t c = 0; c < curved.size(); ++c)
  {
    // Each cell in its own plane: a valid-looking, finite quality (the flip is not detected,
    // as documented).
    EXPECT_TRUE(quality[c] > 0.0 && quality[c] <= 1.0) << c;
  }
}

TEST(MeshDistortionQuality, EmptyInput)
{
  vtkNew<vtkUnstructuredGrid> empty;
  const FilterResult result = RunFilter(empty);
  ASSERT_NE(result.Mesh, nullptr);
  EXPECT_EQ(result.Mesh->GetNumberOfCells(), 0);
  EXPECT_EQ(result.Warnings, 0);
  ASSERT_NE(result.Table, nullptr);
  // Only the All row, with no cells.
  ASSERT_EQ(result.Table->GetNumberOfRows(), 1);
  EXPECT_EQ(result.Table->GetValueByName(0, "Count").ToDouble(), 0.0);
  EXPECT_TRUE(std::isnan(result.Table->GetValueByName(0, "Mean").ToDouble()));
}

// Cells that cannot be measured (a NaN coordinate; coordinates of 1e300, whose determinant
// overflows) get NaN quality and one warning counting them, not a silent NaN in the statistics.
TEST(MeshDistortionQuality, UndefinedQualityIsReported)
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> unit = { 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1 };
  std::vector<double> huge = unit;
  for (double& x : huge)
  {
    x *= 1e300;
  }
  std::vector<double> notFinite = unit;
  notFinite[4] = nan;
  auto grid = MakeGrid({ { VTK_TETRA, unit }, { VTK_TETRA, huge }, { VTK_TETRA, notFinite } });
  const FilterResult result = RunFilter(grid);
  const std::vector<double> quality = CellValues(result.Mesh, "Quality");
  ASSERT_EQ(quality.size(), 3u);
  EXPECT_TRUE(std::isfinite(quality[0]));
  EXPECT_TRUE(std::isnan(quality[1]));
  EXPECT_TRUE(std::isnan(quality[2]));
  EXPECT_EQ(result.Warnings, 1);
  EXPECT_NE(result.LastWarning.find("2 cells have no defined quality"), std::string::npos)
    << result.LastWarning;

  // A measurable mesh gives no such warning.
  const FilterResult valid = RunFilter(MakeGrid({ { VTK_TETRA, unit } }));
  EXPECT_EQ(valid.Warnings, 0) << valid.LastWarning;
}

// Table 1 on the Data meshes: the inverted counts documented in Data/README.md, and the same
// cells as recomputed here from the signed corner areas against +z (the face normal).
TEST(MeshDistortionQuality, Fig1FaceStatistics)
{
  struct Case
  {
    const char* File;
    const char* Type;
    double Count;
    double Inverted;
  };
  for (const Case& test : { Case{ "fig1_face.msh", "Quadrilateral", 144, 8 },
         Case{ "fig1_face_tri.msh", "Triangle", 288, 11 } })
  {
    vtkNew<vtkGmshCADMeshReader> reader;
    reader->SetFileName((std::string(HCS_DATA_DIR) + "/" + test.File).c_str());
    reader->Update();
    vtkUnstructuredGrid* mesh = reader->GetOutput();
    ASSERT_GT(mesh->GetNumberOfCells(), 0) << test.File;
    const FilterResult result = RunFilter(mesh);
    EXPECT_EQ(result.Warnings, 0) << result.LastWarning;
    const std::vector<double> stats =
      StatisticsFromFieldData(result.Mesh, std::string(test.Type) + "QualityStatistics");
    ASSERT_EQ(stats.size(), 7u);
    EXPECT_EQ(stats[0], test.Count) << test.File;
    EXPECT_EQ(stats[1], test.Inverted) << test.File;
    const std::vector<double> inverted = CellValues(result.Mesh, "Inverted");
    for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
    {
      const std::vector<double> P = CellPoints(mesh, c);
      const int nodes = static_cast<int>(P.size() / 3);
      bool negative = false;
      for (int k = 0; k < nodes; ++k)
      {
        const Eigen::Vector3d a = Node(P, (k + 1) % nodes) - Node(P, k);
        const Eigen::Vector3d b = Node(P, (k + nodes - 1) % nodes) - Node(P, k);
        negative = negative || a.cross(b).z() <= 0.0;
      }
      EXPECT_EQ(inverted[c], negative ? 1.0 : 0.0) << test.File << " cell " << c;
    }
  }
}
