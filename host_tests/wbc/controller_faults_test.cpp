// Controller fault statuses added for issue 8 (robustness), on the synthetic robot:
//   * kStaleInput: (q, v) bitwise repeated for more than max_stale_ticks ticks; stale_ticks counts;
//     recovery on the first fresh reading; off by default.
//   * run-time torque limits torque_limits.scale = s: the QP rows, the inverse-dynamics clamp and
//     the fallback clamp use s·τ_max; limits_changed flags the change; an invalid s is kBadLimits
//     and the fallback clamps with the last valid s.
// Expected values are analytic (the fallback law τ_k = αᵏ τ_last − D q̇, clamped to ±s·τ_max).
#include <gtest/gtest.h>

#include <keel/wbc/controller.hpp>
#include <limits>
#include <memory>

#include "mock_controllers.hpp"

namespace {

using keel::test::MockRobot;
using keel::test::SolverSwitch;
using keel::wbc::ControllerStatus;
using Ctrl = keel::test::MockController;
using Weak = keel::test::MockControllerWeak;

Ctrl::ConfigVector nominalQ() { return keel::test::mockNominalQ(); }
Ctrl::TangentVector nominalV() { return keel::test::mockNominalV(); }
template <class C>
std::unique_ptr<C> make() {
  SolverSwitch::fail = false;
  SolverSwitch::nan_solution = false;
  auto c = std::make_unique<C>();
  c->com.c_ref = Eigen::Vector3d(0.01, 0.0, 0.6);
  return c;
}

TEST(ControllerFaults, StaleInputOffByDefault) {
  auto c = make<Ctrl>();
  for (int k = 0; k < 30; ++k) {
    const auto& out = c->tick(nominalQ(), nominalV());
    EXPECT_EQ(out.status, ControllerStatus::kOk);
    EXPECT_EQ(out.stale_ticks, k);  // still counted and reported
  }
}

TEST(ControllerFaults, StaleInputDetectedAndRecovers) {
  auto c = make<Ctrl>();
  c->max_stale_ticks = 3;
  c->fallback_decay_time = 0.02;
  c->fallback_damping << 3.0, 0.5;
  auto q = nominalQ();
  const auto v = nominalV();
  const Eigen::Vector2d tau0 = c->tick(q, v).tau;
  ASSERT_EQ(c->output().status, ControllerStatus::kOk);
  for (int k = 1; k <= 3; ++k) {  // repeats 1..3 tolerated: the QP runs on the held reading
    const auto& out = c->tick(q, v);
    EXPECT_EQ(out.stale_ticks, k);
    EXPECT_EQ(out.status, ControllerStatus::kOk);
  }
  const double alpha = std::exp(-1e-3 / 0.02);
  for (int k = 1; k <= 10; ++k) {  // then the fallback law, from the last good torque
    const auto& out = c->tick(q, v);
    EXPECT_EQ(out.stale_ticks, 3 + k);
    EXPECT_EQ(out.status, ControllerStatus::kStaleInput);
    EXPECT_TRUE(out.fallback);
    for (int j = 0; j < 2; ++j) {
      double expect = std::pow(alpha, k) * tau0[j] - c->fallback_damping[j] * v[6 + j];
      expect = std::max(-1000.0, std::min(1000.0, expect));
      EXPECT_NEAR(out.tau[j], expect, 1e-12);
    }
  }
  q[7] += 1e-9;  // a fresh reading: recovery at once
  const auto& out = c->tick(q, v);
  EXPECT_EQ(out.stale_ticks, 0);
  EXPECT_EQ(out.status, ControllerStatus::kOk);
  EXPECT_FALSE(out.fallback);
}

TEST(ControllerFaults, StaleCheckZeroMeansEveryRepeat) {
  auto c = make<Ctrl>();
  c->max_stale_ticks = 0;
  auto q = nominalQ();
  EXPECT_EQ(c->tick(q, nominalV()).status, ControllerStatus::kOk);
  EXPECT_EQ(c->tick(q, nominalV()).status, ControllerStatus::kStaleInput);
  // NaN never compares equal: a repeated NaN reading is non-finite input, not stale
  q[7] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c->tick(q, nominalV()).status, ControllerStatus::kNonFiniteInput);
  EXPECT_EQ(c->tick(q, nominalV()).status, ControllerStatus::kNonFiniteInput);
  EXPECT_EQ(c->output().stale_ticks, 0);
}

TEST(ControllerFaults, TorqueScaleClampsInverseDynamicsAndReportsChange) {
  // MockRobotWeak: 5 N·m limits that the equality-only test solver ignores, so the clamp binds.
  auto c = make<Weak>();
  auto q = nominalQ();
  const auto& o1 = c->tick(q, nominalV());
  ASSERT_EQ(o1.status, ControllerStatus::kOk);
  EXPECT_FALSE(o1.limits_changed);
  EXPECT_EQ(o1.torque_limit_scale, 1.0);
  c->torque_limits.scale = 0.5;
  q[7] += 1e-6;
  const auto& o2 = c->tick(q, nominalV());
  ASSERT_EQ(o2.status, ControllerStatus::kOk);
  EXPECT_TRUE(o2.limits_changed);
  EXPECT_EQ(o2.torque_limit_scale, 0.5);
  EXPECT_TRUE(o2.torque_clamped);
  const Eigen::Vector2d tau_id = c->inverseDynamicsTorque(o2.vdot, o2.f);
  for (int j = 0; j < 2; ++j) {
    EXPECT_LE(std::abs(o2.tau[j]), 2.5);
    if (std::abs(tau_id[j]) > 2.5) EXPECT_EQ(std::abs(o2.tau[j]), 2.5);
  }
  EXPECT_NEAR(o2.torque_excess, tau_id.cwiseAbs().maxCoeff() - 2.5, 1e-12);
  q[7] += 1e-6;
  EXPECT_FALSE(c->tick(q, nominalV()).limits_changed);
}

TEST(ControllerFaults, TorqueScaleRowsOfTheQp) {
  auto c = make<Ctrl>();
  c->torque_limits.scale = 0.25;
  c->joint_limits.enabled = false;  // the joint-limit rows come after the torque rows
  c->tick(nominalQ(), nominalV());
  ASSERT_EQ(c->output().status, ControllerStatus::kOk);
  // with the joint-limit rows off, the torque rows are the last NJ inequality rows (friction 5
  // per point first, the mock has no CoP rows): bounds ±s τ_max − h_j
  const auto& P = c->formulation.problem;
  const int r0 = P.n_in - 2;
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(P.u[r0 + j] - P.l[r0 + j], 2 * 0.25 * MockRobot::kEffortLimit[j], 1e-9);
    EXPECT_NEAR(P.u[r0 + j], 0.25 * MockRobot::kEffortLimit[j] - c->data.nle[6 + j], 1e-9);
  }
}

TEST(ControllerFaults, FallbackClampsWithScaledLimit) {
  auto c = make<Ctrl>();
  c->fallback_decay_time = 1.0;
  c->fallback_damping.setZero();
  c->tick(nominalQ(), nominalV());
  c->resetFallback(Eigen::Vector2d(900.0, -800.0));  // within the 1000 N·m limits
  c->torque_limits.scale = 0.5;
  SolverSwitch::fail = true;
  const auto& out = c->tick(nominalQ(), nominalV());
  EXPECT_EQ(out.status, ControllerStatus::kQpFailed);
  EXPECT_EQ(out.tau[0], 500.0);
  EXPECT_EQ(out.tau[1], -500.0);
  SolverSwitch::fail = false;
}

TEST(ControllerFaults, InvalidScaleIsBadLimitsAndKeepsLastValid) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double bad : {nan, 0.0, -0.5, 1.5, std::numeric_limits<double>::infinity()}) {
    auto c = make<Ctrl>();
    c->fallback_decay_time = 1.0;
    c->fallback_damping.setZero();
    c->torque_limits.scale = 0.5;
    c->tick(nominalQ(), nominalV());
    c->resetFallback(Eigen::Vector2d(900.0, -800.0));
    c->torque_limits.scale = bad;
    const auto& out = c->tick(nominalQ(), nominalV());
    EXPECT_EQ(out.status, ControllerStatus::kBadLimits) << bad;
    EXPECT_TRUE(out.fallback);
    EXPECT_EQ(out.torque_limit_scale, 0.5);
    EXPECT_LE(std::abs(out.tau[0]), 500.0);
    EXPECT_LE(std::abs(out.tau[1]), 500.0);
    EXPECT_TRUE(std::isfinite(out.tau[0]) && std::isfinite(out.tau[1]));
  }
}

}  // namespace
