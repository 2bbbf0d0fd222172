// Mission (firmware/app/mission.hpp): the desired velocity, back onto the
// line the vehicle was on when our commands took over.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/app/mission.hpp"

namespace radavoid::fw {
namespace {

TEST(Mission, StraightAheadAtTheCruiseSpeedWhileNotStreaming) {
  config::AppConfig c{};
  c.cruise_speed_mps = 1.5F;
  Mission m{c};
  const avoidance::Vec2 d = m.desired_mps(false, 0.7F, 0.05F);
  EXPECT_EQ(d.x, 1.5F);
  EXPECT_EQ(d.y, 0.0F);
  EXPECT_EQ(m.lateral_offset_m(), 0.0F);
}

TEST(Mission, BackTowardsTheLineInProportionToTheOffsetAtMostTheCruiseSpeed) {
  config::AppConfig c{};  // cruise 0.8 m/s, return gain 0.5 /s
  Mission m{c};
  avoidance::Vec2 d = m.desired_mps(true, 0.5F, 1.0F);  // 0.5 m to the left
  EXPECT_FLOAT_EQ(m.lateral_offset_m(), 0.5F);
  EXPECT_FLOAT_EQ(d.x, 0.8F);
  EXPECT_FLOAT_EQ(d.y, -0.25F);
  d = m.desired_mps(true, -4.5F, 1.0F);  // 4 m to the right: limited to the cruise speed
  EXPECT_FLOAT_EQ(m.lateral_offset_m(), -4.0F);
  EXPECT_FLOAT_EQ(d.y, 0.8F);
  // The stream stops (the pilot took over): the line is forgotten.
  d = m.desired_mps(false, 0.0F, 0.05F);
  EXPECT_EQ(m.lateral_offset_m(), 0.0F);
  EXPECT_EQ(d.y, 0.0F);
}

TEST(Mission, ANonFiniteOffsetStartsAgainFromTheLine) {
  config::AppConfig c{};
  Mission m{c};
  (void)m.desired_mps(true, 0.5F, 1.0F);
  const avoidance::Vec2 d = m.desired_mps(true, NAN, 0.05F);
  EXPECT_EQ(m.lateral_offset_m(), 0.0F);
  EXPECT_EQ(d.y, 0.0F);
}

TEST(Mission, FollowsTheConfigurationInForce) {
  config::AppConfig c{};
  Mission m{c};
  c.cruise_speed_mps = 2.0F;  // re-configured: the reference sees it
  c.track_return_gain_per_s = 0.0F;
  const avoidance::Vec2 d = m.desired_mps(true, 1.0F, 1.0F);
  EXPECT_EQ(d.x, 2.0F);
  EXPECT_EQ(d.y, 0.0F);  // gain 0: keeps flying parallel
}

}  // namespace
}  // namespace radavoid::fw
