#pragma once
/// @file
/// A heap-free serial port on two fixed ring buffers, for images that run the
/// application without a UART (the QEMU mps2-an386 images) and for anything
/// else that needs a bounded byte pipe. The firmware's side is
/// hal::SerialPort (all-or-nothing writes, non-blocking reads); the other end
/// of the wire (a test driver, a model of the peer) calls take_tx() and
/// inject_rx(). Same behaviour as hal::emulated::EmulatedSerialPort, which
/// uses std::deque and so cannot run on the target.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/serial_port.hpp"

namespace radavoid::hal::qemu_mps2 {

/// A ring of `Capacity` bytes (any size >= 1). Not thread-safe: one context
/// writes, one reads (the images are single-threaded).
template <std::size_t Capacity>
class ByteRing {
  static_assert(Capacity >= 1, "a ring holds at least one byte");

 public:
  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] std::size_t free_bytes() const noexcept { return Capacity - size_; }
  /// Appends all of `bytes`, or nothing when they do not fit (returns false).
  bool push_all(std::span<const std::uint8_t> bytes) noexcept {
    if (bytes.size() > free_bytes()) return false;
    for (const std::uint8_t b : bytes) {
      buf_[tail_] = b;
      tail_ = tail_ + 1U == Capacity ? 0U : tail_ + 1U;
    }
    size_ += bytes.size();
    return true;
  }
  /// Appends one byte; false when full.
  bool push(std::uint8_t b) noexcept { return push_all(std::span<const std::uint8_t>(&b, 1)); }
  /// Removes up to out.size() bytes, oldest first; returns how many.
  std::size_t pop(std::span<std::uint8_t> out) noexcept {
    std::size_t n = 0;
    while (n < out.size() && size_ > 0U) {
      out[n++] = buf_[head_];
      head_ = head_ + 1U == Capacity ? 0U : head_ + 1U;
      --size_;
    }
    return n;
  }

 private:
  std::array<std::uint8_t, Capacity> buf_{};
  std::size_t head_ = 0;  ///< oldest byte
  std::size_t tail_ = 0;  ///< next free place
  std::size_t size_ = 0;
};

/// The port: `TxBytes` of transmit buffer, `RxBytes` of receive buffer (what a
/// UART driver's rings would hold; the board's are kUartTxBufferBytes and
/// kUartRxBufferBytes).
template <std::size_t TxBytes, std::size_t RxBytes>
class RingSerialPort final : public SerialPort {
 public:
  SerialStatus write(std::span<const std::uint8_t> bytes) noexcept override {
    if (!tx_.push_all(bytes)) {
      ++stats_.writes_refused;
      return SerialStatus::kWouldBlock;
    }
    stats_.bytes_written += static_cast<std::uint32_t>(bytes.size());
    return SerialStatus::kOk;
  }
  [[nodiscard]] std::size_t tx_free() const noexcept override { return tx_.free_bytes(); }
  std::size_t read(std::span<std::uint8_t> out) noexcept override {
    const std::size_t n = rx_.pop(out);
    stats_.bytes_read += static_cast<std::uint32_t>(n);
    return n;
  }
  [[nodiscard]] SerialStats stats() const noexcept override { return stats_; }

  // --- the other end of the wire ---
  /// Removes up to out.size() transmitted bytes, oldest first; returns how many.
  std::size_t take_tx(std::span<std::uint8_t> out) noexcept { return tx_.pop(out); }
  [[nodiscard]] std::size_t tx_pending() const noexcept { return tx_.size(); }
  /// Bytes arriving at the port; what does not fit is counted in
  /// stats().rx_overflows and lost. Returns the bytes accepted.
  std::size_t inject_rx(std::span<const std::uint8_t> bytes) noexcept {
    std::size_t accepted = 0;
    for (const std::uint8_t b : bytes) {
      if (rx_.push(b)) {
        ++accepted;
      } else {
        ++stats_.rx_overflows;
      }
    }
    return accepted;
  }

 private:
  ByteRing<TxBytes> tx_;
  ByteRing<RxBytes> rx_;
  SerialStats stats_{};
};

}  // namespace radavoid::hal::qemu_mps2
