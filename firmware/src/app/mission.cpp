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
// The goal counts as reached within goal_radius_m: with
// mission_from_engagement the approach aims to pass within this share of it
// (the rest for the dead reckoning's error: 0.14 m mean, 0.2 m at most in the
// simulator). Without it the error is larger than the radius (0.46 m mean):
// aimed at the goal point.
constexpr float kCaptureShare = 0.5F;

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
  const float d = std::sqrt(dx * dx + dy * dy);  // d > goal_radius_m >= 0 here
  avoidance::Vec2 aim{dx / d, dy / d};
  float reach_m = d;
  float speed = config_.cruise_speed_mps;
  const float own = std::sqrt(own_mps.x * own_mps.x + own_mps.y * own_mps.y);
  if (own > kTurnMinSpeed_mps && std::isfinite(own)) {
    const avoidance::Vec2 u{own_mps.x / own, own_mps.y / own};
    // Goal capture: the directions that pass within r_c = kCaptureShare x
    // goal_radius_m of the goal lie within asin(r_c / d) of it. The own
    // velocity inside that cone is kept (no turn); outside it, the cone's
    // edge nearer the own velocity, reached at the tangent point (d cos).
    // Aiming at the centre turned farther than the goal needs, and an
    // avoidance that left the vehicle beside the line close before the goal
    // slowed it for that turn.
    const float sin_c = config_.mission_from_engagement ? kCaptureShare * config_.goal_radius_m / d : 0.0F;
    const float cos_c = std::sqrt(1.0F - sin_c * sin_c);
    const float c = dot(u, aim);
    if (c >= cos_c) {
      aim = u;
      reach_m = c * d;
    } else {
      const float side = cross(aim, u) >= 0.0F ? 1.0F : -1.0F;
      aim = {cos_c * aim.x - side * sin_c * aim.y, side * sin_c * aim.x + cos_c * aim.y};
      reach_m = cos_c * d;
    }
    // An aim off the own velocity by an angle theta, reached in reach_m, is
    // on the circle tangent to the velocity through that point, of radius
    // reach_m / (2 sin theta): no faster than sqrt(a r) there, or the vehicle
    // sweeps past it. Straight at it, or turned onto it, the cruise speed.
    const float sin_theta = std::fabs(cross(u, aim));
    // Behind the vehicle's velocity (cos < 0): the tightest turn, radius reach_m / 2.
    const float s = dot(u, aim) < 0.0F ? 1.0F : sin_theta;
    const float turn_mps = std::sqrt(kTurnAccel_mps2 * reach_m / (2.0F * (s > 1e-6F ? s : 1e-6F)));
    if (turn_mps < speed) speed = turn_mps;
  }
  return speed * aim;
}

}  // namespace radavoid::fw
