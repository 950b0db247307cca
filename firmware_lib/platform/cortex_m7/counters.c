/* Cost counters on Cortex-M7 / mps2-an500.
 *
 * DWT CYCCNT (ARMv7-M ARM C1.8): the real cycle counter of an M7 part. It is enabled and read
 * here so the same image reports cycles on hardware. QEMU 7.2 does not model the DWT
 * (0xE0001000 is an unimplemented, read-as-zero region), so under QEMU it reads 0.
 *
 * Instruction count under QEMU: with `-icount shift=N` QEMU advances virtual time by exactly
 * 2^N ns per guest instruction, and every device clock follows virtual time. The board's CMSDK
 * APB timer 0 (0x40000000) counts down at the 25 MHz SYSCLK (40 ns per tick), so
 *     instructions = ticks * 40 / 2^N.
 * The images run with shift=6 (KEEL_QEMU_ICOUNT_SHIFT): 64 ns per instruction = 1.6 ticks, so
 * rounding ticks * 40 / 64 recovers the instruction count to within one instruction (checked in
 * the README against a block of 10000 NOPs: 10000 NOPs = 16000 ticks at shift 6, 250 at shift 0).
 * The 32-bit down-counter is extended to 64 bits on every read (reads must come less than
 * 2^32 ticks = 2.7e9 instructions apart). The count is deterministic: under -icount QEMU ends a
 * translation block at each device access, so the count is exact at the read.
 * This is an instruction count, not an M7 cycle count (no caches, wait states, dual issue or FP
 * latencies are modelled); on hardware use CYCCNT.
 */
#include "keel/platform/port.h"

#include <stdint.h>

#define DEMCR (*(volatile uint32_t*)0xE000EDFCu)
#define DWT_CTRL (*(volatile uint32_t*)0xE0001000u)
#define DWT_CYCCNT (*(volatile uint32_t*)0xE0001004u)
#define DWT_LAR (*(volatile uint32_t*)0xE0001FB0u)

#define TIMER0_CTRL (*(volatile uint32_t*)0x40000000u)
#define TIMER0_VALUE (*(volatile uint32_t*)0x40000004u)
#define TIMER0_RELOAD (*(volatile uint32_t*)0x40000008u)

/* Must match the -icount shift passed to QEMU (the CTest command and the README use 0). */
#ifndef KEEL_QEMU_ICOUNT_SHIFT
#define KEEL_QEMU_ICOUNT_SHIFT 6
#endif
#define KEEL_MPS2_SYSCLK_NS 40u /* 1e9 / 25 MHz */

static int keel_counters_started;
static uint32_t keel_timer_last;  /* last TIMER0_VALUE read */
static uint64_t keel_timer_ticks; /* ticks elapsed since keel_counters_start() */

static void keel_counters_start(void) {
  DEMCR |= (1u << 24);  /* TRCENA */
  DWT_LAR = 0xC5ACCE55u; /* unlock (needed on some M7 parts) */
  DWT_CYCCNT = 0u;
  DWT_CTRL |= 1u;        /* CYCCNTENA */
  TIMER0_CTRL = 0u;
  TIMER0_RELOAD = 0xFFFFFFFFu;
  TIMER0_VALUE = 0xFFFFFFFFu;
  TIMER0_CTRL = 1u;      /* enable, PCLK source, no interrupt */
  keel_timer_last = 0xFFFFFFFFu;
  keel_timer_ticks = 0u;
  keel_counters_started = 1;
}

uint32_t keel_port_cycles(void) {
  if (!keel_counters_started) keel_counters_start();
  return DWT_CYCCNT;
}

uint64_t keel_port_counter(void) {
  if (!keel_counters_started) keel_counters_start();
  const uint32_t now = TIMER0_VALUE;
  keel_timer_ticks += (uint32_t)(keel_timer_last - now); /* down-counter, modulo 2^32 */
  keel_timer_last = now;
  /* Round to nearest: the tick is 40 / 2^shift instructions. */
  const uint64_t half = (1u << KEEL_QEMU_ICOUNT_SHIFT) / 2u;
  return (keel_timer_ticks * KEEL_MPS2_SYSCLK_NS + half) >> KEEL_QEMU_ICOUNT_SHIFT;
}

const char* keel_port_counter_unit(void) { return "instructions"; }
