#include "hcsHierarchicalSmoother.h"

#include "hcsBoundaryClassification.h"
#include "hcsCellCertificateCache.h"
#include "hcsCellJacobianCache.h"
#include "hcsCertificateRule.h"
#include "hcsCurveBracket.h"
#include "hcsDeterminantPenalty.h"
#include "hcsGlobalColouring.h"
#include "hcsHilbertCurve.h"
#include "hcsLagrangeFoldWitness.h"
#include "hcsLocalObjective.h"
#include "hcsMeshReordering.h"
#include "hcsMeshState.h"
#include "hcsNodeClassification.h"
#include "hcsNodeColouring.h"
#include "hcsNodeSolver.h"
#include "hcsParallel.h"
#include "hcsPieceExchange.h"
#include "hcsReferenceElement.h"
#include "hcsRegularization.h"
#include "hcsSmoothingFrame.h"
#include "hcsStepGuard.h"
#include "hcsSurfaceOrder.h"
#include "hcsTangleRescue.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>

namespace hcs
{

namespace
{

// Progress is reported (and abort checked) every this many node visits.
constexpr long long ProgressInterval = 256;

// A node settled by its last visit is visited again by a full sweep of the active set once the
// other nodes of its cells moved by more than this times the tolerance on average
// (SmootherRun::IsSettled): a quarter, so that its local minimum is still well within the
// tolerance of where that visit left it. Measured (performance.md): 0.5 saved more visits but
// lost 0.005 of minimum quality on the propeller against the every-node run, 0.25 0.0002.
constexpr double SettledDrift = 0.25;
// The fixed point of the summed moves: 2^-32 of a local size.
constexpr double DriftUnit = 4294967296.0;

// Displacement recorded for a node that an active-set sweep skipped (a visit that does not move
// its node records -1).
constexpr double Skipped = -2.0;

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point start)
{
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// The unknowns of a node visit: t on a curve, (u,v) on a surface, xyz inside a volume mesh, the
// in-plane coordinates inside a planar mesh.
enum class Stage
{
  Curve,
  Surface,
  Volume,
  Plane
};

// The node sets of Algorithm 1: edge nodes E, face nodes F, interior (volume) nodes V, each in
// index order. Frozen nodes, vertices, the nodes of disabled stages and, on a piece of a
// distributed mesh, the copies of other pieces' nodes are in none.
struct StageNodes
{
  std::vector<long long> Curve;
  std::vector<long long> Surface;
  std::vector<long long> Interior;
  bool NeedGeometry() const { return !Curve.empty() || !Surface.empty(); }
};

StageNodes CollectStageNodes(const SmoothingMesh& mesh,
  const SmootherOptions& options,
  const MeshPiece* piece)
{
  StageNodes nodes;
  const bool planar = mesh.Dimension == 2;
  for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
  {
    if (mesh.IsFrozen(n) || (piece && !piece->OwnsNode(n)))
    {
      continue;
    }
    const int dimension = mesh.NodeDimension[static_cast<std::size_t>(n)];
    if (dimension == 1 && options.SmoothCurves)
    {
      nodes.Curve.push_back(n);
    }
    else if (dimension == 2 && !planar && options.SmoothSurfaces)
    {
      nodes.Surface.push_back(n);
    }
    else if ((dimension == 3 || (dimension == 2 && planar)) && options.SmoothVolume)
    {
      nodes.Interior.push_back(n);
    }
  }
  return nodes;
}

std::string CheckOptions(const SmootherOptions& options)
{
  if (!(options.Tolerance > 0.0) || options.MaximumSweeps < 0 ||
      options.NewtonIterationsPerVisit < 1 ||
      !(options.DistortionExponent >= 2.0 && options.DistortionExponent <= 64.0))
  {
    return "invalid options: Tolerance must be > 0, MaximumSweeps >= 0, "
           "NewtonIterationsPerVisit >= 1, DistortionExponent in [2, 64]";
  }
  return {};
}

// The first node of `list` whose tag is not an entity of `dimension` of the geometry.
std::string CheckTags(const SmoothingMesh& mesh,
  const std::vector<long long>& list,
  int dimension,
  int count)
{
  for (const long long n : list)
  {
    const int tag = mesh.NodeTag[static_cast<std::size_t>(n)];
    if (mesh.NodeDimension[static_cast<std::size_t>(n)] == dimension && (tag < 1 || tag > count))
    {
      std::ostringstream message;
      message << "node " << n << " has CAD entity tag " << tag << " but the geometry has " << count
              << " entities of dimension " << dimension;
      return message.str();
    }
  }
  return {};
}

// The first curve node whose stored t is outside its (non-periodic) edge range, or surface node
// whose (u, v) is outside its face's UV box widened by its size: the solvers could not take a
// single step from there, so the node would stay frozen without a word. An error instead. A
// parameter past an end by round-off only (RangeSlack, as the classification check allows) is
// in range: the node's trials are kept in the range, so its first step brings it inside.
std::string CheckParameterRanges(const SmoothingMesh& mesh,
  const GeometryModel& geometry,
  const StageNodes& nodes)
{
  auto outside = [](const ParameterRange& range, double t, double widen)
  {
    const double margin = widen * (range.Max - range.Min) + RangeSlack(range);
    return !std::isfinite(t) ||
           (!range.Periodic && (t < range.Min - margin || t > range.Max + margin));
  };
  for (int dimension : { 1, 2 })
  {
    for (const long long n : dimension == 1 ? nodes.Curve : nodes.Surface)
    {
      const auto i = static_cast<std::size_t>(n);
      if (mesh.NodeDimension[i] != dimension)
      {
        continue; // a 2D mesh's interior node (dimension 2) in the curve list cannot happen
      }
      const int tag = mesh.NodeTag[i];
      const double* q = mesh.NodeParameters.data() + 2 * n;
      const bool bad = dimension == 1 ? outside(geometry.CurveRange(tag), q[0], 0.0)
                                      : outside(geometry.SurfaceURange(tag), q[0], 1.0) ||
                                          outside(geometry.SurfaceVRange(tag), q[1], 1.0);
      if (bad)
      {
        // All the digits: a parameter just past an end must not print as the end itself.
        const ParameterRange u =
          dimension == 1 ? geometry.CurveRange(tag) : geometry.SurfaceURange(tag);
        std::ostringstream message;
        message.precision(17);
        message << (dimension == 1 ? "curve" : "surface") << " node " << n << " has parameters ("
                << q[0];
        if (dimension == 2)
        {
          message << ", " << q[1];
        }
        message << ") outside the range of its CAD entity " << tag << " ([" << u.Min << ", "
                << u.Max << "]";
        if (dimension == 2)
        {
          const ParameterRange v = geometry.SurfaceVRange(tag);
          message << " x [" << v.Min << ", " << v.Max << "]";
        }
        message << ") (recompute them by projection: ReprojectInvalidParameters / --reproject)";
        return message.str();
      }
    }
  }
  return {};
}

std::string CheckGeometry(const SmoothingMesh& mesh,
  const GeometryModel* geometry,
  const StageNodes& nodes)
{
  if (geometry == nullptr)
  {
    return nodes.NeedGeometry()
             ? "the mesh has curve or surface nodes to smooth but no geometry was given"
             : std::string();
  }
  std::string message = CheckTags(mesh, nodes.Curve, 1, geometry->NumberOfEntities(1));
  if (message.empty())
  {
    message = CheckTags(mesh, nodes.Surface, 2, geometry->NumberOfEntities(2));
  }
  return message.empty() ? CheckParameterRanges(mesh, *geometry, nodes) : message;
}

// Parameter ranges of every curve and face, looked up once (index = tag; entry 0 unused).
struct EntityRanges
{
  std::vector<ParameterRange> Curve;
  std::vector<ParameterRange> U;
  std::vector<ParameterRange> V;

  static EntityRanges LookUp(const GeometryModel* geometry)
  {
    EntityRanges ranges;
    if (geometry == nullptr)
    {
      return ranges;
    }
    const int curves = geometry->NumberOfEntities(1);
    const int faces = geometry->NumberOfEntities(2);
    ranges.Curve.resize(static_cast<std::size_t>(curves) + 1);
    for (int tag = 1; tag <= curves; ++tag)
    {
      ranges.Curve[static_cast<std::size_t>(tag)] = geometry->CurveRange(tag);
    }
    ranges.U.resize(static_cast<std::size_t>(faces) + 1);
    ranges.V.resize(static_cast<std::size_t>(faces) + 1);
    for (int tag = 1; tag <= faces; ++tag)
    {
      ranges.U[static_cast<std::size_t>(tag)] = geometry->SurfaceURange(tag);
      ranges.V[static_cast<std::size_t>(tag)] = geometry->SurfaceVRange(tag);
    }
    return ranges;
  }
};

// One stage of a sweep: its kind and its nodes, colour by colour (ColourStage).
struct StageSchedule
{
  Stage Kind = Stage::Volume;
  std::vector<std::vector<long long>> Colours;
  std::vector<long long> GlobalSizes; ///< nodes of each colour over all pieces
};

// What a sweep measured: the convergence test and the history read it. On a piece of a
// distributed mesh, the piece's own figures until Run merges them.
struct SweepTally
{
  double MaximumDisplacement = 0.0;
  long long Visits = 0;
  long long Moved = 0;
  long long Rejected = 0;
  double StageSeconds[3] = { 0.0, 0.0, 0.0 }; ///< curve, surface, interior
  long long ScheduledVisits = 0; ///< of the colours done so far, over all pieces (progress)
};

// The progress callback of Run: a non-decreasing fraction, about every ProgressInterval visits.
// It is measured against the number of sweeps the run is expected to take: the maximum at first,
// then, from the second sweep on, the sweep at which the displacement, decaying geometrically
// from its first-sweep value as it has so far, would reach the tolerance. Most runs converge
// long before MaximumSweeps; measured against it, the bar would crawl to a third and jump.
class ProgressMeter
{
public:
  /// visitsPerSweep: over all pieces; the pieces of a distributed run report at the same points
  /// and stop together when any of them is asked to stop.
  ProgressMeter(const std::function<bool(double)>& progress,
    int sweeps,
    double tolerance,
    long long visitsPerSweep,
    const PieceCollectives& collectives)
    : Progress_(progress)
    , Collectives_(collectives)
    , Sweeps_(sweeps)
    , Tolerance_(tolerance)
    , VisitsPerSweep_(visitsPerSweep)
    , ExpectedSweeps_(static_cast<double>(sweeps))
  {
  }

  /// False when the caller asks to stop before the first sweep.
  bool Start() const { return !Progress_ || AllGoOn(Progress_(0.0)); }

  /// After a colour of `size` visits; visitsInSweep counts the visits of the sweep so far.
  /// False when the caller asks to stop.
  bool AfterColour(int sweep, long long size, long long visitsInSweep)
  {
    VisitsSinceReport_ += size;
    if (!Progress_ || ++VisitsSinceReport_ < ProgressInterval)
    {
      return true;
    }
    VisitsSinceReport_ = 0;
    const double inSweep = VisitsPerSweep_ > 0 ? static_cast<double>(visitsInSweep) /
                                                   static_cast<double>(VisitsPerSweep_)
                                               : 1;
    // Never backwards, and never "done" before the end: ExpectedSweeps_ may change.
    Reported_ = std::max(Reported_, std::min(0.99, (sweep - 1 + inSweep) / ExpectedSweeps_));
    return AllGoOn(Progress_(Reported_));
  }

  /// After an unconverged sweep: re-estimate the sweeps to go.
  void AfterSweep(int sweep, double maximumDisplacement)
  {
    if (sweep == 1)
    {
      FirstDisplacement_ = maximumDisplacement;
    }
    else if (maximumDisplacement < FirstDisplacement_)
    {
      const double done = std::log(FirstDisplacement_ / maximumDisplacement) /
                          std::log(FirstDisplacement_ / Tolerance_);
      const double last = static_cast<double>(Sweeps_);
      ExpectedSweeps_ = std::clamp(sweep / done, std::min(sweep + 1.0, last), last);
    }
  }

  void Finish() const
  {
    if (Progress_)
    {
      Progress_(1.0);
    }
  }

private:
  bool AllGoOn(bool goOn) const
  {
    std::string unused;
    return Collectives_.AllTrue(goOn, unused);
  }

  const std::function<bool(double)>& Progress_;
  const PieceCollectives& Collectives_;
  int Sweeps_;
  double Tolerance_;
  long long VisitsPerSweep_;
  double ExpectedSweeps_;
  double FirstDisplacement_ = 0.0;
  double Reported_ = 0.0;
  long long VisitsSinceReport_ = 0;
};

// The working data of one Run, built once from the mesh and the options (topology, plane
// frame, local objective, threads, per-thread geometry, curve brackets, coloured stages), and
// the sweep that reads it. Not copyable: the objective points into the working coordinates.
class SmootherRun
{
public:
  SmootherRun(SmoothingMesh& mesh,
    const GeometryModel* geometry,
    const SmootherOptions& options,
    const StageNodes& nodes,
    const PieceCollectives& collectives,
    const std::vector<ColouringRank>& ranks);
  SmootherRun(const SmootherRun&) = delete;
  SmootherRun& operator=(const SmootherRun&) = delete;

  /// The mesh state, and the per-cell states and reference measures the next sweep uses.
  /// With the active set only the cells around the nodes that moved are evaluated again
  /// (MeshStateCache: the same state bit for bit, from fewer evaluations).
  MeshState Evaluate(bool withObjective)
  {
    if (withObjective && StateCache_)
    {
      return EvaluateMeshState(
        Mesh_, Topology_, Objective_, Arena_, Cells_, *StateCache_, Collectives_);
    }
    return EvaluateMeshState(
      Mesh_, Topology_, Objective_, withObjective, Arena_, &Cells_, Collectives_);
  }
  /// The delta of the next sweep from the last Evaluate(); returns the value to record.
  double ChooseDelta(const MeshState& state);
  /// The quadrature of each cell's objective in the next sweep, from the last Evaluate(): the
  /// certificate's points too for the cells not proved valid (hcsCertificateRule.h), and once
  /// the untangling stalled their penalty for the Lagrange ones (hcsDeterminantPenalty.h).
  void ChooseCellRules();
  /// The count of cells not proved valid after a sweep (hcsDeterminantPenalty.h, UntanglingStall).
  void NoteUntangling(long long inverted) { Stall_.Note(inverted); }
  /// Guarded visits keep every cell at or above min(floor, its own quality).
  void SetQualityFloor(double floor) { Rules_.QualityFloor = floor; }
  /// Over all pieces.
  long long VisitsPerSweep() const { return VisitsPerSweep_; }
  /// Empty unless the run cannot start (the same on every piece).
  const std::string& Error() const { return Error_; }
  /// This piece's time in the exchanges so far.
  double ExchangeSeconds() const { return Exchange_.Seconds(); }
  /// Values this piece sent so far.
  long long ExchangeValues() const { return Exchange_.ValuesSent(); }
  /// Colours of a sweep over the stages.
  int Colours() const
  {
    std::size_t colours = 0;
    for (const StageSchedule& stage : Stages_)
    {
      colours += stage.Colours.size();
    }
    return static_cast<int>(colours);
  }

  /// Algorithm 1's loop body: the curve, surface and interior stages; every node when `full`,
  /// else only the active ones (SmootherOptions::ActiveSetFraction). False when aborted.
  bool Sweep(int sweep, bool full, SweepTally& tally, ProgressMeter& meter);

  /// The rescue of a stalled untangling (hcsTangleRescue.h) around the cells the last
  /// Evaluate() did not prove valid, with `rings` rings of free nodes. The nodes moved.
  long long Rescue(int rings);
  /// The positions and parameters of every node (to keep the best state seen).
  struct Snapshot
  {
    std::vector<double> Points;
    std::vector<double> Parameters;
  };
  Snapshot Save() const { return { Mesh_.Points, Mesh_.NodeParameters }; }
  void Restore(const Snapshot& snapshot);

private:
  void ScheduleStages(const StageNodes& nodes, const std::vector<ColouringRank>& ranks);
  void CloneGeometryPerThread(bool needGeometry);
  bool SmoothStage(int index,
    const StageSchedule& stage,
    int sweep,
    SweepTally& tally,
    ProgressMeter& meter);
  void SmoothColour(Stage stage, const std::vector<long long>& colour, bool parallel);
  void RefreshCopies(int stage, int colour);
  void FollowNode(long long n);
  void NodeMoved(long long n);
  void FollowAllCells();
  void FollowCell(long long c);
  double VisitNode(long long n,
    Stage stage,
    const GeometryModel* geometry,
    int& rejected,
    bool& settled);
  double MoveNode(long long n, Stage stage, const NodeSolveResult& solved);
  NodeSolveResult SolveNode(long long n,
    Stage stage,
    const GeometryModel* geometry,
    const StepGuard* guard) const;
  bool IsActive(long long n) const;
  bool IsSettled(long long n) const;
  bool Settles(const NodeSolveResult& solved) const;
  std::vector<std::int64_t> DriftLimits() const;
  void MarkNeighbourhood(long long n);
  /// visit(m) for every node m of every cell of node n (n itself included, once per cell).
  template<class Visit>
  void ForEachNodeOfCellsOf(long long n, Visit&& visit) const
  {
    const auto i = static_cast<std::size_t>(n);
    for (long long k = Topology_.NodeCellOffsets[i]; k < Topology_.NodeCellOffsets[i + 1]; ++k)
    {
      const auto cell = static_cast<std::size_t>(Topology_.NodeCells[static_cast<std::size_t>(k)]);
      for (long long a = Mesh_.CellOffsets[cell]; a < Mesh_.CellOffsets[cell + 1]; ++a)
      {
        visit(static_cast<std::size_t>(Mesh_.CellConnectivity[static_cast<std::size_t>(a)]));
      }
    }
  }
  void NoteVisit(long long n, double displacement, bool settled);
  /// From the next colour on, every node's local problem is a new one (new deltas or rules).
  void ForgetSettled() { ObjectiveSince_ = Step_ + 1; }
  void WriteNode(long long n, Stage stage, const NodeSolveResult& solved);

  SmoothingMesh& Mesh_;
  const GeometryModel* Geometry_;
  /// The other pieces of a distributed mesh (identity in a serial run).
  const PieceCollectives& Collectives_;
  PieceExchange Exchange_;
  const bool Planar_;
  const SmoothingTopology Topology_;
  PlanarFrame Frame_;
  std::vector<double> PlaneCoordinates_; ///< in-plane coordinates of a planar mesh's nodes
  LocalObjective Objective_;
  ThreadArena Arena_;
  NewtonOptions Newton_;
  const EntityRanges Ranges_;
  /// Planar-mesh interior nodes move on their face when the geometry knows it.
  const int FaceCount_;
  CurveBrackets Brackets_;
  std::vector<unsigned char> RescueMovable_; ///< surface and interior stage nodes
  SurfaceOrder Order_; ///< boundary facets of the surface nodes (validity guarantee on)
  StageSchedule Stages_[3];
  long long VisitsPerSweep_ = 0;
  const SmootherOptions Options_;
  CellStates Cells_; ///< proved validity and quality of every cell
  /// The terms of every cell of the last evaluation; with the active set only (a full sweep
  /// moves nearly every node, hence changes nearly every cell).
  std::optional<MeshStateCache> StateCache_;
  double LastRelativeDelta_ = std::numeric_limits<double>::quiet_NaN();
  long long LastInverted_ = 0;     ///< of the state the last ChooseDelta read
  std::vector<double> CellDeltas_; ///< automatic delta: per cell, fixed within a sweep
  std::vector<const ReferenceElement*> CellRules_; ///< objective rule per cell, fixed per sweep
  std::vector<double> PenaltyScales_; ///< untangling penalty per cell (0: none), fixed per sweep
  UntanglingStall Stall_;             ///< when the Lagrange cells get their penalty
  std::vector<std::unique_ptr<ReferenceElement>> Witnesses_; ///< rules with a fold's witness
  GuardRules Rules_;
  std::vector<double> Displacements_; ///< per node of the colour being visited
  std::vector<int> Rejections_;       ///< per node of the colour: guard refusals
  std::vector<std::unique_ptr<GeometryModel>> Clones_;
  std::vector<const GeometryModel*> Geometries_; ///< per thread; [0] = Geometry_
  bool GeometryPerThread_ = false;
  /// The active set: LastMoved_[n] is the last sweep in which n or a node sharing a cell with
  /// it moved by more than ActiveThreshold_. Written concurrently by the visits of a colour, but
  /// only ever with the current sweep's number and never for a node of that colour but the
  /// visited one (nodes of a colour share no cell), so the result does not depend on the threads.
  std::vector<std::atomic<int>> LastMoved_;
  const double ActiveThreshold_;
  /// With the active set, the nodes a full sweep need not visit (IsSettled). Colours are numbered
  /// through the run (Step_); Settled_[n] is the colour of n's last visit if that visit settled
  /// it (it stopped before its last Newton iteration and moved it by less than the tolerance),
  /// else -1; Drift_[n] the relative moves of the other nodes of its cells since then, each
  /// counted once per cell it shares with n, summed in units of 2^-32 (integers: the concurrent
  /// sums of a colour's visits come out the same in any order); DriftLimit_[n] the drift at
  /// which n's neighbours moved SettledDrift times the tolerance on average;
  /// ObjectiveSince_ the first colour of the current objective (deltas, cell rules).
  std::vector<std::atomic<std::int64_t>> Drift_;
  std::vector<std::int64_t> DriftLimit_;
  std::vector<int> Settled_;
  int Step_ = 0;
  int ObjectiveSince_ = 0;
  int Sweep_ = 0;
  bool FullSweep_ = true;
  std::string Error_;
};

// The topology of a piece, with its copies' local sizes (hence the reference measures of the
// cells around them) taken from their owners, who hold all their cells.
SmoothingTopology PieceTopology(const SmoothingMesh& mesh, const PieceCollectives& collectives)
{
  SmoothingTopology topology = SmoothingTopology::Build(mesh);
  if (collectives.Distributed())
  {
    collectives.CopyToGhosts(topology.LocalSize);
    ComputeCellReferenceMeasures(mesh, topology);
  }
  return topology;
}

// Planar meshes: the in-plane coordinates of one frame for the whole mesh.
const double* WorkingCoordinates(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const GeometryModel* geometry,
  const PieceCollectives& collectives,
  PlanarFrame& frame,
  std::vector<double>& plane)
{
  if (mesh.Dimension != 2)
  {
    return mesh.Points.data();
  }
  frame = MakeSmoothingFrame(mesh, topology, geometry, collectives);
  const long long nodes = mesh.NumberOfNodes();
  plane.resize(2 * static_cast<std::size_t>(nodes));
  for (long long n = 0; n < nodes; ++n)
  {
    frame.Project(mesh.Points.data() + 3 * n, plane.data() + 2 * n);
  }
  return plane.data();
}

SmootherRun::SmootherRun(SmoothingMesh& mesh,
  const GeometryModel* geometry,
  const SmootherOptions& options,
  const StageNodes& nodes,
  const PieceCollectives& collectives,
  const std::vector<ColouringRank>& ranks)
  : Mesh_(mesh)
  , Geometry_(geometry)
  , Collectives_(collectives)
  , Exchange_(collectives.Piece())
  , Planar_(mesh.Dimension == 2)
  , Topology_(PieceTopology(mesh, collectives))
  , Objective_(mesh,
      Topology_,
      WorkingCoordinates(mesh, Topology_, geometry, collectives, Frame_, PlaneCoordinates_),
      Planar_ ? &Frame_ : nullptr)
  // More threads than cores would only oversubscribe (and make TBB complain).
  , Arena_(
      options.Threads > 0 ? std::min(options.Threads, DefaultThreadCount()) : DefaultThreadCount())
  , Ranges_(EntityRanges::LookUp(geometry))
  , FaceCount_(geometry != nullptr ? geometry->NumberOfEntities(2) : 0)
  , Options_(options)
  , LastMoved_(static_cast<std::size_t>(mesh.NumberOfNodes()))
  , ActiveThreshold_(options.ActiveSetFraction * options.Tolerance)
{
  for (std::atomic<int>& last : LastMoved_)
  {
    last.store(0, std::memory_order_relaxed);
  }
  if (options.ActiveSetFraction > 0.0)
  {
    StateCache_.emplace(mesh.NumberOfCells());
    Drift_ = std::vector<std::atomic<std::int64_t>>(static_cast<std::size_t>(mesh.NumberOfNodes()));
    for (std::atomic<std::int64_t>& drift : Drift_)
    {
      drift.store(0, std::memory_order_relaxed);
    }
    Settled_.assign(static_cast<std::size_t>(mesh.NumberOfNodes()), -1);
    DriftLimit_ = DriftLimits();
  }
  Objective_.SetExponent(options.DistortionExponent);
  Newton_.MaximumIterations = options.NewtonIterationsPerVisit;
  Newton_.StepTolerance = 1e-2 * options.Tolerance;
  // Curve nodes move between their neighbours along the curve (see hcsCurveBracket.h).
  if (!nodes.Curve.empty())
  {
    Brackets_ = CurveBrackets::Build(Mesh_, Topology_, *Geometry_, nodes.Curve);
  }
  // Surface nodes keep their boundary facets in order (see hcsSurfaceOrder.h); collective.
  if (Geometry_ != nullptr && options.GuaranteeValidity && options.KeepSurfaceOrder)
  {
    Order_ = SurfaceOrder::Build(Mesh_, Topology_, *Geometry_, nodes.Surface, Collectives_);
  }
  RescueMovable_.assign(static_cast<std::size_t>(mesh.NumberOfNodes()), 0);
  for (const std::vector<long long>* list : { &nodes.Curve, &nodes.Surface, &nodes.Interior })
  {
    for (const long long n : *list)
    {
      RescueMovable_[static_cast<std::size_t>(n)] = 1;
    }
  }
  ScheduleStages(nodes, ranks);
  CloneGeometryPerThread(nodes.NeedGeometry() || Planar_);
  if (Objective_.JacobianCache() != nullptr || Objective_.CertificateCache() != nullptr)
  {
    FollowAllCells();
  }
}

// The colours of every stage, the same on every piece of a distributed mesh
// (hcsGlobalColouring.h), and the exchange of the copies after each colour.
void SmootherRun::ScheduleStages(const StageNodes& nodes, const std::vector<ColouringRank>& ranks)
{
  const std::vector<long long>* lists[3] = { &nodes.Curve, &nodes.Surface, &nodes.Interior };
  const Stage kinds[3] = { Stage::Curve, Stage::Surface, Planar_ ? Stage::Plane : Stage::Volume };
  // Node parameters a visit writes, hence what the exchange carries besides xyz.
  const int parameters[3] = { 1, 2, Planar_ ? 2 : 0 };
  std::vector<int> nodeColour;
  VisitsPerSweep_ = 0;
  for (int s = 0; s < 3; ++s)
  {
    nodeColour.assign(static_cast<std::size_t>(Mesh_.NumberOfNodes()), -1);
    StageColouring colouring =
      ColourStage(Mesh_, Topology_, *lists[s], Collectives_, nodeColour, &ranks);
    if (colouring.Rounds < 0)
    {
      Error_ = "the pieces of the distributed mesh disagree on the global node ids (the "
               "colouring of their interface nodes cannot complete)";
    }
    Exchange_.Plan(s, static_cast<int>(colouring.Colours.size()), nodeColour, parameters[s]);
    for (const long long size : colouring.GlobalSizes)
    {
      VisitsPerSweep_ += size;
    }
    Stages_[s] = { kinds[s], std::move(colouring.Colours), std::move(colouring.GlobalSizes) };
  }
  std::size_t largest = 0;
  for (const StageSchedule& stage : Stages_)
  {
    for (const std::vector<long long>& colour : stage.Colours)
    {
      largest = std::max(largest, colour.size());
    }
  }
  Displacements_.resize(largest);
  Rejections_.resize(largest);
}

// Stages that evaluate the CAD model run in parallel only with one model per thread
// (GeometryModel::CloneForThread); without clones they run on the calling thread.
void SmootherRun::CloneGeometryPerThread(bool needGeometry)
{
  Geometries_.assign(1, Geometry_);
  for (int t = 1; needGeometry && Geometry_ != nullptr && t < Arena_.Threads(); ++t)
  {
    Clones_.push_back(Geometry_->CloneForThread());
    if (!Clones_.back())
    {
      Clones_.clear();
      Geometries_.resize(1);
      break;
    }
    Geometries_.push_back(Clones_.back().get());
  }
  GeometryPerThread_ = static_cast<int>(Geometries_.size()) == Arena_.Threads();
}

bool SmootherRun::Sweep(int sweep, bool full, SweepTally& tally, ProgressMeter& meter)
{
  Sweep_ = sweep;
  FullSweep_ = full;
  for (int k = 0; k < 3; ++k)
  {
    if (k == 1 && Geometry_ != nullptr)
    {
      Order_.UpdateBoundaryCorners(Mesh_.Points.data(), *Geometry_); // the curve nodes moved
    }
    const auto start = Clock::now();
    const bool go = SmoothStage(k, Stages_[k], sweep, tally, meter);
    tally.StageSeconds[k] += SecondsSince(start);
    if (!go)
    {
      return false;
    }
  }
  return true;
}

// One stage, colour by colour; the nodes of a colour share no cell, so they are visited in
// parallel. Returns false when the caller asked to stop (after the current colour).
bool SmootherRun::SmoothStage(int index,
  const StageSchedule& stage,
  int sweep,
  SweepTally& tally,
  ProgressMeter& meter)
{
  // Volume nodes never touch the CAD model; the others may (plane nodes on their face).
  const bool parallel = stage.Kind == Stage::Volume || GeometryPerThread_ || Geometry_ == nullptr;
  for (std::size_t c = 0; c < stage.Colours.size(); ++c)
  {
    const std::vector<long long>& colour = stage.Colours[c];
    ++Step_;
    SmoothColour(stage.Kind, colour, parallel);
    RefreshCopies(index, static_cast<int>(c));
    for (std::size_t v = 0; v < colour.size(); ++v)
    {
      if (Displacements_[v] == Skipped)
      {
        continue;
      }
      ++tally.Visits;
      tally.Rejected += Rejections_[v];
      if (Displacements_[v] >= 0.0)
      {
        ++tally.Moved;
        tally.MaximumDisplacement = std::max(tally.MaximumDisplacement, Displacements_[v]);
      }
    }
    tally.ScheduledVisits += stage.GlobalSizes[c];
    if (!meter.AfterColour(sweep, stage.GlobalSizes[c], tally.ScheduledVisits))
    {
      return false;
    }
  }
  return true;
}

// Distributed runs: the copies of the nodes the colour moved on other pieces take their new
// values (a no-op in a serial run), and so does what derives from them: their in-plane
// coordinates, the step guard's states of the cells around them, stored as the owner's guard
// stored them when it moved the node (the same evaluation at the same coordinates), and the
// active-set marks around them, where the owner's visit marked its own piece (the displacement
// is worked out here as MoveNode worked it out there, from the same values).
void SmootherRun::RefreshCopies(int stage, int colour)
{
  const std::vector<long long>& updated = Exchange_.AfterColour(stage, colour, Mesh_);
  const std::vector<double>& before = Exchange_.PreviousPoints();
  for (std::size_t k = 0; k < updated.size(); ++k)
  {
    const long long n = updated[k];
    const double* point = Mesh_.Points.data() + 3 * n;
    if (Planar_)
    {
      Frame_.Project(point, PlaneCoordinates_.data() + 2 * n);
    }
    if (Options_.GuaranteeValidity)
    {
      StepGuard(Objective_, Topology_, Cells_, Rules_, n).Commit(point);
    }
    NodeMoved(n);
    const double dx = point[0] - before[3 * k];
    const double dy = point[1] - before[3 * k + 1];
    const double dz = point[2] - before[3 * k + 2];
    const double displacement =
      std::sqrt(dx * dx + dy * dy + dz * dz) / Topology_.LocalSize[static_cast<std::size_t>(n)];
    NoteVisit(n, displacement, false);
  }
}

// The stored Jacobians of the Lagrange cells around node n (hcsCellJacobianCache.h,
// hcsCellCertificateCache.h) take its move at once. Left to the next use of each cell, the
// updates were grouped by when a cell was used, and a piece uses a cell whose other nodes move
// on other pieces less often than the serial run: the same result to rounding, not bit for bit.
// A colour holds one node of a cell at most, so its visits write disjoint cells.
void SmootherRun::FollowNode(long long n)
{
  if (Objective_.JacobianCache() == nullptr && Objective_.CertificateCache() == nullptr)
  {
    return; // a linear mesh: nothing stored (every visit passes here)
  }
  const auto i = static_cast<std::size_t>(n);
  for (long long k = Topology_.NodeCellOffsets[i]; k < Topology_.NodeCellOffsets[i + 1]; ++k)
  {
    FollowCell(Topology_.NodeCells[static_cast<std::size_t>(k)]);
  }
}

// Node n moved (or its copy took its owner's move): what is kept per cell around it follows.
void SmootherRun::NodeMoved(long long n)
{
  FollowNode(n);
  if (StateCache_)
  {
    StateCache_->MarkCellsOf(Topology_, n);
  }
}

// Every stored cell computed from the starting coordinates, before any node moves (a cell's
// first use would otherwise compute it at whatever coordinates it then has).
void SmootherRun::FollowAllCells()
{
  for (long long c = 0; c < Mesh_.NumberOfCells(); ++c)
  {
    FollowCell(c);
  }
}

// Brings the stored Jacobians of cell c, if it has any, to the working coordinates.
void SmootherRun::FollowCell(long long c)
{
  const CellJacobianCache* jacobians = Objective_.JacobianCache();
  const CellCertificateCache* certificates = Objective_.CertificateCache();
  if (jacobians != nullptr && jacobians->Covers(c))
  {
    jacobians->Follow(c, Objective_.Coordinates());
  }
  if (certificates != nullptr && certificates->Covers(c))
  {
    certificates->Follow(c, Objective_.Coordinates());
  }
}

// Visits the nodes of one colour, writing their displacements into Displacements_.
void SmootherRun::SmoothColour(Stage stage, const std::vector<long long>& colour, bool parallel)
{
  auto body = [&](std::ptrdiff_t begin, std::ptrdiff_t end, int thread)
  {
    // Per-thread clones exist only when the geometry stages run in parallel; the other stages
    // (volume nodes) never touch the model.
    const GeometryModel* geometry = static_cast<std::size_t>(thread) < Geometries_.size()
                                      ? Geometries_[static_cast<std::size_t>(thread)]
                                      : Geometry_;
    for (std::ptrdiff_t v = begin; v < end; ++v)
    {
      const auto i = static_cast<std::size_t>(v);
      const long long n = colour[i];
      if (!IsActive(n))
      {
        Displacements_[i] = Skipped;
        Rejections_[i] = 0;
        continue;
      }
      bool settled = false;
      Displacements_[i] = VisitNode(n, stage, geometry, Rejections_[i], settled);
      NoteVisit(n, Displacements_[i], settled);
    }
  };
  const auto size = static_cast<std::ptrdiff_t>(colour.size());
  if (parallel)
  {
    Arena_.ParallelFor(size, 4, body);
  }
  else
  {
    body(0, size, 0);
  }
}

// Whether node n is visited in the current sweep. Without the active set, always. With it, in a
// sweep that may end the run unless it is settled (IsSettled), in the others if its
// neighbourhood moved by more than the active threshold since the previous sweep began.
bool SmootherRun::IsActive(long long n) const
{
  if (!(Options_.ActiveSetFraction > 0.0))
  {
    return true;
  }
  if (FullSweep_)
  {
    return !IsSettled(n);
  }
  return LastMoved_[static_cast<std::size_t>(n)].load(std::memory_order_relaxed) >= Sweep_ - 1;
}

// Node n's last visit settled it on the current objective, and the other nodes of its cells
// moved since by less than SettledDrift times the tolerance on average (each weighted by the
// cells it shares with n, its moves summed): a visit now would move it by less than the
// tolerance. Why: the visit it settled in left it within the step tolerance (1 % of the
// tolerance) of its local minimum, and that minimum follows the nodes around it as a balance
// of their positions (moving them all by d moves it by d: the distortion does not see
// translations), so by about the weighted mean of their moves.
bool SmootherRun::IsSettled(long long n) const
{
  const auto i = static_cast<std::size_t>(n);
  return Settled_[i] >= ObjectiveSince_ &&
         Drift_[i].load(std::memory_order_relaxed) <= DriftLimit_[i];
}

// Per node, SettledDrift times the tolerance in drift units, times the weight of its
// neighbourhood: the other nodes of its cells, counted once per cell.
std::vector<std::int64_t> SmootherRun::DriftLimits() const
{
  std::vector<std::int64_t> limits(static_cast<std::size_t>(Mesh_.NumberOfNodes()));
  for (std::size_t i = 0; i < limits.size(); ++i)
  {
    long long others = 0;
    for (long long k = Topology_.NodeCellOffsets[i]; k < Topology_.NodeCellOffsets[i + 1]; ++k)
    {
      const auto cell = static_cast<std::size_t>(Topology_.NodeCells[static_cast<std::size_t>(k)]);
      others += Mesh_.CellOffsets[cell + 1] - Mesh_.CellOffsets[cell] - 1;
    }
    limits[i] = static_cast<std::int64_t>(
      SettledDrift * Options_.Tolerance * DriftUnit * static_cast<double>(others));
  }
  return limits;
}

// After node n moved by `displacement` (relative; < 0: not moved) in a visit, or its copy took
// its owner's move (`settled` false: a copy is never visited here), the active-set marks.
void SmootherRun::NoteVisit(long long n, double displacement, bool settled)
{
  if (!(Options_.ActiveSetFraction > 0.0))
  {
    return; // every sweep visits every node: nothing reads the marks (shared writes, 1 %)
  }
  const auto i = static_cast<std::size_t>(n);
  if (displacement > ActiveThreshold_)
  {
    MarkNeighbourhood(n);
  }
  if (displacement > 0.0)
  {
    // Once per cell: the weight of n in the balance of each node of its cells.
    const auto units = static_cast<std::int64_t>(std::min(displacement, 1e6) * DriftUnit);
    ForEachNodeOfCellsOf(
      n, [&](std::size_t other) { Drift_[other].fetch_add(units, std::memory_order_relaxed); });
  }
  Drift_[i].store(0, std::memory_order_relaxed); // its own move is the visit's result
  Settled_[i] = settled && displacement < Options_.Tolerance ? Step_ : -1;
}

// Node n moved by more than the active threshold: every node sharing a cell with it (and n)
// has a new local objective.
void SmootherRun::MarkNeighbourhood(long long n)
{
  ForEachNodeOfCellsOf(
    n, [&](std::size_t other) { LastMoved_[other].store(Sweep_, std::memory_order_relaxed); });
}

// One node visit (Algorithm 1's smoothNode): solves, writes the node and its parameters, and
// returns its displacement relative to its local size, or -1 when it did not move. Touches
// nothing but node n, so visits of nodes that share no cell can run concurrently.
double SmootherRun::VisitNode(long long n,
  Stage stage,
  const GeometryModel* geometry,
  int& rejected,
  bool& settled)
{
  const auto i = static_cast<std::size_t>(n);
  if (stage == Stage::Plane && Mesh_.NodeTag[i] >= 1 && Mesh_.NodeTag[i] <= FaceCount_ &&
      Mesh_.NodeDimension[i] == 2)
  {
    stage = Stage::Surface; // a planar mesh's interior node moves on its face
  }
  rejected = 0;
  if (!Options_.GuaranteeValidity)
  {
    const NodeSolveResult solved = SolveNode(n, stage, geometry, nullptr);
    settled = Settles(solved);
    if (!solved.Moved)
    {
      return -1.0;
    }
    const double displacement = MoveNode(n, stage, solved);
    NodeMoved(n);
    return displacement;
  }
  StepGuard guard(Objective_, Topology_, Cells_, Rules_, n);
  std::optional<SurfaceOrderCheck> order;
  if (stage == Stage::Surface && Order_.HasFacets(n))
  {
    const double* uv = Mesh_.NodeParameters.data() + 2 * n;
    double du[3];
    double dv[3];
    geometry->SurfaceD2(Mesh_.NodeTag[i], uv[0], uv[1], nullptr, du, dv, nullptr, nullptr, nullptr);
    const auto tag = static_cast<std::size_t>(Mesh_.NodeTag[i]);
    order.emplace(Order_,
      Mesh_.NodeParameters.data(),
      n,
      Mesh_.NodeTag[i],
      Ranges_.U[tag],
      Ranges_.V[tag],
      du,
      dv);
    guard.RequireOrder(&*order);
  }
  const NodeSolveResult solved = SolveNode(n, stage, geometry, &guard);
  settled = Settles(solved);
  rejected = guard.Rejections();
  if (!solved.Moved)
  {
    return -1.0;
  }
  guard.Commit(solved.Position);
  const double displacement = MoveNode(n, stage, solved);
  NodeMoved(n);
  return displacement;
}

// The visit stopped before its last Newton iteration: its last step was below the step tolerance,
// or it found no decrease. A visit of the same problem from where it ended would move the node
// by about that tolerance at most (by nothing in the second case).
bool SmootherRun::Settles(const NodeSolveResult& solved) const
{
  return !solved.Moved || solved.Statistics.Iterations < Newton_.MaximumIterations;
}

// Writes a solved node and returns its displacement relative to its local size.
double SmootherRun::MoveNode(long long n, Stage stage, const NodeSolveResult& solved)
{
  const auto i = static_cast<std::size_t>(n);
  const double* point = Mesh_.Points.data() + 3 * n;
  const double dx = solved.Position[0] - point[0];
  const double dy = solved.Position[1] - point[1];
  const double dz = solved.Position[2] - point[2];
  const double displacement = std::sqrt(dx * dx + dy * dy + dz * dz) / Topology_.LocalSize[i];
  WriteNode(n, stage, solved);
  return displacement;
}

NodeSolveResult SmootherRun::SolveNode(long long n,
  Stage stage,
  const GeometryModel* geometry,
  const StepGuard* guard) const
{
  const auto i = static_cast<std::size_t>(n);
  const double* point = Mesh_.Points.data() + 3 * n;
  const double* parameters = Mesh_.NodeParameters.data() + 2 * n;
  const auto tag = static_cast<std::size_t>(Mesh_.NodeTag[i]);
  const double size = Topology_.LocalSize[i];
  switch (stage)
  {
    case Stage::Curve:
    {
      const ParameterRange range =
        Brackets_.Bracket(n, parameters[0], Mesh_.NodeParameters.data(), Ranges_.Curve[tag]);
      return SolveCurveNode(Objective_,
        *geometry,
        Mesh_.NodeTag[i],
        range,
        n,
        point,
        parameters[0],
        size,
        Newton_,
        guard);
    }
    case Stage::Surface:
      return SolveSurfaceNode(Objective_,
        *geometry,
        Mesh_.NodeTag[i],
        Ranges_.U[tag],
        Ranges_.V[tag],
        n,
        point,
        parameters[0],
        parameters[1],
        size,
        Newton_,
        guard);
    case Stage::Volume:
      return SolveVolumeNode(Objective_, n, point, size, Newton_, guard);
    case Stage::Plane:
      break;
  }
  return SolvePlaneNode(Objective_, Frame_, n, point, size, Newton_, guard);
}

// The user's delta for every cell, or the scale-free automatic one: each cell measured against
// its own reference measure, fixed for the sweep (theory-smoother.md section 4).
double SmootherRun::ChooseDelta(const MeshState& state)
{
  // The rules of the cells not proved valid change from sweep to sweep (ChooseCellRules), and
  // so do those of a cell that was not proved valid before: the global count, the same on every
  // piece of a distributed mesh.
  if (state.Inverted > 0 || LastInverted_ > 0)
  {
    ForgetSettled();
  }
  LastInverted_ = state.Inverted;
  if (Options_.Delta >= 0.0)
  {
    Objective_.SetDelta(Options_.Delta);
    return Options_.Delta;
  }
  const double relative =
    AutomaticRelativeDelta(state.MinimumRelativeDeterminant, state.Inverted > 0);
  if (StateCache_ && !(relative == LastRelativeDelta_))
  {
    StateCache_->Invalidate(); // every cell's objective has a new delta
    ForgetSettled();
  }
  LastRelativeDelta_ = relative;
  CellDeltas_.resize(Topology_.CellReferenceMeasure.size());
  for (std::size_t c = 0; c < CellDeltas_.size(); ++c)
  {
    CellDeltas_[c] = relative * Topology_.CellReferenceMeasure[c];
  }
  Objective_.SetCellDeltas(CellDeltas_.data());
  return relative;
}

// A cell the certificate does not prove valid may be positive at every point of its default
// rule: its objective then samples the certificate's points too, and the point where its
// determinant is smallest when those are all positive, so that it sees the fold the step guard
// sees. Fixed within a sweep, like the deltas (the sweep's objective is one function).
void SmootherRun::ChooseCellRules()
{
  CellRules_.resize(Cells_.Valid.size());
  PenaltyScales_.assign(Cells_.Valid.size(), 0.0);
  Witnesses_.clear();
  std::vector<double> X(static_cast<std::size_t>(3 * MaximumElementNodeCount));
  for (std::size_t c = 0; c < CellRules_.size(); ++c)
  {
    const ReferenceElement* standard = Topology_.CellReference[c];
    if (Cells_.Valid[c] != 0)
    {
      CellRules_[c] = standard;
      continue;
    }
    CellRules_[c] = &CertificateReference(standard->Type(), standard->Order());
    if (Stall_.Penalise())
    {
      // The untangling penalty on the det J coefficients (hcsDeterminantPenalty.h); 0 for
      // linear cells.
      PenaltyScales_[c] = DeterminantPenaltyScale(*standard, Topology_.CellReferenceMeasure[c]);
    }
    double xi[3];
    if (Mesh_.Dimension == 3 && standard->Order() == 1)
    {
      Objective_.GatherCell(static_cast<long long>(c), -1, nullptr, X.data());
      if (FindFoldWitness(*CellRules_[c], X.data(), xi) < std::numeric_limits<double>::infinity())
      {
        Witnesses_.push_back(WitnessReference(standard->Type(), xi));
        CellRules_[c] = Witnesses_.back().get();
      }
    }
    else if (standard->Order() > 1 && standard->Order() <= MaximumLagrangeWitnessOrder)
    {
      // Lagrange cells blind to their fold: the point where det J is smallest
      // (hcsLagrangeFoldWitness.h).
      Objective_.GatherCell(static_cast<long long>(c), -1, nullptr, X.data());
      if (FindLagrangeFoldWitness(*standard, X.data(), xi) <
          std::numeric_limits<double>::infinity())
      {
        Witnesses_.push_back(LagrangeWitnessReference(standard->Type(), standard->Order(), xi));
        CellRules_[c] = Witnesses_.back().get();
      }
    }
  }
  Objective_.SetCellRules(CellRules_.data());
  const bool penalties =
    std::any_of(PenaltyScales_.begin(), PenaltyScales_.end(), [](double s) { return s > 0.0; });
  Objective_.SetCellPenaltyScales(penalties ? PenaltyScales_.data() : nullptr);
}

void SmootherRun::WriteNode(long long n, Stage stage, const NodeSolveResult& solved)
{
  double* point = Mesh_.Points.data() + 3 * n;
  double* parameters = Mesh_.NodeParameters.data() + 2 * n;
  std::copy(solved.Position, solved.Position + 3, point);
  if (stage == Stage::Curve)
  {
    // A bracket of a periodic edge is unwrapped around t: store the wrapped parameter.
    const auto tag = static_cast<std::size_t>(Mesh_.NodeTag[static_cast<std::size_t>(n)]);
    parameters[0] = WrapParameter(Ranges_.Curve[tag], solved.Parameters[0]);
  }
  else if (stage == Stage::Surface)
  {
    parameters[0] = solved.Parameters[0];
    parameters[1] = solved.Parameters[1];
  }
  if (Planar_)
  {
    Frame_.Project(point, PlaneCoordinates_.data() + 2 * n);
  }
}

long long SmootherRun::Rescue(int rings)
{
  TangleRescueOptions options;
  options.Rings = rings;
  const TangleRescueReport report =
    RescueTangle(Mesh_, Topology_, Geometry_, Cells_.Valid, RescueMovable_, options);
  if (Planar_)
  {
    for (long long n = 0; n < Mesh_.NumberOfNodes(); ++n)
    {
      Frame_.Project(Mesh_.Points.data() + 3 * n, PlaneCoordinates_.data() + 2 * n);
    }
  }
  if (Objective_.JacobianCache() != nullptr || Objective_.CertificateCache() != nullptr)
  {
    FollowAllCells();
  }
  if (StateCache_)
  {
    StateCache_->Invalidate();
    ForgetSettled();
  }
  return report.MovedCurve + report.MovedSurface + report.MovedInterior;
}

void SmootherRun::Restore(const Snapshot& snapshot)
{
  // Copied into the same buffers: the objective reads the points where they are.
  std::copy(snapshot.Points.begin(), snapshot.Points.end(), Mesh_.Points.begin());
  std::copy(snapshot.Parameters.begin(), snapshot.Parameters.end(), Mesh_.NodeParameters.begin());
  if (Planar_)
  {
    for (long long n = 0; n < Mesh_.NumberOfNodes(); ++n)
    {
      Frame_.Project(Mesh_.Points.data() + 3 * n, PlaneCoordinates_.data() + 2 * n);
    }
  }
  if (Objective_.JacobianCache() != nullptr || Objective_.CertificateCache() != nullptr)
  {
    FollowAllCells();
  }
  if (StateCache_)
  {
    StateCache_->Invalidate();
    ForgetSettled();
  }
}

SweepRecord MakeRecord(int sweep, const MeshState& state, double delta, double seconds)
{
  SweepRecord entry;
  entry.Sweep = sweep;
  entry.Objective = state.Objective;
  entry.Delta = delta;
  entry.MinimumQuality = state.MinimumQuality;
  entry.MeanQuality = state.MeanQuality;
  entry.InvertedCount = state.Inverted;
  entry.Seconds = seconds;
  return entry;
}

// A sweep's figures over all pieces (identity in a serial run).
void MergeTally(const PieceCollectives& collectives, SweepTally& tally)
{
  tally.MaximumDisplacement = collectives.Maximum(tally.MaximumDisplacement);
  std::int64_t counts[3] = { tally.Visits, tally.Moved, tally.Rejected };
  collectives.SumIntegers(counts, 3);
  tally.Visits = counts[0];
  tally.Moved = counts[1];
  tally.Rejected = counts[2];
}

// The boxes of the Hilbert curves: those of the whole mesh, over all pieces.
MeshReordering::Boxes GlobalBoxes(const SmoothingMesh& mesh, const PieceCollectives& collectives)
{
  MeshReordering::Boxes boxes = MeshReordering::BoundingBoxes(mesh);
  double lower[6];
  double upper[6];
  for (int i = 0; i < 3; ++i)
  {
    lower[i] = boxes.NodeLower[i];
    lower[3 + i] = boxes.CellLower[i];
    upper[i] = -boxes.NodeUpper[i];
    upper[3 + i] = -boxes.CellUpper[i];
  }
  collectives.Minimum(lower, 6);
  collectives.Minimum(upper, 6);
  for (int i = 0; i < 3; ++i)
  {
    boxes.NodeLower[i] = lower[i];
    boxes.CellLower[i] = lower[3 + i];
    boxes.NodeUpper[i] = -upper[i];
    boxes.CellUpper[i] = -upper[3 + i];
  }
  return boxes;
}

// The colouring order (hcsGlobalColouring.h): the Hilbert keys of the nodes through the whole
// mesh's node box, the order of the renumbering, with its ties broken by the ids from before it.
std::vector<ColouringRank> ColouringRanks(const SmoothingMesh& mesh,
  const MeshReordering::Boxes& boxes,
  const std::vector<long long>& ids)
{
  std::vector<ColouringRank> ranks(static_cast<std::size_t>(mesh.NumberOfNodes()));
  for (std::size_t n = 0; n < ranks.size(); ++n)
  {
    ranks[n].Key = HilbertKey(mesh.Points.data() + 3 * n, boxes.NodeLower, boxes.NodeUpper);
    ranks[n].Id = ids[n];
  }
  return ranks;
}

// Every reason the run is not a success: inverted cells left, not converged. Empty on success.
std::string StatusMessage(const SmootherResult& result, const SmootherOptions& options)
{
  std::ostringstream message;
  if (!result.Untangled)
  {
    message << result.FinalInverted << " cell(s) still inverted (the input had "
            << result.InitialInverted << ")";
    if (options.Delta == 0.0)
    {
      message << "; with delta 0 the objective is infinite on inverted cells, which therefore "
                 "cannot be untangled: use the automatic delta";
    }
  }
  if (!result.Converged && !result.Aborted)
  {
    message << (result.Untangled ? "" : "; ") << "not converged after " << options.MaximumSweeps
            << " sweeps (last maximum relative displacement "
            << (result.History.size() > 1 ? result.History.back().MaximumDisplacement : 0.0)
            << ", tolerance " << options.Tolerance << ")";
  }
  return message.str();
}

// Every check of the input, agreed on by all pieces before the first collective step: the mesh,
// the options, the piece, the boundary classification, then the nodes' entities in the model.
std::string CheckInputs(const SmoothingMesh& mesh,
  const GeometryModel* geometry,
  const SmootherOptions& options,
  const MeshPiece* piece)
{
  const PieceCollectives collectives(piece);
  std::string message = ValidateSmoothingMesh(mesh);
  if (message.empty())
  {
    message = CheckOptions(options);
  }
  if (message.empty() && piece)
  {
    message = piece->Validate(mesh);
  }
  if (message.empty())
  {
    message = CheckBoundaryClassification(mesh, piece);
  }
  if (!collectives.AllTrue(message.empty(), message))
  {
    return message;
  }
  message = CheckGeometry(mesh, geometry, CollectStageNodes(mesh, options, piece));
  collectives.AllTrue(message.empty(), message);
  return message;
}

// Sweeps without a fall of the inverted count after which a run stopped by MaximumSweeps counts
// as stalled (SweepLoop::Stalled).
constexpr std::size_t StallSweeps = 10;

// The loop of Algorithm 1 over a SmootherRun: sweep 0 records the input, every sweep records its
// figures and chooses the next sweep's delta and rules, and the loop ends at convergence (line
// 20), after MaximumSweeps, or when the caller aborts.
class SweepLoop
{
public:
  SweepLoop(SmootherRun& run,
    const SmootherOptions& options,
    const PieceCollectives& collectives,
    Clock::time_point start)
    : Run_(run)
    , Options_(options)
    , Collectives_(collectives)
    , Start_(start)
  {
  }

  SmootherResult Iterate(const std::function<bool(double)>& progress)
  {
    const long long inputInverted = RecordInput();
    ProgressMeter meter(
      progress, Options_.MaximumSweeps, Options_.Tolerance, Run_.VisitsPerSweep(), Collectives_);
    if (!meter.Start())
    {
      return Abort("aborted before the first sweep", inputInverted);
    }
    int aborted = 0;
    if (!SweepUntilConverged(1, Options_.MaximumSweeps, meter, aborted) ||
        !RescueStall(meter, aborted))
    {
      return Abort("aborted by the caller during sweep " + std::to_string(aborted),
        Run_.Evaluate(false).Inverted);
    }
    meter.Finish();
    return Finish(Result_.History.back().InvertedCount);
  }

private:
  // Sweeps first..last, until converged (Result_.Converged). False when the caller aborts, with
  // the sweep's number in `aborted`.
  bool SweepUntilConverged(int first, int last, ProgressMeter& meter, int& aborted)
  {
    bool full = true; // the first sweep visits every node
    for (int sweep = first; sweep <= last; ++sweep)
    {
      SweepTally tally;
      if (!SweepAndRecord(sweep, full, tally, meter))
      {
        aborted = sweep;
        return false;
      }
      if (IsConverged(tally.MaximumDisplacement, full))
      {
        Result_.Converged = true;
        break;
      }
      meter.AfterSweep(sweep, tally.MaximumDisplacement);
    }
    return true;
  }

  // The state a rescue round is judged by: fewer inverted cells, then a lower objective.
  struct Best
  {
    SmootherRun::Snapshot State;
    SweepRecord Record;
    bool Converged = false;
    bool Beaten(const SweepRecord& other) const
    {
      return other.InvertedCount < Record.InvertedCount ||
             (other.InvertedCount == Record.InvertedCount && other.Objective < Record.Objective);
    }
  };

  // The rescue of a stalled untangling (hcsTangleRescue.h), only after a stall (Stalled): a run
  // that untangles without it is unchanged bit for bit. Round r frees r
  // rings around the cells left and sweeps again from the best state so far; the best state
  // seen is returned, so a rescue never makes the result worse. Serial runs only: the patch of
  // a distributed mesh would cross its pieces. False when the caller aborts.
  bool RescueStall(ProgressMeter& meter, int& aborted)
  {
    if (!Options_.GuaranteeValidity || !WholeMesh() || !Stalled())
    {
      return true;
    }
    Best best{ Run_.Save(), Result_.History.back(), Result_.Converged };
    for (int round = 1; round <= Options_.RescueRounds && best.Record.InvertedCount > 0; ++round)
    {
      Run_.Evaluate(false); // the cells of the best state
      if (Run_.Rescue(round) == 0)
      {
        continue;
      }
      const MeshState rescued = Run_.Evaluate(true);
      Delta_ = Run_.ChooseDelta(rescued);
      Run_.ChooseCellRules();
      const int next = Result_.History.back().Sweep + 1;
      Result_.History.push_back(MakeRecord(next, rescued, Delta_, Seconds()));
      Result_.Converged = false;
      if (!SweepUntilConverged(next + 1, next + Options_.RescueSweeps, meter, aborted))
      {
        Run_.Restore(best.State); // the rescue may have inverted more cells than it left
        return false;
      }
      if (best.Beaten(Result_.History.back()))
      {
        best = { Run_.Save(), Result_.History.back(), Result_.Converged };
      }
      else
      {
        Run_.Restore(best.State);
      }
    }
    if (best.Record.Sweep != Result_.History.back().Sweep)
    {
      // The last round lost: the best state again, recorded as the last row.
      const MeshState state = Run_.Evaluate(true);
      Result_.History.push_back(
        MakeRecord(Result_.History.back().Sweep + 1, state, best.Record.Delta, Seconds()));
    }
    Result_.Converged = best.Converged;
    return true;
  }

  // The sweeps ended with cells inverted because they stalled: they converged, or the inverted
  // count did not fall over the last StallSweeps sweeps; not when MaximumSweeps cut short a run
  // that was still untangling (a budget the caller chose), nor with MaximumSweeps = 0.
  bool Stalled() const
  {
    const std::vector<SweepRecord>& history = Result_.History;
    const std::size_t last = history.size() - 1;
    if (history.back().InvertedCount == 0 || last == 0)
    {
      return false;
    }
    return Result_.Converged ||
           (last >= StallSweeps &&
             history[last].InvertedCount >= history[last - StallSweeps].InvertedCount);
  }

  // The mesh is not split into pieces (a piece that is the whole mesh counts as whole).
  bool WholeMesh() const
  {
    const MeshPiece* piece = Collectives_.Piece();
    return piece == nullptr || piece->Communicator == nullptr ||
           piece->Communicator->NumberOfPieces() == 1;
  }

  // Sweep 0: the input state and its objective with the delta the first sweep will use; the
  // input's minimum quality becomes the guard's floor (0 when the input has inverted cells).
  long long RecordInput()
  {
    const MeshState input = Run_.Evaluate(false);
    Result_.InitialInverted = input.Inverted;
    Result_.Colours = Run_.Colours();
    Run_.SetQualityFloor(input.MinimumQuality);
    Delta_ = Run_.ChooseDelta(input);
    Run_.ChooseCellRules();
    const MeshState evaluated = Run_.Evaluate(true); // before the clock is read
    Result_.History.push_back(MakeRecord(0, evaluated, Delta_, Seconds()));
    return input.Inverted;
  }

  // Lines 3-19 of Algorithm 1, then the sweep's objective with its own deltas (monotone within
  // the sweep) and the deltas and rules of the next sweep from the new state. False on abort.
  bool SweepAndRecord(int sweep, bool full, SweepTally& tally, ProgressMeter& meter)
  {
    const double exchangeBefore = Run_.ExchangeSeconds();
    const long long valuesBefore = Run_.ExchangeValues();
    if (!Run_.Sweep(sweep, full, tally, meter))
    {
      return false;
    }
    MergeTally(Collectives_, tally);
    const Clock::time_point evaluation = Clock::now();
    const MeshState state = Run_.Evaluate(true);
    SweepRecord record = MakeRecord(sweep, state, Delta_, Seconds());
    record.MaximumDisplacement = tally.MaximumDisplacement;
    record.NodeVisits = tally.Visits;
    record.MovedNodes = tally.Moved;
    record.RejectedSteps = tally.Rejected;
    record.FullSweep = full;
    record.CurveSeconds = tally.StageSeconds[0];
    record.SurfaceSeconds = tally.StageSeconds[1];
    record.VolumeSeconds = tally.StageSeconds[2];
    record.ExchangeSeconds = Collectives_.Distributed()
                               ? Collectives_.Maximum(Run_.ExchangeSeconds() - exchangeBefore)
                               : 0.0;
    record.ExchangeValues = Collectives_.Sum(Run_.ExchangeValues() - valuesBefore);
    Delta_ = Run_.ChooseDelta(state);
    Run_.NoteUntangling(state.Inverted);
    Run_.ChooseCellRules();
    record.EvaluationSeconds = SecondsSince(evaluation);
    Result_.History.push_back(record);
    return true;
  }

  // Line 20 of Algorithm 1, judged on a sweep that visited every node: after an active-set sweep
  // below the tolerance, a full sweep checks the nodes it skipped. Sets whether the next sweep
  // is full.
  bool IsConverged(double maximumDisplacement, bool& full) const
  {
    if (maximumDisplacement < Options_.Tolerance)
    {
      if (full)
      {
        return true;
      }
      full = true;
    }
    else
    {
      full = !(Options_.ActiveSetFraction > 0.0);
    }
    return false;
  }

  SmootherResult Abort(const std::string& message, long long inverted)
  {
    Result_.Aborted = true;
    Result_.Message = message;
    return Finish(inverted);
  }

  SmootherResult Finish(long long inverted)
  {
    Result_.FinalInverted = inverted;
    Result_.Untangled = inverted == 0;
    const std::string status = StatusMessage(Result_, Options_);
    Result_.Message =
      Result_.Aborted ? Result_.Message + (status.empty() ? "" : "; " + status) : status;
    return Result_;
  }

  double Seconds() const { return SecondsSince(Start_); }

  SmootherRun& Run_;
  const SmootherOptions& Options_;
  const PieceCollectives& Collectives_;
  const Clock::time_point Start_;
  SmootherResult Result_;
  double Delta_ = 0.0;
};

} // namespace

HierarchicalSmoother::HierarchicalSmoother(const GeometryModel* geometry, SmootherOptions options)
  : Geometry_(geometry)
  , Options_(options)
{
}

SmootherResult HierarchicalSmoother::Run(SmoothingMesh& mesh,
  const std::function<bool(double)>& progress) const
{
  return Run(mesh, nullptr, progress);
}

// Algorithm 1 of the paper: the checks, then the sweeps over the mesh renumbered for locality.
SmootherResult HierarchicalSmoother::Run(SmoothingMesh& mesh,
  const MeshPiece* piece,
  const std::function<bool(double)>& progress) const
{
  const Clock::time_point start = Clock::now();
  SmootherResult result;
  result.Message = CheckInputs(mesh, Geometry_, Options_, piece);
  if (!result.Message.empty())
  {
    return result;
  }
  // Nodes and cells numbered along a Hilbert curve while the mesh is smoothed, for memory
  // locality; the caller's numbering is restored on every way out (hcsMeshReordering.h). The
  // curves run through the whole mesh's boxes, and the colouring follows the nodes' curve: a
  // distributed run is bit-identical to the serial one.
  const MeshReordering::Boxes boxes = GlobalBoxes(mesh, PieceCollectives(piece));
  const ScopedMeshReordering reordering(mesh, boxes);
  const MeshReordering& order = reordering.Reordering();
  const MeshPiece renumbered =
    piece ? piece->Renumbered(order.NewNodeIndices(), order.OldCellIndices()) : MeshPiece();
  const MeshPiece* runPiece = piece ? &renumbered : nullptr;
  const PieceCollectives collectives(runPiece);
  SmootherRun run(mesh,
    Geometry_,
    Options_,
    CollectStageNodes(mesh, Options_, runPiece),
    collectives,
    ColouringRanks(mesh, boxes, piece ? renumbered.NodeGlobalIds : order.OldNodeIndices()));
  if (!run.Error().empty())
  {
    result.Message = run.Error();
    return result;
  }
  return SweepLoop(run, Options_, collectives, start).Iterate(progress);
}

} // namespace hcs
