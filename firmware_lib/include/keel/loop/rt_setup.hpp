// Keel loop: optional real-time setup of the calling thread (Linux only).
//
// Each step is optional and reports a status and a message; no exceptions, no abort,
// and a refused step does not stop the others. The order matters and is fixed:
//   1. CPU affinity   pthread_setaffinity_np(self, {cpu})   — pin before anything else
//   2. scheduler      pthread_setschedparam(self, SCHED_FIFO, priority)
//   3. memory lock    mlockall(MCL_CURRENT | MCL_FUTURE)    — whole process; no page faults
//   4. stack prefault touch N KiB of this thread's stack, one write per page, so those pages
//                     are resident (and locked, after step 3) before the loop starts
// What took effect is read back from the kernel (sched_getaffinity, pthread_getschedparam,
// /proc/self/status VmLck) and reported next to what was requested; a call that succeeds
// without effect is not reported as kOk (e.g. mlockall under a sanitizer runtime, which
// intercepts it as a no-op: kUnsupported).
// Typical refusals: EPERM without CAP_SYS_NICE / RLIMIT_RTPRIO (scheduler), ENOMEM/EPERM
// above RLIMIT_MEMLOCK (mlockall), EINVAL for a CPU that is offline or outside the cpuset.
#pragma once

#include <cstddef>
#include <cstdint>

namespace keel::loop {

enum class RtStatus : std::uint8_t {
  kNotRequested = 0,  ///< the step was not asked for
  kOk,                ///< applied and verified
  kRefused,           ///< the kernel said no (permissions, limits)
  kInvalid,           ///< the request itself is invalid (CPU out of range, bad priority, …)
  kUnsupported,       ///< not available on this platform
};

/// Static name of a status.
const char* toString(RtStatus s);

struct RtRequest {
  int cpu = -1;                        ///< CPU to pin the calling thread to; < 0: leave as is
  int fifo_priority = 0;               ///< SCHED_FIFO priority 1…99; 0: leave the policy as is
  bool lock_memory = false;            ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  std::size_t prefault_stack_kib = 0;  ///< KiB of stack to touch; 0: none
};

/// Outcome of one step: status, errno (0 if none), a NUL-terminated message.
struct RtStepReport {
  RtStatus status = RtStatus::kNotRequested;
  int error = 0;
  char message[200] = {0};
};

struct RtReport {
  RtStepReport affinity, scheduler, memory_lock, stack_prefault;
  // What is in effect after the setup (read back from the kernel; -1 if unknown).
  int effective_cpu_count = -1;     ///< CPUs the thread may run on
  int effective_first_cpu = -1;     ///< lowest of them
  int effective_policy = -1;        ///< SCHED_OTHER = 0, SCHED_FIFO = 1, …
  int effective_priority = -1;      ///< sched_priority
  long locked_kib = -1;             ///< VmLck from /proc/self/status [KiB]
  /// True when every requested step has status kOk.
  bool allRequestedOk() const;
  /// Writes a multi-line human-readable summary into buf (always NUL-terminated).
  void format(char* buf, std::size_t size) const;
};

/// Applies the requested steps to the calling thread, in the order above.
RtReport applyRealtimeSetup(const RtRequest& request);

/// Only reads back the current settings (the effective_* and locked_kib fields).
RtReport queryRealtimeState();

}  // namespace keel::loop
