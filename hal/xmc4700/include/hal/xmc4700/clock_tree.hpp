#pragma once
/// @file
/// The XMC4700 clock tree of the Position2Go: OSC_HP fed with the board's
/// 40 MHz reference (the same clock as the LMX2491's), main PLL to 144 MHz.
///
/// Why 144 MHz and not the stock firmware's 140 MHz: it is the device's
/// maximum (more time for the frame pipeline), and it divides the default ADC
/// sample rate exactly: 144 MHz / 675 = 213 333.3 Hz, i.e. 64 samples in
/// exactly 300 us, where 140 MHz would need 656.25 timer ticks per sample.
/// PLL: P = 5 (8 MHz at the phase detector), N = 36 (VCO 288 MHz, inside
/// 260..520 MHz), K2 = 2. fCPU = fPERIPH = fCCU = fSYS = 144 MHz.

#include <cstdint>

namespace radavoid::hal::xmc4700 {

struct PllPlan {
  std::uint32_t reference_hz;
  std::uint32_t p;
  std::uint32_t n;
  std::uint32_t k2;
  [[nodiscard]] constexpr std::uint32_t phase_detector_hz() const noexcept { return reference_hz / p; }
  [[nodiscard]] constexpr std::uint64_t vco_hz() const noexcept {
    return static_cast<std::uint64_t>(reference_hz) * n / p;
  }
  [[nodiscard]] constexpr std::uint32_t output_hz() const noexcept { return static_cast<std::uint32_t>(vco_hz() / k2); }
};

inline constexpr PllPlan kPllPlan{40'000'000U, 5U, 36U, 2U};
inline constexpr std::uint32_t kSystemClock_hz = kPllPlan.output_hz();
/// Flash cycles per access at 144 MHz (FCON.WSPFLASH), as the device vendor sets it.
inline constexpr std::uint32_t kFlashCyclesPerAccess = 4U;

static_assert(kPllPlan.vco_hz() >= 260'000'000U && kPllPlan.vco_hz() <= 520'000'000U, "VCO out of range");
static_assert(kPllPlan.phase_detector_hz() >= 4'000'000U && kPllPlan.phase_detector_hz() <= 16'000'000U,
              "VCO input out of range");
static_assert(kSystemClock_hz == 144'000'000U, "the firmware is timed for 144 MHz");
// 64 samples in the default 300 us chirp: 43 200 cycles / 64 = 675 cycles per sample.
static_assert((kSystemClock_hz / 1'000'000U * 300U) % 64U == 0U, "default sample clock divides exactly");

enum class [[nodiscard]] ClockStatus : std::uint8_t{
    kOk = 0,
    kOscillatorNotUsable,  ///< OSC_HP did not reach the oscillator watchdog's window in time
    kPllNoLock,            ///< the VCO did not lock in time
    kPllNoNormalMode,      ///< the PLL did not leave bypass mode
};

/// Switches fSYS from the internal 24 MHz oscillator to the main PLL at
/// kSystemClock_hz, stepping K2 down so the core supply sees no load jump.
/// Flash wait states are set first. Every wait is bounded; on an error the
/// system keeps running from the internal oscillator.
ClockStatus clock_tree_init() noexcept;

/// fCPU in Hz, as last set (24 MHz before clock_tree_init succeeds).
[[nodiscard]] std::uint32_t cpu_clock_hz() noexcept;

/// Busy-waits at least `us` microseconds at the current fCPU.
void delay_us(std::uint32_t us) noexcept;

}  // namespace radavoid::hal::xmc4700
