// No allocation in the loop's steady state: LoopRunner + SPSC channels, on the fake clock
// (100 000 ticks) and on the real clock with a plant thread on the other side of the
// channels (300 ticks at 1 kHz). The counting malloc/new replacement sees every thread.
#include <gtest/gtest.h>
#include <time.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include "alloc_counter.hpp"
#include "keel/loop/clock.hpp"
#include "keel/loop/clock_posix.hpp"
#include "keel/loop/loop_runner.hpp"
#include "keel/loop/spsc_channel.hpp"

namespace {

using namespace keel::loop;

struct State {
  double q[36], v[35];
  std::uint64_t seq;
};
struct Command {
  double tau[29];
  std::uint64_t seq;
};
struct LogRecord {
  std::uint64_t tick;
  Nanos wake, done;
  std::uint8_t outcome;
};

using StateChannel = SpscChannel<State, 4>;
using CommandChannel = SpscChannel<Command, 4>;
using LogChannel = SpscChannel<LogRecord, 256>;

/// The control core's side of the channels.
struct ChannelIo {
  using State = ::State;
  using Command = ::Command;
  StateChannel* state_in;
  CommandChannel* torque_out;
  bool read(State& s) { return state_in->tryPopLatest(s); }
  void write(const Command& c) { torque_out->tryPush(c); }
};

struct Controller {
  bool operator()(const State& s, Command& c) {
    for (int i = 0; i < 29; ++i) c.tau[i] = -30.0 * s.q[7 + i] - 2.0 * s.v[6 + i];
    c.seq = s.seq;
    return true;
  }
};

TEST(LoopAlloc, GuardIsLive) {
  KEEL_REQUIRE_ALLOC_COUNTER();
  keel::test::AllocationGuard guard;
  int* volatile p = new int(3);  // volatile: the new/delete pair may otherwise be elided
  delete p;
  EXPECT_GE(guard.count(), 1u);  // the guard does see allocations
}

TEST(LoopAlloc, FakeClockSteadyStateAllocatesNothing) {
  KEEL_REQUIRE_ALLOC_COUNTER();
  auto state_in = std::make_unique<StateChannel>();
  auto torque_out = std::make_unique<CommandChannel>();
  auto log_out = std::make_unique<LogChannel>();
  ManualClock clock;
  ChannelIo io{state_in.get(), torque_out.get()};
  Controller ctrl;
  using Loop = LoopRunner<ManualClock, ChannelIo, Controller>;
  auto loop = std::make_unique<Loop>(clock, io, ctrl, LoopConfig{}, Command{});
  loop->start(0);
  State s{};
  Command c{};
  LogRecord rec{};
  std::uint64_t written = 0;
  {
    keel::test::AllocationGuard guard;
    for (std::uint64_t k = 0; k < 100000; ++k) {
      s.seq = k;
      state_in->tryPush(s);
      const TickInfo t = loop->tick();
      log_out->tryPush(LogRecord{t.index, t.wake, t.done, static_cast<std::uint8_t>(t.outcome)});
      log_out->tryPop(rec);
      while (torque_out->tryPop(c)) ++written;
    }
    EXPECT_EQ(guard.count(), 0u);
  }
  EXPECT_EQ(written, 100000u);
  EXPECT_EQ(c.seq, 99999u);
  EXPECT_EQ(loop->counters().fresh, 100000u);
}

TEST(LoopAlloc, RealClockWithPlantThreadAllocatesNothing) {
  KEEL_REQUIRE_ALLOC_COUNTER();
  auto state_in = std::make_unique<StateChannel>();
  auto torque_out = std::make_unique<CommandChannel>();
  PosixClock clock;
  ChannelIo io{state_in.get(), torque_out.get()};
  Controller ctrl;
  using Loop = LoopRunner<PosixClock, ChannelIo, Controller>;
  auto loop = std::make_unique<Loop>(clock, io, ctrl, LoopConfig{}, Command{});
  std::atomic<bool> stop{false}, armed{false};
  std::atomic<std::uint64_t> commands{0};
  // The "plant" on the other core: publishes a state every 0.5 ms, consumes torques.
  std::thread plant([&] {
    State s{};
    Command c{};
    for (std::uint64_t k = 0; !stop.load(std::memory_order_relaxed); ++k) {
      s.seq = k;
      state_in->tryPush(s);
      while (torque_out->tryPop(c)) commands.fetch_add(1, std::memory_order_relaxed);
      const timespec ts{0, 500000};
      nanosleep(&ts, nullptr);
    }
  });
  loop->start();
  loop->run(20);  // warm-up outside the guard
  std::size_t allocations = 0;
  {
    keel::test::AllocationGuard guard;
    loop->run(300);
    allocations = guard.count();
  }
  stop.store(true);
  plant.join();
  // Drain what the plant did not get to: on a loaded machine the plant thread may be starved,
  // so the check is an exact account of every write (delivered + dropped), not a rate.
  Command c{};
  while (torque_out->tryPop(c)) commands.fetch_add(1, std::memory_order_relaxed);
  EXPECT_EQ(allocations, 0u);
  EXPECT_EQ(loop->counters().ticks, 320u);
  EXPECT_EQ(commands.load() + torque_out->dropped(), 320u);
  EXPECT_GT(commands.load(), 0u);
}

}  // namespace
