// Shared pieces of the end-to-end smoother tests (TestSmoother*.cxx): read a Data mesh, run
// vtkHierarchicalCADSmoother (hierarchical or fixed-boundary), summarize the per-cell quality the
// filter wrote, and an OpenCASCADE reference for the CAD checks.
//
// Why a separate OCCT reference: the smoother keeps its nodes on the model through hcsOCCTModel
// and the stored parameters. Checking the output with the same code or the same parameters would
// only show that the smoother is consistent with itself. The reference here reads the STEP file
// on its own (STEPControl_Reader, TopExp::MapShapes) and measures the distance of each output
// POSITION to the trimmed entity with BRepExtrema_DistShapeShape, so a node that drifted off its
// curve, or slid on the untrimmed surface outside its face, is caught whatever its parameters say.
//
// The inverted count is also recomputed here from corner Jacobians (the definition of
// Data/README.md), independently of vtkMeshDistortionQuality's Inverted array.
#pragma once

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkGmshCADMeshReader.h>
#include <vtkHierarchicalCADSmoother.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkMeshDistortionQuality.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkUnstructuredGrid.h>

#include <BRepAdaptor_Curve.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepExtrema_DistShapeShape.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <STEPControl_Reader.hxx>
#include <TopAbs_ShapeEnum.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <TopoDS_Vertex.hxx>
#include <gp_Pnt.hxx>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace hcs_test
{

inline std::string DataPath(const std::string& file)
{
  return std::string(HCS_DATA_DIR) + "/" + file;
}

/// Counts the error events of an algorithm and keeps the last message.
class ErrorCounter : public vtkCommand
{
public:
  static ErrorCounter* New() { return new ErrorCounter; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    ++this->Count;
    this->Last = data ? static_cast<const char*>(data) : "";
  }
  int Count = 0;
  std::string Last;
};

/// The mesh as vtkGmshCADMeshReader gives it, its classification validated against `step`.
/// Returns null (and prints the reason) when the read fails.
inline vtkSmartPointer<vtkUnstructuredGrid> ReadMesh(const std::string& msh,
  const std::string& step)
{
  vtkNew<vtkGmshCADMeshReader> reader;
  vtkNew<ErrorCounter> errors;
  reader->AddObserver(vtkCommand::ErrorEvent, errors);
  reader->SetFileName(msh.c_str());
  reader->SetCADFileName(step.c_str());
  if (!reader->Update(0, nullptr) || errors->Count > 0)
  {
    std::cerr << "reading " << msh << " failed: " << errors->Last << "\n";
    return nullptr;
  }
  // A copy owned by the caller, detached from the reader (and from gmsh's state).
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->DeepCopy(reader->GetOutput());
  return grid;
}

struct SmoothingRun
{
  bool Ok = false;
  int Errors = 0;
  std::string LastError;
  vtkSmartPointer<vtkUnstructuredGrid> Grid; ///< output port 0 (a copy)
  vtkSmartPointer<vtkTable> History;         ///< output port 1 (a copy)
  double Seconds = 0.0;                      ///< wall time of the Update
  double Tolerance = 0.0;                    ///< the smoother's settings of this run
  int MaximumSweeps = 0;
};

/// Runs the smoother with its defaults; fixedBoundary switches the curve and surface stages off
/// (the classic smoother of the paper's Fig. 1(b)); maximumSweeps > 0 replaces the default.
inline SmoothingRun Smooth(vtkUnstructuredGrid* input,
  const std::string& step,
  bool fixedBoundary,
  int maximumSweeps = 0)
{
  vtkNew<vtkHierarchicalCADSmoother> smoother;
  if (maximumSweeps > 0)
  {
    smoother->SetMaximumSweeps(maximumSweeps);
  }
  vtkNew<ErrorCounter> errors;
  smoother->AddObserver(vtkCommand::ErrorEvent, errors);
  smoother->SetInputData(input);
  smoother->SetCADFileName(step.c_str());
  if (fixedBoundary)
  {
    smoother->SmoothCurvesOff();
    smoother->SmoothSurfacesOff();
  }
  const auto start = std::chrono::steady_clock::now();
  SmoothingRun run;
  run.Ok = smoother->Update(0, nullptr) != 0;
  run.Seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.Errors = errors->Count;
  run.LastError = errors->Last;
  run.Tolerance = smoother->GetTolerance();
  run.MaximumSweeps = smoother->GetMaximumSweeps();
  run.Grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  run.Grid->DeepCopy(smoother->GetOutputDataObject(0));
  run.History = vtkSmartPointer<vtkTable>::New();
  if (auto* history = vtkTable::SafeDownCast(smoother->GetOutputDataObject(1)))
  {
    run.History->DeepCopy(history);
  }
  return run;
}

/// One column of the paper's Table 1, from the Quality and Inverted cell arrays of a grid.
struct QualitySummary
{
  long long Count = 0;
  long long Inverted = 0;
  double Minimum = 0.0;
  double Maximum = 0.0;
  double Mean = 0.0;
  double StandardDeviation = 0.0;
  bool Valid = false; ///< both arrays present with one value per cell
};

inline QualitySummary Summarize(vtkUnstructuredGrid* grid)
{
  QualitySummary summary;
  vtkDataArray* quality = grid->GetCellData()->GetArray("Quality");
  vtkDataArray* inverted = grid->GetCellData()->GetArray("Inverted");
  const vtkIdType cells = grid->GetNumberOfCells();
  if (!quality || !inverted || quality->GetNumberOfTuples() != cells ||
      inverted->GetNumberOfTuples() != cells || cells == 0)
  {
    return summary;
  }
  summary.Valid = true;
  summary.Count = cells;
  summary.Minimum = std::numeric_limits<double>::infinity();
  summary.Maximum = -std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (vtkIdType c = 0; c < cells; ++c)
  {
    const double q = quality->GetTuple1(c);
    summary.Inverted += inverted->GetTuple1(c) != 0.0 ? 1 : 0;
    summary.Minimum = std::min(summary.Minimum, q);
    summary.Maximum = std::max(summary.Maximum, q);
    sum += q;
  }
  summary.Mean = sum / static_cast<double>(cells);
  double squares = 0.0;
  for (vtkIdType c = 0; c < cells; ++c)
  {
    const double d = quality->GetTuple1(c) - summary.Mean;
    squares += d * d;
  }
  summary.StandardDeviation = std::sqrt(squares / static_cast<double>(cells));
  return summary;
}

inline void PrintTableHeader(const std::string& title)
{
  std::printf("%s\n%-34s %9s %9s %8s %8s %8s %9s %8s\n",
    title.c_str(),
    "mesh",
    "elements",
    "inverted",
    "minimum",
    "maximum",
    "mean",
    "deviation",
    "seconds");
}

inline void PrintTableRow(const std::string& name, const QualitySummary& s, double seconds = 0.0)
{
  std::printf("%-34s %9lld %9lld %8.4f %8.4f %8.4f %9.4f %8.2f\n",
    name.c_str(),
    s.Count,
    s.Inverted,
    s.Minimum,
    s.Maximum,
    s.Mean,
    s.StandardDeviation,
    seconds);
  std::fflush(stdout);
}

namespace detail
{
inline void Sub(const double a[3], const double b[3], double r[3])
{
  r[0] = a[0] - b[0];
  r[1] = a[1] - b[1];
  r[2] = a[2] - b[2];
}
inline double Triple(const double a[3], const double b[3], const double c[3])
{
  return (a[1] * b[2] - a[2] * b[1]) * c[0] + (a[2] * b[0] - a[0] * b[2]) * c[1] +
         (a[0] * b[1] - a[1] * b[0]) * c[2];
}
}

/// Number of cells with a non-positive corner Jacobian: the triple product of the three edges at
/// each hexahedron corner, the signed volume of a tetrahedron, the z component of the corner
/// cross products of planar quadrilaterals and triangles (face normal +z, as Data/README.md).
/// Returns -1 if a cell of another type is present.
inline long long CountInvertedByCornerJacobians(vtkUnstructuredGrid* grid)
{
  long long inverted = 0;
  vtkNew<vtkIdList> ids;
  double p[8][3];
  const double up[3] = { 0.0, 0.0, 1.0 };
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
  {
    const int type = grid->GetCellType(c);
    grid->GetCellPoints(c, ids);
    const vtkIdType n = ids->GetNumberOfIds();
    for (vtkIdType k = 0; k < n && k < 8; ++k)
    {
      grid->GetPoint(ids->GetId(k), p[k]);
    }
    double e1[3], e2[3], e3[3];
    double minimum = std::numeric_limits<double>::infinity();
    if (type == VTK_HEXAHEDRON && n == 8)
    {
      for (int corner = 0; corner < 8; ++corner)
      {
        // Bottom corners 0-3 see (next, previous, above); top corners 4-7 see (next, previous,
        // below), which flips the orientation, hence the sign.
        const int base = corner < 4 ? 0 : 4;
        const int local = corner - base;
        detail::Sub(p[base + (local + 1) % 4], p[corner], e1);
        detail::Sub(p[base + (local + 3) % 4], p[corner], e2);
        detail::Sub(p[corner < 4 ? corner + 4 : corner - 4], p[corner], e3);
        const double sign = corner < 4 ? 1.0 : -1.0;
        minimum = std::min(minimum, sign * detail::Triple(e1, e2, e3));
      }
    }
    else if (type == VTK_TETRA && n == 4)
    {
      detail::Sub(p[1], p[0], e1);
      detail::Sub(p[2], p[0], e2);
      detail::Sub(p[3], p[0], e3);
      minimum = detail::Triple(e1, e2, e3);
    }
    else if ((type == VTK_QUAD && n == 4) || (type == VTK_TRIANGLE && n == 3))
    {
      for (int corner = 0; corner < n; ++corner)
      {
        detail::Sub(p[(corner + 1) % n], p[corner], e1);
        detail::Sub(p[(corner + n - 1) % n], p[corner], e2);
        minimum = std::min(minimum, detail::Triple(e1, e2, up));
      }
    }
    else
    {
      return -1;
    }
    inverted += minimum <= 0.0 ? 1 : 0;
  }
  return inverted;
}

/// Points and parametric coordinates of a grid, to check later that it was not modified.
struct GridSnapshot
{
  std::vector<double> Points;
  std::vector<double> Parameters;
  vtkIdType Cells = 0;
  int PointArrays = 0;
  int CellArrays = 0;

  explicit GridSnapshot(vtkUnstructuredGrid* grid)
  {
    this->Points.resize(3 * static_cast<std::size_t>(grid->GetNumberOfPoints()));
    for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
    {
      grid->GetPoint(i, &this->Points[3 * i]);
    }
    if (vtkDataArray* uv = grid->GetPointData()->GetArray("CADParametricCoordinates"))
    {
      for (vtkIdType i = 0; i < uv->GetNumberOfTuples(); ++i)
      {
        this->Parameters.push_back(uv->GetComponent(i, 0));
        this->Parameters.push_back(uv->GetComponent(i, 1));
      }
    }
    this->Cells = grid->GetNumberOfCells();
    this->PointArrays = grid->GetPointData()->GetNumberOfArrays();
    this->CellArrays = grid->GetCellData()->GetNumberOfArrays();
  }
  bool operator==(const GridSnapshot& other) const
  {
    return this->Points == other.Points && this->Parameters == other.Parameters &&
           this->Cells == other.Cells && this->PointArrays == other.PointArrays &&
           this->CellArrays == other.CellArrays;
  }
};

/// Number of CAD-vertex nodes (CADEntityDimension 0) whose output position differs in any bit
/// from the input one; -1 if the grids do not match.
inline long long CountMovedVertexNodes(vtkUnstructuredGrid* input, vtkUnstructuredGrid* output)
{
  vtkDataArray* dimension = input->GetPointData()->GetArray("CADEntityDimension");
  if (!dimension || input->GetNumberOfPoints() != output->GetNumberOfPoints())
  {
    return -1;
  }
  long long moved = 0;
  for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
  {
    if (dimension->GetTuple1(i) == 0.0)
    {
      double a[3], b[3];
      input->GetPoint(i, a);
      output->GetPoint(i, b);
      moved += (a[0] != b[0] || a[1] != b[1] || a[2] != b[2]) ? 1 : 0;
    }
  }
  return moved;
}

/// Largest deviation from the CAD model of the curve and surface nodes of a grid, and the count
/// of nodes checked, per entity dimension (index 1 curves, 2 surfaces).
struct CADDeviation
{
  double Maximum[3] = { 0.0, 0.0, 0.0 };
  vtkIdType Worst[3] = { -1, -1, -1 };
  long long Checked[3] = { 0, 0, 0 };
  long long BadTags = 0; ///< nodes whose tag is not an entity of the model
};

/// The STEP model read by OpenCASCADE directly, entities numbered by TopExp::MapShapes (the
/// numbering gmsh gives the entities of a STEP file it reads).
class OCCTReference
{
public:
  explicit OCCTReference(const std::string& stepFile)
  {
    STEPControl_Reader reader;
    if (reader.ReadFile(stepFile.c_str()) != IFSelect_RetDone || reader.TransferRoots() == 0)
    {
      return;
    }
    this->Shape = reader.OneShape();
    if (this->Shape.IsNull())
    {
      return;
    }
    TopExp::MapShapes(this->Shape, TopAbs_VERTEX, this->Entities[0]);
    TopExp::MapShapes(this->Shape, TopAbs_EDGE, this->Entities[1]);
    TopExp::MapShapes(this->Shape, TopAbs_FACE, this->Entities[2]);
    Bnd_Box box;
    // Exact geometric box, not enlarged by tolerances or triangulation.
    BRepBndLib::AddOptimal(this->Shape, box, false, false);
    this->Size = std::sqrt(box.SquareExtent());
    this->Loaded = true;
  }

  bool IsLoaded() const { return this->Loaded; }
  /// Diagonal of the model's bounding box.
  double ModelSize() const { return this->Size; }
  int NumberOfEntities(int dimension) const { return this->Entities[dimension].Extent(); }

  /// Euclidean distance from `point` to the (trimmed) entity; +inf if the tag is unknown or the
  /// computation fails.
  double DistanceToEntity(int dimension, int tag, const double point[3]) const
  {
    if (dimension < 0 || dimension > 2 || tag < 1 || tag > this->Entities[dimension].Extent())
    {
      return std::numeric_limits<double>::infinity();
    }
    const TopoDS_Vertex node = BRepBuilderAPI_MakeVertex(gp_Pnt(point[0], point[1], point[2]));
    BRepExtrema_DistShapeShape distance(
      node, this->Entities[dimension].FindKey(tag), Extrema_ExtFlag_MIN);
    if (!distance.IsDone() || distance.NbSolution() == 0)
    {
      return std::numeric_limits<double>::infinity();
    }
    return distance.Value();
  }

  /// Position of the parameters (t on an edge, (u,v) on a face) through BRepAdaptor; false if
  /// the tag is unknown.
  bool Evaluate(int dimension, int tag, double u, double v, double point[3]) const
  {
    if (dimension < 1 || dimension > 2 || tag < 1 || tag > this->Entities[dimension].Extent())
    {
      return false;
    }
    gp_Pnt p;
    if (dimension == 1)
    {
      auto& curve = this->Curves[tag];
      if (curve.IsNull())
      {
        curve = new BRepAdaptor_Curve(TopoDS::Edge(this->Entities[1].FindKey(tag)));
      }
      p = curve->Value(u);
    }
    else
    {
      auto& surface = this->Surfaces[tag];
      if (surface.IsNull())
      {
        surface = new BRepAdaptor_Surface(TopoDS::Face(this->Entities[2].FindKey(tag)));
      }
      p = surface->Value(u, v);
    }
    point[0] = p.X();
    point[1] = p.Y();
    point[2] = p.Z();
    return true;
  }

  /// Distance of every curve/surface node's position to its entity.
  CADDeviation PositionDeviation(vtkUnstructuredGrid* grid) const
  {
    CADDeviation deviation;
    vtkDataArray* dimension = grid->GetPointData()->GetArray("CADEntityDimension");
    vtkDataArray* tag = grid->GetPointData()->GetArray("CADEntityTag");
    if (!dimension || !tag)
    {
      deviation.BadTags = grid->GetNumberOfPoints();
      return deviation;
    }
    for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
    {
      const int d = static_cast<int>(dimension->GetTuple1(i));
      if (d != 1 && d != 2)
      {
        continue;
      }
      double p[3];
      grid->GetPoint(i, p);
      const double distance = this->DistanceToEntity(d, static_cast<int>(tag->GetTuple1(i)), p);
      Record(deviation, d, i, distance);
    }
    return deviation;
  }

  /// Distance between every curve/surface node's position and the point its stored
  /// CADParametricCoordinates evaluate to.
  CADDeviation ParameterDeviation(vtkUnstructuredGrid* grid) const
  {
    CADDeviation deviation;
    vtkDataArray* dimension = grid->GetPointData()->GetArray("CADEntityDimension");
    vtkDataArray* tag = grid->GetPointData()->GetArray("CADEntityTag");
    vtkDataArray* uv = grid->GetPointData()->GetArray("CADParametricCoordinates");
    if (!dimension || !tag || !uv || uv->GetNumberOfComponents() != 2)
    {
      deviation.BadTags = grid->GetNumberOfPoints();
      return deviation;
    }
    for (vtkIdType i = 0; i < grid->GetNumberOfPoints(); ++i)
    {
      const int d = static_cast<int>(dimension->GetTuple1(i));
      if (d != 1 && d != 2)
      {
        continue;
      }
      double p[3], q[3];
      grid->GetPoint(i, p);
      double distance = std::numeric_limits<double>::infinity();
      if (this->Evaluate(d,
            static_cast<int>(tag->GetTuple1(i)),
            uv->GetComponent(i, 0),
            uv->GetComponent(i, 1),
            q))
      {
        distance = std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                             (p[2] - q[2]) * (p[2] - q[2]));
      }
      Record(deviation, d, i, distance);
    }
    return deviation;
  }

private:
  static void Record(CADDeviation& deviation, int dimension, vtkIdType node, double distance)
  {
    ++deviation.Checked[dimension];
    if (!std::isfinite(distance))
    {
      ++deviation.BadTags;
    }
    // !(a <= b) so that a NaN becomes the worst node.
    if (!(distance <= deviation.Maximum[dimension]))
    {
      deviation.Maximum[dimension] = distance;
      deviation.Worst[dimension] = node;
    }
  }

  TopoDS_Shape Shape;
  TopTools_IndexedMapOfShape Entities[3];
  double Size = 0.0;
  bool Loaded = false;
  mutable std::map<int, Handle(BRepAdaptor_Curve)> Curves;
  mutable std::map<int, Handle(BRepAdaptor_Surface)> Surfaces;
};

/// Integer value of a one-tuple field data array, or `missing` when absent.
inline long long FieldInteger(vtkUnstructuredGrid* grid, const char* name, long long missing = -1)
{
  vtkDataArray* array = vtkDataArray::SafeDownCast(grid->GetFieldData()->GetAbstractArray(name));
  return array && array->GetNumberOfTuples() == 1 ? static_cast<long long>(array->GetTuple1(0))
                                                  : missing;
}

inline std::string FieldString(vtkUnstructuredGrid* grid, const char* name)
{
  auto* array = vtkStringArray::SafeDownCast(grid->GetFieldData()->GetAbstractArray(name));
  return array && array->GetNumberOfValues() > 0 ? array->GetValue(0) : std::string("(missing)");
}

/// A column of the history table as doubles (empty if absent).
inline std::vector<double> HistoryColumn(vtkTable* history, const char* name)
{
  std::vector<double> values;
  auto* column = vtkDataArray::SafeDownCast(history->GetColumnByName(name));
  if (column)
  {
    for (vtkIdType r = 0; r < column->GetNumberOfTuples(); ++r)
    {
      values.push_back(column->GetTuple1(r));
    }
  }
  return values;
}

/// The input's quality arrays as the smoother's output would carry them, computed by
/// vtkMeshDistortionQuality on a copy (the "input" row of Table 1).
inline vtkSmartPointer<vtkUnstructuredGrid> WithQuality(vtkUnstructuredGrid* grid)
{
  vtkNew<vtkMeshDistortionQuality> quality;
  quality->SetInputData(grid);
  auto result = vtkSmartPointer<vtkUnstructuredGrid>::New();
  if (quality->Update(0, nullptr))
  {
    result->DeepCopy(quality->GetOutput());
  }
  return result;
}

/// Every point of the documented output contract of vtkHierarchicalCADSmoother that `run`
/// violates for `input`, one line each (empty when the output conforms).
inline std::vector<std::string> OutputContractViolations(vtkUnstructuredGrid* input,
  const SmoothingRun& run)
{
  std::vector<std::string> violations;
  auto fail = [&violations](const std::string& what) { violations.push_back(what); };
  vtkUnstructuredGrid* output = run.Grid;
  if (!run.Ok || !output)
  {
    fail("the request failed: " + run.LastError);
    return violations;
  }
  if (run.Errors != 0)
  {
    fail("error events: " + run.LastError);
  }
  const vtkIdType cells = input->GetNumberOfCells();
  if (output->GetNumberOfPoints() != input->GetNumberOfPoints() ||
      output->GetNumberOfCells() != cells)
  {
    fail("point or cell count differs from the input");
    return violations;
  }
  if (!output->GetPoints() || output->GetPoints()->GetDataType() != VTK_DOUBLE)
  {
    fail("output points are not double");
  }
  // Same cells: types and connectivity.
  vtkNew<vtkIdList> a, b;
  for (vtkIdType c = 0; c < cells; ++c)
  {
    input->GetCellPoints(c, a);
    output->GetCellPoints(c, b);
    bool same =
      input->GetCellType(c) == output->GetCellType(c) && a->GetNumberOfIds() == b->GetNumberOfIds();
    for (vtkIdType k = 0; same && k < a->GetNumberOfIds(); ++k)
    {
      same = a->GetId(k) == b->GetId(k);
    }
    if (!same)
    {
      fail("cell " + std::to_string(c) + " differs from the input");
      break;
    }
  }
  // Every input array kept; the classification unchanged.
  for (int k = 0; k < input->GetPointData()->GetNumberOfArrays(); ++k)
  {
    const char* name = input->GetPointData()->GetArrayName(k);
    if (name && !output->GetPointData()->GetAbstractArray(name))
    {
      fail(std::string("point array ") + name + " missing");
    }
  }
  for (int k = 0; k < input->GetCellData()->GetNumberOfArrays(); ++k)
  {
    const char* name = input->GetCellData()->GetArrayName(k);
    if (name && !output->GetCellData()->GetAbstractArray(name))
    {
      fail(std::string("cell array ") + name + " missing");
    }
  }
  for (const char* name : { "CADEntityDimension", "CADEntityTag" })
  {
    vtkDataArray* in = input->GetPointData()->GetArray(name);
    vtkDataArray* out = output->GetPointData()->GetArray(name);
    bool same = in && out && in->GetNumberOfTuples() == out->GetNumberOfTuples();
    for (vtkIdType i = 0; same && i < in->GetNumberOfTuples(); ++i)
    {
      same = in->GetTuple1(i) == out->GetTuple1(i);
    }
    if (!same)
    {
      fail(std::string(name) + " changed");
    }
  }
  vtkDataArray* uv = output->GetPointData()->GetArray("CADParametricCoordinates");
  if (!uv || uv->GetNumberOfComponents() != 2)
  {
    fail("CADParametricCoordinates missing or not 2 components");
  }
  for (const char* name : { "Quality", "Distortion", "Inverted", "MinimumScaledJacobian" })
  {
    vtkDataArray* array = output->GetCellData()->GetArray(name);
    if (!array || array->GetNumberOfTuples() != cells || array->GetNumberOfComponents() != 1)
    {
      fail(std::string("cell array ") + name + " missing or of the wrong size");
    }
  }
  vtkDataArray* inverted = output->GetCellData()->GetArray("Inverted");
  if (inverted && inverted->GetDataType() != VTK_UNSIGNED_CHAR)
  {
    fail("Inverted is not unsigned char");
  }
  // Field data.
  vtkFieldData* field = output->GetFieldData();
  for (const char* name : { "SmootherConverged", "SmootherSweeps", "SmootherUntangled" })
  {
    vtkAbstractArray* array = field->GetAbstractArray(name);
    if (!array || array->GetDataType() != VTK_INT || array->GetNumberOfTuples() != 1)
    {
      fail(std::string("field ") + name + " missing or not one int");
    }
  }
  if (!vtkStringArray::SafeDownCast(field->GetAbstractArray("SmootherMessage")))
  {
    fail("field SmootherMessage missing or not a vtkStringArray");
  }
  const QualitySummary summary = Summarize(output);
  auto* statistics =
    vtkDataArray::SafeDownCast(field->GetAbstractArray("AllCellsQualityStatistics"));
  if (!statistics || statistics->GetNumberOfComponents() != 7 ||
      statistics->GetNumberOfTuples() < 1)
  {
    fail("field AllCellsQualityStatistics missing or not 7 components");
  }
  else
  {
    // The statistics must describe the arrays of the same output.
    const double expected[5] = { static_cast<double>(summary.Count),
      static_cast<double>(summary.Inverted),
      summary.Minimum,
      summary.Maximum,
      summary.Mean };
    for (int k = 0; k < 5; ++k)
    {
      if (std::abs(statistics->GetComponent(0, k) - expected[k]) > 1e-9)
      {
        std::ostringstream os;
        os << "AllCellsQualityStatistics component " << k << " = " << statistics->GetComponent(0, k)
           << ", the Quality/Inverted arrays give " << expected[k];
        fail(os.str());
      }
    }
  }
  // History: row 0 the input state, then one row per sweep.
  vtkTable* history = run.History;
  for (const char* name : { "Sweep",
         "Objective",
         "Delta",
         "MaximumDisplacement",
         "MinimumQuality",
         "MeanQuality",
         "InvertedCount",
         "NodeVisits",
         "MovedNodes",
         "Seconds",
         "Untangled",
         "RejectedSteps" })
  {
    if (!history || !history->GetColumnByName(name))
    {
      fail(std::string("history column ") + name + " missing");
    }
  }
  if (!violations.empty())
  {
    return violations;
  }
  const long long sweeps = FieldInteger(output, "SmootherSweeps");
  const std::vector<double> sweep = HistoryColumn(history, "Sweep");
  if (static_cast<long long>(sweep.size()) != sweeps + 1)
  {
    fail("history has " + std::to_string(sweep.size()) +
         " rows for SmootherSweeps = " + std::to_string(sweeps) + " (expected sweeps + 1)");
  }
  for (std::size_t r = 0; r < sweep.size(); ++r)
  {
    if (sweep[r] != static_cast<double>(r))
    {
      fail("history Sweep[" + std::to_string(r) + "] = " + std::to_string(sweep[r]));
      break;
    }
  }
  // Converged means the last sweep moved the nodes less than Tolerance; not converged (without
  // an abort) means the sweep budget was used up.
  const long long converged = FieldInteger(output, "SmootherConverged");
  const std::vector<double> displacement = HistoryColumn(history, "MaximumDisplacement");
  if (converged == 1 && !(displacement.size() >= 2 && displacement.back() < run.Tolerance))
  {
    fail("SmootherConverged = 1 but the last MaximumDisplacement is not below Tolerance");
  }
  if (converged == 0 && sweeps != run.MaximumSweeps)
  {
    fail("SmootherConverged = 0 after " + std::to_string(sweeps) + " of " +
         std::to_string(run.MaximumSweeps) + " sweeps");
  }
  // Untangled is reported separately from converged and agrees with the Inverted cell array
  // (an independent count: the quality filter's, not the smoother's).
  const long long untangled = FieldInteger(output, "SmootherUntangled");
  if (untangled != (summary.Inverted == 0 ? 1 : 0))
  {
    fail("SmootherUntangled = " + std::to_string(untangled) + " with " +
         std::to_string(summary.Inverted) + " cells flagged Inverted");
  }
  if (FieldInteger(output, "SmootherInvertedCells") != summary.Inverted)
  {
    fail("SmootherInvertedCells differs from the Inverted cell array");
  }
  const std::string status = FieldString(output, "SmootherMessage");
  if ((untangled == 1 && converged == 1) != (status == "converged, untangled"))
  {
    fail("SmootherMessage '" + status + "' does not match converged/untangled");
  }
  const std::vector<double> seconds = HistoryColumn(history, "Seconds");
  if (!std::is_sorted(seconds.begin(), seconds.end()))
  {
    fail("history Seconds decreases");
  }
  // The first and last rows describe the input and the output, as the quality filter does.
  const std::vector<double> invertedCount = HistoryColumn(history, "InvertedCount");
  const std::vector<double> minimum = HistoryColumn(history, "MinimumQuality");
  const std::vector<double> mean = HistoryColumn(history, "MeanQuality");
  const QualitySummary initial = Summarize(WithQuality(input));
  auto compare = [&fail](
                   const std::string& what, double fromHistory, double fromArrays, double tolerance)
  {
    if (!(std::abs(fromHistory - fromArrays) <= tolerance))
    {
      std::ostringstream os;
      os << what << ": history " << fromHistory << ", quality arrays " << fromArrays;
      fail(os.str());
    }
  };
  if (!invertedCount.empty())
  {
    compare("input inverted", invertedCount.front(), static_cast<double>(initial.Inverted), 0.0);
    compare("input minimum quality", minimum.front(), initial.Minimum, 1e-9);
    compare("input mean quality", mean.front(), initial.Mean, 1e-9);
    compare("output inverted", invertedCount.back(), static_cast<double>(summary.Inverted), 0.0);
    compare("output minimum quality", minimum.back(), summary.Minimum, 1e-9);
    compare("output mean quality", mean.back(), summary.Mean, 1e-9);
  }
  return violations;
}

/// The checks "every curve/surface node on its entity" of the Table-1 tests, against the
/// independent OpenCASCADE reference: no bad tag, some curve and some surface nodes checked, and
/// the largest distance to the entity (and, with `withParameters`, between the stored
/// parameters' image and the node) within `tolerance`. Prints the distances; returns one line
/// per violated check.
inline std::vector<std::string> CADPlacementViolations(const OCCTReference& reference,
  vtkUnstructuredGrid* grid,
  double tolerance,
  bool withParameters)
{
  std::vector<std::string> violations;
  auto check = [&](bool ok, const std::string& what)
  {
    if (!ok)
    {
      violations.push_back(what);
    }
  };
  const CADDeviation position = reference.PositionDeviation(grid);
  check(position.BadTags == 0, "nodes with a tag that is no entity of the model");
  check(position.Checked[1] > 0, "no curve node checked");
  check(position.Checked[2] > 0, "no surface node checked");
  check(position.Maximum[1] <= tolerance,
    "curve node " + std::to_string(position.Worst[1]) + " off its curve");
  check(position.Maximum[2] <= tolerance,
    "surface node " + std::to_string(position.Worst[2]) + " off its surface");
  CADDeviation parameters;
  if (withParameters)
  {
    parameters = reference.ParameterDeviation(grid);
    check(parameters.BadTags == 0, "parameters: nodes with a tag that is no entity");
    check(parameters.Maximum[1] <= tolerance,
      "curve node " + std::to_string(parameters.Worst[1]) + ": parameters miss the node");
    check(parameters.Maximum[2] <= tolerance,
      "surface node " + std::to_string(parameters.Worst[2]) + ": parameters miss the node");
  }
  std::printf("model size %.6g; largest distance to the entity: curves %.3g, surfaces %.3g; "
              "parameters vs position: curves %.3g, surfaces %.3g\n",
    reference.ModelSize(),
    position.Maximum[1],
    position.Maximum[2],
    parameters.Maximum[1],
    parameters.Maximum[2]);
  return violations;
}

} // namespace hcs_test
