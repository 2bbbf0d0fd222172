#pragma once
/// @file
/// hal::ConfigFlash on the XMC4700's PFLASH: the two physical sectors the
/// linker script reserves for the configuration store (sectors 14 and 15,
/// 256 KiB each, at 0x0C18_0000 and 0x0C1C_0000 in the uncached alias; the
/// image must never grow into them: firmware/boards/position2go/xmc4700.ld).
///
/// Each erase or page write runs its command sequence and the busy wait from
/// RAM (flash_sequences.hpp), with interrupts masked (a vector fetch from the
/// busy flash would stall the CPU for the whole operation, and with it the
/// time-out and the watchdog service), a time-out on the core's cycle counter
/// and, optionally, the watchdog serviced on every poll. Afterwards the FSR
/// says whether it worked; a written page is also read back and compared.
/// Reads go through the uncached alias, so a freshly written page is seen.
///
/// While an operation runs the CPU does nothing else: a sector erase takes
/// on the order of a second, during which acquisition interrupts wait (the
/// front end counts the overrun). The application only saves after the RC
/// stream to the flight controller has stopped.

#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/config_flash.hpp"
#include "hal/xmc4700/flash_sequences.hpp"

namespace radavoid::hal::xmc4700 {

struct ConfigFlashSettings {
  std::uint32_t cpu_hz = 144'000'000U;
  /// Longest sector erase accepted before kTimeout. [?] 256 KiB physical
  /// sector: check against the data sheet's t_ERP maximum; kept generous.
  std::uint32_t erase_timeout_ms = 8000;
  /// Longest page write accepted before kTimeout ([?] t_PRP maximum).
  std::uint32_t program_timeout_ms = 50;
  /// Service the WDT while waiting (it runs on its own clock meanwhile).
  bool service_watchdog = true;
};

/// Why the last operation failed (for the log and the tests).
struct ConfigFlashDiagnostics {
  std::uint32_t last_fsr = 0;
  std::uint32_t timeouts = 0;
  std::uint32_t sequence_errors = 0;   ///< the flash refused the command sequence (SQER, no PFPAGE/PROG/ERASE)
  std::uint32_t operation_errors = 0;  ///< PFOPER, PROER, PFDBER or VER after the operation
  std::uint32_t verify_errors = 0;     ///< the page read back differs
};

class Xmc4700ConfigFlash final : public ConfigFlash {
 public:
  static constexpr std::uintptr_t kBank0Address = 0x0C180000U;  ///< sector 14
  static constexpr std::uintptr_t kBank1Address = 0x0C1C0000U;  ///< sector 15
  static constexpr std::size_t kBankBytes = 256U * 1024U;

  explicit Xmc4700ConfigFlash(const ConfigFlashSettings& settings = ConfigFlashSettings{}) noexcept;

  [[nodiscard]] std::size_t bank_bytes() const noexcept override { return kBankBytes; }
  [[nodiscard]] std::size_t page_bytes() const noexcept override { return flash::kPageBytes; }
  [[nodiscard]] std::uint8_t erased_value() const noexcept override { return 0x00U; }
  FlashStatus erase_bank(std::uint8_t bank) noexcept override;
  FlashStatus program_page(std::uint8_t bank, std::size_t offset, std::span<const std::uint8_t> page) noexcept override;
  FlashStatus read(std::uint8_t bank, std::size_t offset, std::span<std::uint8_t> out) const noexcept override;

  [[nodiscard]] const ConfigFlashDiagnostics& diagnostics() const noexcept { return diag_; }
  [[nodiscard]] static std::uintptr_t bank_address(std::uint8_t bank) noexcept {
    return bank == 0 ? kBank0Address : kBank1Address;
  }

 private:
  FlashStatus judge(const flash::OpResult& r) noexcept;
  void enable_cycle_counter() noexcept;

  flash::OpLimits erase_limits_{};
  flash::OpLimits program_limits_{};
  std::array<std::uint32_t, flash::kPageWords> words_{};
  ConfigFlashDiagnostics diag_{};
};

}  // namespace radavoid::hal::xmc4700
