#include "qp_case_io.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace keel::qp::test {

namespace {
bool readVec(std::istringstream& ls, std::vector<double>& v, std::size_t len) {
  v.clear();
  std::string tok;
  while (ls >> tok) {
    char* end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);
    if (end == tok.c_str() || *end != '\0') return false;
    v.push_back(x);
  }
  return v.size() == len;
}
}  // namespace

bool readCase(const std::string& path, QpCase& out, std::string* err) {
  std::ifstream f(path);
  if (!f) {
    if (err) *err = "cannot open " + path;
    return false;
  }
  out = QpCase{};
  DenseQp& q = out.qp;
  std::string line;
  bool sizes = false, warm = false, end = false;
  while (std::getline(f, line)) {
    std::istringstream ls(line);
    std::string key;
    if (!(ls >> key) || key[0] == '#') continue;
    bool ok = true;
    const std::size_t n = q.n, ne = q.n_eq, ni = q.n_in;
    if (key == "keel-qp-case") {
      int v = 0;
      ok = (ls >> v) && v == 1;
    } else if (key == "sizes") {
      ok = bool(ls >> q.n >> q.n_eq >> q.n_in) && q.n > 0 && q.n_eq >= 0 && q.n_in >= 0;
      sizes = ok;
    } else if (key == "max_iter") {
      ok = bool(ls >> out.max_iter);
    } else if (key == "warm") {
      int w = 0;
      ok = bool(ls >> w);
      warm = w != 0;
    } else if (!sizes) {
      ok = false;
    } else if (key == "H") {
      ok = readVec(ls, q.H, n * n);
    } else if (key == "g") {
      ok = readVec(ls, q.g, n);
    } else if (key == "g_warm") {
      ok = readVec(ls, out.g_warm, n);
    } else if (key == "A_eq") {
      ok = readVec(ls, q.A_eq, ne * n);
    } else if (key == "b_eq") {
      ok = readVec(ls, q.b_eq, ne);
    } else if (key == "C") {
      ok = readVec(ls, q.C, ni * n);
    } else if (key == "l") {
      ok = readVec(ls, q.l, ni);
    } else if (key == "u") {
      ok = readVec(ls, q.u, ni);
    } else if (key == "lb") {
      ok = readVec(ls, q.lb, n);
    } else if (key == "ub") {
      ok = readVec(ls, q.ub, n);
    } else if (key == "z_target") {
      ok = readVec(ls, out.z_target, n);
    } else if (key == "end") {
      end = true;
      break;
    } else {
      ok = false;
    }
    if (!ok) {
      if (err) *err = path + ": bad line '" + line.substr(0, 60) + "'";
      return false;
    }
  }
  const std::size_t n = q.n;
  if (!end || q.H.size() != n * n || q.g.size() != n || q.lb.size() != n || q.ub.size() != n ||
      q.A_eq.size() != n * q.n_eq || q.b_eq.size() != std::size_t(q.n_eq) || q.C.size() != n * q.n_in ||
      q.l.size() != std::size_t(q.n_in) || q.u.size() != std::size_t(q.n_in) || warm != !out.g_warm.empty()) {
    if (err) *err = path + ": incomplete case";
    return false;
  }
  return true;
}

}  // namespace keel::qp::test
