#include "sim/if_synthesizer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hal/emulated/emulated_radar_front_end.hpp"

namespace radavoid::sim {
namespace {

constexpr double kC_mps = 299'792'458.0;
constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kBoltzmann_j_per_k = 1.380649e-23;
constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kMinRange_m = 0.05;  ///< closer than this is inside the radar: no echo
/// Clutter cells whose echo is below this are dropped (their summed power stays far below the quantisation noise).
constexpr double kNegligible_codes = 1e-3;
constexpr double kFourPiCubed = 4.0 * kPi * 4.0 * kPi * 4.0 * kPi;

[[nodiscard]] double db_to_power(double db) noexcept {
  return std::pow(10.0, db / 10.0);
}
[[nodiscard]] double db_to_amplitude(double db) noexcept {
  return std::pow(10.0, db / 20.0);
}
[[nodiscard]] bool finite(double v) noexcept {
  return std::isfinite(v);
}
[[nodiscard]] bool finite(const Vec3& v) noexcept {
  return finite(v.x) && finite(v.y) && finite(v.z);
}

// Rotations of a vector about the arena axes (right-handed, counter-clockwise positive).
[[nodiscard]] Vec3 rot_x(Vec3 v, double a) noexcept {
  const double c = std::cos(a);
  const double s = std::sin(a);
  return {v.x, c * v.y - s * v.z, s * v.y + c * v.z};
}
[[nodiscard]] Vec3 rot_y(Vec3 v, double a) noexcept {
  const double c = std::cos(a);
  const double s = std::sin(a);
  return {c * v.x + s * v.z, v.y, -s * v.x + c * v.z};
}
[[nodiscard]] Vec3 rot_z(Vec3 v, double a) noexcept {
  const double c = std::cos(a);
  const double s = std::sin(a);
  return {c * v.x - s * v.y, s * v.x + c * v.y, v.z};
}

/// Body vector to arena: yaw, then pitch (nose up = rotation by -pitch about y), then roll.
[[nodiscard]] Vec3 body_to_arena(Vec3 v, double yaw, double pitch, double roll) noexcept {
  return rot_z(rot_y(rot_x(v, roll), -pitch), yaw);
}

/// Complex product without the C99 Annex G NaN recovery (no call to __muldc3): our values are finite.
[[nodiscard]] inline std::complex<double> cmul(std::complex<double> a, std::complex<double> b) noexcept {
  return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}

/// 2 pi frac(f * t): the phase of f * t cycles, reduced to [0, 2 pi) (cheaper than fmod).
[[nodiscard]] inline double cycles_to_phase(double cycles) noexcept {
  return kTwoPi * (cycles - std::floor(cycles));
}

[[nodiscard]] bool is_power_of_two(std::uint32_t v) noexcept {
  return v != 0 && (v & (v - 1U)) == 0;
}

/// Exponentially distributed (mean 1) power and uniform phase: a Rayleigh clutter cell.
struct CellDraw {
  double power;
  double phase_rad;
  double jitter_a;
  double jitter_b;
};
[[nodiscard]] CellDraw draw_cell(std::uint64_t seed, std::uint64_t a, std::uint64_t b) noexcept {
  std::uint64_t s = hash3(seed, a, b);
  const double u1 = to_unit(splitmix64(s));
  const double u2 = to_unit(splitmix64(s));
  const double u3 = to_unit(splitmix64(s));
  const double u4 = to_unit(splitmix64(s));
  return {-std::log(1.0 - u1), kTwoPi * u2, u3 - 0.5, u4 - 0.5};
}

[[nodiscard]] bool params_valid(const SimParams& p) noexcept {
  const auto& m = p.mount;
  const auto& a = p.antenna;
  const auto& r = p.receiver;
  const auto& c = p.clutter;
  const auto& h = p.person;
  const double values[] = {m.forward_offset_m,
                           m.up_offset_m,
                           m.tilt_up_deg,
                           m.rx_spacing_m,
                           a.hpbw_azimuth_deg,
                           a.hpbw_elevation_deg,
                           a.peak_gain_dbi,
                           a.sidelobe_floor_db,
                           a.back_floor_db,
                           r.tx_power_dbm,
                           r.conversion_gain_db,
                           r.baseband_gain_db,
                           r.noise_figure_db,
                           r.noise_temperature_k,
                           r.reference_impedance_ohm,
                           r.adc_reference_v,
                           r.if_bias_v,
                           r.adc_noise_rms_codes,
                           r.if_noise_rms_codes_x16,
                           r.saturation_low_codes,
                           r.saturation_high_codes,
                           c.floor_gamma_db,
                           c.floor_cell_m,
                           c.floor_max_range_m,
                           c.wall_gamma_db,
                           c.wall_cell_m,
                           c.wall_max_range_m,
                           h.torso_rcs_m2,
                           h.head_rcs_m2,
                           h.arm_rcs_m2,
                           h.leg_rcs_m2,
                           h.height_m,
                           h.stride_frequency_hz,
                           h.nominal_speed_mps,
                           h.leg_swing_deg,
                           h.arm_swing_deg,
                           p.pole_point_spacing_up_m,
                           p.pole_diffuse_fraction};
  for (double v : values) {
    if (!finite(v)) return false;
  }
  if (!finite(r.rx2_phase_offset_deg) || !finite(r.rx2_gain_offset_db) || std::abs(r.rx2_gain_offset_db) > 20.0) {
    return false;
  }
  for (double v : r.dc_offset_codes) {
    if (!finite(v)) return false;
  }
  for (double v : r.leakage_iq_codes_x16) {
    if (!finite(v) || std::abs(v) > 4096.0) return false;
  }
  if (!finite(r.leakage_range_m) || r.leakage_range_m < 0.0 || r.leakage_range_m > 0.3) return false;
  if (r.if_noise_rms_codes_x16 < 0.0 || r.saturation_low_codes < 0.0 ||
      r.saturation_high_codes > static_cast<double>(hal::kAdcMaxCode) ||
      !(r.saturation_low_codes < r.saturation_high_codes)) {
    return false;
  }
  for (std::size_t i = 0; i < 2; ++i) {
    if (!finite(r.iq_gain_imbalance_db[i]) || !finite(r.iq_phase_imbalance_deg[i])) return false;
    if (std::abs(r.iq_phase_imbalance_deg[i]) > 45.0 || std::abs(r.iq_gain_imbalance_db[i]) > 6.0) return false;
  }
  if (m.rx_spacing_m <= 0.0 || m.rx_spacing_m > 0.1 || std::abs(m.tilt_up_deg) > 90.0) return false;
  if (a.hpbw_azimuth_deg <= 0.0 || a.hpbw_azimuth_deg > 360.0 || a.hpbw_elevation_deg <= 0.0 ||
      a.hpbw_elevation_deg > 180.0 || a.sidelobe_floor_db > 0.0 || a.back_floor_db > 0.0) {
    return false;
  }
  if (r.noise_temperature_k < 0.0 || r.reference_impedance_ohm <= 0.0 || r.adc_reference_v <= 0.0 ||
      r.if_bias_v < 0.0 || r.if_bias_v > r.adc_reference_v || r.adc_noise_rms_codes < 0.0) {
    return false;
  }
  if (c.floor_cell_m < 0.05 || c.wall_cell_m < 0.05 || c.floor_max_range_m < 0.0 || c.wall_max_range_m < 0.0 ||
      c.floor_max_range_m / c.floor_cell_m > 2000.0 || c.wall_max_range_m / c.wall_cell_m > 2000.0) {
    return false;
  }
  if (!is_power_of_two(c.oversampling) || c.oversampling > 64) return false;
  if (h.torso_rcs_m2 < 0.0 || h.head_rcs_m2 < 0.0 || h.arm_rcs_m2 < 0.0 || h.leg_rcs_m2 < 0.0 || h.height_m <= 0.0 ||
      h.stride_frequency_hz < 0.0 || h.nominal_speed_mps <= 0.0) {
    return false;
  }
  if (p.pole_points_around < 1 || p.pole_points_around > kMaxPolePointsAround || p.pole_points_up < 1 ||
      p.pole_points_up > kMaxPolePointsUp || p.pole_point_spacing_up_m < 0.0 || p.pole_diffuse_fraction < 0.0 ||
      p.pole_diffuse_fraction > 1.0) {
    return false;
  }
  return true;
}

[[nodiscard]] bool scene_valid(const Scene& scene) noexcept {
  for (const auto& p : scene.poles) {
    if (!finite(p.x_m) || !finite(p.y_m) || !finite(p.radius_m) || !finite(p.height_m) || !finite(p.rcs_m2) ||
        !finite(p.vx_mps) || !finite(p.vy_mps) || p.radius_m < 0.0 || p.height_m <= 0.0 || p.rcs_m2 < 0.0) {
      return false;
    }
  }
  for (const auto& h : scene.people) {
    if (!finite(h.x_m) || !finite(h.y_m) || !finite(h.vx_mps) || !finite(h.vy_mps) || !finite(h.gait_phase_rad)) {
      return false;
    }
  }
  for (const auto& w : scene.walls) {
    if (!finite(w.x0_m) || !finite(w.y0_m) || !finite(w.x1_m) || !finite(w.y1_m) || !finite(w.height_m) ||
        !finite(w.reflection_coefficient) || !finite(w.vx_mps) || !finite(w.vy_mps) || w.height_m <= 0.0 ||
        w.reflection_coefficient < 0.0 || w.reflection_coefficient > 1.0) {
      return false;
    }
  }
  for (const auto& t : scene.points) {
    if (!finite(t.position_m) || !finite(t.velocity_mps) || !finite(t.rcs_m2) || t.rcs_m2 < 0.0) return false;
  }
  return true;
}

[[nodiscard]] bool vehicle_valid(const VehicleState& v) noexcept {
  return finite(v.position_m) && finite(v.velocity_mps) && finite(v.yaw_rad) && finite(v.pitch_rad) &&
         finite(v.roll_rad) && finite(v.yaw_rate_radps);
}

[[nodiscard]] bool same_radar_config(const hal::RadarConfig& a, const hal::RadarConfig& b) noexcept {
  return a.chirps_per_frame == b.chirps_per_frame && a.samples_per_chirp == b.samples_per_chirp &&
         a.sample_rate_hz == b.sample_rate_hz && a.chirp_time_us == b.chirp_time_us &&
         a.chirp_repetition_us == b.chirp_repetition_us && a.frame_period_ms == b.frame_period_ms &&
         a.start_frequency_hz == b.start_frequency_hz && a.bandwidth_hz == b.bandwidth_hz &&
         a.pga_gain_code == b.pga_gain_code && a.tx_enabled == b.tx_enabled;
}

}  // namespace

SimStatus IfSynthesizer::configure(const hal::RadarConfig& radar, const SimParams& params, std::uint64_t seed) {
  if (hal::validate(radar) != hal::RadarStatus::kOk) return SimStatus::kInvalidRadarConfig;
  if (!params_valid(params)) return SimStatus::kInvalidParams;
  params_ = params;
  seed_ = seed;
  rng_.reseed(seed);
  // Gaussian table (own stream of the seed): noise samples are sums of two independent entries
  Rng table_rng(seed ^ 0x6E6F697365ULL);
  noise_table_.resize(kNoiseMask + 1U);
  double mean = 0.0;
  for (auto& v : noise_table_) {
    v = table_rng.gaussian();
    mean += v;
  }
  mean /= static_cast<double>(noise_table_.size());
  double var = 0.0;
  for (auto& v : noise_table_) {
    v -= mean;
    var += v * v;
  }
  const double inv_std = 1.0 / std::sqrt(var / static_cast<double>(noise_table_.size()));
  for (auto& v : noise_table_) v *= inv_std;
  return apply_radar_config(radar);
}

SimStatus IfSynthesizer::apply_radar_config(const hal::RadarConfig& radar) {
  if (hal::validate(radar) != hal::RadarStatus::kOk) return SimStatus::kInvalidRadarConfig;
  radar_ = radar;
  const auto& r = params_.receiver;
  fs_hz_ = static_cast<double>(radar.sample_rate_hz);
  slope_hz_per_s_ = static_cast<double>(radar.bandwidth_hz) / (static_cast<double>(radar.chirp_time_us) * 1e-6);
  f0_hz_ = static_cast<double>(radar.start_frequency_hz);
  lambda_center_m_ = kC_mps / (f0_hz_ + 0.5 * static_cast<double>(radar.bandwidth_hz));
  const double pga_gain = std::ldexp(1.0, radar.pga_gain_code);
  const double chain_gain = db_to_amplitude(r.conversion_gain_db + r.baseband_gain_db) * pga_gain;
  codes_per_volt_ = 4096.0 / r.adc_reference_v;
  codes_per_sqrt_watt_ = std::sqrt(2.0 * r.reference_impedance_ohm) * chain_gain * codes_per_volt_;  // in codes
  const double thermal_sigma_codes =
      r.thermal_noise_enabled ? chain_gain * codes_per_volt_ *
                                    std::sqrt(kBoltzmann_j_per_k * r.noise_temperature_k *
                                              db_to_power(r.noise_figure_db) * fs_hz_ * r.reference_impedance_ohm)
                              : 0.0;
  const double adc_sigma_codes = r.thermal_noise_enabled ? r.adc_noise_rms_codes : 0.0;
  const double if_sigma_codes = r.thermal_noise_enabled ? r.if_noise_rms_codes_x16 * pga_gain / 16.0 : 0.0;
  noise_sigma_codes_ = std::sqrt(thermal_sigma_codes * thermal_sigma_codes + adc_sigma_codes * adc_sigma_codes +
                                 if_sigma_codes * if_sigma_codes);
  noise_scale_ = noise_sigma_codes_ * std::numbers::sqrt2 / 2.0;        // the sum of two unit normals has variance 2
  flat_top_noise_scale_ = adc_sigma_codes * std::numbers::sqrt2 / 2.0;  // on a flat top only the ADC's own noise
  // The leakage: a tone at the beat of its path, its chirp mean as given.
  const std::size_t n_leak = radar.samples_per_chirp;
  const double leak_omega = kTwoPi * slope_hz_per_s_ * 2.0 * r.leakage_range_m / kC_mps / fs_hz_;
  leakage_step_ = std::polar(1.0, leak_omega);
  std::complex<double> chirp_mean{};
  {
    std::complex<double> z{1.0, 0.0};
    for (std::size_t n = 0; n < n_leak; ++n) {
      chirp_mean += z;
      z = cmul(z, leakage_step_);
    }
    chirp_mean /= static_cast<double>(n_leak);
  }
  for (std::size_t rx = 0; rx < 2; ++rx) {
    const std::complex<double> mean{r.leakage_iq_codes_x16[2 * rx] * pga_gain / 16.0,
                                    r.leakage_iq_codes_x16[2 * rx + 1] * pga_gain / 16.0};
    leakage_start_[rx] = mean / chirp_mean;  // |chirp_mean| > 0.75 for a path up to 0.3 m
  }
  tx_power_w_ = 1e-3 * db_to_power(r.tx_power_dbm);
  peak_gain_ = db_to_power(params_.antenna.peak_gain_dbi);
  rx2_factor_ = std::polar(db_to_amplitude(r.rx2_gain_offset_db), r.rx2_phase_offset_deg * kDegToRad);
  const auto& ant = params_.antenna;
  sidelobe_floor_ = db_to_power(ant.sidelobe_floor_db);
  back_floor_ = db_to_power(ant.back_floor_db);
  pattern_k_az_ = 4.0 * std::numbers::ln2 / (ant.hpbw_azimuth_deg * ant.hpbw_azimuth_deg);
  pattern_k_el_ = 4.0 * std::numbers::ln2 / (ant.hpbw_elevation_deg * ant.hpbw_elevation_deg);

  const std::size_t n = radar.samples_per_chirp;
  const std::size_t m = n * params_.clutter.oversampling;
  signal_.assign(2 * n, {});
  spectrum_.assign(2 * m, {});
  twiddles_.resize(m / 2);
  for (std::size_t i = 0; i < m / 2; ++i) {
    const double a = kTwoPi * static_cast<double>(i) / static_cast<double>(m);
    twiddles_[i] = {std::cos(a), std::sin(a)};  // e^{+j}: inverse transform
  }
  bit_reverse_.resize(m);
  unsigned bits = 0;
  while ((std::size_t{1} << bits) < m) ++bits;
  for (std::size_t i = 0; i < m; ++i) {
    std::uint32_t rev = 0;
    for (unsigned b = 0; b < bits; ++b) {
      if ((i >> b) & 1U) rev |= 1U << (bits - 1U - b);
    }
    bit_reverse_[i] = rev;
  }
  frame_.assign(hal::frame_code_count(radar), 0);
  configured_ = true;
  return SimStatus::kOk;
}

double IfSynthesizer::frame_period_s() const noexcept {
  return static_cast<double>(radar_.frame_period_ms) * 1e-3;
}

double IfSynthesizer::antenna_gain(const Vec3& u) const noexcept {
  if (u.x <= 0.0) return back_floor_;
  const double az_deg = std::atan2(u.y, u.x) * (1.0 / kDegToRad);
  const double el_deg = std::atan2(u.z, std::sqrt(u.x * u.x + u.y * u.y)) * (1.0 / kDegToRad);
  const double g = std::exp(-(pattern_k_az_ * az_deg * az_deg + pattern_k_el_ * el_deg * el_deg));
  return std::max(g, sidelobe_floor_);
}

IfSynthesizer::RadarPose IfSynthesizer::radar_pose(const VehicleState& v, double dt_s) const noexcept {
  const double yaw = v.yaw_rad + v.yaw_rate_radps * dt_s;
  const double tilt = params_.mount.tilt_up_deg * kDegToRad;
  const Vec3 offset_body{params_.mount.forward_offset_m, 0.0, params_.mount.up_offset_m};
  const Vec3 offset = body_to_arena(offset_body, yaw, v.pitch_rad, v.roll_rad);
  RadarPose p{};
  p.position_m = v.position_m + dt_s * v.velocity_mps + offset;
  // velocity of the mount point: translation plus the yaw rate's lever arm
  p.velocity_mps = v.velocity_mps + Vec3{-v.yaw_rate_radps * offset.y, v.yaw_rate_radps * offset.x, 0.0};
  p.axis_x = body_to_arena({std::cos(tilt), 0.0, std::sin(tilt)}, yaw, v.pitch_rad, v.roll_rad);
  p.axis_y = body_to_arena({0.0, 1.0, 0.0}, yaw, v.pitch_rad, v.roll_rad);
  p.axis_z = body_to_arena({-std::sin(tilt), 0.0, std::cos(tilt)}, yaw, v.pitch_rad, v.roll_rad);
  p.yaw_rad = yaw;
  return p;
}

bool IfSynthesizer::echo(const RadarPose& pose, const Scatterer& s, EchoPair& out) const noexcept {
  const Vec3 to_tx = s.position_m - pose.position_m;
  const double r_tx = norm(to_tx);
  if (r_tx < kMinRange_m) return false;
  const Vec3 u_tx = (1.0 / r_tx) * to_tx;
  const Vec3 rel_v = s.velocity_mps - pose.velocity_mps;
  const double g = antenna_gain({dot(u_tx, pose.axis_x), dot(u_tx, pose.axis_y), dot(u_tx, pose.axis_z)});
  const double common = tx_power_w_ * peak_gain_ * peak_gain_ * g * g * lambda_center_m_ * lambda_center_m_ * s.rcs_m2 /
                        (kFourPiCubed * r_tx * r_tx);
  const double half_spacing_m = 0.5 * params_.mount.rx_spacing_m;
  const double rx_offsets_m[2] = {half_spacing_m, -half_spacing_m};  // RX1 left (+y), RX2 right
  const double tx_rate = dot(u_tx, rel_v);
  for (std::size_t rx = 0; rx < 2; ++rx) {
    const Vec3 to_rx = to_tx - rx_offsets_m[rx] * pose.axis_y;
    const double r_rx = norm(to_rx);
    if (r_rx < kMinRange_m) return false;
    out.amplitude_codes[rx] = codes_per_sqrt_watt_ * std::sqrt(common / (r_rx * r_rx));
    out.tau_s[rx] = (r_tx + r_rx) / kC_mps;
    out.tau_rate[rx] = (tx_rate + dot(to_rx, rel_v) / r_rx) / kC_mps;
  }
  return true;
}

void IfSynthesizer::point_scatterers(const Scene& scene, double t_s, const Vec3& radar_position_m,
                                     std::vector<Scatterer>& out) const {
  out.clear();
  for (const auto& p : scene.points) {
    out.push_back({p.position_m + t_s * p.velocity_mps, p.velocity_mps, p.rcs_m2, 0.0});
  }
  // Poles: the specular glint (nearest surface point, radar height) plus diffuse
  // points on the visible half circle (+-60 deg about the glint, shares ~ cos(phi))
  // at heights around the radar's (sim_params.hpp).
  const std::uint32_t n_around = params_.pole_points_around;
  const std::uint32_t n_up = params_.pole_points_up;
  constexpr double kVisibleHalfArc_rad = 60.0 * kDegToRad;
  double phis[kMaxPolePointsAround];
  double weights[kMaxPolePointsAround];
  double weight_sum = 0.0;
  for (std::uint32_t i = 0; i < n_around; ++i) {
    const double f = n_around == 1 ? 0.0 : 2.0 * static_cast<double>(i) / static_cast<double>(n_around - 1) - 1.0;
    phis[i] = f * kVisibleHalfArc_rad;
    weights[i] = std::cos(phis[i]);
    weight_sum += weights[i];
  }
  const double diffuse = params_.pole_diffuse_fraction;
  for (const auto& pole : scene.poles) {
    const double cx = pole.x_m + pole.vx_mps * t_s;
    const double cy = pole.y_m + pole.vy_mps * t_s;
    const double dx = radar_position_m.x - cx;
    const double dy = radar_position_m.y - cy;
    const double d = std::hypot(dx, dy);
    if (d <= pole.radius_m + 1e-3) continue;  // the radar is inside the pole: a collision, not an echo
    const double ux = dx / d;
    const double uy = dy / d;
    const Vec3 velocity{pole.vx_mps, pole.vy_mps, 0.0};
    const double z_low = std::min(0.05, 0.5 * pole.height_m);
    const double z_high = std::max(pole.height_m - 0.05, z_low);
    const double z_glint = std::clamp(radar_position_m.z, z_low, z_high);
    const auto pole_index = static_cast<std::int32_t>(&pole - scene.poles.data());
    out.push_back({{cx + pole.radius_m * ux, cy + pole.radius_m * uy, z_glint},
                   velocity,
                   pole.rcs_m2 * (1.0 - diffuse),
                   0.0,
                   pole_index,
                   -1});
    if (diffuse <= 0.0) continue;
    for (std::uint32_t j = 0; j < n_up; ++j) {
      const double offset =
          (static_cast<double>(j) - 0.5 * static_cast<double>(n_up - 1)) * params_.pole_point_spacing_up_m;
      const double z = std::clamp(radar_position_m.z + offset, z_low, z_high);
      for (std::uint32_t i = 0; i < n_around; ++i) {
        const double c = std::cos(phis[i]);
        const double s = std::sin(phis[i]);
        if (d * c <= pole.radius_m) continue;  // beyond the tangent from the radar: the pole hides it itself
        const Vec3 pos{cx + pole.radius_m * (c * ux - s * uy), cy + pole.radius_m * (s * ux + c * uy), z};
        const double rcs = pole.rcs_m2 * diffuse * weights[i] / (weight_sum * static_cast<double>(n_up));
        out.push_back({pos, velocity, rcs, 0.0, pole_index, -1});
      }
    }
  }
  // People: torso, head, arms and legs (pendulums about shoulder and hip).
  const auto& hp = params_.person;
  for (const auto& person : scene.people) {
    const Vec3 body{person.x_m + person.vx_mps * t_s, person.y_m + person.vy_mps * t_s, 0.0};
    const Vec3 v{person.vx_mps, person.vy_mps, 0.0};
    const double speed = std::hypot(person.vx_mps, person.vy_mps);
    const Vec3 fwd = speed > 0.05 ? Vec3{v.x / speed, v.y / speed, 0.0} : Vec3{1.0, 0.0, 0.0};
    const Vec3 left{-fwd.y, fwd.x, 0.0};
    const double swing = std::min(speed / hp.nominal_speed_mps, 1.0);
    const double omega = kTwoPi * hp.stride_frequency_hz;
    const double gait = person.gait_phase_rad + omega * t_s;
    const double h = hp.height_m;
    out.push_back({body + Vec3{0.0, 0.0, 0.72 * h}, v, hp.torso_rcs_m2, 0.0});
    out.push_back({body + Vec3{0.0, 0.0, 0.93 * h}, v, hp.head_rcs_m2, 0.0});
    struct Limb {
      double pivot_height;
      double side;
      double length;
      double amplitude_rad;
      double sign;
      double rcs;
    };
    const Limb limbs[] = {
        {0.82 * h, 0.20, 0.30 * h, hp.arm_swing_deg * kDegToRad * swing, -1.0, hp.arm_rcs_m2},   // left arm
        {0.82 * h, -0.20, 0.30 * h, hp.arm_swing_deg * kDegToRad * swing, 1.0, hp.arm_rcs_m2},   // right arm
        {0.53 * h, 0.10, 0.28 * h, hp.leg_swing_deg * kDegToRad * swing, 1.0, hp.leg_rcs_m2},    // left leg
        {0.53 * h, -0.10, 0.28 * h, hp.leg_swing_deg * kDegToRad * swing, -1.0, hp.leg_rcs_m2},  // right leg
    };
    for (const auto& limb : limbs) {
      const double angle = limb.sign * limb.amplitude_rad * std::sin(gait);
      const double rate = limb.sign * limb.amplitude_rad * omega * std::cos(gait);
      const Vec3 pivot = body + limb.side * left + Vec3{0.0, 0.0, limb.pivot_height};
      const Vec3 pos = pivot + (limb.length * std::sin(angle)) * fwd + Vec3{0.0, 0.0, -limb.length * std::cos(angle)};
      const Vec3 vel =
          v + (limb.length * rate * std::cos(angle)) * fwd + Vec3{0.0, 0.0, limb.length * rate * std::sin(angle)};
      out.push_back({pos, vel, limb.rcs, 0.0});
    }
  }
  // Walls: the specular point (foot of the perpendicular from the radar), a plane's equivalent RCS.
  for (const auto& w : scene.walls) {
    const Vec3 a{w.x0_m + w.vx_mps * t_s, w.y0_m + w.vy_mps * t_s, 0.0};
    const double lx = w.x1_m - w.x0_m;
    const double ly = w.y1_m - w.y0_m;
    const double len = std::hypot(lx, ly);
    if (len <= 0.0) continue;
    const double ex = lx / len;
    const double ey = ly / len;
    const double s = (radar_position_m.x - a.x) * ex + (radar_position_m.y - a.y) * ey;
    if (s < 0.0 || s > len || radar_position_m.z < 0.0 || radar_position_m.z > w.height_m) continue;
    const Vec3 foot{a.x + s * ex, a.y + s * ey, radar_position_m.z};
    const double dist = std::hypot(radar_position_m.x - foot.x, radar_position_m.y - foot.y);
    if (dist < kMinRange_m) continue;
    const double rcs = kPi * dist * dist * w.reflection_coefficient * w.reflection_coefficient;
    const auto wall_index = static_cast<std::int32_t>(&w - scene.walls.data());
    out.push_back({foot, {w.vx_mps, w.vy_mps, 0.0}, rcs, kPi, -1, wall_index});  // a denser medium inverts
  }
  remove_occluded(scene, t_s, radar_position_m, out);
}

void IfSynthesizer::clutter_cells(const Scene& scene, double t_s, const Vec3& radar_position_m, double radar_yaw_rad,
                                  std::vector<Scatterer>& out) const {
  out.clear();
  const auto& c = params_.clutter;
  const double hx = std::cos(radar_yaw_rad);
  const double hy = std::sin(radar_yaw_rad);
  if (c.floor_enabled && radar_position_m.z > 0.0 && c.floor_max_range_m > 0.0) {
    const double cell = c.floor_cell_m;
    const double gamma = db_to_power(c.floor_gamma_db);
    const double rmax = c.floor_max_range_m;
    const auto i0 = static_cast<std::int64_t>(std::floor((radar_position_m.x - rmax) / cell));
    const auto i1 = static_cast<std::int64_t>(std::floor((radar_position_m.x + rmax) / cell));
    const auto j0 = static_cast<std::int64_t>(std::floor((radar_position_m.y - rmax) / cell));
    const auto j1 = static_cast<std::int64_t>(std::floor((radar_position_m.y + rmax) / cell));
    for (std::int64_t i = i0; i <= i1; ++i) {
      for (std::int64_t j = j0; j <= j1; ++j) {
        // cheap cull on the unjittered centre, with a cell of margin
        const double cx = (static_cast<double>(i) + 0.5) * cell - radar_position_m.x;
        const double cy = (static_cast<double>(j) + 0.5) * cell - radar_position_m.y;
        if (cx * cx + cy * cy > (rmax + cell) * (rmax + cell) || cx * hx + cy * hy < -cell) continue;
        const CellDraw draw = draw_cell(seed_, static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(j));
        const double x = (static_cast<double>(i) + 0.5 + draw.jitter_a) * cell;
        const double y = (static_cast<double>(j) + 0.5 + draw.jitter_b) * cell;
        const double dx = x - radar_position_m.x;
        const double dy = y - radar_position_m.y;
        const double ground = std::sqrt(dx * dx + dy * dy);
        if (ground > rmax || dx * hx + dy * hy <= 0.0) continue;  // behind the antenna: -70 dB two-way, dropped
        const double grazing_sin =
            radar_position_m.z / std::sqrt(ground * ground + radar_position_m.z * radar_position_m.z);
        out.push_back({{x, y, 0.0}, {}, gamma * grazing_sin * cell * cell * draw.power, draw.phase_rad});
      }
    }
  }
  // Diffuse part of the walls: cells on the wall's surface, constant gamma.
  const double wall_gamma = db_to_power(c.wall_gamma_db);
  const double wcell = c.wall_cell_m;
  std::uint64_t wall_index = 0;
  for (const auto& w : scene.walls) {
    ++wall_index;
    const double lx = w.x1_m - w.x0_m;
    const double ly = w.y1_m - w.y0_m;
    const double len = std::hypot(lx, ly);
    if (len <= 0.0) continue;
    const double ex = lx / len;
    const double ey = ly / len;
    const auto n_along = static_cast<std::uint64_t>(std::ceil(len / wcell));
    const auto n_up = static_cast<std::uint64_t>(std::ceil(w.height_m / wcell));
    for (std::uint64_t i = 0; i < n_along && i < 100000; ++i) {
      for (std::uint64_t j = 0; j < n_up && j < 1000; ++j) {
        const CellDraw draw = draw_cell(seed_ ^ 0x5A5A5A5AULL, wall_index, (i << 20U) | j);
        const double s = std::min((static_cast<double>(i) + 0.5 + draw.jitter_a) * wcell, len);
        const double z = std::min((static_cast<double>(j) + 0.5 + draw.jitter_b) * wcell, w.height_m);
        const Vec3 pos{w.x0_m + w.vx_mps * t_s + s * ex, w.y0_m + w.vy_mps * t_s + s * ey, z};
        const Vec3 d = pos - radar_position_m;
        const double dist = norm(d);
        if (dist > c.wall_max_range_m || dist < kMinRange_m || d.x * hx + d.y * hy <= 0.0) continue;
        const double cos_incidence = std::abs(-d.x * ey + d.y * ex) / dist;
        out.push_back({pos,
                       {w.vx_mps, w.vy_mps, 0.0},
                       wall_gamma * cos_incidence * wcell * wcell * draw.power,
                       draw.phase_rad,
                       -1,
                       static_cast<std::int32_t>(wall_index - 1)});
      }
    }
  }
  remove_occluded(scene, t_s, radar_position_m, out);
}

void IfSynthesizer::remove_occluded(const Scene& scene, double t_s, const Vec3& radar,
                                    std::vector<Scatterer>& v) const {
  if (!params_.occlusion_enabled || (scene.poles.empty() && scene.walls.empty())) return;
  constexpr double kEnd = 1.0 - 1e-9;  // a scatterer on an obstacle's surface is not hidden by it
  const auto hidden = [&](const Scatterer& s) {
    const double dx = s.position_m.x - radar.x;
    const double dy = s.position_m.y - radar.y;
    const double dz = s.position_m.z - radar.z;
    for (std::size_t j = 0; j < scene.poles.size(); ++j) {
      if (static_cast<std::int32_t>(j) == s.pole) continue;
      const Pole& p = scene.poles[j];
      // |radar + u d - c|^2 = a^2 in the horizontal plane, u in (0, 1)
      const double ox = radar.x - (p.x_m + p.vx_mps * t_s);
      const double oy = radar.y - (p.y_m + p.vy_mps * t_s);
      const double a = dx * dx + dy * dy;
      const double b = 2.0 * (ox * dx + oy * dy);
      const double c = ox * ox + oy * oy - p.radius_m * p.radius_m;
      const double disc = b * b - 4.0 * a * c;
      if (a <= 0.0 || disc <= 0.0) continue;
      const double sq = std::sqrt(disc);
      const double u0 = (-b - sq) / (2.0 * a);
      const double u1 = (-b + sq) / (2.0 * a);
      if (u1 <= 0.0 || u0 >= kEnd) continue;  // the chord lies outside the segment
      const double u = std::max(u0, 0.0);     // where the line of sight enters the pole
      const double z = radar.z + u * dz;
      if (z >= 0.0 && z <= p.height_m) return true;
    }
    for (std::size_t j = 0; j < scene.walls.size(); ++j) {
      if (static_cast<std::int32_t>(j) == s.wall) continue;
      const Wall& w = scene.walls[j];
      const double ax = w.x0_m + w.vx_mps * t_s;
      const double ay = w.y0_m + w.vy_mps * t_s;
      const double ex = w.x1_m - w.x0_m;
      const double ey = w.y1_m - w.y0_m;
      const double den = dx * ey - dy * ex;
      if (den == 0.0) continue;  // parallel
      // radar + u d = a + s e
      const double rx = ax - radar.x;
      const double ry = ay - radar.y;
      const double u = (rx * ey - ry * ex) / den;
      const double sw = (rx * dy - ry * dx) / den;
      if (u <= 0.0 || u >= kEnd || sw < 0.0 || sw > 1.0) continue;
      const double z = radar.z + u * dz;
      if (z >= 0.0 && z <= w.height_m) return true;
    }
    return false;
  };
  v.erase(std::remove_if(v.begin(), v.end(), hidden), v.end());
}

void IfSynthesizer::inverse_fft(std::complex<double>* data) const noexcept {
  const std::size_t m = bit_reverse_.size();
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t j = bit_reverse_[i];
    if (j > i) std::swap(data[i], data[j]);
  }
  for (std::size_t half = 1; half < m; half *= 2) {
    const std::size_t stride = m / (2 * half);
    for (std::size_t start = 0; start < m; start += 2 * half) {
      for (std::size_t k = 0; k < half; ++k) {
        const std::complex<double> t = cmul(twiddles_[k * stride], data[start + k + half]);
        data[start + k + half] = data[start + k] - t;
        data[start + k] += t;
      }
    }
  }
}

SimStatus IfSynthesizer::synthesize(const Scene& scene, const VehicleState& vehicle, double frame_start_s,
                                    std::span<std::uint16_t> out, FrameStats& stats) {
  if (!configured_) return SimStatus::kNotConfigured;
  if (out.size() != hal::frame_code_count(radar_)) return SimStatus::kBadOutputSize;
  if (!finite(frame_start_s) || !scene_valid(scene) || !vehicle_valid(vehicle)) return SimStatus::kInvalidScene;
  stats = FrameStats{};
  stats.frame_start_s = frame_start_s;

  const std::size_t n_samples = radar_.samples_per_chirp;
  const std::size_t n_chirps = radar_.chirps_per_frame;
  const std::size_t m_bins = n_samples * params_.clutter.oversampling;
  const double prt_s = static_cast<double>(radar_.chirp_repetition_us) * 1e-6;
  const bool echoes = radar_.tx_enabled;

  // Clutter cells: geometry once per frame (at its first chirp), carrier phase stepped per chirp.
  cell_echoes_.clear();
  if (echoes) {
    const RadarPose pose0 = radar_pose(vehicle, 0.0);
    clutter_cells(scene, frame_start_s, pose0.position_m, pose0.yaw_rad, cells_);
    stats.clutter_cells = static_cast<std::uint32_t>(cells_.size());
    for (const auto& cell : cells_) {
      EchoPair e{};
      if (!echo(pose0, cell, e)) continue;
      if (e.amplitude_codes[0] < kNegligible_codes) continue;
      for (std::size_t rx = 0; rx < 2; ++rx) {
        const double phase = cycles_to_phase(f0_hz_ * e.tau_s[rx]) + cell.phase_rad;
        const double beat_hz = slope_hz_per_s_ * e.tau_s[rx] + f0_hz_ * e.tau_rate[rx];
        const double bin_f = std::nearbyint(beat_hz / fs_hz_ * static_cast<double>(m_bins));
        auto bin = static_cast<std::int64_t>(bin_f) % static_cast<std::int64_t>(m_bins);
        if (bin < 0) bin += static_cast<std::int64_t>(m_bins);
        const double step = cycles_to_phase(f0_hz_ * e.tau_rate[rx] * prt_s);
        std::complex<double> value = std::polar(e.amplitude_codes[rx], phase);
        if (rx == 1) value = cmul(value, rx2_factor_);
        cell_echoes_.push_back(
            {value, std::polar(1.0, step), static_cast<std::uint32_t>(bin + static_cast<std::int64_t>(rx * m_bins))});
      }
    }
  }

  const auto& r = params_.receiver;
  double iq_gain[2];
  double iq_cos[2];
  double iq_sin[2];
  for (std::size_t rx = 0; rx < 2; ++rx) {
    iq_gain[rx] = db_to_amplitude(r.iq_gain_imbalance_db[rx]);
    iq_cos[rx] = std::cos(r.iq_phase_imbalance_deg[rx] * kDegToRad);
    iq_sin[rx] = std::sin(r.iq_phase_imbalance_deg[rx] * kDegToRad);
  }
  const double bias_codes = r.if_bias_v * codes_per_volt_;
  std::uint32_t rails = 0;
  std::uint32_t flat_tops = 0;

  for (std::size_t k = 0; k < n_chirps; ++k) {
    std::fill(signal_.begin(), signal_.end(), std::complex<double>{});
    if (echoes) {
      const double dt_s = static_cast<double>(k) * prt_s;
      const RadarPose pose = radar_pose(vehicle, dt_s);
      point_scatterers(scene, frame_start_s + dt_s, pose.position_m, points_);
      stats.point_scatterers = static_cast<std::uint32_t>(points_.size());
      for (const auto& s : points_) {
        EchoPair e{};
        if (!echo(pose, s, e)) continue;
        std::complex<double> z[2];
        std::complex<double> w[2];
        for (std::size_t rx = 0; rx < 2; ++rx) {
          const double phase = cycles_to_phase(f0_hz_ * e.tau_s[rx]) + s.phase_rad;
          const double omega = kTwoPi * (slope_hz_per_s_ * e.tau_s[rx] + f0_hz_ * e.tau_rate[rx]) / fs_hz_;
          z[rx] = std::polar(e.amplitude_codes[rx], phase);
          if (rx == 1) z[rx] = cmul(z[rx], rx2_factor_);
          w[rx] = std::polar(1.0, omega);
        }
        std::complex<double>* acc1 = signal_.data();
        std::complex<double>* acc2 = signal_.data() + n_samples;
        for (std::size_t n = 0; n < n_samples; ++n) {  // two independent recursions: x[n] = A e^{j(phi + omega n)}
          acc1[n] += z[0];
          acc2[n] += z[1];
          z[0] = cmul(z[0], w[0]);
          z[1] = cmul(z[1], w[1]);
        }
      }
      // The TX-to-RX leakage: the same static near echo on every chirp.
      {
        std::complex<double> z[2] = {leakage_start_[0], leakage_start_[1]};
        std::complex<double>* acc1 = signal_.data();
        std::complex<double>* acc2 = signal_.data() + n_samples;
        for (std::size_t n = 0; n < n_samples; ++n) {
          acc1[n] += z[0];
          acc2[n] += z[1];
          z[0] = cmul(z[0], leakage_step_);
          z[1] = cmul(z[1], leakage_step_);
        }
      }
      if (!cell_echoes_.empty()) {
        std::fill(spectrum_.begin(), spectrum_.end(), std::complex<double>{});
        for (std::size_t i = 0; i < cell_echoes_.size(); ++i) {
          auto& ce = cell_echoes_[i];
          spectrum_[ce.bin] += ce.value;
          ce.value = cmul(ce.value, ce.step);
        }
        for (std::size_t rx = 0; rx < 2; ++rx) {
          std::complex<double>* spec = spectrum_.data() + rx * m_bins;
          inverse_fft(spec);
          std::complex<double>* acc = signal_.data() + rx * n_samples;
          for (std::size_t n = 0; n < n_samples; ++n) acc[n] += spec[n];
        }
      }
    }
    // Receiver impairments, noise, bias, quantisation.
    std::uint16_t* chirp_out = out.data() + k * kNumAdcChannels * n_samples;
    for (std::size_t rx = 0; rx < 2; ++rx) {
      const std::complex<double>* acc = signal_.data() + rx * n_samples;
      // the board's wiring decides which ADC block a signal lands in
      const std::size_t block_rx = r.wiring_rx_swapped ? 1 - rx : rx;
      const std::size_t i_block = 2 * block_rx + (r.wiring_iq_swapped ? 1 : 0);
      const std::size_t q_block = 2 * block_rx + (r.wiring_iq_swapped ? 0 : 1);
      std::uint16_t* i_out = chirp_out + i_block * n_samples;
      std::uint16_t* q_out = chirp_out + q_block * n_samples;
      // offsets belong to the ADC channels
      const double dc_i = r.dc_offset_codes[i_block];
      const double dc_q = r.dc_offset_codes[q_block];
      for (std::size_t n = 0; n < n_samples; ++n) {
        const double i_v = acc[n].real();
        const double q_v = iq_gain[rx] * (acc[n].imag() * iq_cos[rx] + acc[n].real() * iq_sin[rx]);
        double ci = bias_codes + dc_i + i_v;
        double cq = bias_codes + dc_q + q_v;
        double g_i = 0.0;
        double g_q = 0.0;
        if (noise_sigma_codes_ > 0.0) {
          // the sum of two independent draws from a table of 65 536 normal deviates (zero mean, unit
          // variance): 2^32 distinct values, Gaussian to about 4.5 sigma, ~10x cheaper than a log per sample
          const std::uint64_t r64 = rng_.next();
          g_i = noise_table_[r64 & kNoiseMask] + noise_table_[(r64 >> 16U) & kNoiseMask];
          g_q = noise_table_[(r64 >> 32U) & kNoiseMask] + noise_table_[(r64 >> 48U) & kNoiseMask];
          ci += noise_scale_ * g_i;
          cq += noise_scale_ * g_q;
        }
        // The IF chain saturates before the ADC: a flat top at its level, the
        // ADC's own noise on it (the same draw: what the limit threw away).
        const double g[2] = {g_i, g_q};
        double* limited[2] = {&ci, &cq};
        for (std::size_t c = 0; c < 2; ++c) {
          double& v = *limited[c];
          if (v < r.saturation_low_codes) {
            v = r.saturation_low_codes + flat_top_noise_scale_ * g[c];
            ++flat_tops;
          } else if (v > r.saturation_high_codes) {
            v = r.saturation_high_codes + flat_top_noise_scale_ * g[c];
            ++flat_tops;
          }
        }
        const double values[2] = {ci, cq};
        std::uint16_t* dst[2] = {i_out + n, q_out + n};
        for (std::size_t c = 0; c < 2; ++c) {
          const double v = values[c];
          std::uint16_t code = 0;
          if (!(v >= 0.5)) {  // also catches NaN: a broken invariant must not give a silent mid-scale code
            code = 0;
          } else if (v >= static_cast<double>(hal::kAdcMaxCode) - 0.5) {
            code = hal::kAdcMaxCode;
          } else {
            code = static_cast<std::uint16_t>(std::floor(v + 0.5));
          }
          if (code == 0 || code == hal::kAdcMaxCode) ++rails;
          *dst[c] = code;
        }
      }
    }
  }
  stats.clipped_samples = rails;
  stats.flat_top_samples = flat_tops;
  return SimStatus::kOk;
}

SimStatus IfSynthesizer::deliver_frame(const Scene& scene, const VehicleState& vehicle, double frame_start_s,
                                       hal::emulated::EmulatedRadarFrontEnd& front_end, FrameStats& stats) {
  if (!configured_) return SimStatus::kNotConfigured;
  if (!front_end.running()) return SimStatus::kFrontEndRefused;
  // Follow what the firmware asked of its front end (gain changes, geometry), keeping the noise stream.
  if (!same_radar_config(front_end.config(), radar_)) {
    const SimStatus s = apply_radar_config(front_end.config());
    if (s != SimStatus::kOk) return s;
  }
  if (!(frame_start_s >= 0.0) || frame_start_s > 1e9) return SimStatus::kInvalidScene;  // timestamps are unsigned us
  const SimStatus s = synthesize(scene, vehicle, frame_start_s, frame_, stats);
  if (s != SimStatus::kOk) return s;
  const auto timestamp_us = static_cast<std::uint64_t>(std::llround(frame_start_s * 1e6));
  if (front_end.deliver(frame_, timestamp_us) != hal::RadarStatus::kOk) return SimStatus::kFrontEndRefused;
  return SimStatus::kOk;
}

}  // namespace radavoid::sim
