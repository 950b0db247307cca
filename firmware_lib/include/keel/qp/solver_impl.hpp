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
  // Finite data in H and g.
  for (int j = 0; j < n; ++j)
    if (!detail::allFinite(H + j * NMax, n)) return Status::kBadInput;
  if (!detail::allFinite(qp.g.data(), n)) return Status::kBadInput;
  // Trailing diagonal block: rows i ≥ n_d have no entry left of the diagonal (lower triangle).
  int nd = n;
  for (int i = n - 1; i >= 0; --i) {
    bool diag = true;
    for (int j = 0; j < i; ++j)
      if (H[j * NMax + i] != Scalar(0)) { diag = false; break; }
    if (!diag) break;
    nd = i;
  }
  nd_ = nd;
  // Positive definiteness: a dense-block pivot must keep more than 100·ε of its original
  // diagonal entry (less means cancellation: H_dd is semidefinite to working precision); a
  // diagonal-block entry must be > 0 (its square root is exact to rounding).
  const Scalar thr = Scalar(100) * kEps;
  // Right-looking Cholesky of H_dd on its lower triangle (column-major, axpy inner loops).
  for (int j = 0; j < nd; ++j)
    for (int i = j; i < nd; ++i) L_[j * NMax + i] = H[j * NMax + i];
  for (int k = 0; k < nd; ++k) {
    Scalar* Lk = L_ + k * NMax;
    const Scalar a = Lk[k];
    if (!(a > thr * H[k * NMax + k])) return Status::kNumericalFailure;
    const Scalar lkk = std::sqrt(a);
    const Scalar inv = Scalar(1) / lkk;
    Lk[k] = lkk;
    Linv_[k] = inv;
    for (int i = k + 1; i < nd; ++i) Lk[i] *= inv;
    for (int j = k + 1; j < nd; ++j) detail::axpy(L_ + j * NMax + j, -Lk[j], Lk + j, nd - j);
  }
  for (int k = nd; k < n; ++k) {
    const Scalar a = H[k * NMax + k];
    if (!(a > 0)) return Status::kNumericalFailure;
    Linv_[k] = Scalar(1) / std::sqrt(a);
  }
  // z₀ = −H⁻¹g.
  for (int k = 0; k < n; ++k) t1_[k] = -qp.g[k];
  for (int k = 0; k < nd; ++k) {
    const Scalar xk = t1_[k] * Linv_[k];
    t1_[k] = xk;
    if (xk != Scalar(0)) detail::axpy(t1_ + k + 1, -xk, L_ + k * NMax + k + 1, nd - k - 1);
  }
  for (int k = nd; k < n; ++k) t1_[k] *= Linv_[k];
  solveLt(t1_, z0_);
  return packRows(qp);
}

KEEL_QP_TPL
void KEEL_QP_CLS::packBlock(const Scalar* M, int ld, int rows, int id0) {
  // Column-major scan (contiguous reads); branch-free append of non-zeros to each row's segment.
  for (int i = 0; i < rows; ++i) {
    nnz_[id0 + i] = 0;
    nrm_[id0 + i] = 0;
  }
  const int nd = nd_;
  for (int j = 0; j < n_; ++j) {
    if (j == nd)
      for (int i = 0; i < rows; ++i) nnzd_[id0 + i] = nnz_[id0 + i];
    const Scalar* col = M + j * ld;
    for (int i = 0; i < rows; ++i) {
      const int id = id0 + i;
      const Scalar x = col[i];
      const int o = off_[id] + nnz_[id];
      val_[o] = x;
      idx_[o] = static_cast<std::int16_t>(j);
      nnz_[id] = static_cast<std::int16_t>(nnz_[id] + (x != Scalar(0)));
      nrm_[id] += x * x;
    }
  }
  if (nd == n_)
    for (int i = 0; i < rows; ++i) nnzd_[id0 + i] = nnz_[id0 + i];
  for (int i = 0; i < rows; ++i) {
    const int id = id0 + i;
    first_[id] = static_cast<std::int16_t>(nnzd_[id] > 0 ? idx_[off_[id]] : nd);
    nrm_[id] = nrm_[id] > 0 ? std::sqrt(nrm_[id]) : Scalar(1);
  }
}

KEEL_QP_TPL
Status KEEL_QP_CLS::packRows(const ProblemType& qp) {
  const int n = n_, neq = neq_, nin = nin_;
  for (int j = 0; j < n; ++j) {
    if (neq > 0 && !detail::allFinite(qp.A_eq.data() + j * NEqMax, neq)) return Status::kBadInput;
    if (nin > 0 && !detail::allFinite(qp.C.data() + j * NInMax, nin)) return Status::kBadInput;
  }
  for (int id = 0; id < neq + nin; ++id) off_[id] = id * NMax;
  if (neq > 0) packBlock(qp.A_eq.data(), NEqMax, neq, 0);
  if (nin > 0) packBlock(qp.C.data(), NInMax, nin, neq);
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
    nnzd_[id] = static_cast<std::int16_t>(j < nd_ ? 1 : 0);
    first_[id] = static_cast<std::int16_t>(j < nd_ ? j : nd_);
    nrm_[id] = Scalar(1);
    lo_[id] = l;
    hi_[id] = u;
    if (l > -kInf || u < kInf) checked_[nchecked_++] = static_cast<std::int16_t>(id);
  }
  return Status::kOptimal;
}

// ───────────────────────────── transformed rows ─────────────────────────────

KEEL_QP_TPL
void KEEL_QP_CLS::computeV(int id, Scalar sg, Scalar* out) const {
  // out = sg·L⁻¹a_id: forward substitution from the row's first dense non-zero; the diagonal
  // block only rescales the row's own non-zeros.
  const int n = n_, nd = nd_;
  for (int k = 0; k < n; ++k) out[k] = 0;
  const int o = off_[id], nz = nnz_[id];
  for (int k = 0; k < nz; ++k) out[idx_[o + k]] = sg * val_[o + k];
  for (int k = first_[id]; k < nd; ++k) {
    const Scalar xk = out[k] * Linv_[k];
    out[k] = xk;
    if (xk != Scalar(0)) detail::axpy(out + k + 1, -xk, L_ + k * NMax + k + 1, nd - k - 1);
  }
  for (int k = nnzd_[id]; k < nz; ++k) {
    const int i = idx_[o + k];
    out[i] *= Linv_[i];
  }
}

KEEL_QP_TPL
Scalar KEEL_QP_CLS::dotV(int s, const Scalar* vp, int idp) const {
  const Scalar* vs = V_ + phys_[s] * NMax;
  const int ids = sid_[s];
  const int lo = first_[ids] > first_[idp] ? first_[ids] : first_[idp];
  Scalar d = lo < nd_ ? detail::dot(vs + lo, vp + lo, nd_ - lo) : Scalar(0);
  const int nfs = nnz_[ids] - nnzd_[ids], nfp = nnz_[idp] - nnzd_[idp];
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
  const int n = n_, nd = nd_;
  for (int k = nd; k < n; ++k) x[k] = w[k] * Linv_[k];
  for (int k = nd - 1; k >= 0; --k)
    x[k] = (w[k] - detail::dot(L_ + k * NMax + k + 1, x + k + 1, nd - k - 1)) * Linv_[k];
}

KEEL_QP_TPL
void KEEL_QP_CLS::forwardRt(const Scalar* u, Scalar* x) const {
  for (int i = 0; i < m_; ++i) {
    const Scalar* Ri = R_ + i * NMax;
    x[i] = (u[i] - detail::dot(Ri, x, i)) / Ri[i];
  }
}

KEEL_QP_TPL
void KEEL_QP_CLS::backR(Scalar* x) const {
  for (int i = m_ - 1; i >= 0; --i) {
    const Scalar* Ri = R_ + i * NMax;
    const Scalar xi = x[i] / Ri[i];
    x[i] = xi;
    detail::axpy(x, -xi, Ri, i);
  }
}

KEEL_QP_TPL
void KEEL_QP_CLS::solveS(const Scalar* e, Scalar* x) {
  forwardRt(e, x);
  backR(x);
}

KEEL_QP_TPL
void KEEL_QP_CLS::zFromW() {
  solveLt(w_, t1_);
  for (int k = 0; k < n_; ++k) z_[k] = z0_[k] - t1_[k];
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
  // Appends row id to W with the factor update [R⁻ᵀVᵀv; √(|v|² − |R⁻ᵀVᵀv|²)] (left-looking
  // Cholesky of S, one column at a time); skips it when it is linearly dependent on W.
  if (m_ >= n_) return false;
  Scalar* v = V_ + phys_[m_] * NMax;
  computeV(id, sg, v);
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
void KEEL_QP_CLS::dropSlot(int k) {
  // Remove slot k: shift the later slots (and their factor columns) left, then return the
  // upper-Hessenberg part to triangular form with Givens rotations (Golub & Van Loan §6.5.2).
  const int m = m_;
  inW_[sid_[k]] = -1;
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
    int k = -1;
    Scalar most = 0;
    for (int s = 0; s < m_; ++s)
      if (!seq_[s] && mu_[s] < most) {
        most = mu_[s];
        k = s;
      }
    if (k < 0) break;
    dropSlot(k);
    ++iter_;
  }
  for (int pass = 0; pass <= NMax; ++pass) {
    for (int k = 0; k < n_; ++k) w_[k] = 0;
    for (int s = 0; s < m_; ++s) axpyV(w_, mu_[s], s);
    zFromW();
    // refinement: residual of the working rows at z, correction through the same factor
    for (int s = 0; s < m_; ++s) t2_[s] = ssg_[s] * rowDot(sid_[s], z_) - signedRhs(sid_[s], ssg_[s]);
    solveS(t2_, u_);
    for (int s = 0; s < m_; ++s) {
      mu_[s] += u_[s];
      axpyV(w_, u_[s], s);
    }
    zFromW();
    int k = -1;
    Scalar most = 0;
    for (int s = 0; s < m_; ++s)
      if (!seq_[s] && mu_[s] < most) {
        most = mu_[s];
        k = s;
      }
    if (k < 0) break;
    dropSlot(k);
    ++iter_;
    solveS(e_, mu_);
  }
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
Scalar KEEL_QP_CLS::evaluate(int& p, Scalar& psg, Scalar& pviol) const {
  // Returns the largest distance violation/‖a‖ over rows outside W (0 when feasible) and the
  // most violated row p beyond tolerance (−1 if none).
  p = -1;
  Scalar worst = 0, best = 0;
  for (int c = 0; c < nchecked_; ++c) {
    const int id = checked_[c];
    if (inW_[id] >= 0) continue;
    const Scalar ax = rowDot(id, z_);
    const Scalar vh = ax - hi_[id], vl = lo_[id] - ax;
    const Scalar inv = Scalar(1) / nrm_[id];
    if (vh > 0) {
      const Scalar d = vh * inv;
      worst = d > worst ? d : worst;
      if (vh > tolp_ * (Scalar(1) + std::fabs(hi_[id])) && d > best) {
        best = d;
        p = id;
        psg = 1;
        pviol = vh;
      }
    } else if (vl > 0) {
      const Scalar d = vl * inv;
      worst = d > worst ? d : worst;
      if (vl > tolp_ * (Scalar(1) + std::fabs(lo_[id])) && d > best) {
        best = d;
        p = id;
        psg = -1;
        pviol = vl;
      }
    } else if (!(vh <= 0 || vl <= 0)) {
      worst = kInf;  // NaN in z
    }
  }
  return worst;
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
typename KEEL_QP_CLS::Step KEEL_QP_CLS::giStep(int p, Scalar sg, Scalar viol, ResultType& res) {
  const int n = n_;
  computeV(p, sg, vp_);
  const Scalar vsq = detail::dot(vp_, vp_, n);
  Scalar mup = 0;
  for (;;) {
    const int m = m_;
    for (int s = 0; s < m; ++s) u_[s] = dotV(s, vp_, p);
    forwardRt(u_, e_);                     // e_ = ρ = R⁻ᵀVᵀv_p (new factor column)
    for (int s = 0; s < m; ++s) r_[s] = e_[s];
    backR(r_);                             // r = S⁻¹Vᵀv_p
    for (int k = 0; k < n; ++k) dz_[k] = -vp_[k];
    for (int s = 0; s < m; ++s) axpyV(dz_, r_[s], s);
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
      for (int s = 0; s < m; ++s) {
        r_[s] -= t2_[s];
        axpyV(dz_, -t2_[s], s);
      }
      d2 = detail::dot(dz_, dz_, n);
    }
    const bool dependent = m >= n || !(d2 > tau_ * vsq);
    const Scalar t1 = dependent ? kInf : viol / d2;
    Scalar rmax = 0;
    for (int s = 0; s < m; ++s) rmax = std::fabs(r_[s]) > rmax ? std::fabs(r_[s]) : rmax;
    const Scalar rtol = Scalar(64) * kEps * rmax;
    int k = -1;
    Scalar t2 = kInf;
    for (int s = 0; s < m; ++s)
      if (!seq_[s] && r_[s] > rtol) {
        const Scalar q = mu_[s] / r_[s];
        if (q < t2) {
          t2 = q;
          k = s;
        }
      }
    if (dependent && k < 0) {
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
      // Verify the certificate in z-space before claiming infeasibility: ‖Σ y_c a_c‖∞ must be
      // small against Σ |y_c|·‖a_c‖₂ (rounding of the combination). Otherwise the dual direction
      // is not trustworthy (ill-conditioned W) and the call reports a numerical failure.
      for (int i = 0; i < n; ++i) t2_[i] = 0;
      Scalar mag = 0;
      auto acc = [&](int id, Scalar y) {
        const int o = off_[id];
        for (int q = 0; q < nnz_[id]; ++q) t2_[idx_[o + q]] += y * val_[o + q];
        mag += std::fabs(y) * nrm_[id];
      };
      acc(p, sg * scale);
      for (int s = 0; s < m; ++s) acc(sid_[s], -ssg_[s] * r_[s] * scale);
      Scalar resid = 0;
      for (int i = 0; i < n; ++i) resid = std::fabs(t2_[i]) > resid ? std::fabs(t2_[i]) : resid;
#ifdef KEEL_QP_TRACE
      KEEL_QP_TRACE("certificate sigma %.3e resid %.3e mag %.3e\n", double(sigma), double(resid), double(mag));
#endif
      if (!(sigma < 0) || !(resid <= cert_tol_ * (Scalar(1) + mag))) return Step::kNumerical;
      return Step::kInfeasible;
    }
#ifdef KEEL_QP_TRACE
    KEEL_QP_TRACE("it %d p %d sg %+.0f viol %.3e m %d d2/v %.3e dep %d t1 %.3e t2 %.3e k %d(%d) rmax %.3e\n", iter_, p,
                  double(sg), double(viol), m, double(d2 / vsq), int(dependent), double(t1), double(t2), k,
                  k >= 0 ? sid_[k] : -1, double(rmax));
#endif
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
      break;
    }
    mu_[k] = 0;
    dropSlot(k);
    if (iter_ >= cap_) return Step::kCap;
  }
  zFromW();
  if (!detail::allFinite(z_, n)) return Step::kNumerical;
  return Step::kDone;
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
void KEEL_QP_CLS::finalize(const ProblemType& qp, const Scalar* z, int m, const std::int16_t* id,
                           const Scalar* sg, const Scalar* mu, ResultType& res) {
  const int n = n_, nd = nd_, neq = neq_, nin = nin_;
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
  Scalar viol = 0;
  for (int c = 0; c < nchecked_; ++c) {
    const int i = checked_[c];
    const Scalar ax = rowDot(i, z);
    const Scalar v = ax - hi_[i] > lo_[i] - ax ? ax - hi_[i] : lo_[i] - ax;
    viol = v > viol ? v : viol;
  }
  res.primal_residual = viol;
  // H z from the lower triangle of the dense block plus the diagonal block.
  Scalar* hz = t2_;  // scratch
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
  for (int k = 0; k < n; ++k) hz[k] += qp.g[k];
  for (int s = 0; s < m; ++s) {
    const int c = id[s];
    const Scalar y = sg[s] * mu[s];
    const int o = off_[c];
    for (int k = 0; k < nnz_[c]; ++k) hz[idx_[o + k]] += y * val_[o + k];
  }
  Scalar dr = 0;
  for (int k = 0; k < n; ++k) dr = std::fabs(hz[k]) > dr ? std::fabs(hz[k]) : dr;
  res.dual_residual = dr;
}

// ───────────────────────────── solve ─────────────────────────────

KEEL_QP_TPL
Status KEEL_QP_CLS::solve(const ProblemType& qp, const Settings& settings, ResultType& res) {
  iter_ = 0;
  m_ = 0;
  res.warm_started = false;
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
  const Scalar floor_tol = Scalar(64) * kEps;
  tolp_ = Scalar(settings.tol_primal) > floor_tol ? Scalar(settings.tol_primal) : floor_tol;
  tau_ = Scalar(4096) * kEps;
  cert_tol_ = Scalar(1e-9) > Scalar(1024) * kEps ? Scalar(1e-9) : Scalar(1024) * kEps;
  const Status st = setup(qp);
  if (st != Status::kOptimal) {
    clearResult(res);
    warm_valid_ = false;
    return res.status = st;
  }
  // Initial working set: the independent equalities as one block, then the warm-start guess.
  for (int k = 0; k < nk_; ++k) inW_[k] = -1;
  for (int s = 0; s < NMax; ++s) phys_[s] = static_cast<std::int16_t>(s);
  for (int i = 0; i < neq_; ++i) addInitial(i, Scalar(1), true);
  if (settings.warm_start && warm_valid_ && wn_ == n_ && wneq_ == neq_ && wnin_ == nin_) {
    res.warm_started = true;
    for (int s = 0; s < wm_; ++s) {
      const int id = wid_[s];
      if (id < neq_ || inW_[id] >= 0) continue;
      const Scalar sg = wsg_[s];
      if (sg > 0 ? !(hi_[id] < kInf) : !(lo_[id] > -kInf)) continue;
      addInitial(id, sg, false);
    }
  }
  resolve();
  bool refined = true;
  bworst_ = kInf;
  bm_ = -1;
  Status status = Status::kOptimal;
  bool use_best = false;
  bool done = false;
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
      if (!refined) {
        resolve();
        refined = true;
        done = false;
        continue;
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
    finalize(qp, bz_, bm_, bid_, bsg_, bmu_, res);
  } else {
    finalize(qp, z_, m_, sid_, ssg_, mu_, res);
  }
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
