#include "hcsNodeSolver.h"

#include "hcsNodeStencil.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

namespace hcs
{

double WrapPeriodic(const ParameterRange& range, double t)
{
  const double period = range.Max - range.Min;
  if (!range.Periodic || !(period > 0.0) || (t >= range.Min && t < range.Max))
  {
    return t;
  }
  double wrapped = range.Min + std::fmod(t - range.Min, period);
  if (wrapped < range.Min)
  {
    wrapped += period;
  }
  // fmod can round up to exactly Max; Max is the same point as Min.
  return wrapped >= range.Max ? range.Min : wrapped;
}

namespace
{

// Wraps a periodic parameter; a non-periodic one must lie in its range.
bool NormalizeParameter(const ParameterRange& range, double& t)
{
  if (!std::isfinite(t))
  {
    return false;
  }
  if (range.Periodic)
  {
    t = WrapPeriodic(range, t);
    return true;
  }
  return t >= range.Min && t <= range.Max;
}

// Largest meaningful parameter step: half a period (longer steps alias across the seam), or the
// whole range of a bounded parameter.
double ParameterStepLimit(const ParameterRange& range)
{
  const double length = range.Max - range.Min;
  if (!(length > 0.0) || !std::isfinite(length))
  {
    return HUGE_VAL;
  }
  return range.Periodic ? 0.5 * length : length;
}

template<int K>
void LimitParameterStep(Eigen::Matrix<double, K, 1>& p, const double* limits)
{
  double scale = 1.0;
  for (int i = 0; i < K; ++i)
  {
    const double size = std::abs(p(i));
    if (size * scale > limits[i])
    {
      scale = limits[i] / size;
    }
  }
  p *= scale;
}

// ---- parameterizations x(q) ------------------------------------------------------------------
// Each provides Point(q, x) and Derivatives(q, x, J, D2) with J = dx/dq (3 x K) and
// D2[k] = d2 x_k / dq dq (K x K).

struct IdentityMap
{
  static constexpr int Unknowns = 3;
  using Vector = Eigen::Matrix<double, 3, 1>;
  bool Normalize(Vector& q) const { return q.allFinite(); }
  void LimitStep(Vector&) const {}
  void Point(const Vector& q, double x[3]) const
  {
    x[0] = q(0);
    x[1] = q(1);
    x[2] = q(2);
  }
  void Derivatives(const Vector& q,
    double x[3],
    Eigen::Matrix<double, 3, 3>& J,
    std::array<Eigen::Matrix<double, 3, 3>, 3>& D2) const
  {
    Point(q, x);
    J.setIdentity();
    for (auto& d : D2)
    {
      d.setZero();
    }
  }
};

struct PlaneMap
{
  static constexpr int Unknowns = 2;
  using Vector = Eigen::Matrix<double, 2, 1>;
  const PlanarFrame* Plane;
  bool Normalize(Vector& q) const { return q.allFinite(); }
  void LimitStep(Vector&) const {}
  void Point(const Vector& q, double x[3]) const
  {
    const Eigen::Vector3d p = Plane->Lift(q(0), q(1));
    x[0] = p(0);
    x[1] = p(1);
    x[2] = p(2);
  }
  void Derivatives(const Vector& q,
    double x[3],
    Eigen::Matrix<double, 3, 2>& J,
    std::array<Eigen::Matrix<double, 2, 2>, 3>& D2) const
  {
    Point(q, x);
    for (int k = 0; k < 3; ++k)
    {
      J(k, 0) = Plane->U(k);
      J(k, 1) = Plane->V(k);
    }
    for (auto& d : D2)
    {
      d.setZero();
    }
  }
};

struct CurveMap
{
  static constexpr int Unknowns = 1;
  using Vector = Eigen::Matrix<double, 1, 1>;
  const GeometryModel* Geometry;
  int Tag;
  ParameterRange Range;
  bool Normalize(Vector& q) const { return NormalizeParameter(Range, q(0)); }
  void LimitStep(Vector& p) const
  {
    const double limit = ParameterStepLimit(Range);
    LimitParameterStep<1>(p, &limit);
  }
  void Point(const Vector& q, double x[3]) const
  {
    Geometry->CurveD2(Tag, q(0), x, nullptr, nullptr);
  }
  void Derivatives(const Vector& q,
    double x[3],
    Eigen::Matrix<double, 3, 1>& J,
    std::array<Eigen::Matrix<double, 1, 1>, 3>& D2) const
  {
    double d1[3];
    double d2[3];
    Geometry->CurveD2(Tag, q(0), x, d1, d2);
    for (int k = 0; k < 3; ++k)
    {
      J(k, 0) = d1[k];
      D2[k](0, 0) = d2[k];
    }
  }
};

struct SurfaceMap
{
  static constexpr int Unknowns = 2;
  using Vector = Eigen::Matrix<double, 2, 1>;
  const GeometryModel* Geometry;
  int Tag;
  ParameterRange URange;
  ParameterRange VRange;
  /// Where trial points may go (see SolveSurfaceNode).
  enum class Domain
  {
    TrimmedFace, ///< inside the trimmed face (UV box and face classifier)
    UVBox,       ///< inside the face's UV box; containment is checked once, at the end
    WidenedUVBox ///< the UV box widened by its size: a node that starts outside the face
  };
  Domain Allowed = Domain::TrimmedFace;
  bool Normalize(Vector& q) const
  {
    switch (Allowed)
    {
      case Domain::TrimmedFace:
        return NormalizeParameter(URange, q(0)) && NormalizeParameter(VRange, q(1)) &&
               Geometry->SurfaceContains(Tag, q(0), q(1));
      case Domain::UVBox:
        return NormalizeParameter(URange, q(0)) && NormalizeParameter(VRange, q(1));
      case Domain::WidenedUVBox:
        break;
    }
    return NormalizeParameter(Widened(URange), q(0)) && NormalizeParameter(Widened(VRange), q(1));
  }
  static ParameterRange Widened(ParameterRange range)
  {
    if (!range.Periodic)
    {
      const double length = range.Max - range.Min;
      range.Min -= length;
      range.Max += length;
    }
    return range;
  }
  void LimitStep(Vector& p) const
  {
    const double limits[2] = { ParameterStepLimit(URange), ParameterStepLimit(VRange) };
    LimitParameterStep<2>(p, limits);
  }
  void Point(const Vector& q, double x[3]) const
  {
    Geometry->SurfaceD2(Tag, q(0), q(1), x, nullptr, nullptr, nullptr, nullptr, nullptr);
  }
  void Derivatives(const Vector& q,
    double x[3],
    Eigen::Matrix<double, 3, 2>& J,
    std::array<Eigen::Matrix<double, 2, 2>, 3>& D2) const
  {
    double du[3];
    double dv[3];
    double duu[3];
    double duv[3];
    double dvv[3];
    Geometry->SurfaceD2(Tag, q(0), q(1), x, du, dv, duu, duv, dvv);
    for (int k = 0; k < 3; ++k)
    {
      J(k, 0) = du[k];
      J(k, 1) = dv[k];
      D2[k](0, 0) = duu[k];
      D2[k](0, 1) = duv[k];
      D2[k](1, 0) = duv[k];
      D2[k](1, 1) = dvv[k];
    }
  }
};

// f_v composed with a parameterization: the problem MinimizeNewton solves. Objective is a
// LocalObjective (with the node's index) or the NodeStencil of the visit.
template<class Map, class Objective = NodeStencil>
class MappedObjective
{
public:
  static constexpr int Unknowns = Map::Unknowns;
  using Vector = Eigen::Matrix<double, Unknowns, 1>;
  using Matrix = Eigen::Matrix<double, Unknowns, Unknowns>;

  MappedObjective(const Objective& objective,
    long long node,
    const Map& map,
    const StepGuard* guard = nullptr)
    : Objective_(objective)
    , Node(node)
    , Parameterization_(map)
    , Guard_(guard)
  {
  }

  bool Admits(const Vector& q, const double x[3]) const
  {
    return Guard_ == nullptr || Guard_->Admits(x, q.data());
  }

  const Map& Parameterization() const { return Parameterization_; }
  bool Normalize(Vector& q) const { return Parameterization_.Normalize(q); }
  void LimitStep(Vector& p) const { Parameterization_.LimitStep(p); }

  double Value(const Vector& q, double x[3]) const
  {
    Parameterization_.Point(q, x);
    return Evaluate(x);
  }

  // The chain rule of Eq. (9)-(10) and (12)-(13):
  //   g = J^T grad_x,  H = J^T H_x J + sum_k (grad_x)_k D2_k.
  double Derivatives(const Vector& q,
    Vector& g,
    Matrix& H,
    Eigen::Matrix<double, 3, Unknowns>& J,
    double x[3]) const
  {
    std::array<Matrix, 3> D2;
    Parameterization_.Derivatives(q, x, J, D2);
    double gx[3];
    double hx[9];
    const double value = EvaluateDerivatives(x, gx, hx);
    const Eigen::Map<const Eigen::Vector3d> gradient(gx);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> hessian(hx);
    g = J.transpose() * gradient;
    H = J.transpose() * hessian * J;
    H = 0.5 * (H + H.transpose()).eval(); // exact symmetry despite rounding
    for (int k = 0; k < 3; ++k)
    {
      H += gx[k] * D2[static_cast<std::size_t>(k)];
    }
    return value;
  }

private:
  double Evaluate(const double x[3]) const
  {
    if constexpr (std::is_same_v<Objective, NodeStencil>)
    {
      return Objective_.Value(x);
    }
    else
    {
      return Objective_.Value(Node, x);
    }
  }
  double EvaluateDerivatives(const double x[3], double gx[3], double hx[9]) const
  {
    if constexpr (std::is_same_v<Objective, NodeStencil>)
    {
      return Objective_.Derivatives(x, gx, hx);
    }
    else
    {
      return Objective_.Derivatives(Node, x, gx, hx);
    }
  }

  const Objective& Objective_;
  long long Node;
  Map Parameterization_;
  const StepGuard* Guard_;
};

// Common driver: start at q0 (whose image may differ slightly from the stored position), and
// accept the result only if it beats the value at the stored position.
template<class Map>
NodeSolveResult Solve(const LocalObjective& objective,
  long long node,
  const Map& map,
  const double position[3],
  Eigen::Matrix<double, Map::Unknowns, 1> q,
  double localSize,
  const NewtonOptions& options,
  const StepGuard* guard)
{
  // Every evaluation of the visit goes through the node's stencil (set up once, see
  // hcsNodeStencil.h).
  const NodeStencil stencil(objective, node, position);
  NodeSolveResult result;
  result.InitialValue = stencil.Value(position);
  result.FinalValue = result.InitialValue;
  for (int k = 0; k < 3; ++k)
  {
    result.Position[k] = position[k];
  }
  const MappedObjective<Map> problem(stencil, node, map, guard);
  if (!problem.Normalize(q))
  {
    return result; // the stored parameters are outside the domain: leave the node alone
  }
  double x[3];
  double value = result.InitialValue;
  problem.Parameterization().Point(q, x);
  if (x[0] != position[0] || x[1] != position[1] || x[2] != position[2])
  {
    value = stencil.Value(x); // the parameters' image is not bit-identical: re-evaluate
  }
  result.Statistics = MinimizeNewton(problem, q, value, x, localSize, options);
  if (result.Statistics.Iterations > 0 && value < result.InitialValue)
  {
    result.Moved = true;
    result.FinalValue = value;
    for (int k = 0; k < 3; ++k)
    {
      result.Position[k] = x[k];
    }
    if constexpr (Map::Unknowns <= 2)
    {
      for (int k = 0; k < Map::Unknowns; ++k)
      {
        result.Parameters[k] = q(k);
      }
    }
  }
  return result;
}

// True when one parameter direction nearly vanishes at (u,v): a pole of a sphere, the apex of a
// cone, a collapsed edge of a spline patch.
bool NearDegeneratePoint(const GeometryModel& geometry, int tag, double u, double v)
{
  double du[3];
  double dv[3];
  geometry.SurfaceD2(tag, u, v, nullptr, du, dv, nullptr, nullptr, nullptr);
  const double a = Eigen::Map<const Eigen::Vector3d>(du).norm();
  const double b = Eigen::Map<const Eigen::Vector3d>(dv).norm();
  return std::min(a, b) < 1e-3 * std::max(a, b);
}

// Near a degenerate point the (u,v) Newton stalls: the vanishing direction carries no first-
// or second-order information, so a node can get stuck on a pole it should cross. This takes
// one Newton (else steepest-descent) step of f_v in the tangent plane, in xyz, and maps each
// trial back onto the face with ProjectOnSurface. The tangent plane is spanned by the
// non-degenerate derivative and the limit direction of the degenerate one (phi_uv, since
// phi_u ~ (v - v_pole) phi_uv). Returns true when f_v decreased; updates x, u, v and value.
bool TangentPlaneStep(const LocalObjective& objective,
  const SurfaceMap& map,
  long long node,
  double x[3],
  double& u,
  double& v,
  double& value,
  double localSize,
  const NewtonOptions& options,
  const StepGuard* guard)
{
  double du[3];
  double dv[3];
  double duv[3];
  map.Geometry->SurfaceD2(map.Tag, u, v, nullptr, du, dv, nullptr, duv, nullptr);
  Eigen::Vector3d a(du);
  Eigen::Vector3d b(dv);
  if (a.norm() < b.norm())
  {
    std::swap(a, b);
  }
  const Eigen::Vector3d t1 = a.normalized();
  Eigen::Vector3d t2 = Eigen::Vector3d(duv) - Eigen::Vector3d(duv).dot(t1) * t1;
  if (!(t2.norm() > 1e-12 * a.norm()) || !t1.allFinite())
  {
    return false;
  }
  t2.normalize();
  Eigen::Matrix<double, 3, 2> T;
  T.col(0) = t1;
  T.col(1) = t2;
  double gx[3];
  double hx[9];
  objective.Derivatives(node, x, gx, hx);
  const Eigen::Vector2d g = T.transpose() * Eigen::Map<const Eigen::Vector3d>(gx);
  Eigen::Matrix2d H =
    T.transpose() * Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(hx) * T;
  H = 0.5 * (H + H.transpose()).eval();
  if (!g.allFinite() || g.squaredNorm() == 0.0)
  {
    return false;
  }
  Eigen::Vector2d directions[2];
  int count = 0;
  Eigen::Vector2d p;
  if (ModifiedNewtonDirection<2>(H, g, options.EigenvalueFloor, p))
  {
    directions[count++] = p;
  }
  directions[count++] = -g * (0.25 * localSize / g.norm());
  for (int d = 0; d < count; ++d)
  {
    Eigen::Vector2d step = directions[d];
    if (step.norm() > options.MaximumStep * localSize)
    {
      step *= options.MaximumStep * localSize / step.norm();
    }
    const double slope = g.dot(step);
    if (!(slope < 0.0))
    {
      continue;
    }
    double alpha = 1.0;
    for (int k = 0; k <= options.MaximumBacktracks; ++k, alpha *= 0.5)
    {
      const Eigen::Vector3d target = Eigen::Map<const Eigen::Vector3d>(x) + alpha * (T * step);
      Eigen::Vector2d q;
      double distance = 0.0;
      if (!map.Geometry->ProjectOnSurface(map.Tag, target.data(), q(0), q(1), distance) ||
          !map.Normalize(q))
      {
        continue;
      }
      double xTrial[3];
      map.Point(q, xTrial);
      const double trialValue = objective.Value(node, xTrial);
      if (std::isfinite(trialValue) && trialValue < value &&
          trialValue <= value + options.ArmijoFactor * alpha * slope &&
          (guard == nullptr || guard->Admits(xTrial, q.data())))
      {
        u = q(0);
        v = q(1);
        value = trialValue;
        std::copy(xTrial, xTrial + 3, x);
        return true;
      }
    }
  }
  return false;
}

} // namespace

NodeSolveResult SolveVolumeNode(const LocalObjective& objective,
  long long node,
  const double position[3],
  double localSize,
  const NewtonOptions& options,
  const StepGuard* guard)
{
  const Eigen::Vector3d q(position[0], position[1], position[2]);
  return Solve(objective, node, IdentityMap{}, position, q, localSize, options, guard);
}

NodeSolveResult SolvePlaneNode(const LocalObjective& objective,
  const PlanarFrame& plane,
  long long node,
  const double position[3],
  double localSize,
  const NewtonOptions& options,
  const StepGuard* guard)
{
  double y[2];
  plane.Project(position, y);
  const Eigen::Vector2d q(y[0], y[1]);
  return Solve(objective, node, PlaneMap{ &plane }, position, q, localSize, options, guard);
}

NodeSolveResult SolveCurveNode(const LocalObjective& objective,
  const GeometryModel& geometry,
  int tag,
  const ParameterRange& range,
  long long node,
  const double position[3],
  double t,
  double localSize,
  const NewtonOptions& options,
  const StepGuard* guard)
{
  Eigen::Matrix<double, 1, 1> q;
  q(0) = t;
  NodeSolveResult result = Solve(
    objective, node, CurveMap{ &geometry, tag, range }, position, q, localSize, options, guard);
  if (!result.Moved)
  {
    result.Parameters[0] = t;
  }
  result.Parameters[1] = 0.0;
  return result;
}

namespace
{
NodeSolveResult SolveSurfaceNodeOn(const LocalObjective& objective,
  const GeometryModel& geometry,
  const SurfaceMap& map,
  long long node,
  const double position[3],
  double u,
  double v,
  double localSize,
  const NewtonOptions& options,
  const StepGuard* guard)
{
  const int tag = map.Tag;
  NodeSolveResult result =
    Solve(objective, node, map, position, Eigen::Vector2d(u, v), localSize, options, guard);
  if (!result.Moved)
  {
    result.Parameters[0] = u;
    result.Parameters[1] = v;
  }
  // Pole handling: alternate tangent-plane steps and (u,v) Newton while the node sits at a
  // degenerate point of the parameterization.
  for (int round = 0; round < options.MaximumIterations; ++round)
  {
    double qu = result.Parameters[0];
    double qv = result.Parameters[1];
    if (!NearDegeneratePoint(geometry, tag, qu, qv))
    {
      break;
    }
    double x[3] = { result.Position[0], result.Position[1], result.Position[2] };
    double value = result.FinalValue;
    if (!TangentPlaneStep(objective, map, node, x, qu, qv, value, localSize, options, guard) ||
        !(value < result.FinalValue))
    {
      break;
    }
    result.Moved = true;
    result.FinalValue = value;
    std::copy(x, x + 3, result.Position);
    result.Parameters[0] = qu;
    result.Parameters[1] = qv;
    const NodeSolveResult again =
      Solve(objective, node, map, x, Eigen::Vector2d(qu, qv), localSize, options, guard);
    if (again.Moved && again.FinalValue < result.FinalValue)
    {
      result.FinalValue = again.FinalValue;
      std::copy(again.Position, again.Position + 3, result.Position);
      result.Parameters[0] = again.Parameters[0];
      result.Parameters[1] = again.Parameters[1];
    }
  }
  return result;
}
} // namespace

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
  const StepGuard* guard)
{
  // A node outside its trimmed face (the overhang of a tangled mesh, as in the paper's Fig. 1)
  // must still be able to move back: confining its steps to the face would freeze it where it
  // is, and with it the tangle. It moves on the untrimmed surface until it is inside again;
  // from then on it stays inside the face.
  //
  // A node inside its face first moves within the UV box, and the face classifier (a
  // point-in-polygon test on the trimming loops, the most expensive call of a visit on a
  // trimmed face) is asked once, about the final point. Only if that point left the face is
  // the visit redone with every trial point classified.
  SurfaceMap map{ &geometry, tag, uRange, vRange };
  double qu = u;
  double qv = v;
  const bool inside = NormalizeParameter(uRange, qu) && NormalizeParameter(vRange, qv) &&
                      geometry.SurfaceContains(tag, qu, qv);
  map.Allowed = inside ? SurfaceMap::Domain::UVBox : SurfaceMap::Domain::WidenedUVBox;
  NodeSolveResult result =
    SolveSurfaceNodeOn(objective, geometry, map, node, position, u, v, localSize, options, guard);
  if (inside && result.Moved &&
      !geometry.SurfaceContains(tag, result.Parameters[0], result.Parameters[1]))
  {
    map.Allowed = SurfaceMap::Domain::TrimmedFace;
    result =
      SolveSurfaceNodeOn(objective, geometry, map, node, position, u, v, localSize, options, guard);
  }
  return result;
}

double CurveObjectiveDerivatives(const LocalObjective& objective,
  const GeometryModel& geometry,
  int tag,
  long long node,
  double t,
  double& derivative,
  double& secondDerivative)
{
  const MappedObjective<CurveMap, LocalObjective> problem(
    objective, node, CurveMap{ &geometry, tag, geometry.CurveRange(tag) });
  Eigen::Matrix<double, 1, 1> q;
  q(0) = t;
  Eigen::Matrix<double, 1, 1> g;
  Eigen::Matrix<double, 1, 1> H;
  Eigen::Matrix<double, 3, 1> J;
  double x[3];
  const double value = problem.Derivatives(q, g, H, J, x);
  derivative = g(0);
  secondDerivative = H(0, 0);
  return value;
}

double SurfaceObjectiveDerivatives(const LocalObjective& objective,
  const GeometryModel& geometry,
  int tag,
  long long node,
  double u,
  double v,
  double gradient[2],
  double hessian[4])
{
  const MappedObjective<SurfaceMap, LocalObjective> problem(objective,
    node,
    SurfaceMap{ &geometry, tag, geometry.SurfaceURange(tag), geometry.SurfaceVRange(tag) });
  const Eigen::Vector2d q(u, v);
  Eigen::Vector2d g;
  Eigen::Matrix2d H;
  Eigen::Matrix<double, 3, 2> J;
  double x[3];
  const double value = problem.Derivatives(q, g, H, J, x);
  gradient[0] = g(0);
  gradient[1] = g(1);
  hessian[0] = H(0, 0);
  hessian[1] = H(0, 1);
  hessian[2] = H(1, 0);
  hessian[3] = H(1, 1);
  return value;
}

} // namespace hcs
