// The calibrated profile (sim/recording_profile.hpp) against the figures of
// the public Position2Go recordings (docs/simulation.md, "Calibration against
// real recordings"). The figures are facts measured on the recordings (by
// sim::frame_statistics and, independently, by a numpy analysis); the
// recordings are not in the repository: the test that reads them runs when
// RADAVOID_P2G_RECORDINGS names a directory holding them and is skipped otherwise.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include "sim/frame_statistics.hpp"
#include "sim/if_synthesizer.hpp"
#include "sim/ifx_txt.hpp"
#include "sim/recording_profile.hpp"

namespace radavoid::sim {
namespace {

// f763d0d2, the unsaturated recording (one frame).
constexpr double kRealFloorDb = 36.0;  // median cell, dB re 1 code^2
constexpr double kRealNoiseRmsCodes = 2.87;
constexpr double kRealPeakDb = 62.3;       // strongest zero-Doppler cell over the median
constexpr double kRealRidgeDb = 48.7;      // median zero-Doppler cell over the median
constexpr double kRealNearRangeDb = 46.3;  // the 0.19 m cell at zero Doppler over the median
constexpr double kRealChannelMeans[4] = {45.2, -117.9, 49.4, 73.3};
// The four saturated recordings: flat-top share per recording (mean over its frames).
constexpr double kRealFlatTopMin = 0.188;  // cb2db2dd
constexpr double kRealFlatTopMax = 0.388;  // 51a42d64
// The three static saturated ones (cb2db2dd, d8580731, 66fb6426; 51a42d64's
// scene moves, its chirps differ by 680 codes rms): ranges of their means.
constexpr double kRealSaturatedFloorDb[2] = {40.3, 42.0};
constexpr double kRealSaturatedPeakDb[2] = {70.9, 74.3};
constexpr double kRealSaturatedRidgeDb[2] = {54.9, 62.0};
// Chirp-to-chirp rms of the codes on a flat top in every chirp (the ADC's noise and quantisation).
constexpr double kRealFlatTopNoiseRmsCodes[2] = {0.52, 0.56};

// Tolerances of the calibration (what "matched" means in the docs' table).
constexpr double kLevelToleranceDb = 3.0;
constexpr double kNearRangeToleranceDb = 4.0;
constexpr double kChannelMeanToleranceCodes = 20.0;

FrameStatistics simulated(RecordingScene kind, std::size_t frames, std::uint64_t seed, int pga_gain_code = -1) {
  hal::RadarConfig radar = recording_radar_config();
  radar.pga_gain_code = pga_gain_code < 0 ? recording_pga_gain_code(kind) : static_cast<std::uint8_t>(pga_gain_code);
  IfSynthesizer synth;
  EXPECT_EQ(synth.configure(radar, recording_params(), seed), SimStatus::kOk);
  const Scene scene = recording_scene(kind);
  std::vector<std::uint16_t> codes(hal::frame_code_count(radar));
  StatisticsSummary summary;
  for (std::size_t i = 0; i < frames; ++i) {
    FrameStats fs{};
    EXPECT_EQ(synth.synthesize(scene, recording_vehicle(), static_cast<double>(i) * synth.frame_period_s(), codes, fs),
              SimStatus::kOk);
    FrameStatistics st{};
    EXPECT_TRUE(frame_statistics(codes, radar, st));
    summary.add(st);
  }
  return summary.result();
}

void expect_like_the_unsaturated_recording(const FrameStatistics& s, const char* what) {
  EXPECT_NEAR(s.map_median_db, kRealFloorDb, 1.5) << what;
  EXPECT_NEAR(s.noise_rms_codes, kRealNoiseRmsCodes, 0.5) << what;
  EXPECT_NEAR(s.peak_over_median_db, kRealPeakDb, kLevelToleranceDb) << what;
  EXPECT_NEAR(s.ridge_over_median_db, kRealRidgeDb, kLevelToleranceDb) << what;
  EXPECT_NEAR(s.near_range_over_median_db, kRealNearRangeDb, kNearRangeToleranceDb) << what;
  for (std::size_t c = 0; c < 4; ++c) {
    EXPECT_NEAR(s.channel_mean_codes[c], kRealChannelMeans[c], kChannelMeanToleranceCodes) << what << " channel " << c;
  }
  EXPECT_EQ(s.flat_top_share, 0.0) << what;
  EXPECT_EQ(s.rail_share, 0.0) << what;
}

TEST(RecordingProfile, TheUnsaturatedSceneHasTheRecordingsStatistics) {
  for (const std::uint64_t seed : {1U, 7U}) {
    const FrameStatistics s = simulated(RecordingScene::kUnsaturated, 4, seed);
    expect_like_the_unsaturated_recording(s, "simulated");
  }
}

void expect_like_the_saturated_recordings(const FrameStatistics& s, const char* what) {
  EXPECT_GE(s.flat_top_share, kRealFlatTopMin - 0.03) << what;
  EXPECT_LE(s.flat_top_share, kRealFlatTopMax) << what;
  EXPECT_EQ(s.rail_share, 0.0) << what;
  EXPECT_GE(s.map_median_db, kRealSaturatedFloorDb[0] - 1.5) << what;
  EXPECT_LE(s.map_median_db, kRealSaturatedFloorDb[1] + 1.5) << what;
  EXPECT_GE(s.peak_over_median_db, kRealSaturatedPeakDb[0] - kLevelToleranceDb) << what;
  EXPECT_LE(s.peak_over_median_db, kRealSaturatedPeakDb[1] + kLevelToleranceDb) << what;
  EXPECT_GE(s.ridge_over_median_db, kRealSaturatedRidgeDb[0] - kLevelToleranceDb) << what;
  EXPECT_LE(s.ridge_over_median_db, kRealSaturatedRidgeDb[1] + kLevelToleranceDb) << what;
  EXPECT_GE(s.flat_top_noise_rms_codes, kRealFlatTopNoiseRmsCodes[0] - 0.1) << what;
  EXPECT_LE(s.flat_top_noise_rms_codes, kRealFlatTopNoiseRmsCodes[1] + 0.1) << what;
}

// The flat tops come from the IF chain's limit (13.5 / 4050), not from a share:
// the strong reflector at 3 m puts a share inside the recordings' range on
// them at x32, more at x64, none at x8; never a rail.
TEST(RecordingProfile, TheStrongReflectorSaturatesTheChainAsTheRecordingsDo) {
  for (const std::uint64_t seed : {1U, 7U}) {
    const FrameStatistics x32 = simulated(RecordingScene::kSaturated, 4, seed);
    expect_like_the_saturated_recordings(x32, "simulated");
    EXPECT_NEAR(x32.peak_range_m, kRecordingStrongReflectorRangeM, 0.25);
    if (seed != 1U) continue;
    const FrameStatistics x64 = simulated(RecordingScene::kSaturated, 2, seed, 6);
    EXPECT_GT(x64.flat_top_share, x32.flat_top_share + 0.05);
    const FrameStatistics x8 = simulated(RecordingScene::kSaturated, 2, seed, 3);
    EXPECT_EQ(x8.flat_top_share, 0.0);
  }
}

// The statistics themselves against numbers worked out here: white noise of
// 3 codes rms per channel gives back 3 codes; a tone at a known beat
// frequency peaks at its range; codes on a flat top are counted.
TEST(FrameStatistics, MeasureKnownInputs) {
  const hal::RadarConfig radar = recording_radar_config();
  const std::size_t n = radar.samples_per_chirp;
  const std::size_t k = radar.chirps_per_frame;
  std::vector<std::uint16_t> codes(hal::frame_code_count(radar));
  std::uint64_t s = 12345;
  const auto gauss = [&s]() {  // Box-Muller on a 64-bit LCG
    const auto u = [&s]() {
      s = s * 6364136223846793005ULL + 1442695040888963407ULL;
      return (static_cast<double>(s >> 11U) + 0.5) * (1.0 / 9007199254740992.0);
    };
    return std::sqrt(-2.0 * std::log(u())) * std::cos(2.0 * std::numbers::pi * u());
  };
  StatisticsSummary noise;
  for (int f = 0; f < 8; ++f) {
    for (auto& c : codes) c = static_cast<std::uint16_t>(std::lround(2048.0 + 3.0 * gauss()));
    FrameStatistics st{};
    ASSERT_TRUE(frame_statistics(codes, radar, st));
    noise.add(st);
  }
  EXPECT_NEAR(noise.result().noise_rms_codes, 3.0, 0.15);
  EXPECT_NEAR(noise.result().ridge_over_median_db, 0.0, 1.5);
  // a static tone at 4.5 m: f_b = 2 R S / c, 300 codes
  const double slope = static_cast<double>(radar.bandwidth_hz) / (static_cast<double>(radar.chirp_time_us) * 1e-6);
  const double fb = 2.0 * 4.5 * slope / 299'792'458.0;
  for (std::size_t c = 0; c < k; ++c) {
    for (std::size_t i = 0; i < n; ++i) {
      const double ph =
          2.0 * std::numbers::pi * fb * static_cast<double>(i) / static_cast<double>(radar.sample_rate_hz);
      for (std::size_t rx = 0; rx < 2; ++rx) {
        codes[(c * 4 + 2 * rx) * n + i] =
            static_cast<std::uint16_t>(std::lround(2048.0 + 300.0 * std::cos(ph) + 3.0 * gauss()));
        codes[(c * 4 + 2 * rx + 1) * n + i] =
            static_cast<std::uint16_t>(std::lround(2048.0 + 300.0 * std::sin(ph) + 3.0 * gauss()));
      }
    }
  }
  FrameStatistics tone{};
  ASSERT_TRUE(frame_statistics(codes, radar, tone));
  EXPECT_NEAR(tone.peak_range_m, 4.5, 0.1);
  // 300 codes: (300 x 32 x 8)^2 x 2 RX over the median of 3-code noise (2 x 9 x 144 x 1.678)
  EXPECT_NEAR(tone.peak_over_median_db,
              10.0 * std::log10(2.0 * std::pow(300.0 * 32.0 * 8.0, 2) / (2.0 * 9.0 * 144.0 * 1.678)), 1.5);
  EXPECT_EQ(tone.flat_top_share, 0.0);
  // the first channel on a flat top at 14 for a fifth of its codes
  for (std::size_t c = 0; c < k; ++c) {
    for (std::size_t i = 0; i < n / 5; ++i) codes[c * 4 * n + i] = 14;
  }
  ASSERT_TRUE(frame_statistics(codes, radar, tone));
  EXPECT_NEAR(tone.flat_top_share, 0.25 * static_cast<double>(k * (n / 5)) / static_cast<double>(k * n), 1e-9);
  EXPECT_EQ(tone.flat_top_noise_rms_codes, 0.0);  // the same code in every chirp
  // 14 and 15 on alternate chirps: deviations of 0.5 from the mean 14.5, unbiased rms 0.5 sqrt(16 / 15)
  for (std::size_t c = 0; c < k; ++c) {
    for (std::size_t i = 0; i < n / 5; ++i) codes[c * 4 * n + i] = static_cast<std::uint16_t>(14 + c % 2);
  }
  ASSERT_TRUE(frame_statistics(codes, radar, tone));
  EXPECT_NEAR(tone.flat_top_noise_rms_codes, 0.5 * std::sqrt(16.0 / 15.0), 1e-9);
}

std::string recordings_dir() {
  const char* d = std::getenv("RADAVOID_P2G_RECORDINGS");
  return d == nullptr ? std::string{} : std::string(d);
}

FrameStatistics recorded(const std::string& commit, std::size_t expected_frames) {
  const std::string path = recordings_dir() + "/" + commit + ".txt";
  std::ifstream in(path, std::ios::binary);
  EXPECT_TRUE(in) << path;
  const hal::RadarConfig radar = recording_radar_config();
  IfxTxtReader reader(in);
  std::vector<std::uint16_t> codes(hal::frame_code_count(radar));
  StatisticsSummary summary;
  while (reader.read_frame(codes) == IfxTxtStatus::kOk) {
    FrameStatistics st{};
    EXPECT_TRUE(frame_statistics(codes, radar, st));
    summary.add(st);
  }
  EXPECT_EQ(summary.frames, expected_frames) << commit;
  return summary.result();
}

// The recordings themselves: their figures are the ones above (so the facts in
// this file are what the code measures on them), and the simulated profile is
// within the calibration's tolerances of them.
TEST(RecordingProfile, AgainstThePublicRecordings) {
  if (recordings_dir().empty()) {
    GTEST_SKIP() << "RADAVOID_P2G_RECORDINGS is not set: the public Position2Go recordings were not read "
                    "(docs/simulation.md, \"Real recordings\")";
  }
  const FrameStatistics real = recorded("f763d0d2", 1);
  EXPECT_NEAR(real.map_median_db, kRealFloorDb, 0.1);
  EXPECT_NEAR(real.noise_rms_codes, kRealNoiseRmsCodes, 0.02);
  EXPECT_NEAR(real.peak_over_median_db, kRealPeakDb, 0.1);
  EXPECT_NEAR(real.ridge_over_median_db, kRealRidgeDb, 0.1);
  EXPECT_NEAR(real.near_range_over_median_db, kRealNearRangeDb, 0.1);
  for (std::size_t c = 0; c < 4; ++c) EXPECT_NEAR(real.channel_mean_codes[c], kRealChannelMeans[c], 0.1) << c;
  EXPECT_EQ(real.flat_top_share, 0.0);
  expect_like_the_unsaturated_recording(real, "f763d0d2");
  const FrameStatistics sim = simulated(RecordingScene::kUnsaturated, 4, 1);
  EXPECT_NEAR(sim.peak_over_median_db, real.peak_over_median_db, kLevelToleranceDb);
  EXPECT_NEAR(sim.ridge_over_median_db, real.ridge_over_median_db, kLevelToleranceDb);
  EXPECT_NEAR(sim.map_median_db, real.map_median_db, 1.5);
  const struct {
    const char* commit;
    std::size_t frames;
    bool static_scene;
  } saturated[] = {{"cb2db2dd", 10, true}, {"51a42d64", 10, false}, {"d8580731", 5, true}, {"66fb6426", 1, true}};
  double lo = 1.0;
  double hi = 0.0;
  for (const auto& r : saturated) {
    const FrameStatistics s = recorded(r.commit, r.frames);
    EXPECT_EQ(s.rail_share, 0.0) << r.commit;
    lo = std::min(lo, s.flat_top_share);
    hi = std::max(hi, s.flat_top_share);
    if (!r.static_scene) continue;
    EXPECT_GE(s.map_median_db, kRealSaturatedFloorDb[0] - 0.1) << r.commit;
    EXPECT_LE(s.map_median_db, kRealSaturatedFloorDb[1] + 0.1) << r.commit;
    EXPECT_GE(s.peak_over_median_db, kRealSaturatedPeakDb[0] - 0.1) << r.commit;
    EXPECT_LE(s.peak_over_median_db, kRealSaturatedPeakDb[1] + 0.1) << r.commit;
    EXPECT_GE(s.ridge_over_median_db, kRealSaturatedRidgeDb[0] - 0.1) << r.commit;
    EXPECT_LE(s.ridge_over_median_db, kRealSaturatedRidgeDb[1] + 0.1) << r.commit;
    EXPECT_GE(s.flat_top_noise_rms_codes, kRealFlatTopNoiseRmsCodes[0] - 0.005) << r.commit;
    EXPECT_LE(s.flat_top_noise_rms_codes, kRealFlatTopNoiseRmsCodes[1] + 0.005) << r.commit;
    expect_like_the_saturated_recordings(s, r.commit);
  }
  EXPECT_NEAR(lo, kRealFlatTopMin, 0.001);
  EXPECT_NEAR(hi, kRealFlatTopMax, 0.001);
  const FrameStatistics sat = simulated(RecordingScene::kSaturated, 4, 1);
  EXPECT_GE(sat.flat_top_share, lo - 0.03);
  EXPECT_LE(sat.flat_top_share, hi);
}

}  // namespace
}  // namespace radavoid::sim
