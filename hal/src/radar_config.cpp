#include "hal/radar_config_keys.hpp"
#include "hal/radar_front_end.hpp"

namespace radavoid::hal {
namespace {

// The LMX2491 ramp programme needs 100 us to ramp down and 100 us to settle
// between up-chirps. Each field's own range: kRadarKeys.
constexpr std::uint32_t kRampDownAndSettle_us = 200;
constexpr std::uint64_t kIsmHigh_hz = 24'225'000'000ULL;

}  // namespace

const char* radar_config_problem(const RadarConfig& c) noexcept {
  if (keys::first_out_of_range(kRadarKeys, c) != nullptr) {
    return "a radar key is outside its range (chirps_per_frame, samples_per_chirp, sample_rate_hz, chirp_time_us, "
           "chirp_repetition_us, frame_period_ms, start_frequency_hz, bandwidth_hz, pga_gain_code)";
  }
  // Every sample instant n / fs (n = 0..N-1) must lie inside the up-chirp:
  // (N - 1) / fs <= T_chirp. (The stock 64 samples at 213 333 Hz span
  // 295.3 us of a 300 us chirp.)
  const std::uint64_t last_sample_x_rate_us = (static_cast<std::uint64_t>(c.samples_per_chirp) - 1U) * 1'000'000ULL;
  if (last_sample_x_rate_us > static_cast<std::uint64_t>(c.chirp_time_us) * c.sample_rate_hz) {
    return "the samples do not fit in the chirp: (samples_per_chirp - 1) / sample_rate_hz > chirp_time_us";
  }
  if (c.chirp_repetition_us < c.chirp_time_us + kRampDownAndSettle_us) {
    return "chirp_repetition_us must be at least chirp_time_us + 200 (ramp down and settle)";
  }
  const std::uint64_t frame_active_us = static_cast<std::uint64_t>(c.chirps_per_frame) * c.chirp_repetition_us;
  if (static_cast<std::uint64_t>(c.frame_period_ms) * 1000ULL < frame_active_us) {
    return "frame_period_ms must hold chirps_per_frame x chirp_repetition_us";
  }
  if (c.start_frequency_hz + c.bandwidth_hz > kIsmHigh_hz) {
    return "the ramp must stay inside 24.025..24.225 GHz: start_frequency_hz + bandwidth_hz <= 24225000000";
  }
  return nullptr;
}

RadarStatus validate(const RadarConfig& c) noexcept {
  return radar_config_problem(c) == nullptr ? RadarStatus::kOk : RadarStatus::kInvalidConfig;
}

}  // namespace radavoid::hal
