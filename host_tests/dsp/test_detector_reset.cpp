// Detector::reset(): after it, the detector behaves exactly as after a fresh
// init() with the same configuration: the same detections (every field, bit
// for bit) and the same power map on the same following frames. The frames
// come from synthetic_frame.hpp (double precision, independent of the
// detector); the reference is a second detector, freshly initialised, with
// its own (clean) workspace, while the reset one keeps a workspace full of
// an earlier, different scene.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>
#include <vector>

#include "synthetic_frame.hpp"

namespace radavoid::dsp {
namespace {

// Every field of two detection lists, floats compared as bit patterns.
void expect_same_bits(const DetectionList& a, const DetectionList& b, int frame) {
  ASSERT_EQ(a.count, b.count) << "frame " << frame;
  for (std::size_t i = 0; i < a.count; ++i) {
    const Detection& x = a.items[i];
    const Detection& y = b.items[i];
    EXPECT_EQ(std::bit_cast<std::uint32_t>(x.range_m), std::bit_cast<std::uint32_t>(y.range_m)) << frame << " " << i;
    EXPECT_EQ(std::bit_cast<std::uint32_t>(x.bearing_rad), std::bit_cast<std::uint32_t>(y.bearing_rad)) << frame;
    EXPECT_EQ(std::bit_cast<std::uint32_t>(x.radial_velocity_mps), std::bit_cast<std::uint32_t>(y.radial_velocity_mps))
        << frame;
    EXPECT_EQ(std::bit_cast<std::uint32_t>(x.snr_db), std::bit_cast<std::uint32_t>(y.snr_db)) << frame;
    EXPECT_EQ(x.range_bin, y.range_bin) << frame;
    EXPECT_EQ(x.doppler_bin, y.doppler_bin) << frame;
  }
  EXPECT_EQ(std::bit_cast<std::uint32_t>(a.stats.noise_floor_db), std::bit_cast<std::uint32_t>(b.stats.noise_floor_db))
      << frame;
  EXPECT_EQ(a.stats.clipped_samples, b.stats.clipped_samples) << frame;
  EXPECT_EQ(a.stats.overflow_events, b.stats.overflow_events) << frame;
  EXPECT_EQ(a.stats.detections_dropped, b.stats.detections_dropped) << frame;
}

bool same_map_bits(std::span<const float> a, std::span<const float> b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint32_t>(a[i]) != std::bit_cast<std::uint32_t>(b[i])) return false;
  }
  return true;
}

// What the detector saw before the reset: a strong static target where the
// later scene has none, another DC level, and one clipped (rejected) frame.
std::vector<std::vector<std::uint16_t>> history(const DetectorConfig& c) {
  std::mt19937 rng(7);
  synth::Scene s;
  s.targets = {{6.0, 0.3, 0.0, 400.0}, {9.5, -0.2, 1.2, 150.0}};
  s.noise_sigma_lsb = 4.0;
  s.dc_i = 1990.0;
  s.dc_q = 2110.0;
  std::vector<std::vector<std::uint16_t>> frames;
  for (int k = 0; k < 6; ++k) frames.push_back(synth::make_frame(c, s, rng));
  frames.push_back(std::vector<std::uint16_t>(frames.front().size(), 4095U));  // clipped: rejected
  return frames;
}

// The frames after the reset: a static target (which the clutter removal
// takes away as its background builds up) and a moving one.
std::vector<std::vector<std::uint16_t>> following(const DetectorConfig& c) {
  std::mt19937 rng(11);
  synth::Scene s;
  s.targets = {{4.2, -0.25, 0.0, 300.0}, {7.3, 0.4, -1.5, 120.0}};
  s.noise_sigma_lsb = 3.0;
  std::vector<std::vector<std::uint16_t>> frames;
  for (int k = 0; k < 5; ++k) frames.push_back(synth::make_frame(c, s, rng));
  return frames;
}

struct Case {
  const char* name;
  ClutterRemoval clutter;
  CfarKind cfar;
};

class DetectorReset : public ::testing::TestWithParam<Case> {
 protected:
  DetectorConfig config() const {
    DetectorConfig c{};
    c.clutter_removal = GetParam().clutter;
    c.clutter_alpha = 0.2F;
    c.cfar_kind = GetParam().cfar;
    return c;
  }
};

TEST_P(DetectorReset, GivesBitForBitTheOutputsOfAFreshInit) {
  const DetectorConfig c = config();
  synth::Rig used;
  ASSERT_EQ(used.init(c), DetectorStatus::kOk);
  DetectionList out;
  std::uint32_t seq = 0;
  for (const auto& f : history(c)) (void)used.detector.process(synth::view(c, f, seq++), out);
  used.detector.reset();

  synth::Rig fresh;
  ASSERT_EQ(fresh.init(c), DetectorStatus::kOk);
  int k = 0;
  for (const auto& f : following(c)) {
    DetectionList a;
    DetectionList b;
    ASSERT_EQ(used.detector.process(synth::view(c, f, seq), a), DetectorStatus::kOk);
    ASSERT_EQ(fresh.detector.process(synth::view(c, f, seq), b), DetectorStatus::kOk);
    ++seq;
    expect_same_bits(a, b, k);
    EXPECT_TRUE(same_map_bits(used.detector.power_map(), fresh.detector.power_map())) << "frame " << k;
    ++k;
  }
  EXPECT_GT(k, 0);
}

INSTANTIATE_TEST_SUITE_P(
    Configurations, DetectorReset,
    ::testing::Values(Case{"ca_no_clutter_removal", ClutterRemoval::kOff, CfarKind::kCellAveraging},
                      Case{"os_no_clutter_removal", ClutterRemoval::kOff, CfarKind::kOrderedStatistic},
                      Case{"ca_frame_mean", ClutterRemoval::kFrameMean, CfarKind::kCellAveraging},
                      Case{"ca_exponential", ClutterRemoval::kExponential, CfarKind::kCellAveraging},
                      Case{"os_exponential", ClutterRemoval::kExponential, CfarKind::kOrderedStatistic}),
    [](const ::testing::TestParamInfo<Case>& p) { return std::string(p.param.name); });

// The comparison above can fail: without reset() the exponential background
// learnt from the earlier scene changes the power map of the next frames.
TEST(DetectorResetControl, WithoutResetTheExponentialBackgroundCarriesOver) {
  DetectorConfig c{};
  c.clutter_removal = ClutterRemoval::kExponential;
  c.clutter_alpha = 0.2F;
  synth::Rig used;
  ASSERT_EQ(used.init(c), DetectorStatus::kOk);
  DetectionList out;
  std::uint32_t seq = 0;
  for (const auto& f : history(c)) (void)used.detector.process(synth::view(c, f, seq++), out);
  synth::Rig fresh;
  ASSERT_EQ(fresh.init(c), DetectorStatus::kOk);
  const auto next = following(c);
  DetectionList a;
  DetectionList b;
  ASSERT_EQ(used.detector.process(synth::view(c, next[0], seq), a), DetectorStatus::kOk);
  ASSERT_EQ(fresh.detector.process(synth::view(c, next[0], seq), b), DetectorStatus::kOk);
  EXPECT_FALSE(same_map_bits(used.detector.power_map(), fresh.detector.power_map()));
  // The first frame after a fresh start is its own background: the static
  // target at 4.2 m is removed (to the rounding of the means); with the old
  // background, alpha = 0.2 leaves 0.8 of its amplitude in the Doppler-0 cell.
  const DetectorGeometry g = used.detector.derived();
  const auto bin = static_cast<std::uint32_t>(std::lround(4.2 / g.range_bin_m));
  const std::size_t cell = static_cast<std::size_t>(bin - g.first_bin) * g.doppler_fft_points;  // Doppler bin 0
  EXPECT_GT(used.detector.power_map()[cell], 100.0F * fresh.detector.power_map()[cell]);
  for (std::size_t i = 0; i < b.count; ++i) {
    EXPECT_FALSE(b.items[i].doppler_bin == 0U && std::abs(b.items[i].range_m - 4.2F) < 0.5F) << "static target kept";
  }
}

TEST(DetectorResetControl, KeepsTheCountersAndTheConfiguration) {
  DetectorConfig c{};
  c.clutter_removal = ClutterRemoval::kExponential;
  synth::Rig rig;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  DetectionList out;
  std::uint32_t seq = 0;
  for (const auto& f : history(c)) (void)rig.detector.process(synth::view(c, f, seq++), out);
  const DetectorCounters before = rig.detector.counters();
  ASSERT_EQ(before.frames_processed, 6U);
  ASSERT_EQ(before.clipped_frames, 1U);
  const DetectorGeometry g = rig.detector.derived();
  rig.detector.reset();
  EXPECT_EQ(rig.detector.counters().frames_processed, before.frames_processed);
  EXPECT_EQ(rig.detector.counters().clipped_frames, before.clipped_frames);
  EXPECT_EQ(rig.detector.derived().range_bins, g.range_bins);
  EXPECT_EQ(rig.detector.derived().first_bin, g.first_bin);
  EXPECT_EQ(rig.detector.process(synth::view(c, following(c)[0], seq), out), DetectorStatus::kOk);
  EXPECT_EQ(rig.detector.counters().frames_processed, before.frames_processed + 1U);
}

TEST(DetectorResetControl, BeforeInitItDoesNothing) {
  Detector d;
  d.reset();
  DetectorConfig c{};
  std::mt19937 rng(3);
  synth::Scene s;
  s.noise_sigma_lsb = 3.0;
  const auto f = synth::make_frame(c, s, rng);
  DetectionList out;
  EXPECT_EQ(d.process(synth::view(c, f), out), DetectorStatus::kNotInitialised);
  EXPECT_EQ(out.count, 0U);
}

}  // namespace
}  // namespace radavoid::dsp
