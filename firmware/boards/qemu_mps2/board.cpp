// QEMU's answers to the board hooks: faults and asserts are printed and end
// the emulation with a failing exit status, so ctest sees them.
#include "../cortex_m4/startup.hpp"
#include "hal/qemu_mps2/console.hpp"
#include "hal/qemu_mps2/semihosting.hpp"

namespace radavoid::board {

using hal::qemu_mps2::console;

void board_report_assert(const char* file, int line, const char* expression) noexcept {
  console() << "ASSERT FAILED " << file << ":" << static_cast<std::int32_t>(line) << ": " << expression << "\n";
}

void board_fault_stop(const FaultRecord& record) noexcept {
  console() << "FAULT kind=" << record.kind << " pc=" << record.pc << " lr=" << record.lr << " cfsr=" << record.cfsr
            << " hfsr=" << record.hfsr << " line=" << record.line << "\n";
  // 100 + kind: distinct from a test's own failure status (1).
  hal::qemu_mps2::semihost_exit(100 + static_cast<int>(record.kind));
}

}  // namespace radavoid::board
