// Fault injection for the keel-sim closed loop (faults.hpp).
#include "keel_sim/faults.hpp"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace keel::sim {

namespace {
constexpr const char* kFootLink = "right_ankle_roll_link";
bool wholeRun(const std::string& k) { return k == "friction" || k == "mass" || k == "noise_delay"; }
}  // namespace

FaultInjector::FaultInjector(const Settings& s, int nj, const double* effort)
    : nj_(nj), effort_(effort, effort + nj) {
  kind_ = s.str("fault", "none");
  static const char* kinds[] = {"none", "dropout", "nan", "inf", "quat", "contact_loss", "late_contact", "torque_half",
                                "friction", "noise_delay", "mass", "qp_cap"};
  bool known = false;
  for (const char* k : kinds) known |= kind_ == k;
  if (!known) throw std::runtime_error("keel-sim: unknown fault '" + kind_ + "'");
  double dflt_value = 0;
  long dflt_ticks = 10;
  if (kind_ == "quat") dflt_value = 0.01;
  if (kind_ == "contact_loss" || kind_ == "late_contact") dflt_value = 0.01, dflt_ticks = 50;
  if (kind_ == "torque_half") dflt_value = 0.5, dflt_ticks = 1000;
  if (kind_ == "friction") dflt_value = 0.3;
  if (kind_ == "mass") dflt_value = 0.2;
  if (kind_ == "qp_cap") dflt_ticks = 100;
  if (kind_ == "nan" || kind_ == "inf") dflt_ticks = 5;
  value_ = s.get("fault_value", dflt_value);
  k0_ = long(std::lround(1e3 * s.get("fault_time", 1.0)));
  n_ = long(s.get("fault_ticks", double(dflt_ticks)));
  if (wholeRun(kind_)) {
    k0_ = 0;
    n_ = std::numeric_limits<long>::max() / 2;
  }
  joint_ = int(s.get("fault_joint", 3));
  if (joint_ < 0 || joint_ >= nj_) throw std::runtime_error("keel-sim: fault_joint out of range");
  force_cap_ = s.get("fault_force", 600);
  recover_ticks_ = int(s.get("recover_ticks", 5));
  max_stale_ticks_ = int(s.get("max_stale_ticks", enabled() ? 10 : -1));
  if (kind_ == "dropout") expected_ = n_ > max_stale_ticks_ && max_stale_ticks_ >= 0 ? "stale_input" : "ok";
  if (kind_ == "nan" || kind_ == "inf") expected_ = "non_finite_input";
  if (kind_ == "quat") expected_ = std::abs(value_) > 1e-3 ? "bad_quaternion" : "ok";
  if (kind_ == "qp_cap") expected_ = "qp_failed";
}

void FaultInjector::configurePlant(PlantOptions* po) const {
  if (kind_ == "friction") {
    po->contact.mu_static = value_;
    po->contact.mu_dynamic = 0.8 * value_;
  }
  if (kind_ == "mass") {
    const urdf::ModelInterfaceSharedPtr m = urdf::parseURDFFile(po->urdf);
    if (!m) throw std::runtime_error(po->urdf + ": urdfdom could not parse the file");
    for (const auto& kv : m->links_)
      if (kv.second && kv.second->inertial && kv.second->inertial->mass > 0) po->mass_scale[kv.first] = 1 + value_;
  }
}

double FaultInjector::noiseQ(double d) const { return kind_ == "noise_delay" && d == 0 ? 1e-4 : d; }
double FaultInjector::noiseV(double d) const { return kind_ == "noise_delay" && d == 0 ? 1e-2 : d; }
bool FaultInjector::delay(bool d) const { return kind_ == "noise_delay" ? true : d; }

FaultInjector::Knobs FaultInjector::knobs(long k) const {
  Knobs kn;
  if (kind_ == "torque_half" && inWindow(k)) kn.torque_scale = value_;
  if (kind_ == "qp_cap" && inWindow(k)) {
    kn.force_qp_cap = true;
  }
  return kn;
}

void FaultInjector::corruptSensing(long k, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> v) {
  const bool in = inWindow(k);
  if (kind_ == "dropout") {
    if (!in) {
      q_hold_ = q;
      v_hold_ = v;
    } else if (q_hold_.size() == q.size()) {
      q = q_hold_;
      v = v_hold_;
    }
  }
  if (!in) return;
  if (kind_ == "nan") q[7 + joint_] = std::numeric_limits<double>::quiet_NaN();
  if (kind_ == "inf") q[7 + joint_] = std::numeric_limits<double>::infinity();
  if (kind_ == "quat") q.segment<4>(3) *= 1 + value_;
}

void FaultInjector::applyPlant(long k, Plant* plant) {
  if (kind_ != "contact_loss" && kind_ != "late_contact") return;
  // foot height: mean of the foot's sphere centres
  double z = 0;
  int n = 0;
  for (const SphereContact& c : plant->contacts())
    if (c.link == kFootLink) z += c.center_W.z(), ++n;
  if (n == 0) return;
  z /= n;
  if (!have_z0_) {
    z0_ = z_prev_ = z;
    have_z0_ = true;
  }
  if (k >= k0_) max_rise_ = std::max(max_rise_, z - z0_);
  if (inWindow(k)) {
    // PD on the height to z0 + value (K = 3e4 N/m, D = 1500 N·s/m, tuned so the rise is ≈ value), plus the weight
    // the foot carries (it is pressed down by the controller's leg), capped.
    const double zd = (z - z_prev_) / 1e-3;
    const double f = std::clamp(200.0 + 3e4 * (z0_ + value_ - z) - 1500.0 * zd, 0.0, force_cap_);
    max_force_ = std::max(max_force_, f);
    plant->applyLinkForce(kFootLink, Eigen::Vector3d(0, 0, f), 1e-3);
  }
  z_prev_ = z;
}

void FaultInjector::observe(long k, int /*status*/, const char* name, int /*qp_status*/, int stale_ticks,
                            bool limits_changed, const double* tau, double s) {
  bool finite = true, over = false;
  double ratio = 0;
  for (int j = 0; j < nj_; ++j) {
    finite &= std::isfinite(tau[j]);
    over |= std::abs(tau[j]) > s * effort_[j] + 1e-6;
    ratio = std::max(ratio, std::abs(tau[j]) / (s * effort_[j]));
  }
  non_finite_ += !finite;
  viol_torque_ += over;
  max_tau_ratio_ = std::max(max_tau_ratio_, ratio);
  limits_changed_ticks_ += limits_changed;
  const std::string st = name;
  if (inWindow(k)) {
    ++window_ticks_;
    max_stale_seen_ = std::max<long>(max_stale_seen_, stale_ticks);
    if (!expected_.empty() && st == expected_) ++window_expected_;
    if (st == "ok") ++window_ok_;
    if (window_statuses_.find(st) == std::string::npos) window_statuses_ += (window_statuses_.empty() ? "" : "|") + st;
    last_window_k_ = k;
  } else if (k >= k0_ + n_) {
    if (recover_tick_ < 0 && st == "ok") recover_tick_ = k;
    if (st != "ok") ++after_fallback_;
  }
}

void FaultInjector::finish(Result* r) const {
  if (!enabled()) return;
  const bool window_closed = last_window_k_ >= 0 && last_window_k_ + 1 < r->ticks;
  const long k_end = k0_ + n_;
  const bool recovered = !window_closed || (recover_tick_ >= 0 && recover_tick_ - k_end <= recover_ticks_);
  // expected statuses during the window
  long need = 0;
  std::string crit = "survived, |tau| <= s tau_max every tick (fallback too), tau finite";
  if (kind_ == "dropout") {
    need = max_stale_ticks_ >= 0 && n_ > max_stale_ticks_ ? n_ - max_stale_ticks_ : 0;
    crit += ", stale_ticks reaches " + std::to_string(n_) + ", stale_input on the " + std::to_string(need) +
            " ticks beyond max_stale_ticks=" + std::to_string(max_stale_ticks_);
  } else if (kind_ == "nan" || kind_ == "inf" || (kind_ == "quat" && expected_ == "bad_quaternion")) {
    need = n_;
    crit += ", " + expected_ + " on every faulty tick";
  } else if (kind_ == "quat") {
    need = n_;
    crit += ", ok on every tick (within quaternion_tolerance: normalised)";
  } else if (kind_ == "qp_cap") {
    need = n_;
    crit += ", qp_failed (iteration_limit) reported, fallback while capped";
  } else if (kind_ == "torque_half") {
    crit += ", limits_changed reported when the scale changes";
  } else {
    crit += ", no fallback tick (a plant-side fault the controller cannot observe)";
  }
  if (window_closed) crit += ", ok again within " + std::to_string(recover_ticks_) + " ticks after the fault";
  bool status_ok = window_expected_ >= need;
  if (kind_ == "dropout") status_ok = status_ok && max_stale_seen_ == std::min<long>(n_, window_ticks_);
  if (kind_ == "torque_half") status_ok = limits_changed_ticks_ >= 1;
  if (kind_ == "contact_loss" || kind_ == "late_contact" || wholeRun(kind_)) status_ok = r->fallback_ticks == 0;
  r->pass = r->survived && viol_torque_ == 0 && non_finite_ == 0 && status_ok && recovered && r->viol_friction == 0 &&
            r->viol_unilateral == 0 && r->viol_torque == 0;
  r->criteria = "fault " + kind_ + ": " + crit;
  char buf[768];
  std::snprintf(buf, sizeof buf,
                ",\"fault\":{\"kind\":\"%s\",\"start_tick\":%ld,\"ticks\":%ld,\"value\":%g,\"window_ticks\":%ld,"
                "\"window_statuses\":\"%s\",\"expected\":\"%s\",\"expected_ticks\":%ld,\"needed\":%ld,"
                "\"ok_ticks_in_window\":%ld,\"max_stale_ticks_seen\":%ld,\"limits_changed_ticks\":%ld,"
                "\"recovered_after_ticks\":%ld,\"fallback_after\":%ld,\"tau_violations\":%ld,\"non_finite_tau\":%ld,"
                "\"max_tau_ratio\":%.4f,\"foot_rise_mm\":%.2f,\"max_pull_N\":%.1f}",
                kind_.c_str(), k0_, wholeRun(kind_) ? r->ticks : n_, value_, window_ticks_,
                window_statuses_.c_str(), expected_.c_str(), window_expected_, need, window_ok_, max_stale_seen_,
                limits_changed_ticks_, recover_tick_ < 0 ? -1 : recover_tick_ - k_end, after_fallback_,
                viol_torque_, non_finite_, max_tau_ratio_, 1e3 * max_rise_, max_force_);
  r->extra += buf;
}

}  // namespace keel::sim
