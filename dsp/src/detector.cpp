#include "dsp/detector.hpp"

#include <algorithm>
#include <cmath>

#include "common/physics.hpp"
#include "common/portable_math.hpp"
#include "dsp/detector_keys.hpp"
#include "dsp/fft.hpp"
#include "dsp/simd.hpp"

namespace radavoid::dsp {
namespace {

unsigned log2_of(std::uint32_t v) noexcept {
  unsigned l = 0;
  while ((1U << l) < v) ++l;
  return l;
}

float slope_hz_per_s(const DetectorConfig& c) noexcept {
  return static_cast<float>(c.bandwidth_hz) / (static_cast<float>(c.chirp_time_us) * 1.0e-6F);
}

}  // namespace

DetectorGeometry geometry(const DetectorConfig& c) noexcept {
  DetectorGeometry g{};
  g.range_fft_points = static_cast<std::uint32_t>(c.samples_per_chirp) * c.range_zero_padding;
  g.doppler_fft_points = std::max<std::uint32_t>(c.chirps_per_frame, kMinDopplerFftPoints);
  const float fs = static_cast<float>(c.sample_rate_hz);
  g.range_bin_m = kSpeedOfLight_mps * fs / (2.0F * slope_hz_per_s(c) * static_cast<float>(g.range_fft_points));
  const float centre_hz = static_cast<float>(c.start_frequency_hz) + 0.5F * static_cast<float>(c.bandwidth_hz);
  g.wavelength_m = kSpeedOfLight_mps / centre_hz;
  g.velocity_bin_mps = g.wavelength_m / (2.0F * static_cast<float>(g.doppler_fft_points) *
                                         static_cast<float>(c.chirp_repetition_us) * 1.0e-6F);
  if (g.range_bin_m > 0.0F) {
    const auto first_cut = static_cast<std::uint32_t>(std::ceil(c.min_range_m / g.range_bin_m));
    const auto last_cut = static_cast<std::uint32_t>(std::floor(c.max_range_m / g.range_bin_m));
    g.first_bin = first_cut > 0U ? first_cut - 1U : 0U;
    const std::uint32_t last_bin = std::min(last_cut + 1U, g.range_fft_points - 1U);
    g.range_bins = last_bin >= g.first_bin ? last_bin - g.first_bin + 1U : 0U;
  }
  return g;
}

DetectorStatus validate(const DetectorConfig& c) noexcept {
  const auto bad = DetectorStatus::kInvalidConfig;
  // Each field's own range: the key table and the geometry limits (detector_keys.hpp).
  if (keys::first_out_of_range(kDetectorKeys, c) != nullptr ||
      keys::first_out_of_range(kDetectorGeometryLimits, c) != nullptr) {
    return bad;
  }
  // The rules that join several fields.
  if (static_cast<std::size_t>(c.samples_per_chirp) * c.range_zero_padding > kMaxRangeFftPoints) return bad;
  if (c.chirp_repetition_us < c.chirp_time_us) return bad;
  // A leakage guard needs a path it can design for (range_stage.hpp).
  if (c.leakage_range_m > 0.0F && c.leakage_range_m < kMinLeakageRange_m) return bad;
  // Every sample instant n / fs, n = 0..N-1, inside the up-chirp: (N - 1) / fs <= T
  // (the same rule as hal::validate).
  if ((static_cast<std::uint64_t>(c.samples_per_chirp) - 1U) * 1'000'000ULL >
      static_cast<std::uint64_t>(c.chirp_time_us) * c.sample_rate_hz) {
    return bad;
  }
  const unsigned n_train = 2U * (c.cfar_train_range + c.cfar_train_doppler);
  if (n_train < 1U || n_train > kMaxCfarTrainingCells) return bad;
  const float r_limit = kSpeedOfLight_mps * static_cast<float>(c.sample_rate_hz) / (4.0F * slope_hz_per_s(c));
  if (!(c.max_range_m > c.min_range_m) || !(c.max_range_m <= r_limit)) return bad;
  const DetectorGeometry g = geometry(c);
  if (g.range_bins < 3U || g.range_bins > kMaxDetectorRangeBins) return bad;
  // The CFAR window must fit: range cells (training folded to one side at the
  // edges) and Doppler cells (circular).
  if (g.range_bins < 2U * c.range_zero_padding * (c.cfar_guard_range + c.cfar_train_range) + 1U) return bad;
  if (g.doppler_fft_points < 2U * (c.cfar_guard_doppler + c.cfar_train_doppler) + 1U) return bad;
  return DetectorStatus::kOk;
}

std::size_t required_sample_words(const DetectorConfig& c) noexcept {
  const DetectorGeometry g = geometry(c);
  return static_cast<std::size_t>(g.range_bins) * kNumRx * g.doppler_fft_points + g.range_fft_points;
}

std::size_t required_cells(const DetectorConfig& c) noexcept {
  const DetectorGeometry g = geometry(c);
  const std::size_t map = static_cast<std::size_t>(g.range_bins) * g.doppler_fft_points;
  const std::size_t background = c.clutter_removal == ClutterRemoval::kExponential ? g.range_bins * kNumRx * 2U : 0U;
  // The sorting copy of the map is for the 2-D CFAR kinds' noise floor only.
  return (c.cfar_kind == CfarKind::kDopplerRow ? 1U : 2U) * map + background;
}

DetectorStatus Detector::init(const DetectorConfig& config, DetectorWorkspace workspace) noexcept {
  ready_ = false;
  if (validate(config) != DetectorStatus::kOk) return DetectorStatus::kInvalidConfig;
  if (workspace.samples.size() < required_sample_words(config) || workspace.cells.size() < required_cells(config)) {
    return DetectorStatus::kWorkspaceTooSmall;
  }
  config_ = config;
  geom_ = geometry(config);
  range_log2_ = log2_of(geom_.range_fft_points);
  doppler_log2_ = log2_of(geom_.doppler_fft_points);
  const std::size_t cube_words = static_cast<std::size_t>(geom_.range_bins) * kNumRx * geom_.doppler_fft_points;
  cube_ = workspace.samples.subspan(0, cube_words);
  fft_ = workspace.samples.subspan(cube_words, geom_.range_fft_points);
  const std::size_t map_cells = static_cast<std::size_t>(geom_.range_bins) * geom_.doppler_fft_points;
  const std::size_t sort_cells = config.cfar_kind == CfarKind::kDopplerRow ? 0U : map_cells;
  map_ = workspace.cells.subspan(0, map_cells);
  sort_ = workspace.cells.subspan(map_cells, sort_cells);
  background_ = workspace.cells.subspan(map_cells + sort_cells, required_cells(config) - map_cells - sort_cells);
  background_valid_ = false;
  if (!design_window(config.range_window, std::span<std::int16_t>(range_window_, config.samples_per_chirp),
                     config.chebyshev_sidelobe_db) ||
      !design_window(config.doppler_window, std::span<std::int16_t>(doppler_window_, config.chirps_per_frame),
                     config.chebyshev_sidelobe_db)) {
    return DetectorStatus::kInvalidConfig;
  }
  for (unsigned shift = kMinRangeShift; shift <= kMaxRangeShift; ++shift) {
    std::int32_t* table = range_window_scaled_ + (shift - kMinRangeShift) * config.samples_per_chirp;
    for (std::uint32_t k = 0; k < config.samples_per_chirp; ++k) {
      table[k] = static_cast<std::int32_t>(range_window_[k]) * (std::int32_t{1} << (16U - shift));
    }
  }
  for (std::uint32_t b = 0; b < geom_.range_bins; ++b) {
    // Into the cube at [b][rx][chirp]: the word offset from [0][rx][chirp].
    static_assert(kMaxDetectorRangeBins * kNumRx *
                      (kMaxChirpsPerFrame > kMinDopplerFftPoints ? kMaxChirpsPerFrame : kMinDopplerFftPoints) <=
                  65536U);
    range_outputs_[b] = {static_cast<std::uint16_t>(bit_reverse_index(geom_.first_bin + b, range_log2_)),
                         static_cast<std::uint16_t>(b * kNumRx * geom_.doppler_fft_points)};
  }
  const FftOutputPlan plan = plan_pruned_outputs(std::span<FftOutput>(range_outputs_, geom_.range_bins), range_log2_);
  std::copy(std::begin(plan.kind_end), std::end(plan.kind_end), std::begin(range_kind_end_));
  for (std::uint32_t m = 0; m < geom_.doppler_fft_points; ++m) {
    doppler_position_[m] = static_cast<std::uint8_t>(bit_reverse_index(m, doppler_log2_));
  }
  n_train_ = 2U * (config.cfar_train_range + config.cfar_train_doppler);
  os_rank_ =
      std::clamp(static_cast<unsigned>(std::lround(config.cfar_os_rank * static_cast<float>(n_train_))), 1U, n_train_);
  if (config.cfar_kind == CfarKind::kDopplerRow) {
    // The row's median against the other dn - 1 cells of the row (cfar.hpp).
    alpha_ = cfar_alpha(CfarKind::kOrderedStatistic, geom_.doppler_fft_points - 1U, geom_.doppler_fft_points / 2U,
                        config.cfar_pfa);
  } else {
    alpha_ = cfar_alpha(config.cfar_kind, n_train_, os_rank_, config.cfar_pfa);
  }
  range_sidelobe_ratio_ = sidelobe_ratio(config.range_window, config.chebyshev_sidelobe_db);
  doppler_sidelobe_ratio_ = sidelobe_ratio(config.doppler_window, config.chebyshev_sidelobe_db);
  if (!(alpha_ > 0.0F)) return DetectorStatus::kInvalidConfig;
  // Cells under test: bins inside [min_range_m, max_range_m], never a margin bin.
  const auto first_cut = static_cast<std::uint32_t>(std::ceil(config.min_range_m / geom_.range_bin_m));
  const auto last_cut = static_cast<std::uint32_t>(std::floor(config.max_range_m / geom_.range_bin_m));
  cut_first_ = std::max<std::uint32_t>(first_cut - geom_.first_bin, 1U);
  cut_last_ = std::min<std::uint32_t>(last_cut - geom_.first_bin, geom_.range_bins - 2U);
  clutter_shift_ = config.clutter_removal == ClutterRemoval::kOff ? 0 : 1;
  for (std::int32_t j = -static_cast<std::int32_t>(kRangeTaps); j <= static_cast<std::int32_t>(kRangeTaps); ++j) {
    const float a = kPi * static_cast<float>(j) / static_cast<float>(geom_.range_fft_points);
    float sin_a = 0.0F, cos_a = 0.0F;
    repeatable::sincosf(a, sin_a, cos_a);  // used as they are in every frame's sums: the same bits on host and M4F
    tap_phase_[j + static_cast<std::int32_t>(kRangeTaps)] = {cos_a, sin_a};
  }
  for (std::int32_t l = -kDopplerTaps; l <= kDopplerTaps; ++l) {
    const float a = kPi * static_cast<float>(l) / static_cast<float>(geom_.doppler_fft_points);
    float sin_a = 0.0F, cos_a = 0.0F;
    repeatable::sincosf(a, sin_a, cos_a);
    doppler_tap_phase_[l + kDopplerTaps] = {cos_a, sin_a};
  }
  // The guard designed from the windows just designed (a Chebyshev window has no closed form).
  if (!design_leakage_guard(config, geom_, std::span<const std::int16_t>(range_window_, config.samples_per_chirp),
                            std::span<const std::int16_t>(doppler_window_, config.chirps_per_frame), leakage_guard_)) {
    return DetectorStatus::kInvalidConfig;
  }
  leakage_estimate_ = {};
  counters_ = {};
  ready_ = true;
  return DetectorStatus::kOk;
}

void Detector::reset() noexcept {
  // The only state that outlives a frame (see the header): the background
  // is read only while valid, and the next accepted frame writes it whole.
  background_valid_ = false;
  leakage_estimate_ = {};
}

std::span<const float> Detector::power_map() const noexcept {
  return map_;
}

// A saturated frame whose CFAR scan found nothing (harmonics and a compressed
// peak raise the training cells): its strongest cell under test, which holds
// the beat frequency of the echo that saturated, as the one detection.
void Detector::strongest_cell(DetectionList& out) const noexcept {
  const std::uint32_t dn = geom_.doppler_fft_points;
  float best = -1.0F;
  std::uint32_t best_b = cut_first_;
  std::uint32_t best_m = 0;
  for (std::uint32_t b = cut_first_; b <= cut_last_; ++b) {
    for (std::uint32_t m = 0; m < dn; ++m) {
      const float p = map_[static_cast<std::size_t>(b) * dn + m];
      if (p > best) {
        best = p;
        best_b = b;
        best_m = m;
      }
    }
  }
  if (!(best > 0.0F)) return;  // an all-zero map: nothing to report
  Detection& d = out.items[0];
  d = {};
  d.range_bin = static_cast<std::uint16_t>(best_b + geom_.first_bin);
  d.doppler_bin = static_cast<std::uint16_t>(best_m);
  d.snr_db = 10.0F * repeatable::log10f(best) - out.stats.noise_floor_db;
  out.count = 1;
}

// The three-point range offset of a peak (interpolation.hpp) alone, for the
// saturated frame's peaks beyond kMaxRefinedSaturatedPeaks. Where range_offset
// has no refinement steps (zero padding, other windows, the two-point ratio
// at bins 1 and 2) it is range_offset itself.
float Detector::coarse_range_offset(const SpectrumView& spectrum, std::uint32_t b, std::uint32_t m) const noexcept {
  const WindowKind w = config_.range_window;
  if (config_.range_zero_padding > 1U || (w != WindowKind::kHann && w != WindowKind::kRectangular) ||
      geom_.first_bin + b <= 2U) {
    return range_offset(config_, geom_, spectrum, b, m, 0.0F);
  }
  const std::uint32_t dn = geom_.doppler_fft_points;
  const std::uint32_t position = doppler_position_[m];
  CellValue cells[3][kNumRx];
  for (std::uint32_t j = 0; j < 3U; ++j) {
    const std::uint32_t bj = b + j - 1U;
    for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
      const std::uint32_t x = cube_[(static_cast<std::size_t>(bj) * kNumRx + rx) * dn + position];
      const float scale = value_scale_[bj][rx];
      cells[j][rx] = {static_cast<float>(simd::portable::lo(x)) * scale,
                      static_cast<float>(simd::portable::hi(x)) * scale};
    }
  }
  return three_point_offset(w, cells[0], cells[1], cells[2]);
}

// The stages in the order of the signal chain: the power map and its noise
// floor, the CFAR scan, then per hit the interpolation and the monopulse.
void Detector::detect(DetectionList& out) noexcept {
  // The learnt leakage out of the cube first (range_stage.hpp): the map, the
  // interpolation and the monopulse then see what else is in its cells.
  const LeakageScale leakage =
      cancel_leakage(geom_, leakage_guard_, chirp_mean_power_, !saturated_,
                     {cube_.data(), doppler_position_, doppler_exponent_, frame_exponent_}, leakage_estimate_);
  dsp::power_map(geom_, {cube_.data(), doppler_position_, doppler_exponent_, frame_exponent_, clutter_shift_}, map_,
                 sort_, value_scale_);
  // The row scan reports its own noise floor (the median of the rows' medians).
  if (config_.cfar_kind != CfarKind::kDopplerRow) out.stats.noise_floor_db = noise_floor_db(sort_);
  // The leakage's predicted remainder out of the map before the scan (range_stage.hpp).
  out.stats.leakage_cleared =
      subtract_leakage(geom_, leakage_guard_, leakage.power, map_.data(), leakage.cancelled_bins);
  cfar_scan(config_, geom_, {alpha_, os_rank_, cut_first_, cut_last_, range_sidelobe_ratio_, doppler_sidelobe_ratio_},
            map_, out);
  if (saturated_ && out.count == 0U) strongest_cell(out);
  const SpectrumView spectrum{.cube = cube_.data(),
                              .map = map_.data(),
                              .doppler_position = doppler_position_,
                              .value_scale = value_scale_,
                              .range_tap_phase = tap_phase_,
                              .doppler_tap_phase = doppler_tap_phase_};
  const std::uint32_t dn = geom_.doppler_fft_points;
  const bool row = config_.cfar_kind == CfarKind::kDopplerRow;
  // Per detection: Doppler and range offsets, velocity, bearing. `refine`:
  // the full range refinement, else the three-point offset (counted).
  const auto measure = [&](Detection& d, bool refine) {
    const std::uint32_t m = d.doppler_bin;
    const std::uint32_t b = d.range_bin - geom_.first_bin;
    const float dd = doppler_offset(config_, geom_, spectrum, b, m);
    // An extent cell (not a peak) is reported at its centre.
    float dr = 0.0F;
    if (!d.extent) {
      if (refine) {
        dr = range_offset(config_, geom_, spectrum, b, m, dd);
      } else {
        dr = coarse_range_offset(spectrum, b, m);
        ++out.stats.coarse_ranges;
      }
    }
    d.range_m = (static_cast<float>(d.range_bin) + dr) * geom_.range_bin_m;
    const auto signed_m = static_cast<float>(
        m < dn / 2U ? static_cast<std::int32_t>(m) : static_cast<std::int32_t>(m) - static_cast<std::int32_t>(dn));
    d.radial_velocity_mps = (signed_m + dd) * geom_.velocity_bin_mps;
    const std::size_t cell = static_cast<std::size_t>(b) * kNumRx * dn + doppler_position_[m];  // RX1; RX2 dn later
    d.bearing_rad = monopulse_bearing_rad(cube_[cell], cube_[cell + dn], geom_.wavelength_m, config_.rx_spacing_m,
                                          config_.angle_offset_deg);
    // The row scan's hits: one bearing or several (monopulse.hpp). An extent
    // cell never has a point's direction (detection.hpp): marked without the
    // test.
    if (row) {
      d.bearing_ambiguous = d.extent || monopulse_ambiguous(cube_.data() + cell, dn, kNumRx * dn, value_scale_ + b);
    }
  };
  if (!saturated_) {
    for (std::size_t i = 0; i < out.count; ++i) measure(out.items[i], true);
  } else {
    // The full refinement for the nearest and the strongest peak only
    // (kMaxRefinedSaturatedPeaks); strongest by the cell's power (the row
    // scan's snr_db is over its own row's median, and a saturated echo's row
    // holds its harmonics).
    static_assert(kMaxRefinedSaturatedPeaks == 2U, "the nearest and the strongest peak");
    std::size_t nearest = out.count;
    std::size_t strongest = out.count;
    float strongest_power = -1.0F;
    for (std::size_t i = 0; i < out.count; ++i) {
      const Detection& d = out.items[i];
      if (d.extent) continue;
      if (nearest == out.count || d.range_bin < out.items[nearest].range_bin) nearest = i;
      const float power = map_[static_cast<std::size_t>(d.range_bin - geom_.first_bin) * dn + d.doppler_bin];
      if (power > strongest_power) {
        strongest_power = power;
        strongest = i;
      }
    }
    for (std::size_t i = 0; i < out.count; ++i) measure(out.items[i], i == nearest || i == strongest);
  }
  counters_.detections_dropped += out.stats.detections_dropped;
  counters_.coarse_ranges += out.stats.coarse_ranges;
  out.stats.overflow_events = overflow_events_;
}

DetectorStatus Detector::process(const FrameView& frame, DetectionList& out) noexcept {
  out.count = 0;
  out.stats = {};
  out.saturated = false;
  out.frame_sequence = frame.sequence;
  out.timestamp_us = frame.timestamp_us;
  if (!ready_) return DetectorStatus::kNotInitialised;
  const std::size_t expected =
      static_cast<std::size_t>(config_.chirps_per_frame) * config_.samples_per_chirp * kNumAdcChannels;
  if (frame.chirps_per_frame != config_.chirps_per_frame || frame.samples_per_chirp != config_.samples_per_chirp ||
      frame.codes.size() != expected || frame.codes.data() == nullptr) {
    ++counters_.wrong_size;
    return DetectorStatus::kWrongFrameSize;
  }
  // The range stage also checks the codes: 12-bit range, clipping (0 or
  // 4095), a constant (dead) frame; a rejected frame gives no detections.
  // Its output plan is rebuilt per frame: it refers to range_outputs_, a
  // copied Detector's own.
  RangeStageTables range_tables{range_window_scaled_, doppler_window_, {}, range_log2_};
  range_tables.plan.outputs = std::span<const FftOutput>(range_outputs_, geom_.range_bins);
  std::copy(std::begin(range_kind_end_), std::end(range_kind_end_), std::begin(range_tables.plan.kind_end));
  const RangeStageResult codes =
      range_stage(config_, geom_, range_tables, frame.codes.data(), fft_.data(), cube_.data(), chirp_exponent_);
  out.stats.clipped_samples = codes.clipped;
  out.stats.flat_top_samples = codes.flat_top;
  chirp_mean_power_ = codes.chirp_mean_power;
  if ((codes.ored & 0xF000F000U) != 0U) {
    ++counters_.invalid_codes;
    return DetectorStatus::kInvalidCodes;
  }
  if (static_cast<float>(codes.clipped) > config_.max_clipped_fraction * static_cast<float>(expected)) {
    ++counters_.clipped_frames;
    return DetectorStatus::kClippedFrame;
  }
  if (codes.signal == 0U) {  // every channel of every chirp constant
    ++counters_.silent_frames;
    return DetectorStatus::kSilentFrame;
  }
  const DopplerStageResult doppler =
      doppler_stage(config_, geom_, {doppler_window_, doppler_log2_, clutter_shift_}, chirp_exponent_, cube_.data(),
                    background_, background_valid_, doppler_exponent_);
  frame_exponent_ = doppler.frame_exponent;
  overflow_events_ = doppler.overflow_events;
  if (config_.clutter_removal == ClutterRemoval::kExponential) background_valid_ = true;
  // Saturated (flat tops, or codes on the rails below the rejection share):
  // processed, flagged; detect() keeps the strongest cell if CFAR finds none.
  saturated_ = codes.flat_top > 0U || codes.clipped > 0U;
  out.saturated = saturated_;
  if (saturated_) ++counters_.saturated_frames;
  detect(out);
  ++counters_.frames_processed;
  return DetectorStatus::kOk;
}

}  // namespace radavoid::dsp
