// Fault handlers of the Cortex-M4 core, the RADAVOID_ASSERT handler, and the
// traps for runtime functions the firmware must never reach (heap, throw,
// pure virtual). All of them record what happened and stop every output.
#include <cstdint>

#include "common/assert.hpp"
#include "hal/cortex_m/system_registers.hpp"
#include "hal/volatile_reg.hpp"
#include "startup.hpp"

namespace radavoid::board {
namespace {

using hal::reg;
using hal::cortex_m::kScbBfar;
using hal::cortex_m::kScbCfsr;
using hal::cortex_m::kScbHfsr;
using hal::cortex_m::kScbMmfar;

// In .noinit: not zeroed at start-up, so a record survives a reset.
[[gnu::section(".noinit")]] FaultRecord g_fault_record;

}  // namespace

const FaultRecord& last_fault() noexcept {
  return g_fault_record;
}

void fault(FaultKind kind, std::uint32_t pc, std::uint32_t lr, std::uint32_t line) noexcept {
  asm volatile("cpsid i" ::: "memory");
  std::uint32_t ipsr = 0;
  asm volatile("mrs %0, ipsr" : "=r"(ipsr));
  const std::uint32_t count = g_fault_record.magic == kFaultMagic ? g_fault_record.count + 1U : 1U;
  g_fault_record = FaultRecord{kFaultMagic,
                               static_cast<std::uint32_t>(kind),
                               reg(kScbCfsr),
                               reg(kScbHfsr),
                               reg(kScbMmfar),
                               reg(kScbBfar),
                               pc,
                               lr,
                               ipsr,
                               line,
                               count};
  board_fault_stop(g_fault_record);
}

}  // namespace radavoid::board

namespace {
using radavoid::board::FaultKind;

// Exception entry with the stacked frame: r0..r3, r12, lr, pc, xpsr.
extern "C" [[noreturn, gnu::used]] void fault_with_frame(const std::uint32_t* frame, std::uint32_t kind) noexcept {
  radavoid::board::fault(static_cast<FaultKind>(kind), frame[6], frame[5], 0U);
}
}  // namespace

// Each core fault handler finds the stack the exception frame was pushed on
// (MSP or PSP, bit 2 of EXC_RETURN) and passes it on with its kind.
#define RADAVOID_FAULT_HANDLER(name, kind)         \
  extern "C" [[gnu::naked]] void name() noexcept { \
    asm volatile(                                  \
        "tst lr, #4\n"                             \
        "ite eq\n"                                 \
        "mrseq r0, msp\n"                          \
        "mrsne r0, psp\n"                          \
        "mov r1, %0\n"                             \
        "b fault_with_frame\n" ::"i"(kind));       \
  }

RADAVOID_FAULT_HANDLER(HardFault_Handler, 1)
RADAVOID_FAULT_HANDLER(MemManage_Handler, 2)
RADAVOID_FAULT_HANDLER(BusFault_Handler, 3)
RADAVOID_FAULT_HANDLER(UsageFault_Handler, 4)
RADAVOID_FAULT_HANDLER(Unexpected_IRQHandler, 5)
static_assert(static_cast<int>(FaultKind::kHardFault) == 1 && static_cast<int>(FaultKind::kUnexpectedInterrupt) == 5);

namespace radavoid {
void assert_failed(const char* file, int line, const char* expression) noexcept {
  board::board_report_assert(file, line, expression);
  std::uint32_t lr = 0;
  asm volatile("mov %0, lr" : "=r"(lr));
  board::fault(board::FaultKind::kAssert, 0U, lr, static_cast<std::uint32_t>(line));
}
}  // namespace radavoid

// A pure virtual call is a bug: record it like any other fault.
extern "C" void __cxa_pure_virtual() {
  radavoid::board::fault(FaultKind::kHeapOrThrow, 0U, 0U, 0U);
}

// Core exceptions the firmware does not use: reaching one is a fault.
// SysTick is weak too, so a board or image can take it.
extern "C" {
[[gnu::weak, gnu::alias("Unexpected_IRQHandler")]] void NMI_Handler() noexcept;
[[gnu::weak, gnu::alias("Unexpected_IRQHandler")]] void SVC_Handler() noexcept;
[[gnu::weak, gnu::alias("Unexpected_IRQHandler")]] void DebugMon_Handler() noexcept;
[[gnu::weak, gnu::alias("Unexpected_IRQHandler")]] void PendSV_Handler() noexcept;
[[gnu::weak, gnu::alias("Unexpected_IRQHandler")]] void SysTick_Handler() noexcept;
}

// The C++ library reports misuse (string_view::substr past the end, a bad
// optional access, ...) through these functions; the toolchain's versions
// throw, which would link the exception runtime and the heap. Here they are a
// recorded fault, like any other broken invariant, and abort() too.
#include <bits/functexcept.h>

namespace {
[[noreturn]] void library_fault() noexcept {
  radavoid::board::fault(FaultKind::kHeapOrThrow, 0U, 0U, 0U);
}
}  // namespace

extern "C" void abort() {
  library_fault();
}

namespace std {
void __throw_bad_exception() {
  library_fault();
}
void __throw_bad_alloc() {
  library_fault();
}
void __throw_bad_array_new_length() {
  library_fault();
}
void __throw_bad_cast() {
  library_fault();
}
void __throw_bad_typeid() {
  library_fault();
}
void __throw_logic_error(const char*) {
  library_fault();
}
void __throw_domain_error(const char*) {
  library_fault();
}
void __throw_invalid_argument(const char*) {
  library_fault();
}
void __throw_length_error(const char*) {
  library_fault();
}
void __throw_out_of_range(const char*) {
  library_fault();
}
void __throw_out_of_range_fmt(const char*, ...) {
  library_fault();
}
void __throw_runtime_error(const char*) {
  library_fault();
}
void __throw_range_error(const char*) {
  library_fault();
}
void __throw_overflow_error(const char*) {
  library_fault();
}
void __throw_underflow_error(const char*) {
  library_fault();
}
void __throw_bad_function_call() {
  library_fault();
}
}  // namespace std
