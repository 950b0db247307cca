/* Keel platform port: the few services a firmware image needs from its platform.
 *
 * One implementation per platform, chosen by KEEL_TARGET_PLATFORM at configure time:
 *   hosted/     Linux (x86-64 host, aarch64 under qemu-aarch64): stdout, exit(), a nanosecond clock
 *   cortex_m7/  bare metal on mps2-an500: semihosting output and exit, DWT + board-timer counters
 * Plain C so the C startup code and C++ callers share it. No function here allocates.
 */
#ifndef KEEL_PLATFORM_PORT_H
#define KEEL_PLATFORM_PORT_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Write a NUL-terminated string to the console (no newline added). */
void keel_port_write(const char* s);

/** Terminate the program with @p status (0 = success). Never returns. */
void keel_port_exit(int status) __attribute__((noreturn));

/** Monotonic counter for cost measurement; the unit is given by keel_port_counter_unit().
 *  Cortex-M7 on QEMU: instructions executed (derived from the board timer under -icount,
 *  see cortex_m7/counters.c). Hosted: nanoseconds of CLOCK_MONOTONIC. */
uint64_t keel_port_counter(void);
/** Unit of keel_port_counter(): "instructions" or "ns". */
const char* keel_port_counter_unit(void);

/** DWT cycle counter (CYCCNT) on Cortex-M; 0 where it does not exist or is not modelled. */
uint32_t keel_port_cycles(void);

/** Deepest stack use so far in bytes, from the painted stack (0 if not measured). */
uint32_t keel_port_stack_high_water(void);

#ifdef __cplusplus
}
#endif

#endif /* KEEL_PLATFORM_PORT_H */
