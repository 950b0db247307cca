// keel::spatial::sinCos (the inline sin/cos of the generated code) against long double sinl/cosl:
// at most 2 ulp on [-20, 20] and on tiny angles, exact at 0, the libm fallback for large and
// non-finite arguments, and float rounded from the double result.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "keel/spatial/sincos.hpp"

namespace {

double ulpsOff(double x, long double ref) {
  const double r = static_cast<double>(ref);
  const double ulp = std::nextafter(std::fabs(r), std::numeric_limits<double>::infinity()) - std::fabs(r);
  return static_cast<double>(std::fabs(static_cast<long double>(x) - ref)) / ulp;
}

TEST(SinCos, WithinTwoUlpOfLongDoubleReference) {
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  double worst_s = 0, worst_c = 0;
  for (int i = 0; i < 400000; ++i) {
    double x = u(gen);
    if (i % 4 == 0) x = std::ldexp(x, -18);  // tiny angles
    const auto r = keel::spatial::sinCos(x);
    worst_s = std::max(worst_s, ulpsOff(r.s, sinl(static_cast<long double>(x))));
    worst_c = std::max(worst_c, ulpsOff(r.c, cosl(static_cast<long double>(x))));
  }
  EXPECT_LE(worst_s, 2.0);
  EXPECT_LE(worst_c, 2.0);
}

TEST(SinCos, QuadrantBoundariesAndZero) {
  const auto z = keel::spatial::sinCos(0.0);
  EXPECT_EQ(z.s, 0.0);
  EXPECT_EQ(z.c, 1.0);
  for (int k = -8; k <= 8; ++k)
    for (double d : {-1e-9, 0.0, 1e-9}) {
      const double x = k * (M_PI / 4) + d;
      const auto r = keel::spatial::sinCos(x);
      EXPECT_NEAR(r.s, static_cast<double>(sinl(static_cast<long double>(x))), 4e-16) << x;
      EXPECT_NEAR(r.c, static_cast<double>(cosl(static_cast<long double>(x))), 4e-16) << x;
    }
}

TEST(SinCos, LargeAndNonFiniteArgumentsUseLibm) {
  for (double x : {1e5, -3e7, 1e300}) {
    const auto r = keel::spatial::sinCos(x);
    EXPECT_EQ(r.s, std::sin(x));
    EXPECT_EQ(r.c, std::cos(x));
  }
  const auto n = keel::spatial::sinCos(std::numeric_limits<double>::quiet_NaN());
  EXPECT_TRUE(std::isnan(n.s) && std::isnan(n.c));
}

TEST(SinCos, FloatIsTheRoundedDoubleResult) {
  for (float x : {0.3f, -1.7f, 2.9f, 12.5f}) {
    const auto f = keel::spatial::sinCos(x);
    const auto d = keel::spatial::sinCos(static_cast<double>(x));
    EXPECT_EQ(f.s, static_cast<float>(d.s));
    EXPECT_EQ(f.c, static_cast<float>(d.c));
    EXPECT_NEAR(f.s, std::sin(x), 2e-7f);
    EXPECT_NEAR(f.c, std::cos(x), 2e-7f);
  }
}

}  // namespace
