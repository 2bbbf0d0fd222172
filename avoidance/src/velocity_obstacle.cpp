#include "avoidance/velocity_obstacle.hpp"

#include <cmath>

#include "common/portable_math.hpp"

namespace radavoid::avoidance {

float norm(Vec2 a) noexcept {
  return std::sqrt(dot(a, a));
}

Vec2 rotated(Vec2 a, float angle_rad) noexcept {
  if (angle_rad == 0.0F) return a;
  float s = 0.0F;
  float c = 1.0F;
  repeatable::sincosf(angle_rad, s, c);
  return {c * a.x - s * a.y, s * a.x + c * a.y};
}

float time_to_collision_s(Vec2 rel_pos_m, Vec2 closing_vel_mps, float radius_m) noexcept {
  // |p - w t|^2 = R^2  <=>  |w|^2 t^2 - 2 (p.w) t + |p|^2 - R^2 = 0.
  const float c = dot(rel_pos_m, rel_pos_m) - radius_m * radius_m;
  if (c <= 0.0F) return 0.0F;  // already inside the grown disc
  const float b = dot(rel_pos_m, closing_vel_mps);
  if (b <= 0.0F) return kNoCollision_s;  // receding or tangential: distance never shrinks
  const float a = dot(closing_vel_mps, closing_vel_mps);
  const float disc = b * b - a * c;
  if (disc < 0.0F) return kNoCollision_s;  // passes wide
  // Smaller root, written as c / (b + sqrt(disc)) to avoid cancellation
  // when the disc is far compared with its radius (b ~ sqrt(disc)).
  return c / (b + std::sqrt(disc));
}

float closing_speed_mps(Vec2 rel_pos_m, Vec2 closing_vel_mps) noexcept {
  const float d = norm(rel_pos_m);
  if (!(d > 0.0F)) return norm(closing_vel_mps);  // at the centre: any motion counts as closing
  return dot(rel_pos_m, closing_vel_mps) / d;
}

ConeLegs cone_legs(Vec2 rel_pos_m, float radius_m) noexcept {
  const float d2 = dot(rel_pos_m, rel_pos_m);
  const float r2 = radius_m * radius_m;
  if (!(d2 > r2)) return {};
  const float d = std::sqrt(d2);
  const float sin_a = radius_m / d;
  const float cos_a = std::sqrt(d2 - r2) / d;
  const Vec2 u{rel_pos_m.x / d, rel_pos_m.y / d};
  return {{cos_a * u.x - sin_a * u.y, sin_a * u.x + cos_a * u.y},
          {cos_a * u.x + sin_a * u.y, -sin_a * u.x + cos_a * u.y},
          true};
}

Vec2 project_on_ray(Vec2 v, Vec2 apex, Vec2 dir) noexcept {
  const float t = dot(v - apex, dir);
  return t > 0.0F ? apex + t * dir : apex;
}

}  // namespace radavoid::avoidance
