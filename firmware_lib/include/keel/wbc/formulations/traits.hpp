// What a formulation policy (the Controller's FormulationT parameter) is given: the robot, the
// QP solver template, the force model, the scalar, the clock and the number of frame tasks.
//
// A policy FormulationT<Traits> provides
//   template <class Ctrl> ControllerStatus solve(const Ctrl& c, const TangentVector& v, Output& out);
// which reads the controller's rows (c.rows, rows.hpp), model data (c.data), contacts
// (c.contacts), regularisation and QP settings, and writes out.vdot, out.f (world-frame point
// forces) and the qp_* fields. It returns kOk, kAssemblyOverflow, kQpFailed or
// kNonFiniteSolution; the Controller then computes τ by inverse dynamics from (v̇, f) or falls back
// (the same failure policy for every formulation, controller.hpp).
#pragma once

#include "keel/wbc/robot_traits.hpp"

namespace keel::wbc {

template <class Robot, template <typename, int, int, int> class SolverT, class ForceModelT, typename Scalar,
          class ClockT, int NFrameTasks>
struct FormulationTraits {
  using RobotType = Robot;
  using ForceModel = ForceModelT;
  using S = Scalar;
  using Clock = ClockT;
  using Sizes = WbcSizes<Robot, ForceModelT>;
  static constexpr int kNv = Robot::kNv, kNj = Robot::kNj;
  static constexpr int kNc = Sizes::kNc, kNg = Sizes::kNg, kNf = 3 * kNc;
  static constexpr int kNFrameTasks = NFrameTasks;
  template <int N, int NEq, int NIn>
  using Solver = SolverT<Scalar, N, NEq, NIn>;
};

}  // namespace keel::wbc
