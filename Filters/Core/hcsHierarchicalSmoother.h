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
#include "hcsMeshPiece.h"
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
  /// >= 0: this delta for every cell (units of det S, length^n). < 0: automatic and scale-free,
  /// recomputed before every sweep: cell c gets delta_rel * tau_c, tau_c its own reference
  /// measure (SmoothingTopology::CellReferenceMeasure, from the input mesh), delta_rel from
  /// AutomaticRelativeDelta (Escobar's rule on
  /// the smallest relative determinant while some cell is inverted, 1e-9 once none is).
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
  /// The validity guarantee (hcsStepGuard.h): a node never moves so that a cell around it that
  /// was proved valid is not any more, or below min(input minimum quality, its own quality);
  /// where cells are inverted their number around the node never grows. Off: the objective
  /// alone decides (the paper's method).
  bool GuaranteeValidity = true;
  /// With GuaranteeValidity: a surface node's visit also keeps the boundary facets around it
  /// that are in order in (u, v) in order (hcsSurfaceOrder.h), as a curve node stays between
  /// its neighbours. Off by default: on the stress campaign it untangles the boundary-layer
  /// meshes it was built for but leaves more cells on the toy block, whose top face turns over
  /// within one element (Documentation/stress-campaign.md).
  bool KeepSurfaceOrder = false;
  /// With GuaranteeValidity: when the sweeps stall with cells still inverted (they converged, or
  /// MaximumSweeps ended them after 10 sweeps without a fall of the inverted count), up to
  /// RescueRounds rescues (hcsTangleRescue.h; round r with r rings of free nodes, from the best
  /// state so far), each followed by up to RescueSweeps more sweeps; the best state seen (fewest
  /// inverted cells, then objective) is returned. 0: no rescue. Serial runs only.
  int RescueRounds = 8;
  int RescueSweeps = 50;
  /// Active set: after the first sweep a node is visited only if a node it shares a cell with
  /// (or itself) moved by more than ActiveSetFraction * Tolerance (relative to that node's local
  /// size) since its previous visit; nodes whose neighbourhood stood still would barely move.
  /// The run converges only after a full sweep (an active-set sweep below the tolerance is
  /// followed by one) that moved no node by Tolerance or more; with the active set a full sweep
  /// skips the nodes whose last visit settled them (stopped before its last Newton iteration,
  /// moved by less than Tolerance) on nearly the same local problem as now (the other nodes of
  /// their cells moved by less than a quarter of Tolerance on average since, the deltas and
  /// cell rules are the same). The per-sweep evaluation recomputes only the cells around the
  /// nodes that moved. <= 0 (the default): every sweep visits every node (Algorithm 1 as
  /// printed). 1 saves 12 to 57 % of the visits at a quality within 0.002 (performance.md).
  double ActiveSetFraction = 0.0;
  /// The power p of the element objective, f_e = 1/p sum_q W_q |eta*_q - 1|^p (hcsDistortion.h),
  /// in [2, 64]. 2 (the default) is the paper's Eq. 5, the sum of squares, which the minimum
  /// quality pays for; a higher p weights the worst elements more: a higher minimum quality for
  /// a slightly lower mean (the trade-off table of Documentation/performance.md).
  double DistortionExponent = 2.0;
};

struct SweepRecord
{
  int Sweep = 0;          ///< 0 = the input state
  double Objective = 0.0; ///< global objective after the sweep, with its delta
  /// Delta used in this sweep (sweep 0: the initial one): Options.Delta when fixed; with the
  /// automatic delta the RELATIVE delta_rel (cell c used delta_rel * its reference measure).
  double Delta = 0.0;
  double MaximumDisplacement = 0.0; ///< largest node move / local size in the sweep
  double MinimumQuality = 0.0;      ///< inverted cells count as quality 0
  double MeanQuality = 0.0;
  long long InvertedCount = 0; ///< cells not proved valid (hcsJacobianValidity.h)
  long long NodeVisits = 0;    ///< node visits in this sweep
  long long MovedNodes = 0;    ///< visits that moved their node
  long long RejectedSteps = 0; ///< line-search trials the validity guard refused
  double Seconds = 0.0;        ///< wall time since Run() started
  /// A sweep that may end the run: every node was visited (with the active set: every node not
  /// settled on its current local problem, see ActiveSetFraction); false: an active-set sweep.
  bool FullSweep = true;
  /// Wall time of the sweep's stages: curve nodes, surface nodes, interior (volume or plane)
  /// nodes, and the evaluation of the whole mesh after the sweep (objective, quality, delta).
  double CurveSeconds = 0.0;
  double SurfaceSeconds = 0.0;
  double VolumeSeconds = 0.0;
  double EvaluationSeconds = 0.0;
  /// Distributed runs: wall time of the sweep spent in the exchanges after the colours (waiting
  /// for the neighbours included), the largest over the pieces. 0 in a serial run.
  double ExchangeSeconds = 0.0;
  /// Distributed runs: doubles the pieces sent each other in the sweep's exchanges, summed over
  /// the pieces (what the scaling model of Documentation/distributed.md reads). 0 in a serial run.
  long long ExchangeValues = 0;
};

struct SmootherResult
{
  /// The largest relative node displacement of the last sweep was below the tolerance.
  bool Converged = false;
  /// Independent of Converged: no cell of the output is inverted (every cell proved valid).
  bool Untangled = false;
  bool Aborted = false;
  long long InitialInverted = 0; ///< cells of the input not proved valid
  long long FinalInverted = 0;   ///< cells of the output not proved valid
  std::vector<SweepRecord> History;
  /// Colours of a sweep, over the three stages (the same on every piece): a distributed sweep
  /// exchanges the interface nodes after each of them.
  int Colours = 0;
  /// Empty when converged and untangled; otherwise every reason, e.g. "3 cells are still
  /// inverted (the input had 12)", "not converged after ...", invalid input, abort.
  std::string Message;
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

  /// The same on one piece of a distributed mesh (see hcsMeshPiece.h), collective over the
  /// pieces: every piece calls it, with the same options and a geometry of the same model. The
  /// piece visits its owned nodes; the copies of the other pieces' nodes follow after every
  /// colour; the history and the result are those of the whole mesh, the same on every piece;
  /// progress is called at the same points on every piece, and the run stops on every piece
  /// when it returns false on any. The result is bit-identical to Run() on the whole mesh with
  /// nodes and cells numbered by their global ids, unless that serial run rescues a stalled
  /// untangling (RescueRounds), which a piece never does. A null piece is Run(mesh, progress).
  SmootherResult Run(SmoothingMesh& mesh,
    const MeshPiece* piece,
    const std::function<bool(double)>& progress = {}) const;

  const SmootherOptions& Options() const { return Options_; }

private:
  const GeometryModel* Geometry_;
  SmootherOptions Options_;
};

} // namespace hcs
