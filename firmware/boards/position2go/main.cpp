// The Position2Go firmware's entry point (the composition root on the board).
//
// What runs: the reset cause, the 144 MHz clock tree, the SysTick time base,
// the status LED, the power-on self-test, the watchdog, the RF chain powered
// up in the documented order, and the radar front end acquiring frames of
// the default configuration, which main counts and releases (the
// application pipeline comes later). The power amplifier is switched on only
// after the LMX2491 has been programmed and read back correctly; a failed
// read-back (every 100 ms) switches the chain off and brings it up again.
// The flight-controller UART is brought up only once its pins are confirmed
// (board_config.hpp). Nothing is commanded. When the USB host link is
// enabled, the application-side connector is a CDC-ACM port that carries a
// health record of the log stream every second (not tried on a board).
#include "../cortex_m4/startup.hpp"
#include "../cortex_m4/vectors.hpp"
#include "board.hpp"
#include "firmware/app/application.hpp"
#include "firmware/led_pattern.hpp"
#include "firmware/log/log_records.hpp"
#include "firmware/self_test.hpp"
#include "hal/usb/cdc_acm.hpp"
#include "hal/xmc4700/clock_tree.hpp"
#include "hal/xmc4700/cpu.hpp"
#include "hal/xmc4700/radar_front_end.hpp"
#include "hal/xmc4700/systick_clock.hpp"
#include "hal/xmc4700/usb0_device.hpp"
#include "hal/xmc4700/usb0_registers.hpp"
#include "hal/xmc4700/usb_clock.hpp"
#include "hal/xmc4700/watchdog.hpp"

namespace {
using namespace radavoid;
using hal::xmc4700::BitBangSpi;

constexpr std::uint32_t kWatchdogTimeout_ms = 500U;
/// PLL read-back period: a silently reset PLL keeps the PA on at most this long.
constexpr std::uint64_t kChipCheckPeriod_us = 100'000U;
/// Frames are "arriving" while the last one is younger than this.
constexpr std::uint64_t kAcquiringTimeout_us = 500'000U;
constexpr std::uint8_t kSampleIrqPriority = 0U;  // highest: sample instants
constexpr std::uint8_t kChirpIrqPriority = 1U;
constexpr std::uint8_t kFcUartIrqPriority = 8U;

hal::xmc4700::SysTickClock g_clock;
hal::xmc4700::Xmc4700Watchdog g_watchdog;
BitBangSpi g_bgt_spi{board::kBgtSpi};
BitBangSpi g_pll_spi{board::kPllSpi};
BitBangSpi g_pga_spi{board::kPgaSpi};
[[gnu::section(".dsram2")]] std::uint16_t g_frame_a[kAcquisitionFrameCodes];
[[gnu::section(".dsram2")]] std::uint16_t g_frame_b[kAcquisitionFrameCodes];
hal::xmc4700::Xmc4700RadarFrontEnd<BitBangSpi, BitBangSpi, BitBangSpi> g_radar{
    g_bgt_spi, g_pll_spi, g_pga_spi, board::kRfPins, g_clock, g_frame_a, g_frame_b};
hal::xmc4700::UsicUart g_fc_uart;
volatile std::uint32_t g_frames_ready = 0;
/// Last BGT24MTR12 temperature (for the log stream, once it exists).
float g_bgt_temperature_c = 0.0f;
constexpr std::uint32_t kTemperatureEveryNthCheck = 10U;

// USB host link: CDC-ACM port on USB0 carrying the log stream.
hal::usb::CdcAcm g_usb_port;
hal::xmc4700::Usb0Device g_usb;
bool g_usb_up = false;
fw::log::LogEncoder g_log;
std::uint8_t g_log_frame[fw::log::kMaxFrameBytes];
constexpr std::uint64_t kHealthPeriod_us = 1'000'000U;

bool bring_up_usb() noexcept {
  if (hal::xmc4700::usb_clock_init() != hal::xmc4700::UsbClockStatus::kOk) return false;
  if (g_usb_port.init(hal::usb::CdcAcmConfig{}, &g_usb) != hal::usb::CdcStatus::kOk) return false;
  hal::xmc4700::Usb0Config cfg;
  cfg.irq_priority = board::kUsbIrqPriority;
  return g_usb.init(cfg, g_usb_port) == hal::xmc4700::Usb0Status::kOk;
}

/// A health record on the USB port (refused and dropped when no host reads).
void log_health(std::uint32_t frames, std::uint64_t now_us) noexcept {
  const hal::RadarHealth radar = g_radar.health();
  fw::log::HealthRecord h;
  const fw::log::HealthCounter counters[] = {
      {fw::kHealthFrames, frames},
      {fw::kHealthRadarOverruns, radar.overruns},
      {fw::kHealthRadarChipFaults, radar.chip_faults},
      {fw::kHealthLogDropped, g_usb_port.stats().writes_refused},
  };
  for (const auto& c : counters) h.counters[h.count++] = c;
  const std::size_t n = g_log.health(frames, now_us, h, g_log_frame);
  if (n > 0U) (void)g_usb_port.write(std::span<const std::uint8_t>(g_log_frame, n));
}

void on_frame_ready(void* /*context*/) noexcept { g_frames_ready = g_frames_ready + 1U; }

/// Programs the default configuration with the PA off, reads the PLL back,
/// and only then switches the PA on and starts acquiring.
bool bring_up_radar() noexcept {
  hal::RadarConfig config;
  config.tx_enabled = false;
  if (g_radar.configure(config) != hal::RadarStatus::kOk) return false;
  if (g_radar.check_chips() != hal::RadarStatus::kOk) return false;
  config.tx_enabled = true;
  if (g_radar.configure(config) != hal::RadarStatus::kOk) return false;
  return g_radar.start() == hal::RadarStatus::kOk;
}

}  // namespace

static_assert(board::kFcUartIrq == 90U, "IRQ90_Handler below serves the FC UART's service request");
static_assert(hal::xmc4700::kChirpStartIrq == 7U && hal::xmc4700::kSampleTickIrq == 56U,
              "IRQ7_Handler / IRQ56_Handler below serve the acquisition");
extern "C" void IRQ7_Handler() noexcept { g_radar.on_chirp_start(); }
extern "C" void IRQ56_Handler() noexcept { g_radar.on_sample_tick(); }
extern "C" void IRQ90_Handler() noexcept { g_fc_uart.on_interrupt(); }
static_assert(board::kUsbIrq == 107U && hal::xmc4700::usb0::kUsbIrq == board::kUsbIrq,
              "IRQ107_Handler below serves USB0");
extern "C" void IRQ107_Handler() noexcept { g_usb.on_interrupt(); }
extern "C" void SysTick_Handler() noexcept { g_clock.on_tick(); }

extern "C" int app_main() {
  g_watchdog.capture_reset_cause();
  (void)hal::xmc4700::peripheral_enable(hal::xmc4700::peripheral::kPorts);
  board::led_init();
  if (hal::xmc4700::clock_tree_init() != hal::xmc4700::ClockStatus::kOk) {
    // Still on the internal oscillator: no radar timing is possible.
    board::fault(board::FaultKind::kHardFault, 0U, 0U, static_cast<std::uint32_t>(__LINE__));
  }
  g_clock.start(hal::xmc4700::cpu_clock_hz());
  if (fw::run_self_test() != 0U) {
    board::fault(board::FaultKind::kAssert, 0U, 0U, static_cast<std::uint32_t>(__LINE__));
  }
  g_watchdog.start(kWatchdogTimeout_ms);

  g_bgt_spi.init();
  g_pll_spi.init();
  g_pga_spi.init();
  g_radar.set_frame_ready_callback(on_frame_ready, nullptr);
  bool radar_up = g_radar.init(board::kAcquisition) == hal::RadarStatus::kOk && bring_up_radar();
  hal::xmc4700::nvic_enable(hal::xmc4700::kSampleTickIrq, kSampleIrqPriority);
  hal::xmc4700::nvic_enable(hal::xmc4700::kChirpStartIrq, kChirpIrqPriority);

  if constexpr (board::kFcUartConfirmed) {
    if (g_fc_uart.init(board::kFcUart) == hal::xmc4700::UartStatus::kOk) {
      hal::xmc4700::nvic_enable(board::kFcUartIrq, kFcUartIrqPriority);
    }
  }

  if constexpr (board::kUsbHostLinkEnabled) g_usb_up = bring_up_usb();

  std::uint64_t next_check_us = g_clock.now_us() + kChipCheckPeriod_us;
  std::uint64_t next_health_us = g_clock.now_us() + kHealthPeriod_us;
  std::uint64_t last_frame_us = 0;
  std::uint32_t frames_counted = 0;
  std::uint32_t checks = 0;
  for (;;) {
    g_watchdog.kick();
    const std::uint64_t now_us = g_clock.now_us();
    g_radar.poll();
    hal::RawFrame frame;
    if (g_radar.acquire_frame(frame) == hal::RadarStatus::kOk) {
      // The application pipeline will process the frame here.
      ++frames_counted;
      last_frame_us = now_us;
      g_radar.release_frame();
    }
    if (now_us >= next_check_us) {
      next_check_us = now_us + kChipCheckPeriod_us;
      if (!radar_up || g_radar.check_chips() != hal::RadarStatus::kOk) {
        // PA off first (stop, then the configure inside bring-up starts with TX off).
        g_radar.stop();
        radar_up = bring_up_radar();
      }
      if (++checks % kTemperatureEveryNthCheck == 0U) {
        (void)g_radar.read_temperature_c(board::kBgtAnalogOut, board::kAdcReference_mV, g_bgt_temperature_c);
      }
    }
    if (g_usb_up && now_us >= next_health_us) {
      next_health_us = now_us + kHealthPeriod_us;
      log_health(frames_counted, now_us);
    }
    const bool acquiring = last_frame_us != 0U && now_us - last_frame_us < kAcquiringTimeout_us;
    board::led_set(fw::led_on(acquiring ? fw::LedState::kAcquiring : fw::LedState::kIdle, now_us / 1000U));
    asm volatile("wfi");
  }
}
