// The IF synthesis against physics computed here: FMCW beat frequency,
// carrier phase and Doppler, RX phase difference, radar equation, antenna
// pattern, receiver chain, clipping, noise and determinism.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "sim_test_support.hpp"

namespace radavoid::sim::test {
namespace {

const hal::RadarConfig kRadar{};  // 16 x 64, 213 333 Hz, 300 us chirp, 500 us PRT, 24.025 GHz + 200 MHz
const double kSlope = 200e6 / 300e-6;
const double kFs = 213333.0;
const double kPrt = 500e-6;
const double kLambda0 = kC / 24.025e9;       // carrier at the ramp start (sample 0)
const double kLambdaCenter = kC / 24.125e9;  // radar equation
// The phase of a whole chirp (a correlation over its samples) sees the carrier
// at the mean sample instant (N - 1) / (2 fs): 98 MHz above the ramp start.
const double kLambdaMidChirp = kC / (24.025e9 + kSlope * 31.5 / kFs);

TEST(IfSynthesizer, BeatFrequencyIs2RSOverCWithinOnePermille) {
  for (const double range_m : {1.5, 4.0, 7.3, 12.0, 20.0}) {
    const auto codes = frame_of(one_point(point_at(range_m, 0.0), 0.16 * std::pow(range_m, 4.0)), clean_params());
    ASSERT_FALSE(codes.empty());
    const auto f = decode(kRadar, codes);
    const double expected_hz = 2.0 * range_m * kSlope / kC;
    for (std::size_t rx = 0; rx < 2; ++rx) {
      for (std::size_t k = 0; k < f.chirps; k += 5) {
        EXPECT_NEAR(tone_frequency_hz(f, rx, k, kFs), expected_hz, 1e-3 * expected_hz) << "R = " << range_m;
      }
    }
  }
}

TEST(IfSynthesizer, RangeRateShiftsTheBeatByTwoVOverLambda) {
  // Within the chirp the range changes: the fast-time tone is 2RS/c + 2v/lambda.
  const double range_m = 6.0;
  const double v_mps = -4.0;  // approaching
  const auto codes = frame_of(one_point(point_at(range_m, 0.0), 500.0, {v_mps, 0.0, 0.0}), clean_params());
  const auto f = decode(kRadar, codes);
  const double r0 = range_m;
  const double expected_hz = 2.0 * r0 * kSlope / kC + 2.0 * v_mps / kLambda0;
  EXPECT_NEAR(tone_frequency_hz(f, 0, 0, kFs), expected_hz, 1e-3 * std::abs(expected_hz));
  // and the shift is really there (2 % of the beat), not within the tolerance of a static target
  EXPECT_GT(std::abs(tone_frequency_hz(f, 0, 0, kFs) - 2.0 * r0 * kSlope / kC), 10.0 * 1e-3 * expected_hz);
}

double mean_chirp_phase_step(const ComplexFrame& f, double freq_hz, std::size_t rx = 0) {
  std::complex<double> acc{};
  for (std::size_t k = 0; k + 1 < f.chirps; ++k) {
    acc += tone_phasor(f, rx, k + 1, freq_hz, kFs) * std::conj(tone_phasor(f, rx, k, freq_hz, kFs));
  }
  return std::arg(acc);
}

TEST(IfSynthesizer, ChirpToChirpPhaseStepIs4PiVPrtOverLambdaForARecedingTarget) {
  const double range_m = 5.0;
  const double v_mps = 0.6;  // receding
  const auto codes = frame_of(one_point(point_at(range_m, 0.0), 200.0, {v_mps, 0.0, 0.0}), clean_params());
  const auto f = decode(kRadar, codes);
  const double step = mean_chirp_phase_step(f, tone_frequency_hz(f, 0, 0, kFs));
  const double expected = 4.0 * kPi * v_mps * kPrt / kLambdaMidChirp;
  EXPECT_NEAR(step, expected, 1e-3 * expected);
  EXPECT_GT(step, 0.0);
}

TEST(IfSynthesizer, ApproachingVehicleMakesThePhaseDecrease) {
  // The radar moves toward a static target: the same physics seen from the vehicle side.
  const double v_mps = 1.2;
  VehicleState vehicle = vehicle_at_origin();
  vehicle.velocity_mps = {v_mps, 0.0, 0.0};
  const auto codes = frame_of(one_point(point_at(5.0, 0.0), 200.0), clean_params(), kRadar, vehicle);
  const auto f = decode(kRadar, codes);
  const double step = mean_chirp_phase_step(f, tone_frequency_hz(f, 0, 0, kFs));
  const double expected = -4.0 * kPi * v_mps * kPrt / kLambdaMidChirp;
  EXPECT_NEAR(step, expected, 1e-3 * std::abs(expected));
}

TEST(IfSynthesizer, RxPhaseDifferenceIs2PiDSinThetaOverLambda) {
  const double d_m = 0.00622;
  for (const double theta_deg : {-55.0, -30.0, -10.0, 0.0, 5.0, 20.0, 45.0, 60.0}) {
    const double theta = theta_deg * kDeg;
    const auto codes = frame_of(one_point(point_at(4.0, theta), 100.0), clean_params());
    const auto f = decode(kRadar, codes);
    std::complex<double> acc{};
    for (std::size_t k = 0; k < f.chirps; ++k) {
      for (std::size_t n = 0; n < f.samples; ++n) acc += f.at(1, k, n) * std::conj(f.at(0, k, n));
    }
    const double expected = 2.0 * kPi * d_m * std::sin(theta) / kLambdaCenter;
    EXPECT_NEAR(std::arg(acc), expected, 0.01) << "theta = " << theta_deg << " deg";
  }
}

/// Expected peak amplitude in codes from the radar equation and the receiver chain defaults.
double expected_amplitude_codes(double range_m, double rcs_m2, unsigned gain_code, double pattern_two_way = 1.0) {
  const double pt_w = 1e-3 * std::pow(10.0, 11.0 / 10.0);
  const double g = std::pow(10.0, 12.0 / 10.0);
  const double pr_w = pt_w * g * g * pattern_two_way * kLambdaCenter * kLambdaCenter * rcs_m2 /
                      (std::pow(4.0 * kPi, 3.0) * std::pow(range_m, 4.0));
  const double volts = std::sqrt(2.0 * 50.0 * pr_w) * std::pow(10.0, 26.0 / 20.0) * std::pow(2.0, gain_code);
  return volts * 4096.0 / 3.3;
}

TEST(IfSynthesizer, AmplitudeFollowsTheRadarEquationAndReceiverChain) {
  hal::RadarConfig radar = kRadar;
  radar.pga_gain_code = 6;
  const auto codes = frame_of(one_point(point_at(3.0, 0.0), 2.0), clean_params(), radar);
  const auto f = decode(radar, codes);
  const double amplitude = std::sqrt(mean_power(f, 0));
  EXPECT_NEAR(amplitude, expected_amplitude_codes(3.0, 2.0, 6), 0.01 * amplitude);
}

TEST(IfSynthesizer, EchoPowerFallsAsRangeToTheMinusFour) {
  std::vector<double> log_r;
  std::vector<double> log_p;
  for (const double range_m : {2.0, 2.5, 3.0, 4.0, 5.0, 6.0}) {
    FrameStats stats{};
    const auto f = decode(kRadar, frame_of(one_point(point_at(range_m, 0.0), 8.0), clean_params(), kRadar,
                                           vehicle_at_origin(), 1, &stats));
    EXPECT_EQ(stats.clipped_samples, 0U);
    log_r.push_back(std::log(range_m));
    log_p.push_back(std::log(mean_power(f, 0)));
  }
  // least-squares slope of log P against log R
  const double n = static_cast<double>(log_r.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < log_r.size(); ++i) {
    sx += log_r[i];
    sy += log_p[i];
    sxx += log_r[i] * log_r[i];
    sxy += log_r[i] * log_p[i];
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  EXPECT_NEAR(slope, -4.0, 0.005);
}

double power_at(double az_deg, double el_deg, const SimParams& params) {
  FrameStats stats{};
  const auto f = decode(kRadar, frame_of(one_point(point_at(4.0, az_deg * kDeg, el_deg * kDeg), 100.0), params, kRadar,
                                         vehicle_at_origin(), 1, &stats));
  EXPECT_EQ(stats.clipped_samples, 0U);  // a clipped reference would bias every ratio
  return mean_power(f, 0);
}

TEST(IfSynthesizer, EchoIsSixDbDownAtHalfTheHalfPowerBeamwidth) {
  // HPBW: each antenna (TX and RX) is 3 dB down at +-HPBW/2, so the echo is 6 dB down.
  const SimParams p = clean_params();
  const double boresight = power_at(0.0, 0.0, p);
  EXPECT_NEAR(power_at(38.0, 0.0, p) / boresight, 0.25, 0.002);
  EXPECT_NEAR(power_at(-38.0, 0.0, p) / boresight, 0.25, 0.002);
  EXPECT_NEAR(power_at(0.0, 9.5, p) / boresight, 0.25, 0.002);
  EXPECT_NEAR(power_at(0.0, -9.5, p) / boresight, 0.25, 0.002);
  // monotonic fall off boresight
  EXPECT_LT(power_at(60.0, 0.0, p), power_at(38.0, 0.0, p));
  EXPECT_LT(power_at(0.0, 15.0, p), power_at(0.0, 9.5, p));
}

TEST(IfSynthesizer, UpwardTiltMovesTheBoresight) {
  SimParams tilted = clean_params();
  tilted.mount.tilt_up_deg = 10.0;
  const double straight_boresight = power_at(0.0, 0.0, clean_params());
  EXPECT_NEAR(power_at(0.0, 10.0, tilted) / straight_boresight, 1.0, 0.01);
  // a target level with the radar is then 10 deg below boresight: more than 9.5 deg, so more than 6 dB down
  EXPECT_LT(power_at(0.0, 0.0, tilted) / straight_boresight, 0.25);
}

TEST(IfSynthesizer, TooMuchGainClipsAndTheCountMatchesTheRails) {
  // Strong target, stock geometry: measure its amplitude at gain x1 (no clipping),
  // then predict the clipped fraction at x128 for a sinusoid of 128 times that amplitude.
  const Scene scene = one_point(point_at(5.3, 0.0), 50.0);
  hal::RadarConfig low = kRadar;
  low.pga_gain_code = 0;
  FrameStats low_stats{};
  const auto low_codes = frame_of(scene, clean_params(), low, vehicle_at_origin(), 1, &low_stats);
  const double a_low = std::sqrt(mean_power(decode(low, low_codes), 0));
  ASSERT_LT(a_low * 1.1, 2047.0);
  EXPECT_EQ(low_stats.clipped_samples, 0U);

  hal::RadarConfig high = kRadar;
  high.pga_gain_code = 7;
  FrameStats high_stats{};
  const auto high_codes = frame_of(scene, clean_params(), high, vehicle_at_origin(), 1, &high_stats);
  const auto at_rails = static_cast<std::uint32_t>(
      std::count_if(high_codes.begin(), high_codes.end(), [](std::uint16_t c) { return c == 0 || c == 4095; }));
  EXPECT_EQ(high_stats.clipped_samples, at_rails);
  const double a_high = 128.0 * a_low;
  const double expected_fraction = 1.0 - 2.0 / kPi * std::asin(2047.5 / a_high);  // |a cos(phi)| > half scale
  const double fraction = static_cast<double>(at_rails) / static_cast<double>(high_codes.size());
  EXPECT_NEAR(fraction, expected_fraction, 0.03);
  EXPECT_GT(fraction, 0.5);
}

// The real IF chain saturates inside the ADC range (the public Position2Go
// recordings: flat tops at codes 12..15 and 4048..4052, nothing on the rails):
// with the default receiver a strong echo piles up there, each code counted.
TEST(IfSynthesizer, TheIfChainSaturatesOnFlatTopsInsideTheAdcRange) {
  const Scene scene = one_point(point_at(5.3, 0.0), 50.0);
  hal::RadarConfig high = kRadar;
  high.pga_gain_code = 7;
  SimParams p{};
  p.clutter.floor_enabled = false;
  FrameStats stats{};
  const auto codes = frame_of(scene, p, high, vehicle_at_origin(), 1, &stats);
  ASSERT_FALSE(codes.empty());
  std::size_t low = 0;
  std::size_t high_top = 0;
  for (const auto c : codes) {
    EXPECT_TRUE(c >= 10 && c <= 4053) << c;  // the flat tops' levels plus the ADC's noise, never a rail
    low += (c >= 11 && c <= 16) ? 1U : 0U;
    high_top += c >= 4047 ? 1U : 0U;
  }
  EXPECT_EQ(stats.clipped_samples, 0U);
  EXPECT_GT(stats.flat_top_samples, codes.size() / 10);  // the tilted beam's 10 deg off boresight: ~22 %
  // Every limited code sits near a level; a code of the steep flank may too.
  EXPECT_GE(low + high_top, stats.flat_top_samples);
  EXPECT_LE(low + high_top, stats.flat_top_samples + codes.size() / 200);
  // The TX-to-RX leakage: a very near static echo (a DC bending a little over
  // the chirp), scaled with the PGA gain; its chirp means at x16 with the DC
  // offsets and the I/Q imbalance are the recordings' unsaturated frame's
  // channel means (+45, -118, +49, +73 from mid-scale). Gone with the TX off.
  SimParams quiet = p;
  quiet.receiver.thermal_noise_enabled = false;
  quiet.receiver.leakage_range_m = 0.25;  // the calibrated profile's path
  const double real_means[4] = {45.0, -118.0, 49.0, 73.0};
  for (const bool tx : {true, false}) {
    hal::RadarConfig radar = kRadar;
    radar.tx_enabled = tx;
    const auto none = frame_of(Scene{}, quiet, radar);
    ASSERT_FALSE(none.empty());
    const std::size_t n = kRadar.samples_per_chirp;
    for (std::size_t ch = 0; ch < 4; ++ch) {
      double mean = 0.0;
      for (std::size_t i = 0; i < n; ++i) mean += static_cast<double>(none[ch * n + i]) - kMidCode;
      mean /= static_cast<double>(n);
      const double expected = tx ? real_means[ch] : quiet.receiver.dc_offset_codes[ch];
      EXPECT_NEAR(mean, expected, 1.0) << ch << (tx ? " TX on" : " TX off");
    }
    if (tx) {
      // The leakage's beat bends the chirp: a tone at f = 2 R S / c whose chirp
      // mean is the parameter, RX1 I (no imbalance on I) sample by sample.
      const double slope =
          static_cast<double>(kRadar.bandwidth_hz) / (static_cast<double>(kRadar.chirp_time_us) * 1e-6);
      const double omega =
          2.0 * kPi * 2.0 * quiet.receiver.leakage_range_m * slope / kC / static_cast<double>(kRadar.sample_rate_hz);
      std::complex<double> m{};
      for (std::size_t i = 0; i < n; ++i) m += std::polar(1.0, omega * static_cast<double>(i));
      m /= static_cast<double>(n);
      const std::complex<double> start =
          std::complex<double>{quiet.receiver.leakage_iq_codes_x16[0], quiet.receiver.leakage_iq_codes_x16[1]} / m;
      for (const std::size_t i : {std::size_t{0}, n / 2, n - 1}) {
        const double expected = kMidCode + quiet.receiver.dc_offset_codes[0] +
                                (start * std::polar(1.0, omega * static_cast<double>(i))).real();
        EXPECT_NEAR(static_cast<double>(none[i]), expected, 0.6) << "sample " << i;
      }
      EXPECT_GT(std::abs(static_cast<double>(none[0]) - static_cast<double>(none[n - 1])), 30.0) << "not a DC";
    }
  }
}

TEST(IfSynthesizer, ThermalNoiseFollowsTheNoiseFigure) {
  SimParams p = clean_params();
  p.receiver.thermal_noise_enabled = true;
  p.receiver.adc_noise_rms_codes = 0.0;
  hal::RadarConfig radar = kRadar;
  radar.pga_gain_code = 7;
  radar.tx_enabled = false;  // nothing but the receiver's noise
  const auto codes = frame_of(Scene{}, p, radar);
  // sigma per channel = chain gain * sqrt(k T0 F fs R) in volts; plus quantisation (1/12 LSB^2)
  const double k_b = 1.380649e-23;
  const double sigma_v =
      std::pow(10.0, 26.0 / 20.0) * 128.0 * std::sqrt(k_b * 290.0 * std::pow(10.0, 1.2) * kFs * 50.0);
  const double sigma_codes = std::sqrt(std::pow(sigma_v * 4096.0 / 3.3, 2.0) + 1.0 / 12.0);
  double sum = 0.0;
  double sum2 = 0.0;
  for (const auto c : codes) {
    sum += c;
    sum2 += static_cast<double>(c) * c;
  }
  const double n = static_cast<double>(codes.size());
  const double std_codes = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  EXPECT_NEAR(std_codes, sigma_codes, 0.05 * sigma_codes);
  EXPECT_NEAR(sum / n, kMidCode, 0.2);
}

TEST(IfSynthesizer, DcOffsetShiftsEachChannel) {
  SimParams p = clean_params();
  p.receiver.dc_offset_codes = {10.0, -20.0, 30.0, -40.0};
  hal::RadarConfig radar = kRadar;
  radar.tx_enabled = false;
  const auto codes = frame_of(Scene{}, p, radar);
  const std::size_t n = radar.samples_per_chirp;
  for (std::size_t ch = 0; ch < 4; ++ch) {
    EXPECT_EQ(codes[3 * 4 * n + ch * n + 7], static_cast<std::uint16_t>(kMidCode + p.receiver.dc_offset_codes[ch]));
  }
}

TEST(IfSynthesizer, IqImbalanceScalesAndSkewsQ) {
  SimParams p = clean_params();
  p.receiver.iq_gain_imbalance_db = {1.0, 0.0};
  p.receiver.iq_phase_imbalance_deg = {5.0, 0.0};
  // a whole number of cycles per chirp (8), so that I and Q have equal power over the chirp
  const double range_m = kC * (kFs / 8.0) / (2.0 * kSlope);
  const auto codes = frame_of(one_point(point_at(range_m, 0.0), 200.0), p);
  const std::size_t n = kRadar.samples_per_chirp;
  double ii = 0, qq = 0, iq = 0;
  for (std::size_t k = 0; k < kRadar.chirps_per_frame; ++k) {
    for (std::size_t s = 0; s < n; ++s) {
      const double i = codes[k * 4 * n + s] - kMidCode;
      const double q = codes[k * 4 * n + n + s] - kMidCode;
      ii += i * i;
      qq += q * q;
      iq += i * q;
    }
  }
  // Q' = g (Q cos phi + I sin phi) with I, Q in quadrature of equal power: rms ratio g,
  // normalised correlation sin(phi).
  EXPECT_NEAR(std::sqrt(qq / ii), std::pow(10.0, 1.0 / 20.0), 0.01);
  EXPECT_NEAR(iq / std::sqrt(ii * qq), std::sin(5.0 * kDeg), 0.01);
}

TEST(IfSynthesizer, SameSeedSameFramesDifferentSeedDifferentNoise) {
  Scene scene;  // every kind of object
  scene.poles.push_back({3.0, 0.5, 0.25, 2.0, 1.0, 0.0, 0.0});
  scene.people.push_back({5.0, -1.0, -0.8, 0.5, 0.3});
  scene.walls.push_back({8.0, -4.0, 8.0, 4.0, 2.5, 0.3, 0.0, 0.0});
  scene.points.push_back({{2.0, -1.0, 1.2}, {0.1, 0.0, 0.0}, 0.5});
  const SimParams p{};  // all impairments on, floor included
  IfSynthesizer a;
  IfSynthesizer b;
  IfSynthesizer c;
  ASSERT_EQ(a.configure(kRadar, p, 42), SimStatus::kOk);
  ASSERT_EQ(b.configure(kRadar, p, 42), SimStatus::kOk);
  ASSERT_EQ(c.configure(kRadar, p, 43), SimStatus::kOk);
  std::vector<std::uint16_t> fa(hal::frame_code_count(kRadar));
  auto fb = fa;
  auto fc = fa;
  FrameStats s{};
  for (int frame = 0; frame < 3; ++frame) {
    const double t = 0.05 * frame;
    ASSERT_EQ(a.synthesize(scene, vehicle_at_origin(), t, fa, s), SimStatus::kOk);
    ASSERT_EQ(b.synthesize(scene, vehicle_at_origin(), t, fb, s), SimStatus::kOk);
    ASSERT_EQ(c.synthesize(scene, vehicle_at_origin(), t, fc, s), SimStatus::kOk);
    EXPECT_EQ(fa, fb);
    std::size_t differing = 0;
    for (std::size_t i = 0; i < fa.size(); ++i) differing += fa[i] != fc[i] ? 1U : 0U;
    EXPECT_GT(differing, fa.size() / 2);  // noise of ~1 LSB rms changes most codes
  }
  // reconfiguring restarts the stream
  ASSERT_EQ(a.configure(kRadar, p, 42), SimStatus::kOk);
  ASSERT_EQ(b.configure(kRadar, p, 42), SimStatus::kOk);
  ASSERT_EQ(a.synthesize(scene, vehicle_at_origin(), 0.0, fa, s), SimStatus::kOk);
  ASSERT_EQ(b.synthesize(scene, vehicle_at_origin(), 0.0, fb, s), SimStatus::kOk);
  EXPECT_EQ(fa, fb);
}

TEST(IfSynthesizer, TransmitterOffGivesNoEcho) {
  hal::RadarConfig radar = kRadar;
  radar.tx_enabled = false;
  const auto codes = frame_of(one_point(point_at(3.0, 0.0), 100.0), clean_params(), radar);
  for (const auto c : codes) ASSERT_EQ(c, static_cast<std::uint16_t>(kMidCode));
}

TEST(IfSynthesizer, RejectsBadInputWithAStatus) {
  IfSynthesizer s;
  std::vector<std::uint16_t> out(hal::frame_code_count(kRadar));
  FrameStats st{};
  EXPECT_EQ(s.synthesize(Scene{}, vehicle_at_origin(), 0.0, out, st), SimStatus::kNotConfigured);
  hal::RadarConfig bad = kRadar;
  bad.chirps_per_frame = 3;
  EXPECT_EQ(s.configure(bad, SimParams{}, 1), SimStatus::kInvalidRadarConfig);
  SimParams bad_params{};
  bad_params.clutter.oversampling = 3;
  EXPECT_EQ(s.configure(kRadar, bad_params, 1), SimStatus::kInvalidParams);
  bad_params = SimParams{};
  bad_params.antenna.hpbw_azimuth_deg = std::nan("");
  EXPECT_EQ(s.configure(kRadar, bad_params, 1), SimStatus::kInvalidParams);
  ASSERT_EQ(s.configure(kRadar, SimParams{}, 1), SimStatus::kOk);
  std::vector<std::uint16_t> short_out(10);
  EXPECT_EQ(s.synthesize(Scene{}, vehicle_at_origin(), 0.0, short_out, st), SimStatus::kBadOutputSize);
  Scene nan_scene = one_point({std::nan(""), 0.0, 1.0});
  EXPECT_EQ(s.synthesize(nan_scene, vehicle_at_origin(), 0.0, out, st), SimStatus::kInvalidScene);
  Scene negative_pole;
  negative_pole.poles.push_back({1.0, 0.0, -0.1, 2.0, 1.0, 0.0, 0.0});
  EXPECT_EQ(s.synthesize(negative_pole, vehicle_at_origin(), 0.0, out, st), SimStatus::kInvalidScene);
  VehicleState v = vehicle_at_origin();
  v.yaw_rad = std::numeric_limits<double>::infinity();
  EXPECT_EQ(s.synthesize(Scene{}, v, 0.0, out, st), SimStatus::kInvalidScene);
}

}  // namespace
}  // namespace radavoid::sim::test

namespace radavoid::sim::test {
namespace {

TEST(IfSynthesizerBoard, Rx2PhaseOffsetAddsToTheGeometricDifference) {
  SimParams p = clean_params();
  p.receiver.rx2_phase_offset_deg = 25.0;
  const double theta = 15.0 * kDeg;
  const auto f = decode(hal::RadarConfig{}, frame_of(one_point(point_at(4.0, theta), 100.0), p));
  std::complex<double> acc{};
  for (std::size_t k = 0; k < f.chirps; ++k) {
    for (std::size_t n = 0; n < f.samples; ++n) acc += f.at(1, k, n) * std::conj(f.at(0, k, n));
  }
  const double expected = 2.0 * kPi * 0.00622 * std::sin(theta) / (kC / 24.125e9) + 25.0 * kDeg;
  EXPECT_NEAR(std::arg(acc), expected, 0.01);
}

TEST(IfSynthesizerBoard, SwappedWiringMovesTheBlocks) {
  const Scene scene = one_point(point_at(4.0, 0.3), 100.0);
  SimParams p = clean_params();
  p.receiver.dc_offset_codes = {1.0, 2.0, 3.0, 4.0};
  const auto straight = frame_of(scene, p);
  SimParams swapped = p;
  swapped.receiver.wiring_iq_swapped = true;
  swapped.receiver.wiring_rx_swapped = true;
  const auto crossed = frame_of(scene, swapped);
  const std::size_t n = hal::RadarConfig{}.samples_per_chirp;
  // RX1 I lands in the RX2 Q block, RX1 Q in RX2 I, ...; the DC offsets stay with the ADC channels
  const std::size_t moved_to[4] = {3, 2, 1, 0};
  for (std::size_t block = 0; block < 4; ++block) {
    for (std::size_t s = 0; s < n; ++s) {
      const double a = straight[block * n + s] - p.receiver.dc_offset_codes[block];
      const double b = crossed[moved_to[block] * n + s] - p.receiver.dc_offset_codes[moved_to[block]];
      ASSERT_NEAR(a, b, 1.0) << block << " " << s;
    }
  }
}

}  // namespace
}  // namespace radavoid::sim::test
