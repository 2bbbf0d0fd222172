#pragma once
/// @file
/// The FC side on a port of its own: the flight controller is not behind the
/// firmware's emulated port itself but at the end of another serial port (the
/// FC model on its own port, a real FC on a serial link), and each turn the
/// bytes cross once, as the 1 ms main loop sees them:
///   1. what the firmware wrote goes to the FC's port;
///   2. the FC advances (if it is a model: its own FcSide; a real FC runs by itself);
///   3. what the FC sent reaches the firmware's port, seen first by a Tap
///      (a recorder of the run's stimulus or session).
/// Heap-free: FirmwarePort is the firmware's end (hal::emulated::RingSerialPort
/// on the QEMU images, EmulatedSerialPort on the host), with take_tx(span)
/// and inject_rx(span).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/serial_port.hpp"
#include "rig/fc_side.hpp"

namespace radavoid::rig {

/// Sees the bytes from the FC of each turn before the firmware's port gets them.
class FcBytesTap {
 public:
  FcBytesTap(const FcBytesTap&) = delete;
  FcBytesTap& operator=(const FcBytesTap&) = delete;
  virtual void from_fc(std::uint64_t t_us, std::span<const std::uint8_t> bytes) = 0;

 protected:
  FcBytesTap() = default;
  ~FcBytesTap() = default;
};

template <class FirmwarePort>
class RelayFcSide final : public FcSide {
 public:
  /// fc: what advances the far end each turn (nullptr: a real FC, on its own time).
  RelayFcSide(FirmwarePort& firmware_port, hal::SerialPort& fc_port, FcSide* fc = nullptr,
              FcBytesTap* tap = nullptr) noexcept
      : firmware_port_(firmware_port), fc_port_(fc_port), fc_(fc), tap_(tap) {}

  void advance_to(std::uint64_t now_us) override {
    for (std::size_t n = firmware_port_.take_tx(buffer_); n > 0; n = firmware_port_.take_tx(buffer_)) {
      if (fc_port_.write(std::span<const std::uint8_t>(buffer_.data(), n)) != hal::SerialStatus::kOk) ++refused_;
    }
    if (fc_ != nullptr) fc_->advance_to(now_us);
    // Everything the FC sent (up to a buffer at a time: at 115200 baud a
    // millisecond carries 12 bytes) as one delivery.
    for (;;) {
      std::size_t n = 0;
      for (std::size_t got = 1; got > 0 && n < buffer_.size(); n += got) {
        got = fc_port_.read(std::span<std::uint8_t>(buffer_.data() + n, buffer_.size() - n));
      }
      if (n == 0) break;
      const std::span<const std::uint8_t> bytes(buffer_.data(), n);
      if (tap_ != nullptr) tap_->from_fc(now_us, bytes);
      (void)firmware_port_.inject_rx(bytes);
      if (n < buffer_.size()) break;
    }
  }
  /// Writes the FC's port refused (its receive side full): those bytes were lost.
  [[nodiscard]] std::uint32_t refused() const noexcept { return refused_; }

 private:
  FirmwarePort& firmware_port_;
  hal::SerialPort& fc_port_;
  FcSide* fc_;
  FcBytesTap* tap_;
  std::array<std::uint8_t, 1024> buffer_{};
  std::uint32_t refused_ = 0;
};

}  // namespace radavoid::rig
