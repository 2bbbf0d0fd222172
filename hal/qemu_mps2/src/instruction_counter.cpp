#include "hal/qemu_mps2/instruction_counter.hpp"

#include "hal/cortex_m/system_registers.hpp"
#include "hal/volatile_reg.hpp"

namespace radavoid::hal::qemu_mps2 {
namespace {

using cortex_m::kSystCsr;
using cortex_m::kSystCvr;
using cortex_m::kSystRvr;
using hal::reg;
constexpr std::uint32_t kReload = cortex_m::kSystReloadMax;
constexpr std::uint32_t kCsrEnableTickintProcessorClock =
    cortex_m::kSystCsrEnable | cortex_m::kSystCsrTickint | cortex_m::kSystCsrClksourceCpu;

volatile std::uint32_t g_wraps = 0;

}  // namespace

void instruction_counter_start() noexcept {
  reg(kSystCsr) = 0U;
  reg(kSystRvr) = kReload;
  reg(kSystCvr) = 0U;  // any write clears the counter
  g_wraps = 0U;
  reg(kSystCsr) = kCsrEnableTickintProcessorClock;
  // The counter reads 0 until its first tick reloads it from RVR; counting
  // from then on keeps instructions_now() monotonic.
  for (std::uint32_t i = 0; i < 1000U && reg(kSystCvr) == 0U; ++i) {
  }
}

std::uint64_t instructions_now() noexcept {
  std::uint32_t wraps_before = 0;
  std::uint32_t current = 0;
  std::uint32_t wraps_after = 0;
  do {
    wraps_before = g_wraps;
    current = reg(kSystCvr);
    wraps_after = g_wraps;
  } while (wraps_before != wraps_after);
  const std::uint64_t ticks = (static_cast<std::uint64_t>(wraps_after) << 24U) + (kReload - current);
  return ticks * kInstructionsPerTick;
}

extern "C" void SysTick_Handler() noexcept {
  g_wraps = g_wraps + 1U;
}

}  // namespace radavoid::hal::qemu_mps2
