// keel-codegen: URDF (+ robot spec) -> fixed-size straight-line C++ dynamics.
#include <cctype>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

#include "emit.hpp"
#include "model_builder.hpp"
#include "output.hpp"
#include "spec.hpp"
#include "urdf_reader.hpp"

namespace {

const char* kHelp =
    "usage: keel-codegen --urdf FILE [--spec FILE] [--name ROBOT] --out DIR\n"
    "       keel-codegen --urdf FILE [--spec FILE] [--name ROBOT] --check DIR\n"
    "       keel-codegen --help\n"
    "\n"
    "Generates <robot>_model.hpp, <robot>_dynamics.hpp and <robot>_dynamics.cpp (namespace\n"
    "keel::<robot>) from a URDF and an optional robot spec (format: models/README.md).\n"
    "  --out DIR    write the files (a temporary directory renamed into place; nothing is\n"
    "               written when the input is refused)\n"
    "  --check DIR  exit 1 and name the first differing file and line when DIR is stale\n"
    "  --name ROBOT namespace keel::ROBOT and file prefix (default: the spec's 'robot', else the\n"
    "               URDF robot name made an identifier)\n"
    "Without --spec: floating base at the root link, a frame at every link, URDF file order.\n"
    "Exit codes: 0 ok, 1 stale (--check), 2 refused input, 64 usage.\n";

}  // namespace

int main(int argc, char** argv) {
  std::string urdf, spec, out, check, name;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& dst) {
      if (i + 1 >= argc) {
        std::cerr << "keel-codegen: " << a << " needs a value\n" << kHelp;
        std::exit(64);
      }
      dst = argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << kHelp;
      return 0;
    } else if (a == "--urdf") {
      value(urdf);
    } else if (a == "--spec") {
      value(spec);
    } else if (a == "--name") {
      value(name);
    } else if (a == "--out") {
      value(out);
    } else if (a == "--check") {
      value(check);
    } else {
      std::cerr << "keel-codegen: unknown argument '" << a << "'\n" << kHelp;
      return 64;
    }
  }
  if (urdf.empty() || (out.empty() == check.empty())) {
    std::cerr << "keel-codegen: need --urdf and exactly one of --out / --check\n" << kHelp;
    return 64;
  }
  try {
    using namespace keel::codegen;
    const UrdfRobot robot = readUrdf(urdf);
    Spec s;
    if (!spec.empty()) s = readSpec(spec);
    if (!name.empty()) {
      bool ok = std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_';
      for (char ch : name) ok = ok && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_');
      if (!ok) throw Refusal("--name '" + name + "' is not a C++ identifier");
      s.robot = name;
    }
    const Model model = buildModel(robot, &s);
    const std::vector<GeneratedFile> files = generateAll(model);
    if (!check.empty()) {
      const std::string diff = checkAll(check, files);
      if (!diff.empty()) {
        std::cerr << "keel-codegen: stale: " << diff << "\n";
        return 1;
      }
      return 0;
    }
    writeAll(out, files);
    return 0;
  } catch (const keel::codegen::Refusal& e) {
    std::cerr << "keel-codegen: error: " << e.what() << "\n";
    return 2;
  }
}
