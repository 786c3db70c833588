// The exact sum: against closed forms and an independent exact reference (sums of dyadic
// rationals in 128-bit integers), for any order of the terms and any split into partial sums.
#include "hcsExactSum.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace
{

double SumOf(const std::vector<double>& terms)
{
  hcs::ExactSum sum;
  for (const double t : terms)
  {
    sum.Add(t);
  }
  return sum.Value();
}

// Merges partial sums through their integer states, as ranks do.
double MergedThroughIntegers(const std::vector<double>& terms, int parts)
{
  std::vector<std::int64_t> total(hcs::ExactSum::IntegerCount, 0);
  for (int p = 0; p < parts; ++p)
  {
    hcs::ExactSum partial;
    for (std::size_t i = static_cast<std::size_t>(p); i < terms.size();
         i += static_cast<std::size_t>(parts))
    {
      partial.Add(terms[i]);
    }
    std::vector<std::int64_t> integers(hcs::ExactSum::IntegerCount);
    partial.ToIntegers(integers.data());
    for (int k = 0; k < hcs::ExactSum::IntegerCount; ++k)
    {
      total[static_cast<std::size_t>(k)] += integers[static_cast<std::size_t>(k)];
    }
  }
  hcs::ExactSum merged;
  merged.FromIntegers(total.data());
  return merged.Value();
}

} // namespace

TEST(ExactSum, CancellationThatANaiveSumLoses)
{
  EXPECT_EQ(SumOf({ 1e100, 1.0, -1e100 }), 1.0);
  EXPECT_EQ(SumOf({ 1.0, 1e-30, -1.0 }), 1e-30);
  // The doubles nearest 0.1, 0.2 and 0.3 are 3602879701896397 2^-55, 3602879701896397 2^-54 and
  // 5404319552844595 2^-54: their exact sum is 2^-55 (a naive sum gives 2^-54).
  EXPECT_EQ(SumOf({ 0.1, 0.2, -0.3 }), std::ldexp(1.0, -55));
  EXPECT_EQ(SumOf({}), 0.0);
  EXPECT_EQ(SumOf({ -2.5, -0.5 }), -3.0);
}

TEST(ExactSum, ExtremeMagnitudes)
{
  const double tiny = std::numeric_limits<double>::denorm_min();
  EXPECT_EQ(SumOf({ tiny, tiny, tiny }), 3 * tiny);
  const double big = std::numeric_limits<double>::max();
  EXPECT_EQ(SumOf({ big, -big, big }), big);
  EXPECT_EQ(SumOf({ big, big }), std::numeric_limits<double>::infinity());
  EXPECT_EQ(SumOf({ -big, -big }), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(SumOf({ big, tiny, -big }), tiny);
}

TEST(ExactSum, NonFiniteTermsBehaveLikeIEEEAddition)
{
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(SumOf({ 1.0, inf }), inf);
  EXPECT_EQ(SumOf({ -inf, 1.0 }), -inf);
  EXPECT_TRUE(std::isnan(SumOf({ inf, -inf })));
  EXPECT_TRUE(std::isnan(SumOf({ 1.0, std::nan("") })));
}

TEST(ExactSum, RoundsTheExactValueToNearestEven)
{
  // 1 + 2^-53 is a tie between 1 and 1 + 2^-52: even is 1. With any further positive bit
  // (sticky) it rounds up. 1 + 3 * 2^-54 is above the tie: up.
  EXPECT_EQ(SumOf({ 1.0, std::ldexp(1.0, -53) }), 1.0);
  EXPECT_EQ(
    SumOf({ 1.0, std::ldexp(1.0, -53), std::ldexp(1.0, -200) }), 1.0 + std::ldexp(1.0, -52));
  EXPECT_EQ(
    SumOf({ 1.0 + std::ldexp(1.0, -52), std::ldexp(1.0, -53) }), 1.0 + std::ldexp(1.0, -51));
  EXPECT_EQ(SumOf({ 1.0, std::ldexp(3.0, -54) }), 1.0 + std::ldexp(1.0, -52));
}

TEST(ExactSum, MatchesAnIndependentExactReferenceInAnyOrderAndSplit)
{
  // Terms k * 2^-40 with integer k: their exact sum is an integer times 2^-40, which a 64-bit
  // integer holds; converting it to double rounds it once, to nearest.
  std::mt19937_64 random(5);
  std::uniform_int_distribution<std::int64_t> k(-(std::int64_t(1) << 50), std::int64_t(1) << 50);
  std::vector<double> terms;
  std::int64_t exact = 0;
  for (int i = 0; i < 2000; ++i)
  {
    const std::int64_t v = k(random);
    exact += v;
    terms.push_back(std::ldexp(static_cast<double>(v), -40));
  }
  const double reference = std::ldexp(static_cast<double>(exact), -40);
  EXPECT_EQ(SumOf(terms), reference);
  for (int trial = 0; trial < 5; ++trial)
  {
    std::shuffle(terms.begin(), terms.end(), random);
    EXPECT_EQ(SumOf(terms), reference);
    EXPECT_EQ(MergedThroughIntegers(terms, 1 + trial), reference);
  }
}

TEST(ExactSum, WideDynamicRangeIsOrderIndependent)
{
  // Magnitudes over 600 orders: a naive sum depends on the order; the exact one must not.
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-1000, 1000);
  std::vector<double> terms;
  for (int i = 0; i < 5000; ++i)
  {
    terms.push_back(std::ldexp(mantissa(random), exponent(random)));
  }
  const double first = SumOf(terms);
  bool naiveDiffers = false;
  double naive0 = 0.0;
  for (const double t : terms)
  {
    naive0 += t;
  }
  for (int trial = 0; trial < 5; ++trial)
  {
    std::shuffle(terms.begin(), terms.end(), random);
    EXPECT_EQ(SumOf(terms), first);
    EXPECT_EQ(MergedThroughIntegers(terms, 3), first);
    hcs::ExactSum a;
    hcs::ExactSum b;
    for (std::size_t i = 0; i < terms.size(); ++i)
    {
      (i % 2 ? a : b).Add(terms[i]);
    }
    a.Add(b);
    EXPECT_EQ(a.Value(), first);
    double naive = 0.0;
    for (const double t : terms)
    {
      naive += t;
    }
    naiveDiffers = naiveDiffers || naive != naive0;
  }
  EXPECT_TRUE(naiveDiffers) << "the test terms do not exercise the order";
}
