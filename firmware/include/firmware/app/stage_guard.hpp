#pragma once
/// @file
/// The stage guard: each stage's output checked for non-finite values before
/// the next stage takes it, with one recovery rule per stage. The output is
/// dropped (the frame gets no command: the caller sets the fault bit) and the
/// stage that produced it starts afresh within the frame:
/// - detector: reset() (the state init() would clear, bit for bit, without
///   designing its tables again); init() once if the very next frame is
///   non-finite too (the tables themselves may be damaged); nothing more until
///   a finite accepted frame (a fault the detector's memory does not explain
///   must not cost init() per frame);
/// - tracker: init() (it only clears state); track ids start again, so the
///   planner's per-id side memory is reset() with them;
/// - planner: reset() (its previous command, the acceleration limit's start,
///   holds the value);
/// - shaper: reset().
/// Each is counted (nonfinite_outputs). The host's fault injection (StageTap)
/// sees each output before its check.

#include <cstdint>

#include "avoidance/command.hpp"
#include "avoidance/command_shaper.hpp"
#include "avoidance/planner.hpp"
#include "dsp/detection.hpp"
#include "dsp/detector.hpp"
#include "firmware/app/stage_checks.hpp"
#include "firmware/config/config.hpp"
#include "tracking/track.hpp"
#include "tracking/tracker.hpp"

namespace radavoid::fw {

struct AppHealth;

/// The stages the guard starts afresh (the application's).
struct GuardedStages {
  dsp::Detector& detector;
  dsp::DetectorWorkspace detector_workspace;
  tracking::Tracker& tracker;
  avoidance::Planner& planner;
  avoidance::CommandShaper& shaper;
};

class StageGuard {
 public:
  /// How far the detector's recovery has gone (see the file comment).
  enum class DetectorRecovery : std::uint8_t { kNone, kReset, kInit };

  /// `config`: the application's configuration in force (what a stage's
  /// init() takes again); `tap`: host fault injection, nullptr on the board.
  StageGuard(const GuardedStages& stages, const config::FirmwareConfig& config, StageTap* tap,
             AppHealth& health) noexcept
      : stages_(stages), config_(config), tap_(tap), health_(health) {}
  StageGuard(const StageGuard&) = delete;
  StageGuard& operator=(const StageGuard&) = delete;

  /// The stages were just initialised: no recovery under way.
  void start() noexcept { detector_recovery_ = DetectorRecovery::kNone; }

  /// Each returns true when the output is finite; false when it was not (the
  /// output dropped, the stage started afresh, the fault counted).
  /// `accepted`: the detector accepted the frame (a finite accepted frame
  /// ends the detector's recovery).
  [[nodiscard]] bool detections(dsp::DetectionList& out, bool accepted) noexcept;
  [[nodiscard]] bool tracks(tracking::TrackList& out) noexcept;
  [[nodiscard]] bool velocity(avoidance::VelocityCommand& out) noexcept;
  [[nodiscard]] bool sticks(avoidance::StickCommand& out) noexcept;

  [[nodiscard]] DetectorRecovery detector_recovery() const noexcept { return detector_recovery_; }

 private:
  GuardedStages stages_;
  const config::FirmwareConfig& config_;
  StageTap* tap_;
  AppHealth& health_;
  DetectorRecovery detector_recovery_ = DetectorRecovery::kNone;
};

}  // namespace radavoid::fw
