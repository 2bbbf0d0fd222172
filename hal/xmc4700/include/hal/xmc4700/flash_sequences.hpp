#pragma once
/// @file
/// The XMC4700 PFLASH command sequences (reference manual, "Flash command
/// sequences"; addresses in the uncached flash alias, data in the low byte):
///   Reset to Read   0x0C00_5554 <- 0xF0
///   Clear Status    0x0C00_5554 <- 0xF5
///   Enter Page Mode 0x0C00_5554 <- 0x50 (PFLASH)
///   Load Page       0x0C00_55F0 <- low word, 0x0C00_55F4 <- high word (64 bits per load, 32 per page)
///   Write Page      0x5554 <- 0xAA, 0xAAA8 <- 0x55, 0x5554 <- 0xA0, page address <- 0xAA
///   Erase Sector    0x5554 <- 0xAA, 0xAAA8 <- 0x55, 0x5554 <- 0x80,
///                   0x5554 <- 0xAA, 0xAAA8 <- 0x55, sector address <- 0x30
/// and the flash status register FLASH0_FSR at 0x5800_2010.
///
/// The PFLASH is one bank: while it programs or erases, a read from it stalls
/// the CPU until the operation ends (the Infineon flash family's rule), so a
/// wait loop in flash could neither time out nor service the watchdog. The
/// sequences are therefore templates on their register access: the board
/// instantiates them with plain volatile accesses inside functions placed in
/// RAM (flash_ram_target.cpp, section .ramfunc, copied at start-up like
/// .data); host tests and QEMU instantiate them on mmio::read/write
/// (flash_ram_mmio.cpp), so the same sequence is checked write by write.
/// Nothing in them calls out of line: every helper is a template member.

#include <cstddef>
#include <cstdint>

#include "hal/cortex_m/system_registers.hpp"

namespace radavoid::hal::xmc4700::flash {

inline constexpr std::uintptr_t kUncachedBase = 0x0C000000U;
inline constexpr std::uintptr_t kCmd5554 = kUncachedBase + 0x5554U;
inline constexpr std::uintptr_t kCmdAAA8 = kUncachedBase + 0xAAA8U;
inline constexpr std::uintptr_t kLoadLow = kUncachedBase + 0x55F0U;
inline constexpr std::uintptr_t kLoadHigh = kUncachedBase + 0x55F4U;
inline constexpr std::uintptr_t kFsr = 0x58002010U;  ///< FLASH0_FSR

inline constexpr std::uint32_t kDataResetToRead = 0xF0U;
inline constexpr std::uint32_t kDataClearStatus = 0xF5U;
inline constexpr std::uint32_t kDataEnterPageMode = 0x50U;
inline constexpr std::uint32_t kDataUnlock1 = 0xAAU;
inline constexpr std::uint32_t kDataUnlock2 = 0x55U;
inline constexpr std::uint32_t kDataWritePage = 0xA0U;
inline constexpr std::uint32_t kDataErase = 0x80U;
inline constexpr std::uint32_t kDataEraseSector = 0x30U;

// FSR bits.
inline constexpr std::uint32_t kFsrPbusy = 1U << 0U;    ///< PFLASH busy (not in read mode)
inline constexpr std::uint32_t kFsrFabusy = 1U << 1U;   ///< flash array busy
inline constexpr std::uint32_t kFsrProg = 1U << 4U;     ///< a write page was started
inline constexpr std::uint32_t kFsrErase = 1U << 5U;    ///< an erase was started
inline constexpr std::uint32_t kFsrPfpage = 1U << 6U;   ///< PFLASH in page mode
inline constexpr std::uint32_t kFsrPfoper = 1U << 8U;   ///< operation error
inline constexpr std::uint32_t kFsrSqer = 1U << 10U;    ///< command sequence error
inline constexpr std::uint32_t kFsrProer = 1U << 11U;   ///< protection error
inline constexpr std::uint32_t kFsrPfsber = 1U << 12U;  ///< single-bit error (corrected)
inline constexpr std::uint32_t kFsrPfdber = 1U << 14U;  ///< double-bit error
inline constexpr std::uint32_t kFsrVer = 1U << 31U;     ///< verify error
/// Any of these after an operation: it failed.
inline constexpr std::uint32_t kFsrErrors = kFsrPfoper | kFsrSqer | kFsrProer | kFsrPfdber | kFsrVer;

// Core debug cycle counter (the time-out clock: no flash access needed).
using cortex_m::kDemcr;
using cortex_m::kDemcrTrcena;
using cortex_m::kDwtCtrl;
using cortex_m::kDwtCtrlCyccntena;
using cortex_m::kDwtCyccnt;
// Watchdog service (hal/xmc4700/registers.hpp has the same values).
inline constexpr std::uintptr_t kWdtSrv = 0x50008008U;
inline constexpr std::uint32_t kWdtMagic = 0xABADCAFEU;

inline constexpr std::size_t kPageBytes = 256;
inline constexpr std::size_t kPageWords = kPageBytes / 4U;

/// What a sequence ends with: the FSR when it stopped and why.
struct OpResult {
  std::uint32_t fsr = 0;
  bool sequence_refused = false;  ///< SQER, or the expected PFPAGE/PROG/ERASE bit not set
  bool timed_out = false;         ///< still busy after the time-out
};

/// Time-out and watchdog for one operation.
struct OpLimits {
  std::uint32_t timeout_cycles = 0;
  bool service_watchdog = false;  ///< write the WDT service word on every poll
};

/// Io: static std::uint32_t read(std::uintptr_t), static void write(std::uintptr_t, std::uint32_t).
template <class Io>
struct Sequences {
  static void abort() noexcept {
    Io::write(kCmd5554, kDataResetToRead);  // leaves page mode, back to read mode
    Io::write(kCmd5554, kDataClearStatus);
  }

  /// Polls FSR until PBUSY clears, within the time-out (cycle counter).
  static OpResult wait(const OpLimits& limits) noexcept {
    const std::uint32_t start = Io::read(kDwtCyccnt);
    OpResult r;
    for (;;) {
      r.fsr = Io::read(kFsr);
      if ((r.fsr & kFsrPbusy) == 0U) return r;
      if (limits.service_watchdog) Io::write(kWdtSrv, kWdtMagic);
      if (Io::read(kDwtCyccnt) - start > limits.timeout_cycles) {
        r.timed_out = true;
        return r;
      }
    }
  }

  static OpResult erase_sector(std::uintptr_t sector, const OpLimits& limits) noexcept {
    Io::write(kCmd5554, kDataClearStatus);
    Io::write(kCmd5554, kDataUnlock1);
    Io::write(kCmdAAA8, kDataUnlock2);
    Io::write(kCmd5554, kDataErase);
    Io::write(kCmd5554, kDataUnlock1);
    Io::write(kCmdAAA8, kDataUnlock2);
    Io::write(sector, kDataEraseSector);
    OpResult r;
    r.fsr = Io::read(kFsr);
    if ((r.fsr & kFsrSqer) != 0U || (r.fsr & kFsrErase) == 0U) {
      r.sequence_refused = true;
      abort();
      return r;
    }
    r = wait(limits);
    if (!r.timed_out) Io::write(kCmd5554, kDataClearStatus);
    return r;
  }

  /// `words`: the page as 64 little-endian words (in RAM).
  static OpResult write_page(std::uintptr_t page, const std::uint32_t* words, const OpLimits& limits) noexcept {
    Io::write(kCmd5554, kDataClearStatus);
    Io::write(kCmd5554, kDataEnterPageMode);
    OpResult r;
    r.fsr = Io::read(kFsr);
    if ((r.fsr & kFsrSqer) != 0U || (r.fsr & kFsrPfpage) == 0U) {
      r.sequence_refused = true;
      abort();
      return r;
    }
    for (std::size_t i = 0; i < kPageWords; i += 2U) {
      Io::write(kLoadLow, words[i]);
      Io::write(kLoadHigh, words[i + 1U]);
    }
    Io::write(kCmd5554, kDataUnlock1);
    Io::write(kCmdAAA8, kDataUnlock2);
    Io::write(kCmd5554, kDataWritePage);
    Io::write(page, kDataUnlock1);
    r.fsr = Io::read(kFsr);
    if ((r.fsr & kFsrSqer) != 0U || (r.fsr & kFsrProg) == 0U) {
      r.sequence_refused = true;
      abort();
      return r;
    }
    r = wait(limits);
    if (!r.timed_out) Io::write(kCmd5554, kDataClearStatus);
    return r;
  }
};

/// The instantiations the driver calls (in RAM on the board).
OpResult ram_erase_sector(std::uintptr_t sector, const OpLimits& limits) noexcept;
OpResult ram_write_page(std::uintptr_t page, const std::uint32_t* words, const OpLimits& limits) noexcept;

}  // namespace radavoid::hal::xmc4700::flash
