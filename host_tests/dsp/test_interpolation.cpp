// The sub-bin interpolation against references written here: the offset
// formulas on exact (double-precision) spectra of tones, and the range and
// Doppler offsets of a hit on a cube built from the analytic 2-D windowed DFT
// of a target between the bins.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <random>
#include <vector>

#include "dsp/detector.hpp"
#include "dsp/fft.hpp"
#include "dsp/interpolation.hpp"
#include "dsp/simd.hpp"
#include "dsp/window.hpp"

namespace {
using namespace radavoid;
using namespace radavoid::dsp;
using cd = std::complex<double>;

// DFT bin k of the windowed tone w[n] e^{j (2 pi f n / len + phase)}.
cd windowed_tone(WindowKind w, std::uint32_t len, double f, double k, double phase) {
  cd sum{};
  for (std::uint32_t n = 0; n < len; ++n) {
    sum += static_cast<double>(window_value(w, n, len)) * std::polar(1.0, 2.0 * M_PI * (f - k) * n / len + phase);
  }
  return sum;
}

CellValue as_cell(cd v) {
  return {static_cast<float>(v.real()), static_cast<float>(v.imag())};
}

TEST(Interpolation, LogParabolaIsExactOnAGaussianPeak) {
  for (double d = -0.45; d <= 0.45; d += 0.05) {
    auto p = [&](double k) { return static_cast<float>(1000.0 * std::exp(-(k - d) * (k - d) / 0.8)); };
    EXPECT_NEAR(log_parabola_offset(p(-1.0), p(0.0), p(1.0)), d, 2e-5) << d;
  }
  EXPECT_EQ(log_parabola_offset(1.0F, 1.0F, 1.0F), 0.0F);      // flat: no maximum
  EXPECT_EQ(log_parabola_offset(1.0F, 0.5F, 1.0F), 0.0F);      // a minimum
  EXPECT_EQ(log_parabola_offset(1.0F, 100.0F, 200.0F), 0.5F);  // clamped to half a bin
  EXPECT_EQ(log_parabola_offset(0.0F, 100.0F, 0.0F), 0.0F);    // zeros are 1e-30, not -inf
}

TEST(Interpolation, ThreePointFormulasOnHannAndRectangularSpectra) {
  constexpr std::uint32_t kLen = 256;
  for (WindowKind w : {WindowKind::kHann, WindowKind::kRectangular}) {
    for (double d = -0.5; d <= 0.5; d += 0.0625) {
      // Two RX channels of different amplitude and phase.
      CellValue lo[kNumRx], mid[kNumRx], hi[kNumRx];
      for (std::size_t rx = 0; rx < kNumRx; ++rx) {
        const double phase = rx == 0 ? 0.3 : -2.0;
        const double a = rx == 0 ? 1.0 : 0.4;
        lo[rx] = as_cell(a * windowed_tone(w, kLen, 40.0 + d, 39.0, phase));
        mid[rx] = as_cell(a * windowed_tone(w, kLen, 40.0 + d, 40.0, phase));
        hi[rx] = as_cell(a * windowed_tone(w, kLen, 40.0 + d, 41.0, phase));
      }
      // Exact in the large-N limit: the finite-N error is about d (pi / N)^2.
      EXPECT_NEAR(three_point_offset(w, lo, mid, hi), d, 2e-4) << static_cast<int>(w) << " " << d;
    }
  }
  const CellValue zero[kNumRx] = {};
  EXPECT_EQ(three_point_offset(WindowKind::kHann, zero, zero, zero), 0.0F);
}

// A cube and map of the configuration's geometry holding one target at
// (range bin, Doppler bin) = (kr, km), fractional, from the analytic windowed
// 2-D DFT (separable: range spectrum times Doppler spectrum), quantised to q15.
struct Spectrum {
  DetectorConfig config{};
  DetectorGeometry geom{};
  std::vector<std::uint32_t> cube;
  std::vector<float> map;
  std::vector<float> value_scale;
  std::uint8_t position[kMaxChirpsPerFrame]{};
  CellValue range_phase[2 * kRangeTaps + 1]{};
  CellValue doppler_phase[2 * kDopplerTaps + 1]{};

  // noise_sigma: complex white noise per sample (E|n|^2 = sigma^2) in units of the target's amplitude;
  // remove_mean: each chirp's mean taken from its samples before the window, as the range stage does.
  Spectrum(const DetectorConfig& c, double kr, double km, double noise_sigma = 0.0, unsigned seed = 0,
           bool remove_mean = false)
      : config(c), geom(geometry(c)) {
    const std::uint32_t nr = geom.range_fft_points;
    const std::uint32_t dn = geom.doppler_fft_points;
    const std::uint32_t ns = c.samples_per_chirp;
    const unsigned log2dn = static_cast<unsigned>(std::log2(dn));
    for (std::uint32_t m = 0; m < dn; ++m) position[m] = static_cast<std::uint8_t>(bit_reverse_index(m, log2dn));
    cube.assign(geom.range_bins * kNumRx * dn, 0U);
    map.assign(geom.range_bins * dn, 0.0F);
    value_scale.assign(geom.range_bins * kNumRx, 0.5F);  // the cube words are twice the map's unit
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, noise_sigma / std::sqrt(2.0));
    // The samples x[n, k] of chirp k, the windowed 2-D DFT of them at the kept
    // range bins (on nr points) and the dn Doppler points.
    const double amplitude = 10000.0 / (0.5 * ns * 0.5 * c.chirps_per_frame);
    std::vector<cd> y(geom.range_bins * kNumRx * dn);
    for (std::uint32_t k = 0; k < c.chirps_per_frame; ++k) {
      const double wd = window_value(c.doppler_window, k, c.chirps_per_frame);
      for (std::size_t rx = 0; rx < kNumRx; ++rx) {
        std::vector<cd> x(ns);
        cd mean{};
        for (std::uint32_t n = 0; n < ns; ++n) {
          const cd tone =
              std::polar(rx == 0 ? 1.0 : 0.7, 2.0 * M_PI * (kr * n / nr + km * k / dn) + (rx == 0 ? 0.4 : 1.9));
          x[n] = tone + cd(noise(rng), noise(rng));
          mean += x[n] / static_cast<double>(ns);
        }
        for (std::uint32_t n = 0; n < ns; ++n) {
          x[n] = static_cast<double>(window_value(c.range_window, n, ns)) * (remove_mean ? x[n] - mean : x[n]);
        }
        for (std::uint32_t b = 0; b < geom.range_bins; ++b) {
          cd r{};
          for (std::uint32_t n = 0; n < ns; ++n)
            r += x[n] * std::polar(1.0, -2.0 * M_PI * (geom.first_bin + b) * n / nr);
          for (std::uint32_t m = 0; m < dn; ++m) {
            y[(b * kNumRx + rx) * dn + m] += wd * r * std::polar(1.0, -2.0 * M_PI * m * k / dn);
          }
        }
      }
    }
    for (std::uint32_t b = 0; b < geom.range_bins; ++b) {
      for (std::uint32_t m = 0; m < dn; ++m) {
        float power = 0.0F;
        for (std::size_t rx = 0; rx < kNumRx; ++rx) {
          const cd v = amplitude * y[(b * kNumRx + rx) * dn + m];
          const auto re = static_cast<std::int32_t>(std::lround(v.real()));
          const auto im = static_cast<std::int32_t>(std::lround(v.imag()));
          cube[(b * kNumRx + rx) * dn + position[m]] = simd::portable::pack(re, im);
          power += 0.25F * static_cast<float>(re * re + im * im);
        }
        map[b * dn + m] = power;
      }
    }
    for (int j = -static_cast<int>(kRangeTaps); j <= static_cast<int>(kRangeTaps); ++j) {
      range_phase[j + kRangeTaps] = {static_cast<float>(std::cos(M_PI * j / nr)),
                                     static_cast<float>(std::sin(M_PI * j / nr))};
    }
    for (int l = -kDopplerTaps; l <= kDopplerTaps; ++l) {
      doppler_phase[l + kDopplerTaps] = {static_cast<float>(std::cos(M_PI * l / dn)),
                                         static_cast<float>(std::sin(M_PI * l / dn))};
    }
  }
  [[nodiscard]] SpectrumView view() const {
    return {cube.data(), map.data(),   position, reinterpret_cast<const float(*)[kNumRx]>(value_scale.data()),
            range_phase, doppler_phase};
  }
};

TEST(Interpolation, RangeAndDopplerOffsetsOfATargetBetweenTheBins) {
  DetectorConfig c{};
  ASSERT_EQ(validate(c), DetectorStatus::kOk);
  double worst_range = 0.0, worst_doppler = 0.0;
  for (double dr = -0.45; dr <= 0.45; dr += 0.15) {
    for (double dd = -0.45; dd <= 0.45; dd += 0.15) {
      const Spectrum s(c, 10.0 + dr, 5.0 + dd);
      const std::uint32_t b = 10U - s.geom.first_bin;
      const float got_dd = doppler_offset(c, s.geom, s.view(), b, 5U);
      const float got_dr = range_offset(c, s.geom, s.view(), b, 5U, got_dd);
      worst_doppler = std::max(worst_doppler, std::abs(got_dd - dd));
      worst_range = std::max(worst_range, std::abs(got_dr - dr));
    }
  }
  // 16 chirps: the three-point formula's finite-N error; 64 samples: the
  // periodogram's refinement on 13 bins, both on q15-rounded cells.
  std::printf("worst offsets: range %.6f, Doppler %.6f bins\n", worst_range, worst_doppler);
  EXPECT_LT(worst_doppler, 0.001);
  EXPECT_LT(worst_range, 0.002);
}

TEST(Interpolation, InNoiseTheRangeRefinementBeatsTheThreePointFormula) {
  // Without noise the three-point formula alone is exact; in noise the
  // periodogram over 13 bins is the better estimate (about 20 dB SNR per cell here).
  DetectorConfig c{};
  double se_refined = 0.0, se_three_point = 0.0;
  constexpr int kTrials = 60;
  for (int t = 0; t < kTrials; ++t) {
    const double dr = -0.4 + 0.8 * t / kTrials;
    const Spectrum s(c, 10.0 + dr, 5.0, 2.0, static_cast<unsigned>(t));
    const std::uint32_t b = 10U - s.geom.first_bin;
    const float dd = doppler_offset(c, s.geom, s.view(), b, 5U);
    se_refined += std::pow(range_offset(c, s.geom, s.view(), b, 5U, dd) - dr, 2);
    CellValue lo[kNumRx], mid[kNumRx], hi[kNumRx];
    for (std::size_t rx = 0; rx < kNumRx; ++rx) {
      auto at = [&](std::uint32_t bin) {
        const std::uint32_t w = s.cube[(bin * kNumRx + rx) * s.geom.doppler_fft_points + s.position[5]];
        return CellValue{static_cast<float>(simd::portable::lo(w)), static_cast<float>(simd::portable::hi(w))};
      };
      lo[rx] = at(b - 1);
      mid[rx] = at(b);
      hi[rx] = at(b + 1);
    }
    se_three_point += std::pow(three_point_offset(WindowKind::kHann, lo, mid, hi) - dr, 2);
  }
  const double rmse_refined = std::sqrt(se_refined / kTrials);
  const double rmse_three_point = std::sqrt(se_three_point / kTrials);
  std::printf("range RMSE in noise: refined %.4f, three-point %.4f bins\n", rmse_refined, rmse_three_point);
  EXPECT_LT(rmse_refined, 0.8 * rmse_three_point);
}

// A peak at bin 1 or 2, the per-chirp mean removed as the range stage does:
// the two-point ratio of the peak's bin and the next, for Hann with the
// removed mean's share in bin 1 (interpolation.cpp), for rectangular as it is
// (its transform is 0 at bin 1). Bin 1 reaches from bin 0.25 to 1.625.
TEST(Interpolation, NearestBinsUseTheTwoPointRatio) {
  for (const WindowKind w : {WindowKind::kHann, WindowKind::kRectangular}) {
    DetectorConfig c{};
    c.min_range_m = 0.0F;
    c.range_window = w;
    const Spectrum probe(c, 1.0, 3.0);
    ASSERT_EQ(probe.geom.first_bin, 0U);
    for (double kr = 0.3; kr <= 2.45; kr += 0.05) {
      const Spectrum s(c, kr, 3.0, 0.0, 0U, true);
      const std::uint32_t b = kr < 1.55 ? 1U : 2U;
      const float got = range_offset(c, s.geom, s.view(), b, 3U, 0.0F);
      EXPECT_NEAR(b + got, kr, 0.005) << "window " << static_cast<int>(w) << ", bin " << kr;
    }
  }
}

TEST(Interpolation, OtherWindowsAndZeroPaddingFitTheMapsLogParabola) {
  for (int variant = 0; variant < 2; ++variant) {
    DetectorConfig c{};
    if (variant == 0) {
      c.range_window = WindowKind::kBlackman;
      c.doppler_window = WindowKind::kBlackman;
    } else {
      c.range_zero_padding = 2;
      c.chirps_per_frame = 8;  // 16 Doppler points: zero-padded too
    }
    ASSERT_EQ(validate(c), DetectorStatus::kOk);
    const double kr = variant == 0 ? 9.7 : 19.3;
    const Spectrum s(c, kr, 2.2);
    const std::uint32_t dn = s.geom.doppler_fft_points;
    const std::uint32_t b = static_cast<std::uint32_t>(std::lround(kr)) - s.geom.first_bin;
    const float* map = s.map.data();
    EXPECT_EQ(doppler_offset(c, s.geom, s.view(), b, 2U),
              log_parabola_offset(map[b * dn + 1], map[b * dn + 2], map[b * dn + 3]));
    EXPECT_EQ(range_offset(c, s.geom, s.view(), b, 2U, 0.2F),
              log_parabola_offset(map[(b - 1) * dn + 2], map[b * dn + 2], map[(b + 1) * dn + 2]));
    // The Gaussian fit is biased but on the right side of the bin.
    EXPECT_NEAR(range_offset(c, s.geom, s.view(), b, 2U, 0.2F), kr - std::lround(kr), 0.1);
  }
}

}  // namespace
