#pragma once
/// @file
/// Building blocks of a Cortex-M4 vector table (ARMv7-M: 16 core entries,
/// then the device's interrupt nodes).

#include <cstddef>
#include <cstdint>

extern "C" {
extern std::uint32_t __stack_top[];
void Reset_Handler() noexcept;
void NMI_Handler() noexcept;
void HardFault_Handler() noexcept;
void MemManage_Handler() noexcept;
void BusFault_Handler() noexcept;
void UsageFault_Handler() noexcept;
void SVC_Handler() noexcept;
void DebugMon_Handler() noexcept;
void PendSV_Handler() noexcept;
void SysTick_Handler() noexcept;
/// Taken by every interrupt that has no handler of its own: records a fault.
void Unexpected_IRQHandler() noexcept;
/// The image's entry point after the C environment is set up.
int app_main();
}

namespace radavoid::board {

using VectorEntry = void (*)() noexcept;
inline constexpr std::size_t kCoreVectors = 16;

}  // namespace radavoid::board

namespace radavoid::board {

/// The table as the core reads it: initial stack pointer, 15 core handlers,
/// then `Device` device handlers. Constant-initialised, so it is in flash.
template <std::size_t Device>
struct VectorTable {
  const void* initial_stack_pointer;
  VectorEntry core[kCoreVectors - 1];
  VectorEntry device[Device];
};

/// The 15 core entries after the stack pointer, ARMv7-M order.
#define RADAVOID_CORE_VECTORS                                                                                        \
  {                                                                                                                  \
    Reset_Handler, NMI_Handler, HardFault_Handler, MemManage_Handler, BusFault_Handler, UsageFault_Handler, nullptr, \
        nullptr, nullptr, nullptr, SVC_Handler, DebugMon_Handler, nullptr, PendSV_Handler, SysTick_Handler           \
  }

}  // namespace radavoid::board
