// Part "lookfirst": the planner with the nose turned (VelocityCommand::look).
// A closed loop written here: walls as segments; the vehicle's velocity over
// ground follows the body command turned with its nose through the FC's
// first-order lag; its nose turns toward a look request at the shaper's
// rule (1 deg/s per degree, at most 30 deg/s) and back to the held heading
// (+x) without one. The world view is an ideal world model's: each world
// sector's nearest wall point once that sector has been in the 65 degree
// half view, the sectors' observed ages from when each was last in view, in
// the body frame of the turned nose (heading_rad). The expectations are the
// unobserved rule checked against this bookkeeping (no command faster than
// unobserved_speed_mps toward a direction not in view for
// unobserved_age_s), the clearance to the true walls, and the time past the
// wall; never the planner's own output.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "avoidance/planner.hpp"
#include "tracking/world_model.hpp"
#include "wall_flight.hpp"

namespace radavoid::avoidance {
namespace {

using test::kFcLag_s;
using test::kFrameDt_s;
using test::kPi;
using test::Segment;
using test::segment_distance;

constexpr double kHalfView_rad = 1.134;  // 65 degrees
constexpr double kYawGain_per_s = 1.0;
constexpr double kYawRateLimit_rps = 30.0 * kPi / 180.0;

double wrap(double a) {
  while (a > kPi) a -= 2.0 * kPi;
  while (a <= -kPi) a += 2.0 * kPi;
  return a;
}

std::size_t sector_of(double world_bearing) {
  double a = std::fmod(world_bearing, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  auto k = static_cast<std::size_t>(a / (2.0 * kPi) * static_cast<double>(kWorldSectors));
  return k < kWorldSectors ? k : kWorldSectors - 1;
}

struct LookFlight {
  double px = 0.0, py = 0.0, vx = 0.0, vy = 0.0, psi = 0.0;  // world frame; psi CCW from +x
  double t_s = 0.0;
  double last_seen_s[kWorldSectors];  // model time each sector was last in view (-1e9: never)
  double min_clearance_m = 1e9;
  double fastest_unobserved_mps = 0.0;  ///< command speed toward a direction the view says is unobserved
  double fastest_sideways_mps = 0.0;    ///< world |vy| while in front of the wall
  double largest_nose_rad = 0.0;
  double past_wall_s = 1e9;  ///< when x passed wall_x + 0.5
  PlannerCounters counters{};
  LookFlight() {
    for (double& s : last_seen_s) s = -1e9;
  }
};

tracking::WorldView view_of(const std::vector<Segment>& walls, LookFlight& f) {
  tracking::WorldView v{};
  for (std::size_t k = 0; k < kWorldSectors; ++k) {
    const double centre = (static_cast<double>(k) + 0.5) * 2.0 * kPi / static_cast<double>(kWorldSectors);
    if (std::fabs(wrap(centre - f.psi)) < kHalfView_rad) f.last_seen_s[k] = f.t_s;
    v.observed_age_s[k] = static_cast<float>(f.t_s - f.last_seen_s[k]);
    v.free_age_s[k] = 100.0F;
  }
  double best[kWorldSectors];
  double bx[kWorldSectors];
  double by[kWorldSectors];
  for (double& b : best) b = 1e9;
  for (const Segment& s : walls) {
    const int n = static_cast<int>(std::hypot(s.bx - s.ax, s.by - s.ay) / 0.01);
    for (int i = 0; i <= n; ++i) {
      const double u = static_cast<double>(i) / n;
      const double x = s.ax + u * (s.bx - s.ax) - f.px;
      const double y = s.ay + u * (s.by - s.ay) - f.py;
      const double r = std::hypot(x, y);
      if (r < 0.5 || r > 5.0) continue;
      const std::size_t k = sector_of(std::atan2(y, x));
      if (f.last_seen_s[k] < -1e8 || r >= best[k]) continue;  // never looked at: not in the model
      best[k] = r;
      bx[k] = x;
      by[k] = y;
    }
  }
  const double c = std::cos(f.psi);
  const double sn = std::sin(f.psi);
  for (std::size_t k = 0; k < kWorldSectors; ++k) {
    if (best[k] > 1e8) continue;
    tracking::WorldObstacle& w = v.items[v.count++];
    w.x_m = static_cast<float>(c * bx[k] + sn * by[k]);
    w.y_m = static_cast<float>(-sn * bx[k] + c * by[k]);
    w.pos_cov_m2[0][0] = w.pos_cov_m2[1][1] = 0.01F;
    w.radius_m = 0.05F;
    w.id = static_cast<std::uint16_t>(tracking::kWorldPointIdBase + k);
    w.kind = tracking::WorldObstacleKind::kPoint;
    w.is_static = true;
  }
  v.heading_rad = static_cast<float>(f.psi < 0.0 ? f.psi + 2.0 * kPi : f.psi);
  v.directions_known = true;
  return v;
}

// From the origin, nose +x, asked for `speed` toward +x (world: the mission's
// line, turned into the body frame of the nose).
LookFlight fly(const PlannerConfig& c, const std::vector<Segment>& walls, double wall_x, float speed_mps, int frames) {
  Planner p;
  EXPECT_EQ(p.init(c), PlannerStatus::kOk);
  LookFlight f;
  for (int k = 0; k < frames; ++k) {
    const tracking::WorldView v = view_of(walls, f);
    const double cs = std::cos(f.psi);
    const double sn = std::sin(f.psi);
    const Vec2 own{static_cast<float>(cs * f.vx + sn * f.vy), static_cast<float>(-sn * f.vx + cs * f.vy)};
    const Vec2 desired{static_cast<float>(cs * static_cast<double>(speed_mps)),
                       static_cast<float>(-sn * static_cast<double>(speed_mps))};
    VelocityCommand out;
    EXPECT_EQ(p.process(v, own, desired, static_cast<float>(kFrameDt_s), out), PlannerStatus::kOk);
    // The unobserved rule against this view: the command's direction in the world, its sector's age.
    const double speed = std::hypot(static_cast<double>(out.vx_mps), static_cast<double>(out.vy_mps));
    const double cmd_world = f.psi + std::atan2(static_cast<double>(out.vy_mps), static_cast<double>(out.vx_mps));
    if (speed > 1e-3 &&
        static_cast<double>(v.observed_age_s[sector_of(cmd_world)]) > static_cast<double>(c.unobserved_age_s)) {
      f.fastest_unobserved_mps = std::fmax(f.fastest_unobserved_mps, speed);
    }
    // The nose: toward psi + look_rad while asked, else back to the held heading (0).
    const double target = out.look ? f.psi + static_cast<double>(out.look_rad) : 0.0;
    const double rate = std::clamp(kYawGain_per_s * wrap(target - f.psi), -kYawRateLimit_rps, kYawRateLimit_rps);
    // The FC: the body command turned with the nose, through its lag, over ground.
    const double sx = cs * static_cast<double>(out.vx_mps) - sn * static_cast<double>(out.vy_mps);
    const double sy = sn * static_cast<double>(out.vx_mps) + cs * static_cast<double>(out.vy_mps);
    f.vx += (sx - f.vx) * kFrameDt_s / kFcLag_s;
    f.vy += (sy - f.vy) * kFrameDt_s / kFcLag_s;
    f.px += f.vx * kFrameDt_s;
    f.py += f.vy * kFrameDt_s;
    f.psi = wrap(f.psi + rate * kFrameDt_s);
    f.t_s += kFrameDt_s;
    f.largest_nose_rad = std::fmax(f.largest_nose_rad, std::fabs(f.psi));
    if (f.px < wall_x) f.fastest_sideways_mps = std::fmax(f.fastest_sideways_mps, std::fabs(f.vy));
    if (f.px > wall_x + 0.5 && f.past_wall_s > 1e8) f.past_wall_s = f.t_s;
    for (const Segment& s : walls) {
      f.min_clearance_m =
          std::fmin(f.min_clearance_m, segment_distance(f.px, f.py, s) - static_cast<double>(c.vehicle_radius_m));
    }
  }
  f.counters = p.counters();
  return f;
}

TEST(PlannerLook, TheNoseTurnsTowardASidewaysTravelBeforeItIsFlownFast) {
  // A wall 2 m ahead across the path, its end 1.5 m to the left; the way
  // round it is sideways, at 90 degrees off the held nose: out of the view.
  // Held, that travel stays at unobserved_speed_mps (0.3 m/s); with the look
  // the nose turns toward it first, the travel comes into view and is flown
  // faster, and the wall is passed sooner. Never, with the nose turned or
  // not, is a command faster than 0.3 m/s toward a direction the view has
  // not had for 1.5 s.
  const std::vector<Segment> walls{{2.0, -6.0, 2.0, 1.5}};
  PlannerConfig held;
  const LookFlight h = fly(held, walls, 2.0, 0.8F, 600);
  PlannerConfig look;
  look.look_travel = true;
  const LookFlight l = fly(look, walls, 2.0, 0.8F, 600);
  EXPECT_LE(h.fastest_unobserved_mps, 0.3 + 1e-3);
  EXPECT_LE(l.fastest_unobserved_mps, 0.3 + 1e-3) << "accelerated toward an unobserved direction, the nose turned";
  EXPECT_LE(h.fastest_sideways_mps, 0.3 + 0.02);
  EXPECT_GT(l.largest_nose_rad, 20.0 * kPi / 180.0) << "the nose never turned toward the travel";
  EXPECT_GT(l.counters.travel_looks, 0U);
  EXPECT_GT(l.fastest_sideways_mps, 0.35) << "the travel looked at is still flown at the unobserved cap";
  EXPECT_LT(l.past_wall_s, h.past_wall_s - 1.0);
  EXPECT_LT(l.past_wall_s, 20.0);
  EXPECT_GT(l.min_clearance_m, 0.2);
  // Past the wall the nose comes back toward the held heading.
  EXPECT_LT(std::fabs(l.psi), 10.0 * kPi / 180.0);
}

TEST(PlannerLook, TheWallFollowWithTheNoseTurnedNeverFliesFastIntoTheUnobserved) {
  // The same wall, followed (avoid_wall_follow, its 35 degree look) with the
  // blocking test: the wall crosses the path 2 m ahead.
  const std::vector<Segment> walls{{2.0, -6.0, 2.0, 1.5}};
  PlannerConfig c;
  c.wall_follow = true;
  c.wall_follow_blocking = true;
  c.look_travel = true;
  const LookFlight f = fly(c, walls, 2.0, 0.8F, 600);
  EXPECT_GT(f.counters.follow_starts, 0U);
  EXPECT_LE(f.fastest_unobserved_mps, 0.3 + 1e-3) << "accelerated toward an unobserved direction, the nose turned";
  EXPECT_LT(f.past_wall_s, 20.0);
  EXPECT_GT(f.min_clearance_m, 0.2);
}

TEST(PlannerLook, TheWallFollowStartsOnlyAtAWallThatBlocksThePath) {
  // With avoid_wall_follow_blocking: a side wall along the path (0.9 m to
  // the left) and a partition whose end the path clears by 0.5 m (more than
  // the vehicle and its margin, 0.35 m; less than the grown disc of its
  // points, 0.6 m) start no follow; without the test the partition does.
  // A wall across the path does either way.
  PlannerConfig c;
  c.wall_follow = true;
  c.wall_follow_look_deg = 0.0F;
  c.wall_follow_blocking = true;
  const std::vector<Segment> side{{0.0, 0.9, 8.0, 0.9}};
  const LookFlight s = fly(c, side, 1e9, 0.8F, 200);
  EXPECT_EQ(s.counters.follow_starts, 0U);
  EXPECT_GT(s.px, 6.0);
  const std::vector<Segment> partition{{1.5, -4.0, 1.5, -0.5}};
  const LookFlight p = fly(c, partition, 1.5, 0.8F, 200);
  EXPECT_EQ(p.counters.follow_starts, 0U);
  EXPECT_GT(p.min_clearance_m, 0.1);
  EXPECT_GT(p.px, 4.0);
  PlannerConfig any = c;
  any.wall_follow_blocking = false;
  EXPECT_GT(fly(any, partition, 1.5, 0.8F, 200).counters.follow_starts, 0U);
  const std::vector<Segment> across{{2.0, -6.0, 2.0, 1.5}};
  EXPECT_GT(fly(c, across, 2.0, 0.8F, 200).counters.follow_starts, 0U);
}

}  // namespace
}  // namespace radavoid::avoidance
