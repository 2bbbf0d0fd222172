#pragma once
/// @file
/// The detector's sub-bin interpolation of a CFAR hit in range and Doppler
/// (dsp::Detector composes the stages), on the Doppler stage's cube.
///
/// Hann or rectangular windows, no zero padding: an exact three-point formula
/// on the complex cells, then, in range, parabolic steps (coarse ones of 0.1
/// bin, more than one only while a step moves by its whole reach, then a fine
/// one) towards the maximum of the windowed periodogram interpolated from
/// +-kRangeTaps range bins at the peak's (interpolated) Doppler frequency. Other windows and
/// zero-padded spectra: Gaussian (log-parabolic) fit on the power map. The
/// range spectrum is interpolated from every kept bin within kRangeTaps, bins 0
/// and 1 (the per-chirp DC removal) too: leaving one out biases the peak by
/// about its amplitude over its distance. A peak at bin 1 or 2 uses the exact
/// two-point ratio of its own bin and the next instead, at bin 1 with the
/// removed mean's share in it (host tests DetectorAccuracy.NearRangeBias... and
/// NearPointAndNearPairAtBins1To3AgainstAFloatReference).

#include <cstddef>
#include <cstdint>

#include "common/capacities.hpp"
#include "dsp/window.hpp"

namespace radavoid::dsp {

struct DetectorConfig;
struct DetectorGeometry;

/// A complex value (a cube cell in the map's unit, or a phase cos + j sin).
struct CellValue {
  float re = 0.0F;
  float im = 0.0F;
};

inline constexpr std::size_t kRangeTaps = 6;     ///< bins each side used to interpolate the range spectrum
inline constexpr std::int32_t kDopplerTaps = 2;  ///< Doppler cells each side used to interpolate at the peak
/// Coarse (0.1 bin) parabolic steps of the range refinement at most: one, and
/// more while a step moves by its whole reach (range_offset()).
inline constexpr unsigned kMaxCoarseRangeSteps = 4;
/// More than one coarse step only with at least this many range taps usable
/// below the peak (from bin 3 up with min_range_m below one bin); with fewer,
/// the interpolation truncated at the first kept bin is the less sure.
inline constexpr std::int32_t kMinRefinementTaps = 3;

/// The Doppler stage's output and the phases Detector::init computed.
struct SpectrumView {
  const std::uint32_t* cube = nullptr;             ///< [kept bin][rx][bit-reversed Doppler point]
  const float* map = nullptr;                      ///< [kept bin][Doppler bin] (power_map())
  const std::uint8_t* doppler_position = nullptr;  ///< bit-reversed position of each Doppler bin
  const float (*value_scale)[kNumRx] = nullptr;    ///< cube word to the map's unit, per kept bin and RX
  const CellValue* range_tap_phase = nullptr;      ///< e^{j pi j / range points}, j = -kRangeTaps..kRangeTaps
  const CellValue* doppler_tap_phase = nullptr;    ///< e^{j pi l / Doppler points}, l = -kDopplerTaps..kDopplerTaps
};

/// Sub-bin offset of a peak in [-0.5, 0.5] from the powers of the peak cell
/// and its two neighbours (Gaussian fit: the vertex of the parabola through
/// their logarithms); 0 when that parabola is not concave.
[[nodiscard]] float log_parabola_offset(float left, float centre, float right) noexcept;

/// Exact three-point estimators on the complex values (both RX combined by
/// least squares), from the windows' transforms (large-N limit):
///   Hann:        d = 2 Re[(X(-1) - X(+1)) / (2 X(0) - X(-1) - X(+1))]   (exact)
///   rectangular: d =   Re[(X(-1) - X(+1)) / (2 X(0) - X(-1) - X(+1))]   (Jacobsen)
/// clamped to [-0.5, 0.5]; 0 for an all-zero denominator.
[[nodiscard]] float three_point_offset(WindowKind window, const CellValue (&lo)[kNumRx], const CellValue (&mid)[kNumRx],
                                       const CellValue (&hi)[kNumRx]) noexcept;

/// Doppler offset in [-0.5, 0.5] of the hit at kept bin b, Doppler bin m.
[[nodiscard]] float doppler_offset(const DetectorConfig& config, const DetectorGeometry& geometry,
                                   const SpectrumView& spectrum, std::uint32_t b, std::uint32_t m) noexcept;

/// Range offset in [-0.5, 0.5] of the hit at kept bin b (1..range_bins - 2),
/// Doppler bin m, whose Doppler offset is `doppler_offset`; a hit at bin 1 in
/// [-0.75, 0.625] (the per-chirp mean removal keeps the power's maximum at bin
/// 1 from about bin 0.2 to 1.55).
[[nodiscard]] float range_offset(const DetectorConfig& config, const DetectorGeometry& geometry,
                                 const SpectrumView& spectrum, std::uint32_t b, std::uint32_t m,
                                 float doppler_offset) noexcept;

}  // namespace radavoid::dsp
