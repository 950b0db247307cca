// The controllers the host tests share, each compiled once instead of once per test file.
//
// A G1 controller with its formulation is the most expensive thing in the build to compile
// (Controller::tick instantiates the formulation's whole solve path; clean CI build of ab6ecec,
// one translation unit each: weighted QP 23 s, hierarchical QP 22 s, momentum-based 17 s, WBIC
// 92 s, WBLC 89 s — the last two mostly the task projection's fixed-size eigen-decompositions —
// and keel-sim's all-formulation controller 187 s). Every test file used to instantiate its own
// copy. Here the types are named once (keel::test::G1Controller<Policy, Clock> …) and declared
// `extern template`; instantiate_*.cpp define them, one file per type so the two cores build
// them in parallel, under the firmware flags (-fno-exceptions -fno-rtti -Werror, so this is also
// the check that every formulation compiles as firmware) and with -fstack-usage (the .su files in
// the build tree give each tick's frame sizes). The four alternative formulations are compiled
// once, together, in G1SelectableController (keel-sim's controller; the formulation tests select
// the kind), not once per formulation and again for keel-sim.
//
// Using these types is what shares them: a test that spells its own controller type (another
// solver alias, clock or force model) still compiles its own copy, which is correct, only slower.
// The solver is keel::qp::Solver itself (its defaulted iteration-capacity parameter is matched
// by C++17's template-template argument rules), never a per-file alias template: a local
// `template <…> using QpSolver = keel::qp::Solver<…>` names a *different* controller type.
#pragma once

#include <cstdint>
#include <ctime>

#include <keel/qp/solver.hpp>
#include <keel/wbc/controller.hpp>
#include <keel/wbc/formulations/hierarchical_policy.hpp>
#include <keel/wbc/formulations/momentum_policy.hpp>
#include <keel/wbc/formulations/selectable_policy.hpp>
#include <keel/wbc/formulations/wbic_policy.hpp>
#include <keel/wbc/formulations/wblc_policy.hpp>
#include <keel/wbc/formulations/weighted_policy.hpp>
#include <keel/wbc/robots/g1.hpp>
#include <keel/wbc/robots/tron1.hpp>

#include "faultable_solver.hpp"

namespace keel::test {

/// Host timing hook for Controller's Clock: CLOCK_MONOTONIC [ns].
struct MonotonicClock {
  static std::int64_t nowNs() {
    timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return std::int64_t(ts.tv_sec) * 1000000000 + ts.tv_nsec;
  }
};

/// The G1 controller of keel-sim and the timing workloads: pyramid friction, 8 sole points,
/// 6 frame tasks, formulation policy P (weighted QP by default), timing hook Clock.
template <template <class> class P = keel::wbc::WeightedPolicy, class Clock = keel::wbc::NullClock,
          typename S = double>
using G1Controller =
    keel::wbc::Controller<keel::wbc::G1Robot, keel::qp::Solver, keel::wbc::DirectForce, S, Clock, 6, P>;

/// keel-sim's G1 controller, and the one the formulation tests use: every formulation, chosen
/// at run time (formulation.kind, SelectablePolicy; one compile of all five solve paths instead of
/// one per formulation and another for keel-sim), the QP wrapped by FaultableSolver (a forced
/// iteration cap for fault injection; keel::qp::Solver when QpFault::force_cap is off), and
/// CLOCK_MONOTONIC phase timing.
using G1SelectableController = keel::wbc::Controller<keel::wbc::G1Robot, FaultableSolver, keel::wbc::DirectForce,
                                                     double, MonotonicClock, 6, keel::wbc::SelectablePolicy>;

/// The TRON1 controller (pyramid friction, 2 foot points), weighted QP.
template <typename S = double>
using Tron1Controller = keel::wbc::Controller<keel::wbc::Tron1Robot, keel::qp::Solver, keel::wbc::DirectForce, S>;

}  // namespace keel::test

// Defined in instantiate_*.cpp (keep the lists equal; cross builds compile the first only).
extern template class keel::wbc::Controller<keel::wbc::G1Robot, keel::qp::Solver>;
extern template class keel::wbc::Controller<keel::wbc::G1Robot, keel::qp::Solver, keel::wbc::DirectForce, double,
                                            keel::test::MonotonicClock>;
extern template class keel::wbc::Controller<keel::wbc::G1Robot, keel::qp::Solver, keel::wbc::DirectForce, float>;
extern template class keel::wbc::Controller<keel::wbc::G1Robot, keel::test::FaultableSolver, keel::wbc::DirectForce,
                                            double, keel::test::MonotonicClock, 6, keel::wbc::SelectablePolicy>;
extern template class keel::wbc::Controller<keel::wbc::Tron1Robot, keel::qp::Solver>;
extern template class keel::wbc::Controller<keel::wbc::Tron1Robot, keel::qp::Solver, keel::wbc::DirectForce, float>;
