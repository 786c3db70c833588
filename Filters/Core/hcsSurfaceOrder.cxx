#include "hcsSurfaceOrder.h"

#include "hcsLagrangeTopology.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

namespace hcs
{

namespace
{
bool IsSurfaceCell(ElementType type)
{
  return type == ElementType::Triangle || type == ElementType::Quadrilateral;
}

// phi_u x phi_v vanishes (a pole, an apex, a collapsed edge of a patch).
bool Degenerate(const double du[3], const double dv[3])
{
  const double c[3] = {
    du[1] * dv[2] - du[2] * dv[1], du[2] * dv[0] - du[0] * dv[2], du[0] * dv[1] - du[1] * dv[0]
  };
  const double area = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
  const double scale = std::sqrt((du[0] * du[0] + du[1] * du[1] + du[2] * du[2]) *
                                 (dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]));
  return !std::isfinite(area) || !(area > 1e-6 * scale);
}

using Candidate = std::pair<std::array<long long, 4>, SurfaceOrder::Facet>;

// The faces of the cells around surface node n that contain it as a corner and lie on its face
// (every corner a curve or vertex node, or a surface node of the same face), in the cells'
// outward order, each with its sorted corners as its key.
std::vector<Candidate> CandidateFacets(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  long long n)
{
  std::vector<Candidate> candidates;
  const auto i = static_cast<std::size_t>(n);
  const int tag = mesh.NodeTag[i];
  for (long long k = topology.NodeCellOffsets[i]; k < topology.NodeCellOffsets[i + 1]; ++k)
  {
    const auto cell = static_cast<std::size_t>(topology.NodeCells[static_cast<std::size_t>(k)]);
    const ElementType type = mesh.CellTypes[cell];
    const int local = topology.NodeLocalIndex[static_cast<std::size_t>(k)];
    if (IsSurfaceCell(type) || local >= ElementNodeCount(type))
    {
      continue; // a Lagrange node inside an edge or face is no facet corner
    }
    const long long* cellNodes = mesh.CellConnectivity.data() + mesh.CellOffsets[cell];
    for (const LinearFace& face : LinearElementFaces(type))
    {
      SurfaceOrder::Facet facet;
      facet.Count = face.Count;
      bool corner = false;
      bool onFace = true;
      for (int v = 0; v < face.Count; ++v)
      {
        const int a = face.Vertices[static_cast<std::size_t>(v)];
        const long long m = cellNodes[a];
        const auto j = static_cast<std::size_t>(m);
        facet.Corners[static_cast<std::size_t>(v)] = m;
        corner = corner || a == local;
        onFace = onFace && (mesh.NodeDimension[j] <= 1 ||
                             (mesh.NodeDimension[j] == 2 && mesh.NodeTag[j] == tag));
      }
      if (corner && onFace)
      {
        std::array<long long, 4> key = facet.Corners;
        std::sort(key.begin(), key.end());
        candidates.emplace_back(key, facet);
      }
    }
  }
  std::sort(candidates.begin(),
    candidates.end(),
    [](const Candidate& a, const Candidate& b) { return a.first < b.first; });
  return candidates;
}

// Whether node n casts the facet's vote: it is the facet's surface corner of smallest global id,
// so that each facet votes exactly once over the pieces (that node's owner holds every cell
// around it, hence knows whether the facet is on the boundary).
bool Votes(const SmoothingMesh& mesh,
  const SurfaceOrder::Facet& facet,
  long long n,
  const MeshPiece* piece)
{
  auto id = [piece](long long m)
  { return piece != nullptr ? piece->NodeGlobalIds[static_cast<std::size_t>(m)] : m; };
  for (int c = 0; c < facet.Count; ++c)
  {
    const long long m = facet.Corners[static_cast<std::size_t>(c)];
    if (mesh.NodeDimension[static_cast<std::size_t>(m)] == 2 && id(m) < id(n))
    {
      return false;
    }
  }
  return true;
}

// The (u, v) area at corner p between its next corner a and its previous corner b.
double CornerArea(const double p[2], const double a[2], const double b[2])
{
  return (a[0] - p[0]) * (b[1] - p[1]) - (a[1] - p[1]) * (b[0] - p[0]);
}
} // namespace

SurfaceOrder SurfaceOrder::Build(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const GeometryModel& geometry,
  const std::vector<long long>& nodes,
  const PieceCollectives& collectives)
{
  SurfaceOrder order;
  const long long count = mesh.NumberOfNodes();
  const int faces = geometry.NumberOfEntities(2);
  order.Offsets_.assign(static_cast<std::size_t>(count) + 1, 0);
  order.Orientation_.assign(static_cast<std::size_t>(faces) + 1, 0);
  if (mesh.Dimension != 3)
  {
    return order;
  }
  // The facets seen from a single cell (on the mesh boundary), their curve and vertex corners
  // numbered once per (node, face).
  std::vector<std::vector<Facet>> lists(static_cast<std::size_t>(count));
  std::map<std::pair<long long, int>, int> cornerIndex;
  for (const long long n : nodes)
  {
    const auto i = static_cast<std::size_t>(n);
    if (mesh.NodeDimension[i] != 2)
    {
      continue;
    }
    const std::vector<Candidate> candidates = CandidateFacets(mesh, topology, n);
    for (std::size_t k = 0; k < candidates.size();)
    {
      std::size_t end = k + 1;
      while (end < candidates.size() && candidates[end].first == candidates[k].first)
      {
        ++end;
      }
      if (end == k + 1)
      {
        Facet facet = candidates[k].second;
        for (int c = 0; c < facet.Count; ++c)
        {
          const long long m = facet.Corners[static_cast<std::size_t>(c)];
          if (mesh.NodeDimension[static_cast<std::size_t>(m)] <= 1)
          {
            const auto key = std::make_pair(m, mesh.NodeTag[i]);
            const auto found = cornerIndex.emplace(key, static_cast<int>(order.Corners_.size()));
            if (found.second)
            {
              BoundaryCorner corner;
              corner.Node = m;
              corner.Tag = mesh.NodeTag[i];
              order.Corners_.push_back(corner);
            }
            facet.Boundary[static_cast<std::size_t>(c)] = found.first->second;
          }
        }
        lists[i].push_back(facet);
      }
      k = end;
    }
  }
  order.UpdateBoundaryCorners(mesh.Points.data(), geometry);
  // The vote of every facet: the sign of its (u, v) area on the input.
  std::vector<std::int64_t> votes(static_cast<std::size_t>(faces) + 1, 0);
  for (const long long n : nodes)
  {
    const auto i = static_cast<std::size_t>(n);
    const int tag = mesh.NodeTag[i];
    const ParameterRange ranges[2] = { geometry.SurfaceURange(tag), geometry.SurfaceVRange(tag) };
    for (const Facet& facet : lists[i])
    {
      if (!Votes(mesh, facet, n, collectives.Piece()))
      {
        continue;
      }
      const double* q = mesh.NodeParameters.data() + 2 * n;
      if (order.InOrder(facet, n, q, mesh.NodeParameters.data(), ranges, 1))
      {
        ++votes[static_cast<std::size_t>(tag)];
      }
      else if (order.InOrder(facet, n, q, mesh.NodeParameters.data(), ranges, -1))
      {
        --votes[static_cast<std::size_t>(tag)];
      }
    }
  }
  collectives.SumIntegers(votes.data(), static_cast<int>(votes.size()));
  for (std::size_t tag = 1; tag < votes.size(); ++tag)
  {
    order.Orientation_[tag] = votes[tag] > 0 ? 1 : (votes[tag] < 0 ? -1 : 0);
  }
  for (long long n = 0; n < count; ++n)
  {
    const auto i = static_cast<std::size_t>(n);
    order.Offsets_[i + 1] = order.Offsets_[i] + static_cast<long long>(lists[i].size());
    order.Facets_.insert(order.Facets_.end(), lists[i].begin(), lists[i].end());
  }
  return order;
}

void SurfaceOrder::UpdateBoundaryCorners(const double* points, const GeometryModel& geometry)
{
  for (BoundaryCorner& corner : Corners_)
  {
    const double* p = points + 3 * corner.Node;
    if (corner.Projected && std::equal(p, p + 3, corner.Point))
    {
      continue;
    }
    std::copy(p, p + 3, corner.Point);
    corner.Projected = true;
    double distance = 0.0;
    corner.Usable = geometry.ProjectOnSurface(corner.Tag, p, corner.UV[0], corner.UV[1], distance);
    if (corner.Usable)
    {
      double du[3];
      double dv[3];
      geometry.SurfaceD2(
        corner.Tag, corner.UV[0], corner.UV[1], nullptr, du, dv, nullptr, nullptr, nullptr);
      corner.Usable = !Degenerate(du, dv);
    }
  }
}

const SurfaceOrder::Facet* SurfaceOrder::FacetsBegin(long long n) const
{
  const auto i = static_cast<std::size_t>(n);
  return i + 1 < Offsets_.size() ? Facets_.data() + Offsets_[i] : nullptr;
}

const SurfaceOrder::Facet* SurfaceOrder::FacetsEnd(long long n) const
{
  const auto i = static_cast<std::size_t>(n);
  return i + 1 < Offsets_.size() ? Facets_.data() + Offsets_[i + 1] : nullptr;
}

int SurfaceOrder::FaceOrientation(int tag) const
{
  const auto t = static_cast<std::size_t>(tag);
  return tag >= 1 && t < Orientation_.size() ? Orientation_[t] : 0;
}

bool SurfaceOrder::CornerParameters(const Facet& facet,
  int c,
  long long n,
  const double q[2],
  const double* parameters,
  const ParameterRange ranges[2],
  double uv[2]) const
{
  const auto k = static_cast<std::size_t>(c);
  const long long m = facet.Corners[k];
  if (m == n)
  {
    uv[0] = q[0];
    uv[1] = q[1];
    return true;
  }
  if (facet.Boundary[k] >= 0)
  {
    const BoundaryCorner& corner = Corners_[static_cast<std::size_t>(facet.Boundary[k])];
    if (!corner.Usable)
    {
      return false;
    }
    uv[0] = corner.UV[0];
    uv[1] = corner.UV[1];
  }
  else
  {
    uv[0] = parameters[2 * m];
    uv[1] = parameters[2 * m + 1];
  }
  for (int d = 0; d < 2; ++d)
  {
    const double period = ranges[d].Max - ranges[d].Min;
    if (ranges[d].Periodic && period > 0.0)
    {
      uv[d] = q[d] + std::remainder(uv[d] - q[d], period); // the nearer way round
    }
  }
  return true;
}

bool SurfaceOrder::InOrder(const Facet& facet,
  long long n,
  const double q[2],
  const double* parameters,
  const ParameterRange ranges[2],
  int orientation) const
{
  double uv[4][2];
  for (int c = 0; c < facet.Count; ++c)
  {
    if (!CornerParameters(facet, c, n, q, parameters, ranges, uv[c]))
    {
      return false;
    }
  }
  // A triangle has one area (the same at its three corners); a quad is in order when all four
  // corners are, as the corners of a hexahedron's face must be for the cell to be valid there.
  const int corners = facet.Count == 3 ? 1 : facet.Count;
  for (int c = 0; c < corners; ++c)
  {
    const double* next = uv[(c + 1) % facet.Count];
    const double* previous = uv[(c + facet.Count - 1) % facet.Count];
    if (!(orientation * CornerArea(uv[c], next, previous) > 0.0))
    {
      return false;
    }
  }
  return true;
}

SurfaceOrderCheck::SurfaceOrderCheck(const SurfaceOrder& order,
  const double* parameters,
  long long node,
  int tag,
  const ParameterRange& uRange,
  const ParameterRange& vRange,
  const double du[3],
  const double dv[3])
  : Order_(order)
  , Parameters_(parameters)
  , Node_(node)
  , Ranges_{ uRange, vRange }
  , Orientation_(order.FaceOrientation(tag))
  , Begin_(order.FacetsBegin(node))
  , End_(order.FacetsEnd(node))
{
  if (Orientation_ == 0 || Begin_ == nullptr || Degenerate(du, dv))
  {
    Begin_ = End_ = nullptr;
    return;
  }
  const double* q = parameters + 2 * node;
  for (const SurfaceOrder::Facet* f = Begin_; f != End_; ++f)
  {
    const auto k = static_cast<std::size_t>(f - Begin_);
    const bool held = Order_.InOrder(*f, node, q, parameters, Ranges_, Orientation_);
    if (k < 64)
    {
      Mask_ |= held ? std::uint64_t{ 1 } << k : 0;
    }
    else
    {
      Extra_.push_back(held ? 1 : 0);
    }
    Checked_ += held ? 1 : 0;
  }
}

bool SurfaceOrderCheck::Admits(const double q[2]) const
{
  for (const SurfaceOrder::Facet* f = Begin_; f != End_; ++f)
  {
    if (Held(static_cast<std::size_t>(f - Begin_)) &&
        !Order_.InOrder(*f, Node_, q, Parameters_, Ranges_, Orientation_))
    {
      return false;
    }
  }
  return true;
}

} // namespace hcs
