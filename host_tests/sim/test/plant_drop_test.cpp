// The G1 plant dropped from 1 cm in the nominal stance under a joint PD plus contact-consistent
// gravity compensation (computed with the Simbody reference, not the plant), held for 2 s:
// the total vertical contact force must equal the weight m g within 2% once settled, the robot
// must stay up with its feet in place. Prints the real-time factor per integrator.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <time.h>

#include <chrono>
#include <cstdio>

#include "keel_sim/robot_presets.hpp"
#include "keel_sim/plant.hpp"
#include "keel_simbody/random_state.hpp"
#include "keel_simbody/simbody_reference.hpp"

namespace keel::sim {
namespace {

using simbody::FrameDef;
using simbody::MatX;

struct DropResult {
  double mean_fz = 0, max_slip = 0, slip_landing = 0, min_base_z = 1e9, rtf = 0, rtf_cpu = 0;
  long steps = 0;
};

DropResult dropAndHold(IntegratorKind kind, double seconds) {
  PlantOptions po = g1PlantOptions();
  po.integrator = kind;
  Plant plant(po);
  // Controller-side model (no contact, no rotors): gravity and the 8 sole-point Jacobians.
  simbody::UrdfSimbodyModel ctrl(po.urdf, simbody::ModelOptions{po.joint_order});
  ctrl.finalize();
  std::vector<FrameDef> soles;
  for (const SphereContact& c : plant.contacts()) {
    FrameDef f;
    f.name = c.link;
    f.link = c.link;
    f.p_LF_L = c.center_L - Eigen::Vector3d(0, 0, c.radius);
    soles.push_back(f);
  }
  simbody::SimbodyReference ref(ctrl, soles, simbody::VecX());

  const simbody::VecX q_nom = g1NominalJoints(plant.model());
  simbody::VecX q0 = simbody::VecX::Zero(plant.nq()), v0 = simbody::VecX::Zero(plant.nv());
  q0[6] = 1.0;
  q0.tail(plant.nj()) = q_nom;
  plant.setState(q0, v0);
  double lowest = 1e9;
  for (const SphereContact& c : plant.contacts()) lowest = std::min(lowest, c.center_W.z() - c.radius);
  q0[2] = 0.01 - lowest;  // lowest sole point 1 cm above the ground
  plant.setState(q0, v0);

  const double dt = 1e-3, kp = 150.0, kd = 4.0;
  const int ticks = static_cast<int>(seconds / dt + 0.5);
  DropResult res;
  int n_avg = 0;
  simbody::Reference r;
  simbody::VecX q, v;
  double sim_wall = 0, sim_cpu = 0;
  auto cpuNow = [] {
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
  };
  for (int k = 0; k < ticks; ++k) {
    plant.state(&q, &v);
    ref.compute(q, v, &r);
    // Contact-consistent gravity compensation: base rows g_b = J_c,bᵀ f (min-norm f), then
    // τ = g_j − J_c,jᵀ f.
    MatX Jc(3 * soles.size(), plant.nv());
    for (size_t i = 0; i < soles.size(); ++i) Jc.middleRows(3 * i, 3) = r.J[i].topRows(3);
    const MatX JcbT = Jc.leftCols(6).transpose();
    const simbody::VecX f = JcbT.completeOrthogonalDecomposition().solve(r.g.head(6));
    simbody::VecX tau = r.g.tail(plant.nj()) - Jc.rightCols(plant.nj()).transpose() * f;
    tau += kp * (q_nom - q.tail(plant.nj())) - kd * v.tail(plant.nj());
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpuNow();
    plant.step(tau, dt);
    sim_cpu += cpuNow() - c0;
    sim_wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    res.min_base_z = std::min(res.min_base_z, q[2]);
    if (plant.time() > seconds - 0.5) {
      res.mean_fz += plant.totalContactForce().z();
      ++n_avg;
    }
    if (k == 100) plant.resetSlip();  // slip counted after the landing transient (0.1 s)
    if (k == 1000) {                  // and separately over the last second
      res.slip_landing = plant.maxFootSlip();
      plant.resetSlip();
    }
  }
  res.mean_fz /= n_avg;
  res.max_slip = plant.maxFootSlip();
  res.rtf = seconds / sim_wall;
  res.rtf_cpu = seconds / sim_cpu;
  res.steps = plant.integratorSteps();
  return res;
}

// The plant's acceleration satisfies the controller's equations of motion exactly:
// (M + D) a + h = Sᵀτ + Σ_c J_cᵀ f_c + J_baseᵀ f_push, with M, h (armature included) from the
// independent Simbody reference and the contact forces the plant reports, while standing on
// the ground (contacts active), with random torques and a push.
void checkEquationsOfMotion(const PlantOptions& robot_options, int expected_contacts) {
  for (ArmatureModel am : {ArmatureModel::kExactForce, ArmatureModel::kRotorConstraint}) {
    PlantOptions po = robot_options;
    po.armature_model = am;
    Plant plant(po);
    simbody::UrdfSimbodyModel ctrl(po.urdf, simbody::ModelOptions{po.joint_order});
    ctrl.finalize();
    simbody::VecX arm(plant.nj());
    for (int j = 0; j < plant.nj(); ++j) arm[j] = po.armature[j];
    simbody::VecX q0 = simbody::VecX::Zero(plant.nq()), v0 = simbody::VecX::Zero(plant.nv());
    q0[6] = 1.0;
    if (expected_contacts == 8) q0.tail(plant.nj()) = g1NominalJoints(plant.model());
    plant.setState(q0, v0);
    double lowest = 1e9;
    for (const SphereContact& c : plant.contacts()) lowest = std::min(lowest, c.center_W.z() - c.radius);
    q0[2] = -lowest - 0.0008;  // soles 0.8 mm into the ground
    for (int k = 0; k < plant.nv(); ++k) v0[k] = 0.05 * std::sin(3.0 * k);
    plant.setState(q0, v0);
    simbody::VecX tau(plant.nj());
    for (int j = 0; j < plant.nj(); ++j) tau[j] = 5.0 * std::cos(1.7 * j);
    plant.applyBaseForce(Eigen::Vector3d(30, -20, 10), 0.01);
    plant.step(tau, 1e-3);  // inputs now held in the state; contacts computed
    simbody::VecX q, v;
    plant.state(&q, &v);
    const simbody::VecX a = plant.acceleration();
    // Reference frames at the contact points (in their link frames) and the base origin.
    std::vector<FrameDef> frames;
    int n_active = 0;
    for (const SphereContact& c : plant.contacts()) {
      if (!c.in_contact) continue;
      ++n_active;
      const auto& b = ctrl.link(c.link);
      (void)b;
      FrameDef f;
      f.name = c.link;
      f.link = c.link;
      frames.push_back(f);
    }
    ASSERT_EQ(n_active, expected_contacts) << "every contact sphere should touch";
    FrameDef base;
    base.name = base.link = ctrl.links()[0].name;
    frames.push_back(base);
    simbody::SimbodyReference ref0(ctrl, frames, arm);
    simbody::Reference r;
    ref0.compute(q, v, &r);  // link placements to express the contact points in link frames
    int i = 0;
    for (const SphereContact& c : plant.contacts()) {
      if (!c.in_contact) continue;
      const int li = static_cast<int>(&ctrl.link(c.link) - &ctrl.links()[0]);
      frames[i].p_LF_L = r.R_WL[li].transpose() * (c.point_W - r.p_WL[li]);
      ++i;
    }
    simbody::SimbodyReference ref(ctrl, frames, arm);
    ref.compute(q, v, &r);
    simbody::VecX rhs = simbody::VecX::Zero(plant.nv());
    rhs.tail(plant.nj()) = tau;
    i = 0;
    for (const SphereContact& c : plant.contacts()) {
      if (!c.in_contact) continue;
      rhs += r.J[i].topRows(3).transpose() * c.force_W;
      ++i;
    }
    rhs += r.J.back().topRows(3).transpose() * Eigen::Vector3d(30, -20, 10);
    const simbody::VecX lhs = r.M * a + r.h;
    const double err = (lhs - rhs).cwiseAbs().maxCoeff() / std::max(1.0, rhs.cwiseAbs().maxCoeff());
    std::printf("%s: |(M+D)a + h - (S'tau + Jc'f + Jb'f_push)| / max|rhs| = %.2e (max|rhs| %.1f)\n",
                am == ArmatureModel::kExactForce ? "exact force" : "rotor constraint", err,
                rhs.cwiseAbs().maxCoeff());
    EXPECT_LT(err, am == ArmatureModel::kExactForce ? 1e-9 : 1e-6);
  }
}

// The plant's mass matrix (CompositeMassMatrix: CRBA on Simbody's composite inertias and hinge
// columns) against Simbody's calcM (M applied to the unit vectors), on random states: they are
// the same matrix to rounding. Also times both.
void checkCompositeMassMatrix(const PlantOptions& po) {
  simbody::ModelOptions mo;
  mo.joint_order = po.joint_order;
  mo.floating_base = true;
  simbody::UrdfSimbodyModel model(po.urdf, mo);
  model.finalize();
  const int nj = model.nj();
  simbody::VecX lo(nj), hi(nj);
  for (int j = 0; j < nj; ++j) {
    lo[j] = std::isfinite(model.joints()[j].lower) ? model.joints()[j].lower : -3.0;
    hi[j] = std::isfinite(model.joints()[j].upper) ? model.joints()[j].upper : 3.0;
  }
  std::mt19937_64 rng(20261216);
  SimTK::State s = model.defaultState();
  CompositeMassMatrix crba(model.matter());
  Eigen::MatrixXd M;
  SimTK::Matrix Ms;
  double worst = 0, t_crba = 0, t_calcm = 0;
  for (int i = 0; i < 200; ++i) {
    const simbody::RandomState x = simbody::randomState(rng, true, lo, hi);
    simbody::setKeelState(model, s, x.q, x.v);
    model.system().realize(s, SimTK::Stage::Position);
    const auto t0 = std::chrono::steady_clock::now();
    crba.compute(s, M);
    const auto t1 = std::chrono::steady_clock::now();
    model.matter().calcM(s, Ms);
    const auto t2 = std::chrono::steady_clock::now();
    t_crba += std::chrono::duration<double, std::micro>(t1 - t0).count();
    t_calcm += std::chrono::duration<double, std::micro>(t2 - t1).count();
    const simbody::MatX Mr = simbody::toEigen(Ms);
    ASSERT_EQ(M.rows(), Mr.rows());
    ASSERT_EQ(M.cols(), Mr.cols());
    worst = std::max(worst, (M - Mr).cwiseAbs().maxCoeff() / Mr.cwiseAbs().maxCoeff());
  }
  std::printf("CompositeMassMatrix vs calcM, 200 random states, nu = %d: max |dM| / max |M| = %.2e; "
              "mean %.1f us vs %.1f us (%.1fx)\n",
              int(M.rows()), worst, t_crba / 200, t_calcm / 200, t_calcm / t_crba);
  EXPECT_LT(worst, 1e-13);
}

TEST(PlantG1, CompositeMassMatrixEqualsCalcM) { checkCompositeMassMatrix(g1PlantOptions()); }
TEST(PlantTron1, CompositeMassMatrixEqualsCalcM) { checkCompositeMassMatrix(tron1PlantOptions()); }

TEST(PlantG1, AccelerationSatisfiesArmatureEquationsOfMotion) { checkEquationsOfMotion(g1PlantOptions(), 8); }
TEST(PlantTron1, AccelerationSatisfiesArmatureEquationsOfMotion) { checkEquationsOfMotion(tron1PlantOptions(), 2); }

TEST(PlantG1, DropFrom1cmAndHoldStance) {
  const double mg = g1TotalMass() * 9.81;
  for (IntegratorKind kind : {IntegratorKind::kRungeKutta3, IntegratorKind::kSemiExplicitEuler2}) {
    const char* name = kind == IntegratorKind::kRungeKutta3 ? "RK3" : "SemiExplicitEuler2";
    const DropResult r = dropAndHold(kind, 2.0);
    std::printf("%-18s mean Fz (last 0.5 s) %.2f N (m g = %.2f N, %+.3f%%), slip %.3f mm (0.1-1 s) %.3f mm (1-2 s), min base z %.4f m, "
                "%ld integrator steps, real-time factor %.2f wall / %.2f thread-CPU (plant only)\n",
                name, r.mean_fz, mg, 100 * (r.mean_fz / mg - 1), 1e3 * r.slip_landing, 1e3 * r.max_slip, r.min_base_z, r.steps, r.rtf, r.rtf_cpu);
    EXPECT_NEAR(r.mean_fz, mg, 0.02 * mg) << name;
    EXPECT_GT(r.min_base_z, 0.6) << name << ": the robot fell";
    EXPECT_LT(r.slip_landing, 1e-3) << name;
    EXPECT_LT(r.max_slip, 1e-3) << name;
  }
}

}  // namespace
}  // namespace keel::sim

namespace keel::sim {
namespace {

// A push is a force at the base origin held for its duration (whole ticks): in the air, with
// zero torques, the robot's linear momentum along x must change by exactly f·duration, and
// the z momentum by −m g t (momentum from the independent reference, A v).
TEST(PlantG1, PushImpulseInTheAir) {
  PlantOptions po = g1PlantOptions();
  Plant plant(po);
  simbody::UrdfSimbodyModel ctrl(po.urdf, simbody::ModelOptions{po.joint_order});
  ctrl.finalize();
  simbody::SimbodyReference ref(ctrl, {}, simbody::VecX());
  simbody::VecX q0 = simbody::VecX::Zero(plant.nq()), v0 = simbody::VecX::Zero(plant.nv());
  q0[2] = 5.0;  // far above the ground
  q0[6] = 1.0;
  q0.tail(plant.nj()) = g1NominalJoints(plant.model());
  plant.setState(q0, v0);
  plant.applyBaseForce(Eigen::Vector3d(100, 0, 0), 0.1);
  const simbody::VecX tau = simbody::VecX::Zero(plant.nj());
  for (int k = 0; k < 150; ++k) plant.step(tau, 1e-3);
  simbody::VecX q, v;
  plant.state(&q, &v);
  simbody::Reference r;
  ref.compute(q, v, &r);
  const double m = ctrl.totalMass();
  EXPECT_NEAR(plant.time(), 0.15, 1e-12);
  // Tolerances: the integrator's relative accuracy setting (1e-3); one tick too many or too few
  // would be 1% off.
  EXPECT_NEAR(r.hg_simbody[0], 10.0, 1e-3 * 10.0);  // 100 N × 0.1 s
  EXPECT_NEAR(r.hg_simbody[1], 0.0, 1e-3);
  EXPECT_NEAR(r.hg_simbody[2], -m * 9.81 * 0.15, 1e-3 * m * 9.81 * 0.15);
  EXPECT_EQ(plant.totalContactForce().norm(), 0.0);
  std::printf("momentum after a 100 N x 0.1 s push: [%.6f %.6f %.6f] N s (expected [10, 0, %.6f])\n",
              r.hg_simbody[0], r.hg_simbody[1], r.hg_simbody[2], -m * 9.81 * 0.15);
}

TEST(PlantG1, LinkMassScale) {
  PlantOptions po = g1PlantOptions();
  po.mass_scale = {{"torso_link", 1.1}};
  Plant plant(po);
  EXPECT_NEAR(plant.model().totalMass(), g1TotalMass() + 0.1 * 6.78, 1e-6);
  EXPECT_NEAR(plant.model().link("torso_link").mass, 7.458, 1e-12);
}

}  // namespace
}  // namespace keel::sim
