/* Linker script for Keel images on `qemu-system-arm -M mps2-an500` (Cortex-M7).
 *
 * QEMU 7.2 memory map of this board (`info mtree`, hw/arm/mps2.c):
 *   0x00000000-0x003fffff  ZBT SSRAM1 (4 MiB)   -> FLASH here: vectors, code, constants, .data image
 *   0x20000000-0x203fffff  ZBT SSRAM2&3 (4 MiB) -> RAM: .data, .bss, stack
 *   0x60000000-0x60ffffff  PSRAM (16 MiB, unused)
 * QEMU boots from the vector table at 0 (initial SP, reset vector) and loads ELF segments at their
 * load (LMA) addresses, so .data is copied from flash by the startup code as on a real MCU.
 * The sizes are the board's, far above a real M7 (e.g. 1-2 MiB flash, 0.5-1 MiB SRAM): the size
 * report, not this script, says whether an image fits a given part.
 */
ENTRY(Reset_Handler)

__stack_size__ = DEFINED(__stack_size__) ? __stack_size__ : 0x10000; /* 64 KiB */

MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH

  .text : ALIGN(4)
  {
    *(.text .text.* .gnu.linkonce.t.*)
    *(.glue_7) *(.glue_7t) *(.vfp11_veneer) *(.v4_bx)
  } > FLASH

  .rodata : ALIGN(8)
  {
    *(.rodata .rodata.* .gnu.linkonce.r.*)
  } > FLASH

  /* Unwind index of library C code (newlib is built with unwind tables). Nothing reads it:
   * there is no unwinder in the image (checked by keel_check_no_exceptions). */
  .ARM.exidx : { *(.ARM.exidx* .gnu.linkonce.armexidx.*) } > FLASH
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH

  .preinit_array : ALIGN(4)
  {
    __preinit_array_start = .;
    KEEP(*(.preinit_array))
    __preinit_array_end = .;
  } > FLASH
  .init_array : ALIGN(4)
  {
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH
  /* Destructors never run (the image exits through semihosting); keep them out of the image. */
  /DISCARD/ : { *(.fini_array*) *(.fini) *(.dtors*) }

  .data : ALIGN(8)
  {
    __data_start__ = .;
    *(.data .data.* .gnu.linkonce.d.*)
    . = ALIGN(8);
    __data_end__ = .;
  } > RAM AT > FLASH
  __data_load__ = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(8)
  {
    __bss_start__ = .;
    *(.bss .bss.* .gnu.linkonce.b.*)
    *(COMMON)
    . = ALIGN(8);
    __bss_end__ = .;
  } > RAM

  /* The stack takes the top of RAM; no heap region exists at all (no `end`, no `__heap_start`). */
  __stack_top__ = ORIGIN(RAM) + LENGTH(RAM);
  __stack_limit__ = __stack_top__ - __stack_size__;
  ASSERT(__bss_end__ <= __stack_limit__, "keel: .data + .bss + stack do not fit in RAM")

  .ARM.attributes 0 : { *(.ARM.attributes) }
}
