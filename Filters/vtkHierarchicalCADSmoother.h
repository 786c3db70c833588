/**
 * @class   vtkHierarchicalCADSmoother
 * @brief   Untangles and smooths a mesh while its boundary nodes slide on the CAD model.
 *
 * The input is a vtkUnstructuredGrid whose point data classify every node on a CAD model read
 * from CADFileName (STEP, IGES or BREP):
 *  - `CADEntityDimension` (0 vertex, 1 curve, 2 surface, 3 volume interior),
 *  - `CADEntityTag` (1-based index in TopExp::MapShapes of that dimension),
 *  - `CADParametricCoordinates` (2 components: (t,0) on a curve, (u,v) on a surface).
 * The array names are the defaults of input arrays 0, 1 and 2 (SetInputArrayToProcess).
 *
 * The filter minimizes the regularized shape distortion of the elements with a hierarchical
 * non-linear Gauss-Seidel: curve nodes in t, then surface nodes in (u,v), then interior nodes in
 * xyz, sweep after sweep. Only CAD-vertex nodes are fixed. Switching SmoothCurves and
 * SmoothSurfaces off gives the classic fixed-boundary smoother.
 *
 * Output port 0: the smoothed grid, every input array kept, `CADParametricCoordinates` updated, and
 * per-cell `Quality` (the active scalars), `Distortion`, `Inverted`, `MinimumScaledJacobian` and
 * the statistics field data of vtkMeshDistortionQuality (the same code); point arrays
 * `Displacement` (smoothed minus input position, the active vectors) and `SmoothingStage` (the
 * stage that moved the node: 1 curves, 2 surfaces, 3 volume, 0 not moved); field data
 * `SmootherConverged`, `SmootherUntangled` (no cell left inverted; independent of converged),
 * `SmootherInvertedCells`, `SmootherSweeps`, `SmootherColours` (colours of a sweep over the
 * stages), `SmootherMessage` and `CADFileName` (the model used). Inverted cells left raise a
 * warning, and so do smoothed cells with a NaN quality. The points are replaced by
 * double-precision points.
 * Output port 1: a vtkTable with the convergence history, one row per sweep (row 0 = the input):
 * Sweep, Objective, Delta, MaximumDisplacement, MinimumQuality, MeanQuality, InvertedCount,
 * NodeVisits, MovedNodes, Seconds, Untangled, RejectedSteps, FullSweep (1: a sweep that may end
 * the run, which visits every node, with the active set every node not settled; 0: an
 * active-set sweep), the wall seconds of the stages, CurveSeconds, SurfaceSeconds,
 * VolumeSeconds, EvaluationSeconds, ExchangeSeconds (distributed runs: the sweep's wall time in
 * the exchanges between ranks, the largest over the ranks) and ExchangeValues (distributed runs:
 * doubles the ranks sent each other in the sweep, summed). The input is never modified.
 *
 * Validation before smoothing: the classification must match the CAD model (tags in range,
 * vertex nodes on their vertex, parameters evaluating to the node within 1e-6 of the model
 * size); a mismatch fails the request with the nodes named, or, with
 * ReprojectInvalidParameters, is repaired by projection. Without a parameter array the
 * parameters are computed by projection (warning). Cells of the highest dimension are smoothed
 * (triangles/quads in a plane, or tetrahedra, hexahedra, wedges, linear or VTK Lagrange cells
 * of orders 2 to 6 with the same order in every direction, mixed freely, and linear pyramids;
 * the nodes of a Lagrange cell follow the same hierarchy, see
 * Documentation/theory-high-order.md); lower
 * dimensional cells are carried along; other cell types are rejected. Ghost points
 * (DUPLICATEPOINT) and points of no smoothed cell never move. Points with a non-finite
 * coordinate or more than 10 model sizes away from the CAD model's bounding box are errors;
 * coincident points and zero-volume cells get a warning. An empty input is an error, except as
 * an empty piece of a distributed mesh (passed through).
 *
 * Input arrays: an empty selection (or the digit ParaView leaves before the input ran) means the
 * conventional name; a selected array that is not in the input is an error naming it; an array
 * is never used for a role it does not hold (the tag array as dimensions is an error, the
 * dimension array as parameters is ignored and the parameters are projected).
 *
 * Distributed (pvbatch / pvserver under MPI, Controller with more than one process): every rank
 * smooths its own piece of any partition (the piece-aware reader, Redistribute DataSet, a
 * .pvtu) and the output stays partitioned. The filter gives each piece one ghost layer, owners
 * and global ids (hcsPartitionedGrid.h), colours from the global ids, visits its owned nodes and
 * exchanges the interface nodes after every colour. The result is bit-identical to the serial
 * run when the point global ids are the serial point numbers (as the reader writes them);
 * statistics, history and progress are global, abort stops every rank, and the request fails
 * on every rank if the copies of a node could differ. Every rank loads the CAD model itself.
 */
#pragma once

#include "hcsFiltersModule.h" // for export macro
#include "vtkUnstructuredGridAlgorithm.h"

#include <memory> // for std::unique_ptr

class vtkDataArray;
class vtkMultiProcessController;
class vtkTable;
namespace hcs
{
struct SmootherResult;
}

class HCSFILTERS_EXPORT vtkHierarchicalCADSmoother : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkHierarchicalCADSmoother* New();
  vtkTypeMacro(vtkHierarchicalCADSmoother, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The CAD model (STEP .step/.stp, IGES .iges/.igs or BREP .brep/.brp). When empty, the
  /// model named by the input's field data `CADFileName` (a string array, written by
  /// vtkGmshCADMeshReader when it was given a CAD file) is used, with a message saying so.
  vtkSetStringMacro(CADFileName);
  vtkGetStringMacro(CADFileName);
  ///@}

  ///@{
  /// Convergence: sweeps stop when the largest node displacement of a sweep, divided by the
  /// node's local element size, is below Tolerance (> 0). Default 1e-2: below that the
  /// Gauss-Seidel sweeps creep (displacements decay slowly) while the quality changes only in
  /// its third digit.
  vtkSetClampMacro(Tolerance, double, 1e-12, 1.0);
  vtkGetMacro(Tolerance, double);
  ///@}

  ///@{
  /// Upper bound on the number of sweeps (Algorithm 1 iterations). Default 100.
  vtkSetClampMacro(MaximumSweeps, int, 0, 1000000);
  vtkGetMacro(MaximumSweeps, int);
  ///@}

  ///@{
  /// Active set: after the first sweep, a node is visited only when a node sharing a cell with
  /// it moved by more than ActiveSetFraction x Tolerance (relative to its local size) since its
  /// last visit. The run still ends only after a full sweep that moves no node by the Tolerance;
  /// with the active set a full sweep skips the nodes settled by their last visit whose
  /// neighbours moved by less than a quarter of the Tolerance since (hcs::SmootherOptions). 0
  /// (default) visits every node in every sweep, as the paper's Algorithm 1; 1 saves 12 to 57 % of
  /// the visits at a quality within 0.002 (Documentation/performance.md).
  vtkSetClampMacro(ActiveSetFraction, double, 0.0, 1.0);
  vtkGetMacro(ActiveSetFraction, double);
  ///@}

  ///@{
  /// The power p of the element objective, 1/p sum_q W_q |eta_q - 1|^p, in [2, 64]. 2 (default)
  /// is the paper's Eq. 5 (the sum of squares); a higher p weights the worst elements more,
  /// raising the minimum quality at some cost in the mean.
  vtkSetClampMacro(DistortionExponent, double, 2.0, 64.0);
  vtkGetMacro(DistortionExponent, double);
  ///@}

  ///@{
  /// When on (default), the regularization delta of h(sigma) is chosen from the mesh at every
  /// sweep (tiny on valid meshes, larger when elements are inverted). When off, Delta is used:
  /// it has the units of det S, the ratio of an element's measure to that of the unit ideal
  /// element, i.e. an area (2D) or a volume (3D) in model units. Default 1e-3.
  vtkSetMacro(AutomaticDelta, bool);
  vtkGetMacro(AutomaticDelta, bool);
  vtkBooleanMacro(AutomaticDelta, bool);
  vtkSetClampMacro(Delta, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(Delta, double);
  ///@}

  ///@{
  /// Which stages of the hierarchical sweep run. All on by default; curves and surfaces off is the
  /// classic fixed-boundary smoother.
  vtkSetMacro(SmoothCurves, bool);
  vtkGetMacro(SmoothCurves, bool);
  vtkBooleanMacro(SmoothCurves, bool);
  vtkSetMacro(SmoothSurfaces, bool);
  vtkGetMacro(SmoothSurfaces, bool);
  vtkBooleanMacro(SmoothSurfaces, bool);
  vtkSetMacro(SmoothVolume, bool);
  vtkGetMacro(SmoothVolume, bool);
  vtkBooleanMacro(SmoothVolume, bool);
  ///@}

  ///@{
  /// Threads used by the smoother (0, the default: every core available). The result does not
  /// depend on it: nodes are visited colour by colour (no two nodes of a colour share a cell) in
  /// the same order for any count. Set it to 1 or 2 when several MPI ranks share a machine.
  vtkSetClampMacro(NumberOfThreads, int, 0, 1024);
  vtkGetMacro(NumberOfThreads, int);
  ///@}

  ///@{
  /// What to do when a node's parameters do not evaluate to its position on its CAD entity:
  /// off (default) fails the request with a message naming the node; on recomputes the
  /// parameters by projecting the node on its entity.
  vtkSetMacro(ReprojectInvalidParameters, bool);
  vtkGetMacro(ReprojectInvalidParameters, bool);
  vtkBooleanMacro(ReprojectInvalidParameters, bool);
  ///@}

  ///@{
  /// The classification arrays as ParaView's array selectors set them: (default name, port,
  /// connection, association, name). The first element is not used; it only gives ParaView
  /// the name to show before the input has run. Otherwise these are
  /// SetInputArrayToProcess(0, 1 or 2, port, connection, association, name).
  void SelectCADEntityDimensionArray(const char* defaultName,
    int port,
    int connection,
    int association,
    const char* name);
  void SelectCADEntityTagArray(const char* defaultName,
    int port,
    int connection,
    int association,
    const char* name);
  /// `name` "None" (the selector's empty choice) or "": no parameter array, the parameters are
  /// computed by projecting the nodes on the CAD model.
  void SelectCADParametricCoordinatesArray(const char* defaultName,
    int port,
    int connection,
    int association,
    const char* name);
  ///@}

  ///@{
  /// The last request (ParaView shows these on the panel): sweeps run, converged (1/0),
  /// untangled (1/0: no inverted smoothed cell left), inverted cells before and after, wall
  /// time of the sweeps in seconds, the CAD file used, and all of it as a few lines of text
  /// (which also says when the request failed). Zeros and "Not run yet." before any request.
  int GetLastSweeps();
  int GetLastConverged();
  int GetLastUntangled();
  vtkIdType GetLastInvertedBefore();
  vtkIdType GetLastInvertedAfter();
  double GetLastSeconds();
  const char* GetLastCADFileName();
  const char* GetLastRunSummary();
  /// The ranks that smooth the pieces together: by default the global controller (every rank
  /// of pvbatch or pvserver). With more than one process every rank must run the filter at
  /// the same time (ParaView's pipelines do); set null to smooth each piece on its own.
  virtual void SetController(vtkMultiProcessController*);
  vtkGetObjectMacro(Controller, vtkMultiProcessController);
  ///@}

protected:
  vtkHierarchicalCADSmoother();
  ~vtkHierarchicalCADSmoother() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* CADFileName = nullptr;
  double Tolerance = 1e-2;
  int MaximumSweeps = 100;
  double ActiveSetFraction = 0.0;
  double DistortionExponent = 2.0;
  bool AutomaticDelta = true;
  double Delta = 1e-3;
  bool SmoothCurves = true;
  bool SmoothSurfaces = true;
  bool SmoothVolume = true;
  bool ReprojectInvalidParameters = false;
  int NumberOfThreads = 0;
  bool NoParametricCoordinatesArray = false; // "None" selected: project the parameters
  vtkMultiProcessController* Controller = nullptr;

private:
  // The steps of RequestData, in order. Each reports its own error and returns false (or null)
  // when the request must fail.
  struct Work; // what the steps hand to each other (defined in the .cxx)
  /// The input as an unstructured grid; null otherwise.
  vtkUnstructuredGrid* CheckRequest(vtkDataObject* inputObject);
  /// An empty input (on every rank): passed through in a distributed pipeline, an error
  /// otherwise.
  int PassEmptyInput(const Work& work, vtkInformationVector* outputVector);
  /// work.CADFileName: CADFileName, or the input's (field data); it must be a readable file.
  bool ChooseCADFile(Work& work);
  /// Distributed runs: every step's outcome is agreed on by all ranks (a rank that failed
  /// reported why; the others say which rank stopped them).
  bool AllRanks(Work& work, bool ok);
  /// The grid the steps read: the input, or its piece with a ghost layer (distributed runs).
  bool PrepareWorkingGrid(Work& work);
  /// Global ids, owners and links of work.Mesh, cells in their canonical order.
  bool MakePiece(Work& work);
  /// The classification point arrays into work.Mesh (dimension, tag, parameters), selected by
  /// the rules of hcsClassificationArrays.h.
  bool ReadClassification(Work& work);
  /// The cells of the highest dimension into work.Mesh; 2D cells must lie in one plane.
  bool ExtractSmoothedCells(Work& work);
  bool CheckPlanar(const Work& work);
  /// Ghost points and points of no smoothed cell never move.
  static void FreezeNodes(Work& work);
  bool LoadCAD(Work& work);
  /// Non-finite coordinates and points far outside the CAD model are errors; coincident points
  /// and zero-volume cells are warned about (hcsInputDiagnostics.h).
  bool CheckGeometry(const Work& work);
  /// Checks (or, with ReprojectInvalidParameters, repairs) the classification against the CAD.
  bool ValidateClassification(Work& work);
  /// Algorithm 1 on work.Mesh, with progress and abort.
  bool RunSmoother(Work& work);
  /// Port 0: the input with the smoothed points and parameters, quality arrays and status.
  static void WriteOutput(const Work& work, vtkUnstructuredGrid* output);
  static void WriteStatus(const hcs::SmootherResult& result, vtkUnstructuredGrid* output);
  /// Port 1: one row per sweep.
  static void WriteHistory(const hcs::SmootherResult& result, vtkTable* history);
  /// The Last* values: a failed request until RecordRun says otherwise.
  void RecordFailure();
  void RecordRun(const Work& work);

  struct LastRunInfo; // hcs::RunSummary and its text (defined in the .cxx)
  std::unique_ptr<LastRunInfo> LastRun;

  vtkHierarchicalCADSmoother(const vtkHierarchicalCADSmoother&) = delete;
  void operator=(const vtkHierarchicalCADSmoother&) = delete;
};
