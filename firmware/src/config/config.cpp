#include "firmware/config/config.hpp"

#include <cstring>

#include "firmware/config/text_parse.hpp"

namespace radavoid::fw::config {
namespace {

// Table helpers: one line per key.
constexpr KeyInfo integer_key(std::string_view name, KeyType type, std::int64_t lo, std::int64_t hi,
                              bool power_of_two, std::string_view meaning,
                              void* (*field)(FirmwareConfig&) noexcept) noexcept {
  return KeyInfo{name, type, lo, hi, 0.0F, 0.0F, power_of_two, false, false, {}, meaning, field};
}
/// A float in [lo, hi]; `open_lo` / `open_hi` exclude the bound itself: "(0, 2]".
constexpr KeyInfo float_key(std::string_view name, float lo, bool open_lo, float hi, bool open_hi,
                            std::string_view meaning, void* (*field)(FirmwareConfig&) noexcept) noexcept {
  return KeyInfo{name, KeyType::kF32, 0, 0, lo, hi, false, open_lo, open_hi, {}, meaning, field};
}
constexpr KeyInfo bool_key(std::string_view name, std::string_view meaning,
                           void* (*field)(FirmwareConfig&) noexcept) noexcept {
  return KeyInfo{name, KeyType::kBool, 0, 1, 0.0F, 0.0F, false, false, false, {}, meaning, field};
}
constexpr KeyInfo enum_key(std::string_view name, std::span<const std::string_view> names, std::string_view meaning,
                           void* (*field)(FirmwareConfig&) noexcept) noexcept {
  return KeyInfo{name, KeyType::kEnum, 0, static_cast<std::int64_t>(names.size()) - 1, 0.0F, 0.0F, false, false, false,
                 names, meaning, field};
}

#define RADAVOID_FIELD(member) [](FirmwareConfig & c) noexcept -> void* { return &c.member; }

// Enum value names, in the order of their enum's values.
constexpr std::string_view kWindows[] = {"rectangular", "hann", "blackman", "blackman_harris", "chebyshev"};
constexpr std::string_view kClutter[] = {"off", "frame_mean", "exponential"};
constexpr std::string_view kCfarKinds[] = {"ca", "os"};
constexpr std::string_view kMotionModels[] = {"cv", "ca"};
constexpr std::string_view kAvoidModes[] = {"vo", "sidestep"};
constexpr std::string_view kSides[] = {"right", "left"};
constexpr std::string_view kCommandModes[] = {"velocity", "attitude"};
constexpr std::string_view kMspVersions[] = {"v1", "v2", "v2_over_v1"};
constexpr std::string_view kThrottlePolicies[] = {"not_commanded", "fixed"};
static_assert(static_cast<int>(dsp::WindowKind::kBlackmanHarris) == 3);
static_assert(static_cast<int>(dsp::WindowKind::kChebyshev) == 4);
static_assert(static_cast<int>(dsp::ClutterRemoval::kExponential) == 2);
static_assert(static_cast<int>(dsp::CfarKind::kOrderedStatistic) == 1);
static_assert(static_cast<int>(tracking::MotionModel::kConstantAcceleration) == 1);
static_assert(static_cast<int>(avoidance::PlannerMode::kSidestep) == 1);
static_assert(static_cast<int>(avoidance::PreferredSide::kLeft) == 1);
static_assert(static_cast<int>(avoidance::CommandMode::kAttitude) == 1);
static_assert(static_cast<int>(msp::Version::kV2OverV1) == 2);
static_assert(static_cast<int>(msp::ThrottlePolicy::kFixed) == 1);

// Each key's own range is here; rules joining several keys are the stages'
// own validation (hal::radar_config_problem, dsp::validate, each init()).
// Ranges follow the stage headers, where each field is documented.
constexpr KeyInfo kKeys[] = {
    // --- Radar front end (hal::RadarConfig; the detector takes its geometry from here)
    integer_key("chirps_per_frame", KeyType::kU16, 8, 64, true, "chirps in one frame",
                RADAVOID_FIELD(radar.chirps_per_frame)),
    integer_key("samples_per_chirp", KeyType::kU16, 32, 256, true, "ADC samples per chirp and channel",
                RADAVOID_FIELD(radar.samples_per_chirp)),
    integer_key("sample_rate_hz", KeyType::kU32, 1000, 1'500'000, false, "ADC sample rate during the up-chirp, Hz",
                RADAVOID_FIELD(radar.sample_rate_hz)),
    integer_key("chirp_time_us", KeyType::kU32, 50, 3000, false, "up-chirp duration, us",
                RADAVOID_FIELD(radar.chirp_time_us)),
    integer_key("chirp_repetition_us", KeyType::kU32, 250, 20'000, false, "chirp start to chirp start, us",
                RADAVOID_FIELD(radar.chirp_repetition_us)),
    integer_key("frame_period_ms", KeyType::kU32, 5, 1000, false, "frame start to frame start, ms",
                RADAVOID_FIELD(radar.frame_period_ms)),
    integer_key("start_frequency_hz", KeyType::kU64, 24'025'000'000LL, 24'224'000'000LL, false,
                "ramp start frequency, Hz", RADAVOID_FIELD(radar.start_frequency_hz)),
    integer_key("bandwidth_hz", KeyType::kU32, 1'000'000, 200'000'000, false, "ramp span, Hz",
                RADAVOID_FIELD(radar.bandwidth_hz)),
    integer_key("pga_gain_code", KeyType::kU8, 0, 7, false, "PGA112 IF gain code, 0..7 = x1..x128",
                RADAVOID_FIELD(radar.pga_gain_code)),
    bool_key("tx_enabled", "transmitter power amplifier on", RADAVOID_FIELD(radar.tx_enabled)),
    // --- Signal conventions and calibration (dsp::DetectorConfig)
    float_key("rx_spacing_m", 0.0F, true, 0.02F, false, "RX antenna spacing, m (board v1.2: 0.00622)",
              RADAVOID_FIELD(detector.rx_spacing_m)),
    float_key("angle_offset_deg", -45.0F, false, 45.0F, false, "bearing calibration, subtracted, deg",
              RADAVOID_FIELD(detector.angle_offset_deg)),
    bool_key("iq_swap", "the board's I and Q are swapped (x = Q + jI)", RADAVOID_FIELD(detector.iq_swap)),
    bool_key("rx_swap", "the frame's second RX block is RX1", RADAVOID_FIELD(detector.rx_swap)),
    // --- Detection (dsp::DetectorConfig)
    enum_key("range_window", kWindows, "window before the range FFT", RADAVOID_FIELD(detector.range_window)),
    enum_key("doppler_window", kWindows, "window before the Doppler FFT", RADAVOID_FIELD(detector.doppler_window)),
    float_key("chebyshev_sidelobe_db", 30.0F, false, 100.0F, false, "Dolph-Chebyshev window sidelobe level, dB",
              RADAVOID_FIELD(detector.chebyshev_sidelobe_db)),
    integer_key("range_zero_padding", KeyType::kU8, 1, 4, true, "range FFT zero padding factor (1, 2, 4)",
                RADAVOID_FIELD(detector.range_zero_padding)),
    enum_key("clutter_removal", kClutter, "static clutter removal", RADAVOID_FIELD(detector.clutter_removal)),
    float_key("clutter_alpha", 0.0F, true, 1.0F, false, "exponential background weight per frame",
              RADAVOID_FIELD(detector.clutter_alpha)),
    enum_key("cfar_kind", kCfarKinds, "CFAR: cell averaging or ordered statistic", RADAVOID_FIELD(detector.cfar_kind)),
    integer_key("cfar_guard_range", KeyType::kU8, 0, 8, false, "CFAR guard cells each side in range",
                RADAVOID_FIELD(detector.cfar_guard_range)),
    integer_key("cfar_train_range", KeyType::kU8, 0, 16, false, "CFAR training cells each side in range",
                RADAVOID_FIELD(detector.cfar_train_range)),
    integer_key("cfar_guard_doppler", KeyType::kU8, 0, 8, false, "CFAR guard cells each side in Doppler",
                RADAVOID_FIELD(detector.cfar_guard_doppler)),
    integer_key("cfar_train_doppler", KeyType::kU8, 0, 16, false, "CFAR training cells each side in Doppler",
                RADAVOID_FIELD(detector.cfar_train_doppler)),
    float_key("cfar_pfa", 1e-9F, false, 0.1F, false, "CFAR false-alarm probability per cell",
              RADAVOID_FIELD(detector.cfar_pfa)),
    float_key("cfar_os_rank", 0.0F, true, 1.0F, false, "OS-CFAR rank, fraction of the training cells",
              RADAVOID_FIELD(detector.cfar_os_rank)),
    float_key("min_range_m", 0.0F, false, 100.0F, false, "nearest range processed, m",
              RADAVOID_FIELD(detector.min_range_m)),
    float_key("max_range_m", 0.0F, true, 100.0F, false, "farthest range processed, m (at most c fs / 4S)",
              RADAVOID_FIELD(detector.max_range_m)),
    float_key("max_clipped_fraction", 0.0F, false, 1.0F, false, "more clipped codes reject the frame",
              RADAVOID_FIELD(detector.max_clipped_fraction)),
    // --- Tracking (tracking::TrackerConfig)
    enum_key("tracker.motion_model", kMotionModels, "constant velocity or constant acceleration",
             RADAVOID_FIELD(tracker.motion_model)),
    float_key("tracker.accel_psd_m2ps3", 0.0F, true, 100.0F, false, "CV white acceleration PSD, m^2/s^3",
              RADAVOID_FIELD(tracker.accel_psd_m2ps3)),
    float_key("tracker.jerk_psd_m2ps5", 0.0F, true, 1000.0F, false, "CA white jerk PSD, m^2/s^5",
              RADAVOID_FIELD(tracker.jerk_psd_m2ps5)),
    float_key("tracker.range_sigma_m", 0.0F, true, 2.0F, false, "range noise at the reference SNR, m",
              RADAVOID_FIELD(tracker.range_sigma_m)),
    float_key("tracker.bearing_sigma_rad", 0.0F, true, 0.5F, false, "bearing noise on boresight, rad",
              RADAVOID_FIELD(tracker.bearing_sigma_rad)),
    float_key("tracker.bearing_sigma_slope", 0.0F, false, 1.0F, false, "bearing sigma growth per rad of bearing",
              RADAVOID_FIELD(tracker.bearing_sigma_slope)),
    float_key("tracker.radial_velocity_sigma_mps", 0.0F, true, 5.0F, false, "radial velocity noise, m/s",
              RADAVOID_FIELD(tracker.radial_velocity_sigma_mps)),
    float_key("tracker.snr_reference_db", 0.0F, false, 60.0F, false, "SNR at which the sigmas hold, dB",
              RADAVOID_FIELD(tracker.snr_reference_db)),
    float_key("tracker.max_noise_scale", 1.0F, false, 100.0F, false, "largest low-SNR variance scale",
              RADAVOID_FIELD(tracker.max_noise_scale)),
    float_key("tracker.detection_probability", 0.0F, true, 1.0F, true, "P_D of the missed-detection cost",
              RADAVOID_FIELD(tracker.detection_probability)),
    float_key("tracker.gate_mahalanobis_sq", 0.0F, true, 100.0F, false, "association gate, squared Mahalanobis",
              RADAVOID_FIELD(tracker.gate_mahalanobis_sq)),
    float_key("tracker.fov_half_angle_rad", 0.0F, true, 1.5707964F, false, "field of view half angle, rad",
              RADAVOID_FIELD(tracker.fov_half_angle_rad)),
    float_key("tracker.min_range_m", 0.0F, false, 100.0F, false, "births from this range on, m",
              RADAVOID_FIELD(tracker.min_range_m)),
    float_key("tracker.max_range_m", 0.0F, true, 100.0F, false, "births up to this range, m",
              RADAVOID_FIELD(tracker.max_range_m)),
    float_key("tracker.confirm_cov_ratio", 0.0F, true, 1.0F, true, "confirmation: trace(P) / trace(R) below this",
              RADAVOID_FIELD(tracker.confirm_cov_ratio)),
    float_key("tracker.delete_pos_sigma_m", 0.0F, true, 20.0F, false, "a track dies above this position sigma, m",
              RADAVOID_FIELD(tracker.delete_pos_sigma_m)),
    bool_key("tracker.coast_outside_fov", "confirmed tracks leaving the view are predicted until too uncertain",
             RADAVOID_FIELD(tracker.coast_outside_fov)),
    float_key("tracker.ego_velocity_sigma_mps", 0.0F, false, 5.0F, false, "sigma of a valid ego velocity, m/s",
              RADAVOID_FIELD(tracker.ego_velocity_sigma_mps)),
    float_key("tracker.max_dt_s", 0.0F, true, 10.0F, false, "a longer frame gap resets the tracker, s",
              RADAVOID_FIELD(tracker.max_dt_s)),
    // --- Radar-only ego velocity (tracking::EgoVelocityConfig)
    float_key("ego.inlier_threshold_mps", 0.0F, true, 5.0F, false, "RANSAC inlier residual, m/s",
              RADAVOID_FIELD(ego.inlier_threshold_mps)),
    integer_key("ego.min_inliers", KeyType::kU8, 3, 32, false, "fewest inliers of a valid estimate",
                RADAVOID_FIELD(ego.min_inliers)),
    integer_key("ego.ransac_iterations", KeyType::kU16, 1, 64, false, "RANSAC hypotheses",
                RADAVOID_FIELD(ego.ransac_iterations)),
    // --- Avoidance (avoidance::PlannerConfig)
    enum_key("avoid_mode", kAvoidModes, "velocity obstacles or the paper's sidestep", RADAVOID_FIELD(planner.mode)),
    float_key("vehicle_radius_m", 0.0F, true, 2.0F, false, "vehicle radius, m", RADAVOID_FIELD(planner.vehicle_radius_m)),
    float_key("obstacle_radius_m", 0.0F, false, 5.0F, false, "assumed obstacle radius, m",
              RADAVOID_FIELD(planner.obstacle_radius_m)),
    float_key("safety_margin_m", 0.0F, false, 2.0F, false, "clearance added to every obstacle, m",
              RADAVOID_FIELD(planner.safety_margin_m)),
    float_key("avoid_k_sigma", 0.0F, false, 5.0F, false, "growth per position sigma", RADAVOID_FIELD(planner.k_sigma)),
    float_key("avoid_horizon_s", 0.2F, false, 10.0F, false, "velocity obstacle horizon, s",
              RADAVOID_FIELD(planner.horizon_s)),
    float_key("max_speed_mps", 0.0F, true, 20.0F, false, "largest commanded speed, m/s",
              RADAVOID_FIELD(planner.max_speed_mps)),
    float_key("max_accel_mps2", 0.0F, true, 20.0F, false, "largest commanded acceleration, m/s^2",
              RADAVOID_FIELD(planner.max_accel_mps2)),
    enum_key("avoid_preferred_side", kSides, "side taken when the geometry does not choose",
             RADAVOID_FIELD(planner.preferred_side)),
    float_key("sidestep_trigger_s", 0.0F, true, 10.0F, false, "sidestep: time to collision that triggers, s",
              RADAVOID_FIELD(planner.sidestep_trigger_s)),
    float_key("sidestep_distance_m", 0.0F, true, 5.0F, false, "sidestep: sideways distance, m",
              RADAVOID_FIELD(planner.sidestep_distance_m)),
    float_key("sidestep_speed_mps", 0.0F, true, 20.0F, false, "sidestep: sideways speed, m/s",
              RADAVOID_FIELD(planner.sidestep_speed_mps)),
    // --- Command shaping (avoidance::ShaperConfig; RC limits from the link keys)
    enum_key("command_mode", kCommandModes, "sticks as velocities (position hold) or angles (angle mode)",
             RADAVOID_FIELD(shaper.mode)),
    integer_key("rc_half_range_us", KeyType::kU16, 100, 750, false, "stick deflection at full scale, us",
                RADAVOID_FIELD(shaper.stick_half_range_us)),
    float_key("fc_max_speed_mps", 0.0F, true, 30.0F, false, "the FC's speed at full deflection, m/s",
              RADAVOID_FIELD(shaper.fc_max_speed_mps)),
    integer_key("fc_stick_deadband_us", KeyType::kU16, 0, 100, false, "the FC's stick deadband, us",
                RADAVOID_FIELD(shaper.stick_deadband_us)),
    float_key("fc_max_angle_deg", 0.0F, true, 80.0F, false, "the FC's inclination at full deflection, deg",
              RADAVOID_FIELD(shaper.fc_max_angle_deg)),
    float_key("bank_limit_deg", 0.0F, true, 80.0F, false, "largest commanded tilt, deg",
              RADAVOID_FIELD(shaper.bank_limit_deg)),
    float_key("tilt_rate_limit_dps", 0.0F, true, 720.0F, false, "tilt rate limit per axis, deg/s",
              RADAVOID_FIELD(shaper.tilt_rate_limit_dps)),
    float_key("velocity_gain_per_s", 0.0F, true, 20.0F, false, "attitude mode: m/s^2 per m/s of error",
              RADAVOID_FIELD(shaper.velocity_gain_per_s)),
    bool_key("yaw_hold", "hold the heading found at engagement", RADAVOID_FIELD(shaper.yaw_hold)),
    float_key("yaw_rate_limit_dps", 0.0F, true, 2000.0F, false, "yaw rate limit, deg/s",
              RADAVOID_FIELD(shaper.yaw_rate_limit_dps)),
    float_key("fc_yaw_rate_full_dps", 0.0F, true, 2000.0F, false, "the FC's yaw rate at full deflection, deg/s",
              RADAVOID_FIELD(shaper.fc_yaw_rate_full_dps)),
    // --- Flight-controller link (msp::LinkConfig)
    enum_key("msp_version", kMspVersions, "framing of every request", RADAVOID_FIELD(link.version)),
    integer_key("msp_rc_rate_hz", KeyType::kU16, 5, 50, false, "MSP_SET_RAW_RC rate, Hz",
                RADAVOID_FIELD(link.rc_rate_hz)),
    integer_key("msp_attitude_hz", KeyType::kU16, 0, 50, false, "MSP_ATTITUDE polls, Hz (0 off)",
                RADAVOID_FIELD(link.attitude_poll_hz)),
    integer_key("msp_altitude_hz", KeyType::kU16, 0, 50, false, "MSP_ALTITUDE polls, Hz (0 off)",
                RADAVOID_FIELD(link.altitude_poll_hz)),
    integer_key("msp_status_hz", KeyType::kU16, 0, 50, false, "MSP_STATUS polls (override switch), Hz",
                RADAVOID_FIELD(link.status_poll_hz)),
    integer_key("msp_rc_poll_hz", KeyType::kU16, 1, 50, false, "MSP_RC polls (applied check), Hz",
                RADAVOID_FIELD(link.rc_poll_hz)),
    integer_key("msp_rangefinder_hz", KeyType::kU16, 0, 50, false, "MSP2_SENSOR_RANGEFINDER, Hz (0 off)",
                RADAVOID_FIELD(link.rangefinder_hz)),
    integer_key("msp_frame_budget", KeyType::kU16, 10, 100, false, "frames per second to the FC, all kinds",
                RADAVOID_FIELD(link.frame_budget_per_s)),
    KeyInfo{"rc_channel_order", KeyType::kChannelOrder, 0, 0, 0.0F, 0.0F, false, false, false, {},
            "raw order of CH1..CH4, a permutation of A E T R", RADAVOID_FIELD(link.channel_order)},
    integer_key("rc_min_us", KeyType::kU16, 750, 2250, false, "smallest RC value sent, us",
                RADAVOID_FIELD(link.rc_min_us)),
    integer_key("rc_max_us", KeyType::kU16, 750, 2250, false, "largest RC value sent, us",
                RADAVOID_FIELD(link.rc_max_us)),
    integer_key("rc_neutral_us", KeyType::kU16, 750, 2250, false, "centred stick, us",
                RADAVOID_FIELD(link.neutral_us)),
    enum_key("msp_throttle_policy", kThrottlePolicies, "throttle never commanded, or fixed (bench only)",
             RADAVOID_FIELD(link.throttle_policy)),
    integer_key("msp_throttle_us", KeyType::kU16, 750, 2250, false, "throttle placeholder or fixed value, us",
                RADAVOID_FIELD(link.throttle_us)),
    integer_key("msp_neutral_period_ms", KeyType::kU32, 20, 1000, false, "neutral frames after a fault, ms",
                RADAVOID_FIELD(link.neutral_period_ms)),
    integer_key("msp_resume_good_commands", KeyType::kU16, 1, 1000, false, "good commands before streaming again",
                RADAVOID_FIELD(link.resume_good_commands)),
    integer_key("msp_command_timeout_ms", KeyType::kU32, 10, 1000, false, "no command for this long is a fault, ms",
                RADAVOID_FIELD(link.command_timeout_ms)),
    integer_key("msp_fc_timeout_ms", KeyType::kU32, 50, 2000, false, "a silent FC for this long is a fault, ms",
                RADAVOID_FIELD(link.fc_timeout_ms)),
    integer_key("msp_override_box_id", KeyType::kU8, 0, 255, false, "permanent id of the FC's override mode",
                RADAVOID_FIELD(link.override_box_id)),
    // --- The application (firmware/app)
    float_key("cruise_speed_mps", 0.0F, false, 20.0F, false, "desired speed straight ahead, m/s",
              RADAVOID_FIELD(app.cruise_speed_mps)),
    integer_key("log_health_period_ms", KeyType::kU32, 100, 60000, false, "health record period on the log, ms",
                RADAVOID_FIELD(app.log_health_period_ms)),
    bool_key("log_detections", "detections on the log stream", RADAVOID_FIELD(app.log_detections)),
    bool_key("log_tracks", "tracks on the log stream", RADAVOID_FIELD(app.log_tracks)),
    bool_key("log_commands", "commands on the log stream", RADAVOID_FIELD(app.log_commands)),
    float_key("fc_velocity_lag_s", 0.0F, true, 5.0F, false, "the FC's velocity loop time constant, s",
              RADAVOID_FIELD(app.fc_velocity_lag_s)),
    float_key("track_return_gain_per_s", 0.0F, false, 5.0F, false, "return to the original line, m/s per m",
              RADAVOID_FIELD(app.track_return_gain_per_s)),
    bool_key("agc", "lower the IF gain when ADC codes clip, raise it back when the echo moved away",
             RADAVOID_FIELD(app.agc.enabled)),
    integer_key("agc_min_gain_code", KeyType::kU8, 0, 7, false, "lowest PGA gain code the AGC may set",
                RADAVOID_FIELD(app.agc.min_gain_code)),
    integer_key("agc_hold_frames", KeyType::kU16, 1, 1000, false, "frames without clipping before the AGC raises",
                RADAVOID_FIELD(app.agc.hold_frames)),
};
#undef RADAVOID_FIELD

constexpr std::size_t kKeyCount = sizeof(kKeys) / sizeof(kKeys[0]);
static_assert(kKeyCount <= 256, "the duplicate-key set below is 256 bits");

void copy_cut(std::string_view from, std::array<char, 40>& to) noexcept {
  const std::size_t n = from.size() < to.size() - 1 ? from.size() : to.size() - 1;
  if (n > 0) std::memcpy(to.data(), from.data(), n);  // an empty view may have a null data()
  to[n] = '\0';
}

int find_key(std::string_view name) noexcept {
  for (std::size_t i = 0; i < kKeyCount; ++i) {
    if (kKeys[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

bool is_power_of_two(std::uint64_t v) noexcept { return v != 0 && (v & (v - 1)) == 0; }

ConfigError make_error(ConfigErrorKind kind, std::uint16_t line, int key_index, std::string_view key,
                       std::string_view value, const char* detail = "") noexcept {
  ConfigError e;
  e.kind = kind;
  e.line = line;
  e.key_index = static_cast<std::int16_t>(key_index);
  copy_cut(key, e.key);
  copy_cut(value, e.value);
  e.detail = detail;
  return e;
}

// Parses `value` for key `k` and stores it in `config`; kOk or the error kind.
bool store(const KeyInfo& k, std::string_view value, FirmwareConfig& config, ConfigErrorKind& kind) noexcept {
  void* field = k.field(config);
  if (k.type == KeyType::kBool) {
    bool b = false;
    if (parse_bool(value, b) != ParseStatus::kOk) {
      kind = ConfigErrorKind::kBadValue;
      return false;
    }
    *static_cast<bool*>(field) = b;
    return true;
  }
  if (k.type == KeyType::kEnum) {
    for (std::size_t i = 0; i < k.names.size(); ++i) {
      if (k.names[i] == value) {
        *static_cast<std::uint8_t*>(field) = static_cast<std::uint8_t>(i);
        return true;
      }
    }
    kind = ConfigErrorKind::kBadValue;
    return false;
  }
  if (k.type == KeyType::kChannelOrder) {
    // A permutation of A E T R: four letters, each once.
    bool ok = value.size() == 4;
    for (const char letter : {'A', 'E', 'T', 'R'}) ok = ok && value.find(letter) != std::string_view::npos;
    if (!ok) {
      kind = ConfigErrorKind::kBadValue;
      return false;
    }
    auto& order = *static_cast<std::array<char, 4>*>(field);
    for (std::size_t i = 0; i < 4; ++i) order[i] = value[i];
    return true;
  }
  if (k.type == KeyType::kF32) {
    float f = 0.0F;
    const ParseStatus s = parse_float(value, f);
    if (s != ParseStatus::kOk) {
      kind = s == ParseStatus::kSyntax ? ConfigErrorKind::kBadValue : ConfigErrorKind::kOutOfRange;
      return false;
    }
    const bool above_min = k.min_exclusive ? f > k.min_f32 : f >= k.min_f32;
    const bool below_max = k.max_exclusive ? f < k.max_f32 : f <= k.max_f32;
    if (!(above_min && below_max)) {
      kind = ConfigErrorKind::kOutOfRange;
      return false;
    }
    *static_cast<float*>(field) = f;
    return true;
  }
  std::int64_t v = 0;
  const ParseStatus s = parse_i64(value, v);
  if (s != ParseStatus::kOk) {
    kind = s == ParseStatus::kSyntax ? ConfigErrorKind::kBadValue : ConfigErrorKind::kOutOfRange;
    return false;
  }
  if (v < k.min_int || v > k.max_int || (k.power_of_two && !is_power_of_two(static_cast<std::uint64_t>(v)))) {
    kind = ConfigErrorKind::kOutOfRange;
    return false;
  }
  // The range check above keeps every value inside its field's type.
  switch (k.type) {
    case KeyType::kU8: *static_cast<std::uint8_t*>(field) = static_cast<std::uint8_t>(v); break;
    case KeyType::kU16: *static_cast<std::uint16_t*>(field) = static_cast<std::uint16_t>(v); break;
    case KeyType::kU32: *static_cast<std::uint32_t*>(field) = static_cast<std::uint32_t>(v); break;
    case KeyType::kU64: *static_cast<std::uint64_t*>(field) = static_cast<std::uint64_t>(v); break;
    case KeyType::kF32:
    case KeyType::kBool:
    case KeyType::kEnum:
    case KeyType::kChannelOrder: break;
  }
  return true;
}

void write_value(const KeyInfo& k, const FirmwareConfig& config, TextWriter& out) noexcept {
  // The accessor only computes an address; nothing is written through it here.
  const void* field = k.field(const_cast<FirmwareConfig&>(config));
  switch (k.type) {
    case KeyType::kU8: out.u64(*static_cast<const std::uint8_t*>(field)); break;
    case KeyType::kU16: out.u64(*static_cast<const std::uint16_t*>(field)); break;
    case KeyType::kU32: out.u64(*static_cast<const std::uint32_t*>(field)); break;
    case KeyType::kU64: out.u64(*static_cast<const std::uint64_t*>(field)); break;
    case KeyType::kF32: {
      // The fewest digits (6..9) that read back as the same float.
      const float v = *static_cast<const float*>(field);
      std::array<char, 32> buf{};
      for (int digits = 6; digits <= 9; ++digits) {
        TextWriter w(buf);
        w.f32(v, digits);
        float back = 0.0F;
        if (digits == 9 || (parse_float(w.view(), back) == ParseStatus::kOk && back == v)) {
          out.text(w.view());
          break;
        }
      }
      break;
    }
    case KeyType::kBool: out.text(*static_cast<const bool*>(field) ? "true" : "false"); break;
    case KeyType::kEnum: {
      const std::uint8_t index = *static_cast<const std::uint8_t*>(field);
      out.text(index < k.names.size() ? k.names[index] : std::string_view("?"));
      break;
    }
    case KeyType::kChannelOrder: {
      const auto& order = *static_cast<const std::array<char, 4>*>(field);
      out.text(std::string_view(order.data(), order.size()));
      break;
    }
  }
}

void add_error(ConfigReport& report, const ConfigError& e) noexcept {
  ++report.errors_total;
  if (report.count < report.errors.size()) report.errors[report.count++] = e;
}

}  // namespace

std::span<const KeyInfo> keys() noexcept { return {kKeys, kKeyCount}; }

FirmwareConfig FirmwareConfig::derived() const noexcept {
  FirmwareConfig d = *this;
  d.detector.chirps_per_frame = radar.chirps_per_frame;
  d.detector.samples_per_chirp = radar.samples_per_chirp;
  d.detector.sample_rate_hz = radar.sample_rate_hz;
  d.detector.chirp_time_us = radar.chirp_time_us;
  d.detector.chirp_repetition_us = radar.chirp_repetition_us;
  d.detector.start_frequency_hz = radar.start_frequency_hz;
  d.detector.bandwidth_hz = radar.bandwidth_hz;
  d.shaper.rc_min_us = link.rc_min_us;
  d.shaper.rc_max_us = link.rc_max_us;
  d.shaper.rc_centre_us = link.neutral_us;
  d.app.agc.max_gain_code = radar.pga_gain_code;
  return d;
}

ConfigStatus validate_config(const FirmwareConfig& config, ConfigError& error) noexcept {
  const FirmwareConfig d = config.derived();
  const char* problem = hal::radar_config_problem(d.radar);
  if (problem == nullptr && dsp::validate(d.detector) != dsp::DetectorStatus::kOk) {
    problem = "the detection keys do not fit together or with the radar keys (min_range_m < max_range_m <= "
              "c sample_rate_hz / (4 bandwidth_hz / chirp_time_us); samples_per_chirp x range_zero_padding <= 512)";
  }
  if (problem == nullptr && !(d.link.rc_min_us < d.link.neutral_us && d.link.neutral_us < d.link.rc_max_us)) {
    problem = "rc_min_us < rc_neutral_us < rc_max_us is required";
  }
  if (problem == nullptr && !(d.tracker.min_range_m < d.tracker.max_range_m)) {
    problem = "tracker.min_range_m must be below tracker.max_range_m";
  }
  if (problem == nullptr && d.app.agc.min_gain_code > d.radar.pga_gain_code) {
    problem = "agc_min_gain_code must not exceed pga_gain_code";
  }
  if (problem == nullptr && !(d.shaper.bank_limit_deg <= d.shaper.fc_max_angle_deg)) {
    problem = "bank_limit_deg must not exceed fc_max_angle_deg";
  }
  if (problem != nullptr) {
    error = make_error(ConfigErrorKind::kInconsistent, 0, -1, "", "", problem);
    return ConfigStatus::kRejected;
  }
  return ConfigStatus::kOk;
}

ConfigStatus load_config_text(std::string_view text, FirmwareConfig& config, ConfigReport& report) noexcept {
  report = ConfigReport{};
  if (text.size() > kMaxConfigTextBytes) {
    add_error(report, make_error(ConfigErrorKind::kTextTooLong, 0, -1, "", ""));
    return ConfigStatus::kRejected;
  }
  FirmwareConfig candidate = config;
  std::uint32_t seen[(kKeyCount + 31) / 32] = {};
  std::uint16_t line_number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view raw = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (raw.size() > kMaxConfigLineChars) {
      add_error(report, make_error(ConfigErrorKind::kMalformedLine, line_number, -1, raw.substr(0, 16), ""));
      continue;
    }
    const KeyValueLine kv = split_line(raw);
    if (kv.kind == KeyValueLine::Kind::kBlank) continue;
    if (kv.kind == KeyValueLine::Kind::kMalformed) {
      add_error(report, make_error(ConfigErrorKind::kMalformedLine, line_number, -1, kv.key, kv.value));
      continue;
    }
    const int index = find_key(kv.key);
    if (index < 0) {
      add_error(report, make_error(ConfigErrorKind::kUnknownKey, line_number, -1, kv.key, kv.value));
      continue;
    }
    const auto bit = static_cast<std::uint32_t>(index);
    if ((seen[bit / 32U] >> (bit % 32U) & 1U) != 0U) {
      add_error(report, make_error(ConfigErrorKind::kDuplicateKey, line_number, index, kv.key, kv.value));
      continue;
    }
    seen[bit / 32U] |= 1U << (bit % 32U);
    ConfigErrorKind kind = ConfigErrorKind::kBadValue;
    if (!store(kKeys[index], kv.value, candidate, kind)) {
      add_error(report, make_error(kind, line_number, index, kv.key, kv.value));
      continue;
    }
    ++report.keys_set;
  }
  if (report.errors_total == 0U) {
    ConfigError e;
    if (validate_config(candidate, e) != ConfigStatus::kOk) add_error(report, e);
  }
  if (report.errors_total != 0U) {
    report.keys_set = 0;
    return ConfigStatus::kRejected;
  }
  config = candidate;
  return ConfigStatus::kOk;
}

ConfigStatus set_config_value(FirmwareConfig& config, std::string_view key, std::string_view value,
                              ConfigError& error) noexcept {
  key = trim(key);
  value = trim(value);
  const int index = find_key(key);
  if (index < 0) {
    error = make_error(ConfigErrorKind::kUnknownKey, 0, -1, key, value);
    return ConfigStatus::kRejected;
  }
  FirmwareConfig candidate = config;
  ConfigErrorKind kind = ConfigErrorKind::kBadValue;
  if (!store(kKeys[index], value, candidate, kind)) {
    error = make_error(kind, 0, index, key, value);
    return ConfigStatus::kRejected;
  }
  if (validate_config(candidate, error) != ConfigStatus::kOk) return ConfigStatus::kRejected;
  config = candidate;
  return ConfigStatus::kOk;
}

ConfigStatus write_config_value(const FirmwareConfig& config, std::string_view key, TextWriter& out) noexcept {
  const int index = find_key(trim(key));
  if (index < 0) return ConfigStatus::kRejected;
  write_value(kKeys[index], config, out);
  return ConfigStatus::kOk;
}

void write_config_text(const FirmwareConfig& config, TextWriter& out) noexcept {
  for (const KeyInfo& k : kKeys) {
    out.text(k.name).text(" = ");
    write_value(k, config, out);
    out.text("\n");
  }
}

void describe_error(const ConfigError& error, TextWriter& out) noexcept {
  if (error.line != 0U) out.text("line ").u64(error.line).text(": ");
  const std::string_view key(error.key.data());
  const std::string_view value(error.value.data());
  switch (error.kind) {
    case ConfigErrorKind::kMalformedLine:
      out.text("not a 'key = value' line (or longer than ").u64(kMaxConfigLineChars).text(" characters)");
      return;
    case ConfigErrorKind::kUnknownKey:
      out.text("unknown key '").text(key).text("'");
      return;
    case ConfigErrorKind::kDuplicateKey:
      out.text("key '").text(key).text("' given twice");
      return;
    case ConfigErrorKind::kInconsistent:
      out.text("inconsistent configuration: ").text(error.detail);
      return;
    case ConfigErrorKind::kTextTooLong:
      out.text("configuration text longer than ").u64(kMaxConfigTextBytes).text(" bytes");
      return;
    case ConfigErrorKind::kBadValue:
    case ConfigErrorKind::kOutOfRange:
      break;
  }
  out.text(key).text(" = ").text(value).text(": ");
  out.text(error.kind == ConfigErrorKind::kBadValue ? "not a valid value" : "out of range");
  if (error.key_index < 0 || static_cast<std::size_t>(error.key_index) >= kKeyCount) return;
  const KeyInfo& k = kKeys[error.key_index];
  switch (k.type) {
    case KeyType::kBool:
      out.text(", allowed true or false");
      break;
    case KeyType::kF32:
      out.text(", allowed ").text(k.min_exclusive ? "(" : "[").f32(k.min_f32).text(", ").f32(k.max_f32);
      out.text(k.max_exclusive ? ")" : "]");
      break;
    case KeyType::kEnum:
      out.text(", allowed ");
      for (std::size_t i = 0; i < k.names.size(); ++i) out.text(i == 0 ? "" : " | ").text(k.names[i]);
      break;
    case KeyType::kChannelOrder:
      out.text(", allowed a permutation of AETR");
      break;
    default:
      out.text(", allowed ").i64(k.min_int).text("..").i64(k.max_int);
      if (k.power_of_two) out.text(", a power of two");
      break;
  }
}

}  // namespace radavoid::fw::config
