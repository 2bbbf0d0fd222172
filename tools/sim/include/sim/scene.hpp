#pragma once
/// @file
/// The scene: objects in the arena and the vehicle that carries the radar.
/// The caller owns the vehicle state and sets it before every frame (the
/// closed-loop simulation integrates its own dynamics; tests use a
/// Trajectory). Objects move with constant velocity from their position at
/// t = 0 s (arena time).

#include <cstdint>
#include <vector>

#include "sim/sim_params.hpp"

namespace radavoid::sim {

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};
[[nodiscard]] constexpr Vec3 operator+(Vec3 a, Vec3 b) noexcept {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
[[nodiscard]] constexpr Vec3 operator-(Vec3 a, Vec3 b) noexcept {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
[[nodiscard]] constexpr Vec3 operator*(double s, Vec3 a) noexcept {
  return {s * a.x, s * a.y, s * a.z};
}
[[nodiscard]] constexpr double dot(Vec3 a, Vec3 b) noexcept {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
[[nodiscard]] double norm(Vec3 a) noexcept;

/// Vehicle state at one instant (arena frame). Within a frame the simulator
/// extrapolates it with the velocity and the yaw rate.
struct VehicleState {
  Vec3 position_m{0.0, 0.0, 1.0};  ///< reference point; z is the height above the floor
  Vec3 velocity_mps{};
  double yaw_rad = 0.0;
  double pitch_rad = 0.0;  ///< positive nose up
  double roll_rad = 0.0;   ///< positive right side down
  double yaw_rate_radps = 0.0;
};

/// A vertical cylinder standing on the floor (an extended target).
struct Pole {
  double x_m = 0.0;  ///< centre at t = 0
  double y_m = 0.0;
  double radius_m = 0.25;
  double height_m = 2.0;
  double rcs_m2 = 1.0;  ///< total RCS, shared by its scattering points (cardboard tube, 0.5 m) [typ]
  double vx_mps = 0.0;
  double vy_mps = 0.0;
};

/// A walking person: body position at t = 0 and walking velocity (the body
/// faces the direction of walking; a standing person has no limb motion).
struct Person {
  double x_m = 0.0;
  double y_m = 0.0;
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  double gait_phase_rad = 0.0;  ///< phase of the gait cycle at t = 0
};

/// A vertical wall from (x0, y0) to (x1, y1), standing on the floor:
/// a specular (mirror) return where the perpendicular from the radar meets it,
/// with the equivalent RCS of a plane, pi R^2 |Gamma|^2, plus diffuse cells.
struct Wall {
  double x0_m = 0.0;
  double y0_m = 0.0;
  double x1_m = 1.0;
  double y1_m = 0.0;
  double height_m = 2.5;
  double reflection_coefficient = 0.3;  ///< |Gamma| of the specular return (drywall ~0.3) [typ]
  double vx_mps = 0.0;
  double vy_mps = 0.0;
};

struct Scene {
  std::vector<Pole> poles;
  std::vector<Person> people;
  std::vector<Wall> walls;
  /// Ideal point targets (tests, calibration): position at t = 0 (arena), velocity, RCS.
  struct PointTarget {
    Vec3 position_m{};
    Vec3 velocity_mps{};
    double rcs_m2 = 1.0;
  };
  std::vector<PointTarget> points;
};

/// A piecewise-linear path at constant speed, for tests and demos: the
/// vehicle flies from waypoint to waypoint, its yaw along the path.
class Trajectory {
 public:
  /// At least one waypoint; speed >= 0 (0: it hovers at the first one).
  Trajectory(std::vector<Vec3> waypoints_m, double speed_mps);
  [[nodiscard]] VehicleState state_at(double t_s) const noexcept;
  [[nodiscard]] double duration_s() const noexcept { return duration_s_; }

 private:
  std::vector<Vec3> waypoints_m_;
  std::vector<double> start_s_;  ///< arrival time at each waypoint
  double speed_mps_ = 0.0;
  double duration_s_ = 0.0;
};

}  // namespace radavoid::sim
