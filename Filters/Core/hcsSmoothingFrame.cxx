#include "hcsSmoothingFrame.h"

#include "hcsDistortion.h"
#include "hcsReferenceElement.h"

#include <limits>

namespace hcs
{

namespace
{

// Largest element: a Lagrange hexahedron of the highest order, 3 coordinates per node.
constexpr int MaximumElementCoordinates = 3 * MaximumElementNodeCount;

bool Owns(const PieceCollectives& collectives, long long n)
{
  return !collectives.Distributed() || collectives.Piece()->OwnsNode(n);
}

long long GlobalId(const PieceCollectives& collectives, long long n)
{
  return collectives.Distributed() ? collectives.Piece()->NodeGlobalIds[static_cast<std::size_t>(n)]
                                   : n;
}

Eigen::Vector3d Summed(const PieceCollectives& collectives, ExactSum (&sums)[3])
{
  Eigen::Vector3d v;
  for (int k = 0; k < 3; ++k)
  {
    collectives.Sum(sums[k]);
    v[k] = sums[k].Value();
  }
  return v;
}

// Centroid of the nodes that belong to a cell (the others take no part in the smoothing).
Eigen::Vector3d NodeCentroid(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const PieceCollectives& collectives)
{
  ExactSum sums[3];
  long long count = 0;
  for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
  {
    const auto i = static_cast<std::size_t>(n);
    if (topology.NodeCellOffsets[i + 1] > topology.NodeCellOffsets[i] && Owns(collectives, n))
    {
      for (int k = 0; k < 3; ++k)
      {
        sums[k].Add(mesh.Points[3 * i + static_cast<std::size_t>(k)]);
      }
      ++count;
    }
  }
  const Eigen::Vector3d sum = Summed(collectives, sums);
  count = collectives.Sum(count);
  return count > 0 ? Eigen::Vector3d(sum / static_cast<double>(count)) : sum;
}

// phi_u x phi_v at a face node, zero when the node is not on a face or degenerate there.
Eigen::Vector3d FaceNormalAt(const SmoothingMesh& mesh, const GeometryModel& geometry, long long n)
{
  const auto i = static_cast<std::size_t>(n);
  if (mesh.NodeDimension[i] != 2 || mesh.NodeTag[i] < 1 ||
      mesh.NodeTag[i] > geometry.NumberOfEntities(2))
  {
    return Eigen::Vector3d::Zero();
  }
  double du[3];
  double dv[3];
  geometry.SurfaceD2(mesh.NodeTag[i],
    mesh.NodeParameters[2 * i],
    mesh.NodeParameters[2 * i + 1],
    nullptr,
    du,
    dv,
    nullptr,
    nullptr,
    nullptr);
  const Eigen::Vector3d normal =
    Eigen::Map<const Eigen::Vector3d>(du).cross(Eigen::Map<const Eigen::Vector3d>(dv));
  return normal.allFinite() && normal.norm() >= 1e-300 ? normal : Eigen::Vector3d::Zero();
}

// The face normal at the face node of smallest global id where it is not degenerate; zero if
// there is none.
Eigen::Vector3d FaceNormal(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const GeometryModel& geometry,
  const PieceCollectives& collectives)
{
  long long first = -1;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
  {
    const auto i = static_cast<std::size_t>(n);
    const long long id = GlobalId(collectives, n);
    if ((first >= 0 && id >= first) || !Owns(collectives, n) ||
        topology.NodeCellOffsets[i + 1] == topology.NodeCellOffsets[i])
    {
      continue;
    }
    const Eigen::Vector3d candidate = FaceNormalAt(mesh, geometry, n);
    if (candidate.squaredNorm() > 0.0)
    {
      first = id;
      normal = candidate;
    }
  }
  // The piece that holds the first node overall contributes its normal, the others zero.
  const double none = static_cast<double>(std::numeric_limits<long long>::max());
  const double firstOverall = collectives.Minimum(first >= 0 ? static_cast<double>(first) : none);
  ExactSum sums[3];
  for (int k = 0; k < 3 && first >= 0 && static_cast<double>(first) == firstOverall; ++k)
  {
    sums[k].Add(normal[k]);
  }
  return Summed(collectives, sums);
}

// Sum of the cells' vector areas (Newell).
Eigen::Vector3d CellAreaNormal(const SmoothingMesh& mesh, const PieceCollectives& collectives)
{
  ExactSum sums[3];
  const double* vertices[8];
  for (long long c = 0; c < mesh.NumberOfCells(); ++c)
  {
    if (collectives.Distributed() && !collectives.Piece()->OwnsCell(c))
    {
      continue;
    }
    // The polygon of the corners: the first nodes of a Lagrange cell too.
    const auto begin = mesh.CellOffsets[static_cast<std::size_t>(c)];
    const int count = ElementNodeCount(mesh.CellTypes[static_cast<std::size_t>(c)]);
    for (int a = 0; a < count; ++a)
    {
      vertices[a] =
        mesh.Points.data() + 3 * mesh.CellConnectivity[static_cast<std::size_t>(begin + a)];
    }
    const Eigen::Vector3d area = PolygonVectorArea(vertices, count);
    for (int k = 0; k < 3; ++k)
    {
      sums[k].Add(area[k]);
    }
  }
  return Summed(collectives, sums);
}

// More cells with negative than with positive measure in `frame`.
bool MostCellsNegative(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const PlanarFrame& frame,
  const PieceCollectives& collectives)
{
  long long positive = 0;
  long long negative = 0;
  double X[MaximumElementCoordinates];
  for (long long c = 0; c < mesh.NumberOfCells(); ++c)
  {
    if (collectives.Distributed() && !collectives.Piece()->OwnsCell(c))
    {
      continue;
    }
    const auto begin = mesh.CellOffsets[static_cast<std::size_t>(c)];
    const int count = static_cast<int>(mesh.CellOffsets[static_cast<std::size_t>(c) + 1] - begin);
    for (int a = 0; a < count; ++a)
    {
      frame.Project(
        mesh.Points.data() + 3 * mesh.CellConnectivity[static_cast<std::size_t>(begin + a)],
        X + 2 * a);
    }
    const double measure = ElementMeasure(*topology.CellReference[static_cast<std::size_t>(c)], X);
    positive += measure > 0.0 ? 1 : 0;
    negative += measure < 0.0 ? 1 : 0;
  }
  return collectives.Sum(negative) > collectives.Sum(positive);
}

} // namespace

PlanarFrame MakeSmoothingFrame(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const GeometryModel* geometry,
  const PieceCollectives& collectives)
{
  const Eigen::Vector3d origin = NodeCentroid(mesh, topology, collectives);
  Eigen::Vector3d normal = geometry != nullptr ? FaceNormal(mesh, topology, *geometry, collectives)
                                               : Eigen::Vector3d::Zero();
  if (normal.squaredNorm() == 0.0)
  {
    normal = CellAreaNormal(mesh, collectives);
  }
  if (normal.squaredNorm() == 0.0)
  {
    normal = Eigen::Vector3d::UnitZ();
  }
  const PlanarFrame frame = PlanarFrame::FromNormal(normal, origin);
  return MostCellsNegative(mesh, topology, frame, collectives)
           ? PlanarFrame::FromNormal(-normal, origin)
           : frame;
}

} // namespace hcs
