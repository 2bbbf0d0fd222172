#pragma once
/// @file
/// Radar-only ego-velocity estimate: the vehicle's horizontal velocity from
/// the radial velocities and bearings of the detections of static objects,
///   v_r = -(v_x cos(theta) + v_y sin(theta))   (v_r > 0 receding),
/// robust to moving objects and clutter by RANSAC (two-detection hypotheses,
/// a deterministic sequence) followed by least squares on the inliers.
/// Yaw rate is not observable this way (omega x p is perpendicular to the line
/// of sight); take it from the flight controller.
///
/// With a prior (fuse(): the own velocity predicted without the radar, from
/// the FC or the command model, with its covariance) even one static return
/// counts: each is gated against the prediction, a consensus among the gated
/// ones keeps the largest set that agrees (a mover among statics is left
/// out), and the kept ones are fused with the prior by weighted least squares
/// (the prior's information plus each return's). A return constrains only
/// its line of sight: along the other direction the estimate stays at the
/// prior, with the prior's variance. The return's elevation is not measured
/// (one TX, two RX side by side): a static reflector below the radar (the
/// floor at range R from height h: elevation -asin(h / R)) has
///   v_r = -cos(el) (v_x cos(theta) + v_y sin(theta)),
/// so each return's cos(el) is taken in [c_lo, 1] (c_lo from the floor's
/// elevation at its range, at most kMaxStaticElevation_rad down), its middle
/// in the model and its spread (uniform) in the return's variance.

#include <array>
#include <cstdint>

#include "common/capacities.hpp"
#include "dsp/detection.hpp"
#include "tracking/world_model.hpp"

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
  /// fuse() only. The static returns one by one against the prior (own
  /// motion): on, OwnMotion fuses them with its prediction (FC or command
  /// model) and the RANSAC is not run; off, the RANSAC alone. [ego.prior_fusion]
  bool prior_fusion = false;
  /// A return is consistent with the prior when its innovation is within
  /// this many sigmas (prior, Doppler noise and elevation spread together).
  /// [ego.prior_gate_sigma]
  float prior_gate_sigma = 3.0F;
  /// Returns nearer than this are not used by fuse(), m: the TX-to-RX leakage
  /// and the near-range remainder of the chirp mean sit there near Doppler 0
  /// whatever the vehicle does (in the closed loop most returns from 0.2 to
  /// 1.7 m were 0.5 to 1.5 m/s off the static model), and the floor is no
  /// nearer than the height. [ego.min_range_m]
  float min_range_m = 1.7F;
  /// OwnMotion: the returns fused with the command model's (or the pilot
  /// model's) prediction too, not only with the FC's or with none.
  /// [ego.fuse_with_model]
  bool fuse_with_model = false;
  /// fuse() with a world view: only returns within kMoverExclusion_m of an
  /// obstacle the world model decided static are used (not merely none of a
  /// mover's: a walker not yet decided moving is left out too).
  /// [ego.static_tracks_only]
  bool static_tracks_only = false;
};

/// Elevation below which no static return is expected, rad (30 deg): the
/// beam is 19 deg high and tilted 10 deg up, 30 deg below the horizontal its
/// two-way gain is more than 30 dB down.
inline constexpr float kMaxStaticElevation_rad = 0.5235988F;
/// fuse(): a return this near an obstacle the world model decided moving is
/// the mover's, m (a walker's returns agree with a wrong own velocity frame
/// after frame: gated against a prior alone, they would pull it along).
inline constexpr float kMoverExclusion_m = 0.7F;

/// What fuse() starts from: the own velocity predicted without the radar's
/// static returns (body frame), with its covariance.
struct EgoVelocityPrior {
  float vx_mps = 0.0F;
  float vy_mps = 0.0F;
  float cov_m2ps2[2][2] = {{1.0F, 0.0F}, {0.0F, 1.0F}};
  /// The radar's height above the floor, m (the FC's altitude); 0: unknown
  /// (every return's elevation then anywhere within kMaxStaticElevation_rad down).
  float height_m = 0.0F;
  /// Fewest returns the fused set must hold; with 2 or more, two of them at
  /// least kMinPairSpread_rad apart in bearing (a weak prior: one return, or
  /// several from one direction, may be one mover's).
  std::uint8_t min_returns = 1;
};

/// fuse(): with min_returns >= 2, the bearing spread two of the fused returns must have, rad (11 deg).
inline constexpr float kMinPairSpread_rad = 0.2F;

enum class [[nodiscard]] EgoVelocityStatus : std::uint8_t{
    kOk = 0,                ///< estimate valid
    kInvalidConfig = 1,     ///< init(): a value out of range
    kNotInitialised = 2,    ///< estimate() before a successful init()
    kTooFewDetections = 3,  ///< fewer usable detections than min_inliers: estimate invalid
    kNoConsensus = 4,       ///< no hypothesis reached min_inliers / min_inlier_fraction: invalid
    kIllConditioned = 5,    ///< bearings too close together (sigma above max_velocity_sigma_mps): invalid
    kInvalidPrior = 6,      ///< fuse(): the prior not finite or its covariance not positive definite
};

struct EgoVelocityEstimate {
  float vx_mps = 0.0F;                                   ///< vehicle velocity over ground, body x (forward)
  float vy_mps = 0.0F;                                   ///< body y (left)
  float cov_m2ps2[2][2] = {{0.0F, 0.0F}, {0.0F, 0.0F}};  ///< covariance of (vx, vy)
  std::uint8_t inliers = 0;
  std::uint8_t usable = 0;  ///< detections that passed the input checks
  /// estimate(): the RANSAC's consensus is valid. fuse(): at least one static
  /// return was fused (inliers); invalid, the estimate is the prior, unchanged.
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
  /// The static returns fused with `prior` (see the file's comment). kOk and
  /// out.valid with at least one return fused (out.inliers); otherwise out is
  /// the prior (kTooFewDetections: none usable; kNoConsensus: none within the
  /// gate; kInvalidPrior).
  /// `movers`: the world model's last view (may be null): a return within
  /// kMoverExclusion_m of an obstacle it decided moving is not used.
  EgoVelocityStatus fuse(const dsp::DetectionList& detections, const EgoVelocityPrior& prior, const WorldView* movers,
                         EgoVelocityEstimate& out) noexcept;
  [[nodiscard]] const EgoVelocityConfig& config() const noexcept { return config_; }
  [[nodiscard]] const EgoVelocityCounters& counters() const noexcept { return counters_; }

 private:
  EgoVelocityConfig config_{};
  bool initialised_ = false;
  std::uint32_t rng_state_ = 0;
  EgoVelocityCounters counters_{};
  std::array<float, kMaxDetections> cos_{};
  std::array<float, kMaxDetections> sin_{};
  std::array<float, kMaxDetections> vr_{};
  std::array<float, kMaxDetections> c_mid_{};  ///< fuse(): the middle of the return's cos(elevation)
  std::array<float, kMaxDetections> var_{};    ///< fuse(): the return's variance, m^2/s^2
  std::array<bool, kMaxDetections> keep_{};    ///< fuse(): in the set being fused
};

}  // namespace radavoid::tracking
