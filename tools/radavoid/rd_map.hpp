#pragma once
/// @file
/// The detector's range-Doppler power map of one frame as a CSV file, for
/// `radavoid plot` (rdmap.png) and for checking by other tools:
///   `frame,range_bin,doppler_bin,range_m,radial_velocity_mps,power_db`
/// one row per cell of the map the detector searched (range bins first_bin..,
/// then Doppler from the most negative velocity up). range_bin and
/// doppler_bin are the cell indices of dsp::Detection (doppler_bin the FFT
/// index, velocity = signed index x velocity bin, positive receding);
/// power_db = 10 log10(|X1|^2 + |X2|^2) re 1 LSB^2 (a zero cell: -200 dB).
#include <cstdint>
#include <string>

#include "dsp/detector.hpp"

namespace radavoid::tools {

/// Writes the map of the detector's last processed frame; false with `error`.
bool write_rd_map_csv(const std::string& path, std::uint32_t frame, const dsp::Detector& detector, std::string& error);

}  // namespace radavoid::tools
