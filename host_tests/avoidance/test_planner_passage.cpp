// The passage rule (PlannerConfig::passage_open): a doorway's jambs and the
// wall points beside them leave the radar's view as the vehicle reaches the
// wall and their sigma grows (the world model's 0.1 m seen, 0.37 m 1.8 s
// later in the sim's oracle doorway trials). Their discs grown by k_sigma x
// sigma then close the opening from both sides. The geometry is written
// here: a wall 1.2 m ahead (its face at x = 1.2 m, 0.1 m thick) with a gap
// 1.2 m wide centred on the path, the ideal occupancy (wall_flight.hpp: the
// nearest wall point per 10 degree sector), every point at sigma 0.35 m.
// The body + vehicle + margin of a point is 0.05 + 0.15 + 0.2 = 0.4 m: the
// jambs' ungrown discs leave 1.2 - 2 x 0.4 = 0.4 m of the opening, their
// grown discs (0.4 + 2 x 0.35 = 1.1 m) overlap by 1.0 m. A velocity
// through the gap's centre (y = 0) passes 0.6 m from either jamb; one
// aimed at a jamb runs into its ungrown disc after 0.94 m (1.6 s at 0.6 m/s,
// inside the 3 s horizon).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "avoidance/planner.hpp"
#include "tracking/world_model.hpp"
#include "wall_flight.hpp"

namespace radavoid::avoidance {
namespace {

using test::Segment;
using test::true_view;

constexpr float kSpeed_mps = 0.6F;
constexpr double kSpeedD_mps = 0.6;

const std::vector<Segment>& doorway() {
  static const std::vector<Segment> walls{{1.2, -6.0, 1.2, -0.6}, {1.2, 0.6, 1.2, 6.0},   {1.3, -6.0, 1.3, -0.6},
                                          {1.3, 0.6, 1.3, 6.0},   {1.2, -0.6, 1.3, -0.6}, {1.2, 0.6, 1.3, 0.6}};
  return walls;
}

// One step from the origin, flying `desired` already (own velocity = desired).
VelocityCommand step(float passage_open, Vec2 desired) {
  Planner p;
  PlannerConfig c;
  c.passage_open = passage_open;
  EXPECT_EQ(p.init(c), PlannerStatus::kOk);
  const tracking::WorldView v = true_view(doorway(), 0.0, 0.0, true, 0.35F);
  VelocityCommand out;
  EXPECT_EQ(p.process(v, desired, desired, 0.05F, out), PlannerStatus::kOk);
  return out;
}

Vec2 toward(double x, double y) {
  const double d = std::hypot(x, y);
  return {static_cast<float>(kSpeedD_mps * x / d), static_cast<float>(kSpeedD_mps * y / d)};
}

TEST(PlannerPassage, TheGrownDiscsCloseTheGapWithoutTheRule) {
  const VelocityCommand out = step(0.0F, {kSpeed_mps, 0.0F});
  EXPECT_TRUE(out.avoiding) << "the grown discs leave the gap open: the test shows nothing";
}

TEST(PlannerPassage, AVelocityThroughTheGapsCentreIsAdmittedAsItsPointsGrow) {
  for (const float f : {0.5F, 1.0F}) {
    const VelocityCommand out = step(f, {kSpeed_mps, 0.0F});
    EXPECT_FALSE(out.avoiding) << "passage_open " << f;
    EXPECT_NEAR(out.vx_mps, kSpeed_mps, 1e-4F) << "passage_open " << f;
    EXPECT_NEAR(out.vy_mps, 0.0F, 1e-4F) << "passage_open " << f;
  }
}

TEST(PlannerPassage, AVelocityIntoAJambOrTheWallBesideItIsNotAdmitted) {
  for (const float f : {0.5F, 1.0F}) {
    for (const double y : {0.6, -0.6, 0.75, -0.9, 1.5}) {
      const Vec2 d = toward(1.2, y);
      const VelocityCommand out = step(f, d);
      EXPECT_TRUE(out.avoiding) << "passage_open " << f << ", aimed at the wall at y = " << y;
    }
  }
}

TEST(PlannerPassage, AWallWhosePictureHasAGapIsNotAnOpeningUnlessLookedThrough) {
  // A continuous wall 1.2 m ahead whose picture lacks its points within
  // 0.6 m of the path (the oracle's picture of a wall seen straight on,
  // doorway trial 9 of seed 1: no point in the sectors ahead, the next ones
  // 0.95 m apart): the directions between were seen only to the wall (the
  // view's free range is the wall's distance there), so no opening.
  const std::vector<Segment> wall{{1.2, -6.0, 1.2, 6.0}};
  tracking::WorldView v = true_view(wall, 0.0, 0.0, true, 0.35F);
  std::uint8_t kept = 0;
  for (std::uint8_t i = 0; i < v.count; ++i) {
    if (std::fabs(v.items[i].y_m) < 0.6F) continue;
    v.items[kept++] = v.items[i];
  }
  ASSERT_LT(kept, v.count) << "no point removed: the test shows nothing";
  v.count = kept;
  Planner p;
  PlannerConfig c;
  c.passage_open = 1.0F;
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  VelocityCommand out;
  ASSERT_EQ(p.process(v, {kSpeed_mps, 0.0F}, {kSpeed_mps, 0.0F}, 0.05F, out), PlannerStatus::kOk);
  EXPECT_TRUE(out.avoiding) << "flew into the wall through the gap of its picture";
  EXPECT_EQ(p.counters().passage_steps, 0U);
}

}  // namespace
}  // namespace radavoid::avoidance
