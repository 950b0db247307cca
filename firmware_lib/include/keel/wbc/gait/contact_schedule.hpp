// Periodic biped contact schedule with fixed step timing.
//
// Steps k = 0, 1, 2, … start at t_k = t_start + k·T, T = T_swing + T_double (the step period,
// touch-down to touch-down). Step k swings foot (first_swing + k) mod 2 during
// [t_k, t_k + T_swing) while the other foot is in stance; [t_k + T_swing, t_{k+1}) is double support
// (the load transfer: the landed foot's force ramps up, then the next swing foot's ramps down).
// Before t_start both feet stand. No step starts at or after t_stop: the last step completes and
// both feet stay down. This is the fixed-timing walking cycle of Raibert's hoppers and bipeds
// (M. H. Raibert, "Legged Robots That Balance", MIT Press 1986, ch. 2 and 5: stance/flight timing
// fixed, balance by foot placement) with a double-support interval added for a walking biped.
//
// Everything is closed form in t (no state, no loops): the schedule can be queried for any time.
#pragma once

#include <cmath>

#include "keel/wbc/common.hpp"

namespace keel::wbc::gait {

/// Phase of one foot at a time t.
template <typename S>
struct FootPhase {
  bool swing = false;        ///< true during the foot's swing [t_k, t_k + T_swing)
  S phase = S(0);            ///< swing progress (t − t_k)/T_swing ∈ [0, 1) while swinging, else 0
  S t_in_swing = S(0);       ///< t − t_k while swinging [s], else 0
  S t_to_touchdown = S(0);   ///< time left until this foot's touch-down [s] (0 in stance)
  S t_to_liftoff = S(0);     ///< time until this foot's next swing starts [s] (+∞ if none; 0 in swing)
  int step = -1;             ///< index k of the current step (−1 before t_start)
};

template <typename S>
struct PeriodicContactSchedule {
  S t_start = S(0.3);        ///< start of the first swing [s]
  S t_stop = kInf<S>;        ///< no step starts at or after this time [s]
  S T_swing = S(0.32);       ///< single-support (swing) duration [s], > 0
  S T_double = S(0.04);      ///< double-support duration between swings [s], ≥ 0
  int first_swing = 1;       ///< foot that swings in step 0 (0 left, 1 right)

  /// Step period T = T_swing + T_double [s].
  S period() const { return T_swing + T_double; }

  /// Number of steps taken in total (steps with t_k < t_stop), capped at kMaxSteps.
  static constexpr int kMaxSteps = 1 << 30;
  int numSteps() const {
    if (!(t_stop > t_start)) return 0;
    const S n = std::ceil((t_stop - t_start) / period());
    return n >= S(kMaxSteps) || !std::isfinite(n) ? kMaxSteps : int(n);
  }

  /// Index of the step whose interval [t_k, t_{k+1}) contains t; −1 before t_start; the last step's
  /// index (numSteps() − 1) after the stop.
  int stepIndex(S t) const {
    if (!(t >= t_start)) return -1;
    const S k = std::floor((t - t_start) / period());
    const int n = numSteps();
    if (!(k < S(n))) return n - 1;
    return int(k);
  }

  /// Foot that swings in step k (0 left, 1 right).
  int swingFoot(int k) const { return (first_swing + (k % 2)) % 2; }

  /// Start time of step k [s].
  S stepStart(int k) const { return t_start + S(k) * period(); }

  /// The phase of foot i ∈ {0, 1} at time t [s].
  FootPhase<S> foot(int i, S t) const {
    FootPhase<S> f;
    const int n = numSteps();
    const int k = stepIndex(t);
    f.step = k;
    // the first step index > k (or ≥ 0) in which foot i swings
    int next = k < 0 ? (swingFoot(0) == i ? 0 : 1) : k + 1;
    if (k >= 0) {
      const S tau = t - stepStart(k);
      if (swingFoot(k) == i && tau < T_swing) {
        f.swing = true;
        f.t_in_swing = tau;
        f.phase = tau / T_swing;
        f.t_to_touchdown = T_swing - tau;
        f.t_to_liftoff = S(0);
        return f;
      }
      if (swingFoot(next) != i) ++next;
    }
    f.t_to_liftoff = next < n ? stepStart(next) - t : kInf<S>;
    return f;
  }
};

}  // namespace keel::wbc::gait
