#include "firmware/app/stage_guard.hpp"

#include "firmware/app/application.hpp"

namespace radavoid::fw {

bool StageGuard::detections(dsp::DetectionList& out, bool accepted) noexcept {
  if (tap_ != nullptr) tap_->detections(out);
  if (all_finite(out)) {
    if (accepted) detector_recovery_ = DetectorRecovery::kNone;
    return true;
  }
  ++health_.nonfinite_outputs;
  out.count = 0;
  // Its clutter background may hold the same values: start it afresh.
  // reset() leaves the detector as a fresh init() would (bit for bit), without
  // designing its tables again (init() with OS-CFAR: about 7.9 M instructions).
  // Non-finite again in the very next frame: the tables themselves may be
  // damaged, so init() designs them again, once.
  switch (detector_recovery_) {
    case DetectorRecovery::kNone:
      stages_.detector.reset();
      detector_recovery_ = DetectorRecovery::kReset;
      break;
    case DetectorRecovery::kReset:
      (void)stages_.detector.init(config_.detector, stages_.detector_workspace);
      detector_recovery_ = DetectorRecovery::kInit;
      break;
    case DetectorRecovery::kInit:
      break;
  }
  return false;
}

bool StageGuard::tracks(tracking::TrackList& out) noexcept {
  if (tap_ != nullptr) tap_->tracks(out);
  if (all_finite(out)) return true;
  // Its filters hold the value: every track starts again. Track ids start
  // again too, so the planner's per-id side memory would belong to other
  // obstacles: it starts afresh with them.
  ++health_.nonfinite_outputs;
  out.count = 0;
  (void)stages_.tracker.init(config_.tracker);
  stages_.planner.reset();
  return false;
}

bool StageGuard::velocity(avoidance::VelocityCommand& out) noexcept {
  if (tap_ != nullptr) tap_->velocity(out);
  if (all_finite(out)) return true;
  // Its previous command (the acceleration limit's start) holds the value:
  // reset() forgets it with the remembered sides and any sidestep, as init()
  // does, and keeps the configuration, its direction table and counters.
  ++health_.nonfinite_outputs;
  stages_.planner.reset();
  return false;
}

bool StageGuard::sticks(avoidance::StickCommand& out) noexcept {
  if (tap_ != nullptr) tap_->sticks(out);
  if (all_finite(out)) return true;
  ++health_.nonfinite_outputs;
  out = avoidance::StickCommand{};
  stages_.shaper.reset();
  return false;
}

}  // namespace radavoid::fw
