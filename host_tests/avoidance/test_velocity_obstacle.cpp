// Analytic velocity-obstacle geometry against answers worked out by hand
// (straight-line kinematics) and an independent brute-force time stepping.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "avoidance/velocity_obstacle.hpp"

namespace radavoid::avoidance {
namespace {

// Independent reference: step the relative motion finely and report the
// first time the distance is <= radius (double precision).
double brute_force_ttc(Vec2 p, Vec2 w, double r, double horizon) {
  const double dt = 1e-4;
  for (double t = 0.0; t <= horizon; t += dt) {
    const double x = static_cast<double>(p.x) - static_cast<double>(w.x) * t;
    const double y = static_cast<double>(p.y) - static_cast<double>(w.y) * t;
    if (std::hypot(x, y) <= r) return t;
  }
  return INFINITY;
}

TEST(TimeToCollision, HeadOnIsGapOverClosingSpeed) {
  // 3 m ahead, grown radius 0.6 m, closing at 0.8 m/s: (3 - 0.6) / 0.8 = 3 s.
  EXPECT_NEAR(time_to_collision_s({3.0F, 0.0F}, {0.8F, 0.0F}, 0.6F), 3.0F, 1e-5F);
}

TEST(TimeToCollision, CrossingAtAnOffsetUsesThePythagoreanChord) {
  // Obstacle at (4, 0.3), vehicle flying +x at 1 m/s, radius 0.5: contact when
  // (4 - t)^2 + 0.09 = 0.25 -> t = 4 - 0.4.
  EXPECT_NEAR(time_to_collision_s({4.0F, 0.3F}, {1.0F, 0.0F}, 0.5F), 3.6F, 1e-5F);
}

TEST(TimeToCollision, PassingWideNeverCollides) {
  EXPECT_EQ(time_to_collision_s({4.0F, 0.51F}, {1.0F, 0.0F}, 0.5F), kNoCollision_s);
}

TEST(TimeToCollision, RecedingObstacleNeverCollides) {
  // Directly ahead but moving away faster than the vehicle approaches.
  EXPECT_EQ(time_to_collision_s({2.0F, 0.0F}, {-0.1F, 0.0F}, 0.6F), kNoCollision_s);
  // Behind the vehicle, vehicle flying forward.
  EXPECT_EQ(time_to_collision_s({-1.5F, 0.2F}, {0.8F, 0.0F}, 0.6F), kNoCollision_s);
}

TEST(TimeToCollision, InsideTheGrownDiscIsZero) {
  EXPECT_EQ(time_to_collision_s({0.3F, 0.2F}, {0.0F, 0.0F}, 0.6F), 0.0F);
}

TEST(TimeToCollision, AgreesWithBruteForceOnRandomGeometry) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> pos(-5.0F, 5.0F);
  std::uniform_real_distribution<float> vel(-2.0F, 2.0F);
  std::uniform_real_distribution<float> rad(0.2F, 1.0F);
  int hits = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec2 p{pos(rng), pos(rng)};
    const Vec2 w{vel(rng), vel(rng)};
    const float r = rad(rng);
    const double want = brute_force_ttc(p, w, r, 6.0);
    const float got = time_to_collision_s(p, w, r);
    if (std::isinf(want)) {
      EXPECT_TRUE(got > 5.99F) << i;  // never, or only after the brute-force horizon
    } else {
      ++hits;
      EXPECT_NEAR(got, want, 2e-3) << i;
    }
  }
  EXPECT_GT(hits, 20);
}

TEST(ConeLegs, HalfAngleIsAsinOfRadiusOverDistance) {
  const ConeLegs legs = cone_legs({2.0F, 0.0F}, 1.0F);
  ASSERT_TRUE(legs.valid);
  // asin(1/2) = 30 deg, left leg counter-clockwise.
  EXPECT_NEAR(legs.left.x, std::cos(0.5235988F), 1e-6F);
  EXPECT_NEAR(legs.left.y, std::sin(0.5235988F), 1e-6F);
  EXPECT_NEAR(legs.right.y, -std::sin(0.5235988F), 1e-6F);
  // A relative velocity along a leg grazes the disc: no entry.
  EXPECT_EQ(time_to_collision_s({2.0F, 0.0F}, 1.001F * legs.left, 0.999F), kNoCollision_s);
}

TEST(ConeLegs, NoConeFromInside) {
  EXPECT_FALSE(cone_legs({0.5F, 0.0F}, 1.0F).valid);
}

TEST(ClosingSpeed, SignFollowsTheRangeRate) {
  EXPECT_NEAR(closing_speed_mps({2.0F, 0.0F}, {0.5F, 0.3F}), 0.5F, 1e-6F);
  EXPECT_NEAR(closing_speed_mps({0.0F, -1.0F}, {0.0F, 0.4F}), -0.4F, 1e-6F);
}

}  // namespace
}  // namespace radavoid::avoidance
