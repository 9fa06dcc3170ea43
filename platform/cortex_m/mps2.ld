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

/* Heap guard (docs/decisions/0001): nothing in the image may allocate. There is no _sbrk provider
 * (no nosys.specs), and if any allocator or operator new is linked in, the link fails here, naming it.
 * The map file (<image>.map, "Archive member included to satisfy reference by file") shows who pulled it. */
ASSERT(!DEFINED(malloc) && !DEFINED(_malloc_r), "minorctl heap guard: malloc linked into the image (see the map file for who calls it)")
ASSERT(!DEFINED(calloc) && !DEFINED(_calloc_r), "minorctl heap guard: calloc linked into the image (see the map file for who calls it)")
ASSERT(!DEFINED(realloc) && !DEFINED(_realloc_r), "minorctl heap guard: realloc linked into the image (see the map file for who calls it)")
ASSERT(!DEFINED(memalign) && !DEFINED(_memalign_r) && !DEFINED(aligned_alloc), "minorctl heap guard: memalign/aligned_alloc linked into the image")
ASSERT(!DEFINED(free) && !DEFINED(_free_r), "minorctl heap guard: free linked into the image (see the map file for who calls it)")
ASSERT(!DEFINED(_sbrk) && !DEFINED(_sbrk_r) && !DEFINED(sbrk), "minorctl heap guard: an sbrk provider is linked into the image")
ASSERT(!DEFINED(_Znwj) && !DEFINED(_Znaj) && !DEFINED(_ZnwjRKSt9nothrow_t) && !DEFINED(_ZnajRKSt9nothrow_t), "minorctl heap guard: operator new linked into the image (see the map file for who calls it)")
ASSERT(!DEFINED(_ZnwjSt11align_val_t) && !DEFINED(_ZnajSt11align_val_t), "minorctl heap guard: aligned operator new linked into the image")
