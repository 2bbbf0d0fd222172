#pragma once
/// @file
/// XMC4700 CCU43: the capture/compare unit 4 module 3, global registers and slices (base + offset).
/// Written from the XMC4700 reference manual's register descriptions and the
/// public SVD (XMC4700.svd); only what the drivers use, names as in the manual.

#include <cstdint>

namespace radavoid::hal::xmc4700::reg::ccu43 {

inline constexpr std::uintptr_t kCcu43 = 0x48004000U;
inline constexpr std::uintptr_t kCcu43Gidlc = kCcu43 + 0x0CU;
inline constexpr std::uintptr_t kCcu43Gcss = kCcu43 + 0x10U;
inline constexpr std::uintptr_t kCcu43Gcsc = kCcu43 + 0x14U;
[[nodiscard]] constexpr std::uintptr_t slice(unsigned y) noexcept {
  return kCcu43 + 0x100U * (y + 1U);
}
inline constexpr std::uintptr_t kIns = 0x00U;
inline constexpr std::uintptr_t kCmc = 0x04U;
inline constexpr std::uintptr_t kTcset = 0x0CU;
inline constexpr std::uintptr_t kTcclr = 0x10U;
inline constexpr std::uintptr_t kTc = 0x14U;
inline constexpr std::uintptr_t kPsc = 0x24U;
inline constexpr std::uintptr_t kPrs = 0x34U;
inline constexpr std::uintptr_t kCrs = 0x3CU;
inline constexpr std::uintptr_t kTimer = 0x70U;
inline constexpr std::uintptr_t kInte = 0xA4U;
inline constexpr std::uintptr_t kSrs = 0xA8U;
inline constexpr std::uint32_t kTcclrStopAndClear = 0x3U;  // TRBC | TCC
inline constexpr std::uint32_t kTcSingleShot = 1U << 1U;
/// Slice 0, event 1: input N = CCU43.ST1 (xmc4_ccu4_map.h), rising edge; ENDS = event 1.
inline constexpr std::uint32_t kInsEv1St1Rising = (13U << 4U) | (1U << 18U);
inline constexpr std::uint32_t kCmcEndsEvent1 = 2U << 2U;
inline constexpr std::uint32_t kSrsPeriodToSr3 = 3U;
inline constexpr std::uint32_t kGcssS0S1Shadow = (1U << 0U) | (1U << 4U);
inline constexpr std::uint32_t kGcscS1StatusClear = 1U << 17U;

static_assert(slice(0) == 0x48004100U && slice(1) == 0x48004200U, "CCU43 slices at +0x100 (docs/position2go.md)");

}  // namespace radavoid::hal::xmc4700::reg::ccu43
