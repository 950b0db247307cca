// Determinism (issue 5): the hash of 10 s of commanded G1 torques is bitwise identical from run
// to run for the same inputs. Two fresh controllers in one process, and the same sequence run
// again after an unrelated one (a different warm-start history must not leak into a fresh
// controller: no hidden global state).
#include <gtest/gtest.h>

#include "torque_hash.hpp"

namespace {

#ifndef KEEL_TORQUE_HASH_TICKS
#define KEEL_TORQUE_HASH_TICKS 10000  // 10 s, the whole synthetic sequence
#endif
// Cross targets under QEMU run 3 s here (host_tests/timing/CMakeLists.txt): double support only;
// their full 10 s sequence is compared bitwise with the host's by keel_timing_torque_hash_vs_host.
constexpr long kTicks = KEEL_TORQUE_HASH_TICKS;

TEST(TorqueHash, TenSecondsBitwiseIdenticalRunToRun) {
  const keel::timing::TorqueHashResult a = keel::timing::torqueHash(kTicks);
  (void)keel::timing::torqueHash(1234);  // a shorter run in between
  const keel::timing::TorqueHashResult b = keel::timing::torqueHash(kTicks);
  std::printf("[ hash ] 0x%016llx, ticks %ld (double %ld, single %ld, switch %ld), not ok %ld, GI iterations %ld\n",
              static_cast<unsigned long long>(a.hash), a.ticks, a.by_kind[0], a.by_kind[1], a.by_kind[2],
              a.not_ok, a.qp_iterations);
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_EQ(a.qp_iterations, b.qp_iterations);
  for (int j = 0; j < keel::timing::kNj; ++j) EXPECT_EQ(a.tau_last[j], b.tau_last[j]) << j;
  // The workload is what it claims: every kind of tick (in the 10 s sequence), all solved.
  EXPECT_EQ(a.ticks, kTicks);
  EXPECT_GT(a.by_kind[0], 1000);
  if (kTicks == 10000) {
    EXPECT_GT(a.by_kind[1], 1000);
    EXPECT_GT(a.by_kind[2], 50);
  }
  EXPECT_EQ(a.not_ok, 0);
}

TEST(TorqueHash, HashSeesEveryBit) {
  // FNV-1a over bit patterns: +0 and −0, and a one-ulp change, give different hashes.
  const double x[2] = {0.0, 1.0}, y[2] = {-0.0, 1.0}, z[2] = {0.0, 1.0000000000000002};
  using keel::timing::fnv1a;
  using keel::timing::kFnvOffset;
  EXPECT_NE(fnv1a(kFnvOffset, x, 2), fnv1a(kFnvOffset, y, 2));
  EXPECT_NE(fnv1a(kFnvOffset, x, 2), fnv1a(kFnvOffset, z, 2));
  // FNV-1a 64 of the 8 zero bytes of +0.0 (reference value of the FNV specification's
  // algorithm, computed by hand: h = (h ^ 0) * prime, 8 times).
  std::uint64_t h = kFnvOffset;
  for (int k = 0; k < 8; ++k) h *= 0x100000001b3ull;
  EXPECT_EQ(fnv1a(kFnvOffset, x, 1), h);
}

}  // namespace
