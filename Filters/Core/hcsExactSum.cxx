#include "hcsExactSum.h"

#include <cmath>
#include <cstdlib>
#include <limits>

namespace hcs
{

namespace
{

constexpr std::int64_t DigitBase = std::int64_t(1) << ExactSum::DigitBits;
constexpr std::uint64_t DigitMask = (std::uint64_t(1) << ExactSum::DigitBits) - 1;
// Bit 0 of the accumulator is worth 2^-1074.
constexpr int Bias = 1074;
// Normalize before a digit could overflow: each Add puts less than 2^32 into a digit.
constexpr std::int64_t PendingLimit = std::int64_t(1) << 30;

// floor(d / 2^32), also for negative d.
std::int64_t CarryOf(std::int64_t d)
{
  return d >= 0 ? d / DigitBase : -((-d + DigitBase - 1) / DigitBase);
}

int BitLength(std::uint64_t v)
{
  int length = 0;
  while (v != 0)
  {
    ++length;
    v >>= 1;
  }
  return length;
}

} // namespace

void ExactSum::Add(double x)
{
  if (!std::isfinite(x))
  {
    ++(std::isnan(x) ? NaNs_ : (x > 0 ? PositiveInfinities_ : NegativeInfinities_));
    return;
  }
  if (x == 0.0)
  {
    return;
  }
  int exponent = 0;
  const double fraction = std::frexp(std::abs(x), &exponent); // [0.5, 1)
  // |x| = magnitude * 2^(position - Bias), magnitude an integer below 2^53.
  auto magnitude = static_cast<std::uint64_t>(std::ldexp(fraction, 53));
  int position = exponent - 53 + Bias;
  if (position < 0)
  {
    magnitude >>= -position; // a subnormal: the bits shifted out are zeros
    position = 0;
  }
  const int digit = position / DigitBits;
  const int shift = position % DigitBits;
  const std::uint64_t low = magnitude << shift;
  const std::uint64_t high = shift > 0 ? magnitude >> (64 - shift) : 0;
  const std::int64_t sign = x < 0 ? -1 : 1;
  Digits_[digit] += sign * static_cast<std::int64_t>(low & DigitMask);
  Digits_[digit + 1] += sign * static_cast<std::int64_t>(low >> DigitBits);
  Digits_[digit + 2] += sign * static_cast<std::int64_t>(high);
  if (++Pending_ >= PendingLimit)
  {
    Normalize();
  }
}

void ExactSum::Add(const ExactSum& other)
{
  ExactSum normalized = other;
  normalized.Normalize();
  Normalize();
  for (int k = 0; k < Digits; ++k)
  {
    Digits_[k] += normalized.Digits_[k];
  }
  PositiveInfinities_ += other.PositiveInfinities_;
  NegativeInfinities_ += other.NegativeInfinities_;
  NaNs_ += other.NaNs_;
  Pending_ = 2; // every digit now holds less than 2^33
}

void ExactSum::Normalize()
{
  for (int k = 0; k + 1 < Digits; ++k)
  {
    const std::int64_t carry = CarryOf(Digits_[k]);
    Digits_[k] -= carry * DigitBase;
    Digits_[k + 1] += carry;
  }
  Pending_ = 0;
}

void ExactSum::ToIntegers(std::int64_t* out) const
{
  ExactSum normalized = *this;
  normalized.Normalize();
  for (int k = 0; k < Digits; ++k)
  {
    out[k] = normalized.Digits_[k];
  }
  out[Digits] = PositiveInfinities_;
  out[Digits + 1] = NegativeInfinities_;
  out[Digits + 2] = NaNs_;
}

void ExactSum::FromIntegers(const std::int64_t* in)
{
  for (int k = 0; k < Digits; ++k)
  {
    Digits_[k] = in[k];
  }
  PositiveInfinities_ = in[Digits];
  NegativeInfinities_ = in[Digits + 1];
  NaNs_ = in[Digits + 2];
  Normalize();
}

double ExactSum::Value() const
{
  if (NaNs_ > 0 || (PositiveInfinities_ > 0 && NegativeInfinities_ > 0))
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  if (PositiveInfinities_ > 0 || NegativeInfinities_ > 0)
  {
    return PositiveInfinities_ > 0 ? std::numeric_limits<double>::infinity()
                                   : -std::numeric_limits<double>::infinity();
  }
  ExactSum sum = *this;
  sum.Normalize();
  double sign = 1.0;
  if (sum.Digits_[Digits - 1] < 0)
  {
    // Negative: round the magnitude (the digits negated, renormalized).
    for (std::int64_t& d : sum.Digits_)
    {
      d = -d;
    }
    sum.Normalize();
    sign = -1.0;
  }
  int top = Digits - 1;
  while (top >= 0 && sum.Digits_[top] == 0)
  {
    --top;
  }
  if (top < 0)
  {
    return 0.0;
  }
  if (sum.Digits_[top] >= DigitBase)
  {
    return sign * std::numeric_limits<double>::infinity(); // far beyond 2^1024
  }
  auto digitAt = [&sum](int k) { return k >= 0 ? static_cast<std::uint64_t>(sum.Digits_[k]) : 0; };
  // The 64 bits from the leading one down, and whether anything below them is nonzero.
  const int length = BitLength(digitAt(top)); // 1 .. 32
  std::uint64_t leading = (digitAt(top) << (64 - length)) | (digitAt(top - 1) << (32 - length));
  if (length < 32)
  {
    leading |= digitAt(top - 2) >> length;
  }
  bool sticky = (digitAt(top - 2) & ((std::uint64_t(1) << length) - 1)) != 0;
  for (int k = top - 3; k >= 0 && !sticky; --k)
  {
    sticky = sum.Digits_[k] != 0;
  }
  // Round the 64 bits to 53, to nearest, ties to even.
  std::uint64_t mantissa = leading >> 11;
  const std::uint64_t rest = leading & 0x7ff;
  if (rest > 0x400 || (rest == 0x400 && (sticky || (mantissa & 1) != 0)))
  {
    ++mantissa;
  }
  // The leading one is worth 2^(32 top + length - 1 - Bias); the mantissa's last bit 52 less.
  const int exponent = DigitBits * top + length - 1 - Bias - 52;
  return sign * std::ldexp(static_cast<double>(mantissa), exponent);
}

} // namespace hcs
