// keel::math::atan2 — the four-quadrant arctangent from IEEE-754 basic operations only (+ − × ÷),
// so the result is bitwise identical on every target compiled with keel::deterministic
// (-ffp-contract=off). Same reason as keel/math/sincos.hpp: glibc (x86-64, aarch64) and newlib
// (Cortex-M) return atan2 results 1 ulp apart for about a quarter of the arguments (measured by
// the smoke firmware image, README "Cross-compiling for robot firmware"), which is what kept the
// controller's torques (SO(3) log of the orientation tasks) from being bitwise across targets.
//
// Method (double):
//   1. Octant reduction: with u = min(|x|, |y|), w = max(|x|, |y|), atan2(y, x) is rebuilt from
//      atan(u/w) by atan(1/a) = π/2 − atan(a) and atan2(y, −|x|) = π − atan2(y, |x|), with π/2
//      and π carried as hi + lo and the steps done in double-double (Fast2Sum).
//   2. atan(u/w) = atan(c) + atan(t) with the centre c ∈ {0, ½, 1}:
//        u ≤ ¼ w:      c = 0, t = u / w
//        u ≤ 0.7208 w: c = ½, t = (2u − w) / (2w + u)   (2u − w exact by Sterbenz's lemma)
//        otherwise:    c = 1, t = (u − w) / (u + w)     (u − w exact)
//      The breakpoint 0.7208 = (√10 − 1)/3 equalises |t| of the last two cases; |t| ≤ ¼ overall.
//      The roundings of the denominator and of the quotient are recovered (Fast2Sum, Dekker's
//      exact product) as dt, which enters as dt / (1 + t²). u/w < 2^-60 is the quotient itself.
//      atan(½) and π/4 are hi + lo pairs (hi the nearest double, lo the next 53 bits).
//   3. Kernel: the Maclaurin series atan t = t − t³/3 + t⁵/5 − … to t³¹/31 in Horner form in
//      z = t²; the first omitted term, t³³/33, is below 2.9e-22 relative (|t| ≤ ¼).
//   The result is the one rounding of hi + lo: measured 0.55 ulp worst over 4e6 arguments.
// Special values follow C99 Annex F (F.10.1.4): signed zeros, ±inf in either argument, NaN in,
// NaN out. Accuracy against long double: keel_atan2_test (host_tests/math) asserts < 1 ulp (faithful rounding).
// Float: evaluated in double and rounded once.
#pragma once

#include <cstdint>
#include <cstring>
#include <limits>

namespace keel::math {

namespace detail {

inline constexpr double kAtanHalfHi = 0x1.dac670561bb4fp-2;  // atan(1/2), nearest double
inline constexpr double kAtanHalfLo = 0x1.a2b7f222f65e2p-56;
inline constexpr double kPiOver4Hi = 0x1.921fb54442d18p-1;
inline constexpr double kPiOver4Lo = 0x1.1a62633145c07p-55;
inline constexpr double kPiOver2Hi = 0x1.921fb54442d18p+0;
inline constexpr double kPiOver2Lo = 0x1.1a62633145c07p-54;
inline constexpr double kPiHi = 0x1.921fb54442d18p+1;
inline constexpr double kPiLo = 0x1.1a62633145c07p-53;
inline constexpr double k3PiOver4 = 0x1.2d97c7f3321d2p+1;
// (√10 − 1)/3: above it, the centre 1 gives the smaller |t| (see the header comment).
inline constexpr double kAtanSplit = 0.7207592200561265;

/// Sign bit of x (also of ±0 and NaN), by its bit pattern.
inline bool signBit(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return (b >> 63) != 0;
}

/// atan(t) − t for |t| ≤ 1/4: t z (−1/3 + z (1/5 − z (1/7 − …))), z = t², to the t³¹ term.
inline double atanTail(double t) {
  const double z = t * t;
  const double p =
      -1.0 / 3.0 +
      z * (1.0 / 5.0 +
      z * (-1.0 / 7.0 +
      z * (1.0 / 9.0 +
      z * (-1.0 / 11.0 +
      z * (1.0 / 13.0 +
      z * (-1.0 / 15.0 +
      z * (1.0 / 17.0 +
      z * (-1.0 / 19.0 +
      z * (1.0 / 21.0 +
      z * (-1.0 / 23.0 +
      z * (1.0 / 25.0 +
      z * (-1.0 / 27.0 +
      z * (1.0 / 29.0 +
      z * (-1.0 / 31.0))))))))))))));
  return (t * z) * p;
}

/// x·y = p + e exactly (Dekker 1971, Veltkamp splitting; basic operations only, no FMA).
/// Requires |x|, |y| ≤ 2^995 (the split must not overflow) and no underflow in e.
inline void twoProduct(double x, double y, double& p, double& e) {
  constexpr double kSplit = 134217729.0;  // 2^27 + 1
  const double cx = kSplit * x, cy = kSplit * y;
  const double xh = cx - (cx - x), xl = x - xh;
  const double yh = cy - (cy - y), yl = y - yh;
  p = x * y;
  e = ((xh * yh - p) + xh * yl + xl * yh) + xl * yl;
}

/// t + dt = n / (d + dd) to about 2^-104 relative: the quotient t and the correction
/// dt = (n − t d − t dd) / d, where n − t d is exact (t d = p + e exactly, and n − p is exact by
/// Sterbenz's lemma because p is within a rounding of n).
inline void divideCorrected(double n, double d, double dd, double& t, double& dt) {
  t = n / d;
  double p, e;
  twoProduct(t, d, p, e);
  dt = (((n - p) - e) - t * dd) / d;
}

/// atan(u / w) for 0 < u ≤ w, both finite, as hi + lo (|lo| ≤ ulp(hi)); u / w is never rounded
/// on its own: the reduced argument t and its rounding error dt are formed from u and w.
inline void atanOfRatio(double u, double w, double& hi, double& lo) {
  if (u < w * 0x1p-60) {  // atan a = a (1 − a²/3 + …), a²/3 < 2^-120: a rounded once is exact enough
    hi = u / w;
    lo = 0.0;
    return;
  }
  // Scale by a power of two (exact) so that the splitting in twoProduct neither overflows nor
  // underflows: w in [2^-474, 2^424] afterwards, u ≥ w 2^-60.
  if (w > 0x1p500) {
    u *= 0x1p-600;
    w *= 0x1p-600;
  } else if (w < 0x1p-500) {
    u *= 0x1p600;
    w *= 0x1p600;
  }
  double t, dt, c_hi, c_lo;
  if (u <= 0.25 * w) {  // centre 0: t = u / w
    divideCorrected(u, w, 0.0, t, dt);
    c_hi = 0.0;
    c_lo = 0.0;
  } else {
    double n, d, dd;
    if (u <= kAtanSplit * w) {  // centre 1/2: t = (2u − w) / (2w + u); 2u − w exact (Sterbenz)
      n = 2.0 * u - w;
      d = 2.0 * w + u;
      dd = (2.0 * w - d) + u;  // Fast2Sum: 2w ≥ u
      c_hi = kAtanHalfHi;
      c_lo = kAtanHalfLo;
    } else {  // centre 1: t = (u − w) / (u + w); u − w exact (Sterbenz)
      n = u - w;
      d = w + u;
      dd = (w - d) + u;  // Fast2Sum: w ≥ u
      c_hi = kPiOver4Hi;
      c_lo = kPiOver4Lo;
    }
    divideCorrected(n, d, dd, t, dt);
  }
  // atan(t + dt) = atan t + dt / (1 + t²) + O(dt²); |t| ≤ 1/4.
  const double corr = dt / (1.0 + t * t);
  hi = c_hi + t;  // Fast2Sum below: |t| < c_hi, or c_hi = 0
  lo = ((c_hi - hi) + t) + (c_lo + (atanTail(t) + corr));
}

}  // namespace detail

/// atan2(y, x) in [−π, π] [rad]: the angle of the point (x, y), C99 semantics.
inline double atan2(double y, double x) {
  if (!(x == x) || !(y == y)) return x + y;  // NaN in, NaN out
  const bool y_neg = detail::signBit(y);
  const bool x_neg = detail::signBit(x);
  const double ax = x_neg ? -x : x;
  const double ay = y_neg ? -y : y;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double r;
  if (ay == 0.0) {
    r = x_neg ? detail::kPiHi : 0.0;  // atan2(±0, +0 or x > 0) = ±0; atan2(±0, −0 or x < 0) = ±π
  } else if (ax == 0.0) {
    r = detail::kPiOver2Hi;
  } else if (ay == kInf || ax == kInf) {
    if (ay == kInf && ax == kInf)
      r = x_neg ? detail::k3PiOver4 : detail::kPiOver4Hi;
    else if (ay == kInf)
      r = detail::kPiOver2Hi;
    else
      r = x_neg ? detail::kPiHi : 0.0;
  } else {
    const bool swap = ay > ax;
    double hi, lo;
    if (swap)
      detail::atanOfRatio(ax, ay, hi, lo);
    else
      detail::atanOfRatio(ay, ax, hi, lo);
    if (swap) {  // π/2 − atan(a)
      const double s = detail::kPiOver2Hi - hi;
      lo = ((detail::kPiOver2Hi - s) - hi) + (detail::kPiOver2Lo - lo);
      hi = s;
    }
    if (x_neg) {  // π − (the angle so far)
      const double s = detail::kPiHi - hi;
      lo = ((detail::kPiHi - s) - hi) + (detail::kPiLo - lo);
      hi = s;
    }
    r = hi + lo;
  }
  return y_neg ? -r : r;
}

/// Single precision: evaluated in double, rounded once to float.
inline float atan2(float y, float x) {
  return static_cast<float>(atan2(static_cast<double>(y), static_cast<double>(x)));
}

}  // namespace keel::math
