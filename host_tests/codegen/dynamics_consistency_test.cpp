// Self-consistency of the generated dynamics on >= 1000 random states per robot, against
// independent algorithms and finite differences:
//   CRBA + RNEA(a = 0) vs RNEA(a)           (two independent recursions)
//   J, Jcom, J̇v, J̇com v, Ȧv vs central differences of FK / J v / A v along q(t) = q (+) v t
//   (constant body-frame v along the exponential curve, so a = 0 on it)
//   g vs the derivative of the potential energy m g z_com; M's analytic structure.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include "arm_dynamics.hpp"
#include "arm_floating_dynamics.hpp"
#include "g1_dynamics.hpp"
#include "robot_traits.hpp"
#include "tron1_dynamics.hpp"

namespace {

KEEL_ROBOT_TRAITS(G1, g1);
KEEL_ROBOT_TRAITS(Tron1, tron1);
KEEL_ROBOT_TRAITS(Arm, arm);                  // fixed base, prismatic, general axes, branches
KEEL_ROBOT_TRAITS(ArmFloating, arm_floating);  // same URDF, no spec

using keel::test::RandomStates;

constexpr int kStates = 1000;
constexpr double kH = 1e-6;      // central-difference step [s] along q(t)
constexpr double kFdTol = 1e-6;  // FD truncation ~ h^2 |x'''| ~ 1e-10, round-off ~ eps/h ~ 1e-10
constexpr double kExactTol = 1e-10;

template <typename A, typename B>
double relErr(const A& a, const B& b) {
  return (a - b).norm() / (1.0 + b.norm());
}

template <typename R>
class Dynamics : public ::testing::Test {
 protected:
  using D = typename R::template Data<double>;
  // Data is large (M, J per frame): keep it off the stack.
  std::unique_ptr<D> d = std::make_unique<D>();
  std::unique_ptr<D> d2 = std::make_unique<D>();
  RandomStates<R> rs{12345};
};

using Robots = ::testing::Types<G1, Tron1, Arm, ArmFloating>;
TYPED_TEST_SUITE(Dynamics, Robots);

TYPED_TEST(Dynamics, RneaEqualsCrbaTimesAPlusNle) {
  using R = TypeParam;
  auto& d = *this->d;
  double worst = 0;
  for (int s = 0; s < kStates; ++s) {
    const typename R::Q q = this->rs.q();
    const typename R::V v = this->rs.v(2.0), a = this->rs.v(5.0);
    typename R::V tau;
    R::rnea(d, q, v, a, tau);
    R::crba(d, q);
    R::nonLinearEffects(d, q, v);
    const typename R::V tau2 = d.M * a + d.nle;
    worst = std::max(worst, relErr(tau2, tau));
  }
  EXPECT_LT(worst, kExactTol) << R::kName;
}

TYPED_TEST(Dynamics, NleAtRestIsGravity) {
  using R = TypeParam;
  auto& d = *this->d;
  double worst = 0;
  for (int s = 0; s < kStates; ++s) {
    const typename R::Q q = this->rs.q();
    R::nonLinearEffects(d, q, R::V::Zero().eval());
    R::gravity(d, q);
    worst = std::max(worst, relErr(d.g, d.nle));
  }
  EXPECT_LT(worst, kExactTol);
}

TYPED_TEST(Dynamics, GravityIsTheGradientOfPotentialEnergy) {
  // g(q) . v = d/dt (m g z_com) along q(t): central difference of the CoM height.
  using R = TypeParam;
  auto& d = *this->d;
  double worst = 0;
  for (int s = 0; s < kStates; ++s) {
    const typename R::Q q = this->rs.q();
    const typename R::V v = this->rs.v(1.0);
    R::gravity(d, q);
    const double gv = d.g.dot(v);
    R::centerOfMass(d, keel::test::integrate<R>(q, v, kH));
    const double zp = d.com.z();
    R::centerOfMass(d, keel::test::integrate<R>(q, v, -kH));
    const double zm = d.com.z();
    const double fd = R::kTotalMass * 9.81 * (zp - zm) / (2 * kH);
    worst = std::max(worst, std::abs(fd - gv) / (1.0 + std::abs(gv)));
  }
  EXPECT_LT(worst, kFdTol);
}

TYPED_TEST(Dynamics, MassMatrixIsSymmetricPositiveDefiniteWithCompositeBaseBlock) {
  using R = TypeParam;
  auto& d = *this->d;
  for (int s = 0; s < kStates; ++s) {
    const typename R::Q q = this->rs.q();
    R::crba(d, q);
    ASSERT_EQ((d.M - d.M.transpose()).norm(), 0.0);
    Eigen::LLT<Eigen::Matrix<double, R::kNv, R::kNv>> llt(d.M);
    ASSERT_EQ(llt.info(), Eigen::Success);
    if constexpr (R::kFloating) {
      // Linear block: total mass; coupling: -m [c_B]x with c_B the CoM in base coordinates.
      EXPECT_LT((d.M.template topLeftCorner<3, 3>() - R::kTotalMass * Eigen::Matrix3d::Identity()).norm(), 1e-12);
      R::centerOfMass(*this->d2, q);
      const Eigen::Matrix3d R_WB = Eigen::Quaterniond(q[6], q[3], q[4], q[5]).toRotationMatrix();
      const Eigen::Vector3d c_B = R_WB.transpose() * (this->d2->com - q.template head<3>());
      const Eigen::Matrix3d expect = -R::kTotalMass * keel::spatial::hat<double>(c_B);
      EXPECT_LT((d.M.template block<3, 3>(0, 3) - expect).norm(), 1e-10);
    }
  }
}

TYPED_TEST(Dynamics, FrameJacobiansMatchFiniteDifferencesOfKinematics) {
  using R = TypeParam;
  auto& d = *this->d;
  auto& dp = *this->d2;
  double worst = 0;
  for (int s = 0; s < kStates; ++s) {
    const typename R::Q q = this->rs.q();
    const typename R::V v = this->rs.v(1.0);
    R::frameJacobians(d, q);
    R::forwardKinematics(dp, keel::test::integrate<R>(q, v, kH));
    auto plus = dp;  // copy (heap copy avoided: Data is only arrays of fixed matrices)
    R::forwardKinematics(dp, keel::test::integrate<R>(q, v, -kH));
    for (int f = 0; f < R::kNumFrames; ++f) {
      Eigen::Matrix<double, 6, 1> fd;
      fd.template head<3>() = (plus.p_WF[f] - dp.p_WF[f]) / (2 * kH);
      fd.template tail<3>() = keel::test::rotationDifference(plus.R_WF[f], dp.R_WF[f]) / (2 * kH);
      const Eigen::Matrix<double, 6, 1> Jv = d.J[f] * v;
      const double e = relErr(Jv, fd);
      worst = std::max(worst, e);
      ASSERT_LT(e, kFdTol) << R::kName << " frame " << R::frameName(f) << " state " << s;
    }
  }
  this->RecordProperty("worst", std::to_string(worst));
}

TYPED_TEST(Dynamics, FrameDriftsMatchFiniteDifferencesOfJv) {
  using R = TypeParam;
  auto& d = *this->d;
  auto& dp = *this->d2;
  for (int s = 0; s < kStates; ++s) {
    const typename R::Q q = this->rs.q();
    const typename R::V v = this->rs.v(1.0);
    R::frameJacobianDrifts(d, q, v);
    R::frameJacobians(dp, keel::test::integrate<R>(q, v, kH));
    Eigen::Matrix<double, 6, 1> Jv_plus[R::kNumFrames];
    for (int f = 0; f < R::kNumFrames; ++f) Jv_plus[f] = dp.J[f] * v;
    R::frameJacobians(dp, keel::test::integrate<R>(q, v, -kH));
    for (int f = 0; f < R::kNumFrames; ++f) {
      const Eigen::Matrix<double, 6, 1> fd = (Jv_plus[f] - dp.J[f] * v) / (2 * kH);
      ASSERT_LT(relErr(d.Jdot_v[f], fd), kFdTol) << R::kName << " frame " << R::frameName(f) << " state " << s;
    }
  }
}

TYPED_TEST(Dynamics, ComJacobianAndDriftMatchFiniteDifferences) {
  using R = TypeParam;
  auto& d = *this->d;
  auto& dp = *this->d2;
  for (int s = 0; s < kStates; ++s) {
    const typename R::Q q = this->rs.q();
    const typename R::V v = this->rs.v(1.0);
    R::centerOfMass(d, q);
    R::centerOfMassDrift(d, q, v);
    R::centerOfMass(dp, keel::test::integrate<R>(q, v, kH));
    const Eigen::Vector3d cp = dp.com, Jv_p = dp.Jcom * v;
    R::centerOfMass(dp, keel::test::integrate<R>(q, v, -kH));
    ASSERT_LT(relErr(d.Jcom * v, (cp - dp.com) / (2 * kH)), kFdTol) << s;
    ASSERT_LT(relErr(d.Jcom_dot_v, (Jv_p - dp.Jcom * v) / (2 * kH)), kFdTol) << s;
  }
}

TYPED_TEST(Dynamics, CentroidalMomentumMatrixAndDrift) {
  using R = TypeParam;
  auto& d = *this->d;
  auto& dp = *this->d2;
  for (int s = 0; s < kStates; ++s) {
    const typename R::Q q = this->rs.q();
    const typename R::V v = this->rs.v(1.0);
    R::centroidalMomentum(d, q, v);
    // h_g = A v (A from composite inertias, h_g from the sum of body momenta).
    ASSERT_LT(relErr(d.hg, (d.Ag * v).eval()), kExactTol);
    // Linear rows = m Jcom.
    R::centerOfMass(dp, q);
    ASSERT_LT(relErr(d.Ag.template topRows<3>(), (R::kTotalMass * dp.Jcom).eval()), kExactTol);
    // Ȧ v = d/dt (A(q(t)) v) at a = 0.
    R::centroidalMomentum(dp, keel::test::integrate<R>(q, v, kH), v);
    const Eigen::Matrix<double, 6, 1> hp = dp.Ag * v;
    R::centroidalMomentum(dp, keel::test::integrate<R>(q, v, -kH), v);
    ASSERT_LT(relErr(d.Ag_dot_v, ((hp - dp.Ag * v) / (2 * kH)).eval()), kFdTol) << s;
  }
}

TYPED_TEST(Dynamics, CentroidalMapIsTheMatrixOfTheBodyMomenta) {
  using R = TypeParam;
  auto& d = *this->d;
  auto& dp = *this->d2;
  for (int s = 0; s < kStates; ++s) {
    const typename R::Q q = this->rs.q();
    const typename R::V v = this->rs.v(1.0);
    R::centroidalMap(d, q);
    // A v = h_g summed from the body momenta by centroidalMomentum (a different pass), and the
    // CoM agrees with centerOfMass.
    R::centroidalMomentum(dp, q, v);
    ASSERT_LT(relErr((d.Ag * v).eval(), dp.hg), kExactTol) << s;
    R::centerOfMass(dp, q);
    ASSERT_LT(relErr(d.com, dp.com), kExactTol) << s;
  }
}

TYPED_TEST(Dynamics, UpdateAgreesWithTheIndividualFunctions) {
  using R = TypeParam;
  auto& u = *this->d;
  auto& d = *this->d2;
  for (int s = 0; s < 200; ++s) {
    const typename R::Q q = this->rs.q();
    const typename R::V v = this->rs.v(2.0);
    // update() does not write the link placements (no tick reads them): a sentinel must survive.
    for (int l = 0; l < R::kNumLinks; ++l) {
      u.R_WL[l].setConstant(7.0);
      u.p_WL[l].setConstant(7.0);
    }
    R::update(u, q, v);
    for (int l = 0; l < R::kNumLinks; ++l) {
      ASSERT_TRUE((u.R_WL[l].array() == 7.0).all()) << l;
      ASSERT_TRUE((u.p_WL[l].array() == 7.0).all()) << l;
    }
    R::frameJacobians(d, q);
    R::frameJacobianDrifts(d, q, v);
    R::crba(d, q);
    R::nonLinearEffects(d, q, v);
    R::gravity(d, q);
    R::centerOfMass(d, q);
    R::centerOfMassDrift(d, q, v);
    R::centroidalMomentum(d, q, v);
    for (int f = 0; f < R::kNumFrames; ++f) {
      ASSERT_LT(relErr(u.p_WF[f], d.p_WF[f]), 1e-14);
      ASSERT_LT(relErr(u.R_WF[f], d.R_WF[f]), 1e-14);
      ASSERT_LT(relErr(u.J[f], d.J[f]), 1e-14);
      ASSERT_LT(relErr(u.Jdot_v[f], d.Jdot_v[f]), 1e-12);
    }
    ASSERT_LT(relErr(u.M, d.M), 1e-14);
    ASSERT_LT(relErr(u.nle, d.nle), 1e-12);
    ASSERT_LT(relErr(u.g, d.g), 1e-12);
    ASSERT_LT(relErr(u.com, d.com), 1e-14);
    ASSERT_LT(relErr(u.Jcom, d.Jcom), 1e-14);
    ASSERT_LT(relErr(u.Jcom_dot_v, d.Jcom_dot_v), 1e-12);
    ASSERT_LT(relErr(u.Ag, d.Ag), 1e-14);
    ASSERT_LT(relErr(u.Ag_dot_v, d.Ag_dot_v), 1e-12);
    ASSERT_LT(relErr(u.hg, d.hg), 1e-14);
  }
}

// frameJacobiansOf / frameJacobianDriftsOf compute the listed frames with the same passes as the
// all-frame functions (bitwise equal placements, J and Jdot_v) and leave everything else they do
// not list untouched: the other frames' R_WF, p_WF, J, Jdot_v and every link placement R_WL, p_WL.
TYPED_TEST(Dynamics, FrameSubsetFunctionsWriteOnlyTheListedFrames) {
  using R = TypeParam;
  auto& full = *this->d;
  auto& sub = *this->d2;
  for (int s = 0; s < 50; ++s) {
    const typename R::Q q = this->rs.q();
    const typename R::V v = this->rs.v(2.0);
    R::frameJacobians(full, q);
    R::frameJacobianDrifts(full, q, v);
    // every other frame, in reverse order, plus an out-of-range id that must be ignored
    typename R::FrameId ids[R::kNumFrames + 1];
    int n = 0;
    for (int f = R::kNumFrames - 1; f >= 0; f -= 2) ids[n++] = static_cast<typename R::FrameId>(f);
    ids[n++] = static_cast<typename R::FrameId>(R::kNumFrames);
    for (int f = 0; f < R::kNumFrames; ++f) {
      sub.R_WF[f].setConstant(7.0);
      sub.p_WF[f].setConstant(7.0);
      if ((R::kNumFrames - 1 - f) % 2 == 0) continue;  // listed: keep the structural zeros of Data()
      sub.J[f].setConstant(7.0);
      sub.Jdot_v[f].setConstant(7.0);
    }
    for (int l = 0; l < R::kNumLinks; ++l) {
      sub.R_WL[l].setConstant(7.0);
      sub.p_WL[l].setConstant(7.0);
    }
    R::frameJacobiansOf(sub, q, ids, n);
    for (int f = 0; f < R::kNumFrames; ++f) {
      const bool listed = (R::kNumFrames - 1 - f) % 2 == 0;
      if (listed) {
        ASSERT_TRUE(sub.R_WF[f] == full.R_WF[f]) << f;
        ASSERT_TRUE(sub.p_WF[f] == full.p_WF[f]) << f;
        sub.R_WF[f].setConstant(7.0);  // so that the drift call must write them again
        sub.p_WF[f].setConstant(7.0);
      }
    }
    R::frameJacobianDriftsOf(sub, q, v, ids, n);
    for (int f = 0; f < R::kNumFrames; ++f) {
      const bool listed = (R::kNumFrames - 1 - f) % 2 == 0;
      if (listed) {
        ASSERT_TRUE(sub.R_WF[f] == full.R_WF[f]) << f;
        ASSERT_TRUE(sub.p_WF[f] == full.p_WF[f]) << f;
        ASSERT_TRUE(sub.J[f] == full.J[f]) << f;
        ASSERT_TRUE(sub.Jdot_v[f] == full.Jdot_v[f]) << f;
      } else {
        ASSERT_TRUE((sub.R_WF[f].array() == 7.0).all()) << f;
        ASSERT_TRUE((sub.p_WF[f].array() == 7.0).all()) << f;
        ASSERT_TRUE((sub.J[f].array() == 7.0).all()) << f;
        ASSERT_TRUE((sub.Jdot_v[f].array() == 7.0).all()) << f;
      }
    }
    for (int l = 0; l < R::kNumLinks; ++l) {
      ASSERT_TRUE((sub.R_WL[l].array() == 7.0).all()) << l;
      ASSERT_TRUE((sub.p_WL[l].array() == 7.0).all()) << l;
    }
  }
}

TYPED_TEST(Dynamics, FloatInstantiationAgreesWithDouble) {
  using R = TypeParam;
  auto df = std::make_unique<typename R::template Data<float>>();
  auto& d = *this->d;
  for (int s = 0; s < 100; ++s) {
    const typename R::Q q = this->rs.q();
    const typename R::V v = this->rs.v(1.0);
    R::update(d, q, v);
    R::update(*df, q.template cast<float>().eval(), v.template cast<float>().eval());
    EXPECT_LT(relErr(df->M.template cast<double>(), d.M), 1e-5);
    EXPECT_LT(relErr(df->nle.template cast<double>(), d.nle), 1e-5);
    EXPECT_LT(relErr(df->J[0].template cast<double>(), d.J[0]), 1e-5);
  }
}

TEST(Dynamics, TotalMassesMatchTheModelNotes) {
  // ../shared/models/README.md: sums of every <mass> in the URDFs, quoted to 6 decimals.
  EXPECT_NEAR(G1::kTotalMass, 33.341142, 5e-7);
  EXPECT_NEAR(Tron1::kTotalMass, 18.593002, 5e-7);
  EXPECT_EQ(G1::kNv, 35);
  EXPECT_EQ(Tron1::kNv, 12);
}

TEST(Dynamics, G1SolePointsAtZeroConfiguration) {
  // models README 1.2: at q = 0 the ankle_roll frames are at (0, ±0.11851, -0.75686) in pelvis,
  // unrotated, so the left heel +y sole point is at (-0.05, 0.11851 + 0.025, -0.79186).
  auto d = std::make_unique<G1::Data<double>>();
  G1::Q q = G1::Q::Zero();
  q[6] = 1;
  keel::g1::forwardKinematics(*d, q);
  const Eigen::Vector3d p = d->p_WF[keel::g1::OpFrame::left_contact_0];
  EXPECT_NEAR(p.x(), -0.05, 1e-4);
  EXPECT_NEAR(p.y(), 0.11851 + 0.025, 1e-4);
  EXPECT_NEAR(p.z(), -0.79186, 1e-4);
}

}  // namespace

namespace {
TEST(Dynamics, DefaultsWithoutSpecFollowTheUrdf) {
  // No spec: floating base at the root, URDF file order of the moving joints, a frame per link.
  EXPECT_TRUE(keel::arm_floating::kFloatingBase);
  EXPECT_FALSE(keel::arm::kFloatingBase);
  const char* order[] = {"shoulder", "slide", "wrist", "elbow", "pivot", "tilt"};
  for (int j = 0; j < keel::arm_floating::kNj; ++j) EXPECT_STREQ(keel::arm_floating::kJointNames[j], order[j]);
  EXPECT_EQ(int(keel::arm_floating::OpFrame::kCount), keel::arm_floating::kNumLinks);
  // The spec's order and armature.
  EXPECT_STREQ(keel::arm::kJointNames[0], "elbow");
  EXPECT_EQ(keel::arm::kArmature[2], 0.3);
  EXPECT_NEAR(keel::arm::kTotalMass, 2.0 + 1.2 + 0.8 + 0.4 + 0.1 + 0.6 + 0.2, 1e-12);
}
}  // namespace
