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

/// hal::chips::GpioDriver on the XMC4700 ports: the driver's own functions
/// (constant pointers, so every call is the direct call the SPI made before
/// it was generic; a forwarding wrapper would copy each Pin through the stack).
struct Gpio {
  using Pin = xmc4700::Pin;
  static constexpr auto make_output = &gpio_make_output;
  static constexpr auto make_input = &gpio_make_input;
  static constexpr auto write = &gpio_write;
  static constexpr auto read = &gpio_read;
  static constexpr auto delay_us = &xmc4700::delay_us;
};

using SpiPins = chips::SpiPins<Gpio>;
using BitBangSpi = chips::BitBangSpi<Gpio>;
static_assert(chips::SpiDevice<BitBangSpi>);

}  // namespace radavoid::hal::xmc4700

extern template class radavoid::hal::chips::BitBangSpi<radavoid::hal::xmc4700::Gpio>;
