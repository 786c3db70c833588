// The fast h^(-1/3) of the 3D distortion against the C library, over the whole range of
// determinants a mesh can produce (and the library fallback at the ends).
#include "hcsDistortion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

TEST(InverseCubeRoot, MatchesTheLibraryToAFewUlps)
{
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> exponent(-700.0, 700.0);
  double worst = 0.0;
  for (int k = 0; k < 200000; ++k)
  {
    const double h = std::exp(exponent(rng));
    const double reference = 1.0 / std::cbrt(h);
    worst = std::max(worst, std::abs(hcs::InverseCubeRoot(h) / reference - 1.0));
  }
  EXPECT_LT(worst, 1e-15);
  for (const double h : { 1e-310, 1e-300, 1.0, 8.0, 0.125, 1e300, 1e307 })
  {
    EXPECT_NEAR(hcs::InverseCubeRoot(h) * std::cbrt(h), 1.0, 1e-15) << h;
  }
  EXPECT_NEAR(hcs::InverseCubeRoot(8.0), 0.5, 1e-15);
}
