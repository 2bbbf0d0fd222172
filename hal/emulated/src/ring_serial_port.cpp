#include "hal/emulated/ring_serial_port.hpp"

namespace radavoid::hal::emulated {

bool ByteRing::push_all(std::span<const std::uint8_t> bytes) noexcept {
  if (bytes.size() > free_bytes()) return false;
  const std::size_t capacity = buf_.size();
  for (const std::uint8_t b : bytes) {
    buf_[tail_] = b;
    tail_ = tail_ + 1U == capacity ? 0U : tail_ + 1U;
  }
  size_ += bytes.size();
  return true;
}

std::size_t ByteRing::pop(std::span<std::uint8_t> out) noexcept {
  const std::size_t capacity = buf_.size();
  std::size_t n = 0;
  while (n < out.size() && size_ > 0U) {
    out[n++] = buf_[head_];
    head_ = head_ + 1U == capacity ? 0U : head_ + 1U;
    --size_;
  }
  return n;
}

SerialStatus RingSerialPortBase::write(std::span<const std::uint8_t> bytes) noexcept {
  if (!tx_.push_all(bytes)) {
    ++stats_.writes_refused;
    return SerialStatus::kWouldBlock;
  }
  stats_.bytes_written += static_cast<std::uint32_t>(bytes.size());
  return SerialStatus::kOk;
}

std::size_t RingSerialPortBase::read(std::span<std::uint8_t> out) noexcept {
  const std::size_t n = rx_.pop(out);
  stats_.bytes_read += static_cast<std::uint32_t>(n);
  return n;
}

std::size_t RingSerialPortBase::take_tx(std::span<std::uint8_t> out) noexcept {
  if (tx_stalled_) return 0U;
  return tx_.pop(out);
}

std::size_t RingSerialPortBase::inject_rx(std::span<const std::uint8_t> bytes) noexcept {
  std::size_t accepted = 0;
  for (const std::uint8_t b : bytes) {
    if (rx_.push_all(std::span<const std::uint8_t>(&b, 1U))) {
      ++accepted;
    } else {
      ++stats_.rx_overflows;
    }
  }
  return accepted;
}

}  // namespace radavoid::hal::emulated
