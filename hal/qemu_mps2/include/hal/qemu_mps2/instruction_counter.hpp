#pragma once
/// @file
/// Counts executed instructions on QEMU with `-icount shift=0`: SysTick on the
/// processor clock then advances one tick per 40 instructions
/// (docs/benchmarks.md). Wraps of the 24-bit counter are counted in the SysTick
/// interrupt, so long regions are measured correctly.

#include <cstdint>

namespace radavoid::hal::qemu_mps2 {

/// QEMU mps2-an386: SysTick ticks per executed instruction is 1/40.
inline constexpr std::uint32_t kInstructionsPerTick = 40;

/// Starts SysTick (CSR = 7: enable, interrupt, processor clock; RVR = 0xFFFFFF).
void instruction_counter_start() noexcept;

/// Instructions executed since instruction_counter_start(), in steps of 40.
[[nodiscard]] std::uint64_t instructions_now() noexcept;

/// The SysTick interrupt of the QEMU images: counts one wrap.
extern "C" void SysTick_Handler() noexcept;

}  // namespace radavoid::hal::qemu_mps2
