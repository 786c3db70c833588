// Algorithm 1 of the paper: a block non-linear Gauss-Seidel minimisation of the mesh distortion
// objective, one node at a time, in the hierarchical order curve nodes, surface nodes, interior
// nodes, repeated until the nodes stop moving. Within each stage the nodes are visited colour by
// colour (graph colouring: no two nodes of a colour share a cell), each colour in parallel.
//
// Why hierarchical: a curve node's position constrains the faces and cells around it, and a
// face node constrains the cells; improving the lower-dimensional entities first lets the
// interior follow within the same sweep. Every node minimises the SAME objective (the 3D
// element distortion for a volume mesh), expressed in its own unknowns (t, (u,v) or xyz), so the
// global objective decreases monotonically within a sweep for a fixed delta.
//
// Stages of a planar 2D mesh (SmoothingMesh::Dimension == 2): the dimension-2 nodes are the
// mesh's interior, so they follow SmoothVolume (SmoothSurfaces has no effect); the boundary
// (dimension 1) follows SmoothCurves. (false, false, true) is thus the classic fixed-boundary
// smoother in both 2D and 3D.
#pragma once

#include "hcsGeometryModel.h"
#include "hcsSmoothingMesh.h"

#include <functional>
#include <string>
#include <vector>

namespace hcs
{

struct SmootherOptions
{
  /// Converged when the largest node displacement of a sweep, relative to the node's local
  /// element size (mean edge length of its cells on the input mesh), is below Tolerance.
  double Tolerance = 1e-2;
  int MaximumSweeps = 100;
  /// < 0: automatic, AutomaticDelta() of the mesh's minimum determinant, recomputed before
  /// every sweep (large while the mesh is tangled, negligible once it is valid).
  double Delta = -1.0;
  bool SmoothCurves = true;
  bool SmoothSurfaces = true;
  bool SmoothVolume = true;
  /// Newton iterations per node visit: the sweep iterates, so a visit needs only a decrease.
  int NewtonIterationsPerVisit = 4;
  /// Threads for the node visits and the per-sweep mesh evaluation; 0: every core available
  /// (TBB's default). The result does not depend on it: nodes are visited colour by colour (no
  /// two nodes of a colour share a cell), in the same order for any count. Curve and surface
  /// nodes use one GeometryModel::CloneForThread() per thread; if the model gives none, those
  /// stages run on the calling thread.
  int Threads = 0;
};

struct SweepRecord
{
  int Sweep = 0;                    ///< 0 = the input state
  double Objective = 0.0;           ///< global objective after the sweep, with its delta
  double Delta = 0.0;               ///< delta used in this sweep (sweep 0: the initial one)
  double MaximumDisplacement = 0.0; ///< largest node move / local size in the sweep
  double MinimumQuality = 0.0;      ///< inverted cells count as quality 0
  double MeanQuality = 0.0;
  long long InvertedCount = 0;
  long long NodeVisits = 0; ///< node visits in this sweep
  long long MovedNodes = 0; ///< visits that moved their node
  double Seconds = 0.0;     ///< wall time since Run() started
};

struct SmootherResult
{
  bool Converged = false;
  bool Aborted = false;
  std::vector<SweepRecord> History;
  std::string Message; ///< empty on success; the reason otherwise (invalid input, abort)
};

class HierarchicalSmoother
{
public:
  /// geometry may be null only if the curve/surface stages are off or the mesh has no nodes
  /// on curves/surfaces (2D interior nodes then move in the mesh plane). Not owned.
  HierarchicalSmoother(const GeometryModel* geometry, SmootherOptions options);

  /// Smooths mesh.Points and mesh.NodeParameters in place. `progress(fraction)` is called on
  /// the calling thread after each colour of nodes once 256 visits have passed since the last
  /// call, with a non-decreasing fraction in [0, 1]; returning false aborts after the current
  /// colour (the mesh stays valid: every node is either fully updated or untouched).
  /// Nodes of dimension 0 and frozen nodes are never written. While it runs, Run renumbers the
  /// mesh in place for memory locality (hcsMeshReordering.h) and restores the caller's numbering
  /// before it returns: the progress callback must not read the mesh.
  SmootherResult Run(SmoothingMesh& mesh, const std::function<bool(double)>& progress = {}) const;

  const SmootherOptions& Options() const { return Options_; }

private:
  const GeometryModel* Geometry_;
  SmootherOptions Options_;
};

} // namespace hcs
