#include "startup.hpp"

#include <cstddef>
#include <cstdint>

#include "hal/cortex_m/system_registers.hpp"
#include "hal/volatile_reg.hpp"

// Symbols from the board's linker script.
extern "C" {
extern std::uint32_t __data_load_start[];
extern std::uint32_t __data_start[];
extern std::uint32_t __data_end[];
extern std::uint32_t __bss_start[];
extern std::uint32_t __bss_end[];
extern void (*__init_array_start[])();
extern std::uint32_t __stack_bottom[];
extern std::uint32_t __stack_top[];
extern void (*__init_array_end[])();
}

namespace radavoid::board {
namespace {

using hal::reg;
using namespace hal::cortex_m;  // the system control block's addresses and bits
/// Written over the unused stack at reset; the deepest overwritten word is the high-water mark.
constexpr std::uint32_t kStackPaint = 0x5AC3A55CU;
/// Words left unpainted below the reset handler's own frame.
constexpr std::uintptr_t kPaintMarginBytes = 256U;

}  // namespace

std::uint32_t stack_high_water_bytes() noexcept {
  const volatile std::uint32_t* w = __stack_bottom;
  while (w < __stack_top && *w == kStackPaint) ++w;
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(__stack_top) -
                                    reinterpret_cast<std::uintptr_t>(w));
}

std::uint32_t stack_size_bytes() noexcept {
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(__stack_top) -
                                    reinterpret_cast<std::uintptr_t>(__stack_bottom));
}

void cortex_m4_reset(const void* vector_table, int (*app_main)()) noexcept {
  // The FPU first: the compiler may use FP registers from here on.
  reg(kScbCpacr) = reg(kScbCpacr) | kCpacrCp10Cp11Full;
  asm volatile("dsb\n isb" ::: "memory");
  reg(kScbVtor) = static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(vector_table));
  // Separate fault handlers for memory, bus and usage faults; divide by zero traps.
  reg(kScbShcsr) = reg(kScbShcsr) | kShcsrMemBusUsageEnable;
  reg(kScbCcr) = reg(kScbCcr) | kCcrDiv0Trap;

  // Paint the stack below this frame (the main stack is the only one), so
  // stack_high_water_bytes() can tell how deep it ever went.
  std::uintptr_t sp = 0;
  asm volatile("mov %0, sp" : "=r"(sp));
  for (volatile std::uint32_t* w = __stack_bottom; reinterpret_cast<std::uintptr_t>(w) + kPaintMarginBytes < sp; ++w) {
    *w = kStackPaint;
  }

  // Word loops through volatile pointers so the compiler cannot turn them
  // into library calls before the C environment exists.
  const volatile std::uint32_t* src = __data_load_start;
  for (volatile std::uint32_t* dst = __data_start; dst < __data_end; ++dst, ++src) *dst = *src;
  for (volatile std::uint32_t* dst = __bss_start; dst < __bss_end; ++dst) *dst = 0U;
  asm volatile("dsb\n isb" ::: "memory");

  for (auto** ctor = __init_array_start; ctor < __init_array_end; ++ctor) (**ctor)();

  (void)app_main();
  fault(FaultKind::kMainReturned, 0U, 0U, 0U);
}

}  // namespace radavoid::board
