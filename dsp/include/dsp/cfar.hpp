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

namespace radavoid::dsp {

/// Future configuration values (key `cfar_kind`): ca, os.
enum class CfarKind : std::uint8_t {
  kCellAveraging = 0,     ///< threshold = alpha * mean of the training cells
  kOrderedStatistic = 1,  ///< threshold = alpha * k-th smallest training cell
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
};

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
void cfar_scan(const DetectorConfig& config, const DetectorGeometry& geometry, const CfarThreshold& threshold,
               std::span<const float> map, DetectionList& out) noexcept;

}  // namespace radavoid::dsp
