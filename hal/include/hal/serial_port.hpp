#pragma once
/// @file
/// A byte-oriented serial port (UART on the board, buffers or a pty on the
/// host). Non-blocking on both sides.

#include <cstddef>
#include <cstdint>
#include <span>

namespace radavoid::hal {

enum class [[nodiscard]] SerialStatus : std::uint8_t{
    kOk = 0,
    kWouldBlock,  ///< not enough room in the transmit buffer: nothing was written
};

struct SerialStats {
  std::uint32_t bytes_written = 0;
  std::uint32_t bytes_read = 0;
  std::uint32_t writes_refused = 0;  ///< write() calls that returned kWouldBlock
  std::uint32_t rx_overflows = 0;    ///< bytes lost because the receive buffer was full
  std::uint32_t rx_errors = 0;       ///< framing/parity errors reported by the hardware
};

class SerialPort {
 public:
  SerialPort() = default;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;

  /// All or nothing: queues every byte of `bytes`, or none of them
  /// (kWouldBlock). A protocol frame is therefore never split by a full buffer.
  virtual SerialStatus write(std::span<const std::uint8_t> bytes) noexcept = 0;
  /// Room in the transmit buffer, in bytes.
  [[nodiscard]] virtual std::size_t tx_free() const noexcept = 0;
  /// Copies up to out.size() received bytes; returns how many.
  virtual std::size_t read(std::span<std::uint8_t> out) noexcept = 0;
  [[nodiscard]] virtual SerialStats stats() const noexcept = 0;

 protected:
  ~SerialPort() = default;
};

}  // namespace radavoid::hal
