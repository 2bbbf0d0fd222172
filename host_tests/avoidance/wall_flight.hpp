// The closed-loop flight the planner wall tests use (test_planner_gap.cpp,
// test_planner_way_round.cpp, test_planner_wall_follow.cpp): walls written as segments, a vehicle that
// starts at the origin heading +x and follows the planner's command through
// the FC's first-order velocity lag, and what the expectations are about
// (the distance from the vehicle's disc to the walls, where it crossed the
// wall's line). Test code only.
#pragma once

#include <cmath>
#include <vector>

#include "avoidance/planner.hpp"
#include "tracking/world_model.hpp"

namespace radavoid::avoidance::test {

struct Segment {
  double ax, ay, bx, by;
};

inline double segment_distance(double px, double py, const Segment& s) {
  const double dx = s.bx - s.ax;
  const double dy = s.by - s.ay;
  double t = ((px - s.ax) * dx + (py - s.ay) * dy) / (dx * dx + dy * dy);
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  return std::hypot(px - (s.ax + t * dx), py - (s.ay + t * dy));
}

inline constexpr double kPi = 3.14159265358979323846;

// The ideal occupancy seen from (px, py), heading +x: per sector the nearest
// wall point (walls sampled every 1 cm). The seen-empty record of the view's
// sectors: free up to that point, or to 5 m where there is none; with
// `openings_looked_through` false, a sector of the view without a wall point
// was not looked through (the radar saw nothing there because it did not
// look: free to 0 m, the record old). The points' sigma: point_sigma_m.
inline tracking::WorldView true_view(const std::vector<Segment>& walls, double px, double py,
                                     bool openings_looked_through = true, float point_sigma_m = 0.1F) {
  tracking::WorldView v{};
  double best[kWorldSectors];
  double bx[kWorldSectors];
  double by[kWorldSectors];
  for (double& b : best) b = 1e9;
  for (const Segment& s : walls) {
    const double len = std::hypot(s.bx - s.ax, s.by - s.ay);
    const int n = static_cast<int>(len / 0.01);
    for (int i = 0; i <= n; ++i) {
      const double t = static_cast<double>(i) / n;
      const double x = s.ax + t * (s.bx - s.ax) - px;
      const double y = s.ay + t * (s.by - s.ay) - py;
      const double r = std::hypot(x, y);
      if (r < 0.5 || r > 5.0) continue;
      double a = std::atan2(y, x);
      if (a < 0.0) a += 2.0 * kPi;
      auto k = static_cast<std::size_t>(a / (2.0 * kPi) * kWorldSectors);
      if (k >= kWorldSectors) k = kWorldSectors - 1;
      if (r < best[k]) {
        best[k] = r;
        bx[k] = x;
        by[k] = y;
      }
    }
  }
  for (std::size_t k = 0; k < kWorldSectors; ++k) {
    const double centre = (static_cast<double>(k) + 0.5) * 2.0 * kPi / kWorldSectors;
    const double rel = centre > kPi ? centre - 2.0 * kPi : centre;
    const bool in_view = std::fabs(rel) < 1.134;
    v.observed_age_s[k] = in_view ? 0.0F : 100.0F;
    const bool looked = in_view && (best[k] < 1e8 || openings_looked_through);
    v.free_range_m[k] = looked ? static_cast<float>(best[k] < 5.0 ? best[k] : 5.0) : 0.0F;
    v.free_age_s[k] = looked ? 0.0F : 100.0F;
    if (best[k] > 1e8) continue;
    tracking::WorldObstacle& w = v.items[v.count++];
    w.x_m = static_cast<float>(bx[k]);
    w.y_m = static_cast<float>(by[k]);
    w.pos_cov_m2[0][0] = w.pos_cov_m2[1][1] = point_sigma_m * point_sigma_m;  // the world model's: 0.1 m and up
    w.radius_m = 0.05F;
    w.id = static_cast<std::uint16_t>(tracking::kWorldPointIdBase + k);
    w.kind = tracking::WorldObstacleKind::kPoint;
    w.is_static = true;
    w.in_view = true;
  }
  v.directions_known = true;
  return v;
}

inline constexpr double kFrameDt_s = 0.05;
inline constexpr double kFcLag_s = 0.2;  // the FC's velocity loop

struct Flight {
  double min_clearance_m = 1e9;  ///< vehicle disc to the nearest wall
  double x_m = 0.0;
  double y_m = 0.0;
  double y_at_wall_m = 1e9;     ///< lateral position where the vehicle crossed x = wall_x (1e9: never)
  double time_at_wall_s = 1e9;  ///< when it crossed
  double speed_mps = 0.0;       ///< at the end
  int lateral_switches = 0;     ///< sign changes of the lateral velocity (|vy| > 0.1 m/s) before the wall
};

struct Vehicle {
  double px = 0.0, py = 0.0, vx = 0.0, vy = 0.0;
};

// Frame `k` of the flight: the command through the lag, the move, the
// crossing of x = wall_x, the lateral switches before it, the clearance.
inline void advance(Vehicle& v, const VelocityCommand& cmd, const std::vector<Segment>& walls, double wall_x,
                    double vehicle_radius_m, int k, int& side, Flight& f) {
  v.vx += (static_cast<double>(cmd.vx_mps) - v.vx) * kFrameDt_s / kFcLag_s;
  v.vy += (static_cast<double>(cmd.vy_mps) - v.vy) * kFrameDt_s / kFcLag_s;
  const double nx = v.px + v.vx * kFrameDt_s;
  const double ny = v.py + v.vy * kFrameDt_s;
  if (v.px < wall_x && nx >= wall_x && f.y_at_wall_m > 1e8) {
    f.y_at_wall_m = ny;
    f.time_at_wall_s = (k + 1) * kFrameDt_s;
  }
  v.px = nx;
  v.py = ny;
  if (v.px < wall_x && std::fabs(v.vy) > 0.1) {
    const int s = v.vy > 0.0 ? 1 : -1;
    if (side != 0 && s != side) ++f.lateral_switches;
    side = s;
  }
  for (const Segment& s : walls) {
    f.min_clearance_m = std::fmin(f.min_clearance_m, segment_distance(v.px, v.py, s) - vehicle_radius_m);
  }
  f.x_m = v.px;
  f.y_m = v.py;
  f.speed_mps = std::hypot(v.vx, v.vy);
}

}  // namespace radavoid::avoidance::test
