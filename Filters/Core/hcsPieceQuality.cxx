#include "hcsPieceQuality.h"

#include "hcsExactSum.h"

#include <cmath>
#include <limits>

namespace hcs
{

QualityStatistics PieceQualityStatistics(const double* quality,
  const double* scaledJacobian,
  const unsigned char* inverted,
  long long count,
  const PieceCollectives& collectives)
{
  std::int64_t counts[2] = { count, 0 };
  double minima[3] = { std::numeric_limits<double>::infinity(),
    -std::numeric_limits<double>::infinity(), // the maximum, negated below
    std::numeric_limits<double>::infinity() };
  ExactSum sum;
  for (long long i = 0; i < count; ++i)
  {
    counts[1] += inverted[i] ? 1 : 0;
    minima[0] = std::min(minima[0], quality[i]);
    minima[1] = std::max(minima[1], quality[i]);
    minima[2] = std::min(minima[2], scaledJacobian[i]);
    sum.Add(quality[i]);
  }
  minima[1] = -minima[1];
  collectives.SumIntegers(counts, 2);
  collectives.Minimum(minima, 3);
  collectives.Sum(sum);
  QualityStatistics stats;
  if (counts[0] <= 0)
  {
    return stats;
  }
  stats.Count = counts[0];
  stats.Inverted = counts[1];
  stats.Minimum = minima[0];
  stats.Maximum = -minima[1];
  stats.MinimumScaledJacobian = minima[2];
  stats.Mean = sum.Value() / static_cast<double>(stats.Count);
  ExactSum squares;
  for (long long i = 0; i < count; ++i)
  {
    squares.Add((quality[i] - stats.Mean) * (quality[i] - stats.Mean));
  }
  collectives.Sum(squares);
  stats.StandardDeviation = std::sqrt(squares.Value() / static_cast<double>(stats.Count));
  return stats;
}

bool PiecePlanarFrame(const MeshView& mesh,
  const unsigned char* use,
  const PieceCollectives& collectives,
  PlanarFrame& frame)
{
  frame = PlanarFrame();
  ExactSum sums[6]; // vector area, then the sum of the cell nodes
  std::int64_t count = 0;
  for (long long c = 0; c < mesh.NumberOfCells; ++c)
  {
    const ElementType type = mesh.Types[c];
    if (ElementDimension(type) != 2 || (use && !use[c]))
    {
      continue;
    }
    const int nodes = ElementNodeCount(type);
    const double* vertices[4];
    for (int i = 0; i < nodes; ++i)
    {
      vertices[i] = mesh.Points + 3 * mesh.Connectivity[mesh.Offsets[c] + i];
      for (int k = 0; k < 3; ++k)
      {
        sums[3 + k].Add(vertices[i][k]);
      }
      ++count;
    }
    const Eigen::Vector3d area = PolygonVectorArea(vertices, nodes);
    for (int k = 0; k < 3; ++k)
    {
      sums[k].Add(area[k]);
    }
  }
  collectives.SumIntegers(&count, 1);
  Eigen::Vector3d area;
  Eigen::Vector3d centroid;
  for (int k = 0; k < 3; ++k)
  {
    collectives.Sum(sums[k]);
    collectives.Sum(sums[3 + k]);
    area[k] = sums[k].Value();
    centroid[k] = sums[3 + k].Value();
  }
  if (count == 0 || !(area.norm() > 0.0))
  {
    return false;
  }
  frame = PlanarFrame::FromNormal(area, centroid / static_cast<double>(count));
  return true;
}

double PieceMaximumPlaneDistance(const MeshView& mesh,
  const PlanarFrame& frame,
  const PieceCollectives& collectives)
{
  return collectives.Maximum(MaximumPlaneDistance(mesh, frame));
}

} // namespace hcs
