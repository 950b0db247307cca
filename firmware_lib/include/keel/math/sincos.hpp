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
//   3. Quadrant k mod 4 selects +-sin(r), +-cos(r) (sin(r + k pi/2)); k mod 4 is read from the
//      low bits of x 2/pi + 1.5 2^52 (no double-to-integer conversion: that was undefined
//      behaviour for |x| >= 2^63 pi/2, and it has no vector form).
// sinCosArray<N>: N angles, four at a time in vector registers on x86-64 and aarch64 (GCC vector
// extensions; the same operations lane by lane, the branches as selects), bitwise the same
// numbers as sinCos (host_tests/math keel_sincos_array_test); a plain loop on targets without
// SIMD (Cortex-M7). G1, 29 joints, AVX2: 273 -> 125 ns.
// NaN and +-inf give NaN; |x| < 2^-27 gives sin = x (so sin(-0) = -0), cos = 1, correctly rounded. Accuracy against long double (host test host_tests/math): see
// keel_sincos_test; the bound asserted there is 2 ulp.
// Float: computed in double and rounded once (correct to < 1 ulp of float, and deterministic);
// on an FPU without double precision this goes through soft-float.
#pragma once

#include <cstdint>
#include <cstring>
#include <limits>

namespace keel::math {

/// Largest |x| (rad) for which the argument reduction is accurate.
inline constexpr double kMaxArgument = 1647099.3323095497;  // 2^19 * pi

// The kernels are templates so that sinCosArray's vector path runs the very same operations. They
// take and return values through references: a vector passed or returned by value has a
// different calling convention with and without AVX (GCC's -Wpsabi), and an out-of-line copy (at
// -O0) would be shared between TUs built with different ISA flags (KEEL_ARCH_FLAGS).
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
/// V = double, or a vector of doubles (sinCosArray): the same operations in the same order.
template <typename V>
[[gnu::always_inline]] inline void sinKernel(const V& r, const V& e, V& out) {
  const V z = r * r;
  const V p =
      -1.0 / 6.0 +
      z * (1.0 / 120.0 +
           z * (-1.0 / 5040.0 +
                z * (1.0 / 362880.0 +
                     z * (-1.0 / 39916800.0 +
                          z * (1.0 / 6227020800.0 +
                               z * (-1.0 / 1307674368000.0 + z * (1.0 / 355687428096000.0)))))));
  out = r + ((r * z) * p + e * (1.0 - 0.5 * z));
}

/// cos(r + e) for |r| <= pi/4: 1 - z/2 + z^2 (c2 + z (c3 + ...)) - e r, z = r^2.
/// w = 1 - z/2 is rounded once; its rounding error (1 - w) - z/2 is exact (Sterbenz lemma,
/// w in [0.69, 1]) and is added back with the small terms (Kahan's compensation).
template <typename V>
[[gnu::always_inline]] inline void cosKernel(const V& r, const V& e, V& out) {
  const V z = r * r;
  const V q =
      1.0 / 24.0 +
      z * (-1.0 / 720.0 +
           z * (1.0 / 40320.0 +
                z * (-1.0 / 3628800.0 +
                     z * (1.0 / 479001600.0 +
                          z * (-1.0 / 87178291200.0 +
                               z * (1.0 / 20922789888000.0 + z * (-1.0 / 6402373705728000.0)))))));
  const V hz = 0.5 * z;
  const V w = 1.0 - hz;
  out = w + (((1.0 - w) - hz) + ((z * z) * q - e * r));
}

/// Cody-Waite reduction: x = k pi/2 + (r + e), |r| <= pi/4 (for |x| <= kMaxArgument).
/// Also y = x 2/pi + 1.5 2^52, whose two lowest significand bits are k mod 4 while
/// |k| < 2^51 (its unit in the last place is then 1); V as in sinKernel.
template <typename V>
[[gnu::always_inline]] inline void reduce(const V& x, V& y, V& r, V& e) {
  y = x * kTwoOverPi + kRoundShift;
  const V k = y - kRoundShift;
  // r + e = x - k pi/2 as an unevaluated sum: t is exact (k P1 is exact and close to x), the
  // rounding error of t - k P2 is recovered exactly (Fast2Sum, k P2 exact), k P3 is the tail.
  const V t = x - k * kP1;
  const V kp2 = k * kP2;
  const V r1 = t - kp2;
  const V tail = ((t - r1) - kp2) - k * kP3;
  r = r1 + tail;
  e = (r1 - r) + tail;
}

/// The quadrant k mod 4 from reduce()'s y: its low significand bits (no float-to-integer
/// conversion, which is undefined behaviour in C++ for |k| >= 2^63; beyond |k| = 2^51 the bits
/// are still deterministic, and the result was already inaccurate there).
inline int quadrant(double y) {
  std::uint64_t bits;
  std::memcpy(&bits, &y, sizeof bits);
  return static_cast<int>(bits & 3u);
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
  double y, r, e, sr, cr;
  detail::reduce(x, y, r, e);
  detail::sinKernel(r, e, sr);
  detail::cosKernel(r, e, cr);
  const int q = detail::quadrant(y);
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

/// sinCosArray's vector path: where the compiler has GCC vector extensions and the target has
/// SIMD registers (x86-64: SSE2 always, one 256-bit register with AVX; aarch64: NEON); not on the
/// Cortex-M7 (no SIMD: the scalar loop).
#if (defined(__GNUC__) || defined(__clang__)) && (defined(__SSE2__) || defined(__ARM_NEON))
#define KEEL_MATH_SINCOS_VECTOR 1
#endif
/// Lanes of sinCosArray's vector path (0: the scalar loop).
#if defined(KEEL_MATH_SINCOS_VECTOR)
inline constexpr int kSinCosLanes = 4;
#else
inline constexpr int kSinCosLanes = 0;
#endif

#if defined(KEEL_MATH_SINCOS_VECTOR)
namespace detail {

using F64x4 = double __attribute__((vector_size(32)));
using I64x4 = std::int64_t __attribute__((vector_size(32)));
using F32x4 = float __attribute__((vector_size(16)));

/// sincos(double) on 4 lanes, bitwise lane by lane: the same reduce / kernels (templates above,
/// instantiated on the vector type: every lane runs the scalar's operations in its order; IEEE
/// basic operations round the same in a vector lane), and its branches as selects on bit masks:
/// quadrant k mod 4 from y's low bits (odd: swap sin and cos; sign flips by XOR of the sign bit,
/// which is what scalar negation does), then |x| < 2^-27 (s = x, c = 1), then NaN/inf (x - x).
[[gnu::always_inline]] inline void sincos4(const F64x4& x, F64x4& s, F64x4& c) {
  F64x4 y, r, e, sv, cv;
  reduce(x, y, r, e);
  sinKernel(r, e, sv);
  cosKernel(r, e, cv);
  const I64x4 sr = (I64x4)sv;  // vector casts reinterpret the bits
  const I64x4 cr = (I64x4)cv;
  const I64x4 sign = I64x4{} + std::numeric_limits<std::int64_t>::min();
  const I64x4 q = (I64x4)y & 3;
  const I64x4 odd = -(q & 1);                    // q = 1, 3: (s, c) = (cos r, sin r) up to sign
  const I64x4 s_neg = -((q >> 1) & 1) & sign;    // q = 2, 3: s negated
  const I64x4 c_neg = -(((q + 1) >> 1) & 1) & sign;  // q = 1, 2: c negated
  I64x4 sb = (((cr & odd) | (sr & ~odd)) ^ s_neg);
  I64x4 cb = (((sr & odd) | (cr & ~odd)) ^ c_neg);
  const I64x4 tiny = (x < 0x1p-27) & (x > -0x1p-27);
  const F64x4 one = F64x4{} + 1.0;
  sb = ((I64x4)x & tiny) | (sb & ~tiny);
  cb = ((I64x4)one & tiny) | (cb & ~tiny);
  const F64x4 d = x - x;  // 0 where x is finite, NaN elsewhere
  const I64x4 finite = (d == 0.0);
  const I64x4 db = (I64x4)d;
  sb = (sb & finite) | (db & ~finite);
  cb = (cb & finite) | (db & ~finite);
  s = (F64x4)sb;
  c = (F64x4)cb;
}

[[gnu::always_inline]] inline void load4(const double* x, F64x4& v) { std::memcpy(&v, x, sizeof v); }
[[gnu::always_inline]] inline void load4(const float* x, F64x4& v) {
  F32x4 f;
  std::memcpy(&f, x, sizeof f);
  v = __builtin_convertvector(f, F64x4);  // exact
}

}  // namespace detail
#endif

/// out[i] = sinCos(x[i]) for i < N, bitwise the same numbers (host_tests/math keel_sincos_test),
/// four at a time where kSinCosLanes = 4: the generated dynamics fill their joint sin/cos arrays
/// with it (G1: 29 joints, 7 groups of 4 plus one overlapping group; the scalar loop is
/// throughput-bound at ~9 ns a joint). For N >= 4 the last group overlaps the one before it
/// (x[N-4..N-1]) instead of a scalar tail: the overlapped entries are written twice with the
/// same values. Float: each lane in double, rounded once (as sinCos(float)).
/// @param x    N angles [rad]
/// @param out  N {sin, cos} pairs; must not overlap x
template <int N, typename S>
inline void sinCosArray(const S* x, SinCos<S>* out) {
  static_assert(N >= 0, "count");
#if defined(KEEL_MATH_SINCOS_VECTOR)
  if constexpr (N >= 4) {
    for (int g = 0; g < (N + 3) / 4; ++g) {
      const int i = (4 * g + 4 <= N) ? 4 * g : N - 4;
      detail::F64x4 xv, s, c;
      detail::load4(x + i, xv);
      detail::sincos4(xv, s, c);
      for (int l = 0; l < 4; ++l) {
        out[i + l].s = static_cast<S>(s[l]);
        out[i + l].c = static_cast<S>(c[l]);
      }
    }
    return;
  }
#endif
  for (int i = 0; i < N; ++i) out[i] = sinCos(x[i]);
}

}  // namespace keel::math
