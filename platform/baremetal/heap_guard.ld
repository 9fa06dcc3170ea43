/* Heap guard (docs/decisions/0001), pulled into every bare-metal linker script (platform/cortex_m/mps2.ld,
 * platform/zynqmp/zynqmp_r5.ld) with INCLUDE heap_guard.ld; the link finds it through -L
 * platform/baremetal (platform/baremetal/firmware.cmake). Nothing in the image may allocate. There is no
 * _sbrk provider (no nosys.specs), and if any allocator or operator new is linked in, the link fails
 * here, naming it. The map file (<image>.map, "Archive member included to satisfy reference by file")
 * shows who pulled it. */
ASSERT(!DEFINED(malloc) && !DEFINED(_malloc_r), "minorctl heap guard: malloc linked into the image (see the map file for who calls it)")
ASSERT(!DEFINED(calloc) && !DEFINED(_calloc_r), "minorctl heap guard: calloc linked into the image (see the map file for who calls it)")
ASSERT(!DEFINED(realloc) && !DEFINED(_realloc_r), "minorctl heap guard: realloc linked into the image (see the map file for who calls it)")
ASSERT(!DEFINED(memalign) && !DEFINED(_memalign_r) && !DEFINED(aligned_alloc), "minorctl heap guard: memalign/aligned_alloc linked into the image")
ASSERT(!DEFINED(free) && !DEFINED(_free_r), "minorctl heap guard: free linked into the image (see the map file for who calls it)")
ASSERT(!DEFINED(_sbrk) && !DEFINED(_sbrk_r) && !DEFINED(sbrk), "minorctl heap guard: an sbrk provider is linked into the image")
ASSERT(!DEFINED(_Znwj) && !DEFINED(_Znaj) && !DEFINED(_ZnwjRKSt9nothrow_t) && !DEFINED(_ZnajRKSt9nothrow_t), "minorctl heap guard: operator new linked into the image (see the map file for who calls it)")
ASSERT(!DEFINED(_ZnwjSt11align_val_t) && !DEFINED(_ZnajSt11align_val_t), "minorctl heap guard: aligned operator new linked into the image")

