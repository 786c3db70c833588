// hcsmooth: the smoother from the command line, for batch scripts.
//
//   hcsmooth input.{vtu,msh} --cad model.step -o output.vtu [options]
//
// Prints the quality table (the rows of the paper's Table 1) before and after, and exits with a
// non-zero code on any failure, so that scripts can rely on it.
#include "vtkGmshCADMeshReader.h"
#include "vtkHierarchicalCADSmoother.h"
#include "vtkMeshDistortionQuality.h"

#include <vtkCellData.h>
#include <vtkCellTypes.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDelimitedTextWriter.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <vtkTable.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

namespace
{
const char* const Usage =
  R"(usage: hcsmooth INPUT --cad CAD -o OUTPUT [options]

Untangles and smooths INPUT (.vtu with the CADEntityDimension, CADEntityTag and
CADParametricCoordinates point arrays, or a Gmsh .msh 4.1 file) while curve and surface nodes
slide on the CAD model CAD (.step/.stp, .iges/.igs, .brep/.brp). Writes OUTPUT (.vtu).

options:
  --cad FILE            the CAD model (required)
  -o, --output FILE     the smoothed mesh, VTK XML .vtu (required unless --dry-run)
  --tolerance X         stop when max displacement / local size < X (default 1e-2)
  --max-sweeps N        at most N sweeps (default 100)
  --delta X             fixed regularization delta (default: automatic)
  --fixed-boundary      smooth interior nodes only (curves and surfaces fixed)
  --no-curves           do not move curve nodes
  --no-surfaces         do not move surface nodes
  --no-volume           do not move interior nodes
  --reproject           recompute mismatching node parameters by projection instead of failing
  --threads N           threads (default 0: every core; the result does not depend on it)
  --history FILE        write the convergence history (one row per sweep) as CSV
  --dry-run             print the input's quality table and stop
  -q, --quiet           print only errors
  -h, --help            this text
)";

struct Statistics
{
  long long Count = 0, Inverted = 0;
  double Minimum = 0, Maximum = 0, Mean = 0, Deviation = 0;
};

/// The Table-1 row the quality filter (vtkMeshDistortionQuality, also run inside the smoother)
/// stored as field data: Count, Inverted, Minimum, Maximum, Mean, StandardDeviation.
Statistics Summarize(vtkUnstructuredGrid* grid)
{
  Statistics s;
  vtkDataArray* row = grid->GetFieldData()->GetArray("AllCellsQualityStatistics");
  if (!row || row->GetNumberOfComponents() < 6)
  {
    return s;
  }
  s.Count = static_cast<long long>(row->GetComponent(0, 0));
  s.Inverted = static_cast<long long>(row->GetComponent(0, 1));
  s.Minimum = row->GetComponent(0, 2);
  s.Maximum = row->GetComponent(0, 3);
  s.Mean = row->GetComponent(0, 4);
  s.Deviation = row->GetComponent(0, 5);
  return s;
}

void PrintTable(const Statistics& before, const Statistics* after)
{
  std::printf("%-16s %12s", "", "input");
  if (after)
  {
    std::printf(" %12s", "smoothed");
  }
  std::printf("\n");
  auto row = [&](const char* name, double a, double b, bool integer)
  {
    if (integer)
    {
      std::printf("%-16s %12.0f", name, a);
      if (after)
        std::printf(" %12.0f", b);
    }
    else
    {
      std::printf("%-16s %12.4f", name, a);
      if (after)
        std::printf(" %12.4f", b);
    }
    std::printf("\n");
  };
  const Statistics& b = after ? *after : before;
  row("elements", double(before.Count), double(b.Count), true);
  row("inverted elem.", double(before.Inverted), double(b.Inverted), true);
  row("minimum", before.Minimum, b.Minimum, false);
  row("maximum", before.Maximum, b.Maximum, false);
  row("mean", before.Mean, b.Mean, false);
  row("deviation", before.Deviation, b.Deviation, false);
}

bool EndsWith(const std::string& s, const char* suffix)
{
  const std::size_t n = std::strlen(suffix);
  if (s.size() < n)
  {
    return false;
  }
  std::string tail = s.substr(s.size() - n);
  std::transform(tail.begin(), tail.end(), tail.begin(), ::tolower);
  return tail == suffix;
}

/// Counts error events of an algorithm: VTK's readers report some failures only that way.
class ErrorCounter : public vtkCommand
{
public:
  static ErrorCounter* New() { return new ErrorCounter; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    ++this->Count;
    if (data)
    {
      std::cerr << "hcsmooth: " << static_cast<const char*>(data);
    }
  }
  int Count = 0;
};

/// Prints progress on one line of stderr, at most every half second.
class ProgressPrinter : public vtkCommand
{
public:
  static ProgressPrinter* New() { return new ProgressPrinter; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    const double fraction = *static_cast<double*>(data);
    const auto now = std::chrono::steady_clock::now();
    if (fraction < 1.0 && now - this->Last < std::chrono::milliseconds(500))
    {
      return;
    }
    this->Last = now;
    std::fprintf(stderr, "\rsmoothing: %5.1f %%", 100.0 * fraction);
    if (fraction >= 1.0)
    {
      std::fprintf(stderr, "\n");
    }
  }
  std::chrono::steady_clock::time_point Last{};
};
} // namespace

int main(int argc, char* argv[])
{
  std::string input, cad, output, historyFile;
  double tolerance = 1e-2, delta = -1.0;
  int maximumSweeps = 100;
  int threads = 0;
  bool curves = true, surfaces = true, volume = true, reproject = false, dryRun = false,
       quiet = false;
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    auto value = [&](const char* name) -> const char*
    {
      if (i + 1 >= argc)
      {
        std::cerr << "hcsmooth: " << name << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    auto number = [&](const char* name)
    {
      const char* text = value(name);
      char* end = nullptr;
      const double x = std::strtod(text, &end);
      if (end == text || *end != '\0' || !std::isfinite(x))
      {
        std::cerr << "hcsmooth: " << name << " needs a number, got '" << text << "'\n";
        std::exit(2);
      }
      return x;
    };
    auto integer = [&](const char* name)
    {
      const double x = number(name);
      if (x != std::floor(x) || x < 0 || x > 1e6)
      {
        std::cerr << "hcsmooth: " << name << " needs a whole number in [0, 1e6], got " << x << "\n";
        std::exit(2);
      }
      return static_cast<int>(x);
    };
    if (arg == "-h" || arg == "--help")
    {
      std::cout << Usage;
      return 0;
    }
    else if (arg == "--cad")
      cad = value("--cad");
    else if (arg == "-o" || arg == "--output")
      output = value("--output");
    else if (arg == "--tolerance")
      tolerance = number("--tolerance");
    else if (arg == "--max-sweeps")
      maximumSweeps = integer("--max-sweeps");
    else if (arg == "--threads")
      threads = integer("--threads");
    else if (arg == "--delta")
    {
      delta = number("--delta");
      if (delta < 0)
      {
        std::cerr << "hcsmooth: --delta must not be negative\n";
        return 2;
      }
    }
    else if (arg == "--fixed-boundary")
      curves = surfaces = false;
    else if (arg == "--no-curves")
      curves = false;
    else if (arg == "--no-surfaces")
      surfaces = false;
    else if (arg == "--no-volume")
      volume = false;
    else if (arg == "--reproject")
      reproject = true;
    else if (arg == "--history")
      historyFile = value("--history");
    else if (arg == "--dry-run")
      dryRun = true;
    else if (arg == "-q" || arg == "--quiet")
      quiet = true;
    else if (!arg.empty() && arg[0] == '-')
    {
      std::cerr << "hcsmooth: unknown option " << arg << "\n" << Usage;
      return 2;
    }
    else if (input.empty())
      input = arg;
    else
    {
      std::cerr << "hcsmooth: more than one input file (" << input << ", " << arg << ")\n";
      return 2;
    }
  }
  if (input.empty() || cad.empty() || (output.empty() && !dryRun))
  {
    std::cerr << Usage;
    return 2;
  }
  if (!(tolerance > 0 && tolerance <= 1))
  {
    std::cerr << "hcsmooth: --tolerance must be in (0, 1]\n";
    return 2;
  }
  if (!output.empty() && !EndsWith(output, ".vtu"))
  {
    std::cerr << "hcsmooth: the output must be a .vtu file, got " << output << "\n";
    return 2;
  }

  // ---- read ----
  vtkNew<ErrorCounter> readErrors;
  vtkSmartPointer<vtkUnstructuredGrid> mesh;
  if (EndsWith(input, ".msh"))
  {
    vtkNew<vtkGmshCADMeshReader> reader;
    reader->AddObserver(vtkCommand::ErrorEvent, readErrors);
    reader->SetFileName(input.c_str());
    // The reader validates the classification strictly (and projects missing parameters); with
    // --reproject the smoother must see bad parameters to recompute them, so it validates alone.
    if (!reproject)
    {
      reader->SetCADFileName(cad.c_str());
    }
    reader->Update();
    mesh = reader->GetOutput();
  }
  else if (EndsWith(input, ".vtu"))
  {
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->AddObserver(vtkCommand::ErrorEvent, readErrors);
    reader->SetFileName(input.c_str());
    reader->Update();
    mesh = reader->GetOutput();
  }
  else
  {
    std::cerr << "hcsmooth: the input must be .vtu or .msh, got " << input << "\n";
    return 2;
  }
  if (readErrors->Count > 0 || !mesh || mesh->GetNumberOfCells() == 0)
  {
    std::cerr << "hcsmooth: could not read a mesh from " << input << "\n";
    return 1;
  }

  // The table describes the cells that are smoothed: those of the highest dimension.
  int dimension = 0;
  if (vtkUnsignedCharArray* types = mesh->GetDistinctCellTypesArray())
  {
    for (vtkIdType i = 0; i < types->GetNumberOfTuples(); ++i)
    {
      dimension = std::max(dimension, vtkCellTypes::GetDimension(types->GetValue(i)));
    }
  }
  vtkNew<vtkMeshDistortionQuality> inputQuality;
  inputQuality->SetInputData(mesh);
  inputQuality->SetCellDimension(dimension >= 2 ? dimension : 0);
  inputQuality->Update();
  const Statistics before = Summarize(inputQuality->GetOutput());
  if (dryRun)
  {
    if (!quiet)
      PrintTable(before, nullptr);
    return 0;
  }

  // ---- smooth ----
  vtkNew<vtkHierarchicalCADSmoother> smoother;
  vtkNew<ErrorCounter> smoothErrors;
  smoother->AddObserver(vtkCommand::ErrorEvent, smoothErrors);
  vtkNew<ProgressPrinter> progress;
  if (!quiet)
  {
    smoother->AddObserver(vtkCommand::ProgressEvent, progress);
  }
  smoother->SetInputData(mesh);
  smoother->SetCADFileName(cad.c_str());
  smoother->SetTolerance(tolerance);
  smoother->SetMaximumSweeps(maximumSweeps);
  smoother->SetAutomaticDelta(delta < 0);
  if (delta >= 0)
    smoother->SetDelta(delta);
  smoother->SetSmoothCurves(curves);
  smoother->SetSmoothSurfaces(surfaces);
  smoother->SetSmoothVolume(volume);
  smoother->SetReprojectInvalidParameters(reproject);
  smoother->SetNumberOfThreads(threads);
  const auto start = std::chrono::steady_clock::now();
  const bool ok = smoother->Update(0, nullptr) != 0;
  const double seconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!ok || smoothErrors->Count > 0)
  {
    std::cerr << "hcsmooth: smoothing failed\n";
    return 1;
  }
  vtkUnstructuredGrid* smoothed = smoother->GetOutput();
  vtkTable* history = vtkTable::SafeDownCast(smoother->GetOutputDataObject(1));
  const Statistics after = Summarize(smoothed);
  if (!quiet)
  {
    PrintTable(before, &after);
    vtkDataArray* converged = smoothed->GetFieldData()->GetArray("SmootherConverged");
    std::printf("sweeps: %lld, %s, %.2f s\n",
      history ? static_cast<long long>(history->GetNumberOfRows()) - 1 : -1LL,
      converged && converged->GetComponent(0, 0) != 0 ? "converged" : "not converged",
      seconds);
  }

  // ---- write ----
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  vtkNew<ErrorCounter> writeErrors;
  writer->AddObserver(vtkCommand::ErrorEvent, writeErrors);
  writer->SetInputData(smoothed);
  writer->SetFileName(output.c_str());
  writer->SetDataModeToAppended();
  writer->SetCompressorTypeToZLib();
  if (writer->Write() != 1 || writeErrors->Count > 0)
  {
    std::cerr << "hcsmooth: could not write " << output << "\n";
    return 1;
  }
  if (!historyFile.empty() && history)
  {
    vtkNew<vtkDelimitedTextWriter> csv;
    csv->SetInputData(history);
    csv->SetFileName(historyFile.c_str());
    if (csv->Write() != 1)
    {
      std::cerr << "hcsmooth: could not write " << historyFile << "\n";
      return 1;
    }
  }
  return 0;
}
