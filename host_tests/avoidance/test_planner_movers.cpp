// A crossing mover is passed behind (avoid_mover_headway_s: the mover's
// velocity obstacle widened along its path ahead of it). Closed loop on the
// planner's track input with a vehicle that follows the command through a
// first-order lag; the checks are geometry written here: where the vehicle
// crosses the mover's line of walk, and where the mover is then.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "avoidance/planner.hpp"

namespace radavoid::avoidance {
namespace {

constexpr double kDt_s = 0.05;      // 20 Hz, the radar's frame rate
constexpr double kLag_s = 0.2;      // the FC's velocity loop
constexpr double kContact_m = 0.4;  // vehicle 0.15 + person 0.25
constexpr double kWait_mps = 0.2;   // slower than this: waiting (stop-and-go)

struct Mover {
  double x, y, vx, vy;  // world, m and m/s
};

struct Flight {
  double min_distance_m = 1e9;
  bool crossed = false;       // the vehicle crossed the mover's line of walk
  double mover_past_m = 0.0;  // then: the mover's position along its walk minus the crossing point's
  double vehicle_x_m = 0.0;
  int all_colliding = 0;
  std::uint32_t side_switches = 0;
  std::uint32_t fronts = 0;
  double min_speed_mps = 1e9;  // the vehicle's, after the start
  double slow_s = 0.0;         // time slower than kWait_mps (waiting)
};

// The vehicle starts at the origin at `speed` along x and asks for it all the
// way; the mover walks a straight line. `vel_error` is added to the mover's
// velocity as the planner is told it (a track's error), in world axes.
Flight fly(const PlannerConfig& c, Mover m, double speed, double seconds, double vex = 0.0, double vey = 0.0) {
  Planner p;
  EXPECT_EQ(p.init(c), PlannerStatus::kOk);
  Flight f;
  double x = 0.0, y = 0.0, vx = speed, vy = 0.0;
  Vec2 cmd{static_cast<float>(speed), 0.0F};
  // Signed side of the vehicle relative to the mover's line of walk (the line
  // through its start along its velocity): cross(v_m, vehicle - start).
  const auto side = [&](double px, double py) { return m.vx * (py - m.y) - m.vy * (px - m.x); };
  const double s0 = side(x, y);
  const int steps = static_cast<int>(seconds / kDt_s);
  for (int k = 0; k < steps; ++k) {
    const double t = k * kDt_s;
    const double mx = m.x + m.vx * t;
    const double my = m.y + m.vy * t;
    tracking::TrackList l;
    tracking::Track& tr = l.items[l.count++];
    tr.id = 1;
    tr.state = tracking::TrackState::kConfirmed;
    tr.x_m = static_cast<float>(mx - x);
    tr.y_m = static_cast<float>(my - y);
    tr.vx_abs_mps = static_cast<float>(m.vx + vex);
    tr.vy_abs_mps = static_cast<float>(m.vy + vey);
    tr.pos_cov_m2[0][0] = tr.pos_cov_m2[1][1] = 0.01F;
    VelocityCommand out;
    EXPECT_EQ(p.process(l, {static_cast<float>(vx), static_cast<float>(vy)}, {static_cast<float>(speed), 0.0F},
                        static_cast<float>(kDt_s), out),
              PlannerStatus::kOk);
    f.all_colliding += out.all_colliding ? 1 : 0;
    cmd = {out.vx_mps, out.vy_mps};
    const double a = kDt_s / kLag_s;
    vx += a * (static_cast<double>(cmd.x) - vx);
    vy += a * (static_cast<double>(cmd.y) - vy);
    const double px = x, py = y;
    x += kDt_s * vx;
    y += kDt_s * vy;
    const double t1 = t + kDt_s;
    const double mx1 = m.x + m.vx * t1;
    const double my1 = m.y + m.vy * t1;
    f.min_distance_m = std::fmin(f.min_distance_m, std::hypot(mx1 - x, my1 - y));
    if (!f.crossed && side(px, py) * s0 > 0.0 && side(x, y) * s0 <= 0.0) {
      f.crossed = true;
      // The crossing point's and the mover's positions along its walk.
      const double sp = std::hypot(m.vx, m.vy);
      const double ux = m.vx / sp, uy = m.vy / sp;
      const double along_cross = (x - m.x) * ux + (y - m.y) * uy;
      const double along_mover = (mx1 - m.x) * ux + (my1 - m.y) * uy;
      f.mover_past_m = along_mover - along_cross;
    }
    f.vehicle_x_m = x;
    const double v_now = std::hypot(vx, vy);
    f.min_speed_mps = std::fmin(f.min_speed_mps, v_now);
    if (v_now < kWait_mps) f.slow_s += kDt_s;
  }
  f.side_switches = p.counters().side_switches;
  f.fronts = p.counters().mover_fronts;
  return f;
}

PlannerConfig without_fronts() {
  PlannerConfig c;
  c.mover_headway_s = 0.0F;
  c.mover_behind = false;
  return c;
}

// The front discs alone (avoid_mover_behind off, which also ranks the
// admissible velocities that outrun a walker with the colliding ones).
PlannerConfig fronts_only() {
  PlannerConfig c;
  c.mover_behind = false;
  return c;
}

// The geometry of a collision course as `crossing` makes them: the vehicle at
// 0.6 m/s, a walker at 1.1 m/s whose path crosses the line 1.4 m ahead, both
// reaching the crossing point together.
Mover crossing_walker(double dir) {
  const double speed = 1.1, ahead_m = 1.4, t_meet = ahead_m / 0.6;
  return {ahead_m, -dir * speed * t_meet, 0.0, dir * speed};
}

void expect_passed_behind(const Flight& f) {
  EXPECT_GT(f.min_distance_m, kContact_m);
  ASSERT_TRUE(f.crossed) << "never crossed the walker's path";
  // The walker had passed the crossing point by at least the contact distance.
  EXPECT_GT(f.mover_past_m, kContact_m) << "crossed " << -f.mover_past_m << " m ahead of the walker";
  // At most the one back to the line once the walker has passed.
  EXPECT_LE(f.side_switches, 1U);
  EXPECT_GT(f.vehicle_x_m, 4.0) << "did not go on after the walker";
}

TEST(PlannerMovers, AWalkerCrossingFromLeftToRightIsPassedBehind) {
  // Walking -y (from the vehicle's left to its right), its track's velocity
  // 0.3 m/s too fast toward the vehicle (as the radar's tracks are early on).
  // The defaults, and the front discs alone (every step an admissible way).
  const Flight f = fly(PlannerConfig{}, crossing_walker(-1.0), 0.6, 10.0, -0.3, 0.0);
  expect_passed_behind(f);
  EXPECT_GT(f.fronts, 0U);
  const Flight g = fly(fronts_only(), crossing_walker(-1.0), 0.6, 10.0, -0.3, 0.0);
  expect_passed_behind(g);
  EXPECT_EQ(g.all_colliding, 0);
}

TEST(PlannerMovers, AWalkerCrossingFromRightToLeftIsPassedBehind) {
  const Flight f = fly(PlannerConfig{}, crossing_walker(1.0), 0.6, 10.0, -0.3, 0.0);
  expect_passed_behind(f);
  const Flight g = fly(fronts_only(), crossing_walker(1.0), 0.6, 10.0, -0.3, 0.0);
  expect_passed_behind(g);
  EXPECT_EQ(g.all_colliding, 0);
}

TEST(PlannerMovers, WithoutTheHeadwayTheSameWalkerIsPassedInFront) {
  // The check above can fail: the planner without the front discs (cost
  // penalty only, avoid_mover_behind off) crosses ahead of the walker in both cases.
  for (const double dir : {-1.0, 1.0}) {
    const Flight f = fly(without_fronts(), crossing_walker(dir), 0.6, 10.0, -0.3, 0.0);
    ASSERT_TRUE(f.crossed);
    EXPECT_LT(f.mover_past_m, 0.0) << "dir " << dir;
  }
}

TEST(PlannerMovers, AStaticPoleIsUnaffected) {
  // The same flight at a pole on the line and at a slow drifter (0.2 m/s,
  // below the mover speed): bit for bit the commands of the planner without
  // the front discs, and none added.
  for (const Mover m : {Mover{2.0, 0.05, 0.0, 0.0}, Mover{2.0, 0.3, 0.0, -0.2}}) {
    Planner a;
    Planner b;
    ASSERT_EQ(a.init(PlannerConfig{}), PlannerStatus::kOk);
    ASSERT_EQ(b.init(without_fronts()), PlannerStatus::kOk);
    Vec2 own{0.6F, 0.0F};
    for (int k = 0; k < 100; ++k) {
      tracking::TrackList l;
      tracking::Track& tr = l.items[l.count++];
      tr.id = 1;
      tr.state = tracking::TrackState::kConfirmed;
      tr.x_m = static_cast<float>(m.x + m.vx * k * kDt_s - 0.6 * k * kDt_s);
      tr.y_m = static_cast<float>(m.y + m.vy * k * kDt_s);
      tr.vx_abs_mps = static_cast<float>(m.vx);
      tr.vy_abs_mps = static_cast<float>(m.vy);
      tr.pos_cov_m2[0][0] = tr.pos_cov_m2[1][1] = 0.01F;
      VelocityCommand oa, ob;
      ASSERT_EQ(a.process(l, own, {0.6F, 0.0F}, 0.05F, oa), PlannerStatus::kOk);
      ASSERT_EQ(b.process(l, own, {0.6F, 0.0F}, 0.05F, ob), PlannerStatus::kOk);
      ASSERT_EQ(oa.vx_mps, ob.vx_mps) << k;
      ASSERT_EQ(oa.vy_mps, ob.vy_mps) << k;
      own = {oa.vx_mps, oa.vy_mps};
    }
    EXPECT_EQ(a.counters().mover_fronts, 0U);
  }
}

TEST(PlannerMovers, AWalkerComingStraightAtTheVehicleLeavesAWayOut) {
  // Its path runs through the vehicle: the front discs stop short of it, so
  // some velocity stays admissible (a disc round the vehicle would leave none).
  const Flight f = fly(PlannerConfig{}, Mover{3.5, 0.0, -1.0, 0.0}, 0.6, 4.0);
  EXPECT_EQ(f.all_colliding, 0);
  EXPECT_GT(f.min_distance_m, kContact_m);
}

TEST(PlannerMovers, ACrossingWalkerIsPassedBehindWithoutWaiting) {
  // Part "behind". `crossing`'s collision courses (the walker at 0.8 to
  // 1.2 m/s reaches the vehicle's line where the vehicle would be, 2.5 m
  // ahead), at the set's slowest, middle and fastest commanded speeds
  // (max_speed_mps caps it at 1 m/s), from either side. The geometry: the
  // vehicle crosses the walker's line of walk behind the walker (its position
  // along the walk then past the crossing point by more than the clearance
  // the planner keeps: vehicle + person + margin), never nearer the walker than
  // that less 5 cm, and never waits: its speed never falls below 0.2 m/s
  // (the simulator's wait) nor below 40 % of the desired one, and it is as
  // far on after 10 s as flying the desired speed for 8 s (no stop-and-go).
  const PlannerConfig c;
  const double clear_m = static_cast<double>(c.vehicle_radius_m + c.obstacle_radius_m + c.safety_margin_m);
  for (const double speed : {0.5, 0.8, 1.0}) {
    for (const double walk : {0.8, 1.0, 1.2}) {
      for (const double dir : {-1.0, 1.0}) {
        const double ahead_m = 2.5, t_meet = ahead_m / speed;
        const Flight f = fly(c, Mover{ahead_m, -dir * walk * t_meet, 0.0, dir * walk}, speed, 10.0);
        const std::string at =
            "speed " + std::to_string(speed) + " walk " + std::to_string(walk) + " dir " + std::to_string(dir);
        ASSERT_TRUE(f.crossed) << at;
        EXPECT_GT(f.mover_past_m, clear_m) << at << ": crossed " << -f.mover_past_m << " m behind the walker";
        EXPECT_GT(f.min_distance_m, clear_m - 0.05) << at;
        EXPECT_EQ(f.slow_s, 0.0) << at;
        EXPECT_GT(f.min_speed_mps, 0.4 * speed) << at;
        EXPECT_GT(f.vehicle_x_m, 8.0 * speed) << at;
        EXPECT_EQ(f.all_colliding, 0) << at;
      }
    }
  }
}

// crossing seed 7 trial 93 with the movers' early confirmation (cm06): the
// vehicle at 0.6 m/s along x, the walker 1.5 m ahead and 3.0 m to its right
// walking left (+y) at 1.18 m/s, both at the crossing point at 2.5 s; the
// early track's velocity 0.3 m/s too fast toward the vehicle and 0.15 m/s too
// slow. Without avoid_mover_behind the planner goes left, ahead of the
// walker, slower along the walk than it (the trial then has the vehicle
// caught up and hit); with it, the walker is passed behind.
Mover trial93_walker() {
  return {1.5, -3.0, 0.0, 1.18};
}
constexpr double kTrial93ErrX_mps = -0.3;
constexpr double kTrial93ErrY_mps = -0.15;

TEST(PlannerMovers, WithMoverBehindAWalkerFasterAlongItsWayIsPassedBehind) {
  PlannerConfig c;
  c.mover_behind = true;
  const Flight f = fly(c, trial93_walker(), 0.6, 10.0, kTrial93ErrX_mps, kTrial93ErrY_mps);
  const double clear_m = static_cast<double>(c.vehicle_radius_m + c.obstacle_radius_m + c.safety_margin_m);
  ASSERT_TRUE(f.crossed);
  EXPECT_GT(f.mover_past_m, clear_m) << "crossed " << -f.mover_past_m << " m ahead of the walker";
  EXPECT_GT(f.min_distance_m, clear_m);
  EXPECT_GT(f.vehicle_x_m, 4.0) << "did not go on after the walker";
}

TEST(PlannerMovers, WithoutMoverBehindTheSameWalkerIsPassedInFront) {
  // The check above can fail: with the key off the planner crosses ahead of the walker.
  PlannerConfig off;
  off.mover_behind = false;
  const Flight f = fly(off, trial93_walker(), 0.6, 10.0, kTrial93ErrX_mps, kTrial93ErrY_mps);
  ASSERT_TRUE(f.crossed);
  EXPECT_LT(f.mover_past_m, 0.0);
}

TEST(PlannerMovers, MoverBehindLeavesAWalkerAlongTheWayAlone) {
  // A walker overtaken (ahead on the line, slower, same way) or met (coming
  // head-on, offset): not crossed, so the key changes no command.
  for (const Mover m : {Mover{2.0, 0.1, 0.4, 0.0}, Mover{4.0, 0.3, -1.0, 0.0}}) {
    PlannerConfig on;
    on.mover_behind = true;
    PlannerConfig off;
    off.mover_behind = false;
    const Flight a = fly(off, m, 0.8, 6.0);
    const Flight b = fly(on, m, 0.8, 6.0);
    EXPECT_EQ(a.vehicle_x_m, b.vehicle_x_m);
    EXPECT_EQ(a.min_distance_m, b.min_distance_m);
  }
}

TEST(PlannerMovers, TheHeadwayKeyIsRangeChecked) {
  PlannerConfig c;
  c.mover_headway_s = -0.1F;
  Planner p;
  EXPECT_EQ(p.init(c), PlannerStatus::kInvalidConfig);
  c.mover_headway_s = 3.5F;
  EXPECT_EQ(p.init(c), PlannerStatus::kInvalidConfig);
}

}  // namespace
}  // namespace radavoid::avoidance
