#include "hal/xmc4700/usb_clock.hpp"

#include "hal/xmc4700/clock_tree.hpp"
#include "hal/xmc4700/mmio.hpp"
#include "hal/xmc4700/registers.hpp"

namespace radavoid::hal::xmc4700 {
namespace {

constexpr std::uint32_t kVcobyp = reg::kUsbpllconVcobyp;
constexpr std::uint32_t kFindis = reg::kUsbpllconFindis;
constexpr std::uint32_t kOscdiscdis = reg::kUsbpllconOscdiscdis;
constexpr std::uint32_t kResld = reg::kUsbpllconResld;
constexpr std::uint32_t kClksetUsbcen = reg::kClksetUsbcen;
/// Lock polls, 10 us apart: 20 ms, far more than the PLL's lock time.
constexpr unsigned kLockPolls = 2000U;

}  // namespace

UsbClockStatus usb_clock_init() noexcept {
  // Bypass and disconnect the input, set the dividers with the PLL powered,
  // reconnect, restart the lock detection and wait for the lock.
  mmio::write(kScuUsbpllcon, mmio::read(kScuUsbpllcon) | kVcobyp | kFindis);
  const std::uint32_t dividers = mmio::field(kUsbPllPlan.n - 1U, 8U, 7U) | mmio::field(kUsbPllPlan.p - 1U, 24U, 4U);
  mmio::write(kScuUsbpllcon, dividers | kFindis);
  mmio::write(kScuUsbpllcon, dividers | kFindis | kOscdiscdis);
  mmio::write(kScuUsbpllcon, dividers | kOscdiscdis);
  mmio::write(kScuUsbpllcon, dividers | kOscdiscdis | kResld);
  bool locked = false;
  for (unsigned i = 0; i < kLockPolls && !locked; ++i) {
    locked = (mmio::read(kScuUsbpllstat) & kUsbpllstatVcolock) != 0U;
    if (!locked) delay_us(10U);
  }
  if (!locked) return UsbClockStatus::kPllNoLock;
  mmio::write(kScuUsbclkcr, kUsbPllPlan.usbdiv - 1U);  // USBSEL 0: the USB PLL
  mmio::write(reg::kScuClkClkset, kClksetUsbcen);
  return UsbClockStatus::kOk;
}

}  // namespace radavoid::hal::xmc4700
