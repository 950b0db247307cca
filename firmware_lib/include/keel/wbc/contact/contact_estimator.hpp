// Contact-state estimate of scheduled point contacts from the measured kinematics: a point whose
// height above the (known, flat) ground exceeds h_detach has left the ground — a foot rolling on
// its edge, a heel rising under load transfer — and is marked detached (contact_point.hpp); it
// re-attaches when its height falls below h_attach (hysteresis h_attach < h_detach, so a point at
// the threshold does not chatter). A detached point carries no force and its no-slip rows are
// replaced by the rows of the points still down (constraints/contact_no_slip.hpp); storage and
// the schedule are unchanged, only the active rows.
//
// Why kinematics: without foot force sensing, the height of the sole points under the measured
// joint angles is the observation that tells a rolled foot from a flat one. A point is compared
// with the ground plane (z = ground_height in W, normal +z), not with its neighbours, so a foot
// resting flat but sunk (compliant contact) stays attached. Kinematic contact detection of this
// kind: Bledt et al., "Contact model fusion for event-based locomotion in unstructured terrains",
// ICRA 2018 (height and velocity terms of the contact probability); here the deterministic,
// threshold version.
#pragma once

#include <Eigen/Core>

#include "keel/wbc/contact/contact_set.hpp"

namespace keel::wbc {

template <typename S, int NC, int NG>
struct ContactEstimator {
  bool enabled = false;
  S ground_height = S(0);   ///< z of the ground plane in W [m]
  S h_detach = S(2e-3);     ///< height above the ground at which a point detaches [m]
  S h_attach = S(0.5e-3);   ///< height below which a detached point re-attaches [m], < h_detach
  S height[NC] = {};        ///< last measured heights above the ground [m] (logs, tests)

  /// p_WC[c]: measured positions of the NC contact points in W [m]. Marks scheduled points
  /// detached / attached; points not scheduled are left alone (their detached flag is cleared).
  void update(const Eigen::Matrix<S, 3, 1>* p_WC, ContactSet<S, NC, NG>& contacts) {
    for (int c = 0; c < NC; ++c) {
      ContactPoint<S>& pt = contacts.contact[c];
      height[c] = p_WC[c].z() - ground_height;
      if (!enabled || !pt.scheduled()) {
        pt.setDetached(false);
        continue;
      }
      if (!pt.detached() && height[c] > h_detach)
        pt.setDetached(true);
      else if (pt.detached() && height[c] < h_attach)
        pt.setDetached(false);
    }
  }
};

}  // namespace keel::wbc
