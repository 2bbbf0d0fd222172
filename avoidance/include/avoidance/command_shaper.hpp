#pragma once
/// @file
/// Command shaping: the planner's velocity becomes stick values the flight
/// controller understands (docs/msp.md), plus yaw hold.
///  - kVelocity: stick deflection proportional to the velocity, full
///    deflection = the FC's configured maximum speed (iNav position hold /
///    cruise: nav_manual_speed), with optional deadband compensation.
///  - kAttitude: a velocity controller (acceleration = gain x velocity
///    error, tilt = atan(a / g)) giving pitch and roll angles with a bank
///    limit and a tilt-rate limit; full deflection = the FC's maximum
///    inclination in angle mode.
/// Stick conventions (AETR, Betaflight and iNav): pitch above centre = nose
/// down = accelerate forward (+x); roll above centre = roll right =
/// accelerate toward -y (body y is left); yaw above centre = yaw right
/// (clockwise seen from above), so a positive yaw_rate_cmd_dps (counter-
/// clockwise, z up) is below centre.
/// Every output is finite and inside [rc_min_us, rc_max_us]; on any invalid
/// input, or "no command" from upstream, the output is "no command" too and
/// the controller state is reset (nothing is latched).

#include <cstdint>

#include "avoidance/command.hpp"
#include "avoidance/planner.hpp"

namespace radavoid::avoidance {

/// Key names in brackets (kShaperLimits' fields have no key); each field's range:
/// command_shaper_keys.hpp, checked by init() with the rules joining fields.
struct ShaperConfig {
  CommandMode mode = CommandMode::kVelocity;  ///< [command_mode = velocity | attitude]
  std::uint16_t rc_min_us = 1000;             ///< [rc_min_us] iNav's validity floor
  std::uint16_t rc_centre_us = 1500;          ///< [rc_centre_us] rc_min < centre < rc_max
  std::uint16_t rc_max_us = 2000;             ///< [rc_max_us] iNav's validity ceiling
  std::uint16_t stick_half_range_us = 500;    ///< [rc_half_range_us] deflection at full scale
  // Velocity mode.
  float fc_max_speed_mps = 5.0F;        ///< [fc_max_speed_mps] the FC's speed at full deflection
  std::uint16_t stick_deadband_us = 0;  ///< [fc_stick_deadband_us] FC deadband (iNav pos_hold_deadband)
  // Attitude mode.
  float fc_max_angle_deg = 30.0F;     ///< [fc_max_angle_deg] the FC's inclination at full deflection
  float bank_limit_deg = 15.0F;       ///< [bank_limit_deg] total tilt commanded, at most fc_max_angle_deg
  float tilt_rate_limit_dps = 60.0F;  ///< [tilt_rate_limit_dps] per axis
  float velocity_gain_per_s = 1.0F;   ///< [velocity_gain_per_s] m/s^2 per m/s of error
  // Yaw hold (both modes).
  bool yaw_hold = true;                 ///< [yaw_hold]: hold the heading found at engagement
  float yaw_gain_per_s = 1.0F;          ///< [yaw_gain_per_s] deg/s per deg of heading error
  float yaw_rate_limit_dps = 30.0F;     ///< [yaw_rate_limit_dps] at most fc_yaw_rate_full_dps
  float fc_yaw_rate_full_dps = 200.0F;  ///< [fc_yaw_rate_full_dps] FC's yaw rate at full deflection
};

enum class [[nodiscard]] ShaperStatus : std::uint8_t{
    kOk = 0,          ///< `out` holds a valid command
    kInvalidConfig,   ///< init(): a value outside its range; the shaper stays unusable
    kNotInitialised,  ///< process() before a successful init(); out.valid = false
    kNoCommand,       ///< upstream said "no command"; out.valid = false (not an error)
    kInvalidInput,    ///< non-finite velocity, heading or own velocity, or dt outside (0, 1] s;
                      ///< out.valid = false, counted in counters().invalid_input
};

struct ShaperInput {
  VelocityCommand velocity;    ///< the planner's output
  Vec2 own_velocity_mps;       ///< measured, body frame (attitude mode's controller)
  float heading_deg = 0.0F;    ///< the FC's heading (MSP_ATTITUDE yaw: clockwise from north)
  bool heading_valid = false;  ///< false: yaw stick centred (the FC's own heading hold)
  float dt_s = 0.0F;           ///< since the previous call
};

struct ShaperCounters {
  std::uint32_t commands = 0;
  std::uint32_t no_command = 0;
  std::uint32_t invalid_input = 0;
  std::uint32_t saturated = 0;  ///< a stick or angle reached its limit
};

class CommandShaper {
 public:
  ShaperStatus init(const ShaperConfig& config) noexcept;
  ShaperStatus process(const ShaperInput& in, StickCommand& out) noexcept;
  /// Forgets the rate-limiter state and the held heading.
  void reset() noexcept;
  /// How far the nose at `heading_deg` (MSP_ATTITUDE yaw) is turned from the
  /// held heading, rad, positive to the left (counter-clockwise); 0 while no
  /// heading is held. The planner's look requests (VelocityCommand::look)
  /// turn it; the mission's line frame is the held heading's.
  [[nodiscard]] float nose_offset_rad(float heading_deg) const noexcept;
  [[nodiscard]] const ShaperCounters& counters() const noexcept { return counters_; }

 private:
  [[nodiscard]] std::uint16_t to_stick(float fraction) noexcept;

  ShaperConfig config_{};
  bool initialised_ = false;
  ShaperCounters counters_{};
  float roll_deg_ = 0.0F;   ///< last commanded, right positive
  float pitch_deg_ = 0.0F;  ///< last commanded, nose down positive
  float heading_ref_deg_ = 0.0F;
  bool heading_ref_set_ = false;
};

}  // namespace radavoid::avoidance
