#pragma once
/// @file
/// The tracker's output: every live track, body frame of the radar
/// (x forward, y left, metres; docs/interfaces.md tracks.csv).

#include <array>
#include <cstdint>

#include "common/capacities.hpp"

namespace radavoid::tracking {

enum class TrackState : std::uint8_t {
  kTentative = 0,  ///< born from an unassigned detection, not yet trusted
  kConfirmed = 1,  ///< position covariance fell below the confirmation threshold
};

struct Track {
  std::uint16_t id = 0;  ///< unique, not reused soon
  TrackState state = TrackState::kTentative;
  float x_m = 0.0F;  ///< position, body frame
  float y_m = 0.0F;
  float vx_mps = 0.0F;  ///< velocity relative to the vehicle, body frame
  float vy_mps = 0.0F;
  float vx_abs_mps = 0.0F;  ///< the obstacle's own velocity (ego-motion removed), body axes
  float vy_abs_mps = 0.0F;
  float pos_cov_m2[2][2] = {{0.0F, 0.0F}, {0.0F, 0.0F}};     ///< position covariance (x, y)
  float vel_cov_m2ps2[2][2] = {{0.0F, 0.0F}, {0.0F, 0.0F}};  ///< relative-velocity covariance
  std::uint32_t age_frames = 0;                              ///< frames since birth
  std::uint32_t misses = 0;                                  ///< consecutive frames without an associated detection
  // Added by the tracker (issue 5); existing fields keep their meaning.
  bool abs_velocity_valid = false;  ///< vx_abs/vy_abs are over-ground (false: ego motion unknown this frame)
};

struct TrackList {
  std::array<Track, kMaxTracks> items{};
  std::uint8_t count = 0;
  std::uint64_t timestamp_us = 0;
};

}  // namespace radavoid::tracking
