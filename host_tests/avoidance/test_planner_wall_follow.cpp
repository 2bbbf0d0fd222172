// The planner's wall follow (PlannerConfig::wall_follow) given a wall's
// picture as the world model holds it: per 10 degree sector the nearest
// point of the segments the radar has seen (0.5..5 m), the directions in the
// 65 degree half view observed, the others not (the heading held). The
// vehicle follows the command through a first-order lag. The expectations
// are geometric (where the vehicle crossed the wall's line, its distance to
// the true wall) and the unobserved rule (no speed over
// unobserved_speed_mps toward a direction outside the view), never the
// planner's own output.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "avoidance/planner.hpp"
#include "tracking/world_model.hpp"
#include "wall_flight.hpp"

namespace radavoid::avoidance {
namespace {

using test::advance;
using test::Flight;
using test::kFrameDt_s;
using test::kPi;
using test::Segment;
using test::true_view;
using test::Vehicle;

struct FollowFlight {
  Flight f;
  double fastest_unobserved_mps = 0.0;  ///< the largest command speed toward a direction 70 deg or more off the nose
  PlannerCounters counters{};
};

// From the origin heading +x, asking for `speed` along +x; `seen` is the
// wall's picture, `walls` the true walls.
FollowFlight fly(const std::vector<Segment>& walls, const std::vector<Segment>& seen, double wall_x, float speed_mps,
                 int frames) {
  Planner p;
  PlannerConfig c;
  c.wall_follow = true;
  c.wall_follow_look_deg = 0.0F;  // this vehicle holds its heading
  EXPECT_EQ(p.init(c), PlannerStatus::kOk);
  FollowFlight r;
  Vehicle veh;
  int side = 0;
  for (int k = 0; k < frames; ++k) {
    const tracking::WorldView v = true_view(seen, veh.px, veh.py);
    VelocityCommand out;
    const Vec2 own{static_cast<float>(veh.vx), static_cast<float>(veh.vy)};
    EXPECT_EQ(p.process(v, own, {speed_mps, 0.0F}, static_cast<float>(kFrameDt_s), out), PlannerStatus::kOk);
    const double speed = std::hypot(static_cast<double>(out.vx_mps), static_cast<double>(out.vy_mps));
    if (speed > 1e-3 &&
        std::fabs(std::atan2(static_cast<double>(out.vy_mps), static_cast<double>(out.vx_mps))) >= 70.0 * kPi / 180.0) {
      r.fastest_unobserved_mps = std::fmax(r.fastest_unobserved_mps, speed);
    }
    advance(veh, out, walls, wall_x, static_cast<double>(c.vehicle_radius_m), k, side, r.f);
  }
  r.counters = p.counters();
  return r;
}

TEST(PlannerWallFollow, AWallWithOneSeenEndIsFollowedToThatEndNeverFastIntoTheUnobserved) {
  // A wall 2.5 m ahead from 0.6 m left of the path to far right of it (its
  // picture reaches as far as the view does): the way on is round its left
  // end, against the preferred side (right). The vehicle goes there without
  // switching, passes outside the end with its margin, never commands more
  // than unobserved_speed_mps (0.3 m/s) toward a direction outside the view.
  const std::vector<Segment> walls{{2.5, -8.0, 2.5, 0.6}};
  const FollowFlight r = fly(walls, walls, 2.5, 0.8F, 600);
  EXPECT_GT(r.f.x_m, 4.0) << "did not get past the wall in 30 s";
  EXPECT_GT(r.f.y_at_wall_m, 0.6 + 0.15) << "crossed the wall's line beside its end";
  EXPECT_GT(r.f.min_clearance_m, 0.2);
  EXPECT_EQ(r.f.lateral_switches, 0);
  EXPECT_LE(r.fastest_unobserved_mps, 0.3 + 1e-3) << "accelerated into an unobserved direction";
  EXPECT_GT(r.counters.follow_steps, 0U);
  EXPECT_EQ(r.counters.follow_reversals, 0U);
}

TEST(PlannerWallFollow, TheWallIsFollowedPastTheGoalSideToItsEndWhereTheVelocityObstaclesStop) {
  // The same wall, its end 1.2 m to the right, the path's side with the
  // goal given as slightly left of ahead: once the slide has gone right
  // (the nearer seen end) the goal lies behind it, and hovering is nearer
  // the desired velocity than going on; followed, the vehicle goes on to
  // the end and round it.
  const std::vector<Segment> walls{{2.5, -1.2, 2.5, 8.0}};
  Planner p;
  PlannerConfig c;
  c.wall_follow = true;
  c.wall_follow_look_deg = 0.0F;
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  Flight f;
  Vehicle veh;
  int side = 0;
  for (int k = 0; k < 600; ++k) {
    const tracking::WorldView v = true_view(walls, veh.px, veh.py);
    VelocityCommand out;
    const Vec2 own{static_cast<float>(veh.vx), static_cast<float>(veh.vy)};
    // The goal 6 m ahead, 0.3 m left of the path: the desired velocity aims at it.
    const double gx = 6.0 - veh.px;
    const double gy = 0.3 - veh.py;
    const double d = std::hypot(gx, gy);
    const Vec2 desired{static_cast<float>(0.8 * gx / d), static_cast<float>(0.8 * gy / d)};
    ASSERT_EQ(p.process(v, own, desired, static_cast<float>(kFrameDt_s), out), PlannerStatus::kOk);
    advance(veh, out, walls, 2.5, static_cast<double>(c.vehicle_radius_m), k, side, f);
  }
  EXPECT_GT(f.x_m, 4.0) << "stopped in front of the wall";
  EXPECT_LT(f.y_at_wall_m, -1.2 - 0.15) << "crossed the wall's line beside its end";
  EXPECT_GT(f.min_clearance_m, 0.2);
}

TEST(PlannerWallFollow, AWallWithNoWayRoundIsFollowedBothWaysThenEndsInAStopWithoutContact) {
  const std::vector<Segment> walls{{2.5, -12.0, 2.5, 12.0}};
  const FollowFlight r = fly(walls, walls, 2.5, 1.0F, 1600);
  EXPECT_GT(r.f.y_at_wall_m, 1e8) << "crossed the wall";
  EXPECT_GT(r.f.min_clearance_m, 0.1);
  EXPECT_LT(r.f.speed_mps, 0.05) << "still moving after 80 s";
  EXPECT_EQ(r.counters.follow_reversals, 1U);
  EXPECT_EQ(r.counters.follow_stops, 1U);
  EXPECT_LE(r.fastest_unobserved_mps, 0.3 + 1e-3);
}

// The `room` partition flown at with yaw hold (part `wallside`): a wall 2.5 m
// ahead from a side wall 2.0 m to the left (parallel to the path, never in
// the 65 degree half view) to an open end 0.6 m to the right. The radar sees
// the partition at its specular point only, straight ahead of the vehicle
// wherever it is (the picture: what has been seen of the wall 0.3 m either
// side of the vehicle's line, remembered), so the side is a guess; the guess here is the closed one
// (preferred_side left). The blind travel (1.4 m) is written here: per
// sector outside the view (never in view, the heading held), the vehicle's
// displacement along the sector's centre direction. Old code (the follow's
// legs 3 m, the blind travel on): the slide left is held at 1.4 m by the
// blind travel and stays there. With avoid_wall_follow_blind the leg ends
// there, the vehicle goes round the open end, never touches the side wall it
// never saw nor the partition, and its travel left stays within the blind
// distance and 0.25 m more: the FC's lag at the follow's 0.8 m/s, and the
// abeam sector's centre (95 degrees) leaning back, so that the distance
// flown ahead counts against it.
TEST(PlannerWallFollow, AWrongGuessEndsWhereTheBlindTravelDoesAndTheWallIsGoneRoundItsOtherEnd) {
  const double wall_x = 2.5;
  const double open_end_y = -0.6;
  const double side_wall_y = 2.0;
  const double blind_m = 1.4;
  const std::vector<Segment> walls{{wall_x, open_end_y, wall_x, side_wall_y}, {-5.0, side_wall_y, 8.0, side_wall_y}};
  const auto run = [&](bool key, Flight& f, double& farthest_left_m, PlannerCounters& counters) {
    Planner p;
    PlannerConfig c;
    c.wall_follow = true;
    c.wall_follow_blocking = true;
    c.wall_follow_look_deg = 0.0F;  // the heading held
    c.wall_follow_leg_m = 3.0F;
    c.blind_travel_m = static_cast<float>(blind_m);
    c.preferred_side = PreferredSide::kLeft;
    c.wall_follow_blind = key;
    ASSERT_EQ(p.init(c), PlannerStatus::kOk);
    Vehicle veh;
    int side = 0;
    farthest_left_m = 0.0;
    double lo = 1e9;  // the part seen so far (the world model remembers it)
    double hi = -1e9;
    for (int k = 0; k < 800; ++k) {
      if (veh.px < wall_x && veh.py + 0.3 > open_end_y && veh.py - 0.3 < side_wall_y) {
        lo = std::fmin(lo, std::fmax(veh.py - 0.3, open_end_y));
        hi = std::fmax(hi, std::fmin(veh.py + 0.3, side_wall_y));
      }
      std::vector<Segment> seen;
      if (hi > lo) seen.push_back({wall_x, lo, wall_x, hi});
      tracking::WorldView v = true_view(seen, veh.px, veh.py);
      for (std::size_t j = 0; j < kWorldSectors; ++j) {
        if (v.observed_age_s[j] < 1.0F) continue;  // in view: no blind travel
        const double centre = (static_cast<double>(j) + 0.5) * 2.0 * kPi / kWorldSectors;
        v.blind_m[j] = static_cast<float>(std::cos(centre) * veh.px + std::sin(centre) * veh.py);
      }
      VelocityCommand out;
      const Vec2 own{static_cast<float>(veh.vx), static_cast<float>(veh.vy)};
      ASSERT_EQ(p.process(v, own, {0.8F, 0.0F}, static_cast<float>(kFrameDt_s), out), PlannerStatus::kOk);
      advance(veh, out, walls, wall_x, static_cast<double>(c.vehicle_radius_m), k, side, f);
      farthest_left_m = std::fmax(farthest_left_m, veh.py);
    }
    counters = p.counters();
  };
  Flight f;
  double left_m = 0.0;
  PlannerCounters counters{};
  run(true, f, left_m, counters);
  EXPECT_GT(f.x_m, 4.0) << "did not get past the partition in 40 s";
  EXPECT_LT(f.y_at_wall_m, open_end_y - 0.15) << "crossed the partition's line beside its end";
  EXPECT_GT(f.min_clearance_m, 0.1) << "touched a wall";
  EXPECT_LT(left_m, blind_m + 0.25) << "flew farther left than the blind distance, the FC's lag and the sector allow";
  EXPECT_GT(left_m, 0.5) << "the guess (left) was not flown";
  EXPECT_EQ(counters.follow_reversals, 1U);
  // The old rule: held at the blind distance, never round.
  Flight old;
  run(false, old, left_m, counters);
  EXPECT_GT(old.y_at_wall_m, 1e8) << "the old code went round: the test does not test the key";
}

TEST(PlannerWallFollow, TheNoseIsAskedToLookAlongTheWayItFollows) {
  // 0.6 m in front of a wall whose end is 0.6 m to the left (the way on):
  // the request turns the nose left of the wall's normal (ahead), by the
  // configured 35 degrees, so the way along the wall comes into view.
  const std::vector<Segment> walls{{0.6, -8.0, 0.6, 0.6}};
  Planner p;
  PlannerConfig c;
  c.wall_follow = true;
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  VelocityCommand out;
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(p.process(true_view(walls, 0.0, 0.0), {}, {0.8F, 0.0F}, static_cast<float>(kFrameDt_s), out),
              PlannerStatus::kOk);
  }
  ASSERT_TRUE(out.look);
  EXPECT_NEAR(static_cast<double>(out.look_rad), 35.0 * kPi / 180.0, 10.0 * kPi / 180.0);
  EXPECT_GT(out.vy_mps, 0.0F);
  // Off, the heading stays held.
  c.wall_follow_look_deg = 0.0F;
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  ASSERT_EQ(p.process(true_view(walls, 0.0, 0.0), {}, {0.8F, 0.0F}, static_cast<float>(kFrameDt_s), out),
            PlannerStatus::kOk);
  EXPECT_FALSE(out.look);
}

// A pole as the radar's picture has it: an octagon of radius r about (x, y).
void add_pole(std::vector<Segment>& out, double x, double y, double r) {
  for (int i = 0; i < 8; ++i) {
    const double a0 = (static_cast<double>(i) + 0.5) * kPi / 4.0;
    const double a1 = (static_cast<double>(i) + 1.5) * kPi / 4.0;
    out.push_back({x + r * std::cos(a0), y + r * std::sin(a0), x + r * std::cos(a1), y + r * std::sin(a1)});
  }
}

TEST(PlannerWallFollow, TwoPolesWithAPassableGapBetweenThemStartNoFollowAWallOfTheirExtentDoes) {
  // Two poles 2 m ahead (radius 0.2 m), the path straight at the right one,
  // the left one's surface 1.05 m beyond it: the gap is wider than the
  // vehicle with its margin either side (0.7 m) and the points' 0.2 m. Their
  // picture, each pole's face 0.4 m across the path, gives occupancy points
  // (each sector's nearest) on one line across the path, four of them within
  // 1.2 m of the one ahead: old code took them for a wall and followed it
  // (1 start). Now no follow starts; the vehicle gets past the poles without
  // contact. A wall over the same stretch (y -0.45 .. 1.45) is followed, as
  // before.
  std::vector<Segment> poles;
  add_pole(poles, 2.0, -0.25, 0.2);
  add_pole(poles, 2.0, 1.2, 0.2);
  // Their picture: each pole's face, 0.4 m across the path.
  const std::vector<Segment> faces{{1.8, -0.45, 1.8, -0.05}, {1.8, 1.0, 1.8, 1.4}};
  const FollowFlight r = fly(poles, faces, 2.0, 0.8F, 400);
  EXPECT_EQ(r.counters.follow_starts, 0U) << "two poles taken for a wall";
  EXPECT_GT(r.f.x_m, 4.0) << "not past the poles in 20 s";
  EXPECT_GT(r.f.min_clearance_m, 0.1);
  const std::vector<Segment> wall{{1.8, -0.45, 1.8, 1.45}};
  const FollowFlight w = fly(wall, wall, 1.8, 0.8F, 400);
  EXPECT_GT(w.counters.follow_starts, 0U) << "a wall not followed";
  EXPECT_GT(w.f.x_m, 4.0);
  EXPECT_GT(w.f.min_clearance_m, 0.1);
}

// The world model's surface evidence as it comes: a track decided a wall's
// specular point (an object, surface) and the plane's segment put into the
// occupancy (points, surface), here 1.2 m ahead across the path from 2 m
// right to 2 m left, the vehicle at rest asking for 0.8 m/s ahead (frames
// fewer than the 2 s of the follow's stuck rule).
PlannerCounters surface_ahead(float object_y_m) {
  tracking::WorldView v = true_view({{1.2, -2.0, 1.2, 2.0}}, 0.0, 0.0);
  for (std::uint8_t i = 0; i < v.count; ++i) v.items[i].surface = true;
  tracking::WorldObstacle& o = v.items[v.count++];
  o.x_m = 1.2F;
  o.y_m = object_y_m;
  o.pos_cov_m2[0][0] = o.pos_cov_m2[1][1] = 0.0064F;
  o.id = 1;
  o.kind = tracking::WorldObstacleKind::kObject;
  o.is_static = true;
  o.in_view = true;
  o.surface = true;
  Planner p;
  PlannerConfig c;
  c.wall_follow = true;
  c.wall_follow_look_deg = 0.0F;
  EXPECT_EQ(p.init(c), PlannerStatus::kOk);
  VelocityCommand out;
  for (int k = 0; k < 10; ++k) {
    EXPECT_EQ(p.process(v, {}, {0.8F, 0.0F}, static_cast<float>(kFrameDt_s), out), PlannerStatus::kOk);
  }
  return p.counters();
}

TEST(PlannerWallFollow, ASurfaceIsFollowedOnlyWithItsSpecularPointAtTheFootOfThePerpendicular) {
  // A flat wall returns at the foot of the perpendicular from the vehicle
  // (here straight ahead, y = 0); two poles in one range cell give a return
  // whose bearing glints between them, whose track slides as a specular
  // point's does and is decided a surface, its segment joining the poles,
  // but it stays between them: 0.5 m off the foot (paper trial 99 and
  // slalom trial 66, seed 1, 100 trials: 0.51 m and 0.50 m; the wall set's
  // starts within 0.12 m but two). Old code followed either.
  EXPECT_GT(surface_ahead(0.05F).follow_starts, 0U) << "a wall's specular point ahead, not followed";
  EXPECT_EQ(surface_ahead(0.5F).follow_starts, 0U) << "a surface whose point is off the foot followed";
  EXPECT_EQ(surface_ahead(-0.5F).follow_starts, 0U) << "a surface whose point is off the foot followed";
}

}  // namespace
}  // namespace radavoid::avoidance
