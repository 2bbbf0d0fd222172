#pragma once
/// @file
/// The planner's configuration keys and the ranges of its other fields
/// (name, range, meaning), written here once: Planner::init checks these
/// ranges with the tables and adds only the rules that join several fields;
/// the firmware's key = value parser (firmware/config) uses kPlannerKeys.

#include <string_view>

#include "avoidance/planner.hpp"
#include "common/config_key.hpp"

namespace radavoid::avoidance {

inline constexpr std::string_view kPlannerModeNames[] = {"vo", "sidestep"};
inline constexpr std::string_view kPreferredSideNames[] = {"right", "left"};
static_assert(static_cast<int>(PlannerMode::kSidestep) == 1);
static_assert(static_cast<int>(PreferredSide::kLeft) == 1);

using PlannerKey = keys::Key<PlannerConfig>;

/// The keys, in the order the configuration text lists them.
inline constexpr PlannerKey kPlannerKeys[] = {
    keys::enum_key<&PlannerConfig::mode>("avoid_mode", kPlannerModeNames, "velocity obstacles or the paper's sidestep"),
    keys::float_key("vehicle_radius_m", &PlannerConfig::vehicle_radius_m, 0.0F, true, 2.0F, false, "vehicle radius, m"),
    keys::float_key("obstacle_radius_m", &PlannerConfig::obstacle_radius_m, 0.0F, false, 5.0F, false,
                    "assumed obstacle radius, m"),
    keys::float_key("safety_margin_m", &PlannerConfig::safety_margin_m, 0.0F, false, 2.0F, false,
                    "clearance added to every obstacle, m"),
    keys::float_key("avoid_k_sigma", &PlannerConfig::k_sigma, 0.0F, false, 5.0F, false, "growth per position sigma"),
    keys::float_key("avoid_horizon_s", &PlannerConfig::horizon_s, 0.2F, false, 10.0F, false,
                    "velocity obstacle horizon, s"),
    keys::float_key("max_speed_mps", &PlannerConfig::max_speed_mps, 0.0F, true, 20.0F, false,
                    "largest commanded speed, m/s"),
    keys::float_key("max_accel_mps2", &PlannerConfig::max_accel_mps2, 0.0F, true, 20.0F, false,
                    "largest commanded acceleration, m/s^2"),
    keys::bool_key("avoid_follow_cruise", &PlannerConfig::follow_cruise,
                   "a desired speed above max_speed_mps (the cruise) is flown in free space"),
    keys::enum_key<&PlannerConfig::preferred_side>("avoid_preferred_side", kPreferredSideNames,
                                                   "side taken when the geometry does not choose"),
    keys::float_key("avoid_unobserved_age_s", &PlannerConfig::unobserved_age_s, 0.0F, true, 60.0F, false,
                    "a direction not in the radar's view this long is unobserved, s"),
    keys::float_key("avoid_unobserved_speed_mps", &PlannerConfig::unobserved_speed_mps, 0.0F, false, 20.0F, false,
                    "largest speed toward an unobserved direction, m/s"),
    keys::float_key("avoid_mover_headway_s", &PlannerConfig::mover_headway_s, 0.0F, false, 3.0F, false,
                    "a mover's path ahead of it in this time is avoided too (passed behind), s; 0: off"),
    keys::bool_key("avoid_mover_behind", &PlannerConfig::mover_behind,
                   "a velocity slower along a crossing mover's way than it never passes ahead of it (behind or wait)"),
    keys::bool_key("avoid_way_round", &PlannerConfig::way_round,
                   "go round a wall by the open direction farthest along the desired one"),
    keys::bool_key("avoid_gap_guide", &PlannerConfig::gap_guide,
                   "fly through the best opening of a wall blocking the desired direction"),
    // Seen empty (the world model's free_range_m / free_age_s), part `empty`:
    keys::bool_key("avoid_gap_seen_empty", &PlannerConfig::gap_seen_empty,
                   "the gap guide flies only into openings the radar has seen empty beyond them"),
    keys::bool_key("avoid_seen_empty_speed", &PlannerConfig::seen_empty_speed,
                   "no speed toward a direction faster than stops within its seen-empty range"),
    keys::float_key("avoid_seen_empty_age_s", &PlannerConfig::seen_empty_age_s, 0.0F, true, 60.0F, false,
                    "a seen-empty record older than this counts as not seen, s"),
    keys::float_key("avoid_blind_travel_m", &PlannerConfig::blind_travel_m, 0.0F, false, 20.0F, false,
                    "farthest the vehicle flies toward a direction since it was last in view, m; 0: off"),
    // Part "wallend":
    keys::bool_key("avoid_wall_follow", &PlannerConfig::wall_follow,
                   "follow a wall blocking the desired direction along its face, one side then the other, to its end"),
    keys::float_key("avoid_wall_follow_leg_m", &PlannerConfig::wall_follow_leg_m, 0.0F, true, 20.0F, false,
                    "the wall follow's first leg along the wall before the other side, m"),
    keys::float_key("avoid_wall_follow_look_deg", &PlannerConfig::wall_follow_look_deg, 0.0F, false, 60.0F, false,
                    "following a wall, the nose turned this far from its normal toward the way along it, deg; 0: held"),
    // Part "lookfirst":
    keys::bool_key("avoid_wall_follow_blocking", &PlannerConfig::wall_follow_blocking,
                   "the wall follow starts only at a wall whose line the desired path crosses within the look-ahead"),
    keys::bool_key("avoid_look_travel", &PlannerConfig::look_travel,
                   "the nose turns toward a travel held slow by an unobserved direction, and stays while it lasts"),
    // Part "wallside":
    keys::bool_key(
        "avoid_wall_follow_blind", &PlannerConfig::wall_follow_blind,
        "with avoid_blind_travel_m, the wall follow's leg ends where the blind travel stops it, at its speed"),
    keys::bool_key("avoid_blind_escape", &PlannerConfig::blind_escape,
                   "with avoid_blind_travel_m, leaving an obstacle's grown disc the vehicle is inside may go toward "
                   "a blind-spent direction (slowly)"),
    // Part "blindleg":
    keys::float_key("avoid_blind_near_m", &PlannerConfig::blind_near_m, 0.0F, false, 20.0F, false,
                    "with avoid_blind_travel_m, a direction's blind travel binds only with something within this "
                    "distance on that side, m; 0: always"),
    keys::float_key("avoid_blind_in_view_deg", &PlannerConfig::blind_in_view_deg, 0.0F, false, 60.0F, false,
                    "with avoid_blind_travel_m, a velocity within this angle of the nose passes the blind-travel "
                    "limit, deg; 0: off"),
    // Part "abeam":
    keys::float_key("avoid_blind_abeam_m", &PlannerConfig::blind_abeam_m, 0.0F, false, 20.0F, false,
                    "with avoid_blind_in_view_deg, farthest a velocity it passes flies sideways since that side was "
                    "last in view, m; 0: off"),
    keys::bool_key("avoid_growth_pass", &PlannerConfig::growth_pass,
                   "between two occupancy points on opposite sides whose sigma growth holds the vehicle (their body "
                   "and margin not), a velocity that keeps out of their body and margin is admissible"),
    keys::float_key("avoid_passage_open", &PlannerConfig::passage_open, 0.0F, false, 1.0F, false,
                    "of an opening between two occupancy points (the width their discs without sigma growth "
                    "leave), the fraction the grown discs of its points and their neighbours may not close; 0: off"),
    keys::float_key("sidestep_trigger_s", &PlannerConfig::sidestep_trigger_s, 0.0F, true, 10.0F, false,
                    "sidestep: time to collision that triggers, s"),
    keys::float_key("sidestep_distance_m", &PlannerConfig::sidestep_distance_m, 0.0F, true, 5.0F, false,
                    "sidestep: sideways distance, m"),
    keys::float_key("sidestep_speed_mps", &PlannerConfig::sidestep_speed_mps, 0.0F, true, 20.0F, false,
                    "sidestep: sideways speed, m/s (at most max_speed_mps)"),
};

/// The fields without a configuration key: their ranges (meaning: the struct's comments), checked by
/// init() like the keys'.
inline constexpr PlannerKey kPlannerLimits[] = {
    keys::float_key("avoid_max_dt_s", &PlannerConfig::max_dt_s, 0.0F, true, 1.0F, false, ""),
    keys::float_key("avoid_hysteresis_mps", &PlannerConfig::hysteresis_mps, 0.0F, false, 5.0F, false, ""),
    keys::float_key("avoid_hysteresis_ttc_s", &PlannerConfig::hysteresis_s, 0.0F, false, 5.0F, false, ""),
    keys::float_key("avoid_defer_penalty_mps", &PlannerConfig::defer_penalty_mps, 0.0F, false, 5.0F, false, ""),
    keys::float_key("avoid_front_penalty_mps", &PlannerConfig::front_penalty_mps, 0.0F, false, 5.0F, false, ""),
    keys::integer_key("avoid_side_memory", &PlannerConfig::side_memory_steps, 1, 10000, ""),
};

}  // namespace radavoid::avoidance
