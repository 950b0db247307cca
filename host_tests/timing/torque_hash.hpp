// The determinism workload: 10 s of the synthetic G1 sequence (g1_workload.hpp) through a fresh
// controller; FNV-1a 64 of every commanded torque's IEEE-754 bit pattern, in tick order.
#pragma once

#include <memory>

#include "g1_workload.hpp"

namespace keel::timing {

struct TorqueHashResult {
  std::uint64_t hash = kFnvOffset;
  long ticks = 0;
  long by_kind[3] = {0, 0, 0};  ///< TickKind counts
  long not_ok = 0;              ///< ticks whose status was not kOk (fallback torques)
  long qp_iterations = 0;       ///< total GI iterations
  double tau_first[kNj] = {}, tau_last[kNj] = {};
};

/// Runs n ticks of SyntheticG1 (default 10 s) on a fresh controller.
inline TorqueHashResult torqueHash(long n = SyntheticG1::kSyntheticTicks) {
  TorqueHashResult r;
  auto gen = std::make_unique<SyntheticG1>();
  auto ctrl = std::make_unique<G1Controller<>>();
  configureG1(*ctrl, gen->q0);
  G1Input in;
  for (long k = 0; k < n; ++k) {
    gen->input(k, in);
    applyRefs(*ctrl, in.r);
    ++r.by_kind[static_cast<int>(classify(*ctrl))];
    const Eigen::Map<const Eigen::Matrix<double, kNq, 1>> q(in.q);
    const Eigen::Map<const Eigen::Matrix<double, kNv, 1>> v(in.v);
    const auto& out = ctrl->tick(q, v);
    r.hash = fnv1a(r.hash, out.tau.data(), kNj);
    if (out.status != keel::wbc::ControllerStatus::kOk) ++r.not_ok;
    r.qp_iterations += out.qp_iterations;
    if (k == 0)
      for (int j = 0; j < kNj; ++j) r.tau_first[j] = out.tau[j];
    for (int j = 0; j < kNj; ++j) r.tau_last[j] = out.tau[j];
    ++r.ticks;
  }
  return r;
}

}  // namespace keel::timing
