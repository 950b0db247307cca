/* keel/platform/port.h for hosted Linux (x86-64 host build, aarch64 under qemu-aarch64). */
#define _POSIX_C_SOURCE 199309L
#include "keel/platform/port.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

void keel_port_write(const char* s) { fputs(s, stdout); }

void keel_port_exit(int status) {
  fflush(stdout);
  exit(status);
}

uint64_t keel_port_counter(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (uint64_t)t.tv_sec * 1000000000u + (uint64_t)t.tv_nsec;
}

const char* keel_port_counter_unit(void) { return "ns"; }

uint32_t keel_port_cycles(void) { return 0u; }

uint32_t keel_port_stack_high_water(void) { return 0u; }
