#include "hcsHierarchicalSmoother.h"

#include "hcsDistortion.h"
#include "hcsLocalObjective.h"
#include "hcsNodeSolver.h"
#include "hcsPlanarFrame.h"
#include "hcsReferenceElement.h"
#include "hcsRegularization.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

namespace hcs
{

namespace
{

// Largest linear element: 8 nodes of 3 coordinates.
constexpr int MaximumElementCoordinates = 24;
// Progress is reported (and abort checked) every this many node visits.
constexpr long long ProgressInterval = 256;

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
  bool withObjective)
{
  MeshState state;
  double X[MaximumElementCoordinates];
  double minimumDeterminant = std::numeric_limits<double>::infinity();
  double minimumQuality = std::numeric_limits<double>::infinity();
  double sumQuality = 0.0;
  double sumMeasure = 0.0;
  const long long cells = mesh.NumberOfCells();
  for (long long c = 0; c < cells; ++c)
  {
    const ReferenceElement& ref = *topology.CellReference[static_cast<std::size_t>(c)];
    objective.GatherCell(c, -1, nullptr, X);
    const ElementQuality quality = EvaluateElementQuality(ref, X);
    minimumDeterminant = std::min(minimumDeterminant, quality.MinimumDeterminant);
    minimumQuality = std::min(minimumQuality, quality.Quality);
    sumQuality += quality.Quality;
    state.Inverted += quality.Inverted ? 1 : 0;
    sumMeasure += std::abs(ElementMeasure(ref, X));
    if (withObjective)
    {
      state.Objective += ElementObjective(ref, X, objective.Delta());
    }
  }
  if (cells > 0)
  {
    state.MinimumDeterminant = minimumDeterminant;
    state.MinimumQuality = minimumQuality;
    state.MeanQuality = sumQuality / static_cast<double>(cells);
    const double mean = sumMeasure / static_cast<double>(cells);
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
  MeshState state = EvaluateState(mesh, topology, objective, false);
  double delta = chooseDelta(state);
  objective.SetDelta(delta);
  state = EvaluateState(mesh, topology, objective, true);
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

    auto visit = [&](long long n, Stage stage)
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
            *Geometry_,
            tag,
            curveRanges[static_cast<std::size_t>(tag)],
            n,
            point,
            parameters[0],
            size,
            newton);
          break;
        case Stage::Surface:
          solved = SolveSurfaceNode(objective,
            *Geometry_,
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
      ++visits;
      if (!solved.Moved)
      {
        return;
      }
      ++moved;
      const double dx = solved.Position[0] - point[0];
      const double dy = solved.Position[1] - point[1];
      const double dz = solved.Position[2] - point[2];
      maximumDisplacement =
        std::max(maximumDisplacement, std::sqrt(dx * dx + dy * dy + dz * dz) / size);
      point[0] = solved.Position[0];
      point[1] = solved.Position[1];
      point[2] = solved.Position[2];
      if (stage == Stage::Curve || stage == Stage::Surface)
      {
        parameters[0] = solved.Parameters[0];
        parameters[1] = stage == Stage::Curve ? parameters[1] : solved.Parameters[1];
      }
      if (planar)
      {
        frame.Project(point, planeCoordinates.data() + 2 * n);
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
    for (const long long n : curveNodes)
    {
      visit(n, Stage::Curve);
      if (!report())
      {
        aborted = true;
        break;
      }
    }
    for (std::size_t k = 0; !aborted && k < surfaceNodes.size(); ++k)
    {
      visit(surfaceNodes[k], Stage::Surface);
      aborted = !report();
    }
    const Stage interiorStage = planar ? Stage::Plane : Stage::Volume;
    for (std::size_t k = 0; !aborted && k < interiorNodes.size(); ++k)
    {
      visit(interiorNodes[k], interiorStage);
      aborted = !report();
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
    state = EvaluateState(mesh, topology, objective, true);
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
      expectedSweeps = std::clamp(sweep / done, sweep + 1.0, static_cast<double>(sweeps));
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
