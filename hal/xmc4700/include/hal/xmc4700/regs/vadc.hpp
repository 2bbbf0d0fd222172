#pragma once
/// @file
/// XMC4700 VADC: the global registers, the four groups (base + offset), their fields.
/// Written from the XMC4700 reference manual's register descriptions and the
/// public SVD (XMC4700.svd); only what the drivers use, names as in the manual.

#include <cstdint>

namespace radavoid::hal::xmc4700::reg::vadc {

inline constexpr std::uintptr_t kVadc = 0x40004000U;
inline constexpr std::uintptr_t kVadcClc = kVadc + 0x00U;
inline constexpr std::uintptr_t kVadcGlobcfg = kVadc + 0x80U;
inline constexpr std::uint32_t kGlobcfgDivwc = 1U << 15U;
inline constexpr std::uint32_t kGlobcfgSucal = 1U << 31U;
[[nodiscard]] constexpr std::uintptr_t group(unsigned g) noexcept {
  return 0x40004400U + 0x400U * g;
}
inline constexpr std::uintptr_t kArbcfg = 0x80U;
inline constexpr std::uintptr_t kArbpr = 0x84U;
inline constexpr std::uintptr_t kIclass0 = 0xA0U;
inline constexpr std::uintptr_t kAlias = 0xB0U;
inline constexpr std::uintptr_t kSynctr = 0xC0U;
inline constexpr std::uintptr_t kQctrl0 = 0x100U;
inline constexpr std::uintptr_t kQmr0 = 0x104U;
inline constexpr std::uintptr_t kQinr0 = 0x110U;
inline constexpr std::uintptr_t kRevnp0 = 0x1B0U;
inline constexpr std::uintptr_t kChctr = 0x200U;
inline constexpr std::uintptr_t kRcr = 0x280U;
inline constexpr std::uintptr_t kRes = 0x300U;
inline constexpr std::uint32_t kArbcfgCal = 1U << 28U;
inline constexpr std::uint32_t kResValid = 1U << 31U;
inline constexpr std::uint32_t kChctrSync = 1U << 10U;
inline constexpr std::uint32_t kChctrResposRight = 1U << 21U;
inline constexpr std::uint32_t kRcrSrgen = 1U << 31U;
inline constexpr std::uint32_t kQinrRefill = 1U << 5U;
inline constexpr std::uint32_t kQinrExternalTrigger = 1U << 7U;
inline constexpr std::uint32_t kQmrEngtAlways = 1U;
inline constexpr std::uint32_t kQmrEntr = 1U << 2U;
inline constexpr std::uint32_t kQmrFlush = 1U << 10U;
/// Request trigger input F: CCU43.SR3 (xmc4_vadc_map.h, XMC4 family).
inline constexpr std::uint32_t kXtselCcu43Sr3 = 5U;
inline constexpr std::uint32_t kXtmodeRising = 2U;
inline constexpr std::uint32_t kQctrlXtwc = 1U << 15U;
inline constexpr std::uint32_t kSynctrEvalAllSlaves = (1U << 4U) | (1U << 5U) | (1U << 6U);
inline constexpr std::uint32_t kSynctrStselCi1 = 1U;  // slave: master on input CI1

static_assert(group(3) == 0x40005000U, "VADC G3 (docs/position2go.md)");
static_assert(group(2) + kRes == 0x40004F00U);

}  // namespace radavoid::hal::xmc4700::reg::vadc
