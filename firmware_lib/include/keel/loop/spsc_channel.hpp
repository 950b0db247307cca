// Keel loop: bounded lock-free single-producer / single-consumer channel (no heap).
//
// Between the control core and the other core: state in, torques out, log records out.
// Exactly one thread calls the producer side (tryPush) and exactly one the consumer side
// (tryPop, tryPopLatest); any thread may read the counters.
//
// Design (Lamport's ring buffer with C++11 acquire/release; index caching as in
// Giacomoni et al., FastForward, PPoPP 2008):
//   head_ and tail_ are free-running uint32 counters (modulo-2^32 arithmetic, so the element
//   count is head − tail even across the wrap); slot = counter & (Capacity − 1).
//   Producer: writes the slot, then head_.store(release)  → the consumer's head_.load(acquire)
//             sees a fully written element.
//   Consumer: copies the slot out, then tail_.store(release) → the producer's
//             tail_.load(acquire) never lets it overwrite a slot that is still being read.
//   Each side keeps a private copy of the other side's index and re-reads the shared one only
//   when the copy says full/empty, so the common case touches no shared cache line.
//   Producer-owned and consumer-owned indices live on separate cache lines (no false sharing).
// All operations are wait-free and O(1); no loop depends on the data.
//
// Overflow policy: drop-newest. tryPush on a full channel returns false, leaves the channel
// unchanged (the element being pushed is the one lost, the queued ones are kept in order),
// and increments dropped(). Each failed tryPush counts once, so a producer that retries
// counts each attempt. For "state in", the consumer usually wants the newest sample only:
// tryPopLatest() discards the older queued elements (counted in superseded()).
//
// Bare metal, two cores without coherent caches (e.g. a Cortex-M7 with D-cache + an M4): place
// the channel in a non-cacheable (MPU) shared region; the atomics give ordering, not coherence.
#pragma once

#include <atomic>
#include <cstdint>
#include <type_traits>

namespace keel::loop {

/// Separation of producer- and consumer-owned data [bytes] (x86-64 and Cortex-A lines are
/// 64 B; Cortex-M7 lines are 32 B, so 64 separates those too).
inline constexpr std::uint32_t kCacheLineBytes = 64;

template <class T, std::uint32_t Capacity>
class SpscChannel {
  static_assert(Capacity >= 2 && (Capacity & (Capacity - 1)) == 0, "Capacity: a power of two ≥ 2");
  static_assert(Capacity <= (1u << 31), "Capacity ≤ 2^31 (free-running uint32 indices)");
  static_assert(std::is_trivially_copyable<T>::value, "payload must be trivially copyable");
  static_assert(std::atomic<std::uint32_t>::is_always_lock_free, "needs lock-free 32-bit atomics");

 public:
  using value_type = T;
  static constexpr std::uint32_t kCapacity = Capacity;

  SpscChannel() = default;
  SpscChannel(const SpscChannel&) = delete;
  SpscChannel& operator=(const SpscChannel&) = delete;

  /// Producer: enqueues x; false (and dropped()+1) when full. O(1), wait-free.
  bool tryPush(const T& x) {
    const std::uint32_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_cache_ == Capacity) {
      tail_cache_ = tail_.load(std::memory_order_acquire);
      if (head - tail_cache_ == Capacity) {
        dropped_.store(dropped_.load(std::memory_order_relaxed) + 1u, std::memory_order_relaxed);
        return false;
      }
    }
    slots_[head & kMask] = x;
    head_.store(head + 1u, std::memory_order_release);
    return true;
  }

  /// Consumer: dequeues the oldest element into out; false when empty. O(1), wait-free.
  bool tryPop(T& out) {
    const std::uint32_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_cache_) {
      head_cache_ = head_.load(std::memory_order_acquire);
      if (tail == head_cache_) return false;
    }
    out = slots_[tail & kMask];
    tail_.store(tail + 1u, std::memory_order_release);
    return true;
  }

  /// Consumer: takes the newest element into out and discards the older ones (counted in
  /// superseded()); false when empty. O(1): one copy whatever the fill level.
  bool tryPopLatest(T& out) {
    const std::uint32_t tail = tail_.load(std::memory_order_relaxed);
    head_cache_ = head_.load(std::memory_order_acquire);
    if (tail == head_cache_) return false;
    out = slots_[(head_cache_ - 1u) & kMask];
    superseded_.store(superseded_.load(std::memory_order_relaxed) + (head_cache_ - tail - 1u),
                      std::memory_order_relaxed);
    tail_.store(head_cache_, std::memory_order_release);
    return true;
  }

  /// Elements queued (exact when called by either side with the other idle; a snapshot
  /// otherwise), 0 … Capacity.
  std::uint32_t sizeApprox() const {
    const std::uint32_t tail = tail_.load(std::memory_order_acquire);
    const std::uint32_t head = head_.load(std::memory_order_acquire);
    const std::uint32_t n = head - tail;
    return n > Capacity ? Capacity : n;
  }
  /// Failed tryPush calls (modulo 2^32).
  std::uint32_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  /// Elements discarded by tryPopLatest (modulo 2^32).
  std::uint32_t superseded() const { return superseded_.load(std::memory_order_relaxed); }
  /// Successful tryPush calls (modulo 2^32).
  std::uint32_t pushed() const { return head_.load(std::memory_order_relaxed); }

 private:
  static constexpr std::uint32_t kMask = Capacity - 1u;

  // Producer-owned line: head_ (read by the consumer), its copy of tail_, its drop counter.
  alignas(kCacheLineBytes) std::atomic<std::uint32_t> head_{0};
  std::uint32_t tail_cache_ = 0;
  std::atomic<std::uint32_t> dropped_{0};
  // Consumer-owned line.
  alignas(kCacheLineBytes) std::atomic<std::uint32_t> tail_{0};
  std::uint32_t head_cache_ = 0;
  std::atomic<std::uint32_t> superseded_{0};
  // Element storage on its own lines.
  alignas(kCacheLineBytes) T slots_[Capacity];
};

}  // namespace keel::loop
