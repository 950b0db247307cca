// Fault injection for the keel-sim closed loop (issue 8). Selected with `--set fault=KIND`, timed
// by `fault_time` [s] (start, default 1.0) and `fault_ticks` (duration in 1 kHz ticks); the
// scenario (normally `stand` with a short `duration`) runs unchanged otherwise.
//
//   KIND          what is injected                                           where
//   dropout       the sensed (q, v) frozen at its last value for fault_ticks    sensing
//   nan / inf     q of joint `fault_joint` (default 3, left knee) := NaN / +Inf  sensing
//   quat          sensed quaternion × (1 + fault_value) (default 0.01)           sensing
//   contact_loss  right foot pulled up by a plant-side vertical force at the     plant
//                 ankle-roll link origin: a PD on the foot's height to +fault_value
//                 (default 0.01 m) above its start, capped at fault_force (600 N)
//   late_contact  the same plant-side hold of the right foot at +fault_value above its start
//                 height, meant for the touch-down of `--scenario single_leg`: with fault_time
//                 at the scheduled touch-down (tTouch, 5.06 s with hold=1) the controller
//                 ramps the foot's contact up while the foot is still held in the air for
//                 fault_ticks (the ground arrives late). The schedule is open loop (it does
//                 not wait for the contact), so the weight shift back starts 0.2 s after
//                 tTouch whether or not the foot is down.                           plant
//   torque_half   torque_limits.scale := fault_value (default 0.5)              controller
//   friction      plant μs = fault_value (default 0.3), μd = 0.8 μs; the controller keeps
//                 its μ = 0.7; from t = 0 (the whole run)                     plant
//   noise_delay   Gaussian noise σ_q = noise_q, σ_v = noise_v (defaults 1e-4, 1e-2) and one
//                 tick of delay, the whole run (the scenario's own options)     sensing
//   mass          every link's mass (and inertia) × (1 + fault_value) (default +0.2) in the
//                 plant only; the controller keeps the nominal model           plant
//   qp_cap        the QP stopped at its iteration cap for fault_ticks (default 100): the
//                 solver runs with max_iter = 0 and no warm start and its status is reported
//                 as iteration_limit (FaultableSolver, faultable_solver.hpp). Forced, because in the stand the
//                 real solver needs 0 GI iterations (the equality-constrained minimum already
//                 satisfies every inequality), so no run-time cap can make it fail there.
//                 The controller's reaction (kQpFailed → fallback law) is what is tested.  controller
//
// Every tick the injector checks, independently of the controller: τ finite and
// |τ_j| ≤ s·τ_max,j + 1e-6 with s the scale in force (also on fallback ticks), and collects
// the statuses the controller returned during the fault window and after it. Pass criteria
// (`criteria` in the JSON): the robot survived, no torque violation, no NaN, the expected
// status reported during the window (per kind; none for the plant-side faults, which the
// controller cannot observe), and kOk again within `recover_ticks` (default 5) after the window.
#pragma once

#include <Eigen/Core>
#include <keel/qp/solver.hpp>
#include <string>
#include <vector>

#include "faultable_solver.hpp"
#include "keel_sim/plant.hpp"
#include "keel_sim/scenarios.hpp"

namespace keel::sim {

/// The forced-cap solver of keel-sim's controller (host_tests/common/controllers/faultable_solver.hpp).
using keel::test::FaultableSolver;
using keel::test::QpFault;

class FaultInjector {
 public:
  /// nj joints with effort limits effort[nj] [N·m].
  FaultInjector(const Settings& s, int nj, const double* effort);
  bool enabled() const { return kind_ != "none"; }
  const std::string& kind() const { return kind_; }

  /// Plant-side options: friction, mass mismatch.
  void configurePlant(PlantOptions* po) const;
  /// Noise / delay for noise_delay (values to use for the scenario's own noise options).
  double noiseQ(double dflt) const;
  double noiseV(double dflt) const;
  bool delay(bool dflt) const;
  /// Stale-input detection threshold to configure on the controller (< 0: off).
  int maxStaleTicks() const { return max_stale_ticks_; }

  /// Controller knobs for tick k: torque-limit scale and QP iteration cap / warm start.
  struct Knobs {
    double torque_scale = 1;
    bool force_qp_cap = false;  ///< QpFault::force_cap for this tick
  };
  Knobs knobs(long k) const;
  /// Corrupts the sensed state of tick k in place (after the scenario's own noise/delay).
  void corruptSensing(long k, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> v);
  /// Plant-side forces before the plant step of tick k.
  void applyPlant(long k, Plant* plant);

  /// What the controller returned at tick k (status and qp status as their integer codes).
  void observe(long k, int status, const char* status_name, int qp_status, int stale_ticks,
               bool limits_changed, const double* tau, double torque_scale_in_force);
  /// Completes the result: pass/fail, criteria and the fault's JSON members.
  void finish(Result* r) const;

 private:
  bool inWindow(long k) const { return k >= k0_ && k < k0_ + n_; }
  std::string kind_ = "none";
  long k0_ = 1000, n_ = 10;
  int joint_ = 3, nj_;
  double value_ = 0, force_cap_ = 600;
  int recover_ticks_ = 5, max_stale_ticks_ = 10;
  std::vector<double> effort_;
  Eigen::VectorXd q_hold_, v_hold_;
  // contact loss: foot height bookkeeping
  double z0_ = 0, z_prev_ = 0, max_rise_ = 0, max_force_ = 0;
  bool have_z0_ = false;
  // observations
  long viol_torque_ = 0, non_finite_ = 0, window_ticks_ = 0, window_expected_ = 0, window_ok_ = 0;
  long after_fallback_ = 0, recover_tick_ = -1, limits_changed_ticks_ = 0, max_stale_seen_ = 0;
  double max_tau_ratio_ = 0;
  std::string window_statuses_;  ///< distinct status names seen in the window
  std::string expected_;         ///< status name expected during the window ("" none)
  long last_window_k_ = -1;
};

}  // namespace keel::sim
