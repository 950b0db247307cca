// Closed-loop G1 scenarios (scenarios.hpp). The controller ticks at 1 kHz on the state read
// from the plant (optionally noisy / one tick late); its torques are held over the tick.
#include "keel_sim/scenarios.hpp"

#include <time.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <functional>
#include <keel/qp/solver.hpp>
#include <keel/wbc/controller.hpp>
#include <keel/wbc/formulations/selectable_policy.hpp>
#include <keel/wbc/robots/g1.hpp>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

#include "keel_sim/faults.hpp"
#include "g1_workload.hpp"  // host_tests/timing: the recording format (G1RecordedTick)
#include "keel_sim/plant.hpp"
#include "keel_sim/precision_mirror.hpp"
#include "controllers.hpp"  // the float G1 controller, compiled once (host_tests/common/controllers)
#include "keel_sim/robot_presets.hpp"

namespace keel::sim {

void Settings::markRead(const std::string& key) const {
  std::lock_guard<std::mutex> lock(reads_->m);
  reads_->keys.insert(key);
}
std::vector<std::string> Settings::unread() const {
  std::lock_guard<std::mutex> lock(reads_->m);
  std::vector<std::string> out;
  for (const auto& kv : values)
    if (reads_->keys.count(kv.first) == 0) out.push_back(kv.first);
  return out;
}
double Settings::get(const std::string& key, double fallback) const {
  markRead(key);
  auto it = values.find(key);
  if (it == values.end()) return fallback;
  const char* b = it->second.c_str();
  char* e = nullptr;
  const double x = std::strtod(b, &e);
  if (e == b || *e != '\0' || !std::isfinite(x))
    throw std::invalid_argument("--set " + key + "=" + it->second + ": not a finite number");
  return x;
}
std::string Settings::str(const std::string& key, const std::string& fallback) const {
  markRead(key);
  auto it = values.find(key);
  return it == values.end() ? fallback : it->second;
}

namespace {

namespace g1 = keel::g1;
using OpFrame = g1::OpFrame;
constexpr int kNj = g1::kNj, kNv = g1::kNv, kNq = g1::kNq;
using ConfigVector = Eigen::Matrix<double, kNq, 1>;
using TangentVector = Eigen::Matrix<double, kNv, 1>;
using V3 = Eigen::Vector3d;

using keel::test::MonotonicClock;
// The formulation is chosen at run time (`formulation` setting: weighted|hqp|wbic|wblc|momentum);
// the QP can be forced to its cap (FaultableSolver). Compiled once, in keel_test_controllers.
using Ctrl = keel::test::G1SelectableController;

// --set precision=float: the float controller drives the plant (keel_sim/precision_mirror.hpp).
using FloatCtrl = keel::test::G1Controller<keel::wbc::WeightedPolicy, keel::wbc::NullClock, float>;

/// The float controller's output in the double record the loop's checks and logs read.
void outputToDouble(const FloatCtrl::Output& f, Ctrl::Output* d) {
  d->tau = f.tau.cast<double>();
  d->status = f.status;
  d->fallback = f.fallback;
  d->torque_clamped = f.torque_clamped;
  d->torque_excess = f.torque_excess;
  d->joints_outside_limits = f.joints_outside_limits;
  d->joint_limit_excess = f.joint_limit_excess;
  d->joint_limit_warning = f.joint_limit_warning;
  d->stale_ticks = f.stale_ticks;
  d->torque_limit_scale = f.torque_limit_scale;
  d->limits_changed = f.limits_changed;
  d->qp_status = f.qp_status;
  d->qp_iterations = f.qp_iterations;
  d->qp_primal_residual = f.qp_primal_residual;
  d->qp_dual_residual = f.qp_dual_residual;
  d->qp_objective = f.qp_objective;
  d->vdot = f.vdot.cast<double>();
  d->f = f.f.cast<double>();
}

constexpr double kGravity = 9.81;

/// Thread CPU time [µs] (the controller's own cost, insensitive to preemption by other jobs).
double threadCpuUs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e6 * double(ts.tv_sec) + 1e-3 * double(ts.tv_nsec);
}

/// Minimum-jerk blend s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ and its first two derivatives in τ ∈ [0, 1].
struct Blend {
  double s, ds, dds;
};
Blend minJerk(double t, double t0, double T) {
  const double x = std::clamp((t - t0) / T, 0.0, 1.0);
  if (t <= t0 || t >= t0 + T) return {x, 0, 0};
  return {x * x * x * (10 - 15 * x + 6 * x * x), 30 * x * x * (1 - x) * (1 - x) / T,
          60 * x * (1 - x) * (1 - 2 * x) / (T * T)};
}

/// Ray distance from o along the unit direction u to the boundary of a CCW convex polygon.
double rayToHull(const keel::wbc::ConvexHull2<double, 8>& hull, const Eigen::Vector2d& o,
                 const Eigen::Vector2d& u) {
  double best = 1e9;
  for (int e = 0; e < hull.size; ++e) {
    const Eigen::Vector2d a = hull.vertex[e], b = hull.vertex[(e + 1) % hull.size];
    const Eigen::Vector2d t = (b - a).normalized();
    const Eigen::Vector2d n(-t.y(), t.x());  // inward normal of a CCW polygon
    const double nu = n.dot(u);
    if (nu < -1e-12) best = std::min(best, (n.dot(a) - n.dot(o)) / nu);
  }
  return best;
}

/// Everything a scenario sets on the controller each tick, from the time and the initial pose.
struct Initial {
  V3 com, p_left, p_right, p_pelvis, p_lhand, p_rhand;
  Eigen::Matrix3d R_left, R_right;
  ConfigVector q;
};

struct Scenario {
  double duration = 10, settle = 1;
  // per-tick reference update; returns the tracking error of the scenario's task [m] (or < 0)
  std::function<double(Ctrl&, const Initial&, double t, const g1::Data<double>& d)> update;
  std::function<void(Ctrl&, const Initial&)> configure;
  std::map<std::string, double> mass_scale;
  bool push = false;
  double push_time = 1.0, push_duration = 0.1, push_dir_deg = 0, push_impulse = 0, push_fraction = 0.8;
  double max_com_err = 1e9, max_slip = 1e9, max_track_err = 1e9;  // pass criteria [m]
  double w_share = 0;  // load-shared tangential regularisation w_t (regularisation.hpp) [1/N²]
  std::string criteria;
};

void baseConfigure(Ctrl& c, const Initial& in) {
  for (int k = 0; k < 8; ++k) {
    c.contacts.contact[k].params.mu = 0.7;
    c.contacts.contact[k].params.f_min = 0.0;
  }
  c.com.c_ref = in.com;
  c.com.weight.setConstant(100);
  c.frames[0].enabled = true;  // pelvis orientation, upright
  c.frames[0].frame = OpFrame::pelvis;
  c.frames[0].mode = keel::wbc::FrameTaskMode::kOrientation;
  c.frames[0].weight_orientation = 10;
  c.posture.q_ref = in.q.tail<kNj>();
  c.regularisation.weight_vdot = 1e-4;
  c.regularisation.weight_force = 1e-4;
}

/// Feet flat: each foot with a scheduled contact gets an orientation task (frames[4], frames[5])
/// towards the flat sole at its current yaw. A foot held flat by its 6-D no-slip rows satisfies it
/// already; a foot pivoting on an edge (points detached, contact_estimator.hpp) is rotated back
/// onto its sole instead of being left free about the edge.
void updateFeetFlat(Ctrl& c, const g1::Data<double>& d, double weight) {
  for (int g = 0; g < 2; ++g) {
    auto& f = c.frames[4 + g];
    bool scheduled = false;
    for (int k = 4 * g; k < 4 * g + 4; ++k) scheduled |= c.contacts.contact[k].scheduled();
    f.enabled = weight > 0 && scheduled;
    if (!f.enabled) continue;
    f.frame = g == 0 ? OpFrame::left_sole : OpFrame::right_sole;
    f.mode = keel::wbc::FrameTaskMode::kOrientation;
    f.weight_orientation = weight;
    const Eigen::Matrix3d& R = d.R_WF[f.frame];
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    f.R_ref = Eigen::AngleAxisd(yaw, V3::UnitZ()).toRotationMatrix();
    f.w_ref.setZero();
    f.wd_ref.setZero();
  }
}

/// The torso tilt: angle between the torso z axis and W z [rad].
double tilt(const g1::Data<double>& d) {
  return std::acos(std::clamp(d.R_WF[OpFrame::torso](2, 2), -1.0, 1.0));
}

/// Foot phases of the single-leg scenarios: shift to the left foot, lift the right, hold (with an
/// optional circle), put it down, shift back.
struct SingleLeg {
  double t_shift = 0.5, T_shift = 1.5, T_lift = 1.0, hold = 5.0, lift = 0.05, circle_r = 0, circle_hz = 1;
  double T_back = 1.5;
  double theta = 0, last_t = -1;  ///< swing-circle phase [rad] and the time it was updated [s]
  double swing_in = 0.03;    ///< the lifted foot moves this far towards the stance foot [m]
  double w_swing_rot = 100;  ///< swing-foot orientation weight
  double w_swing = 100;      ///< swing-foot position weight
  double swing_kp = 100, swing_kd = 20;  ///< swing-foot position gains [1/s²], [1/s]
  double lift_delay = 0.1;   ///< from the end of the shift to the lift-off request [s]
  double f_min_swing = 0;    ///< f_min of the swing foot's points until lift-off [N]
  double tLiftOff() const { return t_shift + T_shift + lift_delay; }
  double tUp() const { return tLiftOff() + 0.06; }
  double tHold() const { return tUp() + T_lift; }
  double tDown() const { return tHold() + hold; }
  double tTouch() const { return tDown() + T_lift; }
  /// Touch-down search (touch_search = 1): when the nominal descent ends (tTouch) with the foot
  /// still above the ground (it lags its reference), the reference keeps descending at
  /// v_search until the sole (the controller's kinematics) is back within h_touch of its height
  /// in the initial loaded stance, or for at most T_search; only then are the contacts switched
  /// on. Switching them on with the foot in the air (or on one edge) makes the 6-D no-slip rows
  /// hold it there while the ramp loads it, and it lands rocking and sliding.
  bool touch_search = true;
  double v_search = 0.02, h_touch = 0.5e-3, T_search = 0.3;  ///< [m/s], [m], [s]
  double t_touched = -1;  ///< when the contacts were switched on [s] (< 0: not yet)
  double tBackNominal() const { return tTouch() + 0.2; }
  /// The shift back starts 0.2 s after the actual touch-down.
  double tBack() const { return t_touched >= 0 ? t_touched + 0.2 : 1e9; }
  double end() const { return tBackNominal() + (touch_search ? T_search : 0) + T_back + 0.5; }
};

Scenario makeSingleLeg(const Settings& s, bool circle) {
  auto sl = std::make_shared<SingleLeg>();
  sl->hold = s.get("hold", circle ? 3.0 : 5.0);
  sl->lift = s.get("lift", 0.05);
  sl->circle_r = circle ? s.get("radius", 0.05) : 0.0;
  sl->circle_hz = s.get("circle_hz", 1.0);
  sl->swing_in = s.get("swing_in", 0.03);
  sl->lift_delay = s.get("lift_delay", 0.0);
  // f_min of the swing foot's points until lift-off: 5 N for the weighted and momentum-based QPs
  // (the foot cannot unload and roll unobserved; with 0 the weighted QP falls back ~100 ticks),
  // 0 for the strict priorities (hqp, wbic, wblc: 20 N on the right foot with the CoM over the
  // left sole tilts the torso ~20 deg and the feet slip). Measured, README "Formulations".
  const std::string form = s.str("formulation", "weighted");
  const bool strict = form == "hqp" || form == "wbic" || form == "wblc";
  sl->f_min_swing = s.get("f_min_swing", strict ? 0.0 : 5.0);
  sl->w_swing_rot = s.get("w_swing_rot", 100);
  sl->w_swing = s.get("w_swing", 100);
  sl->swing_kp = s.get("swing_kp", 100);
  sl->swing_kd = s.get("swing_kd", 20);
  sl->touch_search = s.get("touch_search", 1) != 0;
  sl->v_search = s.get("v_search", sl->v_search);
  sl->h_touch = s.get("h_touch", sl->h_touch);
  sl->T_search = s.get("T_search", sl->T_search);
  Scenario sc;
  // The unloading foot carries ~5 N per point for ~0.5 s before lift-off: with the isotropic
  // force regularisation alone it gets the same tangential force as the stance foot, sits on its
  // friction limit and creeps (~3 mm); the load-shared term splits f_t in proportion to f_n.
  sc.w_share = 1e-3;
  sc.duration = sl->end();
  sc.settle = 0.5;
  sc.max_com_err = 0.01;
  sc.max_slip = 0.002;
  sc.max_track_err = circle ? 0.01 : 1e9;
  sc.criteria = circle ? "survived, swing-foot circle error <= 10 mm, no violations"
                       : "survived, CoM error <= 10 mm, slip <= 2 mm, no violations";
  if (circle) {
    sc.max_com_err = 1e9;
    sc.max_slip = 1e9;
  }
  auto state = std::make_shared<int>(0);  // 0 double, 1 lifting off, 2 swing, 3 touched down
  const double w_leg_posture = s.get("w_leg_posture", 0.3);
  sc.configure = [sl, w_leg_posture](Ctrl& c, const Initial&) {
    // keep the swing foot loaded until its lift-off ramp (it cannot unload and roll unobserved)
    for (int k = 4; k < 8; ++k) c.contacts.contact[k].params.f_min = sl->f_min_swing;
    // the weight shift moves the leg roll joints by ~0.17 rad: a unit posture weight there costs
    // ~1 cm of CoM error (w_com (k_p e)² ≈ Σ w_j (k_p,j Δq_j)²); 0.3 leaves ~7 mm (measured:
    // 12.2 mm at 1.0, 7.2 mm at 0.3; with 1.0 the swing circle misses by 13.8 mm, 5.7 mm at 0.3)
    for (int j = 0; j < 12; ++j) c.posture.weight[j] = w_leg_posture;
  };
  sc.update = [sl, state, circle](Ctrl& c, const Initial& in, double t, const g1::Data<double>& d) {
    // CoM: over the left sole, then back.
    V3 target = in.p_left;
    target.z() = in.com.z();
    const Blend b1 = minJerk(t, sl->t_shift, sl->T_shift), b2 = minJerk(t, sl->tBack(), sl->T_back);
    const double s = b1.s - b2.s, ds = b1.ds - b2.ds, dds = b1.dds - b2.dds;
    const V3 dc = target - in.com;
    c.com.c_ref = in.com + s * dc;
    c.com.cd_ref = ds * dc;
    c.com.cdd_ref = dds * dc;
    if (*state == 0 && t >= sl->tLiftOff()) {
      double fz = 0;
      for (int k = 4; k < 8; ++k) fz += c.output().f[3 * k + 2];
      for (int k = 4; k < 8; ++k) c.contacts.contact[k].liftOff(std::max(0.0, c.output().f[3 * k + 2]));
      (void)fz;
      auto& f = c.frames[1];
      f.enabled = true;
      f.frame = OpFrame::right_sole;
      f.mode = keel::wbc::FrameTaskMode::kPose;
      f.weight_position = sl->w_swing;
      f.weight_orientation = sl->w_swing_rot;
      f.kp.setConstant(sl->swing_kp);
      f.kd.setConstant(sl->swing_kd);
      f.p_ref = in.p_right;
      f.R_ref = in.R_right;
      *state = 1;
    }
    double err = -1;
    if (*state >= 1 && *state <= 2) {
      auto& f = c.frames[1];
      const Blend up = minJerk(t, sl->tUp(), sl->T_lift), dn = minJerk(t, sl->tDown(), sl->T_lift);
      V3 p = in.p_right, v = V3::Zero(), a = V3::Zero();
      p.z() += sl->lift * (up.s - dn.s);
      v.z() = sl->lift * (up.ds - dn.ds);
      a.z() = sl->lift * (up.dds - dn.dds);
      // towards the stance foot (+y) while lifted, back before touch-down
      p.y() += sl->swing_in * (up.s - dn.s);
      v.y() = sl->swing_in * (up.ds - dn.ds);
      a.y() = sl->swing_in * (up.dds - dn.dds);
      bool on_circle = false;
      if (sl->circle_r > 0 && t > sl->tHold() && t < sl->tDown()) {
        // horizontal circle through the lifted point, centre r ahead of it, started at rest
        const double w = 2 * M_PI * sl->circle_hz;
        const Blend ph = minJerk(t, sl->tHold(), 0.5);
        const Blend ph_out = minJerk(t, sl->tDown() - 0.5, 0.5);
        // phase θ(t): its rate ramps 0 → w → 0 with min-jerk blends (0.5 s), so the circle
        // starts and ends at rest at the lifted point
        const double rate = w * (ph.s - ph_out.s), drate = w * (ph.ds - ph_out.ds);
        // θ integrated tick by tick (per-run state)
        double& theta = sl->theta;
        if (sl->last_t >= 0 && t > sl->last_t) theta += rate * (t - sl->last_t);
        sl->last_t = t;
        const double r = sl->circle_r;
        // p = centre + r (−cos θ, −sin θ) with the centre at lifted point + (r, 0)
        p.x() += r - r * std::cos(theta);
        p.y() += -r * std::sin(theta);
        v.x() = r * std::sin(theta) * rate;
        v.y() = -r * std::cos(theta) * rate;
        a.x() = r * (std::cos(theta) * rate * rate + std::sin(theta) * drate);
        a.y() = r * (std::sin(theta) * rate * rate - std::cos(theta) * drate);
        on_circle = true;
      }
      f.p_ref = p;
      f.v_ref = v;
      f.a_ref = a;
      if (!circle || on_circle) err = (d.p_WF[OpFrame::right_sole] - p).norm();
      if (circle && !on_circle) err = -1;
      if (!circle) err = -1;
      *state = 2;
      bool touch = t >= sl->tTouch();
      if (touch && sl->touch_search) {
        // the sole pressed back to within h_touch of its height in the initial (loaded) stance
        const double dz = d.p_WF[OpFrame::right_sole].z() - in.p_right.z();
        const double ts = t - sl->tTouch();
        if (dz > sl->h_touch && ts < sl->T_search) {
          touch = false;
          f.p_ref.z() = p.z() - sl->v_search * ts;
          f.v_ref.z() = -sl->v_search;
          f.a_ref.z() = 0;
        }
      }
      if (touch) {
        sl->t_touched = t;
        for (int k = 4; k < 8; ++k) c.contacts.contact[k].touchDown();
        f.enabled = false;
        *state = 3;
      }
    }
    return err;
  };
  return sc;
}

}  // namespace

std::string toJson(const Result& r) {
  std::ostringstream o;
  o.precision(6);
  o << "{\"scenario\":\"" << r.scenario << "\",\"survived\":" << (r.survived ? "true" : "false")
    << ",\"pass\":" << (r.pass ? "true" : "false") << ",\"duration_s\":" << r.duration
    << ",\"settle_s\":" << r.settle << ",\"max_com_err_mm\":" << 1e3 * r.max_com_err
    << ",\"max_torso_tilt_deg\":" << r.max_tilt * 180 / M_PI << ",\"max_foot_slip_mm\":" << 1e3 * r.max_slip;
  if (r.max_track_err > 0) o << ",\"max_track_err_mm\":" << 1e3 * r.max_track_err;
  o << ",\"violations\":{\"torque\":" << r.viol_torque << ",\"friction\":" << r.viol_friction
    << ",\"unilateral\":" << r.viol_unilateral << ",\"cop\":" << r.viol_cop << ",\"clamped\":" << r.clamped
    << "},\"ticks\":" << r.ticks << ",\"fallback_ticks\":" << r.fallback_ticks << ",\"qp_iterations\":{\"max\":"
    << r.qp_iterations_max << ",\"capped_ticks\":" << r.qp_capped_ticks << "}";
  if (r.has_push)
    o << ",\"push\":{\"dir_deg\":" << r.push_dir_deg << ",\"impulse_Ns\":" << r.push_impulse
      << ",\"lip_bound_Ns\":" << r.push_bound << ",\"fraction\":" << r.push_impulse / r.push_bound << "}";
  o << ",\"tick_us\":{\"median\":" << r.t_median_us << ",\"p99\":" << r.t_p99_us << ",\"max\":" << r.t_max_us
    << "}" << r.extra << ",\"criteria\":\"" << r.criteria << "\"}";
  return o.str();
}

namespace {

bool makeScenario(const std::string& name, const Settings& s, Scenario* out) {
  Scenario sc;
  if (name == "stand") {
    sc.duration = 10;
    sc.settle = 1;
    sc.max_com_err = 0.002;
    sc.max_slip = 0.001;
    sc.criteria = "survived, CoM error <= 2 mm after settling, slip <= 1 mm, no violations";
  } else if (name == "push" || name == "mismatch") {
    sc.duration = 3;
    sc.settle = 1;
    sc.push = true;
    sc.push_fraction = name == "push" ? 0.8 : 0.5;
    if (name == "mismatch") sc.mass_scale["torso_link"] = 1.1;
    sc.criteria = name == "push" ? "survived a 0.1 s pelvis push (default 80% of the LIP bound), no violations"
                                 : "plant torso +10%: survived, 50% LIP-bound push, no violations";
  } else if (name == "squat") {
    const double A = s.get("amplitude", 0.08), hz = s.get("freq", 0.5);
    sc.duration = 5;
    sc.settle = 0.5;
    sc.max_track_err = 0.01;
    sc.criteria = "survived, pelvis height error <= 10 mm (sinusoid +-8 cm at 0.5 Hz), no violations";
    sc.configure = [](Ctrl& c, const Initial& in) {
      c.com.weight.z() = 0;
      c.frames[0].mode = keel::wbc::FrameTaskMode::kPose;
      c.frames[0].weight_position = 100;
      c.frames[0].p_ref = in.p_pelvis;
      for (int j = 0; j < 12; ++j) c.posture.weight[j] = 0.01;
    };
    sc.update = [A, hz](Ctrl& c, const Initial& in, double t, const g1::Data<double>& d) {
      // z = (z0 − A) + A cos(ω (t − t0)): starts at rest at the nominal height, ±A about z0 − A.
      const double t0 = 0.5, w = 2 * M_PI * hz;
      double z = in.p_pelvis.z(), vz = 0, az = 0;
      if (t > t0) {
        z += -A + A * std::cos(w * (t - t0));
        vz = -A * w * std::sin(w * (t - t0));
        az = -A * w * w * std::cos(w * (t - t0));
      }
      c.frames[0].p_ref = V3(in.p_pelvis.x(), in.p_pelvis.y(), z);
      c.frames[0].v_ref = V3(0, 0, vz);
      c.frames[0].a_ref = V3(0, 0, az);
      return std::abs(d.p_WF[OpFrame::pelvis].z() - z);
    };
  } else if (name == "single_leg") {
    sc = makeSingleLeg(s, false);
  } else if (name == "swing_circle") {
    sc = makeSingleLeg(s, true);
  } else if (name == "hand_reach") {
    const double reach = s.get("reach", 0.2), T = s.get("reach_time", 1.5);
    sc.duration = 4;
    sc.settle = 0.5;
    sc.max_track_err = 0.01;
    sc.criteria = "survived (balance kept), hand error <= 10 mm after reaching, no violations";
    sc.configure = [s](Ctrl& c, const Initial& in) {
      for (int h = 0; h < 2; ++h) {
        auto& f = c.frames[1 + h];
        f.enabled = true;
        f.frame = h == 0 ? OpFrame::left_hand : OpFrame::right_hand;
        f.mode = keel::wbc::FrameTaskMode::kPosition;
        f.weight_position = s.get("w_hand", 100);
        f.p_ref = h == 0 ? in.p_lhand : in.p_rhand;
      }
      for (int j = 15; j < kNj; ++j) c.posture.weight[j] = 0.01;
    };
    sc.update = [reach, T](Ctrl& c, const Initial& in, double t, const g1::Data<double>& d) {
      const Blend b = minJerk(t, 0.5, T);
      double err = -1;
      for (int h = 0; h < 2; ++h) {
        auto& f = c.frames[1 + h];
        const V3 p0 = h == 0 ? in.p_lhand : in.p_rhand;
        f.p_ref = p0 + V3(reach * b.s, 0, 0);
        f.v_ref = V3(reach * b.ds, 0, 0);
        f.a_ref = V3(reach * b.dds, 0, 0);
        if (t > 0.5 + T + 0.5) err = std::max(err, (d.p_WF[f.frame] - f.p_ref).norm());
      }
      return err;
    };
  } else {
    return false;
  }
  if (s.get("push", 0) != 0) sc.push = true;  // a pelvis push in any scenario (e.g. single_leg)
  if (sc.push) {
    sc.push_time = s.get("push_time", sc.push_time);
    sc.push_duration = s.get("push_duration", 0.1);
    sc.push_dir_deg = s.get("dir", 0);
    sc.push_fraction = s.get("fraction", sc.push_fraction);
    sc.push_impulse = s.get("impulse", -1);
  }
  sc.duration = s.get("duration", sc.duration);
  sc.settle = s.get("settle", sc.settle);
  if (s.has("torso_scale")) sc.mass_scale["torso_link"] = s.get("torso_scale", 1.0);
  *out = sc;
  return true;
}

void percentiles(std::vector<double> t, Result* r) {
  if (t.empty()) return;
  std::sort(t.begin(), t.end());
  const size_t n = t.size();
  r->t_median_us = t[n / 2];
  r->t_p99_us = t[std::min(n - 1, (n * 99) / 100)];
  r->t_max_us = t[n - 1];
}

void writePlot(const std::string& csv, const std::string& png, const std::string& title) {
  const std::string script = png + ".gp";
  FILE* f = std::fopen(script.c_str(), "w");
  if (!f) return;
  std::fprintf(f,
               "set terminal pngcairo size 1400,1000 noenhanced\n"
               "set output '%s'\nset datafile separator ','\nset key top right font ',8'\n"
               "set multiplot layout 2,2 title '%s'\n"
               "set title 'CoM and reference (mm, relative to start)'\n"
               "plot '%s' u 1:(1e3*($2-$29)) w l t 'c_x', '' u 1:(1e3*($5-$29)) w l dt 2 t 'ref_x',"
               " '' u 1:(1e3*($3-$30)) w l t 'c_y', '' u 1:(1e3*($6-$30)) w l dt 2 t 'ref_y',"
               " '' u 1:(1e3*($4-$31)) w l t 'c_z', '' u 1:(1e3*($7-$31)) w l dt 2 t 'ref_z',"
               " '' u 1:(1e3*$17) w l t 'track err'\n"
               "set title 'vertical contact force per foot (N): plant, commanded'\n"
               "plot '%s' u 1:9 w l t 'left (plant)', '' u 1:10 w l t 'right (plant)',"
               " '' u 1:11 w l dt 2 t 'left (QP)', '' u 1:12 w l dt 2 t 'right (QP)'\n"
               "set title 'joint torques (N m): legs'\n"
               "plot for [k=0:5] '%s' u 1:(column(18+k)) w l t sprintf('tau_%%d',k)\n"
               "set title 'controller time per tick (us): wall (monotonic) and thread CPU'\n"
               "set logscale y\n"
               "plot '%s' u 1:15 w l t 'wall', '' u 1:33 w l t 'thread CPU'\nunset logscale y\n"
               "unset multiplot\n",
               png.c_str(), title.c_str(), csv.c_str(), csv.c_str(), csv.c_str(), csv.c_str());
  std::fclose(f);
  const std::string cmd = "gnuplot '" + script + "' 2>/dev/null";
  if (std::system(cmd.c_str()) != 0) std::fprintf(stderr, "keel-sim: gnuplot failed (%s)\n", png.c_str());
}

}  // namespace

bool runScenario(const std::string& name, const Settings& s, const std::string& csv_path,
                 const std::string& plot_path, Result* r) {
  Scenario sc;
  if (!makeScenario(name, s, &sc)) {
    std::fprintf(stderr, "keel-sim: unknown scenario %s\n", name.c_str());
    return false;
  }
  *r = Result();
  r->scenario = name;
  r->criteria = sc.criteria;
  r->settle = sc.settle;

  PlantOptions po = g1PlantOptions();
  po.mass_scale = sc.mass_scale;
  if (s.has("transition_velocity")) po.contact.transition_velocity = s.get("transition_velocity", 0.01);
  FaultInjector faults(s, kNj, g1::kEffortLimit);  // --set fault=... (faults.hpp)
  faults.configurePlant(&po);
  Plant plant(po);

  const ConfigVector q0 = keel::test::g1NominalStance(s.get("penetration", 1.2e-3));
  auto ctrl = std::make_unique<Ctrl>();
  if (!keel::wbc::parseFormulation(s.str("formulation", "weighted").c_str(), ctrl->formulation.kind)) {
    std::fprintf(stderr, "keel-sim: unknown formulation %s\n", s.str("formulation", "").c_str());
    return false;
  }
  r->extra += std::string(",\"formulation\":\"") + keel::wbc::toString(ctrl->formulation.kind) + "\"";
  // --set precision=float: the float controller drives the plant, the double one runs as the
  // scenario's brain and as a shadow (precision_mirror.hpp). Weighted QP only (the float build's
  // formulation); the qp_cap fault acts on the double controller's solver only, so it is refused.
  const std::string precision = s.str("precision", "double");
  if (precision != "double" && precision != "float") {
    std::fprintf(stderr, "keel-sim: precision must be double or float, not %s\n", precision.c_str());
    return false;
  }
  std::unique_ptr<FloatCtrl> fctrl;
  if (precision == "float") {
    if (ctrl->formulation.kind != keel::wbc::FormulationKind::kWeighted || s.str("fault", "") == "qp_cap") {
      std::fprintf(stderr, "keel-sim: precision=float needs formulation=weighted and no qp_cap fault\n");
      return false;
    }
    fctrl = std::make_unique<FloatCtrl>();
    fctrl->qp_settings.tol_primal = 1e-5;  // as the float firmware images (wbc_schedule floatSettings)
    fctrl->qp_settings.tol_dual = 1e-5;
    fctrl->torque_tolerance = 1e-3f;
  }
  r->extra += ",\"precision\":\"" + precision + "\"";
  auto out_f = std::make_unique<Ctrl::Output>();
  double float_dtau_max = 0;
  int float_status_differs = 0;
  auto d = std::make_unique<g1::Data<double>>();
  g1::update(*d, q0, TangentVector::Zero().eval());
  Initial in;
  in.q = q0;
  in.com = d->com;
  in.p_left = d->p_WF[OpFrame::left_sole];
  in.p_right = d->p_WF[OpFrame::right_sole];
  in.R_left = d->R_WF[OpFrame::left_sole];
  in.R_right = d->R_WF[OpFrame::right_sole];
  in.p_pelvis = d->p_WF[OpFrame::pelvis];
  in.p_lhand = d->p_WF[OpFrame::left_hand];
  in.p_rhand = d->p_WF[OpFrame::right_hand];
  baseConfigure(*ctrl, in);
  // Push recovery (push scenario defaults): softer CoM gains (ω-scale, k_p 40, k_d 12: a push's
  // CoM velocity asks for a CoP the polygon holds, not for a large hip-strategy tilt), a stiffer
  // pelvis orientation (w 100), the contact estimator with feet-flat tasks (w 10).
  const bool push_defaults = name == "push";
  ctrl->com.kp.setConstant(s.get("com_kp", push_defaults ? 40 : 100));
  ctrl->com.kd.setConstant(s.get("com_kd", push_defaults ? 12 : 20));
  ctrl->cop.margin = s.get("cop_margin", 0.005);
  ctrl->no_slip.kd = s.get("contact_kd", 0);  // K_d of J v̇ + J̇ v = −K_d J v (contact_no_slip.hpp)
  // sole points that leave the flat ground (z = 0) are detached (contact_estimator.hpp)
  ctrl->contact_estimator.enabled = s.get("contact_est", push_defaults ? 1 : 0) != 0;
  ctrl->contact_estimator.h_detach = s.get("h_detach", ctrl->contact_estimator.h_detach);
  ctrl->contact_estimator.h_attach = s.get("h_attach", ctrl->contact_estimator.h_attach);
  ctrl->contact_estimator.landing_guard = s.get("landing_guard", 0) != 0;
  ctrl->contact_estimator.reattach_ramp = s.get("reattach_ramp", 1) != 0;
  const double w_feet_flat = s.get("w_feet_flat", push_defaults ? 10 : 0);  // updateFeetFlat
  for (int k = 0; k < 8; ++k) ctrl->contacts.contact[k].params.mu = s.get("mu", 0.7);  // controller's μ
  // joint-position limits as rows on v̇ (joint_limits.hpp)
  ctrl->joint_limits.enabled = s.get("joint_limits", 0) != 0;
  ctrl->joint_limits.horizon = s.get("jl_horizon", ctrl->joint_limits.horizon);
  ctrl->joint_limits.a_max = s.get("jl_amax", ctrl->joint_limits.a_max);
  ctrl->frames[0].weight_orientation = s.get("w_pelvis_rot", push_defaults ? 100 : ctrl->frames[0].weight_orientation);
  ctrl->regularisation.weight_tangential_share = s.get("w_share", sc.w_share);
  if (sc.configure) sc.configure(*ctrl, in);
  applyQpIterationCap(s, *ctrl);  // --set qp_max_iter=N (float: mirrored)
  ctrl->max_stale_ticks = faults.maxStaleTicks();
  {  // formulation parameters for experiments (--set hqp_level_posture=3 ...); defaults unchanged
    auto& F = ctrl->formulation;
    if (s.has("hqp_level_posture")) F.hqp.level_posture = int(s.get("hqp_level_posture", 4));
    if (s.has("hqp_level_com")) F.hqp.level_com = int(s.get("hqp_level_com", 3));
    if (s.has("hqp_level_momentum")) F.hqp.level_momentum = int(s.get("hqp_level_momentum", 3));
    if (s.has("hqp_level_frame")) F.hqp.level_frame[0] = int(s.get("hqp_level_frame", 3));
    if (s.has("f_contact_kd")) {
      F.hqp.contact_kd = F.wbic.contact_kd = F.wblc.contact_kd = s.get("f_contact_kd", 20);
    }
    if (s.has("wbic_w_base")) F.wbic.weight_base = s.get("wbic_w_base", 0);
    if (s.has("wbic_w_force")) F.wbic.weight_force = s.get("wbic_w_force", 0);
    if (s.has("wblc_w_force")) F.wblc.weight_force = s.get("wblc_w_force", 0);
    if (s.has("wblc_w_contact")) F.wblc.weight_contact = s.get("wblc_w_contact", 0);
    if (s.has("wblc_w_qdd")) F.wblc.weight_qdd = s.get("wblc_w_qdd", 0);
  }

  simbody::VecX qp = q0, vp = simbody::VecX::Zero(kNv);
  plant.setState(qp, vp);

  const double dt = 1e-3;
  const int ticks = int(sc.duration / dt + 0.5);
  const double noise_q = faults.noiseQ(s.get("noise_q", 0)), noise_v = faults.noiseV(s.get("noise_v", 0));
  const bool delay = faults.delay(s.get("delay", 0) != 0);
  std::mt19937 rng(unsigned(s.get("seed", 1)));
  std::normal_distribution<double> gauss(0.0, 1.0);

  // push: direction, LIP bound from the first tick's support polygon
  const double dir = sc.push_dir_deg * M_PI / 180;
  const Eigen::Vector2d u(std::cos(dir), std::sin(dir));
  const double m = g1::kTotalMass;

  FILE* csv = csv_path.empty() ? nullptr : std::fopen(csv_path.c_str(), "w");
  if (csv)
    std::fprintf(csv,
                 "t,com_x,com_y,com_z,ref_x,ref_y,ref_z,pelvis_z,fz_left,fz_right,fz_left_cmd,fz_right_cmd,"
                 "max_tau_ratio,slip,tick_us,status,qp_iter,track_err,tau_0,tau_1,tau_2,tau_3,tau_4,tau_5,"
                 "push_fx,push_fy,tilt,qp_obj,com0_x,com0_y,com0_z,qp_status,tick_cpu_us,qp_primal,qp_dual\n");

  // --set record=FILE: what the controller read each tick and what it commanded
  // (keel::timing::G1RecordedTick, host_tests/timing/g1_workload.hpp), for the two-core replay.
  const std::string record_path = s.str("record", "");
  std::vector<keel::timing::G1RecordedTick> recording;
  if (!record_path.empty()) recording.reserve(ticks);
  ConfigVector q_sense = q0, q_prev = q0;
  TangentVector v_sense = TangentVector::Zero(), v_prev = TangentVector::Zero();
  std::vector<double> times, cpu_times;  // controller tick: wall (monotonic), thread CPU [µs]
  times.reserve(ticks);
  cpu_times.reserve(ticks);
  bool fell = false, pushed = false, slip_reset = false;
  Eigen::Vector3d push_f = Eigen::Vector3d::Zero();
  const double tol = 1e-6;
  double fric_excess = -1e300, uni_excess = -1e300;  // max over the ok ticks [N] (JSON)
  // diagnostics switches, read once (not per tick)
  const bool verbose = s.get("verbose", 0) != 0;
  const int diag = int(s.get("diag", 0)), diag_contacts = int(s.get("diag_contacts", 0));
  for (int k = 0; k < ticks; ++k) {
    const double t = k * dt;
    simbody::VecX qs, vs;
    plant.state(&qs, &vs);
    ConfigVector q = qs;
    TangentVector v = vs;
    g1::update(*d, q, v);  // true state, controller model: metrics
    // sensing
    ConfigVector qm = q;
    TangentVector vm = v;
    if (noise_q > 0)
      for (int i = 0; i < kNq; ++i) qm[i] += noise_q * gauss(rng);
    if (noise_v > 0)
      for (int i = 0; i < kNv; ++i) vm[i] += noise_v * gauss(rng);
    if (delay) {
      q_sense = q_prev;
      v_sense = v_prev;
      q_prev = qm;
      v_prev = vm;
    } else {
      q_sense = qm;
      v_sense = vm;
    }
    q_sense.segment<4>(3).normalize();
    if (faults.enabled()) {
      const FaultInjector::Knobs kn = faults.knobs(k);
      ctrl->torque_limits.scale = kn.torque_scale;
      QpFault::force_cap = kn.force_qp_cap;
      faults.corruptSensing(k, q_sense, v_sense);
    }
    if (verbose && k % 250 == 0)
      std::fprintf(stderr, "t=%.2f hip_roll L/R %.3f %.3f ankle_roll L/R %.3f %.3f\n", t, q[7 + 1], q[7 + 7], q[7 + 5],
                   q[7 + 11]);
    // references
    double track = -1;
    updateFeetFlat(*ctrl, *d, w_feet_flat);
    if (sc.update) track = sc.update(*ctrl, in, t, *d);
    double caps[8], lows[8], mups[8];  // normal-force bounds and pyramid μ' = μ/√2 in force this tick
    for (int c = 0; c < 8; ++c) {
      caps[c] = ctrl->contacts.normalUpper(c);
      lows[c] = ctrl->contacts.normalLower(c);
      mups[c] = ctrl->contacts.contact[c].params.mu / std::sqrt(2.0);
    }
    bool active[8];
    for (int c = 0; c < 8; ++c) active[c] = ctrl->contacts.groupInContact(c / 4);
    keel::timing::G1RecordedTick rec;
    if (!record_path.empty()) {
      std::memcpy(rec.in.q, q_sense.data(), sizeof rec.in.q);
      std::memcpy(rec.in.v, v_sense.data(), sizeof rec.in.v);
      keel::timing::G1Refs& rr = rec.in.r;
      const auto& f1 = ctrl->frames[1];
      for (int i = 0; i < 3; ++i) {
        rr.c[i] = ctrl->com.c_ref[i];
        rr.cd[i] = ctrl->com.cd_ref[i];
        rr.cdd[i] = ctrl->com.cdd_ref[i];
        rr.p[i] = f1.p_ref[i];
        rr.v[i] = f1.v_ref[i];
        rr.a[i] = f1.a_ref[i];
      }
      std::memcpy(rr.R, f1.R_ref.data(), sizeof rr.R);
      rr.swing = f1.enabled ? 1 : 0;
      const auto ph = ctrl->contacts.contact[4].phase();
      rr.right_down = (ph == keel::wbc::ContactPhase::kActive || ph == keel::wbc::ContactPhase::kRampUp) ? 1 : 0;
    }
    if (fctrl) keel::sim::mirrorSettings(*ctrl, *fctrl);  // before both ticks: one contact schedule
    const double cpu0 = threadCpuUs();
    const auto& out_d = ctrl->tick(q_sense, v_sense);
    double cpu_us = threadCpuUs() - cpu0;
    const Ctrl::Output* outp = &out_d;
    if (fctrl) {
      const std::int64_t w0 = MonotonicClock::nowNs();
      const double c1 = threadCpuUs();
      const auto& of = fctrl->tick(q_sense.cast<float>(), v_sense.cast<float>());
      cpu_us = threadCpuUs() - c1;
      outputToDouble(of, out_f.get());
      out_f->t_total_ns = MonotonicClock::nowNs() - w0;
      if (of.status != out_d.status) ++float_status_differs;
      if (of.status == keel::wbc::ControllerStatus::kOk && out_d.status == keel::wbc::ControllerStatus::kOk)
        float_dtau_max = std::max(float_dtau_max, (out_f->tau - out_d.tau).cwiseAbs().maxCoeff());
      outp = out_f.get();
    }
    const auto& out = *outp;
    cpu_times.push_back(cpu_us);
    if (!record_path.empty()) {
      std::memcpy(rec.tau, out.tau.data(), sizeof rec.tau);
      recording.push_back(rec);
    }
    times.push_back(1e-3 * double(out.t_total_ns));
    ++r->ticks;
    r->noteQp(out.qp_iterations, out.qp_status == keel::qp::Status::kIterationLimit);
    faults.observe(k, int(out.status), keel::wbc::toString(out.status), int(out.qp_status), out.stale_ticks,
                   out.limits_changed, out.tau.data(), out.torque_limit_scale);
    // --set diag=N: every N ticks, the task residuals of the commanded v̇ (rows of this tick) and,
    // for the hierarchical QP, each level's status, rank, iterations and residual (stderr)
    if (diag > 0 && k % diag == 0) {
      const auto& R = ctrl->rows;
      auto res = [&](const auto& t) {
        double e = 0;
        for (int i = 0; i < t.rows; ++i) {
          const double ri = (t.A_v.row(i) * out.vdot).value() - t.b[i];
          e += t.weight[i] * ri * ri;
        }
        return std::sqrt(e);
      };
      std::fprintf(stderr, "t=%.3f %s it=%d com=%.3g pelvis=%.3g posture=%.3g |vdot_b|=%.3g |vdot_j|=%.3g", t,
                   keel::wbc::toString(out.status), out.qp_iterations, R.has_com ? res(R.com) : 0.0,
                   R.has_frame[0] ? res(R.frame[0]) : 0.0, R.has_posture ? res(R.posture) : 0.0,
                   out.vdot.head<6>().norm(), out.vdot.tail<kNj>().norm());
      if (ctrl->formulation.kind == keel::wbc::FormulationKind::kHierarchical) {
        const auto& h = ctrl->formulation.hqp.hqp;
        for (int l = 0; l < 6; ++l)
          std::fprintf(stderr, " [L%d %s r%d i%d e%.3g]", l, keel::qp::toString(h.level_status[l]), h.level_rank[l],
                       h.level_iterations[l], h.level_residual[l]);
      }
      std::fprintf(stderr, "\n");
      if (s.get("diag_joints", 0) != 0) {  // per joint: q − q_ref, q̇, posture target, v̇_j, τ
        for (int j = 0; j < kNj; ++j)
          std::fprintf(stderr, "  %-28s dq=% .4f qd=% .3f b=% .2f vd=% .2f tau=% .2f\n", g1::kJointNames[j],
                       q_sense[7 + j] - ctrl->posture.q_ref[j], v_sense[6 + j], R.posture.b[j], out.vdot[6 + j],
                       out.tau[j]);
        std::fprintf(stderr, "  base vdot % .3f % .3f % .3f % .3f % .3f % .3f\n", out.vdot[0], out.vdot[1], out.vdot[2],
                     out.vdot[3], out.vdot[4], out.vdot[5]);
      }
    }
    // independent checks of the commanded solution
    double tau_ratio = 0;
    for (int j = 0; j < kNj; ++j) {
      tau_ratio = std::max(tau_ratio, std::abs(out.tau[j]) / g1::kEffortLimit[j]);
    }
    if (out.status != keel::wbc::ControllerStatus::kOk) {
      if (r->fallback_ticks == 0 && verbose) {
        std::fprintf(stderr, "t=%.3f first fallback: %s qp=%s\n", t, keel::wbc::toString(out.status),
                     keel::qp::toString(out.qp_status));
        for (int j = 0; j < kNj; ++j)
          if (q_sense[7 + j] < g1::kPosLower[j] || q_sense[7 + j] > g1::kPosUpper[j])
            std::fprintf(stderr, "  joint %s q=%.4f limits [%.4f, %.4f]\n", g1::kJointNames[j], q_sense[7 + j],
                         g1::kPosLower[j], g1::kPosUpper[j]);
      }
      ++r->fallback_ticks;
    } else {
      if (verbose) {
        thread_local int last_det = 0;  // the showcase runs scenarios on several threads
        int det = 0;
        for (int c = 0; c < 8; ++c) det |= ctrl->contacts.contact[c].detached() ? (1 << c) : 0;
        if (det != last_det)
          std::fprintf(stderr, "t=%.3f detached points 0x%02x, joint limit excess %.4f rad (%d joints)\n", t, det,
                       out.joint_limit_excess, out.joints_outside_limits);
        last_det = det;
      }
      bool vt = false, vf = false, vu = false, vc = false;
      // Row tolerances: double 1e-6 N. Float: what the float QP promises for an optimal solve
      // (qp/solver.hpp finalize): tol_primal·(1 + |b|) + γ‖a‖‖z‖, γ = 4(n + 2)ε_float, z = [v̇; f]
      // (n = 59), ‖a‖ = √(1 + μ'²) for a pyramid row, 1 for a normal-force bound.
      double tol_f = tol, tol_u = tol, tol_u_rel = 0, tol_u_gam_zn = 0, tol_t = tol;
      if (fctrl) {
        const double gam = 4.0 * (kNv + 24 + 2) * double(std::numeric_limits<float>::epsilon());
        const double zn = std::sqrt(out.vdot.squaredNorm() + out.f.squaredNorm());
        const double mup_max = *std::max_element(mups, mups + 8);
        tol_f = 1e-5 + gam * std::sqrt(1 + mup_max * mup_max) * zn;
        tol_u = 1e-5 + gam * zn;
        tol_u_rel = 1e-5;
        tol_u_gam_zn = gam * zn;
        tol_t = 1e-3;  // the float controller's torque_tolerance: above it τ is clamped (and counted)
      }
      for (int j = 0; j < kNj; ++j) vt |= std::abs(out.tau[j]) > g1::kEffortLimit[j] + tol_t;
      if (out.torque_clamped) ++r->clamped;
      V3 F = V3::Zero();
      for (int c = 0; c < 8; ++c) {
        const V3 f = out.f.segment<3>(3 * c);
        F += f;
        if (!active[c]) {
          vu |= f.norm() > tol_u;
          uni_excess = std::max(uni_excess, f.norm());
          continue;
        }
        const double mup = mups[c];
        vf |= std::abs(f.x()) > mup * f.z() + tol_f || std::abs(f.y()) > mup * f.z() + tol_f;
        vu |= f.z() < lows[c] - tol_u - tol_u_rel * std::abs(lows[c]) ||
              f.z() > caps[c] + tol_u + tol_u_rel * (std::isfinite(caps[c]) ? std::abs(caps[c]) : 0.0);
        fric_excess = std::max(fric_excess, std::max(std::abs(f.x()), std::abs(f.y())) - mup * f.z());
        uni_excess = std::max(uni_excess, std::max(lows[c] - f.z(), f.z() - caps[c]));
      }
      if (F.z() > 1) {  // CoP from the commanded forces at the commanded contact points
        const auto& dc = ctrl->data;
        Eigen::Vector2d num = Eigen::Vector2d::Zero();
        // the point o on the controller's ground plane z_g (mean height of the contacts in
        // contact, cop.hpp) about which the horizontal moment of the commanded forces vanishes
        const double zg = ctrl->cop.z_ground;
        auto moment = [&](double ox, double oy) {
          V3 n = V3::Zero();
          for (int c = 0; c < 8; ++c)
            n += (dc.p_WF[OpFrame::left_contact_0 + c] - V3(ox, oy, zg)).cross(V3(out.f.segment<3>(3 * c)));
          return Eigen::Vector2d(n.x(), n.y());
        };
        const Eigen::Vector2d n0 = moment(0, 0);
        Eigen::Matrix2d A;
        A.col(0) = moment(1, 0) - n0;
        A.col(1) = moment(0, 1) - n0;
        const Eigen::Vector2d o = A.inverse() * (-n0);
        (void)num;
        const auto& hull = ctrl->cop.hull;
        // float: the CoP rows' tolerance (a row is a moment [N·m], ‖a‖ ≤ 1 m for the G1's lever
        // arms) over the total normal force, as a distance [m]
        const double tol_c = fctrl ? (1e-5 + tol_u_gam_zn) / F.z() : tol;
        for (int e = 0; e < hull.size; ++e) {
          const Eigen::Vector2d a = hull.vertex[e], b = hull.vertex[(e + 1) % hull.size];
          const double dist = keel::wbc::cross2(a, b, o) / (b - a).norm();
          vc |= dist < ctrl->cop.margin - tol_c;
        }
      }
      r->viol_torque += vt;
      r->viol_friction += vf;
      r->viol_unilateral += vu;
      r->viol_cop += vc;
    }
    if (k == 0 && sc.push) {
      const Eigen::Vector2d c_xy = d->com.head<2>();
      const double dist = rayToHull(ctrl->cop.hull, c_xy, u);
      const double w0 = std::sqrt(kGravity / d->com.z());
      r->push_bound = m * w0 * dist;
      r->push_impulse = sc.push_impulse > 0 ? sc.push_impulse : sc.push_fraction * r->push_bound;
      r->push_dir_deg = sc.push_dir_deg;
      r->has_push = true;
      r->extra += ",\"lip\":{\"d_m\":" + std::to_string(dist) + ",\"omega0\":" + std::to_string(w0) +
                  ",\"mass_kg\":" + std::to_string(m) + "}";
    }
    if (sc.push && !pushed && t >= sc.push_time) {
      const double F = r->push_impulse / sc.push_duration;
      push_f = V3(F * u.x(), F * u.y(), 0);
      plant.applyBaseForce(push_f, sc.push_duration);
      pushed = true;
    }
    const bool push_on = pushed && t < sc.push_time + sc.push_duration;
    // metrics on the true state
    if (t >= sc.settle && !slip_reset) {
      plant.resetSlip();
      slip_reset = true;
    }
    if (t >= sc.settle) {
      V3 e = d->com - ctrl->com.c_ref;
      for (int i = 0; i < 3; ++i)
        if (ctrl->com.weight[i] == 0) e[i] = 0;
      if (!sc.push) r->max_com_err = std::max(r->max_com_err, e.norm());
      if (track >= 0) r->max_track_err = std::max(r->max_track_err, track);
    }
    // --set diag_contacts=N: every N ticks, per sole sphere: plant force, commanded force and
    // horizontal travel of the centre since the last tick it was printed (stderr)
    if (diag_contacts > 0 && k % diag_contacts == 0) {
      thread_local std::vector<Eigen::Vector2d> last(8, Eigen::Vector2d::Zero());
      const auto& pc = plant.contacts();
      std::fprintf(stderr, "t=%.3f\n", t);
      for (int c = 0; c < 8 && c < int(pc.size()); ++c) {
        const Eigen::Vector2d xy = pc[c].center_W.head<2>();
        std::fprintf(stderr, "  %d plant f=(% 7.2f % 7.2f % 7.2f) cmd f=(% 7.2f % 7.2f % 7.2f) dxy=(% .3f % .3f) mm z=%.2f mm\n",
                     c, pc[c].force_W.x(), pc[c].force_W.y(), pc[c].force_W.z(), out.f[3 * c], out.f[3 * c + 1],
                     out.f[3 * c + 2], 1e3 * (xy - last[c]).x(), 1e3 * (xy - last[c]).y(),
                     1e3 * (pc[c].center_W.z() - pc[c].radius));
        last[c] = xy;
      }
    }
    r->max_tilt = std::max(r->max_tilt, tilt(*d));
    if (d->p_WF[OpFrame::pelvis].z() < 0.45 || tilt(*d) > 0.6) fell = true;
    if (csv) {
      double fzl = 0, fzr = 0, fzlc = 0, fzrc = 0;
      const auto& pc = plant.contacts();
      for (size_t i = 0; i < pc.size(); ++i) (i < pc.size() / 2 ? fzl : fzr) += pc[i].force_W.z();
      for (int c = 0; c < 8; ++c) (c < 4 ? fzlc : fzrc) += out.f[3 * c + 2];
      std::fprintf(csv,
                   "%.4f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.3f,%.3f,%.3f,%.3f,%.4f,%.6f,%.2f,%d,%d,%.6f,"
                   "%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.2f,%.2f,%.5f,%.4g,%.6f,%.6f,%.6f,%d,%.2f,%.3g,%.3g\n",
                   t, d->com.x(), d->com.y(), d->com.z(), ctrl->com.c_ref.x(), ctrl->com.c_ref.y(),
                   ctrl->com.c_ref.z(), d->p_WF[OpFrame::pelvis].z(), fzl, fzr, fzlc, fzrc, tau_ratio,
                   plant.maxFootSlip(), times.back(), int(out.status), out.qp_iterations, std::max(0.0, track),
                   out.tau[0], out.tau[1], out.tau[2], out.tau[3], out.tau[4], out.tau[5],
                   push_on ? push_f.x() : 0.0, push_on ? push_f.y() : 0.0, tilt(*d), out.qp_objective,
                   in.com.x(), in.com.y(), in.com.z(), int(out.qp_status), cpu_times.back(),
                   double(out.qp_primal_residual), double(out.qp_dual_residual));
    }
    if (fell) break;
    simbody::VecX tau = out.tau;
    faults.applyPlant(k, &plant);
    plant.step(tau, dt);
  }
  if (csv) std::fclose(csv);
  if (!record_path.empty()) {
    FILE* f = std::fopen(record_path.c_str(), "wb");
    const std::int64_t per = sizeof(keel::timing::G1RecordedTick) / sizeof(double), n = std::int64_t(recording.size());
    const bool ok = f && std::fwrite(keel::timing::kRecordingMagic, 1, 8, f) == 8 && std::fwrite(&per, 8, 1, f) == 1 &&
                    std::fwrite(&n, 8, 1, f) == 1 &&
                    std::fwrite(recording.data(), sizeof(keel::timing::G1RecordedTick), recording.size(), f) ==
                        recording.size();
    if (f) std::fclose(f);
    if (!ok) std::fprintf(stderr, "keel-sim: cannot write %s\n", record_path.c_str());
  }
  {
    char buf[160];
    std::snprintf(buf, sizeof buf, ",\"max_friction_excess_N\":%.3g,\"max_unilateral_excess_N\":%.3g", fric_excess,
                  uni_excess);
    r->extra += buf;
  }
  if (fctrl) {
    char buf[160];
    std::snprintf(buf, sizeof buf, ",\"float_dtau_max\":%.4g,\"float_status_differs\":%d", float_dtau_max,
                  float_status_differs);
    r->extra += buf;
  }
  r->duration = r->ticks * dt;
  r->survived = !fell && r->ticks == ticks;
  r->max_slip = plant.maxFootSlip();
  percentiles(times, r);
  {
    Result c;
    percentiles(cpu_times, &c);
    char buf[160];
    std::snprintf(buf, sizeof buf, ",\"tick_cpu_us\":{\"median\":%.1f,\"p99\":%.1f,\"max\":%.1f}", c.t_median_us,
                  c.t_p99_us, c.t_max_us);
    r->extra += buf;
  }
  const bool no_viol = r->viol_torque == 0 && r->viol_friction == 0 && r->viol_unilateral == 0 &&
                       r->viol_cop == 0 && r->clamped == 0;
  r->pass = r->survived && no_viol && r->max_com_err <= sc.max_com_err && r->max_slip <= sc.max_slip &&
            r->max_track_err <= sc.max_track_err && r->fallback_ticks == 0;
  faults.finish(r);  // with a fault: the fault's criteria replace the scenario's
  if (!plot_path.empty() && !csv_path.empty()) writePlot(csv_path, plot_path, name);
  return true;
}

int runShowcase(const Settings& s) {
  const std::string dir = s.str("out", "keel-sim-showcase");
  std::system(("mkdir -p '" + dir + "'").c_str());
  const bool plot = std::system("command -v gnuplot >/dev/null 2>&1") == 0;
  std::vector<Result> results;
  auto run = [&](const std::string& name, const Settings& set, const std::string& tag) {
    Result r;
    const std::string csv = dir + "/" + tag + ".csv";
    runScenario(name, set, csv, plot ? dir + "/" + tag + ".png" : "", &r);
    std::printf("%s\n", toJson(r).c_str());
    std::fflush(stdout);
    results.push_back(r);
    return r;
  };
  Settings base = s;
  base.values.erase("out");
  run("stand", base, "stand");
  // push search per direction: bisection on the impulse in [0, 2.5 bound], predicate "survived"
  struct PushRow {
    double dir, bound, survived, pass80;
    long fallback_at_best;
  };
  const int steps = int(s.get("push_steps", 5));
  // The 80 % pushes and the other scenarios are timed, so they run one at a time (the other
  // core idle, as in the timing benches); the bisections are not timed (only "survived" is
  // used) and run afterwards, one direction per worker thread (--set jobs=N, default: the
  // number of cores). Every run is deterministic and independent of the others (own plant,
  // own controller, no shared state), so the results do not depend on the number of workers.
  std::vector<Settings> push_set;  // per direction: the 80 % push, which the bisection varies
  std::vector<Result> r80s;
  for (int d = 0; d < 360; d += 45) {
    Settings ps = base;
    ps.values["dir"] = std::to_string(d);
    ps.values["fraction"] = "0.8";
    r80s.push_back(run("push", ps, "push_" + std::to_string(d) + "_80pct"));
    push_set.push_back(ps);
  }
  run("squat", base, "squat");
  run("single_leg", base, "single_leg");
  run("swing_circle", base, "swing_circle");
  run("hand_reach", base, "hand_reach");
  Settings ms = base;
  run("mismatch", ms, "mismatch_0");

  std::vector<PushRow> pushes(r80s.size());
  auto bisect = [&](size_t i) {
    const Result& r80 = r80s[i];
    Settings ps = push_set[i];
    double lo = r80.survived ? r80.push_impulse : 0, hi = r80.survived ? 2.5 * r80.push_bound : r80.push_impulse;
    long fb = r80.survived ? r80.fallback_ticks : 0;
    for (int k = 0; k < steps; ++k) {
      const double mid = 0.5 * (lo + hi);
      ps.values["impulse"] = std::to_string(mid);
      Result r;
      runScenario("push", ps, "", "", &r);
      if (r.survived) {
        lo = mid;
        fb = r.fallback_ticks;
      } else {
        hi = mid;
      }
    }
    pushes[i] = {r80.push_dir_deg, r80.push_bound, lo, r80.pass ? 1.0 : 0.0, fb};
  };
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = std::clamp(int(s.get("jobs", cores)), 1, int(pushes.size()));
  std::atomic<size_t> next{0};
  std::vector<std::exception_ptr> errors(static_cast<size_t>(jobs));
  auto worker = [&](int w) {
    try {
      for (size_t i; (i = next++) < pushes.size();) bisect(i);
    } catch (...) {
      errors[size_t(w)] = std::current_exception();
      next = pushes.size();  // the others stop after their current direction
    }
  };
  std::vector<std::thread> pool;
  for (int w = 1; w < jobs; ++w) pool.emplace_back(worker, w);
  worker(0);
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);

  std::printf("\n%-14s %-5s %-8s %9s %9s %9s %9s %6s %6s %8s %8s %8s\n", "scenario", "pass", "survived",
              "com_mm", "tilt_deg", "slip_mm", "track_mm", "viol", "fallbk", "med_us", "p99_us", "max_us");
  for (const Result& r : results) {
    const long viol = r.viol_torque + r.viol_friction + r.viol_unilateral + r.viol_cop + r.clamped;
    char name[40];
    std::snprintf(name, sizeof name, "%s", r.has_push ? (r.scenario + "@" + std::to_string(int(r.push_dir_deg))).c_str()
                                                      : r.scenario.c_str());
    std::printf("%-14s %-5s %-8s %9.2f %9.2f %9.2f %9.2f %6ld %6ld %8.1f %8.1f %8.1f\n", name, r.pass ? "yes" : "NO",
                r.survived ? "yes" : "NO", 1e3 * r.max_com_err, r.max_tilt * 180 / M_PI, 1e3 * r.max_slip,
                1e3 * r.max_track_err, viol, r.fallback_ticks, r.t_median_us, r.t_p99_us, r.t_max_us);
  }
  std::printf("\n%-8s %12s %16s %10s %12s %10s\n", "push dir", "LIP bound Ns", "largest survived", "ratio",
              "80% passes", "fallbacks");
  for (const PushRow& p : pushes)
    std::printf("%-8.0f %12.2f %16.2f %10.2f %12s %10ld\n", p.dir, p.bound, p.survived, p.survived / p.bound,
                p.pass80 > 0 ? "yes" : "NO", p.fallback_at_best);
  std::printf("\nCSV%s in %s/ (tick_us: controller wall time per tick, CLOCK_MONOTONIC)\n", plot ? " and PNG" : "",
              dir.c_str());
  return 0;
}

}  // namespace keel::sim
