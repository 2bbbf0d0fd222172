// The LMX2491 ramp programme, checked against the datasheet's equations
// evaluated here: f_RF = 16 * fPD * (N + NUM / 2^24), RAMPx_INC =
// (delta_f / fPD) * 2^24 / RAMPx_LEN (two's complement for a negative
// delta_f), a ramp clock = 1 PFD cycle (2 with RAMPx_DLY). The registers are
// run through a small model of the ramp generator, which gives the real
// frequencies and timing the chip would produce.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "hal/chips/lmx2491.hpp"
#include "mock_bus.hpp"

namespace radavoid::hal::chips {
namespace {

constexpr double kFpd_hz = 40e6;
constexpr double kHzPerUnit = 16.0 * kFpd_hz / 16777216.0;  // 38.147 Hz

struct Simulated {
  double min_hz = 1e30;
  double max_hz = 0.0;
  double chirp_start_hz = 0.0;
  double chirp_end_hz = 0.0;
  double flag0_s = 0.0;       ///< FLAG0 time per chirp
  double repetition_s = 0.0;  ///< segment 1 start to segment 1 start
  double second_chirp_start_hz = 0.0;
};

std::array<unsigned, 256> registers_of(const RampProgramme& p) {
  testing::MockBus bus;
  Lmx2491 pll(bus);
  EXPECT_EQ(pll.program(p), Lmx2491Status::kOk);
  std::array<unsigned, 256> regs{};
  for (const auto& t : bus.transfers) {
    unsigned addr = (static_cast<unsigned>(t[0]) << 8U) | t[1];
    for (std::size_t i = 2; i < t.size(); ++i) regs[addr--] = t[i];
  }
  return regs;
}

Simulated simulate(const std::array<unsigned, 256>& r) {
  Simulated s;
  const double n = r[16] | (r[17] << 8U) | ((r[18] & 3U) << 16U);
  const double num = r[19] | (r[20] << 8U) | (r[21] << 16U);
  const double base_units = n * 16777216.0 + num;
  double acc = 0.0;
  auto f = [&] { return (base_units + acc) * kHzPerUnit; };
  unsigned seg = 0;
  s.min_hz = s.max_hz = f();
  int chirps = 0;
  for (int step = 0; step < 40 && chirps < 2; ++step) {
    const unsigned b = 86U + 7U * seg;
    std::uint32_t inc = r[b] | (r[b + 1] << 8U) | (r[b + 2] << 16U) | ((r[b + 3] & 0x3FU) << 24U);
    const double inc_signed = inc >= (1U << 29U) ? static_cast<double>(inc) - 1073741824.0 : inc;
    const double clocks = r[b + 4] | (r[b + 5] << 8U);
    const double cycles = clocks * ((r[b + 3] & 0x80U) ? 2.0 : 1.0);
    const unsigned ctl = r[b + 6];
    const unsigned next_trig = (ctl >> 3U) & 3U;
    if (seg == 0U) {
      EXPECT_EQ(next_trig, 1U);  // waits for trigger A
      seg = (ctl >> 5U) & 7U;
      continue;
    }
    if (ctl & 4U) acc = 0.0;  // RST at the segment's start
    const double f0 = f();
    acc += inc_signed * clocks;
    s.min_hz = std::min({s.min_hz, f0, f()});
    s.max_hz = std::max({s.max_hz, f0, f()});
    if (chirps == 0) s.repetition_s += cycles / kFpd_hz;
    if (ctl & 1U) {
      if (chirps == 0) {
        s.chirp_start_hz = f0;
        s.chirp_end_hz = f();
        s.flag0_s += cycles / kFpd_hz;
      } else {
        s.second_chirp_start_hz = f0;
      }
    }
    EXPECT_EQ(next_trig, 0U);
    seg = (ctl >> 5U) & 7U;
    if (seg == 1U) ++chirps;
  }
  return s;
}

struct Case {
  double start_hz, bandwidth_hz;
  std::uint32_t chirp_us, repetition_us;
  std::uint16_t chirps;
};

class RampCase : public ::testing::TestWithParam<Case> {};

RampRequest request_of(const Case& c) {
  return RampRequest{static_cast<std::uint64_t>(c.start_hz), static_cast<std::uint32_t>(c.bandwidth_hz), c.chirp_us,
                     c.repetition_us, c.chirps};
}

TEST_P(RampCase, UpIncrementAndLengthFollowTheDatasheetEquation) {
  const Case c = GetParam();
  RampProgramme p{};
  ASSERT_EQ(plan_ramp(request_of(c), p), Lmx2491Status::kOk);
  const double cycles = std::round(c.chirp_us * 1e-6 * kFpd_hz);
  const bool dly = cycles > 65535.0;
  const double len = dly ? cycles / 2.0 : cycles;
  EXPECT_EQ(p.segments[3].length, static_cast<std::uint16_t>(len));
  EXPECT_EQ(p.segments[3].double_clock, dly);
  // RAMPx_INC = (delta_f / fPD) * 2^24 / LEN with delta_f at the PLL input (RF / 16), rounded down.
  const double inc = std::floor((c.bandwidth_hz / 16.0) / kFpd_hz * 16777216.0 / len);
  EXPECT_EQ(p.segments[3].increment, static_cast<std::uint32_t>(inc));
  // Ramp down in 100 us = 4000 PFD cycles, negative: 2^30 - |INC|.
  EXPECT_EQ(p.segments[1].length, 4000U);
  const double down = std::floor(inc * len / 4000.0);
  EXPECT_EQ(p.segments[1].increment, static_cast<std::uint32_t>(1073741824.0 - down));
  EXPECT_EQ(p.ramp_count, 4U * c.chirps + 1U);
}

TEST_P(RampCase, ChirpStartsAtTheRequestedFrequencyAndNeverExceedsTheBandwidth) {
  const Case c = GetParam();
  RampProgramme p{};
  ASSERT_EQ(plan_ramp(request_of(c), p), Lmx2491Status::kOk);
  const Simulated s = simulate(registers_of(p));
  EXPECT_GE(s.chirp_start_hz, c.start_hz);
  EXPECT_LT(s.chirp_start_hz - c.start_hz, kHzPerUnit);
  const double span = s.chirp_end_hz - s.chirp_start_hz;
  EXPECT_LE(span, c.bandwidth_hz);
  const double len = p.segments[3].length;
  EXPECT_GT(span, c.bandwidth_hz - len * kHzPerUnit);  // the rounding loses < 1 unit per ramp clock
  EXPECT_NEAR(static_cast<double>(p.chirp_start_hz), s.chirp_start_hz, 1.0);
  EXPECT_NEAR(static_cast<double>(p.chirp_end_hz), s.chirp_end_hz, 1.0);
}

TEST_P(RampCase, EveryFrequencyStaysInTheIsmBand) {
  const Case c = GetParam();
  RampProgramme p{};
  ASSERT_EQ(plan_ramp(request_of(c), p), Lmx2491Status::kOk);
  const Simulated s = simulate(registers_of(p));
  EXPECT_GE(s.min_hz, 24.025e9);
  EXPECT_LE(s.max_hz, 24.225e9);
}

TEST_P(RampCase, FlagWindowIsTheChirpTimeAndTheRepetitionIsKept) {
  const Case c = GetParam();
  RampProgramme p{};
  ASSERT_EQ(plan_ramp(request_of(c), p), Lmx2491Status::kOk);
  const Simulated s = simulate(registers_of(p));
  EXPECT_DOUBLE_EQ(s.flag0_s, c.chirp_us * 1e-6);
  // A repetition of exactly chirp + 200 us gets one extra PFD cycle (25 ns).
  const double extra = c.repetition_us == c.chirp_us + 200U ? 1.0 / kFpd_hz : 0.0;
  EXPECT_NEAR(s.repetition_s, c.repetition_us * 1e-6 + extra, 1e-12);
}

TEST_P(RampCase, SecondChirpStartsWhereTheFirstDid) {
  const Case c = GetParam();
  RampProgramme p{};
  ASSERT_EQ(plan_ramp(request_of(c), p), Lmx2491Status::kOk);
  const Simulated s = simulate(registers_of(p));
  EXPECT_DOUBLE_EQ(s.second_chirp_start_hz, s.chirp_start_hz);
}

INSTANTIATE_TEST_SUITE_P(Configurations, RampCase,
                         ::testing::Values(Case{24.025e9, 200e6, 300, 500, 16},  // stock default
                                           Case{24.1e9, 50e6, 1000, 1300, 32},
                                           Case{24.2e9, 25e6, 64, 264, 8},         // no gap after the chirp
                                           Case{24.025e9, 200e6, 3000, 3500, 64},  // RAMPx_DLY path
                                           Case{24.0505e9, 123456789.0, 777, 1000, 16}));

TEST(Lmx2491Ramp, RejectsARampEndingAboveTheBand) {
  RampProgramme p{};
  EXPECT_EQ(plan_ramp(RampRequest{24'100'000'000ULL, 200'000'000U, 300U, 500U, 16U}, p), Lmx2491Status::kOutOfBand);
}

TEST(Lmx2491Ramp, RejectsAStartBelowTheBand) {
  RampProgramme p{};
  EXPECT_EQ(plan_ramp(RampRequest{24'000'000'000ULL, 100'000'000U, 300U, 500U, 16U}, p), Lmx2491Status::kOutOfBand);
}

TEST(Lmx2491Ramp, RejectsAChirpLongerThanTheLengthRegisterAllows) {
  RampProgramme p{};
  // 2 x 65535 PFD cycles = 3276.75 us is the longest ramp segment.
  EXPECT_EQ(plan_ramp(RampRequest{24'025'000'000ULL, 200'000'000U, 3300U, 3600U, 16U}, p), Lmx2491Status::kInvalidRamp);
}

TEST(Lmx2491Ramp, RejectsABandwidthTooSmallForOneUnitPerRampClock) {
  RampProgramme p{};
  // 1 MHz over 3000 us: 26 214 units over 60 000 ramp clocks.
  EXPECT_EQ(plan_ramp(RampRequest{24'025'000'000ULL, 1'000'000U, 3000U, 3500U, 16U}, p), Lmx2491Status::kInvalidRamp);
}

TEST(Lmx2491Ramp, RejectsARepetitionShorterThanChirpPlusRampDownAndHold) {
  RampProgramme p{};
  EXPECT_EQ(plan_ramp(RampRequest{24'025'000'000ULL, 200'000'000U, 300U, 499U, 16U}, p), Lmx2491Status::kInvalidRamp);
}

TEST(Lmx2491Ramp, RejectsMoreChirpsThanTheRampCounterHolds) {
  RampProgramme p{};
  EXPECT_EQ(plan_ramp(RampRequest{24'025'000'000ULL, 200'000'000U, 300U, 500U, 2048U}, p), Lmx2491Status::kInvalidRamp);
}

}  // namespace
}  // namespace radavoid::hal::chips
