// The emulated front end behaves like the board's double-buffered acquisition.
#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <vector>

#include "hal/emulated/emulated_radar_front_end.hpp"

namespace radavoid::hal::emulated {
namespace {

struct EmulatedRadarFrontEndTest : ::testing::Test {
  std::unique_ptr<EmulatedRadarFrontEnd> fe = std::make_unique<EmulatedRadarFrontEnd>();
  RadarConfig config{};
  std::size_t n = frame_code_count(config);

  std::vector<std::uint16_t> frame_of(std::uint16_t value) const { return std::vector<std::uint16_t>(n, value); }
  void start() {
    ASSERT_EQ(fe->configure(config), RadarStatus::kOk);
    ASSERT_EQ(fe->start(), RadarStatus::kOk);
  }
};

TEST_F(EmulatedRadarFrontEndTest, RefusesToStartUnconfiguredAndRejectsBadConfig) {
  EXPECT_EQ(fe->start(), RadarStatus::kNotConfigured);
  RadarConfig bad{};
  bad.chirps_per_frame = 3;
  EXPECT_EQ(fe->configure(bad), RadarStatus::kInvalidConfig);
  EXPECT_EQ(fe->start(), RadarStatus::kNotConfigured);
}

TEST_F(EmulatedRadarFrontEndTest, DeliversFramesInOrderWithTimestamps) {
  start();
  RawFrame f;
  EXPECT_EQ(fe->acquire_frame(f), RadarStatus::kNoFrame);
  const auto a = frame_of(100);
  ASSERT_EQ(fe->deliver(a, 50'000), RadarStatus::kOk);
  ASSERT_EQ(fe->acquire_frame(f), RadarStatus::kOk);
  EXPECT_EQ(f.codes.size(), n);
  EXPECT_EQ(f.codes[0], 100);
  EXPECT_EQ(f.sequence, 0U);
  EXPECT_EQ(f.timestamp_us, 50'000U);
  EXPECT_EQ(f.chirps_per_frame, 16);
  fe->release_frame();
  ASSERT_EQ(fe->deliver(frame_of(200), 100'000), RadarStatus::kOk);
  ASSERT_EQ(fe->acquire_frame(f), RadarStatus::kOk);
  EXPECT_EQ(f.codes[n - 1], 200);
  EXPECT_EQ(f.sequence, 1U);
  EXPECT_EQ(fe->health().overruns, 0U);
}

TEST_F(EmulatedRadarFrontEndTest, HeldFrameIsNeverOverwrittenAndLostFramesAreCounted) {
  start();
  RawFrame held;
  ASSERT_EQ(fe->deliver(frame_of(1), 0), RadarStatus::kOk);
  ASSERT_EQ(fe->acquire_frame(held), RadarStatus::kOk);
  // Three more frames while the firmware still processes the first one.
  ASSERT_EQ(fe->deliver(frame_of(2), 1), RadarStatus::kOk);
  ASSERT_EQ(fe->deliver(frame_of(3), 2), RadarStatus::kOk);
  ASSERT_EQ(fe->deliver(frame_of(4), 3), RadarStatus::kOk);
  for (const auto c : held.codes) ASSERT_EQ(c, 1);
  EXPECT_EQ(fe->health().overruns, 2U);  // frames 2 and 3 were never taken
  fe->release_frame();
  RawFrame next;
  ASSERT_EQ(fe->acquire_frame(next), RadarStatus::kOk);
  EXPECT_EQ(next.codes[0], 4);
  EXPECT_EQ(next.sequence, 3U);
}

TEST_F(EmulatedRadarFrontEndTest, RejectsWrongSizeOutOfRangeCodesAndFramesWhenStopped) {
  EXPECT_EQ(fe->deliver(frame_of(1), 0), RadarStatus::kNotConfigured);
  start();
  std::vector<std::uint16_t> short_frame(n - 1, 0);
  EXPECT_EQ(fe->deliver(short_frame, 0), RadarStatus::kInvalidConfig);
  auto bad = frame_of(0);
  bad[17] = 4096;
  EXPECT_EQ(fe->deliver(bad, 0), RadarStatus::kInvalidConfig);
  RawFrame f;
  EXPECT_EQ(fe->acquire_frame(f), RadarStatus::kNoFrame);
  fe->stop();
  EXPECT_EQ(fe->deliver(frame_of(1), 0), RadarStatus::kNotConfigured);
}

TEST_F(EmulatedRadarFrontEndTest, NotifiesEveryFrame) {
  int notified = 0;
  fe->set_frame_ready_callback([](void* ctx) noexcept { ++*static_cast<int*>(ctx); }, &notified);
  start();
  ASSERT_EQ(fe->deliver(frame_of(1), 0), RadarStatus::kOk);
  ASSERT_EQ(fe->deliver(frame_of(1), 1), RadarStatus::kOk);
  EXPECT_EQ(notified, 2);
}

// --- fault injection ---

TEST_F(EmulatedRadarFrontEndTest, DroppedFramesNeverReachTheFirmware) {
  start();
  RadarFaults f;
  f.drop_frames = 2;
  fe->set_faults(f);
  RawFrame out;
  ASSERT_EQ(fe->deliver(frame_of(1), 0), RadarStatus::kOk);
  EXPECT_EQ(fe->acquire_frame(out), RadarStatus::kNoFrame);
  ASSERT_EQ(fe->deliver(frame_of(2), 1), RadarStatus::kOk);
  EXPECT_EQ(fe->acquire_frame(out), RadarStatus::kNoFrame);
  ASSERT_EQ(fe->deliver(frame_of(3), 2), RadarStatus::kOk);  // the fault has run out
  ASSERT_EQ(fe->acquire_frame(out), RadarStatus::kOk);
  EXPECT_EQ(out.codes[0], 3);
  EXPECT_EQ(out.sequence, 0U);  // lost frames take no sequence number, as on the board
  EXPECT_EQ(fe->health().frames_delivered, 1U);
}

TEST_F(EmulatedRadarFrontEndTest, OverrunFramesAreReportedAndCountedNotHandedOut) {
  start();
  RadarFaults f;
  f.overrun_frames = 1;
  fe->set_faults(f);
  RawFrame out;
  ASSERT_EQ(fe->deliver(frame_of(1), 0), RadarStatus::kOk);
  EXPECT_EQ(fe->acquire_frame(out), RadarStatus::kOverrun);
  EXPECT_EQ(fe->health().overruns, 1U);
  EXPECT_EQ(fe->acquire_frame(out), RadarStatus::kNoFrame);  // the overrun frame is gone
  ASSERT_EQ(fe->deliver(frame_of(2), 1), RadarStatus::kOk);
  ASSERT_EQ(fe->acquire_frame(out), RadarStatus::kOk);
  EXPECT_EQ(out.codes[0], 2);
}

TEST_F(EmulatedRadarFrontEndTest, StuckChannelReadsOneCodeEverywhereOthersUntouched) {
  start();
  RadarFaults f;
  f.stuck_channel = 3;  // RX2 Q
  f.stuck_code = 1234;
  fe->set_faults(f);
  std::vector<std::uint16_t> codes(n);
  for (std::size_t i = 0; i < n; ++i) codes[i] = static_cast<std::uint16_t>(i % 4096U);
  ASSERT_EQ(fe->deliver(codes, 0), RadarStatus::kOk);
  RawFrame out;
  ASSERT_EQ(fe->acquire_frame(out), RadarStatus::kOk);
  const std::size_t spc = config.samples_per_chirp;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t channel = (i / spc) % 4U;  // chirp-major, four blocks per chirp
    ASSERT_EQ(out.codes[i], channel == 3U ? 1234U : codes[i]) << i;
  }
}

TEST_F(EmulatedRadarFrontEndTest, SaturatedAdcDrivesEveryCodeToItsRail) {
  start();
  RadarFaults f;
  f.saturated = true;
  fe->set_faults(f);
  std::vector<std::uint16_t> codes(n);
  for (std::size_t i = 0; i < n; ++i) codes[i] = static_cast<std::uint16_t>(2040U + i % 16U);
  ASSERT_EQ(fe->deliver(codes, 0), RadarStatus::kOk);
  RawFrame out;
  ASSERT_EQ(fe->acquire_frame(out), RadarStatus::kOk);
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(out.codes[i], codes[i] >= 2048U ? 4095U : 0U) << i;
}

TEST_F(EmulatedRadarFrontEndTest, SilentChipResetIsReportedOnceAndClearedByReprogramming) {
  start();
  RawFrame out;
  ASSERT_EQ(fe->deliver(frame_of(1), 0), RadarStatus::kOk);
  fe->inject_chip_reset();
  EXPECT_EQ(fe->acquire_frame(out), RadarStatus::kChipFault);
  EXPECT_EQ(fe->health().chip_faults, 1U);
  ASSERT_EQ(fe->deliver(frame_of(2), 1), RadarStatus::kOk);  // an unprogrammed PLL makes no chirps
  EXPECT_EQ(fe->acquire_frame(out), RadarStatus::kNoFrame);
  EXPECT_TRUE(fe->chip_reset());
  start();  // the firmware programs the chips again
  EXPECT_FALSE(fe->chip_reset());
  ASSERT_EQ(fe->deliver(frame_of(3), 2), RadarStatus::kOk);
  ASSERT_EQ(fe->acquire_frame(out), RadarStatus::kOk);
  EXPECT_EQ(out.codes[0], 3);
  EXPECT_EQ(fe->health().chip_faults, 1U);
}

// FedRadarFrontEnd: the same front end on its owner's buffers (the QEMU images').
constexpr std::size_t kDefaultCodes = 16U * 64U * kNumAdcChannels;  // RadarConfig{}'s geometry

TEST(FedRadarFrontEnd, RefusesAGeometryLargerThanItsBuffersAndKeepsTheOldOne) {
  std::array<std::uint16_t, kDefaultCodes> a{};
  std::array<std::uint16_t, kDefaultCodes> b{};
  FedRadarFrontEnd radar(a, b);
  ASSERT_EQ(radar.configure(RadarConfig{}), RadarStatus::kOk);
  ASSERT_EQ(radar.start(), RadarStatus::kOk);
  RadarConfig big{};
  big.samples_per_chirp = 128;  // valid for the radar, twice the buffers
  big.sample_rate_hz = 500'000;
  ASSERT_EQ(validate(big), RadarStatus::kOk);
  EXPECT_EQ(radar.configure(big), RadarStatus::kInvalidConfig);
  EXPECT_EQ(radar.config().samples_per_chirp, 64U);
  EXPECT_TRUE(radar.running());
}

TEST(FedRadarFrontEnd, AFrameAndItsFaultsStayInsideTheFramesPartOfALargerBuffer) {
  constexpr std::uint16_t kGuard = 0x0ABC;
  std::vector<std::uint16_t> a(kDefaultCodes + 8U, kGuard);
  std::vector<std::uint16_t> b(kDefaultCodes + 8U, kGuard);
  FedRadarFrontEnd radar(a, b);
  ASSERT_EQ(radar.configure(RadarConfig{}), RadarStatus::kOk);
  ASSERT_EQ(radar.start(), RadarStatus::kOk);
  RadarFaults faults{};
  faults.stuck_channel = 3;  // RX2 Q: the last samples of every chirp
  faults.stuck_code = 4095;
  faults.saturated = true;
  radar.set_faults(faults);
  for (std::uint64_t t = 0; t < 2U; ++t) {  // fills both buffers
    ASSERT_EQ(radar.deliver(std::vector<std::uint16_t>(kDefaultCodes, 100), t), RadarStatus::kOk);
    RawFrame f;
    ASSERT_EQ(radar.acquire_frame(f), RadarStatus::kOk);
    ASSERT_EQ(f.codes.size(), kDefaultCodes);
    EXPECT_EQ(f.codes[0], 0U);                     // saturated to the low rail
    EXPECT_EQ(f.codes[kDefaultCodes - 1], 4095U);  // stuck
    radar.release_frame();
  }
  for (std::size_t i = kDefaultCodes; i < a.size(); ++i) {
    EXPECT_EQ(a[i], kGuard);
    EXPECT_EQ(b[i], kGuard);
  }
}

TEST(EmulatedRadarFrontEnd, OwnsBuffersForTheLargestValidGeometry) {
  auto fe = std::make_unique<EmulatedRadarFrontEnd>();
  RadarConfig largest{};
  largest.chirps_per_frame = static_cast<std::uint16_t>(kMaxChirpsPerFrame);
  largest.samples_per_chirp = static_cast<std::uint16_t>(kMaxSamplesPerChirp);
  largest.sample_rate_hz = 1'000'000;
  largest.chirp_time_us = 300;
  largest.chirp_repetition_us = 500;
  largest.frame_period_ms = 50;
  ASSERT_EQ(validate(largest), RadarStatus::kOk);
  ASSERT_EQ(frame_code_count(largest), kMaxFrameCodes);
  ASSERT_EQ(fe->configure(largest), RadarStatus::kOk);
  ASSERT_EQ(fe->start(), RadarStatus::kOk);
  ASSERT_EQ(fe->deliver(std::vector<std::uint16_t>(kMaxFrameCodes, 7), 1), RadarStatus::kOk);
  RawFrame f;
  ASSERT_EQ(fe->acquire_frame(f), RadarStatus::kOk);
  EXPECT_EQ(f.codes.size(), kMaxFrameCodes);
  EXPECT_EQ(f.codes[kMaxFrameCodes - 1], 7U);
}

}  // namespace
}  // namespace radavoid::hal::emulated
