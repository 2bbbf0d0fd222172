// Blind travel (avoid_blind_travel_m, part `collide` of issue 17): the
// planner never flies the vehicle farther than the configured distance into
// a direction (abeam or behind) the radar has not had in view, and brakes
// to a stop rather than go on. References: the distance and the stopping
// speed written here (v^2 = 2 (a / 2) d, the half acceleration the planner
// keeps for stopping), not the planner's.
#include <gtest/gtest.h>

#include <cmath>

#include "avoidance/planner.hpp"
#include "tracking/world_model.hpp"

namespace radavoid::avoidance {
namespace {

Planner make(const PlannerConfig& c) {
  Planner p;
  EXPECT_EQ(p.init(c), PlannerStatus::kOk);
  return p;
}

// A view with every direction observed long ago except ahead, nothing in it,
// and `blind` metres of blind travel toward world sector `k`.
tracking::WorldView blind_view(std::size_t k, float blind) {
  tracking::WorldView v{};
  v.directions_known = true;
  for (std::size_t j = 0; j < kWorldSectors; ++j) v.observed_age_s[j] = 100.0F;
  v.observed_age_s[0] = v.observed_age_s[kWorldSectors - 1U] = 0.0F;
  v.blind_m[k] = blind;
  return v;
}

// 40 frames (2 s) of asking `desired` with the vehicle flying each command.
void fly(Planner& p, const tracking::WorldView& v, Vec2 desired, Vec2& own) {
  for (int f = 0; f < 40; ++f) {
    VelocityCommand out;
    ASSERT_EQ(p.process(v, own, desired, 0.05F, out), PlannerStatus::kOk);
    own = {out.vx_mps, out.vy_mps};
  }
}

TEST(PlannerBlind, TheSpeedTowardABlindSectorStopsWithinTheRestOfTheDistance) {
  PlannerConfig c;
  c.blind_travel_m = 1.0F;
  c.unobserved_speed_mps = 1.0F;  // the unobserved cap out of the way
  const std::size_t left = 9;     // world 90..100 degrees, centre 95
  const double centre = 95.0 * 3.14159265358979323846 / 180.0;
  // 0.9 m flown toward it: 0.1 m left, sqrt(a * 0.1) along its centre direction.
  {
    Planner p = make(c);
    const tracking::WorldView v = blind_view(left, 0.9F);
    Vec2 own{};
    fly(p, v, {0.0F, 1.0F}, own);
    const double along = std::cos(centre) * static_cast<double>(own.x) + std::sin(centre) * static_cast<double>(own.y);
    EXPECT_NEAR(along, std::sqrt(static_cast<double>(c.max_accel_mps2) * 0.1), 0.01);
  }
  // Past the distance: nothing toward it (a hover), straight ahead untouched.
  {
    Planner p = make(c);
    const tracking::WorldView v = blind_view(left, 1.2F);
    Vec2 own{};
    fly(p, v, {0.0F, 1.0F}, own);
    EXPECT_LE(std::cos(centre) * static_cast<double>(own.x) + std::sin(centre) * static_cast<double>(own.y), 1e-3);
    fly(p, v, {1.0F, 0.0F}, own);
    EXPECT_NEAR(own.x, 1.0F, 1e-3F);
    EXPECT_NEAR(own.y, 0.0F, 1e-3F);
  }
  // Off (0): the velocity obstacles' command, 1 m/s to the left.
  {
    c.blind_travel_m = 0.0F;
    Planner p = make(c);
    const tracking::WorldView v = blind_view(left, 5.0F);
    Vec2 own{};
    fly(p, v, {0.0F, 1.0F}, own);
    EXPECT_NEAR(own.y, 1.0F, 1e-3F);
  }
}

// The scenario of the `room` collisions: the pilot asks to fly sideways
// along a wall the radar never sees (parallel to the path, abeam, outside
// the view). The world model and planner in a closed loop with a vehicle
// that flies the command: it gets no farther than the blind distance toward
// the sector abeam (world 90..100 degrees, its centre 95) from where it
// started, the wall 1.2 m to the left is never touched, nothing is flown
// toward the sector once there (what is left of the pilot's wish is ahead,
// 5 degrees off the sector's edge, in view), and it still flies ahead at once.
TEST(PlannerBlind, FlyingSidewaysIntoWhatTheRadarNeverSawStopsWithinTheBlindDistance) {
  const double blind_m = 1.0;
  const double wall_y = 1.2;
  PlannerConfig c;
  c.blind_travel_m = static_cast<float>(blind_m);
  Planner p = make(c);
  tracking::WorldModel w;
  ASSERT_EQ(w.init({}), tracking::WorldModelStatus::kOk);
  double px = 0.0;
  double py = 0.0;
  double farthest = 0.0;  // along the sector's centre direction
  double farthest_y = 0.0;
  const double centre = 95.0 * 3.14159265358979323846 / 180.0;
  Vec2 own{};
  const auto fly = [&](Vec2 desired, int frames) {
    for (int f = 0; f < frames; ++f) {
      tracking::WorldInput in;
      in.ego = {own.x, own.y, 0.0F, true, 0.05F};
      in.dt_s = 0.05F;
      tracking::WorldView v{};
      ASSERT_EQ(w.process({}, {}, in, v), tracking::WorldModelStatus::kOk);
      VelocityCommand out;
      ASSERT_EQ(p.process(v, own, desired, 0.05F, out), PlannerStatus::kOk);
      own = {out.vx_mps, out.vy_mps};
      px += 0.05 * static_cast<double>(own.x);
      py += 0.05 * static_cast<double>(own.y);
      farthest = std::fmax(farthest, std::cos(centre) * px + std::sin(centre) * py);
      farthest_y = std::fmax(farthest_y, py);
    }
  };
  fly({0.0F, 1.0F}, 400);  // 20 s asking for 1 m/s to the left
  EXPECT_LE(farthest, blind_m + 0.01);
  EXPECT_GT(farthest, blind_m - 0.05) << "it should still go most of the way";
  EXPECT_LT(farthest_y + static_cast<double>(c.vehicle_radius_m), wall_y) << "touched the wall";
  EXPECT_LT(std::cos(centre) * static_cast<double>(own.x) + std::sin(centre) * static_cast<double>(own.y), 1e-3)
      << "still flying toward it";
  fly({1.0F, 0.0F}, 40);  // ahead: seen, flown
  EXPECT_NEAR(own.x, 1.0F, 1e-3F);
  EXPECT_LE(farthest, blind_m + 0.01);
}

// Paper, seed 1, trial 16: the vehicle ends inside a pole's grown disc and
// the only way out (behind: every sector abeam and behind has 1.5 m of blind
// travel, more than the 1.4 m allowed) is blind-spent. A pole 0.4 m ahead,
// its disc 0.15 + 0.25 + 0.2 = 0.6 m (no sigma), the pilot asking ahead;
// the vehicle flies each command and the pole stays where it is in the
// world. With avoid_blind_escape it leaves the disc, slowly (at most
// 0.2 m/s, the escape's least speed 0.2 m / 3 s being lower), and no
// farther than the disc's edge plus a stopping distance; without it, it
// stays inside, and so it does with it when the way out is 0.2 m or more
// past the blind distance (2 m spent: the escape's own bound).
TEST(PlannerBlind, InsideAPolesDiscWithTheWayOutBlindSpentItStillLeavesTheDisc) {
  const double pole_x = 0.4;
  const double disc_m = 0.15 + 0.25 + 0.2;
  for (const int variant : {0, 1, 2}) {
    const bool escape = variant == 1;
    PlannerConfig c;
    c.blind_travel_m = 1.4F;
    c.blind_escape = variant != 0;
    const float spent_m = variant == 2 ? 2.0F : 1.5F;
    Planner p = make(c);
    tracking::WorldView v{};
    v.directions_known = true;
    for (std::size_t j = 0; j < kWorldSectors; ++j) {
      v.observed_age_s[j] = 100.0F;
      v.blind_m[j] = spent_m;
    }
    v.observed_age_s[0] = v.observed_age_s[kWorldSectors - 1U] = 0.0F;
    v.blind_m[0] = v.blind_m[kWorldSectors - 1U] = 0.0F;
    v.count = 1;
    v.items[0].id = 1;
    v.items[0].is_static = true;
    v.items[0].in_view = true;
    double px = 0.0;
    double py = 0.0;
    double fastest = 0.0;
    Vec2 own{};
    for (int f = 0; f < 200; ++f) {  // 10 s
      v.items[0].x_m = static_cast<float>(pole_x - px);
      v.items[0].y_m = static_cast<float>(-py);
      VelocityCommand out;
      ASSERT_EQ(p.process(v, own, {0.5F, 0.0F}, 0.05F, out), PlannerStatus::kOk);
      own = {out.vx_mps, out.vy_mps};
      px += 0.05 * static_cast<double>(own.x);
      py += 0.05 * static_cast<double>(own.y);
      fastest = std::fmax(fastest, std::hypot(static_cast<double>(own.x), static_cast<double>(own.y)));
    }
    const double from_pole = std::hypot(pole_x - px, py);
    if (escape) {
      EXPECT_GT(from_pole, disc_m) << "still inside the disc";
      EXPECT_LT(from_pole, disc_m + 0.1) << "flew on into the blind-spent side";
      EXPECT_LE(fastest, 0.2 + 1e-3);
    } else {
      EXPECT_LT(from_pole, disc_m) << "held inside (off, or past the escape's bound)";
    }
  }
}

// Paper, seed 1 trial 24 and seed 7 trials 9, 40, 68, 75 (part `blindleg`):
// the vehicle hovers just outside a pole's disc, the goal ahead, because
// every way round the pole has a component toward an abeam sector whose
// blind travel is spent, and cutting that component puts the velocity back
// into the pole's cone. A pole 0.9 m ahead, 0.1 m right of the path, its
// disc 0.15 + 0.25 + 0.2 = 0.6 m (no sigma); every sector abeam and behind
// (world 90..270 degrees) 1.5 m spent, more than the 1.4 m allowed; the
// vehicle flies each command, the pilot asks 0.5 m/s ahead for 20 s.
// Off: held in front of the pole. With avoid_blind_near_m 2.5 and nothing
// on either side: it goes round (left, the nearer leg) and past, outside
// the disc. With a side wall 1.8 m to the left (static objects every 0.5 m):
// nothing toward the left sector's direction (95 degrees) is flown; it goes
// round on the right, where nothing is near. With avoid_blind_in_view_deg
// 60 instead: round on the left and past.
TEST(PlannerBlind, APoleAheadWithTheAbeamBlindTravelSpentIsPassedWhenNothingIsNearOnThatSide) {
  const double pole_x = 0.9;
  const double pole_y = -0.1;
  const double disc_m = 0.15 + 0.25 + 0.2;
  const double wall_y = 1.8;
  const double centre = 95.0 * 3.14159265358979323846 / 180.0;
  for (const int variant : {0, 1, 2, 3}) {
    const bool near_key = variant == 1 || variant == 2;
    const bool wall = variant == 2;
    PlannerConfig c;
    c.blind_travel_m = 1.4F;
    c.blind_near_m = near_key ? 2.5F : 0.0F;
    // avoid_blind_in_view_deg 60: the way round (about 45 degrees off the
    // nose: the disc's cone from 0.9 m) is flown uncut.
    c.blind_in_view_deg = variant == 3 ? 60.0F : 0.0F;
    Planner p = make(c);
    tracking::WorldView v{};
    v.directions_known = true;
    for (std::size_t j = 0; j < kWorldSectors; ++j) v.observed_age_s[j] = 100.0F;
    v.observed_age_s[0] = v.observed_age_s[1] = v.observed_age_s[kWorldSectors - 1U] =
        v.observed_age_s[kWorldSectors - 2U] = 0.0F;
    for (std::size_t j = 9; j < 27; ++j) v.blind_m[j] = 1.5F;
    double px = 0.0;
    double py = 0.0;
    double closest = 1e9;
    double toward_left = 0.0;
    Vec2 own{};
    for (int f = 0; f < 400; ++f) {  // 20 s
      v.count = 0;
      const auto put = [&](double x, double y) {
        tracking::WorldObstacle& o = v.items[v.count++];
        o = {};
        o.id = v.count;
        o.is_static = true;
        o.in_view = true;
        o.x_m = static_cast<float>(x - px);
        o.y_m = static_cast<float>(y - py);
      };
      put(pole_x, pole_y);
      for (int i = 0; wall && i < 12; ++i) put(-2.0 + 0.5 * i, wall_y);
      VelocityCommand out;
      ASSERT_EQ(p.process(v, own, {0.5F, 0.0F}, 0.05F, out), PlannerStatus::kOk);
      own = {out.vx_mps, out.vy_mps};
      px += 0.05 * static_cast<double>(own.x);
      py += 0.05 * static_cast<double>(own.y);
      closest = std::fmin(closest, std::hypot(pole_x - px, pole_y - py));
      toward_left = std::fmax(
          toward_left, std::cos(centre) * static_cast<double>(own.x) + std::sin(centre) * static_cast<double>(own.y));
    }
    EXPECT_GT(closest, disc_m - 0.01) << "variant " << variant << ": into the disc";
    if (variant == 1 || variant == 3) {
      EXPECT_GT(px, pole_x + 1.0) << "not past the pole";
      EXPECT_GT(toward_left, 0.05) << "went round on the left";
    } else if (variant == 0) {
      EXPECT_LT(px, pole_x) << "off: held in front of the pole";
    } else {
      EXPECT_LT(toward_left, 1e-3) << "the wall beside: nothing toward the spent left sector";
      EXPECT_GT(px, pole_x + 1.0) << "not past the pole on the right (nothing near there)";
    }
  }
}

// Room, seed 3, with the blind leg's configuration (b12): the side walls hit
// were reached flying 28-44 degrees off the nose, a velocity
// avoid_blind_in_view_deg passes uncut, after 1.6-2.2 m of sideways travel
// toward a side never in view. The pilot here asks for 1 m/s at 40 degrees
// left of the nose for 10 s; a wall parallel to the path 1.6 m to the left,
// never seen (it returns only square on, abeam: the world model gets no
// detection). The world model and planner in a closed loop with a vehicle
// that flies each command. With avoid_blind_abeam_m 1.2 the vehicle gets no
// farther left than 1.2 m (the travel read abeam: 0.996 of the left
// displacement from the two sectors' centres at 85 and 95 degrees), most
// of the way there, never touches the wall, and still flies ahead at the
// end; off, the same request flies into the wall.
TEST(PlannerBlind, ADiagonalPassedInViewStopsWithinTheAbeamDistanceOfASideNeverSeen) {
  const double abeam_m = 1.2;
  const double wall_y = 1.6;
  const double kDeg = 3.14159265358979323846 / 180.0;
  const Vec2 desired{static_cast<float>(std::cos(40.0 * kDeg)), static_cast<float>(std::sin(40.0 * kDeg))};
  const auto run = [&](float abeam, double& farthest_y, Vec2& own) {
    PlannerConfig c;
    c.blind_travel_m = 1.2F;
    c.blind_in_view_deg = 45.0F;
    c.blind_abeam_m = abeam;
    Planner p = make(c);
    tracking::WorldModel w;
    ASSERT_EQ(w.init({}), tracking::WorldModelStatus::kOk);
    double py = 0.0;
    farthest_y = 0.0;
    own = {};
    for (int f = 0; f < 200; ++f) {
      tracking::WorldInput in;
      in.ego = {own.x, own.y, 0.0F, true, 0.05F};
      in.dt_s = 0.05F;
      tracking::WorldView v{};
      ASSERT_EQ(w.process({}, {}, in, v), tracking::WorldModelStatus::kOk);
      VelocityCommand out;
      ASSERT_EQ(p.process(v, own, desired, 0.05F, out), PlannerStatus::kOk);
      own = {out.vx_mps, out.vy_mps};
      py += 0.05 * static_cast<double>(own.y);
      farthest_y = std::fmax(farthest_y, py);
    }
  };
  double farthest_y = 0.0;
  Vec2 own{};
  run(static_cast<float>(abeam_m), farthest_y, own);
  const double radius_m = static_cast<double>(PlannerConfig{}.vehicle_radius_m);
  EXPECT_LE(farthest_y, abeam_m / std::cos(5.0 * kDeg) + 0.01);
  EXPECT_GT(farthest_y, abeam_m - 0.1) << "it should still go most of the way";
  EXPECT_LT(farthest_y + radius_m, wall_y) << "touched the wall";
  EXPECT_LT(own.y, 0.02F) << "still flying toward the side";
  EXPECT_GT(own.x, 0.7F) << "ahead should still be flown";
  // Off: the in-view rule passes the diagonal uncut, into the wall.
  run(0.0F, farthest_y, own);
  EXPECT_GE(farthest_y + radius_m, wall_y);
}

}  // namespace
}  // namespace radavoid::avoidance
