/* keel/platform/port.h for bare-metal Cortex-M7 on mps2-an500 (semihosting console and exit). */
#include "keel/platform/port.h"

#include "semihosting.h"

void keel_port_write(const char* s) { keel_semihost_write0(s); }

void keel_port_exit(int status) { keel_semihost_exit(status); }
