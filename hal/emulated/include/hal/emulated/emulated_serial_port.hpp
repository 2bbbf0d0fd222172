#pragma once
/// @file
/// Emulated serial port: bounded transmit and receive buffers that the host
/// side drains and fills (a test, the flight-controller model, a pty bridge).

#include <cstddef>
#include <cstdint>
#include <deque>
#include <span>
#include <vector>

#include "hal/serial_port.hpp"

namespace radavoid::hal::emulated {

class EmulatedSerialPort final : public SerialPort {
 public:
  /// Buffer sizes in bytes, as a UART driver's FIFOs/rings would have.
  explicit EmulatedSerialPort(std::size_t tx_capacity = 512, std::size_t rx_capacity = 512);

  SerialStatus write(std::span<const std::uint8_t> bytes) noexcept override;
  [[nodiscard]] std::size_t tx_free() const noexcept override;
  std::size_t read(std::span<std::uint8_t> out) noexcept override;
  [[nodiscard]] SerialStats stats() const noexcept override { return stats_; }

  // --- the other end of the wire (host only) ---
  /// Removes and returns up to max_bytes transmitted bytes (a baud-limited
  /// consumer takes only what the line could carry).
  std::vector<std::uint8_t> take_tx(std::size_t max_bytes = SIZE_MAX);
  /// Bytes arriving at the port; what does not fit is counted as overflow.
  void inject_rx(std::span<const std::uint8_t> bytes);
  /// Every byte accepted by write() is also appended to `sink` (nullptr: off),
  /// e.g. to keep a copy of everything sent to the flight controller.
  void record_tx(std::vector<std::uint8_t>* sink) noexcept { tx_record_ = sink; }
  /// Every byte accepted by inject_rx() (not the overflowed ones) is also
  /// appended to `sink` (nullptr: off): what the other end sent, for a replay.
  void record_rx(std::vector<std::uint8_t>* sink) noexcept { rx_record_ = sink; }

  // --- fault injection (host only) ---
  /// A stalled transmitter (the UART's interrupt or clock lost, a line held):
  /// while set, take_tx() moves no byte, so the buffer fills and write()
  /// refuses whole frames; what was queued goes out once it is cleared.
  void set_tx_stalled(bool stalled) noexcept { tx_stalled_ = stalled; }
  [[nodiscard]] bool tx_stalled() const noexcept { return tx_stalled_; }
  /// Bytes written but not yet taken by the other end.
  [[nodiscard]] std::size_t tx_queued() const noexcept { return tx_.size(); }

 private:
  std::deque<std::uint8_t> tx_;
  std::deque<std::uint8_t> rx_;
  std::size_t tx_capacity_;
  std::size_t rx_capacity_;
  std::vector<std::uint8_t>* tx_record_ = nullptr;
  std::vector<std::uint8_t>* rx_record_ = nullptr;
  bool tx_stalled_ = false;
  SerialStats stats_{};
};

}  // namespace radavoid::hal::emulated
