// The controller's task stack projected in priority order (WBIC and WBLC, Kim et al. 2019/2020):
//   1. the contact constraint (no-slip rows of the groups in contact: J_c q̈ = −J̇_c q̇ − K_d J_c q̇),
//   2. the centroidal momentum task, 3. the CoM task, 4. the frame tasks in index order (base /
//   torso orientation first, then feet and hands as configured), 5. the posture task.
// Rows of zero weight are left out; the weights otherwise do not matter (strict priorities).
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

/// Runs the projection on c's rows. False if M is not positive definite.
template <class Ctrl, typename S, int NV>
bool projectTaskStack(const Ctrl& c, DynamicallyConsistentProjection<S, NV>& proj) {
  if (!proj.begin(c.data.M)) return false;
  const auto& R = c.rows;
  {  // contact: the no-slip rows of the groups in contact (the others are zero-wrench rows in f)
    constexpr int kR = Ctrl::Rows::kNg * 6;
    RowUse<kR> u;
    contactMotionRows(c, u);
    proj.template addTask<kR>(R.no_slip.A_v, R.no_slip.lower, R.no_slip.rows, u);
  }
  auto add = [&](const auto& t) {
    constexpr int kR = std::decay_t<decltype(t)>::kRowsMax;
    RowUse<kR> u;
    for (int i = 0; i < t.rows; ++i) u.use[i] = t.weight[i] > S(0);
    proj.template addTask<kR>(t.A_v, t.b, t.rows, u);
  };
  if (R.has_momentum) add(R.momentum);
  if (R.has_com) add(R.com);
  for (int k = 0; k < Ctrl::Traits::kNFrameTasks; ++k)
    if (R.has_frame[k]) add(R.frame[k]);
  if (R.has_posture) add(R.posture);
  return true;
}

}  // namespace keel::wbc
