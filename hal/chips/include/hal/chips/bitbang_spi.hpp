#pragma once
/// @file
/// Bit-banged SPI on GPIO pins, mode 0 (clock idles low, data set up before
/// the rising edge and sampled on it), MSB first, chip select active low.
/// MCU-independent: the pins and the delay come from a `GpioDriver` (the
/// XMC4700's is hal/xmc4700/bitbang_spi.hpp, a test's records the levels).
/// On the Position2Go the clock line P8.5 is shared by the BGT24MTR12, the
/// LMX2491 and the PGA112; each chip has its own select (and the PGA its own
/// data line), so each chip gets its own BitBangSpi over the shared clock.

#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/chips/spi_device.hpp"

namespace radavoid::hal::chips {

/// Static pin and delay functions of one MCU: `G::Pin` names a pin.
template <typename G>
concept GpioDriver = requires(typename G::Pin pin, bool level, std::uint32_t us) {
  { G::make_output(pin, level) }
  noexcept;
  { G::make_input(pin) }
  noexcept;
  { G::write(pin, level) }
  noexcept;
  { G::read(pin) }
  noexcept->std::same_as<bool>;
  { G::delay_us(us) }
  noexcept;
};

template <GpioDriver G>
struct SpiPins {
  typename G::Pin clock;
  typename G::Pin data_out;
  typename G::Pin chip_select;  ///< active low
  typename G::Pin data_in;      ///< only used when has_data_in
  bool has_data_in = false;
};

template <GpioDriver G>
class BitBangSpi {
 public:
  /// `half_period_us`: time each clock level is held (1 us = 500 kHz, far
  /// below every chip's limit; the chips are programmed only at configure()).
  constexpr explicit BitBangSpi(const SpiPins<G>& pins, std::uint32_t half_period_us = 1U) noexcept
      : pins_(pins), half_period_us_(half_period_us) {}

  /// Pins to their idle levels: select high, clock low, data low.
  void init() noexcept;
  BusStatus transfer(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) noexcept;

 private:
  SpiPins<G> pins_;
  std::uint32_t half_period_us_;
};

// Out of the class body (not implicitly inline): an MCU library can
// instantiate them once (extern template) like an ordinary function.
template <GpioDriver G>
void BitBangSpi<G>::init() noexcept {
  G::make_output(pins_.chip_select, true);
  G::make_output(pins_.clock, false);
  G::make_output(pins_.data_out, false);
  if (pins_.has_data_in) G::make_input(pins_.data_in);
}

template <GpioDriver G>
BusStatus BitBangSpi<G>::transfer(std::span<const std::uint8_t> tx, std::span<std::uint8_t> rx) noexcept {
  if (!rx.empty() && rx.size() != tx.size()) return BusStatus::kInvalidLength;
  G::write(pins_.clock, false);
  G::write(pins_.chip_select, false);
  G::delay_us(half_period_us_);
  for (std::size_t i = 0; i < tx.size(); ++i) {
    std::uint8_t in = 0;
    for (unsigned bit = 0; bit < 8U; ++bit) {
      const bool level = ((static_cast<unsigned>(tx[i]) >> (7U - bit)) & 1U) != 0U;
      G::write(pins_.data_out, level);  // set up while the clock is low
      G::delay_us(half_period_us_);
      G::write(pins_.clock, true);  // the chip samples on this edge
      if (pins_.has_data_in) {
        in = static_cast<std::uint8_t>((static_cast<unsigned>(in) << 1U) | (G::read(pins_.data_in) ? 1U : 0U));
      }
      G::delay_us(half_period_us_);
      G::write(pins_.clock, false);
    }
    if (!rx.empty()) rx[i] = in;
  }
  G::write(pins_.data_out, false);
  G::delay_us(half_period_us_);
  G::write(pins_.chip_select, true);  // the chips latch on this rising edge
  G::delay_us(half_period_us_);
  return BusStatus::kOk;
}

}  // namespace radavoid::hal::chips
