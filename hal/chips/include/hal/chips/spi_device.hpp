#pragma once
/// @file
/// The one bus primitive every chip driver is templated on: a full-duplex SPI
/// transfer to one chip (its chip select is part of the bus object). The
/// bit-banged SPI (bitbang_spi.hpp) is one implementation, the tests'
/// recording mock bus is another. No MCU code: the chip drivers that use it
/// build and run anywhere.

#include <concepts>
#include <cstdint>
#include <span>

namespace radavoid::hal::chips {

enum class [[nodiscard]] BusStatus : std::uint8_t{
    kOk = 0,
    kInvalidLength,  ///< rx is neither empty nor as long as tx; nothing was sent
};

/// A bus to one chip. `transfer` selects the chip, shifts out every byte of
/// `tx` (MSB first) and, when `rx` is not empty, stores in rx[i] what the chip
/// drove while tx[i] went out; then deselects the chip.
template <typename B>
concept SpiDevice = requires(B& bus, std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) {
  { bus.transfer(tx, rx) }
  noexcept->std::same_as<BusStatus>;
};

}  // namespace radavoid::hal::chips
