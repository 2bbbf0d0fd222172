#include "hal/xmc4700/config_flash.hpp"

#include "hal/xmc4700/cpu.hpp"
#include "hal/xmc4700/mmio.hpp"

namespace radavoid::hal::xmc4700 {
namespace {

std::uint32_t cycles_for(std::uint32_t cpu_hz, std::uint32_t ms) noexcept {
  const std::uint64_t c = static_cast<std::uint64_t>(cpu_hz / 1000U) * ms;
  // The counter is 32 bits: at 144 MHz that is 29.8 s at most.
  return c > 0xFFFFFFFFULL ? 0xFFFFFFFFU : static_cast<std::uint32_t>(c);
}

}  // namespace

Xmc4700ConfigFlash::Xmc4700ConfigFlash(const ConfigFlashSettings& s) noexcept {
  erase_limits_ = {cycles_for(s.cpu_hz, s.erase_timeout_ms), s.service_watchdog};
  program_limits_ = {cycles_for(s.cpu_hz, s.program_timeout_ms), s.service_watchdog};
}

void Xmc4700ConfigFlash::enable_cycle_counter() noexcept {
  mmio::modify(flash::kDemcr, flash::kDemcrTrcena, flash::kDemcrTrcena);
  mmio::modify(flash::kDwtCtrl, flash::kDwtCtrlCyccntena, flash::kDwtCtrlCyccntena);
}

FlashStatus Xmc4700ConfigFlash::judge(const flash::OpResult& r) noexcept {
  diag_.last_fsr = r.fsr;
  if (r.timed_out) {
    ++diag_.timeouts;
    return FlashStatus::kTimeout;
  }
  if (r.sequence_refused) {
    ++diag_.sequence_errors;
    return FlashStatus::kFailed;
  }
  if ((r.fsr & flash::kFsrErrors) != 0U) {
    ++diag_.operation_errors;
    return FlashStatus::kFailed;
  }
  return FlashStatus::kOk;
}

FlashStatus Xmc4700ConfigFlash::erase_bank(std::uint8_t bank) noexcept {
  if (bank >= kBanks) return FlashStatus::kOutOfRange;
  enable_cycle_counter();
  flash::OpResult r;
  {
    IrqLock lock;
    r = flash::ram_erase_sector(bank_address(bank), erase_limits_);
  }
  return judge(r);
}

FlashStatus Xmc4700ConfigFlash::program_page(std::uint8_t bank, std::size_t offset,
                                             std::span<const std::uint8_t> page) noexcept {
  if (bank >= kBanks || page.size() != flash::kPageBytes || offset % flash::kPageBytes != 0U ||
      offset > kBankBytes - flash::kPageBytes) {
    return FlashStatus::kOutOfRange;
  }
  // The page as words in RAM (the sequence must not read flash, nor an
  // unaligned source).
  for (std::size_t i = 0; i < flash::kPageWords; ++i) {
    words_[i] = static_cast<std::uint32_t>(page[4 * i]) | (static_cast<std::uint32_t>(page[4 * i + 1]) << 8U) |
                (static_cast<std::uint32_t>(page[4 * i + 2]) << 16U) |
                (static_cast<std::uint32_t>(page[4 * i + 3]) << 24U);
  }
  enable_cycle_counter();
  const std::uintptr_t address = bank_address(bank) + offset;
  flash::OpResult r;
  {
    IrqLock lock;
    r = flash::ram_write_page(address, words_.data(), program_limits_);
  }
  const FlashStatus st = judge(r);
  if (st != FlashStatus::kOk) return st;
  for (std::size_t i = 0; i < flash::kPageWords; ++i) {
    if (mmio::read(address + 4U * i) != words_[i]) {
      ++diag_.verify_errors;
      return FlashStatus::kFailed;
    }
  }
  return FlashStatus::kOk;
}

FlashStatus Xmc4700ConfigFlash::read(std::uint8_t bank, std::size_t offset,
                                     std::span<std::uint8_t> out) const noexcept {
  if (bank >= kBanks || offset > kBankBytes || out.size() > kBankBytes - offset) return FlashStatus::kOutOfRange;
  const std::uintptr_t base = bank_address(bank);
  std::size_t i = 0;
  while (i < out.size()) {
    const std::size_t at = offset + i;
    const std::uint32_t word = mmio::read(base + (at & ~std::size_t{3}));
    const std::size_t shift = 8U * (at & 3U);
    out[i++] = static_cast<std::uint8_t>(word >> shift);
  }
  return FlashStatus::kOk;
}

}  // namespace radavoid::hal::xmc4700
