// keel::math::sincos — sine and cosine from IEEE-754 basic operations only, so the result is
// bitwise identical on every target compiled with keel::deterministic (-ffp-contract=off).
//
// Why: the C libraries differ. newlib (Cortex-M) and glibc (x86-64, aarch64) return sin/cos
// results 1 ulp apart for a few per cent of arguments (measured: sin 2.8 %, cos 3.4 % of 20000
// angles in [-pi, pi]; README "Cross-compiling for robot firmware"), so code that calls std::sin
// cannot be compared bit for bit across targets.
//
// Method (double):
//   1. Reduction (Cody & Waite, "Software Manual for the Elementary Functions", 1980, ch. 8):
//      k = nearest integer to x * 2/pi, r = ((x - k P1) - k P2) - k P3 with P1 + P2 + P3 = pi/2
//      to 2^-120 (P1, P2 hold 33 significant bits, so k P1 and k P2 are exact for |k| < 2^20).
//      Valid for |x| <= kMaxArgument = 2^19 pi (1.6e6 rad, so |k| < 2^20); beyond it the reduction loses
//      accuracy (still deterministic). Joint angles are far inside.
//      r is carried as r + e (double-double) so its rounding does not reach the result.
//   2. Kernels on |r| <= pi/4: the Taylor series of sin to r^17 and cos to r^18 in Horner form;
//      the first omitted terms are below 1.1e-19 and 3.2e-21 relative (|r|^19/19!, |r|^20/20!);
//      the tail e enters to first order, the 1 - r^2/2 step of cos is compensated.
//   3. Quadrant k mod 4 selects +-sin(r), +-cos(r) (sin(r + k pi/2)).
// NaN and +-inf give NaN; |x| < 2^-27 gives sin = x (so sin(-0) = -0), cos = 1, correctly rounded. Accuracy against long double (host test host_tests/math): see
// keel_sincos_test; the bound asserted there is 2 ulp.
// Float: computed in double and rounded once (correct to < 1 ulp of float, and deterministic);
// on an FPU without double precision this goes through soft-float.
#pragma once

#include <cstdint>

namespace keel::math {

/// Largest |x| (rad) for which the argument reduction is accurate.
inline constexpr double kMaxArgument = 1647099.3323095497;  // 2^19 * pi

namespace detail {

// pi/2 = kP1 + kP2 + kP3 + O(2^-120); kP1 and kP2 have 33 significant bits.
inline constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;
inline constexpr double kP1 = 0x1.921fb544p+0;
inline constexpr double kP2 = 0x1.0b4611a6p-34;
inline constexpr double kP3 = 0x1.3198a2e037073p-69;
// 1.5 * 2^52: adding and subtracting it rounds a double of magnitude < 2^51 to an integer
// (round to nearest even), with basic operations only.
inline constexpr double kRoundShift = 6755399441055744.0;

/// sin(r + e) for |r| <= pi/4, |e| <= ulp(r): r + (r^3 (s1 + z (s2 + ...)) + e (1 - z/2)), z = r^2,
/// Taylor coefficients; sin(r + e) = sin r + e cos r + O(e^2).
inline double sinKernel(double r, double e) {
  const double z = r * r;
  const double p =
      -1.0 / 6.0 +
      z * (1.0 / 120.0 +
           z * (-1.0 / 5040.0 +
                z * (1.0 / 362880.0 +
                     z * (-1.0 / 39916800.0 +
                          z * (1.0 / 6227020800.0 +
                               z * (-1.0 / 1307674368000.0 + z * (1.0 / 355687428096000.0)))))));
  return r + ((r * z) * p + e * (1.0 - 0.5 * z));
}

/// cos(r + e) for |r| <= pi/4: 1 - z/2 + z^2 (c2 + z (c3 + ...)) - e r, z = r^2.
/// w = 1 - z/2 is rounded once; its rounding error (1 - w) - z/2 is exact (Sterbenz lemma,
/// w in [0.69, 1]) and is added back with the small terms (Kahan's compensation).
inline double cosKernel(double r, double e) {
  const double z = r * r;
  const double q =
      1.0 / 24.0 +
      z * (-1.0 / 720.0 +
           z * (1.0 / 40320.0 +
                z * (-1.0 / 3628800.0 +
                     z * (1.0 / 479001600.0 +
                          z * (-1.0 / 87178291200.0 +
                               z * (1.0 / 20922789888000.0 + z * (-1.0 / 6402373705728000.0)))))));
  const double hz = 0.5 * z;
  const double w = 1.0 - hz;
  return w + (((1.0 - w) - hz) + ((z * z) * q - e * r));
}

}  // namespace detail

/// sin(x) and cos(x), x in rad, |x| <= kMaxArgument for full accuracy.
/// @param[out] s sin(x)  @param[out] c cos(x)
inline void sincos(double x, double& s, double& c) {
  if (!(x - x == 0.0)) {  // NaN or +-inf
    s = c = x - x;
    return;
  }
  const double ax = x < 0.0 ? -x : x;
  if (ax < 0x1p-27) {  // sin x = x (1 - x^2/6), cos x = 1 - x^2/2 round to x and 1; keeps sin(-0) = -0
    s = x;
    c = 1.0;
    return;
  }
  const double k = (x * detail::kTwoOverPi + detail::kRoundShift) - detail::kRoundShift;
  // r + e = x - k pi/2 as an unevaluated sum: t is exact (k P1 is exact and close to x), the
  // rounding error of t - k P2 is recovered exactly (Fast2Sum, k P2 exact), k P3 is the tail.
  const double t = x - k * detail::kP1;
  const double kp2 = k * detail::kP2;
  const double r1 = t - kp2;
  const double tail = ((t - r1) - kp2) - k * detail::kP3;
  const double r = r1 + tail;
  const double e = (r1 - r) + tail;
  // Quadrant from the integer k (|k| < 2^51 here, so the conversion is exact).
  const std::int64_t q = static_cast<std::int64_t>(k) & 3;
  const double sr = detail::sinKernel(r, e);
  const double cr = detail::cosKernel(r, e);
  switch (q) {
    case 0: s = sr; c = cr; break;
    case 1: s = cr; c = -sr; break;
    case 2: s = -sr; c = -cr; break;
    default: s = -cr; c = sr; break;
  }
}

/// sin(x), x in rad.
inline double sin(double x) {
  double s, c;
  sincos(x, s, c);
  return s;
}
/// cos(x), x in rad.
inline double cos(double x) {
  double s, c;
  sincos(x, s, c);
  return c;
}

/// Single precision: evaluated in double, rounded once to float.
inline void sincos(float x, float& s, float& c) {
  double sd, cd;
  sincos(static_cast<double>(x), sd, cd);
  s = static_cast<float>(sd);
  c = static_cast<float>(cd);
}
inline float sin(float x) { return static_cast<float>(sin(static_cast<double>(x))); }
inline float cos(float x) { return static_cast<float>(cos(static_cast<double>(x))); }

/// {sin x, cos x} of one angle, as a value (the form the generated dynamics use: one per joint).
template <typename S>
struct SinCos {
  S s;  ///< sin x [-]
  S c;  ///< cos x [-]
};

/// {sin x, cos x} by keel::math::sincos (basic operations only: bitwise identical on every target).
/// @param x  angle [rad], S = double or float
template <typename S>
inline SinCos<S> sinCos(S x) {
  SinCos<S> r;
  sincos(x, r.s, r.c);
  return r;
}

}  // namespace keel::math
