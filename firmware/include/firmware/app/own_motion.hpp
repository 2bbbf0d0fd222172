#pragma once
/// @file
/// The vehicle's own motion per frame, for the tracker, the planner and the
/// shaper: the time since the previous frame (and the frames that never
/// arrived in between), the velocity over ground and the yaw rate.
///
/// Velocity: from the radar itself (the static objects' Doppler,
/// tracking::EgoVelocityEstimator) when the frame was accepted and the
/// estimate is valid; otherwise, while our commands are streamed, the
/// commanded velocity through the FC's velocity loop (a first-order lag of
/// fc_velocity_lag_s); otherwise unknown. Yaw rate: from the flight
/// controller's heading, while it is fresh (younger than 0.5 s).
///
/// What it remembers (the last velocity, heading and frame time) survives
/// init(): a re-configuration keeps the vehicle's motion.

#include <cstdint>

#include "avoidance/command.hpp"
#include "avoidance/velocity_obstacle.hpp"
#include "dsp/detection.hpp"
#include "firmware/config/config.hpp"
#include "firmware/msp/link.hpp"
#include "tracking/ego_velocity.hpp"
#include "tracking/motion.hpp"

namespace radavoid::fw {

struct AppHealth;

/// One frame's own motion.
struct OwnMotionFrame {
  tracking::EgoMotion ego{};   ///< for the tracker
  float dt_s = 0.0F;           ///< since the previous frame (the frame period for the first)
  bool heading_fresh = false;  ///< the FC's heading is younger than 0.5 s
};

class OwnMotion {
 public:
  /// `config` is the application's configuration in force (frame period,
  /// fc_velocity_lag_s; the estimator's at init()).
  OwnMotion(const config::FirmwareConfig& config, AppHealth& health) noexcept : config_(config), health_(health) {}
  OwnMotion(const OwnMotion&) = delete;
  OwnMotion& operator=(const OwnMotion&) = delete;

  /// Configures the radar's own-velocity estimator (config.ego).
  tracking::EgoVelocityStatus init() noexcept { return estimator_.init(config_.ego); }
  /// One frame taken at `timestamp_us`: `accepted` when the detector accepted
  /// it, `previous` the command of the previous frame (what the vehicle
  /// follows while streaming), `fc` the link's telemetry. Counts the frames
  /// missed since the previous one and the frames whose velocity came from
  /// the radar.
  OwnMotionFrame update(const dsp::DetectionList& detections, bool accepted, const msp::Telemetry& fc,
                        const avoidance::StickCommand& previous, std::uint64_t timestamp_us) noexcept;

  /// The velocity last estimated (body frame, may be non-finite after a fault upstream).
  [[nodiscard]] avoidance::Vec2 velocity_mps() const noexcept { return velocity_mps_; }
  /// The same, zero when not finite (what the planner and the shaper take).
  [[nodiscard]] avoidance::Vec2 finite_velocity_mps() const noexcept;

 private:
  [[nodiscard]] float frame_interval_s(std::uint64_t timestamp_us) noexcept;

  const config::FirmwareConfig& config_;
  AppHealth& health_;
  tracking::EgoVelocityEstimator estimator_;
  avoidance::Vec2 velocity_mps_{};
  std::uint64_t last_frame_time_us_ = 0;  ///< the last frame's own timestamp
  std::uint64_t last_yaw_us_ = 0;
  float last_yaw_deg_ = 0.0F;
};

}  // namespace radavoid::fw
