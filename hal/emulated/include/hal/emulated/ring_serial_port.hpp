#pragma once
/// @file
/// The emulated serial port, one design for the host and the emulated
/// Cortex-M4F (QEMU images): a hal::SerialPort on two bounded byte rings
/// (all-or-nothing writes, non-blocking reads, receive overflow counted),
/// whose other end of the wire (a test driver, the flight-controller model,
/// a pty bridge, the QEMU images' stimulus) calls take_tx() and inject_rx().
///
/// Buffers: the logic (RingSerialPortBase) works on ring storage given as
/// std::span and needs no heap. Two final classes choose where it lives:
/// - RingSerialPort<TxBytes, RxBytes>: std::array storage inside the object
///   (the QEMU images, the benchmark; the board's UART rings would be
///   kUartTxBufferBytes and kUartRxBufferBytes);
/// - hal::emulated::EmulatedSerialPort (emulated_serial_port.hpp, host only):
///   sizes chosen at run time, plus std::vector conveniences and recording.
///
/// Fault injection: set_tx_stalled() (a transmitter that no longer moves
/// bytes: take_tx() returns nothing, the ring fills and write() refuses
/// whole frames; what was queued goes out once it is cleared).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/serial_port.hpp"

namespace radavoid::hal::emulated {

/// A ring of bytes on its owner's storage (any size, 0 included). Not
/// thread-safe: one context writes, one reads (the emulations are
/// single-threaded).
class ByteRing {
 public:
  explicit ByteRing(std::span<std::uint8_t> storage) noexcept : buf_(storage) {}
  [[nodiscard]] std::size_t capacity() const noexcept { return buf_.size(); }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] std::size_t free_bytes() const noexcept { return buf_.size() - size_; }
  /// Appends all of `bytes`, or nothing when they do not fit (returns false).
  bool push_all(std::span<const std::uint8_t> bytes) noexcept;
  /// Removes up to out.size() bytes, oldest first; returns how many.
  std::size_t pop(std::span<std::uint8_t> out) noexcept;

 private:
  std::span<std::uint8_t> buf_;
  std::size_t head_ = 0;  ///< oldest byte
  std::size_t tail_ = 0;  ///< next free place
  std::size_t size_ = 0;
};

/// The port's logic on its owner's ring storage (see the file comment); used
/// through RingSerialPort or EmulatedSerialPort.
class RingSerialPortBase : public SerialPort {
 public:
  SerialStatus write(std::span<const std::uint8_t> bytes) noexcept override;
  [[nodiscard]] std::size_t tx_free() const noexcept override { return tx_.free_bytes(); }
  std::size_t read(std::span<std::uint8_t> out) noexcept override;
  [[nodiscard]] SerialStats stats() const noexcept override { return stats_; }

  // --- the other end of the wire ---
  /// Removes up to out.size() transmitted bytes, oldest first; returns how
  /// many (0 while the transmitter is stalled).
  std::size_t take_tx(std::span<std::uint8_t> out) noexcept;
  /// Bytes written but not yet taken by the other end.
  [[nodiscard]] std::size_t tx_queued() const noexcept { return tx_.size(); }
  /// Bytes arriving at the port; what does not fit is counted in
  /// stats().rx_overflows and lost. Returns the bytes accepted (always the
  /// first ones: once the ring is full, every later byte overflows).
  std::size_t inject_rx(std::span<const std::uint8_t> bytes) noexcept;

  // --- fault injection ---
  void set_tx_stalled(bool stalled) noexcept { tx_stalled_ = stalled; }
  [[nodiscard]] bool tx_stalled() const noexcept { return tx_stalled_; }

 protected:
  RingSerialPortBase(std::span<std::uint8_t> tx_storage, std::span<std::uint8_t> rx_storage) noexcept
      : tx_(tx_storage), rx_(rx_storage) {}
  ~RingSerialPortBase() = default;

 private:
  ByteRing tx_;
  ByteRing rx_;
  SerialStats stats_{};
  bool tx_stalled_ = false;
};

namespace detail {
/// The storage of RingSerialPort, a base so that it exists before the
/// RingSerialPortBase base is given spans of it.
template <std::size_t TxBytes, std::size_t RxBytes>
struct RingStorage {
  std::array<std::uint8_t, TxBytes> tx_ring{};
  std::array<std::uint8_t, RxBytes> rx_ring{};
};
}  // namespace detail

/// The port with `TxBytes` of transmit and `RxBytes` of receive ring inside
/// the object (heap-free).
template <std::size_t TxBytes, std::size_t RxBytes>
class RingSerialPort final : private detail::RingStorage<TxBytes, RxBytes>, public RingSerialPortBase {
  using Storage = detail::RingStorage<TxBytes, RxBytes>;

 public:
  RingSerialPort() noexcept : RingSerialPortBase(Storage::tx_ring, Storage::rx_ring) {}
};

}  // namespace radavoid::hal::emulated
