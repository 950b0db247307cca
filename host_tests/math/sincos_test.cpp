// keel::math::sincos against long-double sinl/cosl (x87 80-bit on x86-64, IEEE quad on aarch64:
// both at least 11 bits more precise than double), an independent reference.
//
// Asserted: faithful rounding, error < 1 ulp of the double result, over
//   - 200000 uniform arguments in each of [-pi, pi], [-100, 100], [-1e5, 1e5], [-kMax, kMax];
//   - the doubles around k pi/2 (k < 1e6), where the reduction cancels most digits;
// plus exact special values. The error analysis in sincos.hpp gives 0.5 ulp (final rounding)
// plus the kernel's small-term roundings (< 0.3 ulp), so 1 ulp is a bound, not a fit.
#include "keel/math/sincos.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace {

/// |got - ref| in units of the last place of the double nearest to ref.
double ulpError(double got, long double ref) {
  const double r = static_cast<double>(ref);
  const double a = std::fabs(r);
  const double ulp = (a == 0.0) ? std::numeric_limits<double>::denorm_min()
                                : std::nextafter(a, std::numeric_limits<double>::infinity()) - a;
  return static_cast<double>(std::fabs(static_cast<long double>(got) - ref) / ulp);
}

struct MaxErr {
  double sin = 0, cos = 0;
  double x_sin = 0, x_cos = 0;
  void check(double x) {
    double s, c;
    keel::math::sincos(x, s, c);
    const double es = ulpError(s, sinl(static_cast<long double>(x)));
    const double ec = ulpError(c, cosl(static_cast<long double>(x)));
    if (es > sin) { sin = es; x_sin = x; }
    if (ec > cos) { cos = ec; x_cos = x; }
    // sin() and cos() must be the same numbers as sincos().
    ASSERT_EQ(keel::math::sin(x), s);
    ASSERT_EQ(keel::math::cos(x), c);
  }
};

class SinCosRange : public ::testing::TestWithParam<double> {};

TEST_P(SinCosRange, FaithfullyRoundedAgainstLongDouble) {
  const double R = GetParam();
  std::mt19937_64 gen(0x5eed + static_cast<unsigned>(R));
  std::uniform_real_distribution<double> dist(-R, R);
  MaxErr m;
  for (int i = 0; i < 200000; ++i) m.check(dist(gen));
  EXPECT_LT(m.sin, 1.0) << "at x = " << m.x_sin;
  EXPECT_LT(m.cos, 1.0) << "at x = " << m.x_cos;
  RecordProperty("max_ulp_sin", std::to_string(m.sin));
  RecordProperty("max_ulp_cos", std::to_string(m.cos));
}

INSTANTIATE_TEST_SUITE_P(Ranges, SinCosRange,
                         ::testing::Values(3.141592653589793, 100.0, 1e5, keel::math::kMaxArgument));

TEST(SinCos, NearMultiplesOfHalfPi) {
  const long double half_pi = 1.5707963267948966192313216916397514L;
  MaxErr m;
  for (long k = -1000000; k <= 1000000; k += 997) {
    double x = static_cast<double>(static_cast<long double>(k) * half_pi);
    for (int j = 0; j < 3; ++j) x = std::nextafter(x, -std::numeric_limits<double>::infinity());
    for (int j = 0; j < 7; ++j) {
      m.check(x);
      x = std::nextafter(x, std::numeric_limits<double>::infinity());
    }
  }
  EXPECT_LT(m.sin, 1.0) << "at x = " << m.x_sin;
  EXPECT_LT(m.cos, 1.0) << "at x = " << m.x_cos;
}

TEST(SinCos, SpecialValues) {
  double s, c;
  keel::math::sincos(0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_FALSE(std::signbit(s));
  EXPECT_EQ(c, 1.0);
  keel::math::sincos(-0.0, s, c);
  EXPECT_EQ(s, 0.0);
  EXPECT_TRUE(std::signbit(s));  // sin(-0) = -0
  EXPECT_EQ(c, 1.0);
  const double inf = std::numeric_limits<double>::infinity();
  for (double x : {inf, -inf, std::numeric_limits<double>::quiet_NaN()}) {
    keel::math::sincos(x, s, c);
    EXPECT_TRUE(std::isnan(s));
    EXPECT_TRUE(std::isnan(c));
  }
  // Tiny arguments: sin x = x, cos x = 1 exactly in double.
  keel::math::sincos(1e-300, s, c);
  EXPECT_EQ(s, 1e-300);
  EXPECT_EQ(c, 1.0);
}

TEST(SinCos, FloatIsTheRoundedDouble) {
  std::mt19937 gen(7);
  std::uniform_real_distribution<float> dist(-10.0f, 10.0f);
  for (int i = 0; i < 10000; ++i) {
    const float x = dist(gen);
    float s, c;
    keel::math::sincos(x, s, c);
    // Double result within 1 ulp, then one rounding: within 1 ulp of float of the true value.
    const long double rs = sinl(static_cast<long double>(x)), rc = cosl(static_cast<long double>(x));
    const float ulp_s = std::nextafter(std::fabs(static_cast<float>(rs)), 1e30f) - std::fabs(static_cast<float>(rs));
    const float ulp_c = std::nextafter(std::fabs(static_cast<float>(rc)), 1e30f) - std::fabs(static_cast<float>(rc));
    EXPECT_LE(std::fabs(static_cast<long double>(s) - rs), static_cast<long double>(ulp_s)) << x;
    EXPECT_LE(std::fabs(static_cast<long double>(c) - rc), static_cast<long double>(ulp_c)) << x;
  }
}

// The by-value form the generated dynamics call (one per joint) is the same function.
TEST(SinCos, ValueFormIsSincos) {
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> dist(-20.0, 20.0);
  for (int i = 0; i < 10000; ++i) {
    const double x = dist(gen);
    double s, c;
    keel::math::sincos(x, s, c);
    const keel::math::SinCos<double> r = keel::math::sinCos(x);
    ASSERT_EQ(r.s, s);
    ASSERT_EQ(r.c, c);
    const float xf = static_cast<float>(x);
    const keel::math::SinCos<float> rf = keel::math::sinCos(xf);
    keel::math::sincos(static_cast<double>(xf), s, c);
    ASSERT_EQ(rf.s, static_cast<float>(s));
    ASSERT_EQ(rf.c, static_cast<float>(c));
  }
}

}  // namespace
