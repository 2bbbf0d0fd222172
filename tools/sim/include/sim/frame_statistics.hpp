#pragma once
/// @file
/// Statistics of one frame of ADC codes, the figures that compare simulated
/// frames with real recordings (docs/simulation.md, "Calibration against real
/// recordings"). A float analysis of its own, independent of the firmware's
/// detector: per chirp and RX the mean removed, a periodic Hann window over the
/// samples with 4x zero padding, a periodic Hann window over the chirps, the
/// two RX powers added; cells from 0.3 to 15 m.
///
/// Figures (dB re the median cell of that map, "over the median"):
///  - map median [dB re 1 code^2] and the rms per channel of white noise
///    giving that median (the noise floor);
///  - peak: the strongest zero-Doppler cell and its range;
///  - static ridge: the median zero-Doppler cell;
///  - near range: the zero-Doppler cell at the first padded bin (0.19 m at
///    the default ramp), where the TX-to-RX leakage's remainder shows;
///  - channel means minus mid-scale (2048): DC offsets plus leakage;
///  - flat tops: per channel, the codes within 4 of the channel's own minimum
///    (maximum) over the frame when that extreme holds more than 5 % of the
///    channel's codes and lies at least 1024 codes from the channel's mean
///    (the detector's rule, written again here); share of all codes; and the
///    chirp-to-chirp spread of the codes that sit on a flat top in every chirp;
///  - rails: share of codes at 0 or 4095.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/radar_front_end.hpp"

namespace radavoid::sim {

struct FrameStatistics {
  double map_median_db = 0.0;
  double noise_rms_codes = 0.0;
  double peak_over_median_db = 0.0;
  double peak_range_m = 0.0;
  double ridge_over_median_db = 0.0;
  double near_range_over_median_db = 0.0;
  std::array<double, 4> channel_mean_codes{};  ///< RX1 I, RX1 Q, RX2 I, RX2 Q, minus 2048
  double flat_top_share = 0.0;
  /// Codes on a flat top in every chirp of the frame: their rms deviation from
  /// their mean over the chirps (unbiased), quantisation included; 0 without flat tops.
  double flat_top_noise_rms_codes = 0.0;
  double rail_share = 0.0;
};

/// The statistics of one frame in the layout of hal/radar_front_end.hpp.
/// False when the codes are not one frame of `radar` or samples_per_chirp is
/// not a power of two.
[[nodiscard]] bool frame_statistics(std::span<const std::uint16_t> codes, const hal::RadarConfig& radar,
                                    FrameStatistics& out);

/// Mean of each figure over frames (dB figures averaged in dB, as the docs' table).
struct StatisticsSummary {
  std::size_t frames = 0;
  FrameStatistics mean{};
  void add(const FrameStatistics& s) noexcept;
  [[nodiscard]] FrameStatistics result() const noexcept;
};

}  // namespace radavoid::sim
