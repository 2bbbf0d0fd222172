#pragma once
/// @file
/// The vehicle's own motion per frame, for the tracker, the planner and the
/// shaper: the time since the previous frame (and the frames that never
/// arrived in between), the velocity over ground and the yaw rate.
///
/// Velocity: from the best source this frame has, each with its 1-sigma
/// error (m/s, per axis):
///  - the FC's own (MSP_RAW_GPS ground speed and course, turned into the body
///    frame with the FC's heading) while both are fresh (younger than 0.5 s),
///    with a fix and at least kMinGpsSatellites; its sigma from the GPS's
///    speed accuracy scaled by the DOP, the heading's error times the speed,
///    and the reply's age times a bounded acceleration;
///  - the radar itself (the static objects' Doppler,
///    tracking::EgoVelocityEstimator) when the frame was accepted and the
///    estimate is valid; its sigma from the estimate's covariance (with
///    ego.prior_fusion off: the RANSAC alone, at least ego.min_inliers);
///  - while our commands are streamed (and the FC is not known to ignore
///    them: override switch off, MSP_RC contradicting them), the commanded
///    velocity through the FC's velocity loop (a first-order lag of
///    fc_velocity_lag_s);
///  - otherwise, in velocity mode with own_velocity_pilot on, the pilot's
///    sticks the FC reports (MSP_RC, younger than 0.5 s) as the FC's
///    velocity set-point (the shaper's stick mapping inverted) through the
///    same lag: before the stream starts the vehicle is flying, and the lag
///    state at takeover is the pilot's, not 0 (the first sticks: their
///    set-point less fc_velocity_lag_s times the acceleration the FC's tilt
///    shows, MSP_ATTITUDE);
/// of the two measurements the one with the smaller sigma (a tie: the FC's),
/// a model only without either. With ego.prior_fusion (the default) the
/// radar is no separate source: the static returns of an accepted frame are
/// gated one by one against what the rest gives (the FC's, else a model's,
/// else the last velocity with kUnknownVelocitySigma_mps) and fused with it
/// (EgoVelocityEstimator::fuse); with one or more the source is kRadar and
/// the sigma the fused covariance's larger principal one. The models' sigma: kCommandedVelocitySigma_mps,
/// with own_velocity_pilot combined with what the lag state started from (a
/// measurement's sigma, kUnknownVelocitySigma_mps without one), decaying with
/// the lag. Otherwise
/// unknown (VelocitySource::kNone, sigma kUnknownVelocitySigma_mps). Yaw
/// rate: from the flight controller's heading, while it is fresh (younger
/// than 0.5 s).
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

/// Where the own velocity of a frame came from.
enum class VelocitySource : std::uint8_t {
  kNone = 0,  ///< no source this frame: velocity_mps() is the last one, sigma kUnknownVelocitySigma_mps
  kFc,        ///< the FC's GPS ground speed and course (MSP_RAW_GPS)
  kRadar,     ///< the radar's Doppler on static returns
  kCommand,   ///< the commands through the FC's velocity lag
  kPilot,     ///< the pilot's sticks (MSP_RC) through the FC's velocity lag (velocity mode)
};

/// 1-sigma of the FC's GPS velocity at DOP 1, m/s (a u-blox M8/M10 class
/// receiver states 0.05 m/s; the rest for the FC's filtering and latency).
inline constexpr float kGpsVelocitySigma_mps = 0.15F;
/// The FC's velocity is used with at least this many satellites.
inline constexpr std::uint8_t kMinGpsSatellites = 5;
/// 1-sigma of the velocity when no source has one (the planner's margin).
inline constexpr float kUnknownVelocitySigma_mps = 1.0F;
/// 1-sigma of the commanded velocity as the vehicle's velocity (once the
/// lag forgot where it started).
inline constexpr float kCommandedVelocitySigma_mps = 0.3F;
/// The FC's MSP_RC (the pilot's sticks) is used while younger than this.
inline constexpr std::uint64_t kPilotSticksFresh_us = 500'000U;

/// One frame's own motion.
struct OwnMotionFrame {
  tracking::EgoMotion ego{};   ///< for the tracker
  float dt_s = 0.0F;           ///< since the previous frame (the frame period for the first)
  bool heading_fresh = false;  ///< the FC's heading is younger than 0.5 s
  VelocitySource velocity_source = VelocitySource::kNone;  ///< where ego's velocity came from
  /// 1-sigma of the velocity per axis, m/s (kUnknownVelocitySigma_mps with kNone).
  float velocity_sigma_mps = kUnknownVelocitySigma_mps;
  /// ego.prior_fusion: the static returns fused this frame (0: the prediction unchanged).
  std::uint8_t radar_returns = 0;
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
  /// `world`: the world model's last view (ego.prior_fusion: the returns of what it decided moving are not
  /// used), may be null.
  OwnMotionFrame update(const dsp::DetectionList& detections, bool accepted, const msp::Telemetry& fc,
                        const avoidance::StickCommand& previous, std::uint64_t timestamp_us,
                        const tracking::WorldView* world = nullptr) noexcept;

  /// The velocity last estimated (body frame, may be non-finite after a fault upstream).
  [[nodiscard]] avoidance::Vec2 velocity_mps() const noexcept { return velocity_mps_; }
  /// The same, zero when not finite (what the planner and the shaper take).
  [[nodiscard]] avoidance::Vec2 finite_velocity_mps() const noexcept;
  /// 1-sigma of velocity_mps() per axis, m/s, for the planner's velocity
  /// obstacles (kUnknownVelocitySigma_mps when the last frame had no source).
  [[nodiscard]] float velocity_sigma_mps() const noexcept { return velocity_sigma_mps_; }
  /// Where velocity_mps() came from in the last frame.
  [[nodiscard]] VelocitySource velocity_source() const noexcept { return velocity_source_; }
  /// Frames whose velocity came from the FC (since construction).
  [[nodiscard]] std::uint32_t frames_from_fc() const noexcept { return frames_from_fc_; }
  /// Frames whose velocity came from the pilot's sticks (since construction).
  [[nodiscard]] std::uint32_t frames_from_pilot() const noexcept { return frames_from_pilot_; }

 private:
  [[nodiscard]] float frame_interval_s(std::uint64_t timestamp_us) noexcept;
  /// The FC's GPS velocity in the body frame at timestamp_us, with its sigma; false when not usable.
  [[nodiscard]] static bool fc_velocity(const msp::Telemetry& fc, std::uint64_t timestamp_us, avoidance::Vec2& v_mps,
                                        float& sigma_mps) noexcept;
  /// The velocity set-point the pilot's sticks ask of the FC (body frame); false when not usable.
  [[nodiscard]] bool pilot_setpoint(const msp::Telemetry& fc, std::uint64_t timestamp_us,
                                    avoidance::Vec2& v_mps) const noexcept;
  /// ego.prior_fusion: the static returns fused with the velocity this frame has (velocity_mps_, `sigma_mps`
  /// from `source`; kNone: the last one with kUnknownVelocitySigma_mps, or the last frame's fused covariance
  /// aged over `dt_s` when the last frame's came from the radar); with at least one, velocity_mps_,
  /// `sigma_mps` (the covariance's larger principal sigma) and `source` (kRadar) become the fused ones.
  void fuse_static_returns(const dsp::DetectionList& detections, const msp::Telemetry& fc, std::uint64_t timestamp_us,
                           float dt_s, const tracking::WorldView* world, VelocitySource& source, float& sigma_mps,
                           std::uint8_t& returns) noexcept;
  /// The velocity the pilot's first sticks start the lag from (nothing known before): the set-point less
  /// fc_velocity_lag_s times the acceleration the FC's tilt (MSP_ATTITUDE, fresh) shows; the set-point without it.
  [[nodiscard]] avoidance::Vec2 pilot_start_mps(const msp::Telemetry& fc, std::uint64_t timestamp_us,
                                                avoidance::Vec2 setpoint_mps) const noexcept;
  /// One step of the FC's velocity lag toward `target_mps` (body frame) while the nose turns
  /// `dpsi_rad` (counter-clockwise); returns the model's sigma.
  float follow_lag(avoidance::Vec2 target_mps, float dt_s, float dpsi_rad) noexcept;

  const config::FirmwareConfig& config_;
  AppHealth& health_;
  tracking::EgoVelocityEstimator estimator_;
  avoidance::Vec2 velocity_mps_{};
  float velocity_sigma_mps_ = kUnknownVelocitySigma_mps;
  /// The last fused covariance (xx, xy, yy), m^2/s^2 (ego.prior_fusion).
  float fused_cov_m2ps2_[3] = {0.0F, 0.0F, 0.0F};
  VelocitySource velocity_source_ = VelocitySource::kNone;
  /// Variance of the lag state from where it started (a measurement's, or
  /// the unknown's), decaying by (1 - alpha)^2 per step of the lag.
  float lag_start_var_m2ps2_ = kUnknownVelocitySigma_mps * kUnknownVelocitySigma_mps;
  std::uint32_t frames_from_fc_ = 0;
  std::uint32_t frames_from_pilot_ = 0;
  std::uint64_t last_frame_time_us_ = 0;  ///< the last frame's own timestamp
  std::uint64_t last_yaw_us_ = 0;
  float last_yaw_deg_ = 0.0F;
};

}  // namespace radavoid::fw
