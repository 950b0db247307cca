// Tiny allocation-free text formatting for firmware images (newlib's printf allocates).
//
// Every routine writes into a caller buffer and uses only integer and IEEE-754 basic operations,
// so the same value prints the same characters on x86-64, aarch64 and Cortex-M7.
#pragma once

#include <cstdint>

namespace keel::firmware {

/// Buffer sizes that always suffice.
inline constexpr int kU64Chars = 21;   ///< 20 digits + NUL
inline constexpr int kI64Chars = 22;   ///< sign + 20 digits + NUL
inline constexpr int kHex64Chars = 17; ///< 16 hex digits + NUL
inline constexpr int kF64Chars = 32;   ///< "-d.dddddddddddddddde-308" + NUL

/// Unsigned decimal. @return number of characters written (without the NUL).
int formatU64(char* out, std::uint64_t v);
/// Signed decimal.
int formatI64(char* out, std::int64_t v);
/// 16 lower-case hex digits, zero padded.
int formatHex64(char* out, std::uint64_t v);
/// IEEE-754 bit pattern of a double (exact; what the cross-target comparison uses).
std::uint64_t doubleBits(double x);
/// Scientific notation with 16 digits after the point ("-1.2345678901234567e+02", "inf", "nan").
/// For reading only: scaling by powers of ten rounds, so the last one or two digits can differ
/// from a correctly rounded printf("%.16e"); it is deterministic across targets.
int formatF64(char* out, double x);

}  // namespace keel::firmware
