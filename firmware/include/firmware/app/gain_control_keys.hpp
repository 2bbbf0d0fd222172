#pragma once
/// @file
/// The gain control's configuration keys and the ranges of its other fields,
/// written here once: GainControl::init checks them with the tables and adds
/// only the rule joining fields (min_gain_code <= max_gain_code); the key =
/// value parser (firmware/config) uses kGainControlKeys.

#include "common/config_key.hpp"
#include "firmware/app/gain_control.hpp"

namespace radavoid::fw {

using GainControlKey = keys::Key<GainControlConfig>;

/// The keys, in the order the configuration text lists them.
inline constexpr GainControlKey kGainControlKeys[] = {
    keys::bool_key("agc", &GainControlConfig::enabled,
                   "lower the IF gain when ADC codes clip, raise it back when the echo moved away"),
    keys::integer_key("agc_min_gain_code", &GainControlConfig::min_gain_code, 0, kMaxGainCode,
                      "lowest PGA gain code the AGC may set (at most pga_gain_code)"),
    keys::integer_key("agc_hold_frames", &GainControlConfig::hold_frames, 1, 1000,
                      "frames without clipping before the AGC raises"),
};

/// The fields without a key of their own (max_gain_code is the radar's
/// pga_gain_code): their ranges, checked by init() like the keys'.
inline constexpr GainControlKey kGainControlLimits[] = {
    keys::integer_key("agc_max_gain_code", &GainControlConfig::max_gain_code, 0, kMaxGainCode, ""),
    keys::float_key("agc_raise_range_factor", &GainControlConfig::raise_range_factor, 1.0F, true, 10.0F, false, ""),
};

}  // namespace radavoid::fw
