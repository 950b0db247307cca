// Allocation-free formatting (see format.hpp).
#include "format.hpp"

#include <cstring>

namespace keel::firmware {

int formatU64(char* out, std::uint64_t v) {
  char tmp[kU64Chars];
  int n = 0;
  do {
    tmp[n++] = static_cast<char>('0' + static_cast<int>(v % 10u));
    v /= 10u;
  } while (v != 0u);
  for (int i = 0; i < n; ++i) out[i] = tmp[n - 1 - i];
  out[n] = '\0';
  return n;
}

int formatI64(char* out, std::int64_t v) {
  if (v < 0) {
    out[0] = '-';
    // Two's complement magnitude, valid for INT64_MIN as well.
    return 1 + formatU64(out + 1, ~static_cast<std::uint64_t>(v) + 1u);
  }
  return formatU64(out, static_cast<std::uint64_t>(v));
}

int formatHex64(char* out, std::uint64_t v) {
  for (int i = 15; i >= 0; --i) {
    out[i] = "0123456789abcdef"[v & 0xFu];
    v >>= 4;
  }
  out[16] = '\0';
  return 16;
}

std::uint64_t doubleBits(double x) {
  static_assert(sizeof(double) == sizeof(std::uint64_t), "IEEE-754 binary64 expected");
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

int formatF64(char* out, double x) {
  const std::uint64_t bits = doubleBits(x);
  int n = 0;
  if (bits >> 63) out[n++] = '-';
  const std::uint64_t exp_field = (bits >> 52) & 0x7FFu;
  if (exp_field == 0x7FFu) {
    const char* s = (bits & 0xFFFFFFFFFFFFFull) ? "nan" : "inf";
    for (int i = 0; i < 3; ++i) out[n++] = s[i];
    out[n] = '\0';
    return n;
  }
  double m = x < 0 ? -x : x;
  if (m == 0.0) {
    const char* z = "0.0000000000000000e+00";
    for (int i = 0; z[i] != '\0'; ++i) out[n++] = z[i];
    out[n] = '\0';
    return n;
  }
  int e10 = 0;
  // Bring m into [1, 10). Trip counts are bounded by the double range (|e10| <= 324).
  while (m >= 1e16) { m /= 1e16; e10 += 16; }
  while (m >= 10.0) { m /= 10.0; e10 += 1; }
  while (m < 1e-16) { m *= 1e16; e10 -= 16; }
  while (m < 1.0) { m *= 10.0; e10 -= 1; }
  // 17 significant digits as an integer in [1e16, 1e17), rounded once.
  std::uint64_t digits = static_cast<std::uint64_t>(m * 1e16 + 0.5);
  if (digits >= 100000000000000000ull) {  // rounding carried into an 18th digit
    digits /= 10u;
    e10 += 1;
  }
  char d[kU64Chars];
  const int nd = formatU64(d, digits);
  out[n++] = d[0];
  out[n++] = '.';
  for (int i = 1; i < nd; ++i) out[n++] = d[i];
  out[n++] = 'e';
  out[n++] = e10 < 0 ? '-' : '+';
  const int ae = e10 < 0 ? -e10 : e10;
  if (ae < 10) out[n++] = '0';
  n += formatU64(out + n, static_cast<std::uint64_t>(ae));
  return n;
}

}  // namespace keel::firmware
