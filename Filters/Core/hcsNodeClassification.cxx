#include "hcsNodeClassification.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

namespace hcs
{
namespace
{

const char* EntityName(int dim)
{
  switch (dim)
  {
    case 0:
      return "vertex";
    case 1:
      return "curve";
    case 2:
      return "surface";
    case 3:
      return "volume";
    default:
      return "entity";
  }
}

double Distance(const double a[3], const double b[3])
{
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

class Collector
{
public:
  explicit Collector(NodeClassificationReport& report)
    : Report(report)
  {
  }

  void Add(long long node, int dim, int tag, double distance, const std::string& message)
  {
    this->Report.Valid = false;
    ++this->Report.IssueCount;
    if (this->Report.Issues.size() < NodeClassificationReport::MaximumKeptIssues)
    {
      this->Report.Issues.push_back({ node, dim, tag, distance, message });
    }
  }

  void Warn(long long node, int dim, int tag, double distance, const std::string& message)
  {
    ++this->Report.WarningCount;
    if (this->Report.Warnings.size() < NodeClassificationReport::MaximumKeptIssues)
    {
      this->Report.Warnings.push_back({ node, dim, tag, distance, message });
    }
  }

private:
  NodeClassificationReport& Report;
};

std::string NodeLabel(long long node, int dim, int tag)
{
  std::ostringstream s;
  s << "node " << node << " (" << EntityName(dim) << " " << tag << ")";
  return s.str();
}

double Dot(const double a[3], const double b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

} // namespace

bool ProjectOnUntrimmedSurface(const GeometryModel& model,
  int tag,
  const double p[3],
  double& u,
  double& v,
  double& distance)
{
  // Newton on f(u,v) = |S(u,v) - p|^2 / 2 with the exact Hessian where it is positive definite,
  // Gauss-Newton (J^T J, damped) where it is not (far from the foot or near a singular point),
  // and a backtracking line search on f so every accepted step decreases the distance.
  const double scale = model.ModelSize();
  double s[3], su[3], sv[3], suu[3], suv[3], svv[3];
  auto residual = [&](double a, double b, double r[3])
  {
    double q[3];
    model.SurfaceD2(tag, a, b, q, nullptr, nullptr, nullptr, nullptr, nullptr);
    r[0] = q[0] - p[0];
    r[1] = q[1] - p[1];
    r[2] = q[2] - p[2];
    return 0.5 * Dot(r, r);
  };
  bool converged = false;
  for (int iteration = 0; iteration < 60 && !converged; ++iteration)
  {
    model.SurfaceD2(tag, u, v, s, su, sv, suu, suv, svv);
    const double r[3] = { s[0] - p[0], s[1] - p[1], s[2] - p[2] };
    const double f = 0.5 * Dot(r, r);
    const double g[2] = { Dot(su, r), Dot(sv, r) };
    const double a = Dot(su, su), b = Dot(su, sv), c = Dot(sv, sv);
    // Stationary: the residual is normal to both tangents (relative to their lengths).
    if (std::abs(g[0]) <= 1e-13 * scale * (std::sqrt(a) + 1e-300) &&
        std::abs(g[1]) <= 1e-13 * scale * (std::sqrt(c) + 1e-300))
    {
      converged = true;
      break;
    }
    double h00 = a + Dot(suu, r), h01 = b + Dot(suv, r), h11 = c + Dot(svv, r);
    if (!(h00 > 0 && h11 > 0 && h00 * h11 - h01 * h01 > 1e-14 * (a * c + 1e-300)))
    {
      const double damping = 1e-9 * (a + c) + 1e-300;
      h00 = a + damping;
      h01 = b;
      h11 = c + damping;
    }
    const double det = h00 * h11 - h01 * h01;
    if (!(std::abs(det) > 0) || !std::isfinite(det))
    {
      break;
    }
    const double du = -(h11 * g[0] - h01 * g[1]) / det;
    const double dv = -(-h01 * g[0] + h00 * g[1]) / det;
    double step = 1.0;
    bool decreased = false;
    for (int k = 0; k < 30; ++k, step *= 0.5)
    {
      double rt[3];
      const double ft = residual(u + step * du, v + step * dv, rt);
      if (std::isfinite(ft) && ft <= f)
      {
        decreased = true;
        break;
      }
    }
    if (!decreased)
    {
      converged = true; // no descent left: f is at a (numerical) minimum
      break;
    }
    u += step * du;
    v += step * dv;
    // Displacement on the surface below round-off of the model size: done.
    const double moved = std::sqrt(a) * std::abs(step * du) + std::sqrt(c) * std::abs(step * dv);
    if (moved <= 1e-15 * scale)
    {
      converged = true;
    }
  }
  u = WrapParameter(model.SurfaceURange(tag), u);
  v = WrapParameter(model.SurfaceVRange(tag), v);
  double r[3];
  distance = std::sqrt(2.0 * residual(u, v, r));
  return converged && std::isfinite(distance);
}

double RangeSlack(const ParameterRange& r)
{
  return std::max(1e-9, 1e-7 * std::abs(r.Max - r.Min));
}

double WrapParameter(const ParameterRange& range, double t)
{
  const double period = range.Max - range.Min;
  if (!range.Periodic || !(period > 0.0) || (t >= range.Min && t <= range.Max))
  {
    return t;
  }
  double w = range.Min + std::fmod(t - range.Min, period);
  if (w < range.Min)
  {
    w += period;
  }
  return w;
}

bool ParameterInRange(const ParameterRange& range, double t, double slack)
{
  if (!std::isfinite(t))
  {
    return false;
  }
  const double w = WrapParameter(range, t);
  return w >= range.Min - slack && w <= range.Max + slack;
}

std::string NodeClassificationReport::Summary() const
{
  std::ostringstream s;
  s.precision(3);
  if (this->Valid)
  {
    s << "Node classification is valid: maximum distance between a node and its CAD entity "
      << this->MaximumDistance << " (tolerance " << this->Tolerance << ")";
    if (this->Reprojected > 0)
    {
      s << "; " << this->Reprojected << " node(s) had their parameters recomputed by projection";
    }
    s << ".";
    if (this->WarningCount > 0)
    {
      s << " " << this->WarningCount << " surface node(s) lie outside their trimmed face (on its"
        << " surface), e.g. " << this->Warnings.front().Message << ".";
    }
    return s.str();
  }
  s << "Node classification is invalid: " << this->IssueCount << " node(s) with issues"
    << " (tolerance " << this->Tolerance << ", maximum distance of checked nodes "
    << this->MaximumDistance;
  if (this->Reprojected > 0)
  {
    s << ", " << this->Reprojected << " reprojected";
  }
  s << ").";
  const std::size_t shown = std::min<std::size_t>(this->Issues.size(), 5);
  if (shown > 0)
  {
    s << " First: ";
    for (std::size_t i = 0; i < shown; ++i)
    {
      s << (i ? "; " : "") << this->Issues[i].Message;
    }
    if (static_cast<long long>(shown) < this->IssueCount)
    {
      s << "; ... and " << (this->IssueCount - static_cast<long long>(shown)) << " more";
    }
    s << ".";
  }
  if (this->WarningCount > 0)
  {
    s << " Also " << this->WarningCount << " surface node(s) outside their trimmed face.";
  }
  return s.str();
}

namespace
{

// One node's classification and the shared state of the validation: what every check reads.
struct NodeInput
{
  long long Index = 0;
  int Dimension = 0;
  int Tag = 0;
  const double* Point = nullptr;
  double* Parameters = nullptr;
};

struct Validation
{
  const GeometryModel& Model;
  double Tolerance;
  int Counts[4];
  NodeClassificationReport& Report;
  Collector& Issues;
};

// Dimension in 0..3 and tag in 1..count (volume tags only when the model has solids: a
// surface-only model meshed in 3D has no TopAbs_SOLID to refer to). False: an issue was added.
bool CheckDimensionAndTag(const NodeInput& node, Validation& v)
{
  const int dim = node.Dimension;
  const int t = node.Tag;
  if (dim < 0 || dim > 3)
  {
    std::ostringstream m;
    m << "node " << node.Index << ": CAD entity dimension " << dim << " is not 0..3";
    v.Issues.Add(node.Index, dim, t, 0.0, m.str());
    return false;
  }
  const bool checkTag = dim < 3 || v.Counts[3] > 0;
  if (checkTag && (t < 1 || t > v.Counts[dim]))
  {
    std::ostringstream m;
    m << NodeLabel(node.Index, dim, t) << ": tag " << t << " is not in 1.." << v.Counts[dim]
      << " (the model has " << v.Counts[dim] << " " << EntityName(dim) << " entities)";
    v.Issues.Add(node.Index, dim, t, 0.0, m.str());
    return false;
  }
  return true;
}

void CheckVertexNode(const NodeInput& node, Validation& v)
{
  double p[3];
  v.Model.VertexPoint(node.Tag, p);
  const double d = Distance(node.Point, p);
  v.Report.MaximumDistance = std::max(v.Report.MaximumDistance, d);
  if (!(d <= v.Tolerance))
  {
    std::ostringstream m;
    m << NodeLabel(node.Index, node.Dimension, node.Tag) << ": node is " << d
      << " away from its CAD vertex";
    v.Issues.Add(node.Index, node.Dimension, node.Tag, d, m.str());
  }
}

// The point of the node's stored parameters, or an empty answer with `problem` set when they
// cannot be evaluated (not finite, outside the edge range). outsideFace: the surface point is
// outside the trimmed face or its UV bounds.
bool EvaluateStoredParameters(const NodeInput& node,
  const Validation& v,
  double p[3],
  bool& outsideFace,
  std::string& problem)
{
  const double* par = node.Parameters;
  const int t = node.Tag;
  outsideFace = false;
  if (!std::isfinite(par[0]) || !std::isfinite(par[1]))
  {
    problem = "its parameters are not finite";
    return false;
  }
  if (node.Dimension == 1)
  {
    const ParameterRange r = v.Model.CurveRange(t);
    if (!ParameterInRange(r, par[0], RangeSlack(r)))
    {
      std::ostringstream m;
      m << "parameter t=" << par[0] << " is outside the edge range [" << r.Min << ", " << r.Max
        << "]";
      problem = m.str();
      return false;
    }
    v.Model.CurveD2(t, par[0], p, nullptr, nullptr);
    return true;
  }
  // Outside the trimmed face is checked but only a warning (see the header); the distance to
  // the surface point decides whether the parameters belong to the node.
  const ParameterRange ru = v.Model.SurfaceURange(t);
  const ParameterRange rv = v.Model.SurfaceVRange(t);
  outsideFace = !ParameterInRange(ru, par[0], RangeSlack(ru)) ||
                !ParameterInRange(rv, par[1], RangeSlack(rv)) ||
                !v.Model.SurfaceContains(t, par[0], par[1]);
  v.Model.SurfaceD2(t, par[0], par[1], p, nullptr, nullptr, nullptr, nullptr, nullptr);
  return true;
}

// Checks a curve or surface node's stored parameters. True when they are accepted (possibly
// with a warning); false with `problem` (and `given`, the distance of their point) otherwise.
bool CheckStoredParameters(const NodeInput& node,
  Validation& v,
  std::string& problem,
  double& given)
{
  double p[3];
  bool outsideFace = false;
  given = 0.0;
  if (!EvaluateStoredParameters(node, v, p, outsideFace, problem))
  {
    return false;
  }
  given = Distance(node.Point, p);
  const double* par = node.Parameters;
  if (given <= v.Tolerance)
  {
    v.Report.MaximumDistance = std::max(v.Report.MaximumDistance, given);
    if (outsideFace)
    {
      std::ostringstream m;
      m << NodeLabel(node.Index, node.Dimension, node.Tag) << ": (u,v)=(" << par[0] << ", "
        << par[1] << ") is on the surface but outside the trimmed face";
      v.Issues.Warn(node.Index, node.Dimension, node.Tag, given, m.str());
    }
    return true;
  }
  std::ostringstream m;
  m << "its parameters " << (node.Dimension == 1 ? "t=" : "(u,v)=") << par[0];
  if (node.Dimension == 2)
  {
    m << ", " << par[1];
  }
  m << " evaluate to a point " << given << " away from the node";
  problem = m.str();
  return false;
}

// Nearest point of a surface node: the trimmed projection, and when that foot is not on the
// node (a node outside the trimmed face of a tangled input lands on the face boundary), Newton
// on the untrimmed surface from the foot and from the stored parameters. q and distance are the
// best found (distance +inf when everything failed).
void ProjectSurfaceNode(const NodeInput& node,
  const Validation& v,
  bool parametersMissing,
  double q[2],
  double& distance,
  bool& outsideFace)
{
  const double* par = node.Parameters;
  outsideFace = false;
  if (!v.Model.ProjectOnSurface(node.Tag, node.Point, q[0], q[1], distance))
  {
    distance = std::numeric_limits<double>::infinity();
  }
  if (distance <= v.Tolerance)
  {
    return;
  }
  std::vector<std::array<double, 2>> starts;
  if (std::isfinite(distance))
  {
    starts.push_back({ q[0], q[1] });
  }
  if (!parametersMissing && std::isfinite(par[0]) && std::isfinite(par[1]))
  {
    starts.push_back({ par[0], par[1] });
  }
  for (const auto& start : starts)
  {
    double a = start[0], b = start[1], d = 0.0;
    if (ProjectOnUntrimmedSurface(v.Model, node.Tag, node.Point, a, b, d) && d < distance)
    {
      q[0] = a;
      q[1] = b;
      distance = d;
      outsideFace = true;
    }
  }
}

// Recomputes a curve or surface node's parameters by projection (policy Reproject, or no
// parameters at all); an issue when the projection fails or is still too far.
void ReprojectNode(const NodeInput& node,
  Validation& v,
  bool parametersMissing,
  const std::string& problem)
{
  const long long i = node.Index;
  const int dim = node.Dimension;
  const int t = node.Tag;
  double distance = std::numeric_limits<double>::infinity();
  double q[2] = { 0.0, 0.0 };
  bool outsideFace = false;
  if (dim == 1)
  {
    if (!v.Model.ProjectOnCurve(t, node.Point, q[0], distance))
    {
      distance = std::numeric_limits<double>::infinity();
    }
  }
  else
  {
    ProjectSurfaceNode(node, v, parametersMissing, q, distance, outsideFace);
  }
  if (!std::isfinite(distance))
  {
    v.Issues.Add(i,
      dim,
      t,
      0.0,
      NodeLabel(i, dim, t) + ": projection on the " + EntityName(dim) + " failed" +
        (problem.empty() ? "" : " (" + problem + ")"));
    return;
  }
  node.Parameters[0] = q[0];
  node.Parameters[1] = q[1];
  ++v.Report.Reprojected;
  v.Report.MaximumDistance = std::max(v.Report.MaximumDistance, distance);
  if (!(distance <= v.Tolerance))
  {
    std::ostringstream m;
    m << NodeLabel(i, dim, t) << ": node is " << distance << " away from the " << EntityName(dim)
      << " even after projection";
    if (!problem.empty())
    {
      m << " (" << problem << ")";
    }
    v.Issues.Add(i, dim, t, distance, m.str());
  }
  else if (outsideFace)
  {
    std::ostringstream m;
    m << NodeLabel(i, dim, t) << ": projected to (u,v)=(" << q[0] << ", " << q[1]
      << "), on the surface but outside the trimmed face";
    v.Issues.Warn(i, dim, t, distance, m.str());
  }
}

// All checks of one node, in order: dimension and tag, then by dimension.
void ValidateNode(const NodeInput& node,
  Validation& v,
  bool parametersMissing,
  InvalidParameterPolicy policy)
{
  if (!CheckDimensionAndTag(node, v) || node.Dimension == 3)
  {
    return; // volume nodes carry no geometry
  }
  if (node.Dimension == 0)
  {
    CheckVertexNode(node, v);
    return;
  }
  std::string problem;
  if (!parametersMissing)
  {
    double given = 0.0;
    if (CheckStoredParameters(node, v, problem, given))
    {
      return;
    }
    if (policy == InvalidParameterPolicy::Fail)
    {
      v.Report.MaximumDistance = std::max(v.Report.MaximumDistance, given);
      v.Issues.Add(node.Index,
        node.Dimension,
        node.Tag,
        given,
        NodeLabel(node.Index, node.Dimension, node.Tag) + ": " + problem);
      return;
    }
  }
  ReprojectNode(node, v, parametersMissing, problem);
}

} // namespace

NodeClassificationReport ValidateNodeClassification(const GeometryModel& model,
  const double* points,
  long long numberOfNodes,
  const int* dimension,
  const int* tag,
  double* parameters,
  bool parametersMissing,
  InvalidParameterPolicy policy,
  double relativeTolerance)
{
  NodeClassificationReport report;
  Collector issues(report);
  report.Tolerance = relativeTolerance * model.ModelSize();
  Validation validation{ model,
    report.Tolerance,
    { model.NumberOfEntities(0),
      model.NumberOfEntities(1),
      model.NumberOfEntities(2),
      model.NumberOfEntities(3) },
    report,
    issues };
  for (long long i = 0; i < numberOfNodes; ++i)
  {
    const NodeInput node{ i, dimension[i], tag[i], points + 3 * i, parameters + 2 * i };
    ValidateNode(node, validation, parametersMissing, policy);
  }
  return report;
}

} // namespace hcs
