// keel_g1_torque_hash: prints the hash of 10 s of commanded G1 torques (torque_hash.hpp), so
// that a host and a cross (aarch64, under qemu-aarch64) build can be compared line by line.
// Output: "hash 0x<16 hex>", the tick counts per kind, and the first/last torques as bit patterns.
// Exit status 0 when every tick was kOk and all three tick kinds occurred, 1 otherwise.
//   keel_g1_torque_hash [ticks]
#include <cinttypes>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "torque_hash.hpp"

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : keel::timing::SyntheticG1::kSyntheticTicks;
  const keel::timing::TorqueHashResult r = keel::timing::torqueHash(n);
  std::printf("hash 0x%016" PRIx64 "\n", r.hash);
  std::printf("ticks %ld double_support %ld single_support %ld contact_switch %ld not_ok %ld qp_iterations %ld\n",
              r.ticks, r.by_kind[0], r.by_kind[1], r.by_kind[2], r.not_ok, r.qp_iterations);
  for (int j = 0; j < keel::timing::kNj; j += 7) {
    std::uint64_t a, b;
    std::memcpy(&a, &r.tau_first[j], 8);
    std::memcpy(&b, &r.tau_last[j], 8);
    std::printf("tau_first[%d] 0x%016" PRIx64 " (%.17g)  tau_last[%d] 0x%016" PRIx64 " (%.17g)\n", j, a,
                r.tau_first[j], j, b, r.tau_last[j]);
  }
  const bool ok = r.not_ok == 0 && r.by_kind[0] > 0 && r.by_kind[1] > 0 && r.by_kind[2] > 0;
  return ok ? 0 : 1;
}
