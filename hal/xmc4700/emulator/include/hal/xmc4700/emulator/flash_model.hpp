#pragma once
/// @file
/// The XMC4700 emulator's PFLASH: the command interpreter (unlock cycles,
/// page buffer, erase and program with their busy time, protection and
/// errors) for sectors 14 and 15, the configuration store's, and the DWT
/// cycle counter the sequences time out on. attach() installs it as the
/// emulated register file's read and write hooks.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "hal/xmc4700/config_flash.hpp"
#include "hal/xmc4700/emulator/register_file.hpp"
#include "hal/xmc4700/flash_sequences.hpp"

namespace radavoid::hal::xmc4700::emulator {

namespace f = xmc4700::flash;

/// The PFLASH command interpreter, as far as the driver uses it.
struct FlashModel {
  static constexpr std::uintptr_t kS14 = Xmc4700ConfigFlash::kBank0Address;
  static constexpr std::uintptr_t kS15 = Xmc4700ConfigFlash::kBank1Address;
  static constexpr std::size_t kWords = Xmc4700ConfigFlash::kBankBytes / 4U;

  std::vector<std::uint32_t> sector[2] = {std::vector<std::uint32_t>(kWords, 0xFFFFFFFFU),
                                          std::vector<std::uint32_t>(kWords, 0xFFFFFFFFU)};
  std::uint32_t fsr = 0;
  int busy_polls_per_op = 5;  ///< FSR reads that still show PBUSY
  bool never_finish = false;
  bool protect = false;           ///< both sectors write-protected: PROER instead of ERASE/PROG
  std::uint32_t error_after = 0;  ///< FSR bits set when an operation ends (PFOPER, VER, ...)
  std::uint32_t cycles = 0;       ///< DWT CYCCNT: +1000 per read
  int busy_left = 0;
  int wdt_services = 0;
  int commands_while_busy = 0;
  // Command interpreter state.
  int step = 0;  ///< unlock cycles seen: 0 none, 1 AA, 2 AA 55, 3 write armed, 4..6 erase
  bool page_mode = false;
  std::vector<std::uint32_t> buffer;
  bool low_pending = false;
  std::uintptr_t pending_target = 0;
  enum class Op { kNone, kErase, kProgram } op = Op::kNone;

  static bool in_sector(std::uintptr_t a, int& s, std::size_t& word) {
    if (a >= kS14 && a < kS14 + Xmc4700ConfigFlash::kBankBytes) {
      s = 0;
      word = (a - kS14) / 4U;
      return true;
    }
    if (a >= kS15 && a < kS15 + Xmc4700ConfigFlash::kBankBytes) {
      s = 1;
      word = (a - kS15) / 4U;
      return true;
    }
    return false;
  }
  void sequence_error() {
    fsr |= f::kFsrSqer;
    step = 0;
  }
  void start(Op o, std::uintptr_t target) {
    op = o;
    pending_target = target;
    busy_left = busy_polls_per_op;
    fsr |= f::kFsrPbusy | (o == Op::kErase ? f::kFsrErase : f::kFsrProg);
  }
  void complete() {
    fsr &= ~f::kFsrPbusy;
    int s = 0;
    std::size_t w = 0;
    (void)in_sector(pending_target, s, w);
    if (op == Op::kErase) {
      std::fill(sector[s].begin(), sector[s].end(), 0U);
    } else {
      for (std::size_t i = 0; i < buffer.size(); ++i) sector[s][w + i] |= buffer[i];  // programming sets bits
      page_mode = false;
      fsr &= ~f::kFsrPfpage;
    }
    fsr |= error_after;
    op = Op::kNone;
  }
  bool write(std::uintptr_t a, std::uint32_t v) {
    if (a == f::kWdtSrv) {
      if (v == f::kWdtMagic) ++wdt_services;
      return true;
    }
    const bool command_area = (a >= f::kUncachedBase && a < f::kUncachedBase + 0x10000U);
    int s = 0;
    std::size_t w = 0;
    const bool target = in_sector(a, s, w);
    if (!command_area && !target) return false;
    if ((fsr & f::kFsrPbusy) != 0U) {
      ++commands_while_busy;
      return true;
    }
    if (a == f::kCmd5554 && v == f::kDataClearStatus && step == 0) {
      fsr &= ~(f::kFsrProg | f::kFsrErase | f::kFsrPfoper | f::kFsrSqer | f::kFsrProer | f::kFsrVer);
      return true;
    }
    if (a == f::kCmd5554 && v == f::kDataResetToRead && step == 0) {
      page_mode = false;
      fsr &= ~f::kFsrPfpage;
      return true;
    }
    if (a == f::kCmd5554 && v == f::kDataEnterPageMode && step == 0) {
      page_mode = true;
      buffer.clear();
      fsr |= f::kFsrPfpage;
      return true;
    }
    if ((a == f::kLoadLow || a == f::kLoadHigh) && step == 0) {
      const bool low = a == f::kLoadLow;
      if (!page_mode || low == low_pending || buffer.size() >= f::kPageWords) {
        sequence_error();
        return true;
      }
      buffer.push_back(v);
      low_pending = low;
      return true;
    }
    // Unlock cycles and the final command word.
    if (a == f::kCmd5554 && v == f::kDataUnlock1 && (step == 0 || step == 3)) {
      step = step == 0 ? 1 : 4;
      return true;
    }
    if (a == f::kCmdAAA8 && v == f::kDataUnlock2 && (step == 1 || step == 4)) {
      step = step == 1 ? 2 : 5;
      return true;
    }
    if (a == f::kCmd5554 && step == 2 && v == f::kDataWritePage) {
      step = 6;  // page address <- 0xAA next
      return true;
    }
    if (a == f::kCmd5554 && step == 2 && v == f::kDataErase) {
      step = 3;
      return true;
    }
    if (target && step == 6 && v == f::kDataUnlock1) {
      step = 0;
      if (!page_mode || buffer.size() != f::kPageWords || (a % f::kPageBytes) != 0U) {
        sequence_error();
      } else if (protect) {
        fsr |= f::kFsrProer;
      } else {
        start(Op::kProgram, a);
      }
      return true;
    }
    if (target && step == 5 && v == f::kDataEraseSector) {
      step = 0;
      if (a != kS14 && a != kS15) {
        sequence_error();
      } else if (protect) {
        fsr |= f::kFsrProer;
      } else {
        start(Op::kErase, a);
      }
      return true;
    }
    sequence_error();
    return true;
  }
  std::optional<std::uint32_t> read(std::uintptr_t a) {
    if (a == f::kFsr) {
      const std::uint32_t v = fsr;
      if ((fsr & f::kFsrPbusy) != 0U && !never_finish && --busy_left < 0) complete();
      return v;
    }
    if (a == f::kDwtCyccnt) return cycles += 1000U;
    int s = 0;
    std::size_t w = 0;
    if (in_sector(a, s, w)) return sector[s][w];
    return std::nullopt;
  }
  void attach() {
    auto& rf = RegisterFile::get();
    rf.write_hook = [this](std::uintptr_t a, std::uint32_t v) { return write(a, v); };
    rf.read_hook = [this](std::uintptr_t a) { return read(a); };
  }
};

}  // namespace radavoid::hal::xmc4700::emulator
