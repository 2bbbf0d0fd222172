// The planner's way round on the world model (PlannerConfig::way_round):
// closed loops of a vehicle that follows the command through a first-order
// lag, the world model fed with the returns of walls seen from where the
// vehicle is. The expectations are geometric: where the wall's open end or
// gap is, whether the vehicle fits, the distance from its disc to the walls
// (segments written here), never the planner's own output.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "avoidance/planner.hpp"
#include "tracking/world_model.hpp"
#include "wall_flight.hpp"

namespace radavoid::avoidance {
namespace {

using test::advance;
using test::Flight;
using test::kFrameDt_s;
using test::Segment;
using test::Vehicle;

// The vehicle starts at the origin heading +x and asks for `speed` along +x.
// Each frame every wall gives its specular return (the foot of the
// perpendicular) and up to three returns at random points of it, in the
// radar's view (0.5..5 m, 65 degrees either side), with a static radial velocity.
Flight fly(const std::vector<Segment>& walls, double wall_x, float speed_mps, int frames, unsigned seed) {
  tracking::WorldModel w;
  EXPECT_EQ(w.init({}), tracking::WorldModelStatus::kOk);
  Planner p;
  PlannerConfig c;
  c.way_round = true;
  EXPECT_EQ(p.init(c), PlannerStatus::kOk);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Flight f;
  Vehicle veh;
  int side = 0;
  for (int k = 0; k < frames; ++k) {
    dsp::DetectionList d{};
    for (const Segment& s : walls) {
      const double wl2 = (s.bx - s.ax) * (s.bx - s.ax) + (s.by - s.ay) * (s.by - s.ay);
      const double foot = ((veh.px - s.ax) * (s.bx - s.ax) + (veh.py - s.ay) * (s.by - s.ay)) / wl2;
      int added = 0;
      for (int j = 0; j < 12 && added < 4 && d.count < kMaxDetections; ++j) {
        const double t = j == 0 ? foot : u(rng);
        if (t < 0.0 || t > 1.0) continue;
        const double x = s.ax + t * (s.bx - s.ax) - veh.px;
        const double y = s.ay + t * (s.by - s.ay) - veh.py;
        const double r = std::hypot(x, y);
        const double b = std::atan2(y, x);
        if (std::fabs(b) > 1.13 || r > 5.0 || r < 0.5) continue;
        const double vr = -(veh.vx * x + veh.vy * y) / r;
        d.items[d.count++] = {static_cast<float>(r), static_cast<float>(b), static_cast<float>(vr), 20.0F, 0, 0};
        ++added;
      }
    }
    tracking::WorldInput in;
    in.ego = {static_cast<float>(veh.vx), static_cast<float>(veh.vy), 0.0F, true, 0.05F};
    in.dt_s = static_cast<float>(kFrameDt_s);
    tracking::WorldView v{};
    EXPECT_EQ(w.process({}, d, in, v), tracking::WorldModelStatus::kOk);
    VelocityCommand out;
    const Vec2 own{static_cast<float>(veh.vx), static_cast<float>(veh.vy)};
    EXPECT_EQ(p.process(v, own, {speed_mps, 0.0F}, static_cast<float>(kFrameDt_s), out), PlannerStatus::kOk);
    advance(veh, out, walls, wall_x, static_cast<double>(c.vehicle_radius_m), k, side, f);
  }
  return f;
}

TEST(PlannerWayRound, AWallIsGoneRoundByItsOpenEnd) {
  // A wall 2.5 m ahead across the path from far right to 0.6 m left of it:
  // the only way on is round its left end.
  const std::vector<Segment> walls{{2.5, -6.0, 2.5, 0.6}};
  const Flight f = fly(walls, 2.5, 0.8F, 400, 11U);
  EXPECT_GT(f.x_m, 4.0) << "did not get past the wall in 20 s";
  EXPECT_GT(f.y_at_wall_m, 0.6) << "crossed the wall's line beside its end";
  EXPECT_GT(f.min_clearance_m, 0.2);
}

TEST(PlannerWayRound, AGapWideEnoughForTheVehicleAndItsMarginsIsFlownThrough) {
  // A wall across the view with a gap 1.6 m wide, its centre 0.8 m left of
  // the path (the path itself blocked): the vehicle (0.3 m across) with
  // 0.2 m margin and 2 sigma of the points on each side fits through.
  const std::vector<Segment> walls{{3.0, -6.0, 3.0, 0.0}, {3.0, 1.6, 3.0, 7.0}};
  const Flight f = fly(walls, 3.0, 0.8F, 400, 12U);
  EXPECT_GT(f.x_m, 4.5) << "did not get through the gap in 20 s";
  EXPECT_GT(f.y_at_wall_m, 0.0);
  EXPECT_LT(f.y_at_wall_m, 1.6);
  EXPECT_GT(f.min_clearance_m, 0.2);
}

TEST(PlannerWayRound, AGapNarrowerThanTheVehiclePlusMarginsIsNotFlownThrough) {
  // A gap 0.5 m wide straight ahead: the vehicle is 0.3 m across, with the
  // 0.2 m margin either side it needs 0.7 m. It must not try.
  const std::vector<Segment> walls{{2.5, -6.0, 2.5, -0.25}, {2.5, 0.25, 2.5, 6.0}};
  const Flight f = fly(walls, 2.5, 0.8F, 400, 13U);
  EXPECT_GT(f.y_at_wall_m, 1e8) << "went through a gap it does not fit";
  EXPECT_GT(f.min_clearance_m, 0.0) << "touched the wall";
}

TEST(PlannerWayRound, AWallWithNoWayRoundIsNeverTouched) {
  // A wall across the whole view: no way on within it.
  const std::vector<Segment> walls{{2.0, -8.0, 2.0, 8.0}};
  const Flight f = fly(walls, 2.0, 0.8F, 400, 14U);
  EXPECT_GT(f.y_at_wall_m, 1e8) << "crossed the wall";
  EXPECT_GT(f.min_clearance_m, 0.1) << "came within 0.1 m of the wall";
}

TEST(PlannerWayRound, ASymmetricWallIsGoneRoundOnOneSideWithoutSwitching) {
  // A wall 3 m long centred on the path: both ends as good. The vehicle
  // picks one and keeps it: its lateral velocity never changes sign before
  // it is past the wall.
  const std::vector<Segment> walls{{2.5, -1.5, 2.5, 1.5}};
  const Flight f = fly(walls, 2.5, 0.8F, 400, 15U);
  EXPECT_GT(f.x_m, 4.0);
  EXPECT_GT(std::fabs(f.y_at_wall_m), 1.5);
  EXPECT_EQ(f.lateral_switches, 0);
  EXPECT_GT(f.min_clearance_m, 0.2);
}

}  // namespace
}  // namespace radavoid::avoidance
