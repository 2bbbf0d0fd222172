#include "hal/xmc4700/clock_tree.hpp"

#include "hal/xmc4700/mmio.hpp"
#include "hal/xmc4700/registers.hpp"

namespace radavoid::hal::xmc4700 {
namespace {

constexpr std::uint32_t kInternalOscillator_hz = 24'000'000U;
/// OSCVAL: the oscillator watchdog compares fOSC / (OSCVAL + 1) with 2.5 MHz.
constexpr std::uint32_t kOscWatchdogReference_hz = 2'500'000U;
constexpr std::uint32_t kOscval = kPllPlan.reference_hz / kOscWatchdogReference_hz - 1U;
static_assert(kOscval <= 15U, "OSCVAL is a 4-bit field");
/// Upper bounds of the status polls, in loop iterations (each well over a
/// cycle): the oscillator needs a few ms, the VCO lock tens of us.
constexpr std::uint32_t kOscillatorPolls = 2'000'000U;
constexpr std::uint32_t kLockPolls = 200'000U;
/// K2 steps from about 24 MHz up to the final frequency (VCO 288 MHz):
/// 24, 48, 72, 96, 144 MHz, 50 us settling after each.
constexpr std::uint32_t kK2Steps[] = {12U, 6U, 4U, 3U, kPllPlan.k2};

bool wait_for(std::uintptr_t address, std::uint32_t mask, std::uint32_t expected, std::uint32_t polls) noexcept {
  for (std::uint32_t i = 0; i < polls; ++i) {
    if ((mmio::read(address) & mask) == expected) return true;
  }
  return false;
}

std::uint32_t pllcon1(std::uint32_t k2) noexcept {
  return mmio::field(kPllPlan.n - 1U, reg::kPllcon1NdivPos, 7U) | mmio::field(k2 - 1U, reg::kPllcon1K2divPos, 7U) |
         mmio::field(kPllPlan.p - 1U, reg::kPllcon1PdivPos, 4U);
}

}  // namespace

namespace {
std::uint32_t g_cpu_clock_hz = kInternalOscillator_hz;
}  // namespace

std::uint32_t cpu_clock_hz() noexcept {
  return g_cpu_clock_hz;
}

ClockStatus clock_tree_init() noexcept {
  // 1. Flash access time for the final frequency before anything speeds up.
  mmio::modify(reg::kFlash0Fcon, reg::kFconWspflashMask, kFlashCyclesPerAccess);

  // 2. PLL block powered (the oscillator watchdog lives in it), OSC_HP on in
  //    external-clock mode with the watchdog reference divider, PLL input OSC_HP.
  mmio::modify(reg::kScuPllPllcon0, reg::kPllcon0Vcopwd | reg::kPllcon0Pllpwd, 0U);
  mmio::modify(reg::kScuOscOschpctrl,
               mmio::field_mask(reg::kOschpctrlModePos, 2U) | mmio::field_mask(reg::kOschpctrlOscvalPos, 4U),
               mmio::field(0U, reg::kOschpctrlModePos, 2U) | mmio::field(kOscval, reg::kOschpctrlOscvalPos, 4U));
  mmio::modify(reg::kScuPllPllcon2, 1U, 0U);  // PINSEL = OSC_HP
  mmio::modify(reg::kScuPllPllcon0, reg::kPllcon0Oscres, 0U);
  if (!wait_for(reg::kScuPllPllstat, reg::kPllstatOscUsable, reg::kPllstatOscUsable, kOscillatorPolls)) {
    return ClockStatus::kOscillatorNotUsable;
  }

  // 3. Bypass, disconnect the input, program P and N with a large K2
  //    (output near 24 MHz), reconnect and wait for lock.
  mmio::modify(reg::kScuPllPllcon0, reg::kPllcon0Vcobyp, reg::kPllcon0Vcobyp);
  mmio::modify(reg::kScuPllPllcon0, reg::kPllcon0Findis, reg::kPllcon0Findis);
  mmio::write(reg::kScuPllPllcon1, pllcon1(kK2Steps[0]));
  mmio::modify(reg::kScuPllPllcon0, reg::kPllcon0Oscdiscdis, reg::kPllcon0Oscdiscdis);
  mmio::modify(reg::kScuPllPllcon0, reg::kPllcon0Findis, 0U);
  mmio::modify(reg::kScuPllPllcon0, reg::kPllcon0Resld, reg::kPllcon0Resld);
  if (!wait_for(reg::kScuPllPllstat, reg::kPllstatVcolock, reg::kPllstatVcolock, kLockPolls)) {
    return ClockStatus::kPllNoLock;
  }

  // 4. Normal mode, then the system clock from the PLL, all dividers 1.
  mmio::modify(reg::kScuPllPllcon0, reg::kPllcon0Vcobyp, 0U);
  if (!wait_for(reg::kScuPllPllstat, reg::kPllstatVcobyst, 0U, kLockPolls)) return ClockStatus::kPllNoNormalMode;
  mmio::write(reg::kScuClkCpuclkcr, 0U);
  mmio::write(reg::kScuClkPbclkcr, 0U);
  mmio::write(reg::kScuClkCcuclkcr, 0U);
  mmio::write(reg::kScuClkSysclkcr, 1U << reg::kSysclkcrSysselPos);  // SYSSEL = PLL, SYSDIV = 1
  mmio::modify(reg::kScuPllPllcon0, reg::kPllcon0Oscdiscdis, 0U);

  // 5. Step K2 down to the final frequency.
  for (const std::uint32_t k2 : kK2Steps) {
    mmio::write(reg::kScuPllPllcon1, pllcon1(k2));
    g_cpu_clock_hz = static_cast<std::uint32_t>(kPllPlan.vco_hz() / k2);
    delay_us(50U);
  }
  return ClockStatus::kOk;
}

}  // namespace radavoid::hal::xmc4700
