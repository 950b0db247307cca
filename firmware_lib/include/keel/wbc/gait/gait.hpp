// Biped gait layer over the whole-body controller (controller.hpp): each tick it turns the time,
// the measured state and a velocity / yaw-rate command into the controller's contact schedule
// (lift-off and touch-down through the contact force ramps, contact_point.hpp) and task references:
//
//   contacts     periodic fixed-timing schedule (contact_schedule.hpp); a foot's lift-off ramp is
//                requested ramp_time + 2 dt before its swing starts, so the foot is unloaded and
//                released when the swing begins; its touch-down (cap ramping up from zero, no-slip on
//                at once) is reported when the swing ends;
//   swing foot   frame task frames[swing_slot[i]] on foot_frame[i] (3-D position for a point foot, 6-D
//                pose with the sole's yaw at the heading for a flat foot) along the swing trajectory
//                (swing_trajectory.hpp) to the footstep of the capture-point rule (footstep_rule.hpp),
//                re-planned every tick from the measured CoM state until the swing phase
//                target_freeze;
//   base         orientation task frames[base_slot]: upright, yaw ψ_ref integrated from the commanded
//                yaw rate, ω_ref = (0, 0, ψ̇_cmd);
//   centroidal   CoM task: height z_ref (weight com_weight_z); horizontally, before the first step the
//                capture point shifts (min-jerk, the CoM following the LIP) over the first stance foot
//                to the periodic offset (footstep_rule.hpp eq. (2)), weight com_weight_xy_stand; while
//                stepping the horizontal
//                CoM is left to foot placement (weight com_weight_xy_walk, default 0: on a point foot
//                the CoM cannot be steered horizontally in single support, c̈ = ω₀²(c − p) + k̇-terms;
//                with a non-zero weight the reference is the LIP's own c̈ with ċ_ref = v_des, so it
//                damps the velocity error without fighting the pendulum).
//
// The same layer drives point feet (TRON1: a contact group is one point) and flat feet (G1: a group
// of four sole points): it only talks to contact groups and op frames (GaitFeet).
//
// Measured state: any generated Data (com, hg = A_G v, p_WF, R_WF) — the controller's own
// c.data (the previous tick's) on a robot, or a fresh update of the current state in simulation.
// No heap, no data-dependent loops (two feet, closed-form schedule and rule).
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "keel/math/atan2.hpp"
#include "keel/math/sincos.hpp"

#include "keel/wbc/contact/contact_point.hpp"
#include "keel/wbc/gait/contact_schedule.hpp"
#include "keel/wbc/gait/footstep_rule.hpp"
#include "keel/wbc/gait/swing_trajectory.hpp"
#include "keel/wbc/tasks/frame.hpp"

namespace keel::wbc::gait {

/// Velocity command in the heading frame.
template <typename S>
struct GaitCommand {
  Eigen::Matrix<S, 2, 1> v = Eigen::Matrix<S, 2, 1>::Zero();  ///< (forward, left) [m/s]
  S yaw_rate = S(0);                                          ///< [rad/s]
};

/// The robot-specific wiring: contact groups, op frames and controller task slots. Index 0 is the
/// left foot, 1 the right.
struct GaitFeet {
  int group[2] = {0, 1};          ///< contact group of each foot
  int foot_frame[2] = {0, 1};     ///< op frame placed by the footstep rule (contact point / sole)
  FrameTaskMode swing_mode = FrameTaskMode::kPosition;  ///< kPosition (point foot) or kPose (flat foot)
  int swing_slot[2] = {1, 2};     ///< controller frame-task slots of the swing tasks
  int base_frame = 0;             ///< op frame of the base (orientation task)
  int base_slot = 0;              ///< controller frame-task slot of the base task
  /// Point feet: in double support the support is a line, so the CoM reference along the heading
  /// is the pendulum's own motion (see Gait::update). Flat feet (false): it is regulated to c0.
  bool point_feet = true;
};

template <class Ctrl>
class Gait {
 public:
  using S = typename Ctrl::Scalar;
  using Data = typename Ctrl::Data;
  using V2 = Eigen::Matrix<S, 2, 1>;
  using V3 = Eigen::Matrix<S, 3, 1>;
  using M3 = Eigen::Matrix<S, 3, 3>;

  PeriodicContactSchedule<S> schedule;
  CapturePointFootstep<S> footstep;
  SwingTrajectory<S> swing[2];
  GaitFeet feet;

  S com_height = S(0);              ///< CoM height reference z_ref [m] (≤ 0: the height at start())
  S com_weight_z = S(100);          ///< CoM task weight, vertical
  S com_weight_xy_stand = S(100);   ///< CoM task weight, horizontal, before the first step / after the last
  S com_weight_xy_walk = S(0);      ///< CoM task weight, horizontal, while stepping
  S start_shift_time = S(0.25);     ///< duration of the capture-point shift before the first lift-off [s]
  S swing_weight = S(100);          ///< swing-foot position weight
  S swing_weight_orientation = S(100);  ///< swing-foot orientation weight (kPose)
  S swing_kp = S(400), swing_kd = S(40);  ///< swing-foot position gains [1/s²], [1/s]
  S base_weight = S(10);            ///< base orientation weight
  S target_freeze = S(1);           ///< swing phase after which the footstep is no longer re-planned
  /// Fraction of the double support after the touch-down at which the support is taken to switch
  /// to the landed foot in the footstep rule's t_r (0: at the touch-down) [-]
  S transfer_delay = S(0.5);
  /// Stride-velocity integral: at every touch-down the CoM velocity averaged over the last stride
  /// (two steps, so the lateral sway cancels), v̄ = (c_k − c_{k−2}) / (t_k − t_{k−2}), is compared
  /// with the command in the heading frame and v_int += velocity_integral_gain (v̄ − v_des),
  /// clamped to ±velocity_integral_max; the footstep rule is given v_des − v_int. It removes the
  /// steady velocity bias of the LIP model (leg and trunk angular momentum, the rolling foot, the
  /// double support) [-], [m/s].
  S velocity_integral_gain = S(0);
  S velocity_integral_max = S(0.15);

  /// Initialise at time t [s] from the measured state d (both feet on the ground): ground heights
  /// of the foot frames, heading ψ_ref = the base yaw, the CoM height, the start shift.
  void start(Ctrl& c, const Data& d, S t) {
    const M3& R = d.R_WF[feet.base_frame];
    yaw_ref_ = keel::math::atan2(R(1, 0), R(0, 0));
    yaw_rate_ = S(0);
    t_last_ = t;
    if (!(com_height > S(0))) com_height = d.com.z();
    for (int i = 0; i < 2; ++i) {
      swing[i].ground_height = d.p_WF[feet.foot_frame[i]].z();
      swing[i].T_swing = schedule.T_swing;
      swinging_[i] = false;
      lifted_[i] = false;
      target_[i] = d.p_WF[feet.foot_frame[i]].template head<2>();
      c.frames[feet.swing_slot[i]].enabled = false;
    }
    c0_ = d.com;
    c_sref_ = d.com.template head<2>();
    v_int_.setZero();
    n_td_ = 0;
    // start shift: the capture point to the periodic DCM offset from the first stance foot
    const int st = 1 - schedule.first_swing;
    const S sigma_st = st == 0 ? S(1) : S(-1);
    const S eT = keel::math::exp(footstep.omega0 * footstep.T_step);
    const V2 p_st = d.p_WF[feet.foot_frame[st]].template head<2>();
    const V2 d_st = p_st - c0_.template head<2>();
    S sy, cy;
    keel::math::sincos(yaw_ref_, sy, cy);
    const S ly = -sy * d_st.x() + cy * d_st.y();  // lateral offset of the stance foot
    const S shift = ly - sigma_st * footstep.step_width / (eT + S(1));
    shift_ = V2(-sy * shift, cy * shift);
    t_shift0_ = schedule.t_start - liftOffLead(c) - start_shift_time;
    configureTasks(c, d);
  }

  /// One tick at time t [s]: measured state d, command cmd. Call before c.tick().
  void update(Ctrl& c, const Data& d, S t, const GaitCommand<S>& cmd) {
    const S dt = t - t_last_;
    t_last_ = t;
    const bool stepping = t >= schedule.t_start - liftOffLead(c);
    yaw_rate_ = stepping ? cmd.yaw_rate : S(0);
    if (dt > S(0)) yaw_ref_ += yaw_rate_ * dt;
    const V2 c_xy = d.com.template head<2>();
    const V2 cd_xy = d.hg.template head<2>() / c.momentum.mass;
    S sy, cy;
    keel::math::sincos(yaw_ref_, sy, cy);
    const V2 v_des_W(cy * cmd.v.x() - sy * cmd.v.y(), sy * cmd.v.x() + cy * cmd.v.y());
    const S lead = liftOffLead(c);
    int stance = -1;  // single-support foot, −1 in double support
    for (int i = 0; i < 2; ++i) {
      const FootPhase<S> ph = schedule.foot(i, t);
      const int g = feet.group[i];
      auto& task = c.frames[feet.swing_slot[i]];
      if (!ph.swing) {
        if (swinging_[i]) {  // the swing ended: touch down (cap ramps up, no-slip on)
          c.contacts.touchDownGroup(g);
          strideIntegral(c_xy, t, cmd);
          swinging_[i] = false;
          lifted_[i] = false;
        }
        task.enabled = false;
        if (!lifted_[i] && ph.t_to_liftoff <= lead) {
          c.liftOffGroup(g);
          lifted_[i] = true;
        }
        continue;
      }
      const int st = 1 - i;
      stance = st;
      if (!swinging_[i]) {
        swing[i].T_swing = schedule.T_swing;
        swing[i].start(d.p_WF[feet.foot_frame[i]]);
        swinging_[i] = true;
        if (!lifted_[i]) {  // a lift-off the schedule did not announce (e.g. started mid-step)
          c.liftOffGroup(g);
          lifted_[i] = true;
        }
      }
      const V2 p_st = d.p_WF[feet.foot_frame[st]].template head<2>();
      const S yaw_td = yaw_ref_ + yaw_rate_ * ph.t_to_touchdown;
      if (ph.phase < target_freeze) {
        // t_r to the load transfer: the CoP moves to the landed foot during the double support
        // (ramp up, then the other foot's ramp down); modelled as a switch transfer_delay after
        // the touch-down
        // The offset b sets the velocity of the step after this touch-down: it is rotated to the
        // heading half-way through that step (turning feed-forward). The command is corrected by
        // the stride-velocity integral (update's velocity_integral).
        const S yaw_b = yaw_ref_ + yaw_rate_ * (ph.t_to_touchdown + S(0.5) * schedule.period());
        const V2 v_cmd = cmd.v - v_int_;
        step_[i] = footstep.place(c_xy, cd_xy, p_st, ph.t_to_touchdown + transfer_delay * schedule.T_double, v_cmd,
                                  yaw_td, i == 0 ? S(1) : S(-1), yaw_b);
        target_[i] = step_[i].p;
      }
      const SwingSample<S> smp = swing[i].eval(ph.t_in_swing, target_[i]);
      task.enabled = !c.contacts.groupInContact(g);
      task.p_ref = smp.p;
      task.v_ref = smp.v;
      task.a_ref = smp.a;
      if (feet.swing_mode == FrameTaskMode::kPose) {
        task.R_ref = rotZ(yaw_td);
        task.w_ref = V3(S(0), S(0), yaw_rate_);
        task.wd_ref.setZero();
      }
    }
    // base orientation: upright at the heading
    auto& base = c.frames[feet.base_slot];
    base.R_ref = rotZ(yaw_ref_);
    base.w_ref = V3(S(0), S(0), yaw_rate_);
    base.wd_ref.setZero();
    // centroidal: height always; horizontal by phase
    c.com.c_ref.z() = com_height;
    c.com.cd_ref.z() = S(0);
    c.com.cdd_ref.z() = S(0);
    c.com.weight.z() = com_weight_z;
    const int n = schedule.numSteps();
    const bool done = n > 0 && t >= schedule.stepStart(n - 1) + schedule.T_swing;
    if (!stepping || done) {
      V2 ref = c0_.template head<2>(), vref = V2::Zero(), aref = V2::Zero();
      const V2 p_mid =
          S(0.5) * (d.p_WF[feet.foot_frame[0]].template head<2>() + d.p_WF[feet.foot_frame[1]].template head<2>());
      if (!stepping) {
        // Start shift, planned on the capture point (divergent component, Englsberger 2015): ξ_ref
        // moves by a min-jerk blend to the periodic offset over the first stance foot, and the CoM
        // reference follows the LIP's stable first-order dynamics ċ = ω₀ (ξ − c), integrated
        // exactly per tick with ξ_ref held: c_ref ← ξ_ref + (c_ref − ξ_ref) e^{−ω₀ Δt}. The implied
        // CoP ξ_ref − ξ̇_ref/ω₀ stays between the feet for shifts that are not too fast, and at the
        // lift-off it is ξ (not c) that must be at the offset.
        const S T = start_shift_time > S(0) ? start_shift_time : S(1e-3);
        S tau = (t - t_shift0_) / T;
        tau = tau < S(0) ? S(0) : (tau > S(1) ? S(1) : tau);
        const bool in = t > t_shift0_ && t < t_shift0_ + T;
        const V2 xi_ref = c0_.template head<2>() + tau * tau * tau * (S(10) + tau * (S(-15) + S(6) * tau)) * shift_;
        const V2 xid_ref = in ? V2(S(30) * tau * tau * (S(1) - tau) * (S(1) - tau) / T * shift_) : V2(V2::Zero());
        const S w0 = footstep.omega0;
        if (dt > S(0)) c_sref_ = xi_ref + (c_sref_ - xi_ref) * keel::math::exp(-w0 * dt);
        ref = c_sref_;
        vref = w0 * (xi_ref - c_sref_);
        aref = w0 * (xid_ref - vref);
      } else {  // stopped: between the feet
        ref = p_mid;
      }
      // Along the heading the two point feet are a line support: the CoM cannot be steered there
      // (c̈ = ω₀² (c − p) with p on the line). The forward component of the reference is the
      // pendulum's own motion (c, ċ measured, c̈ = ω₀² (c − p_mid)), so that row does not fight
      // it; the lateral component is the shift.
      if (feet.point_feet) {
        const V2 u(cy, sy);  // heading direction
        const S w2 = footstep.omega0 * footstep.omega0;
        ref += u * u.dot(c_xy - ref);
        vref += u * u.dot(cd_xy - vref);
        aref += u * u.dot(w2 * (c_xy - p_mid) - aref);
      }
      c.com.c_ref.template head<2>() = ref;
      c.com.cd_ref.template head<2>() = vref;
      c.com.cdd_ref.template head<2>() = aref;
      c.com.weight.x() = com_weight_xy_stand;
      c.com.weight.y() = com_weight_xy_stand;
    } else {
      // LIP-consistent horizontal reference: c̈ = ω₀² (c − p) on the stance foot, ċ_ref = v_des
      c.com.c_ref.template head<2>() = c_xy;
      c.com.cd_ref.template head<2>() = v_des_W;
      const S w2 = footstep.omega0 * footstep.omega0;
      if (stance >= 0)
        c.com.cdd_ref.template head<2>() = w2 * (c_xy - d.p_WF[feet.foot_frame[stance]].template head<2>());
      else
        c.com.cdd_ref.template head<2>().setZero();
      c.com.weight.x() = com_weight_xy_walk;
      c.com.weight.y() = com_weight_xy_walk;
    }
  }

  S yawRef() const { return yaw_ref_; }                 ///< ψ_ref [rad]
  const V2& velocityIntegral() const { return v_int_; }  ///< v_int (heading frame) [m/s]
  const V2& target(int i) const { return target_[i]; }  ///< current footstep of foot i [m]
  const Footstep<S>& lastFootstep(int i) const { return step_[i]; }
  bool swinging(int i) const { return swinging_[i]; }

  /// R_z(ψ).
  static M3 rotZ(S yaw) {
    S sy, cy;
    keel::math::sincos(yaw, sy, cy);
    M3 R;
    R << cy, -sy, S(0), sy, cy, S(0), S(0), S(0), S(1);
    return R;
  }

 private:
  /// The stride-velocity integral at a touch-down (see velocity_integral_gain).
  void strideIntegral(const V2& c_xy, S t, const GaitCommand<S>& cmd) {
    if (n_td_ >= 2 && t > t_td_[1]) {
      const V2 vbar = (c_xy - c_td_[1]) / (t - t_td_[1]);
      S sy, cy;
      keel::math::sincos(yaw_ref_, sy, cy);
      const V2 vh(cy * vbar.x() + sy * vbar.y(), -sy * vbar.x() + cy * vbar.y());
      v_int_ += velocity_integral_gain * (vh - cmd.v);
      for (int k = 0; k < 2; ++k)
        v_int_[k] = v_int_[k] > velocity_integral_max ? velocity_integral_max
                                                      : (v_int_[k] < -velocity_integral_max ? -velocity_integral_max : v_int_[k]);
    }
    c_td_[1] = c_td_[0];
    t_td_[1] = t_td_[0];
    c_td_[0] = c_xy;
    t_td_[0] = t;
    if (n_td_ < 2) ++n_td_;
  }

  /// Lift-off ramps are requested this long before the swing [s]: the ramp plus two ticks.
  S liftOffLead(const Ctrl& c) const {
    S rt = S(0);
    for (int k = 0; k < Ctrl::kNc; ++k)
      if (c.contacts.contact[k].params.ramp_time > rt) rt = c.contacts.contact[k].params.ramp_time;
    return rt + S(2) * c.dt;
  }

  void configureTasks(Ctrl& c, const Data& d) const {
    for (int i = 0; i < 2; ++i) {
      auto& f = c.frames[feet.swing_slot[i]];
      f.frame = feet.foot_frame[i];
      f.mode = feet.swing_mode;
      f.weight_position = swing_weight;
      f.weight_orientation = swing_weight_orientation;
      f.kp.setConstant(swing_kp);
      f.kd.setConstant(swing_kd);
      f.p_ref = d.p_WF[feet.foot_frame[i]];
      f.v_ref.setZero();
      f.a_ref.setZero();
      f.R_ref = rotZ(yaw_ref_);
      f.w_ref.setZero();
      f.wd_ref.setZero();
    }
    auto& b = c.frames[feet.base_slot];
    b.enabled = true;
    b.frame = feet.base_frame;
    b.mode = FrameTaskMode::kOrientation;
    b.weight_orientation = base_weight;
    b.R_ref = rotZ(yaw_ref_);
    b.w_ref.setZero();
    b.wd_ref.setZero();
  }

  S yaw_ref_ = S(0), yaw_rate_ = S(0), t_last_ = S(0), t_shift0_ = S(0);
  V3 c0_ = V3::Zero();
  V2 shift_ = V2::Zero();
  V2 target_[2] = {V2::Zero(), V2::Zero()};
  V2 v_int_ = V2::Zero();
  V2 c_sref_ = V2::Zero();  ///< CoM reference of the start shift [m]
  V2 c_td_[2] = {V2::Zero(), V2::Zero()};
  S t_td_[2] = {S(0), S(0)};
  int n_td_ = 0;
  Footstep<S> step_[2];
  bool swinging_[2] = {false, false};
  bool lifted_[2] = {false, false};
};

}  // namespace keel::wbc::gait
