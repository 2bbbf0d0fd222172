// The planner's gap guide (PlannerConfig::gap_guide) given the true walls:
// the view holds, for each of the world model's 10 degree sectors, the
// nearest point of the walls (written here from the segments, in range
// 0.5..5 m) as an occupancy point would be, the directions in the radar's
// 65 degree view observed. The vehicle follows the command through a
// first-order lag. The expectations are geometric: where the gap is, the
// distance from the vehicle's disc to the walls, never the planner's output.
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

// From the origin heading +x, asking for `speed` along +x.
Flight fly(const std::vector<Segment>& walls, double wall_x, float speed_mps, int frames, bool gap_guide) {
  Planner p;
  PlannerConfig c;
  c.gap_guide = gap_guide;
  EXPECT_EQ(p.init(c), PlannerStatus::kOk);
  Flight f;
  Vehicle veh;
  int side = 0;
  for (int k = 0; k < frames; ++k) {
    const tracking::WorldView v = true_view(walls, veh.px, veh.py);
    VelocityCommand out;
    const Vec2 own{static_cast<float>(veh.vx), static_cast<float>(veh.vy)};
    EXPECT_EQ(p.process(v, own, {speed_mps, 0.0F}, static_cast<float>(kFrameDt_s), out), PlannerStatus::kOk);
    advance(veh, out, walls, wall_x, static_cast<double>(c.vehicle_radius_m), k, side, f);
  }
  return f;
}

TEST(PlannerGap, AGap1p2mWideBesideThePathIsFlownThroughWithItsMargin) {
  // A wall 3 m ahead, a gap from 0.3 m to 1.5 m left of the path: the
  // grown discs of its edges (0.6 m each) would close it; the gap itself
  // leaves 0.45 m either side of the vehicle's centre line, 0.3 m of
  // clearance to the vehicle's disc.
  const std::vector<Segment> walls{{3.0, -6.0, 3.0, 0.3}, {3.0, 1.5, 3.0, 7.0}};
  const Flight f = fly(walls, 3.0, 0.8F, 500, true);
  EXPECT_GT(f.x_m, 4.5) << "did not get through the gap in 25 s";
  EXPECT_GT(f.y_at_wall_m, 0.3);
  EXPECT_LT(f.y_at_wall_m, 1.5);
  EXPECT_GT(f.min_clearance_m, 0.2);
}

TEST(PlannerGap, ADoorway1p1mWideStraightAheadIsFlownThroughOnTime) {
  // 1.1 m straight ahead (0.4 m clearance at its centre; between two
  // occupancy points the guide asks for 0.2 m more than the vehicle and its
  // margins, so 1.0 m is its limit): through, near the centre, within 1.6 x
  // the straight flight's time (3 m at 0.8 m/s).
  const std::vector<Segment> walls{{3.0, -6.0, 3.0, -0.55}, {3.0, 0.55, 3.0, 6.0}};
  const Flight f = fly(walls, 3.0, 0.8F, 400, true);
  EXPECT_GT(f.x_m, 4.5) << "did not get through the doorway in 20 s";
  EXPECT_LT(std::fabs(f.y_at_wall_m), 0.15);
  EXPECT_GT(f.min_clearance_m, 0.2);
  EXPECT_LT(f.time_at_wall_s, 1.6 * 3.0 / 0.8);
}

TEST(PlannerGap, ADoorwayFarBesideThePathIsFound) {
  // A wall across the view, the only gap 1.3 m wide from 1.2 m to 2.5 m right of the path.
  const std::vector<Segment> walls{{2.5, -7.0, 2.5, -2.5}, {2.5, -1.2, 2.5, 7.0}};
  const Flight f = fly(walls, 2.5, 0.8F, 600, true);
  EXPECT_GT(f.x_m, 4.0) << "did not get through the gap in 30 s";
  EXPECT_LT(f.y_at_wall_m, -1.2);
  EXPECT_GT(f.y_at_wall_m, -2.5);
  EXPECT_GT(f.min_clearance_m, 0.2);
}

TEST(PlannerGap, AGapNarrowerThanTheVehiclePlusMarginsIsNotFlownThrough) {
  // 0.6 m straight ahead: the vehicle with 0.2 m either side needs 0.7 m.
  const std::vector<Segment> walls{{2.5, -7.0, 2.5, -0.3}, {2.5, 0.3, 2.5, 7.0}};
  const Flight f = fly(walls, 2.5, 0.8F, 400, true);
  EXPECT_GT(f.y_at_wall_m, 1e8) << "went through a gap it does not fit";
  EXPECT_GT(f.min_clearance_m, 0.1) << "came closer to the wall than its margin allows";
}

TEST(PlannerGap, AWallWithNoWayRoundEndsInAStopWithoutContact) {
  const std::vector<Segment> walls{{2.5, -9.0, 2.5, 9.0}};
  const Flight f = fly(walls, 2.5, 1.0F, 400, true);
  EXPECT_GT(f.y_at_wall_m, 1e8);
  EXPECT_GT(f.min_clearance_m, 0.1);
  EXPECT_LT(f.speed_mps, 0.1) << "still moving after 20 s";
}

// A wall whose picture ends short of the wall, as the radar's does: a flat
// wall returns at its specular point and little where it is seen at an
// angle, so the world model's points stop before the wall's end (here 0.5 m
// before it), and the points away from the specular point carry a large
// sigma (0.3 m, as the world model reports them there). The wall's end is
// passed outside the last point's grown disc (its k sigma included, the
// disc the velocity obstacles keep), not at the margin from its body (0.5 m
// from the point, where the real wall still is).
TEST(PlannerGap, AWallWhosePictureEndsShortOfTheWallIsGoneRoundClearOfIt) {
  const std::vector<Segment> wall{{2.5, -0.9, 2.5, 7.0}};  // the wall: its end 0.9 m right of the path
  const std::vector<Segment> seen{{2.5, -0.4, 2.5, 7.0}};  // its picture: 0.5 m short
  Planner p;
  PlannerConfig c;
  c.gap_guide = true;
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  Flight f;
  Vehicle veh;
  int side = 0;
  for (int k = 0; k < 500; ++k) {
    const tracking::WorldView v = true_view(seen, veh.px, veh.py, true, 0.3F);
    VelocityCommand out;
    const Vec2 own{static_cast<float>(veh.vx), static_cast<float>(veh.vy)};
    ASSERT_EQ(p.process(v, own, {0.8F, 0.0F}, static_cast<float>(kFrameDt_s), out), PlannerStatus::kOk);
    advance(veh, out, wall, 2.5, static_cast<double>(c.vehicle_radius_m), k, side, f);
  }
  EXPECT_GT(f.x_m, 4.0) << "did not go round the wall in 25 s";
  EXPECT_LT(f.y_at_wall_m, -0.9 - 0.15);
  EXPECT_GT(f.min_clearance_m, 0.1) << "passed the wall's end closer than its margin";
}

// Two poles 2.5 m ahead, 0.9 m apart across the path, as the occupancy
// holds them: one point each, in sectors that are not neighbours (no fill
// between them), so no wall. The guide leaves lone points to the velocity
// obstacles (between a slalom's poles it took the room beside a pole for a
// wall's end): every command is the one the planner gives without it.
TEST(PlannerGap, LonePointsAreLeftToTheVelocityObstacles) {
  const double poles[2][2] = {{2.5, 0.45}, {2.5, -0.45}};
  Planner with;
  Planner without;
  PlannerConfig c;
  ASSERT_EQ(without.init(c), PlannerStatus::kOk);
  c.gap_guide = true;
  ASSERT_EQ(with.init(c), PlannerStatus::kOk);
  Vehicle veh;
  double min_clearance_m = 1e9;
  for (int k = 0; k < 200; ++k) {
    tracking::WorldView v{};
    v.directions_known = true;
    for (std::size_t s = 0; s < kWorldSectors; ++s) v.free_range_m[s] = 5.0F;
    for (const auto& q : poles) {
      const double x = q[0] - veh.px;
      const double y = q[1] - veh.py;
      double a = std::atan2(y, x);
      if (a < 0.0) a += 2.0 * kPi;
      const auto sector = static_cast<std::size_t>(a / (2.0 * kPi) * kWorldSectors) % kWorldSectors;
      const auto id = static_cast<std::uint16_t>(tracking::kWorldPointIdBase + sector);
      min_clearance_m = std::fmin(min_clearance_m, std::hypot(x, y) - 0.15 - 0.05);
      if (v.count == 1U && v.items[0].id == id) continue;  // the world model keeps one point a sector
      tracking::WorldObstacle& w = v.items[v.count++];
      w.x_m = static_cast<float>(x);
      w.y_m = static_cast<float>(y);
      w.pos_cov_m2[0][0] = w.pos_cov_m2[1][1] = 0.01F;
      w.radius_m = 0.05F;
      w.id = id;
      w.kind = tracking::WorldObstacleKind::kPoint;
      w.is_static = true;
      w.in_view = true;
    }
    if (k == 0) {
      ASSERT_EQ(v.count, 2U) << "the poles must be lone points in sectors apart";
    }
    const Vec2 own{static_cast<float>(veh.vx), static_cast<float>(veh.vy)};
    VelocityCommand a;
    VelocityCommand b;
    ASSERT_EQ(with.process(v, own, {0.8F, 0.0F}, static_cast<float>(kFrameDt_s), a), PlannerStatus::kOk);
    ASSERT_EQ(without.process(v, own, {0.8F, 0.0F}, static_cast<float>(kFrameDt_s), b), PlannerStatus::kOk);
    ASSERT_EQ(a.vx_mps, b.vx_mps) << k;
    ASSERT_EQ(a.vy_mps, b.vy_mps) << k;
    veh.vx += (static_cast<double>(a.vx_mps) - veh.vx) * kFrameDt_s / test::kFcLag_s;
    veh.vy += (static_cast<double>(a.vy_mps) - veh.vy) * kFrameDt_s / test::kFcLag_s;
    veh.px += veh.vx * kFrameDt_s;
    veh.py += veh.vy * kFrameDt_s;
  }
  EXPECT_EQ(with.counters().gap_steps, 0U);
  EXPECT_GT(min_clearance_m, 0.0) << "touched a pole";
}

TEST(PlannerGap, WithoutTheGuideThe1p2mGapIsNotPassed) {
  // The reference for the first test: the velocity obstacles alone stop in
  // front of the wall (a gap narrower than two grown discs is closed to them).
  const std::vector<Segment> walls{{3.0, -6.0, 3.0, 0.3}, {3.0, 1.5, 3.0, 7.0}};
  const Flight f = fly(walls, 3.0, 0.8F, 500, false);
  EXPECT_GT(f.y_at_wall_m, 1e8);
}

// (empty, issue 17) avoid_gap_seen_empty: the doorway above, 1.1 m straight
// ahead, while the radar has not looked through it (no wall point there,
// but nothing seen beyond either) is not steered into: the vehicle stays
// short of the wall. Once looked through (the record says free to 5 m), the
// same planner flies through it near its centre.
TEST(PlannerGap, AGapNotSeenEmptyIsNotSteeredIntoOnceSeenEmptyItIs) {
  const std::vector<Segment> walls{{3.0, -6.0, 3.0, -0.55}, {3.0, 0.55, 3.0, 6.0}};
  Planner p;
  PlannerConfig c;
  c.gap_guide = true;
  c.gap_seen_empty = true;
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  Flight f;
  Vehicle veh;
  int side = 0;
  double x_unseen = 0.0;
  for (int k = 0; k < 500; ++k) {
    const bool looked = k >= 250;
    if (k == 250) x_unseen = veh.px;
    const tracking::WorldView v = true_view(walls, veh.px, veh.py, looked);
    VelocityCommand out;
    const Vec2 own{static_cast<float>(veh.vx), static_cast<float>(veh.vy)};
    ASSERT_EQ(p.process(v, own, {0.8F, 0.0F}, static_cast<float>(kFrameDt_s), out), PlannerStatus::kOk);
    advance(veh, out, walls, 3.0, static_cast<double>(c.vehicle_radius_m), k, side, f);
    if (k == 249) {
      EXPECT_GT(f.y_at_wall_m, 1e8) << "steered into a gap nobody looked through";
      EXPECT_LT(veh.px + static_cast<double>(c.vehicle_radius_m), 3.0 - 0.1);
    }
  }
  EXPECT_GT(x_unseen, 1.0) << "did not approach the wall at all";
  EXPECT_GT(f.x_m, 4.5) << "did not get through the doorway once it was seen empty";
  EXPECT_LT(std::fabs(f.y_at_wall_m), 0.15);
  EXPECT_GT(f.min_clearance_m, 0.2);
}

// avoid_seen_empty_speed: toward a direction seen empty only to 1.2 m, the
// speed settles where braking at half max_accel_mps2 stops within that range
// less the vehicle and its margin (v^2 = a (1.2 - 0.35)); toward one seen
// empty to 5 m the desired 1 m/s is kept.
TEST(PlannerGap, TheSpeedTowardADirectionStopsWithinItsSeenEmptyRange) {
  for (const float free_m : {1.2F, 5.0F}) {
    Planner p;
    PlannerConfig c;
    c.seen_empty_speed = true;
    ASSERT_EQ(p.init(c), PlannerStatus::kOk);
    tracking::WorldView v{};
    v.directions_known = true;
    for (std::size_t k = 0; k < kWorldSectors; ++k) {
      v.observed_age_s[k] = 0.0F;
      v.free_range_m[k] = 5.0F;
      v.free_age_s[k] = 0.0F;
    }
    v.free_range_m[0] = v.free_range_m[kWorldSectors - 1U] = free_m;  // straight ahead (+x): both sides of 0
    Vec2 own{1.0F, 0.01F};
    VelocityCommand out;
    for (int k = 0; k < 60; ++k) {
      ASSERT_EQ(p.process(v, own, {1.0F, 0.01F}, 0.05F, out), PlannerStatus::kOk);
      own = {out.vx_mps, out.vy_mps};
    }
    const double room = static_cast<double>(free_m) - 0.15 - 0.2;
    const double expect = std::fmin(1.0, std::sqrt(2.0 * room));
    EXPECT_NEAR(out.vx_mps, expect, 0.02) << free_m;
  }
}

}  // namespace
}  // namespace radavoid::avoidance
