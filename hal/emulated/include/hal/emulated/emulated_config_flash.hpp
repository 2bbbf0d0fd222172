#pragma once
/// @file
/// Emulated configuration flash with power-cut injection: after a chosen
/// number of flash operations the "power fails" in the middle of the next one
/// (an erase leaves the bank a mix of old and erased bytes, a program leaves
/// part of the page written), and every later operation fails until
/// power_restored(). The contents survive, as flash does.

#include <cstdint>
#include <vector>

#include "hal/config_flash.hpp"

namespace radavoid::hal::emulated {

class EmulatedConfigFlash final : public ConfigFlash {
 public:
  /// The XMC4700's banks are 256 KiB; the default here is smaller (for speed)
  /// but holds the longest configuration text (kMaxConfigTextBytes) and its
  /// header page, so a save never fails for the emulation's sake.
  explicit EmulatedConfigFlash(std::size_t bank_bytes = 16384, std::size_t page_bytes = 256,
                               std::uint8_t erased_value = 0x00);

  [[nodiscard]] std::size_t bank_bytes() const noexcept override { return bank_bytes_; }
  [[nodiscard]] std::size_t page_bytes() const noexcept override { return page_bytes_; }
  [[nodiscard]] std::uint8_t erased_value() const noexcept override { return erased_; }
  FlashStatus erase_bank(std::uint8_t bank) noexcept override;
  FlashStatus program_page(std::uint8_t bank, std::size_t offset, std::span<const std::uint8_t> page) noexcept override;
  FlashStatus read(std::uint8_t bank, std::size_t offset, std::span<std::uint8_t> out) const noexcept override;

  /// The power fails during operation number `n` (0 = the next one) from now.
  void cut_power_during_operation(std::uint32_t n, std::uint32_t seed = 1) noexcept;
  void power_restored() noexcept { powered_ = true; }
  [[nodiscard]] bool powered() const noexcept { return powered_; }
  [[nodiscard]] std::uint32_t operations() const noexcept { return operations_; }
  /// Direct access for tests that corrupt the contents.
  std::vector<std::uint8_t>& bank(std::uint8_t b) { return banks_[b]; }

 private:
  bool fails_now() noexcept;

  std::size_t bank_bytes_;
  std::size_t page_bytes_;
  std::uint8_t erased_;
  std::vector<std::uint8_t> banks_[kBanks];
  std::uint32_t operations_ = 0;
  std::int64_t cut_at_ = -1;
  std::uint32_t seed_ = 1;
  bool powered_ = true;
};

}  // namespace radavoid::hal::emulated
