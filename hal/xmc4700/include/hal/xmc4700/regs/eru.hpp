#pragma once
/// @file
/// XMC4700 ERU1: event request unit 1 (input selection, event and output trigger control).
/// Written from the XMC4700 reference manual's register descriptions and the
/// public SVD (XMC4700.svd); only what the drivers use, names as in the manual.

#include <cstdint>

namespace radavoid::hal::xmc4700::reg::eru1 {

inline constexpr std::uintptr_t kEru1 = 0x40044000U;
inline constexpr std::uintptr_t kEru1Exisel = kEru1 + 0x00U;
inline constexpr std::uintptr_t kEru1Exicon2 = kEru1 + 0x18U;
inline constexpr std::uintptr_t kEru1Exocon2 = kEru1 + 0x28U;

}  // namespace radavoid::hal::xmc4700::reg::eru1
