/* Checks the keel_qemu_insn plugin (qemu_insn_plugin.c) on a case with a known answer: between
 * its two marks this program runs a loop of exactly three instructions per iteration, written in
 * assembly, N times (N = argv[1]). Two runs with N1 and N2 must differ by exactly 3·(N2 − N1)
 * instructions (qemu_insn_plugin_check.cmake); the constant cost of the marks and of the code
 * around the loop cancels. aarch64 only. */
#include <stdlib.h>

__attribute__((noinline)) static void mark(void) { __asm__ volatile("hint #100" ::: "memory"); }

int main(int argc, char** argv) {
  const long n = argc > 1 ? atol(argv[1]) : 0;
  if (n < 1) return 2;
  mark();
  __asm__ volatile(
      "mov x9, %0\n"
      "1: add x10, x10, #1\n"
      "subs x9, x9, #1\n"
      "b.ne 1b\n"
      :
      : "r"(n)
      : "x9", "x10", "cc");
  mark();
  return 0;
}
