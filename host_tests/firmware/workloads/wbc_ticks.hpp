// Workload: full controller ticks (keel::wbc::Controller: update() → tasks/constraints → QP →
// inverse dynamics) on a recorded sequence of states from the Simbody closed loop
// (host_tests/firmware/recorded/*.hpp, written by keel-record-ticks with the configuration and
// schedule of wbc_schedule.hpp). Shared by the robot images; S = double or float.
//
// Reported:
//   hash tau        FNV-1a of every tick's τ (kNj): bitwise equal on every target. The generated
//                   dynamics call keel::math::sinCos and the orientation tasks' SO(3) log
//                   (wbc/math/so3.hpp) keel::math::atan2, so no C-library function is in the tick.
//   hash qp         FNV-1a of every tick's QP solution (v̇, f) and iteration count (bitwise too).
//   close tau_abs   Σ_ticks Σ_j |τ_j| and Σ|f|, compared within the image's CLOSE_ULPS.
//   close tau_<k>_<j>  a few torques.
//   note tau_err_*  max_j |τ_j − τ_rec,j| against the recorder's double torques (every
//                   kTauStride ticks): the max absolute [N·m] and relative to max_j |τ_rec,j|.
//   status          1 if a tick's status is not kOk where the recorder's was (the recordings
//                   have no fallback tick), or if the torque error exceeds @p tau_tol [N·m].
#pragma once

#include <cstddef>
#include <cstdint>

#include "replay.hpp"
#include "wbc_schedule.hpp"

// The image's scalar (KEEL_WBC_SCALAR=float for the *_wbc_f32 images, robots.cmake) and its
// torque tolerance against the recorder's double torques [N·m].
#ifndef KEEL_WBC_SCALAR
#define KEEL_WBC_SCALAR double
#endif
#ifndef KEEL_WBC_TAU_TOL
#define KEEL_WBC_TAU_TOL 1e-6
#endif

namespace keel::firmware {

/// One recording of recorded/<robot>_ticks.hpp as the type runControllerTicks reads:
/// `using Rec = Recording<rec::kFirstTick, rec::kTicks, rec::kTauStride, rec::kFallbackTicks,
/// rec::kQ, rec::kV, rec::kTau>;` with rec the recording's namespace.
template <int FirstTick, int Ticks, int TauStride, int FallbackTicks, const auto& Q, const auto& V, const auto& Tau>
struct Recording {
  static constexpr int kFirstTick = FirstTick, kTicks = Ticks, kTauStride = TauStride;
  static constexpr int kFallbackTicks = FallbackTicks;
  static constexpr auto& kQ = Q;
  static constexpr auto& kV = V;
  static constexpr auto& kTau = Tau;
};

/// The schedule's initial values (a struct of doubles, e.g. wbc_schedule::G1Initial) from the
/// recording's bit patterns (recorded/<robot>_ticks.hpp kInitial).
template <class Init, std::size_t N>
Init initialFromBits(const std::uint64_t (&bits)[N]) {
  static_assert(sizeof(Init) == sizeof(bits), "recording layout");
  Init in;
  double* p = &in.q0[0];
  for (std::size_t i = 0; i < N; ++i) p[i] = wbc_schedule::fromBits(bits[i]);
  return in;
}

template <class Ctrl, class Rec, class Init, class Configure, class Schedule>
int runControllerTicks(Replay& r, Ctrl& c, const Init& in, Configure configure, Schedule schedule, double tau_tol) {
  using S = typename Ctrl::JointVector::Scalar;
  using wbc_schedule::fromBits;
  using wbc_schedule::fromBits32;
  constexpr int kNq = Ctrl::kNq, kNv = Ctrl::kNv, kNj = Ctrl::kNj;
  configure(c, in);
  typename Ctrl::ConfigVector q;
  typename Ctrl::TangentVector v;
  int status = 0, bad_ticks = 0, iterations = 0;
  double tau_abs = 0, f_abs = 0, err_abs = 0, err_rel = 0;
  for (int t = 0; t < Rec::kTicks; ++t) {
    for (int i = 0; i < kNq; ++i) q[i] = S(fromBits32(Rec::kQ[t][i]));
    for (int i = 0; i < kNv; ++i) v[i] = S(fromBits32(Rec::kV[t][i]));
    schedule(c, in, Rec::kFirstTick + t);
    r.tickBegin();
    const auto& out = c.tick(q, v);
    r.tickEnd();
    if (out.status != keel::wbc::ControllerStatus::kOk && bad_ticks++ == 0) {
      r.note("first_bad_tick", double(t));
      r.note("first_bad_status", double(int(out.status)));
      r.note("first_bad_qp_status", double(int(out.qp_status)));
    }
    iterations += out.qp_iterations;
    r.hash("tau", out.tau);
    r.hash("qp", out.vdot);
    r.hash("qp", out.f);
    const double it = out.qp_iterations;
    r.hash("qp", &it, 1);
    for (int j = 0; j < kNj; ++j) tau_abs += out.tau[j] < 0 ? -double(out.tau[j]) : double(out.tau[j]);
    for (int i = 0; i < out.f.size(); ++i) f_abs += out.f[i] < 0 ? -double(out.f[i]) : double(out.f[i]);
    if (t % Rec::kTauStride == 0) {
      double e = 0, m = 0;
      for (int j = 0; j < kNj; ++j) {
        const double ref = fromBits(Rec::kTau[t / Rec::kTauStride][j]);
        const double d = double(out.tau[j]) - ref;
        e = e > (d < 0 ? -d : d) ? e : (d < 0 ? -d : d);
        m = m > (ref < 0 ? -ref : ref) ? m : (ref < 0 ? -ref : ref);
      }
      err_abs = err_abs > e ? err_abs : e;
      err_rel = err_rel > e / m ? err_rel : e / m;
    }
    if (t == 0 || t == Rec::kTicks / 2 || t == Rec::kTicks - 1) {
      char label[24] = "tau_";
      int n = 4;
      for (int d = 100; d >= 1; d /= 10) label[n++] = char('0' + (t / d) % 10);
      label[n++] = '_';
      label[n++] = '0';
      label[n] = 0;
      r.close(label, double(out.tau[0]));
      label[n - 1] = char('0' + (kNj - 1) % 10);
      r.close(label, double(out.tau[kNj - 1]));
    }
  }
  r.close("tau_abs", tau_abs);
  r.close("f_abs", f_abs);
  r.note("qp_iterations", double(iterations));
  r.note("tau_err_abs", err_abs);
  r.note("tau_err_rel", err_rel);
  r.note("bad_ticks", double(bad_ticks));
  if (bad_ticks != Rec::kFallbackTicks) status = 1;
  if (!(err_abs <= tau_tol)) status = 1;
  return status;
}

}  // namespace keel::firmware
