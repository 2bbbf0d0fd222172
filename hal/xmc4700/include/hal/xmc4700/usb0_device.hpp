#pragma once
/// @file
/// USB full-speed device driver for the XMC4700's USB0 core (Synopsys DWC2,
/// slave mode: the CPU moves every byte through the core's FIFOs; no DMA).
/// It runs one hal::usb::DeviceFunction (the CDC-ACM class) on endpoint 0
/// (control), 1 (bulk IN and OUT) and 2 (interrupt IN).
///
/// Everything happens in on_interrupt() (the USB0 interrupt, or a bounded
/// poll from the frame loop): no call waits for the host. Every loop is
/// bounded: at most kRxEntriesPerCall RX FIFO entries per call, the core
/// reset and FIFO flushes give up after a fixed number of polls.
///
/// FIFO RAM (32-bit words), checked against the core's GHWCFG3.DFIFODepth:
///   RX (shared by all OUT endpoints)  64 words: 3 SETUPs + two 64-byte packets + status
///   TX0 (EP0 IN)                      16 words: one 64-byte packet
///   TX1 (bulk IN)                     32 words: two packets (double buffered)
///   TX2 (interrupt IN)                16 words
/// Bulk IN moves up to two packets per transfer (the core sends the first
/// while the second waits in the FIFO) and ends a transfer that fills whole
/// packets with a zero-length packet when no more data follows; bulk OUT is
/// armed for two packets at a time and only while the function has room for
/// both (otherwise the core NAKs: flow control, nothing is lost).
///
/// Unplug: the OTG comparators' session-end event (GOTGINT.SesEndDet) tells
/// the function (queued data dropped, writes refused); the host's next bus
/// reset after re-plugging enumerates again.
///
/// **Not tried on a real board.** Checked against an emulated DWC2 register
/// model on the host (hal/xmc4700/emulator: dwc2_model.hpp).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/usb/usb_device.hpp"

namespace radavoid::hal::xmc4700 {

struct Usb0FifoLayout {
  std::uint16_t rx_words = 64;
  std::uint16_t tx0_words = 16;
  std::uint16_t tx1_words = 32;
  std::uint16_t tx2_words = 16;
  [[nodiscard]] constexpr std::uint32_t total_words() const noexcept {
    return static_cast<std::uint32_t>(rx_words) + tx0_words + tx1_words + tx2_words;
  }
};
inline constexpr Usb0FifoLayout kUsb0Fifos{};
/// The smallest DWC2 FIFO RAM this layout needs (XMC4 parts report more in GHWCFG3).
static_assert(kUsb0Fifos.total_words() == 128U);
static_assert(kUsb0Fifos.tx1_words * 4U == 2U * usb::kBulkPacketBytes, "bulk IN: two packets");
static_assert(kUsb0Fifos.tx0_words * 4U == usb::kEp0PacketBytes);
static_assert(kUsb0Fifos.tx2_words * 4U >= usb::kNotifyPacketBytes);
// RX: 4 x control endpoints + 6 (SETUPs), two bulk packets + 2 status words, 2 per OUT endpoint, 1 global NAK.
static_assert(kUsb0Fifos.rx_words >= 10U + 2U * (usb::kBulkPacketBytes / 4U + 1U) + 2U * 2U + 1U);

struct Usb0Config {
  std::uint8_t irq_priority = 16;  ///< NVIC priority of the USB0 interrupt (0..63)
  bool enable_irq = true;          ///< false: the caller polls on_interrupt() instead
  /// GUSBCFG.USBTrdTim, turnaround in PHY clocks [?]: 6 as other DWC2 full-speed
  /// devices use with a fast AHB clock (144 MHz here); to check on a board.
  std::uint8_t turnaround = 6;
};

enum class [[nodiscard]] Usb0Status : std::uint8_t{
    kOk = 0,
    kModuleInReset,     ///< the SCU did not release USB0 from reset
    kCoreNotIdle,       ///< GRSTCTL.AHBIdle never set before the core reset
    kCoreResetTimeout,  ///< GRSTCTL.CSftRst never cleared
    kFifoRamTooSmall,   ///< GHWCFG3.DFIFODepth is below kUsb0Fifos.total_words()
};

enum class Usb0State : std::uint8_t {
  kOff = 0,   ///< init() not run or failed
  kDetached,  ///< no VBUS session (cable unplugged)
  kPowered,   ///< session valid, waiting for the host's bus reset
  kDefault,   ///< bus reset seen (address 0)
  kAddressed,
  kConfigured,
  kSuspended,
};

struct Usb0Stats {
  std::uint32_t interrupts = 0;
  std::uint32_t bus_resets = 0;
  std::uint32_t enumerations = 0;  ///< EnumDone events
  std::uint32_t setups = 0;
  std::uint32_t ep0_stalls = 0;
  std::uint32_t suspends = 0;
  std::uint32_t resumes = 0;
  std::uint32_t sessions = 0;        ///< VBUS session starts (plug)
  std::uint32_t disconnects = 0;     ///< session ends (unplug)
  std::uint32_t in_packets = 0;      ///< bulk IN packets handed to the core (incl. zero-length)
  std::uint32_t out_packets = 0;     ///< bulk OUT packets read from the core
  std::uint32_t out_paused = 0;      ///< times bulk OUT was left un-armed for lack of room
  std::uint32_t fifo_timeouts = 0;   ///< flushes that did not finish within their bound
  std::uint32_t bad_rx_entries = 0;  ///< RX FIFO entries for an endpoint or status the driver does not use
};

class Usb0Device final : public usb::ControllerHooks {
 public:
  static constexpr unsigned kRxEntriesPerCall = 16;

  /// Releases USB0 from reset, powers the PHY and OTG comparators, resets
  /// the core, sets device mode (waits the 25 ms the forced mode needs: once,
  /// at start-up), FIFOs, interrupts, and connects (D+ pull-up).
  Usb0Status init(const Usb0Config& config, usb::DeviceFunction& function) noexcept;

  /// The USB0 interrupt handler (or a poll): handles every pending event.
  void on_interrupt() noexcept;

  [[nodiscard]] Usb0State state() const noexcept { return state_; }
  [[nodiscard]] Usb0Stats stats() const noexcept { return stats_; }

  // usb::ControllerHooks (called by the function from the main loop).
  /// Masks the USB0 interrupt only (not the acquisition's); nothing in polling mode.
  [[nodiscard]] std::uint32_t lock() noexcept override;
  void unlock(std::uint32_t state) noexcept override;
  void in_ready() noexcept override { start_bulk_in(); }
  void out_room_available() noexcept override { arm_bulk_out(); }

 private:
  enum class Ep0 : std::uint8_t { kIdle, kDataIn, kDataOut, kStatusIn, kStatusOut };

  void handle_bus_reset() noexcept;
  void handle_enum_done() noexcept;
  void handle_rx_fifo() noexcept;
  void handle_in_endpoints() noexcept;
  void handle_out_endpoints() noexcept;
  void handle_otg() noexcept;
  void handle_setup() noexcept;
  void ep0_send_next() noexcept;
  void ep0_status_in() noexcept;
  void ep0_arm_out(std::uint16_t bytes) noexcept;
  void ep0_stall() noexcept;
  void configure_endpoints(bool on) noexcept;
  void set_halt(std::uint8_t endpoint, bool halt) noexcept;
  void start_bulk_in() noexcept;
  void arm_bulk_out() noexcept;
  void write_fifo(unsigned ep, std::span<const std::uint8_t> bytes) noexcept;
  void read_fifo(std::span<std::uint8_t> out, std::size_t bytes) noexcept;
  bool flush_fifos(std::uint32_t tx_fifo_number, bool rx) noexcept;

  Usb0Config config_{};
  bool irq_enabled_ = false;
  usb::DeviceFunction* fn_ = nullptr;
  Usb0State state_ = Usb0State::kOff;
  Usb0State state_before_suspend_ = Usb0State::kOff;

  Ep0 ep0_ = Ep0::kIdle;
  std::array<std::uint8_t, 8> setup_{};
  bool setup_valid_ = false;
  std::array<std::uint8_t, 64> ep0_scratch_{};
  std::span<const std::uint8_t> ep0_in_{};
  std::size_t ep0_in_sent_ = 0;
  std::uint16_t ep0_in_last_ = 0;
  bool ep0_in_zlp_ = false;
  std::array<std::uint8_t, 64> ep0_out_{};
  std::uint16_t ep0_out_expected_ = 0;
  std::uint16_t ep0_out_received_ = 0;

  bool configured_ = false;
  bool in_busy_ = false;
  bool in_zlp_due_ = false;
  bool in_halted_ = false;
  bool out_armed_ = false;
  bool out_halted_ = false;
  std::array<std::uint8_t, 2U * usb::kBulkPacketBytes> bulk_buf_{};
  Usb0Stats stats_{};
};

}  // namespace radavoid::hal::xmc4700
