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

// Slack on parameter ranges: gmsh and OCCT store end parameters with round-off, and a node on
// the very end of an edge must not be rejected for 1e-15 of overshoot. Relative to the range
// width, and at least an absolute parametric confusion.
double RangeSlack(const ParameterRange& r)
{
  return std::max(1e-9, 1e-7 * std::abs(r.Max - r.Min));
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
  const double tolerance = relativeTolerance * model.ModelSize();
  report.Tolerance = tolerance;
  const int counts[4] = { model.NumberOfEntities(0),
    model.NumberOfEntities(1),
    model.NumberOfEntities(2),
    model.NumberOfEntities(3) };

  for (long long i = 0; i < numberOfNodes; ++i)
  {
    const int dim = dimension[i];
    const int t = tag[i];
    const double* x = points + 3 * i;
    double* par = parameters + 2 * i;
    if (dim < 0 || dim > 3)
    {
      std::ostringstream m;
      m << "node " << i << ": CAD entity dimension " << dim << " is not 0..3";
      issues.Add(i, dim, t, 0.0, m.str());
      continue;
    }
    // Volume nodes carry no geometry; their tag can only be checked when the model has solids
    // (a surface-only model meshed in 3D has no TopAbs_SOLID to refer to).
    const bool checkTag = dim < 3 || counts[3] > 0;
    if (checkTag && (t < 1 || t > counts[dim]))
    {
      std::ostringstream m;
      m << NodeLabel(i, dim, t) << ": tag " << t << " is not in 1.." << counts[dim]
        << " (the model has " << counts[dim] << " " << EntityName(dim) << " entities)";
      issues.Add(i, dim, t, 0.0, m.str());
      continue;
    }
    if (dim == 3)
    {
      continue;
    }
    if (dim == 0)
    {
      double p[3];
      model.VertexPoint(t, p);
      const double d = Distance(x, p);
      report.MaximumDistance = std::max(report.MaximumDistance, d);
      if (!(d <= tolerance))
      {
        std::ostringstream m;
        m << NodeLabel(i, dim, t) << ": node is " << d << " away from its CAD vertex";
        issues.Add(i, dim, t, d, m.str());
      }
      continue;
    }

    // Curve or surface node: check the given parameters, unless there are none.
    std::string problem;
    if (!parametersMissing)
    {
      bool evaluated = false;
      bool outsideFace = false;
      double p[3];
      if (!std::isfinite(par[0]) || !std::isfinite(par[1]))
      {
        problem = "its parameters are not finite";
      }
      else if (dim == 1)
      {
        const ParameterRange r = model.CurveRange(t);
        if (!ParameterInRange(r, par[0], RangeSlack(r)))
        {
          std::ostringstream m;
          m << "parameter t=" << par[0] << " is outside the edge range [" << r.Min << ", " << r.Max
            << "]";
          problem = m.str();
        }
        else
        {
          model.CurveD2(t, par[0], p, nullptr, nullptr);
          evaluated = true;
        }
      }
      else
      {
        // Outside the trimmed face is checked but only a warning (see the header); the distance
        // to the surface point decides whether the parameters belong to the node.
        const ParameterRange ru = model.SurfaceURange(t);
        const ParameterRange rv = model.SurfaceVRange(t);
        outsideFace = !ParameterInRange(ru, par[0], RangeSlack(ru)) ||
                      !ParameterInRange(rv, par[1], RangeSlack(rv)) ||
                      !model.SurfaceContains(t, par[0], par[1]);
        model.SurfaceD2(t, par[0], par[1], p, nullptr, nullptr, nullptr, nullptr, nullptr);
        evaluated = true;
      }
      double given = 0.0;
      if (evaluated)
      {
        given = Distance(x, p);
        if (given <= tolerance)
        {
          report.MaximumDistance = std::max(report.MaximumDistance, given);
          if (outsideFace)
          {
            std::ostringstream m;
            m << NodeLabel(i, dim, t) << ": (u,v)=(" << par[0] << ", " << par[1]
              << ") is on the surface but outside the trimmed face";
            issues.Warn(i, dim, t, given, m.str());
          }
          continue;
        }
        std::ostringstream m;
        m << "its parameters " << (dim == 1 ? "t=" : "(u,v)=") << par[0];
        if (dim == 2)
        {
          m << ", " << par[1];
        }
        m << " evaluate to a point " << given << " away from the node";
        problem = m.str();
      }
      if (policy == InvalidParameterPolicy::Fail)
      {
        report.MaximumDistance = std::max(report.MaximumDistance, given);
        issues.Add(i, dim, t, given, NodeLabel(i, dim, t) + ": " + problem);
        continue;
      }
    }

    // Reproject (policy, or no parameters at all).
    double distance = std::numeric_limits<double>::infinity();
    double q[2] = { 0.0, 0.0 };
    bool outsideFace = false;
    if (dim == 1)
    {
      if (!model.ProjectOnCurve(t, x, q[0], distance))
      {
        distance = std::numeric_limits<double>::infinity();
      }
    }
    else
    {
      if (!model.ProjectOnSurface(t, x, q[0], q[1], distance))
      {
        distance = std::numeric_limits<double>::infinity();
      }
      if (!(distance <= tolerance))
      {
        // The node may be on the surface but outside the trimmed face (tangled input): the
        // trimmed projection then lands on the face boundary, the nearest point of the surface
        // is beyond it. Newton from the boundary foot, and from the given parameters.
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
          if (ProjectOnUntrimmedSurface(model, t, x, a, b, d) && d < distance)
          {
            q[0] = a;
            q[1] = b;
            distance = d;
            outsideFace = true;
          }
        }
      }
    }
    if (!std::isfinite(distance))
    {
      issues.Add(i,
        dim,
        t,
        0.0,
        NodeLabel(i, dim, t) + ": projection on the " + EntityName(dim) + " failed" +
          (problem.empty() ? "" : " (" + problem + ")"));
      continue;
    }
    par[0] = q[0];
    par[1] = q[1];
    ++report.Reprojected;
    report.MaximumDistance = std::max(report.MaximumDistance, distance);
    if (!(distance <= tolerance))
    {
      std::ostringstream m;
      m << NodeLabel(i, dim, t) << ": node is " << distance << " away from the " << EntityName(dim)
        << " even after projection";
      if (!problem.empty())
      {
        m << " (" << problem << ")";
      }
      issues.Add(i, dim, t, distance, m.str());
    }
    else if (outsideFace)
    {
      std::ostringstream m;
      m << NodeLabel(i, dim, t) << ": projected to (u,v)=(" << q[0] << ", " << q[1]
        << "), on the surface but outside the trimmed face";
      issues.Warn(i, dim, t, distance, m.str());
    }
  }
  return report;
}

} // namespace hcs
