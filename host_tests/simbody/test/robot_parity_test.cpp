// Generated dynamics vs the independent Simbody model, for one robot (compiled once per robot by
// keel_add_robot_parity_test() with KEEL_ROBOT_HEADER / KEEL_ROBOT_NS / KEEL_ROBOT_URDF).
// 1000 random states: random unit quaternion, joints uniform within limits, v and a uniform.
// Every quantity must agree to ≤ 1e-10 in the norm max|x − ref| / max(1, max|ref|).
#include <gtest/gtest.h>

#include <cstdio>

#include "keel_simbody/parity_sweep.hpp"

namespace keel::simbody {
namespace {

TEST(Parity, GeneratedMatchesSimbodyOn1000RandomStates) {
  const ParityResult res = runParitySweep(KEEL_ROBOT_URDF, 1000, 20261214);
  std::printf("%s parity over %d states (max|err| / max(1, max|ref|)):\n", KEEL_ROBOT_NAME, res.n_states);
  for (const ParityRow& row : res.rows) {
    std::printf("  %-36s %9.2e   (max|ref| %8.2e)\n", row.name.c_str(), row.max_err, row.max_ref);
    EXPECT_LE(row.max_err, 1e-10) << row.name;
  }
}

}  // namespace
}  // namespace keel::simbody
