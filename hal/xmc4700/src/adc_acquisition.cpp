#include "hal/xmc4700/adc_acquisition.hpp"

#include <algorithm>

#include "common/capacities.hpp"
#include "hal/xmc4700/mmio.hpp"
#include "hal/xmc4700/registers.hpp"
#include "hal/xmc4700/regs/ccu4.hpp"
#include "hal/xmc4700/regs/eru.hpp"
#include "hal/xmc4700/regs/gpdma.hpp"
#include "hal/xmc4700/regs/vadc.hpp"
#include "hal/xmc4700/scu.hpp"

namespace radavoid::hal::xmc4700 {
namespace {

// The register maps (regs/*.hpp); what follows are this driver's choices.
using namespace reg::vadc;
using namespace reg::eru1;
using namespace reg::ccu43;
using namespace reg::gpdma;

/// The logical channel every group converts in the synchronous conversion
/// (ALIAS0 maps it to the group's physical input); its result register.
constexpr unsigned kSyncChannel = 0U;
constexpr unsigned kSyncResult = 0U;
constexpr std::uint32_t kChannels = 0xFU;  // GPDMA0 channels 0..3 (group k on channel k)
constexpr std::uint32_t kWriteEnable = kChannels << 8U;
/// 16-bit peripheral-to-memory, source fixed (the result register),
/// destination incrementing, DMA flow control, interrupt enabled.
constexpr std::uint32_t kCtllResultToMemory = 1U | (1U << 1U) | (1U << 4U) | (2U << 9U) | (2U << 20U);
constexpr std::uint32_t kCalibrationPolls = 100'000U;

[[nodiscard]] std::uint32_t bus_address(const std::uint16_t* p) noexcept {
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(p));
}

}  // namespace

AcquisitionStatus AdcAcquisition::init(const AcquisitionConfig& c, std::span<std::uint16_t> landing,
                                       FrameBuffers& buffers) noexcept {
  config_ = c;
  landing_ = landing;
  buffers_ = &buffers;
  active_ = false;
  samples_ = 0;
  chirps_ = 0;
  blocks_ = 0;
  std::uint32_t groups_seen = 0;
  for (const AdcChannel& in : c.inputs) groups_seen |= 1U << (in.group & 3U);
  if (groups_seen != 0xFU) return AcquisitionStatus::kInvalidInputs;

  mmio::write(reg::kScuClkClkset, reg::kClksetCcucen);
  if (peripheral_enable(peripheral::kVadc) != ScuStatus::kOk ||
      peripheral_enable(peripheral::kEru1) != ScuStatus::kOk ||
      peripheral_enable(peripheral::kCcu43) != ScuStatus::kOk ||
      peripheral_enable(peripheral::kGpdma0) != ScuStatus::kOk) {
    return AcquisitionStatus::kPeripheralInReset;
  }

  // VADC: module clock on, analog clock divider, start-up calibration.
  mmio::write(kVadcClc, 0U);
  const std::uint32_t diva = (c.adc_divider == 0U ? 1U : c.adc_divider) - 1U;
  mmio::write(kVadcGlobcfg, kGlobcfgDivwc | (diva & 0x1FU));
  for (unsigned g = 0; g < 4U; ++g) mmio::write(group(g) + kArbcfg, 3U);  // ANONC: normal operation
  mmio::write(kVadcGlobcfg, kGlobcfgSucal | (diva & 0x1FU));
  for (unsigned g = 0; g < 4U; ++g) {
    std::uint32_t polls = 0;
    while ((mmio::read(group(g) + kArbcfg) & kArbcfgCal) != 0U) {
      if (++polls >= kCalibrationPolls) return AcquisitionStatus::kCalibrationTimeout;
    }
  }

  // Synchronous conversion: the first input's group is the master; every
  // group converts logical channel 0, aliased to its physical input, into
  // result register 0, whose result event raises the group's SR0.
  const unsigned master = c.inputs[0].group & 3U;
  for (const AdcChannel& in : c.inputs) {
    const unsigned gi = in.group & 3U;
    const std::uintptr_t g = group(gi);
    mmio::write(g + kIclass0, c.sample_time_cycles & 0x1FU);  // 12-bit conversions
    mmio::write(g + kAlias, (in.channel & 7U) | (1U << 8U));  // ALIAS0 = input, ALIAS1 = 1 (reset value)
    mmio::write(g + kChctr + 4U * kSyncChannel,
                (gi == master ? kChctrSync : 0U) | (kSyncResult << 16U) | kChctrResposRight);
    mmio::write(g + kRcr + 4U * kSyncResult, kRcrSrgen);
    mmio::write(g + kRevnp0, 0U);  // result event 0 -> the group's SR0
    mmio::write(g + kSynctr, gi == master ? kSynctrEvalAllSlaves : kSynctrStselCi1);
    mmio::write(g + kQmr0, kQmrEngtAlways | kQmrFlush);
    mmio::write(g + kArbpr, 3U | (1U << 24U));  // queue 0: priority 3, slot enabled
    const std::uintptr_t port = reg::port_base(in.pin.port);
    mmio::modify(port + 0x60U, 1U << in.pin.pin, 1U << in.pin.pin);  // PDISC: digital input off
  }
  // The master's queue 0: one refilled entry of the sync channel that waits
  // for trigger input F (CCU43.SR3, rising edge).
  const std::uintptr_t m = group(master);
  mmio::write(m + kQctrl0, kQctrlXtwc | (kXtmodeRising << 13U) | (kXtselCcu43Sr3 << 8U));
  mmio::write(m + kQmr0, kQmrEngtAlways | kQmrEntr | kQmrFlush);
  mmio::write(m + kQinr0, kSyncChannel | kQinrRefill | kQinrExternalTrigger);

  // ERU1: ETL2 on input A0 (P1.3), rising edge, trigger pulse to OGU2,
  // which raises its service request on every trigger (the chirp interrupt).
  mmio::modify(kEru1Exisel, 0x3U << 8U, 0U);
  mmio::write(kEru1Exicon2, 1U | (1U << 2U) | (2U << 4U));
  mmio::write(kEru1Exocon2, 1U << 4U);

  // CCU43: prescaler running, slices 0 and 1 out of idle and stopped.
  // Slice 0 (sample clock): edge-aligned, period match -> SR3 (VADC
  // trigger, no CPU interrupt), stopped by slice 1's ST1 rising edge.
  // Slice 1 (window): single shot, no interrupt.
  mmio::write(kCcu43Gidlc, (1U << 8U) | 0x3U);
  mmio::write(slice(0) + kTcclr, kTcclrStopAndClear);
  mmio::write(slice(1) + kTcclr, kTcclrStopAndClear);
  mmio::write(slice(0) + kTc, 0U);
  mmio::write(slice(0) + kPsc, 0U);
  mmio::write(slice(0) + kIns, kInsEv1St1Rising);
  mmio::write(slice(0) + kCmc, kCmcEndsEvent1);
  mmio::write(slice(0) + kSrs, kSrsPeriodToSr3);
  mmio::write(slice(0) + kInte, 1U);
  mmio::write(slice(1) + kTc, kTcSingleShot);
  mmio::write(slice(1) + kInte, 0U);

  // DLR: each group's SR0 on its line; GPDMA0 on, channels 0..3 disabled,
  // their transfer-complete and error interrupts unmasked.
  std::uint32_t srsel = mmio::read(kDlrSrsel0);
  for (const LineRoute& r : kGroupSr0Route) {
    srsel = (srsel & ~(0xFU << (4U * r.line))) | (static_cast<std::uint32_t>(r.select) << (4U * r.line));
  }
  mmio::write(kDlrSrsel0, srsel);
  mmio::write(kDlrOvrclr, kLineMask);
  mmio::modify(kDlrLnen, kLineMask, kLineMask);
  mmio::write(kDmaCfg, 1U);
  mmio::write(kDmaChEn, kWriteEnable);
  mmio::write(kDmaClearTfr, kChannels);
  mmio::write(kDmaClearErr, kChannels);
  mmio::write(kDmaMaskTfr, kWriteEnable | kChannels);
  mmio::write(kDmaMaskErr, kWriteEnable | kChannels);
  for (unsigned k = 0; k < 4U; ++k) {
    const std::uintptr_t ch = dma_channel(k);
    const LineRoute r = kGroupSr0Route[c.inputs[k].group & 3U];
    mmio::write(ch + kSar, static_cast<std::uint32_t>(group(c.inputs[k].group & 3U) + kRes + 4U * kSyncResult));
    mmio::write(ch + kLlp, 0U);
    mmio::write(ch + kCfgl, ((3U - k) << 5U) | kCfglSoftwareDestinationHandshake);
    mmio::write(ch + kCfgh, kCfghProtctl | (static_cast<std::uint32_t>(r.line) << 7U));
  }
  return AcquisitionStatus::kOk;
}

AcquisitionStatus AdcAcquisition::arm(std::uint16_t samples, std::uint16_t chirps, std::uint32_t ticks) noexcept {
  abort_frame();
  samples_ = 0;
  chirps_ = 0;
  blocks_ = 0;
  if (buffers_ == nullptr || samples == 0U || chirps == 0U || samples > kMaxDmaBlockTransfers ||
      ticks < min_ticks_per_sample(config_) || ticks > 0x10000U) {
    return AcquisitionStatus::kInvalidGeometry;
  }
  const std::size_t codes = static_cast<std::size_t>(samples) * chirps * kNumAdcChannels;
  if (codes > buffers_->fill_buffer().size() || codes > landing_.size()) return AcquisitionStatus::kBufferTooSmall;
  // Window of slice 1: from the start to half a period after the last
  // sample, in slice-1 clocks of the smallest prescaler that fits 16 bits.
  const std::uint64_t window = static_cast<std::uint64_t>(samples - 1U) * ticks + ticks / 2U;
  std::uint32_t psc = 0;
  constexpr std::uint32_t kMaxPrescaler = 15U;  // PSIV: fCCU / 2^15
  while (psc < kMaxPrescaler && (window >> psc) + 1U > 0xFFFFU) ++psc;
  if ((window >> psc) + 1U > 0xFFFFU || (1UL << psc) * 4U > ticks) {
    return AcquisitionStatus::kInvalidGeometry;  // no 16-bit window, or its edge too coarse
  }
  const auto window_clocks = static_cast<std::uint32_t>(window >> psc);
  mmio::write(slice(0) + kPrs, ticks - 1U);
  mmio::write(slice(1) + kPsc, psc);
  mmio::write(slice(1) + kCrs, window_clocks);
  mmio::write(slice(1) + kPrs, window_clocks + 1U);
  mmio::write(kCcu43Gcss, kGcssS0S1Shadow);
  samples_ = samples;
  chirps_ = chirps;
  chirps_per_block_ = chirps_per_block(samples);
  blocks_ = (chirps + chirps_per_block_ - 1U) / chirps_per_block_;
  ticks_ = ticks;
  return AcquisitionStatus::kOk;
}

void AdcAcquisition::stop_hardware() noexcept {
  mmio::write(slice(0) + kTcclr, kTcclrStopAndClear);
  mmio::write(slice(1) + kTcclr, kTcclrStopAndClear);
  mmio::write(kDmaChEn, kWriteEnable);  // channels 0..3 off
}

void AdcAcquisition::program_block(std::uint32_t block) noexcept {
  const std::uint32_t first = block * chirps_per_block_;
  const std::uint32_t n = std::min<std::uint32_t>(chirps_per_block_, chirps_ - first);
  const std::size_t plane = static_cast<std::size_t>(chirps_) * samples_;
  for (unsigned k = 0; k < 4U; ++k) {
    const std::uintptr_t ch = dma_channel(k);
    mmio::write(ch + kDar, bus_address(landing_.data() + k * plane + static_cast<std::size_t>(first) * samples_));
    mmio::write(ch + kCtll, kCtllResultToMemory);
    mmio::write(ch + kCtlh, n * samples_);
  }
  mmio::write(kDmaChEn, kWriteEnable | kChannels);
}

void AdcAcquisition::begin_frame() noexcept {
  if (samples_ == 0U) return;
  stop_hardware();
  mmio::write(kDmaClearTfr, kChannels);
  mmio::write(kDmaClearErr, kChannels);
  (void)line_overrun();  // counted: a result arrived between frames
  // A request still pending from between frames (a conversion after the
  // last block ended) would shift this frame by one sample: disabling and
  // enabling the lines resets it.
  mmio::modify(kDlrLnen, kLineMask, 0U);
  mmio::modify(kDlrLnen, kLineMask, kLineMask);
  chirp_ = 0;
  block_ = 0;
  done_channels_ = 0;
  program_block(0);
  active_ = true;
}

void AdcAcquisition::abort_frame() noexcept {
  active_ = false;
  stop_hardware();
}

void AdcAcquisition::drop_frame() noexcept {
  abort_frame();
  ++dropped_;
}

bool AdcAcquisition::line_overrun() noexcept {
  const std::uint32_t ov = mmio::read(kDlrOvrstat) & kLineMask;
  if (ov == 0U) return false;
  mmio::write(kDlrOvrclr, ov);
  // The pending request is reset by disabling and enabling the line.
  mmio::modify(kDlrLnen, ov, 0U);
  mmio::modify(kDlrLnen, ov, ov);
  ++health_.line_overruns;
  return true;
}

bool AdcAcquisition::read_single(std::uint8_t group_index, std::uint8_t channel, std::uint16_t& code) noexcept {
  constexpr std::uint32_t kResultPolls = 10'000U;
  if (active_ || buffers_ == nullptr) return false;
  const std::uintptr_t g = group(group_index & 3U);
  const std::uint32_t ch = channel & 7U;
  mmio::write(g + kChctr + 4U * ch, (ch << 16U) | kChctrResposRight);
  (void)mmio::read(g + kRes + 4U * ch);  // reading clears a stale valid flag
  mmio::write(g + kQinr0, ch);
  for (std::uint32_t i = 0; i < kResultPolls; ++i) {
    const std::uint32_t res = mmio::read(g + kRes + 4U * ch);
    if ((res & kResValid) != 0U) {
      code = static_cast<std::uint16_t>(res & 0xFFFU);
      return true;
    }
  }
  return false;
}

void AdcAcquisition::on_chirp_start() noexcept {
  if (!active_) return;
  if (line_overrun()) {
    drop_frame();
    return;
  }
  // Every chirp so far must have delivered exactly `samples` results to
  // every channel, and a finished block must already have been replaced.
  const std::uint32_t first = block_ * chirps_per_block_;
  const std::uint32_t expected = (static_cast<std::uint32_t>(chirp_) - first) * samples_;
  bool consistent = chirp_ >= first && chirp_ < chirps_ && chirp_ < first + chirps_per_block_ && done_channels_ == 0U;
  for (unsigned k = 0; k < 4U && consistent; ++k) {
    consistent = (mmio::read(dma_channel(k) + kCtlh) & kCtlhBlockTsMask) == expected;
  }
  if (!consistent) {
    ++health_.broken_chirps;
    drop_frame();
    return;
  }
  // Window first, then the sample clock (a fixed skew of one bus write,
  // far less than the half period the window leaves); the sample clock's
  // counter starts at its period value, so sample 0 is taken one timer
  // clock after the start.
  mmio::write(slice(0) + kTcclr, kTcclrStopAndClear);
  mmio::write(slice(1) + kTcclr, kTcclrStopAndClear);
  mmio::write(kCcu43Gcsc, kGcscS1StatusClear);
  mmio::write(slice(0) + kTimer, ticks_ - 1U);
  mmio::write(slice(1) + kTcset, 1U);
  mmio::write(slice(0) + kTcset, 1U);
  ++chirp_;
  ++health_.chirps;
}

void AdcAcquisition::copy_out() noexcept {
  const std::span<std::uint16_t> out = buffers_->fill_buffer();
  const std::size_t n = samples_;
  const std::size_t plane = static_cast<std::size_t>(chirps_) * n;
  for (std::size_t c = 0; c < chirps_; ++c) {
    for (std::size_t k = 0; k < kNumAdcChannels; ++k) {
      const std::uint16_t* src = landing_.data() + k * plane + c * n;
      std::copy(src, src + n, out.begin() + static_cast<std::ptrdiff_t>((c * kNumAdcChannels + k) * n));
    }
  }
}

bool AdcAcquisition::on_dma_interrupt() noexcept {
  const std::uint32_t err = mmio::read(kDmaStatusErr) & kChannels;
  const std::uint32_t tfr = mmio::read(kDmaStatusTfr) & kChannels;
  if (err != 0U) mmio::write(kDmaClearErr, err);
  if (tfr != 0U) mmio::write(kDmaClearTfr, tfr);
  if (!active_) return false;
  if (err != 0U) {
    ++health_.dma_errors;
    drop_frame();
    return false;
  }
  if (line_overrun()) {
    drop_frame();
    return false;
  }
  done_channels_ |= tfr;
  if (done_channels_ != kChannels) return false;
  done_channels_ = 0;
  // The block may end only after the edge of its last chirp.
  const std::uint32_t last = std::min<std::uint32_t>((block_ + 1U) * chirps_per_block_, chirps_);
  if (chirp_ != last) {
    ++health_.early_frames;
    drop_frame();
    return false;
  }
  if (block_ + 1U < blocks_) {
    ++block_;
    program_block(block_);
    return false;
  }
  abort_frame();  // timers stopped, channels off
  copy_out();
  ++health_.frames;
  return true;
}

}  // namespace radavoid::hal::xmc4700
