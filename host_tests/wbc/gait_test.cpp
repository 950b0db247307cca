// Gait layer (firmware_lib/include/keel/wbc/gait): contact schedule timing, the capture-point
// footstep rule against the closed-form linear inverted pendulum, the swing trajectory's end
// conditions and its derivatives against central finite differences.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <keel/wbc/gait/contact_schedule.hpp>
#include <keel/wbc/gait/footstep_rule.hpp>
#include <keel/wbc/gait/quintic.hpp>
#include <keel/wbc/gait/swing_trajectory.hpp>

namespace {

using keel::wbc::gait::CapturePointFootstep;
using keel::wbc::gait::FootPhase;
using keel::wbc::gait::PeriodicContactSchedule;
using keel::wbc::gait::Quintic;
using keel::wbc::gait::SwingTrajectory;
using V2 = Eigen::Vector2d;
using V3 = Eigen::Vector3d;

PeriodicContactSchedule<double> schedule() {
  PeriodicContactSchedule<double> s;
  s.t_start = 0.5;
  s.T_swing = 0.3;
  s.T_double = 0.05;
  s.first_swing = 1;
  return s;
}

TEST(GaitSchedule, HandComputedPhases) {
  const auto s = schedule();
  EXPECT_DOUBLE_EQ(s.period(), 0.35);
  // standing before the first step: the right foot lifts at 0.5, the left at 0.85
  FootPhase<double> l = s.foot(0, 0.2), r = s.foot(1, 0.2);
  EXPECT_FALSE(l.swing);
  EXPECT_FALSE(r.swing);
  EXPECT_EQ(r.step, -1);
  EXPECT_NEAR(r.t_to_liftoff, 0.3, 1e-12);
  EXPECT_NEAR(l.t_to_liftoff, 0.65, 1e-12);
  // t = 0.6: right swinging, a third through
  r = s.foot(1, 0.6);
  l = s.foot(0, 0.6);
  ASSERT_TRUE(r.swing);
  EXPECT_NEAR(r.phase, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(r.t_in_swing, 0.1, 1e-12);
  EXPECT_NEAR(r.t_to_touchdown, 0.2, 1e-12);
  EXPECT_FALSE(l.swing);
  EXPECT_NEAR(l.t_to_liftoff, 0.25, 1e-12);
  // t = 0.82: double support after the right foot's touch-down at 0.8
  r = s.foot(1, 0.82);
  l = s.foot(0, 0.82);
  EXPECT_FALSE(r.swing);
  EXPECT_FALSE(l.swing);
  EXPECT_NEAR(l.t_to_liftoff, 0.03, 1e-12);
  EXPECT_NEAR(r.t_to_liftoff, 0.5 + 2 * 0.35 - 0.82, 1e-12);
  // t = 0.9: left swinging
  l = s.foot(0, 0.9);
  ASSERT_TRUE(l.swing);
  EXPECT_EQ(l.step, 1);
  EXPECT_NEAR(l.t_in_swing, 0.05, 1e-12);
}

TEST(GaitSchedule, AlternatesAndSwingFraction) {
  const auto s = schedule();
  for (int k = 0; k < 200; ++k) {
    const double t = s.t_start + k * s.period() + 0.1;
    const int sw = (1 + k) % 2;
    EXPECT_TRUE(s.foot(sw, t).swing) << k;
    EXPECT_FALSE(s.foot(1 - sw, t).swing) << k;
    EXPECT_EQ(s.stepIndex(t), k);
  }
  // sampled swing fraction of each foot over 100 periods = T_swing / (2 T)
  int n_sw[2] = {0, 0}, n = 0, both = 0;
  for (double t = s.t_start; t < s.t_start + 100 * s.period() - 1e-9; t += 1e-4, ++n) {
    const bool a = s.foot(0, t).swing, b = s.foot(1, t).swing;
    n_sw[0] += a;
    n_sw[1] += b;
    both += a && b;
  }
  EXPECT_EQ(both, 0);
  for (int i = 0; i < 2; ++i) EXPECT_NEAR(double(n_sw[i]) / n, 0.3 / 0.7, 2e-3);
}

TEST(GaitSchedule, StopsAfterTheLastStep) {
  auto s = schedule();
  s.t_stop = s.t_start + 3 * s.period() - 0.01;  // steps 0, 1, 2
  EXPECT_EQ(s.numSteps(), 3);
  const double t2 = s.stepStart(2);
  EXPECT_TRUE(s.foot(s.swingFoot(2), t2 + 0.1).swing);
  const double after = t2 + s.T_swing + 0.01;
  for (double t = after; t < after + 5; t += 0.05)
    for (int i = 0; i < 2; ++i) {
      EXPECT_FALSE(s.foot(i, t).swing);
      EXPECT_TRUE(std::isinf(s.foot(i, t).t_to_liftoff));
    }
  // the foot that stands in step 2 swung last in step 1: no next lift-off during step 2 either
  EXPECT_TRUE(std::isinf(s.foot(1 - s.swingFoot(2), t2 + 0.1).t_to_liftoff));
  s.t_stop = s.t_start;
  EXPECT_EQ(s.numSteps(), 0);
  EXPECT_FALSE(s.foot(1, s.t_start + 0.1).swing);
}

/// Closed-form LIP on a fixed foot p: c(t) = p + (c0 − p) cosh ωt + ċ0/ω sinh ωt.
void lip(const V2& p, V2 c0, V2 cd0, double w, double t, V2* c, V2* cd) {  // by value: may alias
  *c = p + (c0 - p) * std::cosh(w * t) + cd0 / w * std::sinh(w * t);
  *cd = (c0 - p) * w * std::sinh(w * t) + cd0 * std::cosh(w * t);
}

CapturePointFootstep<double> rule() {
  CapturePointFootstep<double> r;
  r.omega0 = std::sqrt(9.81 / 0.55);
  r.T_step = 0.36;
  r.step_width = 0.2;
  r.max_forward = 10;  // no clamping in the analytic cases
  r.min_lateral = -10;
  r.max_lateral = 10;
  r.min_width = -10;
  r.max_time_to_go = 10;
  return r;
}

TEST(GaitFootstep, PeriodicWalkIsAFixedPoint) {
  // Periodic LIP walk at v = (0.3, 0.1) m/s, step width 0.2 m, no double support: stance left at
  // the origin. Its periodic initial state, from the hyperbolic solution (independent of the DCM
  // algebra): forward c(0) = −L/2·…, found from symmetry of the orbit: x(T) − p = −(x(0) − p) + …
  // Here we build it from the requirement x(T) = x(0) + L, ẋ(T) = ẋ(0) (forward) and
  // y(T) − p_next = −(y(0) − p), ẏ(T) = −ẏ(0) (lateral mirror), solved in closed form.
  const auto r = rule();
  const double w = r.omega0, T = r.T_step, ch = std::cosh(w * T), sh = std::sinh(w * T);
  const V2 v(0.3, 0.1);
  const double L = v.x() * T;
  // forward: x0 = a, ẋ0 = b (foot at 0): a ch + b/w sh = a + L, a w sh + b ch = b
  //   ⇒ b = a w sh / (1 − ch), then a (ch − 1) + a sh²/(1 − ch) = L.
  const double ax = L / ((ch - 1) + sh * sh / (1 - ch));
  const double bx = ax * w * sh / (1 - ch);
  // lateral (with a drift v_y superposed on the mirror orbit): the foot sequence advances by
  // v_y T per step besides the ∓w alternation; linearity lets us add a forward-like component.
  const double Ly = v.y() * T;
  const double ay_d = Ly / ((ch - 1) + sh * sh / (1 - ch)), by_d = ay_d * w * sh / (1 - ch);
  // mirror part: y0 = a, ẏ0 = b, foot left at 0, next foot at −W: a ch + b/w sh = −W − a,
  // a w sh + b ch = −b ⇒ b = −a w sh / (1 + ch), a (ch + 1) − a sh²/(1 + ch) = −W.
  const double W = r.step_width;
  const double ay_m = -W / ((ch + 1) - sh * sh / (1 + ch)), by_m = -ay_m * w * sh / (1 + ch);
  const V2 c0(ax, ay_d + ay_m), cd0(bx, by_d + by_m), p_st(0, 0);
  for (double tr : {T, 0.7 * T, 0.2 * T, 0.0}) {
    V2 c, cd;
    lip(p_st, c0, cd0, w, T - tr, &c, &cd);
    const auto fs = r.place(c, cd, p_st, tr, v, 0.0, -1.0);  // right foot to place
    EXPECT_NEAR(fs.p.x(), L, 1e-12) << tr;
    EXPECT_NEAR(fs.p.y(), -W + Ly, 1e-12) << tr;
    V2 cT, cdT;
    lip(p_st, c0, cd0, w, T, &cT, &cdT);
    EXPECT_NEAR((fs.xi_td - (cT + cdT / w)).norm(), 0, 1e-12);
    EXPECT_FALSE(fs.clamped);
  }
}

TEST(GaitFootstep, CapturesAndIsDeadbeat) {
  auto r = rule();
  r.step_width = 0;
  // v_des = 0, no width: the foot at the capture point; the LIP placed there comes to rest on it
  const V2 c(0.02, -0.01), cd(0.4, 0.2), p_st(-0.05, 0.0);
  const auto fs = r.place(c, cd, p_st, 0.0, V2::Zero(), 0.3, 1.0);
  EXPECT_NEAR((fs.p - (c + cd / r.omega0)).norm(), 0, 1e-15);
  V2 cT, cdT;
  lip(fs.p, c, cd, r.omega0, 5.0, &cT, &cdT);  // 5 s later on the new foot
  EXPECT_LT((cT - fs.p).norm(), 1e-4);
  EXPECT_LT(cdT.norm(), 5e-4);
  // deadbeat: from a perturbed state, one step later the walk is periodic (the next footstep
  // is the previous one + L)
  auto r2 = rule();
  const V2 v(0.3, 0.0);
  V2 p = V2::Zero(), cc(0.05, -0.03), cv(0.6, 0.25);  // arbitrary state, left stance
  double sigma = -1;
  V2 steps[4];
  for (int k = 0; k < 4; ++k) {
    const auto s = r2.place(cc, cv, p, r2.T_step, v, 0.0, sigma);
    lip(p, cc, cv, r2.omega0, r2.T_step, &cc, &cv);
    p = s.p;
    steps[k] = p;
    sigma = -sigma;
  }
  EXPECT_NEAR(steps[2].x() - steps[1].x(), v.x() * r2.T_step, 1e-12);
  EXPECT_NEAR(steps[3].x() - steps[2].x(), v.x() * r2.T_step, 1e-12);
  EXPECT_NEAR(std::abs(steps[3].y() - steps[2].y()), r2.step_width, 1e-12);
}

TEST(GaitFootstep, RotatesWithTheHeadingAndClamps) {
  auto r = rule();
  const V2 c(0.01, 0.02), cd(0.2, -0.1), p_st(0.0, 0.1), v(0.3, 0.05);
  const auto a = r.place(c, cd, p_st, 0.2, v, 0.0, -1.0);
  const double psi = 0.7;
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(psi).toRotationMatrix();
  const auto b = r.place(R * c, R * cd, R * p_st, 0.2, v, psi, -1.0);
  EXPECT_NEAR((b.p - R * a.p).norm(), 0, 1e-12);
  // clamps: a large forward velocity hits the reach box, in the heading frame
  r.max_forward = 0.2;
  r.min_lateral = 0.03;
  r.max_lateral = 0.3;
  r.min_width = 0.1;
  const auto f = r.place(R * c, R * V2(3.0, 0.0), R * p_st, 0.2, V2::Zero(), psi, -1.0);
  EXPECT_TRUE(f.clamped);
  const V2 dh = R.transpose() * (f.p - R * c);
  EXPECT_NEAR(dh.x(), 0.2, 1e-12);
  // the right foot never crosses the left (stance) foot: σ (p − p_st)_y ≥ min_width
  const auto g = r.place(V2(0.01, 0.1), V2(0, 2.0), p_st, 0.2, V2::Zero(), 0.0, -1.0);
  EXPECT_TRUE(g.clamped);
  EXPECT_NEAR(p_st.y() - g.p.y(), 0.1, 1e-12);
}

TEST(GaitQuintic, EndConditionsAndDerivatives) {
  const double T = 0.37;
  const auto q = Quintic<double>::hermite(0.1, -0.4, 2.0, 0.35, 0.2, -1.5, T);
  double x, v, a;
  q.eval(0, &x, &v, &a);
  EXPECT_NEAR(x, 0.1, 1e-14);
  EXPECT_NEAR(v, -0.4, 1e-13);
  EXPECT_NEAR(a, 2.0, 1e-12);
  q.eval(T, &x, &v, &a);
  EXPECT_NEAR(x, 0.35, 1e-13);
  EXPECT_NEAR(v, 0.2, 1e-12);
  EXPECT_NEAR(a, -1.5, 1e-10);
  const double h = 1e-5;
  for (double t = 0.01; t < T - 0.01; t += 0.013) {
    double xp, vp, ap, xm, vm, am;
    q.eval(t, &x, &v, &a);
    q.eval(t + h, &xp, &vp, &ap);
    q.eval(t - h, &xm, &vm, &am);
    EXPECT_NEAR((xp - xm) / (2 * h), v, 1e-8);
    EXPECT_NEAR((vp - vm) / (2 * h), a, 1e-6);
  }
}

TEST(GaitSwing, EndpointsApexAndFiniteDifferences) {
  SwingTrajectory<double> sw;
  sw.T_swing = 0.32;
  sw.apex_height = 0.07;
  sw.ground_height = 0.002;
  sw.touchdown_height = -0.001;
  sw.touchdown_velocity = -0.05;
  sw.horizontal_end = 0.85;
  const V3 p0(0.1, -0.1, 0.0035);
  const V2 pf(0.25, -0.08);
  sw.start(p0);
  auto s0 = sw.eval(0, pf);
  EXPECT_NEAR((s0.p - p0).norm(), 0, 1e-15);
  EXPECT_NEAR(s0.v.norm(), 0, 1e-15);
  EXPECT_NEAR(s0.a.norm(), 0, 1e-12);
  auto sa = sw.eval(0.16, pf);
  EXPECT_NEAR(sa.p.z(), 0.072, 1e-14);
  EXPECT_NEAR(sa.v.z(), 0, 1e-12);
  auto sT = sw.eval(0.32, pf);
  EXPECT_NEAR((sT.p.head<2>() - pf).norm(), 0, 1e-15);
  EXPECT_NEAR(sT.p.z(), 0.001, 1e-14);
  EXPECT_NEAR(sT.v.head<2>().norm(), 0, 1e-15);
  EXPECT_NEAR(sT.v.z(), -0.05, 1e-12);
  EXPECT_NEAR(sT.a.norm(), 0, 1e-9);
  // descent continuation: constant velocity, footstep held
  auto sC = sw.eval(0.42, pf);
  EXPECT_NEAR(sC.p.z(), 0.001 - 0.005, 1e-14);
  EXPECT_NEAR(sC.v.z(), -0.05, 1e-15);
  EXPECT_NEAR((sC.p.head<2>() - pf).norm(), 0, 1e-15);
  // p, v, a consistent (central differences), across the apex, the horizontal end and T
  const double h = 1e-5;
  for (double t = 0.003; t < 0.5; t += 0.0071) {
    const auto s = sw.eval(t, pf), sp = sw.eval(t + h, pf), sm = sw.eval(t - h, pf);
    EXPECT_LT(((sp.p - sm.p) / (2 * h) - s.v).norm(), 1e-7) << t;
    EXPECT_LT(((sp.v - sm.v) / (2 * h) - s.a).norm(), 2e-5) << t;
  }
  // continuity at the segment joints (one-sided limits agree; |v| < 1 m/s over 2 ns)
  for (double tj : {0.16, 0.32 * 0.85, 0.32}) {
    const auto a = sw.eval(tj - 1e-9, pf), b = sw.eval(tj + 1e-9, pf);
    EXPECT_LT((a.p - b.p).norm(), 3e-9) << tj;
    EXPECT_LT((a.v - b.v).norm(), 1e-6) << tj;
    EXPECT_LT((a.a - b.a).norm(), 1e-3) << tj;
  }
}

}  // namespace
