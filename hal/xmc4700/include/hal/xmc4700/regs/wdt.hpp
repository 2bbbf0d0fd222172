#pragma once
/// @file
/// XMC4700 WDT: the watchdog timer.
/// Written from the XMC4700 reference manual's register descriptions and the
/// public SVD (XMC4700.svd); only what the drivers use, names as in the manual.

#include <cstdint>

namespace radavoid::hal::xmc4700::reg {

// --- WDT ---------------------------------------------------------------------------
inline constexpr std::uintptr_t kWdtBase = 0x50008000U;
inline constexpr std::uintptr_t kWdtCtr = kWdtBase + 0x04U;  ///< ENB 0, PRE 1, DSP 4, SPW 15:8
inline constexpr std::uintptr_t kWdtSrv = kWdtBase + 0x08U;  ///< write kWdtServiceMagic
inline constexpr std::uintptr_t kWdtTim = kWdtBase + 0x0CU;
inline constexpr std::uintptr_t kWdtWlb = kWdtBase + 0x10U;
inline constexpr std::uintptr_t kWdtWub = kWdtBase + 0x14U;
inline constexpr std::uint32_t kWdtServiceMagic = 0xABADCAFEU;
inline constexpr std::uint32_t kWdtCtrEnb = 1U << 0U;

static_assert(kWdtSrv == 0x50008008U && kWdtWub == 0x50008014U);

}  // namespace radavoid::hal::xmc4700::reg
