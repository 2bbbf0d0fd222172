// Mission (firmware/app/mission.hpp): the desired velocity, at the goal point
// when there is one, else back onto the line the vehicle was on when our
// commands took over.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/app/mission.hpp"

namespace radavoid::fw {
namespace {

TEST(Mission, StraightAheadAtTheCruiseSpeedWhileNotStreaming) {
  config::AppConfig c{};
  c.cruise_speed_mps = 1.5F;
  Mission m{c};
  const avoidance::Vec2 d = m.desired_mps(false, {1.0F, 0.7F}, 0.05F);
  EXPECT_EQ(d.x, 1.5F);
  EXPECT_EQ(d.y, 0.0F);
  EXPECT_EQ(m.lateral_offset_m(), 0.0F);
  EXPECT_EQ(m.along_m(), 0.0F);
}

TEST(Mission, BackTowardsTheLineInProportionToTheOffsetAtMostTheCruiseSpeed) {
  config::AppConfig c{};  // cruise 0.8 m/s, return gain 0.5 /s, no goal
  Mission m{c};
  avoidance::Vec2 d = m.desired_mps(true, {0.8F, 0.5F}, 1.0F);  // 0.5 m to the left
  EXPECT_FLOAT_EQ(m.lateral_offset_m(), 0.5F);
  EXPECT_FLOAT_EQ(m.along_m(), 0.8F);
  EXPECT_FLOAT_EQ(d.x, 0.8F);
  EXPECT_FLOAT_EQ(d.y, -0.25F);
  EXPECT_FALSE(m.aiming_at_goal());
  d = m.desired_mps(true, {0.8F, -4.5F}, 1.0F);  // 4 m to the right: limited to the cruise speed
  EXPECT_FLOAT_EQ(m.lateral_offset_m(), -4.0F);
  EXPECT_FLOAT_EQ(d.y, 0.8F);
  // The stream stops (the pilot took over): the line is forgotten.
  d = m.desired_mps(false, {0.0F, 0.0F}, 0.05F);
  EXPECT_EQ(m.lateral_offset_m(), 0.0F);
  EXPECT_EQ(m.along_m(), 0.0F);
  EXPECT_EQ(d.y, 0.0F);
}

TEST(Mission, ANonFiniteOffsetStartsAgainFromTheLine) {
  config::AppConfig c{};
  Mission m{c};
  (void)m.desired_mps(true, {0.8F, 0.5F}, 1.0F);
  avoidance::Vec2 d = m.desired_mps(true, {0.8F, NAN}, 0.05F);
  EXPECT_EQ(m.lateral_offset_m(), 0.0F);
  EXPECT_EQ(m.along_m(), 0.0F);
  EXPECT_EQ(d.y, 0.0F);
  c.goal_ahead_m = 5.0F;
  (void)m.desired_mps(true, {0.8F, 0.5F}, 1.0F);
  d = m.desired_mps(true, {INFINITY, 0.0F}, 0.05F);
  EXPECT_EQ(m.along_m(), 0.0F);
  EXPECT_TRUE(std::isfinite(d.x) && std::isfinite(d.y));
  EXPECT_FLOAT_EQ(d.x, c.cruise_speed_mps);  // the goal straight ahead again
  EXPECT_EQ(d.y, 0.0F);
}

TEST(Mission, FollowsTheConfigurationInForce) {
  config::AppConfig c{};
  Mission m{c};
  c.cruise_speed_mps = 2.0F;  // re-configured: the reference sees it
  c.track_return_gain_per_s = 0.0F;
  const avoidance::Vec2 d = m.desired_mps(true, {0.0F, 1.0F}, 1.0F);
  EXPECT_EQ(d.x, 2.0F);
  EXPECT_EQ(d.y, 0.0F);  // gain 0: keeps flying parallel
}

TEST(Mission, AimsAtTheGoalPointFromWhereverTheAvoidanceLeftTheVehicle) {
  config::AppConfig c{};
  c.cruise_speed_mps = 1.5F;
  c.goal_ahead_m = 8.0F;
  c.goal_left_m = 0.0F;
  Mission m{c};
  // 6.8 m along, 0.9 m to the left: the goal is 1.2 m ahead and 0.9 m right.
  const avoidance::Vec2 d = m.desired_mps(true, {6.8F, 0.9F}, 1.0F);
  EXPECT_TRUE(m.aiming_at_goal());
  EXPECT_NEAR(std::hypot(d.x, d.y), 1.5F, 1e-5F);  // the cruise speed
  EXPECT_NEAR(d.x, 1.5F * 1.2F / 1.5F, 1e-5F);     // along (1.2, -0.9) / 1.5 m
  EXPECT_NEAR(d.y, -1.5F * 0.9F / 1.5F, 1e-5F);
  // A goal beside the line: aimed at as well.
  c.goal_left_m = 2.0F;
  const avoidance::Vec2 e = m.desired_mps(true, {0.0F, 0.0F}, 0.05F);
  EXPECT_NEAR(e.x, 1.5F * 1.2F / std::hypot(1.2F, 1.1F), 1e-5F);
  EXPECT_NEAR(e.y, 1.5F * 1.1F / std::hypot(1.2F, 1.1F), 1e-5F);
}

// The slalom's failure: the last pole passed 1.2 m before the goal with the
// vehicle 0.9 m beside the line. Flown exactly as desired (a perfect FC), the
// vehicle must come within the simulator's 0.5 m of the goal; the straight
// line from there to the goal passes through it. (Returning to the line at
// 0.5 /s x the offset instead leaves it 0.9 exp(-1.2 / 3) = 0.6 m off.)
TEST(Mission, ReachesTheGoalAfterTheLastObstacleLeftItBesideTheLine) {
  config::AppConfig c{};
  c.cruise_speed_mps = 1.5F;
  c.goal_ahead_m = 8.0F;
  Mission m{c};
  constexpr float kDt = 0.05F;
  avoidance::Vec2 v = m.desired_mps(true, {6.8F, 0.9F}, 1.0F);
  float x = 6.8F;
  float y = 0.9F;
  float closest_m = std::hypot(8.0F - x, y);
  for (int i = 0; i < 200; ++i) {
    x += v.x * kDt;
    y += v.y * kDt;
    closest_m = std::fmin(closest_m, std::hypot(8.0F - x, y));
    v = m.desired_mps(true, v, kDt);
  }
  EXPECT_LT(closest_m, 0.1F);
  // Passed: on along the line (no turning back to a point behind).
  EXPECT_FALSE(m.aiming_at_goal());
  EXPECT_GT(v.x, 0.0F);
  EXPECT_NEAR(m.along_m(), x, 1e-3F);
  EXPECT_NEAR(m.lateral_offset_m(), y, 1e-3F);
}

}  // namespace
}  // namespace radavoid::fw
