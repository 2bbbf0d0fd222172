#include "tracking/tracker.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "common/assert.hpp"
#include "common/portable_math.hpp"
#include "tracking/tracker_keys.hpp"

namespace radavoid::tracking {
namespace {

constexpr float kPi = 3.14159265358979F;
constexpr float kInf = std::numeric_limits<float>::infinity();
/// A mover's radial velocity over ground lies beyond this many sigmas of its noise (with the absolute
/// floor mover_min_radial_speed_mps): 1.5 lets a walker's 0.5 m/s pass at the reference SNR (sigma
/// 0.27 m/s with the own velocity's), while a static return passes once in 7 frames and its track's
/// filtered estimate (confirmation needs mover_confirm_hits in a row) far more rarely.
constexpr float kMoverSigmasSq = 1.5F * 1.5F;
/// Consecutive missed frames a mover's track outside the view survives.
constexpr std::uint32_t kWideViewMaxMisses = 1U;
/// A static track predicted more than kBeamHalfRad off the nose (outside the
/// antenna's beam, about +-32 degrees) updated by a hit marked
/// bearing_ambiguous takes its range and radial velocity, not its bearing
/// (bearing sigma at least kAmbiguousBearingSigmaRad, about half the view):
/// such a hit's cell holds two reflectors at one range, its bearing jumps
/// between them, and it pulled a pole's track leaving the beam onto its
/// neighbour, leaving the pole with no obstacle (docs/method.md, section 7).
constexpr float kBeamHalfRad = 0.56F;
constexpr float kAmbiguousBearingSigmaRad = 0.5F;

void bump(std::uint32_t& counter) noexcept {
  if (counter != std::numeric_limits<std::uint32_t>::max()) ++counter;
}

bool finite(const dsp::Detection& d) noexcept {
  return std::isfinite(d.range_m) && std::isfinite(d.bearing_rad) && std::isfinite(d.radial_velocity_mps) &&
         std::isfinite(d.snr_db);
}

}  // namespace

TrackerStatus Tracker::init(const TrackerConfig& c) noexcept {
  initialised_ = false;
  // Each field's own range: tracker_keys.hpp; here only the rules joining fields.
  const bool ok = keys::first_out_of_range(kTrackerKeys, c) == nullptr &&
                  keys::first_out_of_range(kTrackerLimits, c) == nullptr && c.min_range_m < c.max_range_m;
  if (!ok) return TrackerStatus::kInvalidConfig;
  config_ = c;
  counters_ = {};
  have_time_ = false;
  last_timestamp_us_ = 0;
  last_id_ = 0;
  clear_tracks();
  last_ego_ = {};
  last_ego_var_ = 0.0F;
  ego_valid_frames_ = 0;
  initialised_ = true;
  return TrackerStatus::kOk;
}

void Tracker::clear_tracks() noexcept {
  count_ = 0;
  for (auto& s : slots_) s = Slot{};
}

std::uint16_t Tracker::next_id() noexcept {
  // Ids count up and wrap after 65535 births; an id still alive is skipped.
  for (std::size_t attempt = 0; attempt <= kMaxTracks; ++attempt) {
    ++last_id_;
    if (last_id_ == 0) last_id_ = 1;
    bool live = false;
    for (std::uint8_t i = 0; i < count_; ++i) live = live || (slots_[i].id == last_id_);
    if (!live) return last_id_;
  }
  RADAVOID_ASSERT(false);  // at most kMaxTracks ids are alive
  return last_id_;
}

bool Tracker::in_fov(float range_m, float bearing_rad) const noexcept {
  return range_m >= config_.min_range_m && range_m <= config_.max_range_m &&
         std::fabs(bearing_rad) <= config_.fov_half_angle_rad;
}

bool Tracker::in_mover_fov(float range_m, float bearing_rad) const noexcept {
  const float half = config_.mover_fov_half_angle_rad > config_.fov_half_angle_rad ? config_.mover_fov_half_angle_rad
                                                                                   : config_.fov_half_angle_rad;
  return range_m >= config_.min_range_m && range_m <= config_.max_range_m && std::fabs(bearing_rad) <= half;
}

bool Tracker::mover_doppler(const dsp::Detection& d, const EgoMotion& ego, float radial_var) const noexcept {
  if (!ego.valid) return false;
  // v_r = u . (v_abs - v_ego): the radial velocity over ground is u . v_abs = v_r + u . v_ego.
  float c = 1.0F;
  float s = 0.0F;
  repeatable::sincosf(d.bearing_rad, s, c);
  const float g = d.radial_velocity_mps + c * ego.vx_mps + s * ego.vy_mps;
  const float g2 = g * g;
  const float min2 = config_.mover_min_radial_speed_mps * config_.mover_min_radial_speed_mps;
  return g2 >= min2 && g2 > kMoverSigmasSq * radial_var;
}

bool Tracker::ego_settled() const noexcept {
  return ego_valid_frames_ >= config_.mover_confirm_ego_frames;
}

float Tracker::confirm_min_speed_mps() const noexcept {
  return config_.mover_confirm_min_radial_speed_mps > config_.mover_min_radial_speed_mps
             ? config_.mover_confirm_min_radial_speed_mps
             : config_.mover_min_radial_speed_mps;
}

bool Tracker::mover_state(const Slot& t, float min_speed_mps) const noexcept {
  if (!frame_ego_known_) return false;
  // The track's radial velocity over ground, u . v_abs, and its variance u^T P_v u: filtered over the
  // track's detections, so one noisy Doppler neither makes nor unmakes a mover.
  const float r = std::sqrt(t.x(0) * t.x(0) + t.x(1) * t.x(1));
  if (!(r > 0.0F)) return false;
  const float c = t.x(0) / r;
  const float s = t.x(1) / r;
  const float g = c * t.x(2) + s * t.x(3);
  const float var = c * c * t.P(2, 2) + 2.0F * c * s * t.P(2, 3) + s * s * t.P(3, 3);
  const float g2 = g * g;
  const float min2 = min_speed_mps * min_speed_mps;
  return g2 >= min2 && g2 > kMoverSigmasSq * var;
}

MeasurementMatrix Tracker::measurement_noise(const dsp::Detection& d, float& noise_scale) const noexcept {
  // Variance scale 10^((ref - snr)/10), at least 1 (no power function for
  // the usual strong returns).
  float scale = 1.0F;
  if (d.snr_db < config_.snr_reference_db)
    scale = repeatable::expf(0.230258509F * (config_.snr_reference_db - d.snr_db));
  if (scale > config_.max_noise_scale) scale = config_.max_noise_scale;
  noise_scale = scale;
  const float sb = config_.bearing_sigma_rad + config_.bearing_sigma_slope * std::fabs(d.bearing_rad);
  MeasurementMatrix R = MeasurementMatrix::Zero();
  R(0, 0) = scale * config_.range_sigma_m * config_.range_sigma_m;
  R(1, 1) = scale * sb * sb;
  // The ego velocity enters the predicted radial velocity: its error adds here.
  R(2, 2) = scale * config_.radial_velocity_sigma_mps * config_.radial_velocity_sigma_mps + frame_ego_var_;
  return R;
}

MeasurementMatrix Tracker::pair_noise(const MeasurementMatrix& R, float noise_scale,
                                      float predicted_bearing_rad) const noexcept {
  // The bearing sigma grows toward the edge of the view with the true angle,
  // best known from the track's prediction. Taken from the detection's own
  // bearing, an outlier far to the side (the wrong lobe of a close, extended
  // walker's return) would come with a sigma wide enough to pass the gate,
  // pull the track out of the view and end it.
  const float sb = config_.bearing_sigma_rad + config_.bearing_sigma_slope * std::fabs(predicted_bearing_rad);
  MeasurementMatrix out = R;
  out(1, 1) = noise_scale * sb * sb;
  return out;
}

float Tracker::measurement_pos_trace(const Slot& s, float range_m, float bearing_rad) const noexcept {
  const float r2 = range_m * range_m;
  const float bearing = bearing_rad;
  const float sb = config_.bearing_sigma_rad + config_.bearing_sigma_slope * std::fabs(bearing);
  return s.noise_scale * (config_.range_sigma_m * config_.range_sigma_m + r2 * sb * sb);
}

TrackerStatus Tracker::process(const dsp::DetectionList& detections, const EgoMotion& ego, TrackList& out) noexcept {
  out.count = 0;
  out.timestamp_us = detections.timestamp_us;
  if (!initialised_) return TrackerStatus::kNotInitialised;
  bump(counters_.frames);

  TrackerStatus status = TrackerStatus::kOk;
  float dt_s = 0.0F;
  if (have_time_) {
    const auto max_dt_us = static_cast<std::uint64_t>(config_.max_dt_s * 1e6F);
    if (detections.timestamp_us < last_timestamp_us_ && last_timestamp_us_ - detections.timestamp_us > max_dt_us) {
      // The clock jumped back by more than a frame gap (a restarted source):
      // start again on the new time base rather than reject every frame.
      bump(counters_.time_gap_resets);
      clear_tracks();
      status = TrackerStatus::kTimeGapReset;
    } else if (detections.timestamp_us <= last_timestamp_us_) {
      bump(counters_.frames_rejected_timestep);
      write_output(last_ego_, last_ego_known_, last_ego_var_, out);
      out.timestamp_us = last_timestamp_us_;
      return TrackerStatus::kBadTimestep;
    }
    if (status != TrackerStatus::kTimeGapReset) {
      const std::uint64_t diff_us = detections.timestamp_us - last_timestamp_us_;
      const float dt = static_cast<float>(diff_us) * 1e-6F;
      if (dt > config_.max_dt_s) {
        bump(counters_.time_gap_resets);
        clear_tracks();
        status = TrackerStatus::kTimeGapReset;
      } else {
        dt_s = dt;
      }
    }
  }
  last_timestamp_us_ = detections.timestamp_us;
  have_time_ = true;

  // Ego motion: used only when flagged valid and plausible.
  EgoMotion used{};
  bool ego_known = false;
  if (ego.valid) {
    const float speed2 = ego.vx_mps * ego.vx_mps + ego.vy_mps * ego.vy_mps;
    if (std::isfinite(speed2) && std::isfinite(ego.yaw_rate_rps) &&
        speed2 <= config_.max_ego_speed_mps * config_.max_ego_speed_mps &&
        std::fabs(ego.yaw_rate_rps) <= config_.max_ego_yaw_rate_rps && ego.velocity_sigma_mps >= 0.0F &&
        ego.velocity_sigma_mps <= 5.0F) {
      used = ego;
      ego_known = true;
    } else {
      bump(counters_.ego_rejected);
      if (status == TrackerStatus::kOk) status = TrackerStatus::kInputRejected;
    }
  }
  if (!ego_known) {
    bump(counters_.ego_unknown_frames);
    used = {};
  }
  used.valid = ego_known;
  frame_ego_known_ = ego_known;
  if (!ego_known) {
    ego_valid_frames_ = 0;
  } else if (ego_valid_frames_ < 255U) {
    ++ego_valid_frames_;
  }
  float sigma = config_.unknown_ego_velocity_sigma_mps;
  if (ego_known) sigma = ego.velocity_sigma_mps > 0.0F ? ego.velocity_sigma_mps : config_.ego_velocity_sigma_mps;
  frame_ego_var_ = sigma * sigma;

  // Detections: copy the plausible ones.
  std::size_t n_in = detections.count;
  if (n_in > kMaxDetections) {
    bump(counters_.detection_count_invalid);
    n_in = kMaxDetections;
    if (status == TrackerStatus::kOk) status = TrackerStatus::kInputRejected;
  }
  det_count_ = 0;
  for (std::size_t j = 0; j < n_in; ++j) {
    const dsp::Detection& d = detections.items[j];
    const bool ok = finite(d) && d.range_m > 0.0F && d.range_m <= config_.max_detection_range_m &&
                    std::fabs(d.bearing_rad) <= 0.5F * kPi &&
                    std::fabs(d.radial_velocity_mps) <= config_.max_radial_velocity_mps;
    if (!ok) {
      bump(counters_.detections_rejected);
      if (status == TrackerStatus::kOk) status = TrackerStatus::kInputRejected;
      continue;
    }
    // A cell along an extended reflector's ridge (dsp::row_scan) is no point
    // target: its range is the cell's centre and its cell may hold several
    // directions (a wall on both sides of its nearest point, poles in a row
    // along the line of sight). It neither starts nor feeds a track (it is
    // marked bearing_ambiguous too: no occupancy point).
    if (d.extent) {
      bump(counters_.extent_cells_skipped);
      continue;
    }
    dets_[det_count_] = d;
    det_used_[det_count_] = false;
    ++det_count_;
  }
  // A hit whose cell holds several bearings (dsp::Detection::bearing_ambiguous;
  // in a corridor a cell holding both walls, its one bearing between them)
  // feeds a track it falls in the gate of but starts none. A peak next to an
  // extent cell is a point target like any other: between two poles two or three
  // range cells apart at one Doppler the row scan reports the cells between them as
  // a ridge, and its peaks are the poles (refusing them a birth cost `slalom`
  // its pole tracks; a wall's own peak whose cell holds the wall on both sides
  // of its nearest point is marked ambiguous).
  for (std::uint8_t j = 0; j < det_count_; ++j) det_on_ridge_[j] = dets_[j].bearing_ambiguous;

  if (config_.motion_model == MotionModel::kConstantVelocity) {
    run_frame<4>(used, dt_s);
  } else {
    run_frame<6>(used, dt_s);
  }
  manage();
  for (std::uint8_t j = 0; j < det_count_; ++j) {
    if (det_used_[j]) continue;
    // Outside the view only a mover's detection, inside the movers' view, starts a track.
    const bool wide = !in_fov(dets_[j].range_m, dets_[j].bearing_rad);
    if (wide && !(det_mover_[j] && in_mover_fov(dets_[j].range_m, dets_[j].bearing_rad))) continue;
    if (det_on_ridge_[j]) {
      bump(counters_.births_on_ridge);
      continue;
    }
    if (dets_[j].snr_db < config_.birth_min_snr_db) {
      bump(counters_.births_weak);
      continue;
    }
    if (wide && count_ < kMaxTracks) bump(counters_.births_mover_wide);
    birth(j, used);
  }

  last_ego_ = used;
  last_ego_known_ = ego_known;
  last_ego_var_ = frame_ego_var_;
  write_output(used, ego_known, frame_ego_var_, out);
  return status;
}

template <int N>
void Tracker::run_frame(const EgoMotion& ego, float dt_s) noexcept {
  const float psd =
      config_.motion_model == MotionModel::kConstantVelocity ? config_.accel_psd_m2ps3 : config_.jerk_psd_m2ps5;
  const PredictionNoise noise{psd, frame_ego_var_};

  std::array<MeasurementVector, kMaxTracks> z_hat;
  std::array<MeasurementJacobian<N>, kMaxTracks> H;
  std::array<MeasurementMatrix, kMaxTracks> HPHt;
  std::array<bool, kMaxTracks> usable{};
  for (std::uint8_t i = 0; i < count_; ++i) {
    Slot& s = slots_[i];
    StateVector<N> x = s.x.template head<N>();
    StateMatrix<N> P = s.P.template topLeftCorner<N, N>();
    if (dt_s > 0.0F) {
      predict_state<N>(x, P, dt_s, ego, noise);
      s.x.template head<N>() = x;
      s.P.template topLeftCorner<N, N>() = P;
    }
    usable[i] = predict_measurement<N>(x, ego, z_hat[i], H[i]);
    if (usable[i]) {
      const MeasurementMatrix m = H[i] * P * H[i].transpose();
      HPHt[i] = 0.5F * (m + m.transpose());
    }
  }

  std::array<MeasurementVector, kMaxDetections> z;
  std::array<MeasurementMatrix, kMaxDetections> R;
  std::array<float, kMaxDetections> scale;
  for (std::uint8_t j = 0; j < det_count_; ++j) {
    z[j] << dets_[j].range_m, dets_[j].bearing_rad, dets_[j].radial_velocity_mps;
    R[j] = measurement_noise(dets_[j], scale[j]);
    det_mover_[j] = mover_doppler(dets_[j], ego, R[j](2, 2));
  }

  // Cost matrix (docs/method.md section 3): association block, then the
  // missed-detection diagonal; +inf for gated pairs and off the diagonal.
  const float miss_cost = -repeatable::logf(1.0F - config_.detection_probability);
  const float gate = config_.gate_mahalanobis_sq;
  const float outer = gate > config_.birth_exclusion_mahalanobis_sq ? gate : config_.birth_exclusion_mahalanobis_sq;
  const std::size_t cols = static_cast<std::size_t>(det_count_) + count_;
  for (std::uint8_t i = 0; i < count_; ++i) {
    auto& row = cost_[i];
    for (std::uint8_t j = 0; j < det_count_; ++j) {
      row[j] = kInf;
      if (!usable[i]) continue;
      const MeasurementVector nu = innovation(z[j], z_hat[i]);
      // Cheap necessary condition first: nu_k^2 / S_kk <= nu^T S^-1 nu.
      const MeasurementMatrix S = HPHt[i] + pair_noise(R[j], scale[j], z_hat[i](1));
      if (nu(0) * nu(0) > outer * S(0, 0) || nu(1) * nu(1) > outer * S(1, 1) || nu(2) * nu(2) > outer * S(2, 2)) {
        continue;
      }
      const MahalanobisResult m = mahalanobis_squared(nu, S);
      if (!m.valid) continue;
      // Close to a track, even outside its gate: never a birth (a duplicate).
      if (m.distance_squared <= config_.birth_exclusion_mahalanobis_sq) det_used_[j] = true;
      if (m.distance_squared <= gate) {
        row[j] = 0.5F * m.distance_squared;
        det_used_[j] = true;
      }
    }
    for (std::uint8_t k = 0; k < count_; ++k) row[det_count_ + k] = (k == i) ? miss_cost : kInf;
  }
  float total = 0.0F;
  const AssignmentStatus st = solver_.solve(cost_, count_, cols, assignment_, total);
  RADAVOID_ASSERT(st == AssignmentStatus::kOk);  // sizes within capacity, costs finite or +inf

  for (std::uint8_t i = 0; i < count_; ++i) {
    Slot& s = slots_[i];
    ++s.age_frames;
    const std::int16_t col = assignment_[i];
    bool hit = false;
    if (col >= 0 && col < det_count_) {
      const auto j = static_cast<std::uint8_t>(col);
      StateVector<N> x = s.x.template head<N>();
      StateMatrix<N> P = s.P.template topLeftCorner<N, N>();
      const MeasurementVector nu = innovation(z[j], z_hat[i]);
      bool updated = false;
      if (dets_[j].bearing_ambiguous && s.mover_hits == 0U && std::fabs(z_hat[i](1)) > kBeamHalfRad) {
        // Only such a hit's noise is modified (a copy with the bearing's widened).
        MeasurementMatrix Rj = pair_noise(R[j], scale[j], z_hat[i](1));
        Rj(1, 1) = std::max(Rj(1, 1), kAmbiguousBearingSigmaRad * kAmbiguousBearingSigmaRad);
        updated = update_state<N>(x, P, nu, H[i], Rj);
      } else {
        updated = update_state<N>(x, P, nu, H[i], pair_noise(R[j], scale[j], z_hat[i](1)));
      }
      if (updated) {
        s.x.template head<N>() = x;
        s.P.template topLeftCorner<N, N>() = P;
        s.noise_scale = scale[j];
        hit = true;
      } else {
        bump(counters_.numerical_failures);
      }
    }
    s.misses = hit ? 0U : s.misses + 1U;
    if (hit) {
      s.mover_hits = mover_state(s, config_.mover_min_radial_speed_mps)
                         ? static_cast<std::uint8_t>(s.mover_hits < 255U ? s.mover_hits + 1U : 255U)
                         : 0U;
      const float range2_m2 = s.x(0) * s.x(0) + s.x(1) * s.x(1);
      const float min_range2_m2 = config_.mover_confirm_min_range_m * config_.mover_confirm_min_range_m;
      s.confirm_hits =
          s.mover_hits > 0U && ego_settled() && range2_m2 >= min_range2_m2 && mover_state(s, confirm_min_speed_mps())
              ? static_cast<std::uint8_t>(s.confirm_hits < 255U ? s.confirm_hits + 1U : 255U)
              : 0U;
    }
  }
}

void Tracker::manage() noexcept {
  const float delete_trace = config_.delete_pos_sigma_m * config_.delete_pos_sigma_m;
  std::array<bool, kMaxTracks> keep{};
  for (std::uint8_t i = 0; i < count_; ++i) {
    Slot& s = slots_[i];
    keep[i] = true;
    if (!s.x.allFinite() || !s.P.allFinite()) {
      bump(counters_.numerical_failures);
      keep[i] = false;
      continue;
    }
    const float range = std::sqrt(s.x(0) * s.x(0) + s.x(1) * s.x(1));
    const float bearing = repeatable::atan2f(s.x(1), s.x(0));
    const float pos_trace = s.P(0, 0) + s.P(1, 1);
    const float meas_trace = measurement_pos_trace(s, range, bearing);
    const bool coast = config_.coast_outside_fov && s.state == TrackState::kConfirmed && range <= config_.max_range_m;
    // A mover's track lives in the movers' wider view while its detections come (one missed frame
    // allowed): out there it is seen, not coasted (coast_outside_fov is that, and off by default).
    const bool view =
        in_fov(range, bearing) || (s.mover_hits > 0U && s.misses <= kWideViewMaxMisses && in_mover_fov(range, bearing));
    // Doppler-gated confirmation: a run of mover hits is evidence no static clutter gives.
    const float confirm_ratio =
        s.confirm_hits >= config_.mover_confirm_hits && config_.mover_confirm_cov_ratio > config_.confirm_cov_ratio
            ? config_.mover_confirm_cov_ratio
            : config_.confirm_cov_ratio;
    if (!view && !coast) {
      bump(counters_.deaths_fov);
      keep[i] = false;
    } else if (!view) {
      // Unobservable, not gone: predicted until its covariance says otherwise.
      if (pos_trace > delete_trace) {
        bump(counters_.deaths_covariance);
        keep[i] = false;
      } else {
        bump(counters_.coasting_outside_fov);
      }
    } else if (pos_trace > delete_trace ||
               (s.state == TrackState::kTentative && pos_trace > config_.tentative_delete_cov_ratio * meas_trace)) {
      bump(counters_.deaths_covariance);
      keep[i] = false;
    } else if (s.state == TrackState::kTentative && pos_trace <= confirm_ratio * meas_trace) {
      s.state = TrackState::kConfirmed;
      bump(counters_.confirmations);
      if (pos_trace > config_.confirm_cov_ratio * meas_trace) bump(counters_.confirmations_mover);
    }
  }
  // Duplicates: two tracks whose positions and radial velocities agree
  // within the merge gate follow one object (they would share its
  // detections; the tangential velocity is too poorly observed to tell them
  // apart). The tentative, else the younger, goes.
  for (std::uint8_t i = 0; i < count_; ++i) {
    for (std::uint8_t k = static_cast<std::uint8_t>(i + 1); k < count_ && keep[i]; ++k) {
      if (!keep[k]) continue;
      const Slot& a = slots_[i];
      const Slot& b = slots_[k];
      const Eigen::Matrix<float, 4, 1> d = a.x.head<4>() - b.x.head<4>();
      const Eigen::Matrix<float, 4, 4> Psum = a.P.topLeftCorner<4, 4>() + b.P.topLeftCorner<4, 4>();
      const float gate_m = config_.merge_mahalanobis_sq;
      // Cheap necessary condition on the positions first.
      if (d(0) * d(0) > gate_m * Psum(0, 0) || d(1) * d(1) > gate_m * Psum(1, 1)) continue;
      const float r = std::sqrt(a.x(0) * a.x(0) + a.x(1) * a.x(1));
      if (!(r > 0.0F)) continue;
      Eigen::Matrix<float, 3, 4> J = Eigen::Matrix<float, 3, 4>::Zero();
      J(0, 0) = 1.0F;
      J(1, 1) = 1.0F;
      J(2, 2) = a.x(0) / r;
      J(2, 3) = a.x(1) / r;
      const MeasurementMatrix S = J * Psum * J.transpose();
      const MahalanobisResult m = mahalanobis_squared(J * d, 0.5F * (S + S.transpose()));
      if (!m.valid || m.distance_squared > gate_m) continue;
      bool drop_a;
      if (a.state != b.state) {
        drop_a = a.state == TrackState::kTentative;
      } else {
        drop_a = a.age_frames < b.age_frames;
      }
      keep[drop_a ? i : k] = false;
      bump(counters_.deaths_merged);
    }
  }
  std::uint8_t kept = 0;
  for (std::uint8_t i = 0; i < count_; ++i) {
    if (!keep[i]) continue;
    if (kept != i) slots_[kept] = slots_[i];
    ++kept;
  }
  count_ = kept;
}

void Tracker::birth(std::uint8_t det, const EgoMotion& ego) noexcept {
  if (count_ >= kMaxTracks) {
    bump(counters_.births_dropped_full);
    return;
  }
  const dsp::Detection& d = dets_[det];
  float scale = 1.0F;
  const MeasurementMatrix R = measurement_noise(d, scale);
  float c = 1.0F;
  float s = 0.0F;
  repeatable::sincosf(d.bearing_rad, s, c);
  const float r = d.range_m;
  Slot& t = slots_[count_];
  t = Slot{};
  t.id = next_id();
  t.noise_scale = scale;
  t.mover_hits = det_mover_[det] ? 1U : 0U;
  t.x(0) = r * c;
  t.x(1) = r * s;
  // Only the radial part of the object's own velocity is measured:
  // v_r = u . (v_abs - v_ego)  =>  u . v_abs = v_r + u . v_ego.
  const float v_radial = d.radial_velocity_mps + c * ego.vx_mps + s * ego.vy_mps;
  t.x(2) = v_radial * c;
  t.x(3) = v_radial * s;
  const float cmin = confirm_min_speed_mps();
  t.confirm_hits =
      t.mover_hits > 0U && ego_settled() && r >= config_.mover_confirm_min_range_m && v_radial * v_radial >= cmin * cmin
          ? 1U
          : 0U;
  // Position covariance J diag(sr^2, sb^2) J^T, J = [u, r u_perp].
  const float var_r = R(0, 0);
  const float var_t = r * r * R(1, 1);
  t.P(0, 0) = var_r * c * c + var_t * s * s;
  t.P(1, 1) = var_r * s * s + var_t * c * c;
  t.P(0, 1) = t.P(1, 0) = (var_r - var_t) * c * s;
  const float var_vr = R(2, 2);
  const float var_vt = config_.init_velocity_sigma_mps * config_.init_velocity_sigma_mps;
  t.P(2, 2) = var_vr * c * c + var_vt * s * s;
  t.P(3, 3) = var_vr * s * s + var_vt * c * c;
  t.P(2, 3) = t.P(3, 2) = (var_vr - var_vt) * c * s;
  if (config_.motion_model == MotionModel::kConstantAcceleration) {
    const float var_a = config_.init_accel_sigma_mps2 * config_.init_accel_sigma_mps2;
    t.P(4, 4) = var_a;
    t.P(5, 5) = var_a;
  }
  ++count_;
  bump(counters_.births);
}

void Tracker::write_output(const EgoMotion& ego, bool ego_known, float ego_var, TrackList& out) const noexcept {
  out.count = count_;
  for (std::uint8_t i = 0; i < count_; ++i) {
    const Slot& s = slots_[i];
    Track& t = out.items[i];
    t.id = s.id;
    t.state = s.state;
    t.x_m = s.x(0);
    t.y_m = s.x(1);
    t.vx_abs_mps = s.x(2);
    t.vy_abs_mps = s.x(3);
    // Relative velocity: v_abs - v_ego - omega x p, omega x p = (-omega y, omega x).
    t.vx_mps = s.x(2) - ego.vx_mps + ego.yaw_rate_rps * s.x(1);
    t.vy_mps = s.x(3) - ego.vy_mps - ego.yaw_rate_rps * s.x(0);
    t.pos_cov_m2[0][0] = s.P(0, 0);
    t.pos_cov_m2[0][1] = s.P(0, 1);
    t.pos_cov_m2[1][0] = s.P(1, 0);
    t.pos_cov_m2[1][1] = s.P(1, 1);
    t.vel_cov_m2ps2[0][0] = s.P(2, 2) + ego_var;
    t.vel_cov_m2ps2[0][1] = s.P(2, 3);
    t.vel_cov_m2ps2[1][0] = s.P(3, 2);
    t.vel_cov_m2ps2[1][1] = s.P(3, 3) + ego_var;
    t.age_frames = s.age_frames;
    t.misses = s.misses;
    t.abs_velocity_valid = ego_known;
  }
}

}  // namespace radavoid::tracking
