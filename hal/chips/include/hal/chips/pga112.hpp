#pragma once
/// @file
/// TI PGA112 programmable-gain amplifier: 16-bit write commands, MSB first
/// (docs/position2go.md, [V]): gain/channel 0x2A00 | gain_code << 4 | channel,
/// gain code 0..7 = x1, x2, x4, x8, x16, x32, x64, x128; shutdown 0xE1F1;
/// wake 0xE100.

#include <array>
#include <cstdint>

#include "hal/chips/spi_device.hpp"

namespace radavoid::hal::chips {

enum class [[nodiscard]] Pga112Status : std::uint8_t{
    kOk = 0,
    kInvalidArgument,  ///< gain code above 7 or channel above 1; nothing was written
    kBusError,         ///< the bus refused the transfer
};

namespace pga112 {
inline constexpr std::uint16_t kWriteCommand = 0x2A00U;
inline constexpr std::uint16_t kShutdown = 0xE1F1U;
inline constexpr std::uint16_t kWake = 0xE100U;
inline constexpr std::uint8_t kMaxGainCode = 7U;
inline constexpr std::uint8_t kMaxChannel = 1U;
/// The amplifier's voltage gain for a code (x1 .. x128, binary steps).
[[nodiscard]] constexpr std::uint32_t gain_for_code(std::uint8_t code) noexcept {
  return 1U << code;
}
}  // namespace pga112

template <SpiDevice Bus>
class Pga112 {
 public:
  explicit Pga112(Bus& bus) noexcept : bus_(bus) {}

  Pga112Status set_gain(std::uint8_t gain_code, std::uint8_t channel) noexcept {
    if (gain_code > pga112::kMaxGainCode || channel > pga112::kMaxChannel) return Pga112Status::kInvalidArgument;
    const Pga112Status s = write(static_cast<std::uint16_t>(pga112::kWriteCommand | (gain_code << 4U) | channel));
    if (s == Pga112Status::kOk) gain_code_ = gain_code;
    return s;
  }
  Pga112Status shutdown() noexcept { return write(pga112::kShutdown); }
  Pga112Status wake() noexcept { return write(pga112::kWake); }
  [[nodiscard]] std::uint8_t gain_code() const noexcept { return gain_code_; }

 private:
  Pga112Status write(std::uint16_t word) noexcept {
    const std::array<std::uint8_t, 2> tx{static_cast<std::uint8_t>(word >> 8U), static_cast<std::uint8_t>(word)};
    return bus_.transfer(tx, {}) == BusStatus::kOk ? Pga112Status::kOk : Pga112Status::kBusError;
  }

  Bus& bus_;
  std::uint8_t gain_code_ = 0U;
};

}  // namespace radavoid::hal::chips
