// Replay harness of a Keel firmware image: runs a compiled-in workload (a recorded sequence of
// ticks), hashes its outputs bit for bit, prints a few values and the cost counters, and exits
// with the workload's status. The same sources build for the host, aarch64 and Cortex-M7, and
// CTest compares the `value` and `hash` lines of a target run with the host run.
//
// Output (one record per line, space separated):
//   replay <image> <platform>
//   value <label> <ieee-bits-hex> <decimal>          compared across targets: bitwise
//   hash <channel> <fnv1a64-hex> <doubles-hashed>     compared across targets: bitwise
//   near <label> <ieee-bits-hex> <decimal>           compared within a few ulps (values that go
//                                                    through libm's sin/cos/atan2: newlib and glibc
//                                                    differ by 1 ulp on a few % of arguments)
//   close <label> <ieee-bits-hex> <decimal>          compared within CLOSE_ULPS (default 4096 ulp,
//                                                    9.1e-13 relative): sums over outputs of code
//                                                    that calls libm (generated dynamics)
//   info <channel> <fnv1a64-hex> <doubles-hashed>     printed, not compared (same reason)
//   note <label> <ieee-bits-hex> <decimal>           printed, never compared (e.g. a float build's
//                                                    error against the recorded double torques)
//   cost <ticks> total=<n> max=<n> min=<n> unit=<instructions|ns>   per measured tick
//   tick <k> <n>                                      cost of tick k (first kMaxTickLog ticks)
//   cycles total=<n>                                  DWT CYCCNT (0 under QEMU)
//   stack <bytes>                                     painted-stack high-water mark (M7)
//   status <int>
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace keel::firmware {

/// Collects output hashes and cost counters for one image run. No allocation.
class Replay {
 public:
  static constexpr int kMaxChannels = 6;
  static constexpr int kMaxTickLog = 32;

  explicit Replay(const char* image_name);

  /// Mix @p n doubles into hash channel @p channel (FNV-1a 64 over each IEEE bit pattern,
  /// least-significant byte first, so the hash does not depend on the target's byte order).
  void hash(const char* channel, const double* x, int n);
  /// Mix a fixed-size Eigen expression, coefficient by coefficient in column-major order.
  template <typename Derived>
  void hash(const char* channel, const Eigen::MatrixBase<Derived>& m) {
    static_assert(Derived::SizeAtCompileTime != Eigen::Dynamic, "fixed-size only");
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) {
        const double x = static_cast<double>(m.coeff(i, j));
        hash(channel, &x, 1);
      }
  }
  /// Print one labelled value (bit pattern and decimal), compared bitwise across targets.
  void value(const char* label, double x);
  /// Print one labelled value compared across targets within a few ulps.
  void near(const char* label, double x);
  /// Print one labelled value compared across targets within a relative tolerance (CLOSE_ULPS).
  void close(const char* label, double x);
  /// Print one labelled value that is never compared across targets.
  void note(const char* label, double x);
  /// Like hash(), for a channel that is reported but not compared (libm-dependent outputs).
  void info(const char* channel, const double* x, int n);
  template <typename Derived>
  void info(const char* channel, const Eigen::MatrixBase<Derived>& m) {
    static_assert(Derived::SizeAtCompileTime != Eigen::Dynamic, "fixed-size only");
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) {
        const double x = static_cast<double>(m.coeff(i, j));
        info(channel, &x, 1);
      }
  }

  /// Bracket one measured tick (the counter reads are outside the hashed outputs).
  void tickBegin();
  void tickEnd();

  /// Print hashes, costs and the status line; returns @p status for main().
  int finish(int status);

 private:
  struct Channel {
    const char* name;
    std::uint64_t h;
    std::uint32_t count;
    bool compared;
  };
  Channel* channel(const char* name, bool compared);
  void mix(Channel* c, const double* x, int n);
  void print(const char* kind, const char* label, double x);

  const char* name_;
  Channel channels_[kMaxChannels];
  int num_channels_ = 0;
  bool overflow_ = false;
  std::uint64_t t0_ = 0, total_ = 0, max_ = 0, min_ = ~std::uint64_t{0};
  std::uint32_t cyc0_ = 0, cycles_ = 0;
  int ticks_ = 0;
  std::uint64_t tick_cost_[kMaxTickLog] = {};
};

/// The workload compiled into the image: runs the recorded ticks, feeds @p r, returns a status
/// (0 = every tick produced what the workload checks, e.g. solver status kOptimal).
int runWorkload(Replay& r);

}  // namespace keel::firmware
