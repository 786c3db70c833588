#include "hcsCurveBracket.h"

#include "hcsLagrangeTopology.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hcs
{

namespace
{
// |b - a| along the edge, the nearer way round on a periodic one.
double Gap(const ParameterRange& range, double a, double b)
{
  const double period = range.Max - range.Min;
  return std::abs(range.Periodic && period > 0.0 ? std::remainder(b - a, period) : b - a);
}
} // namespace

void CurveBrackets::AddOnce(std::vector<Neighbour>& list, const Neighbour& neighbour)
{
  const bool known = std::any_of(list.begin(),
    list.end(),
    [&](const Neighbour& other)
    { return other.Node == neighbour.Node && other.Parameter == neighbour.Parameter; });
  if (!known)
  {
    list.push_back(neighbour);
  }
}

CurveBrackets CurveBrackets::Build(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const GeometryModel& geometry,
  const std::vector<long long>& nodes)
{
  CurveBrackets brackets;
  const long long count = mesh.NumberOfNodes();
  std::vector<std::vector<Neighbour>> lists(static_cast<std::size_t>(count));
  // Generous: a vertex of an imported model may lie its (OCCT) tolerance away from the curve's
  // end, far more than 1e-6 of the model size; a vertex joined to the node by a mesh edge and
  // this close to an end is that end.
  const double tolerance = 1e-4 * geometry.ModelSize();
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
    auto addNeighbour = [&](long long m)
    {
      const auto j = static_cast<std::size_t>(m);
      if (mesh.NodeDimension[j] == 1 && mesh.NodeTag[j] == tag)
      {
        Neighbour neighbour;
        neighbour.Node = m;
        neighbour.InputGap = Gap(range, mesh.NodeParameters[2 * j], mesh.NodeParameters[2 * i]);
        AddOnce(list, neighbour);
      }
      else if (mesh.NodeDimension[j] == 0)
      {
        // A vertex is a neighbour along the curve only at an end of the edge; the vertex of a
        // closed edge is at both ends, and counts once per end.
        const double* x = mesh.Points.data() + 3 * m;
        for (const double t : { range.Min, range.Max })
        {
          double p[3];
          geometry.CurveD2(tag, t, p, nullptr, nullptr);
          if (std::hypot(p[0] - x[0], p[1] - x[1], p[2] - x[2]) <= tolerance)
          {
            Neighbour neighbour;
            neighbour.Parameter = t;
            neighbour.InputGap = Gap(range, t, mesh.NodeParameters[2 * i]);
            AddOnce(list, neighbour);
          }
        }
      }
    };
    for (long long k = topology.NodeCellOffsets[i]; k < topology.NodeCellOffsets[i + 1]; ++k)
    {
      const auto cell = static_cast<std::size_t>(topology.NodeCells[static_cast<std::size_t>(k)]);
      const int local = topology.NodeLocalIndex[static_cast<std::size_t>(k)];
      const long long* cellNodes = mesh.CellConnectivity.data() + mesh.CellOffsets[cell];
      // Neighbours along the cell's edges: consecutive nodes of each edge's chain (its two
      // vertices for a linear cell; vertex, edge nodes, vertex for a Lagrange cell).
      const LagrangeTopology& shape = LagrangeTopology::Get(mesh.CellTypes[cell],
        CellOrder(mesh.CellTypes[cell], mesh.CellOffsets[cell + 1] - mesh.CellOffsets[cell]));
      for (int e = 0; e < shape.NumberOfEdges(); ++e)
      {
        const std::vector<int>& chain = shape.EdgeChain(e);
        const auto at = std::find(chain.begin(), chain.end(), local);
        if (at == chain.end())
        {
          continue;
        }
        for (const int side : { -1, 1 })
        {
          if ((side < 0 && at == chain.begin()) || (side > 0 && at + 1 == chain.end()))
          {
            continue;
          }
          addNeighbour(cellNodes[*(at + side)]);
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
  double margin,
  double floor) const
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
  double gapBelow = 0.0;
  double gapAbove = 0.0;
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
    if (d > 0.0 && t + d < above)
    {
      above = t + d;
      gapAbove = neighbour.InputGap;
    }
    else if (d < 0.0 && t + d > below)
    {
      below = t + d;
      gapBelow = neighbour.InputGap;
    }
  }
  const long long neighbours = Offsets_[i + 1] - Offsets_[i];
  if (!std::isfinite(below) && !std::isfinite(above))
  {
    return edge; // no neighbour known at all
  }
  if (!std::isfinite(below) || !std::isfinite(above))
  {
    // Neighbours on one side only. With two or more, the node was carried past its neighbour
    // (a swapped input): leave it free to travel back. With a single one, the other side's
    // neighbour was not recognised: the edge's end bounds that side.
    if (neighbours >= 2 || periodic)
    {
      return edge;
    }
  }
  ParameterRange range;
  // Strictly inside, and never closer to a neighbour than `floor` of their input gap: the
  // margin alone lets a node pulled towards its neighbour close 99 % of the gap visit after
  // visit, onto the neighbour's parameter to the last digit (a degenerate cell that no later
  // visit can open). A node already closer may move away only.
  range.Min = std::isfinite(below)
                ? std::min(t, below + std::max(margin * (t - below), floor * gapBelow))
                : edge.Min;
  range.Max = std::isfinite(above)
                ? std::max(t, above - std::max(margin * (above - t), floor * gapAbove))
                : edge.Max;
  if (!periodic)
  {
    range.Min = std::max(range.Min, edge.Min);
    range.Max = std::min(range.Max, edge.Max);
  }
  range.Periodic = false;
  return range;
}

} // namespace hcs
