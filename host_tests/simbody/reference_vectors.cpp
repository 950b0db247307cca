// keel-reference-vectors-<robot>: writes N random states and the Simbody reference outputs at
// each, in Keel's convention, to a little-endian binary file, for cross-target tests of the
// generated dynamics (aarch64, Cortex-M7) that cannot run Simbody. Layout: README.md in this
// folder ("Reference vectors").
//
//   keel-reference-vectors-<robot> --out FILE [--states N] [--seed S]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "cli_number.hpp"
#include "keel_simbody/parity_sweep.hpp"

namespace {

void put(std::ofstream& o, const Eigen::MatrixXd& x) {
  // Row-major, doubles.
  for (int r = 0; r < x.rows(); ++r)
    for (int c = 0; c < x.cols(); ++c) {
      const double d = x(r, c);
      o.write(reinterpret_cast<const char*>(&d), sizeof d);
    }
}

void putU32(std::ofstream& o, std::uint32_t x) { o.write(reinterpret_cast<const char*>(&x), sizeof x); }

}  // namespace

int main(int argc, char** argv) {
  using namespace keel::simbody;
  namespace robot = KEEL_ROBOT_NS;
  std::string out;
  int n = 100;
  std::uint64_t seed = 20261214;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc) out = argv[++i];
    else if (!std::strcmp(argv[i], "--states") && i + 1 < argc) {
      if (!keel::test::wholeArg(argv[0], "--states", argv[++i], 1, 10000000, n)) return 2;
    } else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) {
      long s = 0;
      if (!keel::test::wholeArg(argv[0], "--seed", argv[++i], 0, 2147483647, s)) return 2;
      seed = static_cast<std::uint64_t>(s);
    }
    else {
      std::printf("usage: %s --out FILE [--states N] [--seed S]\n", argv[0]);
      return 2;
    }
  }
  if (out.empty()) {
    std::printf("--out FILE is required\n");
    return 2;
  }
  UrdfSimbodyModel model(KEEL_ROBOT_URDF, generatedModelOptions());
  model.finalize();
  SimbodyReference ref(model, generatedOpFrames(model), generatedArmature());
  VecX lo, hi;
  jointLimits(model, &lo, &hi);
  std::mt19937_64 rng(seed);
  std::ofstream o(out, std::ios::binary);
  o.write("KEELREF1", 8);
  putU32(o, 1);  // version
  putU32(o, robot::kNq);
  putU32(o, robot::kNv);
  putU32(o, robot::kNj);
  putU32(o, robot::OpFrame::kCount);
  putU32(o, static_cast<std::uint32_t>(n));
  Reference r;
  for (int k = 0; k < n; ++k) {
    const RandomState x = randomState(rng, robot::kFloatingBase, lo, hi);
    ref.compute(x.q, x.v, &r);
    put(o, x.q);
    put(o, x.v);
    put(o, x.a);
    put(o, ref.rnea(x.q, x.v, x.a));
    put(o, r.M);
    put(o, r.h);
    put(o, r.g);
    for (int f = 0; f < robot::OpFrame::kCount; ++f) {
      put(o, r.p_WF[f]);
      put(o, r.R_WF[f]);
      put(o, r.J[f]);
      put(o, r.Jdot_v[f]);
    }
    put(o, r.com);
    put(o, r.Jcom);
    put(o, r.Jcom_dot_v);
    put(o, r.Ag);
    put(o, r.Ag_dot_v);
    put(o, r.Ag * x.v);
  }
  if (!o) {
    std::printf("writing %s failed\n", out.c_str());
    return 1;
  }
  std::printf("wrote %d %s reference states to %s\n", n, KEEL_ROBOT_NAME, out.c_str());
  return 0;
}
