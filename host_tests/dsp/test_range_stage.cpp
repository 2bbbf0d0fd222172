// The range stage against a float reference written here: per chirp and RX
// the codes minus their mean (rounded to an integer, as the stage takes it),
// times the range window, DFT at the kept bins, times the Doppler weight
// (no clutter removal); and its checks of the codes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "dsp/detector.hpp"
#include "dsp/range_stage.hpp"
#include "dsp/simd.hpp"
#include "dsp/window.hpp"
#include "synthetic_frame.hpp"

namespace {
using namespace radavoid;
using namespace radavoid::dsp;
using cd = std::complex<double>;

// The tables as Detector::init designs them, and the stage's outputs.
struct RangeRig {
  DetectorConfig config{};
  DetectorGeometry geom{};
  std::vector<std::int16_t> range_window, doppler_window;
  std::vector<std::int32_t> scaled;
  std::vector<FftOutput> outputs;
  RangeStageTables tables{};
  std::vector<std::uint32_t> fft, cube;
  std::int8_t exponent[kMaxChirpsPerFrame][kNumRx]{};

  explicit RangeRig(const DetectorConfig& c) : config(c), geom(geometry(c)) {
    const std::uint32_t n = c.samples_per_chirp;
    range_window.resize(n);
    doppler_window.resize(c.chirps_per_frame);
    EXPECT_TRUE(design_window(c.range_window, range_window));
    EXPECT_TRUE(design_window(c.doppler_window, doppler_window));
    for (unsigned s = kMinRangeShift; s <= kMaxRangeShift; ++s) {
      for (std::uint32_t k = 0; k < n; ++k) scaled.push_back(range_window[k] * (1 << (16U - s)));
    }
    const auto log2n = static_cast<unsigned>(std::log2(geom.range_fft_points));
    for (std::uint32_t b = 0; b < geom.range_bins; ++b) {
      outputs.push_back({static_cast<std::uint16_t>(bit_reverse_index(geom.first_bin + b, log2n)),
                         static_cast<std::uint16_t>(b * kNumRx * geom.doppler_fft_points)});
    }
    tables = {scaled.data(), doppler_window.data(), plan_pruned_outputs(outputs, log2n), log2n};
    fft.assign(geom.range_fft_points, 0U);
    cube.assign(geom.range_bins * kNumRx * geom.doppler_fft_points, 0xDEADBEEFU);
  }
  RangeStageResult run(const std::vector<std::uint16_t>& codes) {
    return range_stage(config, geom, tables, codes.data(), fft.data(), cube.data(), exponent);
  }
  // Cube word of kept bin b, RX rx, chirp c in the codes' unit (the 2^3 of a
  // q15 window shifted by 12 taken out).
  [[nodiscard]] cd value(std::uint32_t b, std::uint32_t rx, std::uint32_t c) const {
    const std::uint32_t w = cube[(b * kNumRx + rx) * geom.doppler_fft_points + c];
    const double unit = std::ldexp(1.0, exponent[c][rx] - 3);
    return {simd::portable::lo(w) * unit, simd::portable::hi(w) * unit};
  }
};

cd reference(const RangeRig& rig, const std::vector<std::uint16_t>& codes, std::uint32_t b, std::uint32_t rx,
             std::uint32_t c) {
  const std::uint32_t n = rig.config.samples_per_chirp;
  const std::uint16_t* i_codes = codes.data() + (c * kNumAdcChannels + 2 * rx) * n;
  const std::uint16_t* q_codes = i_codes + n;
  double sum_i = 0, sum_q = 0;
  for (std::uint32_t k = 0; k < n; ++k) {
    sum_i += i_codes[k];
    sum_q += q_codes[k];
  }
  const double mean_i = std::floor(sum_i / n + 0.5);
  const double mean_q = std::floor(sum_q / n + 0.5);
  const double bin = rig.geom.first_bin + b;
  cd x{};
  for (std::uint32_t k = 0; k < n; ++k) {
    const double w = window_value(rig.config.range_window, k, n);
    x += w * cd(i_codes[k] - mean_i, q_codes[k] - mean_q) *
         std::polar(1.0, -2.0 * M_PI * bin * k / rig.geom.range_fft_points);
  }
  return x * static_cast<double>(window_value(rig.config.doppler_window, c, rig.config.chirps_per_frame));
}

// Error power over signal power of the kept bins, every chirp and RX (the
// chirp of Doppler weight 0 left out: its bins are 0).
double error_db(const RangeRig& rig, const std::vector<std::uint16_t>& codes) {
  double err = 0, sig = 0;
  for (std::uint32_t c = 1; c < rig.config.chirps_per_frame; ++c) {
    for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
      for (std::uint32_t b = 0; b < rig.geom.range_bins; ++b) {
        const cd want = reference(rig, codes, b, rx, c);
        err += std::norm(rig.value(b, rx, c) - want);
        sig += std::norm(want);
      }
    }
  }
  return 10.0 * std::log10(err / sig);
}

std::vector<std::uint16_t> frame(const DetectorConfig& c, double amplitude, double noise, unsigned seed) {
  synth::Scene s;
  s.targets.push_back({4.0, 0.3, 1.0, amplitude});
  s.targets.push_back({9.5, -0.2, -2.0, 0.3 * amplitude});
  s.noise_sigma_lsb = noise;
  std::mt19937 rng(seed);
  return synth::make_frame(c, s, rng);
}

TEST(RangeStage, KeptBinsMatchTheFloatReference) {
  for (int variant = 0; variant < 3; ++variant) {
    DetectorConfig c{};
    if (variant == 1) c.range_zero_padding = 4;
    if (variant == 2) {
      c.samples_per_chirp = 128;
      c.sample_rate_hz = 426666;
      c.range_window = WindowKind::kBlackmanHarris;
    }
    ASSERT_EQ(validate(c), DetectorStatus::kOk);
    RangeRig rig(c);
    for (double amplitude : {1500.0, 200.0, 12.0}) {  // strong, medium, weak chirps (different shifts)
      const auto codes = frame(c, amplitude, 4.0, 3);
      const RangeStageResult r = rig.run(codes);
      EXPECT_NE(r.signal, 0U);
      EXPECT_EQ(r.ored & 0xF000U, 0U);
      EXPECT_LT(error_db(rig, codes), -45.0) << variant << " " << amplitude;
    }
  }
}

// Saturated chirps (the tones clipped at codes 14 and 4050, as the real board's
// flat tops, |code - mean| up to 2036): scaled by 2^-14 into the FFT, they
// keep 3 bits of headroom, and the kept bins stay within -60 dB of the
// reference (measured -64.4 dB; a weak chirp's floor is -62 dB).
TEST(RangeStage, SaturatedChirpsMatchTheFloatReference) {
  const DetectorConfig c{};
  RangeRig rig(c);
  for (double amplitude : {2600.0, 6000.0}) {
    auto codes = frame(c, amplitude, 4.0, 3);
    for (auto& v : codes) v = static_cast<std::uint16_t>(std::clamp<int>(v, 14, 4050));
    const RangeStageResult r = rig.run(codes);
    EXPECT_GT(r.flat_top, codes.size() / 5U) << amplitude;  // the frame means what it says
    EXPECT_LT(error_db(rig, codes), -60.0) << amplitude;
  }
}

TEST(RangeStage, ChirpOfDopplerWeightZeroIsLeftOutUnlessAClutterMeanNeedsIt) {
  DetectorConfig c{};
  RangeRig rig(c);
  ASSERT_EQ(rig.doppler_window[0], 0);  // periodic Hann
  const auto codes = frame(c, 500.0, 4.0, 5);
  (void)rig.run(codes);
  for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
    EXPECT_EQ(rig.exponent[0][rx], kNoChirpExponent);
    for (std::uint32_t b = 0; b < rig.geom.range_bins; ++b) EXPECT_EQ(rig.cube[(b * kNumRx + rx) * 16U], 0U);
  }
  // With clutter removal every chirp is transformed, unweighted (the Doppler stage weights them).
  c.clutter_removal = ClutterRemoval::kFrameMean;
  RangeRig clutter(c);
  (void)clutter.run(codes);
  double err = 0, sig = 0;
  for (std::uint32_t b = 0; b < clutter.geom.range_bins; ++b) {
    const double w = window_value(c.doppler_window, 3, c.chirps_per_frame);
    const cd unweighted = reference(clutter, codes, b, 1, 3) / w;
    err += std::norm(clutter.value(b, 1, 3) - unweighted);
    sig += std::norm(unweighted);
  }
  EXPECT_NE(clutter.exponent[0][0], kNoChirpExponent);
  EXPECT_LT(10.0 * std::log10(err / sig), -45.0);
}

TEST(RangeStage, SwapsReadTheOtherBlocks) {
  DetectorConfig plain{};
  DetectorConfig swapped{};
  swapped.iq_swap = true;
  swapped.rx_swap = true;
  synth::Scene s;
  s.targets.push_back({6.0, 0.4, 1.0, 400.0});
  s.noise_sigma_lsb = 5.0;
  std::mt19937 rng1(9), rng2(9);
  const auto codes = synth::make_frame(plain, s, rng1);
  s.swap_iq = true;
  s.swap_rx = true;
  const auto swapped_codes = synth::make_frame(plain, s, rng2);
  RangeRig a(plain);
  RangeRig b(swapped);
  (void)a.run(codes);
  (void)b.run(swapped_codes);
  EXPECT_EQ(a.cube, b.cube);
}

TEST(RangeStage, CodeChecks) {
  DetectorConfig c{};
  RangeRig rig(c);
  auto codes = frame(c, 300.0, 4.0, 1);
  const std::size_t n = codes.size();
  codes[17] = 0;
  codes[n - 1] = 4095;
  codes[n / 2] = 4095;
  RangeStageResult r = rig.run(codes);
  EXPECT_EQ(r.clipped, 3U);
  EXPECT_EQ(r.ored & 0xF000U, 0U);
  codes[100] = 0x1000;  // not a 12-bit code
  r = rig.run(codes);
  EXPECT_NE(r.ored & 0xF000U, 0U);
  // A constant frame: no signal, and every chirp all zeros.
  const std::vector<std::uint16_t> constant(n, 2000);
  r = rig.run(constant);
  EXPECT_EQ(r.signal, 0U);
  EXPECT_EQ(r.clipped, 0U);
  EXPECT_EQ(rig.exponent[5][1], kNoChirpExponent);
  EXPECT_EQ(rig.cube[(3 * kNumRx + 1) * 16U + 5U], 0U);
}

}  // namespace
