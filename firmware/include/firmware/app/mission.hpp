#pragma once
/// @file
/// The mission: the velocity the vehicle should fly when nothing is in the
/// way. The position since the engagement point (the pilot's line: body x
/// ahead, y left, at that moment) is dead-reckoned from the own-velocity
/// estimate while our commands fly, and forgotten when the pilot has
/// authority (the FC's override switch reported off, or our stream ended).
/// The engagement point: with mission_from_engagement, where the pilot
/// handed over (the first frame the switch was not reported off, at most
/// kMaxHandover_s before our stream started: the flight in between, on the
/// pilot's sticks, counts); without it, where our stream started.
///  - With a goal (goal_ahead_m > 0): straight at the goal point at the
///    cruise speed (slower only as much as the turn onto it needs: at most
///    1 m/s^2 sideways), wherever an avoidance left the vehicle: the line is only
///    the pilot's intent, the goal is what counts. The planner's velocity
///    obstacles keep it clear of what was just passed. With
///    mission_from_engagement (its dead reckoning within half goal_radius_m)
///    aimed to pass within half goal_radius_m of the goal rather than at it
///    (goal capture: the own velocity kept inside that cone, else its edge
///    nearer the own velocity). Once the goal is reached (within goal_radius_m), or passed (along the line) and more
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

/// Who flies the vehicle this frame, as the FC link tells.
struct MissionLink {
  /// Our commands fly: streamed, and the FC not known to ignore them.
  bool ours = false;
  /// The pilot's override switch is reported off (the pilot flies).
  bool pilot_switch_off = false;
};

/// The longest hand-over (the pilot engaged, our stream not started yet)
/// dead-reckoned; a longer one starts again from where it then is.
inline constexpr float kMaxHandover_s = 2.0F;

class Mission {
 public:
  /// `config`: the application's configuration in force (cruise_speed_mps,
  /// track_return_gain_per_s, goal_ahead_m, goal_left_m).
  explicit Mission(const config::AppConfig& config) noexcept : config_(config) {}
  Mission(const Mission&) = delete;
  Mission& operator=(const Mission&) = delete;

  /// One frame, `dt_s` after the previous one: `link` who flies the
  /// vehicle, `own_mps` the own-velocity estimate (body frame). Returns the
  /// desired velocity (body frame), at most the cruise speed sideways.
  [[nodiscard]] avoidance::Vec2 desired_mps(const MissionLink& link, avoidance::Vec2 own_mps, float dt_s) noexcept;
  /// Body y since the engagement point (dead-reckoned; 0 while the pilot has authority).
  [[nodiscard]] float lateral_offset_m() const noexcept { return lateral_offset_m_; }
  /// Body x since the engagement point (dead-reckoned; 0 while the pilot has authority).
  [[nodiscard]] float along_m() const noexcept { return along_m_; }
  /// True while the desired velocity aims at the goal point.
  [[nodiscard]] bool aiming_at_goal() const noexcept { return aiming_; }
  /// True once the goal was within goal_radius_m (until the stream stops).
  [[nodiscard]] bool goal_reached() const noexcept { return goal_reached_; }

 private:
  void forget() noexcept;
  [[nodiscard]] avoidance::Vec2 to_line() const noexcept;
  [[nodiscard]] avoidance::Vec2 to_goal(avoidance::Vec2 own_mps) const noexcept;

  const config::AppConfig& config_;
  float lateral_offset_m_ = 0.0F;
  float along_m_ = 0.0F;
  bool aiming_ = false;
  bool goal_reached_ = false;
  bool was_ours_ = false;         ///< our commands flew in the last frame
  bool handover_allowed_ = true;  ///< a hand-over may start (until a stream of ours ends)
  float handover_s_ = 0.0F;       ///< time dead-reckoned before our stream started
};

}  // namespace radavoid::fw
