#include "hcsCurveBracket.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hcs
{

CurveBrackets CurveBrackets::Build(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const GeometryModel& geometry,
  const std::vector<long long>& nodes)
{
  CurveBrackets brackets;
  const long long count = mesh.NumberOfNodes();
  std::vector<std::vector<Neighbour>> lists(static_cast<std::size_t>(count));
  const double tolerance = 1e-6 * geometry.ModelSize();
  for (const long long n : nodes)
  {
    const auto i = static_cast<std::size_t>(n);
    if (mesh.NodeDimension[i] != 1)
    {
      continue;
    }
    const int tag = mesh.NodeTag[i];
    const ParameterRange range = geometry.CurveRange(tag);
    std::vector<Neighbour>& list = lists[i];
    for (long long k = topology.NodeCellOffsets[i]; k < topology.NodeCellOffsets[i + 1]; ++k)
    {
      const auto cell = static_cast<std::size_t>(topology.NodeCells[static_cast<std::size_t>(k)]);
      const int local = topology.NodeLocalIndex[static_cast<std::size_t>(k)];
      const long long* cellNodes = mesh.CellConnectivity.data() + mesh.CellOffsets[cell];
      int edgeCount = 0;
      const int(*edges)[2] = ElementEdges(mesh.CellTypes[cell], edgeCount);
      for (int e = 0; e < edgeCount; ++e)
      {
        if (edges[e][0] != local && edges[e][1] != local)
        {
          continue;
        }
        const long long m = cellNodes[edges[e][0] == local ? edges[e][1] : edges[e][0]];
        const auto j = static_cast<std::size_t>(m);
        Neighbour neighbour;
        if (mesh.NodeDimension[j] == 1 && mesh.NodeTag[j] == tag)
        {
          neighbour.Node = m;
        }
        else if (mesh.NodeDimension[j] == 0)
        {
          // A vertex is a neighbour along the curve only if it is an end of the edge.
          const double* x = mesh.Points.data() + 3 * m;
          bool end = false;
          for (const double t : { range.Min, range.Max })
          {
            double p[3];
            geometry.CurveD2(tag, t, p, nullptr, nullptr);
            if (std::hypot(p[0] - x[0], p[1] - x[1], p[2] - x[2]) <= tolerance)
            {
              neighbour.Parameter = t;
              end = true;
              break;
            }
          }
          if (!end)
          {
            continue;
          }
        }
        else
        {
          continue;
        }
        const bool known = std::any_of(list.begin(),
          list.end(),
          [&](const Neighbour& other)
          { return other.Node == neighbour.Node && other.Parameter == neighbour.Parameter; });
        if (!known)
        {
          list.push_back(neighbour);
        }
      }
    }
  }
  brackets.Offsets_.assign(static_cast<std::size_t>(count) + 1, 0);
  for (long long n = 0; n < count; ++n)
  {
    const auto i = static_cast<std::size_t>(n);
    brackets.Offsets_[i + 1] = brackets.Offsets_[i] + static_cast<long long>(lists[i].size());
    brackets.Neighbours_.insert(brackets.Neighbours_.end(), lists[i].begin(), lists[i].end());
  }
  return brackets;
}

ParameterRange CurveBrackets::Bracket(long long n,
  double t,
  const double* nodeParameters,
  const ParameterRange& edge,
  double margin) const
{
  const auto i = static_cast<std::size_t>(n);
  if (i + 1 >= Offsets_.size())
  {
    return edge;
  }
  const double period = edge.Max - edge.Min;
  const bool periodic = edge.Periodic && period > 0.0;
  double below = -std::numeric_limits<double>::infinity();
  double above = std::numeric_limits<double>::infinity();
  for (long long k = Offsets_[i]; k < Offsets_[i + 1]; ++k)
  {
    const Neighbour& neighbour = Neighbours_[static_cast<std::size_t>(k)];
    const double tn =
      neighbour.Node >= 0 ? nodeParameters[2 * neighbour.Node] : neighbour.Parameter;
    double d = tn - t;
    if (periodic)
    {
      d = std::remainder(d, period); // the nearer way round
    }
    if (d > 0.0)
    {
      above = std::min(above, t + d);
    }
    else if (d < 0.0)
    {
      below = std::max(below, t + d);
    }
  }
  if (!std::isfinite(below) || !std::isfinite(above))
  {
    return edge;
  }
  ParameterRange range;
  range.Min = below + margin * (t - below);
  range.Max = above - margin * (above - t);
  if (!periodic)
  {
    range.Min = std::max(range.Min, edge.Min);
    range.Max = std::min(range.Max, edge.Max);
  }
  range.Periodic = false;
  return range;
}

} // namespace hcs
