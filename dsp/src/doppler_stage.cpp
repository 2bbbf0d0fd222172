#include "dsp/doppler_stage.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "dsp/detector.hpp"
#include "dsp/fft.hpp"
#include "dsp/simd.hpp"
#include "float_bits.hpp"

namespace radavoid::dsp {

using simd::u32;

namespace {

// The clutter mean out of one row and the Doppler window applied,
// ((x - mean) w) >> (15 + cs) clamped to q15, saturations counted; returns the
// magnitude bits of the row. `Wide`: the products' type, int32 while |mean|
// <= 2^15 (|x - mean| <= 2^16 and w < 2^15: the product fits), int64 for an
// exponential background far above this frame's level.
template <typename Wide>
u32 remove_clutter(u32* row, std::uint32_t chirps, const std::int16_t* window, Wide mean_re, Wide mean_im, unsigned cs,
                   std::uint32_t& overflow_events) noexcept {
  u32 acc = 0;
  for (std::uint32_t c = 0; c < chirps; ++c) {
    const Wide w = window[c];
    const Wide re = (simd::portable::lo(row[c]) - mean_re) * w;
    const Wide im = (simd::portable::hi(row[c]) - mean_im) * w;
    const Wide re_s = re >> (15U + cs);
    const Wide im_s = im >> (15U + cs);
    const Wide re_c = std::clamp<Wide>(re_s, -32768, 32767);
    const Wide im_c = std::clamp<Wide>(im_s, -32768, 32767);
    // Only an exponential background far from this frame's level can saturate here.
    overflow_events += (re_c != re_s ? 1U : 0U) + (im_c != im_s ? 1U : 0U);
    const u32 v = simd::portable::pack(static_cast<std::int32_t>(re_c), static_cast<std::int32_t>(im_c));
    row[c] = v;
    acc |= simd::magnitude_bits(v);
  }
  return acc;
}

// The exponential background (2^0 units) in units of `unit`, rounded. Beyond
// 2^40 every chirp of nonzero weight saturates (|x - mean| w >> 16 >= 2^24)
// and one of weight 0 is 0 whatever the mean: the clamp changes no output,
// and keeps the products in int64 and the rounding defined.
inline std::int64_t background_mean(float absolute, float unit) noexcept {
  constexpr float kLimit = 1099511627776.0F;  // 2^40
  return std::llround(std::clamp(absolute / unit, -kLimit, kLimit));
}

// One row's clutter removed (its chirps aligned to e_max, the clutter mean
// out, the Doppler window applied); returns its magnitude bits. `bg`: the
// row's exponential background (re, im; 2^0 units), nullptr for the frame
// mean. Out of line: the hot loop without clutter removal keeps its registers.
[[gnu::noinline]] u32 clutter_removed(const DetectorConfig& config, const DopplerStageTables& tables,
                                      const std::int8_t (*chirp_exponent)[kNumRx], std::uint32_t rx, int e_max,
                                      u32* row, float* bg, bool background_valid,
                                      std::uint32_t& overflow_events) noexcept {
  const std::uint32_t chirps = config.chirps_per_frame;
  std::int32_t sum_re = 0;
  std::int32_t sum_im = 0;
  for (std::uint32_t c = 0; c < chirps; ++c) {
    const auto d = static_cast<unsigned>(e_max - chirp_exponent[c][rx]);
    const u32 v = simd::asr16(row[c], d > 15U ? 15U : d);
    row[c] = v;
    sum_re += simd::portable::lo(v);
    sum_im += simd::portable::hi(v);
  }
  const auto nc = static_cast<std::int32_t>(chirps);
  const std::int32_t frame_mean_re = sum_re / nc;
  const std::int32_t frame_mean_im = sum_im / nc;
  std::int64_t mean_re = frame_mean_re;
  std::int64_t mean_im = frame_mean_im;
  if (bg != nullptr) {
    // The background is kept in units of 2^0 (absolute), the mean is in 2^e_max.
    const float unit = detail::pow2f(e_max);
    const float m_re = static_cast<float>(frame_mean_re) * unit;
    const float m_im = static_cast<float>(frame_mean_im) * unit;
    if (!background_valid) {
      bg[0] = m_re;
      bg[1] = m_im;
    } else {
      bg[0] += config.clutter_alpha * (m_re - bg[0]);
      bg[1] += config.clutter_alpha * (m_im - bg[1]);
    }
    mean_re = background_mean(bg[0], unit);
    mean_im = background_mean(bg[1], unit);
  }
  const auto cs = static_cast<unsigned>(tables.clutter_shift);
  constexpr std::int64_t kNarrowMean = 32768;
  if (mean_re >= -kNarrowMean && mean_re <= kNarrowMean && mean_im >= -kNarrowMean && mean_im <= kNarrowMean) {
    return remove_clutter<std::int32_t>(row, chirps, tables.doppler_window, static_cast<std::int32_t>(mean_re),
                                        static_cast<std::int32_t>(mean_im), cs, overflow_events);
  }
  return remove_clutter<std::int64_t>(row, chirps, tables.doppler_window, mean_re, mean_im, cs, overflow_events);
}

}  // namespace

// Per kept range bin and RX: align the chirps' exponents, clutter removal,
// Doppler window, Doppler FFT (in place, bit-reversed order).
DopplerStageResult doppler_stage(const DetectorConfig& config, const DetectorGeometry& geom,
                                 const DopplerStageTables& tables, const std::int8_t (*chirp_exponent)[kNumRx],
                                 std::uint32_t* cube, std::span<float> background, bool background_valid,
                                 std::int8_t (*doppler_exponent)[kNumRx]) noexcept {
  const std::uint32_t chirps = config.chirps_per_frame;
  const std::uint32_t dn = geom.doppler_fft_points;
  std::uint32_t overflow_events = 0;
  // The frame's exponent: the largest chirp exponent (negative for a weak
  // frame, whose range FFTs were scaled up).
  int e_max = -128;
  for (std::uint32_t c = 0; c < chirps; ++c) {
    for (std::uint32_t rx = 0; rx < kNumRx; ++rx) e_max = std::max<int>(e_max, chirp_exponent[c][rx]);
  }
  bool aligned[kNumRx];
  for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
    aligned[rx] = true;
    // A chirp of Doppler weight 0 is zero whatever its exponent.
    for (std::uint32_t c = 0; c < chirps; ++c) {
      aligned[rx] = aligned[rx] && (chirp_exponent[c][rx] == e_max || tables.doppler_window[c] == 0);
    }
  }
  for (std::uint32_t b = 0; b < geom.range_bins; ++b) {
    for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
      u32* row = cube + (static_cast<std::size_t>(b) * kNumRx + rx) * dn;
      u32 acc = 0;
      if (config.clutter_removal != ClutterRemoval::kOff) {
        float* bg = config.clutter_removal == ClutterRemoval::kExponential
                        ? background.data() + (static_cast<std::size_t>(b) * kNumRx + rx) * 2U
                        : nullptr;
        acc = clutter_removed(config, tables, chirp_exponent, rx, e_max, row, bg, background_valid, overflow_events);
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
          const auto d = static_cast<unsigned>(e_max - chirp_exponent[c][rx]);
          const u32 v = simd::asr16(row[c], d > 15U ? 15U : d);
          row[c] = v;
          acc |= simd::magnitude_bits(v);
        }
      }
      for (std::uint32_t c = chirps; c < dn; ++c) row[c] = 0U;
      int e = 0;
      cfft_q15_known_headroom(row, tables.doppler_log2, simd::headroom_bits(acc), false, e);
      doppler_exponent[b][rx] = static_cast<std::int8_t>(e);
    }
  }
  return {e_max, overflow_events};
}

}  // namespace radavoid::dsp
