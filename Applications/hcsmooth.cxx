// hcsmooth: the smoother from the command line, for batch scripts.
//
//   hcsmooth input.{vtu,msh} --cad model.step -o output.vtu [options]
//
// Prints the quality table (the rows of the paper's Table 1) before and after. Everything that
// can be checked before the work is checked first (input and CAD are regular files, the outputs
// can be written and are not the input), and the outputs are written atomically (a temporary file
// renamed into place), so a failure never leaves a half file or a clobbered one. Exits with a
// non-zero code on any failure, so that scripts can rely on it (3: written, but inverted cells
// remain).
#include "hcsFileChecks.h"
#include "hcsVtuPreCheck.h"
#include "vtkCADDegreeElevation.h"
#include "vtkGmshCADMeshReader.h"
#include "vtkHierarchicalCADSmoother.h"
#include "vtkMeshDistortionQuality.h"

#include <vtkCellTypes.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDelimitedTextWriter.h>
#include <vtkFieldData.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkOutputWindow.h>
#include <vtkSmartPointer.h>
#include <vtkTable.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <new>
#include <string>

namespace
{
const char* const Usage =
  R"(usage: hcsmooth INPUT --cad CAD -o OUTPUT [options]

Untangles and smooths INPUT (.vtu with the CADEntityDimension, CADEntityTag and
CADParametricCoordinates point arrays, or a Gmsh .msh 4.1/2.2 file) while curve and surface
nodes slide on the CAD model CAD (.step/.stp, .iges/.igs, .brep/.brp). Writes OUTPUT (.vtu).

options:
  --cad FILE            the CAD model (required)
  -o, --output FILE     the smoothed mesh, VTK XML .vtu (required unless --dry-run)
  --force               allow OUTPUT to be the INPUT file (it is replaced)
  --tolerance X         stop when max displacement / local size < X (default 1e-2)
  --max-sweeps N        at most N sweeps (default 100)
  --active-set X        revisit only nodes whose neighbourhood moved more than X * tolerance
                        (default 0: every node in every sweep; 1 saves visits; the last sweep is
                        full but for the nodes settled on an unchanged neighbourhood)
  --exponent P          power of the element objective, |distortion - 1|^P / P, in [2, 64]
                        (default 2, the paper's; higher: better minimum, slightly lower mean)
  --delta X             fixed regularization delta (default: automatic)
  --fixed-boundary      smooth interior nodes only (curves and surfaces fixed)
  --no-curves           do not move curve nodes
  --no-surfaces         do not move surface nodes
  --no-volume           do not move interior nodes
  --reproject           recompute mismatching node parameters by projection instead of failing
  --threads N           threads (default 0: every core; the result does not depend on it)
  --order P             after smoothing, raise the mesh to Lagrange cells of order P (2-6)
                        with the new nodes on the CAD, then smooth the curved mesh again
  --history FILE        write the convergence history (one row per sweep) as CSV
  --dry-run             print the input's quality table and stop
  -q, --quiet           print only errors and warnings
  -h, --help            this text

exit codes: 0 success, 1 failure (nothing written), 2 bad command line,
  3 written but inverted cells remain (a warning says how many)
)";

enum ExitCode
{
  Success = 0,
  Failure = 1,
  BadCommandLine = 2,
  StillInverted = 3
};

struct Options
{
  std::string Input, CAD, Output, History;
  double Tolerance = 1e-2;
  double Delta = -1.0;
  int MaximumSweeps = 100;
  double ActiveSet = 0.0;
  double Exponent = 2.0;
  int Threads = 0;
  int Order = 1; ///< > 1: smooth, elevate to this order, smooth again
  bool Curves = true, Surfaces = true, Volume = true, Reproject = false;
  bool DryRun = false, Quiet = false, Force = false;
};

struct Statistics
{
  long long Count = 0, Inverted = 0;
  double Minimum = 0, Maximum = 0, Mean = 0, Deviation = 0;
};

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

// ---- messages ------------------------------------------------------------------------------

/// VTK's "ERROR: In file.cxx, line 12\nvtkClass (0x...): text\n\n" without the location.
std::string MessageText(const char* vtkMessage)
{
  std::string text = vtkMessage ? vtkMessage : "";
  const std::size_t at = text.find("): ");
  if (at != std::string::npos)
  {
    text = text.substr(at + 3);
  }
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())))
  {
    text.pop_back();
  }
  return text;
}

/// True while the progress line lacks its newline: an error printed then starts a line of its
/// own instead of being glued to "smoothing:  40.0 %".
bool ProgressLineOpen = false;

/// Ends the progress line, if one is open, before a message.
void EndProgressLine()
{
  if (ProgressLineOpen)
  {
    std::fprintf(stderr, "\n");
    ProgressLineOpen = false;
  }
}

/// Prints the errors and warnings of an algorithm as "hcsmooth: error: ..." and counts them.
class MessagePrinter : public vtkCommand
{
public:
  static MessagePrinter* New() { return new MessagePrinter; }
  void Execute(vtkObject*, unsigned long event, void* data) override
  {
    const bool error = event == vtkCommand::ErrorEvent;
    this->Errors += error ? 1 : 0;
    EndProgressLine();
    std::cerr << "hcsmooth: " << (error ? "error: " : "warning: ")
              << MessageText(static_cast<const char*>(data)) << "\n";
  }
  void Watch(vtkObject* object)
  {
    object->AddObserver(vtkCommand::ErrorEvent, this);
    object->AddObserver(vtkCommand::WarningEvent, this);
  }
  int Errors = 0;
};

/// The messages of objects nobody observes (the executive, filters inside the smoother): the
/// executive's dump of a failed request repeats an error already printed, so it is dropped.
class OutputWindow : public vtkOutputWindow
{
public:
  static OutputWindow* New() { return new OutputWindow; }
  void DisplayText(const char* text) override
  {
    const std::string message = text ? text : "";
    if (message.find("returned failure for request") != std::string::npos)
    {
      return;
    }
    const MessageTypes type = this->GetCurrentMessageType();
    EndProgressLine();
    std::cerr << "hcsmooth: "
              << (type == MESSAGE_TYPE_ERROR ? "error: "
                   : type == MESSAGE_TYPE_WARNING || type == MESSAGE_TYPE_GENERIC_WARNING
                     ? "warning: "
                     : "")
              << MessageText(text) << "\n";
  }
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
    ProgressLineOpen = true;
    if (fraction >= 1.0)
    {
      EndProgressLine();
    }
  }
  std::chrono::steady_clock::time_point Last{};
};

// ---- command line ----------------------------------------------------------------------------

/// Fills `options`; returns -1 to go on, or the exit code (help, bad command line).
int ParseArguments(int argc, char* argv[], Options& o)
{
  for (int i = 1; i < argc; ++i)
  {
    const std::string arg = argv[i];
    auto value = [&](const char* name) -> const char*
    {
      if (i + 1 >= argc)
      {
        std::cerr << "hcsmooth: " << name << " needs a value\n";
        std::exit(BadCommandLine);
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
        std::exit(BadCommandLine);
      }
      return x;
    };
    auto integer = [&](const char* name)
    {
      const double x = number(name);
      if (x != std::floor(x) || x < 0 || x > 1e6)
      {
        std::cerr << "hcsmooth: " << name << " needs a whole number in [0, 1e6], got " << x << "\n";
        std::exit(BadCommandLine);
      }
      return static_cast<int>(x);
    };
    if (arg == "-h" || arg == "--help")
    {
      std::cout << Usage;
      return Success;
    }
    else if (arg == "--cad")
      o.CAD = value("--cad");
    else if (arg == "-o" || arg == "--output")
      o.Output = value("--output");
    else if (arg == "--force")
      o.Force = true;
    else if (arg == "--tolerance")
      o.Tolerance = number("--tolerance");
    else if (arg == "--max-sweeps")
      o.MaximumSweeps = integer("--max-sweeps");
    else if (arg == "--active-set")
    {
      o.ActiveSet = number("--active-set");
      if (o.ActiveSet < 0 || o.ActiveSet > 1)
      {
        std::cerr << "hcsmooth: --active-set must be in [0, 1]\n";
        return BadCommandLine;
      }
    }
    else if (arg == "--exponent")
    {
      o.Exponent = number("--exponent");
      if (o.Exponent < 2 || o.Exponent > 64)
      {
        std::cerr << "hcsmooth: --exponent must be in [2, 64]\n";
        return BadCommandLine;
      }
    }
    else if (arg == "--threads")
      o.Threads = integer("--threads");
    else if (arg == "--order")
    {
      o.Order = integer("--order");
      if (o.Order < 2 || o.Order > 6)
      {
        std::cerr << "hcsmooth: --order must be 2 to 6\n";
        return BadCommandLine;
      }
    }
    else if (arg == "--delta")
    {
      o.Delta = number("--delta");
      if (o.Delta < 0)
      {
        std::cerr << "hcsmooth: --delta must not be negative\n";
        return BadCommandLine;
      }
    }
    else if (arg == "--fixed-boundary")
      o.Curves = o.Surfaces = false;
    else if (arg == "--no-curves")
      o.Curves = false;
    else if (arg == "--no-surfaces")
      o.Surfaces = false;
    else if (arg == "--no-volume")
      o.Volume = false;
    else if (arg == "--reproject")
      o.Reproject = true;
    else if (arg == "--history")
      o.History = value("--history");
    else if (arg == "--dry-run")
      o.DryRun = true;
    else if (arg == "-q" || arg == "--quiet")
      o.Quiet = true;
    else if (!arg.empty() && arg[0] == '-')
    {
      std::cerr << "hcsmooth: unknown option " << arg << "\n" << Usage;
      return BadCommandLine;
    }
    else if (o.Input.empty())
      o.Input = arg;
    else
    {
      std::cerr << "hcsmooth: more than one input file (" << o.Input << ", " << arg << ")\n";
      return BadCommandLine;
    }
  }
  return -1;
}

int CheckOptions(const Options& o)
{
  if (o.Input.empty() || o.CAD.empty() || (o.Output.empty() && !o.DryRun))
  {
    std::cerr << Usage;
    return BadCommandLine;
  }
  if (!(o.Tolerance > 0 && o.Tolerance <= 1))
  {
    std::cerr << "hcsmooth: --tolerance must be in (0, 1]\n";
    return BadCommandLine;
  }
  if (!o.Output.empty() && !EndsWith(o.Output, ".vtu"))
  {
    std::cerr << "hcsmooth: the output must be a .vtu file, got " << o.Output << "\n";
    return BadCommandLine;
  }
  if (!EndsWith(o.Input, ".msh") && !EndsWith(o.Input, ".vtu"))
  {
    std::cerr << "hcsmooth: the input must be .vtu or .msh, got " << o.Input << "\n";
    return BadCommandLine;
  }
  return -1;
}

// ---- checks before work ----------------------------------------------------------------------

bool Readable(const std::string& path, const char* what)
{
  const std::string problem = hcs::CheckInputFile(path);
  if (!problem.empty())
  {
    std::cerr << "hcsmooth: cannot read the " << what << " '" << path << "': it " << problem
              << "\n";
  }
  return problem.empty();
}

bool Writable(const std::string& path, const char* what)
{
  const std::string problem = hcs::CheckOutputFile(path);
  if (!problem.empty())
  {
    std::cerr << "hcsmooth: cannot write the " << what << " '" << path << "': it " << problem
              << "\n";
  }
  return problem.empty();
}

/// Two paths that must not name the same file.
bool Distinct(const std::string& a, const char* whatA, const std::string& b, const char* whatB)
{
  if (!a.empty() && !b.empty() && hcs::SameFile(a, b))
  {
    std::cerr << "hcsmooth: the " << whatA << " and the " << whatB << " are the same file (" << a
              << ")\n";
    return false;
  }
  return true;
}

/// Everything that can be known before reading: -1 to go on, or the exit code.
int CheckPaths(const Options& o)
{
  if (!Readable(o.Input, "input") || !Readable(o.CAD, "CAD file"))
  {
    return Failure;
  }
  if (o.DryRun)
  {
    return -1;
  }
  if (!o.Force && hcs::SameFile(o.Output, o.Input))
  {
    std::cerr << "hcsmooth: the output is the input (" << o.Input
              << "); add --force to replace it\n";
    return BadCommandLine;
  }
  if (!Distinct(o.Output, "output", o.CAD, "CAD file") ||
      !Distinct(o.History, "history", o.Output, "output") ||
      !Distinct(o.History, "history", o.Input, "input") ||
      !Distinct(o.History, "history", o.CAD, "CAD file"))
  {
    return BadCommandLine;
  }
  if (!Writable(o.Output, "output") || (!o.History.empty() && !Writable(o.History, "history")))
  {
    return Failure;
  }
  return -1;
}

// ---- read, smooth, write ---------------------------------------------------------------------

vtkSmartPointer<vtkUnstructuredGrid> ReadMesh(const Options& o)
{
  vtkNew<MessagePrinter> messages;
  vtkSmartPointer<vtkUnstructuredGrid> mesh;
  if (EndsWith(o.Input, ".msh"))
  {
    vtkNew<vtkGmshCADMeshReader> reader;
    messages->Watch(reader);
    reader->SetFileName(o.Input.c_str());
    // The reader validates the classification strictly (and projects missing parameters); with
    // --reproject the smoother must see bad parameters to recompute them, so it validates alone.
    if (!o.Reproject)
    {
      reader->SetCADFileName(o.CAD.c_str());
    }
    reader->Update();
    mesh = reader->GetOutput();
  }
  else
  {
    // VTK's XML reader crashes on some malformed headers: checked first.
    const std::string problem = hcs::PreCheckVtu(o.Input);
    if (!problem.empty())
    {
      std::cerr << "hcsmooth: error: " << o.Input << " " << problem << "\n";
      std::cerr << "hcsmooth: could not read a mesh from " << o.Input << "\n";
      return nullptr;
    }
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    messages->Watch(reader);
    reader->SetFileName(o.Input.c_str());
    reader->Update();
    mesh = reader->GetOutput();
  }
  if (messages->Errors > 0 || !mesh || mesh->GetNumberOfCells() == 0)
  {
    std::cerr << "hcsmooth: could not read a mesh from " << o.Input
              << (messages->Errors == 0 ? " (it has no cells)" : "") << "\n";
    return nullptr;
  }
  return mesh;
}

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

Statistics InputStatistics(vtkUnstructuredGrid* mesh)
{
  // The table describes the cells that are smoothed: those of the highest dimension.
  int dimension = 0;
  if (vtkUnsignedCharArray* types = mesh->GetDistinctCellTypesArray())
  {
    for (vtkIdType i = 0; i < types->GetNumberOfTuples(); ++i)
    {
      dimension = std::max(dimension, vtkCellTypes::GetDimension(types->GetValue(i)));
    }
  }
  vtkNew<vtkMeshDistortionQuality> quality;
  quality->SetInputData(mesh);
  quality->SetCellDimension(dimension >= 2 ? dimension : 0);
  quality->Update();
  return Summarize(quality->GetOutput());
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
    std::printf(integer ? "%-16s %12.0f" : "%-16s %12.4f", name, a);
    if (after)
    {
      std::printf(integer ? " %12.0f" : " %12.4f", b);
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

/// Runs the filter; false (after its messages) when it failed.
bool Smooth(const Options& o,
  vtkUnstructuredGrid* mesh,
  vtkHierarchicalCADSmoother* smoother,
  double& seconds)
{
  vtkNew<MessagePrinter> messages;
  messages->Watch(smoother);
  vtkNew<ProgressPrinter> progress;
  if (!o.Quiet)
  {
    smoother->AddObserver(vtkCommand::ProgressEvent, progress);
  }
  smoother->SetInputData(mesh);
  smoother->SetCADFileName(o.CAD.c_str());
  smoother->SetTolerance(o.Tolerance);
  smoother->SetMaximumSweeps(o.MaximumSweeps);
  smoother->SetActiveSetFraction(o.ActiveSet);
  smoother->SetDistortionExponent(o.Exponent);
  smoother->SetAutomaticDelta(o.Delta < 0);
  if (o.Delta >= 0)
  {
    smoother->SetDelta(o.Delta);
  }
  smoother->SetSmoothCurves(o.Curves);
  smoother->SetSmoothSurfaces(o.Surfaces);
  smoother->SetSmoothVolume(o.Volume);
  smoother->SetReprojectInvalidParameters(o.Reproject);
  smoother->SetNumberOfThreads(o.Threads);
  const auto start = std::chrono::steady_clock::now();
  const bool ok = smoother->Update(0, nullptr) != 0;
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!ok || messages->Errors > 0)
  {
    std::cerr << "hcsmooth: smoothing failed; nothing was written\n";
    return false;
  }
  return true;
}

/// Raises `mesh` to order o.Order onto the CAD; null (after its messages) when it failed.
vtkSmartPointer<vtkUnstructuredGrid> Elevate(const Options& o, vtkUnstructuredGrid* mesh)
{
  vtkNew<vtkCADDegreeElevation> elevation;
  vtkNew<MessagePrinter> messages;
  messages->Watch(elevation);
  elevation->SetInputData(mesh);
  elevation->SetCADFileName(o.CAD.c_str());
  elevation->SetOrder(o.Order);
  elevation->SetReprojectInvalidParameters(o.Reproject);
  if (!elevation->Update(0, nullptr) || messages->Errors > 0)
  {
    std::cerr << "hcsmooth: degree elevation failed; nothing was written\n";
    return nullptr;
  }
  auto elevated = vtkSmartPointer<vtkUnstructuredGrid>::New();
  elevated->ShallowCopy(elevation->GetOutput());
  return elevated;
}

/// Writes `path` through `write(temporary)` then renames it into place; false after a message.
template<class WriteFunction>
bool WriteAtomically(const std::string& path, std::string& temporary, WriteFunction write)
{
  temporary = hcs::TemporaryFileFor(path);
  if (!write(temporary))
  {
    std::remove(temporary.c_str());
    std::cerr << "hcsmooth: could not write " << path << "\n";
    return false;
  }
  return true;
}

bool WriteOutputs(const Options& o, vtkUnstructuredGrid* smoothed, vtkTable* history)
{
  vtkNew<MessagePrinter> messages;
  std::string meshTemporary, historyTemporary;
  const bool meshWritten = WriteAtomically(o.Output,
    meshTemporary,
    [&](const std::string& file)
    {
      vtkNew<vtkXMLUnstructuredGridWriter> writer;
      messages->Watch(writer);
      writer->SetInputData(smoothed);
      writer->SetFileName(file.c_str());
      writer->SetDataModeToAppended();
      writer->SetCompressorTypeToZLib();
      // zlib's fastest level: half the CPU of VTK's default (5) on the 1M-tet propeller
      // (1.2 s instead of 2.2 s) for a file 1 % larger (Documentation/performance.md).
      writer->SetCompressionLevel(1);
      return writer->Write() == 1 && messages->Errors == 0;
    });
  const bool historyWritten = !meshWritten || o.History.empty() || !history ||
                              WriteAtomically(o.History,
                                historyTemporary,
                                [&](const std::string& file)
                                {
                                  vtkNew<vtkDelimitedTextWriter> csv;
                                  messages->Watch(csv);
                                  csv->SetInputData(history);
                                  csv->SetFileName(file.c_str());
                                  return csv->Write() == 1 && messages->Errors == 0;
                                });
  if (!meshWritten || !historyWritten)
  {
    std::remove(meshTemporary.c_str());
    return false;
  }
  // Both files are complete: only now do they replace anything.
  for (const auto& [temporary, path] :
    { std::make_pair(meshTemporary, o.Output), std::make_pair(historyTemporary, o.History) })
  {
    if (temporary.empty())
    {
      continue;
    }
    const std::string problem = hcs::CommitFile(temporary, path);
    if (!problem.empty())
    {
      std::cerr << "hcsmooth: could not move the new " << path << " into place: " << problem
                << "\n";
      return false;
    }
  }
  return true;
}

/// The closing line; inverted cells left are a warning (even with -q) and exit status 3.
int Report(const Options& o,
  vtkUnstructuredGrid* smoothed,
  vtkTable* history,
  double seconds,
  const Statistics& before,
  const Statistics& after)
{
  vtkDataArray* converged = smoothed->GetFieldData()->GetArray("SmootherConverged");
  if (!o.Quiet)
  {
    std::printf("sweeps: %lld, %s, %s, %.2f s\n",
      history ? static_cast<long long>(history->GetNumberOfRows()) - 1 : -1LL,
      converged && converged->GetComponent(0, 0) != 0 ? "converged" : "not converged",
      after.Inverted == 0 ? "untangled" : "NOT untangled",
      seconds);
  }
  if (after.Inverted > 0)
  {
    std::cerr << "hcsmooth: warning: " << after.Inverted
              << " inverted cell(s) remain (the input had " << before.Inverted << "); " << o.Output
              << " was written anyway\n";
    return StillInverted;
  }
  return Success;
}

/// Everything after the command line.
int Run(const Options& o)
{
  if (const int code = CheckOptions(o); code >= 0)
  {
    return code;
  }
  vtkNew<OutputWindow> window;
  vtkOutputWindow::SetInstance(window);
  // VTK also logs every error to stderr through vtkLogger, executive dumps included: the
  // window above already prints each message once, as "hcsmooth: error: ...".
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  if (const int code = CheckPaths(o); code >= 0)
  {
    return code;
  }

  vtkSmartPointer<vtkUnstructuredGrid> mesh = ReadMesh(o);
  if (!mesh)
  {
    return Failure;
  }
  const Statistics before = InputStatistics(mesh);
  if (o.DryRun)
  {
    if (!o.Quiet)
    {
      PrintTable(before, nullptr);
    }
    return Success;
  }

  vtkNew<vtkHierarchicalCADSmoother> smoother;
  double seconds = 0.0;
  if (!Smooth(o, mesh, smoother, seconds))
  {
    return Failure;
  }
  vtkUnstructuredGrid* smoothed = smoother->GetOutput();
  vtkTable* history = vtkTable::SafeDownCast(smoother->GetOutputDataObject(1));
  // --order: the paper's Table 2 pipeline, linear smoothing -> elevation -> high-order smoothing.
  vtkNew<vtkHierarchicalCADSmoother> highOrder;
  if (o.Order > 1)
  {
    vtkSmartPointer<vtkUnstructuredGrid> elevated = Elevate(o, smoothed);
    if (!elevated)
    {
      return Failure;
    }
    if (!o.Quiet)
    {
      const Statistics linear = Summarize(smoothed);
      PrintTable(before, &linear);
      const Statistics e = InputStatistics(elevated);
      std::printf("elevated to order %d: %lld cells, %lld inverted, quality min %.4f mean %.4f\n",
        o.Order,
        e.Count,
        e.Inverted,
        e.Minimum,
        e.Mean);
    }
    double more = 0.0;
    if (!Smooth(o, elevated, highOrder, more))
    {
      return Failure;
    }
    seconds += more;
    smoothed = highOrder->GetOutput();
    history = vtkTable::SafeDownCast(highOrder->GetOutputDataObject(1));
  }
  const Statistics after = Summarize(smoothed);
  if (!o.Quiet)
  {
    PrintTable(before, &after);
  }
  if (!WriteOutputs(o, smoothed, history))
  {
    return Failure;
  }
  return Report(o, smoothed, history, seconds, before, after);
}
} // namespace

int main(int argc, char* argv[])
{
  Options o;
  if (const int code = ParseArguments(argc, argv, o); code >= 0)
  {
    return code;
  }
  // A corrupt file can make a reader ask for more memory than there is (a count of 1e11): that
  // is a failure with a message, not an abort. Outputs are renamed into place only once both are
  // complete, so no output is clobbered.
  try
  {
    return Run(o);
  }
  catch (const std::bad_alloc&)
  {
    EndProgressLine();
    std::cerr << "hcsmooth: error: out of memory (a corrupt input with absurd sizes?)\n";
  }
  catch (const std::exception& e)
  {
    EndProgressLine();
    std::cerr << "hcsmooth: error: " << e.what() << "\n";
  }
  return Failure;
}
