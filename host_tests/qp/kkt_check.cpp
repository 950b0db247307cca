#include "kkt_check.hpp"

#include <cmath>

namespace keel::qp::test {
namespace {
using LD = long double;
LD absl(LD x) { return x < 0 ? -x : x; }
}  // namespace

KktResiduals kktResiduals(const DenseQp& q, const std::vector<double>& z, const std::vector<double>& y_eq,
                          const std::vector<double>& y_in, const std::vector<double>& y_bnd) {
  const int n = q.n;
  KktResiduals k;
  LD ymax = 0;
  for (double y : y_eq) ymax = absl(y) > ymax ? absl(y) : ymax;
  for (double y : y_in) ymax = absl(y) > ymax ? absl(y) : ymax;
  for (double y : y_bnd) ymax = absl(y) > ymax ? absl(y) : ymax;
  std::vector<LD> r(n, 0), T(n, 0);
  for (int j = 0; j < n; ++j) {
    LD s = q.g[j], t = absl(q.g[j]);
    for (int c = 0; c < n; ++c) {
      const LD h = LD(q.H[j * n + c]) * LD(z[c]);
      s += h;
      t += absl(h);
    }
    s += y_bnd[j];
    t += absl(y_bnd[j]);
    r[j] = s;
    T[j] = t;
  }
  for (int i = 0; i < q.n_eq; ++i)
    for (int j = 0; j < n; ++j) {
      const LD a = LD(q.A_eq[i * n + j]) * LD(y_eq[i]);
      r[j] += a;
      T[j] += absl(a);
    }
  for (int i = 0; i < q.n_in; ++i)
    for (int j = 0; j < n; ++j) {
      const LD a = LD(q.C[i * n + j]) * LD(y_in[i]);
      r[j] += a;
      T[j] += absl(a);
    }
  LD tmax = 0;
  for (int j = 0; j < n; ++j) {
    k.stat_abs = absl(r[j]) > k.stat_abs ? absl(r[j]) : k.stat_abs;
    tmax = T[j] > tmax ? T[j] : tmax;
  }
  k.stat = k.stat_abs / (1 + tmax);
  // One row: value ax (long double), scale, sides, multiplier.
  auto row = [&](LD ax, LD mag, double lo, double hi, double y, bool eq) {
    LD viol = 0;
    if (ax - LD(hi) > viol) viol = ax - LD(hi);
    if (LD(lo) - ax > viol) viol = LD(lo) - ax;
    const LD bmag = std::isfinite(hi) ? absl(hi) : (std::isfinite(lo) ? absl(lo) : 0);
    const LD scale = 1 + bmag + mag;
    k.prim_abs = viol > k.prim_abs ? viol : k.prim_abs;
    k.prim = viol / scale > k.prim ? viol / scale : k.prim;
    if (eq || y == 0) return;
    LD wrong = 0, slack = 0;
    if (y > 0) {
      if (!std::isfinite(hi)) wrong = absl(y); else slack = LD(hi) - ax;
    } else {
      if (!std::isfinite(lo)) wrong = absl(y); else slack = ax - LD(lo);
    }
    k.dual = wrong / (1 + ymax) > k.dual ? wrong / (1 + ymax) : k.dual;
    const LD c = absl(y) * absl(slack) / ((1 + ymax) * scale);
    k.comp = c > k.comp ? c : k.comp;
  };
  auto dense = [&](const std::vector<double>& M, int i, LD& ax, LD& mag) {
    ax = 0;
    mag = 0;
    for (int j = 0; j < n; ++j) {
      const LD a = LD(M[i * n + j]) * LD(z[j]);
      ax += a;
      mag += absl(a);
    }
  };
  for (int i = 0; i < q.n_eq; ++i) {
    LD ax, mag;
    dense(q.A_eq, i, ax, mag);
    row(ax, mag, q.b_eq[i], q.b_eq[i], y_eq[i], true);
  }
  for (int i = 0; i < q.n_in; ++i) {
    LD ax, mag;
    dense(q.C, i, ax, mag);
    row(ax, mag, q.l[i], q.u[i], y_in[i], q.l[i] == q.u[i]);
  }
  for (int j = 0; j < n; ++j) row(z[j], absl(z[j]), q.lb[j], q.ub[j], y_bnd[j], q.lb[j] == q.ub[j]);
  return k;
}

Certificate checkCertificate(const DenseQp& q, const std::vector<double>& y_eq, const std::vector<double>& y_in,
                             const std::vector<double>& y_bnd) {
  const int n = q.n;
  Certificate c;
  std::vector<LD> r(n, 0);
  for (int j = 0; j < n; ++j) r[j] = y_bnd[j];
  for (int i = 0; i < q.n_eq; ++i)
    for (int j = 0; j < n; ++j) r[j] += LD(q.A_eq[i * n + j]) * LD(y_eq[i]);
  for (int i = 0; i < q.n_in; ++i)
    for (int j = 0; j < n; ++j) r[j] += LD(q.C[i * n + j]) * LD(y_in[i]);
  for (int j = 0; j < n; ++j) c.residual = absl(r[j]) > c.residual ? absl(r[j]) : c.residual;
  LD sigma = 0;
  auto side = [&](double y, double lo, double hi) {
    c.ymax = absl(y) > c.ymax ? absl(y) : c.ymax;
    if (y > 0) {
      if (std::isfinite(hi)) sigma += LD(hi) * y; else c.wrong_side = absl(y) > c.wrong_side ? absl(y) : c.wrong_side;
    } else if (y < 0) {
      if (std::isfinite(lo)) sigma += LD(lo) * y; else c.wrong_side = absl(y) > c.wrong_side ? absl(y) : c.wrong_side;
    }
  };
  for (int i = 0; i < q.n_eq; ++i) sigma += LD(q.b_eq[i]) * y_eq[i];
  for (int i = 0; i < q.n_in; ++i) side(y_in[i], q.l[i], q.u[i]);
  for (int j = 0; j < n; ++j) side(y_bnd[j], q.lb[j], q.ub[j]);
  c.sigma = sigma;
  return c;
}

}  // namespace keel::qp::test
