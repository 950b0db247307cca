/* Cortex-M7 bare-metal startup for Keel firmware images (ARMv7-M Architecture Reference Manual,
 * B1.5 "Exception model"; linker symbols from mps2_an500.ld).
 *
 * Reset_Handler, in order:
 *   1. enable CP10/CP11 (the FPU) in CPACR, then DSB/ISB, before any floating-point instruction:
 *      with -mfloat-abi=hard even a VMOV or VPUSH traps (UsageFault NOCP) while the FPU is off;
 *   2. copy .data from its load address in flash, zero .bss;
 *   3. paint the stack with a pattern so the image can report its deepest stack use;
 *   4. run the static constructors (.preinit_array, .init_array); no destructors (-fno-use-cxa-atexit
 *      and the program never returns to a caller);
 *   5. call main() and hand its status to keel_port_exit().
 * This file is C and does no floating-point work; the copy loops are compiled with
 * -fno-tree-loop-distribute-patterns so they are not turned into memcpy/memset calls.
 */
#include <stdint.h>

#include "keel/platform/port.h"
#include "semihosting.h"

extern uint32_t __data_load__[], __data_start__[], __data_end__[];
extern uint32_t __bss_start__[], __bss_end__[];
extern uint32_t __stack_limit__[], __stack_top__[];
typedef void (*keel_init_fn)(void);
extern keel_init_fn __preinit_array_start[], __preinit_array_end[];
extern keel_init_fn __init_array_start[], __init_array_end[];

int main(void);

#define KEEL_STACK_PAINT 0xC0FFEE11u

/* System Control Block registers (ARMv7-M ARM B3.2.2). */
#define SCB_CPACR (*(volatile uint32_t*)0xE000ED88u)
#define SCB_CCR (*(volatile uint32_t*)0xE000ED14u)

static void keel_enable_fpu(void) {
  SCB_CPACR |= (3u << 20) | (3u << 22); /* CP10, CP11: full access */
  __asm__ volatile("dsb\n\tisb" ::: "memory");
}

void Reset_Handler(void) __attribute__((noreturn));
void Reset_Handler(void) {
  keel_enable_fpu();
  SCB_CCR |= (1u << 4); /* DIV_0_TRP: integer division by zero faults instead of returning 0 */

  for (uint32_t *src = __data_load__, *dst = __data_start__; dst < __data_end__;) *dst++ = *src++;
  for (uint32_t* dst = __bss_start__; dst < __bss_end__;) *dst++ = 0u;

  uint32_t sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  for (uint32_t* p = __stack_limit__; (uint32_t)(uintptr_t)p < sp - 64u; ++p) *p = KEEL_STACK_PAINT;

  for (keel_init_fn* f = __preinit_array_start; f < __preinit_array_end; ++f) (*f)();
  for (keel_init_fn* f = __init_array_start; f < __init_array_end; ++f) (*f)();

  keel_port_exit(main());
}

uint32_t keel_port_stack_high_water(void) {
  const uint32_t* p = __stack_limit__;
  while (p < __stack_top__ && *p == KEEL_STACK_PAINT) ++p;
  return (uint32_t)((uintptr_t)__stack_top__ - (uintptr_t)p);
}

/* Any fault ends the run with a distinct status and the fault status registers, so a CTest
 * failure says what happened instead of hanging QEMU. */
static void keel_hex32(char* out, uint32_t v) {
  for (int i = 7; i >= 0; --i) {
    out[i] = "0123456789abcdef"[v & 0xFu];
    v >>= 4;
  }
  out[8] = '\0';
}

void keel_fault_handler(void) __attribute__((noreturn));
void keel_fault_handler(void) {
  char buf[9];
  uint32_t ipsr;
  __asm__ volatile("mrs %0, ipsr" : "=r"(ipsr));
  keel_semihost_write0("keel: fault, IPSR=");
  keel_hex32(buf, ipsr);
  keel_semihost_write0(buf);
  keel_semihost_write0(" CFSR=");
  keel_hex32(buf, *(volatile uint32_t*)0xE000ED28u);
  keel_semihost_write0(buf);
  keel_semihost_write0(" HFSR=");
  keel_hex32(buf, *(volatile uint32_t*)0xE000ED2Cu);
  keel_semihost_write0(buf);
  keel_semihost_write0("\n");
  keel_semihost_exit(3);
}

/* Vector table (ARMv7-M ARM B1.5.3): initial SP, 15 system exceptions, 32 MPS2 interrupts. */
#define KEEL_NUM_IRQ 32
typedef void (*keel_vector)(void);
__attribute__((section(".isr_vector"), used)) const keel_vector keel_vector_table[16 + KEEL_NUM_IRQ] = {
    (keel_vector)(uintptr_t)__stack_top__,
    Reset_Handler,
    keel_fault_handler, /* NMI */
    keel_fault_handler, /* HardFault */
    keel_fault_handler, /* MemManage */
    keel_fault_handler, /* BusFault */
    keel_fault_handler, /* UsageFault */
    0, 0, 0, 0,
    keel_fault_handler, /* SVCall */
    keel_fault_handler, /* DebugMonitor */
    0,
    keel_fault_handler, /* PendSV */
    keel_fault_handler, /* SysTick */
    [16 ... 16 + KEEL_NUM_IRQ - 1] = keel_fault_handler,
};
