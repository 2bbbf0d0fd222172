#pragma once
// Shared helpers of the simulator tests: a clean receiver (no noise, no DC,
// no I/Q imbalance, no floor, untilted radar at the vehicle's reference point)
// and decoding of the frame layout into complex samples. The physics the
// tests compare against is computed in the tests themselves.

#include <cmath>
#include <complex>
#include <cstdint>
#include <numbers>
#include <vector>

#include "hal/radar_front_end.hpp"
#include "sim/if_synthesizer.hpp"

namespace radavoid::sim::test {

inline constexpr double kC = 299'792'458.0;
inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDeg = std::numbers::pi / 180.0;
/// Mid-scale: the IF bias 1.65 V of a 3.3 V, 12-bit ADC (4096 steps).
inline constexpr double kMidCode = 1.65 / 3.3 * 4096.0;

inline SimParams clean_params() {
  SimParams p{};
  p.receiver.thermal_noise_enabled = false;
  p.receiver.dc_offset_codes = {0.0, 0.0, 0.0, 0.0};
  p.receiver.leakage_iq_codes_x16 = {0.0, 0.0, 0.0, 0.0};
  p.receiver.if_noise_rms_codes_x16 = 0.0;
  p.receiver.saturation_low_codes = 0.0;  // the rails only
  p.receiver.saturation_high_codes = 4095.0;
  p.receiver.iq_gain_imbalance_db = {0.0, 0.0};
  p.receiver.iq_phase_imbalance_deg = {0.0, 0.0};
  p.clutter.floor_enabled = false;
  p.mount.tilt_up_deg = 0.0;
  p.mount.forward_offset_m = 0.0;
  p.mount.up_offset_m = 0.0;
  return p;
}

/// Vehicle (and radar) at (0, 0, 1 m), looking along +x.
inline VehicleState vehicle_at_origin() {
  VehicleState v{};
  v.position_m = {0.0, 0.0, 1.0};
  return v;
}

/// A point at range r, azimuth az (left positive), elevation el from (0, 0, 1).
inline Vec3 point_at(double range_m, double az_rad, double el_rad = 0.0) {
  return {range_m * std::cos(el_rad) * std::cos(az_rad), range_m * std::cos(el_rad) * std::sin(az_rad),
          1.0 + range_m * std::sin(el_rad)};
}

/// Complex samples of one frame: x[rx][chirp][n] = (I - mid) + j (Q - mid).
struct ComplexFrame {
  std::size_t chirps = 0;
  std::size_t samples = 0;
  std::vector<std::complex<double>> data;  // [rx][chirp][n]
  std::complex<double> at(std::size_t rx, std::size_t k, std::size_t n) const {
    return data[(rx * chirps + k) * samples + n];
  }
};

inline ComplexFrame decode(const hal::RadarConfig& c, const std::vector<std::uint16_t>& codes) {
  ComplexFrame f;
  f.chirps = c.chirps_per_frame;
  f.samples = c.samples_per_chirp;
  f.data.resize(2 * f.chirps * f.samples);
  for (std::size_t rx = 0; rx < 2; ++rx) {
    for (std::size_t k = 0; k < f.chirps; ++k) {
      for (std::size_t n = 0; n < f.samples; ++n) {
        const std::size_t base = k * 4 * f.samples + 2 * rx * f.samples;
        f.data[(rx * f.chirps + k) * f.samples + n] = {static_cast<double>(codes[base + n]) - kMidCode,
                                                       static_cast<double>(codes[base + f.samples + n]) - kMidCode};
      }
    }
  }
  return f;
}

/// Mean frequency of chirp k by the phase increments (Kay's estimator), Hz.
inline double tone_frequency_hz(const ComplexFrame& f, std::size_t rx, std::size_t k, double fs_hz) {
  std::complex<double> acc{};
  for (std::size_t n = 0; n + 1 < f.samples; ++n) acc += f.at(rx, k, n + 1) * std::conj(f.at(rx, k, n));
  return std::arg(acc) / (2.0 * kPi) * fs_hz;
}

/// Complex amplitude of chirp k at frequency f (correlation with the tone).
inline std::complex<double> tone_phasor(const ComplexFrame& f, std::size_t rx, std::size_t k, double freq_hz,
                                        double fs_hz) {
  std::complex<double> acc{};
  for (std::size_t n = 0; n < f.samples; ++n) {
    acc += f.at(rx, k, n) * std::polar(1.0, -2.0 * kPi * freq_hz * static_cast<double>(n) / fs_hz);
  }
  return acc / static_cast<double>(f.samples);
}

/// Mean power |x|^2 over the whole frame of one RX.
inline double mean_power(const ComplexFrame& f, std::size_t rx) {
  double p = 0.0;
  for (std::size_t k = 0; k < f.chirps; ++k) {
    for (std::size_t n = 0; n < f.samples; ++n) p += std::norm(f.at(rx, k, n));
  }
  return p / static_cast<double>(f.chirps * f.samples);
}

/// One frame of `scene` with a fresh synthesizer.
inline std::vector<std::uint16_t> frame_of(const Scene& scene, const SimParams& params,
                                           const hal::RadarConfig& radar = {},
                                           const VehicleState& vehicle = vehicle_at_origin(), std::uint64_t seed = 1,
                                           FrameStats* stats_out = nullptr) {
  IfSynthesizer synth;
  std::vector<std::uint16_t> codes(hal::frame_code_count(radar));
  FrameStats stats{};
  if (synth.configure(radar, params, seed) != SimStatus::kOk ||
      synth.synthesize(scene, vehicle, 0.0, codes, stats) != SimStatus::kOk) {
    codes.clear();
  }
  if (stats_out != nullptr) *stats_out = stats;
  return codes;
}

inline Scene one_point(Vec3 position_m, double rcs_m2 = 1.0, Vec3 velocity_mps = {}) {
  Scene s;
  s.points.push_back({position_m, velocity_mps, rcs_m2});
  return s;
}

}  // namespace radavoid::sim::test
