// The G1 controller workload of the timing budgets (issue 5), Simbody-free so that it also
// builds for aarch64 (KEEL_BUILD_TARGET_TESTS).
//
// What the controller reads each tick (G1Input, 100 doubles, trivially copyable so it travels
// through a keel::loop::SpscChannel):
//   q (kNq = 36), v (kNv = 35)                            the sensed state
//   CoM reference c, ċ, c̈ (9)                             ComTask
//   swing-foot pose reference p, ṗ, p̈, R (18), swing flag  FrameTask frames[1] on right_sole
//   right_down                                             level command of the right foot:
//       1 → 0 requests a lift-off (ramp-down from the last solved normal forces), 0 → 1 a
//       touch-down (ramp-up). A level, not an edge, so a skipped input never loses a switch.
// The configuration (weights, gains, μ, f_min, CoP margin) is fixed by configureG1(), identical
// to keel-sim's single_leg scenario as it was before 0da9f5e (host_tests/sim/src/scenarios.cpp:
// baseConfigure, com_kp 100, com_kd 20, cop_margin 5 mm, f_min_swing 5 N, swing pose weights
// 100/100, leg posture weight 1, no load-shared tangential term — keel-sim's `--set
// w_leg_posture=1 --set w_share=0`; kept so that the instruction budgets and hashes measure the
// same workload). The replay of a keel-sim recording checks that claim: its first pass must
// reproduce the recorded torques bit for bit (two_core_run.cpp; record_fixture.cmake).
//
// Two input sources:
//   * syntheticInput(k): a deterministic 10 s sequence (double support, CoM shift over the left
//     sole, right-foot lift-off ramp, single support with a 5 cm lift, touch-down ramp, shift
//     back), joint motion on the waist and arms. Computed with keel::math::sincos (IEEE basic
//     operations only), so it is bitwise identical on every target: the determinism hash, the
//     instruction-count gate and the benchmark use it.
//   * a keel-sim recording (G1RecordedTick: input + the torques keel-sim commanded), read by
//     the two-core run.
#pragma once

#include <cstdint>
#include <cstring>

#include <keel/math/sincos.hpp>
#include <keel/qp/solver.hpp>
#include <keel/wbc/controller.hpp>
#include <keel/wbc/robots/g1.hpp>

#include "../common/controllers/controllers.hpp"
#include "../common/g1_stance.hpp"

namespace keel::timing {

namespace g1 = keel::g1;
constexpr int kNq = g1::kNq, kNv = g1::kNv, kNj = g1::kNj;

/// The G1 controller of keel-sim (pyramid friction, 8 sole points) with a timing Clock (NullClock
/// and keel::test::MonotonicClock are compiled once, in keel_test_controllers).
template <class Clock = keel::wbc::NullClock>
using G1Controller = keel::test::G1Controller<keel::wbc::WeightedPolicy, Clock>;

/// References of one tick (see the file comment). Units: m, m/s, m/s², R_WF.
struct G1Refs {
  double c[3], cd[3], cdd[3];
  double p[3], v[3], a[3], R[9];  ///< R column-major (Eigen's storage)
  double swing;                   ///< 1: swing-foot task enabled
  double right_down;              ///< 1: right foot commanded in contact
};
struct G1Input {
  double q[kNq];
  double v[kNv];
  G1Refs r;
};
/// One tick of a keel-sim recording: what the controller read and the torques it commanded.
struct G1RecordedTick {
  G1Input in;
  double tau[kNj];
};
static_assert(sizeof(G1Input) == 100 * sizeof(double), "G1Input: 100 doubles, no padding");
static_assert(sizeof(G1RecordedTick) == 129 * sizeof(double), "G1RecordedTick: 129 doubles");

/// Recording file: the 8 bytes "KEELREC1", int64 doubles per tick (129), int64 tick count,
/// then the ticks (host byte order, IEEE-754 doubles).
inline constexpr char kRecordingMagic[9] = "KEELREC1";

/// The kind of a tick, from the contact phases before it runs.
enum class TickKind : int { kDoubleSupport = 0, kSingleSupport = 1, kContactSwitch = 2 };
inline const char* toString(TickKind k) {
  switch (k) {
    case TickKind::kDoubleSupport: return "double_support";
    case TickKind::kSingleSupport: return "single_support";
    case TickKind::kContactSwitch: return "contact_switch";
  }
  return "?";
}

template <class Ctrl>
TickKind classify(const Ctrl& c) {
  bool ramp = false, all_in = true;
  for (int k = 0; k < Ctrl::kNc; ++k) {
    const auto ph = c.contacts.contact[k].phase();
    ramp |= ph == keel::wbc::ContactPhase::kRampDown || ph == keel::wbc::ContactPhase::kRampUp;
    all_in &= c.contacts.contact[k].inContact();
  }
  return ramp ? TickKind::kContactSwitch : (all_in ? TickKind::kDoubleSupport : TickKind::kSingleSupport);
}

/// FORMAT.md §6.1 nominal joints (hip pitch −0.312, knee 0.669, ankle pitch −0.357, shoulder
/// pitch 0.2, shoulder roll ±0.2, elbow 0.6), pelvis placed so that the mean sole-point height
/// is −penetration [m] (keel-sim's nominalStance).
inline Eigen::Matrix<double, kNq, 1> nominalStance(g1::Data<double>& d, double penetration = 1.2e-3) {
  return keel::test::g1NominalStance(d, penetration);
}

/// keel-sim's single_leg configuration of the controller (see the file comment).
template <class Ctrl>
void configureG1(Ctrl& c, const Eigen::Matrix<double, kNq, 1>& q0) {
  for (int k = 0; k < 8; ++k) {
    c.contacts.contact[k].params.mu = 0.7;
    c.contacts.contact[k].params.f_min = k >= 4 ? 5.0 : 0.0;  // the swing foot stays loaded
  }
  c.com.weight.setConstant(100);
  c.com.kp.setConstant(100);
  c.com.kd.setConstant(20);
  c.frames[0].enabled = true;  // pelvis orientation, upright
  c.frames[0].frame = g1::OpFrame::pelvis;
  c.frames[0].mode = keel::wbc::FrameTaskMode::kOrientation;
  c.frames[0].weight_orientation = 10;
  c.posture.q_ref = q0.tail<kNj>();
  c.posture.weight.setOnes();
  c.regularisation.weight_vdot = 1e-4;
  c.regularisation.weight_force = 1e-4;
  c.cop.margin = 0.005;
  c.no_slip.kd = 0;
  c.joint_limits.enabled = false;  // keel-sim's default (joint_limits=0)
}

/// The state of the tick that runs the QP to the controller's cap (the tick gate's at_cap region,
/// keel_g1_tick_bench's type capped): the QP made infeasible (μ = 0 at every contact, torque
/// limits at 0.5 %; G1Stance.QpFallbackOnIterationCapAndInfeasibility's variant 0) and solved
/// cold, so GI adds rows until the cap, since its certificate of infeasibility needs more than 50
/// iterations. The iteration cap itself is left as it is.
template <class Ctrl>
void makeQpInfeasible(Ctrl& c) {
  c.torque_limits.scale = 0.005;
  for (int p = 0; p < Ctrl::kNc; ++p) c.contacts.contact[p].params.mu = 0.0;
  c.qp_settings.warm_start = false;
}

/// Whether a tick's QP stopped at the controller's iteration cap (kIterationLimit after exactly
/// qp_settings.max_iter iterations): what the capped workloads above must produce.
template <class Ctrl>
bool qpStoppedAtCap(const Ctrl& c, const typename Ctrl::Output& out) {
  return out.qp_status == keel::qp::Status::kIterationLimit && out.qp_iterations == c.qp_settings.max_iter;
}

/// Applies a tick's references to the controller (before tick()). The swing task and the
/// contact switches follow keel-sim's single_leg scenario.
template <class Ctrl>
void applyRefs(Ctrl& c, const G1Refs& r) {
  using V3 = Eigen::Vector3d;
  c.com.c_ref = V3(r.c[0], r.c[1], r.c[2]);
  c.com.cd_ref = V3(r.cd[0], r.cd[1], r.cd[2]);
  c.com.cdd_ref = V3(r.cdd[0], r.cdd[1], r.cdd[2]);
  const auto ph = c.contacts.contact[4].phase();
  const bool down_now = ph == keel::wbc::ContactPhase::kActive || ph == keel::wbc::ContactPhase::kRampUp;
  auto& f = c.frames[1];
  if (r.right_down == 0 && down_now) {
    for (int k = 4; k < 8; ++k) {
      const double fz = c.output().f[3 * k + 2];
      c.contacts.contact[k].liftOff(fz > 0 ? fz : 0.0);
    }
    f.enabled = true;
    f.frame = g1::OpFrame::right_sole;
    f.mode = keel::wbc::FrameTaskMode::kPose;
    f.weight_position = 100;
    f.weight_orientation = 100;
  }
  if (r.swing != 0) {
    f.p_ref = V3(r.p[0], r.p[1], r.p[2]);
    f.v_ref = V3(r.v[0], r.v[1], r.v[2]);
    f.a_ref = V3(r.a[0], r.a[1], r.a[2]);
    std::memcpy(f.R_ref.data(), r.R, sizeof(r.R));
  }
  if (r.right_down != 0 && !down_now) {
    for (int k = 4; k < 8; ++k) c.contacts.contact[k].touchDown();
    f.enabled = false;
  }
}

/// Minimum-jerk blend s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ of (t − t0)/T and its time derivatives.
struct Blend {
  double s, ds, dds;
};
inline Blend minJerk(double t, double t0, double T) {
  if (t <= t0) return {0, 0, 0};
  if (t >= t0 + T) return {1, 0, 0};
  const double x = (t - t0) / T;
  return {x * x * x * (10 - 15 * x + 6 * x * x), 30 * x * x * (1 - x) * (1 - x) / T,
          60 * x * (1 - x) * (1 - 2 * x) / (T * T)};
}

/// The deterministic synthetic sequence (see the file comment), 1 kHz, kSyntheticTicks long.
class SyntheticG1 {
 public:
  static constexpr int kSyntheticTicks = 10000;  ///< 10 s
  // Schedule [s]: keel-sim single_leg with hold = 3 s.
  static constexpr double t_shift = 0.5, T_shift = 1.5, t_lift = 2.0, t_up = 2.06, T_lift = 1.0,
                          t_down = 6.06, t_touch = 7.06, t_back = 7.26, T_back = 1.5, lift = 0.05,
                          swing_in = 0.03;

  SyntheticG1() {
    q0 = nominalStance(d_);
    g1::update(d_, q0, Eigen::Matrix<double, kNv, 1>::Zero().eval());
    com0 = d_.com;
    p_left = d_.p_WF[g1::OpFrame::left_sole];
    p_right = d_.p_WF[g1::OpFrame::right_sole];
    R_right = d_.R_WF[g1::OpFrame::right_sole];
  }

  /// Input of tick k (any k ≥ 0; the schedule repeats every kSyntheticTicks).
  void input(long k, G1Input& in) const {
    const double t = 1e-3 * static_cast<double>(k % kSyntheticTicks);
    for (int i = 0; i < kNq; ++i) in.q[i] = q0[i];
    for (int i = 0; i < kNv; ++i) in.v[i] = 0;
    // waist and arms (joints 12..28): ±0.05 rad at 0.5 Hz, phase per joint
    const double w = 2 * 3.141592653589793 * 0.5;
    for (int j = 12; j < kNj; ++j) {
      double s, c;
      keel::math::sincos(w * t + j, s, c);
      in.q[7 + j] += 0.05 * s;
      in.v[6 + j] = 0.05 * w * c;
    }
    // CoM over the left sole and back (min-jerk)
    const Blend b1 = minJerk(t, t_shift, T_shift), b2 = minJerk(t, t_back, T_back);
    const double s = b1.s - b2.s, ds = b1.ds - b2.ds, dds = b1.dds - b2.dds;
    for (int i = 0; i < 3; ++i) {
      const double dc = i == 2 ? 0.0 : p_left[i] - com0[i];
      in.r.c[i] = com0[i] + s * dc;
      in.r.cd[i] = ds * dc;
      in.r.cdd[i] = dds * dc;
    }
    // right foot: lifted 5 cm and 3 cm inwards between t_up and t_down + T_lift
    const bool lifted = t >= t_lift && t < t_touch;
    const Blend up = minJerk(t, t_up, T_lift), dn = minJerk(t, t_down, T_lift);
    for (int i = 0; i < 3; ++i) {
      in.r.p[i] = p_right[i];
      in.r.v[i] = in.r.a[i] = 0;
    }
    in.r.p[2] += lift * (up.s - dn.s);
    in.r.v[2] = lift * (up.ds - dn.ds);
    in.r.a[2] = lift * (up.dds - dn.dds);
    in.r.p[1] += swing_in * (up.s - dn.s);
    in.r.v[1] = swing_in * (up.ds - dn.ds);
    in.r.a[1] = swing_in * (up.dds - dn.dds);
    std::memcpy(in.r.R, R_right.data(), sizeof(in.r.R));
    in.r.swing = lifted ? 1 : 0;
    in.r.right_down = lifted ? 0 : 1;
  }

  Eigen::Matrix<double, kNq, 1> q0;
  Eigen::Vector3d com0, p_left, p_right;
  Eigen::Matrix3d R_right;

 private:
  g1::Data<double> d_;
};

/// Runs one tick from an input record.
template <class Ctrl>
const typename Ctrl::Output& tickFromInput(Ctrl& c, const G1Input& in) {
  applyRefs(c, in.r);
  const Eigen::Map<const Eigen::Matrix<double, kNq, 1>> q(in.q);
  const Eigen::Map<const Eigen::Matrix<double, kNv, 1>> v(in.v);
  return c.tick(q, v);
}

/// FNV-1a 64 over the IEEE-754 bit patterns of n doubles.
inline std::uint64_t fnv1a(std::uint64_t h, const double* x, int n) {
  for (int i = 0; i < n; ++i) {
    std::uint64_t b;
    std::memcpy(&b, &x[i], sizeof b);
    for (int k = 0; k < 8; ++k) {
      h ^= (b >> (8 * k)) & 0xffu;
      h *= 0x100000001b3ull;
    }
  }
  return h;
}
inline constexpr std::uint64_t kFnvOffset = 0xcbf29ce484222325ull;

}  // namespace keel::timing
