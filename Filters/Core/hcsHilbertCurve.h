// Positions on a Hilbert curve: a numbering of points in which consecutive points are close in
// space (closer, on average, than along a Morton/Z curve, which jumps at every octant).
//
// Used to number a mesh's nodes and cells for memory locality (hcsMeshReordering.h). A pure
// function of the coordinates: the same order on any machine and for any thread count.
#pragma once

#include <cstdint>
#include <vector>

namespace hcs
{

/// Position of point p on the 3D Hilbert curve of order 21 through the box [lower, upper]
/// (a 63-bit key; points outside the box are clamped to it, a flat box axis counts as 0).
std::uint64_t HilbertKey(const double p[3], const double lower[3], const double upper[3]);

/// The permutation that sorts `count` points (xyz, 3 doubles each) by Hilbert key: element i of
/// the result is the index of the i-th point along the curve. Ties keep the input order.
std::vector<long long> HilbertOrder(const double* points, long long count);

/// The same through a given box: pieces of a distributed mesh pass the box of the whole mesh,
/// so that any two points come in the same relative order on every piece.
std::vector<long long> HilbertOrder(const double* points,
  long long count,
  const double lower[3],
  const double upper[3]);

/// The bounding box of `count` points (lower = +inf, upper = -inf when there are none).
void PointBounds(const double* points, long long count, double lower[3], double upper[3]);

} // namespace hcs
