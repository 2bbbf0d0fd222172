#pragma once
/// @file
/// The XMC4700 emulator's model of the acquisition path: the VADC's
/// synchronous conversion of the four groups, the DLR and GPDMA0 channels
/// 0..3, on the emulated register file (install `read` as its read hook).
/// Register addresses as the reference manual and the XMC Peripheral
/// Library's routing tables give them, written out independently of the
/// driver's regs/ headers, so a wrong address in the driver shows here.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace radavoid::hal::xmc4700::emulator {

namespace vadc_dma {
inline constexpr std::uintptr_t kDmaBase = 0x50014000U;
[[nodiscard]] constexpr std::uintptr_t dma_ch(unsigned c) {
  return kDmaBase + 0x58U * c;
}
inline constexpr std::uintptr_t kChEnReg = kDmaBase + 0x3A0U;
inline constexpr std::uintptr_t kStatusTfr = kDmaBase + 0x2E8U;
inline constexpr std::uintptr_t kStatusErr = kDmaBase + 0x308U;
inline constexpr std::uintptr_t kClearTfr = kDmaBase + 0x338U;
inline constexpr std::uintptr_t kClearErr = kDmaBase + 0x358U;
inline constexpr std::uintptr_t kDlrOvrstat = 0x50004900U;
inline constexpr std::uintptr_t kDlrOvrclr = 0x50004904U;
inline constexpr std::uintptr_t kDlrSrsel0 = 0x50004908U;
inline constexpr std::uintptr_t kDlrLnen = 0x50004910U;
inline constexpr std::uintptr_t kCcu43Slice0 = 0x48004100U;
inline constexpr std::uintptr_t kCcu43Slice1 = 0x48004200U;
/// DMA line of each group's SR0 (xmc4_dma_map.h, XMC47: G0SR0 line 4, G1SR0 line 1, G2SR0 line 5, G3SR0 line 6).
inline constexpr std::array<unsigned, 4> kLine{4, 1, 5, 6};
}  // namespace vadc_dma

/// A model of the synchronous VADC conversion, the DLR and GPDMA0 channels
/// 0..3 as the driver uses them: every convert() is one synchronous
/// conversion of the four groups; the result of group g is routed to DMA
/// channel g (whose SRC_PER the driver set to g's line), which writes it at
/// DAR + 2 x (transfers so far) while enabled and until BLOCK_TS transfers,
/// then disables itself and raises its transfer-complete status. A request
/// that finds its channel off stays pending in the DLR (one per line); a
/// second one is an overrun. Register reads of CTLH return the transfers
/// done, as the DW AHB DMA does while it is the flow controller.
class VadcDmaModel {
 public:
  explicit VadcDmaModel(std::span<std::uint16_t> landing) : landing_(landing) {}

  void sync();
  std::optional<std::uint32_t> read(std::uintptr_t a);
  /// One synchronous conversion: group g converts code(g, n), n its count.
  void convert();
  void raise_error(unsigned c) { err_ |= 1U << c; }
  [[nodiscard]] bool interrupt_pending() {
    sync();
    return tfr_ != 0U || err_ != 0U;
  }
  /// DMA writes that would have landed outside the landing buffer (dropped).
  [[nodiscard]] std::uint32_t stray_writes() const { return stray_writes_; }
  static std::uint32_t code(unsigned g, unsigned n) { return (g * 1000U + n) & 0xFFFU; }

 private:
  void transfer(unsigned c, std::uint16_t value);
  std::span<std::uint16_t> landing_;
  std::size_t seen_ = 0;
  std::array<std::uint32_t, 4> dar_{}, block_ts_{}, done_{};
  std::array<bool, 4> enabled_{};
  std::array<bool, 8> pending_{};
  std::array<std::uint16_t, 4> last_value_{};
  std::array<unsigned, 4> conversions_{};
  std::uint32_t tfr_ = 0, err_ = 0, overrun_ = 0;
  std::uint32_t stray_writes_ = 0;
};

}  // namespace radavoid::hal::xmc4700::emulator
