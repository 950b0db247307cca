// Joint-position limit rows and contact-state estimation (a rolled foot), on their own and in
// G1 controller ticks. References: the horizon formula evaluated by hand (analytic cases), the
// QP's KKT conditions evaluated in long double from the problem the controller assembled, and
// the generated RNEA (a different algorithm from the CRBA M the QP was built from).
#include <gtest/gtest.h>

#include <keel/qp/solver.hpp>
#include <keel/wbc/controller.hpp>
#include <keel/wbc/robots/g1.hpp>
#include <memory>
#include <random>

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

// --- the rows alone (2 joints: NV = 8) ------------------------------------------------------
using JL = keel::wbc::JointLimitConstraint<double, 8, 1>;

TEST(JointLimitRows, AnalyticHorizonBoundsClampAndCap) {
  JL jl;
  jl.horizon = 0.05;  // 2/h² = 800
  jl.a_max = 200;
  JL::Rows rows;
  const double lo[2] = {-1, -1}, hi[2] = {1, 1};
  auto write = [&](double q, double v) {
    Eigen::Vector2d qj(q, 0), vj(v, 0);
    jl.write(qj, vj, lo, hi, rows);
  };
  write(0.99, 0.5);  // 1 cm from the limit at 0.5 rad/s: must brake
  ASSERT_EQ(rows.rows, 2);
  EXPECT_EQ(rows.A_v(0, 6), 1.0);
  EXPECT_EQ(rows.A_v.row(0).sum(), 1.0);
  EXPECT_NEAR(rows.upper[0], 800 * (0.01 - 0.025), 1e-12);   // −12 rad/s²
  EXPECT_NEAR(rows.lower[0], 800 * (-1.99 - 0.025), 1e-12);  // −1612 (not capped: lower ≤ a_max)
  EXPECT_EQ(jl.num_outside, 0);
  write(1.05, 0.0);  // 0.05 rad outside (pushed): clamped to the limit, may come back
  EXPECT_NEAR(rows.upper[0], 0.0, 1e-12);
  EXPECT_NEAR(rows.lower[0], -1600.0, 1e-12);
  EXPECT_EQ(jl.num_outside, 1);
  EXPECT_NEAR(jl.max_excess, 0.05, 1e-12);
  write(0.9, 10.0);  // too fast to stop within h: 800 (0.1 − 0.5) = −320, braking capped
  EXPECT_EQ(rows.upper[0], -200.0);
  write(-1.1, -3.0);  // outside the lower limit, moving further out: clamped, 800 (0 + 0.15)
  EXPECT_NEAR(rows.lower[0], 120.0, 1e-12);
  EXPECT_NEAR(rows.upper[0], 800 * (2.0 + 0.15), 1e-12);
  write(-1.1, -6.0);  // 800 · 0.3 = 240: capped at a_max
  EXPECT_EQ(rows.lower[0], 200.0);
}

TEST(JointLimitRows, IntervalNeverEmpty) {
  JL jl;
  JL::Rows rows;
  const double lo[2] = {-0.3, -2}, hi[2] = {0.3, 1};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uq(-3, 3), uv(-30, 30);
  for (int k = 0; k < 10000; ++k) {
    Eigen::Vector2d q(uq(rng), uq(rng)), v(uv(rng), uv(rng));
    jl.write(q, v, lo, hi, rows);
    for (int j = 0; j < 2; ++j) {
      ASSERT_LE(rows.lower[j], rows.upper[j]);
      ASSERT_LE(rows.lower[j], jl.a_max);
      ASSERT_GE(rows.upper[j], -jl.a_max);
    }
  }
}

// --- G1 ticks --------------------------------------------------------------------------------
ConfigVector nominalStance() { return keel::test::g1NominalStance(0.0); }

void configure(Ctrl& c, const ConfigVector& q) { keel::test::g1ConfigureStance(c, q); }

/// KKT of the assembled QP at the returned primal-dual point, in long double (types.hpp signs):
/// stationarity H z + g + A_eqᵀ y_eq + Cᵀ y_in + y_bnd = 0, primal feasibility, and
/// complementarity with the multiplier sign of the active side.
void expectKkt(const Ctrl& c, long double tol) {
  const auto& P = c.formulation.problem;
  const auto& R = c.formulation.result;
  const int n = P.n;
  long double scale = 1;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k <= i; ++k) scale = std::max(scale, std::abs((long double)P.H(i, k)));
  for (int i = 0; i < n; ++i) {
    long double r = P.g[i] + R.y_bnd[i];
    for (int k = 0; k < n; ++k) r += (long double)(k <= i ? P.H(i, k) : P.H(k, i)) * R.z[k];
    for (int e = 0; e < P.n_eq; ++e) r += (long double)P.A_eq(e, i) * R.y_eq[e];
    for (int e = 0; e < P.n_in; ++e) r += (long double)P.C(e, i) * R.y_in[e];
    EXPECT_LT(std::abs(r), tol * scale) << "stationarity " << i;
  }
  for (int e = 0; e < P.n_eq; ++e) {
    long double a = -P.b_eq[e];
    for (int k = 0; k < n; ++k) a += (long double)P.A_eq(e, k) * R.z[k];
    EXPECT_LT(std::abs(a), 1e-8L) << "equality " << e;
  }
  for (int e = 0; e < P.n_in; ++e) {
    long double a = 0;
    for (int k = 0; k < n; ++k) a += (long double)P.C(e, k) * R.z[k];
    const long double sl = std::max<long double>(1, std::abs(a));
    EXPECT_GE(a, P.l[e] - 1e-8L * sl) << "row " << e;
    EXPECT_LE(a, P.u[e] + 1e-8L * sl) << "row " << e;
    if (R.y_in[e] > 0) EXPECT_NEAR((double)a, P.u[e], 1e-7 * (double)sl) << "upper active " << e;
    if (R.y_in[e] < 0) EXPECT_NEAR((double)a, P.l[e], 1e-7 * (double)sl) << "lower active " << e;
  }
}

TEST(G1Robust, JointLimitRowBindsAndKktHolds) {
  ConfigVector q = nominalStance();
  const int j = 18;  // left elbow
  const double hi = g1::kPosUpper[j];
  q[7 + j] = hi - 0.005;
  TangentVector v = TangentVector::Zero();
  v[6 + j] = 0.3;  // towards the limit (arm joint: the feet stay at rest)
  auto c = std::make_unique<Ctrl>();
  configure(*c, q);
  c->posture.q_ref[j] = hi + 0.5;  // the posture task pulls the elbow through its limit
  c->posture.weight[j] = 100;
  const auto& out = c->tick(q, v);
  ASSERT_EQ(out.status, ControllerStatus::kOk) << keel::wbc::toString(out.status);
  const double h = c->joint_limits.horizon;
  const double upper = 2 / (h * h) * (0.005 - 0.3 * h);  // (2/h²)(q_hi − q − q̇ h) = −8.4 rad/s²
  EXPECT_NEAR(out.vdot[6 + j], upper, 1e-7);  // the row binds
  const int row = c->formulation.problem.n_in - kNj + j;  // joint-limit rows are appended last
  EXPECT_NEAR(c->formulation.problem.u[row], upper, 1e-12);
  EXPECT_GT(c->formulation.result.y_in[row], 0.0);  // upper side active, multiplier of the right sign
  expectKkt(*c, 1e-9L);
  // without the rows the posture task would accelerate the elbow out of its range
  c->joint_limits.enabled = false;
  EXPECT_GT(c->tick(q, v).vdot[6 + j], 0.0);
}

TEST(G1Robust, SlightlyOutsideLimitsKeepsControllingWithClampedRow) {
  ConfigVector q = nominalStance();
  const int j = 11;  // right ankle roll, 0.03 rad past its lower limit (a pushed foot)
  q[7 + j] = g1::kPosLower[j] - 0.03;
  auto c = std::make_unique<Ctrl>();
  configure(*c, q);
  TangentVector v = TangentVector::Zero();
  const auto& out = c->tick(q, v);
  EXPECT_EQ(out.status, ControllerStatus::kOk);
  EXPECT_FALSE(out.fallback);
  EXPECT_EQ(out.joints_outside_limits, 1);
  EXPECT_NEAR(out.joint_limit_excess, 0.03, 1e-12);
  EXPECT_TRUE(out.joint_limit_warning);
  const int row = c->formulation.problem.n_in - kNj + j;
  EXPECT_NEAR(c->formulation.problem.l[row], 0.0, 1e-12);  // clamped: at rest, stop going further out
  EXPECT_GE(out.vdot[6 + j], -1e-9);
  expectKkt(*c, 1e-9L);
  // NaN and bad quaternions still fall back
  ConfigVector qb = q;
  qb[7 + 3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c->tick(qb, v).status, ControllerStatus::kNonFiniteInput);
  qb = q;
  qb.segment<4>(3) *= 1.1;
  EXPECT_EQ(c->tick(qb, v).status, ControllerStatus::kBadQuaternion);
}

TEST(G1Robust, RolledFootDetachesLiftedPointsAndPivotsOnItsEdge) {
  ConfigVector q = nominalStance();
  q[7 + 11] += 0.15;  // right ankle roll: the foot rolls, its +y points rise ≈ 4 mm
  auto c = std::make_unique<Ctrl>();
  configure(*c, q);
  c->contact_estimator.enabled = true;
  const TangentVector v = TangentVector::Zero();
  const auto& out = c->tick(q, v);
  ASSERT_EQ(out.status, ControllerStatus::kOk) << keel::wbc::toString(out.status);
  auto d = std::make_unique<g1::Data<double>>();
  g1::update(*d, q, v);
  int detached = 0;
  for (int k = 0; k < 8; ++k) {
    const double z = d->p_WF[OpFrame::left_contact_0 + k].z();
    const bool expect = z > c->contact_estimator.h_detach;
    EXPECT_EQ(c->contacts.contact[k].detached(), expect) << k << " z " << z;
    detached += expect;
  }
  ASSERT_EQ(detached, 2);
  EXPECT_TRUE(c->contacts.contact[4].detached());  // heel +y
  EXPECT_TRUE(c->contacts.contact[6].detached());  // toe +y
  EXPECT_EQ(c->formulation.problem.n_eq, 6 + 6 + 5);  // dynamics, left sole 6-D, right foot pivoting on its edge
  // detached points carry nothing; every point still down has zero acceleration (v = 0: the
  // edge rows leave only rotation about the edge, which does not move points on it)
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d f = out.f.segment<3>(3 * k);
    const int fr = OpFrame::left_contact_0 + k;
    if (c->contacts.contact[k].detached()) {
      EXPECT_LT(f.norm(), 1e-9) << k;
      continue;
    }
    EXPECT_GE(f.z(), -1e-9) << k;
    const Eigen::Vector3d acc = d->J[fr].topRows<3>() * out.vdot + d->Jdot_v[fr].head<3>();
    EXPECT_LT(acc.cwiseAbs().maxCoeff(), 1e-8) << k;
  }
  // dynamics through RNEA
  TangentVector tau_full;
  auto dr = std::make_unique<g1::Data<double>>();
  g1::rnea(*dr, q, v, out.vdot, tau_full);
  TangentVector rhs = TangentVector::Zero();
  rhs.tail<kNj>() = out.tau;
  for (int k = 0; k < 8; ++k)
    rhs += d->J[OpFrame::left_contact_0 + k].topRows<3>().transpose() * out.f.segment<3>(3 * k);
  EXPECT_LT((tau_full - rhs).cwiseAbs().maxCoeff(), 1e-8);
  // the support polygon lost the two points: 6 points → hull of the left foot and the edge
  int hull_pts = 0;
  for (int k = 0; k < 8; ++k) hull_pts += c->contacts.contact[k].inContact();
  EXPECT_EQ(hull_pts, 6);
  // flattened again: the points re-attach with their cap ramping up from zero
  const ConfigVector q0 = nominalStance();
  c->tick(q0, v);
  for (int k = 0; k < 8; ++k) EXPECT_FALSE(c->contacts.contact[k].detached()) << k;
  EXPECT_EQ(c->contacts.contact[4].phase(), keel::wbc::ContactPhase::kRampUp);
  EXPECT_EQ(c->formulation.problem.n_eq, 6 + 12);
}

}  // namespace
