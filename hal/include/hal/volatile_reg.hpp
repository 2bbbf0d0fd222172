#pragma once
/// @file
/// The one volatile register accessor of the project: a memory-mapped 32-bit
/// register at a fixed address, for the code that runs on a Cortex-M4F
/// (firmware/boards start-up and fault handling, hal/qemu_mps2, the XMC4700
/// drivers' mmio back end and RAM flash sequences). Always inlined: the flash
/// sequences that run from RAM must not call back into flash. Never used by
/// portable code (dsp/, tracking/, avoidance/ do not include hal/), and never
/// on the host, where these addresses mean nothing (the XMC4700 drivers reach
/// registers through hal/xmc4700/mmio.hpp, which the host tests replace by a
/// register file).

#include <cstdint>

namespace radavoid::hal {

/// The 32-bit register at `address`: read it, write it, or both.
[[nodiscard, gnu::always_inline]] inline volatile std::uint32_t& reg(std::uintptr_t address) noexcept {
  return *reinterpret_cast<volatile std::uint32_t*>(address);
}

}  // namespace radavoid::hal
