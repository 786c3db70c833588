#include "hcsSmoothingFrame.h"

#include "hcsDistortion.h"
#include "hcsReferenceElement.h"

namespace hcs
{

namespace
{

// Largest element: a Lagrange hexahedron of the highest order, 3 coordinates per node.
constexpr int MaximumElementCoordinates = 3 * MaximumElementNodeCount;

Eigen::Vector3d NodeCentroid(const SmoothingMesh& mesh)
{
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  const long long nodes = mesh.NumberOfNodes();
  for (long long n = 0; n < nodes; ++n)
  {
    origin += Eigen::Map<const Eigen::Vector3d>(mesh.Points.data() + 3 * n);
  }
  return nodes > 0 ? Eigen::Vector3d(origin / static_cast<double>(nodes)) : origin;
}

// phi_u x phi_v at the first face node where the parameterization is not degenerate; zero if
// there is none.
Eigen::Vector3d FaceNormal(const SmoothingMesh& mesh, const GeometryModel& geometry)
{
  const int faces = geometry.NumberOfEntities(2);
  for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
  {
    const auto i = static_cast<std::size_t>(n);
    if (mesh.NodeDimension[i] != 2 || mesh.NodeTag[i] < 1 || mesh.NodeTag[i] > faces)
    {
      continue;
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
    if (normal.allFinite() && normal.norm() >= 1e-300)
    {
      return normal;
    }
  }
  return Eigen::Vector3d::Zero();
}

// Sum of the cells' vector areas (Newell).
Eigen::Vector3d CellAreaNormal(const SmoothingMesh& mesh)
{
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  const double* vertices[8];
  for (long long c = 0; c < mesh.NumberOfCells(); ++c)
  {
    // The polygon of the corners: the first nodes of a Lagrange cell too.
    const auto begin = mesh.CellOffsets[static_cast<std::size_t>(c)];
    const int count = ElementNodeCount(mesh.CellTypes[static_cast<std::size_t>(c)]);
    for (int a = 0; a < count; ++a)
    {
      vertices[a] =
        mesh.Points.data() + 3 * mesh.CellConnectivity[static_cast<std::size_t>(begin + a)];
    }
    normal += PolygonVectorArea(vertices, count);
  }
  return normal;
}

// More cells with negative than with positive measure in `frame`.
bool MostCellsNegative(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const PlanarFrame& frame)
{
  long long positive = 0;
  long long negative = 0;
  double X[MaximumElementCoordinates];
  for (long long c = 0; c < mesh.NumberOfCells(); ++c)
  {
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
  return negative > positive;
}

} // namespace

PlanarFrame MakeSmoothingFrame(const SmoothingMesh& mesh,
  const SmoothingTopology& topology,
  const GeometryModel* geometry)
{
  const Eigen::Vector3d origin = NodeCentroid(mesh);
  Eigen::Vector3d normal =
    geometry != nullptr ? FaceNormal(mesh, *geometry) : Eigen::Vector3d::Zero();
  if (normal.squaredNorm() == 0.0)
  {
    normal = CellAreaNormal(mesh);
  }
  if (normal.squaredNorm() == 0.0)
  {
    normal = Eigen::Vector3d::UnitZ();
  }
  const PlanarFrame frame = PlanarFrame::FromNormal(normal, origin);
  return MostCellsNegative(mesh, topology, frame) ? PlanarFrame::FromNormal(-normal, origin)
                                                  : frame;
}

} // namespace hcs
