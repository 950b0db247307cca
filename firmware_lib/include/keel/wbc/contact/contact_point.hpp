// One point contact: friction, normal-force bounds, and the force ramps used for switching.
//
// Phases and the normal-force bounds f_lo ≤ f_n ≤ f_hi that the friction constraint imposes:
//
//   kActive    f_hi = f_max (may be +∞)                 f_lo = min(f_min, f_hi)
//   kRampDown  f_hi = F0·s, s: 1 → 0 over ramp_time     f_lo = min(f_min, f_hi)
//   kInactive  f_hi = +∞, f_lo = 0; the contact's force is zeroed by the zero-wrench rows of its
//              group (constraints/contact_no_slip.hpp), never by 0 ≤ f ≤ 0: the latter would be
//              linearly dependent on the zero-wrench rows (shared/qp/FORMAT.md §6.4).
//   kRampUp    f_hi = F0·s, s: 0 → 1 over ramp_time     f_lo = min(f_min, f_hi)
//
// F0 = min(f_ramp, f_max) is the finite cap the ramps start from or end at. Choose f_ramp above
// the force the contact carries when lift-off is requested (e.g. m g per point), or the bound
// jumps. The first tick of a ramp-down has f_hi = F0, its last tick f_hi = 0 with the contact
// still constrained (no-slip); the tick after, the contact is inactive. A touch-down starts at
// f_hi = 0 (no-slip already on) and reaches F0 after ramp_time. This is the schedule of the
// shared `switch` fixtures (FORMAT.md §6.4). A lift-off during a ramp-up (or the reverse) keeps
// the current bound and continues with the same slope, so the bound never jumps.
//
// Estimated detachment (contact_estimator.hpp): a scheduled point that the measurements show has
// left the ground (a foot rolling on its edge, a heel rising) is `detached`: it counts as not in
// contact (no force, no rows, not in the support polygon; bounds as kInactive) while its phase and
// ramp go on unchanged. When it re-attaches during kActive, its cap ramps up from zero again
// (phase kRampUp), like a touch-down, so the commanded force does not jump.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "keel/wbc/common.hpp"

namespace keel::wbc {

enum class ContactPhase : std::uint8_t { kInactive = 0, kRampUp, kActive, kRampDown };

/// Physical and scheduling parameters of a point contact.
template <typename S>
struct ContactParams {
  S mu = S(0.7);           ///< Coulomb friction coefficient μ [-], ≥ 0
  S f_min = S(0);          ///< minimum normal force while in contact [N], ≥ 0
  S f_max = kInf<S>;       ///< normal-force cap when fully loaded [N], +∞ allowed
  S f_ramp = S(330);       ///< finite cap the ramps start from / end at, F0 = min(f_ramp, f_max) [N]
  S ramp_time = S(0.05);   ///< ramp duration [s], > 0
  /// Contact frame C in W: column 2 is the surface normal (into the robot), columns 0, 1 the
  /// tangents. Identity for flat ground.
  Eigen::Matrix<S, 3, 3> R_WC = Eigen::Matrix<S, 3, 3>::Identity();
};

/// State machine of one point contact (see the file comment for the schedule).
template <typename S>
class ContactPoint {
 public:
  ContactParams<S> params;

  ContactPhase phase() const { return phase_; }
  /// In contact: scheduled and not detached; no-slip rows on, normal force bounded by
  /// [normalLower, normalUpper].
  bool inContact() const { return phase_ != ContactPhase::kInactive && !detached_; }
  /// In contact by the schedule alone (phase ≠ kInactive), whatever the estimate says.
  bool scheduled() const { return phase_ != ContactPhase::kInactive; }
  /// Estimated off the ground although scheduled (see the file comment).
  bool detached() const { return detached_; }
  /// Set by the contact estimator. Re-attaching during kActive restarts the ramp-up from zero
  /// (ramp = true) or restores the full cap at once (ramp = false: the landing force is the
  /// plant's impact, not a scheduled load transfer).
  void setDetached(bool d, bool ramp = true) {
    if (d == detached_) return;
    detached_ = d;
    if (!d && ramp && phase_ == ContactPhase::kActive) {
      s_ = S(0);
      phase_ = ContactPhase::kRampUp;
    }
  }
  /// Ramp progress s ∈ [0, 1] (1 = fully loaded).
  S rampProgress() const { return s_; }

  /// The same contact (parameters, phase, ramp progress, detached flag) from another precision,
  /// e.g. a float controller following a double one's schedule (host_tests/sim precision=float).
  template <typename T>
  void assignFrom(const ContactPoint<T>& o) {
    params.mu = S(o.params.mu);
    params.f_min = S(o.params.f_min);
    params.f_max = S(o.params.f_max);
    params.f_ramp = S(o.params.f_ramp);
    params.ramp_time = S(o.params.ramp_time);
    params.R_WC = o.params.R_WC.template cast<S>();
    phase_ = o.phase_;
    s_ = S(o.s_);
    down_force_ = S(o.down_force_);
    detached_ = o.detached_;
  }
  template <typename>
  friend class ContactPoint;

  /// Immediate switch, no ramp (initialisation, or a contact known at start-up).
  void setInContact(bool in_contact) {
    down_force_ = S(-1);
    detached_ = false;
    phase_ = in_contact ? ContactPhase::kActive : ContactPhase::kInactive;
    s_ = in_contact ? S(1) : S(0);
  }
  /// Request a lift-off: ramp the normal-force cap to zero over ramp_time, then deactivate.
  /// f_start ≥ 0 [N] (optional): start the ramp from this force (e.g. the contact's current
  /// normal force) instead of F0, so the cap binds from the first tick and the force decreases
  /// linearly; the ramp-down then follows f_hi = f_start·s.
  void liftOff(S f_start = S(-1)) {
    if (phase_ == ContactPhase::kActive || phase_ == ContactPhase::kRampUp) {
      if (f_start >= S(0) && phase_ == ContactPhase::kActive) {
        down_force_ = f_start;
        s_ = S(1);
      }
      phase_ = ContactPhase::kRampDown;
    }
  }
  /// Report a touch-down: contact constrained at once, cap ramping up from zero.
  void touchDown() {
    if (phase_ == ContactPhase::kInactive) {
      s_ = S(0);
      phase_ = ContactPhase::kRampUp;
    } else if (phase_ == ContactPhase::kRampDown) {
      const S f0 = rampForce();
      s_ = f0 > S(0) ? normalUpper() / f0 : S(1);  // continue from the current cap
      if (s_ > S(1)) s_ = S(1);
      down_force_ = S(-1);
      phase_ = ContactPhase::kRampUp;
    }
  }
  /// Advance the ramps by one control period dt [s] (call once per tick, after the solve).
  void advance(S dt) {
    const S ds = params.ramp_time > S(0) ? dt / params.ramp_time : S(2);
    switch (phase_) {
      case ContactPhase::kRampDown:
        if (s_ <= S(0)) {  // the tick with f_hi = 0 has been used: release
          phase_ = ContactPhase::kInactive;
          s_ = S(0);
          down_force_ = S(-1);
        } else {
          s_ -= ds;
          if (s_ < S(1e-9)) s_ = S(0);  // absorb round-off of repeated subtraction
        }
        break;
      case ContactPhase::kRampUp:
        s_ += ds;
        if (s_ > S(1) - S(1e-9)) {
          s_ = S(1);
          phase_ = ContactPhase::kActive;
        }
        break;
      default:
        break;
    }
  }
  /// F0 = min(f_ramp, f_max) [N].
  S rampForce() const { return params.f_ramp < params.f_max ? params.f_ramp : params.f_max; }
  /// Upper bound on the normal force [N] (+∞ when inactive or detached, see the file comment).
  S normalUpper() const {
    if (detached_) return kInf<S>;
    switch (phase_) {
      case ContactPhase::kActive: return params.f_max;
      case ContactPhase::kRampUp: return rampForce() * s_;
      case ContactPhase::kRampDown: return (down_force_ >= S(0) ? down_force_ : rampForce()) * s_;
      default: return kInf<S>;
    }
  }
  /// Lower bound on the normal force [N]; never above normalUpper().
  S normalLower() const {
    if (!inContact()) return S(0);
    const S hi = normalUpper();
    return params.f_min < hi ? params.f_min : hi;
  }

 private:
  ContactPhase phase_ = ContactPhase::kInactive;
  S s_ = S(0);
  S down_force_ = S(-1);  ///< f_start of the current ramp-down, < 0: F0
  bool detached_ = false;  ///< estimated off the ground (contact_estimator.hpp)
};

}  // namespace keel::wbc
