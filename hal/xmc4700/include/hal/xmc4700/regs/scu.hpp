#pragma once
/// @file
/// XMC4700 SCU: clock control, oscillator and PLLs, peripheral reset and clock gating, reset cause.
/// Written from the XMC4700 reference manual's register descriptions and the
/// public SVD (XMC4700.svd); only what the drivers use, names as in the manual.

#include <cstdint>

namespace radavoid::hal::xmc4700::reg {

// --- SCU: clock control unit ------------------------------------------------
inline constexpr std::uintptr_t kScuBase = 0x50004000U;
inline constexpr std::uintptr_t kScuClkBase = 0x50004600U;
inline constexpr std::uintptr_t kScuClkClkset = kScuClkBase + 0x04U;
inline constexpr std::uintptr_t kScuClkSysclkcr = kScuClkBase + 0x0CU;  ///< SYSDIV 7:0, SYSSEL 16
inline constexpr std::uintptr_t kScuClkCpuclkcr = kScuClkBase + 0x10U;  ///< CPUDIV 0
inline constexpr std::uintptr_t kScuClkPbclkcr = kScuClkBase + 0x14U;   ///< PBDIV 0
inline constexpr std::uintptr_t kScuClkCcuclkcr = kScuClkBase + 0x20U;  ///< CCUDIV 0
inline constexpr std::uintptr_t kScuClkWdtclkcr = kScuClkBase + 0x24U;  ///< WDTDIV 7:0, WDTSEL 17:16
inline constexpr std::uintptr_t kScuClkCgatclr0 = kScuClkBase + 0x48U;
inline constexpr std::uintptr_t kScuClkCgatclr1 = kScuClkBase + 0x54U;
inline constexpr std::uintptr_t kScuClkCgatclr2 = kScuClkBase + 0x60U;
inline constexpr std::uintptr_t kScuClkCgatclr3 = kScuClkBase + 0x6CU;
inline constexpr unsigned kSysclkcrSysselPos = 16U;

// --- SCU: oscillator and PLL -----------------------------------------------
inline constexpr std::uintptr_t kScuOscBase = 0x50004700U;
inline constexpr std::uintptr_t kScuOscOschpctrl = kScuOscBase + 0x04U;  ///< MODE 5:4, OSCVAL 19:16
inline constexpr unsigned kOschpctrlModePos = 4U;
inline constexpr unsigned kOschpctrlOscvalPos = 16U;

inline constexpr std::uintptr_t kScuPllBase = 0x50004710U;
inline constexpr std::uintptr_t kScuPllPllstat = kScuPllBase + 0x00U;
inline constexpr std::uintptr_t kScuPllPllcon0 = kScuPllBase + 0x04U;
inline constexpr std::uintptr_t kScuPllPllcon1 =
    kScuPllBase + 0x08U;  ///< K1DIV 6:0, NDIV 14:8, K2DIV 22:16, PDIV 27:24
inline constexpr std::uintptr_t kScuPllPllcon2 = kScuPllBase + 0x0CU;  ///< PINSEL 0, K1INSEL 8
inline constexpr std::uint32_t kPllstatVcobyst = 1U << 0U;
inline constexpr std::uint32_t kPllstatVcolock = 1U << 2U;
/// PLLLV | PLLHV | PLLSP: the oscillator watchdog sees a usable OSC_HP.
inline constexpr std::uint32_t kPllstatOscUsable = (1U << 7U) | (1U << 8U) | (1U << 9U);
inline constexpr std::uint32_t kPllcon0Vcobyp = 1U << 0U;
inline constexpr std::uint32_t kPllcon0Vcopwd = 1U << 1U;
inline constexpr std::uint32_t kPllcon0Findis = 1U << 4U;
inline constexpr std::uint32_t kPllcon0Oscdiscdis = 1U << 6U;
inline constexpr std::uint32_t kPllcon0Pllpwd = 1U << 16U;
inline constexpr std::uint32_t kPllcon0Oscres = 1U << 17U;
inline constexpr std::uint32_t kPllcon0Resld = 1U << 18U;
inline constexpr unsigned kPllcon1NdivPos = 8U;
inline constexpr unsigned kPllcon1K2divPos = 16U;
inline constexpr unsigned kPllcon1PdivPos = 24U;

// --- SCU: peripheral reset ---------------------------------------------------
inline constexpr std::uintptr_t kScuResetBase = 0x50004400U;
inline constexpr std::uintptr_t kScuResetPrclr0 = kScuResetBase + 0x14U;
inline constexpr std::uintptr_t kScuResetPrclr1 = kScuResetBase + 0x20U;
inline constexpr std::uintptr_t kScuResetPrclr2 = kScuResetBase + 0x2CU;
inline constexpr std::uintptr_t kScuResetPrclr3 = kScuResetBase + 0x38U;
inline constexpr std::uint32_t kPr1Ports = 1U << 9U;

// --- SCU: peripheral reset status, clock gating, reset cause ------------------
inline constexpr std::uintptr_t kScuResetRststat = kScuResetBase + 0x00U;  ///< RSTSTAT 7:0 reset cause
inline constexpr std::uintptr_t kScuResetRstclr = kScuResetBase + 0x08U;   ///< RSCLR bit 0 clears RSTSTAT
inline constexpr std::uint32_t kRststatWdt = 1U << 5U;                     ///< reset cause: watchdog (32)
[[nodiscard]] constexpr std::uintptr_t scu_prstat(unsigned n) noexcept {
  return kScuResetBase + 0x0CU + n * 0x0CU;
}
[[nodiscard]] constexpr std::uintptr_t scu_prclr(unsigned n) noexcept {
  return kScuResetBase + 0x14U + n * 0x0CU;
}
[[nodiscard]] constexpr std::uintptr_t scu_cgatstat(unsigned n) noexcept {
  return kScuClkBase + 0x40U + n * 0x0CU;
}
[[nodiscard]] constexpr std::uintptr_t scu_cgatclr(unsigned n) noexcept {
  return kScuClkBase + 0x48U + n * 0x0CU;
}
inline constexpr std::uint32_t kClksetUsbcen = 1U << 0U;
inline constexpr std::uint32_t kClksetCcucen = 1U << 4U;
inline constexpr std::uint32_t kClksetWdtcen = 1U << 5U;

// --- SCU: USB PLL (the addresses with its driver, usb_clock.hpp) ----------------
inline constexpr std::uint32_t kUsbpllconVcobyp = 1U << 0U;
inline constexpr std::uint32_t kUsbpllconFindis = 1U << 4U;
inline constexpr std::uint32_t kUsbpllconOscdiscdis = 1U << 6U;
inline constexpr std::uint32_t kUsbpllconResld = 1U << 18U;

static_assert(kScuPllPllcon1 == 0x50004718U);
static_assert(kScuResetPrclr2 == 0x5000442CU);
static_assert(scu_prclr(2) == kScuResetPrclr2 && scu_prclr(0) == kScuResetPrclr0 && scu_prclr(3) == kScuResetPrclr3);
static_assert(scu_prstat(2) == 0x50004424U);
static_assert(scu_cgatclr(0) == kScuClkCgatclr0 && scu_cgatclr(2) == kScuClkCgatclr2 &&
              scu_cgatclr(3) == kScuClkCgatclr3);
static_assert(scu_cgatstat(2) == 0x50004658U);
static_assert(kScuOscOschpctrl == 0x50004704U && kScuClkSysclkcr == 0x5000460CU);

}  // namespace radavoid::hal::xmc4700::reg
