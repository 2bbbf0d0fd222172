#include "avoidance/command_shaper.hpp"

#include <cmath>

#include "avoidance/command_shaper_keys.hpp"
#include "common/physics.hpp"
#include "common/portable_math.hpp"

namespace radavoid::avoidance {
namespace {

constexpr float kGravity_mps2 = 9.80665F;
constexpr float kDegPerRad = 180.0F / kPi;

bool in_range_open_lo(float v, float lo, float hi) noexcept {
  return std::isfinite(v) && v > lo && v <= hi;
}

float clampf(float v, float lo, float hi) noexcept {
  return v < lo ? lo : (v > hi ? hi : v);
}

// Heading difference wrapped to [-180, 180) degrees.
float wrap_deg(float d) noexcept {
  const float w = std::fmod(d + 180.0F, 360.0F);
  return (w < 0.0F ? w + 360.0F : w) - 180.0F;
}

}  // namespace

ShaperStatus CommandShaper::init(const ShaperConfig& c) noexcept {
  initialised_ = false;
  // Each field's own range: command_shaper_keys.hpp; here only the rules joining fields.
  const bool ok = keys::first_out_of_range(kShaperKeys, c) == nullptr &&
                  keys::first_out_of_range(kShaperLimits, c) == nullptr && c.rc_min_us < c.rc_centre_us &&
                  c.rc_centre_us < c.rc_max_us && c.stick_deadband_us < c.stick_half_range_us &&
                  c.bank_limit_deg <= c.fc_max_angle_deg && c.yaw_rate_limit_dps <= c.fc_yaw_rate_full_dps;
  if (!ok) return ShaperStatus::kInvalidConfig;
  config_ = c;
  counters_ = {};
  reset();
  initialised_ = true;
  return ShaperStatus::kOk;
}

void CommandShaper::reset() noexcept {
  roll_deg_ = 0.0F;
  pitch_deg_ = 0.0F;
  heading_ref_deg_ = 0.0F;
  heading_ref_set_ = false;
}

float CommandShaper::nose_offset_rad(float heading_deg) const noexcept {
  if (!heading_ref_set_ || !std::isfinite(heading_deg)) return 0.0F;
  return wrap_deg(heading_ref_deg_ - heading_deg) / kDegPerRad;
}

std::uint16_t CommandShaper::to_stick(float fraction) noexcept {
  // fraction of full deflection, [-1, 1]; outside is saturated. A deflection
  // inside the FC's deadband would be ignored there, so any non-zero command
  // starts just outside it.
  if (fraction > 1.0F || fraction < -1.0F) ++counters_.saturated;
  const float f = clampf(fraction, -1.0F, 1.0F);
  const float half = static_cast<float>(config_.stick_half_range_us);
  const float band = static_cast<float>(config_.stick_deadband_us);
  float deflection_us = 0.0F;
  if (f > 1e-6F) deflection_us = band + f * (half - band);
  if (f < -1e-6F) deflection_us = -band + f * (half - band);
  const float us = clampf(static_cast<float>(config_.rc_centre_us) + deflection_us,
                          static_cast<float>(config_.rc_min_us), static_cast<float>(config_.rc_max_us));
  return static_cast<std::uint16_t>(std::lround(us));
}

ShaperStatus CommandShaper::process(const ShaperInput& in, StickCommand& out) noexcept {
  out = {};
  out.mode = config_.mode;
  out.timestamp_us = in.velocity.timestamp_us;
  if (!initialised_) return ShaperStatus::kNotInitialised;
  const auto stop = [&](ShaperStatus s) {
    reset();  // nothing survives a gap: the next command starts afresh
    if (s == ShaperStatus::kNoCommand) {
      ++counters_.no_command;
    } else {
      ++counters_.invalid_input;
    }
    return s;
  };
  if (!in.velocity.valid) return stop(ShaperStatus::kNoCommand);
  const bool attitude = config_.mode == CommandMode::kAttitude;
  if (!std::isfinite(in.velocity.vx_mps) || !std::isfinite(in.velocity.vy_mps) ||
      !in_range_open_lo(in.dt_s, 0.0F, 1.0F) || (in.heading_valid && !std::isfinite(in.heading_deg)) ||
      (attitude && (!std::isfinite(in.own_velocity_mps.x) || !std::isfinite(in.own_velocity_mps.y)))) {
    return stop(ShaperStatus::kInvalidInput);
  }

  // Yaw hold: the heading at engagement is the reference. Compass heading
  // grows clockwise; a positive error needs a clockwise (negative, z up) rate.
  // While the planner asks the nose to look elsewhere (look_rad from the
  // current nose, counter-clockwise positive) that is the target instead;
  // the held heading stays the reference to come back to.
  float yaw_rate_dps = 0.0F;
  if (config_.yaw_hold && in.heading_valid) {
    if (!heading_ref_set_) {
      heading_ref_deg_ = in.heading_deg;
      heading_ref_set_ = true;
    }
    const bool look = in.velocity.look && std::isfinite(in.velocity.look_rad) &&
                      std::fabs(in.velocity.look_rad) <= 0.5F * kPi + 1e-3F;
    const float target_deg = look ? in.heading_deg - in.velocity.look_rad * kDegPerRad : heading_ref_deg_;
    const float error_deg = wrap_deg(target_deg - in.heading_deg);
    yaw_rate_dps = clampf(-config_.yaw_gain_per_s * error_deg, -config_.yaw_rate_limit_dps, config_.yaw_rate_limit_dps);
  }

  if (attitude) {
    // a = K (v_cmd - v_own); tilt = atan(a / g). Pitch nose down gives +x,
    // roll right gives -y.
    const float ax = config_.velocity_gain_per_s * (in.velocity.vx_mps - in.own_velocity_mps.x);
    const float ay = config_.velocity_gain_per_s * (in.velocity.vy_mps - in.own_velocity_mps.y);
    float pitch = repeatable::atanf(ax / kGravity_mps2) * kDegPerRad;
    float roll = repeatable::atanf(-ay / kGravity_mps2) * kDegPerRad;
    const float tilt = std::sqrt(pitch * pitch + roll * roll);
    if (tilt > config_.bank_limit_deg) {
      const float s = config_.bank_limit_deg / tilt;
      pitch *= s;
      roll *= s;
      ++counters_.saturated;
    }
    // Rate limit per axis, then the total tilt again (a per-axis step may
    // leave the disc of the bank limit).
    const float step = config_.tilt_rate_limit_dps * in.dt_s;
    pitch_deg_ = clampf(pitch, pitch_deg_ - step, pitch_deg_ + step);
    roll_deg_ = clampf(roll, roll_deg_ - step, roll_deg_ + step);
    const float limited = std::sqrt(pitch_deg_ * pitch_deg_ + roll_deg_ * roll_deg_);
    if (limited > config_.bank_limit_deg) {
      pitch_deg_ *= config_.bank_limit_deg / limited;
      roll_deg_ *= config_.bank_limit_deg / limited;
    }
    out.pitch_us = to_stick(pitch_deg_ / config_.fc_max_angle_deg);
    out.roll_us = to_stick(roll_deg_ / config_.fc_max_angle_deg);
  } else {
    out.pitch_us = to_stick(in.velocity.vx_mps / config_.fc_max_speed_mps);
    out.roll_us = to_stick(-in.velocity.vy_mps / config_.fc_max_speed_mps);
  }
  out.yaw_us = to_stick(-yaw_rate_dps / config_.fc_yaw_rate_full_dps);
  out.vx_cmd_mps = in.velocity.vx_mps;
  out.vy_cmd_mps = in.velocity.vy_mps;
  out.yaw_rate_cmd_dps = yaw_rate_dps;
  out.avoiding = in.velocity.avoiding;
  out.valid = true;
  ++counters_.commands;
  return ShaperStatus::kOk;
}

}  // namespace radavoid::avoidance
