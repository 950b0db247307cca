// Controller plumbing on a synthetic robot: input validation statuses, finite fallback torques,
// the fallback law, inverse dynamics consistency, and the cone force model (zero allocation per
// tick: alloc_test.cpp).
#include <gtest/gtest.h>

#include <keel/wbc/controller.hpp>
#include <memory>

#include "mock_controllers.hpp"

namespace {

using keel::test::MockRobot;
using keel::test::SolverSwitch;
using keel::wbc::ControllerStatus;
using Ctrl = keel::test::MockController;
using CtrlCone = keel::test::MockControllerCone;

template <class C>
std::unique_ptr<C> makeController() { return keel::test::mockController<C>(); }
Ctrl::ConfigVector nominalQ() { return keel::test::mockNominalQ(); }
Ctrl::TangentVector nominalV() { return keel::test::mockNominalV(); }

struct SwitchReset {
  SwitchReset() { SolverSwitch::fail = false; SolverSwitch::nan_solution = false; }
  ~SwitchReset() { SolverSwitch::fail = false; SolverSwitch::nan_solution = false; }
};

// Independent check: M v̇ + h = Sᵀτ + Σ J_cᵀ f_c with a freshly updated Data, and zero contact
// accelerations J_c v̇ + J̇_c v = 0.
template <class C>
void expectDynamicsConsistent(const C& ctrl, const typename C::ConfigVector& q,
                              const typename C::TangentVector& v) {
  MockRobot::Data<double> d;
  MockRobot::update(d, q, v);
  const auto& out = ctrl.output();
  ASSERT_FALSE(out.torque_clamped) << out.tau.transpose();
  Eigen::Matrix<double, 8, 1> rhs = Eigen::Matrix<double, 8, 1>::Zero();
  rhs.tail<2>() = out.tau;
  for (int c = 0; c < 2; ++c) rhs += d.J[c].topRows<3>().transpose() * out.f.template segment<3>(3 * c);
  EXPECT_LT((d.M * out.vdot + d.nle - rhs).cwiseAbs().maxCoeff(), 1e-9);
  for (int c = 0; c < 2; ++c)
    EXPECT_LT((d.J[c].topRows<3>() * out.vdot + d.Jdot_v[c].head<3>()).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ControllerMock, NominalTickSatisfiesDynamics) {
  SwitchReset sr;
  auto c = makeController<Ctrl>();
  const auto& out = c->tick(nominalQ(), nominalV());
  EXPECT_EQ(out.status, ControllerStatus::kOk);
  EXPECT_FALSE(out.fallback);
  EXPECT_EQ(c->formulation.problem.n, 8 + 6);
  EXPECT_EQ(c->formulation.problem.n_eq, 6 + 6);
  EXPECT_EQ(c->formulation.problem.n_in, 5 * 2 + 2 + 2);  // friction + torque + joint limits; 2 points: no CoP rows
  expectDynamicsConsistent(*c, nominalQ(), nominalV());
}

TEST(ControllerMock, ConeForceModelSatisfiesDynamics) {
  SwitchReset sr;
  auto c = makeController<CtrlCone>();
  const auto& out = c->tick(nominalQ(), nominalV());
  ASSERT_EQ(out.status, ControllerStatus::kOk);
  EXPECT_EQ(c->formulation.problem.n, 8 + 4 * 2);
  EXPECT_EQ(c->formulation.problem.n_in, 2 + 2 + 2);  // normal rows + torque + joint limits
  for (int i = 8; i < 16; ++i) EXPECT_EQ(c->formulation.problem.lb[i], 0.0);
  expectDynamicsConsistent(*c, nominalQ(), nominalV());
}

TEST(ControllerMock, SwingGroupGetsZeroWrenchRows) {
  SwitchReset sr;
  auto c = makeController<Ctrl>();
  c->contacts.setGroupInContact(1, false);
  const auto& out = c->tick(nominalQ(), nominalV());
  ASSERT_EQ(out.status, ControllerStatus::kOk);
  EXPECT_LT(out.f.segment<3>(3).cwiseAbs().maxCoeff(), 1e-9);  // zero-wrench rows: f_R = 0
  MockRobot::Data<double> d;
  MockRobot::update(d, nominalQ(), nominalV());
  Eigen::Matrix<double, 8, 1> rhs = Eigen::Matrix<double, 8, 1>::Zero();
  rhs.tail<2>() = out.tau;
  rhs += d.J[0].topRows<3>().transpose() * out.f.segment<3>(0);
  EXPECT_LT((d.M * out.vdot + d.nle - rhs).cwiseAbs().maxCoeff(), 1e-9);
}

void expectFallbackFinite(const Ctrl::Output& out, ControllerStatus st) {
  EXPECT_EQ(out.status, st) << keel::wbc::toString(out.status);
  EXPECT_TRUE(out.fallback);
  for (int j = 0; j < 2; ++j) {
    EXPECT_TRUE(std::isfinite(out.tau[j]));
    EXPECT_LE(std::abs(out.tau[j]), MockRobot::kEffortLimit[j]);
  }
}

TEST(ControllerMock, ValidationStatuses) {
  SwitchReset sr;
  auto c = makeController<Ctrl>();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 9; ++i) {
    for (double bad : {nan, inf, -inf}) {
      auto q = nominalQ();
      q[i] = bad;
      expectFallbackFinite(c->tick(q, nominalV()), ControllerStatus::kNonFiniteInput);
    }
  }
  for (int i = 0; i < 8; ++i) {
    auto v = nominalV();
    v[i] = nan;
    expectFallbackFinite(c->tick(nominalQ(), v), ControllerStatus::kNonFiniteInput);
  }
  {
    auto q = nominalQ();
    q.segment<4>(3) *= 1.01;
    expectFallbackFinite(c->tick(q, nominalV()), ControllerStatus::kBadQuaternion);
    q = nominalQ();
    q.segment<4>(3).setZero();
    expectFallbackFinite(c->tick(q, nominalV()), ControllerStatus::kBadQuaternion);
    q = nominalQ();
    q.segment<4>(3) *= 1 + 5e-4;  // within tolerance: normalised and accepted
    EXPECT_EQ(c->tick(q, nominalV()).status, ControllerStatus::kOk);
  }
  {
    auto q = nominalQ();
    // beyond the fault bound (joint_limit_fault = 0.2 rad): a sensor fault, fallback
    q[8] = MockRobot::kPosUpper[1] + 0.25;
    expectFallbackFinite(c->tick(q, nominalV()), ControllerStatus::kJointOutOfLimits);
    q[8] = MockRobot::kPosLower[1] - 0.25;
    expectFallbackFinite(c->tick(q, nominalV()), ControllerStatus::kJointOutOfLimits);
    // slightly outside (a pushed joint): reported, the tick goes on
    q[8] = MockRobot::kPosUpper[1] + 0.05;
    {
      const auto& out = c->tick(q, nominalV());
      EXPECT_EQ(out.status, ControllerStatus::kOk);
      EXPECT_EQ(out.joints_outside_limits, 1);
      EXPECT_NEAR(out.joint_limit_excess, 0.05, 1e-12);
      EXPECT_TRUE(out.joint_limit_warning);  // > joint_limit_tolerance = 0.02
    }
    q[8] = MockRobot::kPosUpper[1] + 0.01;  // within the 0.02 rad warning tolerance
    {
      const auto& out = c->tick(q, nominalV());
      EXPECT_EQ(out.status, ControllerStatus::kOk);
      EXPECT_EQ(out.joints_outside_limits, 1);
      EXPECT_FALSE(out.joint_limit_warning);
    }
  }
  {
    c->com.c_ref.x() = nan;
    expectFallbackFinite(c->tick(nominalQ(), nominalV()), ControllerStatus::kBadReference);
    c->com.c_ref.x() = 0;
    c->frames[0].enabled = true;
    c->frames[0].frame = 2;
    c->frames[0].R_ref(0, 0) = inf;
    expectFallbackFinite(c->tick(nominalQ(), nominalV()), ControllerStatus::kBadReference);
    c->frames[0].R_ref.setIdentity();
    EXPECT_EQ(c->tick(nominalQ(), nominalV()).status, ControllerStatus::kOk);
  }
  {
    c->dt = nan;
    expectFallbackFinite(c->tick(nominalQ(), nominalV()), ControllerStatus::kNonFiniteInput);
    c->dt = 1e-3;
  }
}

TEST(ControllerMock, QpFailureFallbackDecaysWithDamping) {
  SwitchReset sr;
  auto c = makeController<Ctrl>();
  c->fallback_decay_time = 0.02;
  c->fallback_damping << 3.0, 0.5;
  const auto q = nominalQ();
  const auto v = nominalV();
  const Eigen::Vector2d tau0 = c->tick(q, v).tau;
  ASSERT_EQ(c->output().status, ControllerStatus::kOk);
  for (auto failure : {keel::qp::Status::kIterationLimit, keel::qp::Status::kInfeasible,
                       keel::qp::Status::kNumericalFailure}) {
    SolverSwitch::fail = true;
    SolverSwitch::failure = failure;
    c->resetFallback(tau0);
    const double alpha = std::exp(-1e-3 / 0.02);
    for (int k = 1; k <= 50; ++k) {
      const auto& out = c->tick(q, v);
      expectFallbackFinite(out, ControllerStatus::kQpFailed);
      EXPECT_EQ(out.qp_status, failure);
      for (int j = 0; j < 2; ++j) {
        double expect = std::pow(alpha, k) * tau0[j] - c->fallback_damping[j] * v[6 + j];
        expect = std::max(-1000.0, std::min(1000.0, expect));
        EXPECT_NEAR(out.tau[j], expect, 1e-12) << k;
      }
    }
  }
  SolverSwitch::fail = false;
  SolverSwitch::nan_solution = true;
  expectFallbackFinite(c->tick(q, v), ControllerStatus::kNonFiniteSolution);
  SolverSwitch::nan_solution = false;
  EXPECT_EQ(c->tick(q, v).status, ControllerStatus::kOk);
  EXPECT_LT((c->output().tau - tau0).norm(), 1e-12);  // a good tick resets the fallback
}

TEST(ControllerMock, TorqueClampingIsReported) {
  // The equality-only test solver ignores the torque rows; with 5 N·m limits the inverse-dynamics
  // torque exceeds them, and the controller must clamp and say so (a real QP never needs this).
  SwitchReset sr;
  using Weak = keel::test::MockControllerWeak;
  auto c = std::make_unique<Weak>();
  c->com.c_ref = Eigen::Vector3d(0.01, 0.0, 0.6);
  const auto& out = c->tick(nominalQ(), nominalV());
  EXPECT_EQ(out.status, ControllerStatus::kOk);
  EXPECT_TRUE(out.torque_clamped);
  EXPECT_GT(out.torque_excess, 0.0);
  const Eigen::Vector2d tau_id = c->inverseDynamicsTorque(out.vdot, out.f);
  for (int j = 0; j < 2; ++j) {
    EXPECT_LE(std::abs(out.tau[j]), 5.0);
    if (std::abs(tau_id[j]) > 5.0) EXPECT_EQ(std::abs(out.tau[j]), 5.0);
  }
  EXPECT_NEAR(out.torque_excess, tau_id.cwiseAbs().maxCoeff() - 5.0, 1e-12);
}

TEST(ControllerMock, FallbackWithNanVelocityIsFinite) {
  SwitchReset sr;
  auto c = makeController<Ctrl>();
  c->tick(nominalQ(), nominalV());
  auto v = nominalV();
  v[6] = std::numeric_limits<double>::quiet_NaN();
  const auto& out = c->tick(nominalQ(), v);
  expectFallbackFinite(out, ControllerStatus::kNonFiniteInput);
}

}  // namespace
