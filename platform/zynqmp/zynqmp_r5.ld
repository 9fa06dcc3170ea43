/* Memory map of the R5F images on the Zynq UltraScale+ (QEMU xlnx-zcu102, run with -m 128M, so DDR
 * is 0x00000000-0x07FFFFFF; tools/scripts/zynqmp-run). Everything is in DDR:
 *   0x00000000  64 bytes: the exception vectors, copied there by the reset handler, which then
 *               selects low vectors (SCTLR.V = 0; the R5 has no VBAR). Nothing is linked there.
 *               (On silicon 0x0 is the ATCM, where Xilinx's own start-up puts its vectors too.)
 *   0x00080000  the A53 release stub (src/a53_release.S, minorctl-a53-release.elf)
 *   0x00100000  this image; its first word is _start, the entry the stub gives PSCI CPU_ON
 *               (MINORCTL_ZYNQMP_R5_ENTRY in CMakeLists.txt, checked below).
 * In the image: vectors, code and constants, .data (loaded in place: no copy), .bss, the small
 * stacks of the exception modes, then the SVC-mode stack the firmware runs on (__stack_start,
 * __stack_end, painted at reset). There is no heap, and any allocation is a link error. */
MEMORY
{
  DDR (rwx) : ORIGIN = 0x00100000, LENGTH = 63M
}

__stack_size = DEFINED(__stack_size) ? __stack_size : 64K;  /* -Wl,--defsym=__stack_size=... */
/* each of UND, ABT, IRQ, FIQ: the fault report runs on the UND/ABT one (~0.5 KiB) */
__exception_stack_size = DEFINED(__exception_stack_size) ? __exception_stack_size : 1K;

ENTRY(_start)

SECTIONS
{
  .vectors : { KEEP(*(.vectors)) } > DDR

  .text : ALIGN(4)
  {
    *(.text .text.* .gnu.linkonce.t.*)
    *(.rodata .rodata.* .gnu.linkonce.r.*)
    . = ALIGN(4);
  } > DDR

  /* -fno-exceptions leaves only "cannot unwind" entries; kept for the rare library function */
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > DDR
  .ARM.exidx : { __exidx_start = .; *(.ARM.exidx* .gnu.linkonce.armexidx.*) __exidx_end = .; } > DDR

  .preinit_array : ALIGN(4) { __preinit_array_start = .; KEEP(*(.preinit_array*)) __preinit_array_end = .; } > DDR
  .init_array : ALIGN(4)
  {
    __init_array_start = .;
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array))
    __init_array_end = .;
  } > DDR
  /* never run (the image does not return through destructors), listed so they are not lost */
  .fini_array : ALIGN(4) { KEEP(*(SORT(.fini_array.*))) KEEP(*(.fini_array)) } > DDR

  /* The loader puts .data where it runs, so __data_load__ == __data_start__ and the reset handler's
   * copy does nothing; it stays for a loader that keeps .data elsewhere. */
  .data : ALIGN(4)
  {
    __data_start__ = .;
    *(.data .data.* .gnu.linkonce.d.*)
    . = ALIGN(4);
    __data_end__ = .;
  } > DDR
  __data_load__ = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(4)
  {
    __bss_start__ = .;
    *(.bss .bss.* .gnu.linkonce.b.*)
    *(COMMON)
    . = ALIGN(4);
    __bss_end__ = .;
  } > DDR

  /* Below the SVC stack, so that stack overflows into them (unused unless something faulted)
   * before it reaches .bss. 8-byte aligned as the AAPCS requires. */
  .exception_stacks (NOLOAD) : ALIGN(8)
  {
    __und_stack_start = .;  . += __exception_stack_size;  __und_stack_end = .;
    __abt_stack_start = .;  . += __exception_stack_size;  __abt_stack_end = .;
    __irq_stack_start = .;  . += __exception_stack_size;  __irq_stack_end = .;
    __fiq_stack_start = .;  . += __exception_stack_size;  __fiq_stack_end = .;
  } > DDR

  .stack (NOLOAD) : ALIGN(8)
  {
    __stack_start = .;
    . += __stack_size;
    __stack_end = .;
  } > DDR

  /DISCARD/ : { *(.note.GNU-stack) *(.gnu_debuglink) }
}

ASSERT(_start == ORIGIN(DDR), "minorctl: _start must be the image's first word (the PSCI entry)")
ASSERT(!DEFINED(__r5_entry) || _start == __r5_entry, "minorctl: _start is not at MINORCTL_ZYNQMP_R5_ENTRY, where the A53 stub starts the R5")
ASSERT(SIZEOF(.vectors) == 64, "minorctl: the vector table is 8 entries and 8 addresses (the reset handler copies 64 bytes to 0x0)")

/* Heap guard (docs/decisions/0001), shared with platform/cortex_m/mps2.ld: any allocator linked into
 * the image is a link error. */
INCLUDE heap_guard.ld
