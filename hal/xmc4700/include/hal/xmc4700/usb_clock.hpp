#pragma once
/// @file
/// The 48 MHz USB clock of the XMC4700 from its USB PLL, fed by OSC_HP (the
/// Position2Go's 40 MHz reference; clock_tree_init() starts OSC_HP first).
///
/// fVCO = fOSC x (NDIV + 1) / (PDIV + 1), inside 260..520 MHz; the PLL output
/// is fVCO / 2; fUSB = that / (USBDIV + 1). Plan: P = 10 (4 MHz at the
/// phase detector), N = 96: fVCO = 384 MHz (the value the device vendor's
/// start-up code uses with its 12 MHz crystal), 192 MHz out, USBDIV + 1 = 4:
/// exactly 48 MHz (USB full speed allows +-0.25 %).
///
/// Register facts (XMC4700 reference manual / SVD, SCU): USBPLLSTAT
/// 0x5000_4720 (VCOBYST 0, VCOLOCK 2), USBPLLCON 0x5000_4724 (VCOBYP 0,
/// VCOPWD 1, FINDIS 4, OSCDISCDIS 6, NDIV 14:8, PLLPWD 16, RESLD 18, PDIV
/// 27:24), USBCLKCR 0x5000_4618 (USBDIV 2:0, USBSEL 16: 0 = USB PLL), CLKSET
/// 0x5000_4604 (USBCEN 0).

#include <cstdint>

namespace radavoid::hal::xmc4700 {

struct UsbPllPlan {
  std::uint32_t reference_hz;
  std::uint32_t p;       ///< PDIV + 1
  std::uint32_t n;       ///< NDIV + 1
  std::uint32_t usbdiv;  ///< USBDIV + 1
  [[nodiscard]] constexpr std::uint64_t vco_hz() const noexcept {
    return static_cast<std::uint64_t>(reference_hz) * n / p;
  }
  [[nodiscard]] constexpr std::uint32_t usb_hz() const noexcept {
    return static_cast<std::uint32_t>(vco_hz() / 2U / usbdiv);
  }
};

inline constexpr UsbPllPlan kUsbPllPlan{40'000'000U, 10U, 96U, 4U};
static_assert(kUsbPllPlan.vco_hz() >= 260'000'000U && kUsbPllPlan.vco_hz() <= 520'000'000U, "USB VCO out of range");
static_assert(kUsbPllPlan.reference_hz % kUsbPllPlan.p == 0U && kUsbPllPlan.vco_hz() % (2U * kUsbPllPlan.usbdiv) == 0U,
              "exact division");
static_assert(kUsbPllPlan.usb_hz() == 48'000'000U, "USB full speed needs 48 MHz");
static_assert(kUsbPllPlan.p <= 16U && kUsbPllPlan.n <= 128U && kUsbPllPlan.usbdiv <= 8U, "field widths");

inline constexpr std::uintptr_t kScuUsbpllstat = 0x50004720U;
inline constexpr std::uintptr_t kScuUsbpllcon = 0x50004724U;
inline constexpr std::uintptr_t kScuUsbclkcr = 0x50004618U;
inline constexpr std::uint32_t kUsbpllstatVcolock = 1U << 2U;

enum class [[nodiscard]] UsbClockStatus : std::uint8_t{
    kOk = 0,
    kPllNoLock,  ///< the USB PLL did not lock within the bounded wait; the USB clock stays off
};

/// Programs the USB PLL, selects it for fUSB and enables the USB clock.
/// Bounded: gives up after a fixed number of lock polls.
UsbClockStatus usb_clock_init() noexcept;

}  // namespace radavoid::hal::xmc4700
