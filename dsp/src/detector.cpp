#include "dsp/detector.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "common/physics.hpp"
#include "common/portable_math.hpp"
#include "dsp/detector_keys.hpp"
#include "dsp/fft.hpp"
#include "dsp/simd.hpp"

namespace radavoid::dsp {
namespace {

using simd::u32;

struct SinCos {
  float sin;
  float cos;
};

unsigned log2_of(std::uint32_t v) noexcept {
  unsigned l = 0;
  while ((1U << l) < v) ++l;
  return l;
}

float slope_hz_per_s(const DetectorConfig& c) noexcept {
  return static_cast<float>(c.bandwidth_hz) / (static_cast<float>(c.chirp_time_us) * 1.0e-6F);
}

// sin and cos of x, |x| <= 2.5, without a library call: Taylor series to
// x^15 / x^16 (truncation error below 2.5^17 / 17! < 1.1e-8).
inline SinCos sincos_small(float x) noexcept {
  const float x2 = x * x;
  float s = -1.0F / 1307674368000.0F;
  s = s * x2 + 1.0F / 6227020800.0F;
  s = s * x2 - 1.0F / 39916800.0F;
  s = s * x2 + 1.0F / 362880.0F;
  s = s * x2 - 1.0F / 5040.0F;
  s = s * x2 + 1.0F / 120.0F;
  s = s * x2 - 1.0F / 6.0F;
  s = (s * x2 + 1.0F) * x;
  float c = 1.0F / 20922789888000.0F;
  c = c * x2 - 1.0F / 87178291200.0F;
  c = c * x2 + 1.0F / 479001600.0F;
  c = c * x2 - 1.0F / 3628800.0F;
  c = c * x2 + 1.0F / 40320.0F;
  c = c * x2 - 1.0F / 720.0F;
  c = c * x2 + 1.0F / 24.0F;
  c = c * x2 - 0.5F;
  c = c * x2 + 1.0F;
  return {s, c};
}

// 2^k as a float without a library call, k clamped to the normal range.
inline float pow2f(int k) noexcept {
  k = std::clamp(k, -126, 127);
  return std::bit_cast<float>(static_cast<std::uint32_t>(k + 127) << 23);
}

// Sub-bin offset of a peak from the log powers of the peak cell and its two
// neighbours (Gaussian fit), in [-0.5, 0.5]: for windows without an exact
// three-point formula and for zero-padded spectra. (The ratio does not depend
// on the logarithm's base: log10 from common/portable_math.hpp, the same bits on
// every platform.)
float log_parabola_offset(float left, float centre, float right) noexcept {
  constexpr float kTiny = 1.0e-30F;
  const float l = repeatable::log10f(std::max(left, kTiny));
  const float c = repeatable::log10f(std::max(centre, kTiny));
  const float r = repeatable::log10f(std::max(right, kTiny));
  const float den = l - 2.0F * c + r;
  if (!(den < 0.0F)) return 0.0F;
  const float d = 0.5F * (l - r) / den;
  return std::clamp(d, -0.5F, 0.5F);
}

// The bits of a float (a plain LDR): for non-negative, non-NaN values their
// order as unsigned integers is the values' order, and an integer compare
// is cheaper than VCMP + VMRS.
inline std::uint32_t bits_of(const float* p) noexcept {
  std::uint32_t v;
  std::memcpy(&v, p, sizeof(v));
  return v;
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
  return 2U * map + background;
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
  map_ = workspace.cells.subspan(0, map_cells);
  sort_ = workspace.cells.subspan(map_cells, map_cells);
  background_ = workspace.cells.subspan(2 * map_cells, required_cells(config) - 2 * map_cells);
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
    static_assert(kMaxDetectorRangeBins * kNumRx * (kMaxChirpsPerFrame > kMinDopplerFftPoints ? kMaxChirpsPerFrame
                                                                                               : kMinDopplerFftPoints) <=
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
  os_rank_ = std::clamp(static_cast<unsigned>(std::lround(config.cfar_os_rank * static_cast<float>(n_train_))), 1U,
                        n_train_);
  alpha_ = cfar_alpha(config.cfar_kind, n_train_, os_rank_, config.cfar_pfa);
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
  counters_ = {};
  ready_ = true;
  return DetectorStatus::kOk;
}

void Detector::reset() noexcept {
  // The only state that outlives a frame (see the header): the background
  // is read only while valid, and the next accepted frame writes it whole.
  background_valid_ = false;
}

std::span<const float> Detector::power_map() const noexcept { return map_; }

// Two codes as one word (the blocks start at even offsets; the load is a
// plain LDR, which the Cortex-M4 allows unaligned).
inline u32 load_pair(const std::uint16_t* p) noexcept {
  u32 w;
  std::memcpy(&w, p, sizeof(w));
  return w;
}

namespace {

// Sum, largest and smallest code of one block of n codes (n a multiple of
// 32), two codes per word: per lane max(a, b) = b + (a -sat b) and
// min(a, b) = a - (a -sat b) (UQSUB16, UADD16, USUB16 on the target).
struct BlockScan {
  std::uint32_t sum;
  std::uint32_t max_code;
  std::uint32_t min_code;
};
inline BlockScan scan_block(const std::uint16_t* p, std::uint32_t n) noexcept {
  std::int32_t sum = 0;
  u32 hi = 0U;
  u32 lo = 0xFFFFFFFFU;
  constexpr u32 kOnes = 0x00010001U;
  for (const std::uint16_t* const end = p + n; p < end; p += 8) {  // four words per iteration
    const u32 w[4] = {load_pair(p), load_pair(p + 2), load_pair(p + 4), load_pair(p + 6)};
    for (const u32 x : w) {
      sum = simd::smlad(x, kOnes, sum);  // codes < 2^15: signed lanes are the codes (else rejected)
      hi = simd::add16(hi, simd::uqsub16(x, hi));
      lo = simd::sub16(lo, simd::uqsub16(lo, x));
    }
  }
  return {static_cast<std::uint32_t>(sum), std::max(hi & 0xFFFFU, hi >> 16), std::min(lo & 0xFFFFU, lo >> 16)};
}

// Exact count of codes at 0 or 4095 in one block.
inline std::uint32_t count_clipped(const std::uint16_t* p, std::uint32_t n) noexcept {
  std::uint32_t clipped = 0;
  for (std::uint32_t k = 0; k < n; ++k) clipped += (static_cast<std::uint32_t>(p[k]) - 1U) >= 4094U ? 1U : 0U;
  return clipped;
}

// The exponent of a chirp that is all zeros: below any real one.
constexpr int kNoExponent = -100;

// Bits needed for v: v < 2^bits.
inline unsigned bit_width(std::uint32_t v) noexcept { return static_cast<unsigned>(std::bit_width(v)); }

}  // namespace

// Per chirp and RX: DC removal, window, q15, range FFT; the kept bins go to
// the cube. Also checks the codes (12 bit, clipping) on the way: the largest
// code is OR-ed into `ored`, clipped codes are counted.
//
// Scaling: with d the largest |code - mean| of the chirp's I and Q (d < 2^b),
// (code - mean) * w >> s with s = min(12, b + 3) is below 2^(b + 15 - s), so
// the FFT input has at least s - b bits of headroom (3 for every b <= 9, a
// weak chirp keeps its precision without a normalising pass); the chirp's
// exponent counts the 12 - s bits it was scaled up by.
std::uint32_t Detector::range_stage(const FrameView& frame, std::uint32_t& ored, std::uint32_t& clipped) noexcept {
  std::uint32_t any = 0;
  const std::uint32_t n = config_.samples_per_chirp;
  const unsigned log2n = log2_of(n);
  const std::uint32_t chirps = config_.chirps_per_frame;
  const std::uint32_t dn = geom_.doppler_fft_points;
  const std::uint16_t* codes = frame.codes.data();
  u32* buf = fft_.data();
  const std::uint32_t bins = geom_.range_bins;
  const std::size_t cube_stride = static_cast<std::size_t>(kNumRx) * dn;
  const bool window_in_range_stage = config_.clutter_removal == ClutterRemoval::kOff;
  FftOutputPlan plan{};
  plan.outputs = std::span<const FftOutput>(range_outputs_, bins);
  std::copy(std::begin(range_kind_end_), std::end(range_kind_end_), std::begin(plan.kind_end));
  for (std::uint32_t c = 0; c < chirps; ++c) {
    const std::uint16_t* chirp = codes + static_cast<std::size_t>(c) * n * kNumAdcChannels;
    // A chirp with Doppler weight 0 (the first of the periodic Hann and
    // Blackman windows) only needs its codes checked when no clutter mean is taken.
    const bool unused_chirp = doppler_window_[c] == 0 && config_.clutter_removal == ClutterRemoval::kOff;
    for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
      const std::uint32_t phys_rx = config_.rx_swap ? 1U - rx : rx;
      const std::uint16_t* pi = chirp + (2U * phys_rx + (config_.iq_swap ? 1U : 0U)) * n;
      const std::uint16_t* pq = chirp + (2U * phys_rx + (config_.iq_swap ? 0U : 1U)) * n;
      const BlockScan si = scan_block(pi, n);
      const BlockScan sq = scan_block(pq, n);
      ored |= si.max_code | sq.max_code;
      if (si.min_code == 0U || si.max_code >= 4095U) clipped += count_clipped(pi, n);
      if (sq.min_code == 0U || sq.max_code >= 4095U) clipped += count_clipped(pq, n);
      const u32 mean_i = (si.sum + n / 2U) >> log2n;
      const u32 mean_q = (sq.sum + n / 2U) >> log2n;
      if (((si.max_code | sq.max_code) & 0xF000U) != 0U) continue;  // rejected frame: skip the arithmetic
      const std::uint32_t dev = std::max({si.max_code - mean_i, mean_i - si.min_code, sq.max_code - mean_q,
                                          mean_q - sq.min_code});
      any |= dev;
      u32* dst = cube_.data() + static_cast<std::size_t>(rx) * dn + c;
      if (unused_chirp) {
        // Its Doppler weight is 0 and no clutter mean needs it: no transform
        // (the lowest exponent, so it never sets the frame's exponent).
        for (std::uint32_t b2 = 0; b2 < geom_.range_bins; ++b2) dst[static_cast<std::size_t>(b2) * kNumRx * dn] = 0U;
        chirp_exponent_[c][rx] = kNoExponent;
        continue;
      }
      const unsigned b = bit_width(dev);
      const unsigned shift = std::min(kMaxRangeShift, b + 3U);
      const u32 mean_i2 = mean_i | (mean_i << 16);
      const u32 mean_q2 = mean_q | (mean_q << 16);
      // (d * w) >> shift as one SMULWB / SMULWT with the window scaled for this shift.
      const std::int32_t* win =
          range_window_scaled_ + (std::max(shift, kMinRangeShift) - kMinRangeShift) * static_cast<std::size_t>(n);
      {
        const std::uint16_t* ci_codes = pi;
        const std::uint16_t* cq_codes = pq;
        u32* out = buf;
        for (const std::int32_t* const win_end = win + n; win < win_end; win += 4, ci_codes += 4, cq_codes += 4, out += 4) {
          // Codes minus their mean fit in 13 bits; times the q15 window < 2^(b + 15).
          const u32 ci0 = simd::sub16(load_pair(ci_codes), mean_i2);
          const u32 cq0 = simd::sub16(load_pair(cq_codes), mean_q2);
          const u32 ci1 = simd::sub16(load_pair(ci_codes + 2), mean_i2);
          const u32 cq1 = simd::sub16(load_pair(cq_codes + 2), mean_q2);
          out[0] = simd::pack16(simd::smulwb(win[0], ci0), simd::smulwb(win[0], cq0));
          out[1] = simd::pack16(simd::smulwt(win[1], ci0), simd::smulwt(win[1], cq0));
          out[2] = simd::pack16(simd::smulwb(win[2], ci1), simd::smulwb(win[2], cq1));
          out[3] = simd::pack16(simd::smulwt(win[3], ci1), simd::smulwt(win[3], cq1));
        }
      }
      for (std::uint32_t k = n; k < geom_.range_fft_points; ++k) buf[k] = 0U;
      int e = 0;
      // A constant chirp (dev 0) is all zeros: the lowest exponent, so it
      // never sets the frame's exponent.
      if (dev == 0U) {
        e = kNoExponent;
        for (std::uint32_t b2 = 0; b2 < bins; ++b2) dst[b2 * cube_stride] = 0U;
      } else {
        // Only the kept bins leave the last stage, straight into the cube;
        // without clutter removal times the chirp's Doppler weight,
        // (x * w) >> 15 per lane, as the Doppler stage would (the same bits).
        cfft_q15_pruned(buf, range_log2_, shift - std::min(b, shift), plan, window_in_range_stage ? doppler_window_[c] : 32768,
                        dst, e);
        e -= static_cast<int>(kMaxRangeShift - shift);
      }
      chirp_exponent_[c][rx] = static_cast<std::int8_t>(e);
    }
  }
  return any;
}

// Per kept range bin and RX: align the chirps' exponents, clutter removal,
// Doppler window, Doppler FFT (in place, bit-reversed order).
void Detector::doppler_stage() noexcept {
  const std::uint32_t chirps = config_.chirps_per_frame;
  const std::uint32_t dn = geom_.doppler_fft_points;
  overflow_events_ = 0;
  // The frame's exponent: the largest chirp exponent (negative for a weak
  // frame, whose range FFTs were scaled up).
  int e_max = -128;
  for (std::uint32_t c = 0; c < chirps; ++c) {
    for (std::uint32_t rx = 0; rx < kNumRx; ++rx) e_max = std::max<int>(e_max, chirp_exponent_[c][rx]);
  }
  frame_exponent_ = e_max;
  bool aligned[kNumRx];
  for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
    aligned[rx] = true;
    // A chirp of Doppler weight 0 is zero whatever its exponent.
    for (std::uint32_t c = 0; c < chirps; ++c) {
      aligned[rx] = aligned[rx] && (chirp_exponent_[c][rx] == e_max || doppler_window_[c] == 0);
    }
  }
  const auto cs = static_cast<unsigned>(clutter_shift_);
  const float alpha = config_.clutter_alpha;
  for (std::uint32_t b = 0; b < geom_.range_bins; ++b) {
    for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
      u32* row = cube_.data() + (static_cast<std::size_t>(b) * kNumRx + rx) * dn;
      std::int32_t mean_re = 0;
      std::int32_t mean_im = 0;
      if (config_.clutter_removal != ClutterRemoval::kOff) {
        std::int32_t sum_re = 0;
        std::int32_t sum_im = 0;
        for (std::uint32_t c = 0; c < chirps; ++c) {
          const auto d = static_cast<unsigned>(e_max - chirp_exponent_[c][rx]);
          const u32 v = simd::asr16(row[c], d > 15U ? 15U : d);
          row[c] = v;
          sum_re += simd::portable::lo(v);
          sum_im += simd::portable::hi(v);
        }
        const auto nc = static_cast<std::int32_t>(chirps);
        mean_re = sum_re / nc;
        mean_im = sum_im / nc;
        if (config_.clutter_removal == ClutterRemoval::kExponential) {
          // The background is kept in units of 2^0 (absolute), the mean is in 2^e_max.
          float* bg = background_.data() + (static_cast<std::size_t>(b) * kNumRx + rx) * 2U;
          const float unit = pow2f(e_max);
          const float m_re = static_cast<float>(mean_re) * unit;
          const float m_im = static_cast<float>(mean_im) * unit;
          if (!background_valid_) {
            bg[0] = m_re;
            bg[1] = m_im;
          } else {
            bg[0] += alpha * (m_re - bg[0]);
            bg[1] += alpha * (m_im - bg[1]);
          }
          mean_re = static_cast<std::int32_t>(std::lround(bg[0] / unit));
          mean_im = static_cast<std::int32_t>(std::lround(bg[1] / unit));
        }
      }
      u32 acc = 0;
      if (config_.clutter_removal != ClutterRemoval::kOff) {
        for (std::uint32_t c = 0; c < chirps; ++c) {
          const std::int32_t w = doppler_window_[c];
          // |x - mean| < 2^16: one extra halving keeps it in q15.
          const std::int32_t re = (simd::portable::lo(row[c]) - mean_re) * w;
          const std::int32_t im = (simd::portable::hi(row[c]) - mean_im) * w;
          const std::int32_t re_s = re >> (15U + cs);
          const std::int32_t im_s = im >> (15U + cs);
          const std::int32_t re_c = std::clamp<std::int32_t>(re_s, -32768, 32767);
          const std::int32_t im_c = std::clamp<std::int32_t>(im_s, -32768, 32767);
          // Only an exponential background far from this frame's level can saturate here.
          overflow_events_ += (re_c != re_s ? 1U : 0U) + (im_c != im_s ? 1U : 0U);
          const u32 v = simd::portable::pack(re_c, im_c);
          row[c] = v;
          acc |= simd::magnitude_bits(v);
        }
      } else if (aligned[rx]) {
        // Windowed in the range stage and every chirp has the frame's
        // exponent: only the headroom.
        for (std::uint32_t c = 0; c < chirps; c += 4) {  // chirps >= 8, a power of two
          acc |= simd::magnitude_bits(row[c]) | simd::magnitude_bits(row[c + 1]) | simd::magnitude_bits(row[c + 2]) |
                 simd::magnitude_bits(row[c + 3]);
        }
      } else {
        // Windowed in the range stage, (x * w) >> 15: shifting that by d more
        // gives (x * w) >> (15 + d), the same bits as one shift (floor of a
        // floor); any d >= 15 leaves 0 or -1, as 15 does.
        for (std::uint32_t c = 0; c < chirps; ++c) {
          const auto d = static_cast<unsigned>(e_max - chirp_exponent_[c][rx]);
          const u32 v = simd::asr16(row[c], d > 15U ? 15U : d);
          row[c] = v;
          acc |= simd::magnitude_bits(v);
        }
      }
      for (std::uint32_t c = chirps; c < dn; ++c) row[c] = 0U;
      int e = 0;
      cfft_q15_known_headroom(row, doppler_log2_, simd::headroom_bits(acc), false, e);
      doppler_exponent_[b][rx] = static_cast<std::int8_t>(e);
    }
  }
  if (config_.clutter_removal == ClutterRemoval::kExponential) background_valid_ = true;
}

// Complex value of cell (b, m) of one RX, in the map's common scale.
Detector::Value Detector::value_at(std::uint32_t b, std::uint32_t rx, std::uint32_t m) const noexcept {
  const std::uint32_t dn = geom_.doppler_fft_points;
  const u32 x = cube_[(static_cast<std::size_t>(b) * kNumRx + rx) * dn + doppler_position_[m & (dn - 1U)]];
  const float scale = value_scale_[b][rx];
  return {static_cast<float>(simd::portable::lo(x)) * scale, static_cast<float>(simd::portable::hi(x)) * scale};
}

// Exact three-point estimators on the complex values (both RX combined by
// least squares), from the windows' transforms (large-N limit):
//   Hann:        d = 2 Re[(X(-1) - X(+1)) / (2 X(0) - X(-1) - X(+1))]   (exact)
//   rectangular: d =   Re[(X(-1) - X(+1)) / (2 X(0) - X(-1) - X(+1))]   (Jacobsen)
// Other windows and zero-padded spectra: log-parabola on the powers.
float Detector::three_point_offset(WindowKind window, const Value (&lo)[kNumRx], const Value (&mid)[kNumRx],
                                   const Value (&hi)[kNumRx]) noexcept {
  const float gain = window == WindowKind::kHann ? 2.0F : 1.0F;
  float num = 0.0F;
  float den = 0.0F;
  for (std::size_t rx = 0; rx < kNumRx; ++rx) {
    const float nr = lo[rx].re - hi[rx].re;
    const float ni = lo[rx].im - hi[rx].im;
    const float dr = 2.0F * mid[rx].re - lo[rx].re - hi[rx].re;
    const float di = 2.0F * mid[rx].im - lo[rx].im - hi[rx].im;
    num += nr * dr + ni * di;
    den += dr * dr + di * di;
  }
  if (!(den > 0.0F)) return 0.0F;
  return std::clamp(gain * num / den, -0.5F, 0.5F);
}

// The range spectrum between the bins, from the kept bins k0 + j
// (|j| <= kRangeTaps) by the DFT's own interpolation (Dirichlet kernel),
// dropping factors common to every offset d except sin(pi d):
//   Z(k0 + d) ~ sin(pi d) sum_j Y(k0 + j) e^{j pi j / N} / sin(pi (d - j) / N).
// The same interpolation across Doppler cells at the peak's Doppler offset
// gives the values Y used here (no scalloping loss). Bins 0 and 1 carry the
// per-chirp DC removal and are left out.
namespace {
constexpr float kMinOffset = 1.0e-4F;
}  // namespace

float Detector::range_periodogram(const Value (&y)[kNumRx][2 * kRangeTaps + 1], std::int32_t j_first,
                                  std::int32_t j_last, float d) const noexcept {
  if (std::fabs(d) < kMinOffset) d = kMinOffset;
  const float n = static_cast<float>(geom_.range_fft_points);
  const auto taps = static_cast<std::int32_t>(kRangeTaps);
  // sin(pi (d - j) / N) = sin(pi d / N) cos(pi j / N) - cos(pi d / N) sin(pi j / N).
  const SinCos a = sincos_small(kPi * d / n);  // |d| < 1, n >= 16
  const float sd = a.sin;
  const float cd = a.cos;
  float zr[kNumRx] = {};
  float zi[kNumRx] = {};
  for (std::int32_t j = j_first; j <= j_last; ++j) {
    const Value c = tap_phase_[j + taps];
    const float inv = 1.0F / (sd * c.re - cd * c.im);
    for (std::size_t rx = 0; rx < kNumRx; ++rx) {
      zr[rx] = repeatable::fmadd(y[rx][j + taps].re, inv, zr[rx]);
      zi[rx] = repeatable::fmadd(y[rx][j + taps].im, inv, zi[rx]);
    }
  }
  float total = 0.0F;
  for (std::size_t rx = 0; rx < kNumRx; ++rx) total = repeatable::fmadd(zr[rx], zr[rx], repeatable::fmadd(zi[rx], zi[rx], total));
  const float s = sincos_small(kPi * std::clamp(d, -0.75F, 0.75F)).sin;  // |d| <= 0.7 here
  return s * s * total;
}

bool Detector::tap_usable(std::uint32_t b, std::int32_t j) const noexcept {
  const std::int32_t idx = static_cast<std::int32_t>(b) + j;
  return idx >= 0 && idx < static_cast<std::int32_t>(geom_.range_bins) &&
         geom_.first_bin + static_cast<std::uint32_t>(idx) >= 2U;
}

float Detector::range_offset(std::uint32_t b, std::uint32_t m, float doppler_offset) const noexcept {
  const WindowKind w = config_.range_window;
  const std::uint32_t dn = geom_.doppler_fft_points;
  if (config_.range_zero_padding > 1U || (w != WindowKind::kHann && w != WindowKind::kRectangular)) {
    return log_parabola_offset(map_[(b - 1U) * dn + m], map_[b * dn + m], map_[(b + 1U) * dn + m]);
  }
  Value lo[kNumRx];
  Value mid[kNumRx];
  Value hi[kNumRx];
  for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
    lo[rx] = value_at(b - 1U, rx, m);
    mid[rx] = value_at(b, rx, m);
    hi[rx] = value_at(b + 1U, rx, m);
  }
  if (geom_.first_bin + b <= 2U) {
    // Bin 1 carries the DC removal: the exact two-point ratio with the right
    // neighbour, X(+1) / X(0) = -(1 + d) / (2 - d) for Hann, d / (d - 1) rectangular.
    float num = 0.0F;
    float den = 0.0F;
    for (std::size_t rx = 0; rx < kNumRx; ++rx) {
      num -= hi[rx].re * mid[rx].re + hi[rx].im * mid[rx].im;
      den += mid[rx].re * mid[rx].re + mid[rx].im * mid[rx].im;
    }
    if (!(den > 0.0F)) return 0.0F;
    const float a = num / den;
    const float d = w == WindowKind::kHann ? (2.0F * a - 1.0F) / (1.0F + a) : -a / (1.0F - a);
    return std::clamp(d, -0.5F, 0.5F);
  }
  float d = three_point_offset(w, lo, mid, hi);
  // Doppler interpolation weights at the peak's Doppler offset.
  // sin(pi (dd - l) / nd) = sin(pi dd / nd) cos(pi l / nd) - cos(pi dd / nd) sin(pi l / nd).
  float wr[2 * kDopplerTaps + 1];
  float wi[2 * kDopplerTaps + 1];
  const float dd = std::fabs(doppler_offset) < kMinOffset ? kMinOffset : doppler_offset;
  const SinCos pd = sincos_small(kPi * dd / static_cast<float>(dn));  // |dd| <= 0.5
  for (std::int32_t l = -kDopplerTaps; l <= kDopplerTaps; ++l) {
    const Value t = doppler_tap_phase_[l + kDopplerTaps];
    const float den = pd.sin * t.re - pd.cos * t.im;
    wr[l + kDopplerTaps] = t.re / den;
    wi[l + kDopplerTaps] = t.im / den;
  }
  Value y[kNumRx][2 * kRangeTaps + 1];
  const auto taps = static_cast<std::int32_t>(kRangeTaps);
  std::int32_t j_first = -taps;
  std::int32_t j_last = taps;
  while (!tap_usable(b, j_first)) ++j_first;
  while (!tap_usable(b, j_last)) --j_last;
  // The Doppler cells' positions (bit-reversed) are the same for every tap;
  // each tap's scale 2^(Doppler exponent) is applied once to its sum.
  std::uint32_t pos[2 * kDopplerTaps + 1];
  for (std::int32_t l = -kDopplerTaps; l <= kDopplerTaps; ++l) {
    pos[l + kDopplerTaps] = doppler_position_[(m + dn + static_cast<std::uint32_t>(l + static_cast<std::int32_t>(dn))) & (dn - 1U)];
  }
  for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
    for (std::int32_t j = j_first; j <= j_last; ++j) {
      Value acc{};
      const auto bj = static_cast<std::uint32_t>(static_cast<std::int32_t>(b) + j);
      const u32* row = cube_.data() + (static_cast<std::size_t>(bj) * kNumRx + rx) * dn;
      for (std::int32_t l = 0; l <= 2 * kDopplerTaps; ++l) {
        const u32 x = row[pos[l]];
        const auto vr = static_cast<float>(simd::portable::lo(x));
        const auto vi = static_cast<float>(simd::portable::hi(x));
        acc.re = repeatable::fmadd(vr, wr[l], acc.re);
        acc.re = repeatable::fmadd(-vi, wi[l], acc.re);
        acc.im = repeatable::fmadd(vr, wi[l], acc.im);
        acc.im = repeatable::fmadd(vi, wr[l], acc.im);
      }
      const float scale = value_scale_[bj][rx];
      acc.re *= scale;
      acc.im *= scale;
      // Times the tap's phase e^{j pi j / N} here, once.
      const Value c = tap_phase_[j + taps];
      y[rx][j + taps] = {acc.re * c.re - acc.im * c.im, acc.re * c.im + acc.im * c.re};
    }
  }
  // The three-point formula is exact without noise but uses only three bins:
  // refine towards the maximum of the interpolated windowed periodogram by two
  // parabolic steps.
  for (float h : {0.1F, 0.04F}) {
    const float pm = range_periodogram(y, j_first, j_last, d - h);
    const float p0 = range_periodogram(y, j_first, j_last, d);
    const float pp = range_periodogram(y, j_first, j_last, d + h);
    const float den = pm - 2.0F * p0 + pp;
    if (!(den < 0.0F)) break;
    d += std::clamp(0.5F * h * (pm - pp) / den, -h, h);
  }
  return std::clamp(d, -0.5F, 0.5F);
}

float Detector::doppler_offset(std::uint32_t b, std::uint32_t m) const noexcept {
  const WindowKind w = config_.doppler_window;
  const std::uint32_t dn = geom_.doppler_fft_points;
  const std::uint32_t mm = (m + dn - 1U) & (dn - 1U);
  const std::uint32_t mp = (m + 1U) & (dn - 1U);
  if (dn > config_.chirps_per_frame || (w != WindowKind::kHann && w != WindowKind::kRectangular)) {
    return log_parabola_offset(map_[b * dn + mm], map_[b * dn + m], map_[b * dn + mp]);
  }
  Value lo[kNumRx];
  Value mid[kNumRx];
  Value hi[kNumRx];
  for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
    lo[rx] = value_at(b, rx, mm);
    mid[rx] = value_at(b, rx, m);
    hi[rx] = value_at(b, rx, mp);
  }
  return three_point_offset(w, lo, mid, hi);
}

float Detector::bearing_at(std::uint32_t b, std::uint32_t m) const noexcept {
  const std::uint32_t dn = geom_.doppler_fft_points;
  const std::uint32_t pos = doppler_position_[m];
  const u32 x1 = cube_[(static_cast<std::size_t>(b) * kNumRx + 0U) * dn + pos];
  const u32 x2 = cube_[(static_cast<std::size_t>(b) * kNumRx + 1U) * dn + pos];
  using simd::portable::hi;
  using simd::portable::lo;
  // X2 * conj(X1): its argument is psi_rx2 - psi_rx1 (interfaces.md).
  const auto re = static_cast<float>(lo(x2) * lo(x1) + hi(x2) * hi(x1));
  const auto im = static_cast<float>(hi(x2) * lo(x1) - lo(x2) * hi(x1));
  const float dpsi = repeatable::atan2f(im, re);
  const float s = std::clamp(dpsi * geom_.wavelength_m / (2.0F * kPi * config_.rx_spacing_m), -1.0F, 1.0F);
  return repeatable::asinf(s) - config_.angle_offset_deg * (kPi / 180.0F);
}

void Detector::detect(DetectionList& out) noexcept {
  const std::uint32_t dn = geom_.doppler_fft_points;
  const std::uint32_t nb = geom_.range_bins;
  // Power map in LSB^2 of the windowed 2-D DFT of the codes.
  for (std::uint32_t b = 0; b < nb; ++b) {
    float scale[kNumRx];
    for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
      scale[rx] = pow2f(2 * (frame_exponent_ + clutter_shift_ + doppler_exponent_[b][rx]) - 6);
      value_scale_[b][rx] = pow2f(doppler_exponent_[b][rx]);
    }
    const u32* r1 = cube_.data() + static_cast<std::size_t>(b) * kNumRx * dn;
    const u32* r2 = r1 + dn;
    float* mrow = map_.data() + static_cast<std::size_t>(b) * dn;
    float* srow = sort_.data() + static_cast<std::size_t>(b) * dn;  // the copy the median rearranges
    for (std::uint32_t m = 0; m < dn; ++m) {
      const std::uint32_t pos = doppler_position_[m];
      const auto p1 = static_cast<std::uint32_t>(simd::smuad(r1[pos], r1[pos]));
      const auto p2 = static_cast<std::uint32_t>(simd::smuad(r2[pos], r2[pos]));
      const float v = repeatable::fmadd(static_cast<float>(p1), scale[0], static_cast<float>(p2) * scale[1]);
      mrow[m] = v;
      srow[m] = v;
    }
  }
  // Noise floor: median cell.
  const auto mid = sort_.begin() + static_cast<std::ptrdiff_t>(sort_.size() / 2U);
  // Compared as bit patterns (see bits_of): integer compares.
  std::nth_element(sort_.begin(), mid, sort_.end(), [](const float& a, const float& b) { return bits_of(&a) < bits_of(&b); });
  out.stats.noise_floor_db = 10.0F * repeatable::log10f(std::max(*mid, 1.0e-30F));

  const unsigned gr = config_.cfar_guard_range;
  const unsigned tr = config_.cfar_train_range;
  const unsigned gd = config_.cfar_guard_doppler;
  const unsigned td = config_.cfar_train_doppler;
  const unsigned st = config_.range_zero_padding;
  auto cell = [&](std::uint32_t b, std::uint32_t m) { return map_[static_cast<std::size_t>(b) * dn + (m & (dn - 1U))]; };
  float training[kMaxCfarTrainingCells];
  const std::uint32_t mask = dn - 1U;
  for (std::uint32_t b = cut_first_; b <= cut_last_; ++b) {
    const float* row = map_.data() + static_cast<std::size_t>(b) * dn;
    const float* below = row - dn;
    const float* above = row + dn;
    for (std::uint32_t m = 0; m < dn; ++m) {
      const float p = row[m];
      // Local maximum over the 8 neighbours (ties go to the lower index),
      // compared as bit patterns: the map's values are never negative or NaN,
      // so their order as unsigned integers is their order as floats.
      const std::uint32_t mp = (m + 1U) & mask;
      const std::uint32_t mm = (m - 1U) & mask;
      const std::uint32_t pb = bits_of(row + m);
      if (!(pb > bits_of(row + mp) && pb >= bits_of(row + mm) && pb > bits_of(above + m) && pb >= bits_of(below + m) &&
            pb > bits_of(above + mp) && pb > bits_of(above + mm) && pb >= bits_of(below + mp) &&
            pb >= bits_of(below + mm))) {
        continue;
      }
      // Training cells: range (folded to the other side at the edges), Doppler (circular).
      // Range offsets count unpadded bins (stride = zero padding), so the guard
      // covers the same main lobe whatever the padding.
      unsigned k = 0;
      const unsigned avail_lo = b >= st * gr ? (b - st * gr) / st : 0U;
      const unsigned avail_hi = nb - 1U - b >= st * gr ? (nb - 1U - b - st * gr) / st : 0U;
      unsigned take_lo = std::min(tr, avail_lo);
      unsigned take_hi = std::min(tr, avail_hi);
      if (take_lo < tr) take_hi = std::min(avail_hi, 2U * tr - take_lo);
      if (take_hi < tr) take_lo = std::min(avail_lo, 2U * tr - take_hi);
      for (unsigned i = 1; i <= take_lo; ++i) training[k++] = cell(b - st * (gr + i), m);
      for (unsigned i = 1; i <= take_hi; ++i) training[k++] = cell(b + st * (gr + i), m);
      for (unsigned i = 1; i <= td; ++i) {
        training[k++] = cell(b, m + gd + i);
        training[k++] = cell(b, m + dn - gd - i);
      }
      float noise = 0.0F;
      if (config_.cfar_kind == CfarKind::kCellAveraging) {
        float sum = 0.0F;
        for (unsigned i = 0; i < k; ++i) sum += training[i];
        noise = sum / static_cast<float>(k);
      } else {
        const unsigned r = std::min(os_rank_, k) - 1U;
        std::nth_element(training, training + r, training + k);
        noise = training[r];
      }
      if (!(p > alpha_ * noise) || !(noise > 0.0F)) continue;
      Detection d{};
      const float dd = doppler_offset(b, m);
      const float dr = range_offset(b, m, dd);
      const std::uint32_t abs_bin = geom_.first_bin + b;
      d.range_m = (static_cast<float>(abs_bin) + dr) * geom_.range_bin_m;
      const auto signed_m = static_cast<float>(m < dn / 2U ? static_cast<std::int32_t>(m)
                                                           : static_cast<std::int32_t>(m) - static_cast<std::int32_t>(dn));
      d.radial_velocity_mps = (signed_m + dd) * geom_.velocity_bin_mps;
      d.bearing_rad = bearing_at(b, m);
      d.snr_db = 10.0F * repeatable::log10f(p / noise);
      d.range_bin = static_cast<std::uint16_t>(abs_bin);
      d.doppler_bin = static_cast<std::uint16_t>(m);
      if (out.count < kMaxDetections) {
        out.items[out.count++] = d;
      } else {
        // Keep the strongest: replace the weakest if this one is stronger.
        std::size_t weakest = 0;
        for (std::size_t i = 1; i < kMaxDetections; ++i) {
          if (out.items[i].snr_db < out.items[weakest].snr_db) weakest = i;
        }
        if (out.items[weakest].snr_db < d.snr_db) out.items[weakest] = d;
        ++out.stats.detections_dropped;
      }
    }
  }
  counters_.detections_dropped += out.stats.detections_dropped;
  out.stats.overflow_events = overflow_events_;
}

DetectorStatus Detector::process(const FrameView& frame, DetectionList& out) noexcept {
  out.count = 0;
  out.stats = {};
  out.frame_sequence = frame.sequence;
  out.timestamp_us = frame.timestamp_us;
  if (!ready_) return DetectorStatus::kNotInitialised;
  const std::size_t expected = static_cast<std::size_t>(config_.chirps_per_frame) * config_.samples_per_chirp * kNumAdcChannels;
  if (frame.chirps_per_frame != config_.chirps_per_frame || frame.samples_per_chirp != config_.samples_per_chirp ||
      frame.codes.size() != expected || frame.codes.data() == nullptr) {
    ++counters_.wrong_size;
    return DetectorStatus::kWrongFrameSize;
  }
  // The range stage also checks the codes: 12-bit range, clipping (0 or
  // 4095), a constant (dead) frame; a rejected frame gives no detections.
  std::uint32_t ored = 0;
  std::uint32_t clipped = 0;
  const std::uint32_t signal = range_stage(frame, ored, clipped);
  out.stats.clipped_samples = clipped;
  if ((ored & 0xF000F000U) != 0U) {
    ++counters_.invalid_codes;
    return DetectorStatus::kInvalidCodes;
  }
  if (static_cast<float>(clipped) > config_.max_clipped_fraction * static_cast<float>(expected)) {
    ++counters_.clipped_frames;
    return DetectorStatus::kClippedFrame;
  }
  if (signal == 0U) {  // every channel of every chirp constant
    ++counters_.silent_frames;
    return DetectorStatus::kSilentFrame;
  }
  doppler_stage();
  detect(out);
  ++counters_.frames_processed;
  return DetectorStatus::kOk;
}

}  // namespace radavoid::dsp
