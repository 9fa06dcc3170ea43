# Cortex-M4F with the single-precision FPU (fpv4-sp-d16), e.g. STM32F4; QEMU board mps2-an386.
# The control core runs in float here: any double arithmetic is soft-float and ~50x slower, so
#  -Wdouble-promotion (an error with -Werror) flags every implicit float -> double in project code, and
#  the target checks reject an image that links a soft-double helper (__aeabi_d*, __aeabi_f2d, ...).
# -fsingle-precision-constant is deliberately NOT used: it silently changes the meaning of literals
# (also inside Eigen) and the M4F results would then differ from a host float build of the same code.
set(MINORCTL_TARGET_CORE m4f)
set(MINORCTL_TARGET_SCALAR float)
set(MINORCTL_TARGET_BOARD mps2)   # platform/cortex_m
set(MINORCTL_QEMU_MACHINE mps2-an386)
set(MINORCTL_TARGET_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
set(MINORCTL_TARGET_CXX_FLAGS "-Wdouble-promotion")
include(${CMAKE_CURRENT_LIST_DIR}/arm-none-eabi.cmake)
