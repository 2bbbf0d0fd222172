#pragma once
/// @file
/// An emulated XMC4700 register file for the host: implements mmio::read /
/// mmio::write and delay_us, records every access in order, and models the
/// few bits the drivers poll or depend on (OSC_HP usable, PLL lock and
/// bypass status, peripheral reset status, port OUT via OMR, port IN).

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <vector>

namespace radavoid::hal::xmc4700::emulator {

struct Access {
  enum class Kind { kRead, kWrite, kDelay };
  Kind kind;
  std::uintptr_t address;  ///< 0 for a delay
  std::uint32_t value;     ///< value read or written, or microseconds waited
};

class RegisterFile {
 public:
  static RegisterFile& get();

  /// Reset values of the modelled registers, an empty log, default models.
  void reset();

  std::uint32_t read(std::uintptr_t address);
  void write(std::uintptr_t address, std::uint32_t value);
  void delay(std::uint32_t us);

  /// Stored value without logging.
  [[nodiscard]] std::uint32_t peek(std::uintptr_t address) const;
  void poke(std::uintptr_t address, std::uint32_t value) { mem_[address] = value; }

  /// Writes to one address, in order.
  [[nodiscard]] std::vector<std::uint32_t> writes_to(std::uintptr_t address) const;
  /// Index in the log of the first write to `address`, or -1.
  [[nodiscard]] long first_write(std::uintptr_t address) const;

  std::vector<Access> log;
  // Models.
  bool oscillator_works = true;
  bool pll_locks = true;
  bool peripherals_leave_reset = true;  ///< PRCLR clears PRSTAT
  /// Level of an input pin when IN is read (port, pin) -> level.
  std::function<bool(unsigned, unsigned)> input_level;
  /// Test-specific device model: a value for a read, or nullopt for the default.
  std::function<std::optional<std::uint32_t>(std::uintptr_t)> read_hook;
  /// Test-specific device model for writes (after logging): true when it
  /// consumed the write (nothing stored), false for the default behaviour.
  std::function<bool(std::uintptr_t, std::uint32_t)> write_hook;
  /// Critical sections entered (irq_save) and left (irq_restore).
  int irq_saves = 0;
  int irq_restores = 0;

 private:
  std::uint32_t modelled_read(std::uintptr_t address) const;
  std::map<std::uintptr_t, std::uint32_t> mem_;
  bool pllcon1_written_ = false;
};

}  // namespace radavoid::hal::xmc4700::emulator
