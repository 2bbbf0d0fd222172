// StageGuard (firmware/app/stage_guard.hpp): each stage's output checked for
// non-finite values, one recovery rule per stage, the fault injection seen
// before the check.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "firmware/app/application.hpp"
#include "firmware/app/stage_guard.hpp"

namespace radavoid::fw {
namespace {

// Puts a NaN into the stage outputs it is armed for.
struct NanTap final : StageTap {
  bool detections_nan = false;
  bool tracks_nan = false;
  bool velocity_nan = false;
  bool sticks_nan = false;
  int calls = 0;
  void detections(dsp::DetectionList& out) noexcept override {
    ++calls;
    if (detections_nan) {
      out.count = 1;
      out.items[0].range_m = NAN;
    }
  }
  void tracks(tracking::TrackList& out) noexcept override {
    ++calls;
    if (tracks_nan) {
      out.count = 1;
      out.items[0].vx_mps = INFINITY;
    }
  }
  void velocity(avoidance::VelocityCommand& out) noexcept override {
    ++calls;
    if (velocity_nan) out.vy_mps = NAN;
  }
  void sticks(avoidance::StickCommand& out) noexcept override {
    ++calls;
    if (sticks_nan) out.yaw_rate_cmd_dps = NAN;
  }
};

struct GuardRig {
  config::FirmwareConfig config = config::FirmwareConfig{}.derived();
  AppHealth health;
  std::vector<std::uint32_t> samples = std::vector<std::uint32_t>(dsp::required_sample_words(config.detector));
  std::vector<float> cells = std::vector<float>(dsp::required_cells(config.detector));
  dsp::Detector detector;
  tracking::Tracker tracker;
  avoidance::Planner planner;
  avoidance::CommandShaper shaper;
  NanTap tap;
  StageGuard guard{{detector, {samples, cells}, tracker, planner, shaper}, config, &tap, health};
  std::vector<std::uint16_t> codes;

  GuardRig() {
    EXPECT_EQ(detector.init(config.detector, {samples, cells}), dsp::DetectorStatus::kOk);
    EXPECT_EQ(tracker.init(config.tracker), tracking::TrackerStatus::kOk);
    EXPECT_EQ(planner.init(config.planner), avoidance::PlannerStatus::kOk);
    EXPECT_EQ(shaper.init(config.shaper), avoidance::ShaperStatus::kOk);
    guard.start();
    // A noisy frame the detector accepts.
    codes.resize(hal::frame_code_count(config.radar));
    std::uint32_t x = 1;
    for (auto& c : codes) {
      x = x * 1664525U + 1013904223U;
      c = static_cast<std::uint16_t>(2048U + (x >> 28U));
    }
  }
  void run_detector(std::uint32_t sequence) {
    dsp::DetectionList out;
    const dsp::FrameView view{codes, config.radar.chirps_per_frame, config.radar.samples_per_chirp, sequence,
                              100'000ULL + 50'000ULL * sequence};
    ASSERT_EQ(detector.process(view, out), dsp::DetectorStatus::kOk);
  }
};

TEST(StageGuard, FiniteOutputsPassUnchanged) {
  GuardRig r;
  dsp::DetectionList d{};
  d.count = 1;
  d.items[0].range_m = 3.0F;
  EXPECT_TRUE(r.guard.detections(d, true));
  EXPECT_EQ(d.count, 1U);
  tracking::TrackList t{};
  EXPECT_TRUE(r.guard.tracks(t));
  avoidance::VelocityCommand v{};
  v.vx_mps = 0.8F;
  v.min_ttc_s = INFINITY;  // allowed to be infinite
  EXPECT_TRUE(r.guard.velocity(v));
  avoidance::StickCommand s{};
  s.valid = true;
  s.vx_cmd_mps = 0.8F;
  EXPECT_TRUE(r.guard.sticks(s));
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(r.tap.calls, 4);  // the tap saw every output
  EXPECT_EQ(r.health.nonfinite_outputs, 0U);
}

TEST(StageGuard, DetectorResetFirstThenInitOnceThenNothingUntilAFiniteAcceptedFrame) {
  GuardRig r;
  r.run_detector(0);
  r.run_detector(1);
  ASSERT_EQ(r.detector.counters().frames_processed, 2U);
  r.tap.detections_nan = true;
  dsp::DetectionList d{};
  EXPECT_FALSE(r.guard.detections(d, true));
  EXPECT_EQ(d.count, 0U);
  EXPECT_EQ(r.guard.detector_recovery(), StageGuard::DetectorRecovery::kReset);
  EXPECT_EQ(r.detector.counters().frames_processed, 2U);  // reset(): the counters stay
  r.run_detector(2);
  EXPECT_FALSE(r.guard.detections(d, true));  // the very next frame again: init()
  EXPECT_EQ(r.guard.detector_recovery(), StageGuard::DetectorRecovery::kInit);
  EXPECT_EQ(r.detector.counters().frames_processed, 0U);  // init(): counters since then
  r.run_detector(3);
  EXPECT_FALSE(r.guard.detections(d, true));  // and again: nothing more
  EXPECT_EQ(r.guard.detector_recovery(), StageGuard::DetectorRecovery::kInit);
  EXPECT_EQ(r.detector.counters().frames_processed, 1U);
  EXPECT_EQ(r.health.nonfinite_outputs, 3U);
  r.tap.detections_nan = false;
  EXPECT_TRUE(r.guard.detections(d, false));  // finite but rejected: the recovery stays
  EXPECT_EQ(r.guard.detector_recovery(), StageGuard::DetectorRecovery::kInit);
  EXPECT_TRUE(r.guard.detections(d, true));
  EXPECT_EQ(r.guard.detector_recovery(), StageGuard::DetectorRecovery::kNone);
  r.tap.detections_nan = true;
  EXPECT_FALSE(r.guard.detections(d, true));  // a new fault: reset() first again
  EXPECT_EQ(r.guard.detector_recovery(), StageGuard::DetectorRecovery::kReset);
}

TEST(StageGuard, NonFiniteTracksRestartTheTracker) {
  GuardRig r;
  dsp::DetectionList d{};
  d.count = 1;
  d.items[0] = dsp::Detection{3.0F, 0.1F, -0.5F, 20.0F, 10, 3};
  tracking::TrackList t{};
  for (std::uint32_t k = 0; k < 3; ++k) {
    d.timestamp_us = 100'000ULL + 50'000ULL * k;
    ASSERT_EQ(r.tracker.process(d, tracking::EgoMotion{}, t), tracking::TrackerStatus::kOk);
  }
  ASSERT_GT(r.tracker.track_count(), 0U);
  r.tap.tracks_nan = true;
  EXPECT_FALSE(r.guard.tracks(t));
  EXPECT_EQ(t.count, 0U);
  EXPECT_EQ(r.tracker.track_count(), 0U);
  EXPECT_EQ(r.tracker.counters().frames, 0U);  // init() again
  EXPECT_EQ(r.health.nonfinite_outputs, 1U);
}

TEST(StageGuard, NonFiniteVelocityOrSticksAreCountedAndTheSticksCleared) {
  GuardRig r;
  r.tap.velocity_nan = true;
  avoidance::VelocityCommand v{};
  EXPECT_FALSE(r.guard.velocity(v));
  r.tap.sticks_nan = true;
  avoidance::StickCommand s{};
  s.valid = true;
  s.vx_cmd_mps = 0.8F;
  EXPECT_FALSE(r.guard.sticks(s));
  EXPECT_FALSE(s.valid);
  EXPECT_EQ(s.vx_cmd_mps, 0.0F);
  EXPECT_EQ(r.health.nonfinite_outputs, 2U);
}

}  // namespace
}  // namespace radavoid::fw
