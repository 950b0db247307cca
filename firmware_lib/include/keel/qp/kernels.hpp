// Keel QP: the few dense loops the solver is built from.
//
// Written as plain loops over contiguous memory so that GCC -O3 can pipeline them without
// reassociating anything: results are bitwise identical on x86-64, aarch64 and Cortex-M7 under
// -ffp-contract=off (see ../../../../../shared/NOTES.md). The dot product uses four independent
// accumulators in a fixed order (a fixed summation order, not a reassociation), which hides the
// FP-add latency that a single-accumulator reduction would be bound by.
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>
#if defined(__AVX2__)
#include <immintrin.h>
#endif

// Whether the target has vector registers (x86-64: SSE2 or wider; aarch64: NEON). It selects
// the form of a loop, never its arithmetic: both forms below give the same bits.
#if defined(__SSE2__) || defined(__ARM_NEON)
#define KEEL_QP_VECTOR_REGISTERS 1
#else
#define KEEL_QP_VECTOR_REGISTERS 0
#endif

namespace keel::qp::detail {

/// Σ_k a[k]·b[k] for k < n, summed as ((s0 + s1) + (s2 + s3)) with s_j = Σ_{k ≡ j mod 4}.
template <typename S>
inline S dot(const S* a, const S* b, int n) {
  S s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    s0 += a[k] * b[k];
    s1 += a[k + 1] * b[k + 1];
    s2 += a[k + 2] * b[k + 2];
    s3 += a[k + 3] * b[k + 3];
  }
#if KEEL_QP_VECTOR_REGISTERS
  // The (at most three) remaining terms, written out: as a loop GCC 12 vectorised this
  // remainder too, and its set-up cost as much as the main loop on the solver's short dots.
  // (Where there are no vector registers, the loop is the cheaper form; the operations, and so
  // the result, are the same.)
  if (k < n) {
    s0 += a[k] * b[k];
    if (k + 1 < n) {
      s0 += a[k + 1] * b[k + 1];
      if (k + 2 < n) s0 += a[k + 2] * b[k + 2];
    }
  }
#else
  for (; k < n; ++k) s0 += a[k] * b[k];
#endif
  return (s0 + s1) + (s2 + s3);
}

/// Four lanes of S as one value (GCC/Clang vector extension): +, −, × act lane by lane with the
/// IEEE rounding of the scalar operations, so a loop over Lanes4 values gives bitwise the same
/// results as the same loop written on four scalars. Used where GCC's vectoriser rearranges a
/// loop over four scalar accumulators into shuffles, and only where KEEL_QP_VECTOR_REGISTERS
/// (without vector registers GCC spills the lanes to the stack; see dot4).
template <typename S>
struct Lanes4 {
  typedef S type __attribute__((vector_size(4 * sizeof(S))));
};

/// v = p[0:4] (unaligned load; an out-parameter, not a return value: a vector return would
/// change the ABI between translation units built with and without AVX, GCC -Wpsabi).
template <typename S>
inline void load4(typename Lanes4<S>::type& v, const S* p) {
  std::memcpy(&v, p, sizeof(v));
}

/// d_r = dot(p_r, x, n) for r < rows (rows ≤ 4; the others may be computed too, or left as
/// they are), n a multiple of four: bitwise the dot() values (whose four accumulators are these
/// four lanes; no remainder). With vector registers the four rows go in one pass that loads x
/// once; without (Cortex-M7) GCC spills the lanes to the stack (+9 % instructions per G1
/// controller tick under QEMU), so there the rows go one by one.
template <typename S>
inline void dot4(const S* p0, const S* p1, const S* p2, const S* p3, const S* x, int n, int rows, S& d0, S& d1,
                 S& d2, S& d3) {
#if KEEL_QP_VECTOR_REGISTERS
  using V4 = typename Lanes4<S>::type;
  V4 a0 = {}, a1 = {}, a2 = {}, a3 = {};
  for (int t = 0; t < n; t += 4) {
    V4 xt, r0, r1, r2, r3;
    load4(xt, x + t);
    load4(r0, p0 + t);
    load4(r1, p1 + t);
    load4(r2, p2 + t);
    load4(r3, p3 + t);
    a0 += r0 * xt;
    a1 += r1 * xt;
    a2 += r2 * xt;
    a3 += r3 * xt;
  }
  d0 = (a0[0] + a0[1]) + (a0[2] + a0[3]);
  d1 = (a1[0] + a1[1]) + (a1[2] + a1[3]);
  d2 = (a2[0] + a2[1]) + (a2[2] + a2[3]);
  d3 = (a3[0] + a3[1]) + (a3[2] + a3[3]);
  (void)rows;
#else
  d0 = dot(p0, x, n);
  if (rows > 1) d1 = dot(p1, x, n);
  if (rows > 2) d2 = dot(p2, x, n);
  if (rows > 3) d3 = dot(p3, x, n);
#endif
}

/// y[k] += alpha·x[k] for k < n.
template <typename S>
inline void axpy(S* __restrict y, S alpha, const S* __restrict x, int n) {
  for (int k = 0; k < n; ++k) y[k] += alpha * x[k];
}

/// Σ_k val[k]·x[idx[k]] (a packed sparse row times a dense vector).
template <typename S>
inline S sparseDot(const S* val, const std::int16_t* idx, int nnz, const S* x) {
  S s0 = 0, s1 = 0;
  int k = 0;
  for (; k + 2 <= nnz; k += 2) {
    s0 += val[k] * x[idx[k]];
    s1 += val[k + 1] * x[idx[k + 1]];
  }
  for (; k < nnz; ++k) s0 += val[k] * x[idx[k]];
  return s0 + s1;
}

/// True when every one of the n values is finite (tests the IEEE exponent field, so the loop
/// is an integer OR-reduction that the compiler may vectorise freely).
template <typename S>
inline bool allFinite(const S* p, int n) {
  static_assert(sizeof(S) == 8 || sizeof(S) == 4, "IEEE binary32/binary64 only");
  using U = typename std::conditional<sizeof(S) == 8, std::uint64_t, std::uint32_t>::type;
  constexpr U kExp = sizeof(S) == 8 ? U(0x7FF0000000000000ull) : U(0x7F800000u);
  U bad = 0;
  for (int k = 0; k < n; ++k) {
    U bits;
    std::memcpy(&bits, p + k, sizeof(S));
    bad |= static_cast<U>((bits & kExp) == kExp);
  }
  return bad == 0;
}

}  // namespace keel::qp::detail
