#include "firmware/app/own_motion.hpp"

#include <cmath>

#include "firmware/app/application.hpp"

namespace radavoid::fw {
namespace {

constexpr float kDegToRad = 0.017453292519943295F;
/// How far the vehicle's velocity may be from the commanded one (1 sigma).
constexpr float kCommandedVelocitySigma_mps = 0.3F;
/// The FC's heading is used while it is younger than this.
constexpr std::uint64_t kHeadingFresh_us = 500'000U;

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

OwnMotionFrame OwnMotion::update(const dsp::DetectionList& detections, bool accepted, const msp::Telemetry& fc,
                                 const avoidance::StickCommand& previous, std::uint64_t timestamp_us) noexcept {
  OwnMotionFrame out;
  out.dt_s = frame_interval_s(timestamp_us);
  tracking::EgoMotion& ego = out.ego;
  tracking::EgoVelocityEstimate estimate;
  if (accepted && estimator_.estimate(detections, estimate) == tracking::EgoVelocityStatus::kOk && estimate.valid) {
    ego.vx_mps = estimate.vx_mps;
    ego.vy_mps = estimate.vy_mps;
    ego.velocity_sigma_mps = std::sqrt(std::fmax(estimate.cov_m2ps2[0][0], estimate.cov_m2ps2[1][1]));
    ego.valid = true;
    velocity_mps_ = {estimate.vx_mps, estimate.vy_mps};
    ++health_.ego_from_radar;
  } else if (fc.stream == msp::StreamState::kStreaming && previous.valid) {
    // Too few static objects for the radar's own estimate (the paper's arena
    // has one or two poles): while our commands are streamed the vehicle
    // follows the commanded velocity through the FC's velocity loop, a first
    // order lag of fc_velocity_lag_s. Taking the command itself would make a
    // static pole seem to move the way the vehicle is about to go, and the
    // planner would switch sides every few frames.
    const float alpha = std::fmin(1.0F, out.dt_s / config_.app.fc_velocity_lag_s);
    velocity_mps_.x += alpha * (previous.vx_cmd_mps - velocity_mps_.x);
    velocity_mps_.y += alpha * (previous.vy_cmd_mps - velocity_mps_.y);
    ego.vx_mps = velocity_mps_.x;
    ego.vy_mps = velocity_mps_.y;
    ego.velocity_sigma_mps = kCommandedVelocitySigma_mps;
    ego.valid = true;
  }
  out.heading_fresh = fc.attitude_us != 0 && timestamp_us - fc.attitude_us < kHeadingFresh_us;
  if (out.heading_fresh && last_yaw_us_ != 0 && fc.attitude_us > last_yaw_us_) {
    const float dt_yaw_s = static_cast<float>(fc.attitude_us - last_yaw_us_) * 1e-6F;
    // MSP yaw is clockwise from north; the body frame's yaw rate is positive to the left.
    ego.yaw_rate_rps = -heading_delta_deg(last_yaw_deg_, fc.attitude.yaw_deg) * kDegToRad / dt_yaw_s;
  }
  if (out.heading_fresh) {
    last_yaw_deg_ = fc.attitude.yaw_deg;
    last_yaw_us_ = fc.attitude_us;
  }
  return out;
}

}  // namespace radavoid::fw
