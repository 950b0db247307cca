// Contact force ramps against the linear schedule of FORMAT.md §6.4.
#include <gtest/gtest.h>

#include <keel/wbc/contact/contact_set.hpp>

namespace {

using keel::wbc::ContactPhase;
using keel::wbc::ContactPoint;

TEST(ContactRamp, LiftOffThenTouchDownFollowsTheSchedule) {
  // 1 kHz, ramp over 49 ms, F0 = 327.08 N: the bound is F0 (49 − k)/49 on ramp tick k = 0..49,
  // then the contact is inactive (cap +∞, lower 0); touch-down goes 0 → F0 in the same way.
  const double dt = 1e-3, F0 = 327.08;
  ContactPoint<double> c;
  c.params.ramp_time = 0.049;
  c.params.f_ramp = F0;
  c.params.f_min = 10;
  c.setInContact(true);
  EXPECT_TRUE(std::isinf(c.normalUpper()));
  EXPECT_EQ(c.normalLower(), 10.0);
  c.liftOff();
  for (int k = 0; k <= 49; ++k) {
    ASSERT_TRUE(c.inContact()) << k;
    EXPECT_EQ(c.phase(), ContactPhase::kRampDown);
    EXPECT_NEAR(c.normalUpper(), F0 * (49 - k) / 49.0, 1e-9) << k;
    EXPECT_LE(c.normalLower(), c.normalUpper());
    EXPECT_NEAR(c.normalLower(), std::min(10.0, F0 * (49 - k) / 49.0), 1e-9) << k;
    c.advance(dt);
  }
  EXPECT_FALSE(c.inContact());
  EXPECT_TRUE(std::isinf(c.normalUpper()));
  EXPECT_EQ(c.normalLower(), 0.0);
  c.advance(dt);
  EXPECT_FALSE(c.inContact());
  c.touchDown();
  for (int k = 0; k < 49; ++k) {
    ASSERT_EQ(c.phase(), ContactPhase::kRampUp) << k;
    EXPECT_NEAR(c.normalUpper(), F0 * k / 49.0, 1e-9) << k;
    EXPECT_LE(c.normalLower(), c.normalUpper());
    c.advance(dt);
  }
  EXPECT_EQ(c.phase(), ContactPhase::kActive);
  EXPECT_TRUE(std::isinf(c.normalUpper()));
}

TEST(ContactRamp, ReversalKeepsTheBoundContinuous) {
  const double dt = 1e-3;
  ContactPoint<double> c;
  c.params.ramp_time = 0.05;
  c.params.f_ramp = 100;
  c.setInContact(true);
  c.liftOff();
  for (int k = 0; k < 20; ++k) c.advance(dt);
  const double before = c.normalUpper();
  EXPECT_NEAR(before, 100 * (1 - 20 * dt / 0.05), 1e-9);
  c.touchDown();  // reverses: same bound, now increasing
  EXPECT_EQ(c.normalUpper(), before);
  c.advance(dt);
  EXPECT_NEAR(c.normalUpper(), before + 100 * dt / 0.05, 1e-9);
  c.liftOff();
  c.advance(dt);
  EXPECT_NEAR(c.normalUpper(), before, 1e-9);
}

TEST(ContactRamp, FiniteCapRampsToCapAndGroupRules) {
  keel::wbc::ContactSet<double, 4, 2> cs;
  for (int c = 0; c < 4; ++c) {
    cs.group_of[c] = c / 2;
    cs.contact[c].params.f_max = 50;
    cs.contact[c].params.f_ramp = 300;  // F0 = min(f_ramp, f_max) = 50
    cs.contact[c].params.ramp_time = 0.01;
  }
  cs.setGroupInContact(0, true);
  EXPECT_TRUE(cs.groupInContact(0));
  EXPECT_FALSE(cs.groupInContact(1));
  EXPECT_EQ(cs.numInContact(), 2);
  cs.touchDownGroup(1);
  EXPECT_EQ(cs.normalUpper(2), 0.0);
  for (int k = 0; k < 5; ++k) cs.advance(1e-3);
  EXPECT_NEAR(cs.normalUpper(2), 25.0, 1e-9);
  for (int k = 0; k < 5; ++k) cs.advance(1e-3);
  EXPECT_EQ(cs.contact[2].phase(), ContactPhase::kActive);
  EXPECT_EQ(cs.normalUpper(2), 50.0);
  // A point of an in-contact group that is itself off gets [0, 0].
  cs.contact[3].setInContact(false);
  EXPECT_TRUE(cs.groupInContact(1));
  EXPECT_EQ(cs.normalUpper(3), 0.0);
  EXPECT_EQ(cs.normalLower(3), 0.0);
}

}  // namespace

namespace {

TEST(ContactRamp, LiftOffFromCurrentLoad) {
  // f_start given: the cap starts at the current load and reaches 0 after ramp_time, linearly.
  ContactPoint<double> c;
  c.params.ramp_time = 0.02;
  c.params.f_ramp = 500;
  c.setInContact(true);
  c.liftOff(80.0);
  for (int k = 0; k <= 20; ++k) {
    EXPECT_NEAR(c.normalUpper(), 80.0 * (20 - k) / 20.0, 1e-9) << k;
    c.advance(1e-3);
  }
  EXPECT_FALSE(c.inContact());
  // a touch-down after it uses F0 again
  c.touchDown();
  c.advance(1e-3);
  EXPECT_NEAR(c.normalUpper(), 500.0 / 20.0, 1e-9);
}

}  // namespace
