// Radar configuration limits (docs/position2go.md: chip and acquisition limits).
#include <gtest/gtest.h>

#include "hal/radar_front_end.hpp"

namespace radavoid::hal {
namespace {

RadarStatus with(void (*change)(RadarConfig&)) {
  RadarConfig c{};
  change(c);
  return validate(c);
}

TEST(RadarConfig, DefaultsAreTheStockFirmwareFrameAndValid) {
  const RadarConfig c{};
  EXPECT_EQ(c.chirps_per_frame, 16);
  EXPECT_EQ(c.samples_per_chirp, 64);
  EXPECT_EQ(c.start_frequency_hz, 24'025'000'000ULL);
  EXPECT_EQ(c.bandwidth_hz, 200'000'000U);
  EXPECT_EQ(validate(c), RadarStatus::kOk);
  EXPECT_EQ(frame_code_count(c), 16U * 64U * 4U);
}

TEST(RadarConfig, GeometryMustBePowersOfTwoInsideCapacities) {
  EXPECT_EQ(with([](RadarConfig& c) { c.chirps_per_frame = 4; }), RadarStatus::kInvalidConfig);
  EXPECT_EQ(with([](RadarConfig& c) { c.chirps_per_frame = 24; }), RadarStatus::kInvalidConfig);
  EXPECT_EQ(with([](RadarConfig& c) { c.chirps_per_frame = 128; }), RadarStatus::kInvalidConfig);
  EXPECT_EQ(with([](RadarConfig& c) { c.samples_per_chirp = 16; }), RadarStatus::kInvalidConfig);
  EXPECT_EQ(with([](RadarConfig& c) { c.samples_per_chirp = 96; }), RadarStatus::kInvalidConfig);
  EXPECT_EQ(with([](RadarConfig& c) { c.samples_per_chirp = 512; }), RadarStatus::kInvalidConfig);
  EXPECT_EQ(with([](RadarConfig& c) {
              c.chirps_per_frame = 64;
              c.frame_period_ms = 32;
            }),
            RadarStatus::kOk);
  EXPECT_EQ(with([](RadarConfig& c) {
              c.samples_per_chirp = 256;
              c.sample_rate_hz = 1'000'000;
            }),
            RadarStatus::kOk);
}

TEST(RadarConfig, SamplesMustFitInsideTheUpChirp) {
  // 128 samples at 213 333 Hz span 595 us: longer than a 300 us chirp.
  EXPECT_EQ(with([](RadarConfig& c) { c.samples_per_chirp = 128; }), RadarStatus::kInvalidConfig);
  // 128 samples at 426 667 Hz span 297.7 us.
  EXPECT_EQ(with([](RadarConfig& c) {
              c.samples_per_chirp = 128;
              c.sample_rate_hz = 426'667;
            }),
            RadarStatus::kOk);
}

TEST(RadarConfig, TimingLimits) {
  EXPECT_EQ(with([](RadarConfig& c) { c.sample_rate_hz = 1'500'001; }), RadarStatus::kInvalidConfig);
  // 64 samples need (64 - 1) / 213 333 Hz = 295.3 us: a 295 us chirp is too short.
  EXPECT_EQ(with([](RadarConfig& c) {
              c.chirp_time_us = 295;
              c.chirp_repetition_us = 500;
            }),
            RadarStatus::kInvalidConfig);
  EXPECT_EQ(with([](RadarConfig& c) { c.chirp_time_us = 296; }), RadarStatus::kOk);
  EXPECT_EQ(with([](RadarConfig& c) { c.chirp_time_us = 49; }), RadarStatus::kInvalidConfig);
  EXPECT_EQ(with([](RadarConfig& c) { c.chirp_time_us = 3001; }), RadarStatus::kInvalidConfig);
  // Ramp down (100 us) and settle (100 us) must fit between up-chirps.
  EXPECT_EQ(with([](RadarConfig& c) { c.chirp_repetition_us = 499; }), RadarStatus::kInvalidConfig);
  // 16 chirps x 500 us = 8 ms must fit in the frame period.
  EXPECT_EQ(with([](RadarConfig& c) { c.frame_period_ms = 7; }), RadarStatus::kInvalidConfig);
  EXPECT_EQ(with([](RadarConfig& c) { c.frame_period_ms = 8; }), RadarStatus::kOk);
}

TEST(RadarConfig, RampStaysInsideTheIsmBand) {
  EXPECT_EQ(with([](RadarConfig& c) { c.start_frequency_hz = 24'024'999'999ULL; }), RadarStatus::kInvalidConfig);
  EXPECT_EQ(with([](RadarConfig& c) { c.start_frequency_hz = 24'025'000'001ULL; }), RadarStatus::kInvalidConfig);
  EXPECT_EQ(with([](RadarConfig& c) {
              c.start_frequency_hz = 24'100'000'000ULL;
              c.bandwidth_hz = 125'000'000;
            }),
            RadarStatus::kOk);
  EXPECT_EQ(with([](RadarConfig& c) { c.bandwidth_hz = 999'999; }), RadarStatus::kInvalidConfig);
  EXPECT_EQ(with([](RadarConfig& c) { c.pga_gain_code = 8; }), RadarStatus::kInvalidConfig);
}

}  // namespace
}  // namespace radavoid::hal
