// The board runtime every bare-metal image shares (Cortex-M7/M4F and Cortex-R5F): the assert handler,
// the zero-torque hook, the stack measurement, and the few C++ runtime symbols a no-OS image needs.
// Each board adds write() and exit() (platform/cortex_m/src/board.cpp: semihosting; platform/zynqmp/
// src/board.cpp: UART0 and a semihosting exit), its start-up and its fault handlers.
#include "minorctl/board/board.hpp"

namespace minorctl::board {

namespace {
std::uint32_t g_zero_torque_count = 0;
}  // namespace

[[gnu::weak]] void command_zero_torque() noexcept {
  ++g_zero_torque_count;
  write("zero torque commanded\n");
}

std::uint32_t zero_torque_count() noexcept { return g_zero_torque_count; }

std::uintptr_t stack_start() noexcept { return reinterpret_cast<std::uintptr_t>(__stack_start); }
std::uintptr_t stack_end() noexcept { return reinterpret_cast<std::uintptr_t>(__stack_end); }

std::size_t stack_peak_bytes() noexcept {
  const volatile std::uint32_t* word = __stack_start;
  while (word < __stack_end && *word == kStackPaint) ++word;
  return static_cast<std::size_t>(reinterpret_cast<std::uintptr_t>(__stack_end) -
                                  reinterpret_cast<std::uintptr_t>(word));
}

void stack_repaint(std::size_t margin_bytes) noexcept {
  std::uintptr_t sp = 0;
  asm volatile("mov %0, sp" : "=r"(sp));
  const std::uintptr_t limit = sp - margin_bytes;
  for (volatile std::uint32_t* word = __stack_start; reinterpret_cast<std::uintptr_t>(word) < limit;
       ++word) {
    *word = kStackPaint;
  }
}

}  // namespace minorctl::board

extern "C" {

void minorctl_assert_handler(const char* file, int line, const char* function,
                             const char* expression) noexcept {
  using namespace minorctl::board;
  command_zero_torque();  // first: the drives must not keep the last torque while we report
  TextBuffer<16> number;
  number.put_int(line);
  // Piece by piece: Eigen's function names are longer than any fixed line buffer.
  write("ASSERT FAILED: ");
  write(expression);
  write(" at ");
  write(file);
  write(":");
  write(number.c_str());
  if (function != nullptr) {
    write(" in ");
    write(function);
  }
  write("\n");
  minorctl::board::exit(ExitCode::kAssert);
}

// newlib's assert() (and so Eigen's eigen_assert) calls this; newlib's own version prints with fiprintf,
// which links the heap.
[[noreturn]] void __assert_func(const char* file, int line, const char* function,
                                const char* expression) {
  minorctl_assert_handler(file, line, function, expression);
}

// Static objects register their destructors here. The image never returns from main through
// destructors, so nothing is recorded (newlib's version may allocate its table).
int __aeabi_atexit(void*, void (*)(void*), void*) { return 0; }
int __cxa_atexit(void (*)(void*), void*, void*) { return 0; }
void* __dso_handle = nullptr;

// A pure virtual call or a std::terminate is a bug like a failed assert.
[[noreturn]] void __cxa_pure_virtual() {
  minorctl_assert_handler("?", 0, nullptr, "pure virtual call");
}
[[noreturn]] void abort() { minorctl_assert_handler("?", 0, nullptr, "abort()"); }

}  // extern "C"

// A class with a virtual destructor makes the compiler emit a deleting destructor that references
// operator delete; newlib's would pull in free() and trip the heap guard. Nothing is ever deleted
// (nothing can be allocated), so reaching one of these is a bug.
void operator delete(void*) noexcept {
  minorctl_assert_handler("?", 0, nullptr, "operator delete");
}
void operator delete(void*, std::size_t) noexcept {
  minorctl_assert_handler("?", 0, nullptr, "operator delete");
}
void operator delete[](void*) noexcept {
  minorctl_assert_handler("?", 0, nullptr, "operator delete[]");
}
void operator delete[](void*, std::size_t) noexcept {
  minorctl_assert_handler("?", 0, nullptr, "operator delete[]");
}
