// The flash command sequences on mmio::read/write: host tests (emulated
// register file with a flash model) and QEMU (RAM register bank).
#include "hal/xmc4700/flash_sequences.hpp"
#include "hal/xmc4700/mmio.hpp"

namespace radavoid::hal::xmc4700::flash {
namespace {

struct MmioIo {
  static std::uint32_t read(std::uintptr_t a) noexcept { return mmio::read(a); }
  static void write(std::uintptr_t a, std::uint32_t v) noexcept { mmio::write(a, v); }
};

}  // namespace

OpResult ram_erase_sector(std::uintptr_t sector, const OpLimits& limits) noexcept {
  return Sequences<MmioIo>::erase_sector(sector, limits);
}
OpResult ram_write_page(std::uintptr_t page, const std::uint32_t* words, const OpLimits& limits) noexcept {
  return Sequences<MmioIo>::write_page(page, words, limits);
}

}  // namespace radavoid::hal::xmc4700::flash
