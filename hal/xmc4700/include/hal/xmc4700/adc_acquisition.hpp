#pragma once
/// @file
/// Chirp-synchronous IF acquisition on the XMC4700 with synchronous VADC
/// conversions and GPDMA transfers.
///
/// Signal chain (every sample in hardware, no per-sample interrupt):
///   LMX2491 FLAG0 (TRIG1, P1.3, high during the up-chirp)
///     -> ERU1 ETL2 (input A0) rising edge -> OGU2 -> ERU1.SR2 (node 7): the
///        chirp interrupt, one per chirp, which checks the transfer counts of
///        the previous chirp and starts two CCU43 slices together:
///   CCU43 slice 0: the sample clock (period = one sample). Its period match
///     raises CCU43.SR3, the VADC's request trigger input F (xmc4_vadc_map.h:
///     XMC_VADC_REQ_TR_CCU43_SR3 = F), which starts a conversion of queue 0
///     of the master group G0.
///   CCU43 slice 1: the sample window, single shot; its compare match sets
///     its status ST1, which is slice 0's input N (xmc4_ccu4_map.h:
///     CCU43_IN0_CCU43_ST1 = 13) and stops slice 0 after exactly N samples.
///   VADC G0 (master) with G1, G2, G3 as slaves (synchronous conversion:
///     G0 SYNCTR EVALR1..3, slaves STSEL = CI1 = G0): every trigger converts
///     logical channel 0 in all four groups at the same instant; ALIAS0 maps
///     logical channel 0 to the board's physical input of that group. Each
///     result lands in result register 0 of its group, whose result event
///     raises the group's service request SR0.
///   DLR (DMA line router, xmc4_dma_map.h for XMC47): G0.SR0 -> line 4
///     (select 1), G1.SR0 -> line 1 (3), G2.SR0 -> line 5 (4), G3.SR0 ->
///     line 6 (13); GPDMA0 channels 0..3 serve lines 4, 1, 5, 6 (hardware
///     handshake on the source), moving 16-bit results into a landing
///     buffer of four planes (one per group, chirp after chirp).
///   GPDMA0 transfer-complete interrupt (node 105): one per block. A block
///     is at most 4095 transfers (CTLH.BLOCK_TS is 12 bits), so a frame is
///     split into blocks of whole chirps (floor(4095 / samples) chirps
///     each; the default 16 x 64 frame is one block, 64 x 64 is two); the
///     interrupt of the last block copies the planes into the frame layout
///     of hal/radar_front_end.hpp (chirp-major, per chirp [RX1 I][RX1 Q]
///     [RX2 I][RX2 Q]) in the fill buffer of a FrameBuffers. Only GPDMA0
///     channels 0 and 1 can scatter (Zephyr's xmc4xxx DMA driver: "gather/
///     scatter only on DMA0 ch0 and ch1"), so the interleaving is done by
///     that copy (whole runs of `samples` codes) rather than by the DMA.
///
/// Checks that keep a frame honest (a frame with a wrong sample count is
/// dropped and counted, never delivered):
/// - at every chirp edge, each channel's count of transfers in the current
///   block (CTLH.BLOCK_TS read back) must be exactly the chirps sampled in
///   this block times `samples`;
/// - the last block must complete only after the last chirp's edge;
/// - DLR overruns (a service request while the previous one of the same
///   line was still pending: a result lost) and DMA bus errors.
///
/// Register facts (XMC4700 reference manual / SVD; DW AHB DMA layout for
/// GPDMA0; the routing tables from Infineon's XMC Peripheral Library maps):
/// - VADC 0x4000_4000: CLC +0, GLOBCFG +0x80 (DIVA 4:0, DIVWC 15, SUCAL 31).
///   Group x at 0x4000_4400 + 0x400 x: ARBCFG +0x80 (ANONC 1:0, CAL 28),
///   ARBPR +0x84 (PRIO0 1:0, ASEN0 24), ICLASS0 +0xA0 (STCS 4:0),
///   ALIAS +0xB0 (ALIAS0 4:0), SYNCTR +0xC0 (STSEL 1:0, EVALR1..3 4..6),
///   QCTRL0 +0x100 (XTSEL 11:8, XTMODE 14:13, XTWC 15), QMR0 +0x104 (ENGT
///   1:0, ENTR 2, FLUSH 10), QINR0 +0x110 (REQCHNR 4:0, RF 5, EXTR 7),
///   REVNP0 +0x1B0 (REV0NP 3:0), CHCTR[c] +0x200 + 4c (SYNC 10, RESREG
///   19:16, RESPOS 21), RCR[r] +0x280 + 4r (SRGEN 31), RES[r] +0x300 + 4r.
/// - ERU1 0x4004_4000: EXISEL +0 (EXS2A 9:8), EXICON2 +0x18 (PE 0, RE 2,
///   OCS 6:4), EXOCON2 +0x28 (GP 5:4).
/// - CCU43 0x4800_4000: GIDLC +0x0C (CS0I 0, CS1I 1, SPRB 8), GCSS +0x10
///   (S0SE 0, S1SE 4), GCSC +0x14 (S1STC 17); slice y at +0x100 (y + 1):
///   INS +0x00 (EV1IS 7:4, EV1EM 19:18), CMC +0x04 (ENDS 3:2), TCSET +0x0C,
///   TCCLR +0x10 (TRBC 0, TCC 1), TC +0x14 (TSSM 1), PSC +0x24, PRS +0x34,
///   CRS +0x3C, TIMER +0x70, INTE +0xA4 (PME 0), SRS +0xA8 (POSR 1:0).
/// - DLR 0x5000_4900: OVRSTAT +0, OVRCLR +4, SRSEL0 +8 (4 bits per line),
///   LNEN +0x10.
/// - GPDMA0 0x5001_4000, channel c at 0x58 c: SAR +0, DAR +8, LLP +0x10,
///   CTLL +0x18 (INT_EN 0, DST_TR_WIDTH 3:1, SRC_TR_WIDTH 6:4, DINC 8:7,
///   SINC 10:9, TT_FC 22:20), CTLH +0x1C (BLOCK_TS 11:0), CFGL +0x40
///   (CH_PRIOR 7:5, HS_SEL_DST 10, HS_SEL_SRC 11), CFGH +0x44 (PROTCTL 4:2,
///   SRC_PER 10:7); RAWTFR +0x2C0, STATUSTFR +0x2E8, STATUSERR +0x308,
///   MASKTFR +0x310, MASKERR +0x330, CLEARTFR +0x338, CLEARERR +0x358
///   (mask and enable registers take write-enable bits in 15:8),
///   DMACFGREG +0x398 (DMA_EN 0), CHENREG +0x3A0.
/// - SCU: CLKSET CCUCEN (bit 4); PR0 VADC 0, ERU1 16; PR1 CCU43 0; PR2
///   GPDMA0 4.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/frame_buffers.hpp"
#include "hal/xmc4700/gpio.hpp"

namespace radavoid::hal::xmc4700 {

struct AdcChannel {
  std::uint8_t group;    ///< VADC group 0..3
  std::uint8_t channel;  ///< channel 0..7 of that group
  Pin pin;               ///< the analog pin (its digital input is disabled)
};

struct AcquisitionConfig {
  /// RX1 I, RX1 Q, RX2 I, RX2 Q: one input in each of the four groups (the
  /// first one's group is the master of the synchronous conversion).
  std::array<AdcChannel, 4> inputs{};
  std::uint32_t timer_clock_hz = 144'000'000U;  ///< fCCU = fPERIPH (the VADC's clock too)
  std::uint32_t adc_divider = 6U;               ///< fADCI = fPERIPH / 6 = 24 MHz
  std::uint8_t sample_time_cycles = 0U;         ///< ICLASS.STCS: extra sample cycles
};

enum class [[nodiscard]] AcquisitionStatus : std::uint8_t{
    kOk = 0,
    kPeripheralInReset,   ///< VADC, ERU1, CCU43 or GPDMA0 did not leave reset
    kCalibrationTimeout,  ///< the VADC start-up calibration did not finish
    kInvalidGeometry,     ///< samples, chirps or sample period outside what the driver supports
    kBufferTooSmall,      ///< the frame does not fit the landing or the frame buffers
    kInvalidInputs,       ///< the four inputs are not in four different groups
};

/// Counters of the acquisition (never reset while running).
struct AcquisitionHealth {
  std::uint32_t chirps = 0;         ///< chirp edges that started sampling
  std::uint32_t frames = 0;         ///< frames completed and copied out
  std::uint32_t broken_chirps = 0;  ///< a chirp edge found a wrong transfer count (frame dropped)
  std::uint32_t early_frames = 0;   ///< the DMA completed before the last chirp's edge (frame dropped)
  std::uint32_t line_overruns = 0;  ///< DLR overruns: results lost (frame dropped)
  std::uint32_t dma_errors = 0;     ///< GPDMA bus errors (frame dropped)
};

/// Upper limit of the hal::RadarConfig contract; the VADC's conversion time
/// (min_ticks_per_sample) can be the tighter limit.
inline constexpr std::uint32_t kMaxSampleRate_hz = 1'500'000U;
/// GPDMA block size limit (CTLH.BLOCK_TS, 12 bits).
inline constexpr std::uint32_t kMaxDmaBlockTransfers = 4095U;
/// Interrupt nodes the board routes to the two handlers below.
inline constexpr unsigned kChirpStartIrq = 7U;  ///< ERU1.SR2
inline constexpr unsigned kDmaIrq = 105U;       ///< GPDMA0.INTERRUPT

/// Timer clocks one synchronous 12-bit conversion takes (RM: tCN = (2 +
/// STC + 12 + 2 post-calibration) x tADCI + 2 x tPERIPH, fADCI = fPERIPH /
/// divider, the timer running at fPERIPH).
[[nodiscard]] constexpr std::uint32_t conversion_ticks(std::uint32_t adc_divider, std::uint32_t stc) noexcept {
  return (2U + stc + 12U + 2U) * (adc_divider == 0U ? 1U : adc_divider) + 2U;
}
/// Shortest sample period: one conversion, never faster than kMaxSampleRate_hz.
[[nodiscard]] constexpr std::uint32_t min_ticks_per_sample(const AcquisitionConfig& c) noexcept {
  const std::uint32_t conv = conversion_ticks(c.adc_divider, c.sample_time_cycles);
  const std::uint32_t rate = (c.timer_clock_hz + kMaxSampleRate_hz - 1U) / kMaxSampleRate_hz;
  return conv > rate ? conv : rate;
}
static_assert(conversion_ticks(6U, 0U) == 98U, "16 ADC clocks of 6 timer clocks + 2: about 1.47 MS/s at 144 MHz");

/// Chirps per DMA block for `samples` per chirp (whole chirps, <= 4095 transfers).
[[nodiscard]] constexpr std::uint32_t chirps_per_block(std::uint32_t samples) noexcept {
  return samples == 0U ? 0U : kMaxDmaBlockTransfers / samples;
}
static_assert(chirps_per_block(64U) == 63U && chirps_per_block(256U) == 15U);

class AdcAcquisition {
 public:
  /// Peripherals out of reset, VADC clock and start-up calibration, the
  /// synchronous group set-up, ERU1 edge detection of the ramp flag, the
  /// CCU43 slices stopped, the DLR lines and GPDMA0 channels 0..3 set up
  /// but disabled. `landing`: the DMA's planes (at least one frame).
  AcquisitionStatus init(const AcquisitionConfig& config, std::span<std::uint16_t> landing,
                         FrameBuffers& buffers) noexcept;

  /// Frame geometry: `samples` per chirp every `ticks_per_sample` timer
  /// clocks, `chirps` per frame. Abandons any frame in progress.
  AcquisitionStatus arm(std::uint16_t samples, std::uint16_t chirps, std::uint32_t ticks_per_sample) noexcept;

  /// Arms the DMA for a new frame (block 0) and accepts chirp edges.
  void begin_frame() noexcept;
  /// Stops the timers and the DMA; chirp edges are ignored until begin_frame().
  void abort_frame() noexcept;

  /// One conversion of `channel` of `group` outside a frame; waits a
  /// bounded time for the result. False when a frame is active or when no
  /// valid result arrived.
  [[nodiscard]] bool read_single(std::uint8_t group, std::uint8_t channel, std::uint16_t& code) noexcept;

  /// ERU1 interrupt: rising edge of the ramp flag.
  void on_chirp_start() noexcept;
  /// GPDMA0 interrupt. True when this interrupt completed a frame (copied
  /// into the fill buffer): the caller then hands it over
  /// (FrameBuffers::complete()).
  bool on_dma_interrupt() noexcept;

  [[nodiscard]] AcquisitionHealth health() const noexcept { return health_; }
  /// A frame is armed and not yet complete or dropped.
  [[nodiscard]] bool frame_active() const noexcept { return active_; }
  /// Frames dropped by a check since the last call (then reset to 0).
  [[nodiscard]] std::uint32_t take_dropped_frames() noexcept {
    const std::uint32_t n = dropped_;
    dropped_ = 0;
    return n;
  }
  [[nodiscard]] std::uint16_t chirp_index() const noexcept { return chirp_; }
  /// Blocks per frame of the armed geometry.
  [[nodiscard]] std::uint32_t blocks_per_frame() const noexcept { return blocks_; }

 private:
  void program_block(std::uint32_t block) noexcept;
  void stop_hardware() noexcept;
  void drop_frame() noexcept;
  bool line_overrun() noexcept;
  void copy_out() noexcept;

  AcquisitionConfig config_{};
  std::span<std::uint16_t> landing_{};
  FrameBuffers* buffers_ = nullptr;
  std::uint16_t samples_ = 0;
  std::uint16_t chirps_ = 0;
  std::uint32_t ticks_ = 0;
  std::uint16_t chirp_ = 0;  ///< chirp edges seen in this frame
  std::uint32_t block_ = 0;  ///< block being transferred
  std::uint32_t blocks_ = 0;
  std::uint32_t chirps_per_block_ = 0;
  std::uint32_t done_channels_ = 0;  ///< channels whose current block has completed
  volatile bool active_ = false;
  std::uint32_t dropped_ = 0;
  AcquisitionHealth health_{};
};

/// Timer clocks per sample for a rate, rounded to nearest (0 if impossible).
[[nodiscard]] constexpr std::uint32_t ticks_per_sample(std::uint32_t timer_clock_hz,
                                                       std::uint32_t sample_rate_hz) noexcept {
  return sample_rate_hz == 0U ? 0U : (timer_clock_hz + sample_rate_hz / 2U) / sample_rate_hz;
}
static_assert(ticks_per_sample(144'000'000U, 213'333U) == 675U, "default: 675 cycles per sample at 144 MHz");

}  // namespace radavoid::hal::xmc4700
