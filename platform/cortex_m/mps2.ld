/* Memory map of QEMU's MPS2 an500 (Cortex-M7) and an386 (Cortex-M4F): 4 MiB at 0x0 (code, loaded
 * by -kernel), 4 MiB of RAM at 0x20000000. Stack at the top of RAM, with the symbols __stack_start
 * and __stack_end for stack painting. There is no heap, and any allocation is a link error. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}

__stack_size = DEFINED(__stack_size) ? __stack_size : 64K;  /* -Wl,--defsym=__stack_size=... */

ENTRY(Reset_Handler)

SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > FLASH

  .text : ALIGN(4)
  {
    *(.text .text.* .gnu.linkonce.t.*)
    *(.rodata .rodata.* .gnu.linkonce.r.*)
    . = ALIGN(4);
  } > FLASH

  /* -fno-exceptions leaves only "cannot unwind" entries; kept for the rare library function */
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > FLASH

  .preinit_array : ALIGN(4) { __preinit_array_start = .; KEEP(*(.preinit_array*)) __preinit_array_end = .; } > FLASH
  .init_array : ALIGN(4)
  {
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > FLASH
  /* never run (the image does not return through destructors), listed so they are not lost */
  .fini_array : ALIGN(4) { KEEP(*(SORT(.fini_array.*))) KEEP(*(.fini_array)) } > FLASH

  .data : ALIGN(4)
  {
    __data_start__ = .;
    *(.data .data.* .gnu.linkonce.d.*)
    . = ALIGN(4);
    __data_end__ = .;
  } > RAM AT > FLASH
  __data_load__ = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(4)
  {
    __bss_start__ = .;
    *(.bss .bss.* .gnu.linkonce.b.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end__ = .;
  } > RAM

  /* The stack: the top __stack_size bytes of RAM, 8-byte aligned as the AAPCS requires. */
  .stack (ORIGIN(RAM) + LENGTH(RAM) - __stack_size) (NOLOAD) : ALIGN(8)
  {
    __stack_start = .;
    . += __stack_size;
    __stack_end = .;
  } > RAM

  /DISCARD/ : { *(.note.GNU-stack) *(.gnu_debuglink) }
}

ASSERT(__bss_end__ <= __stack_start, "minorctl: .data + .bss overlap the stack: reduce RAM use or __stack_size")

/* Heap guard (docs/decisions/0001): any allocator linked into the image is a link error. */
INCLUDE heap_guard.ld
