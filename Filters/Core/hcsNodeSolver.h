// One node visit of the hierarchical smoother: minimise the local objective f_v (Eq. 7) over the
// node's own degrees of freedom, which depend on the CAD entity the node lies on:
//   interior node of a volume mesh   x in R^3                 f_v(x)
//   interior node of a planar mesh   y in the plane           f_v(o + P y)
//   curve node                       t in the edge range      f_v(gamma(t))        Eq. (8)-(10)
//   surface node                     (u,v) in the trimmed face f_v(phi(u,v))       Eq. (11)-(13)
// Chain rule (Eq. 10 corrected): H_t = gamma'^T H_x gamma' + grad_x f . gamma'';
// H_uv = J^T H_x J + sum_k (df/dx_k) d2phi_k/du_i du_j with J = [phi_u phi_v].
//
// Every solver returns the new position only if it strictly lowers f_v below its value at the
// node's current stored position, so a visit never increases the objective. With a guard
// (hcsStepGuard.h) every accepted step is also one the guard admits.
#pragma once

#include "hcsGeometryModel.h"
#include "hcsLocalObjective.h"
#include "hcsNewtonMinimizer.h"
#include "hcsStepGuard.h"

namespace hcs
{

struct NodeSolveResult
{
  bool Moved = false;        ///< true when Position/Parameters differ from the input
  double InitialValue = 0.0; ///< f_v at the stored position
  double FinalValue = 0.0;   ///< f_v at the returned position (== InitialValue if not moved)
  double Position[3] = { 0, 0, 0 };
  double Parameters[2] = { 0, 0 }; ///< (t,0) or (u,v); copies of the input for other nodes
  NewtonStatistics Statistics;
};

/// Interior node of a volume mesh (Dimension 3), solved in xyz.
NodeSolveResult SolveVolumeNode(const LocalObjective& objective,
  long long node,
  const double position[3],
  double localSize,
  const NewtonOptions& options,
  const StepGuard* guard = nullptr);

/// Node of a planar 2D mesh moving freely in the mesh plane (no face geometry available).
NodeSolveResult SolvePlaneNode(const LocalObjective& objective,
  const PlanarFrame& plane,
  long long node,
  const double position[3],
  double localSize,
  const NewtonOptions& options,
  const StepGuard* guard = nullptr);

/// Node on curve `tag` with parameter t (range: the edge's, periodic ranges wrap).
NodeSolveResult SolveCurveNode(const LocalObjective& objective,
  const GeometryModel& geometry,
  int tag,
  const ParameterRange& range,
  long long node,
  const double position[3],
  double t,
  double localSize,
  const NewtonOptions& options,
  const StepGuard* guard = nullptr);

/// Node on face `tag` with parameters (u,v); trial points outside the trimmed face are rejected.
NodeSolveResult SolveSurfaceNode(const LocalObjective& objective,
  const GeometryModel& geometry,
  int tag,
  const ParameterRange& uRange,
  const ParameterRange& vRange,
  long long node,
  const double position[3],
  double u,
  double v,
  double localSize,
  const NewtonOptions& options,
  const StepGuard* guard = nullptr);

/// f_gamma(t) = f_v(gamma(t)) with its first and second derivative in t (Eq. 9-10).
double CurveObjectiveDerivatives(const LocalObjective& objective,
  const GeometryModel& geometry,
  int tag,
  long long node,
  double t,
  double& derivative,
  double& secondDerivative);

/// f_phi(u,v) = f_v(phi(u,v)) with gradient (2) and Hessian (2x2 row-major) in (u,v) (Eq. 12-13).
double SurfaceObjectiveDerivatives(const LocalObjective& objective,
  const GeometryModel& geometry,
  int tag,
  long long node,
  double u,
  double v,
  double gradient[2],
  double hessian[4]);

/// Maps t into [Min, Max) when the range is periodic (unchanged otherwise).
double WrapPeriodic(const ParameterRange& range, double t);

} // namespace hcs
