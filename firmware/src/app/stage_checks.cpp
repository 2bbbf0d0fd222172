#include "firmware/app/stage_checks.hpp"

#include <cmath>
#include <cstddef>

namespace radavoid::fw {

std::int8_t stuck_adc_channel(const hal::RawFrame& frame) noexcept {
  const std::size_t n = frame.samples_per_chirp;
  const std::size_t chirps = frame.chirps_per_frame;
  if (n == 0U || chirps == 0U || frame.codes.size() != chirps * n * kNumAdcChannels) return kNoStuckChannel;
  const std::uint16_t* codes = frame.codes.data();
  for (std::size_t ch = 0; ch < kNumAdcChannels; ++ch) {
    const std::uint16_t first = codes[ch * n];
    bool moved = false;
    for (std::size_t c = 0; c < chirps && !moved; ++c) {
      const std::uint16_t* p = codes + (c * kNumAdcChannels + ch) * n;
      for (std::size_t k = 0; k < n; ++k) {
        if (p[k] != first) {
          moved = true;
          break;
        }
      }
    }
    if (!moved) return static_cast<std::int8_t>(ch);
  }
  return kNoStuckChannel;
}

bool all_finite(const dsp::DetectionList& detections) noexcept {
  for (std::size_t i = 0; i < detections.count && i < detections.items.size(); ++i) {
    const dsp::Detection& d = detections.items[i];
    if (!std::isfinite(d.range_m) || !std::isfinite(d.bearing_rad) || !std::isfinite(d.radial_velocity_mps) ||
        !std::isfinite(d.snr_db)) {
      return false;
    }
  }
  return true;
}

bool all_finite(const tracking::TrackList& tracks) noexcept {
  for (std::size_t i = 0; i < tracks.count && i < tracks.items.size(); ++i) {
    const tracking::Track& t = tracks.items[i];
    if (!std::isfinite(t.x_m) || !std::isfinite(t.y_m) || !std::isfinite(t.vx_mps) || !std::isfinite(t.vy_mps) ||
        !std::isfinite(t.vx_abs_mps) || !std::isfinite(t.vy_abs_mps)) {
      return false;
    }
    for (std::size_t r = 0; r < 2U; ++r) {
      for (std::size_t c = 0; c < 2U; ++c) {
        if (!std::isfinite(t.pos_cov_m2[r][c]) || !std::isfinite(t.vel_cov_m2ps2[r][c])) return false;
      }
    }
  }
  return true;
}

bool all_finite(const avoidance::VelocityCommand& command) noexcept {
  return std::isfinite(command.vx_mps) && std::isfinite(command.vy_mps);
}

bool all_finite(const avoidance::StickCommand& command) noexcept {
  return std::isfinite(command.vx_cmd_mps) && std::isfinite(command.vy_cmd_mps) &&
         std::isfinite(command.yaw_rate_cmd_dps);
}

}  // namespace radavoid::fw
