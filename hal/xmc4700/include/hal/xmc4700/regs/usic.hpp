#pragma once
/// @file
/// XMC4700 USIC: the channel bases and the registers of a channel (offsets).
/// Written from the XMC4700 reference manual's register descriptions and the
/// public SVD (XMC4700.svd); only what the drivers use, names as in the manual.

#include <cstdint>

namespace radavoid::hal::xmc4700::reg {

// --- USIC channels (docs/position2go.md) ------------------------------------------------
inline constexpr std::uintptr_t kUsic0Ch0 = 0x40030000U;
inline constexpr std::uintptr_t kUsic0Ch1 = 0x40030200U;
inline constexpr std::uintptr_t kUsic1Ch0 = 0x48020000U;
inline constexpr std::uintptr_t kUsic1Ch1 = 0x48020200U;
inline constexpr std::uintptr_t kUsic2Ch0 = 0x48024000U;
inline constexpr std::uintptr_t kUsic2Ch1 = 0x48024200U;

// --- Channel registers (offsets from a channel base) ---------------------------------
namespace usic {
inline constexpr std::uintptr_t kKscfg = 0x0CU;
inline constexpr std::uintptr_t kFdr = 0x10U;
inline constexpr std::uintptr_t kBrg = 0x14U;
inline constexpr std::uintptr_t kDx0cr = 0x1CU;
inline constexpr std::uintptr_t kSctr = 0x34U;
inline constexpr std::uintptr_t kTcsr = 0x38U;
inline constexpr std::uintptr_t kPcr = 0x3CU;
inline constexpr std::uintptr_t kCcr = 0x40U;
inline constexpr std::uintptr_t kPsr = 0x48U;
inline constexpr std::uintptr_t kPscr = 0x4CU;
inline constexpr std::uintptr_t kTbctr = 0x108U;
inline constexpr std::uintptr_t kRbctr = 0x10CU;
inline constexpr std::uintptr_t kTrbsr = 0x114U;
inline constexpr std::uintptr_t kOutr = 0x11CU;
inline constexpr std::uintptr_t kIn0 = 0x180U;

inline constexpr std::uint32_t kTrbsrRempty = 1U << 3U;
inline constexpr std::uint32_t kTrbsrTfull = 1U << 12U;
inline constexpr std::uint32_t kPsrDlif = 1U << 11U;
inline constexpr std::uint32_t kFifoSize16 = 4U;          // SIZE code: 2^4 entries
inline constexpr std::uint32_t kModuleFifoEntries = 64U;  ///< FIFO RAM entries of a USIC module
}  // namespace usic

static_assert(kUsic0Ch1 - kUsic0Ch0 == 0x200U && kUsic1Ch1 - kUsic1Ch0 == 0x200U && kUsic2Ch1 - kUsic2Ch0 == 0x200U);

}  // namespace radavoid::hal::xmc4700::reg
