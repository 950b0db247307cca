// The builder on a synthetic URDF (data/synthetic_tree.urdf) exercising what the two robots do not: an oblique revolute
// axis, a prismatic joint on a negative axis, a continuous joint, non-zero <inertial> rpy with
// off-diagonal inertia, joint origins with rpy, a massless link inside a chain of fixed joints.
// Expected values are computed here with Eigen straight from the URDF numbers (URDF rpy =
// Rz(y) Ry(p) Rx(r), X_PC(q) = X_origin · Rot(axis, q) or · Trans(axis q)), independently of
// urdfdom's quaternions and of the builder.
#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <random>

#include "keel_simbody/random_state.hpp"
#include "keel_simbody/simbody_reference.hpp"

namespace keel::simbody {
namespace {

// data/synthetic_tree.urdf (also generated and parity-tested end to end, see CMakeLists.txt).
const std::string kUrdfPath = std::string(KEEL_SOURCE_DIR) + "/host_tests/simbody/data/synthetic_tree.urdf";

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;
struct X {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  X operator*(const X& o) const { return X{R * o.R, p + R * o.p}; }
};
Mat3 rpy(double r, double p, double y) {
  return (Eigen::AngleAxisd(y, Vec3::UnitZ()) * Eigen::AngleAxisd(p, Vec3::UnitY()) *
          Eigen::AngleAxisd(r, Vec3::UnitX())).toRotationMatrix();
}
X origin(Vec3 xyz, Vec3 r) { return X{rpy(r[0], r[1], r[2]), xyz}; }
X rot(Vec3 axis, double q) { return X{Eigen::AngleAxisd(q, axis.normalized()).toRotationMatrix(), Vec3::Zero()}; }
X trans(Vec3 axis, double q) { return X{Mat3::Identity(), q * axis.normalized()}; }
Mat3 sym(double xx, double xy, double xz, double yy, double yz, double zz) {
  Mat3 I;
  I << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return I;
}
struct Inertial {
  double m;
  Vec3 c;
  Mat3 R;
  Mat3 I;
};

std::string writeUrdf() { return kUrdfPath; }

TEST(SyntheticUrdf, PlacementsAndSystemInertiaMatchAHandComputation) {
  ModelOptions o;
  o.joint_order = {"j_side", "j_rev", "j_pri", "j_cont"};
  UrdfSimbodyModel m(writeUrdf(), o);
  m.finalize();
  ASSERT_EQ(m.nj(), 4);
  EXPECT_NEAR(m.totalMass(), 2.0 + 1.2 + 0.7 + 0.4 + 0.3 + 0.5, 1e-15);
  EXPECT_TRUE(std::isinf(m.joints()[3].upper));  // continuous
  std::mt19937_64 rng(5);
  VecX lo, hi;
  jointLimits(m, &lo, &hi);
  SimTK::State s = m.defaultState();
  for (int n = 0; n < 50; ++n) {
    const RandomState x = randomState(rng, true, lo, hi);
    setKeelState(m, s, x.q, x.v);
    const double qs = x.q[7], qr = x.q[8], qp = x.q[9], qc = x.q[10];
    const X W_base{Eigen::Quaterniond(x.q[6], x.q[3], x.q[4], x.q[5]).toRotationMatrix(), x.q.head<3>()};
    const X W_l1 = W_base * origin({0.1, 0.2, 0.3}, {0.3, -0.2, 0.1}) * rot({0.6, 0, 0.8}, qr);
    const X W_l2 = W_l1 * origin({0, 0, -0.2}, {0, 0.2, 0}) * trans({0, -1, 0}, qp);
    const X W_l3 = W_l2 * origin({0.03, 0, 0.04}, {-0.4, 0, 0.9}) * rot({0, 0, -1}, qc);
    const X W_fo = W_l3 * origin({0.2, 0, 0}, {0, 0, 1.0});
    const X W_tip = W_fo * origin({0, 0.1, 0}, {0.2, 0.3, 0.4});
    const X W_side = W_base * origin({-0.1, 0, 0}, {0, 0, 0}) * rot({1, 0, 0}, qs);
    const std::vector<std::pair<const char*, X>> expect = {
        {"base", W_base}, {"l1", W_l1}, {"l2", W_l2}, {"l3", W_l3}, {"frame_only", W_fo}, {"tip", W_tip}, {"side", W_side}};
    for (const auto& [name, Xe] : expect) {
      const SimTK::Transform& Xs = m.matter().getMobilizedBody(m.link(name).mobod).getBodyTransform(s);
      EXPECT_LT((toEigen(Xs.R()) - Xe.R).cwiseAbs().maxCoeff(), 1e-14) << name;
      EXPECT_LT((toEigen(Xs.p()) - Xe.p).cwiseAbs().maxCoeff(), 1e-14) << name;
    }
    // System CoM and central inertia from the URDF numbers.
    const std::vector<std::pair<X, Inertial>> bodies = {
        {W_base, {2.0, {0.01, -0.02, 0.03}, Mat3::Identity(), sym(0.02, 0.001, -0.002, 0.03, 0.0015, 0.025)}},
        {W_l1, {1.2, {0.05, 0.01, -0.1}, rpy(0.5, 0.4, -0.3), sym(0.011, 0.0007, 0.0004, 0.009, -0.0006, 0.006)}},
        {W_l2, {0.7, {0, 0.02, 0}, rpy(0, 0, 0.7), sym(0.004, 0, 0, 0.005, 0, 0.003)}},
        {W_l3, {0.4, {0.1, 0, 0}, Mat3::Identity(), sym(0.001, 0, 0, 0.002, 0, 0.002)}},
        {W_tip, {0.3, {0, 0, 0.05}, rpy(0.1, 0.2, 0.3), sym(0.0009, 0.0001, 0, 0.0008, 0, 0.0005)}},
        {W_side, {0.5, {0, -0.1, 0}, Mat3::Identity(), sym(0.002, 0, 0, 0.001, 0, 0.002)}}};
    double mt = 0;
    Vec3 c = Vec3::Zero();
    for (const auto& [Xw, b] : bodies) {
      mt += b.m;
      c += b.m * (Xw.p + Xw.R * b.c);
    }
    c /= mt;
    Mat3 Ic = Mat3::Zero();
    for (const auto& [Xw, b] : bodies) {
      const Vec3 d = Xw.p + Xw.R * b.c - c;
      const Mat3 Rw = Xw.R * b.R;
      Ic += Rw * b.I * Rw.transpose() + b.m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
    }
    EXPECT_LT((toEigen(m.matter().calcSystemMassCenterLocationInGround(s)) - c).norm(), 1e-14);
    const Mat3 Is = toEigen(m.matter().calcSystemCentralInertiaInGround(s).toMat33());
    // Simbody forms the inertia about the Ground origin (entries ~ m |p|²) and shifts it to the
    // CoM, so its round-off scales with m (1 + |c|²); 8 ulps of that is the bound.
    const double bound = 8 * std::numeric_limits<double>::epsilon() * mt * (1 + c.squaredNorm());
    EXPECT_LT((Is - Ic).cwiseAbs().maxCoeff(), bound);
  }
}

TEST(SyntheticUrdf, ReferenceSatisfiesNewtonEulerAndForwardDynamics) {
  // The physical checks of simbody_model_test.cpp on this tree (prismatic joint included).
  UrdfSimbodyModel m(writeUrdf(), ModelOptions{});
  m.finalize();
  std::vector<FrameDef> frames;
  for (const LinkBody& l : m.links()) frames.push_back(FrameDef{l.name, l.name, rpy(0.1, 0.2, 0.3), Vec3(0.05, -0.02, 0.01)});
  VecX arm(m.nj());
  arm << 0.01, 0.02, 0.03, 0.04;
  SimbodyReference ref(m, frames, arm);
  VecX lo, hi;
  jointLimits(m, &lo, &hi);
  std::mt19937_64 rng(9);
  Reference r;
  for (int n = 0; n < 100; ++n) {
    const RandomState x = randomState(rng, true, lo, hi);
    ref.compute(x.q, x.v, &r);
    SimTK::State s = ref.state();
    m.system().realize(s, SimTK::Stage::Dynamics);
    VecX tau = VecX::Zero(m.nv());
    tau.tail(m.nj()) = VecX::Random(m.nj());
    SimTK::Vector udot;
    SimTK::Vector_<SimTK::SpatialVec> A_GB;
    m.matter().calcAccelerationIgnoringConstraints(s, toSimTK(VecX(keelToSimbodyVelocityMap(m, s) * tau)),
                                                   ref.gravityBodyForces(s), udot, A_GB);
    const VecX a = simbodyToKeelAcceleration(m, s, udot);
    MatX D = MatX::Zero(m.nv(), m.nv());
    D.diagonal().tail(m.nj()) = arm;
    ASSERT_LT(relErr(VecX((r.M - D) * a + r.h), tau), 1e-12);  // Simbody's dynamics has no armature
    ASSERT_LT(relErr(ref.rnea(x.q, x.v, a), VecX(tau + D * a)), 1e-12);
    Vec6 hdot;
    hdot << 0, 0, -9.81 * m.totalMass(), 0, 0, 0;
    ASSERT_LT(relErr(Vec6(r.Ag * a + r.Ag_dot_v), hdot), 1e-12);
    ASSERT_LT(relErr(Vec3(r.Jcom * a + r.Jcom_dot_v), Vec3(0, 0, -9.81)), 1e-12);
    ASSERT_LT(relErr(Vec6(r.Ag * x.v), r.hg_simbody), 1e-13);
    for (size_t f = 0; f < frames.size(); ++f) {
      const auto mobod = m.link(frames[f].link).mobod;
      const auto& b = m.matter().getMobilizedBody(mobod);
      const SimTK::Vec3 rW = b.getBodyRotation(s) * toSimTK(frames[f].p_LF_L);
      const SimTK::Vec3 w = b.getBodyAngularVelocity(s);
      Vec6 acc;
      acc << toEigen(A_GB[mobod][1] + A_GB[mobod][0] % rW + w % (w % rW)), toEigen(A_GB[mobod][0]);
      ASSERT_LT(relErr(Vec6(r.J[f] * a + r.Jdot_v[f]), acc), 1e-12) << frames[f].name;
    }
  }
}

}  // namespace
}  // namespace keel::simbody
