// sin and cos of one joint angle together, inline (no libm call): Cody-Waite reduction by pi/2
// (two-part constant, exact k * kPio2Hi for |k| < 2^20) to r in [-pi/4, pi/4], then the Taylor
// series of sin to r^17 and of cos to r^16 (truncation < 3e-18 relative on that interval), and
// the quadrant swap. Error within a couple of ulp of std::sin / std::cos (checked by
// host_tests/codegen/sincos_test.cpp). Arguments with |x| >= 1e5 and non-finite ones fall back
// to std::sin / std::cos. float is evaluated in double and rounded once.
#pragma once

#include <cmath>

namespace keel::spatial {

template <typename S>
struct SinCos {
  S s;  ///< sin x
  S c;  ///< cos x
};

namespace detail {
inline constexpr double kTwoOverPi = 0.63661977236758138;
inline constexpr double kPio2Hi = 1.5707963267341256;     // pi/2 to 33 significant bits
inline constexpr double kPio2Lo = 6.077100506506192e-11;  // pi/2 - kPio2Hi

[[gnu::always_inline]] inline SinCos<double> sinCosDouble(double x) {
  if (!(std::fabs(x) < 1e5)) return {std::sin(x), std::cos(x)};
  const double t = x * kTwoOverPi;
  const int k = static_cast<int>(t >= 0 ? t + 0.5 : t - 0.5);
  const double kd = k;
  const double r = (x - kd * kPio2Hi) - kd * kPio2Lo;
  const double r2 = r * r;
  // sin r = r + r^3 (-1/3! + r^2 (1/5! - ...)), cos r = 1 - r^2/2 + r^4 (1/4! - r^2 (1/6! - ...)).
  const double ps =
      -1.0 / 6 +
      r2 * (1.0 / 120 +
            r2 * (-1.0 / 5040 +
                  r2 * (1.0 / 362880 +
                        r2 * (-1.0 / 39916800 +
                              r2 * (1.0 / 6227020800 + r2 * (-1.0 / 1307674368000 + r2 * (1.0 / 355687428096000)))))));
  const double pc =
      1.0 / 24 +
      r2 * (-1.0 / 720 +
            r2 * (1.0 / 40320 +
                  r2 * (-1.0 / 3628800 +
                        r2 * (1.0 / 479001600 + r2 * (-1.0 / 87178291200 + r2 * (1.0 / 20922789888000))))));
  const double sr = r + (r * r2) * ps;
  const double cr = (1.0 - 0.5 * r2) + (r2 * r2) * pc;
  switch (k & 3) {
    case 0:
      return {sr, cr};
    case 1:
      return {cr, -sr};
    case 2:
      return {-sr, -cr};
    default:
      return {-cr, sr};
  }
}
}  // namespace detail

/// {sin x, cos x} [-].
/// @param x  angle [rad]
template <typename S>
[[gnu::always_inline]] inline SinCos<S> sinCos(S x) {
  const SinCos<double> r = detail::sinCosDouble(static_cast<double>(x));
  return {static_cast<S>(r.s), static_cast<S>(r.c)};
}

}  // namespace keel::spatial
