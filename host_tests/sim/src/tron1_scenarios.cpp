// Closed-loop TRON1 scenarios (tron1_scenarios.hpp). The controller and the gait layer sense the
// true plant state each tick; the torques are held over the tick.
//
// Pass criteria (issue 7): no fall; base height within 3 cm of the standing height (after
// `settle`); the CoM velocity averaged over each step (touch-down to touch-down) within 0.1 m/s of
// the command, for the steps of the evaluation window; for turn, the base yaw within 5° of the
// commanded heading at the end of the turn; no torque / friction / unilateral violation of the
// commanded solution, no fallback tick.
#include "keel_sim/tron1_scenarios.hpp"

#include <time.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <keel/wbc/gait/gait.hpp>
#include <memory>
#include <sstream>
#include <vector>

#include "controllers.hpp"  // keel::test::Tron1Controller, compiled once (host_tests/common/controllers)
#include "keel_sim/plant.hpp"
#include "keel_sim/robot_presets.hpp"

namespace keel::sim {
namespace {

namespace tr = keel::tron1;
using Ctrl = keel::test::Tron1Controller<double>;
using Gait = keel::wbc::gait::Gait<Ctrl>;
using OpFrame = tr::OpFrame;
constexpr int kNj = tr::kNj, kNv = tr::kNv, kNq = tr::kNq;
using ConfigVector = Eigen::Matrix<double, kNq, 1>;
using TangentVector = Eigen::Matrix<double, kNv, 1>;
using V3 = Eigen::Vector3d;
using V2 = Eigen::Vector2d;

double nowUs(clockid_t id) {
  timespec ts;
  clock_gettime(id, &ts);
  return 1e6 * double(ts.tv_sec) + 1e-3 * double(ts.tv_nsec);
}

double yawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }
double wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

void stats(std::vector<double> t, double* med, double* p99, double* mx) {
  if (t.empty()) return;
  std::sort(t.begin(), t.end());
  const size_t n = t.size();
  *med = t[n / 2];
  *p99 = t[std::min(n - 1, (n * 99) / 100)];
  *mx = t[n - 1];
}

/// The command of a scenario at time t: velocity ramps (linear over ramp_time from t_cmd), yaw rate
/// over [t_turn0, t_turn1).
struct CommandProfile {
  double vx = 0, vy = 0, t_cmd = 1.0, ramp_time = 1.0;
  double yaw_rate = 0, t_turn0 = 1e9, t_turn1 = 1e9;
  keel::wbc::gait::GaitCommand<double> at(double t) const {
    keel::wbc::gait::GaitCommand<double> c;
    const double a = std::clamp((t - t_cmd) / ramp_time, 0.0, 1.0);
    c.v = V2(a * vx, a * vy);
    c.yaw_rate = (t >= t_turn0 && t < t_turn1) ? yaw_rate : 0.0;
    return c;
  }
};

}  // namespace

bool runTron1Scenario(const std::string& name, const Settings& s, const std::string& csv_path, Result* r) {
  *r = Result();
  r->scenario = name;
  CommandProfile cmd;
  double duration = 0, settle = s.get("settle", 1.0), t_eval = 0;
  bool push = false, turn = false;
  double push_time = 0, push_force = 0, push_duration = 0.1, push_dir = 90;
  if (name == "step_in_place") {
    duration = 20;
    t_eval = 1.0;
    r->criteria = "20 s stepping in place: no fall, base height within 30 mm, step-averaged CoM velocity within "
                  "0.1 m/s of 0, no violations, no fallback";
  } else if (name == "walk") {
    duration = 8;
    cmd.vx = s.get("vx", 0.3);
    cmd.t_cmd = 1.0;
    cmd.ramp_time = 1.0;
    t_eval = 3.0;
    r->criteria = "walk at vx 0.3 m/s (ramp 1-2 s): no fall, base height within 30 mm, step-averaged CoM velocity "
                  "within 0.1 m/s of the command for steps from 3 s, no violations, no fallback";
  } else if (name == "turn") {
    duration = 9;
    cmd.vx = s.get("vx", 0.3);
    cmd.t_cmd = 1.0;
    cmd.ramp_time = 1.0;
    cmd.yaw_rate = s.get("yaw_rate", 0.5);
    cmd.t_turn0 = 3.0;
    cmd.t_turn1 = 3.0 + s.get("turn_time", M_PI / 2 / 0.5);  // 90 degrees
    t_eval = 3.0;
    turn = true;
    r->criteria = "walk at vx 0.3 m/s and turn 90 deg at 0.5 rad/s: no fall, base height within 30 mm, heading "
                  "error <= 5 deg at the end of the turn, step-averaged CoM velocity within 0.1 m/s of the command "
                  "(heading frame) for steps from 3 s, no violations, no fallback";
  } else if (name == "push") {
    duration = 6;
    push = true;
    push_time = s.get("push_time", 3.0);
    push_force = s.get("push_force", 30);
    push_duration = s.get("push_duration", 0.1);
    push_dir = s.get("dir", 90);
    t_eval = 1.0;
    r->criteria = "stepping in place, 0.1 s lateral base push at 3 s: no fall, base height within 30 mm, "
                  "step-averaged CoM velocity within 0.1 m/s of 0 for steps from 1.5 s after the push, no "
                  "violations, no fallback";
  } else {
    std::fprintf(stderr, "keel-sim: unknown TRON1 scenario %s (step_in_place|walk|turn|push)\n", name.c_str());
    return false;
  }
  duration = s.get("duration", duration);
  t_eval = s.get("t_eval", t_eval);
  cmd.vx = s.has("vx") ? s.get("vx", 0) : cmd.vx;
  cmd.vy = s.get("vy", 0);

  PlantOptions po = tron1PlantOptions();
  Plant plant(po);

  // initial state: knees 60 deg (zero joints) with the hip pitch moved so that the contact points
  // are under the CoM (a point-foot biped standing on the line between its feet must not start
  // with its CoM ahead of it: the sagittal capture point would diverge from the first tick), base
  // level, contact points 1.1 mm into the ground (the Hunt-Crossley static load)
  ConfigVector q0 = ConfigVector::Zero();
  q0[6] = 1;
  auto d = std::make_unique<tr::Data<double>>();
  auto sagittal = [&](double hip) {  // CoM x minus the mean contact-point x [m]
    q0[7 + 1] = hip;    // hip_L (axis +y)
    q0[7 + 4] = -hip;   // hip_R (axis -y): mirror
    tr::update(*d, q0, TangentVector::Zero().eval());
    return d->com.x() - 0.5 * (d->p_WF[OpFrame::left_contact].x() + d->p_WF[OpFrame::right_contact].x());
  };
  {  // secant iterations (host code)
    double h0 = 0, h1 = -0.02, e0 = sagittal(h0), e1 = sagittal(h1);
    for (int it = 0; it < 20 && std::abs(e1) > 1e-6; ++it) {
      const double h2 = h1 - e1 * (h1 - h0) / (e1 - e0);
      h0 = h1;
      e0 = e1;
      h1 = h2;
      e1 = sagittal(h1);
    }
  }
  q0[2] = -0.5 * (d->p_WF[OpFrame::left_contact].z() + d->p_WF[OpFrame::right_contact].z()) - 1.1e-3;
  tr::update(*d, q0, TangentVector::Zero().eval());
  const double base_z0 = d->p_WF[OpFrame::base].z();

  auto ctrl = std::make_unique<Ctrl>();
  Ctrl& c = *ctrl;
  keel::wbc::ContactParams<double> cp;
  cp.mu = s.get("mu", 0.7);
  cp.ramp_time = s.get("ramp_time", 0.015);
  cp.f_ramp = s.get("f_ramp", 400);
  cp.f_min = s.get("f_min", 15);  // a loaded foot stays loaded (an unloaded scheduled foot drifts)
  c.contacts.setParams(cp);
  c.no_slip.kd = s.get("contact_kd", 20);
  c.joint_limits.enabled = s.get("joint_limits", 0) != 0;
  c.posture.q_ref = q0.tail<kNj>();
  applyQpIterationCap(s, c);  // --set qp_max_iter=N
  c.posture.weight.setConstant(s.get("w_posture", 0.1));
  c.posture.kp.setConstant(s.get("posture_kp", 50));
  c.posture.kd.setConstant(s.get("posture_kd", 14));
  c.regularisation.weight_vdot = 1e-4;
  c.regularisation.weight_force = 1e-4;
  c.com.kp.setConstant(s.get("com_kp", 100));
  c.com.kd.setConstant(s.get("com_kd", 20));
  c.frames[0].kr.setConstant(s.get("base_kr", 100));
  c.frames[0].kw.setConstant(s.get("base_kw", 20));
  // angular momentum about the CoM towards zero (optional)
  c.momentum.enabled = s.get("w_angmom", 0) > 0;
  c.momentum.linear = false;
  c.momentum.angular = true;
  c.momentum.weight_angular = s.get("w_angmom", 0);
  c.momentum.kk.setConstant(s.get("angmom_kk", 10));

  auto gait = std::make_unique<Gait>();
  Gait& g = *gait;
  g.feet.group[0] = 0;
  g.feet.group[1] = 1;
  g.feet.foot_frame[0] = OpFrame::left_contact;
  g.feet.foot_frame[1] = OpFrame::right_contact;
  g.feet.swing_mode = keel::wbc::FrameTaskMode::kPosition;
  g.feet.swing_slot[0] = 1;
  g.feet.swing_slot[1] = 2;
  g.feet.base_frame = OpFrame::base;
  g.feet.base_slot = 0;
  g.schedule.T_swing = s.get("T_swing", 0.28);
  g.schedule.T_double = s.get("T_double", 0.04);
  g.schedule.t_start = s.get("t_start", 0.4);
  g.schedule.first_swing = 1;
  g.com_height = s.get("com_height", 0);
  g.com_weight_z = s.get("w_com_z", 100);
  g.com_weight_xy_stand = s.get("w_com_xy_stand", 100);
  g.com_weight_xy_walk = s.get("w_com_xy_walk", 0);
  g.start_shift_time = s.get("shift_time", 0.3);
  g.swing_weight = s.get("w_swing", 100);
  g.swing_kp = s.get("swing_kp", 900);
  g.swing_kd = s.get("swing_kd", 60);
  g.base_weight = s.get("w_base", 10);
  g.target_freeze = s.get("freeze", 1.0);
  g.transfer_delay = s.get("transfer_delay", 0.25);
  g.velocity_integral_gain = s.get("vel_ki", 0.0);
  g.velocity_integral_max = s.get("vel_int_max", 0.15);
  const double z_com = s.get("com_height", d->com.z());
  g.footstep.omega0 = std::sqrt(9.81 / s.get("lip_height", z_com));
  g.footstep.T_step = g.schedule.period();
  g.footstep.step_width = s.get("step_width", std::abs(d->p_WF[OpFrame::left_contact].y() -
                                                        d->p_WF[OpFrame::right_contact].y()));
  g.footstep.max_forward = s.get("max_forward", 0.25);
  g.footstep.min_width = s.get("min_width", 0.1);
  g.footstep.max_lateral = s.get("max_lateral", 0.3);
  g.footstep.min_lateral = s.get("min_lateral", 0.02);
  for (int i = 0; i < 2; ++i) {
    g.swing[i].apex_height = s.get("apex", 0.06);
    g.swing[i].touchdown_height = s.get("td_height", -1e-3);
    g.swing[i].touchdown_velocity = s.get("td_velocity", 0);
    g.swing[i].horizontal_end = s.get("h_end", 1.0);
  }
  g.start(c, *d, 0.0);

  simbody::VecX qp = q0, vp = simbody::VecX::Zero(kNv);
  plant.setState(qp, vp);
  const double dt = 1e-3;
  c.dt = dt;
  const int ticks = int(duration / dt + 0.5);
  const double mup = cp.mu / std::sqrt(2.0), tol = 1e-6;
  const double m = tr::kTotalMass;

  FILE* csv = csv_path.empty() ? nullptr : std::fopen(csv_path.c_str(), "w");
  if (csv)
    std::fprintf(csv,
                 "t,com_x,com_y,com_z,comd_x,comd_y,base_z,yaw,yaw_ref,fz_l,fz_r,fz_l_cmd,fz_r_cmd,pl_x,pl_y,pl_z,"
                 "pr_x,pr_y,pr_z,tl_x,tl_y,tr_x,tr_y,status,tilt,tick_us,ph_l,ph_r\n");

  std::vector<double> wall, cpu;
  wall.reserve(ticks);
  cpu.reserve(ticks);
  bool fell = false, pushed = false;
  double max_base_err = 0, max_tilt = 0, heading_err_turn = -1, fric_excess = -1e300;
  // step-averaged velocity: CoM at each step boundary
  int last_step = -2;
  V2 c_step0 = V2::Zero();
  double t_step0 = 0, max_vel_err = 0, sum_vel_err = 0;
  int n_vel = 0, n_steps = 0;
  double yaw_cmd_at_turn_end = 0;
  for (int k = 0; k < ticks; ++k) {
    const double t = k * dt;
    simbody::VecX qs, vs;
    plant.state(&qs, &vs);
    ConfigVector q = qs;
    TangentVector v = vs;
    q.segment<4>(3).normalize();
    tr::update(*d, q, v);  // the measured (= true) state: gait input and metrics
    const auto command = cmd.at(t);
    const double g0 = nowUs(CLOCK_THREAD_CPUTIME_ID);
    g.update(c, *d, t, command);
    const double gait_us = nowUs(CLOCK_THREAD_CPUTIME_ID) - g0;
    (void)gait_us;
    double caps[2], lows[2];
    bool active[2];
    for (int i = 0; i < 2; ++i) {
      caps[i] = c.contacts.normalUpper(i);
      lows[i] = c.contacts.normalLower(i);
      active[i] = c.contacts.groupInContact(i);
    }
    const double w0 = nowUs(CLOCK_MONOTONIC), c0 = nowUs(CLOCK_THREAD_CPUTIME_ID);
    const auto& out = c.tick(q, v);
    cpu.push_back(nowUs(CLOCK_THREAD_CPUTIME_ID) - c0);
    wall.push_back(nowUs(CLOCK_MONOTONIC) - w0);
    ++r->ticks;
    r->noteQp(out.qp_iterations, out.qp_status == keel::qp::Status::kIterationLimit);
    if (out.status != keel::wbc::ControllerStatus::kOk) {
      if (r->fallback_ticks == 0 && s.get("verbose", 0) != 0)
        std::fprintf(stderr, "t=%.3f first fallback: %s qp=%s\n", t, keel::wbc::toString(out.status),
                     keel::qp::toString(out.qp_status));
      ++r->fallback_ticks;
    } else {  // independent checks of the commanded solution
      bool vt = false, vf = false, vu = false;
      for (int j = 0; j < kNj; ++j) vt |= std::abs(out.tau[j]) > tr::kEffortLimit[j] + tol;
      if (out.torque_clamped) ++r->clamped;
      for (int i = 0; i < 2; ++i) {
        const V3 f = out.f.segment<3>(3 * i);
        if (!active[i]) {
          vu |= f.norm() > tol;
          continue;
        }
        vf |= std::abs(f.x()) > mup * f.z() + tol || std::abs(f.y()) > mup * f.z() + tol;
        vu |= f.z() < lows[i] - tol || f.z() > caps[i] + tol;
        fric_excess = std::max(fric_excess, std::max(std::abs(f.x()), std::abs(f.y())) - mup * f.z());
      }
      r->viol_torque += vt;
      r->viol_friction += vf;
      r->viol_unilateral += vu;
    }
    // push
    if (push && !pushed && t >= push_time) {
      const double a = push_dir * M_PI / 180;
      plant.applyBaseForce(V3(push_force * std::cos(a), push_force * std::sin(a), 0), push_duration);
      pushed = true;
    }
    // metrics on the true state
    const double base_z = d->p_WF[OpFrame::base].z();
    const double tilt = std::acos(std::clamp(d->R_WF[OpFrame::base](2, 2), -1.0, 1.0));
    max_tilt = std::max(max_tilt, tilt);
    if (t >= settle) max_base_err = std::max(max_base_err, std::abs(base_z - base_z0));
    if (base_z < 0.45 || tilt > 0.8) fell = true;
    const double yaw = yawOf(d->R_WF[OpFrame::base]);
    if (turn && heading_err_turn < 0 && t >= cmd.t_turn1) {
      heading_err_turn = std::abs(wrap(yaw - g.yawRef()));
      yaw_cmd_at_turn_end = g.yawRef();
    }
    // step-averaged CoM velocity against the command (heading frame at mid-step)
    const int step = g.schedule.stepIndex(t);
    if (step != last_step) {
      if (last_step >= 0 && t_step0 >= t_eval && (!push || t_step0 >= push_time + 1.5)) {
        const V2 vavg = (d->com.head<2>() - c_step0) / (t - t_step0);
        const auto cm = cmd.at(0.5 * (t + t_step0));
        const double yr = g.yawRef() - 0.5 * (t - t_step0) * cm.yaw_rate;
        const V2 vdes(std::cos(yr) * cm.v.x() - std::sin(yr) * cm.v.y(),
                      std::sin(yr) * cm.v.x() + std::cos(yr) * cm.v.y());
        const double e = (vavg - vdes).norm();
        if (s.get("verbose", 0) != 0)
          std::fprintf(stderr, "step %d t %.3f-%.3f v_avg (%.3f, %.3f) v_des (%.3f, %.3f) err %.3f\n", last_step, t_step0,
                       t, vavg.x(), vavg.y(), vdes.x(), vdes.y(), e);
        max_vel_err = std::max(max_vel_err, e);
        sum_vel_err += e;
        ++n_vel;
      }
      if (step >= 0) ++n_steps;
      last_step = step;
      c_step0 = d->com.head<2>();
      t_step0 = t;
    }
    if (csv) {
      double fl = 0, fr = 0;
      for (const auto& pc : plant.contacts()) (pc.link == "foot_L_Link" ? fl : fr) += pc.force_W.z();
      const V3 cd = d->hg.head<3>() / m;
      const V3& pl = d->p_WF[OpFrame::left_contact];
      const V3& pr = d->p_WF[OpFrame::right_contact];
      std::fprintf(csv,
                   "%.4f,%.5f,%.5f,%.5f,%.4f,%.4f,%.5f,%.4f,%.4f,%.2f,%.2f,%.2f,%.2f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,"
                   "%.4f,%.4f,%.4f,%.4f,%d,%.4f,%.1f,%d,%d\n",
                   t, d->com.x(), d->com.y(), d->com.z(), cd.x(), cd.y(), base_z, yaw, g.yawRef(), fl, fr, out.f[2],
                   out.f[5], pl.x(), pl.y(), pl.z(), pr.x(), pr.y(), pr.z(), g.target(0).x(), g.target(0).y(),
                   g.target(1).x(), g.target(1).y(), int(out.status), tilt, wall.back(),
                   int(c.contacts.contact[0].phase()), int(c.contacts.contact[1].phase()));
    }
    if (fell) break;
    simbody::VecX tau = out.tau;
    plant.step(tau, dt);
  }
  if (csv) std::fclose(csv);
  r->duration = r->ticks * dt;
  r->settle = settle;
  r->survived = !fell && r->ticks == ticks;
  r->max_tilt = max_tilt;
  r->max_track_err = max_base_err;
  stats(wall, &r->t_median_us, &r->t_p99_us, &r->t_max_us);
  double cm = 0, cp99 = 0, cmax = 0;
  stats(cpu, &cm, &cp99, &cmax);
  const bool no_viol = r->viol_torque == 0 && r->viol_friction == 0 && r->viol_unilateral == 0 && r->clamped == 0;
  const bool vel_ok = n_vel > 0 && max_vel_err <= 0.1;
  const bool heading_ok = !turn || (heading_err_turn >= 0 && heading_err_turn <= 5 * M_PI / 180);
  r->pass = r->survived && no_viol && r->fallback_ticks == 0 && max_base_err <= 0.03 && vel_ok && heading_ok;
  const V3& pb = d->p_WF[OpFrame::base];
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                ",\"robot\":\"tron1\",\"max_base_height_err_mm\":%.2f,\"steps\":%d,\"vel_err_step_max_mps\":%.4f,"
                "\"vel_err_step_mean_mps\":%.4f,\"vel_steps_evaluated\":%d,\"final_base_xy_m\":[%.3f,%.3f],"
                "\"final_yaw_deg\":%.2f,\"final_yaw_ref_deg\":%.2f,\"max_friction_excess_N\":%.3g,"
                "\"tick_cpu_us\":{\"median\":%.1f,\"p99\":%.1f,\"max\":%.1f}",
                1e3 * max_base_err, n_steps, max_vel_err, n_vel ? sum_vel_err / n_vel : 0.0, n_vel, pb.x(), pb.y(),
                yawOf(d->R_WF[OpFrame::base]) * 180 / M_PI, g.yawRef() * 180 / M_PI, fric_excess, cm, cp99, cmax);
  r->extra += buf;
  if (turn) {
    std::snprintf(buf, sizeof buf, ",\"heading_err_turn_end_deg\":%.2f,\"heading_cmd_turn_end_deg\":%.2f",
                  heading_err_turn * 180 / M_PI, yaw_cmd_at_turn_end * 180 / M_PI);
    r->extra += buf;
  }
  if (push) {
    std::snprintf(buf, sizeof buf, ",\"push\":{\"force_N\":%.1f,\"duration_s\":%.3f,\"dir_deg\":%.0f,\"impulse_Ns\":%.2f}",
                  push_force, push_duration, push_dir, push_force * push_duration);
    r->extra += buf;
  }
  return true;
}

}  // namespace keel::sim
