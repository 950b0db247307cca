// keel-sim `--set precision=float`: the single-precision controller closes the loop.
//
// The scenarios configure and drive a double controller (their references, gains, contact
// schedule and lift-off forces are written in double, scenarios.cpp). In float mode that double
// controller still runs every tick, as the scenario's "brain" and as a shadow for comparison; before
// each tick every setting a scenario or keel-sim can touch is copied into the float controller
// (mirrorSettings), the float controller ticks on the same sensed state rounded to float, and its
// torques drive the plant. The float controller's own state (QP warm start, the contact estimator's
// heights, fallback decay) evolves from its own ticks; the contacts' phases and ramps are the
// double's at the start of each tick, so both follow one schedule.
//
// What is copied (all public settings of wbc::Controller; a setting that is not listed here would
// be the float controller's default, so a new setting must be added here — the per-run
// |τ_float − τ_double| statistic of keel-sim's JSON, "float_dtau_max", shows a mismatch at once):
//   top level: dt, quaternion_tolerance, joint_limit_tolerance, joint_limit_fault,
//     fallback_decay_time, max_stale_ticks, fallback_damping, qp_settings.max_iter/warm_start;
//   contacts (ContactPoint::assignFrom: parameters, phase, ramp progress, detached flag), contact
//   estimator settings, momentum/CoM/frame/posture tasks (enabled flags, weights, gains, references),
//   regularisation, no-slip K_d, torque-limit scale, CoP margin/enabled, joint-limit rows.
// Not copied: the float tolerances, set once by floatSettings() as in the float firmware images
// (tol_primal = tol_dual = 1e-5, torque_tolerance = 1e-3 N·m: host_tests/firmware/workloads).
#pragma once

namespace keel::sim {

template <class Dst, class Src>
void mirrorSettings(const Src& d, Dst& f) {
  using S = typename Dst::Scalar;
  f.dt = S(d.dt);
  f.quaternion_tolerance = S(d.quaternion_tolerance);
  f.joint_limit_tolerance = S(d.joint_limit_tolerance);
  f.joint_limit_fault = S(d.joint_limit_fault);
  f.fallback_decay_time = S(d.fallback_decay_time);
  f.max_stale_ticks = d.max_stale_ticks;
  f.fallback_damping = d.fallback_damping.template cast<S>();
  f.qp_settings.max_iter = d.qp_settings.max_iter;
  f.qp_settings.warm_start = d.qp_settings.warm_start;
  f.qp_settings.cold_form = d.qp_settings.cold_form;
  for (int c = 0; c < Dst::kNc; ++c) f.contacts.contact[c].assignFrom(d.contacts.contact[c]);
  auto& fe = f.contact_estimator;
  const auto& de = d.contact_estimator;
  fe.enabled = de.enabled;
  fe.ground_height = S(de.ground_height);
  fe.h_detach = S(de.h_detach);
  fe.h_attach = S(de.h_attach);
  fe.landing_guard = de.landing_guard;
  fe.reattach_ramp = de.reattach_ramp;
  auto& fm = f.momentum;
  const auto& dm = d.momentum;
  fm.enabled = dm.enabled;
  fm.linear = dm.linear;
  fm.angular = dm.angular;
  fm.weight_linear = S(dm.weight_linear);
  fm.weight_angular = S(dm.weight_angular);
  fm.mass = S(dm.mass);
  fm.kp = dm.kp.template cast<S>();
  fm.kd = dm.kd.template cast<S>();
  fm.kk = dm.kk.template cast<S>();
  fm.c_ref = dm.c_ref.template cast<S>();
  fm.cd_ref = dm.cd_ref.template cast<S>();
  fm.cdd_ref = dm.cdd_ref.template cast<S>();
  fm.k_ref = dm.k_ref.template cast<S>();
  fm.kd_ref = dm.kd_ref.template cast<S>();
  f.com.enabled = d.com.enabled;
  f.com.weight = d.com.weight.template cast<S>();
  f.com.kp = d.com.kp.template cast<S>();
  f.com.kd = d.com.kd.template cast<S>();
  f.com.c_ref = d.com.c_ref.template cast<S>();
  f.com.cd_ref = d.com.cd_ref.template cast<S>();
  f.com.cdd_ref = d.com.cdd_ref.template cast<S>();
  for (int k = 0; k < Dst::kNumFrameTasks; ++k) {
    auto& ft = f.frames[k];
    const auto& dt = d.frames[k];
    ft.enabled = dt.enabled;
    ft.frame = dt.frame;
    ft.mode = dt.mode;
    ft.weight_position = S(dt.weight_position);
    ft.weight_orientation = S(dt.weight_orientation);
    ft.kp = dt.kp.template cast<S>();
    ft.kd = dt.kd.template cast<S>();
    ft.kr = dt.kr.template cast<S>();
    ft.kw = dt.kw.template cast<S>();
    ft.p_ref = dt.p_ref.template cast<S>();
    ft.v_ref = dt.v_ref.template cast<S>();
    ft.a_ref = dt.a_ref.template cast<S>();
    ft.R_ref = dt.R_ref.template cast<S>();
    ft.w_ref = dt.w_ref.template cast<S>();
    ft.wd_ref = dt.wd_ref.template cast<S>();
  }
  f.posture.enabled = d.posture.enabled;
  f.posture.weight = d.posture.weight.template cast<S>();
  f.posture.kp = d.posture.kp.template cast<S>();
  f.posture.kd = d.posture.kd.template cast<S>();
  f.posture.q_ref = d.posture.q_ref.template cast<S>();
  f.posture.qd_ref = d.posture.qd_ref.template cast<S>();
  f.posture.qdd_ref = d.posture.qdd_ref.template cast<S>();
  f.regularisation.weight_vdot = S(d.regularisation.weight_vdot);
  f.regularisation.weight_force = S(d.regularisation.weight_force);
  f.regularisation.weight_tangential_share = S(d.regularisation.weight_tangential_share);
  f.regularisation.share_load_floor = S(d.regularisation.share_load_floor);
  f.no_slip.kd = S(d.no_slip.kd);
  f.torque_limits.scale = S(d.torque_limits.scale);
  f.cop.margin = S(d.cop.margin);
  f.cop.enabled = d.cop.enabled;
  f.joint_limits.enabled = d.joint_limits.enabled;
  f.joint_limits.horizon = S(d.joint_limits.horizon);
  f.joint_limits.a_max = S(d.joint_limits.a_max);
  f.joint_limits.margin = S(d.joint_limits.margin);
  for (int j = 0; j < Dst::kNj; ++j) f.joint_limits.joint_enabled[j] = d.joint_limits.joint_enabled[j];
}

}  // namespace keel::sim
