// Start-up of the QEMU MPS2 images (an500 Cortex-M7, an386 Cortex-M4F): vector table, reset,
// fault handlers. QEMU's -kernel takes the initial SP and PC from the table at address 0.
#include <array>
#include <cstdint>

#include "minorctl/board/board.hpp"

extern "C" {
// Linker-script symbols (mps2.ld).
extern std::uint32_t __data_start__[], __data_end__[], __data_load__[], __bss_start__[],
    __bss_end__[];
extern void (*__preinit_array_start[])();
extern void (*__preinit_array_end[])();
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();

[[noreturn]] void Reset_Handler();
void minorctl_fault_trampoline();
void minorctl_board_init() noexcept;
[[noreturn]] void minorctl_board_main_returned(int status) noexcept;
[[noreturn]] void minorctl_fault_report(const std::uint32_t* frame) noexcept;
}

namespace {
using Vector = void (*)();
constexpr int kExternalInterrupts = 48;  // MPS2 boards use fewer; the rest report as unexpected
}  // namespace

// Naked and in assembly: nothing may touch a floating-point register before CPACR enables the FPU,
// and the stack is painted (for board::stack_peak_bytes) before anything is pushed on it.
extern "C" [[gnu::naked, noreturn]] void Reset_Handler() {
  asm volatile(
      "ldr r0, =0xE000ED88      \n"  // CPACR: full access to CP10 and CP11 (the FPU)
      "ldr r1, [r0]             \n"
      "orr r1, r1, #(0xF << 20) \n"
      "str r1, [r0]             \n"
      "dsb                      \n"
      "isb                      \n"
      "ldr r0, =__stack_start   \n"  // paint the whole (still empty) stack
      "ldr r1, =__stack_end     \n"
      "ldr r2, =%c0             \n"
      "1: cmp r0, r1            \n"
      "bhs 2f                   \n"
      "str r2, [r0], #4         \n"
      "b 1b                     \n"
      "2: ldr r0, =__data_start__ \n"  // .data from its load address in flash
      "ldr r1, =__data_end__    \n"
      "ldr r2, =__data_load__   \n"
      "3: cmp r0, r1            \n"
      "bhs 4f                   \n"
      "ldr r3, [r2], #4         \n"
      "str r3, [r0], #4         \n"
      "b 3b                     \n"
      "4: ldr r0, =__bss_start__ \n"  // .bss to zero
      "ldr r1, =__bss_end__     \n"
      "movs r2, #0              \n"
      "5: cmp r0, r1            \n"
      "bhs 6f                   \n"
      "str r2, [r0], #4         \n"
      "b 5b                     \n"
      "6: bl minorctl_board_init \n"  // static constructors
      "bl main                  \n"   // called from assembly: C++ forbids calling main
      "b minorctl_board_main_returned \n"
      ".ltorg                   \n" ::"i"(minorctl::board::kStackPaint));
}

extern "C" void minorctl_board_init() noexcept {
  for (auto* f = __preinit_array_start; f != __preinit_array_end; ++f) (*f)();
  for (auto* f = __init_array_start; f != __init_array_end; ++f) (*f)();
}

extern "C" void minorctl_board_main_returned(int status) noexcept {
  minorctl::board::exit(status == 0 ? minorctl::board::ExitCode::kSuccess
                                    : minorctl::board::ExitCode::kReturnedFromMain);
}

// Every fault and unexpected interrupt: find the stacked exception frame, then report.
extern "C" [[gnu::naked]] void minorctl_fault_trampoline() {
  asm volatile(
      "tst lr, #4     \n"  // EXC_RETURN bit 2: which stack held the frame
      "ite eq         \n"
      "mrseq r0, msp  \n"
      "mrsne r0, psp  \n"
      "b minorctl_fault_report \n");
}

namespace {
const char* exception_name(std::uint32_t number) noexcept {
  switch (number) {
    case 2: return "NMI";
    case 3: return "HardFault";
    case 4: return "MemManage";
    case 5: return "BusFault";
    case 6: return "UsageFault";
    case 11: return "SVCall";
    case 12: return "DebugMonitor";
    case 14: return "PendSV";
    case 15: return "SysTick";
    default: return number >= 16 ? "unexpected interrupt" : "reserved exception";
  }
}
std::uint32_t read_register(std::uintptr_t address) noexcept {
  return *reinterpret_cast<const volatile std::uint32_t*>(address);
}
}  // namespace

extern "C" void minorctl_fault_report(const std::uint32_t* frame) noexcept {
  using namespace minorctl::board;
  command_zero_torque();  // first, before anything that could fault again
  std::uint32_t ipsr = 0;
  asm volatile("mrs %0, ipsr" : "=r"(ipsr));
  const std::uint32_t number = ipsr & 0x1FFu;
  TextBuffer<200> text;
  text.put("FAULT: ").put(exception_name(number)).put(" (exception ").put_uint(number).put(")");
  text.put(" pc=").put_hex(frame[6]).put(" lr=").put_hex(frame[5]);
  text.put(" cfsr=")
      .put_hex(read_register(0xE000ED28))
      .put(" hfsr=")
      .put_hex(read_register(0xE000ED2C));
  text.put(" bfar=").put_hex(read_register(0xE000ED38)).put('\n');
  write(text.c_str());
  exit(ExitCode::kFault);
}

// The vector table, placed at address 0 by mps2.ld (KEEP: nothing references it). Every entry but
// reset goes to the fault report: this firmware uses no interrupts yet.
namespace {
struct VectorTable {
  const void* initial_sp;
  std::array<Vector, 15 + kExternalInterrupts> handlers;
};

constexpr std::array<Vector, 15 + kExternalInterrupts> make_handlers() {
  std::array<Vector, 15 + kExternalInterrupts> table{};
  for (auto& entry : table) entry = minorctl_fault_trampoline;
  table[0] = Reset_Handler;  // exception 1
  for (int reserved : {7, 8, 9, 10, 13})
    table[reserved - 1] = nullptr;  // reserved exception numbers
  return table;
}
}  // namespace

[[gnu::section(".vectors"), gnu::used]] const VectorTable g_vector_table{__stack_end,
                                                                         make_handlers()};
