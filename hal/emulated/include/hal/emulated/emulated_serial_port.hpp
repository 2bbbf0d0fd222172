#pragma once
/// @file
/// The host's emulated serial port: the heap-free RingSerialPortBase
/// (ring_serial_port.hpp, the same port the QEMU images use) with its ring
/// sizes chosen at run time (std::vector storage) and host conveniences for
/// the other end of the wire (a test, the flight-controller model, a pty
/// bridge): take_tx() into a std::vector, and copies of everything sent or
/// received for a replay. Host only (it allocates).

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "hal/emulated/ring_serial_port.hpp"

namespace radavoid::hal::emulated {

namespace detail {
/// The storage of EmulatedSerialPort, a base so that it exists before the
/// RingSerialPortBase base is given spans of it.
struct VectorRingStorage {
  VectorRingStorage(std::size_t tx_bytes, std::size_t rx_bytes) : tx_ring(tx_bytes), rx_ring(rx_bytes) {}
  std::vector<std::uint8_t> tx_ring;
  std::vector<std::uint8_t> rx_ring;
};
}  // namespace detail

class EmulatedSerialPort final : private detail::VectorRingStorage, public RingSerialPortBase {
 public:
  /// Buffer sizes in bytes, as a UART driver's FIFOs/rings would have.
  explicit EmulatedSerialPort(std::size_t tx_capacity = 512, std::size_t rx_capacity = 512)
      : detail::VectorRingStorage(tx_capacity, rx_capacity), RingSerialPortBase(tx_ring, rx_ring) {}

  /// RingSerialPortBase::write(), and a copy of the accepted bytes to the
  /// record_tx() sink.
  SerialStatus write(std::span<const std::uint8_t> bytes) noexcept override;

  // --- the other end of the wire (host only) ---
  using RingSerialPortBase::take_tx;
  /// Removes and returns up to max_bytes transmitted bytes (a baud-limited
  /// consumer takes only what the line could carry); none while stalled.
  std::vector<std::uint8_t> take_tx(std::size_t max_bytes = SIZE_MAX);
  /// Bytes arriving at the port; what does not fit is counted as overflow.
  /// Returns the bytes accepted.
  std::size_t inject_rx(std::span<const std::uint8_t> bytes);
  /// Every byte accepted by write() is also appended to `sink` (nullptr: off),
  /// e.g. to keep a copy of everything sent to the flight controller.
  void record_tx(std::vector<std::uint8_t>* sink) noexcept { tx_record_ = sink; }
  /// Every byte accepted by inject_rx() (not the overflowed ones) is also
  /// appended to `sink` (nullptr: off): what the other end sent, for a replay.
  void record_rx(std::vector<std::uint8_t>* sink) noexcept { rx_record_ = sink; }

 private:
  std::vector<std::uint8_t>* tx_record_ = nullptr;
  std::vector<std::uint8_t>* rx_record_ = nullptr;
};

}  // namespace radavoid::hal::emulated
