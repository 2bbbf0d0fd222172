// The flash command sequences on the XMC4700 itself, in RAM: both functions
// go to .ramfunc, which the linker script's .data rule collects (copied
// from flash to RAM at start-up), and are called with a long call (RAM is
// beyond a BL's reach from flash). Everything they use is inlined: no call
// back into flash while it is busy.
#include "hal/volatile_reg.hpp"
#include "hal/xmc4700/flash_sequences.hpp"

#define RADAVOID_RAMFUNC __attribute__((section(".ramfunc"), noinline, long_call))

namespace radavoid::hal::xmc4700::flash {
namespace {

struct VolatileIo {
  [[gnu::always_inline]] static inline std::uint32_t read(std::uintptr_t a) noexcept { return hal::reg(a); }
  [[gnu::always_inline]] static inline void write(std::uintptr_t a, std::uint32_t v) noexcept { hal::reg(a) = v; }
};

}  // namespace

RADAVOID_RAMFUNC OpResult ram_erase_sector(std::uintptr_t sector, const OpLimits& limits) noexcept {
  return Sequences<VolatileIo>::erase_sector(sector, limits);
}
RADAVOID_RAMFUNC OpResult ram_write_page(std::uintptr_t page, const std::uint32_t* words,
                                         const OpLimits& limits) noexcept {
  return Sequences<VolatileIo>::write_page(page, words, limits);
}

}  // namespace radavoid::hal::xmc4700::flash
