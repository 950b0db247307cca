#include <cmath>
#include <cstdio>

#include "emit.hpp"

namespace keel::codegen {

std::string dbl(double x) {
  if (x == 0) return "0.0";  // also folds -0.0
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string lit(double x) { return "S(" + dbl(x) + ")"; }

std::string Code::sum(const std::vector<std::string>& terms) {
  std::string s;
  for (const std::string& t : terms) {
    if (t.empty()) continue;
    if (s.empty()) {
      s = t;
    } else if (t[0] == '-') {
      s += " - " + t.substr(1);
    } else {
      s += " + " + t;
    }
  }
  return s;
}

void Code::def(const std::string& type, const std::string& name, const std::vector<std::string>& terms) {
  const std::string s = sum(terms);
  if (s.empty()) {
    zeros.insert(name);
    return;
  }
  line("const " + type + " " + name + " = " + s + ";");
}

std::string Code::cross(const std::string& a, const std::string& b) const {
  if (a.empty() || b.empty() || isZero(a) || isZero(b)) return "";
  return a + ".cross(" + b + ")";
}

std::string Code::scale(const std::string& a, const std::string& k) const {
  if (a.empty() || isZero(a)) return "";
  return a + " * " + k;
}

std::string Code::dot(const std::string& a, const std::string& b) const {
  if (a.empty() || b.empty() || isZero(a) || isZero(b)) return "";
  return a + ".dot(" + b + ")";
}

std::string Code::colComb(const std::string& M, const Vec3& w) const {
  if (isZero(M)) return "";
  std::vector<std::string> t;
  for (int k = 0; k < 3; ++k) {
    if (w[k] == 0) continue;
    const std::string col = M + ".col(" + std::to_string(k) + ")";
    if (w[k] == 1) t.push_back(col);
    else if (w[k] == -1) t.push_back("-" + col);
    else t.push_back(col + " * " + lit(w[k]));
  }
  const std::string s = sum(t);
  return s.empty() ? "" : "(" + s + ")";
}

std::string bname(const Model& m, int b) { return m.bodies[b].link; }
std::string jname(const Model& m, int b) { return m.joints[m.bodies[b].joint].name; }
std::string atV(const Model& m, const std::string& array, int b) { return array + "[" + std::to_string(m.vOf(b)) + "]"; }
std::string swName(const Model& m, int b) { return atV(m, "Sw", b); }
std::string svName(const Model& m, int b) { return atV(m, "Sv", b); }

void Code::rolledLoop(int lo, int hi, const std::function<void()>& body) {
  line("#pragma GCC unroll 1");
  line("for (int Lj = " + std::to_string(lo) + "; Lj < " + std::to_string(hi) + "; ++Lj) {");
  const std::string outer = indent;
  indent = outer + "  ";
  body();
  indent = outer;
  line("}");
}

void Code::assign(const std::string& name, const std::vector<std::string>& terms) {
  const std::string s = sum(terms);
  if (s.empty()) {
    zeros.insert(name);
    return;
  }
  line(name + " = " + s + ";");
}

}  // namespace keel::codegen
