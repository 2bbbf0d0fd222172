#pragma once
/// @file
/// The mission: the velocity the vehicle should fly when nothing is in the
/// way. Straight ahead at the cruise speed, and back onto the line the
/// vehicle was on when our commands took over (the paper's manoeuvre:
/// sideways, then resume). The sideways offset is dead-reckoned from the
/// own-velocity estimate while our commands stream, and forgotten when they
/// do not (the pilot keeps authority through the FC's override switch).

#include "avoidance/velocity_obstacle.hpp"
#include "firmware/config/config.hpp"

namespace radavoid::fw {

class Mission {
 public:
  /// `config`: the application's configuration in force (cruise_speed_mps,
  /// track_return_gain_per_s).
  explicit Mission(const config::AppConfig& config) noexcept : config_(config) {}
  Mission(const Mission&) = delete;
  Mission& operator=(const Mission&) = delete;

  /// One frame, `dt_s` after the previous one: `streaming` while our
  /// commands are streamed to the FC, `own_vy_mps` the own velocity's
  /// sideways component (body y). Returns the desired velocity (body frame):
  /// x the cruise speed, y back towards the line, at most the cruise speed.
  [[nodiscard]] avoidance::Vec2 desired_mps(bool streaming, float own_vy_mps, float dt_s) noexcept;
  /// Body y since our commands took over (dead-reckoned; 0 when not streaming).
  [[nodiscard]] float lateral_offset_m() const noexcept { return lateral_offset_m_; }

 private:
  const config::AppConfig& config_;
  float lateral_offset_m_ = 0.0F;
};

}  // namespace radavoid::fw
