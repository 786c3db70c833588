#include "hcsNodeClassification.h"

#include <algorithm>
#include <cmath>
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

private:
  NodeClassificationReport& Report;
};

std::string NodeLabel(long long node, int dim, int tag)
{
  std::ostringstream s;
  s << "node " << node << " (" << EntityName(dim) << " " << tag << ")";
  return s.str();
}

} // namespace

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
    double given = 0.0;
    if (!parametersMissing)
    {
      double p[3];
      if (dim == 1)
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
        }
      }
      else
      {
        const ParameterRange ru = model.SurfaceURange(t);
        const ParameterRange rv = model.SurfaceVRange(t);
        if (!ParameterInRange(ru, par[0], RangeSlack(ru)) ||
            !ParameterInRange(rv, par[1], RangeSlack(rv)))
        {
          std::ostringstream m;
          m << "parameters (u,v)=(" << par[0] << ", " << par[1] << ") are outside the face's UV"
            << " bounds [" << ru.Min << ", " << ru.Max << "]x[" << rv.Min << ", " << rv.Max << "]";
          problem = m.str();
        }
        else if (!model.SurfaceContains(t, par[0], par[1]))
        {
          std::ostringstream m;
          m << "parameters (u,v)=(" << par[0] << ", " << par[1] << ") are outside the trimmed face";
          problem = m.str();
        }
        else
        {
          model.SurfaceD2(t, par[0], par[1], p, nullptr, nullptr, nullptr, nullptr, nullptr);
        }
      }
      if (problem.empty())
      {
        given = Distance(x, p);
        if (given <= tolerance)
        {
          report.MaximumDistance = std::max(report.MaximumDistance, given);
          continue;
        }
        std::ostringstream m;
        m << "its parameters evaluate to a point " << given << " away from the node";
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
    double distance = 0.0;
    bool ok = false;
    double q[2] = { 0.0, 0.0 };
    if (dim == 1)
    {
      ok = model.ProjectOnCurve(t, x, q[0], distance);
    }
    else
    {
      ok = model.ProjectOnSurface(t, x, q[0], q[1], distance);
    }
    if (!ok || !std::isfinite(distance))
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
  }
  return report;
}

} // namespace hcs
