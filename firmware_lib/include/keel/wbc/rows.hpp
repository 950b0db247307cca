// The rows every task and constraint of the controller writes once per tick (common.hpp), kept
// together so that any formulation (formulations/*_policy.hpp) can consume them: the weighted QP
// sums them into one cost, the hierarchical QP sorts them into priority levels, WBIC/WBLC project
// the task rows through null spaces and relax the constraint rows, the momentum-based QP maps the
// force columns to basis intensities. The task objects are never copied; only their rows exist.
//
// Sizes: NV generalised velocities, NC point contacts, NG contact groups, NFT frame tasks.
#pragma once

#include "keel/wbc/constraints/contact_no_slip.hpp"
#include "keel/wbc/constraints/cop.hpp"
#include "keel/wbc/constraints/floating_base_dynamics.hpp"
#include "keel/wbc/constraints/friction_pyramid.hpp"
#include "keel/wbc/constraints/joint_limits.hpp"
#include "keel/wbc/constraints/torque_limits.hpp"
#include "keel/wbc/tasks/centroidal_momentum.hpp"
#include "keel/wbc/tasks/com.hpp"
#include "keel/wbc/tasks/frame.hpp"
#include "keel/wbc/tasks/posture.hpp"

namespace keel::wbc {

template <typename S, int NV, int NC, int NG, int NFT>
struct WbcRows {
  static constexpr int kNf = 3 * NC;
  static constexpr int kNg = NG;
  // task rows (valid when the matching flag is set; written in this order)
  bool has_momentum = false, has_com = false, has_posture = false;
  bool has_frame[NFT] = {};
  typename CentroidalMomentumTask<S, NV, kNf>::Rows momentum;
  typename ComTask<S, NV, kNf>::Rows com;
  typename FrameTask<S, NV, kNf>::Rows frame[NFT];
  typename PostureTask<S, NV, kNf>::Rows posture;
  // constraint rows (always written)
  typename FloatingBaseDynamicsConstraint<S, NV, NC>::Rows dynamics;
  typename ContactNoSlipConstraint<S, NV, NC, NG>::Rows no_slip;
  typename FrictionPyramidConstraint<S, NV, NC>::Rows friction;
  typename TorqueLimitConstraint<S, NV, NC>::Rows torque;
  typename CopConstraint<S, NV, NC>::Rows cop;
  typename JointLimitConstraint<S, NV, NC>::Rows joint_limits;  ///< rows = 0 when disabled
};

}  // namespace keel::wbc
