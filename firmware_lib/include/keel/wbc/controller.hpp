// One control tick of the whole-body controller:
//
//   validate input → Robot::update(data, q, v) → contact estimate (contact_estimator.hpp) →
//   tasks and constraints write rows (rows.hpp) → the formulation policy (FormulationT: weighted,
//   hierarchical, WBIC, WBLC, momentum-based; formulations/traits.hpp) turns them into (v̇, f)
//   with its QP(s) → τ by inverse dynamics → status.
//
// Inverse dynamics (the actuated rows of M v̇ + h = Sᵀτ + J_cᵀ f; Featherstone RBDA eq. 9.13):
//   τ = M_j v̇ + h_j − J_c,jᵀ f.
// The torque limits are QP constraints, so τ is within them up to the solver's tolerance; the
// controller still checks, clamps if |τ_j| > τ_max,j + torque_tolerance and reports it
// (torque_clamped, torque_excess) — this should never happen.
//
// Fallback (any status but kOk; documented contract, tested in host_tests/wbc):
//   τ_k = α^k τ_last − D q̇_j,     α = exp(−dt / fallback_decay_time),
// τ_last the last torque of a successful tick (the decaying part is kept separately, so the damping
// term does not accumulate), D = fallback_damping [N·m·s/rad], joints with a non-finite q̇ get no
// damping, and the result is clamped to ±τ_max. It is always finite. A successful tick resets it.
//
// Input checks, in order: dt, q, v finite (kNonFiniteInput); | ‖quat‖ − 1 | ≤ quaternion_tolerance
// (kBadQuaternion; within tolerance the quaternion is normalised before use); every joint within
// [lower − joint_limit_fault, upper + joint_limit_fault] (kJointOutOfLimits: a reading that far
// out is a sensor or calibration fault, not a pushed joint); every task reference and gain finite
// (kBadReference); torque_limits.scale finite and in (0, 1] (kBadLimits); then, when
// max_stale_ticks ≥ 0, (q, v) bitwise equal to the previous tick's for more than max_stale_ticks
// consecutive ticks (kStaleInput: a frozen sensor or a dropped packet repeated by the driver; a
// real sensor's noise makes two identical readings of a moving robot practically impossible).
//
// Run-time torque limits: τ_max,j(t) = s·τ_max,j with s = torque_limits.scale ∈ (0, 1] (e.g. a
// thermal derating). The QP rows, the inverse-dynamics check and the fallback clamp all use s·τ_max;
// output.torque_limit_scale is the s in force and output.limits_changed flags the tick s changed.
// An invalid s (NaN, ≤ 0, > 1) gives kBadLimits and the fallback clamps with the last valid s.
//
// Joints measured slightly outside their limits (the plant can push a joint past its URDF range)
// are not a fault: the tick goes on (status kOk), the output reports it (joints_outside_limits,
// joint_limit_excess, joint_limit_warning when the excess passes joint_limit_tolerance), and the
// joint-limit rows (constraints/joint_limits.hpp) clamp the measured position into the range, so
// they only ask the joint to stop moving further out and let it come back.
//
// The contact ramps advance by dt at the end of every tick (also in fallback: time passes).
//
// Every formulation policy gets the same inputs (the rows of this tick, the contacts, the
// regularisation and QP settings) and the same failure policy: its status (kAssemblyOverflow,
// kQpFailed, kNonFiniteSolution, kNonFiniteModel, kProjectionFailed) sends the tick to the
// fallback above, and the inverse-dynamics clamp to s·τ_max applies to its (v̇, f) whether or not
// it has torque rows.
#pragma once

#include <cmath>

#include <keel/conventions.hpp>
#include <keel/qp/types.hpp>

#include "keel/math/exp.hpp"
#include "keel/wbc/common.hpp"
#include "keel/wbc/constraints/contact_no_slip.hpp"
#include "keel/wbc/constraints/cop.hpp"
#include "keel/wbc/constraints/floating_base_dynamics.hpp"
#include "keel/wbc/constraints/friction_cone.hpp"
#include "keel/wbc/constraints/friction_pyramid.hpp"
#include "keel/wbc/constraints/held_forces.hpp"
#include "keel/wbc/constraints/joint_limits.hpp"
#include "keel/wbc/constraints/torque_limits.hpp"
#include "keel/wbc/contact/contact_estimator.hpp"
#include "keel/wbc/contact/contact_set.hpp"
#include "keel/wbc/formulations/traits.hpp"
#include "keel/wbc/formulations/weighted_policy.hpp"
#include "keel/wbc/robot_traits.hpp"
#include "keel/wbc/rows.hpp"
#include "keel/wbc/status.hpp"
#include "keel/wbc/tasks/centroidal_momentum.hpp"
#include "keel/wbc/tasks/com.hpp"
#include "keel/wbc/tasks/frame.hpp"
#include "keel/wbc/tasks/posture.hpp"
#include "keel/wbc/tasks/regularisation.hpp"

namespace keel::wbc {

/// qp::Settings{} with the range-space cold search.
inline keel::qp::Settings rangeSpaceQpSettings() {
  keel::qp::Settings s;
  s.cold_form = keel::qp::ColdForm::kRangeSpace;
  return s;
}

/// The controller's QP iteration cap (per QP solve), chosen from the 1 ms deadline. The tick's
/// worst case is T_max(cap) = F + cap·c + E instructions (host_tests/timing/README.md §3: F the
/// tick with the QP capped at 0, c one GI iteration, E the last iteration and the inverse
/// dynamics; measured by the callgrind gate, c on the working sets of a tick that runs to the
/// cap). At 50 it is 2.04 M (x86-64 with AVX2), 2.72 M (x86-64 without AVX2) and 2.67 M
/// (aarch64): within the gate's deadline budget of 3.0 M instructions, 1 ms at 3 instructions/ns
/// (instruction_budgets.txt `deadline_tmax`, checked in CI; the bound is the gated controller's,
/// pyramid friction rows). A real tick at the cap costs 1.38 M instructions (AVX2) and takes
/// 104 µs median, 172 µs p99.9 back to back here (keel_g1_tick_bench capped). The most iterations any
/// closed-loop tick of the keel-sim scenarios needs is 33 (an 80 % push, float controller), of
/// the synthetic gate sequence 25 (a touch-down). More is needed only far from closed-loop
/// operation: a new random state and reference every tick (G1Stance.PerturbedTicks…, up to 48,
/// 63 with the 4-edge cone) or a certificate of infeasibility (up to 117). A tick that reaches
/// the cap reports kQpFailed (QP kIterationLimit) and takes the fallback, as an infeasible one
/// does; the solver keeps the best iterate's working set as the next tick's warm start, so the
/// search goes on from there (tested: keel_fault_qp_cap_100ms and keel_sim_push_*_qp_cap_5,
/// host_tests/sim). The library default (qp::Settings::max_iter = 500) bounds a tick at 8.6 M
/// instructions: several ms here.
inline constexpr int kControllerQpIterationCap = 50;

/// Controller::qp_settings' default: the range-space cold search and the deadline-derived
/// iteration cap kControllerQpIterationCap.
inline keel::qp::Settings controllerQpSettings() {
  keel::qp::Settings s = rangeSpaceQpSettings();
  s.max_iter = kControllerQpIterationCap;
  return s;
}

/// Robot: traits (robot_traits.hpp). SolverT<S, N, NEq, NIn>: a QP solver type with
/// `qp::Status solve(const qp::Problem<S,N,NEq,NIn>&, const qp::Settings&, qp::Result<S,N,NEq,NIn>&)`.
/// ForceModel: DirectForce (pyramid rows) or EdgeCone<m>. Clock: timing hook (status.hpp).
/// FormulationT<Traits>: the formulation policy (formulations/traits.hpp), WeightedPolicy by default.
template <class Robot, template <typename, int, int, int> class SolverT, class ForceModel = DirectForce,
          typename S = double, class Clock = NullClock, int NFrameTasks = 6,
          template <class> class FormulationT = WeightedPolicy>
class Controller {
 public:
  using Sizes = WbcSizes<Robot, ForceModel>;
  static constexpr int kNq = Robot::kNq, kNv = Robot::kNv, kNj = Robot::kNj;
  static constexpr int kNc = Sizes::kNc, kNg = Sizes::kNg, kNf = 3 * kNc;
  static constexpr int kNumFrameTasks = NFrameTasks;
  using Scalar = S;
  static_assert(kNv == kNj + 6, "floating-base robots only");
  using Traits = FormulationTraits<Robot, SolverT, ForceModel, S, Clock, NFrameTasks>;
  using Formulation = FormulationT<Traits>;
  using Rows = WbcRows<S, kNv, kNc, kNg, NFrameTasks>;
  using Data = typename Robot::template Data<S>;
  using ConfigVector = Eigen::Matrix<S, kNq, 1>;
  using TangentVector = Eigen::Matrix<S, kNv, 1>;
  using JointVector = Eigen::Matrix<S, kNj, 1>;
  using Output = ControllerOutput<S, kNv, kNj, kNc>;

  // --- parameters --------------------------------------------------------------------------
  S dt = S(1e-3);                       ///< control period [s]
  S quaternion_tolerance = S(1e-3);     ///< accepted | ‖quat‖ − 1 |
  S joint_limit_tolerance = S(0.02);    ///< excursion beyond the URDF limits reported as a warning [rad]
  S joint_limit_fault = S(0.2);         ///< excursion beyond the URDF limits that is a fault (fallback) [rad]
  S torque_tolerance = S(1e-6);         ///< |τ| − τ_max above this is clamped and reported [N·m]
  S fallback_decay_time = S(0.1);       ///< time constant of the fallback torque decay [s]
  /// Consecutive bitwise-identical (q, v) ticks tolerated before kStaleInput (the first repeat is
  /// stale tick 1); < 0 disables the check (the default: a noiseless simulation may repeat).
  int max_stale_ticks = -1;
  JointVector fallback_damping = JointVector::Constant(S(1));  ///< D [N·m·s/rad]
  /// The QP's settings (controllerQpSettings()): the library's defaults but
  ///  * the range-space cold search (qp::ColdForm::kRangeSpace). The controller's solves are
  ///    warm-started tick after tick; its cold ones (start-up, a warm start that failed, the
  ///    forced-cap tick of the instruction budgets, host_tests/timing) take ≈ 17 GI steps, where
  ///    the J form's larger fixed cost is not paid back (solver.hpp (10)), and the committed tick
  ///    budgets are for this form;
  ///  * the iteration cap kControllerQpIterationCap (50, from the 1 ms deadline) instead of 500.
  keel::qp::Settings qp_settings = controllerQpSettings();

  // --- contacts, tasks, constraints (public: configure and set references directly) --------
  ContactSet<S, kNc, kNg> contacts;
  ContactEstimator<S, kNc, kNg> contact_estimator;  ///< off by default (needs the ground height)
  CentroidalMomentumTask<S, kNv, kNf> momentum;
  ComTask<S, kNv, kNf> com;
  FrameTask<S, kNv, kNf> frames[NFrameTasks];  ///< base/torso orientation, feet, hands …
  PostureTask<S, kNv, kNf> posture;
  RegularisationTask<S> regularisation;
  FloatingBaseDynamicsConstraint<S, kNv, kNc> dynamics;
  ContactNoSlipConstraint<S, kNv, kNc, kNg> no_slip;
  FrictionPyramidConstraint<S, kNv, kNc> friction;
  TorqueLimitConstraint<S, kNv, kNc> torque_limits;
  CopConstraint<S, kNv, kNc> cop;
  JointLimitConstraint<S, kNv, kNc> joint_limits;

  // --- state visible to tests and logs ------------------------------------------------------
  Data data;
  Rows rows;                ///< this tick's task and constraint rows (rows.hpp)
  Formulation formulation;  ///< the policy, its QP(s) and their results

  Controller() {
    Robot::configureContacts(contacts);
    momentum.enabled = false;
    momentum.mass = S(Robot::kTotalMass);
    tau_decay_.setZero();
  }

  /// One tick. q: configuration (kNq), v: generalised velocity (kNv). Returns the output record
  /// (owned by the controller, valid until the next tick).
  const Output& tick(const ConfigVector& q, const TangentVector& v);

  const Output& output() const { return out_; }

  /// Torque of the joint-space inverse dynamics for a given v̇ and force vector (kNf), using the
  /// current data: τ = M_j v̇ + h_j − J_c,jᵀ f.
  JointVector inverseDynamicsTorque(const TangentVector& vdot, const Eigen::Matrix<S, kNf, 1>& f) const {
    JointVector tau = data.M.template bottomRows<kNj>() * vdot + data.nle.template tail<kNj>();
    for (int c = 0; c < kNc; ++c)
      tau.noalias() -= data.J[contacts.contact_frame[c]].template block<3, kNj>(0, 6).transpose() *
                       f.template segment<3>(3 * c);
    return tau;
  }

  /// Lift-off of contact group g, each point's ramp starting from its last solved normal force
  /// (so the cap binds at once and the load decreases linearly over ramp_time); after a fallback
  /// tick the ramps start from F0 instead (contact_point.hpp).
  void liftOffGroup(int g) {
    for (int c = 0; c < kNc; ++c) {
      if (contacts.group_of[c] != g) continue;
      const S fn = contacts.contact[c].params.R_WC.col(2).dot(out_.f.template segment<3>(3 * c));
      contacts.contact[c].liftOff(out_.fallback ? S(-1) : (fn > S(0) ? fn : S(0)));
    }
  }

  /// Reset the fallback's decaying torque (e.g. after the robot was lifted).
  void resetFallback(const JointVector& tau = JointVector::Zero()) { tau_decay_ = tau; }

 private:
  ControllerStatus validate(const ConfigVector& q, const TangentVector& v) {
    if (!std::isfinite(dt) || !(dt > S(0)) || !allFinite(q) || !allFinite(v))
      return ControllerStatus::kNonFiniteInput;
    const S qn = q.template segment<4>(FloatingBaseLayout::kQuat).norm();
    if (!(std::abs(qn - S(1)) <= quaternion_tolerance)) return ControllerStatus::kBadQuaternion;
    int outside = 0;
    S excess = S(0);
    for (int j = 0; j < kNj; ++j) {
      const S qj = q[FloatingBaseLayout::kJointQ + j];
      const S lo = S(Robot::kPosLower[j]), hi = S(Robot::kPosUpper[j]);
      const S e = qj > hi ? qj - hi : (qj < lo ? lo - qj : S(0));
      if (e > S(0)) ++outside;
      if (e > excess) excess = e;
    }
    out_.joints_outside_limits = outside;
    out_.joint_limit_excess = excess;
    out_.joint_limit_warning = excess > joint_limit_tolerance;
    if (!(excess <= joint_limit_fault)) return ControllerStatus::kJointOutOfLimits;
    bool ok = momentum.referencesFinite() && com.referencesFinite() && posture.referencesFinite() &&
              allFinite(com.kp) && allFinite(com.kd) && allFinite(com.weight) &&
              allFinite(posture.kp) && allFinite(posture.kd) && allFinite(posture.weight) &&
              std::isfinite(regularisation.weight_vdot) && std::isfinite(regularisation.weight_force);
    for (int k = 0; k < NFrameTasks; ++k)
      if (frames[k].enabled)
        ok = ok && frames[k].referencesFinite() && allFinite(frames[k].kp) && allFinite(frames[k].kd) &&
             allFinite(frames[k].kr) && allFinite(frames[k].kw);
    return ok ? ControllerStatus::kOk : ControllerStatus::kBadReference;
  }

  /// Every enabled task and every constraint writes its rows (the policy consumes them).
  void writeRows(const ConfigVector& q, const TangentVector& v) {
    Rows& R = rows;
    R.has_momentum = momentum.enabled;
    if (R.has_momentum) momentum.write(data, v, R.momentum);
    R.has_com = com.enabled;
    if (R.has_com) com.write(data, v, R.com);
    for (int k = 0; k < NFrameTasks; ++k) {
      R.has_frame[k] = frames[k].enabled;
      if (R.has_frame[k]) frames[k].write(data, v, R.frame[k]);
    }
    R.has_posture = posture.enabled;
    if (R.has_posture) posture.write(q.template tail<kNj>(), v.template tail<kNj>(), R.posture);
    dynamics.write(data, contacts.contact_frame, R.dynamics);
    no_slip.write(data, v, contacts, R.no_slip);
    friction.write(contacts, R.friction, !ForceModel::kDirect);
    torque_limits.write(data, contacts.contact_frame, Robot::kEffortLimit, R.torque);
    Eigen::Matrix<S, 3, 1> p_WC[kNc];
    for (int c = 0; c < kNc; ++c) p_WC[c] = data.p_WF[contacts.contact_frame[c]];
    cop.write(contacts, p_WC, R.cop);
    // Points held at zero force leave the rows that couple forces to motion (held_forces.hpp).
    dropHeldForceColumns(contacts, R.dynamics);
    dropHeldForceColumns(contacts, R.torque);
    dropHeldForceColumns(contacts, R.cop);
    joint_limits.write(q.template tail<kNj>(), v.template tail<kNj>(), Robot::kPosLower, Robot::kPosUpper,
                       R.joint_limits);
  }

  void inverseDynamics() {
    JointVector tau = inverseDynamicsTorque(out_.vdot, out_.f);
    S excess = -kInf<S>;
    for (int j = 0; j < kNj; ++j) {
      const S lim = scale_ * S(Robot::kEffortLimit[j]);
      const S e = std::abs(tau[j]) - lim;
      if (e > excess) excess = e;
      if (e > torque_tolerance) {
        tau[j] = tau[j] > S(0) ? lim : -lim;
        out_.torque_clamped = true;
      }
    }
    out_.torque_excess = excess;
    out_.tau = tau;
    tau_decay_ = tau;
  }

  void fallback(const TangentVector& v) {
    const S alpha = keel::math::exp(-dt_safe() / fallback_decay_time);
    tau_decay_ *= alpha;
    for (int j = 0; j < kNj; ++j) {
      const S qd = v[kNv - kNj + j];
      S t = tau_decay_[j] - (std::isfinite(qd) ? fallback_damping[j] * qd : S(0));
      if (!std::isfinite(t)) t = S(0);
      const S lim = scale_ * S(Robot::kEffortLimit[j]);
      out_.tau[j] = t > lim ? lim : (t < -lim ? -lim : t);
    }
  }

  S dt_safe() const { return (std::isfinite(dt) && dt > S(0)) ? dt : S(1e-3); }

  Output out_;
  ConfigVector q_last_ = ConfigVector::Zero();
  TangentVector v_last_ = TangentVector::Zero();
  bool have_last_ = false;
  S scale_ = S(1);  ///< last valid torque_limits.scale
  JointVector tau_decay_;
};

// tick() is defined out of the class body on purpose: it is then not an inline function, so an
// explicit instantiation declaration (`extern template class Controller<…>;`) in a translation unit
// suppresses its instantiation there, and with it the formulation's whole solve path (the bulk of
// the compile time). host_tests/common/g1_controllers.hpp uses this to compile each G1 controller
// once for all the tests instead of once per test file.
template <class Robot, template <typename, int, int, int> class SolverT, class ForceModel, typename S,
          class Clock, int NFrameTasks, template <class> class FormulationT>
auto Controller<Robot, SolverT, ForceModel, S, Clock, NFrameTasks, FormulationT>::tick(const ConfigVector& q,
                                                                                    const TangentVector& v)
    -> const Output& {
  const std::int64_t t0 = Clock::nowNs();
  out_.t_update_ns = out_.t_assemble_ns = out_.t_solve_ns = 0;
  out_.torque_clamped = false;
  out_.torque_excess = S(0);
  out_.qp_iterations = 0;
  out_.joints_outside_limits = 0;
  out_.joint_limit_excess = S(0);
  out_.joint_limit_warning = false;
  // stale input: (q, v) bitwise equal to the previous tick's (a NaN never compares equal)
  const bool same = have_last_ && q == q_last_ && v == v_last_;
  out_.stale_ticks = same ? out_.stale_ticks + 1 : 0;
  q_last_ = q;
  v_last_ = v;
  have_last_ = true;
  // run-time torque-limit scale
  const S s_req = torque_limits.scale;
  const bool s_ok = std::isfinite(s_req) && s_req > S(0) && s_req <= S(1);
  if (s_ok) scale_ = s_req;
  out_.limits_changed = scale_ != out_.torque_limit_scale;
  out_.torque_limit_scale = scale_;
  ControllerStatus st = validate(q, v);
  if (st == ControllerStatus::kOk && !s_ok) st = ControllerStatus::kBadLimits;
  if (st == ControllerStatus::kOk && max_stale_ticks >= 0 && out_.stale_ticks > max_stale_ticks)
    st = ControllerStatus::kStaleInput;
  if (st == ControllerStatus::kOk) {
    ConfigVector qn = q;
    qn.template segment<4>(FloatingBaseLayout::kQuat).normalize();
    Robot::update(data, qn, v);
    const std::int64_t t1 = Clock::nowNs();
    out_.t_update_ns = t1 - t0;
    if (!allFinite(data.M) || !allFinite(data.nle)) st = ControllerStatus::kNonFiniteModel;
    if (st == ControllerStatus::kOk) {
      Eigen::Matrix<S, 3, 1> p_WC[kNc];
      for (int c = 0; c < kNc; ++c) p_WC[c] = data.p_WF[contacts.contact_frame[c]];
      contact_estimator.update(p_WC, contacts);
      writeRows(qn, v);
      st = formulation.solve(*this, v, out_);  // sets t_solve_ns (its solver calls)
    }
    out_.t_assemble_ns = Clock::nowNs() - t1 - out_.t_solve_ns;
  }
  if (st == ControllerStatus::kOk)
    inverseDynamics();
  else
    fallback(v);
  out_.status = st;
  out_.fallback = st != ControllerStatus::kOk;
  contacts.advance(dt);
  out_.t_total_ns = Clock::nowNs() - t0;
  return out_;
}

}  // namespace keel::wbc
