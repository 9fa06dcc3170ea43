@ Start-up of the R5F images (platform/zynqmp): the exception vectors, the reset handler and the
@ exception entries, up to the first C++ call. ARM code: the R5 takes every exception in ARM state
@ (SCTLR.TE = 0); everything it calls is Thumb-2 (toolchains/cortex-r5f.cmake). In assembly because
@ nothing may touch a floating-point register before the FPU is on, and the stack is painted (for
@ board::stack_peak_bytes) before anything is pushed on it.
#include "minorctl/zynqmp/startup_constants.h"

    .syntax unified
    .arm

@ The vector table, the image's first 64 bytes (zynqmp_r5.ld): 8 "ldr pc, [pc, #24]" and the 8
@ addresses they load. Position independent, so the reset handler can copy it to 0x0. Every entry
@ but reset goes to the fault report: this firmware uses no interrupts yet.
    .section .vectors, "ax", %progbits
    .global _start
    .type _start, %function
_start:
    ldr pc, [pc, #24]   @ 0x00 reset
    ldr pc, [pc, #24]   @ 0x04 undefined instruction
    ldr pc, [pc, #24]   @ 0x08 SVC
    ldr pc, [pc, #24]   @ 0x0C prefetch abort
    ldr pc, [pc, #24]   @ 0x10 data abort
    ldr pc, [pc, #24]   @ 0x14 reserved
    ldr pc, [pc, #24]   @ 0x18 IRQ
    ldr pc, [pc, #24]   @ 0x1C FIQ
    .word minorctl_reset
    .word minorctl_undef_entry
    .word minorctl_svc_entry
    .word minorctl_prefetch_abort_entry
    .word minorctl_data_abort_entry
    .word minorctl_reserved_entry
    .word minorctl_irq_entry
    .word minorctl_fiq_entry
    .size _start, . - _start

    .text
    .type minorctl_reset, %function
minorctl_reset:
    cpsid if                         @ no interrupts are used yet
    @ The FPU first: CPACR full access to CP10 and CP11, then FPEXC.EN.
    mrc p15, 0, r0, c1, c0, 2
    orr r0, r0, #(0xF << 20)
    mcr p15, 0, r0, c1, c0, 2
    isb
    mov r0, #FPEXC_EN
    vmsr fpexc, r0
    @ The vectors: the R5 resets with high vectors (0xFFFF0000, OCM, which on silicon belongs to
    @ the boot firmware) and has no VBAR, so the table goes to 0x0 and SCTLR.V is cleared.
    ldr r0, =_start
    mov r1, #0
    ldm r0!, {r2-r9}
    stm r1!, {r2-r9}
    ldm r0!, {r2-r9}
    stm r1!, {r2-r9}
    dsb
    mrc p15, 0, r0, c1, c0, 0
    bic r0, r0, #SCTLR_V
    mcr p15, 0, r0, c1, c0, 0
    isb
    @ A small stack for each exception mode (zynqmp_r5.ld), then back to SVC, where main runs.
    cps #MODE_UND
    ldr sp, =__und_stack_end
    cps #MODE_ABT
    ldr sp, =__abt_stack_end
    cps #MODE_IRQ
    ldr sp, =__irq_stack_end
    cps #MODE_FIQ
    ldr sp, =__fiq_stack_end
    cps #MODE_SVC
    ldr sp, =__stack_end
    @ Paint the whole (still empty) SVC stack.
    ldr r0, =__stack_start
    ldr r1, =__stack_end
    ldr r2, =STACK_PAINT
1:  cmp r0, r1
    strlo r2, [r0], #4
    blo 1b
    @ .data from its load address (the same address when the loader put it in place).
    ldr r0, =__data_start__
    ldr r1, =__data_end__
    ldr r2, =__data_load__
    cmp r0, r2
    beq 3f
2:  cmp r0, r1
    ldrlo r3, [r2], #4
    strlo r3, [r0], #4
    blo 2b
3:  @ .bss to zero.
    ldr r0, =__bss_start__
    ldr r1, =__bss_end__
    mov r2, #0
4:  cmp r0, r1
    strlo r2, [r0], #4
    blo 4b
    bl minorctl_board_init           @ cycle counter, UART, static constructors (Thumb: bl becomes blx)
    bl main                          @ called from assembly: C++ forbids calling main
    bl minorctl_board_main_returned  @ does not return
    .ltorg
    .size minorctl_reset, . - minorctl_reset

@ The exception entries: r0 = which (FAULT_* in startup_constants.h), r1 = SPSR, r2 = the address
@ of the instruction that was executing, then minorctl_fault_common. The return address in LR is
@ relative to that instruction by an amount that depends on the exception (and, for undefined
@ instructions and SVC, on the Thumb bit of SPSR).
    .type minorctl_undef_entry, %function
minorctl_undef_entry:
    mrs r1, spsr
    tst r1, #PSR_T
    subeq r2, lr, #4
    subne r2, lr, #2
    mov r0, #FAULT_UNDEFINED
    b minorctl_fault_common
    .size minorctl_undef_entry, . - minorctl_undef_entry

    .type minorctl_svc_entry, %function
minorctl_svc_entry:
    mrs r1, spsr
    tst r1, #PSR_T
    subeq r2, lr, #4
    subne r2, lr, #2
    mov r0, #FAULT_SVC
    b minorctl_fault_common
    .size minorctl_svc_entry, . - minorctl_svc_entry

    .type minorctl_prefetch_abort_entry, %function
minorctl_prefetch_abort_entry:
    mrs r1, spsr
    sub r2, lr, #4
    mov r0, #FAULT_PREFETCH_ABORT
    b minorctl_fault_common
    .size minorctl_prefetch_abort_entry, . - minorctl_prefetch_abort_entry

    .type minorctl_data_abort_entry, %function
minorctl_data_abort_entry:
    mrs r1, spsr
    sub r2, lr, #8
    mov r0, #FAULT_DATA_ABORT
    b minorctl_fault_common
    .size minorctl_data_abort_entry, . - minorctl_data_abort_entry

    .type minorctl_reserved_entry, %function
minorctl_reserved_entry:
    mrs r1, spsr
    mov r2, lr
    mov r0, #FAULT_RESERVED
    b minorctl_fault_common
    .size minorctl_reserved_entry, . - minorctl_reserved_entry

    .type minorctl_irq_entry, %function
minorctl_irq_entry:
    mrs r1, spsr
    sub r2, lr, #4
    mov r0, #FAULT_IRQ
    b minorctl_fault_common
    .size minorctl_irq_entry, . - minorctl_irq_entry

    .type minorctl_fiq_entry, %function
minorctl_fiq_entry:
    mrs r1, spsr
    sub r2, lr, #4
    mov r0, #FAULT_FIQ
    b minorctl_fault_common
    .size minorctl_fiq_entry, . - minorctl_fiq_entry

@ r3 = the interrupted mode's LR (a banked register: read by switching to that mode for two
@ instructions, interrupts masked; r4 holds this mode because r0-r7 are banked in no mode), then the
@ report in C++ on this mode's own stack.
    .type minorctl_fault_common, %function
minorctl_fault_common:
    mrs r4, cpsr
    and r3, r1, #PSR_MODE_MASK
    cmp r3, #MODE_USR
    moveq r3, #MODE_SYS              @ user and system mode share their registers
    orr r3, r3, #(PSR_I | PSR_F)
    msr cpsr_c, r3
    mov r3, lr
    msr cpsr_c, r4
    bic sp, sp, #7                   @ the AAPCS wants 8-byte alignment at the call
    bl minorctl_fault_report         @ does not return
    .size minorctl_fault_common, . - minorctl_fault_common
