#include "hal/xmc4700/mmio.hpp"

#include "hal/volatile_reg.hpp"

namespace radavoid::hal::xmc4700::mmio {

std::uint32_t read(std::uintptr_t address) noexcept {
  return hal::reg(address);
}

void write(std::uintptr_t address, std::uint32_t value) noexcept {
  hal::reg(address) = value;
}

}  // namespace radavoid::hal::xmc4700::mmio
