#pragma once
/// @file
/// The command shaper's configuration keys and the ranges of its other
/// fields (name, range, meaning), written here once: CommandShaper::init
/// checks these ranges with the tables and adds only the rules that join
/// several fields; the firmware's key = value parser uses kShaperKeys.

#include <string_view>

#include "avoidance/command_shaper.hpp"
#include "common/config_key.hpp"

namespace radavoid::avoidance {

inline constexpr std::string_view kCommandModeNames[] = {"velocity", "attitude"};
static_assert(static_cast<int>(CommandMode::kAttitude) == 1);

using ShaperKey = keys::Key<ShaperConfig>;

/// The keys, in the order the configuration text lists them.
inline constexpr ShaperKey kShaperKeys[] = {
    keys::enum_key<&ShaperConfig::mode>("command_mode", kCommandModeNames,
                                        "sticks as velocities (position hold) or angles (angle mode)"),
    keys::integer_key("rc_half_range_us", &ShaperConfig::stick_half_range_us, 100, 750,
                      "stick deflection at full scale, us"),
    keys::float_key("fc_max_speed_mps", &ShaperConfig::fc_max_speed_mps, 0.0F, true, 30.0F, false,
                    "the FC's speed at full deflection, m/s"),
    keys::integer_key("fc_stick_deadband_us", &ShaperConfig::stick_deadband_us, 0, 100,
                      "the FC's stick deadband, us (below rc_half_range_us)"),
    keys::float_key("fc_max_angle_deg", &ShaperConfig::fc_max_angle_deg, 0.0F, true, 80.0F, false,
                    "the FC's inclination at full deflection, deg"),
    keys::float_key("bank_limit_deg", &ShaperConfig::bank_limit_deg, 0.0F, true, 80.0F, false,
                    "largest commanded tilt, deg (at most fc_max_angle_deg)"),
    keys::float_key("tilt_rate_limit_dps", &ShaperConfig::tilt_rate_limit_dps, 0.0F, true, 720.0F, false,
                    "tilt rate limit per axis, deg/s"),
    keys::float_key("velocity_gain_per_s", &ShaperConfig::velocity_gain_per_s, 0.0F, true, 20.0F, false,
                    "attitude mode: m/s^2 per m/s of error"),
    keys::bool_key("yaw_hold", &ShaperConfig::yaw_hold, "hold the heading found at engagement"),
    keys::float_key("yaw_rate_limit_dps", &ShaperConfig::yaw_rate_limit_dps, 0.0F, true, 2000.0F, false,
                    "yaw rate limit, deg/s (at most fc_yaw_rate_full_dps)"),
    keys::float_key("fc_yaw_rate_full_dps", &ShaperConfig::fc_yaw_rate_full_dps, 0.0F, true, 2000.0F, false,
                    "the FC's yaw rate at full deflection, deg/s"),
};

/// The fields without a key of their own (the RC limits come from the link's
/// keys rc_min_us, rc_neutral_us, rc_max_us): their ranges, checked by init().
inline constexpr ShaperKey kShaperLimits[] = {
    keys::integer_key("rc_min_us", &ShaperConfig::rc_min_us, 750, 2250, ""),
    keys::integer_key("rc_centre_us", &ShaperConfig::rc_centre_us, 750, 2250, ""),
    keys::integer_key("rc_max_us", &ShaperConfig::rc_max_us, 750, 2250, ""),
    keys::float_key("yaw_gain_per_s", &ShaperConfig::yaw_gain_per_s, 0.0F, true, 20.0F, false, ""),
};

}  // namespace radavoid::avoidance
