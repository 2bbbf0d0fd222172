#pragma once
/// @file
/// Checks the application makes on what the front end and each stage hand
/// over, beyond each stage's own input checks: a stuck ADC channel (which
/// passes the detector's code checks: its codes are valid, just constant)
/// and non-finite values in a stage's output (a NaN must never reach the
/// planner, the shaper or the flight controller).
///
/// Also the hook the host uses to inject a stage fault (StageTap): it sees
/// each stage's output before these checks. Nothing on the board sets it.

#include <cstdint>

#include "avoidance/command.hpp"
#include "avoidance/planner.hpp"
#include "dsp/detection.hpp"
#include "hal/radar_front_end.hpp"
#include "tracking/track.hpp"

namespace radavoid::fw {

/// No channel stuck.
inline constexpr std::int8_t kNoStuckChannel = -1;

/// The first ADC channel (0..3 = RX1 I, RX1 Q, RX2 I, RX2 Q) whose code is
/// the same in every sample of every chirp of `frame`, or kNoStuckChannel.
/// A live channel has at least the ADC's own noise, so its codes differ
/// within a few samples: the scan stops at the first difference (a few
/// instructions per channel on a healthy frame, one pass over a stuck one).
/// A frame of the wrong size for its geometry gives kNoStuckChannel (the
/// detector rejects it).
[[nodiscard]] std::int8_t stuck_adc_channel(const hal::RawFrame& frame) noexcept;

/// True when every float of every detection is finite.
[[nodiscard]] bool all_finite(const dsp::DetectionList& detections) noexcept;
/// True when every state, velocity and covariance value of every track is finite.
[[nodiscard]] bool all_finite(const tracking::TrackList& tracks) noexcept;
/// True when the velocity command's components are finite (min_ttc_s may be +inf).
[[nodiscard]] bool all_finite(const avoidance::VelocityCommand& command) noexcept;
/// True when the stick command's velocity and yaw-rate fields are finite.
[[nodiscard]] bool all_finite(const avoidance::StickCommand& command) noexcept;

/// Host-only fault injection: called with each stage's output, before the
/// application checks it, so a test or the soak run can make a stage produce
/// a non-finite value. The default does nothing.
class StageTap {
 public:
  StageTap() = default;
  StageTap(const StageTap&) = delete;
  StageTap& operator=(const StageTap&) = delete;
  virtual void detections(dsp::DetectionList& /*out*/) noexcept {}
  virtual void tracks(tracking::TrackList& /*out*/) noexcept {}
  virtual void velocity(avoidance::VelocityCommand& /*out*/) noexcept {}
  virtual void sticks(avoidance::StickCommand& /*out*/) noexcept {}

 protected:
  ~StageTap() = default;
};

}  // namespace radavoid::fw
