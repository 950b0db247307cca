// Friction pyramid rows vs the analytic pyramid, cone edges vs their formula, and the 4-edge cone
// equals the pyramid.
#include <gtest/gtest.h>

#include <keel/wbc/constraints/friction_cone.hpp>
#include <keel/wbc/constraints/friction_pyramid.hpp>
#include <random>
#include <Eigen/Geometry>

namespace {

constexpr int kNc = 3, kNv = 8;
using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;

M3 randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

TEST(FrictionPyramid, RowsMatchAnalyticPyramid) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  keel::wbc::ContactSet<double, kNc, kNc> contacts;
  keel::wbc::FrictionPyramidConstraint<double, kNv, kNc> fr;
  keel::wbc::FrictionPyramidConstraint<double, kNv, kNc>::Rows rows;
  int inside = 0, outside = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    for (int c = 0; c < kNc; ++c) {
      contacts.group_of[c] = c;
      contacts.contact[c].setInContact(true);
      contacts.contact[c].params.mu = 0.2 + 0.8 * std::abs(u(rng));
      contacts.contact[c].params.f_min = 5;
      contacts.contact[c].params.f_max = 400;
      contacts.contact[c].params.R_WC = (trial % 2) ? randomRotation(rng) : M3::Identity();
    }
    fr.write(contacts, rows);
    ASSERT_EQ(rows.rows, 5 * kNc);
    Eigen::Matrix<double, 3 * kNc, 1> f;
    for (int i = 0; i < 3 * kNc; ++i) f[i] = 100 * u(rng);
    const Eigen::Matrix<double, 5 * kNc, 1> Af = rows.A_f * f;
    for (int c = 0; c < kNc; ++c) {
      const auto& p = contacts.contact[c].params;
      const V3 fC = p.R_WC.transpose() * f.segment<3>(3 * c);  // in the contact frame
      const double mup = p.mu / std::sqrt(2.0);
      const bool analytic = std::abs(fC.x()) <= mup * fC.z() && std::abs(fC.y()) <= mup * fC.z();
      bool rows_ok = true;
      for (int k = 0; k < 4; ++k) rows_ok = rows_ok && Af[5 * c + k] <= rows.upper[5 * c + k];
      EXPECT_EQ(rows_ok, analytic);
      (analytic ? inside : outside)++;
      // each row equals the signed pyramid face value
      EXPECT_NEAR(Af[5 * c + 0], fC.x() - mup * fC.z(), 1e-11);
      EXPECT_NEAR(Af[5 * c + 1], -fC.x() - mup * fC.z(), 1e-11);
      EXPECT_NEAR(Af[5 * c + 2], fC.y() - mup * fC.z(), 1e-11);
      EXPECT_NEAR(Af[5 * c + 3], -fC.y() - mup * fC.z(), 1e-11);
      EXPECT_NEAR(Af[5 * c + 4], fC.z(), 1e-11);
      EXPECT_EQ(rows.lower[5 * c + 4], 5.0);
      EXPECT_EQ(rows.upper[5 * c + 4], 400.0);
    }
    EXPECT_TRUE(rows.A_v.topRows(rows.rows).isZero());
  }
  EXPECT_GT(inside, 500);
  EXPECT_GT(outside, 500);
}

TEST(FrictionPyramid, NormalOnlyRows) {
  keel::wbc::ContactSet<double, kNc, kNc> contacts;
  for (int c = 0; c < kNc; ++c) {
    contacts.group_of[c] = c;
    contacts.contact[c].setInContact(c != 1);
  }
  keel::wbc::FrictionPyramidConstraint<double, kNv, kNc> fr;
  keel::wbc::FrictionPyramidConstraint<double, kNv, kNc>::Rows rows;
  fr.write(contacts, rows, /*normal_only=*/true);
  ASSERT_EQ(rows.rows, kNc);
  for (int c = 0; c < kNc; ++c) EXPECT_EQ(rows.A_f(c, 3 * c + 2), 1.0);
  // the inactive contact (its own group): f_z ≥ 0, cap +∞ (FORMAT.md §6.4)
  EXPECT_EQ(rows.lower[1], 0.0);
  EXPECT_TRUE(std::isinf(rows.upper[1]));
}

template <int M>
void checkEdges(double mu) {
  std::mt19937 rng(M);
  const M3 R = randomRotation(rng);
  const Eigen::Matrix<double, 3, M> U = keel::wbc::frictionConeEdges<double, M>(mu, R);
  for (int i = 1; i <= M; ++i) {
    const double a = 2 * M_PI * (i - 0.5) / M;
    const V3 uC(mu * std::cos(a), mu * std::sin(a), 1);
    EXPECT_NEAR((U.col(i - 1) - R * uC).norm(), 0, 1e-15);
    // on the Coulomb cone: ‖u_t‖ = μ u_n in the contact frame
    const V3 back = R.transpose() * U.col(i - 1);
    EXPECT_NEAR(back.head<2>().norm(), mu * back.z(), 1e-14);
  }
  // Any non-negative combination is inside the Coulomb cone (inscribed polyhedral cone).
  std::uniform_real_distribution<double> u(0, 1);
  for (int t = 0; t < 200; ++t) {
    Eigen::Matrix<double, M, 1> beta;
    for (int i = 0; i < M; ++i) beta[i] = u(rng);
    const V3 fC = R.transpose() * (U * beta);
    EXPECT_LE(fC.head<2>().norm(), mu * fC.z() + 1e-12);
    EXPECT_NEAR(fC.z(), beta.sum(), 1e-12);
  }
}

TEST(FrictionCone, EdgesFollowTheFormula) {
  checkEdges<3>(0.5);
  checkEdges<4>(0.7);
  checkEdges<6>(0.3);
  checkEdges<8>(1.0);
}

TEST(FrictionCone, FourEdgesEqualThePyramid) {
  // f in the pyramid |f_x|, |f_y| ≤ μ' f_z ⇔ f = U β, β ≥ 0 (U = 4-edge cone). The β are given in
  // closed form: f = f_z (x, y, 1), β_(sx,sy) = f_z (1 + sx x/μ')(1 + sy y/μ') / 4.
  const double mu = 0.6, mup = mu / std::sqrt(2.0);
  const Eigen::Matrix<double, 3, 4> U = keel::wbc::frictionConeEdges<double, 4>(mu, M3::Identity());
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int t = 0; t < 1000; ++t) {
    const double fz = 50 + 50 * u(rng), x = mup * u(rng), y = mup * u(rng);
    Eigen::Vector4d beta;
    for (int i = 0; i < 4; ++i) {
      const double sx = U(0, i) > 0 ? 1 : -1, sy = U(1, i) > 0 ? 1 : -1;
      EXPECT_NEAR(std::abs(U(0, i)), mup, 1e-15);
      EXPECT_NEAR(std::abs(U(1, i)), mup, 1e-15);
      beta[i] = fz * (1 + sx * x / mup) * (1 + sy * y / mup) / 4;
      EXPECT_GE(beta[i], 0);
    }
    EXPECT_NEAR((U * beta - V3(fz * x, fz * y, fz)).norm(), 0, 1e-11);
  }
}

}  // namespace
