#include "hal/emulated/emulated_serial_port.hpp"

#include <algorithm>

namespace radavoid::hal::emulated {

EmulatedSerialPort::EmulatedSerialPort(std::size_t tx_capacity, std::size_t rx_capacity)
    : tx_capacity_(tx_capacity), rx_capacity_(rx_capacity) {}

SerialStatus EmulatedSerialPort::write(std::span<const std::uint8_t> bytes) noexcept {
  if (bytes.size() > tx_free()) {
    ++stats_.writes_refused;
    return SerialStatus::kWouldBlock;
  }
  tx_.insert(tx_.end(), bytes.begin(), bytes.end());
  if (tx_record_ != nullptr) tx_record_->insert(tx_record_->end(), bytes.begin(), bytes.end());
  stats_.bytes_written += static_cast<std::uint32_t>(bytes.size());
  return SerialStatus::kOk;
}

std::size_t EmulatedSerialPort::tx_free() const noexcept { return tx_capacity_ - tx_.size(); }

std::size_t EmulatedSerialPort::read(std::span<std::uint8_t> out) noexcept {
  const std::size_t n = std::min(out.size(), rx_.size());
  std::copy_n(rx_.begin(), n, out.begin());
  rx_.erase(rx_.begin(), rx_.begin() + static_cast<std::ptrdiff_t>(n));
  stats_.bytes_read += static_cast<std::uint32_t>(n);
  return n;
}

std::vector<std::uint8_t> EmulatedSerialPort::take_tx(std::size_t max_bytes) {
  if (tx_stalled_) return {};
  const std::size_t n = std::min(max_bytes, tx_.size());
  std::vector<std::uint8_t> out(tx_.begin(), tx_.begin() + static_cast<std::ptrdiff_t>(n));
  tx_.erase(tx_.begin(), tx_.begin() + static_cast<std::ptrdiff_t>(n));
  return out;
}

void EmulatedSerialPort::inject_rx(std::span<const std::uint8_t> bytes) {
  for (const std::uint8_t b : bytes) {
    if (rx_.size() >= rx_capacity_) {
      ++stats_.rx_overflows;
    } else {
      rx_.push_back(b);
      if (rx_record_ != nullptr) rx_record_->push_back(b);
    }
  }
}

}  // namespace radavoid::hal::emulated
