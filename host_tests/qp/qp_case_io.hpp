// Reader of one QP regression case in the text format written by the QP fuzzer's dump
// (host_tests/fuzz/fuzz_qp.cpp, KEEL_FUZZ_QP_DUMP) — see host_tests/qp/regressions/README.md.
// Values are C99 hex floats (or inf/-inf), so a case is bit-exact.
#pragma once

#include <string>
#include <vector>

#include "fixture_io.hpp"

namespace keel::qp::test {

struct QpCase {
  DenseQp qp;                  ///< the problem checked (H full n×n row-major, both triangles)
  std::vector<double> g_warm;  ///< non-empty: solve qp with g = g_warm first (cold), then qp warm
  std::vector<double> z_target;  ///< optional: the fuzz decoder's target point (not always feasible)
  int max_iter = 500;
};

/// Reads a case file; false with a message in err on a malformed file.
bool readCase(const std::string& path, QpCase& out, std::string* err);

}  // namespace keel::qp::test
