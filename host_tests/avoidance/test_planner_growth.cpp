// The growth pass (PlannerConfig::growth_pass): a doorway's jambs leave the
// radar's 65 degree view as the vehicle reaches the wall, and the world
// model's sigma of a point out of view grows with the own-velocity error
// (0.1 m seen, then the variance rate 2 sigma_v^2 tau of the dead reckoning:
// 2 x 0.4^2 x 0.3 = 0.096 m^2/s, what the sim's oracle doorway trial 62 of
// seed 1 shows: 0.1 -> 0.37 m in 1.8 s). The view here is the true one
// (wall_flight.hpp) with that growth written on each point that is out of
// view, from the moment its sector left the view. The expectations are
// geometric: where the vehicle crossed the wall's line, the distance from
// its disc to the walls, never the planner's output.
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

constexpr double kSeenSigma_m = 0.1;
constexpr double kGrowth_m2ps = 2.0 * 0.4 * 0.4 * 0.3;  // 2 sigma_v^2 tau

// From the origin heading +x (the heading held), asking for `speed` along +x.
Flight fly(const std::vector<Segment>& walls, double wall_x, float speed_mps, int frames, bool growth_pass) {
  Planner p;
  PlannerConfig c;
  c.growth_pass = growth_pass;
  EXPECT_EQ(p.init(c), PlannerStatus::kOk);
  Flight f;
  Vehicle veh;
  int side = 0;
  double out_of_view_s[kWorldSectors] = {};
  for (int k = 0; k < frames; ++k) {
    tracking::WorldView v = true_view(walls, veh.px, veh.py);
    // The growth of each point out of view (heading +x: bearing = direction).
    for (std::uint8_t i = 0; i < v.count; ++i) {
      tracking::WorldObstacle& w = v.items[i];
      const auto s = static_cast<std::size_t>(w.id - tracking::kWorldPointIdBase);
      const bool in_view = std::fabs(std::atan2(static_cast<double>(w.y_m), static_cast<double>(w.x_m))) < 1.134;
      out_of_view_s[s] = in_view ? 0.0 : out_of_view_s[s] + kFrameDt_s;
      const double var = kSeenSigma_m * kSeenSigma_m + kGrowth_m2ps * out_of_view_s[s];
      w.pos_cov_m2[0][0] = w.pos_cov_m2[1][1] = static_cast<float>(var);
      w.in_view = in_view;
    }
    VelocityCommand out;
    const Vec2 own{static_cast<float>(veh.vx), static_cast<float>(veh.vy)};
    EXPECT_EQ(p.process(v, own, {speed_mps, 0.0F}, static_cast<float>(kFrameDt_s), out), PlannerStatus::kOk);
    advance(veh, out, walls, wall_x, static_cast<double>(c.vehicle_radius_m), k, side, f);
  }
  return f;
}

TEST(PlannerGrowth, ADoorway1p3mWideStraightAheadIsFlownThroughAsItsJambsLeaveTheView) {
  // A wall 2.5 m ahead, 0.1 m thick as the sim's (its face at 2.45 m), a
  // gap 1.3 m wide on the path: 0.5 m from the vehicle's disc to each jamb
  // at its centre, the body + vehicle + margin of a point 0.4 m. Both jambs
  // are out of view within 0.65 / tan(65 deg) = 0.30 m of the face; 0.6 m
  // on at 0.6 m/s their sigma is about 0.3 m, their grown discs 1.0 m.
  const std::vector<Segment> walls{{2.45, -6.0, 2.45, -0.65}, {2.45, 0.65, 2.45, 6.0},    {2.55, -6.0, 2.55, -0.65},
                                   {2.55, 0.65, 2.55, 6.0},   {2.45, -0.65, 2.55, -0.65}, {2.45, 0.65, 2.55, 0.65}};
  for (const bool on : {false, true}) {
    const Flight f = fly(walls, 2.5, 0.6F, 400, on);
    if (on) {
      EXPECT_GT(f.x_m, 3.5) << "did not get through the doorway in 20 s";
      EXPECT_LT(std::fabs(f.y_at_wall_m), 0.2);
      EXPECT_GT(f.min_clearance_m, 0.3);
      EXPECT_LT(f.time_at_wall_s, 1.6 * 2.5 / 0.6) << "not on time";
    } else {
      // Without it: backed out of the grown discs, in again, out again (the old behaviour).
      EXPECT_LT(f.x_m, 2.5) << "the old behaviour got through: the test shows nothing";
    }
  }
}

TEST(PlannerGrowth, APointsBodyAndMarginStillHoldInsideItsGrowth) {
  // The jambs 0.8 m apart (0.4 m from the path each, the body + vehicle +
  // margin of a point): the growth pass lets nothing through that its
  // points' ungrown discs close; the vehicle stops in front, no contact.
  const std::vector<Segment> walls{{2.45, -6.0, 2.45, -0.4}, {2.45, 0.4, 2.45, 6.0}};
  const Flight f = fly(walls, 2.45, 0.6F, 400, true);
  EXPECT_GT(f.y_at_wall_m, 1e8) << "went through a gap its points' bodies and margins close";
  EXPECT_GT(f.min_clearance_m, 0.1);
}

}  // namespace
}  // namespace radavoid::avoidance
