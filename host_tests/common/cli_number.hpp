// Strict numbers on the command lines of Keel's host tools (keel-qp-bench, keel-parity-report,
// the timing and benchmark programs). The whole argument must be the number and lie in the
// stated range: "abc", "10x", "" or an out-of-range value is refused with a message naming the
// tool and the option, never read as 0 or as a prefix the way std::atoi / std::atof would.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace keel::test {

/// A whole decimal number in [lo, hi]. On failure prints
/// "<tool>: <what> needs a whole number in [lo, hi] (got "<s>")" to stderr and returns false.
inline bool wholeArg(const char* tool, const char* what, const char* s, long lo, long hi, long& out) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(s, &end, 10);
  if (end == s || *end != '\0' || errno != 0 || v < lo || v > hi) {
    std::fprintf(stderr, "%s: %s needs a whole number in [%ld, %ld] (got \"%s\")\n", tool, what, lo, hi, s);
    return false;
  }
  out = v;
  return true;
}

/// int overload of wholeArg (the range must fit an int).
inline bool wholeArg(const char* tool, const char* what, const char* s, long lo, long hi, int& out) {
  long v = 0;
  if (!wholeArg(tool, what, s, lo, hi, v)) return false;
  out = static_cast<int>(v);
  return true;
}

/// A finite decimal number in [lo, hi]. On failure prints
/// "<tool>: <what> needs a number in [lo, hi] (got "<s>")" to stderr and returns false.
inline bool realArg(const char* tool, const char* what, const char* s, double lo, double hi, double& out) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0' || errno != 0 || !std::isfinite(v) || v < lo || v > hi) {
    std::fprintf(stderr, "%s: %s needs a number in [%g, %g] (got \"%s\")\n", tool, what, lo, hi, s);
    return false;
  }
  out = v;
  return true;
}

}  // namespace keel::test
