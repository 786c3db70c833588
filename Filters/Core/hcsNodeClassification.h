// Validation of the CAD classification of mesh nodes, run on every input mesh before smoothing.
//
// The smoother trusts three point-data arrays (CADEntityDimension, CADEntityTag,
// CADParametricCoordinates). A node with a wrong tag or a stale parameter would be pulled onto the
// wrong entity at the first iteration, which looks like a smoother bug. Checking up front turns
// such input errors into a clear message naming the node.
//
// Pure C++: it sees the geometry only through hcs::GeometryModel, so the core tests can drive it
// with closed-form models.
#pragma once

#include "hcsGeometryModel.h"

#include <string>
#include <vector>

namespace hcs
{

/// What to do with a curve/surface node whose parameters do not evaluate to its position (or
/// lie outside the edge range / trimmed face).
enum class InvalidParameterPolicy
{
  Fail,      ///< report the node as an issue, leave its parameters untouched
  Reproject, ///< recompute the parameters by projection; an issue only if still too far
};

struct NodeClassificationIssue
{
  long long Node = -1;   ///< 0-based node index
  int Dimension = -1;    ///< as given in the input
  int Tag = 0;           ///< as given in the input
  double Distance = 0.0; ///< |x_node - entity(params)| (or to the vertex); 0 if not applicable
  std::string Message;   ///< one line, names node, entity and what is wrong
};

struct NodeClassificationReport
{
  bool Valid = true;          ///< false when any issue remains after the policy was applied
  double MaximumDistance = 0; ///< largest |x_node - entity(params)| over checked nodes
  long long Reprojected = 0;  ///< nodes whose parameters were recomputed by projection
  std::vector<NodeClassificationIssue> Issues; ///< the first MaximumKeptIssues issues
  long long IssueCount = 0;                    ///< all issues, including those not kept
  /// Not errors: surface nodes that lie on the face's underlying surface (within the tolerance)
  /// but outside the trimmed face or its UV bounds. A tangled input mesh has such nodes (the
  /// overhanging bump of the paper's Fig. 1 and Table 2 models), and untangling moves them back;
  /// rejecting them would reject exactly the meshes the smoother is for.
  std::vector<NodeClassificationIssue> Warnings; ///< the first MaximumKeptIssues warnings
  long long WarningCount = 0;
  double Tolerance = 0.0; ///< absolute tolerance used (relative * ModelSize)

  static constexpr std::size_t MaximumKeptIssues = 20;

  /// One human-readable paragraph: counts, tolerance, max distance, and the first offending nodes.
  std::string Summary() const;
};

/// Validates (and with Reproject / parametersMissing repairs) the classification of the nodes.
///
/// points: 3 doubles per node; dimension, tag: 1 int per node; parameters: 2 doubles per node,
/// updated in place when reprojected, or computed for every curve/surface node when
/// `parametersMissing` is true (then `parameters` must still point to 2*numberOfNodes writable
/// doubles; the caller should warn the user that parameters were recomputed).
///
/// Checks: dimension in 0..3; tag in 1..NumberOfEntities(dim) (dimension 3 only when the model has
/// solids; otherwise any tag is accepted for interior nodes); vertex nodes lie on their CAD
/// vertex; curve nodes' parameters are inside the edge range (periodic ranges wrap) and evaluate to
/// the node position; surface nodes' parameters evaluate to the node position, and a node outside
/// the trimmed face (but on its surface) is a warning, not an issue (see Warnings). All distances
/// are compared with relativeTolerance * model.ModelSize().
///
/// Reprojection (policy Reproject for bad parameters, or all nodes when parametersMissing): curve
/// nodes by ProjectOnCurve; surface nodes by ProjectOnSurface (trimmed face) and, when that foot is
/// farther than the tolerance, by Newton on the untrimmed surface from there (a node outside the
/// face, see Warnings). A node still farther than the tolerance is an issue.
NodeClassificationReport ValidateNodeClassification(const GeometryModel& model,
  const double* points,
  long long numberOfNodes,
  const int* dimension,
  const int* tag,
  double* parameters,
  bool parametersMissing,
  InvalidParameterPolicy policy,
  double relativeTolerance = 1e-6);

/// Nearest point of the untrimmed surface `tag` to p by Newton's method on |S(u,v) - p|^2,
/// starting from (u,v) (updated in place; periodic directions wrapped). Used when the node is
/// outside the trimmed face, where GeometryModel::ProjectOnSurface answers with the face boundary.
/// Returns false if the iteration did not converge; `distance` receives |S(u,v) - p|.
bool ProjectOnUntrimmedSurface(const GeometryModel& model,
  int tag,
  const double p[3],
  double& u,
  double& v,
  double& distance);

/// Maps t into [range.Min, range.Max] for a periodic range (unchanged otherwise).
double WrapParameter(const ParameterRange& range, double t);

/// How far outside its range a stored parameter may be and still count as in it: files store end
/// parameters with round-off (a node at -pi/2 written with 16 digits is 2e-16 below an edge
/// starting at -pi/2), and such a node must not be refused. 1e-7 of the range width, at least
/// 1e-9 (an absolute parametric confusion). Used by the classification check and the smoother.
double RangeSlack(const ParameterRange& r);

/// True when t lies in the range widened by `slack` (after wrapping when periodic).
bool ParameterInRange(const ParameterRange& range, double t, double slack);

} // namespace hcs
