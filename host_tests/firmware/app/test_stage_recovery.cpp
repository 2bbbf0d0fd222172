// The application's recovery after a non-finite value in the detections
// (the stage guard, firmware/src/app/stage_guard.cpp): the detector is started afresh, so the
// frames after the fault give exactly the detections (bit for bit) and the
// power map of a detector freshly initialised with the application's
// configuration and fed those frames only. With exponential clutter removal
// (the background is what a frame leaves behind) and OS-CFAR (whose init()
// is the expensive one). Frames from the scene simulator; the reference
// detectors have their own workspace.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <memory>
#include <vector>

#include "firmware/app/application.hpp"
#include "hal/emulated/emulated_clock.hpp"
#include "hal/emulated/emulated_radar_front_end.hpp"
#include "hal/emulated/emulated_serial_port.hpp"
#include "sim/if_synthesizer.hpp"
#include "sim/scene.hpp"

namespace radavoid::fw {
namespace {

// A NaN in the detections of the frames whose bit is set (bit k: frame k).
struct DetectionNanTap final : StageTap {
  std::uint32_t frame = 0;
  std::uint32_t nan_mask = 0;
  void detections(dsp::DetectionList& out) noexcept override {
    if (((nan_mask >> frame) & 1U) != 0U) {
      if (out.count == 0) out.count = 1;
      out.items[0].bearing_rad = NAN;
    }
    ++frame;
  }
};

// The application on the emulated HAL, fed simulator frames of `scene` one
// by one (frame k at 0.1 + 0.05 k s), with `tap` on its stages.
struct FrameRig {
  hal::emulated::EmulatedClock clock;
  std::unique_ptr<hal::emulated::EmulatedRadarFrontEnd> radar =
      std::make_unique<hal::emulated::EmulatedRadarFrontEnd>();
  hal::emulated::EmulatedSerialPort fc_port{512, 512};
  std::unique_ptr<Application> app;
  sim::IfSynthesizer synth;
  sim::Scene scene;
  sim::VehicleState vehicle;
  std::vector<std::uint16_t> codes;  // the last frame's

  explicit FrameRig(StageTap& tap)
      : app(std::make_unique<Application>(AppPorts{*radar, fc_port, nullptr, clock, nullptr, &tap})) {
    vehicle.position_m = {0.0, 0.0, 1.0};
  }
  ::testing::AssertionResult start(const config::FirmwareConfig& c, std::uint64_t seed) {
    config::ConfigError error;
    if (app->init(c, error) != AppStatus::kOk) return ::testing::AssertionFailure() << error.detail;
    if (synth.configure(radar->config(), sim::SimParams{}, seed) != sim::SimStatus::kOk) {
      return ::testing::AssertionFailure() << "the simulator refused the configuration";
    }
    codes.assign(hal::frame_code_count(radar->config()), 0);
    return ::testing::AssertionSuccess();
  }
  ::testing::AssertionResult frame(int k) {
    const double t_s = 0.1 + 0.05 * k;
    vehicle.position_m.x = vehicle.velocity_mps.x * t_s;
    clock.set_us(static_cast<std::uint64_t>(std::llround(t_s * 1e6)));
    sim::FrameStats stats;
    if (synth.synthesize(scene, vehicle, t_s, codes, stats) != sim::SimStatus::kOk) {
      return ::testing::AssertionFailure() << "frame " << k << " not synthesised";
    }
    if (radar->deliver(codes, clock.now_us()) != hal::RadarStatus::kOk) {
      return ::testing::AssertionFailure() << "frame " << k << " refused by the front end";
    }
    if (!app->step()) return ::testing::AssertionFailure() << "frame " << k << " not processed";
    return ::testing::AssertionSuccess();
  }
};

struct ReferenceDetector {
  dsp::Detector detector;
  std::vector<std::uint32_t> samples;
  std::vector<float> cells;
  explicit ReferenceDetector(const dsp::DetectorConfig& c)
      : samples(dsp::required_sample_words(c)), cells(dsp::required_cells(c)) {
    EXPECT_EQ(detector.init(c, {samples, cells}), dsp::DetectorStatus::kOk);
  }
  dsp::DetectionList process(const dsp::DetectorConfig& c, const std::vector<std::uint16_t>& codes, std::uint32_t seq) {
    dsp::DetectionList out;
    EXPECT_EQ(detector.process({codes, c.chirps_per_frame, c.samples_per_chirp, seq, 0}, out),
              dsp::DetectorStatus::kOk);
    return out;
  }
};

bool same_bits(const dsp::DetectionList& a, const dsp::DetectionList& b) {
  if (a.count != b.count) return false;
  const auto f = [](float v) { return std::bit_cast<std::uint32_t>(v); };
  for (std::size_t i = 0; i < a.count; ++i) {
    const dsp::Detection& x = a.items[i];
    const dsp::Detection& y = b.items[i];
    if (f(x.range_m) != f(y.range_m) || f(x.bearing_rad) != f(y.bearing_rad) ||
        f(x.radial_velocity_mps) != f(y.radial_velocity_mps) || f(x.snr_db) != f(y.snr_db) ||
        x.range_bin != y.range_bin || x.doppler_bin != y.doppler_bin) {
      return false;
    }
  }
  return f(a.stats.noise_floor_db) == f(b.stats.noise_floor_db) && a.stats.overflow_events == b.stats.overflow_events &&
         a.stats.clipped_samples == b.stats.clipped_samples;
}

bool same_bits(std::span<const float> a, std::span<const float> b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::bit_cast<std::uint32_t>(a[i]) != std::bit_cast<std::uint32_t>(b[i])) return false;
  }
  return true;
}

void detector_starts_afresh(dsp::CfarKind cfar) {
  constexpr int kFaultFrame = 8;
  constexpr int kFrames = 14;
  DetectionNanTap tap;
  tap.nan_mask = 1U << kFaultFrame;
  FrameRig rig(tap);
  rig.scene.poles.push_back(sim::Pole{4.0, 0.4, 0.25});
  rig.scene.poles.push_back(sim::Pole{7.0, -1.0, 0.25});
  rig.vehicle.velocity_mps = {0.4, 0.0, 0.0};
  config::FirmwareConfig c{};
  c.detector.clutter_removal = dsp::ClutterRemoval::kExponential;
  c.detector.clutter_alpha = 0.2F;
  c.detector.cfar_kind = cfar;
  ASSERT_TRUE(rig.start(c, 5));
  const auto& app = rig.app;
  const dsp::DetectorConfig dc = app->config().detector;

  ReferenceDetector continuous(dc);          // every frame: what the detector would give without a fresh start
  std::unique_ptr<ReferenceDetector> fresh;  // from the frame after the fault
  const std::vector<std::uint16_t>& codes = rig.codes;
  int compared = 0;
  int told_apart = 0;
  for (int k = 0; k < kFrames; ++k) {
    ASSERT_TRUE(rig.frame(k));
    const auto seq = static_cast<std::uint32_t>(k);
    const dsp::DetectionList cont = continuous.process(dc, codes, seq);
    if (k == kFaultFrame) {
      EXPECT_TRUE(app->last().nonfinite);
      EXPECT_EQ(app->last().detections.count, 0U);
      EXPECT_EQ(app->health().nonfinite_outputs, 1U);
      fresh = std::make_unique<ReferenceDetector>(dc);
      continue;
    }
    EXPECT_FALSE(app->last().nonfinite) << "frame " << k;
    if (k < kFaultFrame) {
      // Before the fault the application's detector is the continuous one.
      EXPECT_TRUE(same_bits(app->last().detections, cont)) << "frame " << k;
      EXPECT_TRUE(same_bits(app->detector().power_map(), continuous.detector.power_map())) << "frame " << k;
      continue;
    }
    const dsp::DetectionList ref = fresh->process(dc, codes, seq);
    EXPECT_TRUE(same_bits(app->last().detections, ref)) << "frame " << k;
    EXPECT_TRUE(same_bits(app->detector().power_map(), fresh->detector.power_map())) << "frame " << k;
    ++compared;
    // The comparison can fail: the background kept through the fault would
    // give another power map.
    if (!same_bits(app->detector().power_map(), continuous.detector.power_map())) ++told_apart;
  }
  EXPECT_EQ(compared, kFrames - kFaultFrame - 1);
  EXPECT_GT(told_apart, 0);
  EXPECT_EQ(app->health().nonfinite_outputs, 1U);
}

TEST(StageRecovery, NanInTheDetectionsStartsTheDetectorAfreshCaCfar) {
  detector_starts_afresh(dsp::CfarKind::kCellAveraging);
}
TEST(StageRecovery, NanInTheDetectionsStartsTheDetectorAfreshOsCfar) {
  detector_starts_afresh(dsp::CfarKind::kOrderedStatistic);
}

// A NaN in the very next frame after a reset: the detector's tables may be
// what is damaged, so it is initialised again (its counters start from zero,
// which reset() keeps) -- once: more non-finite frames do not cost an init()
// each, and a finite frame ends the recovery (the next NaN is a reset again).
TEST(StageRecovery, RepeatedNanEscalatesToOneInitThenWaitsForAFiniteFrame) {
  DetectionNanTap tap;
  // NaN in frames 3, 4, 5, 6, then 8.
  tap.nan_mask = (1U << 3U) | (1U << 4U) | (1U << 5U) | (1U << 6U) | (1U << 8U);
  FrameRig rig(tap);
  rig.scene.poles.push_back(sim::Pole{4.0, 0.4, 0.25});
  ASSERT_TRUE(rig.start(config::FirmwareConfig{}, 9));
  const auto& app = rig.app;
  // The detector's frame counter after each frame: it counts on through a
  // reset() and starts again at init() (which runs after that frame's process()).
  const std::uint32_t expected_frames_processed[] = {1, 2, 3, 4, 0, 1, 2, 3, 4, 5};
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(rig.frame(k));
    EXPECT_EQ(app->last().nonfinite, ((tap.nan_mask >> k) & 1U) != 0U) << "frame " << k;
    EXPECT_EQ(app->detector().counters().frames_processed, expected_frames_processed[k]) << "frame " << k;
  }
  EXPECT_EQ(app->health().nonfinite_outputs, 5U);
}

}  // namespace
}  // namespace radavoid::fw
