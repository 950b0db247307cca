// One control tick of the whole-body controller:
//
//   validate input → Robot::update(data, q, v) → contact estimate (contact_estimator.hpp) →
//   tasks and constraints write rows →
//   the formulation assembles a keel::qp::Problem → solve → τ by inverse dynamics → status.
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
#include "keel/wbc/constraints/joint_limits.hpp"
#include "keel/wbc/constraints/torque_limits.hpp"
#include "keel/wbc/contact/contact_estimator.hpp"
#include "keel/wbc/contact/contact_set.hpp"
#include "keel/wbc/formulations/weighted.hpp"
#include "keel/wbc/robot_traits.hpp"
#include "keel/wbc/status.hpp"
#include "keel/wbc/tasks/centroidal_momentum.hpp"
#include "keel/wbc/tasks/com.hpp"
#include "keel/wbc/tasks/frame.hpp"
#include "keel/wbc/tasks/posture.hpp"
#include "keel/wbc/tasks/regularisation.hpp"

namespace keel::wbc {

/// Robot: traits (robot_traits.hpp). SolverT<S, N, NEq, NIn>: a QP solver type with
/// `qp::Status solve(const qp::Problem<S,N,NEq,NIn>&, const qp::Settings&, qp::Result<S,N,NEq,NIn>&)`.
/// ForceModel: DirectForce (pyramid rows) or EdgeCone<m>. Clock: timing hook (status.hpp).
template <class Robot, template <typename, int, int, int> class SolverT, class ForceModel = DirectForce,
          typename S = double, class Clock = NullClock, int NFrameTasks = 6>
class Controller {
 public:
  using Sizes = WbcSizes<Robot, ForceModel>;
  static constexpr int kNq = Robot::kNq, kNv = Robot::kNv, kNj = Robot::kNj;
  static constexpr int kNc = Sizes::kNc, kNg = Sizes::kNg, kNf = 3 * kNc;
  static_assert(kNv == kNj + 6, "floating-base robots only");
  using Formulation = WeightedFormulation<S, kNv, kNc, ForceModel, Sizes::kNEqMax, Sizes::kNInMax>;
  static constexpr int kNz = Formulation::kNz;
  using Problem = typename Formulation::Problem;
  using Solver = SolverT<S, kNz, Sizes::kNEqMax, Sizes::kNInMax>;
  using Result = keel::qp::Result<S, kNz, Sizes::kNEqMax, Sizes::kNInMax>;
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
  keel::qp::Settings qp_settings;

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
  Formulation formulation;
  Problem problem;
  Result result;
  Solver solver;

  Controller() {
    Robot::configureContacts(contacts);
    momentum.enabled = false;
    momentum.mass = S(Robot::kTotalMass);
    tau_decay_.setZero();
    for (int c = 0; c < kNc; ++c) cone_mu_[c] = S(-1);
  }

  /// One tick. q: configuration (kNq), v: generalised velocity (kNv). Returns the output record
  /// (owned by the controller, valid until the next tick).
  const Output& tick(const ConfigVector& q, const TangentVector& v) {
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
        st = assemble(qn, v);
      }
      const std::int64_t t2 = Clock::nowNs();
      out_.t_assemble_ns = t2 - t1;
      if (st == ControllerStatus::kOk) {
        out_.qp_status = solver.solve(problem, qp_settings, result);
        out_.t_solve_ns = Clock::nowNs() - t2;
        out_.qp_iterations = result.iterations;
        out_.qp_primal_residual = result.primal_residual;
        out_.qp_dual_residual = result.dual_residual;
        out_.qp_objective = result.objective;
        if (out_.qp_status != keel::qp::Status::kOptimal)
          st = ControllerStatus::kQpFailed;
        else if (!allFinite(result.z.head(problem.n)))
          st = ControllerStatus::kNonFiniteSolution;
      }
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

  ControllerStatus assemble(const ConfigVector& q, const TangentVector& v) {
    if (!ForceModel::kDirect)
      for (int c = 0; c < kNc; ++c) {
        const ContactParams<S>& p = contacts.contact[c].params;
        if (p.mu != cone_mu_[c] || !(p.R_WC == cone_R_[c])) {
          formulation.setConeEdges(c, p.mu, p.R_WC);
          cone_mu_[c] = p.mu;
          cone_R_[c] = p.R_WC;
        }
      }
    Problem& P = problem;
    formulation.begin(P);
    if (momentum.enabled) {
      momentum.write(data, v, rows_momentum_);
      formulation.addTask(rows_momentum_, P);
    }
    if (com.enabled) {
      com.write(data, v, rows_com_);
      formulation.addTask(rows_com_, P);
    }
    for (int k = 0; k < NFrameTasks; ++k)
      if (frames[k].enabled) {
        frames[k].write(data, v, rows_frame_);
        formulation.addTask(rows_frame_, P);
      }
    if (posture.enabled) {
      posture.write(q.template tail<kNj>(), v.template tail<kNj>(), rows_posture_);
      formulation.addTask(rows_posture_, P);
    }
    formulation.addRegularisation(regularisation.weight_vdot, regularisation.weight_force, P);

    bool ok = true;
    dynamics.write(data, contacts.contact_frame, rows_dynamics_);
    ok = ok && formulation.addEquality(rows_dynamics_, P);
    no_slip.write(data, v, contacts, rows_no_slip_);
    ok = ok && formulation.addEquality(rows_no_slip_, P);
    friction.write(contacts, rows_friction_, !ForceModel::kDirect);
    ok = ok && formulation.addInequality(rows_friction_, P);
    torque_limits.write(data, contacts.contact_frame, Robot::kEffortLimit, rows_torque_);
    ok = ok && formulation.addInequality(rows_torque_, P);
    Eigen::Matrix<S, 3, 1> p_WC[kNc];
    for (int c = 0; c < kNc; ++c) p_WC[c] = data.p_WF[contacts.contact_frame[c]];
    cop.write(contacts, p_WC, rows_cop_);
    ok = ok && formulation.addInequality(rows_cop_, P);
    joint_limits.write(q.template tail<kNj>(), v.template tail<kNj>(), Robot::kPosLower, Robot::kPosUpper,
                       rows_joint_limits_);
    ok = ok && formulation.addInequality(rows_joint_limits_, P);
    formulation.finish(P);
    return ok ? ControllerStatus::kOk : ControllerStatus::kAssemblyOverflow;
  }

  void inverseDynamics() {
    formulation.split(result.z, out_.vdot, out_.f);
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
  S cone_mu_[kNc];
  Eigen::Matrix<S, 3, 3> cone_R_[kNc];
  typename CentroidalMomentumTask<S, kNv, kNf>::Rows rows_momentum_;
  typename ComTask<S, kNv, kNf>::Rows rows_com_;
  typename FrameTask<S, kNv, kNf>::Rows rows_frame_;
  typename PostureTask<S, kNv, kNf>::Rows rows_posture_;
  typename FloatingBaseDynamicsConstraint<S, kNv, kNc>::Rows rows_dynamics_;
  typename ContactNoSlipConstraint<S, kNv, kNc, kNg>::Rows rows_no_slip_;
  typename FrictionPyramidConstraint<S, kNv, kNc>::Rows rows_friction_;
  typename TorqueLimitConstraint<S, kNv, kNc>::Rows rows_torque_;
  typename CopConstraint<S, kNv, kNc>::Rows rows_cop_;
  typename JointLimitConstraint<S, kNv, kNc>::Rows rows_joint_limits_;
};

}  // namespace keel::wbc
