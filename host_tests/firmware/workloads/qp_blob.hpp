// Reader of WBC QP fixtures embedded as byte arrays (../shared/qp/FORMAT.md §2-3; the arrays are
// generated at build time by cmake/scripts/embed_qp_fixtures.cmake). Allocation-free: it walks
// the bytes with memcpy (no alignment or aliasing assumptions). All three targets are
// little-endian, as the files are.
#pragma once

#include <cstdint>
#include <cstring>

#include "keel/qp/types.hpp"

namespace keel::firmware {

/// Sequential reader over an embedded WBCQP02 instance blob.
class QpBlob {
 public:
  /// @param data the blob (header + records), @param size its length in bytes.
  QpBlob(const unsigned char* data, std::uint32_t size) : p_(data), end_(data + size) {
    ok_ = size >= 40 && std::memcmp(data, "WBCQP02", 8) == 0;
    if (ok_) {
      n_ = i32(data + 8);
      n_eq_ = i32(data + 12);
      n_in_ = i32(data + 16);
      p_ = data + 40;
    }
  }
  bool ok() const { return ok_; }
  int n() const { return n_; }
  int nEq() const { return n_eq_; }
  int nIn() const { return n_in_; }

  /// Reads the next record into the leading blocks of @p qp (zeroing the rest of the matrices).
  /// @return false on a size above capacity or a truncated blob.
  template <typename S, int N, int NE, int NI>
  bool next(keel::qp::Problem<S, N, NE, NI>& qp) {
    if (!ok_ || n_ > N || n_eq_ > NE || n_in_ > NI) return false;
    qp.n = n_;
    qp.n_eq = n_eq_;
    qp.n_in = n_in_;
    qp.H.setZero();
    qp.A_eq.setZero();
    qp.C.setZero();
    ok_ = csr(qp.H, n_) && vec(qp.g.data(), n_) && csr(qp.A_eq, n_eq_) && vec(qp.b_eq.data(), n_eq_) &&
          csr(qp.C, n_in_) && vec(qp.l.data(), n_in_) && vec(qp.u.data(), n_in_) && vec(qp.lb.data(), n_) &&
          vec(qp.ub.data(), n_);
    return ok_;
  }

  static std::int32_t i32(const unsigned char* q) {
    std::int32_t v;
    std::memcpy(&v, q, 4);
    return v;
  }
  static double f64(const unsigned char* q) {
    double v;
    std::memcpy(&v, q, 8);
    return v;
  }

 private:
  bool have(std::uint32_t bytes) const { return static_cast<std::uint32_t>(end_ - p_) >= bytes; }

  template <typename S>
  bool vec(S* out, int len) {
    if (!have(8u * static_cast<std::uint32_t>(len))) return false;
    for (int i = 0; i < len; ++i) out[i] = static_cast<S>(f64(p_ + 8 * i));
    p_ += 8 * len;
    return true;
  }

  /// CSR(M, rows): int32 rowptr[rows+1], int32 col[nnz], float64 val[nnz] -> dense M.
  template <typename Mat>
  bool csr(Mat& M, int rows) {
    if (!have(4u * static_cast<std::uint32_t>(rows + 1))) return false;
    const unsigned char* rowptr = p_;
    const std::int32_t nnz = i32(rowptr + 4 * rows);
    if (nnz < 0 || !have(4u * static_cast<std::uint32_t>(rows + 1) + 12u * static_cast<std::uint32_t>(nnz)))
      return false;
    const unsigned char* col = rowptr + 4 * (rows + 1);
    const unsigned char* val = col + 4 * nnz;
    for (int i = 0; i < rows; ++i) {
      const std::int32_t k0 = i32(rowptr + 4 * i), k1 = i32(rowptr + 4 * (i + 1));
      if (k0 < 0 || k1 < k0 || k1 > nnz) return false;
      for (std::int32_t k = k0; k < k1; ++k) {
        const std::int32_t j = i32(col + 4 * k);
        if (j < 0 || j >= M.cols()) return false;
        M(i, j) = static_cast<typename Mat::Scalar>(f64(val + 8 * k));
      }
    }
    p_ = val + 8 * nnz;
    return true;
  }

  const unsigned char* p_;
  const unsigned char* end_;
  bool ok_ = false;
  int n_ = 0, n_eq_ = 0, n_in_ = 0;
};

}  // namespace keel::firmware
