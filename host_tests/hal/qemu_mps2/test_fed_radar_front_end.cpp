// FedRadarFrontEnd: the QEMU images' radar front end keeps the acquisition's
// contract (hal/radar_front_end.hpp): double buffering, the held frame never
// overwritten, overruns counted, bad frames refused, geometries beyond the
// caller's buffers refused.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "hal/qemu_mps2/fed_radar_front_end.hpp"

namespace radavoid::hal::qemu_mps2 {
namespace {

constexpr std::size_t kCodes = 16U * 64U * kNumAdcChannels;  // the default geometry

struct Rig {
  std::array<std::uint16_t, kCodes> a{};
  std::array<std::uint16_t, kCodes> b{};
  FedRadarFrontEnd radar{a, b};
  Rig() {
    EXPECT_EQ(radar.configure(RadarConfig{}), RadarStatus::kOk);
    EXPECT_EQ(radar.start(), RadarStatus::kOk);
  }
  static std::vector<std::uint16_t> frame(std::uint16_t value) { return std::vector<std::uint16_t>(kCodes, value); }
};

TEST(FedRadarFrontEnd, DeliversTheFrameWithItsGeometrySequenceAndTime) {
  Rig r;
  ASSERT_EQ(r.radar.deliver(Rig::frame(100), 50'000), RadarStatus::kOk);
  RawFrame f;
  ASSERT_EQ(r.radar.acquire_frame(f), RadarStatus::kOk);
  EXPECT_EQ(f.codes.size(), kCodes);
  EXPECT_EQ(f.codes[kCodes - 1], 100U);
  EXPECT_EQ(f.chirps_per_frame, 16U);
  EXPECT_EQ(f.samples_per_chirp, 64U);
  EXPECT_EQ(f.sequence, 0U);
  EXPECT_EQ(f.timestamp_us, 50'000U);
  EXPECT_EQ(r.radar.acquire_frame(f), RadarStatus::kNoFrame);
}

TEST(FedRadarFrontEnd, TheHeldFrameIsNeverOverwritten) {
  Rig r;
  ASSERT_EQ(r.radar.deliver(Rig::frame(1), 1), RadarStatus::kOk);
  RawFrame held;
  ASSERT_EQ(r.radar.acquire_frame(held), RadarStatus::kOk);
  // Three more while the first is held: each lands in the other buffer.
  for (std::uint16_t v = 2; v <= 4; ++v) ASSERT_EQ(r.radar.deliver(Rig::frame(v), v), RadarStatus::kOk);
  EXPECT_EQ(held.codes[0], 1U);
  EXPECT_EQ(held.codes[kCodes - 1], 1U);
  EXPECT_EQ(r.radar.health().overruns, 2U);  // frames 2 and 3 were replaced before being taken
  r.radar.release_frame();
  RawFrame next;
  ASSERT_EQ(r.radar.acquire_frame(next), RadarStatus::kOk);
  EXPECT_EQ(next.codes[0], 4U);
  EXPECT_EQ(next.sequence, 3U);
  EXPECT_EQ(r.radar.health().frames_delivered, 4U);
}

TEST(FedRadarFrontEnd, RefusesWrongSizesAndCodesAbove12Bits) {
  Rig r;
  EXPECT_EQ(r.radar.deliver(std::vector<std::uint16_t>(kCodes - 1, 0), 1), RadarStatus::kInvalidConfig);
  auto bad = Rig::frame(2048);
  bad[17] = 4096;
  EXPECT_EQ(r.radar.deliver(bad, 1), RadarStatus::kInvalidConfig);
  RawFrame f;
  EXPECT_EQ(r.radar.acquire_frame(f), RadarStatus::kNoFrame);
  EXPECT_EQ(r.radar.health().frames_delivered, 0U);
}

TEST(FedRadarFrontEnd, RefusesAGeometryLargerThanItsBuffersAndKeepsTheOldOne) {
  Rig r;
  RadarConfig big{};
  big.samples_per_chirp = 128;  // valid for the radar, twice the buffers
  big.sample_rate_hz = 500'000;
  ASSERT_EQ(validate(big), RadarStatus::kOk);
  EXPECT_EQ(r.radar.configure(big), RadarStatus::kInvalidConfig);
  EXPECT_EQ(r.radar.config().samples_per_chirp, 64U);
  EXPECT_TRUE(r.radar.running());
}

TEST(FedRadarFrontEnd, NothingIsDeliveredBeforeStart) {
  std::array<std::uint16_t, kCodes> a{};
  std::array<std::uint16_t, kCodes> b{};
  FedRadarFrontEnd radar(a, b);
  EXPECT_EQ(radar.start(), RadarStatus::kNotConfigured);
  EXPECT_EQ(radar.deliver(std::vector<std::uint16_t>(kCodes, 0), 1), RadarStatus::kNotConfigured);
}

}  // namespace
}  // namespace radavoid::hal::qemu_mps2
