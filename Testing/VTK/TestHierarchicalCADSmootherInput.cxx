// The VTK filter's input checks: wrong data type, missing or unreadable CAD file must each give
// exactly one vtkErrorMacro message from the filter and a failed request, never a crash or an
// output; the input itself is never modified.
#include <vtkCommand.h>
#include <vtkHierarchicalCADSmoother.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include <sys/stat.h>

namespace
{
class ErrorLog : public vtkCommand
{
public:
  static ErrorLog* New() { return new ErrorLog; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    ++this->Count;
    this->Last = data ? static_cast<const char*>(data) : "";
  }
  int Count = 0;
  std::string Last;
};

vtkSmartPointer<vtkUnstructuredGrid> OneTetrahedron()
{
  vtkNew<vtkPoints> points;
  points->InsertNextPoint(0, 0, 0);
  points->InsertNextPoint(1, 0, 0);
  points->InsertNextPoint(0, 1, 0);
  points->InsertNextPoint(0, 0, 1);
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(points);
  vtkIdType ids[4] = { 0, 1, 2, 3 };
  grid->InsertNextCell(VTK_TETRA, 4, ids);
  return grid;
}

struct SmootherRun
{
  bool Ok;
  int Errors;
  std::string Message;
  vtkIdType OutputPoints;
};

SmootherRun RunSmoother(vtkDataObject* input, const char* cadFile)
{
  vtkNew<vtkHierarchicalCADSmoother> smoother;
  vtkNew<ErrorLog> log;
  smoother->AddObserver(vtkCommand::ErrorEvent, log);
  smoother->SetInputData(input);
  smoother->SetCADFileName(cadFile);
  const bool ok = smoother->Update(0, nullptr) != 0;
  auto* output = vtkUnstructuredGrid::SafeDownCast(smoother->GetOutputDataObject(0));
  return { ok, log->Count, log->Last, output ? output->GetNumberOfPoints() : -1 };
}
}

TEST(HierarchicalCADSmootherInput, RejectsMissingCADFileName)
{
  auto grid = OneTetrahedron();
  const SmootherRun run = RunSmoother(grid, nullptr);
  EXPECT_FALSE(run.Ok);
  EXPECT_EQ(run.Errors, 1);
  EXPECT_NE(run.Message.find("CADFileName"), std::string::npos) << run.Message;
  EXPECT_EQ(run.OutputPoints, 0);
  EXPECT_EQ(grid->GetNumberOfPoints(), 4);
}

TEST(HierarchicalCADSmootherInput, RejectsUnreadableCADFile)
{
  auto grid = OneTetrahedron();
  const SmootherRun run = RunSmoother(grid, "/nonexistent/part.step");
  EXPECT_FALSE(run.Ok);
  EXPECT_EQ(run.Errors, 1);
  EXPECT_NE(run.Message.find("/nonexistent/part.step"), std::string::npos) << run.Message;
}

TEST(HierarchicalCADSmootherInput, RejectsACADFileThatIsNotARegularFile)
{
  // A FIFO used to block the filter forever in the open() of its file check.
  auto grid = OneTetrahedron();
  const std::string fifo = std::string(HCS_TEST_OUTPUT_DIR) + "/cad_fifo.step";
  std::remove(fifo.c_str());
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const SmootherRun run = RunSmoother(grid, fifo.c_str());
  std::remove(fifo.c_str());
  EXPECT_FALSE(run.Ok);
  EXPECT_EQ(run.Errors, 1);
  EXPECT_NE(run.Message.find("not a regular file"), std::string::npos) << run.Message;
  const SmootherRun directory = RunSmoother(grid, HCS_DATA_DIR);
  EXPECT_NE(directory.Message.find("is a directory"), std::string::npos) << directory.Message;
}

TEST(HierarchicalCADSmootherInput, RejectsNonUnstructuredGrid)
{
  vtkNew<vtkPolyData> polyData;
  const std::string cad = std::string(HCS_DATA_DIR) + "/tiny_box.step";
  const SmootherRun run = RunSmoother(polyData, cad.c_str());
  EXPECT_FALSE(run.Ok);
  EXPECT_EQ(run.Errors, 1);
  EXPECT_NE(run.Message.find("vtkPolyData"), std::string::npos) << run.Message;
}

TEST(HierarchicalCADSmootherInput, PrintSelfListsEveryOption)
{
  vtkNew<vtkHierarchicalCADSmoother> smoother;
  std::ostringstream os;
  smoother->Print(os);
  for (const char* name : { "CADFileName",
         "Tolerance",
         "MaximumSweeps",
         "AutomaticDelta",
         "Delta",
         "SmoothCurves",
         "SmoothSurfaces",
         "SmoothVolume",
         "ReprojectInvalidParameters",
         "NumberOfThreads" })
  {
    EXPECT_NE(os.str().find(name), std::string::npos) << name;
  }
}
