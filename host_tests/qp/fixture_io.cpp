#include "fixture_io.hpp"

#include <cstdint>
#include <cstdio>
#include <cstring>

namespace keel::qp::test {
namespace {

struct Cursor {
  std::vector<unsigned char> buf;
  std::size_t pos = 0;
  bool ok = true;
  template <typename T>
  T get() {
    T v{};
    if (pos + sizeof(T) > buf.size()) {
      ok = false;
      return v;
    }
    std::memcpy(&v, buf.data() + pos, sizeof(T));
    pos += sizeof(T);
    return v;
  }
};

bool slurp(const std::string& path, std::vector<unsigned char>& buf, std::string* err) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) {
    if (err) *err = path + ": cannot open";
    return false;
  }
  std::fseek(f, 0, SEEK_END);
  const long size = std::ftell(f);
  std::fseek(f, 0, SEEK_SET);
  buf.resize(static_cast<std::size_t>(size));
  const std::size_t got = size > 0 ? std::fread(buf.data(), 1, buf.size(), f) : 0;
  std::fclose(f);
  if (got != buf.size()) {
    if (err) *err = path + ": short read";
    return false;
  }
  return true;
}

// CSR(M, rows) -> dense row-major rows×n.
bool readCsr(Cursor& c, int rows, int n, std::vector<double>& M) {
  M.assign(static_cast<std::size_t>(rows) * n, 0.0);
  std::vector<std::int32_t> rp(rows + 1);
  for (auto& x : rp) x = c.get<std::int32_t>();
  if (!c.ok || rp[0] != 0) return false;
  const int nnz = rp[rows];
  std::vector<std::int32_t> col(nnz);
  for (auto& x : col) x = c.get<std::int32_t>();
  for (int i = 0; i < rows; ++i)
    for (int k = rp[i]; k < rp[i + 1]; ++k) {
      const double v = c.get<double>();
      if (col[k] < 0 || col[k] >= n) return false;
      M[static_cast<std::size_t>(i) * n + col[k]] = v;
    }
  return c.ok;
}

void readVec(Cursor& c, int k, std::vector<double>& v) {
  v.resize(k);
  for (auto& x : v) x = c.get<double>();
}

}  // namespace

bool readInstances(const std::string& path, InstanceFile& out, std::string* err) {
  Cursor c;
  if (!slurp(path, c.buf, err)) return false;
  char magic[8] = {};
  if (c.buf.size() >= 8) std::memcpy(magic, c.buf.data(), 8);
  c.pos = 8;
  if (c.buf.size() < 8 || std::memcmp(magic, "WBCQP02", 8) != 0) {
    if (err) *err = path + ": not a WBCQP02 file";
    return false;
  }
  out.n = c.get<std::int32_t>();
  out.n_eq = c.get<std::int32_t>();
  out.n_in = c.get<std::int32_t>();
  const int ninst = c.get<std::int32_t>();
  out.variant = c.get<std::int32_t>();
  out.family = c.get<std::int32_t>();
  c.get<std::int32_t>();
  c.get<std::int32_t>();
  out.qps.clear();
  out.qps.resize(ninst);
  for (int k = 0; k < ninst; ++k) {
    DenseQp& q = out.qps[k];
    q.n = out.n;
    q.n_eq = out.n_eq;
    q.n_in = out.n_in;
    bool ok = readCsr(c, q.n, q.n, q.H);
    readVec(c, q.n, q.g);
    ok = ok && readCsr(c, q.n_eq, q.n, q.A_eq);
    readVec(c, q.n_eq, q.b_eq);
    ok = ok && readCsr(c, q.n_in, q.n, q.C);
    readVec(c, q.n_in, q.l);
    readVec(c, q.n_in, q.u);
    readVec(c, q.n, q.lb);
    readVec(c, q.n, q.ub);
    if (!ok || !c.ok) {
      if (err) *err = path + ": corrupt record " + std::to_string(k) + " at byte " + std::to_string(c.pos);
      return false;
    }
  }
  return true;
}

bool readRefs(const std::string& path, RefFile& out, std::string* err) {
  Cursor c;
  if (!slurp(path, c.buf, err)) return false;
  char magic[8] = {};
  if (c.buf.size() >= 8) std::memcpy(magic, c.buf.data(), 8);
  c.pos = 8;
  if (c.buf.size() < 8 || std::memcmp(magic, "WBCREF1", 8) != 0) {
    if (err) *err = path + ": not a WBCREF1 file";
    return false;
  }
  out.n = c.get<std::int32_t>();
  out.n_eq = c.get<std::int32_t>();
  out.n_in = c.get<std::int32_t>();
  const int ninst = c.get<std::int32_t>();
  out.recs.assign(ninst, RefRecord{});
  for (auto& r : out.recs) {
    readVec(c, out.n, r.z);
    readVec(c, out.n_eq, r.y_eq);
    readVec(c, out.n_in, r.y_in);
    readVec(c, out.n, r.y_bnd);
    r.obj = c.get<double>();
    r.kkt_stat = c.get<double>();
    r.kkt_prim = c.get<double>();
    r.kkt_dual = c.get<double>();
    r.agree = c.get<double>();
  }
  if (!c.ok) {
    if (err) *err = path + ": truncated";
    return false;
  }
  return true;
}

bool writeRefs(const std::string& path, const RefFile& refs, std::string* err) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    if (err) *err = path + ": cannot write";
    return false;
  }
  const char magic[8] = {'W', 'B', 'C', 'R', 'E', 'F', '1', '\0'};
  std::fwrite(magic, 1, 8, f);
  const std::int32_t hdr[4] = {refs.n, refs.n_eq, refs.n_in, static_cast<std::int32_t>(refs.recs.size())};
  std::fwrite(hdr, sizeof(std::int32_t), 4, f);
  for (const auto& r : refs.recs) {
    std::fwrite(r.z.data(), sizeof(double), r.z.size(), f);
    std::fwrite(r.y_eq.data(), sizeof(double), r.y_eq.size(), f);
    std::fwrite(r.y_in.data(), sizeof(double), r.y_in.size(), f);
    std::fwrite(r.y_bnd.data(), sizeof(double), r.y_bnd.size(), f);
    const double tail[5] = {r.obj, r.kkt_stat, r.kkt_prim, r.kkt_dual, r.agree};
    std::fwrite(tail, sizeof(double), 5, f);
  }
  const bool ok = std::fclose(f) == 0;
  if (!ok && err) *err = path + ": write failed";
  return ok;
}

}  // namespace keel::qp::test
