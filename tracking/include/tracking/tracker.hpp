#pragma once
/// @file
/// Multi-target tracker (docs/method.md section 3): one extended Kalman filter per
/// object (Cartesian body-frame state, polar measurements), global-nearest-
/// neighbour association through the Hungarian method on the cost matrix
///   L = [ -l(i,j) (gated: +inf) | diag(-log(1 - P_D)), +inf elsewhere ]
/// of size n_tracks x (n_detections + n_tracks), covariance-based birth and
/// death, and the vehicle's own motion in every prediction. Static memory
/// only; `process` never allocates.
///
/// Use: `init(config)` once (may fail), then per radar frame
/// `process(detections, ego, tracks)`.

#include <array>
#include <cstdint>

#include "dsp/detection.hpp"
#include "tracking/hungarian.hpp"
#include "tracking/motion.hpp"
#include "tracking/track.hpp"

namespace radavoid::tracking {

/// Tracker configuration. Units in the names; key names in brackets; each
/// field's range: tracker_keys.hpp, checked by init() with the rules joining fields.
struct TrackerConfig {
  /// [tracker.motion_model = cv | ca]
  MotionModel motion_model = MotionModel::kConstantVelocity;
  /// CV: white acceleration PSD, m^2/s^3. [tracker.accel_psd_m2ps3]
  float accel_psd_m2ps3 = 0.5F;
  /// CA: white jerk PSD, m^2/s^5. [tracker.jerk_psd_m2ps5]
  float jerk_psd_m2ps5 = 4.0F;

  // --- Measurement noise (1 sigma at the reference SNR, on boresight) ------
  /// [tracker.range_sigma_m]  Paper: +-15 cm.
  float range_sigma_m = 0.15F;
  /// [tracker.bearing_sigma_rad]  Paper: +-2 deg near boresight.
  float bearing_sigma_rad = 0.035F;
  /// Bearing sigma growth toward the edge of the field of view, rad of sigma
  /// per rad of |bearing|: sigma = bearing_sigma_rad + slope |theta|.
  /// The paper: about linear, to +-8 deg at 65 deg. [tracker.bearing_sigma_slope]
  float bearing_sigma_slope = 0.1F;
  /// [tracker.radial_velocity_sigma_mps]
  float radial_velocity_sigma_mps = 0.25F;
  /// SNR at which the sigmas above hold, dB. Below it every variance
  /// grows as 10^((ref - snr)/10), up to max_noise_scale. [tracker.snr_reference_db]
  float snr_reference_db = 15.0F;
  /// [tracker.max_noise_scale]
  float max_noise_scale = 16.0F;

  // --- Association -------------------------------------------------------
  /// P_D: missed-detection cost -log(1 - P_D). With the method's
  /// association cost d^2 / 2, a detection is preferred to a miss only when
  /// d^2 < -2 log(1 - P_D): 0.99 accepts d^2 < 9.2 (97 % of correct
  /// associations, 3 dof); 0.9 would accept only d^2 < 4.6 (80 %), so this
  /// value acts as the acceptance threshold more than as the sensor's
  /// detection probability. [tracker.detection_probability]
  float detection_probability = 0.99F;
  /// Gate on the squared Mahalanobis distance; 11.34 = chi-square
  /// 3 dof at 99 %. [tracker.gate_mahalanobis_sq]
  float gate_mahalanobis_sq = 11.34F;

  // --- Field of view (births inside it only; tracks leaving it die) -------
  float fov_half_angle_rad = 1.134F;  ///< 65 deg. [tracker.fov_half_angle_rad]
  float min_range_m = 0.3F;           ///< below max_range_m; the detector's own nearest range. [tracker.min_range_m]
  float max_range_m = 12.0F;          ///< [tracker.max_range_m]

  // --- Birth and death -----------------------------------------------------
  /// Velocity sigma of a new track across the line of sight, m/s.
  float init_velocity_sigma_mps = 2.0F;
  /// CA only: acceleration sigma of a new track, m/s^2.
  float init_accel_sigma_mps2 = 2.0F;
  /// Confirmation when trace(P_pos) <= ratio * trace(R_pos), R_pos the
  /// position covariance of a single measurement at the track (the filter
  /// has gathered more than one measurement's worth). [tracker.confirm_cov_ratio]
  float confirm_cov_ratio = 0.3F;
  /// A tentative track dies when trace(P_pos) > ratio * trace(R_pos). [tracker.tentative_delete_cov_ratio]
  float tentative_delete_cov_ratio = 2.0F;
  /// Any track dies when sqrt(trace(P_pos)) exceeds this, m. [tracker.delete_pos_sigma_m]
  float delete_pos_sigma_m = 1.0F;
  /// A confirmed track whose object leaves the view (to the side, or closer
  /// than min_range_m) is kept and predicted with the ego motion until its
  /// position sigma passes delete_pos_sigma_m (with the default CV noise
  /// about 2 s), instead of dying at once: the pole the vehicle is passing
  /// still exists. Beyond max_range_m it dies. Tentative tracks die on
  /// leaving the view either way. Off by default: in the closed loop it
  /// helps VO on the crossing set but, with the application's return to the
  /// line, makes the sidestep mode step again and again (README).
  /// [tracker.coast_outside_fov]
  bool coast_outside_fov = false;
  /// Two tracks whose (x, y, radial velocity) differ by a squared Mahalanobis
  /// distance (with P_a + P_b) at most this are one object: the tentative,
  /// else the younger, is dropped; 0 disables. [tracker.merge_mahalanobis_sq]
  float merge_mahalanobis_sq = 4.0F;
  /// An unassigned detection this close (squared Mahalanobis, measurement
  /// space) to any track starts no new track; below
  /// gate_mahalanobis_sq it has no effect. [tracker.birth_exclusion_mahalanobis_sq]
  float birth_exclusion_mahalanobis_sq = 25.0F;
  /// Track initiation above the detection threshold: a detection weaker
  /// than this (snr_db) feeds tracks but starts none. 0: every detection may
  /// start one (the 2-D CFAR's detections). With the row scan (cfar_kind =
  /// row) 20 keeps the floor's diffuse return (9 to 16 dB over the row
  /// median in the simulator) from starting tracks while poles, walls and
  /// people within 5 m come at 40 dB or more (docs/method.md).
  /// [tracker.birth_min_snr_db]
  float birth_min_snr_db = 0.0F;

  // --- Movers: returns whose Doppler says they move over ground ------------
  /// A detection is a mover's when the ego motion is known and its radial
  /// velocity over ground, g = v_r + u . v_ego (u the line of sight), is at
  /// least this and beyond 1.5 sigma of its noise (the radial-velocity and
  /// own-velocity variances); a track is a mover's when the same test on its
  /// filtered state (u . v_abs, u^T P_v u) passes. Ego unknown: nothing is.
  /// [tracker.mover_min_radial_speed_mps]
  float mover_min_radial_speed_mps = 0.4F;
  /// The view of movers, rad (at least fov_half_angle_rad; equal: off). A
  /// walker on a collision course from the side keeps its bearing, often
  /// beyond the 65 degree view until it is within a metre, while the
  /// antenna's wide beam still shows it: outside the view but inside this
  /// angle a mover's detection may start a track, and a mover's track lives
  /// there while its detections come (one missed frame allowed; no
  /// coasting). Static returns keep the view; below fov_half_angle_rad it is
  /// the view. [tracker.mover_fov_half_angle_rad]
  float mover_fov_half_angle_rad = 1.48F;
  /// A tentative track that was a mover's after each of its last
  /// mover_confirm_hits hits is confirmed at this looser ratio when it is
  /// above confirm_cov_ratio (0.6: a walker 2.5 m away at 50 deg in 3 frames
  /// instead of 9; static clutter keeps confirm_cov_ratio). Equal to
  /// confirm_cov_ratio: off (until session 31: a slow walker's track confirmed
  /// that early carries too little velocity for the world model's static test, a
  /// 0.6 m/s walker on a collision course decided static in 13 of 61 frames; the
  /// radial gate and the two guards below keep such hits from counting).
  /// On with them, 100 trials VO seeds 1 / 7 / 3: people 95/5, 92/8, 94/6 ->
  /// 96/4, 94/6, 96/4, the other sets within one trial (docs/method.md).
  /// [tracker.mover_confirm_cov_ratio]
  float mover_confirm_cov_ratio = 0.6F;
  /// Consecutive mover hits a tentative track needs for mover_confirm_cov_ratio.
  std::uint8_t mover_confirm_hits = 3;
  /// The looser confirmation (mover_confirm_cov_ratio) counts only mover hits
  /// whose radial speed over ground is at least this, m/s (at most
  /// mover_min_radial_speed_mps: every mover hit, off). The people set's
  /// walkers close at 0.5 to 1.3 m/s; the room set's mover hits (walls and
  /// poles, no walker) evidently below 0.6. mover_confirm_cov_ratio 0.6 alone, 100
  /// trials VO seed 1 / 7: people 95/5 -> 97/3 and 92/8 -> 95/5 but room
  /// 32 -> 28 % and 38 -> 34 %; with this at 0.6 people 97/3 and 94/6, room
  /// 32/17 and 38/20 (as before), crossing 100/0 and 98/2 (99/1 and 100/0
  /// before: an early track of a crossing walker, the planner passes in
  /// front of it; avoid_mover_behind, on since session 30, mends that).
  /// [tracker.mover_confirm_min_radial_speed_mps]
  float mover_confirm_min_radial_speed_mps = 0.6F;
  /// The looser confirmation (mover_confirm_cov_ratio) counts only mover hits
  /// after the ego velocity has been valid for at least this many frames in a
  /// row (0: off). A source that has just started is not yet the vehicle's
  /// velocity: the command model starts its lag from 0 when our stream starts,
  /// while the vehicle already flies at 0.7 to 1 m/s, and claims 0.3 m/s; a
  /// wall ahead then closes 0.6 m/s over ground for about 10 frames and its
  /// track was confirmed as a mover's 3 frames into the stream (doorway seed 7
  /// trials 9 and 42). The lag forgets its start as (1 - dt/tau)^n: after 5
  /// frames (tau 0.4 s, 50 ms frames) 51 % of it is left, the wall under the
  /// radial gate's 0.6 m/s. [tracker.mover_confirm_ego_frames]
  std::uint8_t mover_confirm_ego_frames = 5;
  /// The looser confirmation counts only mover hits of tracks at least this
  /// far away, m (0: off). In the closed loop's sets with no walker the mover
  /// rule's confirmations left after the guard above are tracks 2 or 3 frames
  /// old at 0.2 to 1.2 m, 0.7 to 1.8 m/s over ground: the near range's
  /// remainders (as ego.min_range_m's); one at 0.52 m made doorway seed 3
  /// trial 87 collide. [tracker.mover_confirm_min_range_m]
  float mover_confirm_min_range_m = 1.0F;

  // --- Ego-motion ----------------------------------------------------------
  /// Sigma of a valid ego velocity, m/s. [tracker.ego_velocity_sigma_mps]
  float ego_velocity_sigma_mps = 0.1F;
  /// Sigma assumed when the ego motion is unknown (zero assumed), m/s.
  float unknown_ego_velocity_sigma_mps = 2.0F;

  // --- Input limits (outside: rejected and counted) -----------------------
  /// Largest plausible frame interval, s; a longer gap resets the tracker.
  float max_dt_s = 1.0F;
  float max_detection_range_m = 50.0F;
  float max_radial_velocity_mps = 30.0F;
  float max_ego_speed_mps = 30.0F;
  float max_ego_yaw_rate_rps = 10.0F;
};

enum class [[nodiscard]] TrackerStatus : std::uint8_t{
    kOk = 0,              ///< frame processed
    kInvalidConfig = 1,   ///< init(): a value out of its documented range; the tracker stays unconfigured
    kNotInitialised = 2,  ///< process() before a successful init(); output empty
    kBadTimestep = 3,  ///< frame time equal to or up to max_dt_s before the last one: frame rejected, tracks unchanged
                       ///< (output: the previous tracks)
    kTimeGapReset =
        4,  ///< time jumped forward or back by more than max_dt_s: all tracks dropped, frame used as a fresh start
    kInputRejected = 5,  ///< frame processed, but some detections or the ego motion were rejected (see counters)
};

/// Counters since init(); they saturate rather than wrap.
struct TrackerCounters {
  std::uint32_t frames = 0;
  std::uint32_t frames_rejected_timestep = 0;  ///< zero or negative time step
  std::uint32_t time_gap_resets = 0;           ///< |dt| > max_dt_s
  std::uint32_t detections_rejected = 0;       ///< NaN, out-of-range values
  std::uint32_t detection_count_invalid = 0;   ///< list count above its capacity (clamped)
  std::uint32_t extent_cells_skipped = 0;      ///< Detection::extent cells: no track input (the world model's)
  std::uint32_t ego_rejected = 0;              ///< valid flag set but values non-finite or out of range
  std::uint32_t ego_unknown_frames = 0;        ///< frames predicted without ego motion
  std::uint32_t births = 0;
  std::uint32_t births_dropped_full = 0;  ///< births refused: kMaxTracks live
  std::uint32_t births_weak = 0;          ///< unassigned detections below birth_min_snr_db: no birth
  std::uint32_t births_on_ridge = 0;      ///< unassigned hits marked bearing_ambiguous: no birth
  std::uint32_t confirmations = 0;
  std::uint32_t confirmations_mover = 0;  ///< of which by the mover rule (mover_confirm_cov_ratio)
  std::uint32_t births_mover_wide = 0;    ///< births of a mover's detection outside the view (mover_fov_half_angle_rad)
  std::uint32_t deaths_covariance = 0;
  std::uint32_t deaths_fov = 0;
  std::uint32_t coasting_outside_fov = 0;  ///< track-frames of confirmed tracks kept outside the view
  std::uint32_t deaths_merged = 0;         ///< duplicates of another track removed
  std::uint32_t numerical_failures = 0;  ///< update refused (S not PD / non-finite): treated as a miss or track dropped
};

class Tracker {
 public:
  TrackerStatus init(const TrackerConfig& config) noexcept;
  TrackerStatus process(const dsp::DetectionList& detections, const EgoMotion& ego, TrackList& out) noexcept;

  [[nodiscard]] const TrackerCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] const TrackerConfig& config() const noexcept { return config_; }
  /// Live tracks (tentative and confirmed).
  [[nodiscard]] std::uint8_t track_count() const noexcept { return count_; }

  /// Internal state of track slot i < track_count(), for tests and logs:
  /// state vector (N = 4 or 6 used) and covariance.
  struct Slot {
    StateVector<6> x = StateVector<6>::Zero();
    StateMatrix<6> P = StateMatrix<6>::Zero();
    std::uint16_t id = 0;
    TrackState state = TrackState::kTentative;
    std::uint32_t age_frames = 0;
    std::uint32_t misses = 0;
    float noise_scale = 1.0F;  ///< SNR variance scale of the last associated detection
    /// Consecutive associated detections after which the track's radial velocity over ground said mover
    /// (mover_state; 0: the last one said static); misses keep it.
    std::uint8_t mover_hits = 0;
    /// The same run counted at max(mover_min_radial_speed_mps, mover_confirm_min_radial_speed_mps):
    /// the hits mover_confirm_cov_ratio's confirmation counts.
    std::uint8_t confirm_hits = 0;
  };
  [[nodiscard]] const Slot& slot(std::uint8_t i) const noexcept { return slots_[i]; }

 private:
  template <int N>
  void run_frame(const EgoMotion& ego, float dt_s) noexcept;
  void birth(std::uint8_t det, const EgoMotion& ego) noexcept;
  void manage() noexcept;
  void write_output(const EgoMotion& ego, bool ego_known, float ego_var, TrackList& out) const noexcept;
  [[nodiscard]] MeasurementMatrix measurement_noise(const dsp::Detection& d, float& noise_scale) const noexcept;
  /// R of a detection paired with a track: the bearing variance at the track's predicted bearing.
  [[nodiscard]] MeasurementMatrix pair_noise(const MeasurementMatrix& R, float noise_scale,
                                             float predicted_bearing_rad) const noexcept;
  [[nodiscard]] float measurement_pos_trace(const Slot& s, float range_m, float bearing_rad) const noexcept;
  [[nodiscard]] bool in_fov(float range_m, float bearing_rad) const noexcept;
  /// The view of a mover's track or detection (mover_fov_half_angle_rad).
  [[nodiscard]] bool in_mover_fov(float range_m, float bearing_rad) const noexcept;
  /// Whether a detection's Doppler says it moves over ground (mover_min_radial_speed_mps).
  [[nodiscard]] bool mover_doppler(const dsp::Detection& d, const EgoMotion& ego, float radial_var) const noexcept;
  /// The same test on a track's filtered state: its radial velocity over ground and that velocity's variance.
  [[nodiscard]] bool mover_state(const Slot& t, float min_speed_mps) const noexcept;
  /// The confirmation's mover threshold: max(mover_min_radial_speed_mps, mover_confirm_min_radial_speed_mps).
  [[nodiscard]] float confirm_min_speed_mps() const noexcept;
  /// Whether this frame's mover hits count for the looser confirmation (mover_confirm_ego_frames).
  [[nodiscard]] bool ego_settled() const noexcept;
  [[nodiscard]] std::uint16_t next_id() noexcept;
  void clear_tracks() noexcept;

  TrackerConfig config_{};
  bool initialised_ = false;
  bool have_time_ = false;
  std::uint64_t last_timestamp_us_ = 0;
  std::uint16_t last_id_ = 0;
  EgoMotion last_ego_{};  ///< ego motion of the last processed frame (for rejected frames' output)
  bool last_ego_known_ = false;
  float last_ego_var_ = 0.0F;
  float frame_ego_var_ = 0.0F;
  bool frame_ego_known_ = false;  ///< ego velocity variance of the current frame, m^2/s^2 per axis
  /// Consecutive frames with a valid ego velocity, this one included (saturating at 255).
  std::uint8_t ego_valid_frames_ = 0;
  std::uint8_t count_ = 0;
  std::array<Slot, kMaxTracks> slots_{};
  TrackerCounters counters_{};

  // Per-frame working storage (static, sized by the capacities).
  std::array<dsp::Detection, kMaxDetections> dets_{};
  std::uint8_t det_count_ = 0;
  std::array<bool, kMaxDetections> det_used_{};      ///< assigned, or inside some track's gate
  std::array<bool, kMaxDetections> det_on_ridge_{};  ///< bearing_ambiguous: no birth
  std::array<bool, kMaxDetections> det_mover_{};     ///< Doppler of a mover (mover_doppler)
  AssignmentSolver::CostMatrix cost_{};
  AssignmentSolver::RowAssignment assignment_{};
  AssignmentSolver solver_{};
};

}  // namespace radavoid::tracking
