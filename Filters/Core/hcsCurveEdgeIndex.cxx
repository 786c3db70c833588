#include "hcsCurveEdgeIndex.h"

#include "hcsNodeClassification.h"

#include <algorithm>
#include <cmath>

namespace hcs
{

namespace
{
double Distance(const double* a, const double* b)
{
  return std::sqrt(
    (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}
} // namespace

CurveEdgeIndex CurveEdgeIndex::Build(const GeometryModel& geometry,
  const double* points,
  long long numberOfNodes,
  const int* dimension,
  const int* tag,
  const double* parameters,
  double tolerance)
{
  const int curves = geometry.NumberOfEntities(1);
  // Nodes on each curve with their parameters.
  std::vector<std::vector<std::pair<double, long long>>> along(
    static_cast<std::size_t>(curves) + 1);
  std::vector<long long> vertexNodes;
  for (long long n = 0; n < numberOfNodes; ++n)
  {
    if (dimension[n] == 1 && tag[n] >= 1 && tag[n] <= curves)
    {
      const ParameterRange range = geometry.CurveRange(tag[n]);
      along[static_cast<std::size_t>(tag[n])].emplace_back(
        WrapParameter(range, parameters[2 * n]), n);
    }
    else if (dimension[n] == 0)
    {
      vertexNodes.push_back(n);
    }
  }
  CurveEdgeIndex index;
  for (int c = 1; c <= curves; ++c)
  {
    auto& list = along[static_cast<std::size_t>(c)];
    const ParameterRange range = geometry.CurveRange(c);
    double start[3];
    double end[3];
    geometry.CurveD2(c, range.Min, start, nullptr, nullptr);
    geometry.CurveD2(c, range.Max, end, nullptr, nullptr);
    for (const long long v : vertexNodes)
    {
      const double* x = points + 3 * v;
      if (Distance(x, start) <= tolerance)
      {
        list.emplace_back(range.Min, v);
      }
      // A periodic curve's end is its start: the vertex appears once, the order is cyclic.
      if (!range.Periodic && Distance(x, end) <= tolerance)
      {
        list.emplace_back(range.Max, v);
      }
    }
    std::sort(list.begin(), list.end());
    auto add = [&](const std::pair<double, long long>& first,
                 double t1,
                 const std::pair<double, long long>& second,
                 double t2)
    {
      if (first.second == second.second)
      {
        return; // a degenerated curve: both ends on one vertex
      }
      const bool ordered = first.second < second.second;
      Entry entry{ c, ordered ? t1 : t2, ordered ? t2 : t1 };
      index.Pairs_.emplace(std::make_pair(std::min(first.second, second.second),
                             std::max(first.second, second.second)),
        entry);
    };
    for (std::size_t i = 0; i + 1 < list.size(); ++i)
    {
      add(list[i], list[i].first, list[i + 1], list[i + 1].first);
    }
    if (range.Periodic && list.size() >= 2)
    {
      const double period = range.Max - range.Min;
      add(list.back(), list.back().first, list.front(), list.front().first + period);
    }
  }
  return index;
}

std::vector<CurveEdge> CurveEdgeIndex::Find(long long a, long long b) const
{
  std::vector<CurveEdge> found;
  const auto key = std::make_pair(std::min(a, b), std::max(a, b));
  const auto range = Pairs_.equal_range(key);
  for (auto it = range.first; it != range.second; ++it)
  {
    const Entry& entry = it->second;
    CurveEdge edge;
    edge.Curve = entry.Curve;
    edge.First = a < b ? entry.Low : entry.High;
    edge.Second = a < b ? entry.High : entry.Low;
    found.push_back(edge);
  }
  return found;
}

} // namespace hcs
