#pragma once
/// @file
/// Start-up and fault handling shared by the Cortex-M4F boards (Position2Go
/// and QEMU mps2-an386). Each board provides its vector table and calls
/// `cortex_m4_reset(main)` from its reset handler.

#include <cstdint>

namespace radavoid::board {

/// FPU on (CP10/CP11 full access), VTOR to `vector_table`, .data copied from
/// flash, .bss zeroed, static constructors run, then `app_main()`. Never
/// returns: if app_main returns, the board's fault path is taken.
[[noreturn]] void cortex_m4_reset(const void* vector_table, int (*app_main)()) noexcept;

/// Deepest use of the main stack since reset, in bytes (the stack is painted
/// at reset; the first overwritten word marks the high-water line).
[[nodiscard]] std::uint32_t stack_high_water_bytes() noexcept;
/// Size of the main stack reserved by the linker script, in bytes.
[[nodiscard]] std::uint32_t stack_size_bytes() noexcept;

/// What the core fault registers said, saved by the fault handler.
struct FaultRecord {
  std::uint32_t magic;  ///< kFaultMagic when the record is valid
  std::uint32_t kind;   ///< FaultKind
  std::uint32_t cfsr;   ///< SCB->CFSR (configurable fault status)
  std::uint32_t hfsr;   ///< SCB->HFSR
  std::uint32_t mmfar;  ///< SCB->MMFAR
  std::uint32_t bfar;   ///< SCB->BFAR
  std::uint32_t pc;     ///< stacked PC of the faulting code (0 if none)
  std::uint32_t lr;     ///< stacked LR
  std::uint32_t ipsr;   ///< exception number that led here
  std::uint32_t line;   ///< assert line, 0 otherwise
  std::uint32_t count;  ///< faults since power-on (survives resets)
};
inline constexpr std::uint32_t kFaultMagic = 0xFA017EC0U;

enum class FaultKind : std::uint32_t {
  kNone = 0,
  kHardFault = 1,
  kMemManage = 2,
  kBusFault = 3,
  kUsageFault = 4,
  kUnexpectedInterrupt = 5,  ///< an interrupt without a handler
  kAssert = 6,               ///< RADAVOID_ASSERT failed
  kMainReturned = 7,
  kHeapOrThrow = 8,  ///< a forbidden runtime function was reached
};

/// The record in no-init RAM (kept across a watchdog or software reset).
[[nodiscard]] const FaultRecord& last_fault() noexcept;

/// Records a fault and takes the board's stop path. Never returns.
[[noreturn]] void fault(FaultKind kind, std::uint32_t pc, std::uint32_t lr, std::uint32_t line) noexcept;

/// Provided by each board: report a failed RADAVOID_ASSERT where the board has
/// a console (QEMU); the Position2Go has none and records only the line.
void board_report_assert(const char* file, int line, const char* expression) noexcept;

/// Provided by each board: silence every output (UART transmitters, radar
/// TX), show the fault, and stay there (a watchdog reset restarts cleanly).
[[noreturn]] void board_fault_stop(const FaultRecord& record) noexcept;

}  // namespace radavoid::board
