#include "hcsDegreeElevation.h"

#include "hcsCurveEdgeIndex.h"
#include "hcsHarmonicExtension.h"
#include "hcsLagrangeTopology.h"
#include "hcsNodeClassification.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <unordered_map>

namespace hcs
{

namespace
{

using Vector3 = std::array<double, 3>;

Vector3 Subtract(const Vector3& a, const Vector3& b)
{
  return { a[0] - b[0], a[1] - b[1], a[2] - b[2] };
}

Vector3 CrossProduct(const Vector3& a, const Vector3& b)
{
  return { a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0] };
}

double Dot(const Vector3& a, const Vector3& b)
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Identity of a node: its (linear vertex, weight * p^3) pairs, sorted by vertex.
using NodeKey = std::vector<long long>;

struct NodeKeyHash
{
  std::size_t operator()(const NodeKey& key) const
  {
    std::size_t h = 1469598103934665603ULL;
    for (const long long v : key)
    {
      h = (h ^ static_cast<std::size_t>(v)) * 1099511628211ULL;
    }
    return h;
  }
};

// The periodic image of `value` nearest to `reference` (unchanged for a bounded parameter).
double Unwrap(const ParameterRange& range, double value, double reference)
{
  const double period = range.Max - range.Min;
  if (!range.Periodic || !(period > 0.0))
  {
    return value;
  }
  return value + std::round((reference - value) / period) * period;
}

// An edge of the linear mesh with its Lagrange nodes from one end to the other.
struct Edge
{
  std::vector<long long> Chain;
  int Curve = 0; ///< the CAD curve it lies along, 0 if none
};

// A face of the linear mesh as a 2D Lagrange element (nodes in that element's VTK order).
struct Face
{
  ElementType Family = ElementType::Triangle;
  std::vector<long long> Nodes;
  int VolumeCells = 0; ///< volume cells using it: 1 on the boundary, 2 inside
  int Surface = 0;     ///< its CAD surface when on the boundary
};

class Elevator
{
public:
  Elevator(const SmoothingMesh& mesh,
    const GeometryModel& geometry,
    const DegreeElevationOptions& options)
    : In_(mesh)
    , Geometry_(geometry)
    , Order_(options.Order)
    , Tolerance_(options.RelativeTolerance * geometry.ModelSize())
  {
  }

  DegreeElevationResult Run();

private:
  std::string CheckInput() const;
  void BuildNodes();
  long long NodeOf(const long long* vertices, const LagrangeNodeHost& host, int vertexCount);
  void RegisterEntities(long long cell, const LagrangeTopology& topology, const long long* nodes);
  void PlaceCurveEdges();
  std::string ChooseSurfaces();
  int SurfaceOfFace(const Face& face,
    const std::vector<std::set<int>>& candidates,
    const std::map<int, std::set<int>>& curveSurfaces) const;
  std::set<int> CornerCandidates(long long node,
    const std::vector<std::set<int>>& candidates,
    const std::map<int, std::set<int>>& curveSurfaces) const;
  std::set<int> CommonCandidates(const Face& face,
    const std::vector<std::set<int>>& candidates,
    const std::map<int, std::set<int>>* curveSurfaces) const;
  Vector3 FaceCentre(const Face& face) const;
  int NearestSurface(const Vector3& centre, const std::set<int>& surfaces) const;
  double Tangency(const Face& face, const Vector3& centre, int surface) const;
  bool SurfaceParameters(long long node, int surface, const double* guess, double uv[2]);
  void PlaceBoundaryFace(Face& face);
  void PlaceInteriorFace(const Face& face);
  void PlaceCellInterior(long long cell);
  void Evaluate(long long node, int surface, const double uv[2]);
  Vector3 Straight(long long node) const;
  int VolumeTag(long long cell) const;
  DegreeElevationResult Output() const;

  const SmoothingMesh& In_;
  const GeometryModel& Geometry_;
  int Order_;
  double Tolerance_;

  // All nodes (input nodes first): position, classification, placed by a CAD rule.
  std::vector<Vector3> Points_;
  std::vector<int> Dimension_;
  std::vector<int> Tag_;
  std::vector<double> Parameters_;
  std::vector<unsigned char> Placed_;
  // New nodes: their host's vertices and weights (index n - input node count).
  std::vector<std::vector<long long>> SourceVertices_;
  std::vector<std::vector<int>> SourceWeights_;
  std::vector<long long> CreatingCell_; ///< the cell that created each new node
  std::unordered_map<NodeKey, long long, NodeKeyHash> Keys_;

  std::vector<long long> Offsets_{ 0 };
  std::vector<long long> Connectivity_;
  std::map<std::pair<long long, long long>, Edge> Edges_;
  std::map<std::vector<long long>, Face> Faces_;
  std::map<std::pair<long long, int>, std::array<double, 2>> SurfaceParameterCache_;
  long long CurrentCell_ = -1; ///< the cell BuildNodes is working on
};

std::string Elevator::CheckInput() const
{
  if (Order_ < 2 || Order_ > MaximumLagrangeOrder)
  {
    std::ostringstream message;
    message << "the order must be 2 to " << MaximumLagrangeOrder << ", got " << Order_;
    return message.str();
  }
  for (long long c = 0; c < In_.NumberOfCells(); ++c)
  {
    const ElementType type = In_.CellTypes[static_cast<std::size_t>(c)];
    const long long count = In_.CellOffsets[static_cast<std::size_t>(c) + 1] -
                            In_.CellOffsets[static_cast<std::size_t>(c)];
    if (type == ElementType::Pyramid)
    {
      return "pyramids have no Lagrange counterpart: the mesh cannot be elevated";
    }
    if (count != ElementNodeCount(type))
    {
      std::ostringstream message;
      message << "cell " << c << " (" << ElementTypeName(type) << ", " << count
              << " nodes) is not linear: only linear meshes are elevated";
      return message.str();
    }
  }
  return {};
}

long long Elevator::NodeOf(const long long* vertices, const LagrangeNodeHost& host, int vertexCount)
{
  if (host.Dimension == 0)
  {
    return vertices[host.Index];
  }
  std::vector<std::pair<long long, int>> pairs;
  for (int v = 0; v < vertexCount; ++v)
  {
    if (host.Weights[static_cast<std::size_t>(v)] != 0)
    {
      pairs.emplace_back(vertices[v], host.Weights[static_cast<std::size_t>(v)]);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  NodeKey key;
  for (const auto& [vertex, weight] : pairs)
  {
    key.push_back(vertex);
    key.push_back(weight);
  }
  const auto found = Keys_.find(key);
  if (found != Keys_.end())
  {
    return found->second;
  }
  const auto node = static_cast<long long>(Points_.size());
  Keys_.emplace(std::move(key), node);
  std::vector<long long> sources;
  std::vector<int> weights;
  for (const auto& [vertex, weight] : pairs)
  {
    sources.push_back(vertex);
    weights.push_back(weight);
  }
  SourceVertices_.push_back(sources);
  SourceWeights_.push_back(weights);
  CreatingCell_.push_back(CurrentCell_);
  Points_.push_back({ 0.0, 0.0, 0.0 });
  Points_.back() = Straight(node);
  Dimension_.push_back(3);
  Tag_.push_back(0);
  Parameters_.push_back(0.0);
  Parameters_.push_back(0.0);
  Placed_.push_back(0);
  return node;
}

Vector3 Elevator::Straight(long long node) const
{
  const auto n = static_cast<std::size_t>(node - In_.NumberOfNodes());
  const double scale = 1.0 / (static_cast<double>(Order_) * Order_ * Order_);
  Vector3 x = { 0.0, 0.0, 0.0 };
  for (std::size_t k = 0; k < SourceVertices_[n].size(); ++k)
  {
    const double w = SourceWeights_[n][k] * scale;
    for (int c = 0; c < 3; ++c)
    {
      x[static_cast<std::size_t>(c)] +=
        w * In_.Points[static_cast<std::size_t>(3 * SourceVertices_[n][k] + c)];
    }
  }
  return x;
}

void Elevator::BuildNodes()
{
  const long long oldNodes = In_.NumberOfNodes();
  for (long long n = 0; n < oldNodes; ++n)
  {
    const auto i = static_cast<std::size_t>(n);
    Points_.push_back({ In_.Points[3 * i], In_.Points[3 * i + 1], In_.Points[3 * i + 2] });
    Dimension_.push_back(In_.NodeDimension[i]);
    Tag_.push_back(In_.NodeTag[i]);
    Parameters_.push_back(In_.NodeParameters[2 * i]);
    Parameters_.push_back(In_.NodeParameters[2 * i + 1]);
    Placed_.push_back(1);
  }
  for (long long c = 0; c < In_.NumberOfCells(); ++c)
  {
    const ElementType type = In_.CellTypes[static_cast<std::size_t>(c)];
    const LagrangeTopology& topology = LagrangeTopology::Get(type, Order_);
    const long long* vertices =
      In_.CellConnectivity.data() + In_.CellOffsets[static_cast<std::size_t>(c)];
    const std::size_t begin = Connectivity_.size();
    CurrentCell_ = c;
    for (int n = 0; n < topology.NumberOfNodes(); ++n)
    {
      Connectivity_.push_back(NodeOf(vertices, topology.Host(n), topology.NumberOfVertices()));
    }
    Offsets_.push_back(static_cast<long long>(Connectivity_.size()));
    RegisterEntities(c, topology, Connectivity_.data() + begin);
  }
}

// The cell's edges (as chains) and faces (as 2D Lagrange elements) join the mesh's lists.
void Elevator::RegisterEntities(long long cell,
  const LagrangeTopology& topology,
  const long long* nodes)
{
  const ElementType type = In_.CellTypes[static_cast<std::size_t>(cell)];
  for (int e = 0; e < topology.NumberOfEdges(); ++e)
  {
    const std::vector<int>& chain = topology.EdgeChain(e);
    const long long a = nodes[chain.front()];
    const long long b = nodes[chain.back()];
    Edge& edge = Edges_[{ std::min(a, b), std::max(a, b) }];
    if (edge.Chain.empty())
    {
      for (const int local : chain)
      {
        edge.Chain.push_back(nodes[local]);
      }
    }
  }
  const bool volume = ElementDimension(type) == 3;
  for (const LinearFace& linear : LinearElementFaces(type))
  {
    std::vector<long long> vertices;
    for (int k = 0; k < linear.Count; ++k)
    {
      vertices.push_back(nodes[linear.Vertices[static_cast<std::size_t>(k)]]);
    }
    std::vector<long long> key = vertices;
    std::sort(key.begin(), key.end());
    Face& face = Faces_[key];
    face.VolumeCells += volume ? 1 : 0;
    if (!face.Nodes.empty())
    {
      continue;
    }
    face.Family = linear.Count == 3 ? ElementType::Triangle : ElementType::Quadrilateral;
    const LagrangeTopology& faceTopology = LagrangeTopology::Get(face.Family, Order_);
    for (int m = 0; m < faceTopology.NumberOfNodes(); ++m)
    {
      // The face's nodes were created by the cell: the same (vertex, weight) keys.
      face.Nodes.push_back(NodeOf(vertices.data(), faceTopology.Host(m), linear.Count));
    }
  }
}

void Elevator::PlaceCurveEdges()
{
  const CurveEdgeIndex index = CurveEdgeIndex::Build(Geometry_,
    In_.Points.data(),
    In_.NumberOfNodes(),
    In_.NodeDimension.data(),
    In_.NodeTag.data(),
    In_.NodeParameters.data(),
    std::max(Tolerance_, 1e-9 * Geometry_.ModelSize()));
  for (auto& [key, edge] : Edges_)
  {
    const long long a = edge.Chain.front();
    const long long b = edge.Chain.back();
    const std::vector<CurveEdge> candidates = index.Find(a, b);
    if (candidates.empty())
    {
      continue;
    }
    // Two candidates (two arcs or two curves between the same nodes): the one through the
    // chord's midpoint region.
    const CurveEdge* best = nullptr;
    double bestDistance = HUGE_VAL;
    for (const CurveEdge& candidate : candidates)
    {
      double mid[3];
      Geometry_.CurveD2(
        candidate.Curve, 0.5 * (candidate.First + candidate.Second), mid, nullptr, nullptr);
      double distance = 0.0;
      for (int c = 0; c < 3; ++c)
      {
        const double chord =
          0.5 * (Points_[static_cast<std::size_t>(a)][static_cast<std::size_t>(c)] +
                  Points_[static_cast<std::size_t>(b)][static_cast<std::size_t>(c)]);
        distance += (mid[c] - chord) * (mid[c] - chord);
      }
      if (distance < bestDistance)
      {
        bestDistance = distance;
        best = &candidate;
      }
    }
    edge.Curve = best->Curve;
    const ParameterRange range = Geometry_.CurveRange(best->Curve);
    const int p = Order_;
    for (int k = 1; k < p; ++k)
    {
      const auto node = static_cast<std::size_t>(edge.Chain[static_cast<std::size_t>(k)]);
      const double t = best->First + (best->Second - best->First) * k / p;
      double x[3];
      Geometry_.CurveD2(best->Curve, t, x, nullptr, nullptr);
      Points_[node] = { x[0], x[1], x[2] };
      Dimension_[node] = 1;
      Tag_[node] = best->Curve;
      Parameters_[2 * node] = WrapParameter(range, t);
      Parameters_[2 * node + 1] = 0.0;
      Placed_[node] = 1;
    }
  }
}

// The surfaces a corner node of a boundary face may lie on: those of the faces around it whose
// surface is known, and for a curve node every surface seen along its curve. The curve matters
// where a surface is thin at the curve: a blade's tip cap meets the tip's closed curve in
// triangles whose three corners are all on the curve (consecutive nodes at the curve's seam
// vertex, where the curve turns fast), and no face around those corners has a surface node.
std::set<int> Elevator::CornerCandidates(long long node,
  const std::vector<std::set<int>>& candidates,
  const std::map<int, std::set<int>>& curveSurfaces) const
{
  const auto n = static_cast<std::size_t>(node);
  std::set<int> own = candidates[n];
  if (Dimension_[n] == 1)
  {
    const auto along = curveSurfaces.find(Tag_[n]);
    if (along != curveSurfaces.end())
    {
      own.insert(along->second.begin(), along->second.end());
    }
  }
  return own;
}

// The surface of a boundary face: its surface nodes' tag; else the surface shared by the
// candidates of its corners, the nearest one to the face's centre when several remain. Two
// readings of "its corners' candidates" each fail somewhere: with the vertex corners and the
// faces around every corner (LocalCandidates), a blade's tip-cap triangle whose corners are all
// on the tip curve sees only the blade's side; with the curve corners' whole curves instead
// (CurveCandidates), an annular cap one element wide between two circles of a thin shell, whose
// faces have no surface node at all, sees only the spheres. When the two readings disagree, the
// face takes the surface its own plane is closer to: a face that lies on a surface is tangent to
// it up to O(h) of curvature, the wrong surface meets it at the dihedral angle of their curve.
int Elevator::SurfaceOfFace(const Face& face,
  const std::vector<std::set<int>>& candidates,
  const std::map<int, std::set<int>>& curveSurfaces) const
{
  const int corners = ElementNodeCount(face.Family);
  std::map<int, int> votes;
  bool curveCorner = false;
  for (int k = 0; k < corners; ++k)
  {
    const auto n = static_cast<std::size_t>(face.Nodes[static_cast<std::size_t>(k)]);
    if (Dimension_[n] == 2)
    {
      ++votes[Tag_[n]];
    }
    curveCorner = curveCorner || Dimension_[n] == 1;
  }
  if (!votes.empty())
  {
    return std::max_element(
      votes.begin(), votes.end(), [](const auto& x, const auto& y) { return x.second < y.second; })
      ->first;
  }
  const Vector3 centre = FaceCentre(face);
  const int local = NearestSurface(centre, CommonCandidates(face, candidates, nullptr));
  if (!curveCorner)
  {
    return local;
  }
  const int along = NearestSurface(centre, CommonCandidates(face, candidates, &curveSurfaces));
  if (local == along || local == 0 || along == 0)
  {
    return along != 0 ? along : local;
  }
  return Tangency(face, centre, along) >= Tangency(face, centre, local) ? along : local;
}

// The surfaces every corner of the face may lie on. Without curveSurfaces: the surfaces of the
// faces around each corner. With it: only the curve corners count, each with every surface seen
// along its curve too (a vertex's own faces may all lie on one of the surfaces at the vertex).
// Every surface when nothing is common.
std::set<int> Elevator::CommonCandidates(const Face& face,
  const std::vector<std::set<int>>& candidates,
  const std::map<int, std::set<int>>* curveSurfaces) const
{
  std::set<int> common;
  bool first = true;
  for (int k = 0; k < ElementNodeCount(face.Family); ++k)
  {
    const long long node = face.Nodes[static_cast<std::size_t>(k)];
    if (curveSurfaces && Dimension_[static_cast<std::size_t>(node)] != 1)
    {
      continue;
    }
    const std::set<int> own = curveSurfaces ? CornerCandidates(node, candidates, *curveSurfaces)
                                            : candidates[static_cast<std::size_t>(node)];
    if (first)
    {
      common = own;
      first = false;
      continue;
    }
    std::set<int> both;
    std::set_intersection(
      common.begin(), common.end(), own.begin(), own.end(), std::inserter(both, both.begin()));
    common = both;
  }
  if (common.empty())
  {
    for (int s = 1; s <= Geometry_.NumberOfEntities(2); ++s)
    {
      common.insert(s);
    }
  }
  return common;
}

Vector3 Elevator::FaceCentre(const Face& face) const
{
  const int corners = ElementNodeCount(face.Family);
  Vector3 centre = { 0.0, 0.0, 0.0 };
  for (int k = 0; k < corners; ++k)
  {
    const Vector3& p = Points_[static_cast<std::size_t>(face.Nodes[static_cast<std::size_t>(k)])];
    for (std::size_t c = 0; c < 3; ++c)
    {
      centre[c] += p[c] / corners;
    }
  }
  return centre;
}

// The surface among `surfaces` nearest to `centre` (0 when no projection succeeds).
int Elevator::NearestSurface(const Vector3& centre, const std::set<int>& surfaces) const
{
  int best = 0;
  double bestDistance = HUGE_VAL;
  for (const int s : surfaces)
  {
    double u = 0.0;
    double v = 0.0;
    double distance = HUGE_VAL;
    if (Geometry_.ProjectOnSurface(s, centre.data(), u, v, distance) && distance < bestDistance)
    {
      bestDistance = distance;
      best = s;
    }
  }
  return best;
}

// |cos| of the angle between the face's plane normal (the corners' diagonals for a quad) and
// the surface's normal at the projection of the face's centre; -1 when the projection fails.
double Elevator::Tangency(const Face& face, const Vector3& centre, int surface) const
{
  const auto corner = [&](int k) -> const Vector3&
  { return Points_[static_cast<std::size_t>(face.Nodes[static_cast<std::size_t>(k)])]; };
  const bool quad = ElementNodeCount(face.Family) == 4;
  const Vector3 a = Subtract(corner(quad ? 2 : 1), corner(0));
  const Vector3 b = Subtract(corner(quad ? 3 : 2), corner(quad ? 1 : 0));
  const Vector3 faceNormal = CrossProduct(a, b);
  double u = 0.0;
  double v = 0.0;
  double distance = HUGE_VAL;
  if (!Geometry_.ProjectOnSurface(surface, centre.data(), u, v, distance))
  {
    return -1.0;
  }
  Vector3 du{};
  Vector3 dv{};
  Geometry_.SurfaceD2(surface, u, v, nullptr, du.data(), dv.data(), nullptr, nullptr, nullptr);
  const Vector3 surfaceNormal = CrossProduct(du, dv);
  const double lengths = std::sqrt(Dot(faceNormal, faceNormal) * Dot(surfaceNormal, surfaceNormal));
  return lengths > 0.0 ? std::abs(Dot(faceNormal, surfaceNormal)) / lengths : -1.0;
}

std::string Elevator::ChooseSurfaces()
{
  // Candidate surfaces of each node: those of the boundary faces around it that have a surface
  // node (their surface is known from it).
  std::vector<std::set<int>> candidates(Points_.size());
  // The surfaces met along each curve (by those faces).
  std::map<int, std::set<int>> curveSurfaces;
  for (auto& [key, face] : Faces_)
  {
    if (face.VolumeCells >= 2)
    {
      continue;
    }
    for (int k = 0; k < ElementNodeCount(face.Family); ++k)
    {
      const auto n = static_cast<std::size_t>(face.Nodes[static_cast<std::size_t>(k)]);
      if (Dimension_[n] == 2)
      {
        face.Surface = Tag_[n];
      }
    }
    if (face.Surface != 0)
    {
      for (int k = 0; k < ElementNodeCount(face.Family); ++k)
      {
        const auto n = static_cast<std::size_t>(face.Nodes[static_cast<std::size_t>(k)]);
        candidates[n].insert(face.Surface);
        if (Dimension_[n] == 1)
        {
          curveSurfaces[Tag_[n]].insert(face.Surface);
        }
      }
    }
  }
  for (auto& [key, face] : Faces_)
  {
    if (face.VolumeCells >= 2)
    {
      continue;
    }
    face.Surface = SurfaceOfFace(face, candidates, curveSurfaces);
    if (face.Surface == 0)
    {
      std::ostringstream message;
      message << "the boundary face of nodes";
      for (int k = 0; k < ElementNodeCount(face.Family); ++k)
      {
        message << ' ' << face.Nodes[static_cast<std::size_t>(k)];
      }
      message << " lies on no CAD surface";
      return message.str();
    }
  }
  return {};
}

// (u, v) of a node on surface s: its own when classified on s, else by projection, cached so
// that every face sees the same values. With `guess` (the parameters of a nearby point of s),
// Newton on the untrimmed surface from there; otherwise the model's projection on the face,
// polished on the untrimmed surface (the trimmed projection snaps to the face boundary), or
// Newton from the middle of the parameter box when the model cannot project.
bool Elevator::SurfaceParameters(long long node, int surface, const double* guess, double uv[2])
{
  const auto n = static_cast<std::size_t>(node);
  if (Dimension_[n] == 2 && Tag_[n] == surface)
  {
    uv[0] = Parameters_[2 * n];
    uv[1] = Parameters_[2 * n + 1];
    return true;
  }
  const auto key = std::make_pair(node, surface);
  const auto cached = SurfaceParameterCache_.find(key);
  if (cached != SurfaceParameterCache_.end())
  {
    uv[0] = cached->second[0];
    uv[1] = cached->second[1];
    return true;
  }
  const double* x = Points_[n].data();
  double u = 0.0;
  double v = 0.0;
  double distance = HUGE_VAL;
  if (guess)
  {
    u = guess[0];
    v = guess[1];
    ProjectOnUntrimmedSurface(Geometry_, surface, x, u, v, distance);
  }
  if (distance > Tolerance_ && !Geometry_.ProjectOnSurface(surface, x, u, v, distance))
  {
    const ParameterRange ur = Geometry_.SurfaceURange(surface);
    const ParameterRange vr = Geometry_.SurfaceVRange(surface);
    u = 0.5 * (ur.Min + ur.Max);
    v = 0.5 * (vr.Min + vr.Max);
    distance = HUGE_VAL;
  }
  if (distance > Tolerance_)
  {
    ProjectOnUntrimmedSurface(Geometry_, surface, x, u, v, distance);
  }
  uv[0] = u;
  uv[1] = v;
  SurfaceParameterCache_[key] = { u, v };
  return distance <= 1e3 * Tolerance_;
}

void Elevator::Evaluate(long long node, int surface, const double uv[2])
{
  const auto n = static_cast<std::size_t>(node);
  double x[3];
  Geometry_.SurfaceD2(surface, uv[0], uv[1], x, nullptr, nullptr, nullptr, nullptr, nullptr);
  Points_[n] = { x[0], x[1], x[2] };
  Dimension_[n] = 2;
  Tag_[n] = surface;
  Parameters_[2 * n] = WrapParameter(Geometry_.SurfaceURange(surface), uv[0]);
  Parameters_[2 * n + 1] = WrapParameter(Geometry_.SurfaceVRange(surface), uv[1]);
  Placed_[n] = 1;
}

void Elevator::PlaceBoundaryFace(Face& face)
{
  const int s = face.Surface;
  const LagrangeTopology& topology = LagrangeTopology::Get(face.Family, Order_);
  const int corners = topology.NumberOfVertices();
  const int count = topology.NumberOfNodes();
  const ParameterRange ranges[2] = { Geometry_.SurfaceURange(s), Geometry_.SurfaceVRange(s) };
  // Corners: parameters, a pole's degenerate direction flagged, seams unwrapped.
  double corner[4][2];
  bool degenerate[4][2] = {};
  // A corner classified on s gives the others a nearby starting point.
  const double* nearby = nullptr;
  for (int k = 0; k < corners; ++k)
  {
    const auto n = static_cast<std::size_t>(face.Nodes[static_cast<std::size_t>(k)]);
    if (Dimension_[n] == 2 && Tag_[n] == s)
    {
      nearby = &Parameters_[2 * n];
    }
  }
  for (int k = 0; k < corners; ++k)
  {
    SurfaceParameters(face.Nodes[static_cast<std::size_t>(k)], s, nearby, corner[k]);
    double du[3], dv[3];
    Geometry_.SurfaceD2(s, corner[k][0], corner[k][1], nullptr, du, dv, nullptr, nullptr, nullptr);
    const double a = std::sqrt(du[0] * du[0] + du[1] * du[1] + du[2] * du[2]);
    const double b = std::sqrt(dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]);
    degenerate[k][0] = a < 1e-6 * b;
    degenerate[k][1] = b < 1e-6 * a;
  }
  for (int c = 0; c < 2; ++c)
  {
    int reference = 0;
    while (reference + 1 < corners && degenerate[reference][c])
    {
      ++reference;
    }
    for (int k = 0; k < corners; ++k)
    {
      corner[k][c] = Unwrap(ranges[c], corner[k][c], corner[reference][c]);
    }
  }
  // Straight (u, v) of every node: the corners' linear weights, a corner's degenerate
  // parameter left out (the collapsed-coordinate map at a pole).
  std::vector<double> straight(static_cast<std::size_t>(2 * count));
  for (int m = 0; m < count; ++m)
  {
    const LagrangeNodeHost& host = topology.Host(m);
    for (int c = 0; c < 2; ++c)
    {
      double sum = 0.0;
      double weights = 0.0;
      for (int k = 0; k < corners; ++k)
      {
        if (!degenerate[k][c] || host.Weights[static_cast<std::size_t>(k)] == 0)
        {
          sum += host.Weights[static_cast<std::size_t>(k)] * corner[k][c];
          weights += host.Weights[static_cast<std::size_t>(k)];
        }
      }
      straight[static_cast<std::size_t>(2 * m + c)] =
        weights > 0.0 ? sum / weights : corner[host.Index][c];
    }
  }
  // Boundary of the face element: corners, and edge nodes (on curves, on s already, or new).
  std::vector<double> uv = straight;
  for (int m = 0; m < count; ++m)
  {
    const LagrangeNodeHost& host = topology.Host(m);
    const long long node = face.Nodes[static_cast<std::size_t>(m)];
    double* q = &uv[static_cast<std::size_t>(2 * m)];
    const double* guess = &straight[static_cast<std::size_t>(2 * m)];
    if (host.Dimension == 0)
    {
      q[0] = corner[host.Index][0];
      q[1] = corner[host.Index][1];
    }
    else if (host.Dimension == 1 && Placed_[static_cast<std::size_t>(node)])
    {
      SurfaceParameters(node, s, guess, q);
      q[0] = Unwrap(ranges[0], q[0], guess[0]);
      q[1] = Unwrap(ranges[1], q[1], guess[1]);
    }
    else if (host.Dimension == 1)
    {
      Evaluate(node, s, q); // an edge across the surface: straight in (u, v)
    }
  }
  // Inside: the harmonic extension of the boundary's (u, v) displacement.
  std::vector<double> displacement(uv.size());
  for (std::size_t i = 0; i < uv.size(); ++i)
  {
    displacement[i] = uv[i] - straight[i];
  }
  HarmonicExtension::Get(face.Family, Order_).Extend(displacement.data(), 2);
  for (int m = 0; m < count; ++m)
  {
    if (topology.Host(m).Dimension == 2)
    {
      const double q[2] = { straight[static_cast<std::size_t>(2 * m)] +
                              displacement[static_cast<std::size_t>(2 * m)],
        straight[static_cast<std::size_t>(2 * m + 1)] +
          displacement[static_cast<std::size_t>(2 * m + 1)] };
      Evaluate(face.Nodes[static_cast<std::size_t>(m)], s, q);
    }
  }
}

// Nodes inside a face inside the domain: straight plus the extension of its edges'
// displacement.
void Elevator::PlaceInteriorFace(const Face& face)
{
  const LagrangeTopology& topology = LagrangeTopology::Get(face.Family, Order_);
  const int count = topology.NumberOfNodes();
  std::vector<double> displacement(static_cast<std::size_t>(3 * count), 0.0);
  for (int m = 0; m < count; ++m)
  {
    const long long node = face.Nodes[static_cast<std::size_t>(m)];
    if (topology.Host(m).Dimension == 1)
    {
      const Vector3 straight = Straight(node);
      for (int c = 0; c < 3; ++c)
      {
        displacement[static_cast<std::size_t>(3 * m + c)] =
          Points_[static_cast<std::size_t>(node)][static_cast<std::size_t>(c)] -
          straight[static_cast<std::size_t>(c)];
      }
    }
  }
  HarmonicExtension::Get(face.Family, Order_).Extend(displacement.data(), 3);
  for (int m = 0; m < count; ++m)
  {
    const long long node = face.Nodes[static_cast<std::size_t>(m)];
    if (topology.Host(m).Dimension == 2 && !Placed_[static_cast<std::size_t>(node)])
    {
      const Vector3 straight = Straight(node);
      for (int c = 0; c < 3; ++c)
      {
        Points_[static_cast<std::size_t>(node)][static_cast<std::size_t>(c)] =
          straight[static_cast<std::size_t>(c)] + displacement[static_cast<std::size_t>(3 * m + c)];
      }
    }
  }
}

void Elevator::PlaceCellInterior(long long cell)
{
  const ElementType type = In_.CellTypes[static_cast<std::size_t>(cell)];
  const LagrangeTopology& topology = LagrangeTopology::Get(type, Order_);
  const long long* nodes = Connectivity_.data() + Offsets_[static_cast<std::size_t>(cell)];
  const int count = topology.NumberOfNodes();
  std::vector<double> displacement(static_cast<std::size_t>(3 * count), 0.0);
  for (int m = 0; m < count; ++m)
  {
    if (topology.Host(m).Dimension > 0 && topology.Host(m).Dimension < 3)
    {
      const Vector3 straight = Straight(nodes[m]);
      for (int c = 0; c < 3; ++c)
      {
        displacement[static_cast<std::size_t>(3 * m + c)] =
          Points_[static_cast<std::size_t>(nodes[m])][static_cast<std::size_t>(c)] -
          straight[static_cast<std::size_t>(c)];
      }
    }
  }
  HarmonicExtension::Get(type, Order_).Extend(displacement.data(), 3);
  for (int m = 0; m < count; ++m)
  {
    if (topology.Host(m).Dimension == 3)
    {
      const Vector3 straight = Straight(nodes[m]);
      for (int c = 0; c < 3; ++c)
      {
        Points_[static_cast<std::size_t>(nodes[m])][static_cast<std::size_t>(c)] =
          straight[static_cast<std::size_t>(c)] + displacement[static_cast<std::size_t>(3 * m + c)];
      }
    }
  }
}

// The solid of a cell: the tag of one of its volume nodes; with none (every corner on the
// boundary), the model's only solid, or 0 when it has several.
int Elevator::VolumeTag(long long cell) const
{
  for (long long k = In_.CellOffsets[static_cast<std::size_t>(cell)];
       k < In_.CellOffsets[static_cast<std::size_t>(cell) + 1];
       ++k)
  {
    const auto node = static_cast<std::size_t>(In_.CellConnectivity[static_cast<std::size_t>(k)]);
    if (In_.NodeDimension[node] == 3)
    {
      return In_.NodeTag[node];
    }
  }
  return Geometry_.NumberOfEntities(3) == 1 ? 1 : 0;
}

DegreeElevationResult Elevator::Output() const
{
  DegreeElevationResult result;
  SmoothingMesh& mesh = result.Mesh;
  mesh.Dimension = In_.Dimension;
  for (const Vector3& x : Points_)
  {
    mesh.Points.insert(mesh.Points.end(), x.begin(), x.end());
  }
  mesh.CellOffsets = Offsets_;
  mesh.CellConnectivity = Connectivity_;
  mesh.CellTypes = In_.CellTypes;
  mesh.NodeDimension = Dimension_;
  mesh.NodeTag = Tag_;
  // New interior nodes belong to the solid of the cell that created them.
  for (std::size_t n = static_cast<std::size_t>(In_.NumberOfNodes()); n < Points_.size(); ++n)
  {
    if (Dimension_[n] == 3)
    {
      mesh.NodeTag[n] = VolumeTag(CreatingCell_[n - static_cast<std::size_t>(In_.NumberOfNodes())]);
    }
  }
  mesh.NodeParameters = Parameters_;
  if (!In_.Frozen.empty())
  {
    mesh.Frozen = In_.Frozen;
    mesh.Frozen.resize(Points_.size(), 0);
  }
  const long long oldNodes = In_.NumberOfNodes();
  const double scale = 1.0 / (static_cast<double>(Order_) * Order_ * Order_);
  result.SourceOffsets.push_back(0);
  for (long long n = 0; n < static_cast<long long>(Points_.size()); ++n)
  {
    if (n < oldNodes)
    {
      result.SourceNodes.push_back(n);
      result.SourceWeights.push_back(1.0);
    }
    else
    {
      const auto i = static_cast<std::size_t>(n - oldNodes);
      for (std::size_t k = 0; k < SourceVertices_[i].size(); ++k)
      {
        result.SourceNodes.push_back(SourceVertices_[i][k]);
        result.SourceWeights.push_back(SourceWeights_[i][k] * scale);
      }
      const int dimension = Dimension_[static_cast<std::size_t>(n)];
      (dimension == 1 ? result.NewCurveNodes
                      : (dimension == 2 ? result.NewSurfaceNodes : result.NewInteriorNodes))++;
    }
    result.SourceOffsets.push_back(static_cast<long long>(result.SourceNodes.size()));
  }
  return result;
}

DegreeElevationResult Elevator::Run()
{
  DegreeElevationResult failed;
  failed.Message = CheckInput();
  if (!failed.Message.empty())
  {
    return failed;
  }
  BuildNodes();
  PlaceCurveEdges();
  failed.Message = ChooseSurfaces();
  if (!failed.Message.empty())
  {
    return failed;
  }
  for (auto& [key, face] : Faces_)
  {
    if (face.VolumeCells < 2)
    {
      PlaceBoundaryFace(face);
    }
  }
  // What is left is inside the domain: edges straight (already), then faces, then cells.
  for (auto& [key, face] : Faces_)
  {
    if (face.VolumeCells >= 2)
    {
      PlaceInteriorFace(face);
    }
  }
  for (long long c = 0; c < In_.NumberOfCells(); ++c)
  {
    if (ElementDimension(In_.CellTypes[static_cast<std::size_t>(c)]) == 3)
    {
      PlaceCellInterior(c);
    }
  }
  return Output();
}

} // namespace

DegreeElevationResult ElevateDegree(const SmoothingMesh& mesh,
  const GeometryModel& geometry,
  const DegreeElevationOptions& options)
{
  Elevator elevator(mesh, geometry, options);
  return elevator.Run();
}

} // namespace hcs
