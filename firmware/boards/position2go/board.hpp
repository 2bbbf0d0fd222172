#pragma once
/// @file
/// Position2Go board functions used by main (the facts are in board_config.hpp).

#include "board_config.hpp"
#include "hal/serial_port.hpp"

namespace radavoid::board {

void led_init() noexcept;
void led_set(bool on) noexcept;
/// Cuts the RF chain by its pins only (usable from the fault handler):
/// BGT power switch off, PLL disabled, LDOs off.
void rf_force_off() noexcept;

/// A serial port that sends nothing: every write is refused and counted.
/// Stands in for the flight-controller UART while kFcUartConfirmed is
/// false, so the application runs (and its MSP link gives up cleanly)
/// without driving pins nobody has checked.
class SilentPort final : public hal::SerialPort {
 public:
  hal::SerialStatus write(std::span<const std::uint8_t> /*bytes*/) noexcept override {
    ++stats_.writes_refused;
    return hal::SerialStatus::kWouldBlock;
  }
  [[nodiscard]] std::size_t tx_free() const noexcept override { return 0U; }
  std::size_t read(std::span<std::uint8_t> /*out*/) noexcept override { return 0U; }
  [[nodiscard]] hal::SerialStats stats() const noexcept override { return stats_; }

 private:
  hal::SerialStats stats_{};
};

}  // namespace radavoid::board
