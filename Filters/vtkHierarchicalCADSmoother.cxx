#include "vtkHierarchicalCADSmoother.h"

#include "hcsClassificationArrays.h"
#include "hcsFileChecks.h"
#include "hcsGridConversion.h"
#include "hcsHierarchicalSmoother.h"
#include "hcsInputDiagnostics.h"
#include "hcsMeshQuality.h"
#include "hcsNodeClassification.h"
#include "hcsNodeMotion.h"
#include "hcsOCCTModel.h"
#include "hcsPartitionedGrid.h"
#include "hcsRunSummary.h"
#include "hcsSmoothingMesh.h"
#include "vtkMeshDistortionQuality.h"

#include "vtkCellData.h"
#include "vtkDataSet.h"
#include "vtkDataSetAttributes.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOutputWindow.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStringArray.h"
#include "vtkTable.h"
#include "vtkUnsignedCharArray.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iterator>
#include <limits>
#include <memory>
#include <sstream>
#include <string>

vtkStandardNewMacro(vtkHierarchicalCADSmoother);
vtkCxxSetObjectMacro(vtkHierarchicalCADSmoother, Controller, vtkMultiProcessController);

namespace
{
const char* ArrayName(vtkDataArray* array, const char* fallback)
{
  return array && array->GetName() ? array->GetName() : fallback;
}
} // namespace

//------------------------------------------------------------------------------------------------
/// The Last* values of the panel.
struct vtkHierarchicalCADSmoother::LastRunInfo
{
  hcs::RunSummary Summary;
  bool Failed = false;
  std::string Text = "Not run yet.";
};

//------------------------------------------------------------------------------------------------
vtkHierarchicalCADSmoother::vtkHierarchicalCADSmoother()
  : LastRun(new LastRunInfo)
{
  this->SetNumberOfOutputPorts(2);
  // ParaView's progress bar shows this (the menu label), not the class name.
  this->SetProgressText("Hierarchical CAD Smoother");
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "CADEntityDimension");
  this->SetInputArrayToProcess(1, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "CADEntityTag");
  this->SetInputArrayToProcess(
    2, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "CADParametricCoordinates");
  this->SetController(vtkMultiProcessController::GetGlobalController());
}

vtkHierarchicalCADSmoother::~vtkHierarchicalCADSmoother()
{
  this->SetCADFileName(nullptr);
  this->SetController(nullptr);
}

//------------------------------------------------------------------------------------------------
int vtkHierarchicalCADSmoother::FillInputPortInformation(int, vtkInformation* info)
{
  // Accept any data set so that a wrong type gets this filter's own explanation in RequestData
  // rather than the executive's generic one.
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}

int vtkHierarchicalCADSmoother::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 0 ? "vtkUnstructuredGrid" : "vtkTable");
  return 1;
}

//------------------------------------------------------------------------------------------------
/// What the steps of RequestData hand to each other.
struct vtkHierarchicalCADSmoother::Work
{
  /// The grid the steps read: the input, or in a distributed run the rank's piece with its
  /// ghost layer (Partition->Working()).
  vtkUnstructuredGrid* Input = nullptr;
  std::string CADFileName; // this->CADFileName, or the input's
  bool CADFromUpstream = false;
  vtkUnstructuredGrid* Original = nullptr; ///< the pipeline's input
  std::unique_ptr<hcs::PartitionedGrid> Partition;
  hcs::MeshPiece Piece;
  hcs::SmoothingMesh Mesh;
  bool ParametersMissing = false;
  std::string ParameterArrayName = "CADParametricCoordinates";
  std::vector<vtkIdType> CellIds; ///< the working-grid cell of each smoothed cell
  std::unique_ptr<hcs::OCCTModel> Model;
  hcs::SmootherResult Result;
};

//------------------------------------------------------------------------------------------------
int vtkHierarchicalCADSmoother::RequestData(vtkInformation*,
  vtkInformationVector** inputVector,
  vtkInformationVector* outputVector)
{
  this->RecordFailure();
  Work work;
  work.Partition = std::make_unique<hcs::PartitionedGrid>(this->Controller);
  work.Input = this->CheckRequest(vtkDataObject::GetData(inputVector[0], 0));
  if (!this->AllRanks(work, work.Input != nullptr))
  {
    return 0;
  }
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  this->UpdateProgress(0.0);
  if (work.Partition->Sum(work.Input->GetNumberOfPoints() + work.Input->GetNumberOfCells()) == 0)
  {
    return this->PassEmptyInput(work, outputVector);
  }
  work.Original = work.Input;
  if (!this->AllRanks(work, this->ChooseCADFile(work)) || !this->PrepareWorkingGrid(work) ||
      !this->AllRanks(work, this->ReadClassification(work)) ||
      !this->AllRanks(work, this->ExtractSmoothedCells(work)) || !this->MakePiece(work))
  {
    return 0;
  }
  FreezeNodes(work);
  if (!this->AllRanks(work,
        this->LoadCAD(work) && this->CheckGeometry(work) && this->ValidateClassification(work)) ||
      !this->RunSmoother(work))
  {
    return 0;
  }
  // The output keeps the input's cells: the smoothed mesh's copy of them (40 MB on a 1M-tet
  // mesh) and the cell ids go before the quality filter builds its arrays, the run's peak; the
  // mesh keeps its nodes only.
  std::vector<long long>().swap(work.Mesh.CellConnectivity);
  std::vector<long long>().swap(work.Mesh.CellOffsets);
  std::vector<hcs::ElementType>().swap(work.Mesh.CellTypes);
  std::vector<vtkIdType>().swap(work.CellIds);
  WriteOutput(work, output);
  // The history is global: rank 0 shows it, the others give its columns without rows (so that
  // ParaView, which appends the ranks' tables, shows it once).
  WriteHistory(work.Partition->Rank() == 0 ? work.Result : hcs::SmootherResult(),
    vtkTable::GetData(outputVector, 1));
  this->RecordRun(work);
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------------------------
int vtkHierarchicalCADSmoother::PassEmptyInput(const Work& work, vtkInformationVector* outputVector)
{
  // An empty mesh (on every rank) in a serial run is a mistake the user must hear about; in a
  // distributed pipeline it is passed through. (A single empty piece of a non-empty distributed
  // mesh is smoothed with the others: it simply owns nothing.)
  vtkInformation* info = outputVector->GetInformationObject(0);
  const int pieces = info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
                       ? info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
                       : 1;
  if (pieces <= 1)
  {
    vtkErrorMacro("The input mesh is empty (no points, no cells): nothing to smooth.");
    return 0;
  }
  vtkUnstructuredGrid::GetData(outputVector, 0)->ShallowCopy(work.Input);
  this->UpdateProgress(1.0);
  return 1;
}

//------------------------------------------------------------------------------------------------
vtkUnstructuredGrid* vtkHierarchicalCADSmoother::CheckRequest(vtkDataObject* inputObject)
{
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::SafeDownCast(inputObject);
  if (!input)
  {
    vtkErrorMacro("The input must be a vtkUnstructuredGrid, got "
                  << (inputObject ? inputObject->GetClassName() : "nothing")
                  << ". Convert it first (e.g. vtkAppendFilter, or ParaView's Merge Blocks).");
    return nullptr;
  }
  return input;
}

//------------------------------------------------------------------------------------------------
bool vtkHierarchicalCADSmoother::ChooseCADFile(Work& work)
{
  auto* upstream =
    vtkStringArray::SafeDownCast(work.Input->GetFieldData()->GetAbstractArray("CADFileName"));
  if (this->CADFileName && *this->CADFileName)
  {
    work.CADFileName = this->CADFileName;
  }
  else if (upstream && upstream->GetNumberOfValues() > 0 && !upstream->GetValue(0).empty())
  {
    // The reader was given the CAD file: no need to type it twice.
    work.CADFileName = upstream->GetValue(0);
    work.CADFromUpstream = true;
    std::ostringstream message;
    message << this->GetProgressText() << ": CAD File Name is empty; using the input's CAD file '"
            << work.CADFileName << "' (field data CADFileName, from the Gmsh CAD Mesh Reader).\n";
    vtkOutputWindowDisplayText(message.str().c_str());
  }
  else
  {
    vtkErrorMacro("No CAD file: set CADFileName to the STEP, IGES or BREP model of the mesh (or "
                  "give it to the Gmsh CAD Mesh Reader, which passes it downstream).");
    return false;
  }
  // Checked before anything opens it: a FIFO would block the process in open().
  const std::string problem = hcs::CheckInputFile(work.CADFileName.c_str());
  if (!problem.empty())
  {
    vtkErrorMacro("Cannot read the CAD file '" << work.CADFileName << "': it " << problem << ".");
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------------------------
bool vtkHierarchicalCADSmoother::AllRanks(Work& work, bool ok)
{
  std::string error;
  if (work.Partition->AllRanks(ok, error))
  {
    return true;
  }
  if (ok)
  {
    vtkErrorMacro("Smoothing stopped: " << error << ".");
  }
  return false;
}

//------------------------------------------------------------------------------------------------
bool vtkHierarchicalCADSmoother::PrepareWorkingGrid(Work& work)
{
  std::string error;
  if (!work.Partition->Prepare(work.Input, error))
  {
    vtkErrorMacro("Cannot smooth this partition of the mesh: " << error << ".");
    return false;
  }
  work.Input = work.Partition->Working();
  return true;
}

//------------------------------------------------------------------------------------------------
bool vtkHierarchicalCADSmoother::MakePiece(Work& work)
{
  std::string error;
  if (!work.Partition->MakePiece(work.Mesh, work.CellIds, work.Piece, error))
  {
    vtkErrorMacro("Cannot smooth this partition of the mesh: " << error << ".");
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------------------------
bool vtkHierarchicalCADSmoother::ReadClassification(Work& work)
{
  const vtkIdType numberOfPoints = work.Input->GetNumberOfPoints();
  if (numberOfPoints == 0)
  {
    return true; // an empty piece of a distributed mesh (may lack the arrays)
  }
  // Resolved by name on the working grid (a distributed piece with its ghost layer holds the
  // input's arrays under their names).
  const hcs::ClassificationArrays arrays = hcs::SelectClassificationArrays(this, work.Input);
  if (!arrays.Error.empty())
  {
    vtkErrorMacro(<< arrays.Error);
    return false;
  }
  if (!arrays.Warning.empty())
  {
    vtkWarningMacro(<< arrays.Warning);
  }
  vtkDataArray* dimensionArray = arrays.Dimension;
  vtkDataArray* tagArray = arrays.Tag;
  // "None" in the panel: compute the parameters by projection, whatever arrays the input has.
  vtkDataArray* parameterArray = this->NoParametricCoordinatesArray ? nullptr : arrays.Parameters;
  if (!dimensionArray || !tagArray)
  {
    vtkErrorMacro("The input has no point array "
                  << (dimensionArray ? "for the CAD entity tag" : "for the CAD entity dimension")
                  << " (input arrays 0 and 1, by default CADEntityDimension and CADEntityTag). "
                     "Every node must be classified on the CAD model: read a Gmsh mesh with "
                     "the Gmsh CAD Mesh Reader, or add the arrays.");
    return false;
  }
  if (dimensionArray->GetNumberOfComponents() != 1 || tagArray->GetNumberOfComponents() != 1)
  {
    vtkErrorMacro("The point arrays " << dimensionArray->GetName() << " and " << tagArray->GetName()
                                      << " must have one component.");
    return false;
  }
  if (parameterArray && parameterArray->GetNumberOfComponents() != 2)
  {
    vtkErrorMacro("The point array " << parameterArray->GetName() << " has "
                                     << parameterArray->GetNumberOfComponents()
                                     << " components; CAD parametric coordinates have 2: (t, 0) "
                                        "on a curve, (u, v) on a surface.");
    return false;
  }

  hcs::SmoothingMesh& mesh = work.Mesh;
  std::string error;
  if (!hcs::ClassificationToIntegers(dimensionArray, mesh.NodeDimension, error) ||
      !hcs::ClassificationToIntegers(tagArray, mesh.NodeTag, error))
  {
    vtkErrorMacro("Invalid CAD classification: " << error << ".");
    return false;
  }
  work.ParametersMissing = parameterArray == nullptr;
  work.ParameterArrayName = ArrayName(parameterArray, "CADParametricCoordinates");
  mesh.NodeParameters.assign(static_cast<std::size_t>(2 * numberOfPoints), 0.0);
  for (vtkIdType p = 0; parameterArray && p < numberOfPoints; ++p)
  {
    mesh.NodeParameters[static_cast<std::size_t>(2 * p)] = parameterArray->GetComponent(p, 0);
    mesh.NodeParameters[static_cast<std::size_t>(2 * p + 1)] = parameterArray->GetComponent(p, 1);
  }
  return true;
}

//------------------------------------------------------------------------------------------------
bool vtkHierarchicalCADSmoother::ExtractSmoothedCells(Work& work)
{
  vtkUnstructuredGrid* input = work.Input;
  const vtkIdType numberOfPoints = input->GetNumberOfPoints();
  // The mesh's dimension over all ranks (a piece may hold only carried-along faces, or nothing).
  const int dimension = work.Partition->Maximum(hcs::HighestCellDimension(input));
  if ((numberOfPoints == 0 && !work.Partition->Distributed()) || dimension < 2)
  {
    vtkErrorMacro("The input has no 2D or 3D cells to smooth ("
                  << input->GetNumberOfCells() << " cells, " << numberOfPoints << " points).");
    return false;
  }
  // Cells of lower dimension (boundary faces exported with a volume mesh, lines, vertices) are
  // carried along to the output; they follow their nodes but take no part in the objective.
  hcs::GridCells cells = hcs::ExtractCells(input, dimension);
  if (!cells.Unsupported.empty())
  {
    vtkErrorMacro("The input has cells the smoother does not support: "
                  << hcs::DescribeUnsupportedCells(cells)
                  << ". Supported: triangles and quadrilaterals (2D), tetrahedra, "
                     "hexahedra, wedges (3D), linear or Lagrange of orders 2 to 6, and "
                     "linear pyramids.");
    return false;
  }
  if (cells.InvalidPointIds > 0)
  {
    vtkErrorMacro(<< cells.InvalidPointIds << " cells reference point ids outside the grid's "
                  << numberOfPoints << " points: the input is corrupt.");
    return false;
  }
  hcs::SmoothingMesh& mesh = work.Mesh;
  mesh.Dimension = dimension;
  mesh.Points =
    input->GetPoints() ? hcs::PointsAsDoubles(input->GetPoints()) : std::vector<double>();
  mesh.CellTypes = std::move(cells.Types);
  mesh.CellOffsets = std::move(cells.Offsets);
  mesh.CellConnectivity = std::move(cells.Connectivity);
  work.CellIds = std::move(cells.CellIds);
  // Before the plane check and the CAD: a NaN would only surface later as a wrong message.
  const long long bad = hcs::FirstNonFiniteNode(mesh);
  if (bad >= 0)
  {
    vtkErrorMacro("Point " << bad
                           << " has a coordinate that is not a finite number: the input "
                              "is corrupt.");
    return false;
  }
  return dimension == 3 || mesh.NumberOfCells() == 0 || this->CheckPlanar(work);
}

//------------------------------------------------------------------------------------------------
bool vtkHierarchicalCADSmoother::CheckPlanar(const Work& work)
{
  // A 2D mesh is smoothed in its plane (the paper's Fig. 1 setting); a surface mesh on a
  // curved face would need the distortion measured on the surface, which the core lacks.
  const hcs::SmoothingMesh& mesh = work.Mesh;
  hcs::MeshView view;
  view.Types = mesh.CellTypes.data();
  view.Offsets = mesh.CellOffsets.data();
  view.Connectivity = mesh.CellConnectivity.data();
  view.NumberOfCells = mesh.NumberOfCells();
  view.Points = mesh.Points.data();
  view.NumberOfPoints = mesh.NumberOfNodes();
  hcs::PlanarFrame frame;
  const bool hasFrame = hcs::ComputeMeshPlanarFrame(view, frame);
  if (!hasFrame)
  {
    vtkErrorMacro("The input's 2D cells do not lie in one plane: their oriented areas cancel out "
                  "(a closed or folded surface mesh?). Only planar 2D meshes and volume meshes "
                  "can be smoothed.");
    return false;
  }
  const double distance = hcs::MaximumPlaneDistance(view, frame);
  const double tolerance = 1e-6 * work.Input->GetLength();
  if (!(distance <= tolerance))
  {
    vtkErrorMacro("The input's 2D cells do not lie in one plane: a node is "
                  << distance << " away from their mean plane (tolerance " << tolerance
                  << ", 1e-6 of the mesh size). Only planar 2D meshes and volume meshes can be "
                     "smoothed.");
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------------------------
void vtkHierarchicalCADSmoother::FreezeNodes(Work& work)
{
  // Nodes that must not move: ghost copies owned by another piece of a distributed mesh (their
  // owner moves them), and points no smoothed cell uses (nothing would constrain them).
  hcs::SmoothingMesh& mesh = work.Mesh;
  const vtkIdType numberOfPoints = work.Input->GetNumberOfPoints();
  mesh.Frozen.assign(static_cast<std::size_t>(numberOfPoints), 1);
  for (const long long node : mesh.CellConnectivity)
  {
    mesh.Frozen[static_cast<std::size_t>(node)] = 0;
  }
  if (vtkUnsignedCharArray* ghosts = work.Input->GetPointGhostArray())
  {
    for (vtkIdType p = 0; p < numberOfPoints; ++p)
    {
      if (ghosts->GetValue(p) & vtkDataSetAttributes::DUPLICATEPOINT)
      {
        mesh.Frozen[static_cast<std::size_t>(p)] = 1;
      }
    }
  }
}

//------------------------------------------------------------------------------------------------
bool vtkHierarchicalCADSmoother::LoadCAD(Work& work)
{
  std::string error;
  work.Model = hcs::OCCTModel::Load(work.CADFileName, error);
  if (!work.Model)
  {
    vtkErrorMacro("Cannot use the CAD file '" << work.CADFileName << "': " << error);
    return false;
  }
  return !this->GetAbortExecute();
}

//------------------------------------------------------------------------------------------------
bool vtkHierarchicalCADSmoother::CheckGeometry(const Work& work)
{
  // Before the classification check: projecting a node at 1e300 on the CAD is meaningless.
  const hcs::SmoothingMesh& mesh = work.Mesh;
  double minimum[3], maximum[3], distance = 0.0;
  work.Model->Bounds(minimum, maximum);
  const double size = work.Model->ModelSize();
  const long long far = hcs::FarthestNodeOutside(mesh, minimum, maximum, 10.0 * size, distance);
  if (far >= 0)
  {
    const double* p = mesh.Points.data() + 3 * far;
    vtkErrorMacro("Point " << far << " at (" << p[0] << ", " << p[1] << ", " << p[2] << ") is "
                           << distance / size << " model sizes away from the CAD model '"
                           << work.CADFileName
                           << "': the mesh does not belong to this model (other units?) or is "
                              "corrupt.");
    return false;
  }
  const hcs::CoincidentNodes twins = hcs::FindCoincidentNodes(mesh, 1e-12 * size);
  if (twins.Count > 0)
  {
    vtkWarningMacro(<< twins.Count << " points coincide with another point (e.g. points "
                    << twins.First << " and " << twins.Second
                    << "): duplicate nodes are not merged, so the cells that meet there are not "
                       "connected.");
  }
  const hcs::DegenerateCells flat = hcs::FindDegenerateCells(mesh);
  if (flat.Count > 0)
  {
    vtkWarningMacro(<< flat.Count << " cells have zero "
                    << (mesh.Dimension == 3 ? "volume" : "area") << " (e.g. input cell "
                    << work.CellIds[static_cast<std::size_t>(flat.First)]
                    << "): they count as inverted until the smoother gives them a shape.");
  }
  return true;
}

//------------------------------------------------------------------------------------------------
bool vtkHierarchicalCADSmoother::ValidateClassification(Work& work)
{
  hcs::SmoothingMesh& mesh = work.Mesh;
  const hcs::NodeClassificationReport report = hcs::ValidateNodeClassification(*work.Model,
    mesh.Points.data(),
    work.Input->GetNumberOfPoints(),
    mesh.NodeDimension.data(),
    mesh.NodeTag.data(),
    mesh.NodeParameters.data(),
    work.ParametersMissing,
    this->ReprojectInvalidParameters ? hcs::InvalidParameterPolicy::Reproject
                                     : hcs::InvalidParameterPolicy::Fail);
  if (!report.Valid)
  {
    vtkErrorMacro("The mesh does not match the CAD model '"
                  << work.CADFileName << "': " << report.Summary()
                  << (this->ReprojectInvalidParameters
                         ? ""
                         : " Turn ReprojectInvalidParameters on to recompute bad parameters by "
                           "projection."));
    return false;
  }
  if (work.ParametersMissing)
  {
    vtkWarningMacro(<< (this->NoParametricCoordinatesArray
                           ? "No CAD parametric coordinates were selected (None)"
                           : "The input has no CAD parametric coordinates (input array 2)")
                    << ": they were computed by projecting the curve and surface nodes on the "
                       "CAD model.");
  }
  else if (report.Reprojected > 0)
  {
    vtkWarningMacro(<< report.Reprojected
                    << " nodes had parameters that did not match their position; they were "
                       "recomputed by projection on the CAD model.");
  }
  this->UpdateProgress(0.05);
  return true;
}

//------------------------------------------------------------------------------------------------
bool vtkHierarchicalCADSmoother::RunSmoother(Work& work)
{
  hcs::SmootherOptions options;
  options.Tolerance = this->Tolerance;
  options.MaximumSweeps = this->MaximumSweeps;
  options.ActiveSetFraction = this->ActiveSetFraction;
  options.DistortionExponent = this->DistortionExponent;
  options.Delta = this->AutomaticDelta ? -1.0 : this->Delta;
  options.SmoothCurves = this->SmoothCurves;
  options.SmoothSurfaces = this->SmoothSurfaces;
  options.SmoothVolume = this->SmoothVolume;
  options.Threads = this->NumberOfThreads;
  const hcs::HierarchicalSmoother smoother(work.Model.get(), options);
  // The working grid is no longer needed (the mesh and the ids hold what it had): free it
  // before the smoother builds its working data.
  work.Partition->ReleaseWorkingGrid();
  work.Input = nullptr;
  // The fraction is the whole mesh's, the same on every rank; any rank's abort stops all.
  work.Result = smoother.Run(work.Mesh,
    &work.Piece,
    [this](double fraction)
    {
      this->UpdateProgress(0.05 + 0.9 * fraction);
      return !this->GetAbortExecute();
    });
  const hcs::SmootherResult& result = work.Result;
  if (result.History.empty() && !result.Aborted)
  {
    vtkErrorMacro("The smoother cannot run on this mesh: " << result.Message << ".");
    return false;
  }
  if (result.Aborted)
  {
    vtkWarningMacro(
      "Smoothing " << result.Message << ": the output holds the nodes as far as they got.");
  }
  else if (!result.Untangled || (!result.Converged && this->MaximumSweeps > 0))
  {
    // Inverted cells left always deserve a warning (ParaView's output window shows it).
    vtkWarningMacro("Smoothing: " << result.Message << ".");
  }
  // Never write a cracked mesh: every copy of an interface node must equal its owner's node.
  const long long stale = work.Partition->CountStaleCopies(work.Mesh, work.Piece);
  if (stale > 0)
  {
    vtkErrorMacro(<< stale << " copies of interface nodes differ from their owner's node after "
                  << "smoothing; the pieces would not fit together. This is a bug.");
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------------------------
void vtkHierarchicalCADSmoother::WriteOutput(const Work& work, vtkUnstructuredGrid* output)
{
  // The input's structure and arrays, the new points and parameters, the quality arrays.
  const hcs::SmoothingMesh& mesh = work.Mesh;
  vtkUnstructuredGrid* input = work.Original;
  const vtkIdType numberOfPoints = input->GetNumberOfPoints();
  vtkNew<vtkUnstructuredGrid> smoothed;
  smoothed->ShallowCopy(input);
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(numberOfPoints);
  vtkNew<vtkDoubleArray> parameters;
  parameters->SetName(work.ParameterArrayName.c_str());
  parameters->SetNumberOfComponents(2);
  parameters->SetNumberOfTuples(numberOfPoints);
  // Each input point takes its node of the (working) mesh; a point the working grid lacks (only
  // in the input's own extra ghost layers) keeps its input values.
  const std::vector<vtkIdType> node = work.Partition->InputToWorking(input);
  vtkDataArray* inputParameters = input->GetPointData()->GetArray(work.ParameterArrayName.c_str());
  double* xyz = vtkDoubleArray::SafeDownCast(points->GetData())->GetPointer(0);
  double* tu = parameters->GetPointer(0);
  std::vector<int> dimension(static_cast<std::size_t>(numberOfPoints), 0);
  for (vtkIdType p = 0; p < numberOfPoints; ++p)
  {
    const vtkIdType n = node[static_cast<std::size_t>(p)];
    if (n >= 0)
    {
      std::copy_n(mesh.Points.begin() + 3 * n, 3, xyz + 3 * p);
      std::copy_n(mesh.NodeParameters.begin() + 2 * n, 2, tu + 2 * p);
      dimension[static_cast<std::size_t>(p)] = mesh.NodeDimension[static_cast<std::size_t>(n)];
      continue;
    }
    input->GetPoint(p, xyz + 3 * p);
    tu[2 * p] = inputParameters ? inputParameters->GetComponent(p, 0) : 0.0;
    tu[2 * p + 1] = inputParameters ? inputParameters->GetComponent(p, 1) : 0.0;
  }
  smoothed->SetPoints(points);
  // Same name: replaces the (shallow-copied) input array in the output only.
  smoothed->GetPointData()->AddArray(parameters);

  vtkNew<vtkMeshDistortionQuality> quality;
  quality->SetController(work.Partition->Controller());
  quality->SetInputData(smoothed);
  quality->SetCellDimension(mesh.Dimension); // carried-along boundary faces are not smoothed
  quality->Update();
  output->ShallowCopy(quality->GetOutput());
  hcs::AddNodeMotionArrays(
    input->GetPoints(), points, dimension, mesh.Dimension, output->GetPointData());
  WriteStatus(work.Result, output);
  vtkNew<vtkStringArray> cadFile; // for a smoother further downstream
  cadFile->SetName("CADFileName");
  cadFile->InsertNextValue(work.CADFileName);
  output->GetFieldData()->AddArray(cadFile);
}

//------------------------------------------------------------------------------------------------
void vtkHierarchicalCADSmoother::WriteStatus(const hcs::SmootherResult& result,
  vtkUnstructuredGrid* output)
{
  vtkNew<vtkIntArray> converged;
  converged->SetName("SmootherConverged");
  converged->InsertNextValue(result.Converged ? 1 : 0);
  output->GetFieldData()->AddArray(converged);
  vtkNew<vtkIntArray> untangled;
  untangled->SetName("SmootherUntangled");
  untangled->InsertNextValue(result.Untangled ? 1 : 0);
  output->GetFieldData()->AddArray(untangled);
  vtkNew<vtkIdTypeArray> inverted;
  inverted->SetName("SmootherInvertedCells");
  inverted->InsertNextValue(static_cast<vtkIdType>(result.FinalInverted));
  output->GetFieldData()->AddArray(inverted);
  vtkNew<vtkIntArray> sweeps;
  sweeps->SetName("SmootherSweeps");
  sweeps->InsertNextValue(result.History.empty() ? 0 : result.History.back().Sweep);
  output->GetFieldData()->AddArray(sweeps);
  vtkNew<vtkIntArray> colours;
  colours->SetName("SmootherColours"); // colours of a sweep: exchange rounds of a distributed one
  colours->InsertNextValue(result.Colours);
  output->GetFieldData()->AddArray(colours);
  vtkNew<vtkStringArray> message;
  message->SetName("SmootherMessage");
  message->InsertNextValue(result.Message.empty() ? "converged, untangled" : result.Message);
  output->GetFieldData()->AddArray(message);
}

//------------------------------------------------------------------------------------------------
void vtkHierarchicalCADSmoother::WriteHistory(const hcs::SmootherResult& result, vtkTable* history)
{
  // Port 1: the convergence history, one row per sweep (row 0 = the input).
  const char* columns[] = { "Sweep",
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
    "RejectedSteps",
    "FullSweep",
    "CurveSeconds",
    "SurfaceSeconds",
    "VolumeSeconds",
    "EvaluationSeconds",
    "ExchangeSeconds",
    "ExchangeValues" };
  for (const char* name : columns)
  {
    vtkNew<vtkDoubleArray> column;
    column->SetName(name);
    column->SetNumberOfTuples(static_cast<vtkIdType>(result.History.size()));
    history->AddColumn(column);
  }
  for (std::size_t r = 0; r < result.History.size(); ++r)
  {
    const hcs::SweepRecord& s = result.History[r];
    const double values[] = { static_cast<double>(s.Sweep),
      s.Objective,
      s.Delta,
      s.MaximumDisplacement,
      s.MinimumQuality,
      s.MeanQuality,
      static_cast<double>(s.InvertedCount),
      static_cast<double>(s.NodeVisits),
      static_cast<double>(s.MovedNodes),
      s.Seconds,
      s.InvertedCount == 0 ? 1.0 : 0.0,
      static_cast<double>(s.RejectedSteps),
      s.FullSweep ? 1.0 : 0.0,
      s.CurveSeconds,
      s.SurfaceSeconds,
      s.VolumeSeconds,
      s.EvaluationSeconds,
      s.ExchangeSeconds,
      static_cast<double>(s.ExchangeValues) };
    for (std::size_t k = 0; k < std::size(values); ++k)
    {
      vtkDoubleArray::SafeDownCast(history->GetColumn(k))
        ->SetValue(static_cast<vtkIdType>(r), values[k]);
    }
  }
}

//------------------------------------------------------------------------------------------------
void vtkHierarchicalCADSmoother::RecordFailure()
{
  *this->LastRun = LastRunInfo();
  this->LastRun->Failed = true;
  this->LastRun->Text = hcs::DescribeRun(this->LastRun->Summary, /*failed=*/true);
}

void vtkHierarchicalCADSmoother::RecordRun(const Work& work)
{
  LastRunInfo& last = *this->LastRun;
  last.Summary = hcs::SummarizeRun(work.Result);
  last.Summary.CADFileName = work.CADFileName;
  last.Summary.CADFromUpstream = work.CADFromUpstream;
  last.Failed = false;
  last.Text = hcs::DescribeRun(last.Summary, /*failed=*/false);
}

int vtkHierarchicalCADSmoother::GetLastSweeps()
{
  return this->LastRun->Summary.Sweeps;
}

int vtkHierarchicalCADSmoother::GetLastConverged()
{
  return this->LastRun->Summary.Converged ? 1 : 0;
}

int vtkHierarchicalCADSmoother::GetLastUntangled()
{
  return this->LastRun->Summary.Untangled() ? 1 : 0;
}

vtkIdType vtkHierarchicalCADSmoother::GetLastInvertedBefore()
{
  return static_cast<vtkIdType>(this->LastRun->Summary.InvertedBefore);
}

vtkIdType vtkHierarchicalCADSmoother::GetLastInvertedAfter()
{
  return static_cast<vtkIdType>(this->LastRun->Summary.InvertedAfter);
}

double vtkHierarchicalCADSmoother::GetLastSeconds()
{
  return this->LastRun->Summary.Seconds;
}

const char* vtkHierarchicalCADSmoother::GetLastCADFileName()
{
  return this->LastRun->Summary.CADFileName.c_str();
}

const char* vtkHierarchicalCADSmoother::GetLastRunSummary()
{
  return this->LastRun->Text.c_str();
}

//------------------------------------------------------------------------------------------------
void vtkHierarchicalCADSmoother::SelectCADEntityDimensionArray(const char*,
  int port,
  int connection,
  int association,
  const char* name)
{
  this->SetInputArrayToProcess(0, port, connection, association, name);
}

void vtkHierarchicalCADSmoother::SelectCADEntityTagArray(const char*,
  int port,
  int connection,
  int association,
  const char* name)
{
  this->SetInputArrayToProcess(1, port, connection, association, name);
}

void vtkHierarchicalCADSmoother::SelectCADParametricCoordinatesArray(const char*,
  int port,
  int connection,
  int association,
  const char* name)
{
  // Only the explicit choice: an empty name is what ParaView leaves before the input ran, and
  // means the conventional array (hcsClassificationArrays.h).
  const bool none = name && std::strcmp(name, "None") == 0;
  if (none != this->NoParametricCoordinatesArray)
  {
    this->NoParametricCoordinatesArray = none;
    this->Modified();
  }
  this->SetInputArrayToProcess(2, port, connection, association, none ? "" : name);
}

//------------------------------------------------------------------------------------------------
void vtkHierarchicalCADSmoother::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "CADFileName: " << (this->CADFileName ? this->CADFileName : "(none)") << "\n";
  os << indent << "Tolerance: " << this->Tolerance << "\n";
  os << indent << "MaximumSweeps: " << this->MaximumSweeps << "\n";
  os << indent << "ActiveSetFraction: " << this->ActiveSetFraction << "\n";
  os << indent << "DistortionExponent: " << this->DistortionExponent << "\n";
  os << indent << "AutomaticDelta: " << this->AutomaticDelta << "\n";
  os << indent << "Delta: " << this->Delta << "\n";
  os << indent << "SmoothCurves: " << this->SmoothCurves << "\n";
  os << indent << "SmoothSurfaces: " << this->SmoothSurfaces << "\n";
  os << indent << "SmoothVolume: " << this->SmoothVolume << "\n";
  os << indent << "ReprojectInvalidParameters: " << this->ReprojectInvalidParameters << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "Controller: " << this->Controller << "\n";
}
