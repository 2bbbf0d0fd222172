#include "firmware/app/mission.hpp"

#include <cmath>

namespace radavoid::fw {

avoidance::Vec2 Mission::desired_mps(bool streaming, avoidance::Vec2 own_mps, float dt_s) noexcept {
  if (streaming) {
    along_m_ += own_mps.x * dt_s;
    lateral_offset_m_ += own_mps.y * dt_s;
  } else {
    along_m_ = 0.0F;
    lateral_offset_m_ = 0.0F;
  }
  if (!std::isfinite(along_m_) || !std::isfinite(lateral_offset_m_)) {
    along_m_ = 0.0F;
    lateral_offset_m_ = 0.0F;
  }
  aiming_ = config_.goal_ahead_m > 0.0F && along_m_ < config_.goal_ahead_m;
  return aiming_ ? to_goal() : to_line();
}

avoidance::Vec2 Mission::to_line() const noexcept {
  const float cruise = config_.cruise_speed_mps;
  const float back_mps = std::fmax(-cruise, std::fmin(cruise, -config_.track_return_gain_per_s * lateral_offset_m_));
  return {cruise, back_mps};
}

avoidance::Vec2 Mission::to_goal() const noexcept {
  // The goal in the line's frame, less the dead-reckoned position.
  const float dx = config_.goal_ahead_m - along_m_;  // > 0 here
  const float dy = config_.goal_left_m - lateral_offset_m_;
  const float d = std::sqrt(dx * dx + dy * dy);
  const float k = config_.cruise_speed_mps / d;  // d >= dx > 0
  return {k * dx, k * dy};
}

}  // namespace radavoid::fw
