// SO(3) log against the exponential (Rodrigues via Eigen::AngleAxis) on all of SO(3).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <keel/wbc/math/so3.hpp>
#include <random>

namespace {

TEST(So3, LogInvertsExp) {
  std::mt19937 rng(1);
  std::normal_distribution<double> n(0, 1);
  std::uniform_real_distribution<double> u(0, 1);
  const double angles[] = {0.0, 1e-9, 1e-5, 1e-4, 0.3, 1.0, 2.5, M_PI - 1e-2, M_PI - 1e-3,
                           M_PI - 1e-5, M_PI - 1e-8};
  for (double th : angles)
    for (int t = 0; t < 200; ++t) {
      const Eigen::Vector3d axis = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
      const Eigen::Matrix3d R = Eigen::AngleAxisd(th, axis).toRotationMatrix();
      const Eigen::Vector3d w = keel::wbc::log3<double>(R);
      EXPECT_NEAR(w.norm(), th, 1e-7) << th;
      // exp(log R) = R
      const double wn = w.norm();
      const Eigen::Matrix3d Rb =
          wn > 0 ? Eigen::AngleAxisd(wn, w / wn).toRotationMatrix() : Eigen::Matrix3d::Identity();
      EXPECT_NEAR((Rb - R).norm(), 0, 1e-7) << th;
      if (th < M_PI - 1e-3) EXPECT_NEAR((w - th * axis).norm(), 0, 1e-9) << th;
    }
}

}  // namespace
