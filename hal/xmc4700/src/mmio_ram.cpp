// mmio::read/write on a RAM register bank (QEMU builds; see mmio_ram.hpp).
#include "hal/xmc4700/mmio_ram.hpp"

#include "hal/xmc4700/mmio.hpp"

namespace radavoid::hal::xmc4700 {
namespace {

struct Slot {
  std::uintptr_t address;
  std::uint32_t value;
  bool used;
};
Slot g_slots[mmio_ram::kSlots];
std::uint32_t g_dropped = 0;
std::uint32_t g_accesses = 0;

/// Open addressing with linear probing, bounded by the table size; the slot
/// from the top 9 bits of a multiplicative hash (the low bits of register
/// addresses of parallel peripherals differ too little).
static_assert(mmio_ram::kSlots == 512U, "9-bit hash");
Slot* find(std::uintptr_t address, bool insert) noexcept {
  const std::uint32_t h = (static_cast<std::uint32_t>(address >> 2U) * 2654435761U) >> 23U;
  for (unsigned i = 0; i < mmio_ram::kSlots; ++i) {
    Slot& s = g_slots[(h + i) % mmio_ram::kSlots];
    if (s.used && s.address == address) return &s;
    if (!s.used) {
      if (!insert) return nullptr;
      s = Slot{address, 0U, true};
      return &s;
    }
  }
  return nullptr;
}

}  // namespace

namespace mmio {
std::uint32_t read(std::uintptr_t address) noexcept {
  ++g_accesses;
  const Slot* s = find(address, false);
  return s == nullptr ? 0U : s->value;
}
void write(std::uintptr_t address, std::uint32_t value) noexcept {
  ++g_accesses;
  Slot* s = find(address, true);
  if (s == nullptr) {
    ++g_dropped;
    return;
  }
  s->value = value;
}
}  // namespace mmio

namespace mmio_ram {
void reset() noexcept {
  for (Slot& s : g_slots) s = Slot{0U, 0U, false};
  g_dropped = 0;
  g_accesses = 0;
}
void poke(std::uintptr_t address, std::uint32_t value) noexcept {
  mmio::write(address, value);
}
std::uint32_t dropped_writes() noexcept {
  return g_dropped;
}
std::uint32_t accesses() noexcept {
  return g_accesses;
}
}  // namespace mmio_ram

}  // namespace radavoid::hal::xmc4700
