// The controller's task stack projected in priority order (WBIC and WBLC, Kim et al. 2019/2020):
//   1. the contact constraint (no-slip rows of the groups in contact: J_c q̈ = −J̇_c q̇ − K_d J_c q̇),
//   2. the centroidal momentum task, 3. the CoM task, 4. the frame tasks in index order (base /
//   torso orientation first, then feet and hands as configured), 5. the posture task.
// Rows of zero weight are left out; the weights otherwise do not matter (strict priorities).
//
// Contact damping. The contact task comes first and is held exactly, so nothing below it can act
// on the contact velocity: with the rows' own target (J_c q̈ = −J̇_c q̇ − K_d J_c q̇, K_d =
// ContactNoSlipConstraint::kd, 0 by default) a measured contact velocity J_c q̇ ≠ 0 is commanded
// to persist (ẍ_c = 0), and every lower task is solved consistently with feet that keep moving.
// On the G1 in Simbody the feet rock at the first contact (ankle pitch rate 0.36 rad/s after one
// tick, from the settling of the 1.2 mm initial penetration); with K_d = 0 the HQP falls at
// 1.2 s, WBIC at 0.5 s and WBLC drifts 17.9 mm. (The weighted QP, where the CoM task is soft
// against the posture, recovers without it.) The prioritised formulations therefore add their own
// contact-velocity feedback, a Baumgarte stabilisation of the contact constraint (J. Baumgarte,
// "Stabilization of constraints and integrals of motion in dynamical systems", Comput. Methods
// Appl. Mech. Eng. 1(1), 1972): ẍ_c,des = −K_d,f J_c q̇ on the no-slip rows of the groups in
// contact, K_d,f = the policy's contact_kd, on top of the rows' K_d (contactTargets below). With
// K_d,f = 20 /s the contact velocity decays with a 50 ms time constant.
#pragma once

#include <type_traits>

#include "keel/wbc/formulations/task_projection.hpp"

namespace keel::wbc {

/// Rows of a row block with a positive weight (TaskRows) / every active row (ConstraintRows).
template <int R>
struct RowUse {
  bool use[R > 0 ? R : 1] = {};
  bool operator[](int i) const { return use[i]; }
};

/// Marks the no-slip rows (motion rows on v̇) of the groups in contact, from the layout of the
/// last ContactNoSlipConstraint::write (full, edge or point rows; contact_no_slip.hpp).
template <class Ctrl, int R>
void contactMotionRows(const Ctrl& c, RowUse<R>& u) {
  for (int i = 0; i < R; ++i) u.use[i] = false;
  for (int g = 0; g < Ctrl::kNg; ++g)
    if (c.no_slip.group_motion[g])
      for (int i = 0; i < c.no_slip.group_rows[g]; ++i) u.use[c.no_slip.group_row0[g] + i] = true;
}

/// Targets of the no-slip rows with the formulation's contact damping (see "Contact damping"):
/// b_i = lower_i − kd (A_v,i v) on the motion rows of the groups in contact, lower_i elsewhere
/// (zero-wrench rows). v: measured velocity (NV) [m/s, rad/s]; kd [1/s].
template <class Ctrl, class VecV, typename S, int R>
void contactTargets(const Ctrl& c, const VecV& v, S kd, Eigen::Matrix<S, R, 1>& b) {
  const auto& ns = c.rows.no_slip;
  RowUse<R> u;
  contactMotionRows(c, u);
  for (int i = 0; i < R; ++i) b[i] = i < ns.rows ? ns.lower[i] : S(0);
  if (!(kd > S(0))) return;
  for (int i = 0; i < ns.rows; ++i)
    if (u[i]) b[i] -= kd * (ns.A_v.row(i) * v).value();
}

/// Runs the projection on c's rows, the contact rows with the damping kd [1/s] (contactTargets;
/// v: measured velocity). False if M is not positive definite or a task's eigen-decomposition
/// did not converge (DynamicallyConsistentProjection::addTask); the tasks after it are not added.
template <class Ctrl, class VecV, typename S, int NV>
bool projectTaskStack(const Ctrl& c, const VecV& v, S contact_kd, DynamicallyConsistentProjection<S, NV>& proj) {
  if (!proj.begin(c.data.M)) return false;
  const auto& R = c.rows;
  {  // contact: the no-slip rows of the groups in contact (the others are zero-wrench rows in f)
    constexpr int kR = Ctrl::Rows::kNg * 6;
    RowUse<kR> u;
    contactMotionRows(c, u);
    Eigen::Matrix<S, kR, 1> b;
    contactTargets(c, v, contact_kd, b);
    if (!proj.template addTask<kR>(R.no_slip.A_v, b, R.no_slip.rows, u)) return false;
  }
  auto add = [&](const auto& t) {
    constexpr int kR = std::decay_t<decltype(t)>::kRowsMax;
    RowUse<kR> u;
    for (int i = 0; i < t.rows; ++i) u.use[i] = t.weight[i] > S(0);
    return proj.template addTask<kR>(t.A_v, t.b, t.rows, u);
  };
  if (R.has_momentum && !add(R.momentum)) return false;
  if (R.has_com && !add(R.com)) return false;
  for (int k = 0; k < Ctrl::Traits::kNFrameTasks; ++k)
    if (R.has_frame[k] && !add(R.frame[k])) return false;
  if (R.has_posture && !add(R.posture)) return false;
  return true;
}

}  // namespace keel::wbc
