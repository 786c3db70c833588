// What vtkHierarchicalCADSmoother does around the core: classification checks and their
// messages, the reprojection option, missing parameters, unsupported and non-planar cells,
// ghost and unused points, abort, the output arrays and the history table, and an input that is
// never modified. On the small Fig. 1 quad mesh (144 quads), so every case runs in a blink.
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkDataSetAttributes.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkGmshCADMeshReader.h>
#include <vtkHierarchicalCADSmoother.h>
#include <vtkIdList.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace
{
const std::string Data = HCS_DATA_DIR;
const std::string Step = Data + "/fig1_face.step";

class MessageLog : public vtkCommand
{
public:
  static MessageLog* New() { return new MessageLog; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    this->Messages.emplace_back(data ? static_cast<const char*>(data) : "");
  }
  bool Contains(const std::string& text) const
  {
    for (const std::string& m : this->Messages)
    {
      if (m.find(text) != std::string::npos)
      {
        return true;
      }
    }
    return false;
  }
  std::vector<std::string> Messages;
};

vtkSmartPointer<vtkUnstructuredGrid> ReadFig1()
{
  vtkNew<vtkGmshCADMeshReader> reader;
  reader->SetFileName((Data + "/fig1_face.msh").c_str());
  reader->SetCADFileName(Step.c_str());
  reader->Update();
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->DeepCopy(reader->GetOutput());
  return grid;
}

struct SmootherRun
{
  bool Ok = false;
  vtkSmartPointer<vtkUnstructuredGrid> Output;
  vtkSmartPointer<vtkTable> History;
  vtkNew<MessageLog> Errors;
  vtkNew<MessageLog> Warnings;
};

/// Runs the smoother; `configure` may change options before the update.
template<class Configure>
void Smooth(vtkUnstructuredGrid* input, SmootherRun& run, Configure configure)
{
  vtkNew<vtkHierarchicalCADSmoother> smoother;
  smoother->AddObserver(vtkCommand::ErrorEvent, run.Errors);
  smoother->AddObserver(vtkCommand::WarningEvent, run.Warnings);
  smoother->SetInputData(input);
  smoother->SetCADFileName(Step.c_str());
  smoother->SetMaximumSweeps(20);
  configure(smoother.Get());
  run.Ok = smoother->Update(0, nullptr) != 0;
  run.Output = vtkUnstructuredGrid::SafeDownCast(smoother->GetOutputDataObject(0));
  run.History = vtkTable::SafeDownCast(smoother->GetOutputDataObject(1));
}
void Smooth(vtkUnstructuredGrid* input, SmootherRun& run)
{
  Smooth(input, run, [](vtkHierarchicalCADSmoother*) {});
}

int Dimension(vtkUnstructuredGrid* grid, vtkIdType p)
{
  return static_cast<int>(grid->GetPointData()->GetArray("CADEntityDimension")->GetTuple1(p));
}
vtkIdType FirstNodeOfDimension(vtkUnstructuredGrid* grid, int dimension)
{
  for (vtkIdType p = 0; p < grid->GetNumberOfPoints(); ++p)
  {
    if (Dimension(grid, p) == dimension)
    {
      return p;
    }
  }
  return -1;
}
} // namespace

TEST(HierarchicalCADSmootherBehaviour, OutputArraysHistoryAndUnmodifiedInput)
{
  auto input = ReadFig1();
  vtkNew<vtkUnstructuredGrid> before;
  before->DeepCopy(input);
  SmootherRun run;
  Smooth(input, run);
  ASSERT_TRUE(run.Ok);
  EXPECT_TRUE(run.Errors->Messages.empty());

  // The input: same points, same arrays, same values.
  ASSERT_EQ(input->GetNumberOfPoints(), before->GetNumberOfPoints());
  for (vtkIdType p = 0; p < input->GetNumberOfPoints(); ++p)
  {
    for (int k = 0; k < 3; ++k)
    {
      ASSERT_EQ(input->GetPoint(p)[k], before->GetPoint(p)[k]);
    }
    for (int k = 0; k < 2; ++k)
    {
      ASSERT_EQ(input->GetPointData()->GetArray("CADParametricCoordinates")->GetComponent(p, k),
        before->GetPointData()->GetArray("CADParametricCoordinates")->GetComponent(p, k));
    }
  }
  EXPECT_EQ(input->GetCellData()->GetArray("Quality"), nullptr);
  EXPECT_EQ(
    input->GetPointData()->GetNumberOfArrays(), before->GetPointData()->GetNumberOfArrays());

  // The output: every input array kept, the new ones added, nodes moved.
  vtkUnstructuredGrid* out = run.Output;
  ASSERT_EQ(out->GetNumberOfPoints(), input->GetNumberOfPoints());
  ASSERT_EQ(out->GetNumberOfCells(), input->GetNumberOfCells());
  for (int a = 0; a < input->GetPointData()->GetNumberOfArrays(); ++a)
  {
    EXPECT_NE(out->GetPointData()->GetArray(input->GetPointData()->GetArrayName(a)), nullptr)
      << input->GetPointData()->GetArrayName(a);
  }
  for (int a = 0; a < input->GetCellData()->GetNumberOfArrays(); ++a)
  {
    EXPECT_NE(out->GetCellData()->GetArray(input->GetCellData()->GetArrayName(a)), nullptr);
  }
  EXPECT_EQ(out->GetPoints()->GetDataType(), VTK_DOUBLE);
  for (const char* name : { "Quality", "Distortion", "Inverted", "MinimumScaledJacobian" })
  {
    ASSERT_NE(out->GetCellData()->GetArray(name), nullptr) << name;
    EXPECT_EQ(out->GetCellData()->GetArray(name)->GetNumberOfTuples(), out->GetNumberOfCells());
  }
  double moved = 0.0;
  for (vtkIdType p = 0; p < out->GetNumberOfPoints(); ++p)
  {
    for (int k = 0; k < 3; ++k)
    {
      moved = std::max(moved, std::abs(out->GetPoint(p)[k] - input->GetPoint(p)[k]));
    }
    if (Dimension(input, p) == 0)
    {
      for (int k = 0; k < 3; ++k)
      {
        EXPECT_EQ(out->GetPoint(p)[k], input->GetPoint(p)[k]) << "vertex node " << p;
      }
    }
  }
  EXPECT_GT(moved, 1e-3);

  // Field data and the history table agree with each other.
  auto* sweeps = out->GetFieldData()->GetArray("SmootherSweeps");
  auto* converged = out->GetFieldData()->GetArray("SmootherConverged");
  auto* message =
    vtkStringArray::SafeDownCast(out->GetFieldData()->GetAbstractArray("SmootherMessage"));
  ASSERT_TRUE(sweeps && converged && message);
  ASSERT_TRUE(run.History);
  const char* columns[] = { "Sweep",
    "Objective",
    "Delta",
    "MaximumDisplacement",
    "MinimumQuality",
    "MeanQuality",
    "InvertedCount",
    "NodeVisits",
    "MovedNodes",
    "Seconds" };
  for (const char* name : columns)
  {
    EXPECT_NE(run.History->GetColumnByName(name), nullptr) << name;
  }
  const vtkIdType rows = run.History->GetNumberOfRows();
  EXPECT_EQ(rows, sweeps->GetTuple1(0) + 1);
  EXPECT_LE(rows, 21);
  for (vtkIdType r = 0; r < rows; ++r)
  {
    EXPECT_EQ(run.History->GetValueByName(r, "Sweep").ToDouble(), static_cast<double>(r));
  }
  // Row 0 is the input: 8 inverted quads (Data/README.md); the last row is the output.
  EXPECT_EQ(run.History->GetValueByName(0, "InvertedCount").ToDouble(), 8.0);
  long long inverted = 0;
  double minimum = 1.0;
  for (vtkIdType c = 0; c < out->GetNumberOfCells(); ++c)
  {
    inverted += out->GetCellData()->GetArray("Inverted")->GetTuple1(c) != 0;
    minimum = std::min(minimum, out->GetCellData()->GetArray("Quality")->GetTuple1(c));
  }
  EXPECT_EQ(run.History->GetValueByName(rows - 1, "InvertedCount").ToDouble(),
    static_cast<double>(inverted));
  EXPECT_NEAR(run.History->GetValueByName(rows - 1, "MinimumQuality").ToDouble(), minimum, 1e-9);
  EXPECT_EQ(message->GetValue(0) == "converged", converged->GetTuple1(0) != 0);
}

TEST(HierarchicalCADSmootherBehaviour, ZeroSweepsLeavesThePointsAlone)
{
  auto input = ReadFig1();
  SmootherRun run;
  Smooth(input, run, [](vtkHierarchicalCADSmoother* s) { s->SetMaximumSweeps(0); });
  ASSERT_TRUE(run.Ok);
  for (vtkIdType p = 0; p < input->GetNumberOfPoints(); ++p)
  {
    for (int k = 0; k < 3; ++k)
    {
      ASSERT_EQ(run.Output->GetPoint(p)[k], input->GetPoint(p)[k]);
    }
  }
  EXPECT_EQ(run.History->GetNumberOfRows(), 1);
}

TEST(HierarchicalCADSmootherBehaviour, MissingOrBadClassificationArraysAreErrors)
{
  {
    auto input = ReadFig1();
    input->GetPointData()->RemoveArray("CADEntityTag");
    SmootherRun run;
    Smooth(input, run);
    EXPECT_FALSE(run.Ok);
    EXPECT_TRUE(run.Errors->Contains("CAD entity tag")) << run.Errors->Messages.size();
  }
  {
    auto input = ReadFig1();
    vtkNew<vtkDoubleArray> tags;
    tags->DeepCopy(input->GetPointData()->GetArray("CADEntityTag"));
    tags->SetName("CADEntityTag");
    tags->SetValue(7, 1.5);
    input->GetPointData()->AddArray(tags);
    SmootherRun run;
    Smooth(input, run);
    EXPECT_FALSE(run.Ok);
    EXPECT_TRUE(run.Errors->Contains("point 7")) << run.Errors->Messages.front();
    EXPECT_TRUE(run.Errors->Contains("not an integer"));
  }
  {
    auto input = ReadFig1();
    vtkNew<vtkDoubleArray> parameters;
    parameters->SetName("CADParametricCoordinates");
    parameters->SetNumberOfComponents(3);
    parameters->SetNumberOfTuples(input->GetNumberOfPoints());
    parameters->Fill(0.0);
    input->GetPointData()->AddArray(parameters);
    SmootherRun run;
    Smooth(input, run);
    EXPECT_FALSE(run.Ok);
    EXPECT_TRUE(run.Errors->Contains("3 components"));
  }
  {
    // A tag beyond the model's entity count is named with the node.
    auto input = ReadFig1();
    const vtkIdType node = FirstNodeOfDimension(input, 1);
    input->GetPointData()->GetArray("CADEntityTag")->SetTuple1(node, 99);
    SmootherRun run;
    Smooth(input, run);
    EXPECT_FALSE(run.Ok);
    EXPECT_TRUE(run.Errors->Contains(std::to_string(node))) << run.Errors->Messages.front();
  }
}

TEST(HierarchicalCADSmootherBehaviour, WrongParametersFailOrAreReprojected)
{
  auto input = ReadFig1();
  const vtkIdType node = FirstNodeOfDimension(input, 1);
  vtkDataArray* parameters = input->GetPointData()->GetArray("CADParametricCoordinates");
  const double t = parameters->GetComponent(node, 0);
  parameters->SetComponent(node, 0, t + 0.05);
  {
    SmootherRun run;
    Smooth(input, run);
    EXPECT_FALSE(run.Ok);
    EXPECT_TRUE(run.Errors->Contains("node " + std::to_string(node)))
      << run.Errors->Messages.front();
    EXPECT_TRUE(run.Errors->Contains("ReprojectInvalidParameters"));
  }
  {
    SmootherRun run;
    Smooth(input, run, [](vtkHierarchicalCADSmoother* s) { s->ReprojectInvalidParametersOn(); });
    EXPECT_TRUE(run.Ok);
    EXPECT_TRUE(run.Warnings->Contains("recomputed by projection"));
  }
}

TEST(HierarchicalCADSmootherBehaviour, MissingParametersAreProjectedWithAWarning)
{
  auto input = ReadFig1();
  vtkNew<vtkDoubleArray> original;
  original->DeepCopy(input->GetPointData()->GetArray("CADParametricCoordinates"));
  input->GetPointData()->RemoveArray("CADParametricCoordinates");
  SmootherRun run;
  Smooth(input, run, [](vtkHierarchicalCADSmoother* s) { s->SetMaximumSweeps(0); });
  ASSERT_TRUE(run.Ok);
  EXPECT_TRUE(run.Warnings->Contains("no CAD parametric coordinates"));
  vtkDataArray* computed = run.Output->GetPointData()->GetArray("CADParametricCoordinates");
  ASSERT_NE(computed, nullptr);
  // Curve parameters are unique: the projection must find the stored ones again.
  for (vtkIdType p = 0; p < input->GetNumberOfPoints(); ++p)
  {
    if (Dimension(input, p) == 1)
    {
      EXPECT_NEAR(computed->GetComponent(p, 0), original->GetComponent(p, 0), 1e-6) << p;
    }
  }
}

TEST(HierarchicalCADSmootherBehaviour, UnsupportedAndNonPlanarCellsAreErrors)
{
  {
    auto input = ReadFig1();
    vtkIdType ids[6] = { 0, 1, 2, 3, 4, 5 };
    input->InsertNextCell(VTK_QUADRATIC_TRIANGLE, 6, ids);
    SmootherRun run;
    Smooth(input, run);
    EXPECT_FALSE(run.Ok);
    EXPECT_TRUE(run.Errors->Contains("vtkQuadraticTriangle")) << run.Errors->Messages.front();
  }
  {
    auto input = ReadFig1();
    const vtkIdType node = FirstNodeOfDimension(input, 2);
    double x[3];
    input->GetPoint(node, x);
    x[2] += 0.01;
    input->GetPoints()->SetPoint(node, x);
    SmootherRun run;
    Smooth(input, run, [](vtkHierarchicalCADSmoother* s) { s->ReprojectInvalidParametersOn(); });
    EXPECT_FALSE(run.Ok);
    EXPECT_TRUE(run.Errors->Contains("do not lie in one plane")) << run.Errors->Messages.front();
    // The distance printed is about the node's 0.01 (less the mean plane's shift), not 0.
    const std::string& message = run.Errors->Messages.front();
    const std::size_t at = message.find("a node is ");
    ASSERT_NE(at, std::string::npos) << message;
    EXPECT_NEAR(std::stod(message.substr(at + 10)), 0.01, 1e-3) << message;
  }
  {
    // The closed surface of the unit cube: the quads' areas cancel out, there is no mean plane.
    vtkNew<vtkGmshCADMeshReader> reader;
    reader->SetFileName((Data + "/tiny_box.msh").c_str());
    reader->SetElementDimension(2);
    reader->Update();
    SmootherRun run;
    vtkNew<vtkHierarchicalCADSmoother> smoother;
    smoother->AddObserver(vtkCommand::ErrorEvent, run.Errors);
    smoother->SetInputData(reader->GetOutput());
    smoother->SetCADFileName((Data + "/tiny_box.step").c_str());
    EXPECT_FALSE(smoother->Update(0, nullptr));
    EXPECT_TRUE(run.Errors->Contains("areas cancel out")) << run.Errors->Messages.front();
  }
}

TEST(HierarchicalCADSmootherBehaviour, GhostAndUnusedPointsNeverMove)
{
  auto input = ReadFig1();
  vtkNew<vtkUnsignedCharArray> ghosts;
  ghosts->SetName(vtkDataSetAttributes::GhostArrayName());
  ghosts->SetNumberOfTuples(input->GetNumberOfPoints());
  ghosts->Fill(0);
  std::vector<vtkIdType> frozen;
  for (vtkIdType p = 0; p < input->GetNumberOfPoints(); p += 7)
  {
    if (Dimension(input, p) != 0)
    {
      ghosts->SetValue(p, vtkDataSetAttributes::DUPLICATEPOINT);
      frozen.push_back(p);
    }
  }
  input->GetPointData()->AddArray(ghosts);
  // A point no cell uses (for example left over by a clip).
  const vtkIdType unused = input->GetPoints()->InsertNextPoint(0.5, 0.5, 0.0);
  for (int a = 0; a < input->GetPointData()->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* array = input->GetPointData()->GetArray(a);
    if (array && array != ghosts.Get() && array->GetNumberOfTuples() == unused)
    {
      std::vector<double> copy(static_cast<std::size_t>(array->GetNumberOfComponents()), 0.0);
      array->InsertNextTuple(copy.data());
    }
  }
  ghosts->InsertNextValue(0);
  input->GetPointData()->GetArray("CADEntityDimension")->SetTuple1(unused, 3);
  SmootherRun run;
  Smooth(input, run, [](vtkHierarchicalCADSmoother* s) { s->ReprojectInvalidParametersOn(); });
  ASSERT_TRUE(run.Ok) << (run.Errors->Messages.empty() ? "" : run.Errors->Messages.front());
  ASSERT_GT(frozen.size(), 10u);
  for (const vtkIdType p : frozen)
  {
    for (int k = 0; k < 3; ++k)
    {
      EXPECT_EQ(run.Output->GetPoint(p)[k], input->GetPoint(p)[k]) << "ghost node " << p;
    }
  }
  for (int k = 0; k < 3; ++k)
  {
    EXPECT_EQ(run.Output->GetPoint(unused)[k], input->GetPoint(unused)[k]);
  }
}

namespace
{
/// Aborts the filter at its first progress event past the start.
class Aborter : public vtkCommand
{
public:
  static Aborter* New() { return new Aborter; }
  void Execute(vtkObject* caller, unsigned long, void* data) override
  {
    if (*static_cast<double*>(data) > 0.06)
    {
      static_cast<vtkAlgorithm*>(caller)->SetAbortExecute(1);
    }
  }
};
} // namespace

TEST(HierarchicalCADSmootherBehaviour, AbortStopsEarlyWithAValidOutput)
{
  auto input = ReadFig1();
  vtkNew<vtkHierarchicalCADSmoother> smoother;
  vtkNew<Aborter> aborter;
  vtkNew<MessageLog> warnings;
  smoother->AddObserver(vtkCommand::ProgressEvent, aborter);
  smoother->AddObserver(vtkCommand::WarningEvent, warnings);
  smoother->SetInputData(input);
  smoother->SetCADFileName(Step.c_str());
  smoother->SetMaximumSweeps(1000);
  smoother->SetTolerance(1e-12);
  smoother->Update(0, nullptr);
  auto* history = vtkTable::SafeDownCast(smoother->GetOutputDataObject(1));
  ASSERT_NE(history, nullptr);
  EXPECT_LT(history->GetNumberOfRows(), 1000);
  EXPECT_TRUE(warnings->Contains("aborted"));
}

TEST(HierarchicalCADSmootherBehaviour, ThreadCountDoesNotChangeTheResult)
{
  // Fig. 1 quads: curve nodes and face nodes evaluate the OpenCASCADE model, so with two
  // threads each thread works on its own clone of the model; the nodes must come out
  // bit-identical to the serial run.
  auto input = ReadFig1();
  SmootherRun serial;
  Smooth(input, serial, [](vtkHierarchicalCADSmoother* s) { s->SetNumberOfThreads(1); });
  SmootherRun parallel;
  Smooth(input, parallel, [](vtkHierarchicalCADSmoother* s) { s->SetNumberOfThreads(2); });
  ASSERT_TRUE(serial.Ok && parallel.Ok);
  vtkDataArray* a = serial.Output->GetPointData()->GetArray("CADParametricCoordinates");
  vtkDataArray* b = parallel.Output->GetPointData()->GetArray("CADParametricCoordinates");
  long long different = 0;
  for (vtkIdType p = 0; p < input->GetNumberOfPoints(); ++p)
  {
    for (int k = 0; k < 3; ++k)
    {
      different += serial.Output->GetPoint(p)[k] != parallel.Output->GetPoint(p)[k];
    }
    for (int k = 0; k < 2; ++k)
    {
      different += a->GetComponent(p, k) != b->GetComponent(p, k);
    }
  }
  EXPECT_EQ(different, 0);
  EXPECT_EQ(serial.History->GetNumberOfRows(), parallel.History->GetNumberOfRows());
}

TEST(HierarchicalCADSmootherBehaviour, CarriedAlongBoundaryFacesStayOutOfTheStatistics)
{
  // A tet mesh exported with one of its boundary triangles: the triangle follows its nodes but
  // is not a smoothed cell, so it gets NaN quality and the Table-1 statistics count tets only.
  vtkNew<vtkGmshCADMeshReader> reader;
  reader->SetFileName((Data + "/tiny_box_tet.msh").c_str());
  reader->SetCADFileName((Data + "/tiny_box.step").c_str());
  reader->Update();
  auto input = vtkSmartPointer<vtkUnstructuredGrid>::New();
  input->DeepCopy(reader->GetOutput());
  const vtkIdType tets = input->GetNumberOfCells();
  ASSERT_GT(tets, 0);
  vtkNew<vtkIdList> face;
  input->GetCellPoints(0, face);
  vtkIdType triangle[3] = { face->GetId(0), face->GetId(1), face->GetId(2) };
  const vtkIdType extra = input->InsertNextCell(VTK_TRIANGLE, 3, triangle);

  vtkNew<vtkHierarchicalCADSmoother> smoother;
  smoother->SetInputData(input);
  smoother->SetCADFileName((Data + "/tiny_box.step").c_str());
  ASSERT_TRUE(smoother->Update(0, nullptr));
  vtkUnstructuredGrid* out = smoother->GetOutput();
  ASSERT_EQ(out->GetNumberOfCells(), tets + 1);
  EXPECT_EQ(out->GetCellType(extra), VTK_TRIANGLE);
  EXPECT_TRUE(std::isnan(out->GetCellData()->GetArray("Quality")->GetTuple1(extra)));
  EXPECT_FALSE(std::isnan(out->GetCellData()->GetArray("Quality")->GetTuple1(0)));
  vtkDataArray* all = out->GetFieldData()->GetArray("AllCellsQualityStatistics");
  ASSERT_NE(all, nullptr);
  EXPECT_EQ(all->GetComponent(0, 0), static_cast<double>(tets));
  EXPECT_EQ(out->GetFieldData()->GetArray("TriangleQualityStatistics"), nullptr);
}

TEST(HierarchicalCADSmootherBehaviour, SelectedArraysAreTakenAsNamedOrNotAtAll)
{
  auto input = ReadFig1();
  auto select = [&](int index, const char* name, SmootherRun& run)
  {
    Smooth(input,
      run,
      [&](vtkHierarchicalCADSmoother* s)
      {
        s->SetInputArrayToProcess(index, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, name);
        s->SetMaximumSweeps(2);
      });
  };
  {
    // A name that is not in the input is an error naming it (no silent substitute).
    SmootherRun run;
    select(0, "NoSuchDimensionArray", run);
    EXPECT_FALSE(run.Ok);
    EXPECT_TRUE(run.Errors->Contains("'NoSuchDimensionArray'"));
  }
  {
    // An empty selection (what ParaView leaves before the input ran): the conventional array.
    SmootherRun run;
    select(1, "", run);
    EXPECT_TRUE(run.Ok);
    EXPECT_FALSE(run.Warnings->Contains("array")) << run.Warnings->Messages.front();
  }
  {
    // What ParaView's array domain picks when CADEntityDimension is missing: the tag array.
    // Never used as dimensions.
    SmootherRun run;
    select(0, "CADEntityTag", run);
    EXPECT_FALSE(run.Ok);
    EXPECT_TRUE(run.Errors->Contains("holds CAD entity tag")) << run.Errors->Messages.front();
  }
  {
    // ... and when CADParametricCoordinates is missing: the dimension array. Ignored: the
    // parameters are projected, as without a parameter array (and as hcsmooth does).
    SmootherRun run;
    select(2, "CADEntityDimension", run);
    EXPECT_TRUE(run.Ok) << (run.Errors->Messages.empty() ? "" : run.Errors->Messages.front());
    EXPECT_TRUE(run.Warnings->Contains("computed by projection"));
    vtkDataArray* parameters = run.Output->GetPointData()->GetArray("CADParametricCoordinates");
    ASSERT_NE(parameters, nullptr);
    EXPECT_EQ(parameters->GetNumberOfComponents(), 2);
  }
}

TEST(HierarchicalCADSmootherBehaviour, SuspiciousGeometryIsReported)
{
  {
    // An interior node at 1e300 (the "converged with mean quality -nan").
    auto input = ReadFig1();
    const vtkIdType node = FirstNodeOfDimension(input, 2);
    input->GetPoints()->SetPoint(node, 1e300, 0.0, 0.0);
    SmootherRun run;
    Smooth(input, run);
    EXPECT_FALSE(run.Ok);
    EXPECT_TRUE(run.Errors->Contains("model sizes away")) << run.Errors->Messages.front();
    EXPECT_TRUE(run.Errors->Contains("Point " + std::to_string(node)));
  }
  {
    auto input = ReadFig1();
    const vtkIdType node = FirstNodeOfDimension(input, 2);
    input->GetPoints()->SetPoint(node, std::nan(""), 0.0, 0.0);
    SmootherRun run;
    Smooth(input, run);
    EXPECT_FALSE(run.Ok);
    EXPECT_TRUE(run.Errors->Contains("not a finite number")) << run.Errors->Messages.front();
  }
  {
    // A duplicate of a node used by a new quad: coincident points are warned about.
    auto input = ReadFig1();
    vtkNew<vtkIdList> quad;
    input->GetCellPoints(0, quad);
    double x[3];
    input->GetPoint(quad->GetId(0), x);
    const vtkIdType twin = input->GetPoints()->InsertNextPoint(x);
    for (int a = 0; a < input->GetPointData()->GetNumberOfArrays(); ++a)
    {
      vtkDataArray* array = input->GetPointData()->GetArray(a);
      array->InsertNextTuple(array->GetTuple(quad->GetId(0)));
    }
    vtkIdType ids[4] = { twin, quad->GetId(1), quad->GetId(2), quad->GetId(3) };
    input->InsertNextCell(VTK_QUAD, 4, ids);
    SmootherRun run;
    Smooth(input, run, [](vtkHierarchicalCADSmoother* s) { s->SetMaximumSweeps(1); });
    EXPECT_TRUE(run.Warnings->Contains("1 points coincide"));
    EXPECT_TRUE(run.Warnings->Contains(std::to_string(twin)));
  }
  {
    // A quad collapsed onto a line has zero area.
    auto input = ReadFig1();
    vtkNew<vtkIdList> quad;
    input->GetCellPoints(0, quad);
    vtkIdType ids[4] = { quad->GetId(0), quad->GetId(1), quad->GetId(1), quad->GetId(0) };
    const vtkIdType flat = input->InsertNextCell(VTK_QUAD, 4, ids);
    SmootherRun run;
    Smooth(input, run, [](vtkHierarchicalCADSmoother* s) { s->SetMaximumSweeps(1); });
    EXPECT_TRUE(run.Warnings->Contains("1 cells have zero area"));
    EXPECT_TRUE(run.Warnings->Contains("input cell " + std::to_string(flat)));
  }
}

TEST(HierarchicalCADSmootherBehaviour, EmptyInputIsAnError)
{
  vtkNew<vtkUnstructuredGrid> empty;
  SmootherRun run;
  Smooth(empty, run);
  EXPECT_FALSE(run.Ok);
  EXPECT_TRUE(run.Errors->Contains("empty")) << run.Errors->Messages.size();
}

TEST(HierarchicalCADSmootherBehaviour, CellsWithPointIdsOutsideTheGridAreAnError)
{
  // A corrupt file: a quad naming a point the grid does not have. Rejected before anything is
  // indexed with it.
  auto input = ReadFig1();
  const vtkIdType n = input->GetNumberOfPoints();
  vtkIdType ids[4] = { 0, 1, 2, n + 1000 };
  input->InsertNextCell(VTK_QUAD, 4, ids);
  SmootherRun run;
  Smooth(input, run);
  EXPECT_FALSE(run.Ok);
  EXPECT_TRUE(run.Errors->Contains("point ids outside"))
    << (run.Errors->Messages.empty() ? "" : run.Errors->Messages.front());
}

// A boundary node classified as interior would leave the CAD model: an error naming the point,
// before any sweep (hcsBoundaryClassification.h). fig1 is a planar mesh, whose interior is
// dimension 2: a curve node marked 2 lies on a boundary edge.
TEST(HierarchicalCADSmootherBehaviour, BoundaryNodeClassifiedInteriorIsAnError)
{
  auto input = ReadFig1();
  const vtkIdType node = FirstNodeOfDimension(input, 1);
  const vtkIdType face = FirstNodeOfDimension(input, 2);
  input->GetPointData()->GetArray("CADEntityDimension")->SetTuple1(node, 2);
  input->GetPointData()
    ->GetArray("CADEntityTag")
    ->SetTuple1(node, input->GetPointData()->GetArray("CADEntityTag")->GetTuple1(face));
  // On the face's surface indeed (its boundary curve is): only the parameters need projecting.
  SmootherRun run;
  Smooth(input, run, [](vtkHierarchicalCADSmoother* s) { s->ReprojectInvalidParametersOn(); });
  EXPECT_FALSE(run.Ok);
  ASSERT_FALSE(run.Errors->Messages.empty());
  EXPECT_TRUE(run.Errors->Contains("node " + std::to_string(node) + " is classified as interior"))
    << run.Errors->Messages.front();
}
