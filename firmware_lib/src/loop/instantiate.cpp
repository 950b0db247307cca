// Keel loop: explicit instantiations of the loop templates, so that every header is compiled
// under the firmware flags (-fno-exceptions -fno-rtti -Werror, deterministic FP) even before
// an application uses it.
#include "keel/loop/clock.hpp"
#include "keel/loop/clock_cycle_counter.hpp"
#include "keel/loop/histogram.hpp"
#include "keel/loop/loop_runner.hpp"
#include "keel/loop/spsc_channel.hpp"
#if defined(__linux__)
#include "keel/loop/clock_posix.hpp"
#endif

namespace keel::loop::detail {

struct InstantiationState {
  double q[36];
};
struct InstantiationCommand {
  double tau[29];
};
struct InstantiationIo {
  using State = InstantiationState;
  using Command = InstantiationCommand;
  bool read(State&) { return true; }
  void write(const Command&) {}
};
struct InstantiationController {
  bool operator()(const InstantiationState&, InstantiationCommand&) { return true; }
};
struct InstantiationCounter {
  static std::uint32_t read() { return 0; }
  static void idle() {}
};

}  // namespace keel::loop::detail

template class keel::loop::TimingHistogram<2048>;
template class keel::loop::SpscChannel<keel::loop::detail::InstantiationState, 8>;
template class keel::loop::CycleCounterClock<keel::loop::detail::InstantiationCounter, 480000000u>;
template class keel::loop::LoopRunner<keel::loop::ManualClock, keel::loop::detail::InstantiationIo,
                                      keel::loop::detail::InstantiationController>;
#if defined(__linux__)
template class keel::loop::LoopRunner<keel::loop::PosixClock, keel::loop::detail::InstantiationIo,
                                      keel::loop::detail::InstantiationController>;
#endif
#if defined(__ARM_ARCH_7EM__) || defined(__ARM_ARCH_7M__) || defined(__ARM_ARCH_8M_MAIN__)
template class keel::loop::CycleCounterClock<keel::loop::DwtCycleCounter, 480000000u>;
template class keel::loop::LoopRunner<
    keel::loop::CycleCounterClock<keel::loop::DwtCycleCounter, 480000000u>,
    keel::loop::detail::InstantiationIo, keel::loop::detail::InstantiationController>;
#endif
