#pragma once
/// @file
/// Two flash banks reserved for the configuration store (on the XMC4700:
/// sectors 14 and 15, 256 KiB each at 0x0C18_0000; docs/position2go.md). Flash is
/// erased a whole bank at a time and programmed a page at a time; erased
/// cells read 0x00 on the XMC4700. A power cut may interrupt any erase or
/// program and leave that bank or page in an undefined state.

#include <cstddef>
#include <cstdint>
#include <span>

namespace radavoid::hal {

enum class [[nodiscard]] FlashStatus : std::uint8_t{
    kOk = 0,
    kOutOfRange,  ///< bank, offset or length outside the bank, or an unaligned page
    kFailed,      ///< the flash reported an error (verify failure, protection)
    kTimeout,     ///< the operation did not finish within its time-out (the flash may still be busy)
};

class ConfigFlash {
 public:
  ConfigFlash() = default;
  ConfigFlash(const ConfigFlash&) = delete;
  ConfigFlash& operator=(const ConfigFlash&) = delete;

  static constexpr std::uint8_t kBanks = 2;

  [[nodiscard]] virtual std::size_t bank_bytes() const noexcept = 0;
  [[nodiscard]] virtual std::size_t page_bytes() const noexcept = 0;
  /// The value every byte reads after an erase.
  [[nodiscard]] virtual std::uint8_t erased_value() const noexcept = 0;
  virtual FlashStatus erase_bank(std::uint8_t bank) noexcept = 0;
  /// Programs one whole page at a page-aligned offset of an erased bank.
  virtual FlashStatus program_page(std::uint8_t bank, std::size_t offset,
                                   std::span<const std::uint8_t> page) noexcept = 0;
  virtual FlashStatus read(std::uint8_t bank, std::size_t offset, std::span<std::uint8_t> out) const noexcept = 0;

 protected:
  ~ConfigFlash() = default;
};

}  // namespace radavoid::hal
