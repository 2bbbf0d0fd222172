#pragma once
/// @file
/// The mission: the velocity the vehicle should fly when nothing is in the
/// way. The position since our commands took over (the pilot's line: body x
/// ahead, y left, at that moment) is dead-reckoned from the own-velocity
/// estimate while our commands stream, and forgotten when they do not (the
/// pilot keeps authority through the FC's override switch).
///  - With a goal (goal_ahead_m > 0): straight at the goal point at the
///    cruise speed (slower only as much as the turn onto it needs: at most
///    1 m/s^2 sideways), wherever an avoidance left the vehicle: the line is only
///    the pilot's intent, the goal is what counts. The planner's velocity
///    obstacles keep it clear of what was just passed. Once the goal is
///    reached (within goal_radius_m), or passed (along the line) and more
///    than 2 m away, on along the line as without a goal; a goal passed
///    closer (swept past beside it) is turned back to (the planner slows
///    toward directions the radar has not seen).
///  - Without a goal: straight ahead at the cruise speed, and back onto the
///    line (the paper's manoeuvre: sideways, then resume) at
///    track_return_gain_per_s x the offset.
///
/// Body frame throughout (the shaper holds the heading found at engagement).

#include "avoidance/velocity_obstacle.hpp"
#include "firmware/config/config.hpp"

namespace radavoid::fw {

class Mission {
 public:
  /// `config`: the application's configuration in force (cruise_speed_mps,
  /// track_return_gain_per_s, goal_ahead_m, goal_left_m).
  explicit Mission(const config::AppConfig& config) noexcept : config_(config) {}
  Mission(const Mission&) = delete;
  Mission& operator=(const Mission&) = delete;

  /// One frame, `dt_s` after the previous one: `streaming` while our
  /// commands are streamed to the FC, `own_mps` the own-velocity estimate
  /// (body frame). Returns the desired velocity (body frame), at most the
  /// cruise speed sideways.
  [[nodiscard]] avoidance::Vec2 desired_mps(bool streaming, avoidance::Vec2 own_mps, float dt_s) noexcept;
  /// Body y since our commands took over (dead-reckoned; 0 when not streaming).
  [[nodiscard]] float lateral_offset_m() const noexcept { return lateral_offset_m_; }
  /// Body x since our commands took over (dead-reckoned; 0 when not streaming).
  [[nodiscard]] float along_m() const noexcept { return along_m_; }
  /// True while the desired velocity aims at the goal point.
  [[nodiscard]] bool aiming_at_goal() const noexcept { return aiming_; }
  /// True once the goal was within goal_radius_m (until the stream stops).
  [[nodiscard]] bool goal_reached() const noexcept { return goal_reached_; }

 private:
  [[nodiscard]] avoidance::Vec2 to_line() const noexcept;
  [[nodiscard]] avoidance::Vec2 to_goal(avoidance::Vec2 own_mps) const noexcept;

  const config::AppConfig& config_;
  float lateral_offset_m_ = 0.0F;
  float along_m_ = 0.0F;
  bool aiming_ = false;
  bool goal_reached_ = false;
};

}  // namespace radavoid::fw
