// keel::math::atan2 and keel::math::exp against long-double atan2l / expl (x87 80-bit on x86-64,
// IEEE quad on aarch64: at least 11 bits more precise than double), an independent reference.
//
// Asserted: faithful rounding, error < 1 ulp of the double result, over random arguments in every
// quadrant and over many decades of |y/x| (atan2), over the whole finite range (exp), plus the
// C99 Annex F special values. The error analyses in atan2.hpp and exp.hpp leave one final
// rounding (0.5 ulp) plus terms far below 0.5 ulp, so 1 ulp is a bound, not a fit.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "keel/math/atan2.hpp"
#include "keel/math/exp.hpp"

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// |got − ref| in units of the last place of the double nearest to ref.
double ulpError(double got, long double ref) {
  const double r = static_cast<double>(ref);
  const double a = std::fabs(r);
  const double ulp = (a == 0.0) ? std::numeric_limits<double>::denorm_min()
                                : std::nextafter(a, kInf) - a;
  return static_cast<double>(std::fabs(static_cast<long double>(got) - ref) / ulp);
}

class Atan2Decades : public ::testing::TestWithParam<double> {};

// |y/x| spread over ±E decades around 1, all four quadrants, magnitudes from 1e-300 to 1e300.
TEST_P(Atan2Decades, FaithfullyRoundedAgainstLongDouble) {
  const double E = GetParam();
  std::mt19937_64 gen(0xa7a2 + static_cast<unsigned>(E));
  std::uniform_real_distribution<double> unit(-1.0, 1.0), dec(-E, E), mag(-300.0, 300.0);
  double worst = 0, wy = 0, wx = 0;
  for (int i = 0; i < 400000; ++i) {
    const double s = std::pow(10.0, mag(gen) * (i % 7 == 0 ? 1.0 : 0.0));
    const double x = unit(gen) * s;
    const double y = unit(gen) * s * std::pow(10.0, dec(gen));
    const double e = ulpError(keel::math::atan2(y, x), atan2l(static_cast<long double>(y), static_cast<long double>(x)));
    if (e > worst) { worst = e; wy = y; wx = x; }
  }
  EXPECT_LT(worst, 1.0) << "at y = " << wy << ", x = " << wx;
  RecordProperty("max_ulp", std::to_string(worst));
}

INSTANTIATE_TEST_SUITE_P(Spread, Atan2Decades, ::testing::Values(0.0, 1.0, 5.0, 40.0));

// Around the kernel's breakpoints |y/x| = 1/4, 0.7208, 1 and the tiny-ratio switch 2^-60,
// where the reduction changes branch.
TEST(Atan2, AroundTheBreakpoints) {
  double worst = 0;
  for (double r : {0.25, keel::math::detail::kAtanSplit, 1.0, 0x1p-60}) {
    for (double x : {1.0, 3.0, 1e-200, 7e250}) {
      double y = r * x;
      for (int j = 0; j < 20; ++j) y = std::nextafter(y, 0.0);
      for (int j = 0; j < 41; ++j, y = std::nextafter(y, kInf))
        for (int q = 0; q < 4; ++q) {
          const double yy = (q & 1) ? -y : y, xx = (q & 2) ? -x : x;
          for (int sw = 0; sw < 2; ++sw) {
            const double a = sw ? xx : yy, b = sw ? yy : xx;
            worst = std::fmax(worst, ulpError(keel::math::atan2(a, b), atan2l(a, b)));
          }
        }
    }
  }
  EXPECT_LT(worst, 1.0);
}

TEST(Atan2, SpecialValuesC99AnnexF) {
  using keel::math::atan2;
  const double pi = 3.141592653589793, pio2 = 1.5707963267948966;
  auto same = [](double a, double b) { return std::signbit(a) == std::signbit(b) && a == b; };
  EXPECT_TRUE(same(atan2(0.0, 0.0), 0.0));
  EXPECT_TRUE(same(atan2(-0.0, 0.0), -0.0));
  EXPECT_TRUE(same(atan2(0.0, -0.0), pi));
  EXPECT_TRUE(same(atan2(-0.0, -0.0), -pi));
  EXPECT_TRUE(same(atan2(0.0, -2.0), pi));
  EXPECT_TRUE(same(atan2(-0.0, -2.0), -pi));
  EXPECT_TRUE(same(atan2(0.0, 2.0), 0.0));
  EXPECT_TRUE(same(atan2(-0.0, 2.0), -0.0));
  EXPECT_TRUE(same(atan2(3.0, 0.0), pio2));
  EXPECT_TRUE(same(atan2(-3.0, -0.0), -pio2));
  EXPECT_TRUE(same(atan2(kInf, 1.0), pio2));
  EXPECT_TRUE(same(atan2(-kInf, -1.0), -pio2));
  EXPECT_TRUE(same(atan2(1.0, kInf), 0.0));
  EXPECT_TRUE(same(atan2(-1.0, kInf), -0.0));
  EXPECT_TRUE(same(atan2(1.0, -kInf), pi));
  EXPECT_TRUE(same(atan2(-1.0, -kInf), -pi));
  EXPECT_TRUE(same(atan2(kInf, kInf), pi / 4));
  EXPECT_TRUE(same(atan2(-kInf, -kInf), -3 * pi / 4));
  EXPECT_TRUE(std::isnan(atan2(kNaN, 1.0)));
  EXPECT_TRUE(std::isnan(atan2(1.0, kNaN)));
  EXPECT_TRUE(same(atan2(1.0, 1.0), pi / 4));
  // Subnormal arguments.
  const double d = std::numeric_limits<double>::denorm_min();
  EXPECT_LT(ulpError(atan2(d, 3 * d), atan2l(d, 3 * d)), 1.0);
  EXPECT_LT(ulpError(atan2(d, 1e300), atan2l(d, 1e300)), 1.0);
}

TEST(Atan2, FloatIsTheRoundedDouble) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<float> dist(-10.0f, 10.0f);
  for (int i = 0; i < 20000; ++i) {
    const float y = dist(gen), x = dist(gen);
    ASSERT_EQ(keel::math::atan2(y, x),
              static_cast<float>(keel::math::atan2(static_cast<double>(y), static_cast<double>(x))));
  }
}

TEST(Exp, FaithfullyRoundedAgainstLongDouble) {
  std::mt19937_64 gen(0xe4b);
  std::uniform_real_distribution<double> full(-745.0, 709.7), small(-1.0, 1.0);
  double worst = 0, wx = 0;
  for (int i = 0; i < 600000; ++i) {
    const double x = (i % 3 == 0) ? full(gen) : small(gen) * std::pow(10.0, -(i % 17));
    const double e = ulpError(keel::math::exp(x), expl(static_cast<long double>(x)));
    if (e > worst) { worst = e; wx = x; }
  }
  EXPECT_LT(worst, 1.0) << "at x = " << wx;
  RecordProperty("max_ulp", std::to_string(worst));
}

TEST(Exp, SpecialValuesAndRangeEnds) {
  using keel::math::exp;
  EXPECT_EQ(exp(0.0), 1.0);
  EXPECT_EQ(exp(-0.0), 1.0);
  EXPECT_EQ(exp(kInf), kInf);
  EXPECT_EQ(exp(-kInf), 0.0);
  EXPECT_TRUE(std::isnan(exp(kNaN)));
  EXPECT_EQ(exp(710.0), kInf);   // overflow
  EXPECT_EQ(exp(-746.0), 0.0);   // underflow
  // The ends of the finite range, and the subnormal results (one rounding).
  for (double x : {709.78, 709.0, 1.0, -1.0, -700.0, -708.5, -720.0, -744.0})
    EXPECT_LT(ulpError(exp(x), expl(static_cast<long double>(x))), 1.0) << x;
  EXPECT_EQ(exp(1e-300), 1.0);
}

TEST(Exp, FloatIsTheRoundedDouble) {
  std::mt19937 gen(5);
  std::uniform_real_distribution<float> dist(-80.0f, 80.0f);
  for (int i = 0; i < 20000; ++i) {
    const float x = dist(gen);
    ASSERT_EQ(keel::math::exp(x), static_cast<float>(keel::math::exp(static_cast<double>(x))));
  }
}

}  // namespace
