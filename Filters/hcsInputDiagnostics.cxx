#include "hcsInputDiagnostics.h"

#include "hcsReferenceElement.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace hcs
{

namespace
{
/// Nodes used by at least one cell.
std::vector<char> UsedNodes(const SmoothingMesh& mesh)
{
  std::vector<char> used(static_cast<std::size_t>(mesh.NumberOfNodes()), 0);
  for (const long long node : mesh.CellConnectivity)
  {
    used[static_cast<std::size_t>(node)] = 1;
  }
  return used;
}

const double* At(const SmoothingMesh& mesh, long long node)
{
  return mesh.Points.data() + 3 * node;
}

double Length(const double v[3])
{
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/// Largest |det| / (product of edge lengths) over the corners of cell c: 0 for a flat cell.
double LargestCornerRatio(const SmoothingMesh& mesh, long long c)
{
  const ReferenceElement& reference = ReferenceElement::Get(mesh.CellTypes[c]);
  const long long* nodes = mesh.CellConnectivity.data() + mesh.CellOffsets[c];
  const int dim = ElementDimension(mesh.CellTypes[c]);
  double largest = 0.0;
  for (int k = 0; k < reference.NumberOfCornerFrames(); ++k)
  {
    const CornerFrame& frame = reference.GetCornerFrame(k);
    double e[3][3];
    double lengths = 1.0;
    for (int j = 0; j < dim; ++j)
    {
      for (int i = 0; i < 3; ++i)
      {
        e[j][i] = At(mesh, nodes[frame.Neighbors[j]])[i] - At(mesh, nodes[frame.Node])[i];
      }
      lengths *= Length(e[j]);
    }
    const double cross[3] = { e[0][1] * e[1][2] - e[0][2] * e[1][1],
      e[0][2] * e[1][0] - e[0][0] * e[1][2],
      e[0][0] * e[1][1] - e[0][1] * e[1][0] };
    const double det = dim == 2
                         ? Length(cross)
                         : std::abs(cross[0] * e[2][0] + cross[1] * e[2][1] + cross[2] * e[2][2]);
    largest = lengths > 0.0 ? std::max(largest, det / lengths) : largest;
  }
  return largest;
}
} // namespace

long long FirstNonFiniteNode(const SmoothingMesh& mesh)
{
  const std::vector<char> used = UsedNodes(mesh);
  for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
  {
    const double* p = At(mesh, n);
    if (used[n] && !(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])))
    {
      return n;
    }
  }
  return -1;
}

long long FarthestNodeOutside(const SmoothingMesh& mesh,
  const double minimum[3],
  const double maximum[3],
  double reach,
  double& distance)
{
  const std::vector<char> used = UsedNodes(mesh);
  long long farthest = -1;
  distance = 0.0;
  for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
  {
    const double* p = At(mesh, n);
    double outside[3];
    for (int i = 0; i < 3; ++i)
    {
      outside[i] = std::max({ minimum[i] - p[i], p[i] - maximum[i], 0.0 });
    }
    const double d = Length(outside);
    if (used[n] && d > reach && d > distance)
    {
      farthest = n;
      distance = d;
    }
  }
  return farthest;
}

CoincidentNodes FindCoincidentNodes(const SmoothingMesh& mesh, double tolerance)
{
  const std::vector<char> used = UsedNodes(mesh);
  std::vector<long long> order;
  for (long long n = 0; n < mesh.NumberOfNodes(); ++n)
  {
    if (used[n])
    {
      order.push_back(n);
    }
  }
  // Lexicographic order puts coincident nodes next to each other (up to ties within the
  // tolerance across the first coordinate, which only matter for near-duplicates).
  std::sort(order.begin(),
    order.end(),
    [&](long long a, long long b)
    {
      return std::lexicographical_compare(
        At(mesh, a), At(mesh, a) + 3, At(mesh, b), At(mesh, b) + 3);
    });
  CoincidentNodes result;
  for (std::size_t i = 1; i < order.size(); ++i)
  {
    const double* a = At(mesh, order[i - 1]);
    const double* b = At(mesh, order[i]);
    if (std::abs(a[0] - b[0]) <= tolerance && std::abs(a[1] - b[1]) <= tolerance &&
        std::abs(a[2] - b[2]) <= tolerance)
    {
      if (result.Count++ == 0)
      {
        result.First = std::min(order[i - 1], order[i]);
        result.Second = std::max(order[i - 1], order[i]);
      }
    }
  }
  return result;
}

DegenerateCells FindDegenerateCells(const SmoothingMesh& mesh)
{
  DegenerateCells result;
  for (long long c = 0; c < mesh.NumberOfCells(); ++c)
  {
    if (LargestCornerRatio(mesh, c) <= 1e-10)
    {
      result.First = result.Count++ == 0 ? c : result.First;
    }
  }
  return result;
}

} // namespace hcs
