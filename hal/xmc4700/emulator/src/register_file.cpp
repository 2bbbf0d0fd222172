#include "hal/xmc4700/emulator/register_file.hpp"

#include "hal/xmc4700/clock_tree.hpp"
#include "hal/xmc4700/cpu.hpp"
#include "hal/xmc4700/mmio.hpp"
#include "hal/xmc4700/registers.hpp"

namespace radavoid::hal::xmc4700::emulator {
namespace reg = xmc4700::reg;

RegisterFile& RegisterFile::get() {
  static RegisterFile file;
  return file;
}

void RegisterFile::reset() {
  mem_.clear();
  log.clear();
  oscillator_works = true;
  pll_locks = true;
  peripherals_leave_reset = true;
  input_level = [](unsigned, unsigned) { return false; };
  read_hook = nullptr;
  write_hook = nullptr;
  irq_saves = 0;
  irq_restores = 0;
  pllcon1_written_ = false;
  // Reset values (docs/xmc_clock.md): PLLCON0 0x00030003, PLLCON2 1, OSCHPCTRL
  // 0x3C, FCON 6; every peripheral held in reset and gated.
  mem_[reg::kScuPllPllcon0] = 0x00030003U;
  mem_[reg::kScuPllPllcon2] = 0x1U;
  mem_[reg::kScuOscOschpctrl] = 0x3CU;
  mem_[reg::kFlash0Fcon] = 0x6U;
  for (unsigned n = 0; n < 4U; ++n) {
    mem_[reg::scu_prstat(n)] = 0xFFFFFFFFU;
    mem_[reg::scu_cgatstat(n)] = 0xFFFFFFFFU;
  }
}

std::uint32_t RegisterFile::peek(std::uintptr_t address) const {
  const auto it = mem_.find(address);
  return it == mem_.end() ? 0U : it->second;
}

std::uint32_t RegisterFile::modelled_read(std::uintptr_t address) const {
  if (address == reg::kScuPllPllstat) {
    const std::uint32_t con0 = peek(reg::kScuPllPllcon0);
    const std::uint32_t osc = peek(reg::kScuOscOschpctrl);
    const bool powered = (con0 & (reg::kPllcon0Vcopwd | reg::kPllcon0Pllpwd)) == 0U;
    const bool osc_on = ((osc >> reg::kOschpctrlModePos) & 3U) == 0U;
    std::uint32_t stat = 0U;
    if (oscillator_works && powered && osc_on && (con0 & reg::kPllcon0Oscres) == 0U) stat |= reg::kPllstatOscUsable;
    if (pll_locks && powered && pllcon1_written_ && (con0 & reg::kPllcon0Findis) == 0U &&
        (stat & reg::kPllstatOscUsable) != 0U) {
      stat |= reg::kPllstatVcolock;
    }
    if ((con0 & reg::kPllcon0Vcobyp) != 0U) stat |= reg::kPllstatVcobyst;
    return stat;
  }
  for (unsigned port = 0; port < 16U; ++port) {
    if (port > 9U && port < 14U) continue;
    const std::uintptr_t base = reg::port_base(port);
    if (address == base + reg::kPortIn) {
      std::uint32_t in = 0U;
      const std::uint32_t out = peek(base + reg::kPortOut);
      for (unsigned pin = 0; pin < 16U; ++pin) {
        const std::uint32_t iocr = peek(base + reg::kPortIocr0 + (pin / 4U) * 4U);
        const std::uint32_t pc = (iocr >> ((pin % 4U) * 8U + 3U)) & 0x1FU;
        const bool level = pc >= 0x10U ? ((out >> pin) & 1U) != 0U : input_level(port, pin);
        if (level) in |= 1U << pin;
      }
      return in;
    }
  }
  return peek(address);
}

std::uint32_t RegisterFile::read(std::uintptr_t address) {
  std::optional<std::uint32_t> hooked;
  if (read_hook) hooked = read_hook(address);
  const std::uint32_t v = hooked ? *hooked : modelled_read(address);
  log.push_back({Access::Kind::kRead, address, v});
  return v;
}

void RegisterFile::write(std::uintptr_t address, std::uint32_t value) {
  log.push_back({Access::Kind::kWrite, address, value});
  if (write_hook && write_hook(address, value)) return;
  if (address == reg::kScuPllPllcon1) pllcon1_written_ = true;
  for (unsigned n = 0; n < 4U; ++n) {
    if (address == reg::scu_prclr(n)) {
      if (peripherals_leave_reset) mem_[reg::scu_prstat(n)] = peek(reg::scu_prstat(n)) & ~value;
      return;
    }
    if (address == reg::scu_cgatclr(n)) {
      mem_[reg::scu_cgatstat(n)] = peek(reg::scu_cgatstat(n)) & ~value;
      return;
    }
  }
  for (unsigned port = 0; port < 16U; ++port) {
    if (port > 9U && port < 14U) continue;
    const std::uintptr_t base = reg::port_base(port);
    if (address == base + reg::kPortOmr) {
      std::uint32_t out = peek(base + reg::kPortOut);
      for (unsigned pin = 0; pin < 16U; ++pin) {
        const bool set = ((value >> pin) & 1U) != 0U;
        const bool clear = ((value >> (pin + 16U)) & 1U) != 0U;
        if (set && clear) {
          out ^= 1U << pin;
        } else if (set) {
          out |= 1U << pin;
        } else if (clear) {
          out &= ~(1U << pin);
        }
      }
      mem_[base + reg::kPortOut] = out;
      return;
    }
  }
  mem_[address] = value;
}

void RegisterFile::delay(std::uint32_t us) {
  log.push_back({Access::Kind::kDelay, 0U, us});
}

std::vector<std::uint32_t> RegisterFile::writes_to(std::uintptr_t address) const {
  std::vector<std::uint32_t> out;
  for (const Access& a : log) {
    if (a.kind == Access::Kind::kWrite && a.address == address) out.push_back(a.value);
  }
  return out;
}

long RegisterFile::first_write(std::uintptr_t address) const {
  for (std::size_t i = 0; i < log.size(); ++i) {
    if (log[i].kind == Access::Kind::kWrite && log[i].address == address) return static_cast<long>(i);
  }
  return -1;
}

}  // namespace radavoid::hal::xmc4700::emulator

// The platform functions the drivers link against.
namespace radavoid::hal::xmc4700 {
namespace mmio {
std::uint32_t read(std::uintptr_t address) noexcept {
  return emulator::RegisterFile::get().read(address);
}
void write(std::uintptr_t address, std::uint32_t value) noexcept {
  emulator::RegisterFile::get().write(address, value);
}
}  // namespace mmio
void delay_us(std::uint32_t us) noexcept {
  emulator::RegisterFile::get().delay(us);
}
std::uint32_t irq_save() noexcept {
  ++emulator::RegisterFile::get().irq_saves;
  return 0U;
}
void irq_restore(std::uint32_t /*state*/) noexcept {
  ++emulator::RegisterFile::get().irq_restores;
}
}  // namespace radavoid::hal::xmc4700
