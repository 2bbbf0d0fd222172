// The detection stage on synthetic frames (synthetic_frame.hpp), with the
// Cramer-Rao bounds computed here from the same parameters.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <random>
#include <utility>
#include <vector>

#include "dsp/detector.hpp"
#include "synthetic_frame.hpp"

namespace {
using namespace radavoid::dsp;
using synth::Rig;
using synth::Scene;
using synth::Target;

constexpr double kC = 299792458.0;

const Detection* nearest(const DetectionList& list, double range_m, double velocity_mps, double max_range_err) {
  const Detection* best = nullptr;
  double best_d = 1e9;
  for (std::size_t i = 0; i < list.count; ++i) {
    const auto& d = list.items[i];
    const double dist = std::abs(d.range_m - range_m) + 0.1 * std::abs(d.radial_velocity_mps - velocity_mps);
    if (std::abs(d.range_m - range_m) <= max_range_err && dist < best_d) {
      best_d = dist;
      best = &d;
    }
  }
  return best;
}

struct Accuracy {
  double pd = 0.0;
  double range_rmse_m = 0.0;
  double range_crb_m = 0.0;
  double bearing_rmse_rad = 0.0;
  double bearing_crb_rad = 0.0;
  double velocity_max_err_bins = 0.0;
  double velocity_rmse_bins = 0.0;
};

// Single targets at random range, bearing and velocity; post-integration SNR
// per RX channel = N M A^2 / sigma_eff^2.
Accuracy measure(const DetectorConfig& c, double snr_post_db, int trials, unsigned seed) {
  Rig rig;
  EXPECT_EQ(rig.init(c), DetectorStatus::kOk);
  const double n = c.samples_per_chirp;
  const double m = c.chirps_per_frame;
  const double sigma = 20.0;
  // Quantisation adds 1/12 LSB^2 per component.
  const double sigma_eff2 = sigma * sigma + 2.0 / 12.0;
  const double a = std::sqrt(std::pow(10.0, snr_post_db / 10.0) * sigma_eff2 / (n * m));
  const double snr_sample = a * a / sigma_eff2;
  const double lambda = synth::wavelength_m(c);
  const double slope = c.bandwidth_hz / (c.chirp_time_us * 1e-6);
  // CRB of the beat frequency (rad/sample) from 2 RX x M chirps of N samples:
  // var >= 6 / (SNR 2 M N (N^2 - 1)); range = omega fs c / (4 pi S).
  const double var_omega = 6.0 / (snr_sample * 2.0 * m * n * (n * n - 1.0));
  const double range_crb = std::sqrt(var_omega) * c.sample_rate_hz * kC / (4.0 * M_PI * slope);
  const double vbin = lambda / (2.0 * m * c.chirp_repetition_us * 1e-6);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ur(3.0, 12.0), ub(-0.7, 0.7), uv(-4.0, 4.0);
  int found = 0;
  double se_r = 0.0, se_b = 0.0, crb_b = 0.0, se_v = 0.0, max_v = 0.0;
  DetectionList out;
  for (int t = 0; t < trials; ++t) {
    Scene s;
    Target tg{ur(rng), ub(rng), uv(rng), a};
    s.targets.push_back(tg);
    s.noise_sigma_lsb = sigma;
    const auto codes = synth::make_frame(c, s, rng);
    EXPECT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
    // Phase difference CRB: var >= 1 / (N M SNR) (two channels, 1/(2 N M SNR) each).
    const double k = 2.0 * M_PI * c.rx_spacing_m * std::cos(tg.bearing_rad) / lambda;
    crb_b += 1.0 / (n * m * snr_sample) / (k * k);
    const Detection* d = nearest(out, tg.range_m, tg.velocity_mps, 0.5);
    if (d == nullptr) continue;
    ++found;
    se_r += std::pow(d->range_m - tg.range_m, 2);
    se_b += std::pow(d->bearing_rad - tg.bearing_rad, 2);
    const double ev = std::abs(d->radial_velocity_mps - tg.velocity_mps) / vbin;
    se_v += ev * ev;
    max_v = std::max(max_v, ev);
  }
  Accuracy acc;
  acc.pd = static_cast<double>(found) / trials;
  acc.range_rmse_m = std::sqrt(se_r / std::max(found, 1));
  acc.range_crb_m = range_crb;
  acc.bearing_rmse_rad = std::sqrt(se_b / std::max(found, 1));
  acc.bearing_crb_rad = std::sqrt(crb_b / trials);
  acc.velocity_max_err_bins = max_v;
  acc.velocity_rmse_bins = std::sqrt(se_v / std::max(found, 1));
  std::printf(
      "SNR %.0f dB pad %u: Pd %.3f, range RMSE %.4f m (CRB %.4f, ratio %.2f), bearing RMSE %.3f deg "
      "(CRB %.3f, ratio %.2f), velocity RMSE %.3f bins (max %.3f)\n",
      snr_post_db, c.range_zero_padding, acc.pd, acc.range_rmse_m, acc.range_crb_m, acc.range_rmse_m / acc.range_crb_m,
      acc.bearing_rmse_rad * 180 / M_PI, acc.bearing_crb_rad * 180 / M_PI, acc.bearing_rmse_rad / acc.bearing_crb_rad,
      acc.velocity_rmse_bins, acc.velocity_max_err_bins);
  return acc;
}

TEST(DetectorAccuracy, DefaultConfigAt20dBWithinTwiceCramerRao) {
  const DetectorConfig c{};
  const Accuracy a = measure(c, 20.0, 300, 1);
  EXPECT_GE(a.pd, 0.97);
  EXPECT_LE(a.range_rmse_m, 2.0 * a.range_crb_m);
  EXPECT_LE(a.bearing_rmse_rad, 2.0 * a.bearing_crb_rad);
  EXPECT_LT(a.velocity_max_err_bins, 0.5);
}

// 4x zero padding (log-parabolic interpolation on the padded bins) is measured
// for comparison: about 2.0x the bound at 20 dB, no better than 1x with the
// interpolated-periodogram refinement (1.9x), at four times the range FFT cost.
TEST(DetectorAccuracy, FourTimesZeroPaddingAt20dBComparedWithOneTimes) {
  DetectorConfig c{};
  c.range_zero_padding = 4;
  const Accuracy a = measure(c, 20.0, 300, 1);
  EXPECT_GE(a.pd, 0.97);
  EXPECT_LE(a.range_rmse_m, 2.2 * a.range_crb_m);
  EXPECT_LE(a.bearing_rmse_rad, 2.0 * a.bearing_crb_rad);
  EXPECT_LT(a.velocity_max_err_bins, 0.5);
}

TEST(DetectorAccuracy, At30And40dBWithinTwiceCramerRao) {
  const DetectorConfig c{};
  for (double snr : {30.0, 40.0}) {
    const Accuracy a = measure(c, snr, 150, 2);
    EXPECT_GE(a.pd, 0.99);
    EXPECT_LE(a.range_rmse_m, 2.0 * a.range_crb_m);
    EXPECT_LE(a.bearing_rmse_rad, 2.0 * a.bearing_crb_rad);
    EXPECT_LT(a.velocity_max_err_bins, 0.5);
  }
}

// The peak of a plain float zero-padded DFT of the same codes (the yardstick):
// per chirp and RX the mean removed, periodic Hann over the samples and over
// the chirps, the chirps summed at Doppler bin `doppler_bin`, the two RX powers
// added, the range spectrum evaluated every 1/64 bin from `from_bin` to
// `to_bin` and its maximum refined by a parabola; in metres.
double float_reference_range_m(const DetectorConfig& c, const std::vector<std::uint16_t>& codes, double from_bin,
                               double to_bin, int doppler_bin) {
  const std::size_t n = c.samples_per_chirp;
  const std::size_t m = c.chirps_per_frame;
  std::vector<std::complex<double>> z(2 * n);  // [rx][sample], summed over the chirps
  for (std::size_t k = 0; k < m; ++k) {
    const double wd = 0.5 - 0.5 * std::cos(2.0 * M_PI * static_cast<double>(k) / static_cast<double>(m));
    const std::complex<double> dop = std::polar(wd, -2.0 * M_PI * doppler_bin * static_cast<double>(k) / m);
    for (std::size_t rx = 0; rx < 2; ++rx) {
      const std::uint16_t* ci = &codes[k * n * 4 + 2 * rx * n];
      const std::uint16_t* cq = ci + n;
      double mi = 0.0, mq = 0.0;
      for (std::size_t s = 0; s < n; ++s) {
        mi += ci[s];
        mq += cq[s];
      }
      mi /= static_cast<double>(n);
      mq /= static_cast<double>(n);
      for (std::size_t s = 0; s < n; ++s) {
        const double wr = 0.5 - 0.5 * std::cos(2.0 * M_PI * static_cast<double>(s) / static_cast<double>(n));
        z[rx * n + s] += dop * wr * std::complex<double>(ci[s] - mi, cq[s] - mq);
      }
    }
  }
  auto power = [&](double bin) {
    double p = 0.0;
    for (std::size_t rx = 0; rx < 2; ++rx) {
      std::complex<double> v{};
      for (std::size_t s = 0; s < n; ++s) v += z[rx * n + s] * std::polar(1.0, -2.0 * M_PI * bin * s / n);
      p += std::norm(v);
    }
    return p;
  };
  constexpr double kStep = 1.0 / 64.0;
  double best = from_bin;
  for (double f = from_bin; f <= to_bin; f += kStep) best = power(f) > power(best) ? f : best;
  const double l = power(best - kStep), p0 = power(best), r = power(best + kStep);
  const double den = l - 2.0 * p0 + r;
  if (den < 0.0) best += 0.5 * kStep * (l - r) / den;
  const double slope = c.bandwidth_hz / (c.chirp_time_us * 1e-6);
  return best * c.sample_rate_hz / static_cast<double>(n) * 299792458.0 / (2.0 * slope);
}

// Near the radar: a point target swept from 0.8 to 3 m (bins 1.1 to 4), static
// and moving, against the truth and against the float zero-padded DFT of the
// same codes. The per-chirp DC removal reshapes bins 0 and 1 (the float
// reference's own peak is pulled by up to 8 cm within 1.5 m); the detector
// uses every kept bin in its interpolation from bin 3 up and nearer the
// two-point ratio of the peak's bin and the next (at bin 1 with the removed
// mean's share), and stays within 4 cm of the truth at a high SNR (0.3 cm;
// bins 0 and 1 left out, 2.4 cm from 1.5 m and 6.6 cm nearer; bins 2 and 3
// for a peak at bin 1, held within its cell, 3.6 cm at 1.16 m).
TEST(DetectorAccuracy, NearRangeBiasAgainstAFloatReference) {
  const DetectorConfig c{};
  Rig rig;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  const double bin_m = 299792458.0 / (2.0 * c.bandwidth_hz);
  std::mt19937 rng(21);
  DetectionList out;
  double worst = 0.0, worst_reference = 0.0, worst_from_2 = 0.0;
  std::printf("range m | velocity | detector error cm | float zero-padded DFT error cm\n");
  for (const double v : {0.0, 1.0}) {
    for (double r = 0.8; r < 3.0; r += 0.04) {
      Scene s;
      s.noise_sigma_lsb = 2.0;
      s.targets = {{r, 0.1, v, 40.0}};
      const auto codes = synth::make_frame(c, s, rng);
      ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
      const Detection* d = nearest(out, r, v, 0.3);
      ASSERT_NE(d, nullptr) << r;
      const int doppler_bin = d->doppler_bin;
      const double ref = float_reference_range_m(c, codes, r / bin_m - 0.6, r / bin_m + 0.6, doppler_bin);
      const double err = d->range_m - r;
      std::printf("%.2f | %.0f | %+.2f | %+.2f\n", r, v, 100.0 * err, 100.0 * (ref - r));
      EXPECT_NEAR(d->range_m, r, 0.04) << r << " m, " << v << " m/s";
      worst = std::max(worst, std::abs(err));
      worst_reference = std::max(worst_reference, std::abs(ref - r));
      // From bin 2 on the DC removal leaves the float reference near the truth:
      // the detector is that interpolation.
      if (r >= 2.0 * bin_m) {
        EXPECT_NEAR(d->range_m, ref, 0.01) << r << " m, " << v << " m/s";
        worst_from_2 = std::max(worst_from_2, std::abs(d->range_m - ref));
      }
    }
  }
  std::printf(
      "near range (0.8..3 m) worst range error %.4f m (float zero-padded DFT %.4f m); from 1.5 m "
      "detector against the float DFT %.4f m\n",
      worst, worst_reference, worst_from_2);
}

// The maximum-likelihood range of one tone after the per-chirp mean removal
// (the yardstick at bins 0 to 3, where that removal reshapes the spectrum):
// per RX the chirps summed at Doppler bin `doppler_bin` (periodic Hann over
// the chirps), y; the model of a tone at f bins with its chirp mean removed,
// s_f = e^{j 2 pi f n / N} - mean; maximise sum_rx |<s_f, y - mean(y)>|^2 /
// |s_f|^2 over f (every 1/256 bin from `from_bin` to `to_bin`, then a
// parabola); no window over the samples (the estimate the data allow, not the
// detector's spectrum); in metres.
double float_ml_range_m(const DetectorConfig& c, const std::vector<std::uint16_t>& codes, double from_bin,
                        double to_bin, int doppler_bin) {
  const std::size_t n = c.samples_per_chirp;
  const std::size_t m = c.chirps_per_frame;
  std::vector<std::complex<double>> y(2 * n);
  for (std::size_t k = 0; k < m; ++k) {
    const double wd = 0.5 - 0.5 * std::cos(2.0 * M_PI * static_cast<double>(k) / static_cast<double>(m));
    const std::complex<double> dop = std::polar(wd, -2.0 * M_PI * doppler_bin * static_cast<double>(k) / m);
    for (std::size_t rx = 0; rx < 2; ++rx) {
      const std::uint16_t* ci = &codes[k * n * 4 + 2 * rx * n];
      const std::uint16_t* cq = ci + n;
      for (std::size_t s = 0; s < n; ++s) y[rx * n + s] += dop * std::complex<double>(ci[s], cq[s]);
    }
  }
  for (std::size_t rx = 0; rx < 2; ++rx) {
    std::complex<double> mean{};
    for (std::size_t s = 0; s < n; ++s) mean += y[rx * n + s];
    mean /= static_cast<double>(n);
    for (std::size_t s = 0; s < n; ++s) y[rx * n + s] -= mean;
  }
  auto likelihood = [&](double f) {
    std::vector<std::complex<double>> model(n);
    std::complex<double> mean{};
    for (std::size_t s = 0; s < n; ++s) {
      model[s] = std::polar(1.0, 2.0 * M_PI * f * static_cast<double>(s) / static_cast<double>(n));
      mean += model[s];
    }
    mean /= static_cast<double>(n);
    double norm = 0.0;
    for (std::size_t s = 0; s < n; ++s) {
      model[s] -= mean;
      norm += std::norm(model[s]);
    }
    double total = 0.0;
    for (std::size_t rx = 0; rx < 2; ++rx) {
      std::complex<double> dot{};
      for (std::size_t s = 0; s < n; ++s) dot += std::conj(model[s]) * y[rx * n + s];
      total += std::norm(dot);
    }
    return total / norm;
  };
  constexpr double kStep = 1.0 / 256.0;
  double best = from_bin;
  double best_value = likelihood(best);
  for (double f = from_bin + kStep; f <= to_bin; f += kStep) {
    const double v = likelihood(f);
    if (v > best_value) {
      best_value = v;
      best = f;
    }
  }
  const double l = likelihood(best - kStep), r = likelihood(best + kStep);
  const double den = l - 2.0 * best_value + r;
  if (den < 0.0) best += 0.5 * kStep * (l - r) / den;
  const double slope = c.bandwidth_hz / (c.chirp_time_us * 1e-6);
  return best * c.sample_rate_hz / static_cast<double>(n) * 299792458.0 / (2.0 * slope);
}

// The nearest detection's range, or a negative value without one.
double nearest_range_m(const DetectionList& list) {
  double best = -1.0;
  for (std::size_t i = 0; i < list.count; ++i) {
    if (best < 0.0 || list.items[i].range_m < best) best = list.items[i].range_m;
  }
  return best;
}

// The nearest bins 0.3 to 3 (0.23 to 2.25 m): a point target swept in
// 1/16-bin steps against the maximum-likelihood range of the same codes (the
// tone's chirp mean removed in the model, float_ml_range_m), and a near echo
// with a farther one behind it against the truth. The per-chirp mean removal
// takes D(f) W(k) from each bin (interpolation.cpp); a peak at bin 1 needs its
// own ratio. The interpolation of 6d0800e failed both: a peak at bin 1
// measured from bins 2 and 3 and held within bin 1's cell stood at 0.375 m for
// a target nearer (0.23 m: 14 cm off), and a farther echo in bins 2 and 3
// moved the near one by up to 25 cm (in the closed loop a wall's farther
// parts put its nearest return at the cell's far edge, 1.125 m).
TEST(DetectorAccuracy, NearPointAndNearPairAtBins1To3AgainstAFloatReference) {
  // No leakage in these frames, so no leakage guard: a weak static echo at
  // 0.23 m is what the guard takes for the leakage (LeakageGuard.* test it).
  DetectorConfig c{};
  c.leakage_range_m = 0.0F;
  Rig rig;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  const double bin_m = 299792458.0 / (2.0 * c.bandwidth_hz);
  std::mt19937 rng(17);
  DetectionList out;
  double worst_truth = 0.0, worst_ml = 0.0;
  for (double f = 0.3125; f <= 3.0; f += 0.0625) {
    const double r = f * bin_m;
    Scene s;
    s.noise_sigma_lsb = 2.0;
    s.targets = {{r, 0.1, 0.0, 40.0}};
    const auto codes = synth::make_frame(c, s, rng);
    ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
    const Detection* d = nearest(out, r, 0.0, 0.4);
    ASSERT_NE(d, nullptr) << r;
    const double ml = float_ml_range_m(c, codes, f - 0.3, f + 0.3, d->doppler_bin);
    std::printf("point %.3f m (bin %.3f): peak bin %u, detector %+.2f cm, float ML %+.2f cm\n", r, f,
                static_cast<unsigned>(d->range_bin), 100.0 * (d->range_m - r), 100.0 * (ml - r));
    EXPECT_NEAR(ml, r, 0.01) << "the yardstick itself, " << r << " m";
    EXPECT_NEAR(d->range_m, ml, 0.03) << r << " m";
    worst_truth = std::max(worst_truth, std::abs(d->range_m - r));
    worst_ml = std::max(worst_ml, std::abs(d->range_m - ml));
  }
  std::printf("point target 0.23..2.25 m: worst error %.4f m against the truth, %.4f m against the float ML\n",
              worst_truth, worst_ml);
  // The near echo with a second one 2.5 to 3 bins beyond it at another
  // bearing, static, of the same cross-section (its amplitude down by the
  // ranges squared): a pole before a wall, a wall's nearer part before its
  // farther ones. The near one's range must come from its own bins, not
  // from the farther echo's.
  std::uniform_real_distribution<double> beyond_bins(2.5, 3.0);
  double worst_pair = 0.0;
  for (double f = 0.4375; f <= 2.0; f += 0.0625) {
    const double r = f * bin_m;
    const double far_m = (f + beyond_bins(rng)) * bin_m;
    Scene s;
    s.noise_sigma_lsb = 2.0;
    s.targets = {{r, 0.1, 0.0, 40.0}, {far_m, -0.4, 0.0, 40.0 * (r / far_m) * (r / far_m)}};
    const auto codes = synth::make_frame(c, s, rng);
    ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
    const double got = nearest_range_m(out);
    std::printf("pair %.3f m + %.3f m: nearest detection %+.2f cm\n", r, far_m, 100.0 * (got - r));
    EXPECT_NEAR(got, r, 0.06) << r << " m with an echo at " << far_m << " m";
    worst_pair = std::max(worst_pair, std::abs(got - r));
  }
  std::printf("near echo 0.33..1.5 m with another 2.5..3 bins beyond: worst error %.4f m\n", worst_pair);
}

// The TX-to-RX leakage (range_stage.hpp, LeakageGuard): a static echo at the
// public recordings' bound of 0.25 m whose chirp means are f763d0d2's (about
// 130 codes per RX), the board's noise (2.9 codes per channel), a target at
// 6 m (60 codes). Without the guard the remainder after the per-chirp mean is
// a static "object" in bin 1 (0.75 m); with it the remainder is taken out of
// the map before the scan and the target stays.
synth::Scene leakage_scene(double leakage_range_m) {
  Scene s;
  s.noise_sigma_lsb = 2.9 * std::sqrt(2.0);
  // Chirp mean = amplitude x |D(beat)|, D the mean of the tone over the chirp (0.83 at 0.25 m).
  s.targets = {{leakage_range_m, 0.0, 0.0, 160.0}, {6.0, 0.2, 0.0, 60.0}};
  return s;
}

// A detection in the leakage's cells: range bins 0..2 (nothing but the
// leakage lies within 2.2 m) at Doppler 0 or +-1 (a false alarm of the noise
// elsewhere in those bins is the CFAR's, which the remainder no longer masks).
bool leakage_cell(const Detection& d) {
  return d.range_bin <= 2U && (d.doppler_bin <= 1U || d.doppler_bin == radavoid::kMinDopplerFftPoints - 1U);
}
bool near_detection(const DetectionList& list) {
  for (std::size_t i = 0; i < list.count; ++i) {
    if (leakage_cell(list.items[i])) return true;
  }
  return false;
}

// The frame as a recording whose driver removed every chirp's mean (the ODA
// data set's radar.csv) reads back: each channel's codes minus their mean over
// the chirp, rounded, mid-scale (2048) put back, as tools/radavoid/oda_csv.hpp
// does. The leakage's DC is gone with the means; its remainder is not.
std::vector<std::uint16_t> without_chirp_means(const DetectorConfig& c, std::vector<std::uint16_t> codes) {
  const std::size_t n = c.samples_per_chirp;
  for (std::size_t block = 0; block < codes.size() / n; ++block) {
    std::uint16_t* x = codes.data() + block * n;
    double mean = 0.0;
    for (std::size_t k = 0; k < n; ++k) mean += x[k] / static_cast<double>(n);
    for (std::size_t k = 0; k < n; ++k) x[k] = static_cast<std::uint16_t>(std::lround(x[k] - mean + 2048.0));
  }
  return codes;
}
enum class Codes { kRaw, kMeansRemoved };
const char* name(Codes k) {
  return k == Codes::kRaw ? "raw codes" : "chirp means removed";
}
std::vector<std::uint16_t> as_recorded(const DetectorConfig& c, std::vector<std::uint16_t> codes, Codes k) {
  return k == Codes::kRaw ? codes : without_chirp_means(c, std::move(codes));
}

TEST(LeakageGuard, TheLeakagesRemainderIsNoObject) {
  for (const Codes recorded : {Codes::kRaw, Codes::kMeansRemoved})
    for (const CfarKind kind : {CfarKind::kCellAveraging, CfarKind::kDopplerRow}) {
      DetectorConfig off{};
      off.cfar_kind = kind;
      off.leakage_range_m = 0.0F;  // no guard
      DetectorConfig on = off;
      on.leakage_range_m = 0.25F;
      Rig rig_off, rig_on;
      ASSERT_EQ(rig_off.init(off), DetectorStatus::kOk);
      ASSERT_EQ(rig_on.init(on), DetectorStatus::kOk);
      std::mt19937 rng(5);
      int ghosts_off = 0, ghosts_on = 0, target_on = 0, cleared = 0;
      constexpr int kFrames = 20;
      for (int f = 0; f < kFrames; ++f) {
        const auto codes = as_recorded(off, synth::make_frame(off, leakage_scene(0.25), rng), recorded);
        DetectionList out;
        ASSERT_EQ(rig_off.detector.process(synth::view(off, codes), out), DetectorStatus::kOk);
        ghosts_off += near_detection(out) ? 1 : 0;
        EXPECT_EQ(out.stats.leakage_cleared, 0U);
        ASSERT_EQ(rig_on.detector.process(synth::view(on, codes), out), DetectorStatus::kOk);
        ghosts_on += near_detection(out) ? 1 : 0;
        target_on += nearest(out, 6.0, 0.0, 0.1) != nullptr ? 1 : 0;
        cleared += static_cast<int>(out.stats.leakage_cleared);
      }
      std::printf(
          "%s, cfar %d: a detection in range bins 0..2 in %d of %d frames without the guard, %d with it "
          "(%d map cells cleared); the 6 m target in %d\n",
          name(recorded), static_cast<int>(kind), ghosts_off, kFrames, ghosts_on, cleared, target_on);
      // The row scan reports the remainder in every frame; the CA scan not in
      // this scene (it did in the simulator's scenes: docs/simulation.md, the
      // closed loop and the leakage's path).
      if (kind == CfarKind::kDopplerRow) {
        EXPECT_GE(ghosts_off, kFrames - 1) << "the remainder is a ghost without the guard";
      }
      EXPECT_GE(cleared, kFrames) << "the remainder's cells are cleared";
      EXPECT_EQ(ghosts_on, 0);
      EXPECT_EQ(target_on, kFrames);
    }
}

// What the guard predicts is what the map holds: a leakage alone (no noise),
// its remainder in the bins below kLeakageMapBins at Doppler 0 and +-1 in the
// map of a detector without the guard, against the guard's table times the
// chirp means' power, the means computed here from the codes; a detector with
// the guard clears those cells (the leakage alone is under the margin: they
// take the lower of their bin's Doppler +-2 cells).
// The guard as Detector::init designs it: from the windows' q15 tables.
LeakageGuard designed_guard(const DetectorConfig& c) {
  std::vector<std::int16_t> range_window(c.samples_per_chirp), doppler_window(c.chirps_per_frame);
  EXPECT_TRUE(design_window(c.range_window, range_window, c.chebyshev_sidelobe_db));
  EXPECT_TRUE(design_window(c.doppler_window, doppler_window, c.chebyshev_sidelobe_db));
  LeakageGuard guard;
  EXPECT_TRUE(design_leakage_guard(c, geometry(c), range_window, doppler_window, guard));
  return guard;
}

// With the default Hann windows and with Chebyshev ones (range, Doppler, both:
// designed from their q15 tables; window_value has no Chebyshev, and before
// its tables were all 0: nothing predicted, nothing cleared), and the Doppler
// windows whose main lobe is wider than Hann's (Blackman, Blackman-Harris).
class LeakageGuardWindows : public ::testing::TestWithParam<std::pair<WindowKind, WindowKind>> {};
INSTANTIATE_TEST_SUITE_P(Windows, LeakageGuardWindows,
                         ::testing::Values(std::pair{WindowKind::kHann, WindowKind::kHann},
                                           std::pair{WindowKind::kChebyshev, WindowKind::kHann},
                                           std::pair{WindowKind::kHann, WindowKind::kChebyshev},
                                           std::pair{WindowKind::kChebyshev, WindowKind::kChebyshev},
                                           std::pair{WindowKind::kHann, WindowKind::kBlackman},
                                           std::pair{WindowKind::kHann, WindowKind::kBlackmanHarris}));

// The board's leakage (0.26 m, leakage_scene) and the 6 m target, 20 frames,
// raw codes, both CFAR kinds: with the guard the remainder's cells are
// cleared in every frame, no detection stands in the leakage's cells
// (leakage_cell) nor in their Doppler +-2 and +-3 neighbours, and the target
// is found in every frame, as with Hann; without the guard the row scan
// reports the remainder. A Chebyshev Doppler window spreads a static echo
// beyond Doppler +-1 (its main lobe, 60 dB, is +-2.5 cells wide at 16
// chirps): when the guard cleared 0 and +-1 only, its Doppler +-2 cells in bin
// 1 (about 22 dB) were a detection in 20 of 20 frames with the row scan, 6 of
// 20 with CA (and 3 of 20 with CA and both windows Chebyshev).
TEST_P(LeakageGuardWindows, TheBoardsLeakageIsCancelledAndTheTargetFound) {
  for (const CfarKind kind : {CfarKind::kCellAveraging, CfarKind::kDopplerRow}) {
    DetectorConfig on{};
    on.range_window = GetParam().first;
    on.doppler_window = GetParam().second;
    on.cfar_kind = kind;
    ASSERT_FLOAT_EQ(on.leakage_range_m, 0.26F) << "the default: the board's path";
    DetectorConfig off = on;
    off.leakage_range_m = 0.0F;
    Rig rig_on, rig_off;
    ASSERT_EQ(rig_on.init(on), DetectorStatus::kOk);
    ASSERT_EQ(rig_off.init(off), DetectorStatus::kOk);
    std::mt19937 rng(5);
    int ghosts_off = 0, ghosts_on = 0, spill_on = 0, target_on = 0, cleared = 0;
    // The leakage's Doppler +-2 and +-3 cells in range bins 0..2 (leakage_cell has 0 and +-1).
    const auto spill = [](const DetectionList& list) {
      for (std::size_t i = 0; i < list.count; ++i) {
        const Detection& d = list.items[i];
        const std::uint32_t from_zero =
            std::min<std::uint32_t>(d.doppler_bin, radavoid::kMinDopplerFftPoints - d.doppler_bin);
        if (d.range_bin <= 2U && (from_zero == 2U || from_zero == 3U)) return true;
      }
      return false;
    };
    constexpr int kFrames = 20;
    for (int f = 0; f < kFrames; ++f) {
      const auto codes = synth::make_frame(on, leakage_scene(0.26), rng);
      DetectionList out;
      ASSERT_EQ(rig_off.detector.process(synth::view(off, codes), out), DetectorStatus::kOk);
      ghosts_off += near_detection(out) ? 1 : 0;
      ASSERT_EQ(rig_on.detector.process(synth::view(on, codes), out), DetectorStatus::kOk);
      ghosts_on += near_detection(out) ? 1 : 0;
      spill_on += spill(out) ? 1 : 0;
      target_on += nearest(out, 6.0, 0.0, 0.1) != nullptr ? 1 : 0;
      cleared += static_cast<int>(out.stats.leakage_cleared);
    }
    std::printf(
        "windows %d/%d, cfar %d: a detection in the leakage's cells in %d of %d frames without the guard, %d with "
        "it (%d map cells cleared; at Doppler +-2/+-3 in %d); the 6 m target in %d\n",
        static_cast<int>(on.range_window), static_cast<int>(on.doppler_window), static_cast<int>(kind), ghosts_off,
        kFrames, ghosts_on, cleared, spill_on, target_on);
    if (kind == CfarKind::kDopplerRow) {
      EXPECT_GE(ghosts_off, kFrames - 1) << "the remainder is a ghost without the guard";
    }
    EXPECT_GE(cleared, kFrames) << "the remainder's cells are cleared";
    EXPECT_EQ(ghosts_on, 0);
    // The leakage's cells beyond Doppler +-1 (the Doppler window's main lobe).
    // Left there, the leakage was a detection frame after frame (20 of 20
    // with the row scan); what stays is the CFAR's own false alarm in a row
    // with more cells cleared: measured on seeds 5..8 at most 1 of 20 frames
    // for any of these windows (9 to 13 dB over the row median, a different
    // cell each time; Hann 0).
    EXPECT_LE(spill_on, 1) << "the leakage's cells beyond Doppler +-1";
    EXPECT_EQ(target_on, kFrames);
  }
}

TEST_P(LeakageGuardWindows, ThePredictedRemainderIsTheMaps) {
  DetectorConfig c{};
  c.range_window = GetParam().first;
  c.doppler_window = GetParam().second;
  c.leakage_range_m = 0.25F;
  DetectorConfig off = c;
  off.leakage_range_m = 0.0F;
  Rig rig, rig_off;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  ASSERT_EQ(rig_off.init(off), DetectorStatus::kOk);
  const LeakageGuard guard = designed_guard(c);
  ASSERT_TRUE(guard.enabled);
  Scene s;
  s.targets = {{0.25, 0.0, 0.0, 160.0}};
  std::mt19937 rng(1);
  const auto codes = synth::make_frame(c, s, rng);
  DetectionList out;
  ASSERT_EQ(rig_off.detector.process(synth::view(off, codes), out), DetectorStatus::kOk);
  const std::size_t n = c.samples_per_chirp;
  double mean_power = 0.0;
  for (std::size_t ch = 0; ch < 4; ++ch) {
    double sum = 0.0;
    for (std::size_t k = 0; k < n; ++k) sum += codes[(c.chirps_per_frame - 1) * n * 4 + ch * n + k];
    mean_power += std::pow(sum / n - 2048.0, 2);
  }
  const std::uint32_t dn = rig.detector.derived().doppler_fft_points;
  const std::uint32_t first = rig.detector.derived().first_bin;
  // The guard's Doppler cells: 0, +-1 .. +-doppler_span (index 0, 2k - 1, 2k).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> cells = {{0U, 0U}};
  for (std::uint32_t k = 1; k <= guard.doppler_span; ++k) {
    cells.emplace_back(k, 2U * k - 1U);
    cells.emplace_back(dn - k, 2U * k);
  }
  const std::uint32_t outside = guard.doppler_span + 1U;
  ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
  // Every cell below kLeakageGuardBins, and beyond it those the prediction exceeds.
  EXPECT_GE(out.stats.leakage_cleared, cells.size() * (radavoid::kLeakageGuardBins - first));
  EXPECT_LE(out.stats.leakage_cleared, cells.size() * (radavoid::kLeakageMapBins - first));
  // Bins 0..4: the remainder over the codes' quantisation (bin 5's is 2.3
  // codes^2 per cell against the 12-bit rounding's 1.5). A Chebyshev range
  // window's bin 4 lies in its -60 dB sidelobes, at the rounding's level: there
  // the prediction is only not above the map's.
  const bool chebyshev_range = c.range_window == WindowKind::kChebyshev;
  for (std::uint32_t b = first; b + 1U < radavoid::kLeakageMapBins; ++b) {
    for (const auto& [m, j] : cells) {
      const double got = rig_off.detector.power_map()[(b - first) * dn + m];
      const double predicted = mean_power * guard.remainder[b][j];
      const double off_db = 10.0 * std::log10(got / predicted);
      if (b < radavoid::kLeakageGuardBins || !chebyshev_range) {
        EXPECT_NEAR(off_db, 0.0, 0.5) << "bin " << b << " Doppler " << m;
      } else {
        EXPECT_GE(off_db, -0.5) << "bin " << b << " Doppler " << m;
      }
      // Cleared below kLeakageGuardBins; beyond, the prediction subtracted.
      const double left = rig.detector.power_map()[(b - first) * dn + m];
      const float* row = rig.detector.power_map().data() + (b - first) * dn;
      if (b < radavoid::kLeakageGuardBins) {
        EXPECT_EQ(left, std::min(row[outside], row[dn - outside])) << "bin " << b << " Doppler " << m;
      } else if (!chebyshev_range) {
        EXPECT_LT(left, 0.15 * got) << "bin " << b << " Doppler " << m;
      } else {
        EXPECT_LE(left, got - 0.9 * predicted) << "bin " << b << " Doppler " << m;
      }
    }
  }
}

// The guard's Doppler span is the Doppler window's main lobe: the cells
// inside the first null of the window's transform (its q15 table, in
// double, on a grid of 1/256 cell here), at least 1 and at most
// kLeakageMaxDopplerSpan. Hann at 16 chirps and more keeps the span 1 it had
// (its null at 2 cells); a Chebyshev window's lobe grows with its sidelobe
// level; fewer chirps (zero-padded to 16) widen every lobe.
TEST(LeakageGuard, TheDopplerSpanIsTheDopplerWindowsMainLobe) {
  struct Case {
    WindowKind window;
    float sidelobe_db;
    std::uint32_t chirps;
  };
  const Case cases[] = {{WindowKind::kHann, 60.0F, 16},
                        {WindowKind::kHann, 60.0F, 32},
                        {WindowKind::kHann, 60.0F, 8},
                        {WindowKind::kChebyshev, 100.0F, 8},
                        {WindowKind::kRectangular, 60.0F, 16},
                        {WindowKind::kBlackman, 60.0F, 16},
                        {WindowKind::kBlackmanHarris, 60.0F, 16},
                        {WindowKind::kChebyshev, 30.0F, 16},
                        {WindowKind::kChebyshev, 60.0F, 16},
                        {WindowKind::kChebyshev, 100.0F, 16},
                        {WindowKind::kChebyshev, 60.0F, 32},
                        {WindowKind::kChebyshev, 60.0F, 8}};
  for (const Case& k : cases) {
    DetectorConfig c{};
    c.doppler_window = k.window;
    c.chebyshev_sidelobe_db = k.sidelobe_db;
    c.chirps_per_frame = k.chirps;
    Rig rig;
    ASSERT_EQ(rig.init(c), DetectorStatus::kOk) << static_cast<int>(k.window) << " " << k.chirps;
    const LeakageGuard guard = designed_guard(c);
    const std::uint32_t dn = geometry(c).doppler_fft_points;
    std::vector<std::int16_t> w(c.chirps_per_frame);
    ASSERT_TRUE(design_window(c.doppler_window, w, c.chebyshev_sidelobe_db));
    const auto power = [&](double cells) {
      std::complex<double> sum = 0.0;
      for (std::uint32_t n = 0; n < w.size(); ++n) {
        sum += static_cast<double>(w[n]) * std::polar(1.0, -2.0 * M_PI * cells * n / dn);
      }
      return std::norm(sum);
    };
    // The first local minimum from 0 (the null), in cells.
    constexpr double kStep = 1.0 / 256.0;
    double null_cells = kStep;
    while (null_cells < dn / 2.0 && power(null_cells + kStep) < power(null_cells)) null_cells += kStep;
    // A cell within 1/32 of the null holds nothing of the lobe (the q15
    // rounding moves Blackman's null at 3 to 3.004, Blackman-Harris's at 4 to 4.023).
    const auto inside = static_cast<std::uint32_t>(std::ceil(null_cells - 1.0 / 32.0)) - 1U;
    const std::uint32_t expected = std::clamp<std::uint32_t>(inside, 1U, radavoid::dsp::kLeakageMaxDopplerSpan);
    std::printf("Doppler window %d (%.0f dB), %u chirps: null at %.3f cells, span %u\n", static_cast<int>(k.window),
                static_cast<double>(k.sidelobe_db), k.chirps, null_cells, guard.doppler_span);
    EXPECT_EQ(guard.doppler_span, expected) << static_cast<int>(k.window) << " " << k.chirps;
  }
}

// A guard that is on must be able to act: a path below kMinLeakageRange_m is
// refused (at 1e-30 m its float tables underflowed to 0 for every window:
// the guard on and inert), the shortest allowed one and the board's are
// designed with some remainder predicted, for each window kind.
TEST(LeakageGuard, APathTooShortToDesignForIsRefused) {
  for (const WindowKind w : {WindowKind::kRectangular, WindowKind::kHann, WindowKind::kBlackman,
                             WindowKind::kBlackmanHarris, WindowKind::kChebyshev}) {
    DetectorConfig c{};
    c.range_window = w;
    c.doppler_window = w;
    Rig rig;
    c.leakage_range_m = 1e-30F;
    EXPECT_EQ(validate(c), DetectorStatus::kInvalidConfig) << static_cast<int>(w);
    EXPECT_EQ(rig.init(c), DetectorStatus::kInvalidConfig) << static_cast<int>(w);
    for (const float path_m : {kMinLeakageRange_m, 0.26F}) {
      c.leakage_range_m = path_m;
      ASSERT_EQ(rig.init(c), DetectorStatus::kOk) << static_cast<int>(w) << " " << path_m << " m";
      const LeakageGuard guard = designed_guard(c);
      EXPECT_GT(guard.remainder[1][0], 0.0F) << static_cast<int>(w) << " " << path_m << " m";
    }
  }
}

// A walker closing on the radar through the leakage's cells (1.2 to 0.55 m at
// -0.6 m/s, Doppler -0.8 cells), its echo within the power guard's 6 dB of
// the leakage: the closed loop's crossing failures (docs/simulation.md). The
// learnt leakage (LeakageEstimate: ten frames of the leakage alone first) is
// taken out of the cube, so the walker keeps its range and velocity in every
// frame; the power guard alone (the estimate forgotten before each frame:
// Detector::reset) clears its cells or bends its velocity to the clamp in
// most of them. After the walker, the leakage alone again gives no detection.
TEST(LeakageGuard, ALearntLeakageKeepsANearWalker) {
  for (const Codes recorded : {Codes::kRaw, Codes::kMeansRemoved}) {
    DetectorConfig c{};
    c.leakage_range_m = 0.25F;
    Rig learnt, power_only;
    ASSERT_EQ(learnt.init(c), DetectorStatus::kOk);
    ASSERT_EQ(power_only.init(c), DetectorStatus::kOk);
    std::mt19937 rng(3);
    constexpr double kWalkerMps = -0.6;
    constexpr double kFrameS = 0.05;
    constexpr int kWalkerFrames = 22;
    int kept_learnt = 0, kept_power = 0, ghosts = 0;
    std::uint32_t seq = 0;
    for (int f = 0; f < 10 + kWalkerFrames + 10; ++f, ++seq) {
      Scene s = leakage_scene(0.25);
      const bool walker = f >= 10 && f < 10 + kWalkerFrames;
      const double r = 1.2 + kWalkerMps * kFrameS * (f - 10);
      if (walker) s.targets.push_back({r, -0.3, kWalkerMps, 40.0});
      const auto codes = as_recorded(c, synth::make_frame(c, s, rng), recorded);
      DetectionList out;
      ASSERT_EQ(learnt.detector.process(synth::view(c, codes, seq), out), DetectorStatus::kOk);
      const auto right = [&](const DetectionList& list) {
        const Detection* d = nearest(list, r, kWalkerMps, 0.15);
        return d != nullptr && std::abs(d->radial_velocity_mps - kWalkerMps) < 0.3;
      };
      if (walker) kept_learnt += right(out) ? 1 : 0;
      if (!walker) ghosts += near_detection(out) ? 1 : 0;
      power_only.detector.reset();
      ASSERT_EQ(power_only.detector.process(synth::view(c, codes, seq), out), DetectorStatus::kOk);
      if (walker) kept_power += right(out) ? 1 : 0;
    }
    std::printf(
        "%s: walker 1.2..0.55 m through the leakage: right range and velocity in %d of %d frames with the learnt "
        "leakage, %d with the power guard alone; leakage-only frames with a near detection: %d\n",
        name(recorded), kept_learnt, kWalkerFrames, kept_power, ghosts);
    EXPECT_GE(kept_learnt, kWalkerFrames - 1) << name(recorded);
    // Without its chirp means a frame the walker stands in does not fit the
    // leakage's shape: the power guard alone then has no scale and clears nothing.
    if (recorded == Codes::kRaw) {
      EXPECT_LE(kept_power, kWalkerFrames / 2) << "the scene no longer tests what the power guard misses";
    }
    EXPECT_EQ(ghosts, 0) << name(recorded);
  }
}

// Real near obstacles stay: static objects from 0.5 to 1.4 m with the leakage
// present, kAmplitude codes (a 0.3 m^2 object, f763d0d2's 227 codes at 2.2 m,
// gives 560 codes at 1.4 m and more nearer).
TEST(LeakageGuard, NearObjectsAboveTheLeakageStay) {
  for (const Codes recorded : {Codes::kRaw, Codes::kMeansRemoved}) {
    DetectorConfig c{};
    c.leakage_range_m = 0.25F;
    Rig rig;
    ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
    std::mt19937 rng(9);
    constexpr double kAmplitude = 300.0;
    for (double r = 0.5; r < 1.45; r += 0.1) {
      Scene s = leakage_scene(0.25);
      s.targets.push_back({r, -0.1, 0.0, kAmplitude});
      const auto codes = as_recorded(c, synth::make_frame(c, s, rng), recorded);
      DetectionList out;
      ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
      const Detection* d = nearest(out, r, 0.0, 0.1);
      ASSERT_NE(d, nullptr) << r << " m, " << name(recorded);
    }
  }
}

// Without its chirp means a frame has no power guard of its own: its scale is
// the fit of its bins 0..3 to the leakage's shape (LeakageScale). The fit
// holds for the leakage (and noise) alone, and gives the level the codes' own
// chirp means give: on the same frames without their means the guard clears
// the remainder from the first frame on, learns it after three, and every
// detection is the raw codes' (range within 1 cm, the same Doppler bin).
TEST(LeakageGuard, WithoutItsChirpMeansTheLeakageIsGuardedAsOnTheCodes) {
  DetectorConfig c{};
  c.leakage_range_m = 0.25F;
  Rig raw, removed;
  ASSERT_EQ(raw.init(c), DetectorStatus::kOk);
  ASSERT_EQ(removed.init(c), DetectorStatus::kOk);
  std::mt19937 rng(21);
  int same = 0, cleared_raw = 0, cleared_removed = 0;
  constexpr int kFrames = 12;
  for (int f = 0; f < kFrames; ++f) {
    const auto codes = synth::make_frame(c, leakage_scene(0.25), rng);
    const auto stripped = without_chirp_means(c, codes);
    DetectionList a, b;
    ASSERT_EQ(raw.detector.process(synth::view(c, codes), a), DetectorStatus::kOk);
    ASSERT_EQ(removed.detector.process(synth::view(c, stripped), b), DetectorStatus::kOk);
    EXPECT_FALSE(near_detection(b)) << "frame " << f;
    ASSERT_NE(nearest(b, 6.0, 0.0, 0.1), nullptr) << "frame " << f;
    cleared_raw += static_cast<int>(a.stats.leakage_cleared);
    cleared_removed += static_cast<int>(b.stats.leakage_cleared);
    bool all = a.count == b.count;
    for (std::size_t i = 0; all && i < a.count; ++i) {
      all =
          a.items[i].doppler_bin == b.items[i].doppler_bin && std::abs(a.items[i].range_m - b.items[i].range_m) < 0.01F;
    }
    same += all ? 1 : 0;
  }
  std::printf("chirp means removed: %d of %d frames detect as the raw codes; %d / %d map cells cleared\n", same,
              kFrames, cleared_removed, cleared_raw);
  EXPECT_EQ(same, kFrames);
  EXPECT_GT(cleared_removed, 0) << "the first frames' remainder, cleared by the power guard";
}

// The shape is what keeps a static near object out of the estimate: a vehicle
// at rest before an object at 0.5 to 1.4 m, no leakage, chirp means removed
// (so no chirp mean bounds the seed), 12 frames each (the same echo in every
// frame: consistent, as the leakage is). Its cells do not fit the leakage's
// shape (0.5 m: -17.9 dB left over, the fit takes -20), so it is never taken
// for the leakage and stays in every frame.
TEST(LeakageGuard, WithoutItsChirpMeansAStaticNearObjectIsNotTakenForTheLeakage) {
  DetectorConfig c{};
  c.leakage_range_m = 0.25F;
  std::mt19937 rng(4);
  for (double r = 0.5; r < 1.45; r += 0.3) {
    Rig rig;
    ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
    Scene s;
    s.noise_sigma_lsb = 2.9 * std::sqrt(2.0);
    s.targets = {{r, 0.1, 0.0, 300.0}};
    int kept = 0, cleared = 0;
    constexpr int kFrames = 12;
    for (int f = 0; f < kFrames; ++f) {
      const auto codes = without_chirp_means(c, synth::make_frame(c, s, rng));
      DetectionList out;
      ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
      kept += nearest(out, r, 0.0, 0.1) != nullptr ? 1 : 0;
      cleared += static_cast<int>(out.stats.leakage_cleared);
    }
    EXPECT_EQ(kept, kFrames) << r << " m";
    EXPECT_EQ(cleared, 0) << r << " m";
  }
}

// The float yardstick for the leakage: the frame without the leakage (the same
// noise), per-chirp mean removed, Hann over the samples and the chirps, the two
// RX powers added, local maxima 10 dB over the map's median (the plain
// peak picker). Returns the ranges of its peaks up to max_range_m.
std::vector<double> float_reference_peaks(const DetectorConfig& c, const std::vector<std::uint16_t>& codes,
                                          double max_range_m) {
  const int n = c.samples_per_chirp;
  const int m = c.chirps_per_frame;
  const double bin_m = geometry(c).range_bin_m;
  const int nb = static_cast<int>(std::floor(15.0 / bin_m)) + 2;
  std::vector<double> power(static_cast<std::size_t>(nb) * m, 0.0);
  std::vector<std::complex<double>> spec(static_cast<std::size_t>(nb) * m);
  for (int rx = 0; rx < 2; ++rx) {
    for (int k = 0; k < m; ++k) {
      std::vector<std::complex<double>> x(n);
      std::complex<double> mean{};
      for (int i = 0; i < n; ++i) {
        x[i] = {static_cast<double>(codes[k * n * 4 + 2 * rx * n + i]),
                static_cast<double>(codes[k * n * 4 + (2 * rx + 1) * n + i])};
        mean += x[i] / static_cast<double>(n);
      }
      for (int b = 0; b < nb; ++b) {
        std::complex<double> acc{};
        for (int i = 0; i < n; ++i) {
          acc += (x[i] - mean) * (0.5 - 0.5 * std::cos(2.0 * M_PI * i / n)) * std::polar(1.0, -2.0 * M_PI * b * i / n);
        }
        spec[b * m + k] = acc * (0.5 - 0.5 * std::cos(2.0 * M_PI * k / m));
      }
    }
    for (int b = 0; b < nb; ++b) {
      for (int d = 0; d < m; ++d) {
        std::complex<double> acc{};
        for (int k = 0; k < m; ++k) acc += spec[b * m + k] * std::polar(1.0, -2.0 * M_PI * d * k / m);
        power[b * m + d] += std::norm(acc);
      }
    }
  }
  std::vector<double> sorted(power);
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double limit = 10.0 * sorted[sorted.size() / 2];
  std::vector<double> peaks;
  for (int b = 1; b + 1 < nb && b * bin_m <= max_range_m; ++b) {
    for (int d = 0; d < m; ++d) {
      const double p = power[b * m + d];
      bool peak = p > limit;
      for (int db = -1; db <= 1 && peak; ++db) {
        for (int dd = -1; dd <= 1 && peak; ++dd) {
          if (db != 0 || dd != 0) peak = power[(b + db) * m + (d + dd + m) % m] < p;
        }
      }
      if (peak) peaks.push_back(b * bin_m);
    }
  }
  return peaks;
}

// Against the float yardstick: a scene with the leakage (0.25 m) and a weak
// pole at 4.77 m (bin 6.4, 26 dB: its CA training cells reach the leakage's
// bins) or, in every other frame, a near object between 0.5 and 1.4 m. Every peak
// the float reference finds on the same frame without the leakage is
// detected with the leakage present (the near object kept, the pole not
// masked), and nothing else lies in bins 0..2 (the leakage's ghost gone).
// Without the guard (printed) the CA scan loses the pole.
TEST(LeakageGuard, TheFloatReferencesObjectsStayAndTheGhostGoes) {
  for (const CfarKind kind : {CfarKind::kCellAveraging, CfarKind::kDopplerRow}) {
    DetectorConfig on{};
    on.cfar_kind = kind;
    on.leakage_range_m = 0.25F;
    DetectorConfig off = on;
    off.leakage_range_m = 0.0F;
    Rig rig_on, rig_off;
    ASSERT_EQ(rig_on.init(on), DetectorStatus::kOk);
    ASSERT_EQ(rig_off.init(off), DetectorStatus::kOk);
    const double bin_m = geometry(on).range_bin_m;
    std::mt19937 rng(17);
    constexpr int kFrames = 24;
    int ref_peaks = 0, found_on = 0, found_off = 0, ghosts_on = 0, ghosts_off = 0, pole_ref = 0, pole_on = 0,
        pole_off = 0;
    for (int f = 0; f < kFrames; ++f) {
      const bool near = f % 2 == 1;
      const double r = 0.5 + 0.9 * (f / 2) / (kFrames / 2 - 1);
      Scene clean;
      clean.noise_sigma_lsb = 2.9 * std::sqrt(2.0);
      // The pole alone (a near object of 300 codes masks it by its own range
      // sidelobes in the CA training cells, leakage or not), or the near object.
      if (near) {
        clean.targets = {{r, -0.1, 0.0, 300.0}};
      } else {
        clean.targets = {{4.77, 0.15, 0.0, 4.0}};
      }
      Scene leaky = clean;
      leaky.targets.push_back({0.25, 0.0, 0.0, 160.0});
      std::mt19937 same = rng;  // the same noise on both frames
      const auto clean_codes = synth::make_frame(on, clean, same);
      const auto codes = synth::make_frame(on, leaky, rng);
      const std::vector<double> peaks = float_reference_peaks(on, clean_codes, 6.0);
      DetectionList out_on, out_off;
      ASSERT_EQ(rig_on.detector.process(synth::view(on, codes), out_on), DetectorStatus::kOk);
      ASSERT_EQ(rig_off.detector.process(synth::view(off, codes), out_off), DetectorStatus::kOk);
      for (const double p : peaks) {
        // The reference's peaks at the objects (not the near object's range sidelobes).
        const bool pole = std::abs(p - 4.77) < bin_m;
        if (!pole && !(near && std::abs(p - r) < bin_m)) continue;
        ++ref_peaks;
        pole_ref += pole ? 1 : 0;
        const bool on_found = nearest(out_on, p, 0.0, bin_m) != nullptr;
        const bool off_found = nearest(out_off, p, 0.0, bin_m) != nullptr;
        found_on += on_found ? 1 : 0;
        found_off += off_found ? 1 : 0;
        pole_on += pole && on_found ? 1 : 0;
        pole_off += pole && off_found ? 1 : 0;
        EXPECT_TRUE(on_found) << "frame " << f << ": the reference's peak at " << p << " m";
      }
      const auto ghost = [&](const DetectionList& list) {
        for (std::size_t i = 0; i < list.count; ++i) {
          const Detection& d = list.items[i];
          if (leakage_cell(d) && (!near || std::abs(d.range_m - r) > bin_m)) return true;
        }
        return false;
      };
      ghosts_on += ghost(out_on) ? 1 : 0;
      ghosts_off += ghost(out_off) ? 1 : 0;
      if (near) {
        EXPECT_NE(nearest(out_on, r, 0.0, 0.15), nullptr) << "the near object at " << r << " m";
      }
    }
    std::printf(
        "cfar %d, leakage 0.25 m: the float reference's %d peaks (the pole %d) detected %d (pole %d) with the "
        "guard, %d (pole %d) without; a ghost in bins 0..2 in %d / %d frames with / without\n",
        static_cast<int>(kind), ref_peaks, pole_ref, found_on, pole_on, found_off, pole_off, ghosts_on, ghosts_off);
    EXPECT_GE(pole_ref, kFrames / 2 - 1) << "the yardstick sees the pole";
    EXPECT_EQ(ghosts_on, 0);
  }
}

// Noise only: false alarms per frame stay at the order of Pfa x cells under test.
TEST(DetectorFalseAlarms, NoiseOnlyFramesGiveFewDetections) {
  for (CfarKind kind : {CfarKind::kCellAveraging, CfarKind::kOrderedStatistic, CfarKind::kDopplerRow}) {
    DetectorConfig c{};
    c.cfar_kind = kind;
    c.cfar_pfa = 1e-3F;
    Rig rig;
    ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
    std::mt19937 rng(7);
    Scene s;
    s.noise_sigma_lsb = 20.0;
    DetectionList out;
    int total = 0;
    constexpr int kFrames = 300;
    for (int f = 0; f < kFrames; ++f) {
      const auto codes = synth::make_frame(c, s, rng);
      ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
      total += out.count;
    }
    const auto& g = rig.detector.derived();
    const double cuts = (std::floor(c.max_range_m / g.range_bin_m) - std::ceil(c.min_range_m / g.range_bin_m) + 1) *
                        g.doppler_fft_points;
    const double per_frame = static_cast<double>(total) / kFrames;
    std::printf("CFAR %d: %.4f false alarms per frame (Pfa x cells = %.4f)\n", static_cast<int>(kind), per_frame,
                c.cfar_pfa * cuts);
    EXPECT_LE(per_frame, 3.0 * c.cfar_pfa * cuts);
  }
}

TEST(DetectorTargets, TwoTargetsInOneRangeBinAtDifferentVelocities) {
  const DetectorConfig c{};
  Rig rig;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  std::mt19937 rng(3);
  Scene s;
  s.noise_sigma_lsb = 4.0;
  s.targets = {{6.0, 0.2, 2.0, 30.0}, {6.1, -0.3, -3.1, 20.0}};
  const auto codes = synth::make_frame(c, s, rng);
  DetectionList out;
  ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
  const Detection* a = nearest(out, 6.0, 2.0, 0.4);
  const Detection* b = nearest(out, 6.1, -3.1, 0.4);
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  EXPECT_NE(a, b);
  EXPECT_EQ(a->range_bin, b->range_bin);
  EXPECT_NEAR(a->radial_velocity_mps, 2.0, 0.39);
  EXPECT_NEAR(b->radial_velocity_mps, -3.1, 0.39);
  EXPECT_NEAR(a->bearing_rad, 0.2, 0.05);
  EXPECT_NEAR(b->bearing_rad, -0.3, 0.05);
}

// Receding is positive, approaching negative; bearing positive to the left.
TEST(DetectorTargets, SignConventions) {
  const DetectorConfig c{};
  Rig rig;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  std::mt19937 rng(4);
  Scene s;
  s.noise_sigma_lsb = 2.0;
  s.targets = {{4.0, 0.5, 3.0, 50.0}};
  DetectionList out;
  auto codes = synth::make_frame(c, s, rng);
  ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
  const Detection* d = nearest(out, 4.0, 3.0, 0.3);
  ASSERT_NE(d, nullptr);
  EXPECT_GT(d->radial_velocity_mps, 2.5);
  EXPECT_GT(d->bearing_rad, 0.4);
  EXPECT_GT(d->snr_db, 20.0F);
  s.targets = {{4.0, -0.5, -3.0, 50.0}};
  codes = synth::make_frame(c, s, rng);
  ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
  d = nearest(out, 4.0, -3.0, 0.3);
  ASSERT_NE(d, nullptr);
  EXPECT_LT(d->radial_velocity_mps, -2.5);
  EXPECT_LT(d->bearing_rad, -0.4);
}

// A board wired differently is handled by iq_swap, rx_swap and angle_offset_deg.
TEST(DetectorTargets, SwapsAndAngleOffsetFromConfiguration) {
  DetectorConfig c{};
  c.iq_swap = true;
  c.rx_swap = true;
  c.angle_offset_deg = 5.0F;
  Rig rig;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  std::mt19937 rng(5);
  Scene s;
  s.noise_sigma_lsb = 2.0;
  s.swap_iq = true;
  s.swap_rx = true;
  // The board reads 5 degrees too far left: its true 0.3 rad shows as 0.3 + 5 deg.
  const double offset = 5.0 * M_PI / 180.0;
  s.targets = {{7.0, std::asin(std::sin(0.3 + offset)), -1.0, 50.0}};
  DetectionList out;
  const auto codes = synth::make_frame(c, s, rng);
  ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
  const Detection* d = nearest(out, 7.0, -1.0, 0.3);
  ASSERT_NE(d, nullptr);
  EXPECT_NEAR(d->bearing_rad, 0.3, 0.03);
  EXPECT_NEAR(d->radial_velocity_mps, -1.0, 0.39);
}

TEST(DetectorInput, ClippedSamplesCountedAndHeavyClippingRejected) {
  DetectorConfig tolerant{};
  tolerant.max_clipped_fraction = 0.5F;
  Rig rig;
  ASSERT_EQ(rig.init(tolerant), DetectorStatus::kOk);
  std::mt19937 rng(6);
  Scene s;
  s.noise_sigma_lsb = 2.0;
  s.targets = {{3.0, 0.0, 0.0, 2100.0}};  // the peaks of the tone clip at 0 and 4095
  const auto codes = synth::make_frame(tolerant, s, rng);
  std::size_t expected = 0;
  for (auto v : codes) expected += (v == 0 || v == 4095) ? 1 : 0;
  ASSERT_GT(expected, 0.05 * codes.size());
  ASSERT_LT(expected, 0.5 * codes.size());
  DetectionList out;
  EXPECT_EQ(rig.detector.process(synth::view(tolerant, codes), out), DetectorStatus::kOk);
  EXPECT_EQ(out.stats.clipped_samples, expected);  // flagged, processed
  // The default tolerance (5 %) rejects the same frame.
  Rig strict;
  ASSERT_EQ(strict.init(DetectorConfig{}), DetectorStatus::kOk);
  EXPECT_EQ(strict.detector.process(synth::view(tolerant, codes), out), DetectorStatus::kClippedFrame);
  EXPECT_EQ(out.count, 0U);
  EXPECT_EQ(out.stats.clipped_samples, expected);
  EXPECT_EQ(strict.detector.counters().clipped_frames, 1U);
}

TEST(DetectorInput, AllZeroAndAllFullScaleFramesRejected) {
  const DetectorConfig c{};
  Rig rig;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  DetectionList out;
  std::vector<std::uint16_t> codes(16 * 64 * 4, 0);
  EXPECT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kClippedFrame);
  codes.assign(codes.size(), 4095);
  EXPECT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kClippedFrame);
  EXPECT_EQ(rig.detector.counters().clipped_frames, 2U);
}

TEST(DetectorInput, ConstantFrameIsSilent) {
  const DetectorConfig c{};
  Rig rig;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  DetectionList out;
  std::vector<std::uint16_t> codes(16 * 64 * 4, 2048);
  EXPECT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kSilentFrame);
  EXPECT_EQ(out.count, 0U);
  EXPECT_EQ(rig.detector.counters().silent_frames, 1U);
}

// The first chirp has Doppler weight 0 under the periodic Hann window: it is
// not transformed, yet its codes are still checked, and what it holds cannot
// change the detections.
TEST(DetectorInput, ZeroWeightChirpCheckedButWithoutEffect) {
  const DetectorConfig c{};
  Rig rig;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  std::mt19937 rng(21);
  Scene s;
  s.noise_sigma_lsb = 5.0;
  s.targets = {{7.0, 0.2, 1.0, 20.0}};
  auto codes = synth::make_frame(c, s, rng);
  DetectionList a;
  ASSERT_EQ(rig.detector.process(synth::view(c, codes), a), DetectorStatus::kOk);
  ASSERT_GE(a.count, 1U);
  EXPECT_EQ(a.stats.clipped_samples, 0U);
  std::uniform_int_distribution<int> u(1, 4094);
  for (std::size_t i = 0; i < 64U * 4U; ++i) codes[i] = static_cast<std::uint16_t>(u(rng));
  for (std::size_t i = 0; i < 10U; ++i) codes[3 * i] = 4095;
  DetectionList b;
  ASSERT_EQ(rig.detector.process(synth::view(c, codes), b), DetectorStatus::kOk);
  EXPECT_EQ(b.stats.clipped_samples, 10U);
  ASSERT_EQ(b.count, a.count);
  for (std::size_t i = 0; i < a.count; ++i) {
    EXPECT_EQ(b.items[i].range_m, a.items[i].range_m);
    EXPECT_EQ(b.items[i].bearing_rad, a.items[i].bearing_rad);
    EXPECT_EQ(b.items[i].radial_velocity_mps, a.items[i].radial_velocity_mps);
  }
  codes[5] = 4096;
  EXPECT_EQ(rig.detector.process(synth::view(c, codes), b), DetectorStatus::kInvalidCodes);
}

TEST(DetectorInput, WrongSizeAndInvalidCodesRejected) {
  const DetectorConfig c{};
  Rig rig;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  DetectionList out;
  std::vector<std::uint16_t> codes(16 * 64 * 4 - 1, 2048);
  EXPECT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kWrongFrameSize);
  codes.assign(16 * 64 * 4, 2048);
  FrameView v = synth::view(c, codes);
  v.samples_per_chirp = 32;
  EXPECT_EQ(rig.detector.process(v, out), DetectorStatus::kWrongFrameSize);
  codes[100] = 5000;
  EXPECT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kInvalidCodes);
  EXPECT_EQ(rig.detector.counters().wrong_size, 2U);
  EXPECT_EQ(rig.detector.counters().invalid_codes, 1U);
  Detector fresh;
  EXPECT_EQ(fresh.process(synth::view(c, codes), out), DetectorStatus::kNotInitialised);
}

TEST(DetectorConfigCheck, DefaultsAreValidAndBadValuesRejected) {
  EXPECT_EQ(validate(DetectorConfig{}), DetectorStatus::kOk);
  auto bad = [](auto mutate) {
    DetectorConfig c{};
    mutate(c);
    return validate(c) == DetectorStatus::kInvalidConfig;
  };
  EXPECT_TRUE(bad([](DetectorConfig& c) { c.chirps_per_frame = 12; }));
  EXPECT_TRUE(bad([](DetectorConfig& c) { c.chirps_per_frame = 128; }));
  EXPECT_TRUE(bad([](DetectorConfig& c) { c.samples_per_chirp = 128; }));  // 600 us of samples in 300 us
  EXPECT_TRUE(bad([](DetectorConfig& c) { c.range_zero_padding = 3; }));
  EXPECT_TRUE(bad([](DetectorConfig& c) { c.cfar_pfa = std::nanf(""); }));
  EXPECT_TRUE(bad([](DetectorConfig& c) { c.max_range_m = 40.0F; }));  // beyond half the complex band
  EXPECT_TRUE(bad([](DetectorConfig& c) {
    c.min_range_m = 10.0F;
    c.max_range_m = 5.0F;
  }));
  EXPECT_TRUE(bad([](DetectorConfig& c) { c.rx_spacing_m = 0.0F; }));
  EXPECT_TRUE(bad([](DetectorConfig& c) {
    c.cfar_train_range = 0;
    c.cfar_train_doppler = 0;
  }));
  EXPECT_TRUE(bad([](DetectorConfig& c) { c.chebyshev_sidelobe_db = 20.0F; }));
  EXPECT_TRUE(bad([](DetectorConfig& c) { c.chebyshev_sidelobe_db = std::nanf(""); }));
  Rig rig;
  DetectorConfig c{};
  c.chirps_per_frame = 7;
  EXPECT_EQ(rig.init(c), DetectorStatus::kInvalidConfig);
  Detector d;
  std::vector<std::uint32_t> small(10);
  std::vector<float> cells(10);
  EXPECT_EQ(d.init(DetectorConfig{}, {small, cells}), DetectorStatus::kWorkspaceTooSmall);
}

// Chebyshev windows (designed at init for the 64 samples and 16 chirps) in
// both dimensions: log-parabolic interpolation, every target found, range
// within a tenth of a bin RMS, velocity within half a Doppler bin.
TEST(DetectorAccuracy, ChebyshevWindowsAt20dB) {
  DetectorConfig c{};
  c.range_window = WindowKind::kChebyshev;
  c.doppler_window = WindowKind::kChebyshev;
  c.chebyshev_sidelobe_db = 60.0F;
  Rig rig;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  const Accuracy a = measure(c, 20.0, 200, 4);
  EXPECT_GE(a.pd, 0.97);
  EXPECT_LE(a.range_rmse_m, 0.1 * rig.detector.derived().range_bin_m);
  EXPECT_LE(a.bearing_rmse_rad, 2.0 * a.bearing_crb_rad);
  EXPECT_LT(a.velocity_max_err_bins, 0.5);
}

// Other geometries inside the capacities work end to end.
TEST(DetectorGeometries, EightChirpsAnd256Samples) {
  DetectorConfig c{};
  c.chirps_per_frame = 8;
  c.samples_per_chirp = 256;
  c.sample_rate_hz = 1'000'000;
  Rig rig;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  std::mt19937 rng(9);
  Scene s;
  s.noise_sigma_lsb = 3.0;
  s.targets = {{9.0, -0.2, 1.5, 30.0}};
  const auto codes = synth::make_frame(c, s, rng);
  DetectionList out;
  ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
  const Detection* d = nearest(out, 9.0, 1.5, 0.3);
  ASSERT_NE(d, nullptr);
  EXPECT_NEAR(d->bearing_rad, -0.2, 0.05);
  EXPECT_NEAR(d->radial_velocity_mps, 1.5, 0.5 * rig.detector.derived().velocity_bin_mps);
}

// Static clutter removal: a stationary target vanishes, a moving one stays.
TEST(DetectorClutter, FrameMeanRemovesStaticTargets) {
  DetectorConfig c{};
  c.clutter_removal = ClutterRemoval::kFrameMean;
  Rig rig;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  std::mt19937 rng(10);
  Scene s;
  s.noise_sigma_lsb = 3.0;
  s.targets = {{5.0, 0.0, 0.0, 60.0}, {8.0, 0.1, 2.5, 30.0}};
  const auto codes = synth::make_frame(c, s, rng);
  DetectionList out;
  ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
  EXPECT_EQ(nearest(out, 5.0, 0.0, 0.5), nullptr);
  EXPECT_NE(nearest(out, 8.0, 2.5, 0.4), nullptr);
}

TEST(DetectorClutter, ExponentialBackgroundLearnsStaticScene) {
  DetectorConfig c{};
  c.clutter_removal = ClutterRemoval::kExponential;
  c.clutter_alpha = 0.5F;
  Rig rig;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  std::mt19937 rng(11);
  Scene s;
  s.noise_sigma_lsb = 3.0;
  s.targets = {{5.0, 0.0, 0.0, 60.0}};
  DetectionList out;
  for (int f = 0; f < 6; ++f) {
    const auto codes = synth::make_frame(c, s, rng);
    ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
  }
  EXPECT_EQ(nearest(out, 5.0, 0.0, 0.5), nullptr);
}

TEST(DetectorStats, NoiseFloorFollowsNoisePower) {
  const DetectorConfig c{};
  Rig rig;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  std::mt19937 rng(12);
  Scene s;
  DetectionList out;
  s.noise_sigma_lsb = 5.0;
  auto codes = synth::make_frame(c, s, rng);
  ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
  const float low = out.stats.noise_floor_db;
  s.noise_sigma_lsb = 50.0;
  codes = synth::make_frame(c, s, rng);
  ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
  // 10x the amplitude is +20 dB of power.
  EXPECT_NEAR(out.stats.noise_floor_db - low, 20.0F, 1.5F);
  EXPECT_EQ(out.stats.overflow_events, 0U);
}

// The fuzzer's input (fuzz_detector) that made the row scan report an
// infinite SNR: its frame, the input's bytes repeated, has rows whose median
// power is exactly 0. No detection against such a row (as CA-CFAR, which
// skips a zero noise estimate); every detection reported is finite.
TEST(DetectorRowScan, ARowWithAZeroMedianGivesNoInfiniteSnr) {
  static const unsigned char kInput[] = {
      0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55,
      0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55,
      0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0xf0, 0x08, 0x84, 0x08, 0x77, 0x08, 0x62, 0x08, 0xf0, 0x08, 0xf3, 0x08,
      0xcb, 0x08, 0x4d, 0x08, 0x76, 0x08, 0x4d, 0x08, 0xc7, 0x08, 0x07, 0x08, 0x20, 0x08, 0x51, 0x08, 0x15, 0x08, 0x9a,
      0x08, 0x0f, 0x08, 0x89, 0x08, 0xf2, 0x08, 0xc6, 0x08, 0xda, 0x08, 0xca, 0x08, 0xe3, 0x08, 0x44, 0x20, 0x00, 0x00,
      0x00, 0x00, 0x00, 0x00, 0x00, 0x08, 0xbb, 0x08, 0x31, 0x08, 0x12, 0x08, 0x45, 0x08, 0xfd, 0x08, 0x6f, 0x08, 0x84,
      0x08, 0xdf, 0x08, 0x9a, 0x08, 0xd7, 0x08, 0xc5, 0x08, 0xb3, 0x08, 0xd0, 0x08, 0x76, 0x08, 0xac, 0x08, 0x0e, 0x08,
      0x8f, 0x08, 0x53, 0x08, 0xa7, 0x08, 0x35, 0x08, 0x6c, 0x08, 0x88, 0x08, 0x91, 0x08, 0x3f, 0x08, 0x20, 0x08, 0xf6,
      0x08, 0xf7, 0x08, 0x2d, 0x08, 0xb0, 0x08, 0x22, 0x08, 0xd2, 0x08, 0x4d, 0x08, 0x0a, 0x08, 0x96, 0x08, 0xda, 0x08,
      0xd4, 0x08, 0x3c, 0x08, 0x16, 0x08, 0x17, 0x08, 0xc1, 0x08, 0xa9, 0x08, 0x8e, 0x08, 0x78, 0x08, 0x12, 0x08, 0x01,
      0x79, 0x08, 0x42, 0x08, 0xbd, 0x08, 0xf2, 0x08, 0x21, 0x08, 0x06, 0x08, 0xf0, 0x08, 0x84, 0x08, 0x77, 0x08, 0x62,
      0x08, 0xf0, 0x08, 0xf3, 0x08, 0xcb, 0x08, 0x4d, 0x08, 0xba, 0x08, 0x5e, 0x08, 0xa0, 0x08, 0xbd, 0x08, 0x87, 0x08,
      0x99, 0x08, 0xc1, 0x08, 0x35, 0x08, 0x0d, 0x08, 0x43, 0x08, 0x9e, 0x08, 0x71, 0x08, 0x89, 0x08, 0x7a, 0x08, 0xa7,
      0x08, 0x5f, 0x08, 0xde, 0x08, 0x31, 0x08, 0x34, 0x08, 0xa4, 0x08};
  constexpr std::size_t kSize = sizeof(kInput);
  DetectorConfig c{};
  c.cfar_kind = CfarKind::kDopplerRow;
  std::vector<std::uint32_t> samples(required_sample_words(c));
  std::vector<float> cells(required_cells(c));
  Detector detector;
  ASSERT_EQ(detector.init(c, {samples, cells}), DetectorStatus::kOk);
  std::vector<std::uint16_t> codes(16U * 64U * 4U);
  for (std::size_t i = 0; i < codes.size(); ++i) {
    const std::size_t k = 1 + (2 * i) % (kSize - 2);
    codes[i] = static_cast<std::uint16_t>((kInput[k] | (kInput[k + 1] << 8)) & 0x0FFF);
  }
  DetectionList out;
  ASSERT_EQ(detector.process({codes, 16, 64, 0, 0}, out), DetectorStatus::kOk);
  EXPECT_GT(out.count, 0U);  // the frame's other rows still detect
  for (std::size_t i = 0; i < out.count; ++i) {
    const Detection& d = out.items[i];
    EXPECT_TRUE(std::isfinite(d.snr_db) && std::isfinite(d.range_m) && std::isfinite(d.bearing_rad) &&
                std::isfinite(d.radial_velocity_mps))
        << "detection " << i << " at " << d.range_m << " m, SNR " << d.snr_db << " dB";
  }
}

}  // namespace
