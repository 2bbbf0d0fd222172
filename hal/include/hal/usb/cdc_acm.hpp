#pragma once
/// @file
/// USB CDC-ACM function (a virtual COM port), portable: descriptors (USB 2.0
/// chapter 9, Interface Association ECN, CDC 1.2 and PSTN 1.2 functional
/// descriptors), the standard and class control requests, and a
/// hal::SerialPort on top of the bulk endpoints, so the log stream and the
/// configuration commands run over USB exactly as over a UART.
///
/// Interfaces: 0 = communication (CDC, ACM subclass, notification endpoint
/// 0x82 interrupt IN, 16 bytes, every 16 ms), 1 = data (bulk OUT 0x01, bulk IN
/// 0x81, 64 bytes), grouped by an interface association descriptor (device
/// class 0xEF/0x02/0x01) so every host binds both to one serial driver.
///
/// Writes are refused (counted in writes_refused, never blocking) while the
/// device is not configured, the bus is suspended, the host has not opened the
/// port (DTR clear, when `require_dtr`), or the buffer lacks room (the host is
/// not reading). Queued bytes are dropped when the host closes the port, the
/// bus resets or the cable is unplugged (stale log data is not replayed).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "common/capacities.hpp"
#include "hal/serial_port.hpp"
#include "hal/usb/usb_device.hpp"

namespace radavoid::hal::usb {

/// Device identity, configuration with documented defaults.
struct CdcAcmConfig {
  /// pid.codes (0x1209) test PID 0x0001: for development and testing only,
  /// never for a shipped product (a product needs its own VID/PID). Not the
  /// stock firmware's Infineon 0x058B/0x0058, so Infineon's host tools do not
  /// mistake this firmware for theirs.
  std::uint16_t vendor_id = 0x1209U;
  std::uint16_t product_id = 0x0001U;
  std::uint16_t device_release_bcd = 0x0100U;  ///< bcdDevice, BCD (1.00)
  std::string_view manufacturer = "radavoid";
  std::string_view product = "radavoid Position2Go radar";
  std::string_view serial = "0001";
  /// bMaxPower: the board (MCU and 24 GHz front end) is powered from this
  /// connector; 500 mA, the most a full-speed bus-powered device may ask for.
  std::uint16_t max_power_ma = 500U;
  /// Refuse writes until the host has opened the port (SET_CONTROL_LINE_STATE DTR).
  bool require_dtr = true;
};

enum class [[nodiscard]] CdcStatus : std::uint8_t{
    kOk = 0,
    kBadString,    ///< a string is empty, longer than kUsbMaxStringChars or not printable ASCII
    kBadPower,     ///< max_power_ma is 0 or above 500 mA
    kBadVendorId,  ///< vendor_id 0 (reserved)
};

/// CDC PSTN 1.2 table 17: line coding.
struct LineCoding {
  std::uint32_t rate_bps = 115200U;  ///< dwDTERate
  std::uint8_t stop_bits = 0;        ///< bCharFormat: 0 = 1, 1 = 1.5, 2 = 2 stop bits
  std::uint8_t parity = 0;           ///< bParityType: 0 none, 1 odd, 2 even, 3 mark, 4 space
  std::uint8_t data_bits = 8;        ///< bDataBits: 5, 6, 7, 8 or 16
};

struct CdcStats {
  std::uint32_t setups = 0;
  std::uint32_t stalled_requests = 0;  ///< unknown or malformed requests answered with STALL
  std::uint32_t bus_resets = 0;
  std::uint32_t suspends = 0;
  std::uint32_t disconnects = 0;
  std::uint32_t bytes_dropped = 0;  ///< queued IN bytes dropped at close, reset or unplug
};

/// Byte layout sizes.
inline constexpr std::size_t kDeviceDescriptorBytes = 18;
inline constexpr std::size_t kConfigurationDescriptorBytes = 75;
inline constexpr std::uint8_t kEpNotify = 0x82U;
inline constexpr std::uint8_t kEpDataOut = 0x01U;
inline constexpr std::uint8_t kEpDataIn = 0x81U;

class CdcAcm final : public SerialPort, public DeviceFunction {
 public:
  /// Checks the configuration and builds the descriptors. `hooks` may be
  /// null (tests of the class alone): then nothing is locked or kicked.
  CdcStatus init(const CdcAcmConfig& config, ControllerHooks* hooks) noexcept;

  // hal::SerialPort (main loop).
  SerialStatus write(std::span<const std::uint8_t> bytes) noexcept override;
  [[nodiscard]] std::size_t tx_free() const noexcept override;
  std::size_t read(std::span<std::uint8_t> out) noexcept override;
  [[nodiscard]] SerialStats stats() const noexcept override { return stats_; }

  // DeviceFunction (controller interrupt).
  ControlReply control_setup(const SetupPacket& setup, std::span<std::uint8_t, 64> scratch) noexcept override;
  bool control_out_done(std::span<const std::uint8_t> data) noexcept override;
  void bus_reset() noexcept override;
  void suspended() noexcept override;
  void resumed() noexcept override;
  void disconnected() noexcept override;
  std::size_t take_in(std::span<std::uint8_t> out) noexcept override;
  [[nodiscard]] std::size_t in_pending() const noexcept override { return tx_count_; }
  void put_out(std::span<const std::uint8_t> packet) noexcept override;
  [[nodiscard]] std::size_t out_room() const noexcept override { return rx_.size() - rx_count_; }

  [[nodiscard]] std::span<const std::uint8_t> device_descriptor() const noexcept { return device_; }
  [[nodiscard]] std::span<const std::uint8_t> configuration_descriptor() const noexcept { return config_desc_; }
  /// String descriptor `index` (0 = language list) into `out`; 0 bytes if none.
  std::size_t string_descriptor(std::uint8_t index, std::span<std::uint8_t, 64> out) const noexcept;

  [[nodiscard]] std::uint8_t configuration() const noexcept { return configuration_; }
  [[nodiscard]] bool dtr() const noexcept { return dtr_; }
  [[nodiscard]] bool rts() const noexcept { return rts_; }
  [[nodiscard]] bool is_suspended() const noexcept { return suspended_; }
  /// True when writes can be accepted (configured, awake, port open).
  [[nodiscard]] bool host_connected() const noexcept;
  [[nodiscard]] LineCoding line_coding() const noexcept { return line_coding_; }
  [[nodiscard]] CdcStats cdc_stats() const noexcept { return cdc_stats_; }

 private:
  ControlReply standard_request(const SetupPacket& s, std::span<std::uint8_t, 64> scratch) noexcept;
  ControlReply class_request(const SetupPacket& s, std::span<std::uint8_t, 64> scratch) noexcept;
  void drop_tx() noexcept;
  [[nodiscard]] std::uint32_t lock() const noexcept { return hooks_ != nullptr ? hooks_->lock() : 0U; }
  void unlock(std::uint32_t s) const noexcept {
    if (hooks_ != nullptr) hooks_->unlock(s);
  }

  CdcAcmConfig config_{};
  ControllerHooks* hooks_ = nullptr;
  bool ready_ = false;
  std::array<std::uint8_t, kDeviceDescriptorBytes> device_{};
  std::array<std::uint8_t, kConfigurationDescriptorBytes> config_desc_{};
  std::uint8_t configuration_ = 0;
  bool dtr_ = false;
  bool rts_ = false;
  bool suspended_ = false;
  bool in_halted_ = false;
  bool out_halted_ = false;
  bool notify_halted_ = false;
  LineCoding line_coding_{};
  std::uint8_t pending_request_ = 0;  ///< class request awaiting its OUT data stage (0 = none)

  std::array<std::uint8_t, kUsbCdcTxBufferBytes> tx_{};
  std::size_t tx_head_ = 0;
  std::size_t tx_count_ = 0;
  std::array<std::uint8_t, kUsbCdcRxBufferBytes> rx_{};
  std::size_t rx_head_ = 0;
  std::size_t rx_count_ = 0;
  SerialStats stats_{};
  CdcStats cdc_stats_{};
};

}  // namespace radavoid::hal::usb
