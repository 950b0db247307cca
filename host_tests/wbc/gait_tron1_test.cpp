// The gait layer driving the TRON1 controller (no plant): the contact events land on the
// schedule's times through the force ramps, the swing task follows the trajectory to the
// footstep, the base task carries the integrated heading, and gait update + controller tick
// allocate nothing.
#include <gtest/gtest.h>

#include <keel/wbc/gait/gait.hpp>
#include <memory>

#include "alloc_counter.hpp"
#include "controllers.hpp"

namespace {

namespace tr = keel::tron1;
using keel::wbc::ContactPhase;
constexpr int kNv = tr::kNv, kNq = tr::kNq;
using ConfigVector = Eigen::Matrix<double, kNq, 1>;
using TangentVector = Eigen::Matrix<double, kNv, 1>;
using Ctrl = keel::test::Tron1Controller<>;
using Gait = keel::wbc::gait::Gait<Ctrl>;

struct Rig {
  std::unique_ptr<Ctrl> c = std::make_unique<Ctrl>();
  std::unique_ptr<Gait> g = std::make_unique<Gait>();
  std::unique_ptr<tr::Data<double>> d = std::make_unique<tr::Data<double>>();
  ConfigVector q = ConfigVector::Zero();
  TangentVector v = TangentVector::Zero();
  Rig() {
    q[6] = 1;
    tr::update(*d, q, v);
    q[2] = -0.5 * (d->p_WF[tr::OpFrame::left_contact].z() + d->p_WF[tr::OpFrame::right_contact].z());
    tr::update(*d, q, v);
    keel::wbc::ContactParams<double> cp;
    cp.ramp_time = 0.015;
    cp.f_min = 10;
    c->contacts.setParams(cp);
    c->posture.q_ref.setZero();
    auto& f = g->feet;
    f.foot_frame[0] = tr::OpFrame::left_contact;
    f.foot_frame[1] = tr::OpFrame::right_contact;
    f.base_frame = tr::OpFrame::base;
    g->schedule.t_start = 0.3;
    g->schedule.T_swing = 0.3;
    g->schedule.T_double = 0.04;
    g->start_shift_time = 0.2;
    g->footstep.T_step = g->schedule.period();
    g->start(*c, *d, 0.0);
  }
};

TEST(GaitTron1, ContactEventsFollowTheSchedule) {
  Rig r;
  Ctrl& c = *r.c;
  Gait& g = *r.g;
  const double dt = c.dt, lead = 0.015 + 2 * dt;
  keel::wbc::gait::GaitCommand<double> cmd;
  cmd.yaw_rate = 0.4;
  bool saw_rampdown = false, saw_rampup = false;
  for (int k = 0; k < 700; ++k) {
    const double t = k * dt;
    g.update(c, *r.d, t, cmd);
    const ContactPhase ph = c.contacts.contact[1].phase();  // right foot: first swing [0.3, 0.6)
    if (t < 0.3 - lead - 1e-9) EXPECT_EQ(ph, ContactPhase::kActive) << t;
    if (t > 0.3 - lead + 1e-9 && t < 0.3 - 1e-9 && ph == ContactPhase::kRampDown) saw_rampdown = true;
    if (t >= 0.3 - 1e-9 && t < 0.6 - 1e-9) {
      EXPECT_EQ(ph, ContactPhase::kInactive) << t;   // unloaded by the swing start
      EXPECT_TRUE(c.frames[2].enabled) << t;        // swing task on
      EXPECT_EQ(c.frames[2].frame, tr::OpFrame::right_contact);
    }
    if (t >= 0.6 - 1e-9 && t < 0.6 + 0.015 - 1e-9) {
      EXPECT_FALSE(c.frames[2].enabled);
      if (ph == ContactPhase::kRampUp) saw_rampup = true;
    }
    if (std::abs(t - 0.599) < 1e-9) {  // the last swing tick: at the footstep, just above the ground
      EXPECT_NEAR((c.frames[2].p_ref.head<2>() - g.target(1)).norm(), 0, 1e-4);
      EXPECT_LT(std::abs(c.frames[2].v_ref.z()), 0.01);
    }
    // left foot stands throughout the right swing
    if (t < 0.64 - lead - 1e-9) EXPECT_EQ(c.contacts.contact[0].phase(), ContactPhase::kActive) << t;
    c.contacts.advance(dt);  // what tick() does at its end (no solve here)
  }
  EXPECT_TRUE(saw_rampdown);
  EXPECT_TRUE(saw_rampup);
  // heading: ψ̇ integrated from the lift-off lead of the first step
  const double t_end = 0.699;
  EXPECT_NEAR(g.yawRef(), 0.4 * (t_end - (0.3 - lead)), 2 * dt * 0.4);
  EXPECT_NEAR(c.frames[0].w_ref.z(), 0.4, 1e-15);
  EXPECT_NEAR(c.frames[0].R_ref(1, 0), std::sin(g.yawRef()), 1e-12);
}

TEST(GaitTron1, UpdateAndTickAllocateNothing) {
  KEEL_REQUIRE_ALLOC_COUNTER();
  Rig r;
  keel::wbc::gait::GaitCommand<double> cmd;
  cmd.v = Eigen::Vector2d(0.3, 0.0);
  cmd.yaw_rate = 0.2;
  r.c->tick(r.q, r.v);  // warm-up outside the guard
  int fallback = 0;
  {
    keel::test::AllocationGuard guard;
    for (int k = 0; k < 1500; ++k) {  // through stand, shift, lift-off, swing, touch-down
      r.g->update(*r.c, r.c->data, k * 1e-3, cmd);
      fallback += r.c->tick(r.q, r.v).fallback ? 1 : 0;
    }
    EXPECT_EQ(guard.count(), 0u);
  }
  EXPECT_EQ(fallback, 0);
}

}  // namespace
