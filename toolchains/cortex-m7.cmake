# Cortex-M7 with the double-precision FPU (fpv5-d16), e.g. STM32H7; QEMU board mps2-an500.
# The control core runs in double here.
set(MINORCTL_TARGET_CORE m7)
set(MINORCTL_TARGET_SCALAR double)
set(MINORCTL_TARGET_BOARD mps2)   # platform/cortex_m
set(MINORCTL_QEMU_MACHINE mps2-an500)
set(MINORCTL_TARGET_CPU_FLAGS "-mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard")
set(MINORCTL_TARGET_CXX_FLAGS "")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
