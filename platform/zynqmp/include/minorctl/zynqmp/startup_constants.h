/* Constants shared by the R5 start-up in assembly (src/startup.S) and in C++ (src/startup.cpp):
 * only #defines, so the assembler can read them. */
#ifndef MINORCTL_ZYNQMP_STARTUP_CONSTANTS_H
#define MINORCTL_ZYNQMP_STARTUP_CONSTANTS_H

/* CPSR/SPSR mode field and bits (ARMv7-R) */
#define MODE_USR 0x10
#define MODE_FIQ 0x11
#define MODE_IRQ 0x12
#define MODE_SVC 0x13
#define MODE_ABT 0x17
#define MODE_UND 0x1B
#define MODE_SYS 0x1F
#define PSR_MODE_MASK 0x1F
#define PSR_T 0x20
#define PSR_F 0x40
#define PSR_I 0x80

#define SCTLR_V (1 << 13) /* high vectors at 0xFFFF0000 */
#define FPEXC_EN 0x40000000

/* must equal minorctl::board::kStackPaint (static_assert in startup.cpp) */
#define STACK_PAINT 0xC0FFEE5A

/* which exception reached the fault report: its vector offset */
#define FAULT_UNDEFINED 0x04
#define FAULT_SVC 0x08
#define FAULT_PREFETCH_ABORT 0x0C
#define FAULT_DATA_ABORT 0x10
#define FAULT_RESERVED 0x14
#define FAULT_IRQ 0x18
#define FAULT_FIQ 0x1C

#endif
