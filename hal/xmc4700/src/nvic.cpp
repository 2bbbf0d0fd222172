#include "hal/xmc4700/cpu.hpp"

#include "hal/cortex_m/system_registers.hpp"
#include "hal/xmc4700/mmio.hpp"

namespace radavoid::hal::xmc4700 {
namespace {
namespace cm = cortex_m;
// NVIC priorities: one byte per interrupt, priority in the top bits; the
// XMC4700 implements 6.
constexpr unsigned kPriorityBits = 6U;
}  // namespace

void nvic_enable(unsigned irq, std::uint8_t priority) noexcept {
  const std::uintptr_t ipr = cm::nvic_ipr(irq);
  const unsigned shift = (irq % 4U) * 8U;
  const std::uint32_t value = static_cast<std::uint32_t>(priority & 0x3FU) << (8U - kPriorityBits);
  mmio::modify(ipr, 0xFFU << shift, value << shift);
  mmio::write(cm::nvic_iser(irq), cm::nvic_bit(irq));
}

void nvic_disable(unsigned irq) noexcept {
  mmio::write(cm::nvic_icer(irq), cm::nvic_bit(irq));
}

}  // namespace radavoid::hal::xmc4700
