// The Doppler stage and the power map against float references written here:
// the DFT over the chirps of the cube rows (aligned to one exponent, minus the
// clutter mean and windowed when clutter is removed), the exponential
// background's update, and the map |X1|^2 + |X2|^2 with its noise floor.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "dsp/detector.hpp"
#include "dsp/doppler_stage.hpp"
#include "dsp/fft.hpp"
#include "dsp/power_map.hpp"
#include "dsp/simd.hpp"
#include "dsp/window.hpp"

namespace {
using namespace radavoid;
using namespace radavoid::dsp;
using cd = std::complex<double>;

struct DopplerRig {
  DetectorConfig config{};
  DetectorGeometry geom{};
  std::vector<std::int16_t> window;
  std::vector<std::uint32_t> cube, input;
  std::vector<float> background;
  std::int8_t chirp_exponent[kMaxChirpsPerFrame][kNumRx]{};
  std::int8_t doppler_exponent[kMaxDetectorRangeBins][kNumRx]{};
  std::uint8_t position[kMaxChirpsPerFrame]{};
  unsigned log2dn = 0;

  explicit DopplerRig(const DetectorConfig& c) : config(c), geom(geometry(c)) {
    window.resize(c.chirps_per_frame);
    EXPECT_TRUE(design_window(c.doppler_window, window));
    log2dn = static_cast<unsigned>(std::log2(geom.doppler_fft_points));
    for (std::uint32_t m = 0; m < geom.doppler_fft_points; ++m) {
      position[m] = static_cast<std::uint8_t>(bit_reverse_index(m, log2dn));
    }
    cube.assign(geom.range_bins * kNumRx * geom.doppler_fft_points, 0xDEADBEEFU);  // past the chirps: overwritten
    background.assign(geom.range_bins * kNumRx * 2U, 0.0F);
  }
  // Random q15 chirps (a static part plus a moving one) with the given exponents.
  void fill(std::mt19937& rng, int amplitude, const std::vector<int>& exponents) {
    std::uniform_int_distribution<int> u(-amplitude, amplitude);
    const std::uint32_t dn = geom.doppler_fft_points;
    for (std::uint32_t b = 0; b < geom.range_bins; ++b) {
      for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
        const int static_re = u(rng) / 2;
        const int static_im = u(rng) / 2;
        for (std::uint32_t c = 0; c < config.chirps_per_frame; ++c) {
          cube[(b * kNumRx + rx) * dn + c] = simd::portable::pack(static_re + u(rng) / 2, static_im + u(rng) / 2);
        }
      }
    }
    for (std::uint32_t c = 0; c < config.chirps_per_frame; ++c) {
      for (std::uint32_t rx = 0; rx < kNumRx; ++rx)
        chirp_exponent[c][rx] = static_cast<std::int8_t>(exponents[c % exponents.size()]);
    }
    input = cube;
  }
  DopplerStageResult run(bool background_valid) {
    const int shift = config.clutter_removal == ClutterRemoval::kOff ? 0 : 1;
    return doppler_stage(config, geom, {window.data(), log2dn, shift}, chirp_exponent, cube.data(), background,
                         background_valid, doppler_exponent);
  }
  [[nodiscard]] cd chirp(std::uint32_t b, std::uint32_t rx, std::uint32_t c) const {  // input, in 2^0 units
    const std::uint32_t w = input[(b * kNumRx + rx) * geom.doppler_fft_points + c];
    return cd(simd::portable::lo(w), simd::portable::hi(w)) * std::ldexp(1.0, chirp_exponent[c][rx]);
  }
  [[nodiscard]] cd output(std::uint32_t b, std::uint32_t rx, std::uint32_t m, int frame_exponent) const {
    const std::uint32_t w = cube[(b * kNumRx + rx) * geom.doppler_fft_points + position[m]];
    const int shift = config.clutter_removal == ClutterRemoval::kOff ? 0 : 1;
    return cd(simd::portable::lo(w), simd::portable::hi(w)) *
           std::ldexp(1.0, frame_exponent + shift + doppler_exponent[b][rx]);
  }
};

// DFT over the chirps (zero-padded to the Doppler points) of row (b, rx)
// minus `mean`, weighted by the window when `windowed`.
cd reference(const DopplerRig& rig, std::uint32_t b, std::uint32_t rx, std::uint32_t m, cd mean, bool windowed) {
  cd sum{};
  const std::uint32_t dn = rig.geom.doppler_fft_points;
  for (std::uint32_t c = 0; c < rig.config.chirps_per_frame; ++c) {
    const double w = windowed ? rig.window[c] / 32768.0 : 1.0;
    sum += (rig.chirp(b, rx, c) - mean) * w * std::polar(1.0, -2.0 * M_PI * m * c / dn);
  }
  return sum;
}

cd row_mean(const DopplerRig& rig, std::uint32_t b, std::uint32_t rx) {
  cd sum{};
  for (std::uint32_t c = 0; c < rig.config.chirps_per_frame; ++c) sum += rig.chirp(b, rx, c);
  return sum / static_cast<double>(rig.config.chirps_per_frame);
}

double error_db(const DopplerRig& rig, int frame_exponent, const std::vector<cd>& means, bool windowed) {
  double err = 0, sig = 0;
  for (std::uint32_t b = 0; b < rig.geom.range_bins; ++b) {
    for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
      for (std::uint32_t m = 0; m < rig.geom.doppler_fft_points; ++m) {
        const cd want = reference(rig, b, rx, m, means.empty() ? cd{} : means[b * kNumRx + rx], windowed);
        err += std::norm(rig.output(b, rx, m, frame_exponent) - want);
        sig += std::norm(want);
      }
    }
  }
  return 10.0 * std::log10(err / sig);
}

// The exponential background's tests: a quarter of the way to each frame's means.
DetectorConfig exponential_background() {
  DetectorConfig c{};
  c.clutter_removal = ClutterRemoval::kExponential;
  c.clutter_alpha = 0.25F;
  return c;
}

TEST(DopplerStage, WithoutClutterRemovalTheChirpsAreAlignedAndTransformed) {
  for (std::uint16_t chirps : {16, 8, 64}) {  // 8 chirps: zero-padded to 16 Doppler points
    DetectorConfig c{};
    c.chirps_per_frame = chirps;
    ASSERT_EQ(validate(c), DetectorStatus::kOk);
    DopplerRig rig(c);
    std::mt19937 rng(chirps);
    for (const std::vector<int>& exponents : {std::vector<int>{2}, std::vector<int>{3, 2, 3, 1}}) {
      rig.fill(rng, 20000, exponents);
      const DopplerStageResult r = rig.run(false);
      EXPECT_EQ(r.frame_exponent, *std::max_element(exponents.begin(), exponents.end()));
      EXPECT_EQ(r.overflow_events, 0U);
      // Aligning floors the smaller chirps by up to 2 bits: still well below the FFT's own error.
      EXPECT_LT(error_db(rig, r.frame_exponent, {}, false), exponents.size() == 1 ? -60.0 : -45.0) << chirps;
    }
  }
}

TEST(DopplerStage, FrameMeanRemovedAndWindowed) {
  DetectorConfig c{};
  c.clutter_removal = ClutterRemoval::kFrameMean;
  DopplerRig rig(c);
  std::mt19937 rng(4);
  rig.fill(rng, 30000, {1});
  std::vector<cd> means;
  for (std::uint32_t b = 0; b < rig.geom.range_bins; ++b) {
    for (std::uint32_t rx = 0; rx < kNumRx; ++rx) means.push_back(row_mean(rig, b, rx));
  }
  const DopplerStageResult r = rig.run(false);
  EXPECT_EQ(r.overflow_events, 0U);
  EXPECT_LT(error_db(rig, r.frame_exponent, means, true), -50.0);
}

TEST(DopplerStage, ExponentialBackgroundStartsFromTheMeansThenFollowsThem) {
  DopplerRig rig(exponential_background());
  std::mt19937 rng(8);
  rig.fill(rng, 20000, {2});
  std::vector<cd> background;
  for (std::uint32_t b = 0; b < rig.geom.range_bins; ++b) {
    for (std::uint32_t rx = 0; rx < kNumRx; ++rx) background.push_back(row_mean(rig, b, rx));
  }
  DopplerStageResult r = rig.run(false);
  for (std::size_t i = 0; i < background.size(); ++i) {
    // The stage's mean is the integer mean of the q15 words (truncated towards 0).
    EXPECT_NEAR(rig.background[2 * i], background[i].real(), 4.0 + 1e-6 * std::abs(background[i].real()));
    EXPECT_NEAR(rig.background[2 * i + 1], background[i].imag(), 4.0 + 1e-6 * std::abs(background[i].imag()));
  }
  EXPECT_LT(error_db(rig, r.frame_exponent, background, true), -50.0);
  // A second frame: background += alpha (mean - background), and that is what is removed.
  rig.fill(rng, 20000, {3});
  for (std::uint32_t b = 0; b < rig.geom.range_bins; ++b) {
    for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
      cd& bg = background[b * kNumRx + rx];
      bg += 0.25 * (row_mean(rig, b, rx) - bg);
    }
  }
  r = rig.run(true);
  EXPECT_EQ(r.frame_exponent, 3);
  for (std::size_t i = 0; i < background.size(); ++i) {
    EXPECT_NEAR(rig.background[2 * i], background[i].real(), 8.0) << i;
    EXPECT_NEAR(rig.background[2 * i + 1], background[i].imag(), 8.0) << i;
  }
  EXPECT_LT(error_db(rig, r.frame_exponent, background, true), -45.0);
}

// A background far above the frame (strong frames, then one 2^15 weaker:
// the exponent fell from 3 to -12): its mean is about 2^28 of this frame's
// units, (x - mean) w far beyond an int (the products once overflowed), and
// nearly every chirp of nonzero weight saturates at -32768 or 32767, counted. The
// inputs the stage must transform are written here in int64, and the output
// is their DFT.
TEST(DopplerStage, ABackgroundFarAboveTheFrameSaturatesItsChirps) {
  DopplerRig rig(exponential_background());
  std::mt19937 rng(12);
  rig.fill(rng, 30000, {3});
  (void)rig.run(false);
  rig.fill(rng, 20000, {-12});
  const DopplerStageResult r = rig.run(true);
  EXPECT_EQ(r.frame_exponent, -12);
  const std::uint32_t dn = rig.geom.doppler_fft_points;
  const double unit = std::ldexp(1.0, r.frame_exponent);
  std::uint32_t saturated = 0;
  double err = 0.0, sig = 0.0, far = 0.0;
  for (std::uint32_t b = 0; b < rig.geom.range_bins; ++b) {
    for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
      const float* bg = rig.background.data() + (b * kNumRx + rx) * 2U;
      const std::int64_t mean[2] = {std::llround(bg[0] / unit), std::llround(bg[1] / unit)};
      far = std::max(far, static_cast<double>(std::max(std::llabs(mean[0]), std::llabs(mean[1]))));
      std::vector<cd> x(rig.config.chirps_per_frame);
      for (std::uint32_t k = 0; k < rig.config.chirps_per_frame; ++k) {
        const std::uint32_t word = rig.input[(b * kNumRx + rx) * dn + k];
        const std::int64_t v[2] = {simd::portable::lo(word), simd::portable::hi(word)};
        double out[2];
        for (int part = 0; part < 2; ++part) {
          const std::int64_t shifted = ((v[part] - mean[part]) * rig.window[k]) >> 16;
          const std::int64_t clamped = std::clamp<std::int64_t>(shifted, -32768, 32767);
          saturated += clamped != shifted ? 1U : 0U;
          out[part] = static_cast<double>(clamped);
        }
        x[k] = cd(out[0], out[1]) * std::ldexp(1.0, r.frame_exponent + 1);
      }
      for (std::uint32_t m = 0; m < dn; ++m) {
        cd want{};
        for (std::uint32_t k = 0; k < x.size(); ++k) want += x[k] * std::polar(1.0, -2.0 * M_PI * m * k / dn);
        err += std::norm(rig.output(b, rx, m, r.frame_exponent) - want);
        sig += std::norm(want);
      }
    }
  }
  EXPECT_GT(far, 1.0e6) << "the background stands far above the frame";
  // Nearly every chirp but the Hann window's first (weight 0), both parts
  // (a row whose background is under about 420 keeps its lightest chirps).
  EXPECT_GT(saturated, 0.95 * rig.geom.range_bins * kNumRx * 2U * (rig.config.chirps_per_frame - 1U));
  EXPECT_EQ(r.overflow_events, saturated);
  EXPECT_LT(10.0 * std::log10(err / sig), -45.0);
}

TEST(PowerMap, IsTheSumOfBothChannelsPowersInTheCodesUnit) {
  DetectorConfig c{};
  const DetectorGeometry g = geometry(c);
  const std::uint32_t dn = g.doppler_fft_points;
  std::mt19937 rng(2);
  std::uniform_int_distribution<int> u(-32768, 32767);
  std::vector<std::uint32_t> cube(g.range_bins * kNumRx * dn);
  for (auto& w : cube) w = simd::portable::pack(u(rng), u(rng));
  std::int8_t doppler_exponent[kMaxDetectorRangeBins][kNumRx]{};
  for (std::uint32_t b = 0; b < g.range_bins; ++b) {
    doppler_exponent[b][0] = static_cast<std::int8_t>(b % 5);
    doppler_exponent[b][1] = static_cast<std::int8_t>(3 - static_cast<int>(b % 3));
  }
  std::uint8_t position[kMaxChirpsPerFrame]{};
  for (std::uint32_t m = 0; m < dn; ++m) position[m] = static_cast<std::uint8_t>(bit_reverse_index(m, 4));
  std::vector<float> map(g.range_bins * dn), sort(g.range_bins * dn);
  float value_scale[kMaxDetectorRangeBins][kNumRx]{};
  const int frame_exponent = -2;
  const int clutter_shift = 1;
  power_map(g, {cube.data(), position, doppler_exponent, frame_exponent, clutter_shift}, map, sort, value_scale);
  for (std::uint32_t b = 0; b < g.range_bins; ++b) {
    for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
      EXPECT_EQ(value_scale[b][rx], std::ldexp(1.0F, doppler_exponent[b][rx]));
    }
    for (std::uint32_t m = 0; m < dn; ++m) {
      double want = 0.0;
      for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
        const std::uint32_t w = cube[(b * kNumRx + rx) * dn + position[m]];
        // The word times 2^(e + shift + Doppler exponent) is 8 times the windowed code's DFT.
        const double unit = std::ldexp(1.0, frame_exponent + clutter_shift + doppler_exponent[b][rx] - 3);
        want += std::norm(cd(simd::portable::lo(w), simd::portable::hi(w)) * unit);
      }
      EXPECT_NEAR(map[b * dn + m], want, 1e-6 * want) << b << " " << m;
      EXPECT_EQ(sort[b * dn + m], map[b * dn + m]);
    }
  }
  // The noise floor: the median cell, in dB.
  std::vector<float> sorted = map;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_NEAR(noise_floor_db(sort), 10.0 * std::log10(sorted[sorted.size() / 2]), 1e-4);
  std::vector<float> zeros(9, 0.0F);
  EXPECT_NEAR(noise_floor_db(zeros), -300.0F, 1e-3F);  // floored at 1e-30
}

}  // namespace
