// keel-sim --robot g1 --scenario step_in_place: the gait layer (firmware_lib/include/keel/wbc/gait)
// that steps the TRON1, driving the G1's weighted controller (two contact groups of 4 sole points,
// 6-D swing-foot pose at the heading, CoP rows on). Criteria as the TRON1's: no fall, pelvis height
// within 30 mm, step-averaged CoM velocity within 0.1 m/s of 0, no torque / friction / unilateral
// violation of the commanded solution, no fallback tick. (The CoP of the commanded forces is not
// checked here: it is a QP constraint of every solved tick; the G1 scenarios' independent CoP
// check is in scenarios.cpp.) CTest keel_sim_g1_step_in_place (host_tests/sim/README.md "TRON1",
// "G1 stepping in place").
#include <time.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <keel/wbc/gait/gait.hpp>
#include <memory>
#include <vector>

#include "controllers.hpp"
#include "../../common/g1_stance.hpp"
#include "keel_sim/plant.hpp"
#include "keel_sim/robot_presets.hpp"
#include "keel_sim/tron1_scenarios.hpp"

namespace keel::sim {
namespace {

namespace g1 = keel::g1;
using Ctrl = keel::test::G1Controller<>;
using Gait = keel::wbc::gait::Gait<Ctrl>;
using OpFrame = g1::OpFrame;
using V3 = Eigen::Vector3d;
using V2 = Eigen::Vector2d;

double nowUs(clockid_t id) {
  timespec ts;
  clock_gettime(id, &ts);
  return 1e6 * double(ts.tv_sec) + 1e-3 * double(ts.tv_nsec);
}
void stats(std::vector<double> t, double* med, double* p99, double* mx) {
  if (t.empty()) return;
  std::sort(t.begin(), t.end());
  *med = t[t.size() / 2];
  *p99 = t[std::min(t.size() - 1, (t.size() * 99) / 100)];
  *mx = t.back();
}

}  // namespace

bool runG1GaitScenario(const std::string& name, const Settings& s, const std::string& csv_path, Result* r) {
  if (name != "step_in_place") return false;
  *r = Result();
  r->scenario = "g1_step_in_place";
  r->criteria = "G1 stepping in place with the TRON1 gait layer: no fall, pelvis height within 30 mm, step-averaged "
                "CoM velocity within 0.1 m/s of 0 (steps from 1.5 s), no violations, no fallback";
  const double duration = s.get("duration", 10), settle = 1.0, t_eval = s.get("t_eval", 1.5);
  Plant plant(g1PlantOptions());
  auto d = std::make_unique<g1::Data<double>>();
  const Eigen::Matrix<double, g1::kNq, 1> q0 = keel::test::g1NominalStance(*d, 1.2e-3);
  g1::update(*d, q0, Eigen::Matrix<double, g1::kNv, 1>::Zero().eval());
  const double pelvis_z0 = d->p_WF[OpFrame::pelvis].z();
  auto ctrl = std::make_unique<Ctrl>();
  Ctrl& c = *ctrl;
  keel::wbc::ContactParams<double> cp;
  cp.mu = 0.7;
  cp.ramp_time = s.get("ramp_time", 0.03);
  cp.f_min = s.get("f_min", 0);
  c.contacts.setParams(cp);
  c.com.weight.setConstant(100);
  c.com.kp.setConstant(s.get("com_kp", 100));
  c.com.kd.setConstant(s.get("com_kd", 20));
  c.posture.q_ref = q0.tail<g1::kNj>();
  c.regularisation.weight_vdot = 1e-4;
  c.regularisation.weight_force = 1e-4;
  c.cop.margin = s.get("cop_margin", 0.005);
  c.joint_limits.enabled = s.get("joint_limits", 0) != 0;  // on: QP failures and a fall at 2.8 s
  applyQpIterationCap(s, c);  // --set qp_max_iter=N
  c.frames[0].kr.setConstant(100);
  c.frames[0].kw.setConstant(20);

  auto gait = std::make_unique<Gait>();
  Gait& g = *gait;
  g.feet.group[0] = 0;
  g.feet.group[1] = 1;
  g.feet.foot_frame[0] = OpFrame::left_sole;
  g.feet.foot_frame[1] = OpFrame::right_sole;
  g.feet.swing_mode = keel::wbc::FrameTaskMode::kPose;
  g.feet.swing_slot[0] = 1;
  g.feet.swing_slot[1] = 2;
  g.feet.base_frame = OpFrame::pelvis;
  g.feet.base_slot = 0;
  g.feet.point_feet = false;
  // 0.3 s swings, 0.05 s double support: with 0.4 / 0.1 s the lateral sway grew until the swing
  // foot's ankle roll hit its limit (303 fallback ticks, step-averaged velocity error 0.116 m/s);
  // 0.28 / 0.30 / 0.32 s all pass (README)
  g.schedule.T_swing = s.get("T_swing", 0.3);
  g.schedule.T_double = s.get("T_double", 0.05);
  g.schedule.t_start = s.get("t_start", 0.8);
  g.start_shift_time = s.get("shift_time", 0.5);
  g.com_weight_xy_walk = s.get("w_com_xy_walk", 30);
  g.swing_weight = s.get("w_swing", 100);
  g.swing_weight_orientation = s.get("w_swing_rot", 100);
  g.swing_kp = s.get("swing_kp", 400);
  g.swing_kd = s.get("swing_kd", 40);
  g.base_weight = s.get("w_base", 100);
  g.transfer_delay = s.get("transfer_delay", 0.0);
  g.footstep.omega0 = std::sqrt(9.81 / d->com.z());
  g.footstep.T_step = g.schedule.period();
  g.footstep.step_width = std::abs(d->p_WF[OpFrame::left_sole].y() - d->p_WF[OpFrame::right_sole].y());
  g.footstep.min_width = s.get("min_width", 0.15);
  g.footstep.max_forward = 0.25;
  g.footstep.max_lateral = 0.35;
  for (int i = 0; i < 2; ++i) {
    g.swing[i].apex_height = s.get("apex", 0.05);
    g.swing[i].touchdown_height = s.get("td_height", 0.0);
  }
  g.start(c, *d, 0.0);
  plant.setState(q0, simbody::VecX::Zero(g1::kNv));
  const double dt = 1e-3, mup = cp.mu / std::sqrt(2.0), tol = 1e-6;
  const int ticks = int(duration / dt + 0.5);
  FILE* csv = csv_path.empty() ? nullptr : std::fopen(csv_path.c_str(), "w");
  std::vector<double> wall, cpu;
  bool fell = false;
  double max_z_err = 0, max_tilt = 0, max_vel_err = 0, sum_vel_err = 0;
  int last_step = -2, n_vel = 0, n_steps = 0;
  V2 c_step0 = V2::Zero();
  double t_step0 = 0;
  keel::wbc::gait::GaitCommand<double> cmd;
  for (int k = 0; k < ticks; ++k) {
    const double t = k * dt;
    simbody::VecX qs, vs;
    plant.state(&qs, &vs);
    Eigen::Matrix<double, g1::kNq, 1> q = qs;
    Eigen::Matrix<double, g1::kNv, 1> v = vs;
    q.segment<4>(3).normalize();
    g1::update(*d, q, v);
    g.update(c, *d, t, cmd);
    bool active[8];
    double caps[8], lows[8];
    for (int i = 0; i < 8; ++i) {
      active[i] = c.contacts.groupInContact(i / 4);
      caps[i] = c.contacts.normalUpper(i);
      lows[i] = c.contacts.normalLower(i);
    }
    const double w0 = nowUs(CLOCK_MONOTONIC), c0 = nowUs(CLOCK_THREAD_CPUTIME_ID);
    const auto& out = c.tick(q, v);
    cpu.push_back(nowUs(CLOCK_THREAD_CPUTIME_ID) - c0);
    wall.push_back(nowUs(CLOCK_MONOTONIC) - w0);
    ++r->ticks;
    r->noteQp(out.qp_iterations, out.qp_status == keel::qp::Status::kIterationLimit);
    if (out.fallback) {
      if (r->fallback_ticks == 0 && s.get("verbose", 0) != 0)
      {
        std::fprintf(stderr, "t=%.3f first fallback: %s\n", t, keel::wbc::toString(out.status));
        for (int j = 0; j < g1::kNj; ++j)
          if (q[7 + j] < g1::kPosLower[j] || q[7 + j] > g1::kPosUpper[j])
            std::fprintf(stderr, "  joint %s q=%.4f limits [%.4f, %.4f]\n", g1::kJointNames[j], q[7 + j],
                         g1::kPosLower[j], g1::kPosUpper[j]);
      }
      ++r->fallback_ticks;
    } else {
      bool vt = false, vf = false, vu = false;
      for (int j = 0; j < g1::kNj; ++j) vt |= std::abs(out.tau[j]) > g1::kEffortLimit[j] + tol;
      if (out.torque_clamped) ++r->clamped;
      for (int i = 0; i < 8; ++i) {
        const V3 f = out.f.segment<3>(3 * i);
        if (!active[i]) {
          vu |= f.norm() > tol;
          continue;
        }
        vf |= std::abs(f.x()) > mup * f.z() + tol || std::abs(f.y()) > mup * f.z() + tol;
        vu |= f.z() < lows[i] - tol || f.z() > caps[i] + tol;
      }
      r->viol_torque += vt;
      r->viol_friction += vf;
      r->viol_unilateral += vu;
    }
    const double z = d->p_WF[OpFrame::pelvis].z();
    const double tilt = std::acos(std::clamp(d->R_WF[OpFrame::torso](2, 2), -1.0, 1.0));
    max_tilt = std::max(max_tilt, tilt);
    if (t >= settle) max_z_err = std::max(max_z_err, std::abs(z - pelvis_z0));
    if (z < 0.45 || tilt > 0.6) fell = true;
    const int step = g.schedule.stepIndex(t);
    if (step != last_step) {
      if (last_step >= 0 && t_step0 >= t_eval) {
        const double e = ((d->com.head<2>() - c_step0) / (t - t_step0)).norm();
        if (s.get("verbose", 0) != 0) std::fprintf(stderr, "step %d t %.3f-%.3f err %.3f\n", last_step, t_step0, t, e);
        max_vel_err = std::max(max_vel_err, e);
        sum_vel_err += e;
        ++n_vel;
      }
      if (step >= 0) ++n_steps;
      last_step = step;
      c_step0 = d->com.head<2>();
      t_step0 = t;
    }
    if (csv)
      std::fprintf(csv, "%.4f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%d,%.4f\n", t, d->com.x(), d->com.y(), z,
                   d->p_WF[OpFrame::left_sole].y(), d->p_WF[OpFrame::left_sole].z(), d->p_WF[OpFrame::right_sole].y(),
                   d->p_WF[OpFrame::right_sole].z(), g.target(1).y(), int(out.status), tilt);
    if (fell) break;
    plant.step(simbody::VecX(out.tau), dt);
  }
  if (csv) std::fclose(csv);
  r->duration = r->ticks * dt;
  r->settle = settle;
  r->survived = !fell && r->ticks == ticks;
  r->max_tilt = max_tilt;
  r->max_track_err = max_z_err;
  stats(wall, &r->t_median_us, &r->t_p99_us, &r->t_max_us);
  double cm = 0, cp99 = 0, cmax = 0;
  stats(cpu, &cm, &cp99, &cmax);
  const bool no_viol = r->viol_torque == 0 && r->viol_friction == 0 && r->viol_unilateral == 0 && r->clamped == 0;
  r->pass = r->survived && no_viol && r->fallback_ticks == 0 && max_z_err <= 0.03 && n_vel > 0 && max_vel_err <= 0.1;
  char buf[512];
  std::snprintf(buf, sizeof buf,
                ",\"robot\":\"g1\",\"max_pelvis_height_err_mm\":%.2f,\"steps\":%d,\"vel_err_step_max_mps\":%.4f,"
                "\"vel_err_step_mean_mps\":%.4f,\"vel_steps_evaluated\":%d,\"final_com_xy_m\":[%.3f,%.3f],"
                "\"tick_cpu_us\":{\"median\":%.1f,\"p99\":%.1f,\"max\":%.1f},\"violations_note\":\"cop not checked\"",
                1e3 * max_z_err, n_steps, max_vel_err, n_vel ? sum_vel_err / n_vel : 0.0, n_vel, d->com.x(), d->com.y(),
                cm, cp99, cmax);
  r->extra += buf;
  return true;
}

}  // namespace keel::sim
