// The controller configuration and reference schedule of the recorded controller-tick sequences
// (images `g1_wbc`, `tron1_wbc` and their float variants), shared by the host recorder
// (host_tests/sim/src/record_ticks.cpp, which runs them in closed loop on the Simbody plant) and
// the firmware images that replay the recorded states. One source, so the image's controller is
// the recorder's controller.
//
// Everything here uses IEEE-754 basic operations only (no libm): references computed on the
// M7, on aarch64 and on x86-64 are bitwise identical.
//
// G1 (8 sole points, 2 feet), t = k·dt:
//   configuration = keel-sim's stand (host_tests/sim/src/scenarios.cpp baseConfigure): μ = 0.7,
//   CoM w = 100, k_p = 100, k_d = 20, pelvis orientation w = 10, posture to q0, regularisation
//   1e-4, CoP margin 5 mm; the right foot's points keep f_min = 5 N until lift-off.
//   CoM: min-jerk shift from c0 to over the left sole origin (height kept) in [0.1, 1.1] s.
//   Contact switch at tick kG1LiftOffTick (1.2 s): liftOffGroup(1) (the right foot's normal-force
//   caps ramp to 0 over 50 ms, then the group leaves the contact set) and a pose task holds the
//   right sole where it started (w = 100 position and orientation).
// TRON1 (2 point feet): CoM w = 100 to c0 + a 2 cm min-jerk shift towards the left foot in
//   [0.02, 0.27] s, base orientation w = 10, posture to q0 (zero joints), μ = 0.7.
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>

#include <Eigen/Core>

namespace keel::firmware::wbc_schedule {

inline constexpr double kDt = 1e-3;
inline constexpr int kG1LiftOffTick = 1200;

/// Minimum-jerk blend s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ of t over [t0, t0 + T] and its time derivatives.
template <typename S>
struct Blend {
  S s, ds, dds;
};
template <typename S>
Blend<S> minJerk(S t, S t0, S T) {
  if (t <= t0) return {S(0), S(0), S(0)};
  if (t >= t0 + T) return {S(1), S(0), S(0)};
  const S x = (t - t0) / T;
  return {x * x * x * (S(10) - S(15) * x + S(6) * x * x), S(30) * x * x * (S(1) - x) * (S(1) - x) / T,
          S(60) * x * (S(1) - x) * (S(1) - S(2) * x) / (T * T)};
}

/// Initial values a schedule needs (computed once by the recorder from q0, stored with the
/// recording as double bit patterns so every target starts from the same numbers).
struct G1Initial {
  double q0[36];         ///< nominal stance (scenarios.cpp nominalStance)
  double com0[3];        ///< CoM at q0 [m]
  double p_left[3];      ///< left_sole origin at q0 [m]
  double p_right[3];     ///< right_sole origin at q0 [m]
  double R_right[9];     ///< right_sole orientation at q0, column-major
};
struct Tron1Initial {
  double q0[13];
  double com0[3];
  double p_left[3];      ///< left_contact point at q0 [m]
};

template <typename S, int N>
Eigen::Matrix<S, N, 1> vec(const double (&x)[N]) {
  Eigen::Matrix<S, N, 1> r;
  for (int i = 0; i < N; ++i) r[i] = S(x[i]);
  return r;
}

/// G1 configuration (before the first tick). Ctrl = keel::wbc::Controller<G1Robot, ...>,
/// OpFrame = keel::g1::OpFrame.
template <class OpFrame, class Ctrl>
void g1Configure(Ctrl& c, const G1Initial& in) {
  using S = std::decay_t<decltype(c.dt)>;
  for (int k = 0; k < 8; ++k) {
    c.contacts.contact[k].params.mu = S(0.7);
    c.contacts.contact[k].params.f_min = k >= 4 ? S(5) : S(0);
  }
  c.com.c_ref = vec<S>(in.com0);
  c.com.weight.setConstant(S(100));
  c.com.kp.setConstant(S(100));
  c.com.kd.setConstant(S(20));
  c.cop.margin = S(0.005);
  c.no_slip.kd = S(0);
  c.frames[0].enabled = true;
  c.frames[0].frame = OpFrame::pelvis;
  c.frames[0].mode = keel::wbc::FrameTaskMode::kOrientation;
  c.frames[0].weight_orientation = S(10);
  for (int j = 0; j < Ctrl::kNj; ++j) c.posture.q_ref[j] = S(in.q0[7 + j]);
  c.regularisation.weight_vdot = S(1e-4);
  c.regularisation.weight_force = S(1e-4);
  // as keel-sim (joint_limits=0 by default there) and the recorder: no joint-position rows
  c.joint_limits.enabled = false;
}

/// G1 references and events before tick k (absolute tick index, t = k·dt).
template <class OpFrame, class Ctrl>
void g1Schedule(Ctrl& c, const G1Initial& in, int k) {
  using S = std::decay_t<decltype(c.dt)>;
  using V3 = Eigen::Matrix<S, 3, 1>;
  const V3 c0 = vec<S>(in.com0);
  V3 dc = vec<S>(in.p_left) - c0;
  dc.z() = S(0);
  const Blend<S> b = minJerk<S>(S(k) * S(kDt), S(0.1), S(1.0));
  c.com.c_ref = c0 + b.s * dc;
  c.com.cd_ref = b.ds * dc;
  c.com.cdd_ref = b.dds * dc;
  if (k == kG1LiftOffTick) {
    c.liftOffGroup(1);
    auto& f = c.frames[1];
    f.enabled = true;
    f.frame = OpFrame::right_sole;
    f.mode = keel::wbc::FrameTaskMode::kPose;
    f.weight_position = S(100);
    f.weight_orientation = S(100);
    f.p_ref = vec<S>(in.p_right);
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) f.R_ref(i, j) = S(in.R_right[3 * j + i]);
    f.v_ref.setZero();
    f.a_ref.setZero();
  }
}

template <class OpFrame, class Ctrl>
void tron1Configure(Ctrl& c, const Tron1Initial& in) {
  using S = std::decay_t<decltype(c.dt)>;
  for (int k = 0; k < 2; ++k) c.contacts.contact[k].params.mu = S(0.7);
  c.com.c_ref = vec<S>(in.com0);
  c.com.weight.setConstant(S(100));
  c.frames[0].enabled = true;
  c.frames[0].frame = OpFrame::base;
  c.frames[0].mode = keel::wbc::FrameTaskMode::kOrientation;
  c.frames[0].weight_orientation = S(10);
  for (int j = 0; j < Ctrl::kNj; ++j) c.posture.q_ref[j] = S(in.q0[7 + j]);
  c.regularisation.weight_vdot = S(1e-4);
  c.regularisation.weight_force = S(1e-4);
  // as keel-sim (joint_limits=0 by default there) and the recorder: no joint-position rows
  c.joint_limits.enabled = false;
}

template <class Ctrl>
void tron1Schedule(Ctrl& c, const Tron1Initial& in, int k) {
  using S = std::decay_t<decltype(c.dt)>;
  using V3 = Eigen::Matrix<S, 3, 1>;
  const V3 c0 = vec<S>(in.com0);
  V3 dc = vec<S>(in.p_left) - c0;
  dc.x() = S(0);
  dc.z() = S(0);
  const S scale = S(0.02) / dc.norm();  // 2 cm towards the left foot
  dc *= scale;
  const Blend<S> b = minJerk<S>(S(k) * S(kDt), S(0.02), S(0.25));
  c.com.c_ref = c0 + b.s * dc;
  c.com.cd_ref = b.ds * dc;
  c.com.cdd_ref = b.dds * dc;
}

/// Float-appropriate controller settings (Scalar = float; ε = 1.19e-7):
///   QP tol_primal 1e-5 (≈ 84 ε relative to 1 + |b|; the solver raises anything below 64 ε to 64 ε),
///   torque_tolerance 1e-3 N·m (|τ| ≤ 139 N·m carries an ulp of up to 1.5e-5 N·m, and τ is
///   recomputed from v̇ and f after the solve, so the QP's torque rows hold only to ~1e-4 N·m).
template <class Ctrl>
void floatSettings(Ctrl& c) {
  c.qp_settings.tol_primal = 1e-5;
  c.qp_settings.tol_dual = 1e-5;
  c.torque_tolerance = 1e-3f;
}

/// Bit-pattern storage of the recordings (exact on every IEEE-754 target).
inline double fromBits(std::uint64_t b) {
  double x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}
inline float fromBits32(std::uint32_t b) {
  float x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}

}  // namespace keel::firmware::wbc_schedule
