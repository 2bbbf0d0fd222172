#pragma once
/// @file
/// The bit-banged SPI (hal/chips/bitbang_spi.hpp) on the XMC4700's GPIO
/// ports, with delay_us as its clock: the chip drivers' bus on the
/// Position2Go. Instantiated once, in bitbang_spi.cpp.

#include <cstdint>

#include "hal/chips/bitbang_spi.hpp"
#include "hal/xmc4700/clock_tree.hpp"
#include "hal/xmc4700/gpio.hpp"

namespace radavoid::hal::xmc4700 {

/// hal::chips::GpioDriver on the XMC4700 ports.
struct Gpio {
  using Pin = xmc4700::Pin;
  static void make_output(Pin p, bool level) noexcept { gpio_make_output(p, level); }
  static void make_input(Pin p) noexcept { gpio_make_input(p); }
  static void write(Pin p, bool level) noexcept { gpio_write(p, level); }
  [[nodiscard]] static bool read(Pin p) noexcept { return gpio_read(p); }
  static void delay_us(std::uint32_t us) noexcept { xmc4700::delay_us(us); }
};

using SpiPins = chips::SpiPins<Gpio>;
using BitBangSpi = chips::BitBangSpi<Gpio>;
static_assert(chips::SpiDevice<BitBangSpi>);

}  // namespace radavoid::hal::xmc4700

extern template class radavoid::hal::chips::BitBangSpi<radavoid::hal::xmc4700::Gpio>;
