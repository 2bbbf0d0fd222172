#pragma once
/// @file
/// The tracker's configuration keys and the ranges of its other fields
/// (name, range, meaning), written here once: Tracker::init checks these
/// ranges with the tables and adds only the rules that join several fields;
/// the firmware's key = value parser (firmware/config) uses kTrackerKeys.

#include <string_view>

#include "common/config_key.hpp"
#include "common/physics.hpp"
#include "tracking/tracker.hpp"

namespace radavoid::tracking {

inline constexpr std::string_view kMotionModelNames[] = {"cv", "ca"};
static_assert(static_cast<int>(MotionModel::kConstantAcceleration) == 1);

using TrackerKey = keys::Key<TrackerConfig>;

/// The keys, in the order the configuration text lists them.
inline constexpr TrackerKey kTrackerKeys[] = {
    keys::enum_key<&TrackerConfig::motion_model>("tracker.motion_model", kMotionModelNames,
                                                 "constant velocity or constant acceleration"),
    keys::float_key("tracker.accel_psd_m2ps3", &TrackerConfig::accel_psd_m2ps3, 0.0F, true, 100.0F, false,
                    "CV white acceleration PSD, m^2/s^3"),
    keys::float_key("tracker.jerk_psd_m2ps5", &TrackerConfig::jerk_psd_m2ps5, 0.0F, true, 1000.0F, false,
                    "CA white jerk PSD, m^2/s^5"),
    keys::float_key("tracker.range_sigma_m", &TrackerConfig::range_sigma_m, 0.0F, true, 2.0F, false,
                    "range noise at the reference SNR, m"),
    keys::float_key("tracker.bearing_sigma_rad", &TrackerConfig::bearing_sigma_rad, 0.0F, true, 0.5F, false,
                    "bearing noise on boresight, rad"),
    keys::float_key("tracker.bearing_sigma_slope", &TrackerConfig::bearing_sigma_slope, 0.0F, false, 1.0F, false,
                    "bearing sigma growth per rad of bearing"),
    keys::float_key("tracker.radial_velocity_sigma_mps", &TrackerConfig::radial_velocity_sigma_mps, 0.0F, true, 5.0F,
                    false, "radial velocity noise, m/s"),
    keys::float_key("tracker.snr_reference_db", &TrackerConfig::snr_reference_db, 0.0F, false, 60.0F, false,
                    "SNR at which the sigmas hold, dB"),
    keys::float_key("tracker.max_noise_scale", &TrackerConfig::max_noise_scale, 1.0F, false, 100.0F, false,
                    "largest low-SNR variance scale"),
    keys::float_key("tracker.detection_probability", &TrackerConfig::detection_probability, 0.0F, true, 1.0F, true,
                    "P_D of the missed-detection cost"),
    keys::float_key("tracker.gate_mahalanobis_sq", &TrackerConfig::gate_mahalanobis_sq, 0.0F, true, 100.0F, false,
                    "association gate, squared Mahalanobis"),
    keys::float_key("tracker.fov_half_angle_rad", &TrackerConfig::fov_half_angle_rad, 0.0F, true, 0.5F * kPi, false,
                    "field of view half angle, rad"),
    keys::float_key("tracker.min_range_m", &TrackerConfig::min_range_m, 0.0F, false, 100.0F, false,
                    "births from this range on, m"),
    keys::float_key("tracker.max_range_m", &TrackerConfig::max_range_m, 0.0F, true, 100.0F, false,
                    "births up to this range, m"),
    keys::float_key("tracker.confirm_cov_ratio", &TrackerConfig::confirm_cov_ratio, 0.0F, true, 1.0F, true,
                    "confirmation: trace(P) / trace(R) below this"),
    keys::float_key("tracker.delete_pos_sigma_m", &TrackerConfig::delete_pos_sigma_m, 0.0F, true, 20.0F, false,
                    "a track dies above this position sigma, m"),
    keys::bool_key("tracker.coast_outside_fov", &TrackerConfig::coast_outside_fov,
                   "confirmed tracks leaving the view are predicted until too uncertain"),
    keys::float_key("tracker.ego_velocity_sigma_mps", &TrackerConfig::ego_velocity_sigma_mps, 0.0F, false, 5.0F, false,
                    "sigma of a valid ego velocity, m/s"),
    keys::float_key("tracker.max_dt_s", &TrackerConfig::max_dt_s, 0.0F, true, 10.0F, false,
                    "a longer frame gap resets the tracker, s"),
    keys::float_key("tracker.birth_min_snr_db", &TrackerConfig::birth_min_snr_db, 0.0F, false, 60.0F, false,
                    "weakest detection that starts a track, dB"),
    keys::float_key("tracker.mover_min_radial_speed_mps", &TrackerConfig::mover_min_radial_speed_mps, 0.0F, false,
                    10.0F, false, "a mover's detection: radial speed over ground at least this, m/s"),
    keys::float_key("tracker.mover_fov_half_angle_rad", &TrackerConfig::mover_fov_half_angle_rad, 0.0F, true,
                    0.5F * kPi, false, "view of movers' births and tracks, rad (the view or more)"),
    keys::float_key("tracker.mover_confirm_cov_ratio", &TrackerConfig::mover_confirm_cov_ratio, 0.0F, true, 1.0F, true,
                    "confirmation of a track with mover hits: trace(P) / trace(R) below this"),
    keys::float_key("tracker.mover_confirm_min_radial_speed_mps", &TrackerConfig::mover_confirm_min_radial_speed_mps,
                    0.0F, false, 10.0F, false,
                    "mover_confirm_cov_ratio counts mover hits at least this fast over ground (radially), m/s "
                    "(0: every mover hit)"),
    keys::integer_key("tracker.mover_confirm_ego_frames", &TrackerConfig::mover_confirm_ego_frames, 0, 255,
                      "mover_confirm_cov_ratio counts mover hits only after the ego velocity has been valid this "
                      "many frames in a row (0: off)"),
    keys::float_key("tracker.mover_confirm_min_range_m", &TrackerConfig::mover_confirm_min_range_m, 0.0F, false, 20.0F,
                    false, "mover_confirm_cov_ratio counts mover hits only of tracks at least this far, m (0: off)"),
};

/// The fields without a configuration key: their ranges (meaning: the struct's comments), checked by
/// init() like the keys'.
inline constexpr TrackerKey kTrackerLimits[] = {
    keys::float_key("tracker.init_velocity_sigma_mps", &TrackerConfig::init_velocity_sigma_mps, 0.0F, true, 20.0F,
                    false, ""),
    keys::float_key("tracker.init_accel_sigma_mps2", &TrackerConfig::init_accel_sigma_mps2, 0.0F, true, 50.0F, false,
                    ""),
    keys::float_key("tracker.tentative_delete_cov_ratio", &TrackerConfig::tentative_delete_cov_ratio, 1.0F, true,
                    100.0F, false, ""),
    keys::float_key("tracker.merge_mahalanobis_sq", &TrackerConfig::merge_mahalanobis_sq, 0.0F, false, 100.0F, false,
                    ""),
    keys::float_key("tracker.birth_exclusion_mahalanobis_sq", &TrackerConfig::birth_exclusion_mahalanobis_sq, 0.0F,
                    false, 1000.0F, false, ""),
    keys::float_key("tracker.unknown_ego_velocity_sigma_mps", &TrackerConfig::unknown_ego_velocity_sigma_mps, 0.0F,
                    true, 20.0F, false, ""),
    keys::float_key("tracker.max_detection_range_m", &TrackerConfig::max_detection_range_m, 0.0F, true, 1000.0F, false,
                    ""),
    keys::float_key("tracker.max_radial_velocity_mps", &TrackerConfig::max_radial_velocity_mps, 0.0F, true, 300.0F,
                    false, ""),
    keys::float_key("tracker.max_ego_speed_mps", &TrackerConfig::max_ego_speed_mps, 0.0F, true, 300.0F, false, ""),
    keys::float_key("tracker.max_ego_yaw_rate_rps", &TrackerConfig::max_ego_yaw_rate_rps, 0.0F, true, 100.0F, false,
                    ""),
    keys::integer_key("tracker.mover_confirm_hits", &TrackerConfig::mover_confirm_hits, 1, 100, ""),
};

}  // namespace radavoid::tracking
