#pragma once
/// @file
/// The detector's second stage (dsp::Detector composes the stages): per kept
/// range bin and RX of the cube the range stage wrote, the chirps aligned to
/// the frame's exponent (the largest chirp exponent), optional static-clutter
/// removal (the row's mean over the chirps, or a background averaged across
/// frames) with the Doppler window, then the Doppler FFT in place, its output
/// in bit-reversed order. A cube row afterwards holds X / 2^(frame exponent +
/// clutter shift + the row's Doppler exponent), X the 2-D DFT of the windowed
/// codes (clutter shift 1 when clutter is removed: one halving keeps
/// |x - mean| in q15).

#include <cstdint>
#include <span>

#include "common/capacities.hpp"

namespace radavoid::dsp {

struct DetectorConfig;
struct DetectorGeometry;

/// What Detector::init designed for the Doppler stage.
struct DopplerStageTables {
  const std::int16_t* doppler_window = nullptr;  ///< chirps_per_frame q15 weights
  unsigned doppler_log2 = 0;                     ///< log2 of the Doppler FFT points
  int clutter_shift = 0;                         ///< 1 with clutter removal, else 0
};

struct DopplerStageResult {
  int frame_exponent = 0;             ///< the largest chirp exponent
  std::uint32_t overflow_events = 0;  ///< saturations (only a far-off exponential background can cause them)
};

/// Runs the Doppler stage on `cube` ([range bin][rx][Doppler point], the
/// chirps written by range_stage, with chirp_exponent[c][rx] its exponents);
/// doppler_exponent[bin][rx] receives each row's FFT exponent. `background`
/// ([bin][rx][re, im], 2^0 units) is used with ClutterRemoval::kExponential
/// only: started from this frame's means unless `background_valid`, else
/// updated by config.clutter_alpha.
DopplerStageResult doppler_stage(const DetectorConfig& config, const DetectorGeometry& geometry,
                                 const DopplerStageTables& tables, const std::int8_t (*chirp_exponent)[kNumRx],
                                 std::uint32_t* cube, std::span<float> background, bool background_valid,
                                 std::int8_t (*doppler_exponent)[kNumRx]) noexcept;

}  // namespace radavoid::dsp
