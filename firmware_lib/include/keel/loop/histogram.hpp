// Keel loop: fixed-size timing histogram (no heap), for per-phase latency statistics.
//
// NBins linear bins of width w [ns] starting at lo [ns]: bin i holds samples x with
//   lo + i·w ≤ x < lo + (i+1)·w,   i = 0 … NBins−1,
// plus an underflow count (x < lo) and an overflow count (x ≥ hi = lo + NBins·w).
// min, max, count and the sum (hence the mean) are exact; percentiles are read from the bins.
//
// Percentile definition (nearest rank, Hyndman & Fan 1996 definition 1): with n samples sorted
// ascending x_(1) ≤ … ≤ x_(n), the p-quantile is x_(r) with r = max(1, ⌈p·n⌉).
// Samples are integers (ns), so bin [a, a + w) holds a … a + w − 1. percentile(p) returns the
// largest value the bin holding x_(r) can contain, a + w − 1, clamped to [min, max]:
//   x_(r) ≤ percentile(p) ≤ x_(r) + w − 1   whenever lo ≤ x_(r) < hi
// (resolution: one bin width, biased upwards so a latency bound read from the histogram is
// never optimistic; exact for w = 1 ns). If x_(r) is in the underflow, lo − 1 is returned
// (still an upper bound); if it is in the overflow, max is returned (an upper bound, exact for
// r = n). Check underflow()/overflow().
//
// Cost: record() is O(1) (one division); percentile() walks the bins, O(NBins) — call it off
// the hot path. Memory: 4·NBins + 48 bytes.
#pragma once

#include <cstdint>

namespace keel::loop {

/// Nanoseconds on a monotonic clock (signed so differences are safe).
using Nanos = std::int64_t;

/// Bin range of a TimingHistogram.
struct HistogramRange {
  Nanos lo = 0;         ///< lower edge of bin 0 [ns]
  Nanos bin_width = 1;  ///< width of every bin [ns], > 0
};

template <int NBins>
class TimingHistogram {
  static_assert(NBins > 0, "at least one bin");

 public:
  TimingHistogram() { reset(); }
  explicit TimingHistogram(const HistogramRange& range) { setRange(range); }

  /// Sets the bin range [ns] (a non-positive width is replaced by 1 ns) and clears the counts.
  void setRange(const HistogramRange& range) {
    range_ = range;
    if (range_.bin_width <= 0) range_.bin_width = 1;
    reset();
  }

  /// Clears all samples, keeps the range.
  void reset() {
    for (int i = 0; i < NBins; ++i) bins_[i] = 0;
    count_ = 0;
    underflow_ = 0;
    overflow_ = 0;
    sum_ = 0;
    min_ = 0;
    max_ = 0;
  }

  /// Adds one sample x [ns]. O(1).
  void record(Nanos x) {
    if (count_ == 0) {
      min_ = x;
      max_ = x;
    } else {
      if (x < min_) min_ = x;
      if (x > max_) max_ = x;
    }
    ++count_;
    sum_ += x;
    if (x < range_.lo) {
      ++underflow_;
      return;
    }
    const Nanos i = (x - range_.lo) / range_.bin_width;
    if (i >= NBins) {
      ++overflow_;
      return;
    }
    ++bins_[i];
  }

  std::uint64_t count() const { return count_; }      ///< number of samples
  std::uint64_t underflow() const { return underflow_; }  ///< samples below lo
  std::uint64_t overflow() const { return overflow_; }    ///< samples ≥ hi
  Nanos min() const { return min_; }   ///< exact minimum [ns] (0 when empty)
  Nanos max() const { return max_; }   ///< exact maximum [ns] (0 when empty)
  /// Exact arithmetic mean [ns] (0 when empty).
  double mean() const { return count_ ? static_cast<double>(sum_) / static_cast<double>(count_) : 0.0; }
  const HistogramRange& range() const { return range_; }
  Nanos lo() const { return range_.lo; }  ///< lower edge of bin 0 [ns]
  Nanos hi() const { return range_.lo + NBins * range_.bin_width; }  ///< upper edge of the last bin [ns]
  Nanos binWidth() const { return range_.bin_width; }  ///< the percentile resolution [ns]
  static constexpr int numBins() { return NBins; }
  /// Count in bin i, 0 ≤ i < NBins (0 outside).
  std::uint32_t bin(int i) const { return (i >= 0 && i < NBins) ? bins_[i] : 0u; }
  /// Lower edge of bin i [ns].
  Nanos binLo(int i) const { return range_.lo + static_cast<Nanos>(i) * range_.bin_width; }

  /// Nearest-rank p-quantile [ns], p ∈ [0, 1] (clamped), see the file comment for the
  /// resolution. Returns 0 when empty. O(NBins).
  Nanos percentile(double p) const {
    if (count_ == 0) return 0;
    const std::uint64_t r = rank(p, count_);
    std::uint64_t cum = underflow_;
    if (r <= cum) return clamp(range_.lo - 1);
    for (int i = 0; i < NBins; ++i) {
      cum += bins_[i];
      if (r <= cum) return clamp(binLo(i) + range_.bin_width - 1);
    }
    return max_;  // the rank lies in the overflow
  }

  /// The nearest rank r = max(1, ⌈p·n⌉) for p clamped to [0, 1].
  static std::uint64_t rank(double p, std::uint64_t n) {
    if (!(p > 0.0)) return 1;  // also catches NaN
    if (p >= 1.0) return n;
    const double pn = p * static_cast<double>(n);
    std::uint64_t r = static_cast<std::uint64_t>(pn);
    if (static_cast<double>(r) < pn) ++r;  // ceil
    if (r < 1) r = 1;
    if (r > n) r = n;
    return r;
  }

 private:
  Nanos clamp(Nanos x) const { return x < min_ ? min_ : (x > max_ ? max_ : x); }

  HistogramRange range_;
  std::uint32_t bins_[NBins];
  std::uint64_t count_ = 0, underflow_ = 0, overflow_ = 0;
  Nanos sum_ = 0, min_ = 0, max_ = 0;
};

}  // namespace keel::loop
