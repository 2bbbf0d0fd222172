#pragma once
/// @file
/// Radar-only ego-velocity estimate: the vehicle's horizontal velocity from
/// the radial velocities and bearings of the detections of static objects,
///   v_r = -(v_x cos(theta) + v_y sin(theta))   (v_r > 0 receding),
/// robust to moving objects and clutter by RANSAC (two-detection hypotheses,
/// a deterministic sequence) followed by least squares on the inliers.
/// Yaw rate is not observable this way (omega x p is perpendicular to the line
/// of sight); take it from the flight controller.

#include <array>
#include <cstdint>

#include "common/capacities.hpp"
#include "dsp/detection.hpp"

namespace radavoid::tracking {

/// Key names in brackets; each field's range: ego_velocity_keys.hpp, checked by init().
struct EgoVelocityConfig {
  /// Residual below which a detection supports a hypothesis, m/s;
  /// about 3 x the Doppler noise. [ego.inlier_threshold_mps]
  float inlier_threshold_mps = 0.75F;
  /// Radial-velocity noise of one detection (variance floor), m/s;
  /// the tracker's default. [ego.radial_velocity_sigma_mps]
  float radial_velocity_sigma_mps = 0.25F;
  /// Fewest inliers for a valid estimate. [ego.min_inliers]
  std::uint8_t min_inliers = 5;
  /// Smallest inlier fraction of the usable detections. [ego.min_inlier_fraction]
  float min_inlier_fraction = 0.5F;
  /// RANSAC hypotheses. [ego.ransac_iterations]
  std::uint16_t ransac_iterations = 32;
  /// Estimates with a velocity sigma (per axis) above this are invalid, m/s.
  float max_velocity_sigma_mps = 0.5F;
  /// Detections farther than this or with |v_r| above the limit are ignored.
  float max_range_m = 50.0F;
  float max_radial_velocity_mps = 30.0F;  ///< (0, 300]
};

enum class [[nodiscard]] EgoVelocityStatus : std::uint8_t{
    kOk = 0,                ///< estimate valid
    kInvalidConfig = 1,     ///< init(): a value out of range
    kNotInitialised = 2,    ///< estimate() before a successful init()
    kTooFewDetections = 3,  ///< fewer usable detections than min_inliers: estimate invalid
    kNoConsensus = 4,       ///< no hypothesis reached min_inliers / min_inlier_fraction: invalid
    kIllConditioned = 5,    ///< bearings too close together (sigma above max_velocity_sigma_mps): invalid
};

struct EgoVelocityEstimate {
  float vx_mps = 0.0F;                                   ///< vehicle velocity over ground, body x (forward)
  float vy_mps = 0.0F;                                   ///< body y (left)
  float cov_m2ps2[2][2] = {{0.0F, 0.0F}, {0.0F, 0.0F}};  ///< covariance of (vx, vy)
  std::uint8_t inliers = 0;
  std::uint8_t usable = 0;  ///< detections that passed the input checks
  bool valid = false;
};

struct EgoVelocityCounters {
  std::uint32_t estimates = 0;
  std::uint32_t invalid_estimates = 0;
  std::uint32_t detections_rejected = 0;  ///< non-finite or out-of-range detections
};

class EgoVelocityEstimator {
 public:
  EgoVelocityStatus init(const EgoVelocityConfig& config) noexcept;
  EgoVelocityStatus estimate(const dsp::DetectionList& detections, EgoVelocityEstimate& out) noexcept;
  [[nodiscard]] const EgoVelocityCounters& counters() const noexcept { return counters_; }

 private:
  EgoVelocityConfig config_{};
  bool initialised_ = false;
  std::uint32_t rng_state_ = 0;
  EgoVelocityCounters counters_{};
  std::array<float, kMaxDetections> cos_{};
  std::array<float, kMaxDetections> sin_{};
  std::array<float, kMaxDetections> vr_{};
};

}  // namespace radavoid::tracking
