// Keel QP solver: implementation of solver.hpp (templates; included from there only).
#pragma once

namespace keel::qp {

#define KEEL_QP_TPL template <typename Scalar, int NMax, int NEqMax, int NInMax, int IterMax>
#define KEEL_QP_CLS Solver<Scalar, NMax, NEqMax, NInMax, IterMax>

// ───────────────────────────── setup ─────────────────────────────

KEEL_QP_TPL
Status KEEL_QP_CLS::setup(const ProblemType& qp) {
  const int n = n_;
  const Scalar* H = qp.H.data();
  if (!detail::allFinite(qp.g.data(), n)) return Status::kBadInput;
  // Trailing diagonal block: rows i ≥ n_d have no entry left of the diagonal (lower triangle;
  // the upper triangle is never read). A NaN there counts as an entry, so it lands in H_dd.
  // Tested on the bit patterns (shifted left by one: −0 counts as a zero, as with != 0), four
  // entries per branch: the same n_d as an entry-by-entry scan.
  using UH = typename std::conditional<sizeof(Scalar) == 8, std::uint64_t, std::uint32_t>::type;
  int nd = n;
  for (int i = n - 1; i >= 0; --i) {
    UH any = 0;
    int j = 0;
    for (; j + 4 <= i && any == 0; j += 4) {
      UH b0, b1, b2, b3;
      std::memcpy(&b0, H + j * NMax + i, sizeof(Scalar));
      std::memcpy(&b1, H + (j + 1) * NMax + i, sizeof(Scalar));
      std::memcpy(&b2, H + (j + 2) * NMax + i, sizeof(Scalar));
      std::memcpy(&b3, H + (j + 3) * NMax + i, sizeof(Scalar));
      any = static_cast<UH>((b0 | b1 | b2 | b3) << 1);
    }
    for (; j < i && any == 0; ++j) {
      UH b;
      std::memcpy(&b, H + j * NMax + i, sizeof(Scalar));
      any = static_cast<UH>(b << 1);
    }
    if (any != 0) break;
    nd = i;
  }
  nd_ = nd;
  // Copy the lower triangle of H_dd into L_, testing finiteness on the way (IEEE exponent bits).
  {
    using U = typename std::conditional<sizeof(Scalar) == 8, std::uint64_t, std::uint32_t>::type;
    constexpr U kExp = sizeof(Scalar) == 8 ? U(0x7FF0000000000000ull) : U(0x7F800000u);
    U bad = 0;
    for (int j = 0; j < nd; ++j) {
      const Scalar* __restrict src = H + j * NMax;
      Scalar* __restrict dst = L_ + j * NMax;
      for (int i = j; i < nd; ++i) {
        U bits;
        std::memcpy(&bits, src + i, sizeof(Scalar));
        bad |= static_cast<U>((bits & kExp) == kExp);
        dst[i] = src[i];
      }
    }
    if (bad) return Status::kBadInput;
  }
  // Positive definiteness: a dense-block pivot must keep more than 100·ε of its original
  // diagonal entry (less means cancellation: H_dd is semidefinite to working precision); a
  // diagonal-block entry must be > 0 (its square root is exact to rounding).
  const Scalar thr = Scalar(100) * kEps;
  // Left-looking Cholesky L_dd L_ddᵀ = H_dd (Golub & Van Loan Alg. 4.2.1), column j updated by
  // four previous columns per pass: y ← (((y − a·A) − b·B) − c·C) − d·D is bitwise the same
  // sequence of roundings as four single updates, with a quarter of the loads and stores of y.
  for (int j = 0; j < nd; ++j) {
    Scalar* __restrict Lj = L_ + j * NMax;
    int k = 0;
    for (; k + 4 <= j; k += 4) {
      const Scalar* A = L_ + k * NMax;
      const Scalar *B = A + NMax, *C = B + NMax, *D = C + NMax;
      const Scalar a = A[j], b = B[j], c = C[j], d = D[j];
      for (int i = j; i < nd; ++i) Lj[i] = (((Lj[i] - a * A[i]) - b * B[i]) - c * C[i]) - d * D[i];
    }
    for (; k < j; ++k) {
      const Scalar* A = L_ + k * NMax;
      const Scalar a = A[j];
      for (int i = j; i < nd; ++i) Lj[i] -= a * A[i];
    }
    const Scalar piv = Lj[j];
    if (!(piv > thr * H[j * NMax + j])) return notPositiveDefinite(qp);
    const Scalar ljj = std::sqrt(piv);
    const Scalar inv = Scalar(1) / ljj;
    Lj[j] = ljj;
    Linv_[j] = inv;
    for (int i = j + 1; i < nd; ++i) Lj[i] *= inv;
  }
  for (int k = nd; k < n; ++k) {
    const Scalar a = H[k * NMax + k];
    if (!(a - a == Scalar(0))) return Status::kBadInput;
    if (!(a > 0)) return notPositiveDefinite(qp);
    Linv_[k] = Scalar(1) / std::sqrt(a);
  }
  // z₀ = −H⁻¹g.
  for (int k = 0; k < n; ++k) t1_[k] = -qp.g[k];
  forwardL(t1_, 0);
  for (int k = nd; k < n; ++k) t1_[k] *= Linv_[k];
  solveLt(t1_, z0_);
  return packRows(qp);
}

KEEL_QP_TPL
Status KEEL_QP_CLS::notPositiveDefinite(const ProblemType& qp) {
  // H is not positive definite to working precision. Bad input takes precedence (types.hpp:
  // kBadInput for NaN/Inf, l > u, ...), so the rest of the data is still validated: the
  // diagonal block's entries and every row and bound (packRows).
  const Scalar* H = qp.H.data();
  for (int k = nd_; k < n_; ++k) {
    const Scalar a = H[k * NMax + k];
    if (!(a - a == Scalar(0))) return Status::kBadInput;
  }
  const Status st = packRows(qp);
  return st == Status::kOptimal ? Status::kNumericalFailure : st;
}

KEEL_QP_TPL
int KEEL_QP_CLS::appendNonZeros(const Scalar* __restrict row, int j0, int j1, Scalar* __restrict val,
                                std::int16_t* __restrict idx, int cnt) {
  // Appends the non-zeros of row[j0:j1] (value and column) at val/idx[cnt...] and returns the
  // updated count. Four columns at a time: the quad is skipped when the OR of its four bit patterns,
  // shifted left by one (the sign bit out: −0 is a zero), is 0 — integer loads and ORs, no FP
  // compare, so a friction or bound row (1–2 non-zeros in 59) costs about 3.5 instructions per
  // column (14 per all-zero quad, GCC 12 x86-64) instead of a store pair per column. A quad with
  // a non-zero takes the branch-free append (store always, advance the counter only on a
  // non-zero). NaN and ±∞ have exponent bits set, so they are non-zeros as before. The packed
  // output does not depend on the grouping (bitwise the same as a column-by-column scan). The
  // values are moved as integers and tested on their bits: no FP compare (ucomisd/setp/cmov on
  // x86) per column.
  using U = typename std::conditional<sizeof(Scalar) == 8, std::uint64_t, std::uint32_t>::type;
  int j = j0;
  // The quad is four scalars, not an array: as U b[4] GCC 12 copied it to the stack and reloaded
  // it (18 instructions per all-zero quad instead of 14; wbcA_traj cold: 40 k -> 34 k
  // instructions of this function per solve, the G1 tick 6.6 k fewer).
  auto put = [&](U bits, int col) {
    std::memcpy(val + cnt, &bits, sizeof(Scalar));
    idx[cnt] = static_cast<std::int16_t>(col);
    cnt += static_cast<U>(bits << 1) != 0;
  };
  // AVX2, double (2026-12-18): the all-zero test of a quad is one 256-bit load and a vptest
  // against the mask of the non-sign bits, the same test as the OR of the shifted patterns
  // (integer bits, so the packed output is bitwise the same): G1 tick 6.7 k instructions fewer
  // (297.0 k -> 290.3 k at 0 GI steps), wbcA_traj warm 34.0 k -> 27.5 k in this function.
#if defined(__AVX2__)
  constexpr bool kVecTest = sizeof(Scalar) == 8;
  const __m256i nosign = _mm256_set1_epi64x(0x7FFFFFFFFFFFFFFFll);
#else
  constexpr bool kVecTest = false;
#endif
  for (; j + 4 <= j1; j += 4) {
#if defined(__AVX2__)
    if (kVecTest && _mm256_testz_si256(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(row + j)), nosign))
      continue;
#endif
    U b0, b1, b2, b3;
    std::memcpy(&b0, row + j, sizeof(U));
    std::memcpy(&b1, row + j + 1, sizeof(U));
    std::memcpy(&b2, row + j + 2, sizeof(U));
    std::memcpy(&b3, row + j + 3, sizeof(U));
    if (!kVecTest && static_cast<U>((b0 | b1 | b2 | b3) << 1) == 0) continue;
    put(b0, j);
    put(b1, j + 1);
    put(b2, j + 2);
    put(b3, j + 3);
  }
  for (; j < j1; ++j) {
    U bits;
    std::memcpy(&bits, row + j, sizeof(Scalar));
    put(bits, j);
  }
  return cnt;
}

KEEL_QP_TPL
bool KEEL_QP_CLS::packBlock(const Scalar* M, int ld, int rows, int id0) {
  // Row by row over contiguous memory (A_eq and C are row-major), one pass per row
  // (appendNonZeros). Finiteness comes for free: NaN and ±∞ are non-zeros, so they are packed
  // and make ‖row‖² non-finite (a row with entries beyond ~1e150 overflows ‖row‖² and is
  // rejected as bad input too).
  const int n = n_, nd = nd_;
  bool ok = true;
  for (int i = 0; i < rows; ++i) {
    const int id = id0 + i;
    Scalar* __restrict val = val_ + off_[id];
    std::int16_t* __restrict idx = idx_ + off_[id];
    const Scalar* __restrict row = M + i * ld;
    const int cntd = appendNonZeros(row, 0, nd, val, idx, 0);
    const int cnt = appendNonZeros(row, nd, n, val, idx, cntd);
    nnz_[id] = static_cast<std::int16_t>(cnt);
    dense_[id] = 2 * cnt >= n ? row : nullptr;
    nnzd_[id] = static_cast<std::int16_t>(cntd);
    first_[id] = static_cast<std::int16_t>(cntd > 0 ? idx[0] : nd);
    const Scalar nrm2 = detail::dot(val, val, cnt);
    ok = ok && nrm2 < kInf;
    nrm_[id] = nrm2 > 0 ? std::sqrt(nrm2) : Scalar(1);
    inrm_[id] = Scalar(1) / nrm_[id];
    skip_[id] = -kInf;
  }
  return ok;
}

KEEL_QP_TPL
Status KEEL_QP_CLS::packRows(const ProblemType& qp) {
  const int n = n_, neq = neq_, nin = nin_;
  for (int id = 0; id < neq + nin; ++id) off_[id] = id * NMax;
  static_assert(NMax > 1, "row-major A_eq and C need NMax > 1");
  if (neq > 0 && !packBlock(qp.A_eq.data(), NMax, neq, 0)) return Status::kBadInput;
  if (nin > 0 && !packBlock(qp.C.data(), NMax, nin, neq)) return Status::kBadInput;
  nchecked_ = 0;
  for (int i = 0; i < neq; ++i) {
    const Scalar b = qp.b_eq[i];
    if (!(b - b == Scalar(0))) return Status::kBadInput;
    lo_[i] = hi_[i] = b;
    checked_[nchecked_++] = static_cast<std::int16_t>(i);
  }
  for (int i = 0; i < nin; ++i) {
    const Scalar l = qp.l[i], u = qp.u[i];
    if (l != l || u != u || l == kInf || u == -kInf || l > u) return Status::kBadInput;
    const int id = neq + i;
    lo_[id] = l;
    hi_[id] = u;
    if (l > -kInf || u < kInf) checked_[nchecked_++] = static_cast<std::int16_t>(id);
  }
  for (int j = 0; j < n; ++j) {
    const Scalar l = qp.lb[j], u = qp.ub[j];
    if (l != l || u != u || l == kInf || u == -kInf || l > u) return Status::kBadInput;
    const int id = neq + nin + j;
    off_[id] = (neq + nin) * NMax + j;
    val_[off_[id]] = Scalar(1);
    idx_[off_[id]] = static_cast<std::int16_t>(j);
    nnz_[id] = 1;
    dense_[id] = nullptr;
    nnzd_[id] = static_cast<std::int16_t>(j < nd_ ? 1 : 0);
    first_[id] = static_cast<std::int16_t>(j < nd_ ? j : nd_);
    nrm_[id] = Scalar(1);
    inrm_[id] = Scalar(1);
    skip_[id] = -kInf;
    lo_[id] = l;
    hi_[id] = u;
    if (l > -kInf || u < kInf) checked_[nchecked_++] = static_cast<std::int16_t>(id);
  }
  nimpl_ = 0;
  if (implied_on_ && nin > 1) setAsideImpliedRows(qp);
  return Status::kOptimal;
}

KEEL_QP_TPL
void KEEL_QP_CLS::setAsideImpliedRows(const ProblemType& qp) {
  // Presolve (solver.hpp (9)). Rows a, b of C with the same column pattern, whose coefficients
  // differ only in columns j whose sign on the feasible set is known (z_j ≥ 0 or ≤ 0, from a
  // bound or a one-entry row of C), each difference of the same sign s after multiplying by
  // sign(z_j): then bᵀz − aᵀz = Σ_j (b_j − a_j) z_j has the sign s at every feasible z
  // (s = 0: the same coefficients). So a's upper side is implied by b's when s ≥ 0 and
  // u_b ≤ u_a, its lower side when s ≤ 0 and l_b ≥ l_a (and symmetrically). A row whose every
  // finite side one other row implies is set aside: it cannot change the feasible set, so the
  // optimum is the same and its multiplier is 0. Example: `hard`'s near-duplicate friction rows
  // (../shared/qp/FORMAT.md: the fz coefficient times 1 + ε, fz ≥ 0): of each pair one is the
  // tighter for every fz ≥ 0. GI would otherwise swap the twins in and out near the optimum.
  // Soundness: one-entry rows (the sign sources) are never set aside, a row that implies a
  // set-aside row is never set aside itself (rstate_ 2), so nothing is justified by a row that is
  // gone. Rounding: the sign sources hold only to tolerance, so a set-aside row is evaluated at
  // the point about to be accepted (solve(), after the re-solve: the incremental iterate's drift
  // would trip it), and all are priced again if one fails there.
  // Cost: rows are compared only within a hash bucket of their column pattern; on the G1 WBC the
  // candidate pairs (the pyramid sides of a point, the torque rows of one leg) differ first in a
  // column of unknown sign and are rejected at that entry.
  const int n = n_, neq = neq_, nin = nin_;
  // The bounds are the last checked_ entries (packRows()); none finite: no sign from them.
  const bool bounds = nchecked_ > 0 && checked_[nchecked_ - 1] >= neq + nin;
  if (bounds) {
    for (int j = 0; j < n; ++j)
      colsgn_[j] = static_cast<std::int8_t>(qp.lb[j] >= 0 ? 1 : (qp.ub[j] <= 0 ? -1 : 0));
  } else {
    std::memset(colsgn_, 0, static_cast<std::size_t>(n));
  }
  // Any sign deduced is true on the feasible set (both are when z_j = 0), so a later one may
  // overwrite an earlier one.
  for (int i = 0; i < nin; ++i) {
    const int id = neq + i;
    if (nnz_[id] != 1) continue;
    const Scalar c = val_[off_[id]];
    const int j = idx_[off_[id]];
    if (lo_[id] >= 0) colsgn_[j] = static_cast<std::int8_t>(c > 0 ? 1 : -1);
    else if (hi_[id] <= 0) colsgn_[j] = static_cast<std::int8_t>(c > 0 ? -1 : 1);
  }
  unsigned table = 4, shift = 30;  // table = 2^(32 − shift) buckets, ≥ 2·n_in
  while (table < 2u * static_cast<unsigned>(nin)) table <<= 1, --shift;
  for (unsigned h = 0; h < table; ++h) phead_[h] = -1;
  int nset = 0;
  for (int i = 0; i < nin; ++i) {
    const int ib = neq + i;
    const int nz = nnz_[ib];
    rstate_[i] = 0;  // rows a < i were set in their own pass, before any chain reaches them
    if (nz < 2 || (lo_[ib] == -kInf && hi_[ib] == kInf)) continue;
    const std::int16_t* xb = idx_ + off_[ib];
    const Scalar* vb = val_ + off_[ib];
    // Related rows have equal coefficients on every column of unknown sign: the first entry's
    // goes into the key when its column's sign is unknown (on the G1 WBC: a base column of a
    // torque row, fx or fy of a pyramid side), so rows that cannot be related rarely share a
    // bucket. Multiplicative hash, top bits (Knuth): every bit of the key reaches the bucket.
    using UB = typename std::conditional<sizeof(Scalar) == 8, std::uint64_t, std::uint32_t>::type;
    UB vbits = 0;
    if (colsgn_[xb[0]] == 0) std::memcpy(&vbits, vb, sizeof(Scalar));
    const std::uint32_t v32 = static_cast<std::uint32_t>(vbits ^ (vbits >> (4 * sizeof(Scalar))));
    const std::uint32_t key = (static_cast<std::uint32_t>(nz) ^ (static_cast<std::uint32_t>(xb[0]) << 10) ^
                               (static_cast<std::uint32_t>(xb[nz - 1]) << 20)) * 2654435761u ^ v32;
    const unsigned h = static_cast<unsigned>((key * 2246822519u) >> shift);
    for (int a = phead_[h]; a >= 0 && rstate_[i] != 1; a = pnext_[a]) {
      const int ia = neq + a;
      if (rstate_[a] == 1 || nnz_[ia] != nz) continue;
      const std::int16_t* xa = idx_ + off_[ia];
      const Scalar* va = val_ + off_[ia];
      int s = 0;  // sign of bᵀz − aᵀz; 2: unknown or another pattern
      for (int k = 0; k < nz && s != 2; ++k) {
        if (xa[k] != xb[k]) s = 2;
        else if (va[k] != vb[k]) {
          const int cs = colsgn_[xb[k]];
          const int d = vb[k] > va[k] ? cs : -cs;
          s = cs == 0 || (s != 0 && s != d) ? 2 : d;
        }
      }
      if (s == 2) continue;
      // x implied by y, where sxy is the sign of yᵀz − xᵀz
      auto impliedBy = [&](int x, int y, int sxy) {
        return (hi_[x] == kInf || (sxy >= 0 && hi_[y] <= hi_[x])) &&
               (lo_[x] == -kInf || (sxy <= 0 && lo_[y] >= lo_[x]));
      };
      if (rstate_[i] != 2 && impliedBy(ib, ia, -s)) {
        rstate_[i] = 1;
        rstate_[a] = 2;
        ++nset;
      } else if (rstate_[a] != 2 && impliedBy(ia, ib, s)) {
        rstate_[a] = 1;
        rstate_[i] = 2;
        ++nset;
      }
    }
    if (rstate_[i] != 1) {
      pnext_[i] = phead_[h];
      phead_[h] = static_cast<std::int16_t>(i);
    }
  }
  if (nset == 0) return;
  // Set-aside rows to the end of checked_, the others in their order (so a problem without
  // implied rows is priced exactly as before).
  int w = 0, ns = 0;
  for (int c = 0; c < nchecked_; ++c) {
    const int id = checked_[c];
    if (id >= neq && id < neq + nin && rstate_[id - neq] == 1) pnext_[ns++] = static_cast<std::int16_t>(id);
    else checked_[w++] = static_cast<std::int16_t>(id);
  }
  for (int k = 0; k < ns; ++k) checked_[w + k] = pnext_[k];
  nchecked_ = w;
  nimpl_ = ns;
}

// ───────────────────────────── transformed rows ─────────────────────────────

KEEL_QP_TPL
void KEEL_QP_CLS::computeV(int id, Scalar sg, Scalar* out) const {
  // out = sg·L⁻¹a_id: forward substitution from the row's first dense non-zero; the diagonal
  // block only rescales the row's own non-zeros.
  scatterRow(id, sg, out);
  forwardL(out, first_[id]);
  scaleDiagonalBlock(id, out);
}

KEEL_QP_TPL
void KEEL_QP_CLS::scatterRow(int id, Scalar sg, Scalar* out) const {
  for (int k = 0; k < n_; ++k) out[k] = 0;
  const int o = off_[id], nz = nnz_[id];
  for (int k = 0; k < nz; ++k) out[idx_[o + k]] = sg * val_[o + k];
}

KEEL_QP_TPL
void KEEL_QP_CLS::scaleDiagonalBlock(int id, Scalar* out) const {
  // the row's non-zeros in the diagonal block of H: v_i = a_i / √D_i
  const int o = off_[id], nz = nnz_[id];
  for (int k = nnzd_[id]; k < nz; ++k) {
    const int i = idx_[o + k];
    out[i] *= Linv_[i];
  }
}

KEEL_QP_TPL
void KEEL_QP_CLS::forwardL(Scalar* x, int f) const {
  // x[f:n_d] ← L_dd⁻¹ x[f:n_d] (x[0:f] = 0), column-oriented, four columns per pass: the 4×4
  // diagonal block first, then one fused update of the rows below (same rounding sequence as
  // one column at a time).
  const int nd = nd_;
  int k = f;
  for (; k + 4 <= nd; k += 4) {
    const Scalar* L0 = L_ + k * NMax;
    const Scalar *L1 = L0 + NMax, *L2 = L1 + NMax, *L3 = L2 + NMax;
    const Scalar x0 = x[k] * Linv_[k];
    const Scalar x1 = (x[k + 1] - x0 * L0[k + 1]) * Linv_[k + 1];
    const Scalar x2 = ((x[k + 2] - x0 * L0[k + 2]) - x1 * L1[k + 2]) * Linv_[k + 2];
    const Scalar x3 = (((x[k + 3] - x0 * L0[k + 3]) - x1 * L1[k + 3]) - x2 * L2[k + 3]) * Linv_[k + 3];
    x[k] = x0;
    x[k + 1] = x1;
    x[k + 2] = x2;
    x[k + 3] = x3;
    for (int i = k + 4; i < nd; ++i) x[i] = (((x[i] - x0 * L0[i]) - x1 * L1[i]) - x2 * L2[i]) - x3 * L3[i];
  }
  for (; k < nd; ++k) {
    const Scalar xk = x[k] * Linv_[k];
    x[k] = xk;
    const Scalar* Lk = L_ + k * NMax;
    for (int i = k + 1; i < nd; ++i) x[i] -= xk * Lk[i];
  }
}

KEEL_QP_TPL
void KEEL_QP_CLS::computeV2(int ia, Scalar sa, Scalar* a, int ib, Scalar sb, Scalar* b) const {
  // computeV for two rows at once (the initial working set): the same operations on each vector
  // in the same order, so bitwise the same v; forwardL2 interleaves the two substitutions.
  scatterRow(ia, sa, a);
  scatterRow(ib, sb, b);
  forwardL2(a, first_[ia], b, first_[ib]);
  scaleDiagonalBlock(ia, a);
  scaleDiagonalBlock(ib, b);
}

KEEL_QP_TPL
void KEEL_QP_CLS::forwardL2(Scalar* xa, int fa, Scalar* xb, int fb) const {
  // forwardL(xa, fa) and forwardL(xb, fb) in one pass. Each is a chain of dependent 4×4
  // diagonal blocks (≈ 60 cycles apiece, latency-bound); two independent chains overlap, and the
  // row updates below the block share the loads of L. Per element the subtractions are the same
  // as in forwardL, in the same (column) order: forwardL's result does not depend on how its
  // columns are grouped into blocks (its comment), so the vector with the earlier first
  // non-zero is advanced alone up to the other's, then both go together: bitwise the same as
  // two forwardL calls.
  if (fa > fb) {
    Scalar* tx = xa;
    xa = xb;
    xb = tx;
    const int tf = fa;
    fa = fb;
    fb = tf;
  }
  const int nd = nd_;
  const int f = fb < nd ? fb : nd;
  for (int k = fa; k < f; ++k) {  // xa alone on columns [fa, fb)
    const Scalar xk = xa[k] * Linv_[k];
    xa[k] = xk;
    const Scalar* Lk = L_ + k * NMax;
    for (int i = k + 1; i < nd; ++i) xa[i] -= xk * Lk[i];
  }
  int k = f;
  for (; k + 4 <= nd; k += 4) {
    const Scalar* L0 = L_ + k * NMax;
    const Scalar *L1 = L0 + NMax, *L2 = L1 + NMax, *L3 = L2 + NMax;
    const Scalar a0 = xa[k] * Linv_[k];
    const Scalar b0 = xb[k] * Linv_[k];
    const Scalar a1 = (xa[k + 1] - a0 * L0[k + 1]) * Linv_[k + 1];
    const Scalar b1 = (xb[k + 1] - b0 * L0[k + 1]) * Linv_[k + 1];
    const Scalar a2 = ((xa[k + 2] - a0 * L0[k + 2]) - a1 * L1[k + 2]) * Linv_[k + 2];
    const Scalar b2 = ((xb[k + 2] - b0 * L0[k + 2]) - b1 * L1[k + 2]) * Linv_[k + 2];
    const Scalar a3 = (((xa[k + 3] - a0 * L0[k + 3]) - a1 * L1[k + 3]) - a2 * L2[k + 3]) * Linv_[k + 3];
    const Scalar b3 = (((xb[k + 3] - b0 * L0[k + 3]) - b1 * L1[k + 3]) - b2 * L2[k + 3]) * Linv_[k + 3];
    xa[k] = a0;
    xa[k + 1] = a1;
    xa[k + 2] = a2;
    xa[k + 3] = a3;
    xb[k] = b0;
    xb[k + 1] = b1;
    xb[k + 2] = b2;
    xb[k + 3] = b3;
    for (int i = k + 4; i < nd; ++i) {
      xa[i] = (((xa[i] - a0 * L0[i]) - a1 * L1[i]) - a2 * L2[i]) - a3 * L3[i];
      xb[i] = (((xb[i] - b0 * L0[i]) - b1 * L1[i]) - b2 * L2[i]) - b3 * L3[i];
    }
  }
  for (; k < nd; ++k) {
    const Scalar ak = xa[k] * Linv_[k];
    const Scalar bk = xb[k] * Linv_[k];
    xa[k] = ak;
    xb[k] = bk;
    const Scalar* Lk = L_ + k * NMax;
    for (int i = k + 1; i < nd; ++i) {
      xa[i] -= ak * Lk[i];
      xb[i] -= bk * Lk[i];
    }
  }
}

KEEL_QP_TPL
Scalar KEEL_QP_CLS::dotV(int s, const Scalar* vp, int idp) const {
  const Scalar* vs = V_ + phys_[s] * NMax;
  const int ids = sid_[s];
  const int lo = first_[ids] > first_[idp] ? first_[ids] : first_[idp];
  Scalar d = lo < nd_ ? detail::dot(vs + lo, vp + lo, nd_ - lo) : Scalar(0);
  const int nfs = nnz_[ids] - nnzd_[ids], nfp = nnz_[idp] - nnzd_[idp];
  const int nf = nfs <= nfp ? nfs : nfp;
  if (nf > 6) return d + detail::dot(vs + nd_, vp + nd_, n_ - nd_);  // both dense in the forces
  const int id = nfs <= nfp ? ids : idp;
  const int o = off_[id] + nnzd_[id], e = off_[id] + nnz_[id];
  for (int k = o; k < e; ++k) {
    const int i = idx_[k];
    d += vs[i] * vp[i];
  }
  return d;
}

KEEL_QP_TPL
Scalar KEEL_QP_CLS::dotVDense(int s, const Scalar* x) const {
  const Scalar* vs = V_ + phys_[s] * NMax;
  const int id = sid_[s];
  const int f = first_[id];
  Scalar d = f < nd_ ? detail::dot(vs + f, x + f, nd_ - f) : Scalar(0);
  const int o = off_[id] + nnzd_[id], e = off_[id] + nnz_[id];
  for (int k = o; k < e; ++k) d += vs[idx_[k]] * x[idx_[k]];
  return d;
}

KEEL_QP_TPL
void KEEL_QP_CLS::axpyV(Scalar* dst, Scalar alpha, int s) const {
  const Scalar* vs = V_ + phys_[s] * NMax;
  const int id = sid_[s];
  const int f = first_[id];
  if (f < nd_) detail::axpy(dst + f, alpha, vs + f, nd_ - f);
  const int o = off_[id] + nnzd_[id], e = off_[id] + nnz_[id];
  for (int k = o; k < e; ++k) {
    const int i = idx_[k];
    dst[i] += alpha * vs[i];
  }
}

KEEL_QP_TPL
void KEEL_QP_CLS::solveLt(const Scalar* w, Scalar* x) const {
  // x = L⁻ᵀw: row-oriented back substitution over the dense block, the mirror of forwardRt:
  // rows in groups of four from the bottom of the block (group [g, g+4), g = n_d − 4, n_d − 8,
  // …; the last group is cut at row 0),
  //   x_k = ((w_k − D_k) − Σ_{t = k+2}^{top−1} L_{t,k}·x_t)·(1/L_kk) − (L_{k+1,k}/L_kk)·x_{k+1},
  // top = min(g + 8, n_d), D_k = Σ_{t ≥ top} L_{t,k}·x_t in four lanes (t − top) mod 4, the
  // four rows' lanes in one pass (lengths multiples of four, no remainder). The chain from x_{k+1}
  // to x_k is one multiply and one subtract; D needs x only from two groups up. Before
  // (2026-12-17): one dot per row with the two newest unknowns apart, 1012 → 394 TSC cycles
  // standalone at n_d = 35 against the division form.
  const int n = n_, nd = nd_;
  for (int k = nd; k < n; ++k) x[k] = w[k] * Linv_[k];
  for (int g = nd - 4;; g -= 4) {
    const int lo = g > 0 ? g : 0, hi = g + 4;  // rows [lo, hi)
    if (hi <= 0) break;
    const int top = g + 8 < nd ? g + 8 : nd;
    const Scalar* L3 = L_ + (hi - 1) * NMax;
    const Scalar* L2 = hi - 2 >= lo ? L3 - NMax : L3;
    const Scalar* L1 = hi - 3 >= lo ? L3 - 2 * NMax : L3;
    const Scalar* L0 = hi - 4 >= lo ? L3 - 3 * NMax : L3;
    Scalar D0 = 0, D1 = 0, D2 = 0, D3 = 0;
    if (top < nd)  // rows hi−1, hi−2, … first (on the cut bottom group the missing ones repeat L3)
      detail::dot4(L3 + top, L2 + top, L1 + top, L0 + top, x + top, nd - top, hi - lo, D3, D2, D1, D0);
    if (lo == g && top == g + 8) {
      // a full group below the first two: every term written out (rows g+3 … g)
      const Scalar xa = x[g + 7], xb = x[g + 6], xc = x[g + 5], xd = x[g + 4];
      const Scalar r3 = Linv_[g + 3], r2 = Linv_[g + 2], r1 = Linv_[g + 1], r0 = Linv_[g];
      const Scalar p3 = (((w[g + 3] - D3) - L3[g + 7] * xa) - L3[g + 6] * xb) - L3[g + 5] * xc;
      const Scalar q2 = ((((w[g + 2] - D2) - L2[g + 7] * xa) - L2[g + 6] * xb) - L2[g + 5] * xc) - L2[g + 4] * xd;
      const Scalar q1 = ((((w[g + 1] - D1) - L1[g + 7] * xa) - L1[g + 6] * xb) - L1[g + 5] * xc) - L1[g + 4] * xd;
      const Scalar q0 = ((((w[g] - D0) - L0[g + 7] * xa) - L0[g + 6] * xb) - L0[g + 5] * xc) - L0[g + 4] * xd;
      const Scalar x3 = p3 * r3 - (L3[g + 4] * r3) * xd;
      const Scalar x2 = q2 * r2 - (L2[g + 3] * r2) * x3;
      const Scalar x1 = (q1 - L1[g + 3] * x3) * r1 - (L1[g + 2] * r1) * x2;
      x[g + 3] = x3;
      x[g + 2] = x2;
      x[g + 1] = x1;
      x[g] = ((q0 - L0[g + 3] * x3) - L0[g + 2] * x2) * r0 - (L0[g + 1] * r0) * x1;
      continue;
    }
    const Scalar D[4] = {D0, D1, D2, D3};
    const Scalar* Lr[4] = {L0, L1, L2, L3};
    for (int k = hi - 1; k >= lo; --k) {
      const Scalar* Lk = Lr[k - g];
      Scalar a = w[k] - D[k - g];
      for (int t = top - 1; t >= k + 2; --t) a -= Lk[t] * x[t];
      x[k] = k + 1 < nd ? a * Linv_[k] - (Lk[k + 1] * Linv_[k]) * x[k + 1] : a * Linv_[k];
    }
  }
}

KEEL_QP_TPL
void KEEL_QP_CLS::forwardRt(const Scalar* u, Scalar* x, int first) const {
  // x = R⁻ᵀu, row by row. Each row depends on the one before, so this is latency-bound: with
  // x[i] = (u[i] − dot(R_i, x, i)) / R_ii the chain from x[i−1] to x[i] would run through a
  // dot's last multiply-add, its reduction, the subtraction and a division (≈ 35 cycles per row).
  // Rows in groups of four, aligned at multiples of four from row 0. Row i of group [g, g+4):
  //   x_i = ((u_i − D_i) − Σ_{t = max(g−4,0)}^{i−2} R_{t,i}·x_t)·(1/R_ii) − (R_{i−1,i}/R_ii)·x_{i−1}
  // (the terms subtracted in increasing t), D_i = Σ_{t < g−4} R_{t,i}·x_t summed in four lanes
  // t mod 4, ((s0 + s1) + (s2 + s3)), the group's four rows in one pass that loads x once
  // (detail::dot4). The reciprocal and R_{i−1,i}/R_ii do not depend on x; D needs x only up to two
  // groups back, so it is computed while the previous group's recurrence runs; the chain from
  // x_{i−1} to x_i is one multiply and one subtract. D's lengths are multiples of four: no
  // remainder. History (host_tests/qp/README.md): the division form, then one dot per row with
  // the two newest unknowns apart (standalone, m = 40: 1126 → 560 TSC cycles), then the newest
  // one's coefficient pre-divided (2026-12-17), then these groups (2026-12-17 late night: with
  // the dot's written-out remainder, `hard` 190.8 M → 176.8 M instructions over the family with
  // AVX2; the rounding differs from the one-dot-per-row form; deterministic all the same, every
  // fixture still solved to its reference).
  // With first > 0, x[0:first] already holds the solution's leading part: row i reads only
  // x[0:i] and column i of R, and the groups do not depend on first, so the rows below first
  // are skipped and the result is bitwise the same as from row 0.
  const int m = m_;
  int g = first > 0 ? (first & ~3) : 0;
  for (; g < m; g += 4) {
    const int e = g + 4 < m ? g + 4 : m;
    const int t0 = g >= 4 ? g - 4 : 0;  // first individually subtracted term
    const Scalar* R0 = R_ + g * NMax;
    const Scalar* R1 = e > g + 1 ? R0 + NMax : R0;
    const Scalar* R2 = e > g + 2 ? R1 + NMax : R0;
    const Scalar* R3 = e > g + 3 ? R2 + NMax : R0;
    Scalar D0 = 0, D1 = 0, D2 = 0, D3 = 0;
    if (t0 > 0) {
      // the group's rows' sums over t < t0 (on a cut last group the missing rows repeat R0)
      detail::dot4(R0, R1, R2, R3, x, t0, e - g, D0, D1, D2, D3);
    }
    if (g >= 4 && first <= g) {
      // a group after the first (full, or the last one cut at m): every term written out
      const Scalar xa = x[g - 4], xb = x[g - 3], xc = x[g - 2], xd = x[g - 1];
      const Scalar r0 = Scalar(1) / R0[g];
      const Scalar x0 =
          ((((u[g] - D0) - R0[g - 4] * xa) - R0[g - 3] * xb) - R0[g - 2] * xc) * r0 - (R0[g - 1] * r0) * xd;
      x[g] = x0;
      if (e == g + 1) continue;
      const Scalar r1 = Scalar(1) / R1[g + 1];
      const Scalar x1 =
          (((((u[g + 1] - D1) - R1[g - 4] * xa) - R1[g - 3] * xb) - R1[g - 2] * xc) - R1[g - 1] * xd) * r1 -
          (R1[g] * r1) * x0;
      x[g + 1] = x1;
      if (e == g + 2) continue;
      const Scalar r2 = Scalar(1) / R2[g + 2];
      const Scalar x2 =
          ((((((u[g + 2] - D2) - R2[g - 4] * xa) - R2[g - 3] * xb) - R2[g - 2] * xc) - R2[g - 1] * xd) - R2[g] * x0) *
              r2 -
          (R2[g + 1] * r2) * x1;
      x[g + 2] = x2;
      if (e == g + 3) continue;
      const Scalar r3 = Scalar(1) / R3[g + 3];
      x[g + 3] = (((((((u[g + 3] - D3) - R3[g - 4] * xa) - R3[g - 3] * xb) - R3[g - 2] * xc) - R3[g - 1] * xd) -
                   R3[g] * x0) -
                  R3[g + 1] * x1) *
                     r3 -
                 (R3[g + 2] * r3) * x2;
      continue;
    }
    if (g == 0 && e == 4 && first <= 0) {
      // the first group (no terms before it): rows 0 … 3 written out
      const Scalar r0 = Scalar(1) / R0[0], r1 = Scalar(1) / R1[1];
      const Scalar r2 = Scalar(1) / R2[2], r3 = Scalar(1) / R3[3];
      const Scalar x0 = u[0] * r0;
      const Scalar x1 = u[1] * r1 - (R1[0] * r1) * x0;
      const Scalar x2 = (u[2] - R2[0] * x0) * r2 - (R2[1] * r2) * x1;
      x[0] = x0;
      x[1] = x1;
      x[2] = x2;
      x[3] = ((u[3] - R3[0] * x0) - R3[1] * x1) * r3 - (R3[2] * r3) * x2;
      continue;
    }
    const Scalar D[4] = {D0, D1, D2, D3};
    const Scalar* Rc[4] = {R0, R1, R2, R3};
    const int i0 = first > g ? first : g;
    for (int i = i0; i < e; ++i) {
      const Scalar* Ri = Rc[i - g];
      const Scalar rinv = Scalar(1) / Ri[i];
      Scalar a = u[i] - D[i - g];
      for (int t = t0; t + 1 < i; ++t) a -= Ri[t] * x[t];
      x[i] = i > 0 ? a * rinv - (Ri[i - 1] * rinv) * x[i - 1] : a * rinv;
    }
  }
}

KEEL_QP_TPL
void KEEL_QP_CLS::backR(Scalar* x) const {
  // Column-oriented back substitution, four columns per pass (the 4×4 diagonal block, then one
  // fused update above it: the same rounding sequence as one column at a time). The four
  // reciprocals of the diagonal are independent of x (off the recurrence, see forwardRt).
  int i = m_ - 1;
  for (; i >= 3; i -= 4) {
    const Scalar* R0 = R_ + i * NMax;
    const Scalar *R1 = R0 - NMax, *R2 = R1 - NMax, *R3 = R2 - NMax;
    const Scalar r0 = Scalar(1) / R0[i], r1 = Scalar(1) / R1[i - 1];
    const Scalar r2 = Scalar(1) / R2[i - 2], r3 = Scalar(1) / R3[i - 3];
    const Scalar x0 = x[i] * r0;
    const Scalar x1 = (x[i - 1] - x0 * R0[i - 1]) * r1;
    const Scalar x2 = ((x[i - 2] - x0 * R0[i - 2]) - x1 * R1[i - 2]) * r2;
    const Scalar x3 = (((x[i - 3] - x0 * R0[i - 3]) - x1 * R1[i - 3]) - x2 * R2[i - 3]) * r3;
    x[i] = x0;
    x[i - 1] = x1;
    x[i - 2] = x2;
    x[i - 3] = x3;
    for (int k = 0; k < i - 3; ++k) x[k] = (((x[k] - x0 * R0[k]) - x1 * R1[k]) - x2 * R2[k]) - x3 * R3[k];
  }
  for (; i >= 0; --i) {
    const Scalar* Ri = R_ + i * NMax;
    const Scalar xi = x[i] * (Scalar(1) / Ri[i]);
    x[i] = xi;
    for (int k = 0; k < i; ++k) x[k] -= xi * Ri[k];
  }
}

KEEL_QP_TPL
void KEEL_QP_CLS::accumulateV(Scalar* dst, const Scalar* coef, Scalar sign) const {
  // dst += sign·Σ_s coef[s]·v_s over W, in slot order for every element (bitwise the same as
  // m single axpyV calls); the dense parts of four slots share one pass from their largest
  // first index on, the prefixes and the sparse force parts go one slot at a time.
  const int m = m_, nd = nd_;
  int s = 0;
  // m ≤ NMax: with NMax < 4 there is no group of four (and without the constexpr test GCC 12
  // warns that the fourth slot would be out of bounds, -Waggressive-loop-optimizations).
  if constexpr (NMax >= 4)
  for (; s + 4 <= m; s += 4) {
    const Scalar* v[4];
    Scalar c[4];
    int f[4], F = 0;
    for (int q = 0; q < 4; ++q) {
      v[q] = V_ + phys_[s + q] * NMax;
      c[q] = sign * coef[s + q];
      f[q] = first_[sid_[s + q]];
      F = f[q] > F ? f[q] : F;
    }
    for (int q = 0; q < 4; ++q)
      for (int i = f[q]; i < F; ++i) dst[i] += c[q] * v[q][i];
    axpy4(dst, c, v, F, nd);
    // Force block: one fused contiguous pass when the four rows have more non-zeros there
    // than it is long (torque and dynamics rows), else each row's own non-zeros. Per element
    // the terms are added in slot order either way; the fused pass only adds exact zeros for
    // the others (which can at most turn a −0 into +0).
    int nf = 0;
    for (int q = 0; q < 4; ++q) nf += nnz_[sid_[s + q]] - nnzd_[sid_[s + q]];
    if (nf > n_ - nd) {
      axpy4(dst, c, v, nd, n_);
    } else {
      for (int q = 0; q < 4; ++q) {
        const int id = sid_[s + q];
        const int o = off_[id] + nnzd_[id], e = off_[id] + nnz_[id];
        for (int k = o; k < e; ++k) dst[idx_[k]] += c[q] * v[q][idx_[k]];
      }
    }
  }
  for (; s < m; ++s) axpyV(dst, sign * coef[s], s);
}

KEEL_QP_TPL
void KEEL_QP_CLS::axpy4(Scalar* __restrict dst, const Scalar* c, const Scalar* const* v, int lo, int hi) {
  // dst[i] = (((dst[i] + c0·v0[i]) + c1·v1[i]) + c2·v2[i]) + c3·v3[i] on [lo, hi): the four
  // columns (in V_) never alias dst (a workspace vector), which __restrict tells the compiler.
  const Scalar* __restrict v0 = v[0];
  const Scalar* __restrict v1 = v[1];
  const Scalar* __restrict v2 = v[2];
  const Scalar* __restrict v3 = v[3];
  const Scalar c0 = c[0], c1 = c[1], c2 = c[2], c3 = c[3];
  for (int i = lo; i < hi; ++i) dst[i] = (((dst[i] + c0 * v0[i]) + c1 * v1[i]) + c2 * v2[i]) + c3 * v3[i];
}

KEEL_QP_TPL
void KEEL_QP_CLS::solveS(const Scalar* e, Scalar* x) {
  forwardRt(e, x);
  backR(x);
}

KEEL_QP_TPL
void KEEL_QP_CLS::zFromW() {
  // Also advances the path length zpath_ += ‖z_new − z_old‖₂ that evaluate() uses to skip rows.
  solveLt(w_, t1_);
  Scalar d2 = 0;
  for (int k = 0; k < n_; ++k) {
    const Scalar zk = z0_[k] - t1_[k];
    const Scalar dk = zk - z_[k];
    d2 += dk * dk;
    z_[k] = zk;
  }
  zpath_ += std::sqrt(d2);
}

// ───────────────────────────── working set ─────────────────────────────

KEEL_QP_TPL
void KEEL_QP_CLS::appendSlot(int id, Scalar sg, bool eq, Scalar mu, Scalar diag) {
  const int m = m_;
  R_[m * NMax + m] = diag;
  sid_[m] = static_cast<std::int16_t>(id);
  ssg_[m] = sg;
  seq_[m] = eq;
  mu_[m] = mu;
  inW_[id] = static_cast<std::int16_t>(m);
  m_ = m + 1;
}

KEEL_QP_TPL
bool KEEL_QP_CLS::addInitial(int id, Scalar sg, bool eq) {
  // Appends row id, whose v = sg·L⁻¹a_id the caller has put in column phys_[m_] of V_ (m_ < n_),
  // to W with the factor update [R⁻ᵀVᵀv; √(|v|² − |R⁻ᵀVᵀv|²)] (left-looking Cholesky of S, one
  // column at a time); skips it when it is linearly dependent on W.
  const Scalar* v = V_ + phys_[m_] * NMax;
  const Scalar vsq = detail::dot(v, v, n_);
  for (int s = 0; s < m_; ++s) u_[s] = dotV(s, v, id);
  Scalar* col = R_ + m_ * NMax;
  forwardRt(u_, col);
  const Scalar d2 = vsq - detail::dot(col, col, m_);
  if (!(d2 > tau_ * vsq)) return false;
  appendSlot(id, sg, eq, Scalar(0), std::sqrt(d2));
  return true;
}

KEEL_QP_TPL
void KEEL_QP_CLS::initialWorkingSet(bool warm) {
  // The independent equalities in order, then the warm-start guess (rows of the previous W that
  // still have a finite bound on their side), each appended by addInitial. The transformed
  // rows v = L⁻¹a are computed two at a time (computeV2), into the next two free columns of
  // V_; when the first of a pair is dependent its column is free again, and the second's
  // column takes its place in phys_ (phys_ stays a permutation of the columns).
  int ei = 0, wi = 0;
  auto next = [&](int& id, Scalar& sg, bool& eq) {
    if (ei < neq_) {
      id = ei++;
      sg = 1;
      eq = true;
      return true;
    }
    while (warm && wi < wm_) {
      const int c = wid_[wi];
      const Scalar csg = wsg_[wi];
      ++wi;
      if (c < neq_ || inW_[c] >= 0) continue;
      if (csg > 0 ? !(hi_[c] < kInf) : !(lo_[c] > -kInf)) continue;
      id = c;
      sg = csg;
      eq = false;
      return true;
    }
    return false;
  };
  int ia = 0, ib = 0;
  Scalar sa = 1, sb = 1;
  bool ea = true, eb = true;
  bool have = next(ia, sa, ea);
  // Each pass consumes one or two rows of the (finite) list; bounded by NEqMax + NMax passes.
  for (int guard = 0; guard < NEqMax + NMax + 1 && have && m_ < n_; ++guard) {
    Scalar* va = V_ + phys_[m_] * NMax;
    if (m_ + 1 < n_ && next(ib, sb, eb)) {
      computeV2(ia, sa, va, ib, sb, V_ + phys_[m_ + 1] * NMax);
      if (!addInitial(ia, sa, ea)) {
        const std::int16_t t = phys_[m_];
        phys_[m_] = phys_[m_ + 1];
        phys_[m_ + 1] = t;
      }
      addInitial(ib, sb, eb);
    } else {
      computeV(ia, sa, va);
      addInitial(ia, sa, ea);
    }
    have = next(ia, sa, ea);
  }
}

KEEL_QP_TPL
void KEEL_QP_CLS::dropSlot(int k, bool orth) {
  // Remove slot k: shift the later slots (and their factor columns) left, then return the
  // upper-Hessenberg part to triangular form with Givens rotations (Golub & Van Loan §6.5.2).
  // With orth (the J-form search, (10)), R = J₁ᵀN: rotating rows j, j+1 of R is rotating
  // columns j, j+1 of J (in V_) the same way, and the entries j, j+1 of d = Jᵀc (in vp_).
  const int m = m_;
  inW_[sid_[k]] = -1;
  skip_[sid_[k]] = -kInf;  // its distance to violation is not known (evaluate() computes it)
  const std::int16_t freed = phys_[k];
  for (int s = k; s + 1 < m; ++s) {
    sid_[s] = sid_[s + 1];
    ssg_[s] = ssg_[s + 1];
    seq_[s] = seq_[s + 1];
    mu_[s] = mu_[s + 1];
    e_[s] = e_[s + 1];
    phys_[s] = phys_[s + 1];
    inW_[sid_[s]] = static_cast<std::int16_t>(s);
  }
  phys_[m - 1] = freed;
  for (int j = k; j + 1 < m; ++j) {
    const Scalar* src = R_ + (j + 1) * NMax;
    Scalar* dst = R_ + j * NMax;
    for (int i = 0; i <= j + 1; ++i) dst[i] = src[i];
  }
  for (int j = k; j + 1 < m; ++j) {
    Scalar* Rj = R_ + j * NMax;
    const Scalar a = Rj[j], b = Rj[j + 1];
    const Scalar h = std::sqrt(a * a + b * b);
    const Scalar c = a / h, s = b / h;
    Rj[j] = h;
    Rj[j + 1] = 0;
    for (int col = j + 1; col + 1 < m; ++col) {
      Scalar* Rc = R_ + col * NMax;
      const Scalar x = Rc[j], y = Rc[j + 1];
      Rc[j] = c * x + s * y;
      Rc[j + 1] = c * y - s * x;
    }
    if (orth) {
      Scalar* __restrict A = V_ + j * kLdJ;
      Scalar* __restrict B = A + kLdJ;
      for (int i = 0, np = padded(); i < np; ++i) {
        const Scalar x = A[i], y = B[i];
        A[i] = c * x + s * y;
        B[i] = c * y - s * x;
      }
      const Scalar x = vp_[j], y = vp_[j + 1];
      vp_[j] = c * x + s * y;
      vp_[j + 1] = c * y - s * x;
    }
  }
  m_ = m - 1;
}

KEEL_QP_TPL
void KEEL_QP_CLS::resolve() {
  // Equality-constrained minimum on W, eq. (1): S μ = A_W z₀ − b_W. Inequalities with μ < 0 are
  // dropped one at a time (most negative first); then z, one refinement step, and the sign check
  // again on the refined multipliers. Bounded: every pass either stops or shrinks W.
  for (int s = 0; s < m_; ++s) e_[s] = ssg_[s] * rowDot(sid_[s], z0_) - signedRhs(sid_[s], ssg_[s]);
  for (int pass = 0; pass <= NMax; ++pass) {
    solveS(e_, mu_);
    const int k = negativeMultiplier();
    if (k < 0) break;
    dropSign(k);
  }
  for (int pass = 0; pass <= NMax; ++pass) {
    for (int k = 0; k < n_; ++k) w_[k] = 0;
    accumulateV(w_, mu_, Scalar(1));
    zFromW();
    // refinement: residual of the working rows at z, correction through the same factor
    // (skipped when the residual is already three orders below the primal tolerance)
    bool refine = false;
    for (int s = 0; s < m_; ++s) {
      const Scalar b = signedRhs(sid_[s], ssg_[s]);
      t2_[s] = ssg_[s] * rowDot(sid_[s], z_) - b;
      refine = refine || std::fabs(t2_[s]) > Scalar(1e-3) * tolp_ * (Scalar(1) + std::fabs(b));
    }
    if (refine) {
      solveS(t2_, u_);
      for (int s = 0; s < m_; ++s) mu_[s] += u_[s];
      accumulateV(w_, u_, Scalar(1));
      zFromW();
    }
    const int k = negativeMultiplier();
    if (k < 0) break;
    dropSign(k);
    solveS(e_, mu_);
  }
}

KEEL_QP_TPL
void KEEL_QP_CLS::dropSign(int k) {
  // One multiplier-sign repair drop (one iteration). At the cap, instead, every inequality
  // leaves W at once, uncounted: the equality-constrained minimum is dual feasible (GI's own
  // starting point), so the sign repair ends and the iteration count never exceeds the cap.
  if (iter_ < cap_) {
    dropSlot(k);
    ++iter_;
    return;
  }
  for (int s = m_ - 1; s >= 0; --s)
    if (!seq_[s]) dropSlot(s);
}

KEEL_QP_TPL
int KEEL_QP_CLS::negativeMultiplier() {
  // The slot whose inequality multiplier is most negative beyond one ulp of max_s|μ_s|, −1 if
  // none; a μ_s ∈ [−ε·max|μ|, 0) is set to 0 instead of being dropped (every inequality
  // multiplier stays ≥ 0 for giStep). The re-solve S μ = e that produced μ is backward stable;
  // measured, its componentwise error is below ε·max|μ|: in float, a friction row of the
  // unloading G1 foot that GI's incremental update left at μ = +2.6e-5 comes out of the re-solve
  // at −1.2e-5 = −0.07·ε·max|μ| (max|μ| = 1.4e3); dropped, it re-enters at the next GI step, a
  // two-step cycle to the iteration cap (README "Single precision"). The threshold must stay
  // that tight: a genuinely negative TRON1 friction multiplier, −4.3e-4 = −31·ε·max|μ| in float
  // and the same in double, must be dropped (kept, it moves the foot force by 1 N). A threshold
  // in terms of the rounding bound of w = Σ μ_s v_s (ε·Σ|μ_s||v_s|) keeps that one: too loose.
  Scalar mmax = 0;
  for (int s = 0; s < m_; ++s) mmax = std::fabs(mu_[s]) > mmax ? std::fabs(mu_[s]) : mmax;
  const Scalar floor = -(kEps * mmax);
  int k = -1;
  Scalar most = floor;
  for (int s = 0; s < m_; ++s)
    if (!seq_[s] && mu_[s] < most) {
      most = mu_[s];
      k = s;
    }
  if (k < 0)
    for (int s = 0; s < m_; ++s)
      if (!seq_[s] && mu_[s] < 0) mu_[s] = 0;
  return k;
}

KEEL_QP_TPL
void KEEL_QP_CLS::projectBestOntoEqualities() {
  // The equality slots lead W and are never dropped, so the leading block of R is the factor
  // of S_EE = A_E H⁻¹ A_Eᵀ for the best iterate too. Two steps of z ← z − H⁻¹A_Eᵀδ,
  // δ = S_EE⁻¹(A_E z − b_E), with y_eq += δ (stationarity is unchanged), remove the drift that
  // the incremental updates left in A_E z = b_E.
  int ne = 0;
  while (ne < m_ && ne < bm_ && seq_[ne] && sid_[ne] < neq_ && bid_[ne] == sid_[ne]) ++ne;
  if (ne == 0) return;
  const int m_save = m_;
  for (int pass = 0; pass < 2; ++pass) {
    for (int s = 0; s < ne; ++s) t2_[s] = ssg_[s] * rowDot(sid_[s], bz_) - signedRhs(sid_[s], ssg_[s]);
    m_ = ne;
    solveS(t2_, u_);
    m_ = m_save;
    for (int k = 0; k < n_; ++k) w_[k] = 0;
    for (int s = 0; s < ne; ++s) {
      axpyV(w_, u_[s], s);
      bmu_[s] += u_[s];
    }
    solveLt(w_, t1_);
    for (int k = 0; k < n_; ++k) bz_[k] -= t1_[k];
  }
}

KEEL_QP_TPL
Scalar KEEL_QP_CLS::evaluate(int& p, Scalar& psg, Scalar& pviol, bool implied_only) {
  // Returns the largest distance violation/‖a‖ over rows outside W (0 when feasible) and the
  // most violated row p beyond tolerance (−1 if none).
  //
  // Rows that provably cannot have become violated since they were last computed are skipped
  // (bitwise the same result as evaluating them: a skipped row has computed violation ≤ 0 on
  // both sides, so it changes neither p, worst nor maxviol). z_ moves along a path of length
  // zpath_ (zFromW); a row i computed at path length P_i with slack σ_i = min(u − fl(aᵀz),
  // fl(aᵀz) − l) ≥ 0 stays satisfied, also in floating point, while
  //   ‖a‖(‖z' − z‖(1+γ) + 2γ‖z‖) ≤ σ_i(1 − ε),   ‖z' − z‖ ≤ zpath_ − P_i
  // (Cauchy–Schwarz for the exact change, and |fl(aᵀz) − aᵀz| ≤ γ‖a‖‖z‖ with γ = 4(NMax+2)ε
  // ≥ the dot-product rounding bound, applied at both points). skip_[i] stores the path length
  // up to which that holds, with the rounding of the stored sum and of zpath_ covered by the
  // extra 2γ(zpath_ + ‖z‖) term; −∞ when unknown (setup, a row leaving W). A NaN anywhere
  // makes the comparison false, so the row is evaluated and the NaN is reported as before.
  // On `hard` this skips most slack torque limits and loaded friction rows between GI steps.
  p = -1;
  Scalar worst = 0, best = 0;
  Scalar maxviol = 0;  // over the rows outside W (finalize() adds the rows of W)
  const Scalar gam = Scalar(4 * (NMax + 2)) * kEps;
  const Scalar c1 = (Scalar(1) - gam) / (Scalar(1) + gam);
  const Scalar zn = std::sqrt(detail::dot(z_, z_, n_));
  const Scalar path = zpath_;
  const Scalar c0 = path - Scalar(2) * gam * (zn + path);
  auto price = [&](int c_begin, int c_end) {
    for (int c = c_begin; c < c_end; ++c) {
      const int id = checked_[c];
      if (inW_[id] >= 0 || path < skip_[id]) continue;
      const Scalar ax = rowDot(id, z_);
      const Scalar vh = ax - hi_[id], vl = lo_[id] - ax;
      maxviol = vh > maxviol ? vh : maxviol;
      maxviol = vl > maxviol ? vl : maxviol;
      if (vh > 0) {
        const Scalar d = vh * (Scalar(1) / nrm_[id]);
        worst = d > worst ? d : worst;
        const Scalar dp = hprice_ ? vh * pricingInvNorm(id) : d;
        if (vh > tolp_ * (Scalar(1) + std::fabs(hi_[id])) && dp > best) {
          best = dp;
          p = id;
          psg = 1;
          pviol = vh;
        }
      } else if (vl > 0) {
        const Scalar d = vl * (Scalar(1) / nrm_[id]);
        worst = d > worst ? d : worst;
        const Scalar dp = hprice_ ? vl * pricingInvNorm(id) : d;
        if (vl > tolp_ * (Scalar(1) + std::fabs(lo_[id])) && dp > best) {
          best = dp;
          p = id;
          psg = -1;
          pviol = vl;
        }
      } else if (!(vh <= 0 || vl <= 0)) {
        worst = kInf;  // NaN in z
      } else {
        const Scalar slack = vh > vl ? -vh : -vl;  // ≥ 0; +∞ on a row with both sides infinite
        skip_[id] = c0 + slack * inrm_[id] * c1;
      }
    }
  };
  if (implied_only) {
    // (9): the rows set aside as implied, at a point about to be accepted (solve())
    price(nchecked_, nchecked_ + nimpl_);
    last_viol_ = maxviol > last_viol_ ? maxviol : last_viol_;
    return worst;
  }
  price(0, nchecked_);
  last_viol_ = maxviol;
  return worst;
}

KEEL_QP_TPL
Scalar KEEL_QP_CLS::pricingInvNorm(int id) {
  // 1/‖a‖ in the metric diag(H)⁻¹ (Tolerances: the entering rule), from the packed row, once per
  // row and cold attempt (hinv_ and dinv_ are set in solve()). A row whose norm overflows (or is
  // 0) is priced by its Euclidean norm.
  if (hinv_[id] > 0) return hinv_[id];
  const Scalar* val = val_ + off_[id];
  const std::int16_t* idx = idx_ + off_[id];
  Scalar h2 = 0;
  for (int t = 0; t < nnz_[id]; ++t) h2 += val[t] * val[t] * dinv_[idx[t]];
  Scalar h = std::sqrt(h2);
  if (!(h > 0 && h < kInf)) h = nrm_[id];
  hinv_[id] = Scalar(1) / h;
  return hinv_[id];
}

KEEL_QP_TPL
bool KEEL_QP_CLS::workingSetClean() const {
  for (int s = 0; s < m_; ++s) {
    if (!seq_[s] && mu_[s] < 0) return false;
    const Scalar b = signedRhs(sid_[s], ssg_[s]);
    const Scalar r = ssg_[s] * rowDot(sid_[s], z_) - b;
    if (!(std::fabs(r) <= Scalar(1e-2) * tolp_ * (Scalar(1) + std::fabs(b)))) return false;
  }
  return true;
}

KEEL_QP_TPL
std::uint64_t KEEL_QP_CLS::workingSetSignature() const {
  // Order-independent digest of W's (row, side) pairs and its size (splitmix64 finaliser of
  // each pair, summed). A collision only skips a re-solve; finalize() still verifies the answer.
  std::uint64_t h = std::uint64_t(m_) * 0x9E3779B97F4A7C15ull;
  for (int s = 0; s < m_; ++s) {
    std::uint64_t x = std::uint64_t(sid_[s]) * 2u + (ssg_[s] > 0 ? 1u : 0u) + 1u;
    x ^= x >> 30;
    x *= 0xBF58476D1CE4E5B9ull;
    x ^= x >> 27;
    x *= 0x94D049BB133111EBull;
    x ^= x >> 31;
    h += x;
  }
  return h;
}

KEEL_QP_TPL
void KEEL_QP_CLS::saveBest(Scalar worst) {
  bworst_ = worst;
  bm_ = m_;
  for (int k = 0; k < n_; ++k) bz_[k] = z_[k];
  for (int s = 0; s < m_; ++s) {
    bid_[s] = sid_[s];
    bsg_[s] = ssg_[s];
    bmu_[s] = mu_[s];
  }
}

KEEL_QP_TPL
int KEEL_QP_CLS::ratioTest(int m, Scalar& t2) const {
  // GI's partial step: the inequality slot whose multiplier reaches 0 first along −r_,
  // t₂ = μ_k/r_k smallest over r_s > 64ε·max|r| (smaller r_s are zero to rounding: not
  // blocking); −1 with t₂ = ∞ when none blocks.
  Scalar rmax = 0;
  for (int s = 0; s < m; ++s) rmax = std::fabs(r_[s]) > rmax ? std::fabs(r_[s]) : rmax;
  const Scalar rtol = Scalar(64) * kEps * rmax;
  int k = -1;
  t2 = kInf;
  for (int s = 0; s < m; ++s)
    if (!seq_[s] && r_[s] > rtol) {
      const Scalar q = mu_[s] / r_[s];
      if (q < t2) {
        t2 = q;
        k = s;
      }
    }
  return k;
}

KEEL_QP_TPL
typename KEEL_QP_CLS::Step KEEL_QP_CLS::giStep(int p, Scalar sg, Scalar viol, ResultType& res) {
  const int n = n_;
  computeV(p, sg, vp_);
  const Scalar vsq = detail::dot(vp_, vp_, n);
  Scalar mup = 0;
  // Each pass either adds p (and leaves) or drops one row of W: at most NMax + 1 passes.
  bool added = false;
  // After a partial step (slot k dropped) the next pass needs Vᵀv_p and ρ = R⁻ᵀVᵀv_p for the
  // smaller W. Vᵀv_p is the old one without entry k (the columns of V did not change), and the
  // drop changed only the columns of R from k on, so ρ[0:k] is the old one too (dropSlot shifts
  // ρ with the slots): only rows k… of the substitution are redone. Bitwise the same as the full
  // recomputation, unless the pass re-orthogonalised (ρ corrected, u_ overwritten): then the next
  // pass starts from scratch. GI drops mostly recent slots (switch instance 36, the family's
  // slowest warm solve: k ≥ 28 of m = 36…37), so a partial step's follow-up pass skips nearly all
  // of both.
  int reuse_from = -1;  // ≥ 0: u_ and e_[0:reuse_from] are valid for the current W
  // p's columns in the diagonal block lie in [pf, pl] (empty when it has none there): v_sᵀv_p is
  // +0 for the slots that disjoint() finds, and dotV is not called for them.
  int pf = kNoColumn, pl = -1;
  if (nnz_[p] > nnzd_[p]) {
    pf = idx_[off_[p] + nnzd_[p]];
    pl = idx_[off_[p] + nnz_[p] - 1];
  }
  const bool pdense = first_[p] < nd_;

  for (int pass = 0; pass <= NMax && !added; ++pass) {
    const int m = m_;
    if (reuse_from < 0)
      for (int s = 0; s < m; ++s) u_[s] = disjoint(sid_[s], pdense, pf, pl) ? Scalar(0) : dotV(s, vp_, p);
    forwardRt(u_, e_, reuse_from < 0 ? 0 : reuse_from);  // e_ = ρ (the added factor column)
    bool reorthogonalised = false;
    for (int s = 0; s < m; ++s) r_[s] = e_[s];
    backR(r_);                             // r = S⁻¹Vᵀv_p
    for (int k = 0; k < n; ++k) dz_[k] = -vp_[k];
    accumulateV(dz_, r_, Scalar(1));
    Scalar d2 = detail::dot(dz_, dz_, n);
    if (d2 < Scalar(1e-2) * vsq) {
      // Re-orthogonalise ("twice is enough", Giraud et al. 2005): the projection residual lost
      // digits to cancellation; project it once more and fold the correction into ρ and r.
      for (int s = 0; s < m; ++s) u_[s] = dotVDense(s, dz_);
      forwardRt(u_, t1_);
      for (int s = 0; s < m; ++s) {
        e_[s] -= t1_[s];
        t2_[s] = t1_[s];
      }
      backR(t2_);
      for (int s = 0; s < m; ++s) r_[s] -= t2_[s];
      accumulateV(dz_, t2_, Scalar(-1));
      d2 = detail::dot(dz_, dz_, n);
      reorthogonalised = true;
    }
    const bool dependent = m >= n || !(d2 > tau_ * vsq);
    const Scalar t1 = dependent ? kInf : viol / d2;
    Scalar t2 = kInf;
    const int k = ratioTest(m, t2);
    if (dependent && k < 0) return certify(p, sg, m, res);
    const bool full = t1 <= t2;
    const Scalar t = full ? t1 : t2;
    for (int s = 0; s < m; ++s) mu_[s] -= t * r_[s];
    mup += t;
    if (!dependent) {
      detail::axpy(w_, -t, dz_, n);
      viol -= t * d2;
    }
    ++iter_;
    if (full) {
      Scalar* col = R_ + m * NMax;
      for (int s = 0; s < m; ++s) col[s] = e_[s];
      Scalar* v = V_ + phys_[m] * NMax;
      for (int i = 0; i < n; ++i) v[i] = vp_[i];
      appendSlot(p, sg, p < neq_, mup, std::sqrt(d2));
      added = true;
      continue;
    }
    mu_[k] = 0;
    dropSlot(k);
    if (reorthogonalised) {
      reuse_from = -1;
    } else {
      for (int s = k; s + 1 < m; ++s) u_[s] = u_[s + 1];
      reuse_from = k;
    }
    if (iter_ >= cap_) return Step::kCap;
  }
  if (!added) return Step::kNumerical;
  zFromW();
  if (!detail::allFinite(z_, n)) return Step::kNumerical;
  return Step::kDone;
}

// ───────────────────── cold search in the J = L⁻ᵀQ form (solver.hpp (10)) ─────────────────────

KEEL_QP_TPL
void KEEL_QP_CLS::orthDots(int id, Scalar sg, Scalar* d) {
  // d_j = J_jᵀ(sg·a_id), J_j column j of J (in V_). sg = ±1 is applied to a's entries (exact).
  // Columns [jcols_, n) are 1/√D_j·e_j there, and a has no entry in the diagonal block: d_j = 0.
  const int n = jcols_;
  for (int j = n; j < n_; ++j) d[j] = 0;
  if (dense_[id]) {
    // The caller's row, times sg, in ap_ with zero padding: four columns of J per pass over it
    // (detail::dot4, no remainder: J's padding rows are 0).
    const Scalar* a = dense_[id];
    const int np = jrows_;
    for (int i = 0; i < n; ++i) ap_[i] = sg * a[i];
    for (int i = n; i < np; ++i) ap_[i] = 0;
    int j = 0;
    for (; j + 4 <= n; j += 4) {
      const Scalar* J0 = V_ + j * kLdJ;
      detail::dot4(J0, J0 + kLdJ, J0 + 2 * kLdJ, J0 + 3 * kLdJ, ap_, np, 4, d[j], d[j + 1], d[j + 2], d[j + 3]);
    }
    for (; j < n; ++j) d[j] = detail::dot(V_ + j * kLdJ, ap_, np);
    return;
  }
  // Row by row of J (stride kLdJ), the terms of each d_j in the order of a's non-zeros (the
  // sums of one sparse dot per column).
  const Scalar* val = val_ + off_[id];
  const std::int16_t* idx = idx_ + off_[id];
  const int nnz = nnz_[id];
  for (int j = 0; j < n; ++j) d[j] = 0;
  for (int t = 0; t < nnz; ++t) {
    const Scalar a = sg * val[t];
    const Scalar* Jr = V_ + idx[t];
    for (int j = 0; j < n; ++j) d[j] += a * Jr[j * kLdJ];
  }
}

KEEL_QP_TPL
void KEEL_QP_CLS::orthDirection(const Scalar* d, int q) {
  // dz_ = −J₂d₂ = −Σ_{j≥q} d_j J_j, four columns per pass over dz_ (d_j = 0 for j ≥ jcols_,
  // and J is zero below row jrows_ in the other columns).
  const int n = jcols_, np = jrows_;
  for (int i = 0; i < kLdJ; ++i) dz_[i] = 0;
  int j = q;
  for (; j + 4 <= n; j += 4) {
    const Scalar* __restrict J0 = V_ + j * kLdJ;
    const Scalar* __restrict J1 = J0 + kLdJ;
    const Scalar* __restrict J2 = J1 + kLdJ;
    const Scalar* __restrict J3 = J2 + kLdJ;
    const Scalar d0 = d[j], d1 = d[j + 1], d2 = d[j + 2], d3 = d[j + 3];
    Scalar* __restrict z = dz_;
    for (int i = 0; i < np; ++i) z[i] -= (d0 * J0[i] + d1 * J1[i]) + (d2 * J2[i] + d3 * J3[i]);
  }
  for (; j < n; ++j) detail::axpy(dz_, -d[j], V_ + j * kLdJ, np);
}

KEEL_QP_TPL
void KEEL_QP_CLS::orthMove(Scalar t) {
  // z += t·dz_; the path length grows by the change actually stored (as in zFromW()).
  Scalar d2 = 0;
  for (int k = 0; k < n_; ++k) {
    const Scalar zk = z_[k] + t * dz_[k];
    const Scalar dk = zk - z_[k];
    d2 += dk * dk;
    z_[k] = zk;
  }
  zpath_ += std::sqrt(d2);
}

KEEL_QP_TPL
void KEEL_QP_CLS::orthAppend(int id, Scalar sg, bool eq, Scalar mu, Scalar d2) {
  // Appends c = sg·a_id (d = Jᵀc in vp_, dz_ = −J₂d₂, d2 = |d₂|² > 0) as slot q = m_: one
  // Householder reflector P = I − βvvᵀ on J₂ = J[:, q:n) maps d₂ to −α·e₁, α = sign(d_q)|d₂|
  // (Golub & Van Loan §5.1.2), so that J₁ᵀ gains the row that makes R's new column
  // [d₀ … d_{q−1}, |d₂|]. J₂v = J₂d₂ + αJ_q = αJ_q − dz_ comes from the step direction, so the
  // update costs one pass over J₂: J_j −= v_j·w, w = β(αJ_q − dz_). Column q's sign is chosen
  // so that the diagonal of R stays positive (the range-space code's convention).
  const int n = jcols_, np = jrows_, q = m_;
  Scalar* d = vp_;
  const Scalar nrm = std::sqrt(d2);
  const Scalar alpha = d[q] >= 0 ? nrm : -nrm;
  const Scalar beta = Scalar(1) / (nrm * (nrm + std::fabs(d[q])));  // 2/vᵀv
  Scalar* Jq = V_ + q * kLdJ;
  for (int i = 0; i < np; ++i) t1_[i] = beta * (alpha * Jq[i] - dz_[i]);
  d[q] += alpha;  // v = d₂ + α e₁
  for (int j = q; j < n; ++j) {
    const Scalar vj = d[j];
    if (vj == Scalar(0)) continue;
    Scalar* __restrict Jj = V_ + j * kLdJ;
    const Scalar* __restrict w = t1_;
    for (int i = 0; i < np; ++i) Jj[i] -= vj * w[i];
  }
  // J_qᵀc is now −α: flip the column when α > 0, so that R_qq = |d₂| > 0.
  if (alpha > 0)
    for (int i = 0; i < np; ++i) Jq[i] = -Jq[i];
  Scalar* col = R_ + q * NMax;
  for (int s = 0; s < q; ++s) col[s] = d[s];
  appendSlot(id, sg, eq, mu, nrm);
}

KEEL_QP_TPL
typename KEEL_QP_CLS::Step KEEL_QP_CLS::orthStep(int p, Scalar sg, Scalar viol, ResultType& res) {
  // One GI step for the violated c = sg·a_p (viol = cᵀz − b > 0), Goldfarb & Idnani (1983)
  // §4 in their J form: d = Jᵀc, primal direction dz = −J₂d₂ (cᵀdz = −|d₂|²), dual direction
  // r = R⁻¹d₁; full step t₁ = viol/|d₂|², partial t₂ = min μ_s/r_s over r_s > 0. The same
  // step rules, tolerances and certificate as giStep(). After a partial step (slot k dropped),
  // d and J are rotated together (dropSlot) and J₂ gains one column: dz −= d_q·J_q, no new dots.
  const int n = n_;
  Scalar* d = vp_;
  orthDots(p, sg, d);
  const Scalar vsq = detail::dot(d, d, n);  // |L⁻¹c|², as giStep's |v_p|²
  orthDirection(d, m_);
  Scalar mup = 0;
  // Each pass either adds p (and returns) or drops one row of W: at most NMax + 1 passes.
  for (int pass = 0; pass <= NMax; ++pass) {
    const int m = m_;
    Scalar d2 = 0;
    for (int j = m; j < n; ++j) d2 += d[j] * d[j];
    for (int s = 0; s < m; ++s) r_[s] = d[s];
    backR(r_);
    const bool dependent = m >= n || !(d2 > tau_ * vsq);
    const Scalar t1 = dependent ? kInf : viol / d2;
    Scalar t2 = kInf;
    const int k = ratioTest(m, t2);
    if (dependent && k < 0) return certify(p, sg, m, res);
    const bool full = t1 <= t2;
    const Scalar t = full ? t1 : t2;
    for (int s = 0; s < m; ++s) mu_[s] -= t * r_[s];
    mup += t;
    if (!dependent) {
      orthMove(t);
      viol -= t * d2;
    }
    ++iter_;
    if (full) {
      orthAppend(p, sg, p < neq_, mup, d2);
      return detail::allFinite(z_, n) ? Step::kDone : Step::kNumerical;
    }
    mu_[k] = 0;
    dropSlot(k, true);
    detail::axpy(dz_, -d[m_], V_ + m_ * kLdJ, n);
    if (iter_ >= cap_) return Step::kCap;
  }
  return Step::kNumerical;
}

KEEL_QP_TPL
typename KEEL_QP_CLS::Step KEEL_QP_CLS::orthogonalSearch(ResultType& res) {
  // A cold search for W in the J form (solver.hpp (10)). J = L⁻ᵀ to begin with (JᵀHJ = I), z
  // the unconstrained minimum z₀; the independent equalities are added in order, each with its
  // full step (its multiplier has no sign), then GI steps (orthStep) priced by evaluate(), the
  // best iterate kept for the cap as in solve(). On return (any outcome but kInfeasible) R_ is
  // the Cholesky factor of S = A_W H⁻¹ A_Wᵀ for the W in the slots (R = J₁ᵀN = Q₁ᵀV, and
  // S = VᵀV = RᵀR), and V_ holds v_s = L⁻¹a_s again (phys_ the identity): solve() continues
  // with the range-space code (resolve(), pricing, finalize()) exactly as after
  // initialWorkingSet().
  const int n = n_, nd = nd_;
  // J = L⁻ᵀ: upper triangular on the dense block (L_ holds L_dd column-major, Linv_ the
  // reciprocals of its diagonal), 1/√D_j on the diagonal block.
  for (int j = 0; j < n; ++j) {
    Scalar* Jj = V_ + j * kLdJ;
    for (int i = 0; i < kLdJ; ++i) Jj[i] = 0;  // rows n… are padding and stay 0
    if (j >= nd) Jj[j] = Linv_[j];
  }
  // The dense block: row j of J = L_dd⁻ᵀ is column j of L_dd⁻¹, forwardL on e_j (from row j on),
  // two columns per call (forwardL2: the two substitution chains overlap; bitwise forwardL's).
  for (int j = 0; j < nd; j += 2) {
    const bool two = j + 1 < nd;
    for (int i = j; i < nd; ++i) t1_[i] = t2_[i] = 0;
    t1_[j] = 1;
    if (two) {
      t2_[j + 1] = 1;
      forwardL2(t1_, j, t2_, j + 1);
    } else {
      forwardL(t1_, j);
    }
    for (int k = j; k < nd; ++k) V_[k * kLdJ + j] = t1_[k];
    if (two)
      for (int k = j + 1; k < nd; ++k) V_[k * kLdJ + j + 1] = t2_[k];
  }
  for (int k = 0; k < n; ++k) dz_[k] = z0_[k] - z_[k];
  orthMove(Scalar(1));  // z = z₀, its distance from 0 counted in the path
  // The equalities without an entry in the diagonal block go first (the WBC's contact rows
  // J_c q̈ = −J̇_c v): while only those are in W, J's diagonal-block columns stay 1/√D_j·e_j and
  // the others stay zero below row n_d, so each add sweeps n_d × n_d instead of n × n
  // (jrows_, jcols_). Then the rest (the floating-base dynamics rows, which hold the forces).
  // Each equality e with (no entry in the diagonal block) == dense_only, in order, with its full
  // step (either sign of t: an equality's multiplier is free); a dependent one is left out and
  // stays priced (solver.hpp (3)).
  auto addEqualities = [&](bool dense_only) {
    for (int e = 0; e < neq_ && m_ < n; ++e) {
      if ((nnzd_[e] == nnz_[e]) != dense_only) continue;
      Scalar* d = vp_;
      orthDots(e, Scalar(1), d);
      const Scalar vsq = detail::dot(d, d, n);
      const int q = m_;
      Scalar d2 = 0;
      for (int j = q; j < n; ++j) d2 += d[j] * d[j];
      if (!(d2 > tau_ * vsq)) continue;
      orthDirection(d, q);
      for (int s = 0; s < q; ++s) r_[s] = d[s];
      backR(r_);
      const Scalar t = (rowDot(e, z_) - hi_[e]) / d2;
      for (int s = 0; s < q; ++s) mu_[s] -= t * r_[s];
      orthMove(t);
      orthAppend(e, Scalar(1), true, t, d2);
    }
  };
  jrows_ = roundUpToLanes(nd);
  jcols_ = nd;
  addEqualities(true);
  jrows_ = padded();
  jcols_ = n;
  addEqualities(false);
  Step out = Step::kCap;
  // Each pass does ≥ 1 iteration or returns: bounded by the cap.
  for (int guard = 0; guard <= IterMax + 1; ++guard) {
    int p;
    Scalar psg = 1, pviol = 0;
    const Scalar worst = evaluate(p, psg, pviol);
    if (!(worst < kInf)) {
      out = Step::kNumerical;
      break;
    }
    if (worst < bworst_) saveBest(worst);
    if (p < 0) {
      out = Step::kDone;
      break;
    }
    if (iter_ >= cap_) break;
    out = orthStep(p, psg, pviol, res);
    if (out != Step::kDone) break;
    out = Step::kCap;
  }
  if (out == Step::kInfeasible) return out;
  for (int s = 0; s < NMax; ++s) phys_[s] = static_cast<std::int16_t>(s);
  // v = L⁻¹a of the slots, two per call (computeV2: bitwise computeV's).
  int s = 0;
  for (; s + 2 <= m_; s += 2) computeV2(sid_[s], ssg_[s], V_ + s * NMax, sid_[s + 1], ssg_[s + 1], V_ + (s + 1) * NMax);
  if (s < m_) computeV(sid_[s], ssg_[s], V_ + s * NMax);
  return out;
}

KEEL_QP_TPL
typename KEEL_QP_CLS::Step KEEL_QP_CLS::certify(int p, Scalar sg, int m, ResultType& res) {
  // p is dependent on the m slots of W (the dual direction r_ = S⁻¹Vᵀv_p, or R⁻¹J₁ᵀc in the
  // J form) and no multiplier blocks: the dual is unbounded.
  const int n = n_;
  // Multipliers of inequalities within rtol of zero are not blocking: they are zero here.
  for (int s = 0; s < m; ++s)
    if (!seq_[s] && r_[s] > 0) r_[s] = 0;
  // Dual unbounded: w_p = 1, w_W = −r is a Farkas certificate, Σ w a = a_p − A_W r ≈ 0 and
  // σ = b_p − rᵀb_W = −violation < 0. Normalised to σ = −1, mapped to the y sign convention.
  Scalar sigma = signedRhs(p, sg);
  for (int s = 0; s < m; ++s) sigma -= r_[s] * signedRhs(sid_[s], ssg_[s]);
  const Scalar scale = sigma < 0 ? Scalar(1) / -sigma : Scalar(1);
  res.y_eq.setZero();
  res.y_in.setZero();
  res.y_bnd.setZero();
  auto put = [&](int id, Scalar y) {
    if (id < neq_) res.y_eq[id] += y;
    else if (id < neq_ + nin_) res.y_in[id - neq_] += y;
    else res.y_bnd[id - neq_ - nin_] += y;
  };
  put(p, sg * scale);
  for (int s = 0; s < m; ++s) put(sid_[s], -ssg_[s] * r_[s] * scale);
  // Verify the certificate on the original rows before claiming infeasibility (solver.hpp
  // "Infeasibility certificate"). For any z, Σ y_c(a_cᵀz − b_c) = rᵀz − σ(y), r = Σ y_c a_c;
  // a z with ‖z‖₁ ≤ Z satisfying every row to its tolerance t_c = tol_primal·(1 + |b_c|)
  // would give −σ(y) ≤ Σ|y_c|t_c + ‖r‖∞Z. The certificate is accepted when
  //   −σ̂ − γΣ|y_c b_c|  >  2·(Σ|y_c| t_c + Z·(‖r̂‖∞ + γ Σ|y_c|‖a_c‖₂)),   Z = 10³(1 + ‖z‖₁),
  // σ̂, r̂ computed here in working precision, γ = 2(NMax + 2)ε bounding their rounding: no
  // point within 10³ times the iterate's distance from 0 satisfies the rows even relaxed by
  // their tolerances. Otherwise the dual direction is not trustworthy (ill-conditioned W or
  // a violation at rounding level) and the call reports a numerical failure.
  for (int i = 0; i < n; ++i) t2_[i] = 0;
  Scalar mag = 0, sig = 0, sigmag = 0, tolsum = 0;
  auto acc = [&](int id, Scalar sgn, Scalar y) {  // y ≥ 0 on side sgn
    const int o = off_[id];
    const Scalar ys = sgn * y;
    for (int q = 0; q < nnz_[id]; ++q) t2_[idx_[o + q]] += ys * val_[o + q];
    const Scalar ay = std::fabs(y);
    const Scalar b = signedRhs(id, sgn);  // sgn·b on that side
    mag += ay * nrm_[id];
    sig += y * b;
    sigmag += std::fabs(y * b);
    tolsum += ay * tolp_ * (Scalar(1) + std::fabs(b));
  };
  acc(p, sg, scale);
  for (int s = 0; s < m; ++s) acc(sid_[s], ssg_[s], -r_[s] * scale);
  Scalar resid = 0, z1 = 0;
  for (int i = 0; i < n; ++i) {
    resid = std::fabs(t2_[i]) > resid ? std::fabs(t2_[i]) : resid;
    z1 += std::fabs(z_[i]);
  }
  const Scalar gam = Scalar(2 * (NMax + 2)) * kEps;
  const Scalar Z = Scalar(1000) * (Scalar(1) + z1);
  const Scalar margin = -sig - gam * sigmag;
  const Scalar need = Scalar(2) * (tolsum + Z * (resid + gam * mag));
  if (!(sigma < 0) || !(margin > need)) return Step::kNumerical;
  return Step::kInfeasible;
}

// ───────────────────────────── results ─────────────────────────────

KEEL_QP_TPL
void KEEL_QP_CLS::clearResult(ResultType& res) const {
  res.iterations = iter_;
  res.primal_residual = 0;
  res.dual_residual = 0;
  res.objective = 0;
  res.working_set_size = 0;
  res.z.setZero();
  res.y_eq.setZero();
  res.y_in.setZero();
  res.y_bnd.setZero();
  for (int i = 0; i < (NInMax > 0 ? NInMax : 1); ++i) res.active_in[i] = ActiveSide::kInactive;
  for (int i = 0; i < NMax; ++i) res.active_bnd[i] = ActiveSide::kInactive;
}

KEEL_QP_TPL
bool KEEL_QP_CLS::finalize(const ProblemType& qp, const Scalar* z, int m, const std::int16_t* id,
                           const Scalar* sg, const Scalar* mu, Scalar known_viol, ResultType& res) {
  // Also the final verification of kOptimal (solver.hpp "Ill-conditioned H"): returns true when
  // every row checked here holds to tol_primal·(1 + |b_i|) (+ its rounding floor, below), every
  // row of W is active to that tolerance (|a_iᵀz − b_i|, its side's b_i: complementarity), and the stationarity residual is
  // ≤ tol_dual·(1 + max_j T_j), T_j = |g_j| + Σ_k |H_jk z_k| + Σ_i |a_ij y_i| (the scaling of
  // host_tests/qp/kkt_check.hpp). With known_viol ≥ 0 the rows outside W were checked by the
  // evaluate() at this very z (same per-row criterion), so only the rows of W are checked here.
  //
  // Each row check allows tol_primal·(1 + |b_i|) plus a floor (evaluated only for a row that
  // fails the first term), γ = 4(NMax+2)ε:
  //  * double: γ Σ_j |a_ij||z_j|, the rounding error of the residual fl(a_iᵀz) − b_i itself
  //    (Higham 2002 §3.1, eq. 3.5). A larger residual is a real defect of the solve and is
  //    reported as numerical_failure. Not the normwise γ‖a_i‖‖z‖: that lets one huge component
  //    of z that the row does not touch excuse any residual (fuzzer finding 2026-12-14: H =
  //    1e-16 I, z_1 = 7.7e13, an equality on z_0 alone violated by 1.6e-5 was accepted as
  //    optimal; regressions/optimal_eq_violated_floor_n2).
  //  * float: the normwise backward error γ‖a_i‖‖z‖ of a backward-stable solve. In float it
  //    reaches tol_primal on the controller's own rows (TRON1 friction and no-slip rows next to
  //    f ≈ 10² N: residuals 1.6e-5 to 4.1e-5 against tol_primal·(1 + |b_i|) = 1e-5), so the
  //    float contract is "optimal to the solve's backward error" (README, single precision).
  bool ok = true;
  const int n = n_, nd = nd_, neq = neq_, nin = nin_;
  constexpr bool kNormwiseFloor = sizeof(Scalar) < sizeof(double);
  const Scalar gam = Scalar(4 * (NMax + 2)) * kEps;
  const Scalar gam_zn = kNormwiseFloor ? gam * std::sqrt(detail::dot(z, z, n)) : Scalar(0);
  // |r| within tol_primal·(1 + |b|), or within it plus the row's floor (above)
  auto within = [&](int i, Scalar r, Scalar b) {
    const Scalar t = tolp_ * (Scalar(1) + std::fabs(b));
    return r <= t || r <= t + (kNormwiseFloor ? gam_zn * nrm_[i] : gam * rowAbsDot(i, z));
  };
  auto rowOk = [&](int i, Scalar ax) {
    const Scalar vh = ax - hi_[i], vl = lo_[i] - ax;
    const Scalar v = vh > vl ? vh : vl;
    const Scalar b = vh > vl ? hi_[i] : lo_[i];
    ok = ok && (v <= 0 || within(i, v, b));
    return v;
  };
  clearResult(res);
  res.working_set_size = m;
  for (int k = 0; k < n; ++k) res.z[k] = z[k];
  for (int s = 0; s < m; ++s) {
    const int c = id[s];
    const Scalar y = sg[s] * mu[s];
    const ActiveSide side = lo_[c] == hi_[c] ? ActiveSide::kEquality
                            : sg[s] > 0      ? ActiveSide::kUpper
                                             : ActiveSide::kLower;
    if (c < neq) {
      res.y_eq[c] = y;
    } else if (c < neq + nin) {
      res.y_in[c - neq] = y;
      res.active_in[c - neq] = side;
    } else {
      res.y_bnd[c - neq - nin] = y;
      res.active_bnd[c - neq - nin] = side;
    }
  }
  Scalar viol = known_viol;
  if (!(viol >= 0)) {
    viol = 0;
    for (int c = 0; c < nchecked_ + nimpl_; ++c) {
      const int i = checked_[c];
      const Scalar v = rowOk(i, rowDot(i, z));
      viol = v > viol ? v : viol;
    }
  } else {
    for (int s = 0; s < m; ++s) {  // known_viol covers the rows outside W
      const int i = id[s];
      const Scalar ax = rowDot(i, z);
      const Scalar v = rowOk(i, ax);
      viol = v > viol ? v : viol;
      // a row of W is active: |a_iᵀz − b_i| within the tolerance on its side (complementarity)
      const Scalar b = signedRhs(i, sg[s]);
      ok = ok && within(i, std::fabs(sg[s] * ax - b), b);
    }
  }
  res.primal_residual = viol;
  // H z from the lower triangle of the dense block plus the diagonal block.
  Scalar* hz = t2_;   // scratch
  Scalar* hzg = dz_;  // scratch: H z + g
  const Scalar* H = qp.H.data();
  for (int k = 0; k < n; ++k) hz[k] = 0;
  for (int j = 0; j < nd; ++j) {
    const Scalar* Hj = H + j * NMax;
    hz[j] += Hj[j] * z[j] + detail::dot(Hj + j + 1, z + j + 1, nd - j - 1);
    detail::axpy(hz + j + 1, z[j], Hj + j + 1, nd - j - 1);
  }
  for (int k = nd; k < n; ++k) hz[k] = H[k * NMax + k] * z[k];
  Scalar obj = 0;
  for (int k = 0; k < n; ++k) obj += z[k] * (Scalar(0.5) * hz[k] + qp.g[k]);
  res.objective = obj;
  // The stationarity test, first with T'_j = |g_j| + |(Hz)_j| + |(Aᵀy)_j| ≤ T_j (O(n): passing
  // it implies passing with T); only when that fails are the T_j summed term by term.
  Scalar* t0 = u_;  // scratch: |g_k| + |(Hz)_k|
  for (int k = 0; k < n; ++k) {
    t0[k] = std::fabs(qp.g[k]) + std::fabs(hz[k]);
    hz[k] += qp.g[k];
    hzg[k] = hz[k];
  }
  for (int s = 0; s < m; ++s) {
    const int c = id[s];
    const Scalar y = sg[s] * mu[s];
    const int o = off_[c];
    for (int k = 0; k < nnz_[c]; ++k) hz[idx_[o + k]] += y * val_[o + k];
  }
  Scalar dr = 0, tlow = 0;
  for (int k = 0; k < n; ++k) {
    dr = std::fabs(hz[k]) > dr ? std::fabs(hz[k]) : dr;
    const Scalar t = t0[k] + std::fabs(hz[k] - hzg[k]);  // |(Aᵀy)_k| = |r_k − (Hz + g)_k|
    tlow = t > tlow ? t : tlow;
  }
  res.dual_residual = dr;
  if (!ok) return false;
  if (dr <= told_ * (Scalar(1) + tlow)) return true;
  // T_j = |g_j| + Σ_k |H_jk z_k| + Σ_i |a_ij y_i| (lower triangle of H_dd, diagonal block, W).
  Scalar* T = t1_;  // scratch
  for (int k = 0; k < n; ++k) T[k] = std::fabs(qp.g[k]);
  for (int j = 0; j < nd; ++j) {
    const Scalar* Hj = H + j * NMax;
    const Scalar azj = std::fabs(z[j]);
    Scalar tj = std::fabs(Hj[j]) * azj;
    for (int i = j + 1; i < nd; ++i) {
      const Scalar a = std::fabs(Hj[i]);
      tj += a * std::fabs(z[i]);
      T[i] += a * azj;
    }
    T[j] += tj;
  }
  for (int k = nd; k < n; ++k) T[k] += std::fabs(H[k * NMax + k] * z[k]);
  for (int s = 0; s < m; ++s) {
    const int c = id[s];
    const Scalar ay = std::fabs(sg[s] * mu[s]);
    const int o = off_[c];
    for (int k = 0; k < nnz_[c]; ++k) T[idx_[o + k]] += ay * std::fabs(val_[o + k]);
  }
  Scalar tmax = 0;
  for (int k = 0; k < n; ++k) tmax = T[k] > tmax ? T[k] : tmax;
  return dr <= told_ * (Scalar(1) + tmax);
}

// ───────────────────────────── solve ─────────────────────────────

KEEL_QP_TPL
Status KEEL_QP_CLS::solve(const ProblemType& qp, const Settings& settings, ResultType& res) {
  iter_ = 0;
  m_ = 0;
  res.warm_started = false;
  res.retried = false;
  res.attempts = 0;
  if (qp.n < 1 || qp.n > NMax || qp.n_eq < 0 || qp.n_eq > NEqMax || qp.n_in < 0 || qp.n_in > NInMax) {
    n_ = 0;
    clearResult(res);
    return res.status = Status::kBadInput;
  }
  n_ = qp.n;
  neq_ = qp.n_eq;
  nin_ = qp.n_in;
  nk_ = neq_ + nin_ + n_;
  cap_ = settings.max_iter < 0 ? 0 : (settings.max_iter > IterMax ? IterMax : settings.max_iter);
  implied_on_ = settings.set_aside_implied_rows;
  nimpl_ = 0;
  const Scalar floor_tol = Scalar(64) * kEps;
  tolp_ = Scalar(settings.tol_primal) > floor_tol ? Scalar(settings.tol_primal) : floor_tol;
  told_ = Scalar(settings.tol_dual) > floor_tol ? Scalar(settings.tol_dual) : floor_tol;
  {
    // dependence threshold on |dζ|²/|v_p|²: the larger of 2⁻⁴⁰ (relative residual 2⁻²⁰) and
    // (2¹³ε)² (the rounding floor); double: 2⁻⁴⁰ = 4096ε exactly, float: 2²⁶ε² = 2⁻²⁰.
    const Scalar fixed_tau = Scalar(4096) * std::numeric_limits<double>::epsilon();
    const Scalar floor_tau = Scalar(67108864) * kEps * kEps;
    tau_ = fixed_tau > floor_tau ? fixed_tau : floor_tau;
  }
  const Status st = setup(qp);
  if (st != Status::kOptimal) {
    clearResult(res);
    warm_valid_ = false;
    return res.status = st;
  }
  // At most three attempts: a warm-started one whose answer does not verify (kNumericalFailure:
  // e.g. the guessed working set is ill-conditioned on this H) is repeated from the cold start,
  // with the iteration budget that is left (solver.hpp "Ill-conditioned H"). A cold attempt in
  // the J form (Settings::cold_form, solver.hpp (10)) that ends in a numerical failure is
  // repeated once in the range-space form, the same way: warm → J form → range space at most.
  Status status = Status::kOptimal;
  bool use_best = false;
  bool orth_tried = false;
  for (int attempt = 0; attempt < 3; ++attempt) {
    const bool warm =
        attempt == 0 && settings.warm_start && warm_valid_ && wn_ == n_ && wneq_ == neq_ && wnin_ == nin_;
    const bool orth = !warm && !orth_tried && settings.cold_form == ColdForm::kOrthogonal;
    orth_tried = orth_tried || orth;
    res.warm_started = warm;
    res.retried = attempt > 0;
    res.attempts = attempt + 1;
    hprice_ = !warm;  // the entering rule (Tolerances): diag(H)⁻¹-metric distance on a cold start
    if (hprice_) {
      const Scalar* H = qp.H.data();
      for (int k = 0; k < nd_; ++k) dinv_[k] = Scalar(1) / H[k * NMax + k];  // > 0: setup() factored H
      for (int k = nd_; k < n_; ++k) dinv_[k] = Linv_[k] * Linv_[k];
      for (int k = 0; k < nk_; ++k) hinv_[k] = 0;  // each computed when first found violated
    }
    for (int k = 0; k < n_; ++k) z_[k] = 0;  // zFromW() measures the path of z from here
    zpath_ = 0;
    if (attempt > 0)
      for (int k = 0; k < nk_; ++k) skip_[k] = -kInf;  // the path restarts: no row is known to hold
    m_ = 0;
    // Initial working set: the independent equalities as one block, then the warm-start guess.
    for (int k = 0; k < nk_; ++k) inW_[k] = -1;
    for (int s = 0; s < NMax; ++s) phys_[s] = static_cast<std::int16_t>(s);
    bworst_ = kInf;
    bm_ = -1;
    // The J-form search leaves W, its factor R_ and V_ as initialWorkingSet() does; it may also
    // end the attempt (certified infeasible, the cap, a numerical failure).
    const Step search = orth ? orthogonalSearch(res) : Step::kDone;
    if (!orth) initialWorkingSet(warm);
    if (search == Step::kDone) resolve();
    bool refined = true;
    // The working sets re-solved in this attempt (the last kResolvedKept of them, as digests).
    constexpr int kResolvedKept = 8;
    std::uint64_t resolved_w[kResolvedKept] = {};
    int n_resolved = 0;
    auto resolvedBefore = [&](std::uint64_t sig) {
      for (int r = 0; r < kResolvedKept && r < n_resolved; ++r)
        if (resolved_w[r] == sig) return true;
      return false;
    };
    resolved_w[n_resolved++ % kResolvedKept] = workingSetSignature();
    int steps_total = 0;
    status = Status::kOptimal;
    use_best = false;
    bool done = search != Step::kDone;
    if (search == Step::kInfeasible) status = Status::kInfeasible;
    if (search == Step::kNumerical) status = Status::kNumericalFailure;
    if (search == Step::kCap) {
      status = Status::kIterationLimit;
      use_best = true;
    }
    // Each pass does ≥ 1 iteration or a refinement (never two refinements in a row): bounded.
    for (int guard = 0; guard < 2 * (IterMax + NMax) + 4 && !done; ++guard) {
      done = true;
      int p;
      Scalar psg = 1, pviol = 0;
      const Scalar worst = evaluate(p, psg, pviol);
      if (!(worst < kInf)) {
        status = Status::kNumericalFailure;
        break;
      }
      if (worst < bworst_) saveBest(worst);
      if (p < 0) {
        // When the whole solve took at most 16 GI steps (the warm-start case, a contact switch
        // included), the incremental iterate is as good as a fresh solve if its working rows hold
        // to two orders below tolerance and the signs are right. Otherwise (drift may have
        // accumulated, and on ill-conditioned problems a small KKT residual does not mean a small
        // error in z) re-solve (1) and look again. (Until 2026-12-17: 4 steps, three orders.
        // Measured on ../shared/qp: switch instance 36, 13 GI steps, no longer re-solved, 34.2 →
        // 32.0 µs; max |z − z_ref| 3.6e-11 → 3.6e-11 (switch warm), 2.0e-11 → 5.5e-11 (single),
        // max scaled KKT ≤ 3e-11 outside `hard`; with 1e-1 instead of 1e-2 single's KKT grew
        // to 1e-10 for no further gain. `hard` needs 80+ steps: unchanged.)
        // A W re-solved before in this solve is not re-solved again: that reproduces the iterate
        // GI already left from. In float, on nearly dependent rows (two near-parallel rows while
        // the G1's right foot unloads; which constraints they are was not identified), the
        // re-solve of W violates a row outside W by a few
        // tolerances, GI swaps it in for its near-twin, the new W's incremental iterate is
        // feasible, its re-solve violates the twin, and the pair repeats to the iteration cap
        // (G1 push 135° in float: 2- and 4-step cycles, violations 5.3e-5…5.8e-5 against
        // tol_primal = 1e-5, while double solves the same data in 5–22 iterations). The
        // incremental iterate is then the answer if finalize() verifies it (below; otherwise the
        // status is a numerical failure, never an unverified optimum).
        if (!refined && !(steps_total <= 16 && workingSetClean())) {
          const std::uint64_t sig = workingSetSignature();
          if (!resolvedBefore(sig)) {
            resolve();
            refined = true;
            resolved_w[n_resolved++ % kResolvedKept] = sig;
            done = false;
            continue;
          }
        }
        if (nimpl_ > 0) {
          // Presolve (9): the rows set aside as implied hold wherever the priced rows and their
          // sign sources hold exactly; at the point about to be accepted they are checked like
          // any row. One violated beyond tolerance (the sign sources hold only to tolerance):
          // every set-aside row is priced from now on, and GI goes on (the fallback).
          int pi;
          Scalar si = 1, vi = 0;
          evaluate(pi, si, vi, true);
          if (pi >= 0) {
            nchecked_ += nimpl_;
            nimpl_ = 0;
            done = false;
            continue;
          }
        }
        status = Status::kOptimal;
        break;
      }
      if (iter_ >= cap_) {
        status = Status::kIterationLimit;
        use_best = true;
        break;
      }
      const Step step = giStep(p, psg, pviol, res);
      refined = false;
      ++steps_total;
      if (step == Step::kInfeasible) {
        status = Status::kInfeasible;
        break;
      }
      if (step == Step::kNumerical) {
        status = Status::kNumericalFailure;
        break;
      }
      if (step == Step::kCap) {
        status = Status::kIterationLimit;
        use_best = true;
        break;
      }
      done = false;
    }
    if (!done) {
      status = Status::kIterationLimit;
      use_best = true;
    }
    if (status == Status::kInfeasible) {
      // y holds the certificate (set by giStep); z is the last iterate.
      res.iterations = iter_;
      res.working_set_size = m_;
      res.z.setZero();
      for (int k = 0; k < n_; ++k) res.z[k] = z_[k];
      res.primal_residual = 0;
      for (int i = 0; i < (NInMax > 0 ? NInMax : 1); ++i) res.active_in[i] = ActiveSide::kInactive;
      for (int i = 0; i < NMax; ++i) res.active_bnd[i] = ActiveSide::kInactive;
      res.dual_residual = 0;
      res.objective = 0;
      warm_valid_ = false;
      return res.status = status;
    }
    if (use_best && bm_ >= 0) {
      projectBestOntoEqualities();
      finalize(qp, bz_, bm_, bid_, bsg_, bmu_, Scalar(-1), res);
    } else {
      // optimal: the last evaluate() was at this very z
      const bool kkt = finalize(qp, z_, m_, sid_, ssg_, mu_, status == Status::kOptimal ? last_viol_ : Scalar(-1), res);
      // Final verification (solver.hpp "Ill-conditioned H"): optimal only if it verifies.
      if (status == Status::kOptimal && !kkt) status = Status::kNumericalFailure;
    }
    if (!(status == Status::kNumericalFailure && (warm || orth))) break;
  }  // attempt
  // Remember the working set for the next call.
  const int m = use_best && bm_ >= 0 ? bm_ : m_;
  const std::int16_t* id = use_best && bm_ >= 0 ? bid_ : sid_;
  const Scalar* sg = use_best && bm_ >= 0 ? bsg_ : ssg_;
  wm_ = m;
  for (int s = 0; s < m; ++s) {
    wid_[s] = id[s];
    wsg_[s] = sg[s];
  }
  wn_ = n_;
  wneq_ = neq_;
  wnin_ = nin_;
  warm_valid_ = status == Status::kOptimal || status == Status::kIterationLimit;
  res.iterations = iter_;
  return res.status = status;
}

#undef KEEL_QP_TPL
#undef KEEL_QP_CLS

}  // namespace keel::qp
