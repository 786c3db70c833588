// An exact, order-independent sum of doubles.
//
// Why: the smoother's global sums (the objective, the mean quality, the mean cell measure that
// sets the automatic delta) must come out bit-identical whether the cells are summed by one
// thread, by several, or by several MPI ranks each holding a different piece of the mesh. A
// floating-point sum depends on the order of its terms; a sum kept exactly does not. Every
// finite double is an integer multiple of 2^-1074, so a long fixed-point accumulator (a
// Kulisch accumulator: 32-bit digits held in 64-bit words, so that carries can wait) holds any
// sum of doubles exactly. Two accumulators add exactly (integer addition), which makes the sum
// associative and commutative: per thread, per block or per rank partial sums combine in any
// order to the same value, rounded once, correctly, at the end.
//
// Cost: one Add is a frexp, a shift and three integer additions, a few nanoseconds; the
// accumulator is about 600 bytes.
#pragma once

#include <array>
#include <cstdint>

namespace hcs
{

class ExactSum
{
public:
  /// 32-bit digits from 2^-1074 (the smallest subnormal) past 2^1024 (the largest double) with
  /// room for the carries of up to 2^62 terms.
  static constexpr int DigitBits = 32;
  static constexpr int Digits = 70;
  /// The digits plus three counters of the non-finite terms (+inf, -inf, NaN): what must be
  /// summed across ranks, as integers, to merge the accumulators of several ranks.
  static constexpr int IntegerCount = Digits + 3;

  void Add(double x);
  void Add(const ExactSum& other);
  ExactSum& operator+=(double x)
  {
    Add(x);
    return *this;
  }

  /// The sum rounded to the nearest double (ties to even); +-inf or NaN as IEEE addition of the
  /// terms would give when a term was not finite, or when the exact sum overflows.
  double Value() const;

  /// The state as IntegerCount integers, normalized (every digit in [0, 2^32) but the top one,
  /// which carries the sign), and back. Element-wise integer sums of several normalized states
  /// (fewer than 2^30 of them) are valid states: that is how ranks merge their sums.
  void ToIntegers(std::int64_t* out) const;
  void FromIntegers(const std::int64_t* in);

private:
  void Normalize();
  // value = sum_k Digits_[k] 2^(32 k - 1074)
  std::array<std::int64_t, Digits> Digits_{};
  std::int64_t PositiveInfinities_ = 0;
  std::int64_t NegativeInfinities_ = 0;
  std::int64_t NaNs_ = 0;
  /// Terms added since the last normalization: a digit absorbs 2^31 of them without overflow.
  std::int64_t Pending_ = 0;
};

} // namespace hcs
