// keel-codegen as a program: --help, determinism, --check (staleness of the committed
// generated/ code), and one test per refusal (exit code, message, nothing written).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {
namespace fs = std::filesystem;

struct RunResult {
  int code;
  std::string out;
};

RunResult run(const std::string& args) {
  const std::string cmd = std::string(KEEL_CODEGEN_EXE) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (p && fgets(buf.data(), int(buf.size()), p)) out += buf.data();
  const int status = p ? pclose(p) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path tmpDir(const std::string& name) {
  const fs::path d = fs::path(KEEL_TEST_TMP_DIR) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

const std::string kG1 = std::string(KEEL_MODELS_DIR) + "/g1_29dof.urdf";
const std::string kTron1 = std::string(KEEL_MODELS_DIR) + "/pointfoot_PF_TRON1A.urdf";
const std::string kG1Spec = std::string(KEEL_SOURCE_DIR) + "/models/g1/g1.spec";
const std::string kTron1Spec = std::string(KEEL_SOURCE_DIR) + "/models/tron1/tron1.spec";

TEST(Codegen, Help) {
  const RunResult r = run("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("--check DIR"), std::string::npos);
  EXPECT_EQ(run("--bogus").code, 64);
}

TEST(Codegen, CommittedG1IsNotStale) {
  const RunResult r = run("--urdf " + kG1 + " --spec " + kG1Spec + " --check " + KEEL_SOURCE_DIR "/generated/g1");
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST(Codegen, CommittedTron1IsNotStale) {
  const RunResult r = run("--urdf " + kTron1 + " --spec " + kTron1Spec + " --check " + KEEL_SOURCE_DIR "/generated/tron1");
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST(Codegen, CheckNamesTheFirstDifferingFileAndLine) {
  const fs::path d = tmpDir("stale");
  ASSERT_EQ(run("--urdf " + kTron1 + " --spec " + kTron1Spec + " --out " + (d / "tron1").string()).code, 0);
  // Edit line 3 of the model header.
  const fs::path f = d / "tron1" / "tron1_model.hpp";
  std::string text = readFile(f);
  std::size_t pos = 0;
  for (int i = 0; i < 2; ++i) pos = text.find('\n', pos) + 1;
  text.insert(pos, "// edited\n");
  std::ofstream(f, std::ios::binary) << text;
  const RunResult r = run("--urdf " + kTron1 + " --spec " + kTron1Spec + " --check " + (d / "tron1").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("tron1_model.hpp:3:"), std::string::npos) << r.out;
  fs::remove(d / "tron1" / "tron1_dynamics.cpp");
  fs::remove(f);
  const RunResult r2 = run("--urdf " + kTron1 + " --spec " + kTron1Spec + " --check " + (d / "tron1").string());
  EXPECT_EQ(r2.code, 1);
  EXPECT_NE(r2.out.find("missing"), std::string::npos) << r2.out;
}

TEST(Codegen, OutputIsByteIdenticalRunToRun) {
  const fs::path d = tmpDir("determinism");
  ASSERT_EQ(run("--urdf " + kG1 + " --spec " + kG1Spec + " --out " + (d / "a").string()).code, 0);
  ASSERT_EQ(run("--urdf " + kG1 + " --spec " + kG1Spec + " --out " + (d / "b").string()).code, 0);
  int n = 0;
  for (const auto& e : fs::directory_iterator(d / "a")) {
    EXPECT_EQ(readFile(e.path()), readFile(d / "b" / e.path().filename())) << e.path();
    ++n;
  }
  EXPECT_EQ(n, 3);
  // Regenerating over an existing directory replaces it.
  ASSERT_EQ(run("--urdf " + kG1 + " --spec " + kG1Spec + " --out " + (d / "a").string()).code, 0);
  EXPECT_EQ(readFile(d / "a" / "g1_model.hpp"), readFile(d / "b" / "g1_model.hpp"));
}

// ---- refusals ----

const char* kLinkA = R"(<link name="a"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>)";

std::string link(const std::string& name, const std::string& inertial = "") {
  if (!inertial.empty()) return "<link name=\"" + name + "\">" + inertial + "</link>";
  return "<link name=\"" + name +
         "\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>";
}
std::string joint(const std::string& name, const std::string& type, const std::string& parent, const std::string& child,
                  const std::string& extra = "<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/>" + extra + "</joint>";
}

/// Writes `urdf` (and optionally a spec), runs --out into a fresh directory and checks the
/// refusal: exit code 2, `expect` in the message, the file named, no output directory.
void expectRefusal(const std::string& test, const std::string& urdf, const std::string& expect,
                   const std::string& spec = "", bool message_names_urdf = false) {
  const fs::path d = tmpDir("refuse_" + test);
  const fs::path u = d / (test + ".urdf");
  std::ofstream(u) << urdf;
  std::string args = "--urdf " + u.string();
  fs::path named = u;
  if (!spec.empty()) {
    const fs::path s = d / (test + ".spec");
    std::ofstream(s) << spec;
    args += " --spec " + s.string();
    if (!message_names_urdf) named = s;
  }
  const fs::path out = d / "out";
  const RunResult r = run(args + " --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(expect), std::string::npos) << "message: " << r.out;
  EXPECT_NE(r.out.find(named.string()), std::string::npos) << "the message must name the file: " << r.out;
  EXPECT_FALSE(fs::exists(out)) << "nothing may be written on a refusal";
  int entries = 0;
  for (const auto& e : fs::directory_iterator(d)) entries += e.path().filename().string()[0] == '.';
  EXPECT_EQ(entries, 0) << "no temporary directory left behind";
}

std::string robot(const std::string& body) { return "<robot name=\"t\">" + body + "</robot>"; }

TEST(CodegenRefuses, MalformedXml) {
  expectRefusal("malformed", "<robot name=\"t\"><link name=\"a\"></robot>", "malformed XML at line 1");
}
TEST(CodegenRefuses, NoRoot) {
  expectRefusal("noroot", robot(link("a") + link("b") + joint("j1", "revolute", "a", "b") + joint("j2", "revolute", "b", "a")),
                "no root link");
}
TEST(CodegenRefuses, SeveralRoots) {
  expectRefusal("roots", robot(link("a") + link("b") + link("c") + joint("j1", "revolute", "a", "b")),
                "several root links (a, c)");
}
TEST(CodegenRefuses, Loop) {
  expectRefusal("loop",
                robot(link("a") + link("b") + link("c") + joint("j1", "revolute", "a", "b") +
                      joint("j2", "revolute", "a", "c") + joint("j3", "revolute", "b", "c")),
                "<joint name=\"j3\">: link 'c' is already the child of joint 'j2': the kinematic graph has a loop");
}
TEST(CodegenRefuses, FloatingJoint) {
  expectRefusal("floating", robot(link("a") + link("b") + joint("j", "floating", "a", "b", "")),
                "<joint name=\"j\">: joint type 'floating' is not supported");
}
TEST(CodegenRefuses, PlanarJoint) {
  expectRefusal("planar", robot(link("a") + link("b") + joint("j", "planar", "a", "b")),
                "<joint name=\"j\">: joint type 'planar' is not supported");
}
TEST(CodegenRefuses, MimicJoint) {
  expectRefusal("mimic",
                robot(link("a") + link("b") + link("c") + joint("j1", "revolute", "a", "b") +
                      joint("j2", "revolute", "b", "c",
                            "<axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/><mimic joint=\"j1\"/>")),
                "<joint name=\"j2\">: mimic joints are not supported");
}
TEST(CodegenRefuses, ZeroAxis) {
  expectRefusal("zeroaxis",
                robot(link("a") + link("b") +
                      joint("j", "revolute", "a", "b", "<axis xyz=\"0 0 0\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>")),
                "<joint name=\"j\">: the axis of a moving joint is zero");
}
TEST(CodegenRefuses, NonFiniteAxis) {
  expectRefusal("nanaxis",
                robot(link("a") + link("b") +
                      joint("j", "prismatic", "a", "b", "<axis xyz=\"nan 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/>")),
                "<joint name=\"j\">: the axis of a moving joint is not finite");
}
TEST(CodegenRefuses, NonPositiveMass) {
  expectRefusal("mass",
                robot(link("a") +
                      link("b", "<inertial><mass value=\"0\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>") +
                      joint("j", "revolute", "a", "b")),
                "<link name=\"b\"> <inertial>: a moving body needs a positive mass");
}
TEST(CodegenRefuses, InertiaNotPositiveDefinite) {
  expectRefusal("notpd",
                robot(link("a") +
                      link("b", "<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0.02\" ixz=\"0\" iyz=\"0\"/></inertial>") +
                      joint("j", "revolute", "a", "b")),
                "<link name=\"b\"> <inertial>: the inertia tensor is not positive definite");
}
TEST(CodegenRefuses, InertiaViolatesTriangleInequality) {
  expectRefusal("triangle",
                robot(link("a") +
                      link("b", "<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.05\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>") +
                      joint("j", "revolute", "a", "b")),
                "<link name=\"b\"> <inertial>: the principal moments violate the triangle inequality");
}
// A fixed base's own <inertial> is unused by the dynamics but still checked (fuzzer finding,
// host_tests/fuzz/README.md): a zero placeholder is accepted, a non-physical one refused.
TEST(CodegenRefuses, FixedBaseInertiaViolatesTriangleInequality) {
  expectRefusal("basetriangle",
                robot(link("a", "<inertial><mass value=\"2\"/><inertia ixx=\"0.02\" iyy=\"0.025\" izz=\"1.03\" ixy=\"0.001\" ixz=\"0\" iyz=\"0\"/></inertial>") +
                      link("b", "<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>") +
                      joint("j", "revolute", "a", "b")),
                "<link name=\"a\"> <inertial> (welded to the fixed base, unused): the principal moments violate the triangle inequality",
                "robot t\nbase fixed a\n", true);
}
TEST(CodegenRefuses, FixedBaseNegativeMass) {
  expectRefusal("basemass",
                robot(link("a", "<inertial><mass value=\"-1\"/><inertia ixx=\"0\" iyy=\"0\" izz=\"0\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>") +
                      link("b", "<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>") +
                      joint("j", "revolute", "a", "b")),
                "<link name=\"a\"> <inertial> (welded to the fixed base, unused): the mass must be finite and non-negative",
                "robot t\nbase fixed a\n", true);
}
TEST(Codegen, FixedBaseZeroInertialPlaceholderIsAccepted) {
  const fs::path d = tmpDir("base_placeholder");
  std::ofstream(d / "p.urdf") << robot(
      link("a", "<inertial><mass value=\"0\"/><inertia ixx=\"0\" iyy=\"0\" izz=\"0\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>") +
      link("b") + joint("j", "revolute", "a", "b"));
  std::ofstream(d / "p.spec") << "robot t\nbase fixed a\n";
  const RunResult r = run("--urdf " + (d / "p.urdf").string() + " --spec " + (d / "p.spec").string() + " --out " +
                          (d / "out").string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::exists(d / "out" / "t_dynamics.cpp")) << r.out;
}
TEST(CodegenRefuses, SpecUnknownLink) {
  expectRefusal("speclink", robot(link("a") + link("b") + joint("j", "revolute", "a", "b")),
                ":2: frame 'tool': unknown link 'c'", "robot t\nframe tool c 0 0 0\n");
}
TEST(CodegenRefuses, SpecUnknownFrameKeywordAndJoint) {
  expectRefusal("specjoint", robot(link("a") + link("b") + joint("j", "revolute", "a", "b")),
                ":1: joint: unknown joint 'k'", "joint k 0.1\n");
  expectRefusal("specbase", robot(link("a") + link("b") + joint("j", "revolute", "a", "b")),
                ":1: base: unknown link 'z'", "base floating z\n");
  expectRefusal("speckeyword", robot(link("a") + link("b") + joint("j", "revolute", "a", "b")),
                ":1: unknown keyword 'frames'", "frames tool a 0 0 0\n");
}

}  // namespace
