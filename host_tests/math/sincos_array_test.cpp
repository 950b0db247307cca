// keel::math::sinCosArray against keel::math::sinCos element by element, bit for bit.
//
// sinCosArray computes four angles per step in vector registers where the target has them
// (kSinCosLanes = 4: x86-64, aarch64), with sinCos's branches as bit-mask selects; the generated
// dynamics fill their joint sin/cos arrays with it. Its contract is "the same numbers as sinCos",
// so the reference here is the scalar function itself (itself checked against long double in
// keel_sincos_test). This file is built twice on the host: with the project's flags and with the
// generated dynamics' ISA flags (keel_sincos_array_test_arch: -mavx2 where the build machine has
// it), so both encodings of the vector path are checked; cross builds run it under QEMU (NEON).
#include "keel/math/sincos.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace {

using keel::math::SinCos;

template <typename S>
std::uint64_t bitsOf(S x) {
  if constexpr (sizeof(S) == 8) {
    std::uint64_t b;
    std::memcpy(&b, &x, 8);
    return b;
  } else {
    std::uint32_t b;
    std::memcpy(&b, &x, 4);
    return b;
  }
}

/// Runs sinCosArray<N> on x[0..N) and compares every pair with sinCos bit for bit.
template <int N, typename S>
void expectSameAsScalar(const S* x, const char* what) {
  SinCos<S> out[N];
  for (auto& o : out) o = {S(-7), S(-7)};  // sentinels: every entry must be written
  keel::math::sinCosArray<N>(x, out);
  for (int i = 0; i < N; ++i) {
    const SinCos<S> ref = keel::math::sinCos(x[i]);
    ASSERT_EQ(bitsOf(out[i].s), bitsOf(ref.s)) << what << ": sin, N = " << N << ", i = " << i << ", x = " << x[i];
    ASSERT_EQ(bitsOf(out[i].c), bitsOf(ref.c)) << what << ": cos, N = " << N << ", i = " << i << ", x = " << x[i];
  }
}

/// Special arguments: signed zeros, the |x| < 2^-27 branch and its boundary, the quadrant
/// boundaries k pi/4, non-finite values, and arguments beyond kMaxArgument (|k| >= 2^51 and
/// >= 2^63, where sinCos reads the quadrant from bits instead of converting k to an integer).
std::vector<double> specials() {
  const double inf = std::numeric_limits<double>::infinity();
  const double t = 0x1p-27;
  std::vector<double> v = {0.0, -0.0, 1e-300, -1e-300, 4.9e-324, -1e-9, t, -t, std::nextafter(t, 0.0),
                           std::nextafter(-t, 0.0), inf, -inf, std::numeric_limits<double>::quiet_NaN(),
                           -std::numeric_limits<double>::quiet_NaN(), 1e300, -1e300, -1e19, 1e16, 3.6e15,
                           keel::math::kMaxArgument, -keel::math::kMaxArgument,
                           std::numeric_limits<double>::max(), -std::numeric_limits<double>::max()};
  for (int k = -8; k <= 8; ++k) {
    const double x = k * 0.78539816339744830962;
    v.push_back(x);
    v.push_back(std::nextafter(x, inf));
    v.push_back(std::nextafter(x, -inf));
  }
  return v;
}

TEST(SinCosArray, RandomAnglesBitwiseAsScalar) {
  std::mt19937_64 gen(0xa11a);
  const double ranges[] = {3.2, 100.0, 1e5, keel::math::kMaxArgument};
  for (int it = 0; it < 20000; ++it) {
    std::uniform_real_distribution<double> dist(-ranges[it % 4], ranges[it % 4]);
    double x[29];
    for (double& xi : x) xi = dist(gen);
    expectSameAsScalar<29>(x, "double");
    expectSameAsScalar<6>(x, "double");
    expectSameAsScalar<5>(x, "double");
    expectSameAsScalar<4>(x, "double");
    expectSameAsScalar<3>(x, "double");
    expectSameAsScalar<1>(x, "double");
    float xf[29];
    for (int i = 0; i < 29; ++i) xf[i] = static_cast<float>(x[i]);
    expectSameAsScalar<29>(xf, "float");
    expectSameAsScalar<6>(xf, "float");
    expectSameAsScalar<5>(xf, "float");
  }
}

// Every special value in every lane of a group (and in the overlapping last group), with
// ordinary angles in the other lanes: a select must never leak into a neighbouring lane.
TEST(SinCosArray, SpecialValuesInEveryLaneBitwiseAsScalar) {
  const std::vector<double> sp = specials();
  std::mt19937_64 gen(3);
  std::uniform_real_distribution<double> dist(-4.0, 4.0);
  for (double s : sp) {
    for (int lane = 0; lane < 7; ++lane) {
      double x[7];
      for (double& xi : x) xi = dist(gen);
      x[lane] = s;
      expectSameAsScalar<7>(x, "double special");  // groups at 0 and 3 (overlapping)
      expectSameAsScalar<4>(x, "double special");
      float xf[7];
      for (int i = 0; i < 7; ++i) xf[i] = static_cast<float>(x[i]);
      expectSameAsScalar<7>(xf, "float special");
    }
  }
  // Sanity of the reference on the specials the branches exist for.
  EXPECT_TRUE(std::signbit(keel::math::sinCos(-0.0).s));
  EXPECT_EQ(keel::math::sinCos(1e-300).s, 1e-300);
  EXPECT_TRUE(std::isnan(keel::math::sinCos(std::numeric_limits<double>::infinity()).c));
}

TEST(SinCosArray, EmptyArrayWritesNothing) {
  SinCos<double> out{-7.0, -7.0};
  const double x = 1.0;
  keel::math::sinCosArray<0>(&x, &out);
  EXPECT_EQ(out.s, -7.0);
  EXPECT_EQ(out.c, -7.0);
}

TEST(SinCosArray, ReportsItsLanes) {
#if defined(__x86_64__) || defined(__aarch64__)
  EXPECT_EQ(keel::math::kSinCosLanes, 4);
#else
  EXPECT_EQ(keel::math::kSinCosLanes, 0);
#endif
  RecordProperty("lanes", keel::math::kSinCosLanes);
}

}  // namespace
