// The closed-loop flight both planner wall tests use (test_planner_gap.cpp,
// test_planner_way_round.cpp): walls written as segments, a vehicle that
// starts at the origin heading +x and follows the planner's command through
// the FC's first-order velocity lag, and what the expectations are about
// (the distance from the vehicle's disc to the walls, where it crossed the
// wall's line). Test code only.
#pragma once

#include <cmath>
#include <vector>

#include "avoidance/planner.hpp"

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
