#include "hcsTangleRescue.h"

#include "hcsLagrangeTopology.h"
#include "hcsNodeClassification.h"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <map>
#include <utility>

namespace hcs
{

namespace
{

bool IsLinearCell(const SmoothingMesh& mesh, std::size_t c)
{
  return mesh.CellOffsets[c + 1] - mesh.CellOffsets[c] == ElementNodeCount(mesh.CellTypes[c]);
}

void SortUnique(std::vector<long long>& list)
{
  std::sort(list.begin(), list.end());
  list.erase(std::unique(list.begin(), list.end()), list.end());
}

// The nodes joined to node n by an edge of one of its cells.
std::vector<long long> EdgeNeighbours(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  long long n)
{
  std::vector<long long> neighbours;
  const auto i = static_cast<std::size_t>(n);
  for (long long k = topology.NodeCellOffsets[i]; k < topology.NodeCellOffsets[i + 1]; ++k)
  {
    const auto cell = static_cast<std::size_t>(topology.NodeCells[static_cast<std::size_t>(k)]);
    const int local = topology.NodeLocalIndex[static_cast<std::size_t>(k)];
    const long long* nodes = mesh.CellConnectivity.data() + mesh.CellOffsets[cell];
    int count = 0;
    const int(*edges)[2] = ElementEdges(mesh.CellTypes[cell], count);
    for (int e = 0; e < count; ++e)
    {
      if (edges[e][0] == local || edges[e][1] == local)
      {
        neighbours.push_back(nodes[edges[e][0] == local ? edges[e][1] : edges[e][0]]);
      }
    }
  }
  SortUnique(neighbours);
  return neighbours;
}

// The corners joined to surface node n by an edge of a boundary facet (a face of one of its
// cells in no other cell) whose corners all lie on n's face or its curves and vertices. Every
// cell holding a facet with corner n is a cell of n, so the facet's count over n's cells says
// whether it is on the boundary.
std::vector<long long> FacetNeighbours(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  long long n)
{
  const auto i = static_cast<std::size_t>(n);
  const int tag = mesh.NodeTag[i];
  std::map<std::array<long long, 4>, std::pair<int, std::array<long long, 2>>> facets;
  for (long long k = topology.NodeCellOffsets[i]; k < topology.NodeCellOffsets[i + 1]; ++k)
  {
    const auto cell = static_cast<std::size_t>(topology.NodeCells[static_cast<std::size_t>(k)]);
    const int local = topology.NodeLocalIndex[static_cast<std::size_t>(k)];
    const long long* nodes = mesh.CellConnectivity.data() + mesh.CellOffsets[cell];
    for (const LinearFace& face : LinearElementFaces(mesh.CellTypes[cell]))
    {
      std::array<long long, 4> key = { -1, -1, -1, -1 };
      int at = -1;
      bool onFace = true;
      for (int v = 0; v < face.Count; ++v)
      {
        const int a = face.Vertices[static_cast<std::size_t>(v)];
        const auto m = static_cast<std::size_t>(nodes[a]);
        key[static_cast<std::size_t>(v)] = nodes[a];
        at = a == local ? v : at;
        onFace = onFace && (mesh.NodeDimension[m] <= 1 ||
                             (mesh.NodeDimension[m] == 2 && mesh.NodeTag[m] == tag));
      }
      if (at < 0 || !onFace)
      {
        continue;
      }
      const std::array<long long, 2> sides = { key[static_cast<std::size_t>((at + 1) % face.Count)],
        key[static_cast<std::size_t>((at + face.Count - 1) % face.Count)] };
      std::sort(key.begin(), key.end());
      auto& entry = facets[key];
      entry.first += 1;
      entry.second = sides;
    }
  }
  std::vector<long long> neighbours;
  for (const auto& facet : facets)
  {
    if (facet.second.first == 1)
    {
      neighbours.push_back(facet.second.second[0]);
      neighbours.push_back(facet.second.second[1]);
    }
  }
  SortUnique(neighbours);
  return neighbours;
}

// The free nodes that reach a fixed neighbour with a value through free nodes: the others
// (a group with no fixed neighbour, e.g. every projection failed) would make the system
// singular, and stay where they are, as fixed nodes do.
std::vector<unsigned char> Anchored(const std::vector<std::vector<long long>>& neighbours,
  const std::vector<int>& slot,
  const std::function<bool(long long, double*)>& fixedValue)
{
  std::vector<unsigned char> anchored(neighbours.size(), 0);
  std::vector<std::size_t> front;
  double x[3];
  for (std::size_t r = 0; r < neighbours.size(); ++r)
  {
    for (const long long m : neighbours[r])
    {
      if (anchored[r] == 0 && slot[static_cast<std::size_t>(m)] < 0 && fixedValue(m, x))
      {
        anchored[r] = 1;
        front.push_back(r);
      }
    }
  }
  while (!front.empty())
  {
    const std::size_t r = front.back();
    front.pop_back();
    for (const long long m : neighbours[r])
    {
      const int s = slot[static_cast<std::size_t>(m)];
      if (s >= 0 && anchored[static_cast<std::size_t>(s)] == 0)
      {
        anchored[static_cast<std::size_t>(s)] = 1;
        front.push_back(static_cast<std::size_t>(s));
      }
    }
  }
  return anchored;
}

// The convex-combination system of the free nodes: d_i x_i - sum_{j free} x_j = sum_{j fixed}
// x_j, d_i the number of neighbours with a value (a free node that is not anchored counts as
// fixed at its value). fixedValue(m, x) gives a fixed neighbour's value (false: the neighbour
// does not count). `values` holds the free nodes' current values on entry, their new ones on
// success; false when the solve failed (nothing is changed then).
bool SolveConvexCombination(const std::vector<std::vector<long long>>& neighbours,
  const std::vector<int>& slot,
  const std::function<bool(long long, double*)>& fixedValue,
  int components,
  std::vector<double>& values)
{
  const std::vector<unsigned char> anchored = Anchored(neighbours, slot, fixedValue);
  const auto size = static_cast<Eigen::Index>(neighbours.size());
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(size, components);
  for (Eigen::Index r = 0; r < size; ++r)
  {
    if (anchored[static_cast<std::size_t>(r)] == 0)
    {
      entries.emplace_back(r, r, 1.0);
      for (int k = 0; k < components; ++k)
      {
        rhs(r, k) = values[static_cast<std::size_t>(components * r + k)];
      }
      continue;
    }
    double degree = 0.0;
    double x[3];
    for (const long long m : neighbours[static_cast<std::size_t>(r)])
    {
      const int s = slot[static_cast<std::size_t>(m)];
      const bool free = s >= 0 && anchored[static_cast<std::size_t>(s)] != 0;
      if (free)
      {
        entries.emplace_back(r, s, -1.0);
      }
      else if (s >= 0 || fixedValue(m, x))
      {
        for (int k = 0; k < components; ++k)
        {
          rhs(r, k) += s >= 0 ? values[static_cast<std::size_t>(components * s + k)] : x[k];
        }
      }
      else
      {
        continue;
      }
      degree += 1.0;
    }
    entries.emplace_back(r, r, degree);
  }
  Eigen::SparseMatrix<double> A(size, size);
  A.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  if (solver.info() != Eigen::Success)
  {
    return false;
  }
  const Eigen::MatrixXd x = solver.solve(rhs);
  if (solver.info() != Eigen::Success || !x.allFinite())
  {
    return false;
  }
  for (Eigen::Index r = 0; r < size; ++r)
  {
    for (int k = 0; k < components; ++k)
    {
      values[static_cast<std::size_t>(components * r + k)] = x(r, k);
    }
  }
  return true;
}

// The representative of periodic parameter t nearest `reference`.
double Unwrap(const ParameterRange& range, double t, double reference)
{
  if (!range.Periodic)
  {
    return t;
  }
  const double period = range.Max - range.Min;
  return t - period * std::round((t - reference) / period);
}

} // namespace

std::vector<unsigned char> TanglePatchCells(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const std::vector<unsigned char>& cellValid,
  int rings)
{
  const auto cells = static_cast<std::size_t>(mesh.NumberOfCells());
  std::vector<unsigned char> inside(cells, 0);
  for (std::size_t c = 0; c < cells; ++c)
  {
    inside[c] = cellValid[c] == 0 ? 1 : 0;
  }
  for (int ring = 0; ring < rings; ++ring)
  {
    std::vector<unsigned char> grown = inside;
    for (std::size_t c = 0; c < cells; ++c)
    {
      if (inside[c] == 0)
      {
        continue;
      }
      for (long long a = mesh.CellOffsets[c]; a < mesh.CellOffsets[c + 1]; ++a)
      {
        const auto n = static_cast<std::size_t>(mesh.CellConnectivity[static_cast<std::size_t>(a)]);
        for (long long k = topology.NodeCellOffsets[n]; k < topology.NodeCellOffsets[n + 1]; ++k)
        {
          grown[static_cast<std::size_t>(topology.NodeCells[static_cast<std::size_t>(k)])] = 1;
        }
      }
    }
    inside.swap(grown);
  }
  return inside;
}

namespace
{

// The free nodes: movable, every cell around them inside the patch, and only linear cells there.
std::vector<long long> FreeNodes(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const std::vector<unsigned char>& patch,
  const std::vector<unsigned char>& movable)
{
  std::vector<long long> free;
  for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
  {
    const auto i = static_cast<std::size_t>(n);
    bool inside = movable[i] != 0 && topology.NodeCellOffsets[i] < topology.NodeCellOffsets[i + 1];
    for (long long k = topology.NodeCellOffsets[i]; inside && k < topology.NodeCellOffsets[i + 1];
         ++k)
    {
      const auto c = static_cast<std::size_t>(topology.NodeCells[static_cast<std::size_t>(k)]);
      inside = patch[c] != 0 && IsLinearCell(mesh, c);
    }
    if (inside)
    {
      free.push_back(n);
    }
  }
  return free;
}

// Places the free nodes of face `tag` in (u, v) (see the header); returns how many moved.
long long EmbedFace(SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const GeometryModel& geometry,
  int tag,
  const std::vector<long long>& free)
{
  const ParameterRange ranges[2] = { geometry.SurfaceURange(tag), geometry.SurfaceVRange(tag) };
  std::vector<int> slot(static_cast<std::size_t>(mesh.NumberOfNodes()), -1);
  std::vector<std::vector<long long>> neighbours(free.size());
  std::vector<double> values(2 * free.size());
  const double* reference = mesh.NodeParameters.data() + 2 * free.front();
  for (std::size_t r = 0; r < free.size(); ++r)
  {
    slot[static_cast<std::size_t>(free[r])] = static_cast<int>(r);
    neighbours[r] = mesh.Dimension == 3 ? FacetNeighbours(mesh, topology, free[r])
                                        : EdgeNeighbours(mesh, topology, free[r]);
    for (int k = 0; k < 2; ++k)
    {
      values[2 * r + k] = Unwrap(ranges[k], mesh.NodeParameters[2 * free[r] + k], reference[k]);
    }
  }
  std::map<long long, std::pair<bool, std::array<double, 2>>> projected;
  auto fixedValue = [&](long long m, double* uv)
  {
    const auto j = static_cast<std::size_t>(m);
    std::array<double, 2> q = { mesh.NodeParameters[2 * j], mesh.NodeParameters[2 * j + 1] };
    bool usable = true;
    if (mesh.NodeDimension[j] != 2 || mesh.NodeTag[j] != tag)
    {
      auto found = projected.find(m);
      if (found == projected.end())
      {
        double distance = 0.0;
        const bool ok =
          geometry.ProjectOnSurface(tag, mesh.Points.data() + 3 * m, q[0], q[1], distance);
        found = projected.emplace(m, std::make_pair(ok, q)).first;
      }
      usable = found->second.first;
      q = found->second.second;
    }
    uv[0] = Unwrap(ranges[0], q[0], reference[0]);
    uv[1] = Unwrap(ranges[1], q[1], reference[1]);
    return usable;
  };
  if (!SolveConvexCombination(neighbours, slot, fixedValue, 2, values))
  {
    return 0;
  }
  long long moved = 0;
  for (std::size_t r = 0; r < free.size(); ++r)
  {
    const double u = WrapParameter(ranges[0], values[2 * r]);
    const double v = WrapParameter(ranges[1], values[2 * r + 1]);
    const auto n = static_cast<std::size_t>(free[r]);
    if ((u == mesh.NodeParameters[2 * n] && v == mesh.NodeParameters[2 * n + 1]) ||
        !geometry.SurfaceContains(tag, u, v))
    {
      continue;
    }
    mesh.NodeParameters[2 * n] = u;
    mesh.NodeParameters[2 * n + 1] = v;
    geometry.SurfaceD2(
      tag, u, v, mesh.Points.data() + 3 * n, nullptr, nullptr, nullptr, nullptr, nullptr);
    ++moved;
  }
  return moved;
}

// Places the free nodes of curve `tag` in t, each at the mean of its neighbours along the curve
// (curve nodes of the curve joined to it by a cell edge, and the CAD vertices at its ends);
// returns how many moved.
long long EmbedCurve(SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const GeometryModel& geometry,
  int tag,
  const std::vector<long long>& free)
{
  const ParameterRange range = geometry.CurveRange(tag);
  const double reference = mesh.NodeParameters[2 * free.front()];
  const double tolerance = 1e-4 * geometry.ModelSize(); // as hcsCurveBracket.cxx
  std::vector<int> slot(static_cast<std::size_t>(mesh.NumberOfNodes()), -1);
  std::vector<std::vector<long long>> neighbours(free.size());
  std::vector<double> values(free.size());
  for (std::size_t r = 0; r < free.size(); ++r)
  {
    slot[static_cast<std::size_t>(free[r])] = static_cast<int>(r);
    for (const long long m : EdgeNeighbours(mesh, topology, free[r]))
    {
      const auto j = static_cast<std::size_t>(m);
      if ((mesh.NodeDimension[j] == 1 && mesh.NodeTag[j] == tag) || mesh.NodeDimension[j] == 0)
      {
        neighbours[r].push_back(m);
      }
    }
    values[r] = Unwrap(range, mesh.NodeParameters[2 * free[r]], reference);
  }
  auto fixedValue = [&](long long m, double* t)
  {
    const auto j = static_cast<std::size_t>(m);
    if (mesh.NodeDimension[j] == 1)
    {
      t[0] = Unwrap(range, mesh.NodeParameters[2 * j], reference);
      return true;
    }
    // A CAD vertex counts at the end of the edge it coincides with (the nearer one to the
    // reference for a closed edge); a vertex at neither end is no neighbour along the curve.
    const double* x = mesh.Points.data() + 3 * m;
    bool found = false;
    for (const double end : { range.Min, range.Max })
    {
      double p[3];
      geometry.CurveD2(tag, end, p, nullptr, nullptr);
      const double e = Unwrap(range, end, reference);
      if (std::hypot(p[0] - x[0], p[1] - x[1], p[2] - x[2]) <= tolerance &&
          (!found || std::abs(e - reference) < std::abs(t[0] - reference)))
      {
        t[0] = e;
        found = true;
      }
    }
    return found;
  };
  if (!SolveConvexCombination(neighbours, slot, fixedValue, 1, values))
  {
    return 0;
  }
  long long moved = 0;
  for (std::size_t r = 0; r < free.size(); ++r)
  {
    const auto n = static_cast<std::size_t>(free[r]);
    const double t = WrapParameter(range, values[r]);
    if (t == mesh.NodeParameters[2 * n] || (!range.Periodic && (t < range.Min || t > range.Max)))
    {
      continue;
    }
    mesh.NodeParameters[2 * n] = t;
    geometry.CurveD2(tag, t, mesh.Points.data() + 3 * n, nullptr, nullptr);
    ++moved;
  }
  return moved;
}

// Places the free nodes in xyz; returns how many moved.
long long EmbedInSpace(SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const std::vector<long long>& free)
{
  if (free.empty())
  {
    return 0;
  }
  std::vector<int> slot(static_cast<std::size_t>(mesh.NumberOfNodes()), -1);
  std::vector<std::vector<long long>> neighbours(free.size());
  std::vector<double> values(3 * free.size());
  for (std::size_t r = 0; r < free.size(); ++r)
  {
    slot[static_cast<std::size_t>(free[r])] = static_cast<int>(r);
    neighbours[r] = EdgeNeighbours(mesh, topology, free[r]);
    std::copy_n(mesh.Points.data() + 3 * free[r], 3, values.data() + 3 * r);
  }
  auto fixedValue = [&](long long m, double* x)
  {
    std::copy_n(mesh.Points.data() + 3 * m, 3, x);
    return true;
  };
  if (!SolveConvexCombination(neighbours, slot, fixedValue, 3, values))
  {
    return 0;
  }
  long long moved = 0;
  for (std::size_t r = 0; r < free.size(); ++r)
  {
    double* point = mesh.Points.data() + 3 * free[r];
    moved += std::equal(point, point + 3, values.data() + 3 * r) ? 0 : 1;
    std::copy_n(values.data() + 3 * r, 3, point);
  }
  return moved;
}

} // namespace

TangleRescueReport RescueTangle(SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const GeometryModel* geometry,
  const std::vector<unsigned char>& cellValid,
  const std::vector<unsigned char>& movable,
  const TangleRescueOptions& options)
{
  TangleRescueReport report;
  const std::vector<unsigned char> patch =
    TanglePatchCells(mesh, topology, cellValid, std::max(1, options.Rings));
  report.PatchCells = std::count(patch.begin(), patch.end(), static_cast<unsigned char>(1));
  const int faces = geometry != nullptr ? geometry->NumberOfEntities(2) : 0;
  // Free nodes on a face (in (u, v)), by face, and the others (in xyz).
  std::map<int, std::vector<long long>> onCurve;
  std::map<int, std::vector<long long>> onFace;
  std::vector<long long> inSpace;
  for (const long long n : FreeNodes(mesh, topology, patch, movable))
  {
    const auto i = static_cast<std::size_t>(n);
    const bool face =
      mesh.NodeDimension[i] == 2 && mesh.NodeTag[i] >= 1 && mesh.NodeTag[i] <= faces;
    if (mesh.NodeDimension[i] == 1 && geometry != nullptr)
    {
      onCurve[mesh.NodeTag[i]].push_back(n);
    }
    else if (face)
    {
      onFace[mesh.NodeTag[i]].push_back(n);
    }
    else if (mesh.NodeDimension[i] == 3 || (mesh.Dimension == 2 && mesh.NodeDimension[i] == 2))
    {
      inSpace.push_back(n);
    }
  }
  for (const auto& curve : onCurve)
  {
    report.MovedCurve += EmbedCurve(mesh, topology, *geometry, curve.first, curve.second);
  }
  for (const auto& face : onFace)
  {
    report.MovedSurface += EmbedFace(mesh, topology, *geometry, face.first, face.second);
  }
  report.MovedInterior = EmbedInSpace(mesh, topology, inSpace);
  return report;
}

} // namespace hcs
