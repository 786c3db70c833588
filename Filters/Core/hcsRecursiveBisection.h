// Splitting a mesh into pieces for distributed smoothing: recursive coordinate bisection of the
// cell centroids.
//
// Why this one: the pieces must be compact (the interface, hence the exchange after every
// colour, grows with the piece surface) and of equal size (the ranks wait for the slowest), and
// the split must be the same every time the mesh is read (a piece read alone, or all of them
// together, get the same cells). Cutting the longest side of the centroids' box at the count
// that gives each side its share of the pieces does both, in O(n log pieces), for any number of
// pieces, with ties broken by cell index.
#pragma once

#include <vector>

namespace hcs
{

/// The piece (0 .. pieces - 1) of every cell, from 3 centroid coordinates per cell. Piece sizes
/// differ by at most one cell per bisection level.
std::vector<int> BisectCells(const std::vector<double>& centroids, int pieces);

} // namespace hcs
