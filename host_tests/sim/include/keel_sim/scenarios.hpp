// Closed-loop G1 scenarios: the WBC (keel::wbc::Controller with keel::qp) driving the Simbody
// plant (keel::sim::Plant) at 1 kHz, zero-order hold. Used by the keel-sim tool and its CTests.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <keel/qp/types.hpp>

namespace keel::sim {

/// --set key=value parameters. Nothing is silently ignored: get() refuses a value that is not a
/// number (std::invalid_argument naming the key), and every lookup is recorded — in a set shared
/// by all copies, so a scenario's copies count — so that keel-sim can refuse, after the run, a
/// key that no part of the run read (misspelt, or not a key of this scenario): unread().
struct Settings {
  std::map<std::string, std::string> values;
  double get(const std::string& key, double fallback) const;
  std::string str(const std::string& key, const std::string& fallback) const;
  bool has(const std::string& key) const {
    markRead(key);
    return values.count(key) != 0;
  }
  /// The keys of `values` that no copy of these settings has looked up so far.
  std::vector<std::string> unread() const;

 private:
  struct Reads {
    std::mutex m;  // the showcase runs scenarios on several threads
    std::set<std::string> keys;
  };
  void markRead(const std::string& key) const;
  std::shared_ptr<Reads> reads_ = std::make_shared<Reads>();
};

/// --set qp_max_iter=N: the controller's QP iteration cap (qp::Settings::max_iter; without the
/// key the controller's default stands). An N that is not an integer in [0, cap_max] is refused
/// (std::invalid_argument naming the key), as get() refuses a non-number; cap_max is the QP
/// library's default cap (qp::Settings{}.max_iter, 500), the most any keel-sim run is given.
template <class Ctrl>
void applyQpIterationCap(const Settings& s, Ctrl& c) {
  if (!s.has("qp_max_iter")) return;
  const int cap_max = keel::qp::Settings{}.max_iter;
  const double v = s.get("qp_max_iter", 0);
  if (!(v >= 0 && v <= cap_max && v == static_cast<double>(static_cast<int>(v))))
    throw std::invalid_argument("--set qp_max_iter=" + s.str("qp_max_iter", "") + ": not an integer in [0, " +
                                std::to_string(cap_max) + "]");
  c.qp_settings.max_iter = static_cast<int>(v);
}

/// One run's results (printed as one JSON line).
struct Result {
  std::string scenario;
  bool survived = false;
  bool pass = false;               ///< all of the scenario's pass criteria (issue 4) met
  std::string criteria;            ///< the criteria, human readable
  double duration = 0;             ///< simulated time [s]
  double settle = 0;               ///< metrics after this time [s]
  double max_com_err = 0;          ///< max |c − c_ref| after settling, weighted axes [m]
  double max_tilt = 0;             ///< max torso tilt from vertical [rad]
  double max_slip = 0;             ///< max sole-point slip after settling [m]
  double max_track_err = 0;        ///< scenario tracking error (pelvis height, swing foot, hands) [m]
  long ticks = 0, fallback_ticks = 0;
  int qp_iterations_max = 0;       ///< most QP iterations of any tick (all levels for the hierarchical QP)
  long qp_capped_ticks = 0;        ///< ticks whose QP stopped at its iteration cap (kIterationLimit)
  /// Records one tick's QP iterations and whether it stopped at the cap.
  void noteQp(int iterations, bool capped) {
    qp_iterations_max = iterations > qp_iterations_max ? iterations : qp_iterations_max;
    qp_capped_ticks += capped ? 1 : 0;
  }
  long viol_torque = 0, viol_friction = 0, viol_unilateral = 0, viol_cop = 0, clamped = 0;
  double t_median_us = 0, t_p99_us = 0, t_max_us = 0;
  // push
  double push_dir_deg = 0, push_impulse = 0, push_bound = 0;
  bool has_push = false;
  std::string extra;               ///< extra JSON members (already formatted, leading comma)
};

/// Runs a scenario (stand, push, squat, single_leg, swing_circle, hand_reach, mismatch).
/// csv / plot: output files (empty: none). false on an unknown scenario.
bool runScenario(const std::string& name, const Settings& s, const std::string& csv,
                 const std::string& plot, Result* r);

/// Showcase: the scenarios in sequence, push search per direction, results table, CSV/PNG in
/// the folder `out` (default keel-sim-showcase). Returns the process exit code.
int runShowcase(const Settings& s);

std::string toJson(const Result& r);

}  // namespace keel::sim
