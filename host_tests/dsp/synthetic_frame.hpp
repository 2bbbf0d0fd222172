#pragma once
// Synthetic raw frames from docs/interfaces.md's signal convention, computed in
// double precision independently of the detector:
//   x_rx[n, k] = A exp(j (2 pi f_b n / fs + 4 pi R_k / lambda + psi_rx)),
//   f_b = 2 R S / c, R_k = R + v k PRT, psi_rx2 - psi_rx1 = 2 pi d sin(theta) / lambda,
// plus complex white Gaussian noise, quantised to 12-bit codes around 2048.
#include <cmath>
#include <complex>
#include <cstdint>
#include <random>
#include <vector>

#include "dsp/detector.hpp"

namespace synth {

struct Target {
  double range_m = 5.0;
  double bearing_rad = 0.0;
  double velocity_mps = 0.0;
  double amplitude_lsb = 100.0;  ///< per I/Q component peak (complex amplitude)
};

struct Scene {
  std::vector<Target> targets;
  double noise_sigma_lsb = 0.0;  ///< complex noise: E|n|^2 = sigma^2 (sigma^2/2 per component)
  double dc_i = 2048.0;
  double dc_q = 2048.0;
  bool swap_iq = false;  ///< the board wires Q into the I buffer
  bool swap_rx = false;  ///< the board's second block is RX1
};

inline double wavelength_m(const radavoid::dsp::DetectorConfig& c) {
  return 299792458.0 / (static_cast<double>(c.start_frequency_hz) + 0.5 * c.bandwidth_hz);
}

inline std::vector<std::uint16_t> make_frame(const radavoid::dsp::DetectorConfig& c, const Scene& scene,
                                             std::mt19937& rng) {
  const std::size_t n = c.samples_per_chirp;
  const std::size_t m = c.chirps_per_frame;
  std::vector<std::uint16_t> codes(m * n * 4);
  const double lambda = wavelength_m(c);
  const double slope = c.bandwidth_hz / (c.chirp_time_us * 1e-6);
  const double fs = c.sample_rate_hz;
  const double prt = c.chirp_repetition_us * 1e-6;
  std::normal_distribution<double> g(0.0, scene.noise_sigma_lsb / std::sqrt(2.0));
  for (std::size_t k = 0; k < m; ++k) {
    for (std::size_t rx = 0; rx < 2; ++rx) {
      for (std::size_t s = 0; s < n; ++s) {
        std::complex<double> x{};
        for (const Target& t : scene.targets) {
          const double fb = 2.0 * t.range_m * slope / 299792458.0;
          const double rk = t.range_m + t.velocity_mps * static_cast<double>(k) * prt;
          const double psi = rx == 1 ? 2.0 * M_PI * c.rx_spacing_m * std::sin(t.bearing_rad) / lambda : 0.0;
          const double ph = 2.0 * M_PI * fb * static_cast<double>(s) / fs + 4.0 * M_PI * rk / lambda + psi;
          x += t.amplitude_lsb * std::complex<double>(std::cos(ph), std::sin(ph));
        }
        double i = scene.dc_i + x.real() + g(rng);
        double q = scene.dc_q + x.imag() + g(rng);
        if (scene.swap_iq) std::swap(i, q);
        auto code = [](double v) {
          const long r = std::lround(v);
          return static_cast<std::uint16_t>(r < 0 ? 0 : (r > 4095 ? 4095 : r));
        };
        const std::size_t block = scene.swap_rx ? 1 - rx : rx;
        codes[k * n * 4 + (2 * block + 0) * n + s] = code(i);
        codes[k * n * 4 + (2 * block + 1) * n + s] = code(q);
      }
    }
  }
  return codes;
}

inline radavoid::dsp::FrameView view(const radavoid::dsp::DetectorConfig& c, const std::vector<std::uint16_t>& codes,
                                     std::uint32_t seq = 0) {
  return {codes, c.chirps_per_frame, c.samples_per_chirp, seq, 1000ULL * seq};
}

// A detector with its own workspace.
struct Rig {
  radavoid::dsp::Detector detector;
  std::vector<std::uint32_t> samples;
  std::vector<float> cells;
  radavoid::dsp::DetectorStatus init(const radavoid::dsp::DetectorConfig& c) {
    samples.assign(radavoid::dsp::required_sample_words(c), 0U);
    cells.assign(radavoid::dsp::required_cells(c), 0.0F);
    return detector.init(c, {samples, cells});
  }
};

}  // namespace synth
