#pragma once
/// @file
/// The world model's configuration keys and the ranges of its other fields,
/// written here once: WorldModel::init checks them with the tables; the
/// firmware's key = value parser uses kWorldModelKeys.

#include "common/config_key.hpp"
#include "tracking/world_model.hpp"

namespace radavoid::tracking {

using WorldModelKey = keys::Key<WorldModelConfig>;

/// The keys, in the order the configuration text lists them.
inline constexpr WorldModelKey kWorldModelKeys[] = {
    keys::float_key("world.max_age_s", &WorldModelConfig::max_age_s, 0.0F, false, 60.0F, false,
                    "an object unseen this long is forgotten, s"),
    keys::float_key("world.max_sigma_m", &WorldModelConfig::max_sigma_m, 0.0F, true, 5.0F, false,
                    "an object whose position sigma passes this is forgotten, m"),
    keys::float_key("world.drift_per_m", &WorldModelConfig::drift_per_m, 0.0F, false, 1.0F, false,
                    "position sigma growth per metre flown unseen"),
    keys::float_key("world.ego_corr_time_s", &WorldModelConfig::ego_corr_time_s, 0.0F, false, 10.0F, false,
                    "correlation time of the own-velocity error, s"),
    keys::float_key("world.in_view_grace_s", &WorldModelConfig::in_view_grace_s, 0.0F, false, 10.0F, false,
                    "an object in view without a track this long is gone, s"),
    keys::float_key("world.static_gate_sq", &WorldModelConfig::static_gate_sq, 0.0F, true, 100.0F, false,
                    "squared Mahalanobis residual that fits a static object"),
    keys::float_key("world.static_llr", &WorldModelConfig::static_llr_threshold, 0.0F, false, 100.0F, false,
                    "log-likelihood ratio static : moving above which an object is static"),
    keys::float_key("world.static_speed_mps", &WorldModelConfig::static_speed_mps, 0.0F, false, 10.0F, false,
                    "velocity sigma over ground of a static object's track, m/s"),
    keys::float_key("world.occupancy_static_tol_mps", &WorldModelConfig::occupancy_static_tol_mps, 0.0F, true, 5.0F,
                    false, "radial-velocity tolerance of a static return for the occupancy, m/s"),
    keys::float_key("world.occupancy_max_range_m", &WorldModelConfig::occupancy_max_range_m, 0.0F, true, 50.0F, false,
                    "farthest return put into the occupancy, m"),
    keys::float_key("world.occupancy_min_new_range_m", &WorldModelConfig::occupancy_min_new_range_m, 0.0F, false, 50.0F,
                    false, "nearest return that starts an occupancy point, m"),
    keys::float_key("world.occupancy_new_view_min_range_m", &WorldModelConfig::occupancy_new_view_min_range_m, 0.0F,
                    false, 50.0F, false,
                    "nearest return that starts an occupancy point in a sector that came into view (a turn) where "
                    "the return was already nearer than world.occupancy_min_new_range_m, m; at or above that: off"),
    keys::float_key("world.occupancy_new_view_max_bearing_rad", &WorldModelConfig::occupancy_new_view_max_bearing_rad,
                    0.0F, false, 3.1416F, false,
                    "... only within this far off the nose, past 45 deg only with no confirmed point or recent "
                    "static return at about its range past 45 deg on the other side (at the view's edge a close "
                    "wall's phase wraps round), rad"),
    keys::float_key("world.occupancy_max_age_s", &WorldModelConfig::occupancy_max_age_s, 0.0F, true, 60.0F, false,
                    "an occupancy point unseen this long is dropped, s"),
    keys::integer_key("world.occupancy_min_hits", &WorldModelConfig::occupancy_min_hits, 1, 255,
                      "returns before an occupancy point is an obstacle"),
    keys::float_key("world.occupancy_min_snr_db", &WorldModelConfig::occupancy_min_snr_db, 0.0F, false, 60.0F, false,
                    "weakest return put into the occupancy, dB"),
    keys::float_key("world.near_hold_s", &WorldModelConfig::near_hold_s, 0.0F, false, 10.0F, false,
                    "near-range evidence (a clipped frame) is held this long, s"),
    keys::float_key("world.free_max_range_m", &WorldModelConfig::free_max_range_m, 0.0F, true, 50.0F, false,
                    "farthest range a look with no return counts as seen empty, m"),
    keys::bool_key("world.surface_test", &WorldModelConfig::surface_test,
                   "decide tracks on a wall's specular point surfaces (static, their plane into the occupancy)"),
    keys::float_key("world.surface_extend_m", &WorldModelConfig::surface_extend_m, 0.0F, false, 10.0F, false,
                    "a surface continues along its plane this far beyond its specular points seen, up to its "
                    "ends seen, m"),
    keys::float_key("world.surface_lead_m", &WorldModelConfig::surface_lead_m, 0.0F, false, 10.0F, false,
                    "... at the end the vehicle's foot is nearer, at most this, m"),
    keys::bool_key("world.surface_keep", &WorldModelConfig::surface_keep,
                   "a surface stays static (its track on its plane is the surface's) and its points, its ends "
                   "among them, outlive it as static points; the specular-point test then accepts a track following up "
                   "to 2x the vehicle (not 1.5x: a crossing walker can pass for a surface)"),
    keys::bool_key("world.surface_range_keep", &WorldModelConfig::surface_range_keep,
                   "a surface no track measures is kept while a return without a direction has a range whose "
                   "circle crosses the surface's segment in view (its points stay with it)"),
    keys::bool_key("world.surface_range_plane", &WorldModelConfig::surface_range_plane,
                   "... and so does a return with its direction on the surface's plane, on its segment, in view "
                   "(with surface_range_keep)"),
    keys::bool_key("world.surface_range_seen", &WorldModelConfig::surface_range_seen,
                   "... and such a return resets the surface's drift and caps its sigma at a return's, also "
                   "while its track only predicts (with surface_range_keep)"),
    keys::bool_key("world.occupancy_own_sector_pull", &WorldModelConfig::occupancy_own_sector_pull,
                   "a return moves only its own sector's occupancy point (a neighbouring sector's is refreshed, "
                   "not moved)"),
    keys::bool_key("world.occupancy_end_hold", &WorldModelConfig::occupancy_end_hold,
                   "a return does not move a neighbouring sector's occupancy point that ends a chain (no point "
                   "beyond it) and got a return of its own sector this frame (a wall's end stays at the end)"),
    keys::integer_key("world.occupancy_end_keep_hits", &WorldModelConfig::occupancy_end_keep_hits, 0, 255,
                      "a return neither moves nor refreshes a neighbouring sector's occupancy point that ends a "
                      "chain (no confirmed point beyond it) once it got this many returns of its own sector (the "
                      "return is its own sector's); 0: off"),
    keys::bool_key("world.surface_points_outlive", &WorldModelConfig::surface_points_outlive,
                   "a surface object that ends (forgotten, gone, no surface any more) leaves all its occupancy "
                   "points as ordinary static points that age from there (not wiped in that frame)"),
    keys::bool_key("world.occupancy_object_refresh", &WorldModelConfig::occupancy_object_refresh,
                   "a static return near a static object tracked this frame (the object's) still refreshes a "
                   "confirmed occupancy point within the merge distance (not moved)"),
    keys::bool_key("world.static_forget_anchor", &WorldModelConfig::static_forget_anchor,
                   "a static object is forgotten on its anchor's position sigma (as reported), not its last "
                   "track's"),
    keys::float_key("world.keep_anchor_m", &WorldModelConfig::keep_anchor_m, 0.0F, false, 20.0F, false,
                    "a static object decided moving again this close leaves its position as an occupancy point, m; "
                    "0: off"),
};

/// The fields without a configuration key: their ranges (meaning: the struct's comments), checked by
/// init() like the keys'.
inline constexpr WorldModelKey kWorldModelLimits[] = {
    keys::float_key("world.static_floor_m", &WorldModelConfig::static_floor_m, 0.0F, false, 2.0F, false, ""),
    keys::float_key("world.occupancy_in_view_s", &WorldModelConfig::occupancy_in_view_s, 0.0F, false, 60.0F, false, ""),
    keys::float_key("world.occupancy_merge_m", &WorldModelConfig::occupancy_merge_m, 0.0F, true, 5.0F, false, ""),
    keys::float_key("world.point_sigma_m", &WorldModelConfig::point_sigma_m, 0.0F, true, 5.0F, false, ""),
    keys::float_key("world.fov_half_angle_rad", &WorldModelConfig::fov_half_angle_rad, 0.0F, true, 3.1416F, false, ""),
    keys::float_key("world.min_range_m", &WorldModelConfig::min_range_m, 0.0F, false, 50.0F, false, ""),
    keys::float_key("world.max_range_m", &WorldModelConfig::max_range_m, 0.0F, true, 100.0F, false, ""),
};

}  // namespace radavoid::tracking
