#include "hcsRecursiveBisection.h"

#include <algorithm>
#include <limits>
#include <numeric>

namespace hcs
{

namespace
{

using Iterator = std::vector<long long>::iterator;

// The axis along which the centroids of [first, last) spread most.
int LongestAxis(const std::vector<double>& centroids, Iterator first, Iterator last)
{
  double lo[3] = { std::numeric_limits<double>::infinity(),
    std::numeric_limits<double>::infinity(),
    std::numeric_limits<double>::infinity() };
  double hi[3] = { -lo[0], -lo[1], -lo[2] };
  for (Iterator it = first; it != last; ++it)
  {
    for (int a = 0; a < 3; ++a)
    {
      const double x = centroids[static_cast<std::size_t>(3 * *it + a)];
      lo[a] = std::min(lo[a], x);
      hi[a] = std::max(hi[a], x);
    }
  }
  int axis = 0;
  for (int a = 1; a < 3; ++a)
  {
    axis = hi[a] - lo[a] > hi[axis] - lo[axis] ? a : axis;
  }
  return axis;
}

void Bisect(const std::vector<double>& centroids,
  Iterator first,
  Iterator last,
  int pieces,
  int firstPiece,
  std::vector<int>& piece)
{
  if (pieces <= 1 || last - first <= 1)
  {
    for (Iterator it = first; it != last; ++it)
    {
      piece[static_cast<std::size_t>(*it)] = firstPiece;
    }
    return;
  }
  const int left = pieces / 2;
  const auto count = static_cast<long long>(last - first);
  const Iterator middle = first + count * left / pieces;
  const int axis = LongestAxis(centroids, first, last);
  std::nth_element(first,
    middle,
    last,
    [&centroids, axis](long long a, long long b)
    {
      const double xa = centroids[static_cast<std::size_t>(3 * a + axis)];
      const double xb = centroids[static_cast<std::size_t>(3 * b + axis)];
      return xa < xb || (xa == xb && a < b);
    });
  Bisect(centroids, first, middle, left, firstPiece, piece);
  Bisect(centroids, middle, last, pieces - left, firstPiece + left, piece);
}

} // namespace

std::vector<int> BisectCells(const std::vector<double>& centroids, int pieces)
{
  const auto cells = static_cast<long long>(centroids.size() / 3);
  std::vector<long long> order(static_cast<std::size_t>(cells));
  std::iota(order.begin(), order.end(), 0);
  std::vector<int> piece(static_cast<std::size_t>(cells), 0);
  Bisect(centroids, order.begin(), order.end(), std::max(1, pieces), 0, piece);
  return piece;
}

} // namespace hcs
