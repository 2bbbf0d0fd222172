#include "hal/xmc4700/systick_clock.hpp"

#include "hal/cortex_m/system_registers.hpp"
#include "hal/xmc4700/mmio.hpp"
#include "hal/xmc4700/registers.hpp"

namespace radavoid::hal::xmc4700 {

void SysTickClock::start(std::uint32_t cpu_hz) noexcept {
  ticks_per_us_ = cpu_hz / 1'000'000U;
  reload_ = cpu_hz / 1000U - 1U;
  mmio::write(cortex_m::kSystCsr, 0U);
  mmio::write(cortex_m::kSystRvr, reload_);
  mmio::write(cortex_m::kSystCvr, 0U);
  mmio::write(cortex_m::kSystCsr,
              cortex_m::kSystCsrEnable | cortex_m::kSystCsrTickint | cortex_m::kSystCsrClksourceCpu);
}

std::uint64_t SysTickClock::now_us() const noexcept {
  // Re-read until no millisecond tick happened in between.
  std::uint64_t ms_before = 0;
  std::uint32_t counter = 0;
  std::uint64_t ms_after = 0;
  do {
    ms_before = milliseconds_;
    counter = mmio::read(cortex_m::kSystCvr);
    ms_after = milliseconds_;
  } while (ms_before != ms_after);
  return ms_after * 1000U + (reload_ - counter) / ticks_per_us_;
}

}  // namespace radavoid::hal::xmc4700
