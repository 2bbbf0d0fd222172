#include "firmware/app/mission.hpp"

#include <cmath>

namespace radavoid::fw {

avoidance::Vec2 Mission::desired_mps(bool streaming, float own_vy_mps, float dt_s) noexcept {
  if (streaming) {
    lateral_offset_m_ += own_vy_mps * dt_s;
  } else {
    lateral_offset_m_ = 0.0F;
  }
  if (!std::isfinite(lateral_offset_m_)) lateral_offset_m_ = 0.0F;
  const float back_mps =
      std::fmax(-config_.cruise_speed_mps,
                std::fmin(config_.cruise_speed_mps, -config_.track_return_gain_per_s * lateral_offset_m_));
  return {config_.cruise_speed_mps, back_mps};
}

}  // namespace radavoid::fw
