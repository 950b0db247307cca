// keel::math::exp — e^x from IEEE-754 basic operations only, bitwise identical on every target
// compiled with keel::deterministic (the C libraries' exp differ by 1 ulp on some arguments; same
// reason as keel/math/sincos.hpp). The controller uses it for the fallback's torque decay
// factor exp(−Δt/T).
//
// Method (Cody & Waite 1980, ch. 6):
//   1. k = nearest integer to x / ln 2, r + r_lo = (x − k L1) − k L2 (double-double) with
//      L1 + L2 = ln 2 to 2^-86;
//      L1 has 32 significant bits, so k L1 is exact for |k| < 2^21 (|k| ≤ 1075 here) and
//      |r| ≤ ln2 / 2 + tiny.
//   2. e^r = 1 + r + r² (1/2! + r (1/3! + … + r 1/15!)), Horner form, 1 + r compensated; the
//      first omitted term, r^16/16!, is below 2.2e-21 relative.
//   3. e^x = e^r · 2^k, 2^k built from its bit pattern: exact unless the result is subnormal,
//      where the second of two scalings rounds once.
// x > 709.78 gives +inf, x < −745.14 gives +0, NaN gives NaN, −inf gives +0.
// Accuracy against long double: keel_exp_test (host_tests/math) asserts < 1 ulp (faithful rounding).
// Float: evaluated in double and rounded once.
#pragma once

#include <cstdint>
#include <cstring>
#include <limits>

namespace keel::math {

namespace detail {

inline constexpr double kInvLn2 = 0x1.71547652b82fep+0;
inline constexpr double kLn2Hi = 0x1.62e42fee00000p-1;  // 32 significant bits
inline constexpr double kLn2Lo = 0x1.a39ef35793c76p-33;
inline constexpr double kExpOverflow = 0x1.62e42fefa39efp+9;    // ln(DBL_MAX) = 709.78…
inline constexpr double kExpUnderflow = -0x1.74910d52d3052p+9;  // ln(2^-1075) = −745.13…
// 1.5 · 2^52: adding and subtracting it rounds |v| < 2^51 to the nearest integer.
inline constexpr double kExpRoundShift = 6755399441055744.0;

/// 2^e as a double, e in [−1022, 1023] (a normal number: exact).
inline double pow2(int e) {
  const std::uint64_t b = static_cast<std::uint64_t>(e + 1023) << 52;
  double d;
  std::memcpy(&d, &b, sizeof d);
  return d;
}

}  // namespace detail

/// e^x.
inline double exp(double x) {
  if (!(x == x)) return x + x;                                   // NaN
  if (x > detail::kExpOverflow) return std::numeric_limits<double>::infinity();
  if (x < detail::kExpUnderflow) return 0.0;                     // also −inf
  const double kd = (x * detail::kInvLn2 + detail::kExpRoundShift) - detail::kExpRoundShift;
  const int k = static_cast<int>(kd);                           // |k| ≤ 1075, exact
  // r + r_lo = x − k ln 2: h is exact (k L1 is exact and close to x), the rounding error of
  // h − k L2 is recovered by Fast2Sum (|h| ≥ |k L2|).
  const double h = x - kd * detail::kLn2Hi;
  const double m = kd * detail::kLn2Lo;
  const double r = h - m;
  const double r_lo = (h - r) - m;
  const double p =
      1.0 / 2.0 +
      r * (1.0 / 6.0 +
      r * (1.0 / 24.0 +
      r * (1.0 / 120.0 +
      r * (1.0 / 720.0 +
      r * (1.0 / 5040.0 +
      r * (1.0 / 40320.0 +
      r * (1.0 / 362880.0 +
      r * (1.0 / 3628800.0 +
      r * (1.0 / 39916800.0 +
      r * (1.0 / 479001600.0 +
      r * (1.0 / 6227020800.0 +
      r * (1.0 / 87178291200.0 +
      r * (1.0 / 1307674368000.0)))))))))))));
  // e^r = 1 + r + r² p in [0.70, 1.42]: 1 + r by Fast2Sum, its error and the small terms added once.
  const double s1 = 1.0 + r;
  const double er = s1 + ((((1.0 - s1) + r) + r_lo) + (r * r) * p);
  if (k > 1023) return (er * detail::pow2(k - 1)) * 2.0;            // overflow to inf if it must
  if (k < -1021) return (er * detail::pow2(k + 1000)) * detail::pow2(-1000);  // subnormal
  return er * detail::pow2(k);
}

/// Single precision: evaluated in double, rounded once to float.
inline float exp(float x) { return static_cast<float>(exp(static_cast<double>(x))); }

}  // namespace keel::math
