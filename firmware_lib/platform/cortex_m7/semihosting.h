/* Arm semihosting (Arm "Semihosting for AArch32 and AArch64", v2.0), M-profile: BKPT 0xAB.
 * Only the three operations the images need; none allocates. */
#ifndef KEEL_CORTEX_M7_SEMIHOSTING_H
#define KEEL_CORTEX_M7_SEMIHOSTING_H

#include <stdint.h>

/* Operation numbers (semihosting spec, section 6). */
#define KEEL_SH_SYS_WRITEC 0x03u        /* r1 = address of one character */
#define KEEL_SH_SYS_WRITE0 0x04u        /* r1 = address of a NUL-terminated string */
#define KEEL_SH_SYS_EXIT 0x18u          /* angel_SWIreason_ReportException, r1 = reason */
#define KEEL_SH_SYS_EXIT_EXTENDED 0x20u /* r1 = address of {reason, subcode} */
#define KEEL_SH_ADP_STOPPED_APPLICATION_EXIT 0x20026u

uint32_t keel_semihost_call(uint32_t op, const void* arg);
void keel_semihost_write0(const char* s);
void keel_semihost_writec(char c);
/* Exit with a status. AArch32 SYS_EXIT carries no status, so SYS_EXIT_EXTENDED is used
 * (QEMU >= 4.2 implements it for A32/T32 guests); a debugger without it sees SYS_EXIT. */
void keel_semihost_exit(int status) __attribute__((noreturn));

#endif
