/* Arm semihosting calls for M-profile cores (BKPT 0xAB, operation in r0, argument in r1,
 * result in r0). Under QEMU: -semihosting-config enable=on,target=native. */
#include "semihosting.h"

uint32_t keel_semihost_call(uint32_t op, const void* arg) {
  register uint32_t r0 __asm__("r0") = op;
  register const void* r1 __asm__("r1") = arg;
  __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

void keel_semihost_write0(const char* s) { (void)keel_semihost_call(KEEL_SH_SYS_WRITE0, s); }

void keel_semihost_writec(char c) { (void)keel_semihost_call(KEEL_SH_SYS_WRITEC, &c); }

void keel_semihost_exit(int status) {
  /* Parameter block of SYS_EXIT_EXTENDED: reason, subcode (= exit status). */
  const uint32_t block[2] = {KEEL_SH_ADP_STOPPED_APPLICATION_EXIT, (uint32_t)status};
  (void)keel_semihost_call(KEEL_SH_SYS_EXIT_EXTENDED, block);
  /* Fallback for hosts without the extended call: status is lost, success/failure is kept. */
  (void)keel_semihost_call(KEEL_SH_SYS_EXIT,
                           (const void*)(uintptr_t)(status == 0 ? KEEL_SH_ADP_STOPPED_APPLICATION_EXIT
                                                                : 0x20023u /* RunTimeErrorUnknown */));
  for (;;) {
  }
}
