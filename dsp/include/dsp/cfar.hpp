#pragma once
/// @file
/// CFAR on the detector's power map: the threshold factors, and the scan
/// (the detector's stage after the power map; dsp::Detector composes the
/// stages). A map cell is the sum of the square-law powers of the two RX
/// channels, so in noise it is Gamma(2)-distributed (chi-square with 4
/// degrees of freedom); the factors below are exact for that distribution and
/// independent training cells.

#include <cstdint>
#include <span>

#include "dsp/detection.hpp"
#include "dsp/window.hpp"

namespace radavoid::dsp {

/// Future configuration values (key `cfar_kind`): ca, os, row.
enum class CfarKind : std::uint8_t {
  kCellAveraging = 0,     ///< threshold = alpha * mean of the training cells
  kOrderedStatistic = 1,  ///< threshold = alpha * k-th smallest training cell
  kDopplerRow = 2,        ///< threshold = alpha * median of the range row's Doppler cells (row_scan)
};

/// Probability that a noise-only cell exceeds alpha * (mean of n_train noise
/// cells), all Gamma(2): (1+t)^(-2n) * (1 + 2 n t / (1+t)), t = alpha / n.
[[nodiscard]] float ca_cfar_pfa(float alpha, unsigned n_train) noexcept;

/// Probability that a noise-only cell exceeds alpha * (rank-th smallest of
/// n_train noise cells), all Gamma(2) (numerical integration over the order
/// statistic's density).
[[nodiscard]] float os_cfar_pfa(float alpha, unsigned n_train, unsigned rank) noexcept;

/// The alpha giving `pfa` (32 geometric bisection steps on the functions
/// above); returns a negative value when no alpha in (0, 1e6) reaches it or the
/// arguments are out of range (n_train 1..64, rank 1..n_train, pfa in (0, 0.5)).
[[nodiscard]] float cfar_alpha(CfarKind kind, unsigned n_train, unsigned rank, float pfa) noexcept;

struct DetectorConfig;
struct DetectorGeometry;

/// What Detector::init derived for the scan.
struct CfarThreshold {
  float alpha = 0.0F;           ///< cfar_alpha() of the configuration
  unsigned os_rank = 1;         ///< OS-CFAR rank, 1..n_train
  std::uint32_t cut_first = 0;  ///< first / last range row under test (indices into the kept bins;
  std::uint32_t cut_last = 0;   ///< never the margin rows 0 and range_bins - 1)
  /// kDopplerRow only: a cell is a sidelobe when a cell within kSidelobeMaskBins
  /// in range (same Doppler bin) is more than range_sidelobe_ratio times
  /// stronger, or one within kSidelobeMaskBins in Doppler (same row) more than
  /// doppler_sidelobe_ratio times (sidelobe_ratio()).
  float range_sidelobe_ratio = 0.0F;
  float doppler_sidelobe_ratio = 0.0F;
};

/// kDopplerRow: the row's median is the (n/2)-th smallest of the n - 1 other
/// cells of a row of n Doppler cells whenever the cell under test is above it,
/// so cfar_alpha(kOrderedStatistic, n - 1, n / 2, pfa) is its exact factor.
/// Median of a Gamma(2) cell over its mean (2): the SNR of a row_scan hit is
/// over the row's noise mean estimated as median / kGamma2MedianOverMean.
inline constexpr float kGamma2MedianOverMean = 1.67835F / 2.0F;
/// Sidelobe mask reach, unpadded bins (range) or Doppler bins each side: Hann
/// sidelobes beyond it are below -45 dB.
inline constexpr unsigned kSidelobeMaskBins = 4;
/// Margin between a window's highest sidelobe and the mask.
inline constexpr float kSidelobeMaskMarginDb = 3.0F;
/// A ridge (Doppler local maxima above the threshold in consecutive range
/// rows, moving at most one Doppler bin per row) at least this many unpadded
/// bins long may be an extended reflector: its cells on a plateau (kExtentRatio)
/// are reported.
inline constexpr unsigned kMinExtentBins = 3;
/// A possible extent cell has no range neighbour more than 1 / kExtentRatio
/// (9 dB) stronger and one at least kExtentRatio as strong; within that factor
/// of both it is an extent (a plateau: a point target's main-lobe skirt has
/// its next cell out 14 dB lower or more). Otherwise (a wall's end, a dip of
/// its speckle) it is one when no point target's main lobe in its column
/// explains it as its skirt (kPairRatio, kSkirtRatio).
inline constexpr float kExtentRatio = 0.125F;
/// Hann range window, a point target anywhere in its peak's bin: the product
/// of the peak's two range neighbours is at most 1/16 of the peak's squared
/// power (-12 dB; the target on the bin centre); here 3 dB over it, for the
/// noise. A one-sided candidate's stronger range neighbour is taken for such a
/// peak.
inline constexpr float kPairRatio = 0.125F;
/// The same point target puts at most 0.029 of its peak (-15.4 dB, the target
/// half a bin towards the cell) into a cell two bins from its peak; here 3 dB
/// over it.
inline constexpr float kSkirtRatio = 0.058F;
/// Hann Doppler window, no Doppler zero padding: a single point target puts at
/// most 0.04 (-14 dB) of its peak two bins away; a cell there above the
/// threshold and above this share of the peak (-3 dB) is a second target
/// (row_scan). Not lower: a walker's micro-Doppler (limbs moving against the
/// torso) fills the cells beside its peak, and its side maxima 3 to 9 dB down
/// were reported as second targets there (closed loop, `people`, 100 trials,
/// seed 1, VO: 89 % at 0.125, 93 % at 0.25, 94 % at 0.5, 95 % with no second
/// targets at all; two equal targets two bins apart are still found in 98.8 %
/// of the frames, dsp_multi_target_tests).
inline constexpr float kShoulderRatio = 0.5F;

/// The highest sidelobe of a window's spectrum, dB below the main lobe
/// (rectangular 13.3, Hann 31.5, Blackman 58.1, Blackman-Harris 92,
/// Dolph-Chebyshev its design level).
[[nodiscard]] float window_sidelobe_db(WindowKind kind, float chebyshev_sidelobe_db) noexcept;
/// 10^((window_sidelobe_db - kSidelobeMaskMarginDb) / 10).
[[nodiscard]] float sidelobe_ratio(WindowKind kind, float chebyshev_sidelobe_db) noexcept;

/// Scans `map` ([kept bin][Doppler bin], geometry.range_bins x
/// doppler_fft_points, never negative or NaN) for local maxima over their 8
/// neighbours (Doppler circular; a cell wins a tie with the row below and the
/// Doppler bin before, and loses it to the row above and the bin after) above
/// alpha times the noise of their training cells: config.cfar_train_range cells
/// each side in range past cfar_guard_range, counted in unpadded bins (stride
/// range_zero_padding) and folded to the other side at the edges, and
/// cfar_train_doppler each side in Doppler past cfar_guard_doppler (circular);
/// the noise is their mean (CA) or their os_rank-th smallest (OS). Each hit is
/// appended to `out` (which the caller cleared) with range_bin (first_bin +
/// row), doppler_bin and snr_db = 10 log10(cell / noise), the other fields left
/// 0; beyond kMaxDetections a hit replaces the weakest one if it is stronger,
/// and out.stats.detections_dropped counts each such hit.
/// For config.cfar_kind == kDopplerRow it runs row_scan instead.
void cfar_scan(const DetectorConfig& config, const DetectorGeometry& geometry, const CfarThreshold& threshold,
               std::span<const float> map, DetectionList& out) noexcept;

/// The multi-target scan (cfar_kind = row). Per range row under test the
/// noise is the median of its doppler_fft_points cells: targets at one
/// Doppler (the static ridge, any number of obstacles at the same speed)
/// occupy a column, never half a row, so they do not raise each other's
/// threshold; the row's own estimate follows a noise floor that changes with
/// range. A cell above alpha times its row's median, a local maximum along
/// Doppler (ties as in cfar_scan) and not a sidelobe (CfarThreshold) is a
/// ridge cell; a ridge cell that is also a local maximum over its 8
/// neighbours is a peak, appended as cfar_scan does (snr_db over the row's
/// noise mean, median / kGamma2MedianOverMean); with a Hann Doppler window and
/// no Doppler zero padding, so is a second target two Doppler bins from a
/// peak (kShoulderRatio). Then (without range zero padding: a padded cell
/// beside a peak is on its main lobe's top) the ridge cells of every ridge of
/// at least kMinExtentBins rows that are not peaks and are extent cells
/// (kExtentRatio: a plateau, or one-sided and not a point target's skirt,
/// kPairRatio and kSkirtRatio; never in bins 0 and 1) are appended with
/// extent = true, while there is
/// room (beyond it they are counted in detections_dropped, never replacing a
/// peak).
/// out.stats.noise_floor_db = 10 log10 of the median of the rows' medians.
void row_scan(const DetectorConfig& config, const DetectorGeometry& geometry, const CfarThreshold& threshold,
              std::span<const float> map, DetectionList& out) noexcept;

}  // namespace radavoid::dsp
