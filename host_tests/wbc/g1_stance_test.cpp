// G1 whole-body controller ticks with the generated dynamics and Keel's QP solver.
// Every solution is checked independently of the QP and of the controller's own algebra:
//   dynamics  M v̇ + h = Sᵀτ + J_cᵀ f through the generated RNEA (a different algorithm from the
//             CRBA M and nle the QP was built from), to 1e-8;
//   contact   J_c v̇ + J̇_c v = 0 for the 8 sole points;
//   friction  |f_x|, |f_y| ≤ μ/√2 f_z, f_z ≥ f_min, swing forces zero;
//   CoP       computed from the contact moments, inside the hull of the loaded points;
//   torques   within the URDF effort limits, never clamped;
//   momentum  Σ f = m (c̈ − g) with c̈ = J_com v̇ + J̇_com v; Σ f_z ≈ m g at rest.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <keel/qp/solver.hpp>
#include <keel/wbc/controller.hpp>
#include <keel/wbc/robots/g1.hpp>
#include <algorithm>
#include <memory>
#include <vector>

#include "g1_stance.hpp"
#include "controllers.hpp"

namespace {

using keel::wbc::ControllerStatus;
using keel::wbc::G1Robot;
namespace g1 = keel::g1;
using OpFrame = g1::OpFrame;
constexpr int kNj = g1::kNj, kNv = g1::kNv, kNq = g1::kNq;
using ConfigVector = Eigen::Matrix<double, kNq, 1>;
using TangentVector = Eigen::Matrix<double, kNv, 1>;

using Ctrl = keel::test::G1Controller<>;  // compiled once (controllers.hpp)
using CtrlCone = keel::wbc::Controller<G1Robot, keel::qp::Solver, keel::wbc::EdgeCone<4>>;

/// FORMAT.md §6.1 nominal stance, pelvis placed so that the mean sole-point height is exactly 0.
ConfigVector nominalStance() { return keel::test::g1NominalStance(0.0); }

template <class C>
void configure(C& c, const ConfigVector& q) {
  keel::test::g1ConfigureStance(c, q);  // CoM at rest, at the reference
}

struct CheckTolerances {
  double dynamics = 1e-8, contact = 1e-8, cone = 1e-8, torque = 1e-8;
};

/// Independent checks of the controller's last (successful) solution.
template <class C>
void checkSolution(const C& ctrl, const ConfigVector& q, const TangentVector& v, const double* caps,
                   CheckTolerances tol = {}) {
  const auto& out = ctrl.output();
  ASSERT_EQ(out.status, ControllerStatus::kOk) << keel::wbc::toString(out.status)
                                               << " qp=" << int(out.qp_status);
  auto d = std::make_unique<g1::Data<double>>();
  ConfigVector qn = q;
  qn.segment<4>(3).normalize();
  g1::update(*d, qn, v);
  // dynamics through RNEA (on its own Data: rnea may reuse the kinematic workspace)
  TangentVector tau_full;
  auto d_rnea = std::make_unique<g1::Data<double>>();
  g1::rnea(*d_rnea, qn, v, out.vdot, tau_full);
  TangentVector rhs = TangentVector::Zero();
  rhs.tail<kNj>() = out.tau;
  for (int c = 0; c < 8; ++c)
    rhs += d->J[OpFrame::left_contact_0 + c].topRows<3>().transpose() * out.f.template segment<3>(3 * c);
  EXPECT_LT((tau_full - rhs).cwiseAbs().maxCoeff(), tol.dynamics);
  // contacts, friction
  const double mup = 0.7 / std::sqrt(2.0);
  Eigen::Vector3d F = Eigen::Vector3d::Zero();
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d f = out.f.template segment<3>(3 * c);
    F += f;
    const auto& ct = ctrl.contacts.contact[c];
    if (!ctrl.contacts.groupInContact(c / 4)) {
      EXPECT_LT(f.norm(), tol.cone) << c;
      continue;
    }
    const int fr = OpFrame::left_contact_0 + c;
    const Eigen::Vector3d acc = d->J[fr].topRows<3>() * out.vdot + d->Jdot_v[fr].head<3>();
    EXPECT_LT(acc.cwiseAbs().maxCoeff(), tol.contact) << c;
    EXPECT_LE(std::abs(f.x()), mup * f.z() + tol.cone) << c;
    EXPECT_LE(std::abs(f.y()), mup * f.z() + tol.cone) << c;
    EXPECT_GE(f.z(), ct.params.f_min - tol.cone) << c;
    EXPECT_LE(f.z(), caps[c] + tol.cone) << c;
  }
  // torques
  EXPECT_FALSE(out.torque_clamped);
  for (int j = 0; j < kNj; ++j) EXPECT_LE(std::abs(out.tau[j]), g1::kEffortLimit[j] + tol.torque) << j;
  // Newton: Σ f + m g_vec = m c̈
  const double m = g1::kTotalMass;
  const Eigen::Vector3d cdd = d->Jcom * out.vdot + d->Jcom_dot_v;
  EXPECT_LT((F + m * Eigen::Vector3d(0, 0, -9.81) - m * cdd).cwiseAbs().maxCoeff(), 1e-7);
  // CoP from the contact moments about the ground point o: horizontal moment zero.
  if (F.z() > 1) {
    auto moment = [&](double ox, double oy) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      for (int c = 0; c < 8; ++c)
        n += (d->p_WF[OpFrame::left_contact_0 + c] - Eigen::Vector3d(ox, oy, 0))
                 .cross(Eigen::Vector3d(out.f.template segment<3>(3 * c)));
      return Eigen::Vector2d(n.x(), n.y());
    };
    const Eigen::Vector2d n0 = moment(0, 0);
    Eigen::Matrix2d A;
    A.col(0) = moment(1, 0) - n0;
    A.col(1) = moment(0, 1) - n0;
    const Eigen::Vector2d o = A.inverse() * (-n0);
    const auto& hull = ctrl.cop.hull;
    ASSERT_GE(hull.size, 3);
    for (int e = 0; e < hull.size; ++e) {
      const Eigen::Vector2d a = hull.vertex[e], b = hull.vertex[(e + 1) % hull.size];
      const double dist = keel::wbc::cross2(a, b, o) / (b - a).norm();
      EXPECT_GE(dist, ctrl.cop.margin - 1e-9) << "edge " << e;
    }
  }
}

/// Tick and check, with the normal-force caps in force during that tick.
template <class C>
void tickAndCheck(C& ctrl, const ConfigVector& q, const TangentVector& v) {
  double caps[8];
  for (int c = 0; c < 8; ++c) caps[c] = ctrl.contacts.normalUpper(c);
  ctrl.tick(q, v);
  checkSolution(ctrl, q, v, caps);
}

TEST(G1Stance, StaticStanceTick) {
  const ConfigVector q = nominalStance();
  const TangentVector v = TangentVector::Zero();
  auto c = std::make_unique<Ctrl>();
  configure(*c, q);
  tickAndCheck(*c, q, v);
  const auto& out = c->output();
  EXPECT_EQ(c->formulation.problem.n, 35 + 24);
  EXPECT_EQ(c->formulation.problem.n_eq, 18);
  EXPECT_EQ(c->formulation.problem.n_in, 40 + 29 + 4 + 29);  // 4 hull edges in double support, joint limits
  double Fz = 0;
  for (int k = 0; k < 8; ++k) Fz += out.f[3 * k + 2];
  const double mg = g1::kTotalMass * 9.81;
  EXPECT_NEAR(Fz, mg, 1e-3 * mg);
  EXPECT_LT(out.vdot.cwiseAbs().maxCoeff(), 1e-2);
  // both feet carry weight
  double left = 0;
  for (int k = 0; k < 4; ++k) left += out.f[3 * k + 2];
  EXPECT_GT(left, 0.3 * mg);
  EXPECT_LT(left, 0.7 * mg);
}

TEST(G1Stance, PerturbedTicksSatisfyEveryConstraint) {
  // Moving state and references, CoP margin, both force models, over consecutive ticks. Every
  // tick jumps to a new random state and CoM reference, so the warm start helps little: these
  // solves need up to 48 GI iterations (pyramid) and 63 (4-edge cone; measured 2026-12-18), more
  // than the controller's deadline cap of 50 (kControllerQpIterationCap). This test checks the
  // solutions, not the tick's time: it runs at the library's cap of 500.
  const ConfigVector q0 = nominalStance();
  auto c = std::make_unique<Ctrl>();
  auto cc = std::make_unique<CtrlCone>();
  configure(*c, q0);
  configure(*cc, q0);
  c->qp_settings.max_iter = cc->qp_settings.max_iter = keel::qp::Settings{}.max_iter;
  c->cop.margin = cc->cop.margin = 0.01;
  std::srand(3);
  auto u = [] { return 2.0 * std::rand() / RAND_MAX - 1.0; };
  for (int k = 0; k < 20; ++k) {
    ConfigVector q = q0;
    TangentVector v = TangentVector::Zero();
    for (int i = 0; i < 3; ++i) v[i] = 0.05 * u();
    for (int i = 3; i < 6; ++i) v[i] = 0.1 * u();
    for (int j = 12; j < kNj; ++j) {  // waist and arms move; legs stay at the stance
      q[7 + j] += 0.1 * u();
      v[6 + j] = 0.5 * u();
    }
    keel::test::g1ProjectOntoSoles(q, v);
    const Eigen::Vector3d dc(0.03 * u(), 0.03 * u(), 0.02 * u());
    c->com.c_ref = cc->com.c_ref = Eigen::Vector3d(0.0306, 0.0001, 0.6691) + dc;
    tickAndCheck(*c, q, v);
    tickAndCheck(*cc, q, v);
  }
}

TEST(G1Stance, SingleSupportSwingForcesAreZero) {
  // Right foot in swing (zero-wrench rows), CoM reference over the left sole.
  const ConfigVector q = nominalStance();
  auto c = std::make_unique<Ctrl>();
  configure(*c, q);
  c->contacts.setGroupInContact(1, false);
  auto d = std::make_unique<g1::Data<double>>();
  g1::update(*d, q, TangentVector::Zero().eval());
  c->com.c_ref = d->p_WF[OpFrame::left_sole];
  c->com.c_ref.z() = d->com.z();
  c->frames[1].enabled = true;  // swing foot held in place (6-D)
  c->frames[1].frame = OpFrame::right_sole;
  c->frames[1].p_ref = d->p_WF[OpFrame::right_sole];
  c->frames[1].R_ref = d->R_WF[OpFrame::right_sole];
  const TangentVector v = TangentVector::Zero();
  tickAndCheck(*c, q, v);
  EXPECT_EQ(c->formulation.problem.n_eq, 18);   // same dimensions as double support
  EXPECT_EQ(c->formulation.problem.n_in, 40 + 29 + 4 + 29);  // hull of the left foot: 4 edges, joint limits
}

/// Friction utilisation |f_t,c| / f_n,c of every point with f_n,c > 1 N.
template <class C>
std::vector<double> frictionUtilisation(const C& c) {
  std::vector<double> u;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d f = c.output().f.template segment<3>(3 * k);
    if (f.z() > 1.0) u.push_back(f.head<2>().norm() / f.z());
  }
  return u;
}

TEST(G1Stance, LoadSharedTangentialForcesFollowTheNormalLoads) {
  // A lateral CoM acceleration reference of 0.8 m/s² (at the reference position, at rest): a net
  // tangential force m·c̈ ≈ 27 N, and the CoP ≈ z_c c̈ / g ≈ 5.5 cm towards the right foot, so
  // the feet carry unequal loads. Isotropic force regularisation alone splits f_t
  // about equally over the 8 points; with the load-shared term (regularisation.hpp) the split
  // follows the previous tick's normal loads, so every loaded point uses about the same fraction
  // of its friction (the state is held fixed, so the one-tick-late loads converge).
  const ConfigVector q = nominalStance();
  const TangentVector v = TangentVector::Zero();
  auto d = std::make_unique<g1::Data<double>>();
  g1::update(*d, q, v);
  std::vector<double> u_off, u_on;
  double foot_off[2], foot_on[2];  // per foot: |Σ f_t| / Σ f_n (a foot slides as one body)
  for (double w : {0.0, 1e-2}) {
    auto c = std::make_unique<Ctrl>();
    configure(*c, q);
    c->regularisation.weight_tangential_share = w;
    c->com.c_ref = d->com;
    c->com.cdd_ref = Eigen::Vector3d(0, 0.8, 0);
    for (int k = 0; k < 5; ++k) tickAndCheck(*c, q, v);
    (w == 0 ? u_off : u_on) = frictionUtilisation(*c);
    double fz[2];  // the unequal loads the test needs: one foot carries at least twice the other's
    keel::test::g1FootLoads(c->output().f, w == 0 ? foot_off : foot_on, fz);
    EXPECT_GT(std::max(fz[0], fz[1]), 2 * std::min(fz[0], fz[1])) << "w " << w;
  }
  ASSERT_EQ(u_off.size(), 8u);
  ASSERT_EQ(u_on.size(), 8u);
  const double off_lo = *std::min_element(u_off.begin(), u_off.end());
  const double off_hi = *std::max_element(u_off.begin(), u_off.end());
  const double on_hi = *std::max_element(u_on.begin(), u_on.end());
  // isotropic: equal f_t per point, so the least loaded point uses ~4x the friction fraction of
  // the most loaded one, and the lighter foot ~2.5x that of the heavier one
  EXPECT_GT(off_hi, 3 * off_lo);
  EXPECT_GT(std::max(foot_off[0], foot_off[1]), 2 * std::min(foot_off[0], foot_off[1]));
  // load-shared: both feet use the same fraction of their friction (measured 1.1 % apart). Within
  // a foot, heel and toe still differ by ~10 %: f_t ∝ f_n is traded against the yaw moment the
  // sole points' x offsets give the lateral forces (the pelvis-orientation task), not exact.
  EXPECT_NEAR(foot_on[0], foot_on[1], 0.05 * std::max(foot_on[0], foot_on[1]));
  EXPECT_LT(on_hi, 0.5 * off_hi);
}

TEST(G1Stance, TangentialShareBlockIsTheTangentProjector) {
  // H gains 2 w (I − n nᵀ) in the point's force block (lower triangle), for a tilted normal; for
  // n = e_z the off-diagonal entries stay exactly zero (the solver's diagonal-block scan).
  using F = keel::wbc::WeightedFormulation<double, kNv, 8, keel::wbc::DirectForce, 18, 102>;
  F form;
  auto P = std::make_unique<F::Problem>();
  form.begin(*P);
  double w[8] = {0, 0, 0, 2.5, 0, 0, 0, 1.5};
  Eigen::Vector3d n[8];
  for (auto& x : n) x = Eigen::Vector3d::UnitZ();
  n[3] = Eigen::Vector3d(0.3, -0.2, 1.0).normalized();
  form.addTangentialShare(w, n, *P);
  form.finish(*P);
  const Eigen::Matrix3d P3 = P->H.block<3, 3>(kNv + 9, kNv + 9);
  const Eigen::Matrix3d ref = 2 * 2.5 * (Eigen::Matrix3d::Identity() - n[3] * n[3].transpose());
  EXPECT_LT((P3 - ref).cwiseAbs().maxCoeff(), 1e-15);
  const Eigen::Matrix3d P7 = P->H.block<3, 3>(kNv + 21, kNv + 21);
  const Eigen::Matrix3d ref7 = Eigen::Vector3d(3.0, 3.0, 0.0).asDiagonal();
  EXPECT_EQ(P7, ref7);
  // nothing else touched
  P->H.block<3, 3>(kNv + 9, kNv + 9).setZero();
  P->H.block<3, 3>(kNv + 21, kNv + 21).setZero();
  EXPECT_EQ(P->H.cwiseAbs().maxCoeff(), 0.0);
}

TEST(G1Stance, RampDownReachesZeroWithoutJumps) {
  // 49 ms ramp-down of the right foot at rest, starting from its current load: the right normal
  // force follows the cap linearly to 0, every tick satisfies every constraint, and the largest
  // per-tick torque change is a small fraction of what an instant switch produces.
  const ConfigVector q = nominalStance();
  const TangentVector v = TangentVector::Zero();
  auto c = std::make_unique<Ctrl>();
  configure(*c, q);
  for (int k = 0; k < 8; ++k) c->contacts.contact[k].params.ramp_time = 0.049;
  tickAndCheck(*c, q, v);
  double right0 = 0;
  for (int i = 4; i < 8; ++i) right0 += c->output().f[3 * i + 2];
  const Eigen::Matrix<double, kNj, 1> tau_double = c->output().tau;
  c->liftOffGroup(1);
  Eigen::Matrix<double, kNj, 1> prev = tau_double;
  double max_jump = 0;
  for (int k = 0; k <= 50; ++k) {
    tickAndCheck(*c, q, v);
    double right = 0;
    for (int i = 4; i < 8; ++i) right += c->output().f[3 * i + 2];
    if (k <= 49) {
      EXPECT_NEAR(right, right0 * (49 - k) / 49.0, 1e-6 * right0) << k;
    }
    // The ramp ticks (k ≤ 49). The release tick k = 50 swaps the no-slip rows for zero-wrench
    // rows; in this static test the CoM stays between the feet, so the now single-support robot
    // must accelerate and that tick's change (2.7 N·m here) is not a ramp property.
    if (k <= 49) max_jump = std::max(max_jump, (c->output().tau - prev).cwiseAbs().maxCoeff());
    prev = c->output().tau;
  }
  EXPECT_FALSE(c->contacts.groupInContact(1));
  // Instant switch from the same double-support solution.
  auto s = std::make_unique<Ctrl>();
  configure(*s, q);
  s->tick(q, v);
  s->contacts.setGroupInContact(1, false);
  tickAndCheck(*s, q, v);
  const double instant_jump = (s->output().tau - tau_double).cwiseAbs().maxCoeff();
  EXPECT_GT(instant_jump, 10.0);
  EXPECT_LT(max_jump, 0.1 * instant_jump) << max_jump << " vs " << instant_jump;
}

TEST(G1Stance, QpFallbackOnIterationCapAndInfeasibility) {
  const ConfigVector q = nominalStance();
  const TangentVector v = TangentVector::Zero();
  // (1) iteration cap 1 on a cold start whose CoP saturates (CoM reference 15 cm ahead, stiff).
  {
    auto c = std::make_unique<Ctrl>();
    configure(*c, q);
    c->tick(q, v);
    ASSERT_EQ(c->output().status, ControllerStatus::kOk);
    const Eigen::Matrix<double, kNj, 1> tau0 = c->output().tau;
    c->com.c_ref.x() += 0.15;
    c->com.kp.setConstant(400);
    c->qp_settings.max_iter = 1;
    c->qp_settings.warm_start = false;
    c->formulation.solver.resetWarmStart();
    const auto& out = c->tick(q, v);
    EXPECT_EQ(out.status, ControllerStatus::kQpFailed);
    EXPECT_EQ(out.qp_status, keel::qp::Status::kIterationLimit);
    EXPECT_TRUE(out.fallback);
    const double alpha = std::exp(-c->dt / c->fallback_decay_time);
    for (int j = 0; j < kNj; ++j) {
      EXPECT_TRUE(std::isfinite(out.tau[j]));
      EXPECT_LE(std::abs(out.tau[j]), g1::kEffortLimit[j]);
      EXPECT_NEAR(out.tau[j], alpha * tau0[j], 1e-12);  // v = 0: no damping term
    }
  }
  // (2) infeasible: no friction and torque limits at 0.5 %, and f_min beyond what the
  //     legs can push. Certifying the infeasibility takes up to 117 GI iterations (variant 0)
  //     and 38 (variant 1), measured 2026-12-18: at the library's cap of 500 the status is
  //     kInfeasible; at the controller's deadline cap of 50 (kControllerQpIterationCap)
  //     variant 0 stops at the cap instead (kIterationLimit) and variant 1 is certified. Either
  //     way the tick is kQpFailed and the fallback law is the same.
  for (int run = 0; run < 4; ++run) {
    const int variant = run % 2;
    const bool library_cap = run < 2;
    auto c = std::make_unique<Ctrl>();
    configure(*c, q);
    ASSERT_EQ(c->qp_settings.max_iter, keel::wbc::kControllerQpIterationCap);
    if (library_cap) c->qp_settings.max_iter = keel::qp::Settings{}.max_iter;
    c->tick(q, v);
    const Eigen::Matrix<double, kNj, 1> tau0 = c->output().tau;
    if (variant == 0) {  // μ = 0 and torques at 0.5 % (FORMAT.md §6.7 `mu0`: feasible from 2–5 %)
      c->torque_limits.scale = 0.005;
      for (int k = 0; k < 8; ++k) c->contacts.contact[k].params.mu = 0.0;
    } else {
      for (int k = 0; k < 8; ++k) c->contacts.contact[k].params.f_min = 2000;
    }
    TangentVector vm = TangentVector::Zero();
    vm.tail<kNj>().setConstant(0.3);
    for (int k = 1; k <= 3; ++k) {
      const auto& out = c->tick(q, vm);
      ASSERT_EQ(out.status, ControllerStatus::kQpFailed) << variant;
      const keel::qp::Status expect_status = library_cap || variant == 1 ? keel::qp::Status::kInfeasible
                                                                        : keel::qp::Status::kIterationLimit;
      EXPECT_EQ(out.qp_status, expect_status) << "variant " << variant << ", cap " << c->qp_settings.max_iter;
      EXPECT_LE(out.qp_iterations, c->qp_settings.max_iter);
      const double alpha = std::exp(-c->dt / c->fallback_decay_time);
      for (int j = 0; j < kNj; ++j) {
        double expect = std::pow(alpha, k) * tau0[j] - c->fallback_damping[j] * 0.3;
        // the fallback clamps with the limit in force, s·τ_max (s = torque_limits.scale)
        const double lim = c->torque_limits.scale * g1::kEffortLimit[j];
        expect = std::max(-lim, std::min(lim, expect));
        EXPECT_NEAR(out.tau[j], expect, 1e-12);
      }
    }
  }
}

TEST(G1Stance, BadInputGivesStatusAndFiniteTorques) {
  const ConfigVector q = nominalStance();
  auto c = std::make_unique<Ctrl>();
  configure(*c, q);
  c->tick(q, TangentVector::Zero());
  ConfigVector qb = q;
  qb[7 + 3] = g1::kPosUpper[3] + 0.25;  // beyond joint_limit_fault: fallback
  EXPECT_EQ(c->tick(qb, TangentVector::Zero()).status, ControllerStatus::kJointOutOfLimits);
  qb = q;
  qb.segment<4>(3) *= 1.1;
  EXPECT_EQ(c->tick(qb, TangentVector::Zero()).status, ControllerStatus::kBadQuaternion);
  qb = q;
  qb[0] = std::numeric_limits<double>::quiet_NaN();
  const auto& out = c->tick(qb, TangentVector::Zero());
  EXPECT_EQ(out.status, ControllerStatus::kNonFiniteInput);
  for (int j = 0; j < kNj; ++j) {
    EXPECT_TRUE(std::isfinite(out.tau[j]));
    EXPECT_LE(std::abs(out.tau[j]), g1::kEffortLimit[j]);
  }
  EXPECT_EQ(c->tick(q, TangentVector::Zero()).status, ControllerStatus::kOk);
}

}  // namespace
