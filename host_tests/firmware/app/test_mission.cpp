// Mission (firmware/app/mission.hpp): the desired velocity, at the goal point
// when there is one, else back onto the line the vehicle was on when our
// commands took over.
#include <gtest/gtest.h>

#include <cmath>

#include "avoidance/planner.hpp"
#include "firmware/app/mission.hpp"
#include "firmware/config/config.hpp"

namespace radavoid::fw {
namespace {

constexpr MissionLink kOurs{true, false};    // our commands fly
constexpr MissionLink kPilots{false, true};  // the pilot's switch is off: the pilot flies

TEST(Mission, StraightAheadAtTheCruiseSpeedWhileNotStreaming) {
  config::AppConfig c{};
  c.cruise_speed_mps = 1.5F;
  Mission m{c};
  const avoidance::Vec2 d = m.desired_mps(kPilots, {1.0F, 0.7F}, 0.05F);
  EXPECT_EQ(d.x, 1.5F);
  EXPECT_EQ(d.y, 0.0F);
  EXPECT_EQ(m.lateral_offset_m(), 0.0F);
  EXPECT_EQ(m.along_m(), 0.0F);
}

TEST(Mission, BackTowardsTheLineInProportionToTheOffsetAtMostTheCruiseSpeed) {
  config::AppConfig c{};  // cruise 0.8 m/s, return gain 0.5 /s, no goal
  Mission m{c};
  avoidance::Vec2 d = m.desired_mps(kOurs, {0.8F, 0.5F}, 1.0F);  // 0.5 m to the left
  EXPECT_FLOAT_EQ(m.lateral_offset_m(), 0.5F);
  EXPECT_FLOAT_EQ(m.along_m(), 0.8F);
  EXPECT_FLOAT_EQ(d.x, 0.8F);
  EXPECT_FLOAT_EQ(d.y, -0.25F);
  EXPECT_FALSE(m.aiming_at_goal());
  d = m.desired_mps(kOurs, {0.8F, -4.5F}, 1.0F);  // 4 m to the right: limited to the cruise speed
  EXPECT_FLOAT_EQ(m.lateral_offset_m(), -4.0F);
  EXPECT_FLOAT_EQ(d.y, 0.8F);
  // The stream stops (the pilot took over): the line is forgotten.
  d = m.desired_mps(kPilots, {0.0F, 0.0F}, 0.05F);
  EXPECT_EQ(m.lateral_offset_m(), 0.0F);
  EXPECT_EQ(m.along_m(), 0.0F);
  EXPECT_EQ(d.y, 0.0F);
}

TEST(Mission, ANonFiniteOffsetStartsAgainFromTheLine) {
  config::AppConfig c{};
  Mission m{c};
  (void)m.desired_mps(kOurs, {0.8F, 0.5F}, 1.0F);
  avoidance::Vec2 d = m.desired_mps(kOurs, {0.8F, NAN}, 0.05F);
  EXPECT_EQ(m.lateral_offset_m(), 0.0F);
  EXPECT_EQ(m.along_m(), 0.0F);
  EXPECT_EQ(d.y, 0.0F);
  c.goal_ahead_m = 5.0F;
  (void)m.desired_mps(kOurs, {0.8F, 0.5F}, 1.0F);
  d = m.desired_mps(kOurs, {INFINITY, 0.0F}, 0.05F);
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
  const avoidance::Vec2 d = m.desired_mps(kOurs, {0.0F, 1.0F}, 1.0F);
  EXPECT_EQ(d.x, 2.0F);
  EXPECT_EQ(d.y, 0.0F);  // gain 0: keeps flying parallel
}

TEST(Mission, AimsAtTheGoalPointFromWhereverTheAvoidanceLeftTheVehicle) {
  config::AppConfig c{};
  c.cruise_speed_mps = 1.5F;
  c.goal_ahead_m = 8.0F;
  c.goal_left_m = 0.0F;
  c.goal_radius_m = 0.2F;             // the checks below come within 0.5 m of it
  c.mission_from_engagement = false;  // aimed at the goal point itself (no capture cone)
  Mission m{c};
  // 6.8 m along, 0.9 m to the left: the goal is 1.2 m ahead and 0.9 m right.
  const avoidance::Vec2 d = m.desired_mps(kOurs, {6.8F, 0.9F}, 1.0F);
  EXPECT_TRUE(m.aiming_at_goal());
  // Flying (6.8, 0.9) m/s, the goal 1.5 m away off that velocity by theta:
  // the circle through it tangent to the velocity has radius 1.5 / (2 sin
  // theta); at 0.5 m/s^2 sideways no faster than sqrt(0.5 r) there.
  const double sin_theta = std::fabs(6.8 * -0.9 - 0.9 * 1.2) / (std::hypot(6.8, 0.9) * 1.5);
  const double turn_mps = std::sqrt(0.5 * 1.5 / (2.0 * sin_theta));
  ASSERT_LT(turn_mps, 1.5);
  EXPECT_NEAR(std::hypot(d.x, d.y), turn_mps, 1e-4);
  EXPECT_NEAR(d.x, turn_mps * 1.2 / 1.5, 1e-4);  // along (1.2, -0.9) / 1.5 m
  EXPECT_NEAR(d.y, -turn_mps * 0.9 / 1.5, 1e-4);
  // Turned onto the goal (flying (0.8, -0.6) m/s for 1 s: at (7.6, 0.3), the
  // goal 0.5 m straight ahead along that velocity): the cruise speed.
  const avoidance::Vec2 f = m.desired_mps(kOurs, {0.8F, -0.6F}, 1.0F);
  EXPECT_NEAR(std::hypot(f.x, f.y), 1.5F, 1e-4F);
  EXPECT_NEAR(f.x, 1.5F * 0.8F, 1e-4F);
  // Back to where the next check starts: (6.8, 0.9).
  (void)m.desired_mps(kOurs, {-0.8F, 0.6F}, 1.0F);
  // A goal beside the line: aimed at as well (hovering: no turn limit).
  c.goal_left_m = 2.0F;
  const avoidance::Vec2 g = m.desired_mps(kOurs, {0.0F, 0.0F}, 0.05F);
  const float gx = 8.0F - m.along_m();
  const float gy = 2.0F - m.lateral_offset_m();
  EXPECT_NEAR(g.x, 1.5F * gx / std::hypot(gx, gy), 1e-4F);
  EXPECT_NEAR(g.y, 1.5F * gy / std::hypot(gx, gy), 1e-4F);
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
  avoidance::Vec2 v = m.desired_mps(kOurs, {6.8F, 0.9F}, 1.0F);
  float x = 6.8F;
  float y = 0.9F;
  float closest_m = std::hypot(8.0F - x, y);
  for (int i = 0; i < 200; ++i) {
    x += v.x * kDt;
    y += v.y * kDt;
    closest_m = std::fmin(closest_m, std::hypot(8.0F - x, y));
    v = m.desired_mps(kOurs, v, kDt);
  }
  EXPECT_LT(closest_m, c.goal_radius_m);
  // Reached: on along the line (no turning back to a point behind).
  EXPECT_TRUE(m.goal_reached());
  EXPECT_FALSE(m.aiming_at_goal());
  EXPECT_GT(v.x, 0.0F);
  EXPECT_NEAR(m.along_m(), x, 1e-3F);
  EXPECT_NEAR(m.lateral_offset_m(), y, 1e-3F);
}

TEST(Mission, AGoalSweptPastBesideItIsTurnedBackToThenLeftOnceReached) {
  config::AppConfig c{};
  c.cruise_speed_mps = 1.5F;
  c.goal_ahead_m = 8.0F;
  c.mission_from_engagement = false;  // aimed at the goal point itself (no capture cone)
  Mission m{c};
  // Swept past: 0.3 m beyond the goal along the line, 0.6 m to its right
  // (0.67 m away, outside goal_radius_m 0.5 m), still flying on.
  (void)m.desired_mps(kOurs, {8.3F, -0.6F}, 1.0F);
  const avoidance::Vec2 d = m.desired_mps(kOurs, {1.0F, 0.0F}, 0.0F);
  EXPECT_TRUE(m.aiming_at_goal());
  EXPECT_FALSE(m.goal_reached());
  EXPECT_LT(d.x, 0.0F);  // back toward it, not on along the line
  EXPECT_GT(d.y, 0.0F);
  // Behind the velocity: the tightest turn (radius d / 2 at 0.5 m/s^2 sideways).
  EXPECT_NEAR(std::hypot(d.x, d.y), std::sqrt(0.5F * std::hypot(0.3F, 0.6F) / 2.0F), 1e-4F);
  EXPECT_NEAR(d.y / d.x, 0.6F / -0.3F, 1e-4F);
  // Within goal_radius_m: reached, on along the line, and it stays so.
  (void)m.desired_mps(kOurs, {-0.2F, 0.4F}, 1.0F);  // at (8.1, -0.2)
  EXPECT_TRUE(m.goal_reached());
  EXPECT_FALSE(m.aiming_at_goal());
  const avoidance::Vec2 e = m.desired_mps(kOurs, {0.0F, 0.0F}, 0.05F);
  EXPECT_FLOAT_EQ(e.x, 1.5F);
  // Passed farther than 2 m: on along the line as well.
  Mission far{c};
  (void)far.desired_mps(kOurs, {8.5F, -2.2F}, 1.0F);
  const avoidance::Vec2 f = far.desired_mps(kOurs, {1.0F, 0.0F}, 0.0F);
  EXPECT_FALSE(far.aiming_at_goal());
  EXPECT_FLOAT_EQ(f.x, 1.5F);
  // The stream stops: reached is forgotten with the position.
  (void)m.desired_mps(kPilots, {0.0F, 0.0F}, 0.05F);
  EXPECT_FALSE(m.goal_reached());
}

// --- the mission through the planner: on time ------------------------------------
// Issue 17: a successful flight reaches the goal within 1.6x the straight
// flight's time (the distance at the cruise speed), no creeping, no
// stop-and-go. The simulator's cruise speeds go up to 1.5 m/s.

struct TimedFlight {
  float time_s = 0.0F;           ///< until within kGoalReached_m of the goal (0: never)
  float min_clearance_m = 1e9F;  ///< vehicle disc to the pole's disc
  float slowest_after_ramp_mps = 1e9F;
  float fastest_cmd_mps = 0.0F;
};

constexpr float kDt_s = 0.05F;          // the radar's frame period
constexpr float kFcLag_s = 0.2F;        // the FC's velocity loop (first order)
constexpr float kGoalReached_m = 0.5F;  // the simulator's goal radius
constexpr float kGoal_m = 8.0F;
constexpr float kPoleRadius_m = 0.25F;

// The default firmware configuration at `cruise_mps`, a goal kGoal_m ahead,
// an optional static pole (a confirmed track, 5 cm sigma) at `pole`; the
// vehicle starts at rest and follows the command through the FC's lag.
TimedFlight fly(float cruise_mps, bool with_pole, avoidance::Vec2 pole) {
  config::FirmwareConfig fw{};
  fw.app.cruise_speed_mps = cruise_mps;
  fw.app.goal_ahead_m = kGoal_m;
  fw.planner.follow_cruise = true;
  Mission m{fw.app};
  avoidance::Planner p;
  TimedFlight f;
  if (p.init(fw.planner) != avoidance::PlannerStatus::kOk) return f;
  avoidance::Vec2 pos{};
  avoidance::Vec2 vel{};
  const float ramp_s = cruise_mps / fw.planner.max_accel_mps2 + 3.0F * kFcLag_s;
  for (int k = 1; k < 2000; ++k) {
    const avoidance::Vec2 desired = m.desired_mps(kOurs, vel, kDt_s);
    tracking::TrackList l;
    if (with_pole) {
      tracking::Track& t = l.items[l.count++];
      t.id = 1;
      t.state = tracking::TrackState::kConfirmed;
      t.x_m = pole.x - pos.x;
      t.y_m = pole.y - pos.y;
      t.pos_cov_m2[0][0] = 0.05F * 0.05F;
      t.pos_cov_m2[1][1] = 0.05F * 0.05F;
    }
    avoidance::VelocityCommand out;
    if (p.process(l, vel, desired, kDt_s, out) != avoidance::PlannerStatus::kOk) return f;
    f.fastest_cmd_mps = std::fmax(f.fastest_cmd_mps, std::hypot(out.vx_mps, out.vy_mps));
    vel = vel + (kDt_s / kFcLag_s) * (avoidance::Vec2{out.vx_mps, out.vy_mps} - vel);
    pos = pos + kDt_s * vel;
    const float t_s = static_cast<float>(k) * kDt_s;
    if (t_s > ramp_s) f.slowest_after_ramp_mps = std::fmin(f.slowest_after_ramp_mps, std::hypot(vel.x, vel.y));
    if (with_pole) {
      f.min_clearance_m = std::fmin(
          f.min_clearance_m, std::hypot(pole.x - pos.x, pole.y - pos.y) - fw.planner.vehicle_radius_m - kPoleRadius_m);
    }
    if (std::hypot(kGoal_m - pos.x, pos.y) <= kGoalReached_m) {
      f.time_s = t_s;
      break;
    }
  }
  return f;
}

TEST(MissionOnTime, OnAFreePathTheCommandIsTheCruiseSpeed) {
  // Whatever the cruise speed the mission is sent at (the simulator's go up to
  // 1.5 m/s), the default planner lets it through: a cap below it makes every
  // flight late against the straight flight at that speed.
  for (const float cruise : {0.5F, 0.8F, 1.0F, 1.5F}) {
    const TimedFlight f = fly(cruise, false, {});
    EXPECT_NEAR(f.fastest_cmd_mps, cruise, 1e-4F) << cruise;
    EXPECT_GT(f.slowest_after_ramp_mps, 0.98F * cruise) << cruise;
    // Kinematics: the ramp at max_accel plus the lag cost at most ~0.6 s
    // against the straight flight (8 m, less the goal radius).
    ASSERT_GT(f.time_s, 0.0F) << cruise;
    EXPECT_LT(f.time_s, (kGoal_m - kGoalReached_m) / cruise + 0.6F) << cruise;
  }
}

TEST(MissionOnTime, ADetourAroundOnePoleOnTheLineTakesAtMostOnePointSixTimesTheStraightTime) {
  // A pole 4 m ahead, 5 cm off the line. The shortest way round keeps the
  // grown radius (vehicle 0.15 + pole 0.25 + margin 0.2 + 2 sigma 0.1 =
  // 0.7 m) from the pole's centre: two tangents and an arc. At the cruise
  // speed that path is the kinematic bound; the flight (ramp, lag, the
  // velocity obstacles' look-ahead) must stay within 1.6x the straight
  // flight's time (8 m at the cruise speed), keep off the pole and never
  // slow to a crawl (no stop-and-go).
  const avoidance::Vec2 pole{4.0F, 0.05F};
  const float r = 0.7F;
  const float half = 4.0F;  // start to pole, pole to goal
  const float tangent_m = std::sqrt(half * half - r * r);
  const float arc_m = r * (3.14159265F - 2.0F * std::acos(r / half));
  const float shortest_m = 2.0F * tangent_m + arc_m;
  for (const float cruise : {0.5F, 1.0F, 1.5F}) {
    const TimedFlight f = fly(cruise, true, pole);
    const float straight_s = kGoal_m / cruise;
    std::printf(
        "cruise %.1f m/s: %.2f s (straight %.2f s, shortest way round %.2f s, ratio %.2f), clearance %.2f m, "
        "slowest %.2f m/s\n",
        static_cast<double>(cruise), static_cast<double>(f.time_s), static_cast<double>(straight_s),
        static_cast<double>(shortest_m / cruise), static_cast<double>(f.time_s / straight_s),
        static_cast<double>(f.min_clearance_m), static_cast<double>(f.slowest_after_ramp_mps));
    ASSERT_GT(f.time_s, 0.0F) << cruise;
    EXPECT_GE(f.time_s, (shortest_m - kGoalReached_m) / cruise) << cruise;  // nothing faster than physics
    EXPECT_LE(f.time_s, 1.6F * straight_s) << cruise;
    // And close to physics: the way round at the cruise, or at max_speed_mps
    // where that is slower (going round is capped there), plus the ramp
    // (cruise / 2 max_accel) and the lag, under 0.8 s.
    EXPECT_LE(f.time_s, shortest_m / std::fmin(cruise, 1.0F) + 0.8F) << cruise;
    EXPECT_GT(f.min_clearance_m, 0.2F) << cruise;
    EXPECT_GT(f.slowest_after_ramp_mps, 0.5F * cruise) << cruise;
  }
}

TEST(MissionOnTime, TheTurnOntoAGoalBesideTheLineReachesItThoughTheDeadReckoningLags) {
  // The slalom's ending (seed 1, trials 6, 7, 39, 55, 69): the last pole
  // passed 0.6 m before the goal with the vehicle 1 m beside the line, at
  // 1.4 m/s, the cruise 1.5 m/s. The dead-reckoned position lags the true one
  // along the line by 0.66 m (the own velocity is unknown before our commands
  // stream and lags after), so the goal the mission aims at lies beyond the
  // true one. The turn onto it must be slow enough to come within the
  // simulator's 0.5 m of the true goal: at 1 m/s^2 sideways the vehicle swept
  // past it at 0.50 m here (0.50 to 0.53 m in those trials) and flew on.
  config::FirmwareConfig fw{};
  fw.app.cruise_speed_mps = 1.5F;
  fw.app.goal_ahead_m = kGoal_m;
  fw.app.mission_from_engagement = false;  // that lag is this key's absence (aimed at the goal point)
  fw.planner.follow_cruise = true;
  Mission m{fw.app};
  avoidance::Planner p;
  ASSERT_EQ(p.init(fw.planner), avoidance::PlannerStatus::kOk);
  avoidance::Vec2 pos{7.4F, -1.0F};
  avoidance::Vec2 vel{1.4F, 0.0F};
  (void)m.desired_mps(kOurs, {7.4F - 0.66F, -1.0F}, 1.0F);  // the lagging dead reckoning
  float closest_m = std::hypot(kGoal_m - pos.x, pos.y);
  for (int k = 1; k < 120; ++k) {
    const avoidance::Vec2 desired = m.desired_mps(kOurs, vel, kDt_s);
    avoidance::VelocityCommand out;
    ASSERT_EQ(p.process(tracking::TrackList{}, vel, desired, kDt_s, out), avoidance::PlannerStatus::kOk);
    vel = vel + (kDt_s / kFcLag_s) * (avoidance::Vec2{out.vx_mps, out.vy_mps} - vel);
    pos = pos + kDt_s * vel;
    closest_m = std::fmin(closest_m, std::hypot(kGoal_m - pos.x, pos.y));
  }
  EXPECT_LT(closest_m, kGoalReached_m - 0.02F);  // 0.454 m at 0.5 m/s^2
}

// Part "behind": with mission_from_engagement (the dead reckoning within
// 0.2 m of the truth), the approach aims to pass within half goal_radius_m
// of the goal, not at it: the directions within asin(0.25 / d) of the goal
// reach it; outside them, the edge nearer the own velocity.
TEST(Mission, WithTheEngagementsDeadReckoningTheApproachAimsWithinHalfTheGoalRadius) {
  config::AppConfig c{};
  c.cruise_speed_mps = 1.5F;
  c.goal_ahead_m = 8.0F;
  c.mission_from_engagement = true;
  Mission m{c};
  // At (6.8, 0.9) flying 1.4 m/s along the line: the goal 1.5 m away, 36.87
  // deg right of the velocity; the cone's half angle asin(0.25 / 1.5) = 9.59 deg.
  (void)m.desired_mps(kOurs, {6.8F, 0.9F}, 1.0F);
  const avoidance::Vec2 a = m.desired_mps(kOurs, {1.4F, 0.0F}, 0.0F);
  const double goal_deg = std::atan2(-0.9, 1.2) * 180.0 / std::acos(-1.0);
  const double half_deg = std::asin(0.25 / 1.5) * 180.0 / std::acos(-1.0);
  const double aim_deg = std::atan2(static_cast<double>(a.y), static_cast<double>(a.x)) * 180.0 / std::acos(-1.0);
  EXPECT_NEAR(aim_deg, goal_deg + half_deg, 1e-3);  // the edge nearer the velocity (left of the goal)
  // The aimed line passes the goal at 0.25 m (on the velocity's side).
  const double ax = static_cast<double>(a.x), ay = static_cast<double>(a.y);
  const double ux = ax / std::hypot(ax, ay), uy = ay / std::hypot(ax, ay);
  EXPECT_NEAR(std::fabs(1.2 * uy - -0.9 * ux), 0.25, 1e-4);
  // The turn onto it: reached at the tangent point, 1.5 cos(9.59 deg) away, at 0.5 m/s^2 sideways.
  const double turn_deg = std::fabs(aim_deg) * std::acos(-1.0) / 180.0;
  const double reach_m = 1.5 * std::cos(half_deg * std::acos(-1.0) / 180.0);
  EXPECT_NEAR(std::hypot(ax, ay), std::sqrt(0.5 * reach_m / (2.0 * std::sin(turn_deg))), 1e-4);
  // Flying inside the cone (5 deg left of the goal): no turn, the cruise speed along the own velocity.
  const double in_rad = (goal_deg + 5.0) * std::acos(-1.0) / 180.0;
  const avoidance::Vec2 own{static_cast<float>(std::cos(in_rad)), static_cast<float>(std::sin(in_rad))};
  const avoidance::Vec2 b = m.desired_mps(kOurs, own, 0.0F);
  EXPECT_NEAR(b.x, 1.5F * own.x, 1e-4F);
  EXPECT_NEAR(b.y, 1.5F * own.y, 1e-4F);
}

TEST(MissionOnTime, TheCaptureConeReachesTheGoalSoonerThanAimingAtIt) {
  // The slalom's ending with mission_from_engagement (seed 1 trials 23, 37):
  // the last pole (on the line 1.3 m before the goal, out of view: remembered
  // with a 0.3 m sigma) passed with the vehicle 1.2 m beside the line 1.5 m
  // before the goal, at 1 m/s. The dead reckoning lags by 0.14 m (its mean
  // error with the key). Aiming within half the goal radius enters the
  // simulator's 0.5 m of the true goal sooner than aiming at the goal point
  // (the key off, no lag), whose turn closes on the pole's grown disc.
  const auto fly = [](bool capture) {
    config::FirmwareConfig fw{};
    fw.app.cruise_speed_mps = 1.0F;
    fw.app.goal_ahead_m = kGoal_m;
    fw.app.mission_from_engagement = capture;
    Mission m{fw.app};
    avoidance::Planner p;
    EXPECT_EQ(p.init(fw.planner), avoidance::PlannerStatus::kOk);
    avoidance::Vec2 pos{kGoal_m - 1.5F, -1.2F};
    avoidance::Vec2 vel{1.0F, 0.0F};
    const avoidance::Vec2 pole{kGoal_m - 1.3F, 0.0F};
    (void)m.desired_mps(kOurs, {pos.x - (capture ? 0.14F : 0.0F), pos.y}, 1.0F);
    for (int k = 1; k < 200; ++k) {
      const avoidance::Vec2 desired = m.desired_mps(kOurs, vel, kDt_s);
      tracking::TrackList l;
      tracking::Track& t = l.items[l.count++];
      t.id = 1;
      t.state = tracking::TrackState::kConfirmed;
      t.x_m = pole.x - pos.x;
      t.y_m = pole.y - pos.y;
      t.pos_cov_m2[0][0] = t.pos_cov_m2[1][1] = 0.09F;
      avoidance::VelocityCommand out;
      EXPECT_EQ(p.process(l, vel, desired, kDt_s, out), avoidance::PlannerStatus::kOk);
      vel = vel + (kDt_s / kFcLag_s) * (avoidance::Vec2{out.vx_mps, out.vy_mps} - vel);
      pos = pos + kDt_s * vel;
      if (std::hypot(kGoal_m - pos.x, pos.y) < kGoalReached_m - 0.02F) return static_cast<float>(k) * kDt_s;
    }
    return 1e9F;
  };
  const float with_s = fly(true);
  const float without_s = fly(false);
  EXPECT_LT(with_s, 3.0F);
  EXPECT_LT(with_s, without_s - 0.1F) << with_s << " s against " << without_s << " s";  // 1.85 against 2.25 s
}

TEST(Mission, TheFlightBeforeOurStreamCountsFromThePilotsEngagement) {
  config::AppConfig c{};
  c.mission_from_engagement = true;
  c.goal_ahead_m = 3.0F;
  Mission m{c};
  constexpr MissionLink kHandover{false, false};  // the switch on (or not read yet), our stream not started
  // 0.5 s of hand-over at 1 m/s forward, 0.2 m/s left, then our stream: x = v t throughout.
  for (int i = 0; i < 10; ++i) (void)m.desired_mps(kHandover, {1.0F, 0.2F}, 0.05F);
  EXPECT_NEAR(m.along_m(), 0.5F, 1e-5F);
  EXPECT_NEAR(m.lateral_offset_m(), 0.1F, 1e-5F);
  for (int i = 0; i < 10; ++i) (void)m.desired_mps(kOurs, {1.0F, -0.2F}, 0.05F);
  EXPECT_NEAR(m.along_m(), 1.0F, 1e-5F);
  EXPECT_NEAR(m.lateral_offset_m(), 0.0F, 1e-5F);
  // The goal 3 m from the engagement: reached 2.5 m after it (0.5 m radius), not 2.5 m after the stream's start.
  for (int i = 0; i < 29; ++i) (void)m.desired_mps(kOurs, {1.0F, 0.0F}, 0.05F);
  EXPECT_NEAR(m.along_m(), 2.45F, 1e-4F);
  EXPECT_FALSE(m.goal_reached());
  for (int i = 0; i < 2; ++i) (void)m.desired_mps(kOurs, {1.0F, 0.0F}, 0.05F);
  EXPECT_TRUE(m.goal_reached());
  // Our stream ends, the switch still on: the pilot took over; forgotten, and no new hand-over reckoned
  // until the pilot disengages (the switch seen off) and engages again.
  (void)m.desired_mps(kHandover, {1.0F, 0.0F}, 0.05F);
  EXPECT_EQ(m.along_m(), 0.0F);
  EXPECT_FALSE(m.goal_reached());
  (void)m.desired_mps(kHandover, {1.0F, 0.0F}, 0.05F);
  EXPECT_EQ(m.along_m(), 0.0F);
  (void)m.desired_mps(kPilots, {1.0F, 0.0F}, 0.05F);
  EXPECT_EQ(m.along_m(), 0.0F);
  (void)m.desired_mps(kHandover, {1.0F, 0.0F}, 0.05F);
  EXPECT_NEAR(m.along_m(), 0.05F, 1e-6F);
}

TEST(Mission, AHandOverThatNeverEndsStartsAgainAndWithoutTheKeyTheStreamsStartIsTheOrigin) {
  config::AppConfig c{};
  c.mission_from_engagement = true;
  Mission m{c};
  constexpr MissionLink kHandover{false, false};
  const int frames = static_cast<int>(kMaxHandover_s / 0.05F) + 1;  // just past the longest hand-over
  for (int i = 0; i < frames; ++i) (void)m.desired_mps(kHandover, {1.0F, 0.0F}, 0.05F);
  EXPECT_LT(m.along_m(), 0.2F);  // started again from where it was
  config::AppConfig off{};       // without the key: from the stream's first frame
  off.mission_from_engagement = false;
  Mission n{off};
  for (int i = 0; i < 10; ++i) (void)n.desired_mps(kHandover, {1.0F, 0.0F}, 0.05F);
  EXPECT_EQ(n.along_m(), 0.0F);
  (void)n.desired_mps(kOurs, {1.0F, 0.0F}, 0.05F);
  EXPECT_NEAR(n.along_m(), 0.05F, 1e-6F);
}

}  // namespace
}  // namespace radavoid::fw
