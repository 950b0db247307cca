// A fixed-capacity set of point contacts grouped into rigid bodies (feet).
//
// G1: 8 points in 2 groups (4 sole points per foot, no-slip imposed on the 6-D sole frame);
// TRON1: 2 points in 2 groups (no-slip on the 3-D point). Storage never changes; only the phases.
// A group is in contact when any of its points is; a point of an in-contact group that is itself
// inactive (e.g. heel off during toe-off) gets f = 0 from its bounds [0, 0] — see groupUpper().
#pragma once

#include "keel/wbc/contact/contact_point.hpp"

namespace keel::wbc {

/// NC point contacts, NG groups. contact_frame / group_frame index the robot's op frames.
template <typename S, int NC, int NG>
class ContactSet {
 public:
  static constexpr int kNumContacts = NC;
  static constexpr int kNumGroups = NG;
  static_assert(NC > 0 && NG > 0 && NG <= NC, "contact set sizes");

  ContactPoint<S> contact[NC];
  int group_of[NC] = {};      ///< group of each contact, 0 ≤ group_of[c] < NG
  int contact_frame[NC] = {}; ///< op-frame id of each contact point
  int group_frame[NG] = {};   ///< op-frame id of each group's no-slip frame (sole / foot)
  int group_dim[NG] = {};     ///< 6: rigid 6-D no-slip (sole), 3: point no-slip

  bool groupInContact(int g) const {
    for (int c = 0; c < NC; ++c)
      if (group_of[c] == g && contact[c].inContact()) return true;
    return false;
  }
  int numInContact() const {
    int n = 0;
    for (int c = 0; c < NC; ++c) n += contact[c].inContact() ? 1 : 0;
    return n;
  }
  void setGroupInContact(int g, bool in_contact) {
    for (int c = 0; c < NC; ++c)
      if (group_of[c] == g) contact[c].setInContact(in_contact);
  }
  void liftOffGroup(int g) {
    for (int c = 0; c < NC; ++c)
      if (group_of[c] == g) contact[c].liftOff();
  }
  void touchDownGroup(int g) {
    for (int c = 0; c < NC; ++c)
      if (group_of[c] == g) contact[c].touchDown();
  }
  void setParams(const ContactParams<S>& p) {
    for (int c = 0; c < NC; ++c) contact[c].params = p;
  }
  /// Advance every ramp by one period dt [s].
  void advance(S dt) {
    for (int c = 0; c < NC; ++c) contact[c].advance(dt);
  }
  /// Normal-force bounds of contact c [N], accounting for its group: a point whose group is in
  /// contact but which is not itself in contact gets [0, 0].
  S normalUpper(int c) const {
    if (!contact[c].inContact() && groupInContact(group_of[c])) return S(0);
    return contact[c].normalUpper();
  }
  S normalLower(int c) const { return contact[c].normalLower(); }
  /// True when every force of contact c that the rows allow is zero: c is not in contact (held
  /// by its [0, 0] bounds, or by its group's zero-wrench rows, constraints/contact_no_slip.hpp),
  /// or its normal cap is 0 (a force ramp at its start or end). Such a point's force columns are
  /// left out of the rows that couple the forces to the motion (constraints/held_forces.hpp).
  bool forceHeldAtZero(int c) const { return !contact[c].inContact() || !(normalUpper(c) > S(0)); }
};

}  // namespace keel::wbc
