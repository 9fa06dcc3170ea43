// The first stage on the ZCU102 under QEMU: the R5 does not leave reset by itself (with
// boot-cpu=rpu-cpu[0] QEMU starts nothing), so the machine's boot CPU, A53 core 0 (AArch64), starts
// it through PSCI, which QEMU implements itself (conduit SMC), and then turns itself off.
//   CPU_ON (SMC64 0xC4000003): x1 = the R5's MPIDR affinity (QEMU's CPU index 4, rpu-cpu[0]),
//   x2 = its entry (R5_ENTRY, given with --defsym: MINORCTL_ZYNQMP_R5_ENTRY), x3 = context (unused).
//   CPU_OFF (0x84000002): does not return; the wfi loop is for a PSCI that refuses.
// Linked at 0x00080000 (CMakeLists.txt), below the R5 image (platform/zynqmp/zynqmp_r5.ld).
    .text
    .global _start
_start:
    ldr x0, =0xC4000003
    ldr x1, =R5_MPIDR
    ldr x2, =R5_ENTRY
    mov x3, #0
    smc #0
    ldr x0, =0x84000002
    smc #0
1:  wfi
    b 1b
    .ltorg
