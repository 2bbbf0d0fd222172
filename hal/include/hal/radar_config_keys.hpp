#pragma once
/// @file
/// The radar front end's configuration keys: each RadarConfig field's name,
/// range and meaning, written here once. hal::radar_config_problem checks
/// these ranges with the table and adds only the rules that join several
/// fields; the firmware's key = value parser (firmware/config) uses the same
/// table. Limits: the Position2Go's chips and the stock firmware's
/// acquisition: ADC up to 1.5 MS/s, chirp 50..3000 us, bandwidth 1..200 MHz,
/// ramp inside the 24.025..24.225 GHz ISM band (the cross-field rule in
/// radar_config_problem), capacities from common/capacities.hpp.

#include "common/capacities.hpp"
#include "common/config_key.hpp"
#include "hal/radar_front_end.hpp"

namespace radavoid::hal {

inline constexpr keys::Key<RadarConfig> kRadarKeys[] = {
    keys::integer_key("chirps_per_frame", &RadarConfig::chirps_per_frame, kMinChirpsPerFrame, kMaxChirpsPerFrame,
                      "chirps in one frame", true),
    keys::integer_key("samples_per_chirp", &RadarConfig::samples_per_chirp, kMinSamplesPerChirp, kMaxSamplesPerChirp,
                      "ADC samples per chirp and channel", true),
    keys::integer_key("sample_rate_hz", &RadarConfig::sample_rate_hz, 1000, 1'500'000,
                      "ADC sample rate during the up-chirp, Hz"),
    keys::integer_key("chirp_time_us", &RadarConfig::chirp_time_us, 50, 3000, "up-chirp duration, us"),
    keys::integer_key("chirp_repetition_us", &RadarConfig::chirp_repetition_us, 250, 20'000,
                      "chirp start to chirp start, us"),
    keys::integer_key("frame_period_ms", &RadarConfig::frame_period_ms, 5, 1000, "frame start to frame start, ms"),
    keys::integer_key("start_frequency_hz", &RadarConfig::start_frequency_hz, 24'025'000'000LL, 24'224'000'000LL,
                      "ramp start frequency, Hz"),
    keys::integer_key("bandwidth_hz", &RadarConfig::bandwidth_hz, 1'000'000, 200'000'000, "ramp span, Hz"),
    keys::integer_key("pga_gain_code", &RadarConfig::pga_gain_code, 0, 7, "PGA112 IF gain code, 0..7 = x1..x128"),
    keys::bool_key("tx_enabled", &RadarConfig::tx_enabled, "transmitter power amplifier on"),
};

}  // namespace radavoid::hal
