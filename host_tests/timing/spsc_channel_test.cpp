// SpscChannel: single-thread semantics, then two threads pinned to different cores under
// contention — sequence numbers prove no loss (except counted drops), no duplication, FIFO.
#include "keel/loop/spsc_channel.hpp"

#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <thread>

// Sanitizer builds (ThreadSanitizer is ~10x slower) may shrink the contention runs:
//   g++ -fsanitize=thread -DKEEL_SPSC_TEST_DIVISOR=10 …
#ifndef KEEL_SPSC_TEST_DIVISOR
#define KEEL_SPSC_TEST_DIVISOR 1
#endif

namespace {

using keel::loop::SpscChannel;

struct Msg {
  std::uint64_t seq;
  double payload[6];
  std::uint64_t check;  ///< a function of seq and payload: detects torn copies
};

std::uint64_t checksum(const Msg& m) {
  std::uint64_t h = m.seq * 0x9E3779B97F4A7C15ull;
  for (double d : m.payload) h ^= static_cast<std::uint64_t>(d) + 0x7F4A7C15ull + (h << 6) + (h >> 2);
  return h;
}

Msg make(std::uint64_t seq) {
  Msg m;
  m.seq = seq;
  for (int i = 0; i < 6; ++i) m.payload[i] = static_cast<double>(seq * 7 + static_cast<std::uint64_t>(i));
  m.check = checksum(m);
  return m;
}

TEST(SpscChannel, FifoFullEmptyAndDropNewest) {
  SpscChannel<Msg, 4> ch;
  Msg out;
  EXPECT_FALSE(ch.tryPop(out));
  for (std::uint64_t i = 0; i < 4; ++i) EXPECT_TRUE(ch.tryPush(make(i)));
  EXPECT_EQ(ch.sizeApprox(), 4u);
  EXPECT_FALSE(ch.tryPush(make(100)));  // full: the newest (100) is dropped
  EXPECT_FALSE(ch.tryPush(make(101)));
  EXPECT_EQ(ch.dropped(), 2u);
  for (std::uint64_t i = 0; i < 4; ++i) {
    ASSERT_TRUE(ch.tryPop(out));
    EXPECT_EQ(out.seq, i);  // the queued ones are kept, in order
  }
  EXPECT_FALSE(ch.tryPop(out));
  EXPECT_EQ(ch.pushed(), 4u);
  // Wrap the indices many times.
  for (std::uint64_t i = 0; i < 1000; ++i) {
    ASSERT_TRUE(ch.tryPush(make(i)));
    ASSERT_TRUE(ch.tryPop(out));
    ASSERT_EQ(out.seq, i);
  }
}

TEST(SpscChannel, PopLatestSkipsOlder) {
  SpscChannel<Msg, 8> ch;
  Msg out;
  EXPECT_FALSE(ch.tryPopLatest(out));
  for (std::uint64_t i = 0; i < 5; ++i) ch.tryPush(make(i));
  ASSERT_TRUE(ch.tryPopLatest(out));
  EXPECT_EQ(out.seq, 4u);
  EXPECT_EQ(ch.superseded(), 4u);
  EXPECT_EQ(ch.sizeApprox(), 0u);
  EXPECT_FALSE(ch.tryPop(out));
  ch.tryPush(make(9));
  ASSERT_TRUE(ch.tryPopLatest(out));
  EXPECT_EQ(out.seq, 9u);
  EXPECT_EQ(ch.superseded(), 4u);
}

TEST(SpscChannel, IndicesOnSeparateCacheLines) {
  // Producer- and consumer-owned indices are at least one cache line apart.
  static_assert(alignof(SpscChannel<Msg, 4>) >= keel::loop::kCacheLineBytes, "aligned");
  static_assert(sizeof(SpscChannel<Msg, 4>) >= 2 * keel::loop::kCacheLineBytes + 4 * sizeof(Msg),
                "separate lines");
  SUCCEED();
}

/// Spin-wait hint: lets the other hyperthread run and stops hammering the other side's line.
inline void cpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__)
  asm volatile("yield");
#endif
}

/// Pins the calling thread to cpu if the process may run there; returns whether it did.
bool pinTo(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  return pthread_setaffinity_np(pthread_self(), sizeof(set), &set) == 0;
}

int allowedCpus(int* first, int* second) {
  cpu_set_t set;
  CPU_ZERO(&set);
  sched_getaffinity(0, sizeof(set), &set);
  int n = 0;
  *first = *second = -1;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (!CPU_ISSET(c, &set)) continue;
    if (n == 0) *first = c;
    if (n == 1) *second = c;
    ++n;
  }
  return n;
}

struct ContentionResult {
  std::uint64_t received = 0;      ///< messages delivered
  std::uint64_t gaps = 0;          ///< sequence numbers never delivered
  std::uint64_t order_errors = 0;  ///< a sequence number not above the previous (dup/reorder)
  std::uint64_t torn = 0;          ///< checksum mismatches (a partially copied element)
  std::uint64_t failed_pushes = 0; ///< failed tryPush calls seen by the producer
  std::uint32_t dropped = 0;       ///< the channel's drop counter
  std::uint32_t superseded = 0;    ///< the channel's tryPopLatest discard counter
  double seconds = 0;
  double producer_cpu_s = 0, consumer_cpu_s = 0;  ///< thread CPU time (the machine is shared)
  double best_block_rate = 0;  ///< fastest 4096-message block [msg/s]: both threads on CPU
  bool pinned = false;
};

double threadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// The producer sends seq 0 … n−1. retry = true: on a full channel it retries (nothing may be
/// lost; each failed attempt is still counted by dropped()). retry = false: it moves on, the
/// message is dropped (drop-newest) and must show up as exactly one gap.
template <std::uint32_t Cap>
ContentionResult contention(std::uint64_t n, bool retry, bool pop_latest = false) {
  auto ch = std::make_unique<SpscChannel<Msg, Cap>>();
  ContentionResult res;
  int c0, c1;
  const bool two_cpus = allowedCpus(&c0, &c1) >= 2;
  std::atomic<bool> go{false}, done{false};
  std::atomic<int> pinned{0};
  std::uint64_t failures = 0;
  std::thread producer([&] {
    if (two_cpus && pinTo(c0)) ++pinned;
    while (!go.load(std::memory_order_acquire)) {
    }
    for (std::uint64_t s = 0; s < n; ++s) {
      const Msg m = make(s);
      if (retry) {
        while (!ch->tryPush(m)) {
          ++failures;
          cpuRelax();
        }
      } else if (!ch->tryPush(m)) {
        ++failures;
      }
    }
    done.store(true, std::memory_order_release);
    res.producer_cpu_s = threadCpuSeconds();
  });
  std::thread consumer([&] {
    if (two_cpus && pinTo(c1)) ++pinned;
    while (!go.load(std::memory_order_acquire)) {
    }
    std::uint64_t expect = 0;
    Msg m;
    auto block_start = std::chrono::steady_clock::now();
    for (;;) {
      const bool got = pop_latest ? ch->tryPopLatest(m) : ch->tryPop(m);
      if (!got) {
        if (!done.load(std::memory_order_acquire)) {
          cpuRelax();
          continue;
        }
        // Everything pushed before `done` is visible after the acquire: one last try.
        if (!ch->tryPop(m)) break;
      }
      if (m.check != checksum(m)) ++res.torn;
      if (m.seq < expect) {
        ++res.order_errors;
      } else {
        res.gaps += m.seq - expect;
        expect = m.seq + 1;
      }
      ++res.received;
      if ((res.received & 0xFFF) == 0) {  // every 4096 messages
        const auto now = std::chrono::steady_clock::now();
        const double dt = std::chrono::duration<double>(now - block_start).count();
        if (dt > 0 && 4096.0 / dt > res.best_block_rate) res.best_block_rate = 4096.0 / dt;
        block_start = now;
      }
    }
    res.gaps += n - expect;  // lost at the end
    res.consumer_cpu_s = threadCpuSeconds();
  });
  const auto t0 = std::chrono::steady_clock::now();
  go.store(true, std::memory_order_release);
  producer.join();
  consumer.join();
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.dropped = ch->dropped();
  res.superseded = ch->superseded();
  res.failed_pushes = failures;
  res.pinned = pinned.load() == 2;
  return res;
}

TEST(SpscChannelContention, NoLossNoDuplicationFifoAcrossCores) {
  const std::uint64_t n = 2000000 / KEEL_SPSC_TEST_DIVISOR;
  const ContentionResult r = contention<1024>(n, /*retry=*/true);
  std::printf("[ spsc ] retry mode: %llu msgs of %zu B in %.3f s = %.2f M msg/s wall, pinned to 2 "
              "cores: %s, full-channel retries %llu, thread CPU time producer %.3f s consumer %.3f s, "
              "fastest 4Ki block %.1f M msg/s\n",
              static_cast<unsigned long long>(r.received), sizeof(Msg), r.seconds,
              static_cast<double>(r.received) / r.seconds * 1e-6, r.pinned ? "yes" : "no",
              static_cast<unsigned long long>(r.failed_pushes), r.producer_cpu_s, r.consumer_cpu_s,
              r.best_block_rate * 1e-6);
  EXPECT_EQ(r.received, n);
  EXPECT_EQ(r.gaps, 0u);
  EXPECT_EQ(r.order_errors, 0u);
  EXPECT_EQ(r.torn, 0u);
  EXPECT_EQ(r.dropped, static_cast<std::uint32_t>(r.failed_pushes));
}

TEST(SpscChannelContention, DropsAreExactlyTheCountedOnes) {
  // A small channel and a producer that never waits: many drops, each one a single gap.
  const std::uint64_t n = 2000000 / KEEL_SPSC_TEST_DIVISOR;
  const ContentionResult r = contention<64>(n, /*retry=*/false);
  std::printf("[ spsc ] drop mode: %llu delivered, %u dropped of %llu in %.3f s, pinned: %s\n",
              static_cast<unsigned long long>(r.received), r.dropped,
              static_cast<unsigned long long>(n), r.seconds, r.pinned ? "yes" : "no");
  EXPECT_EQ(r.order_errors, 0u);
  EXPECT_EQ(r.torn, 0u);
  EXPECT_EQ(r.received + r.gaps, n);
  EXPECT_EQ(r.gaps, static_cast<std::uint64_t>(r.dropped));
  EXPECT_EQ(r.failed_pushes, static_cast<std::uint64_t>(r.dropped));
}

TEST(SpscChannelContention, PopLatestAccountsForEveryMessage) {
  // The "state in" pattern: the consumer only wants the newest element. Every sequence number
  // is delivered, dropped by the producer, or superseded — exactly once, in order.
  const std::uint64_t n = 2000000 / KEEL_SPSC_TEST_DIVISOR;
  const ContentionResult r = contention<8>(n, /*retry=*/false, /*pop_latest=*/true);
  std::printf("[ spsc ] pop-latest: %llu delivered, %u superseded, %u dropped of %llu in %.3f s\n",
              static_cast<unsigned long long>(r.received), r.superseded, r.dropped,
              static_cast<unsigned long long>(n), r.seconds);
  EXPECT_EQ(r.order_errors, 0u);
  EXPECT_EQ(r.torn, 0u);
  EXPECT_EQ(r.received + r.gaps, n);
  EXPECT_EQ(r.gaps, static_cast<std::uint64_t>(r.dropped) + r.superseded);
}

}  // namespace
