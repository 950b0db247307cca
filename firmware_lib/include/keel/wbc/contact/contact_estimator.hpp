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
#include "keel/wbc/contact/convex_hull.hpp"

namespace keel::wbc {

template <typename S, int NC, int NG>
struct ContactEstimator {
  bool enabled = false;
  S ground_height = S(0);   ///< z of the ground plane in W [m]
  S h_detach = S(2e-3);     ///< height above the ground at which a point detaches [m]
  S h_attach = S(0.5e-3);   ///< height below which a detached point re-attaches [m], < h_detach
  bool landing_guard = false;  ///< a foot in the air re-attaches only when flat (see update)
  bool reattach_ramp = true;   ///< re-attached points ramp their cap up from zero (contact_point.hpp)
  S height[NC] = {};        ///< last measured heights above the ground [m] (logs, tests)

  /// p_WC[c]: measured positions of the NC contact points in W [m]. Marks scheduled points
  /// detached / attached; points not scheduled are left alone (their detached flag is cleared).
  ///
  /// Support guard: new detachments are applied only if the points left in contact still span a
  /// polygon with an interior (convex hull of ≥ 3 vertices), or none are left (airborne). A support
  /// reduced to an edge or a point admits no CoP margin (constraints/cop.hpp writes no rows for
  /// it); the robot is then better modelled on its flat feet, which the feet-flat tasks restore.
  void update(const Eigen::Matrix<S, 3, 1>* p_WC, ContactSet<S, NC, NG>& contacts) {
    bool want[NC];
    bool any_new = false;
    for (int c = 0; c < NC; ++c) {
      ContactPoint<S>& pt = contacts.contact[c];
      height[c] = p_WC[c].z() - ground_height;
      if (!enabled || !pt.scheduled()) {
        pt.setDetached(false);
        want[c] = false;
        continue;
      }
      want[c] = pt.detached() ? !(height[c] < h_attach) : height[c] > h_detach;
      any_new = any_new || (want[c] && !pt.detached());
    }
    if (!enabled) return;
    // Landing guard (optional): a group whose points are all detached (a foot in the air) re-attaches only
    // when at least min(3, its scheduled points) of them are down, i.e. flat on the ground: one
    // corner touching first would get a point no-slip condition at the landing velocity.
    for (int g = 0; g < NG && landing_guard; ++g) {
      int sched = 0, attached = 0, landing = 0;
      for (int c = 0; c < NC; ++c) {
        if (contacts.group_of[c] != g || !contacts.contact[c].scheduled()) continue;
        ++sched;
        attached += contacts.contact[c].detached() ? 0 : 1;
        landing += want[c] ? 0 : 1;
      }
      const int need = sched < 3 ? sched : 3;
      if (sched > 0 && attached == 0 && landing < need)
        for (int c = 0; c < NC; ++c)
          if (contacts.group_of[c] == g && contacts.contact[c].scheduled()) want[c] = true;
    }
    if (any_new) {
      Eigen::Matrix<S, 2, 1> pts[NC];
      for (int c = 0; c < NC; ++c) pts[c].setZero();
      int n = 0;
      for (int c = 0; c < NC; ++c)
        if (contacts.contact[c].scheduled() && !want[c]) pts[n++] = p_WC[c].template head<2>();
      ConvexHull2<S, NC> hull;
      convexHull(pts, n, hull, S(1e-4));
      if (n > 0 && hull.size < 3)  // degenerate support: keep the points that were in contact
        for (int c = 0; c < NC; ++c)
          if (want[c] && !contacts.contact[c].detached()) want[c] = false;
    }
    for (int c = 0; c < NC; ++c)
      if (contacts.contact[c].scheduled()) contacts.contact[c].setDetached(want[c], reattach_ramp);
  }
};

}  // namespace keel::wbc
