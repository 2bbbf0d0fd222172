// The avoidance planner: analytic geometry cases, closed-loop passes in a
// tiny kinematic simulation (the vehicle flies the command exactly), the
// defects docs/method.md section 7 lists, and property tests on random input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "avoidance/planner.hpp"

namespace radavoid::avoidance {
namespace {

using tracking::Track;
using tracking::TrackList;
using tracking::TrackState;

constexpr float kDt_s = 0.02F;  // 50 Hz control step
const float kNan = std::numeric_limits<float>::quiet_NaN();

Track confirmed(std::uint16_t id, float x, float y, float vx_abs = 0.0F, float vy_abs = 0.0F, float sigma = 0.05F) {
  Track t;
  t.id = id;
  t.state = TrackState::kConfirmed;
  t.x_m = x;
  t.y_m = y;
  t.vx_abs_mps = vx_abs;
  t.vy_abs_mps = vy_abs;
  t.pos_cov_m2[0][0] = sigma * sigma;
  t.pos_cov_m2[1][1] = sigma * sigma;
  return t;
}

TrackList list_of(std::initializer_list<Track> tracks) {
  TrackList l;
  for (const Track& t : tracks) l.items[l.count++] = t;
  return l;
}

PlannerConfig vo_config() {
  return PlannerConfig{};
}

// Grown radius of a track with the default config and sigma.
float grown_radius(const PlannerConfig& c, float sigma = 0.05F) {
  return c.vehicle_radius_m + c.obstacle_radius_m + c.safety_margin_m + c.k_sigma * sigma;
}

struct World {
  struct Pole {
    Vec2 pos_m;
    Vec2 vel_mps;
  };
  std::vector<Pole> poles;
  Vec2 vehicle_m{};
  Vec2 velocity_mps{};
  float min_clearance_m = 1e9F;  // centre distance minus (vehicle + pole radius)
  std::vector<float> vy_cmd;
  int avoiding_steps = 0;

  // Runs `steps` control steps; the vehicle follows the command exactly
  // (the FC's velocity loop is ideal). Body axes = world axes (yaw held).
  void run(Planner& p, Vec2 desired, int steps, const PlannerConfig& c, std::mt19937* noise = nullptr,
           float noise_m = 0.0F) {
    std::normal_distribution<float> n(0.0F, 1.0F);
    for (int s = 0; s < steps; ++s) {
      TrackList l;
      for (std::size_t i = 0; i < poles.size(); ++i) {
        const Vec2 rel = poles[i].pos_m - vehicle_m;
        const float jx = noise != nullptr ? noise_m * n(*noise) : 0.0F;
        const float jy = noise != nullptr ? noise_m * n(*noise) : 0.0F;
        l.items[l.count++] = confirmed(static_cast<std::uint16_t>(i + 1), rel.x + jx, rel.y + jy, poles[i].vel_mps.x,
                                       poles[i].vel_mps.y);
      }
      VelocityCommand out;
      EXPECT_EQ(p.process(l, velocity_mps, desired, kDt_s, out), PlannerStatus::kOk);
      ASSERT_TRUE(out.valid);
      avoiding_steps += out.avoiding ? 1 : 0;
      vy_cmd.push_back(out.vy_mps);
      velocity_mps = {out.vx_mps, out.vy_mps};
      vehicle_m = vehicle_m + kDt_s * velocity_mps;
      for (auto& pole : poles) {
        pole.pos_m = pole.pos_m + kDt_s * pole.vel_mps;
        min_clearance_m =
            std::min(min_clearance_m, norm(pole.pos_m - vehicle_m) - c.vehicle_radius_m - c.obstacle_radius_m);
      }
    }
  }
};

// --- configuration ----------------------------------------------------------

TEST(PlannerConfig, DefaultsAreAccepted) {
  Planner p;
  EXPECT_EQ(p.init(vo_config()), PlannerStatus::kOk);
}

TEST(PlannerConfig, OutOfRangeValuesAreRejected) {
  Planner p;
  PlannerConfig c;
  c.vehicle_radius_m = 0.0F;
  EXPECT_EQ(p.init(c), PlannerStatus::kInvalidConfig);
  c = {};
  c.horizon_s = kNan;
  EXPECT_EQ(p.init(c), PlannerStatus::kInvalidConfig);
  c = {};
  c.sidestep_speed_mps = c.max_speed_mps + 0.1F;
  EXPECT_EQ(p.init(c), PlannerStatus::kInvalidConfig);
  // A failed init leaves the planner unusable, not half-configured.
  VelocityCommand out;
  EXPECT_EQ(p.process(TrackList{}, {}, {0.5F, 0.0F}, kDt_s, out), PlannerStatus::kNotInitialised);
  EXPECT_FALSE(out.valid);
}

// --- geometry with analytic answers -------------------------------------------

TEST(PlannerVo, FreeSpaceGivesTheDesiredVelocity) {
  Planner p;
  ASSERT_EQ(p.init(vo_config()), PlannerStatus::kOk);
  VelocityCommand out;
  ASSERT_EQ(p.process(TrackList{}, {0.8F, 0.1F}, {0.8F, 0.1F}, kDt_s, out), PlannerStatus::kOk);
  EXPECT_TRUE(out.valid);
  EXPECT_FALSE(out.avoiding);
  EXPECT_FLOAT_EQ(out.vx_mps, 0.8F);
  EXPECT_FLOAT_EQ(out.vy_mps, 0.1F);
}

TEST(PlannerVo, ACruiseFasterThanMaxSpeedIsNotCapped) {
  // max_speed_mps (1 m/s) is the floor of the step's limit, not a cap on
  // the mission's cruise (the simulator's go up to 1.5 m/s): capped, every
  // flight would be late against the straight flight at its cruise.
  Planner p;
  PlannerConfig c = vo_config();
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  VelocityCommand out;
  // Off (the default): capped at max_speed_mps.
  ASSERT_EQ(p.process(TrackList{}, {1.0F, 0.0F}, {1.5F, 0.0F}, kDt_s, out), PlannerStatus::kOk);
  EXPECT_FLOAT_EQ(out.vx_mps, c.max_speed_mps);
  c.follow_cruise = true;
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  ASSERT_EQ(p.process(TrackList{}, {1.5F, 0.0F}, {1.5F, 0.0F}, kDt_s, out), PlannerStatus::kOk);
  EXPECT_FALSE(out.avoiding);
  EXPECT_FLOAT_EQ(out.vx_mps, 1.5F);
  // A pole passed 0.9 m beside the path (clear of its grown disc, 0.55 m +
  // 2 sigma, by less than 0.5 m more): near obstacles the speed stays at
  // max_speed_mps (a jamb seen late, a position off by its sigma), though
  // the desired velocity is admissible.
  ASSERT_EQ(p.process(list_of({confirmed(1, 2.0F, 0.9F, 0.0F, 0.0F, 0.05F)}), {1.5F, 0.0F}, {1.5F, 0.0F}, kDt_s, out),
            PlannerStatus::kOk);
  EXPECT_FALSE(out.avoiding);
  EXPECT_LT(out.vx_mps, 1.5F);
  EXPECT_NEAR(out.vx_mps, 1.5F - c.max_accel_mps2 * kDt_s, 1e-5F);  // slowing toward max_speed_mps
  EXPECT_NEAR(out.vy_mps, 0.0F, 1e-6F);
  // 2 m beside it: free space, the cruise.
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  ASSERT_EQ(p.process(list_of({confirmed(1, 2.0F, 2.0F, 0.0F, 0.0F, 0.05F)}), {1.5F, 0.0F}, {1.5F, 0.0F}, kDt_s, out),
            PlannerStatus::kOk);
  EXPECT_FLOAT_EQ(out.vx_mps, 1.5F);
  p.reset();
  // Going round a pole ahead: no faster than the cruise, and slowed at
  // max_accel_mps2 to max_speed_mps (a free flight keeps the cruise; going
  // round, the stopping distance counts), never to a crawl.
  Vec2 own{1.5F, 0.0F};
  for (int k = 0; k < 20; ++k) {
    ASSERT_EQ(p.process(list_of({confirmed(1, 3.0F - 1.5F * kDt_s * static_cast<float>(k), 0.05F)}), own, {1.5F, 0.0F},
                        kDt_s, out),
              PlannerStatus::kOk);
    own = {out.vx_mps, out.vy_mps};
    EXPECT_LE(norm(own), 1.5F * (1.0F + 1e-5F));
  }
  EXPECT_TRUE(out.avoiding);
  EXPECT_GT(std::fabs(out.vy_mps), 0.2F);  // going round, not braking to a crawl
  EXPECT_GT(norm(own), 0.95F * c.max_speed_mps);
}

TEST(PlannerVo, HeadOnInsideTheHorizonAvoids) {
  // 2 m ahead, 0.8 m/s: ttc = (2 - 0.7) / 0.8 = 1.6 s < 3 s horizon.
  Planner p;
  ASSERT_EQ(p.init(vo_config()), PlannerStatus::kOk);
  VelocityCommand out;
  ASSERT_EQ(p.process(list_of({confirmed(1, 2.0F, 0.0F)}), {0.8F, 0.0F}, {0.8F, 0.0F}, kDt_s, out), PlannerStatus::kOk);
  EXPECT_TRUE(out.avoiding);
  EXPECT_EQ(out.threat_track_id, 1);
  // Preferred side is right: the command starts turning right (vy < 0),
  // by no more than the acceleration limit allows in one step.
  EXPECT_LT(out.vy_mps, 0.0F);
  EXPECT_LE(std::hypot(out.vx_mps - 0.8F, out.vy_mps), 2.0F * kDt_s + 1e-5F);
}

TEST(PlannerVo, HeadOnBeyondTheHorizonIsIgnored) {
  // ttc = (4 - 0.7) / 0.8 = 4.1 s > 3 s: the truncated obstacle does not trigger.
  Planner p;
  ASSERT_EQ(p.init(vo_config()), PlannerStatus::kOk);
  VelocityCommand out;
  ASSERT_EQ(p.process(list_of({confirmed(1, 4.0F, 0.0F)}), {0.8F, 0.0F}, {0.8F, 0.0F}, kDt_s, out), PlannerStatus::kOk);
  EXPECT_FALSE(out.avoiding);
  EXPECT_FLOAT_EQ(out.vx_mps, 0.8F);
}

TEST(PlannerVo, HeadOnClosedLoopPassesWithTheMargin) {
  const PlannerConfig c = vo_config();
  Planner p;
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  World w;
  w.poles.push_back({{4.0F, 0.0F}, {}});
  w.velocity_mps = {0.8F, 0.0F};
  w.run(p, {0.8F, 0.0F}, 600, c);
  // Never closer than the safety margin (minus the sigma inflation slack), and past the pole.
  EXPECT_GT(w.min_clearance_m, 0.5F * c.safety_margin_m);
  EXPECT_GT(w.vehicle_m.x, 6.0F);
  EXPECT_GT(w.avoiding_steps, 0);
}

TEST(PlannerVo, CrossingObstacleIsAvoidedInClosedLoop) {
  // A pole moving right to left (toward -y... from +y) across the path at
  // 0.5 m/s, on a collision course: both reach (3, 0) at t = 3.75 s.
  const PlannerConfig c = vo_config();
  Planner p;
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  World w;
  w.poles.push_back({{3.0F, 1.875F}, {0.0F, -0.5F}});
  w.velocity_mps = {0.8F, 0.0F};
  w.run(p, {0.8F, 0.0F}, 500, c);
  EXPECT_GT(w.min_clearance_m, 0.5F * c.safety_margin_m);
  EXPECT_GT(w.avoiding_steps, 0);
}

TEST(PlannerVo, CrossingObstacleWithoutAvoidanceWouldCollide) {
  // The same crossing with a far-away stand-in for the planner: proves the
  // scenario above really is a collision course (the test can fail).
  const Vec2 pole0{3.0F, 1.875F};
  const Vec2 pole_v{0.0F, -0.5F};
  float min_d = 1e9F;
  for (int s = 0; s < 500; ++s) {
    const float t = static_cast<float>(s) * kDt_s;
    min_d = std::min(min_d, norm(pole0 + t * pole_v - Vec2{0.8F * t, 0.0F}));
  }
  EXPECT_LT(min_d, 0.4F);
}

TEST(PlannerVo, ObstacleBehindNeverTriggers) {
  Planner p;
  ASSERT_EQ(p.init(vo_config()), PlannerStatus::kOk);
  VelocityCommand out;
  ASSERT_EQ(p.process(list_of({confirmed(1, -1.0F, 0.0F)}), {0.8F, 0.0F}, {0.8F, 0.0F}, kDt_s, out),
            PlannerStatus::kOk);
  EXPECT_FALSE(out.avoiding);
  EXPECT_FLOAT_EQ(out.vx_mps, 0.8F);
}

TEST(PlannerVo, InsideTheGrownRadiusLeaves) {
  // 0.5 m ahead and 0.1 m left: 0.51 m, inside the 0.7 m grown disc by
  // 0.19 m. Desired straight on. The command must never close in, and must
  // open at least 0.19 m / 3 s (out within the horizon).
  const PlannerConfig c = vo_config();
  Planner p;
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  Vec2 own{0.0F, 0.0F};
  const Vec2 pos{0.5F, 0.1F};
  for (int s = 0; s < 50; ++s) {
    VelocityCommand out;
    ASSERT_EQ(p.process(list_of({confirmed(1, pos.x, pos.y)}), own, {0.8F, 0.0F}, kDt_s, out), PlannerStatus::kOk);
    ASSERT_TRUE(out.valid);
    EXPECT_TRUE(out.avoiding);
    own = {out.vx_mps, out.vy_mps};
    EXPECT_LE(closing_speed_mps(pos, own), 1e-6F) << "step " << s;
  }
  const float depth_m = grown_radius(c) - norm(pos);
  EXPECT_LE(closing_speed_mps(pos, own), -depth_m / c.horizon_s);
}

TEST(PlannerVo, GapWiderThanTheGrownVehiclePassesStraightThrough) {
  // Poles at y = +-1.0 m, 2 m ahead: the straight path has 1.0 m of lateral
  // clearance > grown radius 0.7 m: no avoidance at all.
  const PlannerConfig c = vo_config();
  ASSERT_LT(grown_radius(c), 1.0F);
  Planner p;
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  VelocityCommand out;
  ASSERT_EQ(
      p.process(list_of({confirmed(1, 2.0F, 1.0F), confirmed(2, 2.0F, -1.0F)}), {0.8F, 0.0F}, {0.8F, 0.0F}, kDt_s, out),
      PlannerStatus::kOk);
  EXPECT_FALSE(out.avoiding);
  EXPECT_FLOAT_EQ(out.vx_mps, 0.8F);
  EXPECT_FLOAT_EQ(out.vy_mps, 0.0F);
}

TEST(PlannerVo, GapNarrowerThanTheGrownVehicleIsGoneAround) {
  // Poles at y = +-0.5 m, 2.5 m ahead: 0.5 < 0.7 m, the gap is closed; the
  // grown discs overlap, so the only way is around both, on one side.
  const PlannerConfig c = vo_config();
  ASSERT_GT(grown_radius(c), 0.5F);
  Planner p;
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  World w;
  w.poles.push_back({{2.5F, 0.5F}, {}});
  w.poles.push_back({{2.5F, -0.5F}, {}});
  w.velocity_mps = {0.8F, 0.0F};
  w.run(p, {0.8F, 0.0F}, 700, c);
  EXPECT_GT(w.min_clearance_m, 0.5F * c.safety_margin_m);
  EXPECT_GT(w.vehicle_m.x, 3.5F);
  // Around, not through: beside the poles it is beyond |y| = 0.5 + 0.4 (pole + vehicle).
  EXPECT_GT(std::fabs(w.vehicle_m.y), 0.9F);
}

TEST(PlannerVo, HoveringAmongStaticPolesIsAdmissible) {
  // Surrounded by 8 static poles 0.9 m away (every gap closed): only slow
  // speeds are admissible, below (0.9 - 0.7) / 3 s = 0.067 m/s in any
  // direction (truncated cones). The command settles there, no faster.
  // (Hovering is preferred: creeping only postpones a collision.)
  const PlannerConfig c = vo_config();
  Planner p;
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  TrackList l;
  for (int k = 0; k < 8; ++k) {
    const float a = 2.0F * 3.14159265F * static_cast<float>(k) / 8.0F;
    l.items[l.count++] = confirmed(static_cast<std::uint16_t>(k + 1), 0.9F * std::cos(a), 0.9F * std::sin(a));
  }
  Vec2 own{0.8F, 0.0F};
  VelocityCommand out;
  for (int s = 0; s < 100; ++s) {
    ASSERT_EQ(p.process(l, own, {0.8F, 0.0F}, kDt_s, out), PlannerStatus::kOk);
    own = {out.vx_mps, out.vy_mps};
  }
  EXPECT_FALSE(out.all_colliding);
  EXPECT_LE(norm(own), (0.9F - grown_radius(c)) / c.horizon_s + 1e-3F);
}

TEST(PlannerVo, WhenEverythingCollidesTheLatestCollisionIsChosen) {
  // An obstacle 1.5 m ahead rushing at 3 m/s, top speed 1 m/s: escaping the
  // cone needs |vy| / (vx + 3) > tan(asin(0.7 / 1.5)) = 0.53, but at most
  // 0.35 is reachable (sin / (cos + 3) peaks at cos = -1/3): every velocity
  // collides. Reference: the best time to collision over a fine grid of the
  // speed disc. A large acceleration makes the output the choice itself.
  PlannerConfig c = vo_config();
  c.max_accel_mps2 = 20.0F;
  Planner p;
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  const Vec2 pos{1.5F, 0.0F};
  const Vec2 vb{-3.0F, 0.0F};
  const float r = grown_radius(c);
  float best_ttc = 0.0F;
  for (int i = -100; i <= 100; ++i) {
    for (int j = -100; j <= 100; ++j) {
      const Vec2 v{0.01F * static_cast<float>(i), 0.01F * static_cast<float>(j)};
      if (norm(v) > c.max_speed_mps) continue;
      const float t = time_to_collision_s(pos, v - vb, r);
      ASSERT_LE(t, c.horizon_s);  // the premise: nothing escapes
      best_ttc = std::max(best_ttc, t);
    }
  }
  VelocityCommand out;
  ASSERT_EQ(p.process(list_of({confirmed(1, pos.x, pos.y, vb.x, vb.y)}), {0.8F, 0.0F}, {0.8F, 0.0F}, 0.2F, out),
            PlannerStatus::kOk);
  EXPECT_TRUE(out.all_colliding);
  const float hover_ttc = time_to_collision_s(pos, Vec2{} - vb, r);
  EXPECT_GT(out.min_ttc_s, hover_ttc);         // better than just stopping
  EXPECT_GT(out.min_ttc_s, 0.97F * best_ttc);  // close to the best of the whole disc
  EXPECT_LE(out.min_ttc_s, best_ttc + 1e-3F);
}

// --- receding targets, chatter, latching ------------------------------------

TEST(PlannerVo, RecedingTargetsNeverTrigger) {
  // Property: any obstacle outside its grown disc whose range does not
  // shrink at the desired velocity leaves the command untouched.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  const PlannerConfig c = vo_config();
  Planner p;
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  int tried = 0;
  while (tried < 2000) {
    const Vec2 pos{4.0F * u(rng), 4.0F * u(rng)};
    if (norm(pos) < grown_radius(c) + 0.05F) continue;
    const Vec2 desired{0.7F * u(rng), 0.7F * u(rng)};  // inside the speed limit (1 m/s)
    const Vec2 obst_v{2.0F * u(rng), 2.0F * u(rng)};
    if (dot(pos, desired - obst_v) > 0.0F) continue;  // closing in: not this property
    ++tried;
    p.reset();  // no previous command: the rate limit starts at own = desired
    VelocityCommand out;
    ASSERT_EQ(p.process(list_of({confirmed(7, pos.x, pos.y, obst_v.x, obst_v.y)}), desired, desired, kDt_s, out),
              PlannerStatus::kOk);
    ASSERT_FALSE(out.avoiding) << pos.x << " " << pos.y;
    ASSERT_FLOAT_EQ(out.vx_mps, desired.x);
    ASSERT_FLOAT_EQ(out.vy_mps, desired.y);
  }
}

TEST(PlannerVo, SymmetricHeadOnWithNoiseDoesNotChatter) {
  // Exactly head-on with 2 cm of position noise per step: once a side is
  // chosen the lateral command never changes sign.
  const PlannerConfig c = vo_config();
  Planner p;
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  std::mt19937 rng(3);
  World w;
  w.poles.push_back({{4.0F, 0.0F}, {}});
  w.velocity_mps = {0.8F, 0.0F};
  w.run(p, {0.8F, 0.0F}, 400, c, &rng, 0.02F);
  int flips = 0;
  int side = 0;
  for (const float vy : w.vy_cmd) {
    const int s = vy > 0.01F ? 1 : (vy < -0.01F ? -1 : 0);
    if (s != 0 && side != 0 && s != side) ++flips;
    if (s != 0) side = s;
  }
  EXPECT_EQ(flips, 0);
  EXPECT_GT(w.min_clearance_m, 0.0F);
}

TEST(PlannerVo, WithoutHysteresisTheNoisyHeadOnDoesChatter) {
  // The same scenario with hysteresis switched off and the tie-break made
  // irrelevant by noise: proves the test above can fail.
  PlannerConfig c = vo_config();
  c.hysteresis_mps = 0.0F;
  c.hysteresis_s = 0.0F;
  c.side_memory_steps = 1;
  Planner p;
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  std::mt19937 rng(3);
  int flips = 0;
  int side = 0;
  // Hold the geometry fixed (vehicle hovering, pole 2 m ahead with noise).
  std::normal_distribution<float> n(0.0F, 0.02F);
  for (int s = 0; s < 200; ++s) {
    VelocityCommand out;
    ASSERT_EQ(p.process(list_of({confirmed(1, 2.0F + n(rng), n(rng))}), {0.0F, 0.0F}, {0.8F, 0.0F}, kDt_s, out),
              PlannerStatus::kOk);
    const int sd = out.vy_mps > 0.0F ? 1 : (out.vy_mps < 0.0F ? -1 : 0);
    if (sd != 0 && side != 0 && sd != side) ++flips;
    if (sd != 0) side = sd;
  }
  EXPECT_GT(flips, 5);
}

TEST(PlannerVo, CommandIsNotLatchedAfterTheObstacleGoes) {
  Planner p;
  ASSERT_EQ(p.init(vo_config()), PlannerStatus::kOk);
  Vec2 own{0.8F, 0.0F};
  VelocityCommand out;
  for (int s = 0; s < 30; ++s) {
    ASSERT_EQ(p.process(list_of({confirmed(1, 1.8F, 0.0F)}), own, {0.8F, 0.0F}, kDt_s, out), PlannerStatus::kOk);
    own = {out.vx_mps, out.vy_mps};
  }
  ASSERT_TRUE(out.avoiding);
  // Track gone: back to the desired velocity within the acceleration limit.
  for (int s = 0; s < 100; ++s) {
    ASSERT_EQ(p.process(TrackList{}, own, {0.8F, 0.0F}, kDt_s, out), PlannerStatus::kOk);
    EXPECT_FALSE(out.avoiding);
    own = {out.vx_mps, out.vy_mps};
  }
  EXPECT_FLOAT_EQ(own.x, 0.8F);
  EXPECT_FLOAT_EQ(own.y, 0.0F);
}

TEST(PlannerVo, AnisotropicCovarianceUsesTheExactEllipse) {
  // sigma 0.5 m along x (range), 0.02 m across: the bounding circle (grown
  // by k * 0.5 = 1 m) blocks a path 1.0 m to the side that the exact ellipse
  // leaves free (0.6 + 0.04 + ... < 1.0). With the exact check the desired
  // velocity passes; without it the planner avoids.
  Track t = confirmed(1, 2.0F, 1.0F);
  t.pos_cov_m2[0][0] = 0.25F;
  t.pos_cov_m2[1][1] = 0.0004F;
  PlannerConfig c = vo_config();
  Planner exact;
  ASSERT_EQ(exact.init(c), PlannerStatus::kOk);
  VelocityCommand out;
  ASSERT_EQ(exact.process(list_of({t}), {0.8F, 0.0F}, {0.8F, 0.0F}, kDt_s, out), PlannerStatus::kOk);
  EXPECT_FALSE(out.avoiding);
  EXPECT_GT(exact.counters().ccd_checks, 0U);
  c.use_exact_ellipse = false;
  Planner circle;
  ASSERT_EQ(circle.init(c), PlannerStatus::kOk);
  ASSERT_EQ(circle.process(list_of({t}), {0.8F, 0.0F}, {0.8F, 0.0F}, kDt_s, out), PlannerStatus::kOk);
  EXPECT_TRUE(out.avoiding);
}

// --- invalid input: no command ----------------------------------------------

TEST(PlannerInput, NanInAConfirmedTrackGivesNoCommand) {
  Planner p;
  ASSERT_EQ(p.init(vo_config()), PlannerStatus::kOk);
  for (int field = 0; field < 5; ++field) {
    Track t = confirmed(1, 5.0F, 0.0F);
    float* fields[] = {&t.x_m, &t.y_m, &t.vx_abs_mps, &t.vy_abs_mps, &t.pos_cov_m2[0][1]};
    *fields[field] = kNan;
    VelocityCommand out;
    out.valid = true;
    EXPECT_EQ(p.process(list_of({t}), {0.8F, 0.0F}, {0.8F, 0.0F}, kDt_s, out), PlannerStatus::kInvalidInput) << field;
    EXPECT_FALSE(out.valid);
  }
  EXPECT_EQ(p.counters().invalid_input, 5U);
}

TEST(PlannerInput, TentativeTracksAreIgnored) {
  Planner p;
  ASSERT_EQ(p.init(vo_config()), PlannerStatus::kOk);
  Track t = confirmed(1, 1.0F, 0.0F);
  t.state = TrackState::kTentative;
  t.y_m = kNan;  // not trusted, not used
  VelocityCommand out;
  ASSERT_EQ(p.process(list_of({t}), {0.8F, 0.0F}, {0.8F, 0.0F}, kDt_s, out), PlannerStatus::kOk);
  EXPECT_FALSE(out.avoiding);
}

TEST(PlannerInput, BadVelocitiesDtAndCountsGiveNoCommand) {
  Planner p;
  ASSERT_EQ(p.init(vo_config()), PlannerStatus::kOk);
  VelocityCommand out;
  EXPECT_EQ(p.process(TrackList{}, {kNan, 0.0F}, {0.8F, 0.0F}, kDt_s, out), PlannerStatus::kInvalidInput);
  EXPECT_EQ(p.process(TrackList{}, {0.0F, 0.0F}, {0.8F, kNan}, kDt_s, out), PlannerStatus::kInvalidInput);
  EXPECT_EQ(p.process(TrackList{}, {0.0F, 0.0F}, {0.8F, 0.0F}, 0.0F, out), PlannerStatus::kInvalidInput);
  EXPECT_EQ(p.process(TrackList{}, {0.0F, 0.0F}, {0.8F, 0.0F}, 1.6e9F, out), PlannerStatus::kInvalidInput);
  TrackList l;
  l.count = kMaxTracks + 1;
  EXPECT_EQ(p.process(l, {0.0F, 0.0F}, {0.8F, 0.0F}, kDt_s, out), PlannerStatus::kInvalidInput);
  Track bad = confirmed(1, 3.0F, 0.0F);
  bad.pos_cov_m2[0][0] = -0.1F;  // negative variance
  EXPECT_EQ(p.process(list_of({bad}), {0.0F, 0.0F}, {0.8F, 0.0F}, kDt_s, out), PlannerStatus::kInvalidInput);
  EXPECT_FALSE(out.valid);
}

// --- property test ------------------------------------------------------------

TEST(PlannerProperty, RandomInputRespectsLimitsAndNeverGivesNan) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  std::uniform_real_distribution<float> u01(0.0F, 1.0F);
  for (int mode = 0; mode < 2; ++mode) {
    PlannerConfig c = vo_config();
    c.mode = mode == 0 ? PlannerMode::kVelocityObstacle : PlannerMode::kSidestep;
    c.follow_cruise = true;  // the larger limit: the desired speed when faster
    Planner p;
    ASSERT_EQ(p.init(c), PlannerStatus::kOk);
    Vec2 own{};
    Vec2 last{};
    bool have_last = false;
    for (int trial = 0; trial < 3000; ++trial) {
      TrackList l;
      l.count = static_cast<std::uint8_t>(u01(rng) * static_cast<float>(kMaxTracks + 1));
      if (l.count > kMaxTracks) l.count = kMaxTracks;
      bool poison = false;
      for (std::uint8_t i = 0; i < l.count; ++i) {
        Track t = confirmed(static_cast<std::uint16_t>(i + 1 + trial % 3), 6.0F * u(rng), 6.0F * u(rng), 3.0F * u(rng),
                            3.0F * u(rng), 0.01F + 0.5F * u01(rng));
        t.pos_cov_m2[0][1] = t.pos_cov_m2[1][0] = 0.5F * u(rng) * t.pos_cov_m2[0][0];
        if (u01(rng) < 0.2F) t.state = TrackState::kTentative;
        if (u01(rng) < 0.01F) {
          t.x_m = kNan;
          poison = poison || t.state == TrackState::kConfirmed;
        }
        l.items[i] = t;
      }
      if (u01(rng) < 0.05F) own = {3.0F * u(rng), 3.0F * u(rng)};  // a jump, even beyond the speed limit
      const Vec2 desired{2.0F * u(rng), 2.0F * u(rng)};
      const float dt = 0.005F + 0.1F * u01(rng);
      VelocityCommand out;
      const PlannerStatus s = p.process(l, own, desired, dt, out);
      if (poison) {
        ASSERT_EQ(s, PlannerStatus::kInvalidInput);
        ASSERT_FALSE(out.valid);
        have_last = false;
        continue;
      }
      ASSERT_EQ(s, PlannerStatus::kOk);
      ASSERT_TRUE(out.valid);
      ASSERT_TRUE(std::isfinite(out.vx_mps) && std::isfinite(out.vy_mps));
      // The step's speed limit: max_speed_mps, or the desired speed when
      // faster (the mission's cruise is never capped below itself).
      const float limit_mps = std::max(c.max_speed_mps, norm(desired));
      const float speed = norm({out.vx_mps, out.vy_mps});
      ASSERT_LE(speed, limit_mps * (1.0F + 1e-5F));
      // The acceleration limit: from the previous command while commands are
      // continuous, from the measured velocity after a gap.
      const Vec2 ref = have_last ? last : own;
      if (norm(ref) <= limit_mps) {
        ASSERT_LE(norm(Vec2{out.vx_mps, out.vy_mps} - ref), c.max_accel_mps2 * dt * (1.0F + 1e-4F) + 1e-6F);
      }
      last = {out.vx_mps, out.vy_mps};
      have_last = true;
      // The vehicle follows with an error (the FC's lag, gusts).
      own = last + Vec2{0.1F * u(rng), 0.1F * u(rng)};
    }
  }
}

// --- closed loop on random scenes -------------------------------------------------

// One or two static poles scattered around the straight path, the vehicle's
// velocity following the command through a first-order lag (the FC's
// velocity loop, time constant tau). Returns the number of trials in which
// the vehicle's disc touched a pole or it never got past them.
int random_scene_failures(PlannerMode mode, float tau_s, int trials, float* worst_clearance_m,
                          float pole_speed_mps = 0.0F) {
  std::mt19937 rng(static_cast<unsigned>(1000.0F * tau_s) + static_cast<unsigned>(mode));
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  int failures = 0;
  *worst_clearance_m = 1e9F;
  for (int trial = 0; trial < trials; ++trial) {
    PlannerConfig c;
    c.mode = mode;
    Planner p;
    if (p.init(c) != PlannerStatus::kOk) return trials;
    const int poles = 1 + trial % 2;
    Vec2 pole[2] = {{3.0F + 1.5F * u(rng), 0.6F * u(rng)}, {3.0F + 1.5F * u(rng), 0.6F * u(rng)}};
    if (norm(pole[0] - pole[1]) < 0.6F) pole[1].x += 1.0F;
    const Vec2 pole_v[2] = {{pole_speed_mps * u(rng), pole_speed_mps * u(rng)},
                            {pole_speed_mps * u(rng), pole_speed_mps * u(rng)}};
    Vec2 pos{};
    Vec2 vel{0.8F, 0.0F};
    float clearance_m = 1e9F;
    for (int s = 0; s < 700; ++s) {
      TrackList l;
      for (int i = 0; i < poles; ++i) {
        Track t = confirmed(static_cast<std::uint16_t>(i + 1), pole[i].x - pos.x, pole[i].y - pos.y, pole_v[i].x,
                            pole_v[i].y);
        t.pos_cov_m2[0][0] = 0.01F;  // 10 cm in range, 14 cm across
        t.pos_cov_m2[1][1] = 0.02F;
        l.items[l.count++] = t;
      }
      VelocityCommand out;
      if (p.process(l, vel, {0.8F, 0.0F}, kDt_s, out) != PlannerStatus::kOk) return trials;
      vel = vel + (kDt_s / tau_s) * (Vec2{out.vx_mps, out.vy_mps} - vel);
      pos = pos + kDt_s * vel;
      for (int i = 0; i < poles; ++i) pole[i] = pole[i] + kDt_s * pole_v[i];
      for (int i = 0; i < poles; ++i)
        clearance_m = std::min(clearance_m, norm(pole[i] - pos) - c.vehicle_radius_m - c.obstacle_radius_m);
    }
    if (clearance_m <= 0.0F || pos.x < 6.0F) ++failures;
    *worst_clearance_m = std::min(*worst_clearance_m, clearance_m);
  }
  return failures;
}

TEST(PlannerClosedLoop, VoNeverTouchesRandomPolesWithALaggingVehicle) {
  float worst_m = 0.0F;
  const int failures = random_scene_failures(PlannerMode::kVelocityObstacle, 0.4F, 100, &worst_m);
  std::printf("closed loop, static poles, VO: %d of 100 failed, worst clearance %.3f m\n", failures,
              static_cast<double>(worst_m));
  EXPECT_EQ(failures, 0);
  EXPECT_GT(worst_m, 0.1F);
}

TEST(PlannerClosedLoop, SidestepNeverTouchesRandomStaticPolesWithALaggingVehicle) {
  float worst_m = 0.0F;
  const int failures = random_scene_failures(PlannerMode::kSidestep, 0.4F, 100, &worst_m);
  std::printf("closed loop, static poles, sidestep: %d of 100 failed, worst clearance %.3f m\n", failures,
              static_cast<double>(worst_m));
  EXPECT_EQ(failures, 0);
  EXPECT_GT(worst_m, 0.1F);
}

TEST(PlannerClosedLoop, VoHandlesMovingPolesWhereTheSidestepBaselineFails) {
  // Poles drifting at up to 0.5 m/s per axis: VO (which uses their velocity)
  // stays clear; the paper's sidestep (nearest obstacle, fixed manoeuvre) does not always.
  float vo_worst_m = 0.0F;
  float side_worst_m = 0.0F;
  const int vo = random_scene_failures(PlannerMode::kVelocityObstacle, 0.4F, 200, &vo_worst_m, 0.5F);
  const int side = random_scene_failures(PlannerMode::kSidestep, 0.4F, 200, &side_worst_m, 0.5F);
  std::printf("closed loop, moving poles: VO %d of 200 failed (worst clearance %.3f m), sidestep %d of 200\n", vo,
              static_cast<double>(vo_worst_m), side);
  EXPECT_EQ(vo, 0);
  EXPECT_GT(vo_worst_m, 0.1F);
  EXPECT_GT(side, 0);
}

// --- sidestep mode --------------------------------------------------------------

PlannerConfig sidestep_config() {
  PlannerConfig c;
  c.mode = PlannerMode::kSidestep;
  return c;
}

TEST(PlannerSidestep, ImminentCollisionStepsAwayFromTheObstacleThenResumes) {
  // Pole slightly left of the axis (y = +0.1): step right, about 1 m, then
  // fly on. ttc at 0.8 m/s: (2.5 - 0.1 - 0.7) / 0.8 ~ 2.1 s -> triggers ~0.1 s in.
  const PlannerConfig c = sidestep_config();
  Planner p;
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  World w;
  w.poles.push_back({{2.5F, 0.1F}, {}});
  w.velocity_mps = {0.8F, 0.0F};
  w.run(p, {0.8F, 0.0F}, 400, c);
  EXPECT_EQ(p.counters().sidesteps, 1U);
  EXPECT_FALSE(p.sidestep_active());
  // Lateral translation: about the configured distance, to the right.
  EXPECT_NEAR(w.vehicle_m.y, -c.sidestep_distance_m, 0.1F);
  EXPECT_GT(w.min_clearance_m, 0.0F);
  // Resumed the desired velocity afterwards.
  EXPECT_NEAR(w.velocity_mps.x, 0.8F, 1e-5F);
  EXPECT_NEAR(w.velocity_mps.y, 0.0F, 1e-5F);
}

TEST(PlannerSidestep, ObstacleOnTheRightStepsLeft) {
  Planner p;
  ASSERT_EQ(p.init(sidestep_config()), PlannerStatus::kOk);
  VelocityCommand out;
  ASSERT_EQ(p.process(list_of({confirmed(1, 1.5F, -0.2F)}), {0.8F, 0.0F}, {0.8F, 0.0F}, kDt_s, out),
            PlannerStatus::kOk);
  EXPECT_TRUE(out.avoiding);
  EXPECT_GT(out.vy_mps, 0.0F);
}

TEST(PlannerSidestep, RecedingNearestObstacleNeverTriggers) {
  Planner p;
  ASSERT_EQ(p.init(sidestep_config()), PlannerStatus::kOk);
  VelocityCommand out;
  // 1.2 m ahead, moving away at 1.0 m/s while the vehicle flies 0.8 m/s.
  for (int s = 0; s < 100; ++s) {
    ASSERT_EQ(p.process(list_of({confirmed(1, 1.2F, 0.0F, 1.0F, 0.0F)}), {0.8F, 0.0F}, {0.8F, 0.0F}, kDt_s, out),
              PlannerStatus::kOk);
    EXPECT_FALSE(out.avoiding);
  }
  EXPECT_EQ(p.counters().sidesteps, 0U);
}

TEST(PlannerSidestep, InsideTheGrownDiscTriggersOnlyWhileClosing) {
  // A static pole 0.5 m to the left, its grown disc 0.15 + 0.25 + 0.2 +
  // 2 x 0.05 = 0.70 m: the vehicle is inside. Flying away from it (to the
  // right) the closing speed is -0.5 m/s: no imminent collision. Flying
  // toward it: +0.5 m/s, the margin is being violated: sidestep.
  const Track pole = confirmed(1, 0.0F, 0.5F);
  {
    Planner p;
    ASSERT_EQ(p.init(sidestep_config()), PlannerStatus::kOk);
    VelocityCommand out;
    ASSERT_EQ(p.process(list_of({pole}), {0.0F, -0.5F}, {0.0F, -0.5F}, kDt_s, out), PlannerStatus::kOk);
    EXPECT_FALSE(out.avoiding);
    EXPECT_EQ(p.counters().sidesteps, 0U);
  }
  {
    Planner p;
    ASSERT_EQ(p.init(sidestep_config()), PlannerStatus::kOk);
    VelocityCommand out;
    ASSERT_EQ(p.process(list_of({pole}), {0.0F, 0.5F}, {0.0F, 0.5F}, kDt_s, out), PlannerStatus::kOk);
    EXPECT_TRUE(out.avoiding);
    EXPECT_EQ(p.counters().sidesteps, 1U);
    EXPECT_LT(out.vy_mps, 0.5F);  // away from the pole (to the right) from now on
  }
}

TEST(PlannerSidestep, EndsOnTimeoutEvenIfTheVehicleDoesNotMove) {
  // The FC ignores the command (own velocity stays 0): the manoeuvre must end
  // after its timeout, 2 * 1 m / 0.5 m/s + 1 s = 5 s, never latch.
  const PlannerConfig c = sidestep_config();
  Planner p;
  ASSERT_EQ(p.init(c), PlannerStatus::kOk);
  VelocityCommand out;
  ASSERT_EQ(p.process(list_of({confirmed(1, 0.6F, 0.3F)}), {0.0F, 0.0F}, {0.0F, 0.0F}, kDt_s, out), PlannerStatus::kOk);
  ASSERT_TRUE(p.sidestep_active());
  int steps = 0;
  while (p.sidestep_active() && steps < 1000) {
    ASSERT_EQ(p.process(TrackList{}, {0.0F, 0.0F}, {0.0F, 0.0F}, kDt_s, out), PlannerStatus::kOk);
    ++steps;
  }
  EXPECT_NEAR(static_cast<float>(steps + 1) * kDt_s, 5.0F, 2.0F * kDt_s);
}

}  // namespace
}  // namespace radavoid::avoidance
