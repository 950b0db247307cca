// keel/spatial/floating_base.hpp: integrate / difference (SE(3) exp / log), conversions, checks.
#include <gtest/gtest.h>

#include <random>

#include "keel/spatial/floating_base.hpp"

namespace {

using Q = Eigen::Matrix<double, 9, 1>;  // floating base + 2 joints
using V = Eigen::Matrix<double, 8, 1>;
namespace ks = keel::spatial;

struct Rng {
  std::mt19937_64 g{42};
  double u(double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }
  Q q() {
    Q q;
    for (int k = 0; k < 3; ++k) q[k] = u(-1, 1);
    Eigen::Vector4d x(u(-1, 1), u(-1, 1), u(-1, 1), u(-1, 1));
    q.segment<4>(3) = x.normalized();
    q[7] = u(-1, 1);
    q[8] = u(-1, 1);
    return q;
  }
  V v(double s) {
    V v;
    for (int k = 0; k < 8; ++k) v[k] = u(-s, s);
    return v;
  }
};

Eigen::Matrix3d rot(const Q& q) { return Eigen::Quaterniond(q[6], q[3], q[4], q[5]).toRotationMatrix(); }

TEST(FloatingBase, DifferenceInvertsIntegrate) {
  Rng r;
  for (int i = 0; i < 1000; ++i) {
    const Q q = r.q();
    const V v = r.v(i % 2 ? 2.0 : 1e-6);  // large and tiny (Taylor branch) twists
    const Q q1 = ks::integrate<double, 9, 8>(q, v, 1.0);
    EXPECT_LT((ks::difference<double, 9>(q, q1) - v).norm(), 1e-12 * (1 + v.norm()));
  }
}

TEST(FloatingBase, IntegrateIsAOneParameterGroup) {
  // exp((s + t) xi) = exp(s xi) exp(t xi): two steps equal one.
  Rng r;
  for (int i = 0; i < 1000; ++i) {
    const Q q = r.q();
    const V v = r.v(3.0);
    const Q a = ks::integrate<double, 9, 8>(ks::integrate<double, 9, 8>(q, v, 0.3), v, 0.45);
    const Q b = ks::integrate<double, 9, 8>(q, v, 0.75);
    EXPECT_LT((a.head<3>() - b.head<3>()).norm(), 1e-12);
    EXPECT_LT((rot(a) - rot(b)).norm(), 1e-12);
    EXPECT_LT((a.tail<2>() - b.tail<2>()).norm(), 1e-12);
  }
}

TEST(FloatingBase, BodyFrameTwistMatchesFiniteDifferences) {
  // d/dt p_WB = R_WB v_B and dR/dt = R_WB [w_B]x at t = 0.
  Rng r;
  const double h = 1e-6;
  for (int i = 0; i < 1000; ++i) {
    const Q q = r.q();
    const V v = r.v(2.0);
    const Q qp = ks::integrate<double, 9, 8>(q, v, h), qm = ks::integrate<double, 9, 8>(q, v, -h);
    const Eigen::Matrix3d R = rot(q);
    EXPECT_LT(((qp.head<3>() - qm.head<3>()) / (2 * h) - R * v.head<3>()).norm(), 1e-7);
    const Eigen::Matrix3d Rdot = (rot(qp) - rot(qm)) / (2 * h);
    EXPECT_LT((Rdot - R * ks::hat<double>(v.segment<3>(3))).norm(), 1e-7);
  }
}

TEST(FloatingBase, QuaternionOrderAndVelocityConversionsRoundTrip) {
  Rng r;
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector4d xyzw = r.q().segment<4>(3);
    const Eigen::Vector4d wxyz = ks::quatXyzwToWxyz<double>(xyzw);
    EXPECT_EQ(wxyz[0], xyzw[3]);
    EXPECT_EQ(ks::quatWxyzToXyzw<double>(wxyz), xyzw);
    const Eigen::Matrix3d R = rot(r.q());
    const Eigen::Vector3d vW(r.u(-1, 1), r.u(-1, 1), r.u(-1, 1)), wW(r.u(-1, 1), r.u(-1, 1), r.u(-1, 1));
    const Eigen::Matrix<double, 6, 1> vb = ks::baseVelocityWorldToBody<double>(R, vW, wW);
    Eigen::Vector3d vW2, wW2;
    ks::baseVelocityBodyToWorld<double>(R, vb, vW2, wW2);
    EXPECT_LT((vW2 - vW).norm(), 1e-15 * 10);
    EXPECT_LT((wW2 - wW).norm(), 1e-15 * 10);
    const Eigen::Matrix<double, 6, 1> vm = ks::baseVelocityMujocoToBody<double>(R, vW, R.transpose() * wW);
    EXPECT_LT((vm - vb).norm(), 1e-14);
  }
}

TEST(FloatingBase, NormalisationChecks) {
  Q q = Q::Zero();
  q.segment<4>(3) << 0.1, 0.2, 0.3, 0.9;
  EXPECT_FALSE(ks::isNormalized(q, 1e-9));
  ks::normalizeQuaternion(q);
  EXPECT_TRUE(ks::isNormalized(q, 1e-12));
  EXPECT_NEAR(ks::quaternionNormError(q), 0.0, 1e-15);
  q.segment<4>(3).setZero();
  ks::normalizeQuaternion(q);
  EXPECT_EQ(q[6], 1.0);
}

}  // namespace
