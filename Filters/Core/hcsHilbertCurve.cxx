#include "hcsHilbertCurve.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace hcs
{

namespace
{
constexpr int Bits = 21; // per axis: 3 x 21 = 63 bits

// Transposed Hilbert index of grid point x (Skilling, "Programming the Hilbert curve", 2004):
// in place, x becomes the Hilbert index distributed over the three coordinates.
void AxesToTranspose(std::uint32_t x[3])
{
  const std::uint32_t top = 1u << (Bits - 1);
  for (std::uint32_t q = top; q > 1; q >>= 1)
  {
    const std::uint32_t p = q - 1;
    for (int i = 0; i < 3; ++i)
    {
      if (x[i] & q)
      {
        x[0] ^= p; // invert
      }
      else
      {
        const std::uint32_t t = (x[0] ^ x[i]) & p; // exchange
        x[0] ^= t;
        x[i] ^= t;
      }
    }
  }
  for (int i = 1; i < 3; ++i) // Gray encode
  {
    x[i] ^= x[i - 1];
  }
  std::uint32_t t = 0;
  for (std::uint32_t q = top; q > 1; q >>= 1)
  {
    if (x[2] & q)
    {
      t ^= q - 1;
    }
  }
  for (int i = 0; i < 3; ++i)
  {
    x[i] ^= t;
  }
}
} // namespace

std::uint64_t HilbertKey(const double p[3], const double lower[3], const double upper[3])
{
  constexpr double cells = static_cast<double>(1u << Bits);
  std::uint32_t x[3];
  for (int i = 0; i < 3; ++i)
  {
    const double extent = upper[i] - lower[i];
    const double t = extent > 0.0 ? (p[i] - lower[i]) / extent : 0.0;
    const double scaled = std::clamp(t, 0.0, 1.0) * cells;
    x[i] = static_cast<std::uint32_t>(std::min(scaled, cells - 1.0));
  }
  AxesToTranspose(x);
  // Interleave the transposed bits, most significant first: x[0] holds the top bit of each triple.
  std::uint64_t key = 0;
  for (int b = Bits - 1; b >= 0; --b)
  {
    for (int i = 0; i < 3; ++i)
    {
      key = (key << 1) | ((x[i] >> b) & 1u);
    }
  }
  return key;
}

void PointBounds(const double* points, long long count, double lower[3], double upper[3])
{
  for (int i = 0; i < 3; ++i)
  {
    lower[i] = std::numeric_limits<double>::infinity();
    upper[i] = -std::numeric_limits<double>::infinity();
  }
  for (long long n = 0; n < count; ++n)
  {
    for (int i = 0; i < 3; ++i)
    {
      lower[i] = std::min(lower[i], points[3 * n + i]);
      upper[i] = std::max(upper[i], points[3 * n + i]);
    }
  }
}

std::vector<long long> HilbertOrder(const double* points, long long count)
{
  double lower[3];
  double upper[3];
  PointBounds(points, count, lower, upper);
  return HilbertOrder(points, count, lower, upper);
}

std::vector<long long> HilbertOrder(const double* points,
  long long count,
  const double lower[3],
  const double upper[3])
{
  std::vector<std::pair<std::uint64_t, long long>> keyed(static_cast<std::size_t>(count));
  for (long long n = 0; n < count; ++n)
  {
    keyed[static_cast<std::size_t>(n)] = { HilbertKey(points + 3 * n, lower, upper), n };
  }
  // (key, index) pairs are distinct, so a plain sort is deterministic and keeps ties in order.
  std::sort(keyed.begin(), keyed.end());
  std::vector<long long> order(static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < keyed.size(); ++i)
  {
    order[i] = keyed[i].second;
  }
  return order;
}

} // namespace hcs
