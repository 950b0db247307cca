// TimingHistogram: percentiles against the exact nearest-rank quantiles of the sorted samples.
#include "keel/loop/histogram.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace {

using keel::loop::HistogramRange;
using keel::loop::Nanos;
using keel::loop::TimingHistogram;

/// Exact nearest-rank p-quantile (Hyndman & Fan definition 1) of sorted samples.
Nanos exactQuantile(const std::vector<Nanos>& sorted, double p) {
  const std::uint64_t r = TimingHistogram<1>::rank(p, sorted.size());
  return sorted[r - 1];
}

const double kProbabilities[] = {0.0, 0.001, 0.01, 0.1, 0.25, 0.5, 0.75, 0.9, 0.99, 0.999, 1.0};

TEST(NearestRank, MatchesDefinition) {
  // r = max(1, ceil(p n)), checked on hand-computed cases.
  EXPECT_EQ(TimingHistogram<1>::rank(0.0, 10), 1u);
  EXPECT_EQ(TimingHistogram<1>::rank(0.05, 10), 1u);
  EXPECT_EQ(TimingHistogram<1>::rank(0.1, 10), 1u);
  EXPECT_EQ(TimingHistogram<1>::rank(0.11, 10), 2u);
  EXPECT_EQ(TimingHistogram<1>::rank(0.5, 10), 5u);
  EXPECT_EQ(TimingHistogram<1>::rank(0.51, 10), 6u);
  EXPECT_EQ(TimingHistogram<1>::rank(1.0, 10), 10u);
  EXPECT_EQ(TimingHistogram<1>::rank(2.0, 10), 10u);
  EXPECT_EQ(TimingHistogram<1>::rank(-1.0, 10), 1u);
  EXPECT_EQ(TimingHistogram<1>::rank(0.999, 100000), 99900u);
}

TEST(TimingHistogram, HandCase) {
  // Bins of 10 ns from 100: samples 105, 115, 117, 250 (overflow at hi = 100 + 10·10 = 200).
  TimingHistogram<10> h(HistogramRange{100, 10});
  for (Nanos x : {117, 105, 250, 115, 95}) h.record(x);
  EXPECT_EQ(h.count(), 5u);
  EXPECT_EQ(h.underflow(), 1u);
  EXPECT_EQ(h.overflow(), 1u);
  EXPECT_EQ(h.bin(0), 1u);
  EXPECT_EQ(h.bin(1), 2u);
  EXPECT_EQ(h.min(), 95);
  EXPECT_EQ(h.max(), 250);
  EXPECT_DOUBLE_EQ(h.mean(), (117 + 105 + 250 + 115 + 95) / 5.0);
  // Sorted: 95 105 115 117 250. Ranks: p=0.2 -> 1 (underflow -> lo - 1), 0.4 -> 2 (bin
  // [100,110) -> 109), 0.6 -> 3 and 0.8 -> 4 (bin [110,120) -> 119), 1.0 -> 5 (overflow -> max).
  EXPECT_EQ(h.percentile(0.2), 99);
  EXPECT_EQ(h.percentile(0.4), 109);
  EXPECT_EQ(h.percentile(0.6), 119);
  EXPECT_EQ(h.percentile(0.8), 119);
  EXPECT_EQ(h.percentile(1.0), 250);
  h.reset();
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.percentile(0.5), 0);
}

TEST(TimingHistogram, ClampsToMinMax) {
  // All samples inside one bin [0, 1000): its largest value 999 is clamped to the exact max.
  TimingHistogram<4> h(HistogramRange{0, 1000});
  for (Nanos x : {300, 310, 320}) h.record(x);
  EXPECT_EQ(h.percentile(0.5), 320);
  EXPECT_EQ(h.percentile(0.0), 320);  // 999 clamped to max 320 (an upper bound)
}

struct Case {
  const char* name;
  HistogramRange range;
};

// Random latency-like samples (log-normal around 60 µs plus rare 1–3 ms spikes), all inside
// the range; every percentile must satisfy x_(r) <= q <= x_(r) + bin width - 1.
template <int N>
void checkAgainstSorted(const HistogramRange& range, std::uint32_t seed, int n) {
  std::mt19937_64 rng(seed);
  std::lognormal_distribution<double> body(std::log(60000.0), 0.5);
  std::uniform_real_distribution<double> spike(1.0e6, 3.0e6);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  TimingHistogram<N> h(range);
  std::vector<Nanos> xs;
  long double sum = 0;
  for (int i = 0; i < n; ++i) {
    double x = u(rng) < 0.01 ? spike(rng) : body(rng);
    Nanos v = static_cast<Nanos>(x);
    v = std::max<Nanos>(v, range.lo);
    v = std::min<Nanos>(v, range.lo + N * range.bin_width - 1);
    xs.push_back(v);
    sum += v;
    h.record(v);
  }
  std::sort(xs.begin(), xs.end());
  ASSERT_EQ(h.underflow(), 0u);
  ASSERT_EQ(h.overflow(), 0u);
  EXPECT_EQ(h.min(), xs.front());
  EXPECT_EQ(h.max(), xs.back());
  EXPECT_NEAR(h.mean(), static_cast<double>(sum / n), 1e-6 * static_cast<double>(sum / n));
  for (double p : kProbabilities) {
    const Nanos exact = exactQuantile(xs, p);
    const Nanos q = h.percentile(p);
    EXPECT_LE(exact, q) << "p = " << p;
    EXPECT_LE(q, exact + range.bin_width - 1) << "p = " << p;
  }
}

TEST(TimingHistogram, PercentilesWithinOneBinOfSortedSamples) {
  checkAgainstSorted<4096>(HistogramRange{0, 1000}, 1, 200000);     // 1 µs bins, 0–4.1 ms
  checkAgainstSorted<1024>(HistogramRange{20000, 3000}, 2, 50000);  // offset range, 3 µs bins
  checkAgainstSorted<64>(HistogramRange{0, 50000}, 3, 10000);       // coarse bins
  checkAgainstSorted<8192>(HistogramRange{0, 1}, 4, 1000);          // exact (1 ns bins)
  checkAgainstSorted<256>(HistogramRange{40000, 500}, 5, 20000);     // many samples clamped
                                                                     // onto both range edges
}

TEST(TimingHistogram, OutOfRangeRanksAreUpperBounds) {
  TimingHistogram<10> h(HistogramRange{1000, 100});  // [1000, 2000)
  std::vector<Nanos> xs = {10, 20, 1500, 1510, 5000, 7000};
  for (Nanos x : xs) h.record(x);
  EXPECT_EQ(h.underflow(), 2u);
  EXPECT_EQ(h.overflow(), 2u);
  // rank 1, 2 -> underflow -> lo - 1 = 999 (>= 10, 20)
  EXPECT_EQ(h.percentile(0.15), 999);   // rank ceil(0.9) = 1
  EXPECT_EQ(h.percentile(0.3), 999);    // rank ceil(1.8) = 2
  EXPECT_EQ(h.percentile(0.5), 1599);   // 1500 in [1500, 1600)
  EXPECT_EQ(h.percentile(0.8), 7000);   // rank 5 in overflow -> max
  EXPECT_EQ(h.percentile(1.0), 7000);
}

TEST(TimingHistogram, NonPositiveWidthBecomesOneNanosecond) {
  TimingHistogram<4> h(HistogramRange{0, 0});
  EXPECT_EQ(h.binWidth(), 1);
  h.record(2);
  EXPECT_EQ(h.bin(2), 1u);
}

}  // namespace
