// libFuzzer target: the generator (codegen/src) on mutated URDFs and robot specs.
//
// Input: URDF bytes, optionally followed by the line "#--spec--" and robot-spec bytes
// (models/README.md). The generator runs in-process exactly as keel-codegen's main() does:
// readUrdf → readSpec → buildModel → generateAll. Contract checked here:
//   * it returns, or throws keel::codegen::Refusal with a non-empty message; any other
//     exception, a crash, an ASan/UBSan report or a hang (libFuzzer -timeout) is a finding;
//   * when it returns: exactly the three files <robot>_model.hpp, <robot>_dynamics.hpp,
//     <robot>_dynamics.cpp, each non-empty and complete (the .cpp ends with the namespace's
//     closing brace line), with no "nan"/"inf" literal in the code.
// Accepted inputs are copied to $KEEL_FUZZ_ACCEPTED_DIR (when set) as <hash>.urdf / <hash>.spec:
// host_tests/fuzz/CMakeLists.txt (KEEL_FUZZ_REPLAY_DIR) builds each of them with keel_add_robot()
// and its Simbody parity test (README.md in this folder).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <string>

#include "emit.hpp"
#include "model_builder.hpp"
#include "spec.hpp"
#include "urdf_reader.hpp"

namespace {

std::string tmpPath(const char* ext) {
  return "/tmp/keel_fuzz_codegen_" + std::to_string(getpid()) + ext;
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

bool hasNonFiniteLiteral(const std::string& text) {
  // a number printed from NaN/Inf: "nan", "inf" as a whole token outside // comments
  std::string code;
  for (size_t b = 0; b < text.size();) {
    size_t e = text.find('\n', b);
    if (e == std::string::npos) e = text.size();
    const std::string line = text.substr(b, e - b);
    code += line.substr(0, line.find("//")) + "\n";
    b = e + 1;
  }
  for (const char* bad : {"nan", "inf"}) {
    for (size_t p = code.find(bad); p != std::string::npos; p = code.find(bad, p + 1)) {
      const bool left = p == 0 || !(std::isalnum(static_cast<unsigned char>(code[p - 1])) || code[p - 1] == '_');
      const size_t e = p + 3;
      const bool right = e >= code.size() || !(std::isalnum(static_cast<unsigned char>(code[e])) || code[e] == '_');
      if (left && right) return true;
    }
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 64 * 1024) return -1;  // not interesting, and keeps each run short
  const std::string input(reinterpret_cast<const char*>(data), size);
  const std::string sep = "#--spec--\n";
  const size_t cut = input.find(sep);
  const std::string urdf_text = cut == std::string::npos ? input : input.substr(0, cut);
  const bool has_spec = cut != std::string::npos;
  const std::string spec_text = has_spec ? input.substr(cut + sep.size()) : std::string();
  const std::string urdf_path = tmpPath(".urdf"), spec_path = tmpPath(".spec");
  writeFile(urdf_path, urdf_text);
  if (has_spec) writeFile(spec_path, spec_text);
  using namespace keel::codegen;
  std::vector<GeneratedFile> files;
  std::string robot;
  try {
    const UrdfRobot r = readUrdf(urdf_path);
    Spec s;
    if (has_spec) s = readSpec(spec_path);
    const Model model = buildModel(r, &s);
    files = generateAll(model);
    robot = model.name;
  } catch (const Refusal& e) {
    if (std::string(e.what()).empty()) {
      std::fprintf(stderr, "refusal without a message\n");
      std::abort();
    }
    return 0;
  }
  // accepted: the output must be complete
  bool ok = files.size() == 3;
  for (const GeneratedFile& f : files) {
    ok = ok && !f.text.empty() && !hasNonFiniteLiteral(f.text);
    ok = ok && (endsWith(f.name, "_model.hpp") || endsWith(f.name, "_dynamics.hpp") ||
                endsWith(f.name, "_dynamics.cpp"));
    if (endsWith(f.name, "_dynamics.cpp")) ok = ok && endsWith(f.text, "}  // namespace keel::" + robot + "\n");
  }
  if (!ok) {
    std::fprintf(stderr, "accepted input produced incomplete or non-finite output (%zu files)\n", files.size());
    for (const GeneratedFile& f : files) std::fprintf(stderr, "  %s: %zu bytes\n", f.name.c_str(), f.text.size());
    std::abort();
  }
  if (const char* dir = std::getenv("KEEL_FUZZ_ACCEPTED_DIR")) {
    const std::string h = std::to_string(std::hash<std::string>{}(input));
    writeFile(std::string(dir) + "/" + h + ".urdf", urdf_text);
    if (has_spec) writeFile(std::string(dir) + "/" + h + ".spec", spec_text);
  }
  return 0;
}
