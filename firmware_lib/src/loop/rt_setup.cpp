// Keel loop: real-time setup of the calling thread (see keel/loop/rt_setup.hpp).
// No heap: messages go to fixed buffers, /proc is read with open/read into a stack buffer.
#include "keel/loop/rt_setup.hpp"

#include <cstdarg>
#include <cstdio>
#include <cstring>

#if defined(__linux__)
#include <fcntl.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#endif

namespace keel::loop {

const char* toString(RtStatus s) {
  switch (s) {
    case RtStatus::kNotRequested: return "not requested";
    case RtStatus::kOk: return "ok";
    case RtStatus::kRefused: return "refused";
    case RtStatus::kInvalid: return "invalid";
    case RtStatus::kUnsupported: return "unsupported";
  }
  return "?";
}

bool RtReport::allRequestedOk() const {
  const RtStepReport* steps[] = {&affinity, &scheduler, &memory_lock, &stack_prefault};
  for (const RtStepReport* s : steps) {
    if (s->status != RtStatus::kNotRequested && s->status != RtStatus::kOk) return false;
  }
  return true;
}

void RtReport::format(char* buf, std::size_t size) const {
  if (size == 0) return;
  std::snprintf(buf, size,
                "affinity:       %-13s %s\n"
                "scheduler:      %-13s %s\n"
                "memory lock:    %-13s %s\n"
                "stack prefault: %-13s %s\n"
                "in effect:      %d CPU(s) from %d, policy %d priority %d, VmLck %ld KiB\n",
                toString(affinity.status), affinity.message, toString(scheduler.status),
                scheduler.message, toString(memory_lock.status), memory_lock.message,
                toString(stack_prefault.status), stack_prefault.message, effective_cpu_count,
                effective_first_cpu, effective_policy, effective_priority, locked_kib);
}

namespace {

__attribute__((format(printf, 4, 5))) void say(RtStepReport& r, RtStatus status, int error,
                                               const char* fmt, ...) {
  r.status = status;
  r.error = error;
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(r.message, sizeof(r.message), fmt, args);
  va_end(args);
}

}  // namespace

#if defined(__linux__)
namespace {

/// "EPERM (Operation not permitted)"-style text for an errno value (static storage).
const char* errName(int e) {
#if defined(__GLIBC__) && ((__GLIBC__ > 2) || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 32))
  const char* n = strerrorname_np(e);
  return n ? n : "E?";
#else
  (void)e;
  return "errno";
#endif
}

const char* policyName(int policy) {
  switch (policy) {
    case SCHED_OTHER: return "SCHED_OTHER";
    case SCHED_FIFO: return "SCHED_FIFO";
    case SCHED_RR: return "SCHED_RR";
#ifdef SCHED_BATCH
    case SCHED_BATCH: return "SCHED_BATCH";
#endif
#ifdef SCHED_IDLE
    case SCHED_IDLE: return "SCHED_IDLE";
#endif
  }
  return "other";
}

long softLimit(int resource) {
  rlimit rl;
  if (getrlimit(resource, &rl) != 0) return -1;
  return rl.rlim_cur == RLIM_INFINITY ? -2 : static_cast<long>(rl.rlim_cur);
}

/// VmLck [KiB] from /proc/self/status, -1 if unavailable. Bounded read into a stack buffer.
long lockedKib() {
  const int fd = open("/proc/self/status", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return -1;
  char buf[4096];
  std::size_t n = 0;
  for (int i = 0; i < 16 && n + 1 < sizeof(buf); ++i) {
    const ssize_t k = read(fd, buf + n, sizeof(buf) - 1 - n);
    if (k <= 0) break;
    n += static_cast<std::size_t>(k);
  }
  close(fd);
  buf[n] = '\0';
  const char* p = std::strstr(buf, "VmLck:");
  if (!p) return -1;
  long kib = -1;
  if (std::sscanf(p + 6, "%ld", &kib) != 1) return -1;
  return kib;
}

void readBack(RtReport& rep) {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (pthread_getaffinity_np(pthread_self(), sizeof(set), &set) == 0) {
    rep.effective_cpu_count = CPU_COUNT(&set);
    rep.effective_first_cpu = -1;
    for (int c = 0; c < CPU_SETSIZE; ++c) {
      if (CPU_ISSET(c, &set)) {
        rep.effective_first_cpu = c;
        break;
      }
    }
  }
  int policy = -1;
  sched_param sp{};
  if (pthread_getschedparam(pthread_self(), &policy, &sp) == 0) {
    rep.effective_policy = policy;
    rep.effective_priority = sp.sched_priority;
  }
  rep.locked_kib = lockedKib();
}

void setAffinity(int cpu, RtStepReport& r) {
  if (cpu >= CPU_SETSIZE) {
    say(r, RtStatus::kInvalid, EINVAL, "CPU %d is out of range [0, %d)", cpu, CPU_SETSIZE);
    return;
  }
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  sched_getaffinity(0, sizeof(allowed), &allowed);
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  const int e = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
  if (e != 0) {
    const long online = sysconf(_SC_NPROCESSORS_ONLN);
    say(r, e == EINVAL ? RtStatus::kInvalid : RtStatus::kRefused, e,
        "pinning to CPU %d failed: %s (%s); %ld CPU(s) online, %d allowed to this process", cpu,
        errName(e), std::strerror(e), online, CPU_COUNT(&allowed));
    return;
  }
  cpu_set_t now;
  CPU_ZERO(&now);
  pthread_getaffinity_np(pthread_self(), sizeof(now), &now);
  if (CPU_COUNT(&now) != 1 || !CPU_ISSET(cpu, &now)) {
    say(r, RtStatus::kRefused, 0, "pinning to CPU %d accepted but the kernel reports %d CPU(s)",
        cpu, CPU_COUNT(&now));
    return;
  }
  say(r, RtStatus::kOk, 0, "pinned to CPU %d", cpu);
}

void setFifo(int priority, RtStepReport& r) {
  const int lo = sched_get_priority_min(SCHED_FIFO), hi = sched_get_priority_max(SCHED_FIFO);
  if (priority < lo || priority > hi) {
    say(r, RtStatus::kInvalid, EINVAL, "SCHED_FIFO priority %d is outside [%d, %d]", priority,
        lo, hi);
    return;
  }
  sched_param sp{};
  sp.sched_priority = priority;
  const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
  if (e != 0) {
    say(r, e == EINVAL ? RtStatus::kInvalid : RtStatus::kRefused, e,
        "SCHED_FIFO %d refused: %s (%s); needs CAP_SYS_NICE or RLIMIT_RTPRIO >= %d "
        "(euid %d, RLIMIT_RTPRIO %ld)",
        priority, errName(e), std::strerror(e), priority, static_cast<int>(geteuid()),
        softLimit(RLIMIT_RTPRIO));
    return;
  }
  int policy = -1;
  sched_param now{};
  pthread_getschedparam(pthread_self(), &policy, &now);
  if (policy != SCHED_FIFO || now.sched_priority != priority) {
    say(r, RtStatus::kRefused, 0, "SCHED_FIFO %d accepted but the kernel reports %s %d", priority,
        policyName(policy), now.sched_priority);
    return;
  }
  say(r, RtStatus::kOk, 0, "SCHED_FIFO priority %d", priority);
}

void lockMemory(RtStepReport& r) {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    const int e = errno;
    say(r, e == EINVAL ? RtStatus::kInvalid : RtStatus::kRefused, e,
        "mlockall(MCL_CURRENT|MCL_FUTURE) refused: %s (%s); RLIMIT_MEMLOCK %ld B (-2: unlimited), "
        "euid %d",
        errName(e), std::strerror(e), softLimit(RLIMIT_MEMLOCK), static_cast<int>(geteuid()));
    return;
  }
  const long kib = lockedKib();
  if (kib == 0) {
    // Success without effect: sanitizer runtimes (ASan, TSan) intercept mlockall as a no-op.
    say(r, RtStatus::kUnsupported, 0,
        "mlockall(MCL_CURRENT|MCL_FUTURE) returned success but VmLck is 0 KiB: not in effect "
        "(intercepted, e.g. by a sanitizer runtime)");
    return;
  }
  say(r, RtStatus::kOk, 0, "mlockall(MCL_CURRENT|MCL_FUTURE), VmLck %ld KiB", kib);
}

/// Touches `bytes` of fresh stack below the caller's frame, top (near sp) to bottom, one
/// write per page. noinline so the alloca'd block is released on return.
__attribute__((noinline)) void touchStack(std::size_t bytes, std::size_t page) {
  volatile unsigned char* p = static_cast<volatile unsigned char*>(__builtin_alloca(bytes));
  std::size_t i = bytes;
  const std::size_t pages = bytes / page + 1;  // hard cap on the trip count
  for (std::size_t k = 0; k < pages && i > 0; ++k) {
    i = i > page ? i - page : 0;
    p[i] = 0;
  }
}

void prefaultStack(std::size_t kib, RtStepReport& r) {
  const std::size_t bytes = kib * 1024;
  const long page_l = sysconf(_SC_PAGESIZE);
  const std::size_t page = page_l > 0 ? static_cast<std::size_t>(page_l) : 4096;
  pthread_attr_t attr;
  void* stack_lo = nullptr;
  std::size_t stack_size = 0;
  if (pthread_getattr_np(pthread_self(), &attr) == 0) {
    pthread_attr_getstack(&attr, &stack_lo, &stack_size);
    pthread_attr_destroy(&attr);
  }
  volatile unsigned char here = 0;
  const std::uintptr_t sp = reinterpret_cast<std::uintptr_t>(&here);
  const std::uintptr_t lo = reinterpret_cast<std::uintptr_t>(stack_lo);
  constexpr std::size_t kMargin = 16 * 1024;  // kept free for this function and its callees
  if (stack_lo == nullptr || sp <= lo) {
    say(r, RtStatus::kUnsupported, 0, "cannot determine the stack bounds of this thread");
    return;
  }
  const std::size_t available = sp - lo;
  if (bytes + kMargin > available) {
    say(r, RtStatus::kInvalid, ENOMEM,
        "prefault of %zu KiB exceeds the stack left to this thread (%zu KiB of %zu KiB, "
        "keeping %zu KiB margin)",
        kib, available / 1024, stack_size / 1024, kMargin / 1024);
    return;
  }
  touchStack(bytes, page);
  say(r, RtStatus::kOk, 0, "touched %zu KiB of stack (%zu KiB left below the caller)", kib,
      (available - bytes) / 1024);
}

}  // namespace

RtReport applyRealtimeSetup(const RtRequest& req) {
  RtReport rep;
  if (req.cpu >= 0) setAffinity(req.cpu, rep.affinity);
  if (req.fifo_priority != 0) setFifo(req.fifo_priority, rep.scheduler);
  if (req.lock_memory) lockMemory(rep.memory_lock);
  if (req.prefault_stack_kib > 0) prefaultStack(req.prefault_stack_kib, rep.stack_prefault);
  readBack(rep);
  return rep;
}

RtReport queryRealtimeState() {
  RtReport rep;
  readBack(rep);
  return rep;
}

#else  // not Linux: every requested step is unsupported

RtReport applyRealtimeSetup(const RtRequest& req) {
  RtReport rep;
  if (req.cpu >= 0) say(rep.affinity, RtStatus::kUnsupported, 0, "%s", "not Linux");
  if (req.fifo_priority != 0) say(rep.scheduler, RtStatus::kUnsupported, 0, "%s", "not Linux");
  if (req.lock_memory) say(rep.memory_lock, RtStatus::kUnsupported, 0, "%s", "not Linux");
  if (req.prefault_stack_kib > 0)
    say(rep.stack_prefault, RtStatus::kUnsupported, 0, "%s", "not Linux");
  return rep;
}

RtReport queryRealtimeState() { return RtReport{}; }

#endif

}  // namespace keel::loop
