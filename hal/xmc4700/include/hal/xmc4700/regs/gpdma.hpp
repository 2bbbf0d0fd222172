#pragma once
/// @file
/// XMC4700 DLR (DMA line router) and GPDMA0 (channel registers and the common ones).
/// Written from the XMC4700 reference manual's register descriptions and the
/// public SVD (XMC4700.svd); only what the drivers use, names as in the manual.

#include <array>
#include <cstdint>

namespace radavoid::hal::xmc4700::reg::gpdma {

inline constexpr std::uintptr_t kDlr = 0x50004900U;
inline constexpr std::uintptr_t kDlrOvrstat = kDlr + 0x00U;
inline constexpr std::uintptr_t kDlrOvrclr = kDlr + 0x04U;
inline constexpr std::uintptr_t kDlrSrsel0 = kDlr + 0x08U;
inline constexpr std::uintptr_t kDlrLnen = kDlr + 0x10U;
/// DMA line and DLR request select of each group's SR0 (xmc4_dma_map.h, XMC47).
struct LineRoute {
  std::uint8_t line;
  std::uint8_t select;
};
inline constexpr std::array<LineRoute, 4> kGroupSr0Route{{{4U, 1U}, {1U, 3U}, {5U, 4U}, {6U, 13U}}};
inline constexpr std::uint32_t kLineMask = (1U << 4U) | (1U << 1U) | (1U << 5U) | (1U << 6U);

inline constexpr std::uintptr_t kDma = 0x50014000U;
[[nodiscard]] constexpr std::uintptr_t dma_channel(unsigned c) noexcept {
  return kDma + 0x58U * c;
}
inline constexpr std::uintptr_t kSar = 0x00U;
inline constexpr std::uintptr_t kDar = 0x08U;
inline constexpr std::uintptr_t kLlp = 0x10U;
inline constexpr std::uintptr_t kCtll = 0x18U;
inline constexpr std::uintptr_t kCtlh = 0x1CU;
inline constexpr std::uintptr_t kCfgl = 0x40U;
inline constexpr std::uintptr_t kCfgh = 0x44U;
inline constexpr std::uintptr_t kDmaStatusTfr = kDma + 0x2E8U;
inline constexpr std::uintptr_t kDmaStatusErr = kDma + 0x308U;
inline constexpr std::uintptr_t kDmaMaskTfr = kDma + 0x310U;
inline constexpr std::uintptr_t kDmaMaskErr = kDma + 0x330U;
inline constexpr std::uintptr_t kDmaClearTfr = kDma + 0x338U;
inline constexpr std::uintptr_t kDmaClearErr = kDma + 0x358U;
inline constexpr std::uintptr_t kDmaCfg = kDma + 0x398U;
inline constexpr std::uintptr_t kDmaChEn = kDma + 0x3A0U;
inline constexpr std::uint32_t kCtlhBlockTsMask = 0xFFFU;
inline constexpr std::uint32_t kCfglSoftwareDestinationHandshake = 1U << 10U;
inline constexpr std::uint32_t kCfghProtctl = 1U << 2U;

static_assert(dma_channel(3) == 0x50014108U && kDmaChEn == 0x500143A0U, "GPDMA0 channel stride 0x58, CHENREG");
static_assert(kDlrSrsel0 == 0x50004908U && kDlrLnen == 0x50004910U);

}  // namespace radavoid::hal::xmc4700::reg::gpdma
