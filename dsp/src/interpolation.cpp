#include "dsp/interpolation.hpp"

#include <algorithm>
#include <cmath>

#include "common/physics.hpp"
#include "common/portable_math.hpp"
#include "dsp/detector.hpp"
#include "dsp/simd.hpp"

namespace radavoid::dsp {
namespace {

using simd::u32;

struct SinCos {
  float sin;
  float cos;
};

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

}  // namespace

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

namespace {

// Complex value of cell (b, m) of one RX, in the map's common scale.
inline CellValue value_at(const SpectrumView& s, std::uint32_t dn, std::uint32_t b, std::uint32_t rx,
                          std::uint32_t m) noexcept {
  const u32 x = s.cube[(static_cast<std::size_t>(b) * kNumRx + rx) * dn + s.doppler_position[m & (dn - 1U)]];
  const float scale = s.value_scale[b][rx];
  return {static_cast<float>(simd::portable::lo(x)) * scale, static_cast<float>(simd::portable::hi(x)) * scale};
}

}  // namespace

// Exact three-point estimators: see the header. Other windows and zero-padded
// spectra: log-parabola on the powers.
float three_point_offset(WindowKind window, const CellValue (&lo)[kNumRx], const CellValue (&mid)[kNumRx],
                         const CellValue (&hi)[kNumRx]) noexcept {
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
// gives the values Y used here (no scalloping loss). Every kept bin within
// kRangeTaps is used, bins 0 and 1 too: they hold the per-chirp DC removal and
// the leakage, but leaving a bin out is not neutral. It takes its Dirichlet
// kernel out of the sum, a sinc that is 0 at the other bins but has a slope of
// about |Y| / (its distance) at the peak: bin 1 of the public recording
// f763d0d2 (9 dB under its echo at bin 2.95, by its leakage) moved the maximum
// by 0.22 bin (2.05 m against the zero-padded DFT's 2.22 m). With them the
// sum is the zero-padded DFT of what the range stage transformed.
namespace {
constexpr float kMinOffset = 1.0e-4F;
// The lowest offset reported for a peak at bin 1 (bin 0.25) and the ratio
// that gives it (2 / (2 - kMinBin1Offset)^2).
constexpr float kMinBin1Offset = -0.75F;
constexpr float kMinBin1Ratio = 2.0F / ((2.0F - kMinBin1Offset) * (2.0F - kMinBin1Offset));
// The highest (bin 1.625): the power's maximum stays at bin 1 up to about bin 1.55.
constexpr float kMaxBin1Offset = 0.625F;

float range_periodogram(const CellValue* tap_phase, std::uint32_t range_fft_points,
                        const CellValue (&y)[kNumRx][2 * kRangeTaps + 1], std::int32_t j_first, std::int32_t j_last,
                        float d) noexcept {
  if (std::fabs(d) < kMinOffset) d = kMinOffset;
  const float n = static_cast<float>(range_fft_points);
  const auto taps = static_cast<std::int32_t>(kRangeTaps);
  // sin(pi (d - j) / N) = sin(pi d / N) cos(pi j / N) - cos(pi d / N) sin(pi j / N).
  const SinCos a = sincos_small(kPi * d / n);  // |d| < 1, n >= 16
  const float sd = a.sin;
  const float cd = a.cos;
  float zr[kNumRx] = {};
  float zi[kNumRx] = {};
  for (std::int32_t j = j_first; j <= j_last; ++j) {
    const CellValue c = tap_phase[j + taps];
    const float inv = 1.0F / (sd * c.re - cd * c.im);
    for (std::size_t rx = 0; rx < kNumRx; ++rx) {
      zr[rx] = repeatable::fmadd(y[rx][j + taps].re, inv, zr[rx]);
      zi[rx] = repeatable::fmadd(y[rx][j + taps].im, inv, zi[rx]);
    }
  }
  float total = 0.0F;
  for (std::size_t rx = 0; rx < kNumRx; ++rx)
    total = repeatable::fmadd(zr[rx], zr[rx], repeatable::fmadd(zi[rx], zi[rx], total));
  const float s = sincos_small(kPi * std::clamp(d, -0.75F, 0.75F)).sin;  // |d| <= 0.7 here
  return s * s * total;
}

bool tap_usable(const DetectorGeometry& geom, std::uint32_t b, std::int32_t j) noexcept {
  const std::int32_t idx = static_cast<std::int32_t>(b) + j;
  return idx >= 0 && idx < static_cast<std::int32_t>(geom.range_bins);
}

}  // namespace

float range_offset(const DetectorConfig& config, const DetectorGeometry& geom, const SpectrumView& s, std::uint32_t b,
                   std::uint32_t m, float doppler_offset) noexcept {
  const WindowKind w = config.range_window;
  const std::uint32_t dn = geom.doppler_fft_points;
  if (config.range_zero_padding > 1U || (w != WindowKind::kHann && w != WindowKind::kRectangular)) {
    return log_parabola_offset(s.map[(b - 1U) * dn + m], s.map[b * dn + m], s.map[(b + 1U) * dn + m]);
  }
  if (geom.first_bin + b <= 2U) {
    // A peak at bin 1 or 2: the exact two-point ratio of the peak's bin k and
    // bin k + 1, a = -Re[X(k + 1) / X(k)] (both RX by least squares). The
    // per-chirp mean removed before the window takes D(f) W(k) from every
    // bin, D(f) the tone's own mean over the chirp, W the window's transform:
    // only bins 0 and +-1 for Hann (W(1) = -N / 4), only bin 0 for rectangular.
    //   Hann, bin 2:        a = (1 + d) / (2 - d)   (bins 2 and 3 as they are)
    //   Hann, bin 1:        a = 2 / (2 - d)^2       (bin 1 with the removed
    //                       mean's share: X(1) ~ (3 - f) / ((f - 1)(2 - f)),
    //                       X(2) ~ 1 / ((f - 2)(f - 1)(3 - f)), f = 1 + d)
    //   rectangular:        a = d / (1 - d)
    // (large-N limit, exact for any d; within 0.002 bin at 64 samples). The
    // ratio uses the peak's own bin and the next, not bins farther out: an
    // extended echo (a wall) is no one tone, and its farther parts must not
    // move the nearest peak away.
    const bool bin1 = geom.first_bin + b == 1U;
    float num = 0.0F;
    float den = 0.0F;
    for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
      const CellValue at = value_at(s, dn, b, rx, m);
      const CellValue next = value_at(s, dn, b + 1U, rx, m);
      num -= next.re * at.re + next.im * at.im;
      den += at.re * at.re + at.im * at.im;
    }
    if (!(den > 0.0F)) return 0.0F;
    const float a = num / den;
    float d = 0.0F;
    if (w == WindowKind::kRectangular) {
      d = a / (1.0F + a);
    } else if (!bin1) {
      d = (2.0F * a - 1.0F) / (1.0F + a);
    } else {
      // d = 2 - sqrt(2 / a); a <= 2 / 2.75^2 (or not positive) is at or below
      // the lower bound.
      d = a > kMinBin1Ratio ? 2.0F - std::sqrt(2.0F / a) : kMinBin1Offset;
    }
    // Bin 1 reaches down to kMinBin1Offset: the DC removal keeps the power's
    // maximum at bin 1 for an echo below bin 0.5, and a range held at the
    // cell's edge there would stand still while the echo comes nearer.
    return bin1 ? std::clamp(d, kMinBin1Offset, kMaxBin1Offset) : std::clamp(d, -0.5F, 0.5F);
  }
  CellValue lo[kNumRx];
  CellValue mid[kNumRx];
  CellValue hi[kNumRx];
  for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
    lo[rx] = value_at(s, dn, b - 1U, rx, m);
    mid[rx] = value_at(s, dn, b, rx, m);
    hi[rx] = value_at(s, dn, b + 1U, rx, m);
  }
  float d = three_point_offset(w, lo, mid, hi);
  // Doppler interpolation weights at the peak's Doppler offset.
  // sin(pi (dd - l) / nd) = sin(pi dd / nd) cos(pi l / nd) - cos(pi dd / nd) sin(pi l / nd).
  float wr[2 * kDopplerTaps + 1];
  float wi[2 * kDopplerTaps + 1];
  const float dd = std::fabs(doppler_offset) < kMinOffset ? kMinOffset : doppler_offset;
  const SinCos pd = sincos_small(kPi * dd / static_cast<float>(dn));  // |dd| <= 0.5
  for (std::int32_t l = -kDopplerTaps; l <= kDopplerTaps; ++l) {
    const CellValue t = s.doppler_tap_phase[l + kDopplerTaps];
    const float den = pd.sin * t.re - pd.cos * t.im;
    wr[l + kDopplerTaps] = t.re / den;
    wi[l + kDopplerTaps] = t.im / den;
  }
  CellValue y[kNumRx][2 * kRangeTaps + 1];
  const auto taps = static_cast<std::int32_t>(kRangeTaps);
  std::int32_t j_first = -taps;
  std::int32_t j_last = taps;
  while (!tap_usable(geom, b, j_first)) ++j_first;
  while (!tap_usable(geom, b, j_last)) --j_last;
  // The Doppler cells' positions (bit-reversed) are the same for every tap;
  // each tap's scale 2^(Doppler exponent) is applied once to its sum.
  std::uint32_t pos[2 * kDopplerTaps + 1];
  for (std::int32_t l = -kDopplerTaps; l <= kDopplerTaps; ++l) {
    pos[l + kDopplerTaps] =
        s.doppler_position[(m + dn + static_cast<std::uint32_t>(l + static_cast<std::int32_t>(dn))) & (dn - 1U)];
  }
  for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
    for (std::int32_t j = j_first; j <= j_last; ++j) {
      CellValue acc{};
      const auto bj = static_cast<std::uint32_t>(static_cast<std::int32_t>(b) + j);
      const u32* row = s.cube + (static_cast<std::size_t>(bj) * kNumRx + rx) * dn;
      for (std::int32_t l = 0; l <= 2 * kDopplerTaps; ++l) {
        const u32 x = row[pos[l]];
        const auto vr = static_cast<float>(simd::portable::lo(x));
        const auto vi = static_cast<float>(simd::portable::hi(x));
        acc.re = repeatable::fmadd(vr, wr[l], acc.re);
        acc.re = repeatable::fmadd(-vi, wi[l], acc.re);
        acc.im = repeatable::fmadd(vr, wi[l], acc.im);
        acc.im = repeatable::fmadd(vi, wr[l], acc.im);
      }
      const float scale = s.value_scale[bj][rx];
      acc.re *= scale;
      acc.im *= scale;
      // Times the tap's phase e^{j pi j / N} here, once.
      const CellValue c = s.range_tap_phase[j + taps];
      y[rx][j + taps] = {acc.re * c.re - acc.im * c.im, acc.re * c.im + acc.im * c.re};
    }
  }
  // The three-point formula is exact without noise but uses only three bins:
  // refine towards the maximum of the interpolated windowed periodogram by
  // parabolic steps, a coarse one (0.1 bin), repeated while it moves by its
  // whole reach (the three-point value far off: other echoes or saturation
  // harmonics within the three bins; at most kMaxCoarseRangeSteps, and only
  // one while fewer than kMinRefinementTaps taps are usable below the peak:
  // there the truncated interpolation is the less sure), then a fine one.
  float move = 0.0F;
  float curvature = 0.0F;  // of the last three-point parabola, per bin^2 (< 0)
  // One parabolic step of reach h; false when the parabola is not concave.
  auto step = [&](float h) {
    const float pm = range_periodogram(s.range_tap_phase, geom.range_fft_points, y, j_first, j_last, d - h);
    const float p0 = range_periodogram(s.range_tap_phase, geom.range_fft_points, y, j_first, j_last, d);
    const float pp = range_periodogram(s.range_tap_phase, geom.range_fft_points, y, j_first, j_last, d + h);
    const float den = pm - 2.0F * p0 + pp;
    if (!(den < 0.0F)) return false;
    curvature = den / (h * h);
    move = 0.5F * h * (pm - pp) / den;
    d += std::clamp(move, -h, h);
    return true;
  };
  if (step(0.1F)) {
    if (j_first <= -kMinRefinementTaps) {
      for (unsigned k = 1; k < kMaxCoarseRangeSteps && std::fabs(move) > 0.1F; ++k) {
        d = std::clamp(d, -0.5F, 0.5F);
        if (!step(0.1F)) break;
      }
    }
    // The fine step (0.04 bin) from the slope between two points and the
    // last coarse parabola's curvature (the periodogram's within 0.1 bin of
    // its maximum): one evaluation fewer than a three-point fit.
    constexpr float kFine = 0.04F;
    const float pm = range_periodogram(s.range_tap_phase, geom.range_fft_points, y, j_first, j_last, d - kFine);
    const float pp = range_periodogram(s.range_tap_phase, geom.range_fft_points, y, j_first, j_last, d + kFine);
    d += std::clamp(0.5F * (pm - pp) / (kFine * curvature), -kFine, kFine);
  }
  return std::clamp(d, -0.5F, 0.5F);
}

float doppler_offset(const DetectorConfig& config, const DetectorGeometry& geom, const SpectrumView& s, std::uint32_t b,
                     std::uint32_t m) noexcept {
  const WindowKind w = config.doppler_window;
  const std::uint32_t dn = geom.doppler_fft_points;
  const std::uint32_t mm = (m + dn - 1U) & (dn - 1U);
  const std::uint32_t mp = (m + 1U) & (dn - 1U);
  if (dn > config.chirps_per_frame || (w != WindowKind::kHann && w != WindowKind::kRectangular)) {
    return log_parabola_offset(s.map[b * dn + mm], s.map[b * dn + m], s.map[b * dn + mp]);
  }
  CellValue lo[kNumRx];
  CellValue mid[kNumRx];
  CellValue hi[kNumRx];
  for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
    lo[rx] = value_at(s, dn, b, rx, mm);
    mid[rx] = value_at(s, dn, b, rx, m);
    hi[rx] = value_at(s, dn, b, rx, mp);
  }
  return three_point_offset(w, lo, mid, hi);
}

}  // namespace radavoid::dsp
