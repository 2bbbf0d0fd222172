#include "firmware/app/own_motion.hpp"

#include <cmath>

#include "common/portable_math.hpp"
#include "firmware/app/application.hpp"

namespace radavoid::fw {
namespace {

constexpr float kDegToRad = 0.017453292519943295F;
/// The FC's heading (and its GPS velocity) are used while younger than this.
constexpr std::uint64_t kHeadingFresh_us = 500'000U;
constexpr std::uint64_t kFcVelocityFresh_us = 500'000U;
/// 1-sigma of the FC's heading, rad (about 3 degrees: a compass in a frame).
constexpr float kHeadingSigma_rad = 0.05F;
/// Acceleration that ages a velocity measurement: sigma grows by this times its age.
constexpr float kAgingAcceleration_mps2 = 1.0F;
/// The FC's altitude (the radar's height above the floor for the static returns) is used while younger than this.
constexpr std::uint64_t kAltitudeFresh_us = 1'000'000U;
/// Below this altitude the height is taken as unknown (on the ground, or a baro's offset), m.
constexpr float kMinFloorHeight_m = 0.2F;
/// The pilot's start from the FC's tilt: standard gravity, and tilts beyond this taken as no velocity-mode flight.
constexpr float kGravity_mps2 = 9.80665F;
constexpr float kMaxTilt_rad = 0.7853982F;  // 45 degrees

/// Heading difference b - a in degrees, wrapped to (-180, 180].
float heading_delta_deg(float a, float b) noexcept {
  float d = b - a;
  while (d > 180.0F) d -= 360.0F;
  while (d <= -180.0F) d += 360.0F;
  return d;
}

}  // namespace

avoidance::Vec2 OwnMotion::finite_velocity_mps() const noexcept {
  return std::isfinite(velocity_mps_.x) && std::isfinite(velocity_mps_.y) ? velocity_mps_ : avoidance::Vec2{};
}

float OwnMotion::frame_interval_s(std::uint64_t timestamp_us) noexcept {
  const float dt_s = last_frame_time_us_ != 0 && timestamp_us > last_frame_time_us_
                         ? static_cast<float>(timestamp_us - last_frame_time_us_) * 1e-6F
                         : static_cast<float>(config_.radar.frame_period_ms) * 1e-3F;
  if (last_frame_time_us_ != 0 && timestamp_us > last_frame_time_us_) {
    // Frames that never arrived: the gap in whole frame periods, less one.
    const std::uint64_t period_us = config_.radar.frame_period_ms * 1000ULL;
    const std::uint64_t gap_us = timestamp_us - last_frame_time_us_;
    if (2U * gap_us > 3U * period_us) {
      const std::uint64_t missed = (gap_us + period_us / 2U) / period_us - 1U;
      health_.frames_missed += static_cast<std::uint32_t>(missed > 1000000U ? 1000000U : missed);
    }
  }
  last_frame_time_us_ = timestamp_us;
  return dt_s;
}

bool OwnMotion::fc_velocity(const msp::Telemetry& fc, std::uint64_t timestamp_us, avoidance::Vec2& v_mps,
                            float& sigma_mps) noexcept {
  const bool gps_fresh = fc.gps_us != 0 && timestamp_us >= fc.gps_us && timestamp_us - fc.gps_us < kFcVelocityFresh_us;
  const bool heading_fresh =
      fc.attitude_us != 0 && timestamp_us >= fc.attitude_us && timestamp_us - fc.attitude_us < kHeadingFresh_us;
  const msp::GpsSolution& g = fc.gps;
  if (!gps_fresh || !heading_fresh || g.fix == 0U || g.satellites < kMinGpsSatellites ||
      !std::isfinite(g.ground_speed_mps) || !std::isfinite(fc.attitude.yaw_deg)) {
    return false;
  }
  // Course and heading both clockwise from north: the course relative to the
  // nose, clockwise; body y is positive to the left.
  const float rel_rad = heading_delta_deg(fc.attitude.yaw_deg, g.course_deg) * kDegToRad;
  v_mps = {g.ground_speed_mps * std::cos(rel_rad), -g.ground_speed_mps * std::sin(rel_rad)};
  const float age_s = static_cast<float>(timestamp_us - fc.gps_us) * 1e-6F;
  sigma_mps = kGpsVelocitySigma_mps * std::fmax(1.0F, g.dop) + g.ground_speed_mps * kHeadingSigma_rad +
              kAgingAcceleration_mps2 * age_s;
  return true;
}

bool OwnMotion::pilot_setpoint(const msp::Telemetry& fc, std::uint64_t timestamp_us,
                               avoidance::Vec2& v_mps) const noexcept {
  const avoidance::ShaperConfig& sh = config_.shaper;
  if (!config_.app.own_velocity_pilot || sh.mode != avoidance::CommandMode::kVelocity) return false;
  if (fc.fc_rc_us == 0 || timestamp_us < fc.fc_rc_us || timestamp_us - fc.fc_rc_us >= kPilotSticksFresh_us ||
      fc.fc_rc.count < 3U) {
    return false;
  }
  // The shaper's mapping inverted: a deflection inside the FC's deadband asks
  // for nothing, beyond it (d - band) / (half - band) of fc_max_speed_mps.
  const float half = static_cast<float>(sh.stick_half_range_us);
  const float band = static_cast<float>(sh.stick_deadband_us);
  const auto fraction = [&](std::uint16_t us) {
    const float d = static_cast<float>(us) - static_cast<float>(sh.rc_centre_us);
    const float beyond = std::fabs(d) - band;
    if (!(beyond > 0.0F) || !(half > band)) return 0.0F;
    const float f = std::fmin(1.0F, beyond / (half - band));
    return d > 0.0F ? f : -f;
  };
  // MSP_RC in the FC's internal order: roll (above centre: right, -y), pitch (above centre: forward).
  v_mps = {fraction(fc.fc_rc.us[1]) * sh.fc_max_speed_mps, -fraction(fc.fc_rc.us[0]) * sh.fc_max_speed_mps};
  return true;
}

avoidance::Vec2 OwnMotion::pilot_start_mps(const msp::Telemetry& fc, std::uint64_t timestamp_us,
                                           avoidance::Vec2 setpoint_mps) const noexcept {
  const bool attitude_fresh =
      fc.attitude_us != 0 && timestamp_us >= fc.attitude_us && timestamp_us - fc.attitude_us < kHeadingFresh_us;
  const float pitch_rad = fc.attitude.pitch_deg * kDegToRad;
  const float roll_rad = fc.attitude.roll_deg * kDegToRad;
  if (!attitude_fresh || !(std::fabs(pitch_rad) < kMaxTilt_rad) || !(std::fabs(roll_rad) < kMaxTilt_rad)) {
    return setpoint_mps;
  }
  // MSP pitch positive nose up (nose down accelerates forward), roll positive right wing down (to the right,
  // body -y).
  const float tau = config_.app.fc_velocity_lag_s;
  // tan = sin / cos from the project's own sin/cos (the C library's tanf differs in the last bit between
  // glibc and newlib; cos > 0.7 inside kMaxTilt_rad).
  float sin_pitch = 0.0F;
  float cos_pitch = 1.0F;
  float sin_roll = 0.0F;
  float cos_roll = 1.0F;
  repeatable::sincosf(pitch_rad, sin_pitch, cos_pitch);
  repeatable::sincosf(roll_rad, sin_roll, cos_roll);
  const avoidance::Vec2 accel_mps2{-kGravity_mps2 * sin_pitch / cos_pitch, -kGravity_mps2 * sin_roll / cos_roll};
  const avoidance::Vec2 v{setpoint_mps.x - tau * accel_mps2.x, setpoint_mps.y - tau * accel_mps2.y};
  return std::isfinite(v.x) && std::isfinite(v.y) ? v : setpoint_mps;
}

float OwnMotion::follow_lag(avoidance::Vec2 target_mps, float dt_s, float dpsi_rad) noexcept {
  // The FC's velocity loop: a first order lag of fc_velocity_lag_s from the
  // last velocity, however it was measured, held over ground (the FC's
  // set-point is the body command turned with the nose). In the body frame,
  // turning at w = dpsi / dt (counter-clockwise positive), with v as the
  // complex number vx + i vy and the command c:
  //   dv/dt = (c - v) / tau - i w v,
  //   v(dt) = v_inf + (v(0) - v_inf) exp(-dt / tau) exp(-i dpsi),  v_inf = c / (1 + i w tau):
  // what the velocity kept from before turns the other way in the body frame,
  // and in a steady turn the velocity trails the command by atan(w tau).
  // exp(-dt / tau) is taken as its first order, 1 - alpha (the step of the
  // model without a turn). What the lag state started from is forgotten as
  // (1 - alpha) per step.
  const float alpha = std::fmin(1.0F, dt_s / config_.app.fc_velocity_lag_s);
  const float keep = 1.0F - alpha;
  const float wt = dt_s > 0.0F ? dpsi_rad / dt_s * config_.app.fc_velocity_lag_s : 0.0F;  // w tau
  const float inv = 1.0F / (1.0F + wt * wt);
  const avoidance::Vec2 v_inf{(target_mps.x + wt * target_mps.y) * inv, (target_mps.y - wt * target_mps.x) * inv};
  const float c = std::cos(dpsi_rad);
  const float s = std::sin(dpsi_rad);
  const float rx = velocity_mps_.x - v_inf.x;
  const float ry = velocity_mps_.y - v_inf.y;
  velocity_mps_.x = v_inf.x + keep * (c * rx + s * ry);
  velocity_mps_.y = v_inf.y + keep * (-s * rx + c * ry);
  lag_start_var_m2ps2_ *= keep * keep;
  // With own_velocity_pilot off, the model's own sigma alone (as before the key).
  if (!config_.app.own_velocity_pilot) return kCommandedVelocitySigma_mps;
  return std::sqrt(kCommandedVelocitySigma_mps * kCommandedVelocitySigma_mps + lag_start_var_m2ps2_);
}

void OwnMotion::fuse_static_returns(const dsp::DetectionList& detections, const msp::Telemetry& fc,
                                    std::uint64_t timestamp_us, float dt_s, const tracking::WorldView* world,
                                    VelocitySource& source, float& sigma_mps, std::uint8_t& returns) noexcept {
  const bool model = source == VelocitySource::kCommand || source == VelocitySource::kPilot;
  if (model && !config_.ego.fuse_with_model) return;
  tracking::EgoVelocityPrior prior;
  // Without the FC or a model, the prior is weak: two returns apart in bearing (one may be a mover's).
  if (source == VelocitySource::kNone) prior.min_returns = 2;
  const avoidance::Vec2 v = finite_velocity_mps();
  prior.vx_mps = v.x;
  prior.vy_mps = v.y;
  const float s = source == VelocitySource::kNone ? kUnknownVelocitySigma_mps : sigma_mps;
  prior.cov_m2ps2[0][0] = prior.cov_m2ps2[1][1] = s * s;
  prior.cov_m2ps2[0][1] = prior.cov_m2ps2[1][0] = 0.0F;
  if (source == VelocitySource::kNone && velocity_source_ == VelocitySource::kRadar) {
    // No other source, but the last frame's fused estimate: it, aged by a bounded acceleration (a random walk
    // of kAgingAcceleration_mps2 * dt per frame), no more uncertain than the unknown.
    const float q = kAgingAcceleration_mps2 * dt_s * kAgingAcceleration_mps2 * dt_s;
    const float cap = kUnknownVelocitySigma_mps * kUnknownVelocitySigma_mps;
    prior.cov_m2ps2[0][0] = std::fmin(fused_cov_m2ps2_[0] + q, cap);
    prior.cov_m2ps2[1][1] = std::fmin(fused_cov_m2ps2_[2] + q, cap);
    const float limit = std::sqrt(prior.cov_m2ps2[0][0] * prior.cov_m2ps2[1][1]);
    prior.cov_m2ps2[0][1] = prior.cov_m2ps2[1][0] =
        std::fmax(-0.99F * limit, std::fmin(fused_cov_m2ps2_[1], 0.99F * limit));
  }
  // The radar's height above the floor: the FC's altitude while fresh (the floor's returns come from below).
  const bool altitude_fresh =
      fc.altitude_us != 0 && timestamp_us >= fc.altitude_us && timestamp_us - fc.altitude_us < kAltitudeFresh_us;
  if (altitude_fresh && std::isfinite(fc.altitude.altitude_m) && fc.altitude.altitude_m > kMinFloorHeight_m) {
    prior.height_m = fc.altitude.altitude_m;
  }
  tracking::EgoVelocityEstimate e;
  if (estimator_.fuse(detections, prior, world, e) != tracking::EgoVelocityStatus::kOk || !e.valid) return;
  velocity_mps_ = {e.vx_mps, e.vy_mps};
  fused_cov_m2ps2_[0] = e.cov_m2ps2[0][0];
  fused_cov_m2ps2_[1] = e.cov_m2ps2[0][1];
  fused_cov_m2ps2_[2] = e.cov_m2ps2[1][1];
  // Per axis, the larger principal sigma: along a direction no return saw, the prior's.
  const float a = e.cov_m2ps2[0][0];
  const float c = e.cov_m2ps2[1][1];
  const float b = e.cov_m2ps2[0][1];
  const float half_diff = 0.5F * (a - c);
  const float largest = 0.5F * (a + c) + std::sqrt(half_diff * half_diff + b * b);
  sigma_mps = std::sqrt(std::fmax(largest, 0.0F));
  lag_start_var_m2ps2_ = sigma_mps * sigma_mps;
  source = VelocitySource::kRadar;
  returns = e.inliers;
  ++health_.ego_from_radar;
}

OwnMotionFrame OwnMotion::update(const dsp::DetectionList& detections, bool accepted, const msp::Telemetry& fc,
                                 const avoidance::StickCommand& previous, std::uint64_t timestamp_us,
                                 const tracking::WorldView* world) noexcept {
  OwnMotionFrame out;
  out.dt_s = frame_interval_s(timestamp_us);
  tracking::EgoMotion& ego = out.ego;
  // The measurements this frame has, the one with the smaller sigma (a tie: the FC's); the command model only
  // without either.
  avoidance::Vec2 fc_v{};
  float fc_sigma = 0.0F;
  const bool have_fc = fc_velocity(fc, timestamp_us, fc_v, fc_sigma);
  tracking::EgoVelocityEstimate estimate;
  // With ego.prior_fusion the static returns are fused with the prediction below, not estimated alone.
  const bool fusion = config_.ego.prior_fusion;
  const bool have_radar = !fusion && accepted &&
                          estimator_.estimate(detections, estimate) == tracking::EgoVelocityStatus::kOk &&
                          estimate.valid;
  const float radar_sigma =
      have_radar ? std::sqrt(std::fmax(estimate.cov_m2ps2[0][0], estimate.cov_m2ps2[1][1])) : 0.0F;
  // Our commands fly while streamed, unless the FC is known to ignore them
  // (the pilot's switch off, MSP_RC contradicting them): then, as before the
  // stream, the pilot's sticks.
  const bool fc_ignores = fc.override_switch == msp::OverrideSwitch::kOff || fc.applied == msp::ApplyState::kNotApplied;
  const bool have_command = fc.stream == msp::StreamState::kStreaming && previous.valid && !fc_ignores;
  avoidance::Vec2 pilot_v{};
  const bool have_pilot = !have_command && pilot_setpoint(fc, timestamp_us, pilot_v);

  out.heading_fresh = fc.attitude_us != 0 && timestamp_us - fc.attitude_us < kHeadingFresh_us;
  if (out.heading_fresh && last_yaw_us_ != 0 && fc.attitude_us > last_yaw_us_) {
    const float dt_yaw_s = static_cast<float>(fc.attitude_us - last_yaw_us_) * 1e-6F;
    // MSP yaw is clockwise from north; the body frame's yaw rate is positive to the left.
    // yaw_turn_per_frame: over this frame's interval, which is what the world model and the tracker integrate it
    // over (the FC's turn since the last sample, all of it, in this frame).
    const float over_s = config_.app.yaw_turn_per_frame && out.dt_s > 0.0F ? out.dt_s : dt_yaw_s;
    ego.yaw_rate_rps = -heading_delta_deg(last_yaw_deg_, fc.attitude.yaw_deg) * kDegToRad / over_s;
  }
  if (out.heading_fresh) {
    last_yaw_deg_ = fc.attitude.yaw_deg;
    last_yaw_us_ = fc.attitude_us;
  }
  // The turn of this frame (the world model integrates the same): the command model's lag turns with it.
  const float dpsi_rad = ego.yaw_rate_rps * out.dt_s;

  VelocitySource source = VelocitySource::kNone;
  float sigma = kUnknownVelocitySigma_mps;
  if (have_fc) {
    source = VelocitySource::kFc;
    sigma = fc_sigma;
  }
  if (have_radar && (source == VelocitySource::kNone || radar_sigma < sigma)) {
    source = VelocitySource::kRadar;
    sigma = radar_sigma;
  }
  if (source == VelocitySource::kNone) {  // a model, not a measurement: last
    if (have_command) source = VelocitySource::kCommand;
    if (have_pilot) source = VelocitySource::kPilot;
  }
  switch (source) {
    case VelocitySource::kFc:
      velocity_mps_ = fc_v;
      lag_start_var_m2ps2_ = sigma * sigma;
      ++frames_from_fc_;
      break;
    case VelocitySource::kRadar:
      velocity_mps_ = {estimate.vx_mps, estimate.vy_mps};
      lag_start_var_m2ps2_ = sigma * sigma;
      ++health_.ego_from_radar;
      break;
    case VelocitySource::kCommand:
      // Too few static objects for the radar's own estimate (the paper's arena
      // has one or two poles) and no GPS: while our commands are streamed the
      // vehicle follows the commanded velocity through the FC's velocity loop.
      // Taking the command itself would make a static pole seem to move the
      // way the vehicle is about to go, and the planner would switch sides
      // every few frames.
      sigma = follow_lag({previous.vx_cmd_mps, previous.vy_cmd_mps}, out.dt_s, dpsi_rad);
      break;
    case VelocitySource::kPilot:
      // Before our stream (or while the FC ignores it) the FC flies the
      // pilot's sticks: the lag runs on them, so the stream starts from the
      // vehicle's velocity, not from 0.
      // With nothing known before (no source yet), the sticks are taken as
      // held: the vehicle at their set-point (the lag's state unknown).
      // Unless the FC's tilt says it is still getting there: in velocity mode the tilt is the FC's
      // acceleration toward the set-point, (set-point - v) / tau, so v = set-point - tau g tan(tilt) (the
      // drag's share of the tilt, a few degrees in steady flight, read as acceleration: biased low by tau
      // times it). Taken as held, a vehicle still accelerating from rest (the simulator's trials: the first
      // MSP_RC reply 0.25 s into the pilot's flight) started 0.5 m/s fast, 0.28 m/s rms at the stream's
      // start.
      if (velocity_source_ == VelocitySource::kNone) velocity_mps_ = pilot_start_mps(fc, timestamp_us, pilot_v);
      sigma = follow_lag(pilot_v, out.dt_s, dpsi_rad);
      ++frames_from_pilot_;
      break;
    case VelocitySource::kNone:
      lag_start_var_m2ps2_ = kUnknownVelocitySigma_mps * kUnknownVelocitySigma_mps;
      break;
  }
  // Part "staticdop": the static returns against the prediction (the FC's, a model's, else the last velocity
  // with the unknown's sigma), fused with it.
  out.radar_returns = 0;
  if (fusion && accepted)
    fuse_static_returns(detections, fc, timestamp_us, out.dt_s, world, source, sigma, out.radar_returns);
  if (source != VelocitySource::kNone) {
    ego.vx_mps = velocity_mps_.x;
    ego.vy_mps = velocity_mps_.y;
    ego.velocity_sigma_mps = std::fmin(sigma, 5.0F);  // the tracker's range
    ego.valid = true;
  }
  velocity_source_ = source;
  velocity_sigma_mps_ = sigma;
  out.velocity_source = source;
  out.velocity_sigma_mps = sigma;
  return out;
}

}  // namespace radavoid::fw
