#pragma once
/// @file
/// Infineon BGT24MTR12 24 GHz transceiver: one 16-bit control word, write
/// only, MSB first (docs/position2go.md, [V]).
///
/// | bit | meaning |
/// |---|---|
/// | 15 | 1 = LNA gain reduced |
/// | 13, 8, 7 | analog multiplexer select (000 = TX power output) |
/// | 12 | 1 = TX power amplifier off |
/// | 10, 9 | must be 0 |
/// | 6 | 1 = divide-by-65536 output off |
/// | 5 | 1 = divide-by-16 output off (kept 0: the LMX2491 needs it) |
/// | 4 | high LO-buffer power |
/// | 3 | high TX-buffer power |
/// | 2..0 | TX power reduction 0 (none) .. 7 (-9 dB) |

#include <array>
#include <cstdint>

#include "hal/chips/spi_device.hpp"

namespace radavoid::hal::chips {

enum class [[nodiscard]] Bgt24Status : std::uint8_t{
    kOk = 0,
    kInvalidArgument,  ///< TX power reduction above 7; nothing was written
    kBusError,         ///< the bus refused the transfer
};

namespace bgt24 {
inline constexpr std::uint16_t kLnaGainReduced = 1U << 15U;
inline constexpr std::uint16_t kPaOff = 1U << 12U;
inline constexpr std::uint16_t kDiv64kOff = 1U << 6U;
inline constexpr std::uint16_t kDiv16Off = 1U << 5U;
inline constexpr std::uint16_t kHighLoBuffer = 1U << 4U;
inline constexpr std::uint16_t kHighTxBuffer = 1U << 3U;
inline constexpr std::uint16_t kTxPowerReductionMask = 0x7U;
/// Must-be-zero bits 10 and 9.
inline constexpr std::uint16_t kReservedMask = (1U << 10U) | (1U << 9U);
/// PA off, /65536 output off, high TX-buffer power, /16 on, full LNA gain.
inline constexpr std::uint16_t kBaseWord = kPaOff | kDiv64kOff | kHighTxBuffer;
static_assert(kBaseWord == 0x1048U, "docs/position2go.md base word");
inline constexpr std::uint8_t kMaxTxPowerReduction = 7U;
/// Analog multiplexer bits AMUX0 (7), AMUX1 (8), AMUX2 (13).
inline constexpr std::uint16_t kAmuxMask = (1U << 7U) | (1U << 8U) | (1U << 13U);
/// Temperature sensor on the analog output: T[degC] = 0.2629 x mV - 364.32
/// (docs/position2go.md [V]); VADC G3 CH5 on the Position2Go.
[[nodiscard]] constexpr float temperature_c(float millivolts) noexcept {
  return 0.2629f * millivolts - 364.32f;
}
}  // namespace bgt24

/// What the BGT24MTR12's analog output (AMUX) shows. Codes [V2] (seen in a
/// copy of the vendor's driver): AMUX2..0 = 000 TX power, 001 TX power
/// reference, 100 temperature.
enum class Bgt24Analog : std::uint8_t { kTxPower = 0, kTxPowerReference = 1, kTemperature = 4 };

template <SpiDevice Bus>
class Bgt24mtr12 {
 public:
  explicit Bgt24mtr12(Bus& bus) noexcept : bus_(bus) {}

  /// Writes the base word (PA off). Part of the board's power-up order.
  Bgt24Status init() noexcept {
    word_ = bgt24::kBaseWord;
    return write();
  }
  Bgt24Status set_tx(bool on) noexcept {
    word_ = on ? static_cast<std::uint16_t>(word_ & ~bgt24::kPaOff) : static_cast<std::uint16_t>(word_ | bgt24::kPaOff);
    return write();
  }
  Bgt24Status set_lna_gain_reduced(bool reduced) noexcept {
    word_ = reduced ? static_cast<std::uint16_t>(word_ | bgt24::kLnaGainReduced)
                    : static_cast<std::uint16_t>(word_ & ~bgt24::kLnaGainReduced);
    return write();
  }
  /// 0 = full power .. 7 = -9 dB.
  Bgt24Status set_tx_power_reduction(std::uint8_t steps) noexcept {
    if (steps > bgt24::kMaxTxPowerReduction) return Bgt24Status::kInvalidArgument;
    word_ = static_cast<std::uint16_t>((word_ & ~bgt24::kTxPowerReductionMask) | steps);
    return write();
  }
  Bgt24Status set_analog_output(Bgt24Analog what) noexcept {
    const auto code = static_cast<unsigned>(what);
    const std::uint16_t bits =
        static_cast<std::uint16_t>(((code & 1U) << 7U) | (((code >> 1U) & 1U) << 8U) | (((code >> 2U) & 1U) << 13U));
    word_ = static_cast<std::uint16_t>((word_ & ~bgt24::kAmuxMask) | bits);
    return write();
  }
  [[nodiscard]] bool tx_on() const noexcept { return (word_ & bgt24::kPaOff) == 0U; }
  /// The last word written (the chip cannot be read back).
  [[nodiscard]] std::uint16_t control_word() const noexcept { return word_; }

 private:
  Bgt24Status write() noexcept {
    // Invariants of the word: reserved bits and the /16 output (the PLL's
    // feedback) are never set by any path above.
    const std::array<std::uint8_t, 2> tx{static_cast<std::uint8_t>(word_ >> 8U), static_cast<std::uint8_t>(word_)};
    return bus_.transfer(tx, {}) == BusStatus::kOk ? Bgt24Status::kOk : Bgt24Status::kBusError;
  }

  Bus& bus_;
  std::uint16_t word_ = bgt24::kBaseWord;
};

}  // namespace radavoid::hal::chips
