// WBIC and WBLC report a failed task projection as ControllerStatus::kProjectionFailed, and the
// tick then follows the common fallback law (controller.hpp "Fallback"). The failure is produced
// through a whole tick, not by calling the policy: MockRobotIndefinite's mass matrix is finite and
// symmetric but not positive definite while its second joint is beyond 0.5 rad (M(7, 7) < 0), so
// every input check passes and DynamicallyConsistentProjection::begin() is the first to refuse it
// (task_projection.hpp; its unit tests are in task_projection_test.cpp).
// Expected values: the fallback law τ_k = αᵏ τ_last − D q̇_j (analytic), and the status name.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include <keel/qp/solver.hpp>
#include <keel/wbc/controller.hpp>
#include <keel/wbc/formulations/wbic_policy.hpp>
#include <keel/wbc/formulations/wblc_policy.hpp>

#include "mock_robot.hpp"

namespace {

using keel::test::MockRobotIndefinite;
using keel::wbc::ControllerStatus;

template <template <class> class Policy>
using IndefiniteCtrl = keel::wbc::Controller<MockRobotIndefinite, keel::qp::Solver, keel::wbc::DirectForce, double,
                                             keel::wbc::NullClock, 1, Policy>;

template <class C>
typename C::ConfigVector configuration(double q2) {
  typename C::ConfigVector q;
  q << 0, 0, 0.7, 0, 0, 0, 1, 0.2, q2;
  return q;
}

template <class C>
typename C::TangentVector velocity() {
  typename C::TangentVector v;
  v << 0.01, -0.02, 0.0, 0.03, 0.01, -0.01, 0.2, -0.1;
  return v;
}

template <template <class> class Policy>
void projectionFailureCase(const char* name) {
  SCOPED_TRACE(name);
  using C = IndefiniteCtrl<Policy>;
  auto c = std::make_unique<C>();
  c->com.c_ref = Eigen::Vector3d(0.01, 0.0, 0.6);
  c->posture.q_ref << 0.1, -0.1;
  c->fallback_decay_time = 0.02;
  c->fallback_damping << 3.0, 0.5;
  const auto v = velocity<C>();
  const auto q_ok = configuration<C>(-0.3);
  const auto q_bad = configuration<C>(0.6);

  // The premise, checked independently of the controller: M is PD at q_ok and not at q_bad.
  using M8 = Eigen::Matrix<double, 8, 8>;
  MockRobotIndefinite::Data<double> d;
  MockRobotIndefinite::update(d, q_ok, v);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<M8>(d.M).eigenvalues().minCoeff(), 0.5);
  MockRobotIndefinite::update(d, q_bad, v);
  EXPECT_TRUE(d.M.allFinite());
  EXPECT_LT(Eigen::SelfAdjointEigenSolver<M8>(d.M).eigenvalues().minCoeff(), -1.0);

  const Eigen::Vector2d tau0 = c->tick(q_ok, v).tau;
  ASSERT_EQ(c->output().status, ControllerStatus::kOk) << keel::wbc::toString(c->output().status);
  EXPECT_FALSE(c->output().fallback);

  const double alpha = std::exp(-c->dt / c->fallback_decay_time);
  for (int k = 1; k <= 5; ++k) {
    const auto& out = c->tick(q_bad, v);
    EXPECT_EQ(out.status, ControllerStatus::kProjectionFailed) << keel::wbc::toString(out.status);
    EXPECT_EQ(std::string(keel::wbc::toString(out.status)), "projection_failed");
    EXPECT_TRUE(out.fallback);
    for (int j = 0; j < 2; ++j) {
      double expect = std::pow(alpha, k) * tau0[j] - c->fallback_damping[j] * v[6 + j];
      expect = std::max(-1000.0, std::min(1000.0, expect));
      EXPECT_NEAR(out.tau[j], expect, 1e-12) << k << " " << j;
    }
  }
  // A good model again: a successful tick, out of the fallback.
  EXPECT_EQ(c->tick(q_ok, v).status, ControllerStatus::kOk);
  EXPECT_FALSE(c->output().fallback);
  EXPECT_LT((c->output().tau - tau0).norm(), 1e-9);
}

TEST(ProjectionStatus, WbicReportsIndefiniteMassAndFallsBack) {
  projectionFailureCase<keel::wbc::WbicPolicy>("wbic");
}

TEST(ProjectionStatus, WblcReportsIndefiniteMassAndFallsBack) {
  projectionFailureCase<keel::wbc::WblcPolicy>("wblc");
}

}  // namespace
