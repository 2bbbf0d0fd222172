#include "hal/emulated/emulated_serial_port.hpp"

#include <algorithm>

namespace radavoid::hal::emulated {

SerialStatus EmulatedSerialPort::write(std::span<const std::uint8_t> bytes) noexcept {
  const SerialStatus status = RingSerialPortBase::write(bytes);
  if (status == SerialStatus::kOk && tx_record_ != nullptr)
    tx_record_->insert(tx_record_->end(), bytes.begin(), bytes.end());
  return status;
}

std::vector<std::uint8_t> EmulatedSerialPort::take_tx(std::size_t max_bytes) {
  if (tx_stalled()) return {};
  std::vector<std::uint8_t> out(std::min(max_bytes, tx_queued()));
  out.resize(RingSerialPortBase::take_tx(out));
  return out;
}

std::size_t EmulatedSerialPort::inject_rx(std::span<const std::uint8_t> bytes) {
  const std::size_t accepted = RingSerialPortBase::inject_rx(bytes);
  if (rx_record_ != nullptr)
    rx_record_->insert(rx_record_->end(), bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(accepted));
  return accepted;
}

}  // namespace radavoid::hal::emulated
