#pragma once
/// @file
/// Instruction-count benchmarks on QEMU mps2-an386 (docs/benchmarks.md). Each
/// figure is printed as "bench <name> <value> instr" for tools/bench.

#include <cstdint>

#include "hal/qemu_mps2/instruction_counter.hpp"

namespace radavoid::bench {

/// Instructions per call of `fn`, averaged over `calls` calls (the counter's
/// resolution is 40 instructions, so many calls are needed for small kernels).
/// The empty-loop cost is subtracted.
template <class Fn>
std::uint64_t instructions_per_call(Fn&& fn, std::uint32_t calls) noexcept {
  const std::uint64_t t0 = hal::qemu_mps2::instructions_now();
  for (std::uint32_t i = 0; i < calls; ++i) {
    fn();
    asm volatile("" ::: "memory");
  }
  const std::uint64_t t1 = hal::qemu_mps2::instructions_now();
  for (std::uint32_t i = 0; i < calls; ++i) asm volatile("" ::: "memory");
  const std::uint64_t t2 = hal::qemu_mps2::instructions_now();
  const std::uint64_t work = t1 - t0;
  const std::uint64_t overhead = t2 - t1;
  return (work > overhead ? work - overhead : 0U) / calls;
}

/// Prints one figure.
void report(const char* name, std::uint64_t value, const char* unit) noexcept;

}  // namespace radavoid::bench
