#pragma once
/// @file
/// Portable USB device-side types (USB 2.0 chapter 9): the SETUP packet, the
/// reply a device function gives to a control request, and the interface a
/// device controller driver (hal/xmc4700 USB0) calls. No registers here.

#include <cstddef>
#include <cstdint>
#include <span>

namespace radavoid::hal::usb {

/// USB 2.0 table 9-2: the 8-byte SETUP packet, little-endian fields.
struct SetupPacket {
  std::uint8_t request_type = 0;  ///< bmRequestType: D7 direction (1 = IN), D6..5 type, D4..0 recipient
  std::uint8_t request = 0;       ///< bRequest
  std::uint16_t value = 0;        ///< wValue
  std::uint16_t index = 0;        ///< wIndex
  std::uint16_t length = 0;       ///< wLength: bytes of the data stage (0 = none)

  [[nodiscard]] static constexpr SetupPacket parse(std::span<const std::uint8_t, 8> b) noexcept {
    return SetupPacket{b[0], b[1], static_cast<std::uint16_t>(b[2] | (b[3] << 8U)),
                       static_cast<std::uint16_t>(b[4] | (b[5] << 8U)),
                       static_cast<std::uint16_t>(b[6] | (b[7] << 8U))};
  }
  [[nodiscard]] constexpr bool device_to_host() const noexcept { return (request_type & 0x80U) != 0U; }
};

/// Full-speed packet sizes used by this device.
inline constexpr std::uint16_t kEp0PacketBytes = 64;
inline constexpr std::uint16_t kBulkPacketBytes = 64;
inline constexpr std::uint16_t kNotifyPacketBytes = 16;

/// What a control request asks of the controller.
enum class ControlKind : std::uint8_t {
  kStall = 0,  ///< request error: STALL the data or status stage (USB 2.0 8.5.3.4)
  kNoData,     ///< no data stage: ACK the status stage with a zero-length IN packet
  kIn,         ///< send `in` (already cut to wLength), then take the host's OUT status
  kOut,        ///< receive `out_length` bytes, then call control_out_done()
};

struct ControlReply {
  ControlKind kind = ControlKind::kStall;
  std::span<const std::uint8_t> in{};
  std::uint16_t out_length = 0;
  /// SET_ADDRESS: the new address (0..127), else -1. The DWC2 core takes the
  /// address before the status stage (it answers the status IN at address 0).
  std::int16_t set_address = -1;
  /// SET_CONFIGURATION: the controller (de)activates the function's endpoints.
  bool configuration_changed = false;
  std::uint8_t configuration = 0;
  /// SET_FEATURE / CLEAR_FEATURE(ENDPOINT_HALT) on `halt_endpoint` (address with direction bit).
  bool halt_changed = false;
  bool halt = false;
  std::uint8_t halt_endpoint = 0;
};

/// What a device controller needs from the function on top of it (the
/// CDC-ACM class). All calls come from the controller's interrupt (or its
/// bounded poll), one at a time.
class DeviceFunction {
 public:
  DeviceFunction() = default;
  DeviceFunction(const DeviceFunction&) = delete;
  DeviceFunction& operator=(const DeviceFunction&) = delete;

  /// A SETUP packet arrived. `scratch` (64 bytes) may hold the IN data.
  virtual ControlReply control_setup(const SetupPacket& setup, std::span<std::uint8_t, 64> scratch) noexcept = 0;
  /// The OUT data stage of the last request completed: true = ACK, false = STALL.
  virtual bool control_out_done(std::span<const std::uint8_t> data) noexcept = 0;

  virtual void bus_reset() noexcept = 0;
  virtual void suspended() noexcept = 0;
  virtual void resumed() noexcept = 0;
  /// VBUS gone (session end): the cable was unplugged.
  virtual void disconnected() noexcept = 0;

  /// Bulk IN: copies up to out.size() queued bytes into `out`; returns how many.
  virtual std::size_t take_in(std::span<std::uint8_t> out) noexcept = 0;
  [[nodiscard]] virtual std::size_t in_pending() const noexcept = 0;
  /// Bulk OUT: one received packet.
  virtual void put_out(std::span<const std::uint8_t> packet) noexcept = 0;
  /// Room for received bytes (the controller re-arms OUT only when it has two packets' room).
  [[nodiscard]] virtual std::size_t out_room() const noexcept = 0;

 protected:
  ~DeviceFunction() = default;
};

/// What the function needs from the controller, from the main loop.
class ControllerHooks {
 public:
  ControllerHooks() = default;
  ControllerHooks(const ControllerHooks&) = delete;
  ControllerHooks& operator=(const ControllerHooks&) = delete;
  /// Masks the controller's interrupt; returns the previous state.
  [[nodiscard]] virtual std::uint32_t lock() noexcept = 0;
  virtual void unlock(std::uint32_t state) noexcept = 0;
  /// Called with the lock held after bytes were queued: start the bulk IN endpoint if idle.
  virtual void in_ready() noexcept = 0;
  /// Called with the lock held after bytes were read: re-arm bulk OUT if it was paused.
  virtual void out_room_available() noexcept = 0;

 protected:
  ~ControllerHooks() = default;
};

}  // namespace radavoid::hal::usb
