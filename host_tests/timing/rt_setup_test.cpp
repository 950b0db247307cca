// Real-time setup: every step returns a clear status and message, as root and when a request
// cannot be honoured (invalid CPU, invalid priority, unprivileged user, stack too small).
// Steps run on short-lived threads so the test process itself is left unchanged.
#include "keel/loop/rt_setup.hpp"

#include <gtest/gtest.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

// Sanitizer runtimes turn mlockall into a successful no-op; the setup must notice.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kMlockIntercepted = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kMlockIntercepted = true;
#else
constexpr bool kMlockIntercepted = false;
#endif
#else
constexpr bool kMlockIntercepted = false;
#endif

namespace {

using keel::loop::applyRealtimeSetup;
using keel::loop::RtReport;
using keel::loop::RtRequest;
using keel::loop::RtStatus;

RtReport onThread(const RtRequest& req) {
  RtReport rep;
  std::thread t([&] { rep = applyRealtimeSetup(req); });
  t.join();
  return rep;
}

bool contains(const char* text, const char* needle) { return std::strstr(text, needle) != nullptr; }

TEST(RtSetup, NothingRequestedIsOk) {
  const RtReport r = onThread(RtRequest{});
  EXPECT_EQ(r.affinity.status, RtStatus::kNotRequested);
  EXPECT_EQ(r.scheduler.status, RtStatus::kNotRequested);
  EXPECT_EQ(r.memory_lock.status, RtStatus::kNotRequested);
  EXPECT_EQ(r.stack_prefault.status, RtStatus::kNotRequested);
  EXPECT_TRUE(r.allRequestedOk());
  EXPECT_GE(r.effective_cpu_count, 1);
  EXPECT_EQ(r.effective_policy, SCHED_OTHER);
}

TEST(RtSetup, CpuOutOfRangeIsInvalid) {
  RtRequest q;
  q.cpu = 5000;
  const RtReport r = onThread(q);
  EXPECT_EQ(r.affinity.status, RtStatus::kInvalid);
  EXPECT_TRUE(contains(r.affinity.message, "out of range")) << r.affinity.message;
  EXPECT_FALSE(r.allRequestedOk());
}

TEST(RtSetup, AbsentCpuIsInvalidWithKernelReason) {
  RtRequest q;
  q.cpu = 1000;  // within CPU_SETSIZE, but no such CPU here
  ASSERT_LT(sysconf(_SC_NPROCESSORS_CONF), 1000);
  const RtReport r = onThread(q);
  EXPECT_EQ(r.affinity.status, RtStatus::kInvalid);
  EXPECT_EQ(r.affinity.error, EINVAL);
  EXPECT_TRUE(contains(r.affinity.message, "EINVAL")) << r.affinity.message;
  EXPECT_TRUE(contains(r.affinity.message, "CPU 1000")) << r.affinity.message;
  std::printf("[ rt ] %s\n", r.affinity.message);
}

TEST(RtSetup, PriorityOutOfRangeIsInvalid) {
  RtRequest q;
  q.fifo_priority = 150;
  const RtReport r = onThread(q);
  EXPECT_EQ(r.scheduler.status, RtStatus::kInvalid);
  EXPECT_TRUE(contains(r.scheduler.message, "outside [1, 99]")) << r.scheduler.message;
}

/// The lowest CPU this process may run on (CI containers may have a restricted cpuset).
int firstAllowedCpu() {
  cpu_set_t set;
  CPU_ZERO(&set);
  sched_getaffinity(0, sizeof(set), &set);
  for (int c = 0; c < CPU_SETSIZE; ++c)
    if (CPU_ISSET(c, &set)) return c;
  return 0;
}

TEST(RtSetup, FifoAndAffinityAsRootOrClearRefusal) {
  RtRequest q;
  q.cpu = firstAllowedCpu();
  q.fifo_priority = 10;
  const RtReport r = onThread(q);
  char text[1024];
  r.format(text, sizeof(text));
  std::printf("[ rt ] euid %d:\n%s", static_cast<int>(geteuid()), text);
  EXPECT_EQ(r.affinity.status, RtStatus::kOk) << r.affinity.message;
  EXPECT_EQ(r.effective_cpu_count, 1);
  EXPECT_EQ(r.effective_first_cpu, q.cpu);
  rlimit rt{};
  getrlimit(RLIMIT_RTPRIO, &rt);
  if (geteuid() == 0 || rt.rlim_cur >= 10) {
    EXPECT_EQ(r.scheduler.status, RtStatus::kOk) << r.scheduler.message;
    EXPECT_EQ(r.effective_policy, SCHED_FIFO);
    EXPECT_EQ(r.effective_priority, 10);
    EXPECT_TRUE(r.allRequestedOk());
  } else {
    EXPECT_EQ(r.scheduler.status, RtStatus::kRefused);
    EXPECT_TRUE(contains(r.scheduler.message, "EPERM")) << r.scheduler.message;
    EXPECT_NE(r.effective_policy, SCHED_FIFO);
  }
}

TEST(RtSetup, MemoryLockAndStackPrefault) {
  RtRequest q;
  q.lock_memory = true;
  q.prefault_stack_kib = 512;
  const RtReport r = onThread(q);
  if (kMlockIntercepted) {
    EXPECT_EQ(r.memory_lock.status, RtStatus::kUnsupported) << r.memory_lock.message;
    EXPECT_TRUE(contains(r.memory_lock.message, "not in effect")) << r.memory_lock.message;
  } else if (r.memory_lock.status == RtStatus::kOk) {
    EXPECT_GT(r.locked_kib, 512) << "VmLck must cover at least the prefaulted stack";
    munlockall();
  } else {
    EXPECT_EQ(r.memory_lock.status, RtStatus::kRefused);
    EXPECT_TRUE(contains(r.memory_lock.message, "RLIMIT_MEMLOCK")) << r.memory_lock.message;
    EXPECT_NE(geteuid(), 0u) << "root must be able to mlockall: " << r.memory_lock.message;
  }
  EXPECT_EQ(r.stack_prefault.status, RtStatus::kOk) << r.stack_prefault.message;
  std::printf("[ rt ] %s | %s\n", r.memory_lock.message, r.stack_prefault.message);
}

TEST(RtSetup, PrefaultLargerThanTheStackIsInvalid) {
  RtRequest q;
  q.prefault_stack_kib = 1024 * 1024;  // 1 GiB: more than any thread stack here
  const RtReport r = onThread(q);
  EXPECT_EQ(r.stack_prefault.status, RtStatus::kInvalid);
  EXPECT_TRUE(contains(r.stack_prefault.message, "exceeds")) << r.stack_prefault.message;
}

// As root, drop to an unprivileged user in a child process and check that the scheduler and
// the memory lock are refused with a clear status (the parent process is not affected).
TEST(RtSetup, UnprivilegedUserIsRefusedClearly) {
  if (geteuid() != 0) {
    GTEST_SKIP() << "not root: FifoAndAffinityAsRootOrClearRefusal covers the refusal";
  }
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    close(fds[0]);
    const rlimit zero_rt{0, 0};
    const rlimit small_lock{64 * 1024, 64 * 1024};
    setrlimit(RLIMIT_RTPRIO, &zero_rt);
    setrlimit(RLIMIT_MEMLOCK, &small_lock);
    if (setgid(65534) != 0 || setuid(65534) != 0) _exit(3);
    RtRequest q;
    q.fifo_priority = 10;
    q.lock_memory = true;
    q.cpu = firstAllowedCpu();
    const RtReport r = applyRealtimeSetup(q);
    char buf[1024];
    const int n = std::snprintf(buf, sizeof(buf), "%d %d %d|%s|%s", static_cast<int>(r.affinity.status),
                                static_cast<int>(r.scheduler.status),
                                static_cast<int>(r.memory_lock.status), r.scheduler.message,
                                r.memory_lock.message);
    if (write(fds[1], buf, static_cast<std::size_t>(n)) != n) _exit(4);
    _exit(0);
  }
  close(fds[1]);
  char buf[1025] = {0};
  std::size_t got = 0;
  for (int i = 0; i < 100; ++i) {
    const ssize_t k = read(fds[0], buf + got, sizeof(buf) - 1 - got);
    if (k <= 0) break;
    got += static_cast<std::size_t>(k);
  }
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0);
  int aff = -1, sch = -1, mem = -1;
  ASSERT_EQ(std::sscanf(buf, "%d %d %d", &aff, &sch, &mem), 3) << buf;
  std::printf("[ rt ] as uid 65534: %s\n", buf);
  EXPECT_EQ(aff, static_cast<int>(RtStatus::kOk));  // pinning needs no privilege
  EXPECT_EQ(sch, static_cast<int>(RtStatus::kRefused));
  const std::string text(buf);
  EXPECT_NE(text.find("SCHED_FIFO 10 refused: EPERM"), std::string::npos) << text;
  EXPECT_NE(text.find("RLIMIT_RTPRIO 0"), std::string::npos) << text;
  if (kMlockIntercepted) {
    EXPECT_EQ(mem, static_cast<int>(RtStatus::kUnsupported)) << text;
  } else {
    EXPECT_EQ(mem, static_cast<int>(RtStatus::kRefused));
    EXPECT_NE(text.find("mlockall(MCL_CURRENT|MCL_FUTURE) refused"), std::string::npos) << text;
    EXPECT_NE(text.find("RLIMIT_MEMLOCK 65536"), std::string::npos) << text;
  }
}

}  // namespace
