#include "hal/chips/lmx2491.hpp"

namespace radavoid::hal::chips {
namespace {

using namespace lmx2491;

/// Length of a segment of `cycles` PFD cycles: LEN and DLY. False when it
/// does not fit (more than 2 x 65535 cycles, or an odd count above 65535).
bool segment_length(std::uint32_t cycles, RampSegment& s) noexcept {
  if (cycles == 0U) return false;
  if (cycles <= kMaxLength) {
    s.length = static_cast<std::uint16_t>(cycles);
    s.double_clock = false;
    return true;
  }
  if ((cycles % 2U) != 0U || cycles / 2U > kMaxLength) return false;
  s.length = static_cast<std::uint16_t>(cycles / 2U);
  s.double_clock = true;
  return true;
}

/// Smallest number of units at or above `hz`.
std::uint64_t hz_to_units_ceil(std::uint64_t hz) noexcept {
  return ((hz << kFracBits) + kRfPerUnitTimes2p24_hz - 1U) / kRfPerUnitTimes2p24_hz;
}
std::uint64_t hz_to_units_floor(std::uint64_t hz) noexcept {
  return (hz << kFracBits) / kRfPerUnitTimes2p24_hz;
}

}  // namespace

std::array<std::uint8_t, kRampStride> encode_segment(const RampSegment& s) noexcept {
  const std::uint32_t inc = s.increment & kIncrementMask;
  return {static_cast<std::uint8_t>(inc),
          static_cast<std::uint8_t>(inc >> 8U),
          static_cast<std::uint8_t>(inc >> 16U),
          static_cast<std::uint8_t>(((inc >> 24U) & 0x3FU) | (s.double_clock ? 0x80U : 0U)),
          static_cast<std::uint8_t>(s.length),
          static_cast<std::uint8_t>(s.length >> 8U),
          static_cast<std::uint8_t>((s.flags & 0x3U) | (s.reset ? 0x4U : 0U) | ((s.next_trigger & 0x3U) << 3U) |
                                    ((s.next & 0x7U) << 5U))};
}

Lmx2491Status plan_ramp(const RampRequest& r, RampProgramme& out) noexcept {
  if (r.chirps_per_frame == 0U || r.bandwidth_hz == 0U || r.chirp_time_us == 0U) return Lmx2491Status::kInvalidRamp;
  if (r.start_frequency_hz < kBandLow_hz || r.start_frequency_hz > kBandHigh_hz) return Lmx2491Status::kOutOfBand;
  const std::uint64_t min_repetition_us = static_cast<std::uint64_t>(r.chirp_time_us) + kRampDown_us + kHold_us;
  if (r.chirp_repetition_us < min_repetition_us) return Lmx2491Status::kInvalidRamp;
  const std::uint32_t ramp_count = 4U * r.chirps_per_frame + 1U;
  if (ramp_count > kMaxRampCount) return Lmx2491Status::kInvalidRamp;

  RampProgramme p{};
  // Segment 3, the up-chirp: its increment is rounded down, so it never
  // spans more than the requested bandwidth.
  const std::uint64_t chirp_cycles = static_cast<std::uint64_t>(r.chirp_time_us) * kPfdCyclesPerUs;
  RampSegment& up = p.segments[3];
  if (chirp_cycles > 2ULL * kMaxLength || !segment_length(static_cast<std::uint32_t>(chirp_cycles), up)) {
    return Lmx2491Status::kInvalidRamp;
  }
  const std::uint64_t bandwidth_units = hz_to_units_floor(r.bandwidth_hz);
  const std::uint64_t up_increment = bandwidth_units / up.length;
  if (up_increment == 0U || up_increment > (kIncrementMask >> 1U)) return Lmx2491Status::kInvalidRamp;
  const std::uint64_t up_total = up_increment * up.length;
  up.increment = static_cast<std::uint32_t>(up_increment);
  up.flags = kFlag0;
  up.next_trigger = kNextOnLength;
  up.next = 4U;

  // Segment 1, the ramp down in 100 us: rounded down as well, so it never
  // goes below the chirp's start. It clears the accumulator at its start, so
  // the residue (up_total - down_total) never accumulates over the chirps.
  RampSegment& down = p.segments[1];
  (void)segment_length(kRampDown_us * kPfdCyclesPerUs, down);
  const std::uint64_t down_increment = up_total / down.length;
  if (down_increment == 0U) return Lmx2491Status::kInvalidRamp;
  const std::uint64_t down_total = down_increment * down.length;
  down.increment = static_cast<std::uint32_t>((1ULL << 30U) - down_increment) & kIncrementMask;
  down.reset = true;
  down.next_trigger = kNextOnLength;
  down.next = 2U;

  // Segment 2, hold 100 us; segment 4, flag clear for the rest of the
  // repetition interval (at least one PFD cycle).
  RampSegment& hold = p.segments[2];
  (void)segment_length(kHold_us * kPfdCyclesPerUs, hold);
  hold.next_trigger = kNextOnLength;
  hold.next = 3U;
  RampSegment& rest = p.segments[4];
  const std::uint64_t rest_us = r.chirp_repetition_us - min_repetition_us;
  const std::uint64_t rest_cycles = rest_us == 0U ? 1U : rest_us * kPfdCyclesPerUs;
  if (rest_cycles > 2ULL * kMaxLength || !segment_length(static_cast<std::uint32_t>(rest_cycles), rest)) {
    return Lmx2491Status::kInvalidRamp;
  }
  rest.next_trigger = kNextOnLength;
  rest.next = 1U;

  // Segment 0: wait at the base frequency for the TRIG2 edge.
  RampSegment& wait = p.segments[0];
  wait.length = 1U;
  wait.next_trigger = kNextOnTriggerA;
  wait.next = 1U;

  // Frequencies: the chirp starts at the requested start (rounded up into the
  // band); the base (top) is that plus the ramp down; the chirp ends at the
  // start plus the up-chirp, the highest frequency reached.
  const std::uint64_t start_units = hz_to_units_ceil(r.start_frequency_hz);
  p.base_units = start_units + down_total;
  p.chirp_start_units = start_units;
  p.chirp_end_units = start_units + up_total;
  if (p.chirp_start_units < hz_to_units_ceil(kBandLow_hz) || p.chirp_end_units > hz_to_units_floor(kBandHigh_hz)) {
    return Lmx2491Status::kOutOfBand;
  }
  p.pll_n = static_cast<std::uint32_t>(p.base_units >> kFracBits);
  p.frac_num = static_cast<std::uint32_t>(p.base_units & (kFracDenominator - 1U));
  p.chirp_start_hz = units_to_hz(p.chirp_start_units);
  p.chirp_end_hz = units_to_hz(p.chirp_end_units);
  p.ramp_count = static_cast<std::uint16_t>(ramp_count);
  p.chirp_pfd_cycles = static_cast<std::uint32_t>(chirp_cycles);
  p.repetition_pfd_cycles = static_cast<std::uint32_t>(static_cast<std::uint64_t>(down.length) + hold.length +
                                                       chirp_cycles + (rest.double_clock ? 2U : 1U) * rest.length);
  out = p;
  return Lmx2491Status::kOk;
}

}  // namespace radavoid::hal::chips
