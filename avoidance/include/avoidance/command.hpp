#pragma once
/// @file
/// What the avoidance stage hands to the flight-controller link: a velocity
/// set-point and the stick values that express it, or "no command".

#include <cstdint>

namespace radavoid::avoidance {

enum class CommandMode : std::uint8_t {
  kVelocity = 0,  ///< sticks the FC's position-hold / cruise mode reads as velocities
  kAttitude = 1,  ///< sticks the FC's angle mode reads as roll and pitch angles
};

/// Stick deflections in RC microseconds (1000..2000 nominal, 1500 centre),
/// already inside the configured limits. Throttle is never commanded here:
/// the pilot keeps it. `valid == false` means "no command": the link stops
/// streaming (after its neutral period).
struct StickCommand {
  std::uint16_t roll_us = 1500;
  std::uint16_t pitch_us = 1500;
  std::uint16_t yaw_us = 1500;
  bool valid = false;
  bool avoiding = false;  ///< an avoidance manoeuvre is active
  CommandMode mode = CommandMode::kVelocity;
  float vx_cmd_mps = 0.0F;  ///< the chosen velocity, body frame
  float vy_cmd_mps = 0.0F;
  float yaw_rate_cmd_dps = 0.0F;
  std::uint64_t timestamp_us = 0;  ///< time of the frame it was computed from
};

}  // namespace radavoid::avoidance
