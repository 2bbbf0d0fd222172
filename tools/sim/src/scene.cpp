#include "sim/scene.hpp"

#include <cmath>
#include <utility>

namespace radavoid::sim {

double norm(Vec3 a) noexcept {
  return std::sqrt(dot(a, a));
}

Trajectory::Trajectory(std::vector<Vec3> waypoints_m, double speed_mps)
    : waypoints_m_(std::move(waypoints_m)), speed_mps_(speed_mps > 0.0 ? speed_mps : 0.0) {
  if (waypoints_m_.empty()) waypoints_m_.push_back(Vec3{});
  start_s_.assign(waypoints_m_.size(), 0.0);
  for (std::size_t i = 1; i < waypoints_m_.size(); ++i) {
    const double leg_m = norm(waypoints_m_[i] - waypoints_m_[i - 1]);
    start_s_[i] = start_s_[i - 1] + (speed_mps_ > 0.0 ? leg_m / speed_mps_ : 0.0);
  }
  duration_s_ = speed_mps_ > 0.0 ? start_s_.back() : 0.0;
}

VehicleState Trajectory::state_at(double t_s) const noexcept {
  VehicleState s{};
  s.position_m = waypoints_m_.front();
  if (waypoints_m_.size() < 2 || speed_mps_ <= 0.0) {
    if (waypoints_m_.size() >= 2) {
      const Vec3 d = waypoints_m_[1] - waypoints_m_[0];
      s.yaw_rad = std::atan2(d.y, d.x);
    }
    return s;
  }
  std::size_t leg = 0;
  while (leg + 2 < waypoints_m_.size() && t_s >= start_s_[leg + 1]) ++leg;
  const Vec3 a = waypoints_m_[leg];
  const Vec3 b = waypoints_m_[leg + 1];
  const Vec3 d = b - a;
  const double leg_m = norm(d);
  const double leg_s = start_s_[leg + 1] - start_s_[leg];
  s.yaw_rad = std::atan2(d.y, d.x);
  if (leg_m <= 0.0 || leg_s <= 0.0) {
    s.position_m = b;
    return s;
  }
  double u = (t_s - start_s_[leg]) / leg_s;
  if (u < 0.0) u = 0.0;
  if (u >= 1.0) {
    s.position_m = b;  // end of the path: hover there
    return s;
  }
  s.position_m = a + u * d;
  s.velocity_mps = (speed_mps_ / leg_m) * d;
  return s;
}

}  // namespace radavoid::sim
