#pragma once
/// @file
/// The ARMv7-M system registers the firmware touches (ARMv7-M Architecture
/// Reference Manual, "System address map"): SysTick, NVIC, the system
/// control block (SCB, with the FPU's CPACR), CoreDebug's DEMCR and the DWT
/// cycle counter. Architectural: the same on every Cortex-M4 (the XMC4700
/// and QEMU's mps2-an386), so every driver, start-up file and tool uses
/// this one header instead of its own copy of the addresses.

#include <cstdint>

namespace radavoid::hal::cortex_m {

// --- SysTick --------------------------------------------------------------------
inline constexpr std::uintptr_t kSystCsr = 0xE000E010U;  ///< control and status
inline constexpr std::uintptr_t kSystRvr = 0xE000E014U;  ///< reload value (24 bits)
inline constexpr std::uintptr_t kSystCvr = 0xE000E018U;  ///< current value (any write clears it)
inline constexpr std::uint32_t kSystCsrEnable = 1U << 0U;
inline constexpr std::uint32_t kSystCsrTickint = 1U << 1U;
inline constexpr std::uint32_t kSystCsrClksourceCpu = 1U << 2U;
inline constexpr std::uint32_t kSystReloadMax = 0x00FFFFFFU;

// --- NVIC -------------------------------------------------------------------------
inline constexpr std::uintptr_t kNvicIser0 = 0xE000E100U;  ///< set-enable, one bit per interrupt
inline constexpr std::uintptr_t kNvicIcer0 = 0xE000E180U;  ///< clear-enable
inline constexpr std::uintptr_t kNvicIpr0 = 0xE000E400U;   ///< priority, one byte per interrupt
/// The ISER / ICER word holding interrupt `irq`'s bit, and the bit.
[[nodiscard]] constexpr std::uintptr_t nvic_iser(unsigned irq) noexcept {
  return kNvicIser0 + (irq / 32U) * 4U;
}
[[nodiscard]] constexpr std::uintptr_t nvic_icer(unsigned irq) noexcept {
  return kNvicIcer0 + (irq / 32U) * 4U;
}
[[nodiscard]] constexpr std::uint32_t nvic_bit(unsigned irq) noexcept {
  return 1U << (irq % 32U);
}
/// The IPR word holding interrupt `irq`'s priority byte (at bit (irq % 4) * 8).
[[nodiscard]] constexpr std::uintptr_t nvic_ipr(unsigned irq) noexcept {
  return kNvicIpr0 + (irq / 4U) * 4U;
}

// --- System control block ------------------------------------------------------------
inline constexpr std::uintptr_t kScbVtor = 0xE000ED08U;   ///< vector table offset
inline constexpr std::uintptr_t kScbCcr = 0xE000ED14U;    ///< configuration and control
inline constexpr std::uintptr_t kScbShcsr = 0xE000ED24U;  ///< system handler control and state
inline constexpr std::uintptr_t kScbCfsr = 0xE000ED28U;   ///< configurable fault status
inline constexpr std::uintptr_t kScbHfsr = 0xE000ED2CU;   ///< hard fault status
inline constexpr std::uintptr_t kScbMmfar = 0xE000ED34U;  ///< memory-management fault address
inline constexpr std::uintptr_t kScbBfar = 0xE000ED38U;   ///< bus fault address
inline constexpr std::uintptr_t kScbCpacr = 0xE000ED88U;  ///< coprocessor access (the FPU: CP10, CP11)
inline constexpr std::uint32_t kCcrDiv0Trap = 1U << 4U;
/// MEMFAULTENA | BUSFAULTENA | USGFAULTENA.
inline constexpr std::uint32_t kShcsrMemBusUsageEnable = (1U << 16U) | (1U << 17U) | (1U << 18U);
inline constexpr std::uint32_t kCpacrCp10Cp11Full = 0xFU << 20U;

// --- CoreDebug and DWT ------------------------------------------------------------------
inline constexpr std::uintptr_t kDemcr = 0xE000EDFCU;  ///< debug exception and monitor control
inline constexpr std::uint32_t kDemcrTrcena = 1U << 24U;
inline constexpr std::uintptr_t kDwtCtrl = 0xE0001000U;
inline constexpr std::uint32_t kDwtCtrlCyccntena = 1U << 0U;
inline constexpr std::uintptr_t kDwtCyccnt = 0xE0001004U;  ///< cycle counter

static_assert(nvic_iser(107) == 0xE000E10CU && nvic_icer(107) == 0xE000E18CU && nvic_bit(107) == 1U << 11U);
static_assert(nvic_ipr(105) == 0xE000E468U);

}  // namespace radavoid::hal::cortex_m
