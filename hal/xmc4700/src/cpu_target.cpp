// Cortex-M4 primitives of the target build: the busy wait and interrupt
// masking (the host tests link recording implementations instead).
#include "hal/xmc4700/clock_tree.hpp"

namespace radavoid::hal::xmc4700 {

void delay_us(std::uint32_t us) noexcept {
  // The loop body is at least 3 cycles (subs, bne taken): a conservative wait.
  std::uint32_t loops = (cpu_clock_hz() / 3'000'000U) * us + 1U;
  asm volatile(
      "1: subs %0, %0, #1\n"
      "   bne 1b\n"
      : "+r"(loops)::"cc");
}

}  // namespace radavoid::hal::xmc4700

#include "hal/xmc4700/cpu.hpp"

namespace radavoid::hal::xmc4700 {

std::uint32_t irq_save() noexcept {
  std::uint32_t primask = 0;
  asm volatile("mrs %0, primask\n cpsid i" : "=r"(primask)::"memory");
  return primask;
}

void irq_restore(std::uint32_t state) noexcept {
  asm volatile("msr primask, %0" ::"r"(state) : "memory");
}

}  // namespace radavoid::hal::xmc4700
