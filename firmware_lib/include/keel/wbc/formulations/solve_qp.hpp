// The QP call every single-QP formulation policy makes (weighted, momentum, WBIC, WBLC): timed
// with the policy's clock, reported into the controller output, mapped to the controller status.
#pragma once

#include <cstdint>

#include <keel/qp/types.hpp>

#include "keel/wbc/common.hpp"
#include "keel/wbc/status.hpp"

namespace keel::wbc {

/// Solves P once and reports it: out.qp_status, qp_iterations, qp_primal_residual,
/// qp_dual_residual, qp_objective and t_solve_ns [ns, Clock::nowNs()].
/// @return kQpFailed unless the solver returned optimal, kNonFiniteSolution if z(0:P.n) is not
///         finite (the solver zeroes z beyond n), else kOk.
template <class Clock, class Solver, class Problem, class Settings, class Result, class Output>
ControllerStatus solveQp(Solver& solver, const Problem& P, const Settings& settings, Result& result, Output& out) {
  const std::int64_t t0 = Clock::nowNs();
  out.qp_status = solver.solve(P, settings, result);
  out.t_solve_ns = Clock::nowNs() - t0;
  out.qp_iterations = result.iterations;
  out.qp_primal_residual = result.primal_residual;
  out.qp_dual_residual = result.dual_residual;
  out.qp_objective = result.objective;
  if (out.qp_status != keel::qp::Status::kOptimal) return ControllerStatus::kQpFailed;
  if (!allFinite(result.z.head(P.n))) return ControllerStatus::kNonFiniteSolution;
  return ControllerStatus::kOk;
}

}  // namespace keel::wbc
