// Generated-vs-Simbody parity sweep, generic over the robot. Include after defining
//   KEEL_ROBOT_HEADER  e.g. "g1_dynamics.hpp"    KEEL_ROBOT_NS  e.g. keel::g1
// (robot_parity_test.cpp and parity_report.cpp do). Everything the generated code exposes is
// compared, on random states, with the Simbody reference of a model built independently from
// the same URDF (simbody_reference.hpp). Error norm of one quantity at one state:
//   e = max|x_gen − x_ref| / max(1, max|x_ref|)       (max-abs error relative to the reference)
// and a row reports the maximum of e over all states (and over frames/links for per-frame rows).
#pragma once

#include KEEL_ROBOT_HEADER

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "keel_simbody/generated_frames.hpp"
#include "keel_simbody/random_state.hpp"
#include "keel_simbody/simbody_reference.hpp"

namespace keel::simbody {

namespace robot = KEEL_ROBOT_NS;

/// One quantity's worst error over the sweep.
struct ParityRow {
  std::string name;
  double max_err = 0;   ///< max over states of the relative max-abs error (see above)
  double max_ref = 0;   ///< largest |reference| entry seen (for scale)
};

struct ParityResult {
  int n_states = 0;
  std::vector<ParityRow> rows;
  double maxError() const {
    double e = 0;
    for (const auto& r : rows) e = std::max(e, r.max_err);
    return e;
  }
};

/// Builds the Simbody model of `urdf` in the generated model's joint order.
inline ModelOptions generatedModelOptions() {
  ModelOptions o;
  for (int j = 0; j < robot::kNj; ++j) o.joint_order.emplace_back(robot::kJointNames[j]);
  o.floating_base = robot::kFloatingBase;
  return o;
}

inline VecX generatedArmature() {
  VecX arm(robot::kNj);
  for (int j = 0; j < robot::kNj; ++j) arm[j] = robot::kArmature[j];
  return arm;
}

class ParityAccumulator {
 public:
  void add(const std::string& name, double err, double ref) {
    auto it = std::find_if(rows_.begin(), rows_.end(), [&](const ParityRow& r) { return r.name == name; });
    if (it == rows_.end()) {
      rows_.push_back(ParityRow{name, 0, 0});
      it = rows_.end() - 1;
    }
    it->max_err = std::max(it->max_err, err);
    it->max_ref = std::max(it->max_ref, ref);
  }
  template <typename A, typename B>
  void cmp(const std::string& name, const A& x, const B& ref) {
    const Eigen::MatrixXd xe = x.template cast<double>();
    const Eigen::MatrixXd re = ref;
    add(name, relErr(xe, re), re.cwiseAbs().maxCoeff());
  }
  std::vector<ParityRow> rows() const { return rows_; }

 private:
  std::vector<ParityRow> rows_;
};

/// Runs the sweep over `n` random states (seeded), for both update() and every individual
/// generated function.
inline ParityResult runParitySweep(const std::string& urdf, int n, std::uint64_t seed) {
  UrdfSimbodyModel model(urdf, generatedModelOptions());
  model.finalize();
  SimbodyReference ref(model, generatedOpFrames(model), generatedArmature());
  VecX lo, hi;
  jointLimits(model, &lo, &hi);
  std::mt19937_64 rng(seed);
  ParityAccumulator acc;
  Reference r;
  static robot::Data<double> d, d1;  // by value, possibly large: static storage
  for (int k = 0; k < n; ++k) {
    const RandomState x = randomState(rng, robot::kFloatingBase, lo, hi);
    ref.compute(x.q, x.v, &r);
    const robot::ConfigVector<double> q = x.q;
    const robot::TangentVector<double> v = x.v, a = x.a;

    robot::update(d, q, v);  // writes every output but the link placements (forwardKinematics below)
    for (int f = 0; f < robot::OpFrame::kCount; ++f) {
      acc.cmp("frame p_WF", d.p_WF[f], r.p_WF[f]);
      acc.cmp("frame R_WF", d.R_WF[f], r.R_WF[f]);
      acc.cmp("frame J (6xNV)", d.J[f], r.J[f]);
      acc.cmp("frame Jdot*v", d.Jdot_v[f], r.Jdot_v[f]);
    }
    acc.cmp("M (CRBA, armature)", d.M, r.M);
    acc.cmp("h = C v + g", d.nle, r.h);
    acc.cmp("g", d.g, r.g);
    acc.cmp("CoM", d.com, r.com);
    acc.cmp("J_com", d.Jcom, r.Jcom);
    acc.cmp("Jdot_com*v", d.Jcom_dot_v, r.Jcom_dot_v);
    acc.cmp("A (centroidal)", d.Ag, r.Ag);
    acc.cmp("Adot*v", d.Ag_dot_v, r.Ag_dot_v);
    acc.cmp("A*v vs Simbody central momentum", d.hg, r.hg_simbody);

    // Individual functions (they may not share update()'s code path).
    robot::TangentVector<double> tau;
    robot::rnea(d1, q, v, a, tau);
    acc.cmp("rnea(q,v,a) = M a + h", tau, ref.rnea(x.q, x.v, x.a));
    robot::crba(d1, q);
    acc.cmp("crba() alone", d1.M, r.M);
    robot::nonLinearEffects(d1, q, v);
    acc.cmp("nonLinearEffects() alone", d1.nle, r.h);
    robot::gravity(d1, q);
    acc.cmp("gravity() alone", d1.g, r.g);
    robot::forwardKinematics(d1, q);
    for (int l = 0; l < robot::kNumLinks; ++l) {
      const int i = static_cast<int>(&model.link(robot::kLinkNames[l]) - &model.links()[0]);
      acc.cmp("FK p_WL (every link)", d1.p_WL[l], r.p_WL[i]);
      acc.cmp("FK R_WL (every link)", d1.R_WL[l], r.R_WL[i]);
    }
    for (int f = 0; f < robot::OpFrame::kCount; ++f) acc.cmp("forwardKinematics() frames", d1.p_WF[f], r.p_WF[f]);
    robot::frameJacobians(d1, q);
    for (int f = 0; f < robot::OpFrame::kCount; ++f) acc.cmp("frameJacobians() alone", d1.J[f], r.J[f]);
    robot::frameJacobianDrifts(d1, q, v);
    for (int f = 0; f < robot::OpFrame::kCount; ++f) acc.cmp("frameJacobianDrifts() alone", d1.Jdot_v[f], r.Jdot_v[f]);
    robot::centerOfMass(d1, q);
    acc.cmp("centerOfMass() alone", d1.Jcom, r.Jcom);
    robot::centerOfMassDrift(d1, q, v);
    acc.cmp("centerOfMassDrift() alone", d1.Jcom_dot_v, r.Jcom_dot_v);
    robot::centroidalMomentum(d1, q, v);
    acc.cmp("centroidalMomentum() alone", d1.Ag, r.Ag);
    acc.cmp("centroidalMomentum() Adot*v", d1.Ag_dot_v, r.Ag_dot_v);
  }
  // Constants against the URDF as Simbody read it. A missing URDF limit is ±inf in the
  // generated model (velocity/effort 0 or absent in the URDF count as missing); a mismatch of
  // finiteness counts as error 1.
  double lim_err = 0, lim_ref = 0;
  auto limit = [&](double gen, double ref_value) {
    const bool fg = std::isfinite(gen), fr = std::isfinite(ref_value);
    if (fg != fr) {
      lim_err = 1;
      return;
    }
    if (!fg) return;
    lim_err = std::max(lim_err, std::abs(gen - ref_value) / std::max(1.0, std::abs(ref_value)));
    lim_ref = std::max(lim_ref, std::abs(ref_value));
  };
  const double inf = std::numeric_limits<double>::infinity();
  for (int j = 0; j < robot::kNj; ++j) {
    const JointDof& jd = model.joints()[j];
    limit(robot::kPosLower[j], jd.lower);
    limit(robot::kPosUpper[j], jd.upper);
    limit(robot::kVelLimit[j], jd.velocity > 0 ? jd.velocity : inf);
    limit(robot::kEffortLimit[j], jd.effort > 0 ? jd.effort : inf);
  }
  acc.add("limits (pos, vel, effort)", lim_err, lim_ref);
  acc.cmp("total mass", Eigen::Matrix<double, 1, 1>(robot::kTotalMass), Eigen::Matrix<double, 1, 1>(model.totalMass()));
  ParityResult res;
  res.n_states = n;
  res.rows = acc.rows();
  return res;
}

}  // namespace keel::simbody
