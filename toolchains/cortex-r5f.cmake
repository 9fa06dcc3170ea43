# Cortex-R5F with the double-precision FPU (vfpv3-d16), the real-time core of the Zynq UltraScale+
# (e.g. the ZCU102's RPU); QEMU board xlnx-zcu102 (qemu-system-aarch64, tools/scripts/zynqmp-run).
# The control core runs in double here, as on the M7.
# Thumb-2, not ARM: the libraries this links (newlib, libm, libstdc++) are Thumb-2 in every
# multilib GCC offers for this CPU (thumb/v7+fp/hard), the code is ~25 % smaller (it has to fit the
# R5's 64 KiB TCMs on a real board) and the R5 runs both at about the same speed. The exception
# vectors and their entry stubs are ARM code (the R5 takes exceptions in ARM state, SCTLR.TE = 0);
# platform/zynqmp/src/startup.S says so with .arm.
set(MINORCTL_TARGET_CORE r5f)
set(MINORCTL_TARGET_SCALAR double)
set(MINORCTL_TARGET_BOARD zynqmp_r5)   # platform/zynqmp
set(MINORCTL_QEMU_MACHINE xlnx-zcu102)
set(MINORCTL_TARGET_CPU_FLAGS "-mcpu=cortex-r5 -mthumb -mfpu=vfpv3-d16 -mfloat-abi=hard")
set(MINORCTL_TARGET_CXX_FLAGS "")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
