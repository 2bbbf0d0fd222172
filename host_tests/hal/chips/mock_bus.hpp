#pragma once
/// @file
/// A bus that records the exact bytes of every transfer and answers reads
/// from a callback (tests only).

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "hal/chips/spi_device.hpp"

namespace radavoid::testing {

struct MockBus {
  std::vector<std::vector<std::uint8_t>> transfers;
  /// Fills rx for a transfer that asked for it.
  std::function<void(std::span<const std::uint8_t>, std::span<std::uint8_t>)> respond;
  bool fail = false;
  /// Called on every accepted transfer (to interleave it with other events).
  std::function<void(std::span<const std::uint8_t>)> on_transfer;

  hal::chips::BusStatus transfer(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) noexcept {
    if (fail) return hal::chips::BusStatus::kInvalidLength;
    transfers.emplace_back(tx.begin(), tx.end());
    if (on_transfer) on_transfer(tx);
    if (!rx.empty() && respond) respond(tx, rx);
    return hal::chips::BusStatus::kOk;
  }
};
static_assert(hal::chips::SpiDevice<MockBus>);

}  // namespace radavoid::testing
