#pragma once
/// @file
/// IF synthesis: the ADC codes of one Position2Go frame for a scene.
///
/// For every scatterer (a point with a position, a velocity and an RCS) and
/// every RX antenna, chirp k (start time t_k = t_frame + k * PRT) gives
///   x_rx[n, k] = A * exp(j * (2 pi f_b n / fs + 2 pi f0 tau_k + psi_0)),
/// tau_k = (|p - p_tx| + |p - p_rx|) / c the two-way delay at t_k (so
/// R_k = c tau_k / 2 and 2 pi f0 tau_k = 4 pi R_k / lambda0), f_b = S tau_k +
/// f0 * dtau/dt (the beat frequency 2 R S / c plus the Doppler shift from the
/// range changing within the chirp), S = bandwidth / chirp time, f0 the ramp
/// start (sample 0 at the ramp start). RX1 sits d/2 to the left (+y), RX2 d/2
/// to the right, so psi_rx2 - psi_rx1 = 2 pi d sin(theta) / lambda with theta
/// positive to the left (docs/interfaces.md). Neglected, and smaller than 0.02 rad
/// for |v| < 5 m/s and R < 25 m: the quadratic phase S * dtau/dt * t^2 and
/// the residual video phase pi S tau^2.
///
/// Amplitude: radar equation P_r = P_t G^2 g_tx g_rx lambda^2 sigma /
/// ((4 pi)^3 R_tx^2 R_rx^2) (antenna pattern g, sim_params.hpp), converted to
/// volts by the receiver chain, times the PGA112 gain 2^gain_code of
/// hal::RadarConfig; RX2 may carry a calibration offset (gain, phase). The
/// TX-to-RX leakage joins them while the TX transmits: a static tone at the
/// beat of `leakage_range_m` whose chirp mean is `leakage_iq_codes_x16`
/// (scaled with the PGA gain). Then
/// per ADC channel: I/Q imbalance, thermal noise, DC offset, the mid-scale
/// bias, 12-bit quantisation and clipping at 0 / 4095, and the board's wiring
/// (I/Q or RX swapped, default straight).
///
/// Point scatterers (poles, people, point targets, specular wall returns) are
/// synthesised exactly per sample; distributed clutter cells (floor, diffuse
/// walls) are accumulated on an oversampled fast-time frequency grid and
/// turned into samples by one inverse FFT per chirp and RX (beat frequency
/// rounded to fs / (N * oversampling); carrier phase and Doppler exact).
///
/// Noise: per ADC channel and sample, sigma^2 = thermal (k T0 F fs R_ref times
/// the chain gain squared) + the ADC's own noise; each deviate is the sum of
/// two independent draws from a table of 65 536 unit normal deviates made
/// from the seed (Gaussian to about 4.5 sigma, much cheaper than a logarithm).
///
/// Deterministic: the same seed, configuration and calls give the same codes
/// on every run and every standard library (own generator, sim/rng.hpp).
/// Frames of one synthesizer share one noise stream (frame i depends on the
/// seed and on how many frames came before); the clutter's random amplitudes
/// are fixed per cell and seed (the floor does not flicker from frame to frame).

#include <complex>
#include <cstdint>
#include <span>
#include <vector>

#include "hal/radar_front_end.hpp"
#include "sim/rng.hpp"
#include "sim/scene.hpp"
#include "sim/sim_params.hpp"

namespace radavoid::hal::emulated {
class EmulatedRadarFrontEnd;
}

namespace radavoid::sim {

enum class [[nodiscard]] SimStatus : std::uint8_t{
    kOk = 0,
    kInvalidRadarConfig,  ///< hal::validate() refused the RadarConfig
    kInvalidParams,       ///< a SimParams value is out of range (negative size, NaN, zero oversampling, ...)
    kNotConfigured,       ///< synthesize() before a successful configure()
    kBadOutputSize,       ///< the output span is not frame_code_count() long
    kInvalidScene,        ///< a scene value is not finite or is negative where it must not be
    kFrontEndRefused,     ///< the emulated front end did not accept the frame (not running, size)
};

/// What one frame contained (for tests, logs and the closed-loop summary).
struct FrameStats {
  std::uint32_t clipped_samples = 0;   ///< codes at a rail (0 or 4095): the ADC saturated
  std::uint32_t flat_top_samples = 0;  ///< codes the IF chain's saturation put on a flat top (inside the range)
  std::uint32_t point_scatterers = 0;  ///< per chirp
  std::uint32_t clutter_cells = 0;     ///< per frame
  double frame_start_s = 0.0;
};

/// One scatterer at one instant, arena frame.
struct Scatterer {
  Vec3 position_m{};
  Vec3 velocity_mps{};
  double rcs_m2 = 0.0;
  double phase_rad = 0.0;  ///< extra phase of the reflection (random for clutter)
  std::int32_t pole = -1;  ///< index of the pole it belongs to (it never hides itself), or -1
  std::int32_t wall = -1;  ///< index of the wall it belongs to, or -1
};

class IfSynthesizer {
 public:
  /// Checks and stores the configuration; resets the noise stream to `seed`.
  SimStatus configure(const hal::RadarConfig& radar, const SimParams& params, std::uint64_t seed);

  /// Writes the codes of the frame starting at `frame_start_s` (arena time)
  /// with the vehicle in `vehicle` at that instant, in the layout of
  /// hal/radar_front_end.hpp. `out` must hold frame_code_count() codes.
  SimStatus synthesize(const Scene& scene, const VehicleState& vehicle, double frame_start_s,
                       std::span<std::uint16_t> out, FrameStats& stats);

  /// Synthesises the frame and hands it to the emulated front end,
  /// timestamped in microseconds. The synthesizer first adopts the front
  /// end's current RadarConfig (what the firmware asked for: geometry, timing,
  /// PGA gain, TX on/off), keeping its noise stream. kFrontEndRefused when the
  /// front end is not running; kInvalidScene for a negative or NaN time.
  SimStatus deliver_frame(const Scene& scene, const VehicleState& vehicle, double frame_start_s,
                          hal::emulated::EmulatedRadarFrontEnd& front_end, FrameStats& stats);

  /// The codes the last successful deliver_frame() handed to the front end
  /// (what a frame recording writes, so that recording never changes the run).
  [[nodiscard]] std::span<const std::uint16_t> last_frame() const noexcept { return frame_; }

  /// Frame start to frame start, from the RadarConfig.
  [[nodiscard]] double frame_period_s() const noexcept;
  [[nodiscard]] const hal::RadarConfig& radar_config() const noexcept { return radar_; }
  [[nodiscard]] const SimParams& params() const noexcept { return params_; }

  // --- building blocks, public for tests ---
  /// One-way antenna power gain (linear, 1 at boresight) for a unit direction in the radar frame.
  [[nodiscard]] double antenna_gain(const Vec3& direction_radar) const noexcept;
  /// The scatterers of the scene at time t (arena frame) seen from a radar at
  /// `radar_position_m`: points that are synthesised exactly. Without those
  /// hidden behind a pole or a wall (SimParams::occlusion_enabled).
  void point_scatterers(const Scene& scene, double t_s, const Vec3& radar_position_m,
                        std::vector<Scatterer>& out) const;
  /// Distributed clutter cells near the radar (arena frame), static or moving
  /// with their wall; hidden ones removed as for point_scatterers().
  void clutter_cells(const Scene& scene, double t_s, const Vec3& radar_position_m, double radar_yaw_rad,
                     std::vector<Scatterer>& out) const;

 private:
  struct RadarPose {
    Vec3 position_m;
    Vec3 velocity_mps;
    Vec3 axis_x;  ///< radar axes in the arena frame
    Vec3 axis_y;
    Vec3 axis_z;
    double yaw_rad;
  };
  [[nodiscard]] RadarPose radar_pose(const VehicleState& vehicle, double dt_s) const noexcept;
  /// Amplitude [ADC codes, peak per channel], delay [s], delay rate [s/s] of
  /// one scatterer at both RX antennas (index 0 = RX1). The pattern is taken
  /// in the direction from the TX antenna for both (the antennas are 3 mm apart).
  struct EchoPair {
    double amplitude_codes[2];
    double tau_s[2];
    double tau_rate[2];
  };
  [[nodiscard]] bool echo(const RadarPose& pose, const Scatterer& s, EchoPair& out) const noexcept;
  SimStatus apply_radar_config(const hal::RadarConfig& radar);
  /// Removes the scatterers whose line of sight to the radar crosses a pole or a wall (below its top).
  void remove_occluded(const Scene& scene, double t_s, const Vec3& radar_position_m, std::vector<Scatterer>& v) const;
  void inverse_fft(std::complex<double>* data) const noexcept;

  hal::RadarConfig radar_{};
  SimParams params_{};
  bool configured_ = false;
  std::uint64_t seed_ = 0;
  Rng rng_{0};
  // derived
  double slope_hz_per_s_ = 0.0;
  double f0_hz_ = 0.0;
  double lambda_center_m_ = 0.0;
  double fs_hz_ = 0.0;
  double codes_per_sqrt_watt_ = 0.0;  ///< sqrt(2 R_ref) * chain gain * codes per volt
  double noise_sigma_codes_ = 0.0;
  double noise_scale_ = 0.0;                             ///< per table entry: sigma / sqrt(2)
  double flat_top_noise_scale_ = 0.0;                    ///< the ADC's noise alone, per table entry
  std::array<std::complex<double>, 2> leakage_start_{};  ///< TX-to-RX leakage per RX at sample 0, this gain
  std::complex<double> leakage_step_{1.0, 0.0};          ///< its sample-to-sample rotation
  static constexpr std::uint64_t kNoiseMask = 0xFFFFU;   ///< 65 536 table entries
  std::vector<double> noise_table_;
  double tx_power_w_ = 0.0;
  double peak_gain_ = 0.0;
  std::complex<double> rx2_factor_{1.0, 0.0};
  double sidelobe_floor_ = 0.0;  ///< linear, one-way
  double back_floor_ = 0.0;
  double pattern_k_az_ = 0.0;  ///< 4 ln2 / HPBW_az^2 [1/deg^2]
  double pattern_k_el_ = 0.0;
  double codes_per_volt_ = 0.0;
  // scratch (reused: no allocation per frame once warm)
  std::vector<Scatterer> points_;
  std::vector<Scatterer> cells_;
  std::vector<std::complex<double>> signal_;    ///< [rx][n] of one chirp
  std::vector<std::complex<double>> spectrum_;  ///< [rx][m] oversampled clutter grid
  std::vector<std::complex<double>> twiddles_;
  std::vector<std::uint32_t> bit_reverse_;
  struct CellEcho {
    std::complex<double> value;  ///< at chirp 0
    std::complex<double> step;   ///< chirp-to-chirp rotation
    std::uint32_t bin;
  };
  std::vector<CellEcho> cell_echoes_;  ///< [cell][rx]
  std::vector<std::uint16_t> frame_;   ///< deliver_frame()'s buffer
};

}  // namespace radavoid::sim
