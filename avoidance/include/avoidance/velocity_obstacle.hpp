#pragma once
/// @file
/// Analytic geometry of truncated velocity obstacles (Fiorini and Shiller
/// 1998) in the horizontal plane, body frame (x forward, y left, metres,
/// metres per second). The vehicle is shrunk to a point and the obstacle
/// grown by the vehicle's radius (Minkowski sum), so one obstacle is a disc
/// of radius `radius_m` at `rel_pos` (obstacle centre minus vehicle centre).
///
/// Why analytic here and not libccd: a point moving on a straight line
/// against a disc has a closed-form first contact (a quadratic), exact and
/// about 30 instructions, where an MPR query costs about 900 and answers only
/// "touch or not". libccd is used where no closed form exists (the k-sigma
/// ellipse of an anisotropic position covariance, see swept_disc_check.hpp).

#include <limits>

namespace radavoid::avoidance {

struct Vec2 {
  float x = 0.0F;
  float y = 0.0F;
};

[[nodiscard]] constexpr Vec2 operator+(Vec2 a, Vec2 b) noexcept {
  return {a.x + b.x, a.y + b.y};
}
[[nodiscard]] constexpr Vec2 operator-(Vec2 a, Vec2 b) noexcept {
  return {a.x - b.x, a.y - b.y};
}
[[nodiscard]] constexpr Vec2 operator*(float s, Vec2 a) noexcept {
  return {s * a.x, s * a.y};
}
[[nodiscard]] constexpr float dot(Vec2 a, Vec2 b) noexcept {
  return a.x * b.x + a.y * b.y;
}
/// z component of a x b: > 0 when b points to the left of a.
[[nodiscard]] constexpr float cross(Vec2 a, Vec2 b) noexcept {
  return a.x * b.y - a.y * b.x;
}
[[nodiscard]] float norm(Vec2 a) noexcept;
/// a turned by angle_rad counter-clockwise (a itself, bit for bit, at 0).
[[nodiscard]] Vec2 rotated(Vec2 a, float angle_rad) noexcept;

/// "Never" as a time to collision.
inline constexpr float kNoCollision_s = std::numeric_limits<float>::infinity();

/// First time t >= 0 at which a point leaving the origin with velocity
/// `closing_vel_mps` (vehicle velocity minus obstacle velocity) is within
/// `radius_m` of `rel_pos_m`: 0 when already inside (|rel_pos| <= radius),
/// kNoCollision_s when it never gets there (receding, tangential, or passing
/// wide). Inputs must be finite, radius > 0.
[[nodiscard]] float time_to_collision_s(Vec2 rel_pos_m, Vec2 closing_vel_mps, float radius_m) noexcept;

/// Rate at which the distance to the obstacle centre shrinks (m/s, > 0 when
/// closing in) for a closing velocity; the direction of rel_pos only.
[[nodiscard]] float closing_speed_mps(Vec2 rel_pos_m, Vec2 closing_vel_mps) noexcept;

/// Unit directions of the two legs of the collision cone of a disc of
/// `radius_m` at `rel_pos_m` (|rel_pos| > radius): `left` is the leg rotated
/// counter-clockwise from the line of sight. `valid` is false when the origin
/// is inside the disc (no cone).
struct ConeLegs {
  Vec2 left;
  Vec2 right;
  bool valid = false;
};
[[nodiscard]] ConeLegs cone_legs(Vec2 rel_pos_m, float radius_m) noexcept;

/// Closest point to `v` on the ray from `apex` along unit direction `dir`
/// (the projection onto one leg of a cone), clamped to the ray's start.
[[nodiscard]] Vec2 project_on_ray(Vec2 v, Vec2 apex, Vec2 dir) noexcept;

}  // namespace radavoid::avoidance
