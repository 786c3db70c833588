#include "hcsHierarchicalSmoother.h"

#include "hcsCurveBracket.h"
#include "hcsDistortion.h"
#include "hcsLocalObjective.h"
#include "hcsNodeClassification.h"
#include "hcsNodeSolver.h"
#include "hcsParallel.h"
#include "hcsPlanarFrame.h"
#include "hcsReferenceElement.h"
#include "hcsRegularization.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

namespace hcs
{

namespace
{

// Largest linear element: 8 nodes of 3 coordinates.
constexpr int MaximumElementCoordinates = 24;
// Progress is reported (and abort checked) every this many node visits.
constexpr long long ProgressInterval = 256;

// Greedy colouring of `list`: nodes of one colour share no cell. Visiting a colour's nodes in
// any order (or concurrently) gives the same result, because a visit reads only the cells of
// its node and writes only that node. Nodes keep the order of `list` within their colour.
std::vector<std::vector<long long>> ColourIndependentNodes(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const std::vector<long long>& list)
{
  std::vector<int> colour(static_cast<std::size_t>(mesh.NumberOfNodes()), -1);
  std::vector<long long> usedBy; // usedBy[c] == n: colour c is taken by a neighbour of n
  std::vector<std::vector<long long>> colours;
  for (const long long n : list)
  {
    const auto i = static_cast<std::size_t>(n);
    for (long long k = topology.NodeCellOffsets[i]; k < topology.NodeCellOffsets[i + 1]; ++k)
    {
      const long long cell = topology.NodeCells[static_cast<std::size_t>(k)];
      for (long long a = mesh.CellOffsets[static_cast<std::size_t>(cell)];
           a < mesh.CellOffsets[static_cast<std::size_t>(cell) + 1];
           ++a)
      {
        const int c =
          colour[static_cast<std::size_t>(mesh.CellConnectivity[static_cast<std::size_t>(a)])];
        if (c >= 0)
        {
          usedBy[static_cast<std::size_t>(c)] = n;
        }
      }
    }
    std::size_t c = 0;
    while (c < colours.size() && usedBy[c] == n)
    {
      ++c;
    }
    if (c == colours.size())
    {
      colours.emplace_back();
      usedBy.push_back(-1);
    }
    colour[i] = static_cast<int>(c);
    colours[c].push_back(n);
  }
  return colours;
}

// The state of the whole mesh at the working coordinates: one pass over the cells.
struct MeshState
{
  double Objective = 0.0;
  double MinimumDeterminant = 0.0;
  double ReferenceDeterminant = 1.0; // mean |measure| of the cells
  double MinimumQuality = 0.0;
  double MeanQuality = 0.0;
  long long Inverted = 0;
};

MeshState EvaluateState(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const LocalObjective& objective,
  bool withObjective,
  ThreadArena& arena)
{
  // Fixed blocks of cells, summed in block order: the same floating-point sums whatever the
  // number of threads, so the history (and the automatic delta) does not depend on it.
  struct Partial
  {
    double Objective = 0.0;
    double MinimumDeterminant = std::numeric_limits<double>::infinity();
    double MinimumQuality = std::numeric_limits<double>::infinity();
    double SumQuality = 0.0;
    double SumMeasure = 0.0;
    long long Inverted = 0;
  };
  constexpr long long BlockSize = 1024;
  const long long cells = mesh.NumberOfCells();
  const long long blocks = (cells + BlockSize - 1) / BlockSize;
  std::vector<Partial> partials(static_cast<std::size_t>(blocks));
  arena.ParallelFor(blocks,
    1,
    [&](std::ptrdiff_t first, std::ptrdiff_t last, int /*thread*/)
    {
      double X[MaximumElementCoordinates];
      for (std::ptrdiff_t b = first; b < last; ++b)
      {
        Partial& p = partials[static_cast<std::size_t>(b)];
        const long long end = std::min(cells, (b + 1) * BlockSize);
        for (long long c = b * BlockSize; c < end; ++c)
        {
          const ReferenceElement& ref = *topology.CellReference[static_cast<std::size_t>(c)];
          objective.GatherCell(c, -1, nullptr, X);
          const ElementQuality quality = EvaluateElementQuality(ref, X);
          p.MinimumDeterminant = std::min(p.MinimumDeterminant, quality.MinimumDeterminant);
          p.MinimumQuality = std::min(p.MinimumQuality, quality.Quality);
          p.SumQuality += quality.Quality;
          p.Inverted += quality.Inverted ? 1 : 0;
          p.SumMeasure += std::abs(ElementMeasure(ref, X));
          if (withObjective)
          {
            p.Objective += ElementObjective(ref, X, objective.Delta());
          }
        }
      }
    });
  MeshState state;
  Partial total;
  for (const Partial& p : partials)
  {
    total.Objective += p.Objective;
    total.MinimumDeterminant = std::min(total.MinimumDeterminant, p.MinimumDeterminant);
    total.MinimumQuality = std::min(total.MinimumQuality, p.MinimumQuality);
    total.SumQuality += p.SumQuality;
    total.SumMeasure += p.SumMeasure;
    total.Inverted += p.Inverted;
  }
  state.Objective = total.Objective;
  state.Inverted = total.Inverted;
  if (cells > 0)
  {
    state.MinimumDeterminant = total.MinimumDeterminant;
    state.MinimumQuality = total.MinimumQuality;
    state.MeanQuality = total.SumQuality / static_cast<double>(cells);
    const double mean = total.SumMeasure / static_cast<double>(cells);
    state.ReferenceDeterminant = mean > 0.0 ? mean : 1.0;
  }
  return state;
}

// The frame of a planar mesh: normal from the face parameterization when available (the CAD
// face is the truth), otherwise from the summed vector areas of the cells; then oriented so
// that most cells have positive measure.
PlanarFrame MakeMeshFrame(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const GeometryModel* geometry)
{
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  const long long nodes = mesh.NumberOfNodes();
  for (long long n = 0; n < nodes; ++n)
  {
    origin += Eigen::Map<const Eigen::Vector3d>(mesh.Points.data() + 3 * n);
  }
  if (nodes > 0)
  {
    origin /= static_cast<double>(nodes);
  }

  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  if (geometry != nullptr)
  {
    const int faces = geometry->NumberOfEntities(2);
    for (long long n = 0; n < nodes && normal.squaredNorm() == 0.0; ++n)
    {
      const auto i = static_cast<std::size_t>(n);
      if (mesh.NodeDimension[i] == 2 && mesh.NodeTag[i] >= 1 && mesh.NodeTag[i] <= faces)
      {
        double du[3];
        double dv[3];
        geometry->SurfaceD2(mesh.NodeTag[i],
          mesh.NodeParameters[2 * i],
          mesh.NodeParameters[2 * i + 1],
          nullptr,
          du,
          dv,
          nullptr,
          nullptr,
          nullptr);
        normal = Eigen::Map<const Eigen::Vector3d>(du).cross(Eigen::Map<const Eigen::Vector3d>(dv));
        if (!normal.allFinite() || normal.norm() < 1e-300)
        {
          normal.setZero(); // degenerate point of the parameterization: try another node
        }
      }
    }
  }
  if (normal.squaredNorm() == 0.0)
  {
    const double* vertices[8];
    for (long long c = 0; c < mesh.NumberOfCells(); ++c)
    {
      const auto begin = mesh.CellOffsets[static_cast<std::size_t>(c)];
      const int count = static_cast<int>(mesh.CellOffsets[static_cast<std::size_t>(c) + 1] - begin);
      for (int a = 0; a < count; ++a)
      {
        vertices[a] =
          mesh.Points.data() + 3 * mesh.CellConnectivity[static_cast<std::size_t>(begin + a)];
      }
      normal += PolygonVectorArea(vertices, count);
    }
  }
  if (normal.squaredNorm() == 0.0)
  {
    normal = Eigen::Vector3d::UnitZ();
  }

  PlanarFrame frame = PlanarFrame::FromNormal(normal, origin);
  long long positive = 0;
  long long negative = 0;
  double X[MaximumElementCoordinates];
  for (long long c = 0; c < mesh.NumberOfCells(); ++c)
  {
    const auto begin = mesh.CellOffsets[static_cast<std::size_t>(c)];
    const int count = static_cast<int>(mesh.CellOffsets[static_cast<std::size_t>(c) + 1] - begin);
    for (int a = 0; a < count; ++a)
    {
      frame.Project(
        mesh.Points.data() + 3 * mesh.CellConnectivity[static_cast<std::size_t>(begin + a)],
        X + 2 * a);
    }
    const double measure = ElementMeasure(*topology.CellReference[static_cast<std::size_t>(c)], X);
    positive += measure > 0.0 ? 1 : 0;
    negative += measure < 0.0 ? 1 : 0;
  }
  if (negative > positive)
  {
    frame = PlanarFrame::FromNormal(-normal, origin);
  }
  return frame;
}

enum class Stage
{
  Curve,
  Surface,
  Volume,
  Plane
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
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&start]()
  { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  SmootherResult result;
  result.Message = ValidateSmoothingMesh(mesh);
  if (!result.Message.empty())
  {
    return result;
  }
  if (!(Options_.Tolerance > 0.0) || Options_.MaximumSweeps < 0 ||
      Options_.NewtonIterationsPerVisit < 1)
  {
    result.Message = "invalid options: Tolerance must be > 0, MaximumSweeps >= 0, "
                     "NewtonIterationsPerVisit >= 1";
    return result;
  }

  // ---- stage lists (Algorithm 1: edge nodes, face nodes, interior nodes) --------------------
  const long long nodes = mesh.NumberOfNodes();
  const bool planar = mesh.Dimension == 2;
  std::vector<long long> curveNodes;
  std::vector<long long> surfaceNodes;
  std::vector<long long> interiorNodes;
  for (long long n = 0; n < nodes; ++n)
  {
    const auto i = static_cast<std::size_t>(n);
    if (mesh.IsFrozen(n))
    {
      continue;
    }
    const int dimension = mesh.NodeDimension[i];
    if (dimension == 1 && Options_.SmoothCurves)
    {
      curveNodes.push_back(n);
    }
    else if (dimension == 2 && !planar && Options_.SmoothSurfaces)
    {
      surfaceNodes.push_back(n);
    }
    else if ((dimension == 3 || (dimension == 2 && planar)) && Options_.SmoothVolume)
    {
      interiorNodes.push_back(n);
    }
  }

  // ---- geometry checks and per-entity parameter ranges, looked up once ----------------------
  const bool needsGeometry = !curveNodes.empty() || !surfaceNodes.empty();
  if (needsGeometry && Geometry_ == nullptr)
  {
    result.Message = "the mesh has curve or surface nodes to smooth but no geometry was given";
    return result;
  }
  std::vector<ParameterRange> curveRanges;
  std::vector<ParameterRange> uRanges;
  std::vector<ParameterRange> vRanges;
  if (Geometry_ != nullptr)
  {
    const int curves = Geometry_->NumberOfEntities(1);
    const int faces = Geometry_->NumberOfEntities(2);
    curveRanges.resize(static_cast<std::size_t>(curves) + 1);
    for (int tag = 1; tag <= curves; ++tag)
    {
      curveRanges[static_cast<std::size_t>(tag)] = Geometry_->CurveRange(tag);
    }
    uRanges.resize(static_cast<std::size_t>(faces) + 1);
    vRanges.resize(static_cast<std::size_t>(faces) + 1);
    for (int tag = 1; tag <= faces; ++tag)
    {
      uRanges[static_cast<std::size_t>(tag)] = Geometry_->SurfaceURange(tag);
      vRanges[static_cast<std::size_t>(tag)] = Geometry_->SurfaceVRange(tag);
    }
    auto checkTags = [&](const std::vector<long long>& list, int dimension, int count) -> bool
    {
      for (const long long n : list)
      {
        const int tag = mesh.NodeTag[static_cast<std::size_t>(n)];
        if (mesh.NodeDimension[static_cast<std::size_t>(n)] == dimension &&
            (tag < 1 || tag > count))
        {
          std::ostringstream message;
          message << "node " << n << " has CAD entity tag " << tag << " but the geometry has "
                  << count << " entities of dimension " << dimension;
          result.Message = message.str();
          return false;
        }
      }
      return true;
    };
    if (!checkTags(curveNodes, 1, curves) || !checkTags(surfaceNodes, 2, faces))
    {
      return result;
    }
  }

  // ---- working data ------------------------------------------------------------------------
  const SmoothingTopology topology = SmoothingTopology::Build(mesh);
  PlanarFrame frame;
  std::vector<double> planeCoordinates;
  const double* coordinates = mesh.Points.data();
  if (planar)
  {
    frame = MakeMeshFrame(mesh, topology, Geometry_);
    planeCoordinates.resize(2 * static_cast<std::size_t>(nodes));
    for (long long n = 0; n < nodes; ++n)
    {
      frame.Project(mesh.Points.data() + 3 * n, planeCoordinates.data() + 2 * n);
    }
    coordinates = planeCoordinates.data();
  }
  LocalObjective objective(mesh, topology, coordinates, planar ? &frame : nullptr);
  // More threads than cores would only oversubscribe (and make TBB complain).
  ThreadArena arena(
    Options_.Threads > 0 ? std::min(Options_.Threads, DefaultThreadCount()) : DefaultThreadCount());

  auto chooseDelta = [this](const MeshState& state)
  {
    return Options_.Delta >= 0.0
             ? Options_.Delta
             : AutomaticDelta(state.MinimumDeterminant, state.ReferenceDeterminant);
  };
  auto record = [&](int sweep, const MeshState& state, double delta)
  {
    SweepRecord entry;
    entry.Sweep = sweep;
    entry.Objective = state.Objective;
    entry.Delta = delta;
    entry.MinimumQuality = state.MinimumQuality;
    entry.MeanQuality = state.MeanQuality;
    entry.InvertedCount = state.Inverted;
    entry.Seconds = elapsed();
    result.History.push_back(entry);
  };

  // Sweep 0: the input state, its objective with the delta the first sweep will use.
  MeshState state = EvaluateState(mesh, topology, objective, false, arena);
  double delta = chooseDelta(state);
  objective.SetDelta(delta);
  state = EvaluateState(mesh, topology, objective, true, arena);
  record(0, state, delta);

  NewtonOptions newton;
  newton.MaximumIterations = Options_.NewtonIterationsPerVisit;
  newton.StepTolerance = 1e-2 * Options_.Tolerance;

  const long long visitsPerSweep =
    static_cast<long long>(curveNodes.size() + surfaceNodes.size() + interiorNodes.size());
  const int sweeps = Options_.MaximumSweeps;
  long long visitsSinceProgress = 0;
  if (progress && !progress(0.0))
  {
    result.Aborted = true;
    result.Message = "aborted before the first sweep";
    return result;
  }

  // Every stage visits its nodes colour by colour (ColourIndependentNodes): nodes of one colour
  // share no cell, so their visits are independent and run in parallel. Stages that evaluate the
  // CAD model do so with one model per thread (GeometryModel::CloneForThread), or serially when
  // the model cannot be cloned. The order, hence the result, is the same for any thread count.
  // Curve nodes move between their neighbours along the curve (see hcsCurveBracket.h).
  const CurveBrackets brackets = curveNodes.empty()
                                   ? CurveBrackets()
                                   : CurveBrackets::Build(mesh, topology, *Geometry_, curveNodes);

  const Stage interiorStage = planar ? Stage::Plane : Stage::Volume;
  const std::vector<std::vector<long long>> stageBatches[3] = { ColourIndependentNodes(
                                                                  mesh, topology, curveNodes),
    ColourIndependentNodes(mesh, topology, surfaceNodes),
    ColourIndependentNodes(mesh, topology, interiorNodes) };
  const Stage stages[3] = { Stage::Curve, Stage::Surface, interiorStage };
  std::size_t largestBatch = 0;
  for (const auto& batches : stageBatches)
  {
    for (const std::vector<long long>& batch : batches)
    {
      largestBatch = std::max(largestBatch, batch.size());
    }
  }
  std::vector<double> displacements(largestBatch);
  std::vector<std::unique_ptr<GeometryModel>> clones;
  std::vector<const GeometryModel*> geometries(1, Geometry_);
  if (needsGeometry || planar)
  {
    for (int t = 1; Geometry_ != nullptr && t < arena.Threads(); ++t)
    {
      clones.push_back(Geometry_->CloneForThread());
      if (!clones.back())
      {
        clones.clear();
        geometries.resize(1);
        break;
      }
      geometries.push_back(clones.back().get());
    }
  }
  const bool geometryPerThread = static_cast<int>(geometries.size()) == arena.Threads();

  // Planar-mesh interior nodes move on their face when the geometry knows it (the parameters
  // stay valid), otherwise in the mesh plane.
  const int faceCount = Geometry_ != nullptr ? Geometry_->NumberOfEntities(2) : 0;

  // Progress is measured against the number of sweeps the run is expected to take: the
  // maximum at first, then, from the second sweep on, the sweep at which the displacement,
  // decaying geometrically from its first-sweep value as it has so far, would reach the
  // tolerance. Most runs converge long before MaximumSweeps; measured against it, the bar would
  // crawl to a third and jump to the end.
  double expectedSweeps = static_cast<double>(sweeps);
  double firstDisplacement = 0.0;
  double reported = 0.0;

  for (int sweep = 1; sweep <= sweeps; ++sweep)
  {
    double maximumDisplacement = 0.0;
    long long visits = 0;
    long long moved = 0;

    // One node visit: solves, writes the node (and its parameters) and returns its displacement
    // relative to the local size, or -1 when it did not move. Touches nothing but node n, so
    // visits of nodes that share no cell can run concurrently.
    auto solve = [&](long long n, Stage stage, const GeometryModel* geometry) -> double
    {
      const auto i = static_cast<std::size_t>(n);
      double* point = mesh.Points.data() + 3 * n;
      double* parameters = mesh.NodeParameters.data() + 2 * n;
      const int tag = mesh.NodeTag[i];
      const double size = topology.LocalSize[i];
      NodeSolveResult solved;
      if (stage == Stage::Plane && tag >= 1 && tag <= faceCount && mesh.NodeDimension[i] == 2)
      {
        stage = Stage::Surface;
      }
      switch (stage)
      {
        case Stage::Curve:
          solved = SolveCurveNode(objective,
            *geometry,
            tag,
            brackets.Bracket(n,
              parameters[0],
              mesh.NodeParameters.data(),
              curveRanges[static_cast<std::size_t>(tag)]),
            n,
            point,
            parameters[0],
            size,
            newton);
          break;
        case Stage::Surface:
          solved = SolveSurfaceNode(objective,
            *geometry,
            tag,
            uRanges[static_cast<std::size_t>(tag)],
            vRanges[static_cast<std::size_t>(tag)],
            n,
            point,
            parameters[0],
            parameters[1],
            size,
            newton);
          break;
        case Stage::Volume:
          solved = SolveVolumeNode(objective, n, point, size, newton);
          break;
        case Stage::Plane:
          solved = SolvePlaneNode(objective, frame, n, point, size, newton);
          break;
      }
      if (!solved.Moved)
      {
        return -1.0;
      }
      const double dx = solved.Position[0] - point[0];
      const double dy = solved.Position[1] - point[1];
      const double dz = solved.Position[2] - point[2];
      const double displacement = std::sqrt(dx * dx + dy * dy + dz * dz) / size;
      point[0] = solved.Position[0];
      point[1] = solved.Position[1];
      point[2] = solved.Position[2];
      if (stage == Stage::Curve || stage == Stage::Surface)
      {
        // A bracket of a periodic edge is unwrapped around t: store the wrapped parameter.
        parameters[0] =
          stage == Stage::Curve
            ? WrapParameter(curveRanges[static_cast<std::size_t>(tag)], solved.Parameters[0])
            : solved.Parameters[0];
        parameters[1] = stage == Stage::Curve ? parameters[1] : solved.Parameters[1];
      }
      if (planar)
      {
        frame.Project(point, planeCoordinates.data() + 2 * n);
      }
      return displacement;
    };
    auto count = [&](double displacement)
    {
      ++visits;
      if (displacement >= 0.0)
      {
        ++moved;
        maximumDisplacement = std::max(maximumDisplacement, displacement);
      }
    };

    // Returns false when the caller asked to stop.
    auto report = [&]() -> bool
    {
      if (!progress || ++visitsSinceProgress < ProgressInterval)
      {
        return true;
      }
      visitsSinceProgress = 0;
      const double inSweep =
        visitsPerSweep > 0 ? static_cast<double>(visits) / static_cast<double>(visitsPerSweep) : 1;
      // Never backwards, and never "done" before the end: expectedSweeps may change.
      reported = std::max(reported, std::min(0.99, (sweep - 1 + inSweep) / expectedSweeps));
      return progress(reported);
    };

    bool aborted = false;
    for (int k = 0; k < 3 && !aborted; ++k)
    {
      // Volume nodes never touch the CAD model; the others may (plane nodes on their face).
      const bool parallel = stages[k] == Stage::Volume || geometryPerThread || Geometry_ == nullptr;
      for (std::size_t b = 0; !aborted && b < stageBatches[k].size(); ++b)
      {
        const std::vector<long long>& batch = stageBatches[k][b];
        const auto size = static_cast<std::ptrdiff_t>(batch.size());
        auto body = [&](std::ptrdiff_t begin, std::ptrdiff_t end, int thread)
        {
          for (std::ptrdiff_t v = begin; v < end; ++v)
          {
            displacements[static_cast<std::size_t>(v)] = solve(batch[static_cast<std::size_t>(v)],
              stages[k],
              // Per-thread clones exist only when the geometry stages run in parallel; the
              // other stages (volume nodes) never touch the model.
              static_cast<std::size_t>(thread) < geometries.size()
                ? geometries[static_cast<std::size_t>(thread)]
                : Geometry_);
          }
        };
        if (parallel)
        {
          arena.ParallelFor(size, 4, body);
        }
        else
        {
          body(0, size, 0);
        }
        for (std::ptrdiff_t v = 0; v < size; ++v)
        {
          count(displacements[static_cast<std::size_t>(v)]);
        }
        visitsSinceProgress += size;
        aborted = !report();
      }
    }
    if (aborted)
    {
      result.Aborted = true;
      std::ostringstream message;
      message << "aborted by the caller during sweep " << sweep;
      result.Message = message.str();
      return result;
    }

    // The objective of the sweep with its own delta (monotone within the sweep), then the delta
    // of the next sweep from the new minimum determinant.
    state = EvaluateState(mesh, topology, objective, true, arena);
    record(sweep, state, delta);
    result.History.back().MaximumDisplacement = maximumDisplacement;
    result.History.back().NodeVisits = visits;
    result.History.back().MovedNodes = moved;
    delta = chooseDelta(state);
    objective.SetDelta(delta);

    if (maximumDisplacement < Options_.Tolerance)
    {
      result.Converged = true;
      break;
    }
    if (sweep == 1)
    {
      firstDisplacement = maximumDisplacement;
    }
    else if (maximumDisplacement < firstDisplacement)
    {
      const double done = std::log(firstDisplacement / maximumDisplacement) /
                          std::log(firstDisplacement / Options_.Tolerance);
      const double last = static_cast<double>(sweeps);
      expectedSweeps = std::clamp(sweep / done, std::min(sweep + 1.0, last), last);
    }
  }
  if (sweeps == 0)
  {
    result.Converged = false;
  }
  if (progress)
  {
    progress(1.0);
  }
  if (!result.Converged)
  {
    std::ostringstream message;
    message << "not converged after " << sweeps << " sweeps (last maximum relative displacement "
            << (result.History.size() > 1 ? result.History.back().MaximumDisplacement : 0.0)
            << ", tolerance " << Options_.Tolerance << ")";
    result.Message = message.str();
  }
  return result;
}

} // namespace hcs
