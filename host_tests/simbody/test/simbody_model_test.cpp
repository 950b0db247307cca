// Tests of the Simbody reference itself (no generated code involved): the URDF build, the
// Keel <-> Simbody conversions (round trips and physical checks), and the reference quantities
// against independent Simbody operators (forward dynamics by articulated bodies, momentum,
// station kinematics) and against Newton's laws for the whole system.
#include <gtest/gtest.h>

#include <random>

#include "keel_simbody/random_state.hpp"
#include "keel_simbody/simbody_reference.hpp"

namespace keel::simbody {
namespace {

struct RobotCase {
  const char* urdf;
  int nj;
  double mass;  // sum of the URDF <mass> values (models/README.md)
};

const RobotCase kG1{KEEL_MODELS_DIR "/g1_29dof.urdf", 29, 33.341142};
const RobotCase kTron1{KEEL_MODELS_DIR "/pointfoot_PF_TRON1A.urdf", 6, 18.593002};

std::vector<FrameDef> everyLinkFrame(const UrdfSimbodyModel& m, std::mt19937_64& rng) {
  // A frame on every link with a random offset and rotation, to exercise stations off the origin.
  std::uniform_real_distribution<double> U(-0.2, 0.2);
  std::vector<FrameDef> frames;
  for (const LinkBody& l : m.links()) {
    FrameDef f;
    f.name = l.name;
    f.link = l.name;
    f.p_LF_L = Eigen::Vector3d(U(rng), U(rng), U(rng));
    f.R_LF = Eigen::AngleAxisd(5 * U(rng), Eigen::Vector3d(U(rng), U(rng), U(rng)).normalized())
                 .toRotationMatrix();
    frames.push_back(f);
  }
  return frames;
}

std::vector<std::string> jointNames(const UrdfSimbodyModel& m) {
  std::vector<std::string> n;
  for (const auto& j : m.joints()) n.push_back(j.name);
  return n;
}

class SimbodyModel : public ::testing::TestWithParam<RobotCase> {};

TEST_P(SimbodyModel, SizesMassAndJointOrder) {
  UrdfSimbodyModel m(GetParam().urdf, ModelOptions{});
  m.finalize();
  EXPECT_EQ(m.nj(), GetParam().nj);
  EXPECT_EQ(m.nq(), 7 + GetParam().nj);
  EXPECT_EQ(m.nv(), 6 + GetParam().nj);
  EXPECT_NEAR(m.totalMass(), GetParam().mass, 5e-7);  // README prints 6 decimals
  const SimTK::State& s = m.defaultState();
  EXPECT_NEAR(m.matter().calcSystemMass(s), m.totalMass(), 1e-12);
  // An explicit order is honoured: reverse it and check the u index map follows.
  std::vector<std::string> rev = jointNames(m);
  std::reverse(rev.begin(), rev.end());
  ModelOptions o;
  o.joint_order = rev;
  UrdfSimbodyModel r(GetParam().urdf, o);
  r.finalize();
  for (int j = 0; j < m.nj(); ++j) {
    EXPECT_EQ(r.joints()[j].name, m.joints()[m.nj() - 1 - j].name);
    EXPECT_EQ(r.simbodyUIndexOfJoint(j), m.simbodyUIndexOfJoint(m.nj() - 1 - j));
  }
}

TEST(SimbodyModelG1, ZeroPoseMatchesModelsReadme) {
  // models/README.md §1.2, §1.5: ankle_roll frames at (0, ±0.11851, −0.75686) and the left
  // rubber hand at (0.24127, 0.15165, 0.09523) in pelvis at q = 0; CoM (0.02033, 0.00008, −0.08867).
  UrdfSimbodyModel m(kG1.urdf, ModelOptions{});
  m.finalize();
  const SimTK::State& s = m.defaultState();
  auto p = [&](const char* name) {
    return toEigen(m.matter().getMobilizedBody(m.link(name).mobod).getBodyOriginLocation(s));
  };
  EXPECT_LT((p("left_ankle_roll_link") - Eigen::Vector3d(0, 0.11851, -0.75686)).norm(), 2e-5);
  EXPECT_LT((p("right_ankle_roll_link") - Eigen::Vector3d(0, -0.11851, -0.75686)).norm(), 2e-5);
  EXPECT_LT((p("left_rubber_hand") - Eigen::Vector3d(0.24127, 0.15165, 0.09523)).norm(), 2e-5);
  const Eigen::Vector3d com = toEigen(m.matter().calcSystemMassCenterLocationInGround(s));
  EXPECT_LT((com - Eigen::Vector3d(0.02033, 0.00008, -0.08867)).norm(), 2e-5);
}

TEST_P(SimbodyModel, StateRoundTripAndPhysicalVelocity) {
  UrdfSimbodyModel m(GetParam().urdf, ModelOptions{});
  m.finalize();
  VecX lo, hi;
  jointLimits(m, &lo, &hi);
  std::mt19937_64 rng(7);
  SimTK::State s = m.defaultState();
  const auto frames = everyLinkFrame(m, rng);
  for (int n = 0; n < 200; ++n) {
    const RandomState x = randomState(rng, true, lo, hi);
    setKeelState(m, s, x.q, x.v);
    VecX q, v;
    getKeelState(m, s, &q, &v);
    ASSERT_EQ((q - x.q).cwiseAbs().maxCoeff(), 0.0) << "q -> Simbody -> q is exact";
    ASSERT_LT((v - x.v).cwiseAbs().maxCoeff(), 1e-14) << "v -> u -> v";
    // Simbody's base rotation equals the Keel quaternion's (x, y, z, w) rotation.
    const Eigen::Quaterniond quat(x.q[6], x.q[3], x.q[4], x.q[5]);
    const Eigen::Matrix3d R = quat.toRotationMatrix();
    ASSERT_LT((baseRotation(m, s) - R).cwiseAbs().maxCoeff(), 1e-15);
    ASSERT_LT((toEigen(m.base().getBodyOriginLocation(s)) - x.q.head<3>()).norm(), 1e-15);
    // Physical: base-origin velocity in W is R_WB v_B, angular velocity in W is R_WB ω_B.
    ASSERT_LT((toEigen(m.base().getBodyOriginVelocity(s)) - R * x.v.head<3>()).norm(), 1e-14);
    ASSERT_LT((toEigen(m.base().getBodyAngularVelocity(s)) - R * x.v.segment<3>(3)).norm(), 1e-14);
  }
  // Physical: along the path p(t) = p0 + t R0 v_B, R(t) = R0 exp(t [ω_B]), q_j(t) = q_j + t q̇_j
  // (whose velocity at t = 0 is Keel's v), every station's Simbody velocity equals the central
  // difference of its Simbody position.
  for (int n = 0; n < 20; ++n) {
    const RandomState x = randomState(rng, true, lo, hi);
    auto stationPositions = [&](double t) {
      VecX q = x.q;
      const Eigen::Quaterniond q0(x.q[6], x.q[3], x.q[4], x.q[5]);
      const Eigen::Vector3d w = x.v.segment<3>(3);
      const Eigen::Quaterniond dq(Eigen::AngleAxisd(t * w.norm(), w.normalized()));
      const Eigen::Quaterniond qt = q0 * dq;
      q.head<3>() += t * (q0.toRotationMatrix() * x.v.head<3>());
      q.segment<4>(3) = qt.coeffs();
      q.tail(m.nj()) += t * x.v.tail(m.nj());
      SimTK::State st = m.defaultState();
      setKeelState(m, st, q, VecX::Zero(m.nv()));
      std::vector<Eigen::Vector3d> p;
      for (const FrameDef& f : frames) {
        const auto& b = m.matter().getMobilizedBody(m.link(f.link).mobod);
        p.push_back(toEigen(b.findStationLocationInGround(st, toSimTK(f.p_LF_L))));
      }
      return p;
    };
    const double h = 1e-6;
    const auto pp = stationPositions(h), pm = stationPositions(-h);
    setKeelState(m, s, x.q, x.v);
    for (size_t f = 0; f < frames.size(); ++f) {
      const auto& b = m.matter().getMobilizedBody(m.link(frames[f].link).mobod);
      const Eigen::Vector3d vs = toEigen(b.findStationVelocityInGround(s, toSimTK(frames[f].p_LF_L)));
      EXPECT_LT((vs - (pp[f] - pm[f]) / (2 * h)).norm(), 1e-7 * std::max(1.0, vs.norm()))
          << frames[f].name;
    }
  }
}

TEST_P(SimbodyModel, ReferenceAgainstIndependentSimbodyOperatorsAndNewton) {
  UrdfSimbodyModel m(GetParam().urdf, ModelOptions{});
  m.finalize();
  VecX lo, hi;
  jointLimits(m, &lo, &hi);
  std::mt19937_64 rng(11);
  const auto frames = everyLinkFrame(m, rng);
  SimbodyReference ref(m, frames, VecX());
  const SimTK::SimbodyMatterSubsystem& matter = m.matter();
  const double mtot = m.totalMass();
  Reference r;
  double e_fd = 0, e_frame = 0, e_mom = 0, e_com = 0, e_vel = 0, e_rnea = 0, e_sym = 0, e_g = 0;
  for (int n = 0; n < 100; ++n) {
    const RandomState x = randomState(rng, true, lo, hi);
    ref.compute(x.q, x.v, &r);
    SimTK::State s = ref.state();
    m.system().realize(s, SimTK::Stage::Dynamics);  // the model has no force elements
    // Forward dynamics by Simbody's articulated-body operator: gravity + random joint torques.
    VecX tau = VecX::Zero(m.nv());
    for (int j = 0; j < m.nj(); ++j) tau[6 + j] = 20.0 * std::uniform_real_distribution<>(-1, 1)(rng);
    const MatX T = keelToSimbodyVelocityMap(m, s);
    const VecX tauS = T * tau;  // T orthogonal: τ_S = T τ (joint rows only)
    SimTK::Vector udot;
    SimTK::Vector_<SimTK::SpatialVec> A_GB;
    matter.calcAccelerationIgnoringConstraints(s, toSimTK(tauS), ref.gravityBodyForces(s), udot, A_GB);
    const VecX a = simbodyToKeelAcceleration(m, s, udot);
    // 1. Equations of motion: M a + h = τ.
    e_fd = std::max(e_fd, relErr(r.M * a + r.h, tau));
    // 2. Frame accelerations: J a + J̇v = classical acceleration of the frame origin.
    for (size_t f = 0; f < frames.size(); ++f) {
      const auto mobod = m.link(frames[f].link).mobod;
      const auto& b = matter.getMobilizedBody(mobod);
      const SimTK::Vec3 r_W = b.getBodyRotation(s) * toSimTK(frames[f].p_LF_L);
      const SimTK::Vec3 w = b.getBodyAngularVelocity(s);
      const SimTK::Vec3 acc = A_GB[mobod][1] + A_GB[mobod][0] % r_W + w % (w % r_W);
      Vec6 expect;
      expect << toEigen(acc), toEigen(A_GB[mobod][0]);
      e_frame = std::max(e_frame, relErr(r.J[f] * a + r.Jdot_v[f], expect));
      Vec6 vel;
      vel << toEigen(b.findStationVelocityInGround(s, toSimTK(frames[f].p_LF_L))),
          toEigen(b.getBodyAngularVelocity(s));
      e_vel = std::max(e_vel, relErr(r.J[f] * x.v, vel));
    }
    // 3. Newton–Euler for the whole system: the only external force is gravity, so
    //    ḣ_G = A a + Ȧv = [m g; 0] and p̈_com = J_com a + J̇_com v = g.
    Vec6 hdot;
    hdot << 0, 0, -9.81 * mtot, 0, 0, 0;
    e_mom = std::max(e_mom, relErr(r.Ag * a + r.Ag_dot_v, hdot));
    e_com = std::max(e_com, relErr(r.Jcom * a + r.Jcom_dot_v, Eigen::Vector3d(0, 0, -9.81)));
    // 4. Momentum and CoM velocity against Simbody's own.
    e_mom = std::max(e_mom, relErr(r.Ag * x.v, r.hg_simbody));
    e_vel = std::max(e_vel, relErr(r.Jcom * x.v, toEigen(matter.calcSystemMassCenterVelocityInGround(s))));
    // 5. Inverse dynamics at a random a, symmetry, and g = h(v = 0).
    e_rnea = std::max(e_rnea, relErr(ref.rnea(x.q, x.v, x.a), r.M * x.a + r.h));
    e_sym = std::max(e_sym, relErr(r.M, MatX(r.M.transpose())));
    e_g = std::max(e_g, relErr(ref.rnea(x.q, VecX::Zero(m.nv()), VecX::Zero(m.nv())), r.g));
  }
  EXPECT_LT(e_fd, 1e-11);
  EXPECT_LT(e_frame, 1e-11);
  EXPECT_LT(e_vel, 1e-12);
  EXPECT_LT(e_mom, 1e-11);
  EXPECT_LT(e_com, 1e-11);
  EXPECT_LT(e_rnea, 1e-12);
  EXPECT_LT(e_sym, 1e-14);
  EXPECT_LT(e_g, 1e-12);
  std::printf("fd %.2e frame %.2e vel %.2e mom %.2e com %.2e rnea %.2e sym %.2e g %.2e\n", e_fd,
              e_frame, e_vel, e_mom, e_com, e_rnea, e_sym, e_g);
}

TEST_P(SimbodyModel, ArmatureLandsOnTheJointDiagonalOnly) {
  UrdfSimbodyModel m(GetParam().urdf, ModelOptions{});
  m.finalize();
  VecX arm(m.nj());
  for (int j = 0; j < m.nj(); ++j) arm[j] = 0.01 * (j + 1);
  SimbodyReference r0(m, {}, VecX()), r1(m, {}, arm);
  VecX lo, hi;
  jointLimits(m, &lo, &hi);
  std::mt19937_64 rng(3);
  const RandomState x = randomState(rng, true, lo, hi);
  Reference a, b;
  r0.compute(x.q, x.v, &a);
  r1.compute(x.q, x.v, &b);
  MatX D = MatX::Zero(m.nv(), m.nv());
  D.diagonal().tail(m.nj()) = arm;
  EXPECT_LT((b.M - a.M - D).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ((b.h - a.h).cwiseAbs().maxCoeff(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Robots, SimbodyModel, ::testing::Values(kG1, kTron1),
                         [](const auto& info) { return info.index == 0 ? "g1" : "tron1"; });

}  // namespace
}  // namespace keel::simbody
