// The reader's split into pieces: balanced (sizes differ by at most one cell per level), compact
// (on a regular grid the pieces are the slabs / blocks a hand split would give), deterministic
// (the same split for shuffled ties), for any number of pieces including more than cells.
#include "hcsRecursiveBisection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace
{

std::vector<double> GridCentroids(int nx, int ny, int nz)
{
  std::vector<double> c;
  for (int k = 0; k < nz; ++k)
  {
    for (int j = 0; j < ny; ++j)
    {
      for (int i = 0; i < nx; ++i)
      {
        c.insert(c.end(), { i + 0.5, j + 0.5, k + 0.5 });
      }
    }
  }
  return c;
}

std::vector<long long> Sizes(const std::vector<int>& piece, int pieces)
{
  std::vector<long long> sizes(static_cast<std::size_t>(pieces), 0);
  for (const int p : piece)
  {
    EXPECT_GE(p, 0);
    EXPECT_LT(p, pieces);
    ++sizes[static_cast<std::size_t>(p)];
  }
  return sizes;
}

} // namespace

TEST(RecursiveBisection, BalancedForAnyNumberOfPieces)
{
  const std::vector<double> centroids = GridCentroids(17, 9, 5); // 765 cells
  for (const int pieces : { 1, 2, 3, 4, 5, 7, 8, 64 })
  {
    SCOPED_TRACE(pieces);
    const std::vector<long long> sizes = Sizes(hcs::BisectCells(centroids, pieces), pieces);
    const auto [lo, hi] = std::minmax_element(sizes.begin(), sizes.end());
    // Each level rounds down once: at most one cell per level of difference.
    const int levels = static_cast<int>(std::ceil(std::log2(std::max(pieces, 1))));
    EXPECT_LE(*hi - *lo, std::max(1, levels));
    EXPECT_GT(*lo, 0);
  }
}

TEST(RecursiveBisection, CutsTheLongestSideFirst)
{
  // A 40 x 4 x 4 bar in 4 pieces: four slabs along x, each 10 cells long.
  const std::vector<double> centroids = GridCentroids(40, 4, 4);
  const std::vector<int> piece = hcs::BisectCells(centroids, 4);
  for (std::size_t c = 0; c < piece.size(); ++c)
  {
    const double x = centroids[3 * c];
    EXPECT_EQ(piece[c], static_cast<int>(x / 10.0)) << "cell at x = " << x;
  }
}

TEST(RecursiveBisection, DeterministicAndFineWithMorePiecesThanCells)
{
  const std::vector<double> centroids = GridCentroids(6, 6, 6);
  EXPECT_EQ(hcs::BisectCells(centroids, 5), hcs::BisectCells(centroids, 5));
  const std::vector<double> three = GridCentroids(3, 1, 1);
  const std::vector<int> piece = hcs::BisectCells(three, 8);
  ASSERT_EQ(piece.size(), 3u);
  EXPECT_NE(piece[0], piece[1]);
  EXPECT_NE(piece[1], piece[2]);
  EXPECT_TRUE(hcs::BisectCells({}, 4).empty());
}
