#pragma once
/// @file
/// TI LMX2491 ramp-generating fractional-N PLL, as used on the Position2Go:
/// 40 MHz reference, R = 1 (fPD = 40 MHz), fed with the BGT24MTR12's
/// divide-by-16 output, so f_RF = 16 * fPD * (N + NUM / 2^24). The fractional
/// denominator is 2^24 while the ramp generator runs (FRAC_DEN = 0xFFFFFF).
///
/// Register facts (TI LMX2491/LMX2492 register map; addresses decimal):
/// - SPI: a 16-bit address word (bit 15 = 1 for a read), then data bytes.
///   Bursts start at the highest address and auto-decrement. A read returns
///   the byte on MUXout (routed to "read back") during the third byte.
/// - R2: POWERDOWN 1:0 (0 down, 1 up, 2 CE pin), RESET bit 2.
/// - R16..R18: PLL_N[17:0] (R18 1:0 = N[17:16]), R18 DITHERING 3:2, FRAC_ORDER 6:4.
/// - R19..R21 FRAC_NUM[23:0], R22..R24 FRAC_DEN[23:0], R25..R26 PLL_R.
/// - R35: 0x41 must be set, bits 3/4/5/7 = TRIG1/TRIG2/MUXout/MOD MUX[5].
/// - R36..R39 TRIG1, TRIG2, MOD, MUXout: MUX[4:0] in 7:3, pin drive in 2:0.
/// - R58: RAMP_EN 0, RAMP_CLK 1, RAMP_PM 2, RAMP_TRIGA 7:4. R59 TRIGB 3:0, TRIGC 7:4.
/// - R70: bit 3 RAMP_LIMIT_LOW[32], bit 4 RAMP_LIMIT_HIGH[32];
///   R75..R78 RAMP_LIMIT_LOW[31:0], R79..R82 RAMP_LIMIT_HIGH[31:0].
/// - R83..R84: RAMP_COUNT[12:0], R84 bit 5 RAMP_AUTO (off after the count),
///   7:6 RAMP_TRIG_INC (0 = count segment transitions).
/// - Ramp segment x (0..7) at R(86 + 7x): INC[29:0] two's complement in
///   fractional-numerator units per ramp clock (byte 3: 5:0 INC[29:24],
///   6 FASTLOCK, 7 DLY = two PFD cycles per ramp clock), LEN[15:0] ramp
///   clocks, byte 6: FLAG 1:0, RST 2 (clear the ramp accumulator at the
///   segment's start), NEXT_TRIG 4:3 (0 = LEN done, 1/2/3 = trigger A/B/C),
///   NEXT 7:5.
///
/// Ramp programme (docs/position2go.md): (0) wait for a rising edge on TRIG2;
/// (1) ramp down by the bandwidth in 100 us; (2) hold 100 us; (3) ramp up by
/// the bandwidth over the chirp time with FLAG0 set (the ADC window, on the
/// TRIG1 pin); (4) flag clear for the rest of the chirp repetition, loop to
/// (1). RAMP_COUNT = 4 x chirps + 1 transitions, then the ramp stops.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/chips/spi_device.hpp"

namespace radavoid::hal::chips {

enum class [[nodiscard]] Lmx2491Status : std::uint8_t{
    kOk = 0,
    kInvalidRamp,       ///< the request cannot be expressed in the ramp registers (lengths, increments, count)
    kOutOfBand,         ///< the programmed ramp would leave 24.025..24.225 GHz
    kBusError,          ///< the bus refused a transfer
    kReadBackMismatch,  ///< the key register reads differently: the chip was reset or is absent
};

namespace lmx2491 {
inline constexpr std::uint64_t kReference_hz = 40'000'000ULL;
inline constexpr std::uint32_t kRDivider = 1U;
inline constexpr std::uint64_t kPhaseDetector_hz = kReference_hz / kRDivider;
/// Divide-by-16 output of the BGT24MTR12 in the loop.
inline constexpr std::uint64_t kPrescaler = 16U;
inline constexpr unsigned kFracBits = 24U;
inline constexpr std::uint64_t kFracDenominator = 1ULL << kFracBits;
/// Hz at the RF output per fractional-numerator unit, times 2^24.
inline constexpr std::uint64_t kRfPerUnitTimes2p24_hz = kPrescaler * kPhaseDetector_hz;  // 640 MHz
inline constexpr std::uint64_t kBandLow_hz = 24'025'000'000ULL;
inline constexpr std::uint64_t kBandHigh_hz = 24'225'000'000ULL;
inline constexpr std::uint32_t kPfdCyclesPerUs = static_cast<std::uint32_t>(kPhaseDetector_hz / 1'000'000ULL);
inline constexpr std::uint32_t kRampDown_us = 100U;
inline constexpr std::uint32_t kHold_us = 100U;
inline constexpr std::uint32_t kMaxLength = 0xFFFFU;
inline constexpr std::uint32_t kMaxRampCount = 0x1FFFU;
inline constexpr std::uint32_t kIncrementMask = (1U << 30U) - 1U;
inline constexpr std::size_t kSegments = 5;

// Register addresses.
inline constexpr std::uint16_t kRegPowerdown = 2U;
inline constexpr std::uint16_t kRegPllN0 = 16U;
inline constexpr std::uint16_t kRegFracDen2 = 24U;
inline constexpr std::uint16_t kRegPllR0 = 25U;
inline constexpr std::uint16_t kRegPllR1 = 26U;
inline constexpr std::uint16_t kRegPinMux5 = 35U;
inline constexpr std::uint16_t kRegMuxout = 39U;
inline constexpr std::uint16_t kRegRampCtrl = 58U;
inline constexpr std::uint16_t kRegRampCount1 = 84U;
inline constexpr std::uint16_t kRegRamp0 = 86U;
inline constexpr std::uint16_t kRampStride = 7U;

// Field values.
inline constexpr std::uint8_t kPowerdownCePin = 2U;
inline constexpr std::uint8_t kSoftwareReset = 1U << 2U;
inline constexpr std::uint8_t kRampEnable = 1U << 0U;
inline constexpr std::uint8_t kTriggerTrig2Rising = 2U;
inline constexpr std::uint8_t kMuxInTrig2 = 2U;
inline constexpr std::uint8_t kMuxReadBack = 7U;
inline constexpr std::uint8_t kMuxFlag0 = 30U;
inline constexpr std::uint8_t kMuxFlag1 = 31U;
inline constexpr std::uint8_t kPinPushPull = 2U;
inline constexpr std::uint8_t kPinInput = 7U;
inline constexpr std::uint8_t kPinMuxMustBeSet = 0x41U;
inline constexpr std::uint8_t kFracOrder3 = 3U;
inline constexpr std::uint8_t kDitherDisabled = 3U;
inline constexpr std::uint8_t kFlag0 = 1U;
inline constexpr std::uint8_t kNextOnLength = 0U;
inline constexpr std::uint8_t kNextOnTriggerA = 1U;
inline constexpr std::uint8_t kRampAuto = 1U << 5U;
/// R70: RAMP_LIMIT_LOW[32] = 1 with LOW[31:0] = 0 is -2^32, HIGH = 2^32 - 1:
/// both limits out of the way; the programme itself keeps the band.
inline constexpr std::uint8_t kLimitLowSign = 1U << 3U;

[[nodiscard]] constexpr std::uint8_t pin_config(std::uint8_t mux, std::uint8_t drive) noexcept {
  return static_cast<std::uint8_t>(((mux & 0x1FU) << 3U) | (drive & 0x7U));
}
/// R58 as programmed: trigger A = TRIG2 rising edge, internal ramp clock, FM.
inline constexpr std::uint8_t kRampCtrlArmed = static_cast<std::uint8_t>(kTriggerTrig2Rising << 4U);
}  // namespace lmx2491

/// What the ramp must do, in the units of hal::RadarConfig.
struct RampRequest {
  std::uint64_t start_frequency_hz = 24'025'000'000ULL;
  std::uint32_t bandwidth_hz = 200'000'000U;
  std::uint32_t chirp_time_us = 300U;
  std::uint32_t chirp_repetition_us = 500U;
  std::uint16_t chirps_per_frame = 16U;
};

/// One ramp segment in register terms.
struct RampSegment {
  std::uint32_t increment = 0;  ///< INC, 30-bit two's complement
  std::uint16_t length = 0;     ///< LEN, ramp clocks
  bool double_clock = false;    ///< DLY: a ramp clock is two PFD cycles
  std::uint8_t flags = 0;       ///< FLAG 1:0
  bool reset = false;           ///< RST
  std::uint8_t next_trigger = 0;
  std::uint8_t next = 0;
};

/// The register contents of a frame's ramp, and what they really produce.
struct RampProgramme {
  std::uint32_t pll_n = 0;
  std::uint32_t frac_num = 0;
  std::array<RampSegment, lmx2491::kSegments> segments{};
  std::uint16_t ramp_count = 0;
  // In fractional units (f_RF = units * 640 MHz / 2^24) and Hz (rounded down):
  std::uint64_t base_units = 0;         ///< (N << 24) + NUM: the frequency while waiting (top of the ramp)
  std::uint64_t chirp_start_units = 0;  ///< after the ramp down
  std::uint64_t chirp_end_units = 0;    ///< after the up-chirp: the highest frequency
  std::uint64_t chirp_start_hz = 0;
  std::uint64_t chirp_end_hz = 0;
  std::uint32_t chirp_pfd_cycles = 0;  ///< up-chirp duration in PFD cycles
  std::uint32_t repetition_pfd_cycles = 0;
};

/// Computes the programme from the request: every frequency it can reach
/// lies inside 24.025..24.225 GHz (kOutOfBand otherwise), the up-chirp never
/// spans more than the requested bandwidth, and nothing is rounded outwards.
Lmx2491Status plan_ramp(const RampRequest& request, RampProgramme& out) noexcept;

/// f_RF in Hz (rounded down) of a frequency in fractional units.
[[nodiscard]] constexpr std::uint64_t units_to_hz(std::uint64_t units) noexcept {
  return (units * lmx2491::kRfPerUnitTimes2p24_hz) >> lmx2491::kFracBits;
}

/// The seven bytes of a segment, lowest register first.
[[nodiscard]] std::array<std::uint8_t, lmx2491::kRampStride> encode_segment(const RampSegment& s) noexcept;

template <SpiDevice Bus>
class Lmx2491 {
 public:
  explicit Lmx2491(Bus& bus) noexcept : bus_(bus) {}

  /// Software reset, power controlled by the CE pin, pin routing (TRIG1 =
  /// FLAG0 out, MOD = FLAG1 out, TRIG2 = trigger input, MUXout = read back),
  /// R = 1. Ramp generator off.
  Lmx2491Status init() noexcept {
    using namespace lmx2491;
    Lmx2491Status s = write_one(kRegPowerdown, kSoftwareReset);
    if (s == Lmx2491Status::kOk) s = write_one(kRegPowerdown, kPowerdownCePin);
    // R39 (MUXout), R38 (MOD), R37 (TRIG2), R36 (TRIG1), R35.
    const std::array<std::uint8_t, 5> pins{pin_config(kMuxReadBack, kPinPushPull), pin_config(kMuxFlag1, kPinPushPull),
                                           pin_config(kMuxInTrig2, kPinInput), pin_config(kMuxFlag0, kPinPushPull),
                                           kPinMuxMustBeSet};
    if (s == Lmx2491Status::kOk) s = write_burst(kRegMuxout, pins);
    const std::array<std::uint8_t, 2> r{static_cast<std::uint8_t>(kRDivider >> 8U),
                                        static_cast<std::uint8_t>(kRDivider)};
    if (s == Lmx2491Status::kOk) s = write_burst(kRegPllR1, r);
    ramp_ctrl_ = 0U;
    return s;
  }

  /// Programmes a planned ramp (ramp generator off while writing; armed but
  /// not enabled afterwards).
  Lmx2491Status program(const RampProgramme& p) noexcept {
    using namespace lmx2491;
    Lmx2491Status s = write_one(kRegRampCtrl, 0U);
    for (std::size_t i = 0; i < kSegments && s == Lmx2491Status::kOk; ++i) {
      const auto bytes = encode_segment(p.segments[i]);
      std::array<std::uint8_t, kRampStride> high_first{};
      for (std::size_t b = 0; b < kRampStride; ++b) high_first[b] = bytes[kRampStride - 1U - b];
      s = write_burst(static_cast<std::uint16_t>(kRegRamp0 + kRampStride * i + kRampStride - 1U), high_first);
    }
    // R24..R16: denominator 2^24 (0xFFFFFF), numerator, order/dither/N[17:16], N.
    const std::array<std::uint8_t, 9> freq{
        0xFFU,
        0xFFU,
        0xFFU,
        static_cast<std::uint8_t>(p.frac_num >> 16U),
        static_cast<std::uint8_t>(p.frac_num >> 8U),
        static_cast<std::uint8_t>(p.frac_num),
        static_cast<std::uint8_t>((kFracOrder3 << 4U) | (kDitherDisabled << 2U) | ((p.pll_n >> 16U) & 0x3U)),
        static_cast<std::uint8_t>(p.pll_n >> 8U),
        static_cast<std::uint8_t>(p.pll_n)};
    if (s == Lmx2491Status::kOk) s = write_burst(kRegFracDen2, freq);
    // R84..R58 (27 registers): count and auto-off, limits out of the way,
    // no FSK, no comparators, triggers B/C never, trigger A = TRIG2 rising.
    std::array<std::uint8_t, kRegRampCount1 - kRegRampCtrl + 1U> global{};
    auto at = [&global](std::uint16_t reg) -> std::uint8_t& { return global[kRegRampCount1 - reg]; };
    at(84) = static_cast<std::uint8_t>(((p.ramp_count >> 8U) & 0x1FU) | kRampAuto);
    at(83) = static_cast<std::uint8_t>(p.ramp_count);
    at(82) = 0xFFU;
    at(81) = 0xFFU;
    at(80) = 0xFFU;
    at(79) = 0xFFU;
    at(70) = kLimitLowSign;
    at(58) = kRampCtrlArmed;
    if (s == Lmx2491Status::kOk) s = write_burst(kRegRampCount1, global);
    if (s == Lmx2491Status::kOk) ramp_ctrl_ = kRampCtrlArmed;
    return s;
  }

  /// Ramp generator on: the sequence starts at the next TRIG2 rising edge.
  Lmx2491Status enable_ramp(bool on) noexcept {
    const std::uint8_t v = on ? static_cast<std::uint8_t>(ramp_ctrl_ | lmx2491::kRampEnable)
                              : static_cast<std::uint8_t>(ramp_ctrl_ & ~lmx2491::kRampEnable);
    const Lmx2491Status s = write_one(lmx2491::kRegRampCtrl, v);
    if (s == Lmx2491Status::kOk) ramp_ctrl_ = v;
    return s;
  }

  /// Reads R58 back: after a silent reset it holds 0 (and MUXout no longer
  /// drives read-back data), so a difference from what was written is a
  /// fault. RAMP_EN itself is not compared: the chip clears it when the ramp
  /// count runs out (RAMP_AUTO) [?].
  Lmx2491Status check_alive() noexcept {
    std::uint8_t value = 0;
    const Lmx2491Status s = read_one(lmx2491::kRegRampCtrl, value);
    if (s != Lmx2491Status::kOk) return s;
    const auto mask = static_cast<std::uint8_t>(~lmx2491::kRampEnable);
    return (value & mask) == (ramp_ctrl_ & mask) ? Lmx2491Status::kOk : Lmx2491Status::kReadBackMismatch;
  }

  Lmx2491Status read_one(std::uint16_t reg, std::uint8_t& value) noexcept {
    const std::array<std::uint8_t, 3> tx{static_cast<std::uint8_t>(0x80U | ((reg >> 8U) & 0x7FU)),
                                         static_cast<std::uint8_t>(reg), 0U};
    std::array<std::uint8_t, 3> rx{};
    if (bus_.transfer(tx, rx) != BusStatus::kOk) return Lmx2491Status::kBusError;
    value = rx[2];
    return Lmx2491Status::kOk;
  }

  [[nodiscard]] std::uint8_t ramp_control() const noexcept { return ramp_ctrl_; }

 private:
  Lmx2491Status write_one(std::uint16_t reg, std::uint8_t value) noexcept {
    const std::array<std::uint8_t, 1> data{value};
    return write_burst(reg, data);
  }
  /// `data[0]` goes to `highest`, data[1] to highest - 1, ...
  template <std::size_t N>
  Lmx2491Status write_burst(std::uint16_t highest, const std::array<std::uint8_t, N>& data) noexcept {
    std::array<std::uint8_t, N + 2U> tx{};
    tx[0] = static_cast<std::uint8_t>((highest >> 8U) & 0x7FU);
    tx[1] = static_cast<std::uint8_t>(highest);
    for (std::size_t i = 0; i < N; ++i) tx[i + 2U] = data[i];
    return bus_.transfer(tx, {}) == BusStatus::kOk ? Lmx2491Status::kOk : Lmx2491Status::kBusError;
  }

  Bus& bus_;
  std::uint8_t ramp_ctrl_ = 0U;
};

}  // namespace radavoid::hal::chips
