// Armature (reflected rotor inertia) lands exactly on M's joint diagonal and nowhere else:
// the spec's values vs the same robot generated with every armature set to 0.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "arm_dynamics.hpp"
#include "arm_noarm_dynamics.hpp"
#include "g1_dynamics.hpp"
#include "g1_noarm_dynamics.hpp"
#include "robot_traits.hpp"
#include "tron1_dynamics.hpp"
#include "tron1_noarm_dynamics.hpp"

namespace {

KEEL_ROBOT_TRAITS(G1, g1);
KEEL_ROBOT_TRAITS(G1NoArm, g1_noarm);
KEEL_ROBOT_TRAITS(Tron1, tron1);
KEEL_ROBOT_TRAITS(Tron1NoArm, tron1_noarm);
KEEL_ROBOT_TRAITS(Arm, arm);
KEEL_ROBOT_TRAITS(ArmNoArm, arm_noarm);

template <typename R, typename R0>
void checkArmature() {
  static_assert(R::kNv == R0::kNv);
  auto d = std::make_unique<typename R::template Data<double>>();
  auto d0 = std::make_unique<typename R0::template Data<double>>();
  keel::test::RandomStates<R> rs(7);
  const int j0 = R::kNv - R::kNj;
  double any = 0;
  for (int j = 0; j < R::kNj; ++j) any += R::armature()[j];
  ASSERT_GT(any, 0) << "the spec must carry armature for this test to mean anything";
  for (int s = 0; s < 200; ++s) {
    const typename R::Q q = rs.q();
    const typename R::V v = rs.v(2.0), a = rs.v(5.0);
    R::crba(*d, q);
    R0::crba(*d0, q);
    for (int r = 0; r < R::kNv; ++r)
      for (int c = 0; c < R::kNv; ++c) {
        if (r == c && r >= j0) {
          // (x + arm) - x == arm up to the rounding of the one addition.
          const double arm = R::armature()[r - j0];
          EXPECT_NEAR(d->M(r, c) - d0->M(r, c), arm, 4 * std::numeric_limits<double>::epsilon() * d->M(r, c));
        } else {
          ASSERT_EQ(d->M(r, c), d0->M(r, c)) << "(" << r << ", " << c << ")";
        }
      }
    typename R::V tau, tau0;
    R::rnea(*d, q, v, a, tau);
    R0::rnea(*d0, q, v, a, tau0);
    for (int k = 0; k < R::kNv; ++k) {
      const double arm = k >= j0 ? R::armature()[k - j0] : 0.0;
      EXPECT_NEAR(tau[k] - tau0[k], arm * a[k], 1e-12 * (1 + std::abs(tau[k])));
    }
    // nle and g do not depend on the armature at all.
    R::nonLinearEffects(*d, q, v);
    R0::nonLinearEffects(*d0, q, v);
    ASSERT_EQ(d->nle, d0->nle);
  }
  for (int j = 0; j < R::kNj; ++j) EXPECT_EQ(R0::armature()[j], 0.0);
}

TEST(Armature, G1) { checkArmature<G1, G1NoArm>(); }
TEST(Armature, Tron1) { checkArmature<Tron1, Tron1NoArm>(); }
TEST(Armature, TestArm) { checkArmature<Arm, ArmNoArm>(); }

TEST(Armature, G1ValuesFromTheSpec) {
  // models/g1/g1.spec: 7520-22 hip pitch, 2 x 5020 ankles, 4010 wrist yaw.
  EXPECT_EQ(keel::g1::kArmature[0], 0.025101925);
  EXPECT_EQ(keel::g1::kArmature[4], 2 * 0.003609725);
  EXPECT_EQ(keel::g1::kArmature[28], 0.00425);
  for (int j = 0; j < keel::tron1::kNj; ++j) EXPECT_EQ(keel::tron1::kArmature[j], 0.01);
}

}  // namespace
