#pragma once
/// @file
/// The detector's configuration keys (name, range, meaning of each
/// DetectorConfig field the configuration file sets), written here once:
/// dsp::validate checks these ranges with the table and adds only the rules
/// that join several fields; the firmware's key = value parser
/// (firmware/config) uses the same table.

#include <string_view>

#include "common/capacities.hpp"
#include "common/config_key.hpp"
#include "dsp/cfar.hpp"
#include "dsp/detector.hpp"
#include "dsp/window.hpp"

namespace radavoid::dsp {

/// Value names of the enum keys, in the order of the enum's values.
inline constexpr std::string_view kWindowNames[] = {"rectangular", "hann", "blackman", "blackman_harris", "chebyshev"};
inline constexpr std::string_view kClutterRemovalNames[] = {"off", "frame_mean", "exponential"};
inline constexpr std::string_view kCfarKindNames[] = {"ca", "os", "row"};
static_assert(static_cast<int>(WindowKind::kBlackmanHarris) == 3);
static_assert(static_cast<int>(WindowKind::kChebyshev) == 4);
static_assert(static_cast<int>(ClutterRemoval::kExponential) == 2);
static_assert(static_cast<int>(CfarKind::kOrderedStatistic) == 1);
static_assert(static_cast<int>(CfarKind::kDopplerRow) == 2);

using DetectorKey = keys::Key<DetectorConfig>;

/// The keys, in the order the configuration text lists them.
inline constexpr DetectorKey kDetectorKeys[] = {
    // --- Signal conventions and calibration
    keys::float_key("rx_spacing_m", &DetectorConfig::rx_spacing_m, 0.0F, true, 0.02F, false,
                    "RX antenna spacing, m (board v1.2: 0.00622)"),
    keys::float_key("angle_offset_deg", &DetectorConfig::angle_offset_deg, -45.0F, false, 45.0F, false,
                    "bearing calibration, subtracted, deg"),
    keys::bool_key("iq_swap", &DetectorConfig::iq_swap, "the board's I and Q are swapped (x = Q + jI)"),
    keys::bool_key("rx_swap", &DetectorConfig::rx_swap, "the frame's second RX block is RX1"),
    // --- Detection
    keys::enum_key<&DetectorConfig::range_window>("range_window", kWindowNames, "window before the range FFT"),
    keys::enum_key<&DetectorConfig::doppler_window>("doppler_window", kWindowNames, "window before the Doppler FFT"),
    keys::float_key("chebyshev_sidelobe_db", &DetectorConfig::chebyshev_sidelobe_db, kMinChebyshevSidelobeDb, false,
                    kMaxChebyshevSidelobeDb, false, "Dolph-Chebyshev window sidelobe level, dB"),
    keys::integer_key("range_zero_padding", &DetectorConfig::range_zero_padding, 1, 4,
                      "range FFT zero padding factor (1, 2, 4)", true),
    keys::enum_key<&DetectorConfig::clutter_removal>("clutter_removal", kClutterRemovalNames, "static clutter removal"),
    keys::float_key("clutter_alpha", &DetectorConfig::clutter_alpha, 0.0F, true, 1.0F, false,
                    "exponential background weight per frame"),
    keys::enum_key<&DetectorConfig::cfar_kind>(
        "cfar_kind", kCfarKindNames,
        "CFAR: cell averaging or ordered statistic (2-D), or row (the median of the range row)"),
    keys::integer_key("cfar_guard_range", &DetectorConfig::cfar_guard_range, 0, 8,
                      "CFAR guard cells each side in range"),
    keys::integer_key("cfar_train_range", &DetectorConfig::cfar_train_range, 0, 16,
                      "CFAR training cells each side in range"),
    keys::integer_key("cfar_guard_doppler", &DetectorConfig::cfar_guard_doppler, 0, 8,
                      "CFAR guard cells each side in Doppler"),
    keys::integer_key("cfar_train_doppler", &DetectorConfig::cfar_train_doppler, 0, 16,
                      "CFAR training cells each side in Doppler"),
    keys::float_key("cfar_pfa", &DetectorConfig::cfar_pfa, 1e-9F, false, 0.1F, false,
                    "CFAR false-alarm probability per cell"),
    keys::float_key("cfar_os_rank", &DetectorConfig::cfar_os_rank, 0.0F, true, 1.0F, false,
                    "OS-CFAR rank, fraction of the training cells"),
    keys::float_key("min_range_m", &DetectorConfig::min_range_m, 0.0F, false, 100.0F, false,
                    "nearest range processed, m"),
    keys::float_key("max_range_m", &DetectorConfig::max_range_m, 0.0F, true, 100.0F, false,
                    "farthest range processed, m (at most c fs / 4S)"),
    keys::float_key("max_clipped_fraction", &DetectorConfig::max_clipped_fraction, 0.0F, false, 1.0F, false,
                    "more clipped codes reject the frame"),
    // --- Saturation inside the ADC range (flat tops; part "sat" of issue 16)
    keys::integer_key("flat_top_tolerance_codes", &DetectorConfig::flat_top_tolerance_codes, 0, 64,
                      "flat top: codes within this of a channel's own extreme"),
    keys::float_key("flat_top_min_share", &DetectorConfig::flat_top_min_share, 0.0F, true, 1.0F, false,
                    "flat top: more than this share of a channel's codes at one extreme"),
    keys::integer_key("flat_top_min_swing_codes", &DetectorConfig::flat_top_min_swing_codes, 64, 2048,
                      "flat top: the extreme at least this far from the channel's mean"),
    // --- TX-to-RX leakage guard (parts "near" and "leak" of issue 16)
    keys::float_key("leakage_range_m", &DetectorConfig::leakage_range_m, 0.0F, false, 0.3F, false,
                    "the board's TX-to-RX leakage path, m: its predicted remainder is taken out of the power map "
                    "(0: no leakage guard; else at least 0.01)"),
    keys::float_key("leakage_guard_db", &DetectorConfig::leakage_guard_db, 0.0F, false, 40.0F, false,
                    "a cell in the Doppler window's main lobe (Doppler 0/+-1 with Hann) in range bins 0..3 under the "
                    "predicted leakage plus this is cleared, dB"),
};

/// The frame geometry and timing the detector is given (the firmware copies
/// them from the radar's keys, hal/radar_config_keys.hpp, which are narrower):
/// the detector's own limits, checked by dsp::validate like the keys above.
inline constexpr DetectorKey kDetectorGeometryLimits[] = {
    keys::integer_key("chirps_per_frame", &DetectorConfig::chirps_per_frame, kMinChirpsPerFrame, kMaxChirpsPerFrame,
                      "chirps in one frame", true),
    keys::integer_key("samples_per_chirp", &DetectorConfig::samples_per_chirp, kMinSamplesPerChirp, kMaxSamplesPerChirp,
                      "ADC samples per chirp and channel", true),
    keys::integer_key("sample_rate_hz", &DetectorConfig::sample_rate_hz, 1000, 1'500'000, ""),
    keys::integer_key("chirp_time_us", &DetectorConfig::chirp_time_us, 50, 3000, ""),
    keys::integer_key("chirp_repetition_us", &DetectorConfig::chirp_repetition_us, 50, 100'000, ""),
    keys::integer_key("start_frequency_hz", &DetectorConfig::start_frequency_hz, 23'000'000'000LL, 25'000'000'000LL,
                      ""),
    keys::integer_key("bandwidth_hz", &DetectorConfig::bandwidth_hz, 1'000'000, 250'000'000, ""),
};

}  // namespace radavoid::dsp
