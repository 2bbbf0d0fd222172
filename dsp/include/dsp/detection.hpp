#pragma once
/// @file
/// The DSP stage's output: one bounded list of detections per frame, in the
/// radar's body frame (x forward, y left; bearing positive to the left,
/// radial velocity positive when the target recedes; docs/interfaces.md).

#include <array>
#include <cstdint>

#include "common/capacities.hpp"

namespace radavoid::dsp {

struct Detection {
  float range_m = 0.0F;              ///< interpolated, >= 0
  float bearing_rad = 0.0F;          ///< phase monopulse, calibrated, [-pi/2, pi/2]
  float radial_velocity_mps = 0.0F;  ///< interpolated Doppler, positive = receding
  float snr_db = 0.0F;               ///< cell power over the CFAR noise estimate
  std::uint16_t range_bin = 0;       ///< cell indices of the peak in the range-Doppler map
  std::uint16_t doppler_bin = 0;
  /// A cell along an extended reflector's ridge that is not a peak of its own
  /// (dsp::row_scan): range_m is the cell's centre, not interpolated.
  bool extent = false;
  /// The row scan only (cfar_kind = row): the two RX channels of the hit's
  /// range cell with either neighbour do not fit one bearing
  /// (dsp::monopulse_ambiguous): the
  /// cells hold reflectors at different bearings (two walls of a corridor, a
  /// wall and a pole at one range and Doppler), and bearing_rad lies between
  /// them, where there may be nothing. A range without a direction: no point
  /// for the occupancy, no track birth. Every extent cell is marked too: its
  /// cell holds a wall on both sides of its nearest point, or a wall at an
  /// angle (a bearing per range cell: the test's misfit), or, when its three
  /// cells fit one bearing, point targets lined up along the line of sight
  /// that the scan did not resolve (poles 1.6 to 2.7 cells apart: their
  /// skirts make a plateau), whose cell centre and mixed bearing put a point
  /// between them (docs/method.md, row scan).
  bool bearing_ambiguous = false;
};

/// Per-frame statistics reported with the detections.
struct FrameStats {
  float noise_floor_db = 0.0F;        ///< median cell power of the map, dB re 1 LSB^2
  std::uint32_t clipped_samples = 0;  ///< ADC codes at 0 or 4095 in the frame (the rails)
  /// Codes on flat tops inside the ADC range (not on the rails): the receiver
  /// chain saturated (range_stage.hpp says how they are found).
  std::uint32_t flat_top_samples = 0;
  std::uint32_t overflow_events = 0;     ///< fixed-point saturations in the kernels
  std::uint32_t detections_dropped = 0;  ///< detections beyond kMaxDetections (strongest kept)
  /// Peaks of a saturated frame given the three-point range offset only,
  /// without the full range refinement (Detector, kMaxRefinedSaturatedPeaks).
  std::uint32_t coarse_ranges = 0;
  std::uint32_t leakage_cleared = 0;  ///< power-map cells cleared as the leakage's remainder (range_stage.hpp)
};

struct DetectionList {
  std::array<Detection, kMaxDetections> items{};
  std::uint8_t count = 0;
  std::uint32_t frame_sequence = 0;
  std::uint64_t timestamp_us = 0;  ///< the frame's timestamp
  FrameStats stats{};
  /// The codes saturated (flat tops or codes on the rails): the spectrum has
  /// harmonics and the powers are compressed, but saturation keeps the beat
  /// frequency, so the detections still give the range of the echo that
  /// saturated (the strongest cell is reported even when no cell passes the
  /// CFAR test): read it as "something close", never as a clean picture.
  bool saturated = false;
};
static_assert(kMaxDetections <= 255, "count is a u8");

}  // namespace radavoid::dsp
