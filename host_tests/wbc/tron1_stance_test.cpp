// TRON1 (point feet, 2 contacts, 3-D no-slip per point) controller ticks with the generated
// dynamics and the QP, checked independently as in g1_stance_test.cpp: RNEA dynamics, zero
// contact-point accelerations, friction pyramid, torque limits, Newton's law for the CoM.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <keel/qp/solver.hpp>
#include <keel/wbc/controller.hpp>
#include <keel/wbc/robots/tron1.hpp>
#include <memory>

#include "alloc_counter.hpp"
#include "controllers.hpp"

namespace {

namespace tr = keel::tron1;
using keel::wbc::ControllerStatus;
constexpr int kNj = tr::kNj, kNv = tr::kNv, kNq = tr::kNq;
using ConfigVector = Eigen::Matrix<double, kNq, 1>;
using TangentVector = Eigen::Matrix<double, kNv, 1>;
using Ctrl = keel::test::Tron1Controller<>;  // compiled once (controllers.hpp)

TEST(Tron1Stance, TicksSatisfyDynamicsAndContacts) {
  // Zero joint pose (knees bent 60°, feet under the hips), contact points placed on z = 0.
  ConfigVector q = ConfigVector::Zero();
  q[6] = 1;
  auto d = std::make_unique<tr::Data<double>>();
  tr::update(*d, q, TangentVector::Zero().eval());
  q[2] = -0.5 * (d->p_WF[tr::OpFrame::left_contact].z() + d->p_WF[tr::OpFrame::right_contact].z());
  tr::update(*d, q, TangentVector::Zero().eval());
  auto c = std::make_unique<Ctrl>();
  c->com.c_ref = d->com;
  c->frames[0].enabled = true;
  c->frames[0].frame = tr::OpFrame::base;
  c->frames[0].mode = keel::wbc::FrameTaskMode::kOrientation;
  c->posture.q_ref.setZero();
  std::srand(5);
  auto u = [] { return 2.0 * std::rand() / RAND_MAX - 1.0; };
  for (int k = 0; k < 10; ++k) {
    TangentVector v = TangentVector::Zero();
    if (k > 0) {  // base motion with the feet still: leg rates from J_contact v = 0
      for (int i = 0; i < 6; ++i) v[i] = 0.05 * u();
      tr::update(*d, q, v);
      Eigen::Matrix<double, 6, 6> A;
      Eigen::Matrix<double, 6, 1> b;
      for (int s = 0; s < 2; ++s) {
        const auto& J = d->J[s == 0 ? tr::OpFrame::left_contact : tr::OpFrame::right_contact];
        A.middleRows<3>(3 * s) = J.topRows<3>().rightCols<6>();
        b.segment<3>(3 * s) = -J.topRows<3>().leftCols<6>() * v.head<6>();
      }
      v.tail<6>() = A.fullPivLu().solve(b);
    }
    c->com.c_ref.x() += 0.002 * u();
    const auto& out = c->tick(q, v);
    ASSERT_EQ(out.status, ControllerStatus::kOk) << keel::wbc::toString(out.status);
    EXPECT_EQ(c->formulation.problem.n, 12 + 6);
    EXPECT_EQ(c->formulation.problem.n_eq, 6 + 6);
    EXPECT_EQ(c->formulation.problem.n_in, 10 + 6 + 6);  // 2 points: a segment, no CoP rows; joint limits
    auto dd = std::make_unique<tr::Data<double>>();
    tr::update(*dd, q, v);
    TangentVector tau_full;
    auto dr = std::make_unique<tr::Data<double>>();
    tr::rnea(*dr, q, v, out.vdot, tau_full);
    TangentVector rhs = TangentVector::Zero();
    rhs.tail<kNj>() = out.tau;
    Eigen::Vector3d F = Eigen::Vector3d::Zero();
    const int fr[2] = {tr::OpFrame::left_contact, tr::OpFrame::right_contact};
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector3d f = out.f.segment<3>(3 * i);
      F += f;
      rhs += dd->J[fr[i]].topRows<3>().transpose() * f;
      EXPECT_LT((dd->J[fr[i]].topRows<3>() * out.vdot + dd->Jdot_v[fr[i]].head<3>()).cwiseAbs().maxCoeff(), 1e-8);
      EXPECT_LE(std::abs(f.x()), 0.7 / std::sqrt(2.0) * f.z() + 1e-8);
      EXPECT_LE(std::abs(f.y()), 0.7 / std::sqrt(2.0) * f.z() + 1e-8);
      EXPECT_GE(f.z(), -1e-8);
    }
    EXPECT_LT((tau_full - rhs).cwiseAbs().maxCoeff(), 1e-8);
    for (int j = 0; j < kNj; ++j) EXPECT_LE(std::abs(out.tau[j]), tr::kEffortLimit[j] + 1e-8);
    const Eigen::Vector3d cdd = dd->Jcom * out.vdot + dd->Jcom_dot_v;
    EXPECT_LT((F - tr::kTotalMass * (cdd + Eigen::Vector3d(0, 0, 9.81))).cwiseAbs().maxCoeff(), 1e-7);
    if (k == 0) EXPECT_NEAR(F.z(), tr::kTotalMass * 9.81, 1e-2 * tr::kTotalMass * 9.81);
  }
}

}  // namespace
