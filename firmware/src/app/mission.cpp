#include "firmware/app/mission.hpp"

#include <cmath>

namespace radavoid::fw {
namespace {

// The sideways acceleration the approach to the goal may ask for: half the
// planner's default max_accel_mps2 (the rest for the velocity obstacles).
constexpr float kTurnAccel_mps2 = 0.5F;
// Below this own speed the heading is undefined: no turn limit.
constexpr float kTurnMinSpeed_mps = 0.2F;
// A goal passed (along the line) closer than this is still flown to: the
// vehicle swept past it beside it (an avoidance left it off the line, too
// fast for the last turn). Farther, on along the line as without a goal.
constexpr float kGoalCapture_m = 2.0F;

}  // namespace

void Mission::forget() noexcept {
  along_m_ = 0.0F;
  lateral_offset_m_ = 0.0F;
  goal_reached_ = false;
  handover_s_ = 0.0F;
}

avoidance::Vec2 Mission::desired_mps(const MissionLink& link, avoidance::Vec2 own_mps, float dt_s) noexcept {
  // Dead-reckoned while our commands fly, and (mission_from_engagement)
  // during the hand-over before them: the pilot engaged (the switch not
  // reported off) and our stream not started yet. Once a stream of ours
  // ended, the pilot flies: forgotten until the switch is seen off again
  // (then the next engagement's hand-over counts) or our stream resumes.
  bool reckon = link.ours;
  if (link.ours) {
    handover_allowed_ = false;
  } else if (link.pilot_switch_off) {
    handover_allowed_ = true;
  } else if (was_ours_) {
    handover_allowed_ = false;  // our stream ended: the pilot took over
  } else if (handover_allowed_ && config_.mission_from_engagement) {
    reckon = true;
    handover_s_ += dt_s;
    if (handover_s_ > kMaxHandover_s) forget();  // a hand-over that never ends: start again from here
  }
  was_ours_ = link.ours;
  if (reckon) {
    along_m_ += own_mps.x * dt_s;
    lateral_offset_m_ += own_mps.y * dt_s;
  } else {
    forget();
  }
  if (!std::isfinite(along_m_) || !std::isfinite(lateral_offset_m_)) {
    along_m_ = 0.0F;
    lateral_offset_m_ = 0.0F;
  }
  aiming_ = false;
  if (config_.goal_ahead_m > 0.0F && !goal_reached_) {
    const float dx = config_.goal_ahead_m - along_m_;
    const float dy = config_.goal_left_m - lateral_offset_m_;
    const float d = std::sqrt(dx * dx + dy * dy);
    if (d <= config_.goal_radius_m) {
      goal_reached_ = true;  // reached: on along the line
    } else {
      aiming_ = dx > 0.0F || d <= kGoalCapture_m;
    }
  }
  return aiming_ ? to_goal(own_mps) : to_line();
}

avoidance::Vec2 Mission::to_line() const noexcept {
  const float cruise = config_.cruise_speed_mps;
  const float back_mps = std::fmax(-cruise, std::fmin(cruise, -config_.track_return_gain_per_s * lateral_offset_m_));
  return {cruise, back_mps};
}

avoidance::Vec2 Mission::to_goal(avoidance::Vec2 own_mps) const noexcept {
  // The goal in the line's frame, less the dead-reckoned position.
  const float dx = config_.goal_ahead_m - along_m_;
  const float dy = config_.goal_left_m - lateral_offset_m_;
  const float d = std::sqrt(dx * dx + dy * dy);
  // A goal off the own velocity by an angle theta at distance d is reached
  // on the circle tangent to the velocity through it, of radius
  // d / (2 sin theta): no faster than sqrt(a r) there, or the vehicle sweeps
  // past it (an avoidance that left it beside the line close before the
  // goal). Straight at the goal, or turned onto it, the cruise speed.
  float speed = config_.cruise_speed_mps;
  const float own = std::sqrt(own_mps.x * own_mps.x + own_mps.y * own_mps.y);
  if (own > kTurnMinSpeed_mps) {
    const float sin_theta = std::fabs(own_mps.x * dy - own_mps.y * dx) / (own * d);
    const float cos_theta = (own_mps.x * dx + own_mps.y * dy) / (own * d);
    // Behind the vehicle's velocity (cos < 0): the tightest turn, radius d / 2.
    const float s = cos_theta < 0.0F ? 1.0F : sin_theta;
    const float turn_mps = std::sqrt(kTurnAccel_mps2 * d / (2.0F * (s > 1e-6F ? s : 1e-6F)));
    if (turn_mps < speed) speed = turn_mps;
  }
  const float k = speed / d;  // d > goal_radius_m >= 0 here
  return {k * dx, k * dy};
}

}  // namespace radavoid::fw
