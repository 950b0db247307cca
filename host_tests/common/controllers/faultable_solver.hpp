// keel::qp::Solver with a forced-iteration-cap switch, for fault injection (keel-sim's `qp_cap`
// fault, host_tests/sim/include/keel_sim/faults.hpp) and the tests of the controller's reaction.
//
// Forced, because in the stand the real solver needs 0 Goldfarb–Idnani iterations (the
// equality-constrained minimum already satisfies every inequality), so no run-time cap can make
// it fail there. While QpFault::force_cap is set, solve() runs with max_iter = 0 and no warm start
// and reports kIterationLimit (the result z is the solver's best iterate at the cap); otherwise
// it is keel::qp::Solver::solve, unchanged.
#pragma once

#include <keel/qp/solver.hpp>

namespace keel::test {

struct QpFault {
  // Per thread: keel-sim's showcase runs scenarios on several threads, each with its own faults.
  static inline thread_local bool force_cap = false;
};

template <typename S, int N, int NEq, int NIn>
class FaultableSolver : public keel::qp::Solver<S, N, NEq, NIn> {
  using Base = keel::qp::Solver<S, N, NEq, NIn>;

 public:
  keel::qp::Status solve(const typename Base::ProblemType& p, const keel::qp::Settings& s,
                         typename Base::ResultType& r) {
    if (!QpFault::force_cap) return Base::solve(p, s, r);
    keel::qp::Settings capped = s;
    capped.max_iter = 0;
    capped.warm_start = false;
    if (Base::solve(p, capped, r) == keel::qp::Status::kOptimal) r.status = keel::qp::Status::kIterationLimit;
    return r.status;
  }
};

}  // namespace keel::test
