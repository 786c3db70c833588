#include "hcsMeshQuality.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hcs
{

const ReferenceElement& CellReferenceElement(const MeshView& mesh, long long c)
{
  const ElementType type = mesh.Types[c];
  return ReferenceElement::Get(type, CellOrder(type, mesh.Offsets[c + 1] - mesh.Offsets[c]));
}

void GatherCellCoordinates(const MeshView& mesh, long long c, double* X)
{
  const ElementType type = mesh.Types[c];
  const int dim = ElementDimension(type);
  const long long begin = mesh.Offsets[c];
  const int nodes = static_cast<int>(mesh.Offsets[c + 1] - begin);
  for (int i = 0; i < nodes; ++i)
  {
    const double* p = mesh.Points + 3 * mesh.Connectivity[begin + i];
    if (dim == 2 && !mesh.PerCellPlanarFrames)
    {
      mesh.Frame.Project(p, X + 2 * i);
    }
    else if (dim == 2)
    {
      // Project below, once the cell's own normal is known; keep 3D for now.
      X[3 * i] = p[0];
      X[3 * i + 1] = p[1];
      X[3 * i + 2] = p[2];
    }
    else
    {
      X[3 * i] = p[0];
      X[3 * i + 1] = p[1];
      X[3 * i + 2] = p[2];
    }
  }
  if (dim == 2 && mesh.PerCellPlanarFrames)
  {
    // The polygon of the corners (the first nodes of a Lagrange cell too).
    const double* vertices[4] = { X, X + 3, X + 6, X + 9 };
    const Eigen::Vector3d area = PolygonVectorArea(vertices, ElementNodeCount(type));
    const PlanarFrame frame =
      area.norm() > 0.0 ? PlanarFrame::FromNormal(area, Eigen::Map<const Eigen::Vector3d>(X))
                        : PlanarFrame();
    // In place: node i is read (X + 3i) before X + 2i, X + 2i + 1 < X + 3(i + 1) are written.
    for (int i = 0; i < nodes; ++i)
    {
      double projected[2];
      frame.Project(X + 3 * i, projected);
      X[2 * i] = projected[0];
      X[2 * i + 1] = projected[1];
    }
  }
}

double MaximumPlaneDistance(const MeshView& mesh, const PlanarFrame& frame)
{
  double distance = 0.0;
  for (long long c = 0; c < mesh.NumberOfCells; ++c)
  {
    if (ElementDimension(mesh.Types[c]) != 2)
    {
      continue;
    }
    for (long long k = mesh.Offsets[c]; k < mesh.Offsets[c + 1]; ++k)
    {
      const Eigen::Map<const Eigen::Vector3d> p(mesh.Points + 3 * mesh.Connectivity[k]);
      distance = std::max(distance, std::abs((p - frame.Origin).dot(frame.Normal)));
    }
  }
  return distance;
}

QualityStatistics ComputeQualityStatistics(const double* quality,
  const double* scaledJacobian,
  const unsigned char* inverted,
  long long count)
{
  QualityStatistics stats;
  if (count <= 0)
  {
    return stats;
  }
  stats.Count = count;
  stats.Minimum = std::numeric_limits<double>::infinity();
  stats.Maximum = -std::numeric_limits<double>::infinity();
  stats.MinimumScaledJacobian = std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (long long i = 0; i < count; ++i)
  {
    stats.Inverted += inverted[i] ? 1 : 0;
    stats.Minimum = std::min(stats.Minimum, quality[i]);
    stats.Maximum = std::max(stats.Maximum, quality[i]);
    stats.MinimumScaledJacobian = std::min(stats.MinimumScaledJacobian, scaledJacobian[i]);
    sum += quality[i];
  }
  stats.Mean = sum / count;
  // Two-pass variance: qualities are in [0, 1], the second pass costs nothing and avoids the
  // cancellation of the one-pass formula.
  double squares = 0.0;
  for (long long i = 0; i < count; ++i)
  {
    squares += (quality[i] - stats.Mean) * (quality[i] - stats.Mean);
  }
  stats.StandardDeviation = std::sqrt(squares / count);
  return stats;
}

namespace
{
bool AllFinite(const double* values, int count)
{
  return std::all_of(values, values + count, [](double v) { return std::isfinite(v); });
}

ElementQuality UndefinedQuality()
{
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ElementQuality quality{};
  quality.Distortion = nan;
  quality.Quality = nan;
  quality.MinimumScaledJacobian = nan;
  quality.MinimumDeterminant = nan;
  // Not proved valid, which is what Inverted means (and what the step guard must assume).
  quality.Inverted = true;
  quality.Validity = JacobianVerdict::Undecided;
  return quality;
}
} // namespace

MeshQuality EvaluateMeshQuality(const MeshView& mesh, double delta)
{
  MeshQuality result;
  const long long n = mesh.NumberOfCells;
  result.Distortion.resize(n);
  result.Quality.resize(n);
  result.Inverted.resize(n);
  result.MinimumScaledJacobian.resize(n);
  result.MinimumDeterminant.resize(n);
  long long largest = 8;
  for (long long c = 0; c < n; ++c)
  {
    largest = std::max(largest, mesh.Offsets[c + 1] - mesh.Offsets[c]);
  }
  std::vector<double> coordinates(static_cast<std::size_t>(3 * largest));
  double* X = coordinates.data();
  // Per-type gathering for the statistics.
  std::array<std::vector<double>, NumberOfElementTypes> q, sj;
  std::array<std::vector<unsigned char>, NumberOfElementTypes> inv;
  for (long long c = 0; c < n; ++c)
  {
    const ElementType type = mesh.Types[c];
    GatherCellCoordinates(mesh, c, X);
    const ReferenceElement& ref = CellReferenceElement(mesh, c);
    ElementQuality quality = EvaluateElementQuality(ref, X);
    if (!AllFinite(X, 3 * static_cast<int>(mesh.Offsets[c + 1] - mesh.Offsets[c])))
    {
      // A NaN or infinite coordinate makes every comparison false: the cell would pass for
      // inverted (or for valid) with a made-up value. It has no quality.
      quality = UndefinedQuality();
    }
    if (delta > 0.0 && !std::isnan(quality.Quality))
    {
      result.Distortion[c] = ElementDistortion(ref, X, delta);
      result.Quality[c] = quality.Inverted ? 0.0 : 1.0 / result.Distortion[c];
    }
    else
    {
      result.Distortion[c] = quality.Distortion;
      result.Quality[c] = quality.Quality;
    }
    result.Inverted[c] = quality.Inverted ? 1 : 0;
    result.MinimumScaledJacobian[c] = quality.MinimumScaledJacobian;
    result.MinimumDeterminant[c] = quality.MinimumDeterminant;
    const int t = static_cast<int>(type);
    q[t].push_back(quality.Quality);
    sj[t].push_back(quality.MinimumScaledJacobian);
    inv[t].push_back(result.Inverted[c]);
  }
  for (int t = 0; t < NumberOfElementTypes; ++t)
  {
    result.PerType[t] = ComputeQualityStatistics(
      q[t].data(), sj[t].data(), inv[t].data(), static_cast<long long>(q[t].size()));
  }
  result.Overall = ComputeQualityStatistics(
    result.Quality.data(), result.MinimumScaledJacobian.data(), result.Inverted.data(), n);
  return result;
}

bool ComputeMeshPlanarFrame(const MeshView& mesh, PlanarFrame& frame)
{
  frame = PlanarFrame();
  Eigen::Vector3d area = Eigen::Vector3d::Zero();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  long long count = 0;
  for (long long c = 0; c < mesh.NumberOfCells; ++c)
  {
    const ElementType type = mesh.Types[c];
    if (ElementDimension(type) != 2)
    {
      continue;
    }
    const int nodes = ElementNodeCount(type);
    const double* vertices[4];
    for (int i = 0; i < nodes; ++i)
    {
      vertices[i] = mesh.Points + 3 * mesh.Connectivity[mesh.Offsets[c] + i];
      centroid += Eigen::Map<const Eigen::Vector3d>(vertices[i]);
      ++count;
    }
    area += PolygonVectorArea(vertices, nodes);
  }
  if (count == 0 || !(area.norm() > 0.0))
  {
    return false;
  }
  frame = PlanarFrame::FromNormal(area, centroid / static_cast<double>(count));
  return true;
}

} // namespace hcs
