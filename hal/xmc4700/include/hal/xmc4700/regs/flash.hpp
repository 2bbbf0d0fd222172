#pragma once
/// @file
/// XMC4700 flash module: the wait-state configuration (the erase/program sequences and their
/// registers are in flash_sequences.hpp, which runs from RAM).
/// Written from the XMC4700 reference manual's register descriptions and the
/// public SVD (XMC4700.svd); only what the drivers use, names as in the manual.

#include <cstdint>

namespace radavoid::hal::xmc4700::reg {

// --- Flash ---------------------------------------------------------------------
inline constexpr std::uintptr_t kFlash0Fcon = 0x58002014U;  ///< WSPFLASH 3:0 = cycles per access
inline constexpr std::uint32_t kFconWspflashMask = 0xFU;

static_assert(kFlash0Fcon == 0x58002014U);

}  // namespace radavoid::hal::xmc4700::reg
