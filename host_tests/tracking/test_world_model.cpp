// The world model (tracking/world_model.hpp) against the geometry of a
// synthetic flight (scenario.hpp: the vehicle's pose integrated in double
// precision, detections from the true positions): objects kept beyond the
// view in the world frame, the static/moving decision, the occupancy.
#include "tracking/world_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "scenario.hpp"
#include "tracking/tracker.hpp"
#include "tracking/world_model_keys.hpp"

namespace radavoid::tracking {
namespace {

using test::Simulation;
using test::Target;

struct Pipeline {
  Tracker tracker;
  WorldModel world;
  TrackList tracks{};
  WorldView view{};
  std::mt19937 rng{7U};
  double ego_noise_mps = 0.0;  // white noise on the reported own velocity

  explicit Pipeline(const TrackerConfig& tc = {}, const WorldModelConfig& wc = {}) {
    EXPECT_EQ(tracker.init(tc), TrackerStatus::kOk);
    EXPECT_EQ(world.init(wc), WorldModelStatus::kOk);
  }
  void frame(Simulation& sim) {
    sim.step();
    const dsp::DetectionList dets = sim.detections();
    EgoMotion ego = sim.ego();
    if (ego_noise_mps > 0.0) {
      std::normal_distribution<double> g(0.0, ego_noise_mps);
      ego.vx_mps += static_cast<float>(g(rng));
      ego.vy_mps += static_cast<float>(g(rng));
      ego.velocity_sigma_mps = static_cast<float>(ego_noise_mps);
    }
    (void)tracker.process(dets, ego, tracks);
    WorldInput in;
    in.ego = ego;
    in.dt_s = 0.05F;
    ASSERT_EQ(world.process(tracks, dets, in, view), WorldModelStatus::kOk);
  }
};

constexpr double kPiD = 3.14159265358979323846;

double dist(const WorldObstacle& o, double x, double y) {
  return std::hypot(static_cast<double>(o.x_m) - x, static_cast<double>(o.y_m) - y);
}
double speed(const WorldObstacle& o, double vx = 0.0, double vy = 0.0) {
  return std::hypot(static_cast<double>(o.vx_mps) - vx, static_cast<double>(o.vy_mps) - vy);
}

// The object of the view nearest to a body-frame position (nullptr: none).
const WorldObstacle* nearest_object(const WorldView& v, double x, double y) {
  const WorldObstacle* best = nullptr;
  double best_d = 1e9;
  for (std::uint8_t i = 0; i < v.count; ++i) {
    const WorldObstacle& o = v.items[i];
    if (o.kind != WorldObstacleKind::kObject) continue;
    const double d = dist(o, x, y);
    if (d < best_d) {
      best_d = d;
      best = &o;
    }
  }
  return best;
}

// True body-frame position of a world point.
void true_body(const Simulation& sim, double wx, double wy, double& bx, double& by) {
  const double c = std::cos(sim.vehicle.yaw);
  const double s = std::sin(sim.vehicle.yaw);
  const double dx = wx - sim.vehicle.x;
  const double dy = wy - sim.vehicle.y;
  bx = c * dx + s * dy;
  by = -s * dx + c * dy;
}

TEST(WorldModel, APolePassedAt1mStaysWithin15cmOfItsTruePosition3mOfTravelLaterWithA90DegreeTurn) {
  // A pole 1 m to the left of the line; the vehicle flies at 1 m/s past it,
  // then, 3 m further, has turned 90 degrees to the right (at 0.785 rad/s for
  // 2 s, inside those 3 m). The own velocity is noisy (5 cm/s per frame).
  const double pole_x = 3.0;
  const double pole_y = 1.0;
  Simulation sim({{pole_x, pole_y, 0.0, 0.0}}, test::SensorModel{}, 11U);
  Pipeline p;
  p.ego_noise_mps = 0.05;
  sim.vehicle.body_vx = 1.0;
  // Up to abeam of the pole (x = 3): 60 frames.
  for (int f = 0; f < 60; ++f) {
    p.frame(sim);
  }
  ASSERT_NE(nearest_object(p.view, 0.0, 1.0), nullptr);
  const double x_abeam = sim.vehicle.x;
  EXPECT_NEAR(x_abeam, pole_x, 0.06);
  // 3 m more: 0.5 s straight, 2 s turning right, 0.5 s straight.
  for (int f = 0; f < 60; ++f) {
    const double t = f * 0.05;
    sim.vehicle.yaw_rate = (t >= 0.5 && t < 2.5) ? -kPiD / 4.0 : 0.0;
    p.frame(sim);
  }
  EXPECT_NEAR(sim.vehicle.yaw, -kPiD / 2.0, 0.02);
  double bx = 0.0;
  double by = 0.0;
  true_body(sim, pole_x, pole_y, bx, by);
  // The pole is now behind-left of the vehicle, well out of the view.
  EXPECT_GT(std::fabs(std::atan2(by, bx)), 1.6);
  const WorldObstacle* o = nearest_object(p.view, bx, by);
  ASSERT_NE(o, nullptr) << "the pole was forgotten";
  EXPECT_FALSE(o->in_view);
  EXPECT_LT(dist(*o, bx, by), 0.15) << "reported (" << o->x_m << ", " << o->y_m << "), true (" << bx << ", " << by
                                    << ")";
  EXPECT_TRUE(o->is_static);
  // Its uncertainty grew with the time and the distance flown unseen.
  EXPECT_GT(o->pos_cov_m2[0][0] + o->pos_cov_m2[1][1], 2.0F * 0.03F * 0.03F);
}

TEST(WorldModel, AStaticPoleReportsAStaticVelocityAndACrossingWalkerItsOwn) {
  // A pole ahead and a walker crossing the line at 1 m/s, the vehicle
  // approaching at 0.8 m/s with a noisy own velocity (its tracks' velocities
  // are noisy too).
  Simulation sim({{6.0, -0.5, 0.0, 0.0}, {5.0, 3.0, 0.0, -1.0}}, test::SensorModel{}, 3U);
  Pipeline p;
  p.ego_noise_mps = 0.1;
  sim.vehicle.body_vx = 0.8;
  int pole_frames = 0;
  int pole_static = 0;
  int walker_frames = 0;
  int walker_ok = 0;
  double pole_worst_mps = 0.0;
  for (int f = 0; f < 80; ++f) {
    p.frame(sim);
    if (f < 30) continue;  // give both time to be confirmed and decided
    double bx = 0.0;
    double by = 0.0;
    true_body(sim, 6.0, -0.5, bx, by);
    if (const WorldObstacle* o = nearest_object(p.view, bx, by); o != nullptr && dist(*o, bx, by) < 0.5) {
      ++pole_frames;
      pole_static += o->is_static ? 1 : 0;
      pole_worst_mps = std::fmax(pole_worst_mps, speed(*o));
    }
    const double wy = 3.0 - 1.0 * sim.t;
    true_body(sim, 5.0, wy, bx, by);
    if (std::fabs(std::atan2(by, bx)) > 1.0 || std::hypot(bx, by) < 1.0) continue;
    if (const WorldObstacle* o = nearest_object(p.view, bx, by); o != nullptr && dist(*o, bx, by) < 0.6) {
      ++walker_frames;
      // Its own velocity over ground, body axes (the vehicle does not turn): (0, -1).
      walker_ok += (!o->is_static && speed(*o, 0.0, -1.0) < 0.35) ? 1 : 0;
    }
  }
  ASSERT_GT(pole_frames, 40);
  EXPECT_GE(pole_static, pole_frames - 2);
  EXPECT_LE(pole_worst_mps, 0.1);
  ASSERT_GT(walker_frames, 15);
  EXPECT_GE(walker_ok, walker_frames * 8 / 10) << walker_ok << " of " << walker_frames;
}

TEST(WorldModel, AWalkerOnACollisionCourseIsNeverDecidedStaticAndAPoleBesideItIs) {
  // The crossing scene: the vehicle flies along +x at 0.7 m/s (own velocity
  // noisy, 0.1 m/s) and a walker crosses its path 3 m ahead, timed to reach
  // the path when the vehicle does (a constant bearing: the collision
  // course), at the slowest, a middle and the fastest walking speed of the
  // scenario sets. A pole stands 1.2 m right of the path, 4 m ahead. Truth:
  // the walker moves at (0, -v) over ground the whole time, the pole never.
  for (const double v_walk : {0.6, 0.9, 1.2}) {
    const double t_meet = 3.0 / 0.7;
    Simulation sim({{3.0, v_walk * t_meet, 0.0, -v_walk}, {4.0, -1.2, 0.0, 0.0}}, test::SensorModel{}, 21U);
    Pipeline p;
    p.ego_noise_mps = 0.1;
    sim.vehicle.body_vx = 0.7;
    int walker_frames = 0;
    int walker_static = 0;
    int walker_velocity_ok = 0;
    int pole_frames = 0;
    int pole_static = 0;
    // Until the walker is 0.8 m from the radar (closer, the synthetic sensor's
    // minimum range and the view's edge end its detections).
    while (sim.t < t_meet - 0.8 / std::hypot(0.7, v_walk)) {
      p.frame(sim);
      double bx = 0.0;
      double by = 0.0;
      true_body(sim, 3.0, v_walk * (t_meet - sim.t), bx, by);
      if (const WorldObstacle* o = nearest_object(p.view, bx, by); o != nullptr && dist(*o, bx, by) < 0.5) {
        ++walker_frames;
        walker_static += o->is_static ? 1 : 0;
        walker_velocity_ok += speed(*o, 0.0, -v_walk) < 0.35 ? 1 : 0;
      }
      true_body(sim, 4.0, -1.2, bx, by);
      if (sim.t < 1.5 || std::fabs(std::atan2(by, bx)) > 1.0) continue;  // time to decide; well in view
      if (const WorldObstacle* o = nearest_object(p.view, bx, by); o != nullptr && dist(*o, bx, by) < 0.5) {
        ++pole_frames;
        pole_static += o->is_static && speed(*o) < 0.1 ? 1 : 0;
      }
    }
    ASSERT_GT(walker_frames, 40) << v_walk << " m/s";
    EXPECT_EQ(walker_static, 0) << v_walk << " m/s: " << walker_static << " of " << walker_frames << " frames static";
    EXPECT_GE(walker_velocity_ok, walker_frames * 8 / 10)
        << v_walk << " m/s: " << walker_velocity_ok << " of " << walker_frames;
    ASSERT_GT(pole_frames, 20) << v_walk << " m/s";
    EXPECT_GE(pole_static, pole_frames - 2) << v_walk << " m/s: " << pole_static << " of " << pole_frames;
  }
}

TEST(WorldModel, ANewTrackWhereALostWalkerIsExpectedContinuesItsObjectAndVelocity) {
  // The tracker's output fed directly: a walker at (2, 1) moving at (0, -1)
  // over ground, the vehicle hovering. Its track (id 1) is lost for 0.2 s,
  // then a new track (id 2) is confirmed where the walker is, knowing only
  // the radial part of its velocity (a fresh track: here almost none of it,
  // the walker crossing the line of sight), with a large velocity variance.
  WorldModel w;
  ASSERT_EQ(w.init({}), WorldModelStatus::kOk);
  WorldView v{};
  const dsp::DetectionList none{};
  WorldInput in;
  in.ego.valid = true;
  in.dt_s = 0.05F;
  auto track = [](std::uint16_t id, double t, float vy, float vel_var) {
    TrackList l{};
    Track& k = l.items[0];
    k.id = id;
    k.state = TrackState::kConfirmed;
    k.x_m = 2.0F;
    k.y_m = static_cast<float>(1.0 - t);
    k.vx_abs_mps = 0.0F;
    k.vy_abs_mps = vy;
    k.pos_cov_m2[0][0] = k.pos_cov_m2[1][1] = 0.01F;
    k.vel_cov_m2ps2[0][0] = k.vel_cov_m2ps2[1][1] = vel_var;
    k.abs_velocity_valid = true;
    l.count = 1;
    return l;
  };
  double t = 0.0;
  for (int f = 0; f < 20; ++f, t += 0.05)
    ASSERT_EQ(w.process(track(1, t, -1.0F, 0.02F), none, in, v), WorldModelStatus::kOk);
  ASSERT_EQ(v.count, 1U);
  const std::uint16_t id = v.items[0].id;
  EXPECT_FALSE(v.items[0].is_static);
  for (int f = 0; f < 4; ++f, t += 0.05) ASSERT_EQ(w.process(TrackList{}, none, in, v), WorldModelStatus::kOk);
  ASSERT_EQ(w.process(track(2, t, -0.1F, 0.5F), none, in, v), WorldModelStatus::kOk);
  t += 0.05;
  int objects = 0;
  const WorldObstacle* o = nullptr;
  for (std::uint8_t i = 0; i < v.count; ++i) {
    if (v.items[i].kind != WorldObstacleKind::kObject) continue;
    ++objects;
    o = &v.items[i];
  }
  ASSERT_EQ(objects, 1) << "the walker is one object";
  EXPECT_EQ(o->id, id);
  EXPECT_EQ(w.counters().objects_continued, 1U);
  // The velocity: mostly the object's from before, not the new track's -0.1 m/s.
  EXPECT_LT(speed(*o, 0.0, -1.0), 0.3) << "(" << o->vx_mps << ", " << o->vy_mps << ")";
  // A track far from any lost object starts a new one.
  TrackList far = track(3, t, 0.0F, 0.02F);
  far.items[0].x_m = 6.0F;
  far.items[1] = track(2, t, -0.2F, 0.4F).items[0];
  far.count = 2;
  ASSERT_EQ(w.process(far, none, in, v), WorldModelStatus::kOk);
  EXPECT_EQ(w.counters().objects_continued, 1U);
  EXPECT_EQ(w.counters().objects_created, 2U);
}

TEST(WorldModel, AnObjectThatIsNoLongerThereWhileInViewIsForgotten) {
  Simulation sim({{4.0, 0.0, 0.0, 0.0, 0.0, 1.5}}, test::SensorModel{}, 5U);
  Pipeline p;
  for (int f = 0; f < 30; ++f) p.frame(sim);
  ASSERT_NE(nearest_object(p.view, 4.0, 0.0), nullptr);
  for (int f = 0; f < 40; ++f) p.frame(sim);  // 2 s with the pole gone, in full view
  EXPECT_EQ(nearest_object(p.view, 4.0, 0.0), nullptr);
  EXPECT_GE(p.world.counters().objects_gone, 1U);
}

TEST(WorldModel, RememberedObjectsAreForgottenPastTheirAgeBound) {
  WorldModelConfig wc;
  wc.max_age_s = 1.0F;
  Simulation sim({{2.0, 1.0, 0.0, 0.0}}, test::SensorModel{}, 5U);
  Pipeline p({}, wc);
  sim.vehicle.body_vx = 1.0;
  for (int f = 0; f < 40; ++f) p.frame(sim);  // passed the pole at t = 2 s
  sim.vehicle.body_vx = 0.0;
  for (int f = 0; f < 30; ++f) p.frame(sim);
  EXPECT_EQ(nearest_object(p.view, 0.0, 1.0), nullptr);
  EXPECT_GE(p.world.counters().objects_forgotten, 1U);
}

TEST(WorldModel, ReturnsOfAStaticWallFillTheSectorsAlongItAndStayAfterLeavingTheView) {
  // A wall from (3, -3) to (3, 3) seen head on: two returns per frame at
  // random points of its visible part, as the detector gives them.
  WorldModel w;
  ASSERT_EQ(w.init({}), WorldModelStatus::kOk);
  std::mt19937 rng(1U);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  WorldView v{};
  const TrackList none{};
  for (int f = 0; f < 40; ++f) {
    dsp::DetectionList d{};
    for (int k = 0; k < 2; ++k) {
      const double y = u(rng);
      const double r = std::hypot(3.0, y);
      const double b = std::atan2(y, 3.0);
      if (std::fabs(b) > 1.13) continue;
      d.items[d.count++] = {static_cast<float>(r), static_cast<float>(b), 0.0F, 20.0F, 0, 0};
    }
    WorldInput in;
    in.ego.valid = true;
    in.dt_s = 0.05F;
    ASSERT_EQ(w.process(none, d, in, v), WorldModelStatus::kOk);
  }
  int points = 0;
  for (std::uint8_t i = 0; i < v.count; ++i) {
    if (v.items[i].kind != WorldObstacleKind::kPoint) continue;
    ++points;
    EXPECT_NEAR(v.items[i].x_m, 3.0F, 0.05F);
  }
  // Bearings -45..45 deg (the wall's visible part within 4.2 m): 9 or 10 sectors.
  EXPECT_GE(points, 7);
  EXPECT_TRUE(v.directions_known);
  EXPECT_LT(v.observed_age_s[0], 0.1F);                  // straight ahead (world x)
  EXPECT_GT(v.observed_age_s[kWorldSectors / 2], 1.0F);  // behind: never seen
}

// A hovering vehicle turns left by 60 degrees in 1 s (the world model's
// heading dead-reckoned from the yaw rate); then holds. `wall`: a wall whose
// foot lies 0.8 m from the vehicle at world bearing 100 degrees (out of the
// 65 degree half view before the turn, in it after): two returns a frame at
// random points within 0.35 m of the foot (ranges 0.80 to 0.87 m, all nearer
// than world.occupancy_min_new_range_m), each while in the detector's view.
// `false_bearing_deg` (when finite): besides, one static return at 0.9 m at
// that world bearing every frame (a near false return); with `ghost`, at 1.3 m
// and only after the turn, and (`with_origin`) a reflector at 1.45 m, world
// bearing -3 deg, every frame (in view throughout, 63 deg right after the
// turn: the ghost's origin). Returns the points of the view after `frames`
// frames as world positions.
std::vector<std::pair<double, double>> turn_toward(const WorldModelConfig& cfg, int frames, bool wall,
                                                   double false_bearing_deg, bool turn = true, bool ghost = false,
                                                   bool with_origin = true) {
  WorldModel w;
  EXPECT_EQ(w.init(cfg), WorldModelStatus::kOk);
  std::mt19937 rng(3U);
  std::uniform_real_distribution<double> u(-0.35, 0.35);
  const double foot = 100.0 * kPiD / 180.0;
  const double nx = std::cos(foot);
  const double ny = std::sin(foot);
  WorldView v{};
  double psi = 0.0;
  for (int f = 0; f < frames; ++f) {
    const double rate = turn && f < 20 ? kPiD / 3.0 : 0.0;  // 60 deg in 20 frames of 0.05 s
    psi += rate * 0.05;
    dsp::DetectionList d{};
    const auto add = [&](double wx, double wy) {
      const double r = std::hypot(wx, wy);
      double b = std::atan2(wy, wx) - psi;
      b = std::atan2(std::sin(b), std::cos(b));
      if (std::fabs(b) > 1.13) return;
      d.items[d.count++] = {static_cast<float>(r), static_cast<float>(b), 0.0F, 20.0F, 1, 0};
    };
    for (int k = 0; wall && k < 2; ++k) {
      const double t = u(rng);
      add(0.8 * nx - t * ny, 0.8 * ny + t * nx);
    }
    if (std::isfinite(false_bearing_deg) && (!ghost || f >= 20)) {
      const double fb = false_bearing_deg * kPiD / 180.0;
      const double fr = ghost ? 1.3 : 0.9;
      add(fr * std::cos(fb), fr * std::sin(fb));
    }
    if (ghost && with_origin) add(1.45 * std::cos(-3.0 * kPiD / 180.0), 1.45 * std::sin(-3.0 * kPiD / 180.0));
    WorldInput in;
    in.ego = {0.0F, 0.0F, static_cast<float>(rate), true, 0.05F};
    in.dt_s = 0.05F;
    EXPECT_EQ(w.process(TrackList{}, d, in, v), WorldModelStatus::kOk);
  }
  EXPECT_NEAR(static_cast<double>(w.heading_rad()), psi, 1e-3);
  std::vector<std::pair<double, double>> points;
  for (std::uint8_t i = 0; i < v.count; ++i) {
    if (v.items[i].kind != WorldObstacleKind::kPoint) continue;
    const double bx = v.items[i].x_m;
    const double by = v.items[i].y_m;
    points.emplace_back(std::cos(psi) * bx - std::sin(psi) * by, std::sin(psi) * bx + std::cos(psi) * by);
  }
  return points;
}

TEST(WorldModel, AWallTurnedTowardCloseByIsAnObstacleWithinAFewFramesOfTheTurn) {
  // The turn ends at frame 20; 4 frames later the wall at 0.8 m is in the
  // occupancy: points on its line (within 0.1 m; the returns are exact) near
  // its foot. Never in view from farther, it could not be seen first from
  // 1.4 m (the rule against near clutter refused every return of it).
  const auto points = turn_toward({}, 24, true, std::nan(""));
  const double foot = 100.0 * kPiD / 180.0;
  int on_wall = 0;
  for (const auto& [x, y] : points) {
    const double along_normal = x * std::cos(foot) + y * std::sin(foot);
    if (std::fabs(along_normal - 0.8) < 0.1 && std::hypot(x, y) < 1.0) ++on_wall;
  }
  EXPECT_GE(on_wall, 2) << points.size() << " points";
  // With the key at the old rule (world.occupancy_new_view_min_range_m at or
  // above world.occupancy_min_new_range_m): nothing.
  WorldModelConfig off;
  off.occupancy_new_view_min_range_m = off.occupancy_min_new_range_m;
  EXPECT_TRUE(turn_toward(off, 24, true, std::nan("")).empty());
}

TEST(WorldModel, ANearFalseReturnInASectorInViewThroughoutStartsNoPoint) {
  // A static return at 0.9 m, world bearing 30 deg: in view before, during and
  // after the turn (body bearing 30 to -30 deg), 60 frames; or hovering with
  // no turn at bearing 10 deg. Never seen from farther than the near rule's
  // 1.4 m though in view: clutter (the floor, the leakage), no point. The
  // wall turned toward still becomes one in the first case.
  const auto turned = turn_toward({}, 60, true, 30.0);
  for (const auto& [x, y] : turned) {
    EXPECT_GT(std::hypot(x - 0.9 * std::cos(kPiD / 6.0), y - 0.9 * std::sin(kPiD / 6.0)), 0.35)
        << "a point at the false return";
  }
  EXPECT_FALSE(turned.empty()) << "the wall";
  EXPECT_TRUE(turn_toward({}, 60, false, 10.0, false).empty());
  // A return off the nose that may be the wrapped phase of a reflector at the
  // other edge (the point at 1.45 m, 63 deg right after the turn; reported
  // 55 deg left at 1.3 m: world bearing 115 deg, in the sectors the turn
  // brought into view): no point there, though new in view. Without that
  // reflector the same return starts one; past 60 deg off the nose (world
  // bearing 122 deg: 62 deg) none, with or without it.
  const auto near_ghost = [](const std::vector<std::pair<double, double>>& pts, double deg) {
    int n = 0;
    for (const auto& [x, y] : pts) {
      if (std::hypot(x - 1.3 * std::cos(deg * kPiD / 180.0), y - 1.3 * std::sin(deg * kPiD / 180.0)) < 0.35) ++n;
    }
    return n;
  };
  const auto ghosted = turn_toward({}, 60, false, 115.0, true, true);
  EXPECT_EQ(near_ghost(ghosted, 115.0), 0);
  EXPECT_EQ(ghosted.size(), 1U) << "the ghost's origin";
  EXPECT_EQ(near_ghost(turn_toward({}, 60, false, 115.0, true, true, false), 115.0), 1);
  EXPECT_EQ(near_ghost(turn_toward({}, 60, false, 122.0, true, true, false), 122.0), 0);
  WorldModelConfig wide;
  wide.occupancy_new_view_max_bearing_rad = 1.5F;
  EXPECT_EQ(near_ghost(turn_toward(wide, 60, false, 122.0, true, true, false), 122.0), 1);
}

TEST(WorldModel, AWallSeenAtAnAngleFromItsExtentCellsIsOneContinuousObstacle) {
  // A wall from (1.5, -1) to (3.9, 2.2) (body = world: the vehicle hovers at
  // the origin) as dsp::row_scan reports it: its peak at the nearest point
  // (1.80 m, -33.7 deg, range bin 2 of 0.75 m) and one extent cell per range
  // cell along it, at the cell's centre range (2.25, 3.0, 3.75 m: 0, 16.3 and
  // 24.5 deg). The returns are 34 degrees apart near the peak: the sectors
  // between them must be occupied too, on the wall, or a planner sees a gap.
  // Without the extent flags (returns of unrelated points) nothing is filled.
  const double ax = 1.5, ay = -1.0, dx = 0.6, dy = 0.8;  // the wall: a + t d, t in [0, 4]
  const auto wall_distance = [&](double x, double y) { return std::fabs((x - ax) * dy - (y - ay) * dx); };
  for (const bool flagged : {true, false}) {
    WorldModel w;
    ASSERT_EQ(w.init({}), WorldModelStatus::kOk);
    WorldView v{};
    const TrackList none{};
    for (int f = 0; f < 10; ++f) {
      dsp::DetectionList d{};
      d.items[d.count++] = {std::hypot(1.5F, 1.0F), std::atan2(-1.0F, 1.5F), 0.0F, 40.0F, 2, 0, false};
      for (int k = 3; k <= 5; ++k) {
        const double r = 0.75 * k;
        const double adot = ax * dx + ay * dy;
        const double t = -adot + std::sqrt(adot * adot - (ax * ax + ay * ay) + r * r);
        const double b = std::atan2(ay + t * dy, ax + t * dx);
        d.items[d.count++] = {
            static_cast<float>(r), static_cast<float>(b), 0.0F, 30.0F, static_cast<std::uint16_t>(k), 0, flagged};
      }
      WorldInput in;
      in.ego.valid = true;
      in.dt_s = 0.05F;
      ASSERT_EQ(w.process(none, d, in, v), WorldModelStatus::kOk);
    }
    // Every sector the wall crosses holds a point on it (one point per
    // sector: the nearest return in its direction), from the peak's sector
    // 32 (-40..-30 deg) to the farthest cell's sector 2 (20..30 deg).
    bool occupied[kWorldSectors] = {};
    for (std::uint8_t i = 0; i < v.count; ++i) {
      const WorldObstacle& o = v.items[i];
      if (o.kind != WorldObstacleKind::kPoint) continue;
      occupied[o.id - kWorldPointIdBase] = true;
      const double x = o.x_m;
      const double y = o.y_m;
      EXPECT_LT(wall_distance(x, y), 0.05) << "sector " << (o.id - kWorldPointIdBase);
    }
    EXPECT_TRUE(occupied[32] && occupied[0] && occupied[1] && occupied[2]);  // the returns' own sectors
    int between = 0;
    for (const std::size_t k : {33U, 34U, 35U}) between += occupied[k] ? 1 : 0;
    EXPECT_EQ(between, flagged ? 3 : 0);  // unflagged: a 34 degree gap in the wall
    int elsewhere = 0;
    for (std::size_t k = 3; k < 32; ++k) elsewhere += occupied[k] ? 1 : 0;
    EXPECT_EQ(elsewhere, 0);
  }
}

// A return at range r, bearing b and radial velocity vr (m, rad, m/s,
// positive receding) with the detector's noise (2 cm, 2 degrees, 5 cm/s; in
// that order from g), at `snr_db`.
dsp::Detection noisy_return(double r, double b, double vr, std::mt19937& rng, std::normal_distribution<double>& g,
                            float snr_db = 30.0F) {
  return {static_cast<float>(r + 0.02 * g(rng)),
          static_cast<float>(b + 0.035 * g(rng)),
          static_cast<float>(vr + 0.05 * g(rng)),
          snr_db,
          0,
          0,
          false};
}

// One 50 ms frame of the vehicle flying +x at v m/s, no turn: the
// detections through the tracker, then the world model.
void fly_frame(double v, const dsp::DetectionList& d, Tracker& tracker, TrackList& tracks, WorldModel& world,
               WorldView& view) {
  const EgoMotion ego{static_cast<float>(v), 0.0F, 0.0F, true, 0.05F};
  (void)tracker.process(d, ego, tracks);
  WorldInput in;
  in.ego = ego;
  in.dt_s = 0.05F;
  EXPECT_EQ(world.process(tracks, d, in, view), WorldModelStatus::kOk);
}

// A flight past a flat wall at an angle, detections as the radar gives them:
// only the wall's specular point (the foot of the perpendicular from the
// vehicle, while it lies on the wall and in the view), with the radial
// velocity of a static point there, through the tracker into the world
// model. The point slides along the wall with the vehicle: over ground it
// moves, yet it is no mover. Or a pole at the same place (its glint does
// not slide). The vehicle flies +x at 1 m/s from the origin, no turn.
struct WallPass {
  int surface_decisions = 0;
  int frames_seen = 0;     // frames with an object within 0.4 m of the true return
  int frames_moving = 0;   // ... reported moving (over 0.1 m/s, or not static)
  int frames_surface = 0;  // ... with the object decided a surface
  int wall_points = 0;     // the last view's occupancy points within 0.12 m of the wall line
  int stray_points = 0;    // ... farther from it
  int holes = 0;           // sectors without a point between the first and the last on the wall
};

WallPass fly_past(bool wall, unsigned seed, bool surface_test = true) {
  // The wall through (3, 0) along (-0.707, 0.707) (its normal at 45 deg to the
  // flight: the specular point ahead-left, sliding at 0.71 m/s along it), 4 m
  // long either side; the pole (0.25 m radius) at that line's foot from the start.
  const double ax = 3.0, ay = 0.0, ex = -std::sqrt(0.5), ey = std::sqrt(0.5);
  const double pole_x = 1.5, pole_y = 1.5;
  Tracker tracker;
  WorldModel world;
  EXPECT_EQ(tracker.init({}), TrackerStatus::kOk);
  WorldModelConfig wc;
  wc.surface_test = surface_test;
  EXPECT_EQ(world.init(wc), WorldModelStatus::kOk);
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  TrackList tracks{};
  WorldView view{};
  WallPass out;
  const double v = 1.0;
  for (int f = 0; f < 36; ++f) {  // 1.8 m flown: the return from 2.1 m to 0.9 m (wall)
    const double t = 0.05 * (f + 1);
    const double qx = v * t;
    double px = 0.0, py = 0.0;
    if (wall) {
      const double s = (qx - ax) * ex + (0.0 - ay) * ey;  // the foot's place along the wall
      px = ax + s * ex;
      py = ay + s * ey;
    } else {
      const double d = std::hypot(pole_x - qx, pole_y);
      px = pole_x - 0.25 * (pole_x - qx) / d;
      py = pole_y - 0.25 * pole_y / d;
    }
    const double bx = px - qx, by = py;
    const double r = std::hypot(bx, by);
    const double b = std::atan2(by, bx);
    dsp::DetectionList d{};
    d.timestamp_us = static_cast<std::uint64_t>(f + 1) * 50000U;
    d.items[d.count++] = noisy_return(r, b, -v * std::cos(b), rng, g);
    fly_frame(v, d, tracker, tracks, world, view);
    if (f < 20) continue;  // confirmed, and a window of 0.3 m across the line of sight flown (0.42 s)
    for (std::uint8_t i = 0; i < view.count; ++i) {
      const WorldObstacle& o = view.items[i];
      if (o.kind != WorldObstacleKind::kObject ||
          std::hypot(static_cast<double>(o.x_m) - bx, static_cast<double>(o.y_m) - by) > 0.4)
        continue;
      ++out.frames_seen;
      out.frames_moving += (!o.is_static || std::hypot(o.vx_mps, o.vy_mps) > 0.1F) ? 1 : 0;
    }
    for (std::size_t k = 0; k < kMaxWorldObjects; ++k) {
      const WorldModel::Object& o = world.object(k);
      out.frames_surface += o.used && o.is_surface ? 1 : 0;
    }
  }
  out.surface_decisions = static_cast<int>(world.counters().surface_decisions);
  // The occupancy at the end (body = world shifted by the vehicle's x).
  const double qx = v * 0.05 * 36;
  bool on_wall[kWorldSectors] = {};
  for (std::uint8_t i = 0; i < view.count; ++i) {
    const WorldObstacle& o = view.items[i];
    if (o.kind != WorldObstacleKind::kPoint) continue;
    const double wx = static_cast<double>(o.x_m) + qx;
    const double wy = static_cast<double>(o.y_m);
    const double off = std::fabs((wx - ax) * ey - (wy - ay) * ex);
    if (off < 0.12) {
      ++out.wall_points;
      on_wall[o.id - kWorldPointIdBase] = true;
    } else {
      ++out.stray_points;
    }
  }
  // The wall's sectors (world bearings 0 to 90 deg seen from the end point) are 0..8: no wrap.
  int first = -1, last = -1;
  for (int k = 0; k < static_cast<int>(kWorldSectors); ++k) {
    if (!on_wall[k]) continue;
    if (first < 0) first = k;
    last = k;
  }
  for (int k = first; k >= 0 && k <= last; ++k) out.holes += on_wall[k] ? 0 : 1;
  return out;
}

TEST(WorldModel, AWallsSpecularPointSlidingAlongItIsASurfaceNotAMover) {
  for (const unsigned seed : {1U, 2U, 3U}) {
    const WallPass w = fly_past(true, seed);
    EXPECT_GE(w.surface_decisions, 1) << seed;
    ASSERT_GT(w.frames_seen, 12) << seed;
    // Over ground the track moves at 0.71 m/s along the wall; reported, it stands.
    EXPECT_EQ(w.frames_moving, 0) << seed;
    EXPECT_GE(w.frames_surface, w.frames_seen) << seed;
    // One continuous obstacle in the occupancy: the stretch of wall its
    // specular point slid over (about 0.9 m at 0.9 to 1.5 m: 5 or more
    // sectors of 10 deg), every sector between its ends occupied, on the wall.
    EXPECT_GE(w.wall_points, 5) << seed;
    EXPECT_EQ(w.holes, 0) << seed;
    EXPECT_EQ(w.stray_points, 0) << seed;
  }
}

// (jambkeep, issue 17) A wall-plane object that ends leaves its points. The
// wall of fly_past (through (3, 0) along (-0.707, 0.707)) flown past at 1 m/s
// for 1.8 m with its specular point's returns, decided a surface whose plane's
// segment is in the occupancy; then the vehicle stops there and the returns
// stop (the specular point lost), its foot on the wall and in view: the
// surface object is gone after world.in_view_grace_s. With
// world.surface_points_outlive its points stay on the wall's line (within
// 0.12 m) as ordinary static points (no surface's) in the frame it ends and
// the 10 frames after it (0.5 s), and their sigma grows unseen (the own
// velocity's error); without the key they went in the frame the object ended
// (doorway seed 1 trials 7 and 76: the wall beside a jamb gone in one frame).
struct SurfaceEnd {
  int end_frame = -1;              // the frame the last surface object ended (-1: never)
  int points_at_end = 0;           // points within 0.12 m of the wall's line in that frame's view
  int min_points_after = 1 << 20;  // ... fewest over the 10 frames after it
  int surface_points_after = 0;    // points still flagged a surface's over them
  double sigma_at_end_m = 0.0;     // the largest sigma of those points in the end frame
  double sigma_after_m = 0.0;      // ... 10 frames later
};

SurfaceEnd surface_that_ends(bool outlive, unsigned seed) {
  const double ax = 3.0, ay = 0.0, ex = -std::sqrt(0.5), ey = std::sqrt(0.5);
  Tracker tracker;
  WorldModel world;
  EXPECT_EQ(tracker.init({}), TrackerStatus::kOk);
  WorldModelConfig wc;
  wc.surface_points_outlive = outlive;
  EXPECT_EQ(world.init(wc), WorldModelStatus::kOk);
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  TrackList tracks{};
  WorldView view{};
  SurfaceEnd out;
  const double v = 1.0;
  bool had_surface = false;
  for (int f = 0; f < 90; ++f) {
    dsp::DetectionList d{};
    d.timestamp_us = static_cast<std::uint64_t>(f + 1) * 50000U;
    const bool flying = f < 36;
    const double qx = v * 0.05 * (flying ? f + 1 : 36);
    if (flying) {
      const double s = (qx - ax) * ex + (0.0 - ay) * ey;  // the foot's place along the wall
      const double bx = ax + s * ex - qx, by = ay + s * ey;
      const double b = std::atan2(by, bx);
      d.items[d.count++] = noisy_return(std::hypot(bx, by), b, -v * std::cos(b), rng, g);
    }
    fly_frame(flying ? v : 0.0, d, tracker, tracks, world, view);
    bool surface = false;
    for (std::size_t k = 0; k < kMaxWorldObjects; ++k)
      surface = surface || (world.object(k).used && world.object(k).is_surface);
    if (had_surface && !surface && out.end_frame < 0) out.end_frame = f;
    had_surface = had_surface || surface;
    if (out.end_frame < 0 || f > out.end_frame + 10) continue;
    int on_wall = 0;
    double sigma = 0.0;
    for (std::uint8_t i = 0; i < view.count; ++i) {
      const WorldObstacle& o = view.items[i];
      if (o.kind != WorldObstacleKind::kPoint) continue;
      const double wx = static_cast<double>(o.x_m) + qx, wy = static_cast<double>(o.y_m);
      if (std::fabs((wx - ax) * ey - (wy - ay) * ex) >= 0.12) continue;
      ++on_wall;
      sigma = std::max(sigma, std::sqrt(static_cast<double>(o.pos_cov_m2[0][0])));
      if (f > out.end_frame) out.surface_points_after += o.surface ? 1 : 0;
    }
    if (f == out.end_frame) {
      out.points_at_end = on_wall;
      out.sigma_at_end_m = sigma;
    } else {
      out.min_points_after = std::min(out.min_points_after, on_wall);
      out.sigma_after_m = sigma;
    }
  }
  return out;
}

TEST(WorldModel, AWallPlaneObjectThatEndsLeavesItsPointsToAgeInTheOccupancy) {
  for (const unsigned seed : {1U, 2U, 3U}) {
    const SurfaceEnd kept = surface_that_ends(true, seed);
    ASSERT_GE(kept.end_frame, 36) << seed << ": the surface object never ended after its returns stopped";
    ASSERT_LE(kept.end_frame, 79) << seed;
    EXPECT_GE(kept.points_at_end, 5) << seed;
    EXPECT_GE(kept.min_points_after, 5) << seed;
    EXPECT_EQ(kept.surface_points_after, 0) << seed << ": ordinary points, no surface's";
    EXPECT_GT(kept.sigma_after_m, kept.sigma_at_end_m) << seed << ": unseen, their uncertainty grows";
    const SurfaceEnd wiped = surface_that_ends(false, seed);
    ASSERT_GE(wiped.end_frame, 36) << seed;
    EXPECT_EQ(wiped.points_at_end, 0) << seed << ": without the key its points go with it";
  }
}

TEST(WorldModel, APolesGlintPassedTheSameWayIsNoSurface) {
  for (const unsigned seed : {1U, 2U, 3U}) {
    const WallPass p = fly_past(false, seed);
    EXPECT_EQ(p.surface_decisions, 0) << seed;
    EXPECT_EQ(p.frames_surface, 0) << seed;
    ASSERT_GT(p.frames_seen, 12) << seed;
    EXPECT_EQ(p.frames_moving, 0) << seed;
  }
}

// A walker crossing the vehicle's path (part "behind"): the vehicle flies at
// 1 m/s along +x, the walker at 0.8 m/s along -y from 3 m ahead and 1.5 m to
// the left. Its line of sight turns slowly (the two close on each other),
// its speed over ground along it is about 0.3 m/s (0.8 sin 27 deg, less as
// the bearing falls), and it crosses the line of sight about 1.6 times as
// fast as the vehicle does: a specular point follows the vehicle's motion
// across the line of sight once (a ratio of 1, +-0.5 for two sigma of the
// track's position across it), with no speed along it. With the ratio
// allowed up to 2 the walker was decided a surface here for every seed: it
// stood still to the planner (`crossing` trials 8, 12, 16, 18, 22 and 39 of
// seed 1 with own_velocity_pilot), which flew along with it and waited.
int walker_surface_frames(unsigned seed) {
  const double v = 1.0, walk = 0.8, x0 = 3.0, y0 = 1.5;
  Tracker tracker;
  WorldModel world;
  EXPECT_EQ(tracker.init({}), TrackerStatus::kOk);
  EXPECT_EQ(world.init({}), WorldModelStatus::kOk);
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  TrackList tracks{};
  WorldView view{};
  int surface = 0;
  for (int f = 0; f < 30; ++f) {  // 1.5 s: the walker from 1.5 m left to 0.3 m left of the path
    const double t = 0.05 * (f + 1);
    const double bx = x0 - v * t, by = y0 - walk * t;
    const double r = std::hypot(bx, by);
    const double b = std::atan2(by, bx);
    // Radial velocity (positive receding): the relative velocity (-v, -walk) along the line of sight.
    const double vr = (-v * bx - walk * by) / r;
    dsp::DetectionList d{};
    d.timestamp_us = static_cast<std::uint64_t>(f + 1) * 50000U;
    d.items[d.count++] = noisy_return(r, b, vr, rng, g);
    fly_frame(v, d, tracker, tracks, world, view);
    for (std::size_t k = 0; k < kMaxWorldObjects; ++k) {
      const WorldModel::Object& o = world.object(k);
      surface += o.used && o.is_surface ? 1 : 0;
    }
  }
  return surface;
}

TEST(WorldModel, AWalkerCrossingThePathIsNoSurface) {
  for (const unsigned seed : {1U, 2U, 3U, 4U}) EXPECT_EQ(walker_surface_frames(seed), 0) << seed;
}

// A wall at 45 degrees to the flight (the line through (4, 0) along
// (-0.707, 0.707), its normal ahead-left), covering s_lo_m..s_hi_m along that
// direction from (4, 0), flown past at 1 m/s along +x from the origin for
// 2.4 m: the vehicle's foot on the line moves from s = 2.83 to 1.13 m, the
// wall 2.83 to 1.13 m away. Detections as the radar gives them: the specular
// point only, while the foot is on the wall. What the last view's occupancy
// holds, measured against that segment.
struct WallCover {
  double seen_lo_m = 1e9;   // the foot's smallest s while it was on the wall (the stretch seen)
  double seen_hi_m = -1e9;  // ... its largest
  double point_lo_m = 1e9;  // the smallest s of an occupancy point on the wall line (within 0.12 m)
  double point_hi_m = -1e9;
  double max_gap_m = 0.0;  // the widest gap between the wall points of neighbouring sectors
  int wall_points = 0;
  int stray_points = 0;  // points off the line
};

WallCover fly_along(double s_lo_m, double s_hi_m, float extend_m, unsigned seed) {
  const double ax = 4.0, ay = 0.0, ex = -std::sqrt(0.5), ey = std::sqrt(0.5);
  Tracker tracker;
  WorldModel world;
  EXPECT_EQ(tracker.init({}), TrackerStatus::kOk);
  WorldModelConfig wc;
  wc.surface_test = true;
  wc.surface_extend_m = extend_m;
  EXPECT_EQ(world.init(wc), WorldModelStatus::kOk);
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  TrackList tracks{};
  WorldView view{};
  WallCover out;
  const double v = 1.0;
  const int frames = 48;
  for (int f = 0; f < frames; ++f) {
    const double qx = v * 0.05 * (f + 1);
    const double s = (qx - ax) * ex + (0.0 - ay) * ey;  // the foot's place along the wall
    dsp::DetectionList d{};
    d.timestamp_us = static_cast<std::uint64_t>(f + 1) * 50000U;
    if (s >= s_lo_m && s <= s_hi_m) {
      out.seen_lo_m = std::min(out.seen_lo_m, s);
      out.seen_hi_m = std::max(out.seen_hi_m, s);
      const double bx = ax + s * ex - qx, by = ay + s * ey;
      const double b = std::atan2(by, bx);
      d.items[d.count++] = noisy_return(std::hypot(bx, by), b, -v * std::cos(b), rng, g);
    }
    fly_frame(v, d, tracker, tracks, world, view);
  }
  const double qx = v * 0.05 * frames;
  double along[kWorldSectors];
  bool on_wall[kWorldSectors] = {};
  for (std::uint8_t i = 0; i < view.count; ++i) {
    const WorldObstacle& o = view.items[i];
    if (o.kind != WorldObstacleKind::kPoint) continue;
    const double wx = static_cast<double>(o.x_m) + qx;
    const double wy = static_cast<double>(o.y_m);
    if (std::fabs((wx - ax) * ey - (wy - ay) * ex) > 0.12) {
      ++out.stray_points;
      continue;
    }
    const std::size_t k = o.id - kWorldPointIdBase;
    along[k] = (wx - ax) * ex + (wy - ay) * ey;
    on_wall[k] = true;
    ++out.wall_points;
    out.point_lo_m = std::min(out.point_lo_m, along[k]);
    out.point_hi_m = std::max(out.point_hi_m, along[k]);
  }
  // The wall's sectors seen from the end point (world bearings about -20 to 140 deg) wrap at 0.
  for (std::size_t k = 0; k < kWorldSectors; ++k) {
    const std::size_t j = (k + 1U) % kWorldSectors;
    if (on_wall[k] && on_wall[j]) out.max_gap_m = std::max(out.max_gap_m, std::fabs(along[j] - along[k]));
    if (on_wall[k] && !on_wall[j] && on_wall[(k + 2U) % kWorldSectors]) out.max_gap_m = 1e9;  // a hole
  }
  return out;
}

// Issue 17: a wall seen at an angle is one continuous obstacle to the
// planner, beyond the stretch its specular point slid over (the wall goes on
// along its plane; nothing says where it ends): the occupancy holds the true
// wall's line at least 0.5 m past that stretch on the side the vehicle came
// from, at least to the vehicle's own place along it on the side it slides
// toward (within a sector's width), every sector between occupied and neighbouring points less than
// the planner's fill distance (1 m) apart, nothing off the line. With the
// extension off only the stretch seen is there.
TEST(WorldModel, AWallSeenAtAnAngleContinuesAlongItsPlaneBeyondItsSpecularPoints) {
  for (const unsigned seed : {1U, 2U, 3U}) {
    const WallCover w = fly_along(-4.0, 8.0, 1.0F, seed);
    ASSERT_LT(w.seen_lo_m, 1.2) << seed;
    EXPECT_GE(w.wall_points, 6) << seed;
    EXPECT_EQ(w.stray_points, 0) << seed;
    EXPECT_GT(w.point_hi_m, w.seen_hi_m + 0.5) << seed;  // on the true wall, never seen
    EXPECT_LT(w.point_lo_m, w.seen_lo_m + 0.2) << seed;  // a sector's ray from the foot
    EXPECT_LT(w.max_gap_m, 1.0) << seed;
    const WallCover off = fly_along(-4.0, 8.0, 0.0F, seed);
    EXPECT_LT(off.point_hi_m, off.seen_hi_m + 0.2) << seed;
  }
}

// ... and where the vehicle stood square on to the plane and got no return
// (its foot past the wall's end), the wall ends: a wall ending at s = 1.6 m,
// the vehicle's foot 0.47 m past that end at the last frame. The occupancy
// reaches the end (within 0.15 m) but not 0.3 m past it; the extension
// alone would put it 1 m past the last place seen.
TEST(WorldModel, AWallsExtensionEndsWhereItsReturnWasMissingSquareOn) {
  for (const unsigned seed : {1U, 2U, 3U}) {
    const WallCover w = fly_along(1.6, 8.0, 1.0F, seed);
    ASSERT_LT(w.seen_lo_m, 1.65) << seed;
    EXPECT_GE(w.wall_points, 4) << seed;
    EXPECT_EQ(w.stray_points, 0) << seed;
    EXPECT_LT(w.point_lo_m, 1.6 + 0.15) << seed;
    EXPECT_GT(w.point_lo_m, 1.6 - 0.3) << seed;
    EXPECT_LT(w.max_gap_m, 1.0) << seed;
  }
}

// Issue 16 (row scan, wall seed 4 trial 13): a wall flown at whose returns
// are all marked without a direction. The wall is the plane x = 1.5 m (y from
// -3 to 3). The vehicle first slides +y at 0.5 m/s for 2 s in front of it
// (the specular point at bearing 0 slides with it: a surface), then flies at
// it, +x at 0.05 m/s for 7 s, to 1.15 m from it (longer than world.max_age_s:
// in the trial the object went after 1.1 s, its velocity's variance from a
// jump of its last track grown over the time unseen; here it would last 6 s). In that second leg every
// return is marked (Detection::bearing_ambiguous) and put at -35 degrees, as
// the row scan gave them in that trial, at the wall's true range
// (`offset_m` 0), or `offset_m` nearer (nothing the wall gives). How far the
// nearest occupancy point or object within 0.3 m of the nose line lies from the
// wall's true place on it in the last frame (1e9: none), and whether a surface
// was decided in the first leg.
struct MarkedAhead {
  double error_m = 1e9;
  bool surface = false;
};

MarkedAhead fly_at_marked_wall(bool range_keep, double offset_m, unsigned seed) {
  const double wall_x = 1.5;
  Tracker tracker;
  WorldModel world;
  EXPECT_EQ(tracker.init({}), TrackerStatus::kOk);
  WorldModelConfig wc;
  wc.surface_range_keep = range_keep;
  EXPECT_EQ(world.init(wc), WorldModelStatus::kOk);
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  TrackList tracks{};
  WorldView view{};
  MarkedAhead out;
  double qx = 0.0;
  for (int f = 0; f < 180; ++f) {
    const bool at_it = f >= 40;
    const double vx = at_it ? 0.05 : 0.0;
    const double vy = at_it ? 0.0 : 0.5;
    qx += vx * 0.05;
    const double r = wall_x - qx;
    dsp::DetectionList d{};
    d.timestamp_us = static_cast<std::uint64_t>(f + 1) * 50000U;
    // The specular point straight ahead: its radial velocity is the vehicle's along the nose.
    dsp::Detection det = noisy_return(r, 0.0, -vx, rng, g);
    if (at_it) {
      det = noisy_return(r - offset_m, -0.61, -vx, rng, g);
      det.bearing_ambiguous = true;
    }
    d.items[d.count++] = det;
    const EgoMotion ego{static_cast<float>(vx), static_cast<float>(vy), 0.0F, true, 0.05F};
    // The marked returns start no track and fall in no gate of the wall's: its track is gone
    // (the trial's ended 1.1 s before the contact), the world model gets none.
    if (!at_it) (void)tracker.process(d, ego, tracks);
    WorldInput in;
    in.ego = ego;
    in.dt_s = 0.05F;
    EXPECT_EQ(world.process(at_it ? TrackList{} : tracks, d, in, view), WorldModelStatus::kOk);
    if (f == 39) out.surface = world.counters().surface_decisions >= 1U;
  }
  const double ahead = wall_x - qx;  // the wall's place on the nose line, body frame
  for (std::uint8_t i = 0; i < view.count; ++i) {
    const WorldObstacle& o = view.items[i];
    if (std::fabs(o.y_m) > 0.3F) continue;
    const double e = std::fabs(static_cast<double>(o.x_m) - ahead);
    out.error_m = std::min(out.error_m, e);
  }
  return out;
}

TEST(WorldModel, AWallAheadWhoseReturnsAreAllMarkedStaysAnObstacleAtItsRange) {
  for (const unsigned seed : {1U, 2U, 3U}) {
    const MarkedAhead kept = fly_at_marked_wall(true, 0.0, seed);
    ASSERT_TRUE(kept.surface) << seed;
    EXPECT_LT(kept.error_m, 0.1) << seed;
    // Off, the wall goes with its track (the trial's collision).
    const MarkedAhead off = fly_at_marked_wall(false, 0.0, seed);
    ASSERT_TRUE(off.surface) << seed;
    EXPECT_GT(off.error_m, 0.3) << seed;
    // Marked returns 0.5 m nearer than the wall are not the wall's: nothing keeps it.
    const MarkedAhead nearer = fly_at_marked_wall(true, 0.5, seed);
    EXPECT_GT(nearer.error_m, 0.3) << seed;
  }
}

TEST(WorldModel, BadInputIsRefusedAndCounted) {
  WorldModel w;
  WorldView v{};
  const TrackList none{};
  const dsp::DetectionList d{};
  WorldInput in;
  EXPECT_EQ(w.process(none, d, in, v), WorldModelStatus::kNotInitialised);
  WorldModelConfig bad;
  bad.max_sigma_m = -1.0F;
  EXPECT_EQ(w.init(bad), WorldModelStatus::kInvalidConfig);
  ASSERT_EQ(w.init({}), WorldModelStatus::kOk);
  in.dt_s = 0.0F;
  EXPECT_EQ(w.process(none, d, in, v), WorldModelStatus::kInvalidInput);
  in.dt_s = 0.05F;
  in.ego.valid = true;
  in.ego.vx_mps = std::nanf("");
  EXPECT_EQ(w.process(none, d, in, v), WorldModelStatus::kInvalidInput);
  EXPECT_EQ(w.counters().invalid_input, 2U);
  EXPECT_EQ(v.count, 0U);
}

// (ghost, issue 16) A return whose cell holds two bearings (dsp::Detection::
// bearing_ambiguous: a corridor's two walls at one range, the bearing between
// them) is a range without a direction: it puts no point in the occupancy.
// The same return unmarked does (the test can fail both ways).
TEST(WorldModel, AReturnOfAmbiguousBearingPutsNoPointInTheOccupancy) {
  for (const bool ambiguous : {true, false}) {
    WorldModel w;
    ASSERT_EQ(w.init({}), WorldModelStatus::kOk);
    WorldView v{};
    const TrackList none{};
    for (int f = 0; f < 10; ++f) {
      dsp::DetectionList d{};
      dsp::Detection& r = d.items[d.count++];
      r.range_m = 2.5F;  // dead ahead, between walls at +-30 degrees
      r.snr_db = 40.0F;
      r.range_bin = 3;
      r.bearing_ambiguous = ambiguous;
      WorldInput in;
      in.ego.valid = true;
      in.dt_s = 0.05F;
      ASSERT_EQ(w.process(none, d, in, v), WorldModelStatus::kOk);
    }
    int points = 0;
    for (std::uint8_t i = 0; i < v.count; ++i) points += v.items[i].kind == WorldObstacleKind::kPoint ? 1 : 0;
    EXPECT_EQ(points, ambiguous ? 0 : 1) << ambiguous;
  }
}

// (empty, issue 17) The seen-empty record: a sector looked through with no
// return is free to the range looked (world.free_max_range_m), and says
// when; a sector holding a return is free only up to it, also after the
// vehicle moved on without looking (the record shrinks by the distance
// flown, never past the point kept there); a sector never looked through is
// not free at all.
TEST(WorldModel, ASectorLookedThroughWithNoReturnIsFreeToTheLookedRangeAndAges) {
  WorldModel w;
  WorldModelConfig c;
  ASSERT_EQ(w.init(c), WorldModelStatus::kOk);
  WorldView v{};
  const TrackList none{};
  // A static reflector 2.5 m away at 5 degrees left: world sector 0 (0..10 degrees).
  const float bearing = 5.0F * static_cast<float>(kPiD) / 180.0F;
  for (int f = 0; f < 20; ++f) {
    dsp::DetectionList d{};
    d.items[d.count++] = {2.5F, bearing, 0.0F, 30.0F, 3, 0};
    WorldInput in;
    in.ego.valid = true;
    in.dt_s = 0.05F;
    ASSERT_EQ(w.process(none, d, in, v), WorldModelStatus::kOk);
  }
  const std::size_t empty = 2;                    // 20..30 degrees: in view, no return
  const std::size_t behind = kWorldSectors / 2U;  // never in view
  EXPECT_NEAR(v.free_range_m[empty], c.free_max_range_m, 1e-4F);
  EXPECT_LT(v.free_age_s[empty], 0.01F);
  EXPECT_LE(v.free_range_m[0], 2.5F) << "free beyond the return";
  EXPECT_GT(v.free_range_m[0], 2.0F) << "not free up to the return";
  EXPECT_EQ(v.free_range_m[behind], 0.0F);
  EXPECT_GT(v.free_age_s[behind], 100.0F);
  // 1 s flying forward at 0.5 m/s without looking (the frames refused).
  for (int f = 0; f < 20; ++f) {
    WorldInput in;
    in.ego.valid = true;
    in.ego.vx_mps = 0.5F;
    in.dt_s = 0.05F;
    in.frame_accepted = false;
    ASSERT_EQ(w.process(none, dsp::DetectionList{}, in, v), WorldModelStatus::kOk);
  }
  EXPECT_NEAR(v.free_age_s[empty], 1.0F, 0.01F);
  EXPECT_NEAR(v.free_range_m[empty], c.free_max_range_m - 0.5F, 0.01F);
  // The reflector is 2.0 m away now (its point kept): not free beyond it.
  EXPECT_LE(v.free_range_m[0], 2.0F);
  EXPECT_GT(v.free_range_m[0], 1.5F);
}

// A range without a direction (an ambiguous bearing) leaves no sector of the view empty beyond it.
TEST(WorldModel, AReturnOfAmbiguousBearingCapsEverySectorLookedThrough) {
  WorldModel w;
  ASSERT_EQ(w.init({}), WorldModelStatus::kOk);
  WorldView v{};
  dsp::DetectionList d{};
  dsp::Detection& r = d.items[d.count++];
  r.range_m = 1.8F;
  r.snr_db = 40.0F;
  r.range_bin = 2;
  r.bearing_ambiguous = true;
  WorldInput in;
  in.ego.valid = true;
  in.dt_s = 0.05F;
  ASSERT_EQ(w.process(TrackList{}, d, in, v), WorldModelStatus::kOk);
  for (const std::size_t k : {std::size_t{0}, std::size_t{3}, kWorldSectors - 4U}) {
    EXPECT_LE(v.free_range_m[k], 1.8F) << k;
    EXPECT_LT(v.free_age_s[k], 0.01F) << k;
  }
}

}  // namespace
}  // namespace radavoid::tracking

namespace radavoid::tracking {
namespace {

// (collide, issue 17) Blind travel: each world sector's blind_m is the
// distance flown toward its centre direction since it was last in view. The
// reference: the displacement written here (2 s at 0.5 m/s to the left, 1 m
// along world y) times the cosine between y and each sector's centre.
TEST(WorldModel, TheBlindTravelOfASectorIsTheDistanceFlownTowardItSinceItWasInView) {
  WorldModel w;
  ASSERT_EQ(w.init({}), WorldModelStatus::kOk);
  WorldView v{};
  for (int f = 0; f < 40; ++f) {
    WorldInput in;
    in.ego = {0.0F, 0.5F, 0.0F, true, 0.05F};
    in.dt_s = 0.05F;
    ASSERT_EQ(w.process(TrackList{}, dsp::DetectionList{}, in, v), WorldModelStatus::kOk);
  }
  const double width = 2.0 * kPiD / static_cast<double>(kWorldSectors);
  const std::size_t left = 9;     // 90..100 degrees: abeam left, never in view
  const std::size_t right = 27;   // 270..280 degrees: abeam right
  const std::size_t behind = 18;  // 180..190 degrees
  EXPECT_NEAR(v.blind_m[left], 1.0 * std::sin((static_cast<double>(left) + 0.5) * width), 2e-3);
  EXPECT_NEAR(v.blind_m[right], 1.0 * std::sin((static_cast<double>(right) + 0.5) * width), 2e-3);
  EXPECT_NEAR(v.blind_m[behind], 1.0 * std::sin((static_cast<double>(behind) + 0.5) * width), 2e-3);
  EXPECT_EQ(v.blind_m[0], 0.0F) << "in view: nothing blind";
  // Refused frames observe nothing: flying on, the sector ahead goes blind too.
  for (int f = 0; f < 10; ++f) {
    WorldInput in;
    in.ego = {0.4F, 0.0F, 0.0F, true, 0.05F};
    in.dt_s = 0.05F;
    in.frame_accepted = false;
    ASSERT_EQ(w.process(TrackList{}, dsp::DetectionList{}, in, v), WorldModelStatus::kOk);
  }
  EXPECT_NEAR(v.blind_m[0], 0.2 * std::cos(0.5 * width), 2e-3);
  // Turning left by 90 degrees with the radar looking: the left sector comes into view.
  for (int f = 0; f < 10; ++f) {
    WorldInput in;
    in.ego = {0.0F, 0.0F, static_cast<float>(kPiD), true, 0.05F};
    in.dt_s = 0.05F;
    ASSERT_EQ(w.process(TrackList{}, dsp::DetectionList{}, in, v), WorldModelStatus::kOk);
  }
  EXPECT_EQ(v.blind_m[left], 0.0F);
}

// A static pole's track that slides off it (a wall's end seen past its last
// specular point: the track follows another return away at 0.8 m/s): with
// world.keep_anchor_m the pole's position stays an obstacle (an occupancy
// point within 10 cm of the true position written here: the static mean
// takes in the slid track's first positions, those inside the static gate);
// without, nothing is left there.
TEST(WorldModel, AStaticObjectDecidedMovingLeavesItsPositionAsAPointWhenClose) {
  const float pole_x = 1.0F;
  const float pole_y = 0.3F;
  for (const float keep : {1.5F, 0.0F}) {
    WorldModel w;
    WorldModelConfig c;
    c.keep_anchor_m = keep;
    ASSERT_EQ(w.init(c), WorldModelStatus::kOk);
    WorldView v{};
    TrackList tl{};
    tl.count = 1;
    Track& t = tl.items[0];
    t.id = 5;
    t.state = TrackState::kConfirmed;
    t.pos_cov_m2[0][0] = t.pos_cov_m2[1][1] = 0.0025F;
    t.vel_cov_m2ps2[0][0] = t.vel_cov_m2ps2[1][1] = 0.01F;
    t.abs_velocity_valid = true;
    bool was_static = false;
    for (int f = 0; f < 80; ++f) {
      const bool moving = f >= 40;
      t.x_m = pole_x;
      t.y_m = pole_y + (moving ? 0.04F * static_cast<float>(f - 39) : 0.0F);
      t.vy_abs_mps = moving ? 0.8F : 0.0F;
      WorldInput in;
      in.ego.valid = true;
      in.dt_s = 0.05F;
      ASSERT_EQ(w.process(tl, dsp::DetectionList{}, in, v), WorldModelStatus::kOk);
      if (f == 39) was_static = w.object(0).is_static || w.object(1).is_static;
    }
    ASSERT_TRUE(was_static) << "the pole was never decided static";
    double nearest_point = 1e9;
    bool object_moving = false;
    for (std::uint8_t i = 0; i < v.count; ++i) {
      const WorldObstacle& o = v.items[i];
      if (o.kind == WorldObstacleKind::kPoint) nearest_point = std::fmin(nearest_point, dist(o, pole_x, pole_y));
      if (o.kind == WorldObstacleKind::kObject) object_moving = object_moving || !o.is_static;
    }
    EXPECT_TRUE(object_moving) << "the slid track is a mover";
    if (keep > 0.0F) {
      EXPECT_LT(nearest_point, 0.1) << "the pole's position was let go";
      EXPECT_EQ(w.counters().anchors_kept, 1U);
    } else {
      EXPECT_GT(nearest_point, 0.3) << "a point without the key";
    }
  }
}

// (jambkeep, issue 17) A confirmed occupancy point whose returns a static
// track then takes stays. The vehicle hovers; a static return 1.5 m straight
// ahead for 1 s makes a confirmed point there; then a confirmed track stands
// on it (the same place, at rest) for 4 s, the return still there each frame.
// The return is the object's (kept out of the occupancy); with
// world.occupancy_object_refresh it still refreshes the point, which is in
// the view at the end within 0.05 m of (1.5, 0); without the key the point,
// in view and refreshed by nothing for 3 s, was dropped (doorway seed 1 trial
// 42: the jamb end's point, right to 0.02 m, dropped while a static track sat
// on the end; the track then slid off it).
int point_under_track_frames(bool refresh) {
  WorldModel w;
  WorldModelConfig c;
  c.occupancy_object_refresh = refresh;
  EXPECT_EQ(w.init(c), WorldModelStatus::kOk);
  WorldView v{};
  TrackList tl{};
  Track& t = tl.items[0];
  t.id = 3;
  t.state = TrackState::kConfirmed;
  t.x_m = 1.5F;
  t.y_m = 0.0F;
  t.pos_cov_m2[0][0] = t.pos_cov_m2[1][1] = 0.0025F;
  t.vel_cov_m2ps2[0][0] = t.vel_cov_m2ps2[1][1] = 0.01F;
  t.abs_velocity_valid = true;
  dsp::DetectionList d{};
  d.count = 1;
  d.items[0] = {1.5F, 0.0F, 0.0F, 30.0F, 0, 0, false};
  int frames_with_point = 0;
  for (int f = 0; f < 100; ++f) {
    tl.count = f >= 20 ? 1 : 0;
    WorldInput in;
    in.ego.valid = true;
    in.dt_s = 0.05F;
    EXPECT_EQ(w.process(tl, d, in, v), WorldModelStatus::kOk);
    bool point = false;
    for (std::uint8_t i = 0; i < v.count; ++i) {
      point = point || (v.items[i].kind == WorldObstacleKind::kPoint && dist(v.items[i], 1.5, 0.0) < 0.05);
    }
    frames_with_point += point ? 1 : 0;
    if (f == 19) {
      EXPECT_TRUE(point) << "the return made no confirmed point";
    }
  }
  return frames_with_point;
}

TEST(WorldModel, APointWhoseReturnsAStaticTrackTakesIsRefreshedByThem) {
  // Confirmed from the third frame: 98 frames with the refresh; without it the point goes 3 s after
  // its last return of its own (frame 19), 20 frames before the end (78).
  EXPECT_EQ(point_under_track_frames(true), 98);
  EXPECT_LT(point_under_track_frames(false), 90);
}

// ... and when the track jumps off it, the position kept is where the object
// stood, not where the track went (row scan, wall seed 4 trial 14: a wall
// square on 0.77 m ahead, its track dragged in a few frames to 30 degrees by
// returns without a direction; the anchor started again at the dragged
// position in the frame the object was decided moving, and that was the point
// kept, 0.4 m beside the wall). Here the track stands at (0.8, 0) for 2 s, then
// at (0.69, 0.4), at rest, for 1 s.
TEST(WorldModel, AStaticObjectWhoseTrackJumpedOffItLeavesItsOwnPositionAsAPoint) {
  WorldModel w;
  WorldModelConfig c;
  c.keep_anchor_m = 1.5F;
  ASSERT_EQ(w.init(c), WorldModelStatus::kOk);
  WorldView v{};
  TrackList tl{};
  tl.count = 1;
  Track& t = tl.items[0];
  t.id = 5;
  t.state = TrackState::kConfirmed;
  t.pos_cov_m2[0][0] = t.pos_cov_m2[1][1] = 0.0025F;
  t.vel_cov_m2ps2[0][0] = t.vel_cov_m2ps2[1][1] = 0.01F;
  t.abs_velocity_valid = true;
  for (int f = 0; f < 60; ++f) {
    const bool jumped = f >= 40;
    t.x_m = jumped ? 0.69F : 0.8F;
    t.y_m = jumped ? 0.4F : 0.0F;
    WorldInput in;
    in.ego.valid = true;
    in.dt_s = 0.05F;
    ASSERT_EQ(w.process(tl, dsp::DetectionList{}, in, v), WorldModelStatus::kOk);
  }
  ASSERT_EQ(w.counters().anchors_kept, 1U);
  double nearest_point = 1e9;
  for (std::uint8_t i = 0; i < v.count; ++i) {
    const WorldObstacle& o = v.items[i];
    if (o.kind == WorldObstacleKind::kPoint) nearest_point = std::fmin(nearest_point, dist(o, 0.8F, 0.0F));
  }
  EXPECT_LT(nearest_point, 0.1);
}

}  // namespace
}  // namespace radavoid::tracking

namespace radavoid::tracking {
namespace {

// (surfends, issue 17) A wall seen at an angle while the vehicle flies past
// its end. The wall lies on the line through (4, 0) along (-0.707, 0.707) from
// s = 1.6 m (its end, E = (2.869, 1.131)) to s = 8 m; the vehicle flies along
// +x at 1 m/s from the origin for 4 s. Detections as the radar gives them: the
// specular point (the foot of the perpendicular from the vehicle) while the
// foot is on the wall, sliding along it at 0.71 m/s; once the foot has passed
// the end, the end's edge (the wall's nearest point, weaker, in 4 frames of 5)
// while it is in view. Optionally a walker 0.3 m in front of the wall walks
// along it toward its end and on past it at 1 m/s, from s = 2.3 m: at least
// 0.53 m from the vehicle's foot (which follows at 0.71 m/s), never its return.
struct EndPass {
  int frames_past = 0;         // frames after the foot left the wall
  int frames_end_missing = 0;  // ... without a static obstacle within 0.15 m of E
  double worst_end_m = 0.0;    // the largest distance from E to its nearest static obstacle over them
  int frames_on_wall = 0;      // object-frames within 0.3 m of the wall or 1 m beyond its end
  int frames_on_wall_moving = 0;
  int walker_frames = 0;  // frames an object is within 0.4 m of the walker (after 1 s)
  int walker_moving = 0;  // ... reported moving, its velocity within 0.4 m/s of the walker's
};

EndPass fly_past_end(unsigned seed, bool walker, bool keep = true) {
  const double ax = 4.0, ay = 0.0, ex = -std::sqrt(0.5), ey = std::sqrt(0.5);
  const double s_end = 1.6, s_far = 8.0;
  const double end_x = ax + s_end * ex, end_y = ay + s_end * ey;
  const double nx = -ey, ny = ex;  // the wall's normal toward the vehicle's side, (-0.707, -0.707)
  const double walker_v = 1.0;
  Tracker tracker;
  WorldModel world;
  EXPECT_EQ(tracker.init({}), TrackerStatus::kOk);
  WorldModelConfig wc;
  wc.surface_keep = keep;
  EXPECT_EQ(world.init(wc), WorldModelStatus::kOk);
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  TrackList tracks{};
  WorldView view{};
  EndPass out;
  const double v = 1.0;
  bool past = false;
  for (int f = 0; f < 80; ++f) {
    const double t = 0.05 * (f + 1);
    const double qx = v * t;
    dsp::DetectionList d{};
    d.timestamp_us = static_cast<std::uint64_t>(f + 1) * 50000U;
    const auto add = [&](double px, double py, double pvx, double pvy, float snr_db) {
      const double bx = px - qx, by = py;
      const double r = std::hypot(bx, by);
      const double b = std::atan2(by, bx);
      if (std::fabs(b) > 1.134 || r < 0.3) return;
      const double vr = ((pvx - v) * bx + pvy * by) / r;
      d.items[d.count++] = noisy_return(r, b, vr, rng, g, snr_db);
    };
    const double s = (qx - ax) * ex + (0.0 - ay) * ey;  // the foot's place along the wall
    if (s >= s_end && s <= s_far) {
      add(ax + s * ex, ay + s * ey, 0.0, 0.0, 30.0F);
    } else if (s < s_end && u(rng) < 0.8) {
      add(end_x, end_y, 0.0, 0.0, 15.0F);
    }
    past = past || s < s_end;
    const double ws = 2.3 - walker_v * t;
    const double wx = ax + ws * ex + 0.3 * nx, wy = ay + ws * ey + 0.3 * ny;
    if (walker && u(rng) < 0.9) add(wx, wy, -walker_v * ex, -walker_v * ey, 20.0F);
    fly_frame(v, d, tracker, tracks, world, view);
    // The view in world coordinates (body = world shifted by the vehicle's x, no turn).
    double end_m = 1e9;
    for (std::uint8_t i = 0; i < view.count; ++i) {
      const WorldObstacle& o = view.items[i];
      const double ox = static_cast<double>(o.x_m) + qx, oy = static_cast<double>(o.y_m);
      if (o.is_static) end_m = std::min(end_m, std::hypot(ox - end_x, oy - end_y));
      if (o.kind != WorldObstacleKind::kObject) continue;
      const double os = (ox - ax) * ex + (oy - ay) * ey;
      const double off = std::fabs((ox - ax) * ey - (oy - ay) * ex);
      const double ww = std::hypot(ox - wx, oy - wy);
      if (walker && t > 1.0 && ww < 0.4) {
        ++out.walker_frames;
        const double evx = static_cast<double>(o.vx_mps) + walker_v * ex;
        const double evy = static_cast<double>(o.vy_mps) + walker_v * ey;
        out.walker_moving += !o.is_static && std::hypot(evx, evy) < 0.4 ? 1 : 0;
        continue;
      }
      // From the end of the first specular-point window (0.3 m across the line of sight, 0.42 s: f 20).
      if (f >= 20 && off < 0.3 && os > s_end - 1.0 && os < s_far) {
        ++out.frames_on_wall;
        out.frames_on_wall_moving += o.is_static ? 0 : 1;
      }
    }
    if (!past) continue;
    ++out.frames_past;
    out.worst_end_m = std::max(out.worst_end_m, end_m);
    out.frames_end_missing += end_m < 0.15 ? 0 : 1;
  }
  return out;
}

// Its end stays a static obstacle at its true world position (within 0.15 m,
// in every frame after the foot passed it, 2.3 m of flight and out of the
// view), and no object on the wall or beyond its end is reported moving: the
// specular point's track, sliding at 0.71 m/s over ground along the wall and
// on past its end, is the wall's (its plane's), not a mover to dead-reckon away.
TEST(WorldModel, AWallsEndStaysAStaticObstacleAtItsPlaceAfterItsSpecularPointSlidOffIt) {
  for (const unsigned seed : {1U, 2U, 3U, 4U, 5U}) {
    const EndPass e = fly_past_end(seed, false);
    ASSERT_GT(e.frames_past, 40) << seed;
    ASSERT_GT(e.frames_on_wall, 30) << seed;
    EXPECT_EQ(e.frames_on_wall_moving, 0) << seed;
    EXPECT_EQ(e.frames_end_missing, 0) << seed << ": worst " << e.worst_end_m << " m";
  }
}

// ... and a walker walking along the wall 0.3 m in front of it is a mover
// (its own velocity, within 0.4 m/s) in at least 90 % of the frames it is
// seen, while the wall's end stays as before.
TEST(WorldModel, AWalkerAlongAWallIsAMoverBesideTheWallsStaticEnd) {
  for (const unsigned seed : {1U, 2U, 3U, 4U, 5U}) {
    const EndPass e = fly_past_end(seed, true);
    ASSERT_GT(e.walker_frames, 30) << seed;
    EXPECT_GE(e.walker_moving, (9 * e.walker_frames) / 10)
        << seed << ": " << e.walker_moving << " of " << e.walker_frames;
    EXPECT_EQ(e.frames_on_wall_moving, 0) << seed;
    EXPECT_EQ(e.frames_end_missing, 0) << seed << ": worst " << e.worst_end_m << " m";
  }
}

}  // namespace
}  // namespace radavoid::tracking

namespace radavoid::tracking {
namespace {

// (surfends, issue 17) "Seen once, then gone": a pole abeam-left (1.5 m left,
// 0.5 m ahead: outside the part of the view where it must be seen) tracked
// for 2 s with a 5 cm sigma, decided static; its track then coasts for 5
// frames, its covariance growing to 0.6 m^2 (as a track leaving the view
// does), and ends. With world.static_forget_anchor the pole stays where it
// is (its anchor, known to the static test's floor: 8 cm), 1 s later within
// 0.1 m of its true place; without, it is forgotten the frame the track
// ends (the last sighting's sigma, 0.77 m, past world.max_sigma_m).
TEST(WorldModel, AStaticObjectIsForgottenOnItsAnchorsSigmaNotItsCoastingTracks) {
  const float pole_x = 0.5F;
  const float pole_y = 1.5F;
  for (const bool anchor : {true, false}) {
    WorldModel w;
    WorldModelConfig c;
    c.static_forget_anchor = anchor;
    ASSERT_EQ(w.init(c), WorldModelStatus::kOk);
    WorldView v{};
    TrackList tl{};
    Track& t = tl.items[0];
    t.id = 3;
    t.state = TrackState::kConfirmed;
    t.x_m = pole_x;
    t.y_m = pole_y;
    t.vel_cov_m2ps2[0][0] = t.vel_cov_m2ps2[1][1] = 0.01F;
    t.abs_velocity_valid = true;
    for (int f = 0; f < 65; ++f) {
      tl.count = f < 45 ? 1 : 0;
      t.misses = f < 40 ? 0 : static_cast<std::uint8_t>(f - 39);
      const float var = f < 40 ? 0.0025F : 0.0025F + 0.12F * static_cast<float>(f - 39);
      t.pos_cov_m2[0][0] = t.pos_cov_m2[1][1] = var;
      WorldInput in;
      in.ego.valid = true;
      in.dt_s = 0.05F;
      ASSERT_EQ(w.process(tl, dsp::DetectionList{}, in, v), WorldModelStatus::kOk);
      if (f == 39) {
        ASSERT_TRUE(w.object(0).is_static) << "the pole was never decided static";
      }
    }
    const WorldObstacle* o = nearest_object(v, pole_x, pole_y);
    if (anchor) {
      ASSERT_NE(o, nullptr) << "the pole was forgotten";
      EXPECT_LT(dist(*o, pole_x, pole_y), 0.1);
      EXPECT_TRUE(o->is_static);
    } else {
      EXPECT_EQ(o, nullptr) << "kept without the key";
      EXPECT_EQ(w.counters().objects_forgotten, 1U);
    }
  }
}

// The occupancy's point nearest a wall's end, the worst over the frames the
// end is in view after the first settle_frames (the points confirmed): a wall
// across the path at x = wall_x_m, wall_length_m long to its end at y =
// end_y_m, returns every 0.2 m along its visible part within 5 m, the end's among them (exact ranges
// and bearings, as the closed loop's oracle gives them), the vehicle flying
// from the origin at (vx_mps, vy_mps) without turning for `frames` frames.
// With stray_frame >= 0, that frame also has one stray return on the wall's line
// stray_beyond_m beyond its end (bearing noise: a return placed past the end once).
double worst_end_point_m(const WorldModelConfig& wc, double wall_x_m, double end_y_m, double vx_mps, double vy_mps,
                         int frames, int& frames_checked, double wall_length_m = 6.0, int settle_frames = 15,
                         int stray_frame = -1, double stray_beyond_m = 0.0) {
  WorldModel w;
  frames_checked = 0;
  if (w.init(wc) != WorldModelStatus::kOk) return 1e9;
  WorldView v{};
  const TrackList none{};
  double px = 0.0;
  double py = 0.0;
  double worst_m = 0.0;
  for (int f = 0; f < frames; ++f) {
    // The world model dead-reckons the frame's motion first, then places the returns.
    px += vx_mps * 0.05;
    py += vy_mps * 0.05;
    struct Ret {
      double r, b;
    };
    Ret rets[64];
    int n = 0;
    bool end_in_view = false;
    for (int i = 0; i <= static_cast<int>(std::lround(wall_length_m / 0.2)) && n < 64; ++i) {
      const double bx = wall_x_m - px;
      const double by = end_y_m - 0.2 * i - py;
      const double r = std::hypot(bx, by);
      const double b = std::atan2(by, bx);
      if (r < 0.5 || r > 5.0 || std::fabs(b) > 1.134) continue;
      if (i == 0) end_in_view = true;
      rets[n++] = {r, b};
    }
    if (f == stray_frame && n < 64) {
      rets[n++] = {std::hypot(wall_x_m - px, end_y_m + stray_beyond_m - py),
                   std::atan2(end_y_m + stray_beyond_m - py, wall_x_m - px)};
    }
    std::sort(rets, rets + n, [](const Ret& a, const Ret& b) { return a.r < b.r; });
    dsp::DetectionList d{};
    for (int i = 0; i < n && d.count < kMaxDetections; ++i) {
      // A static reflector's radial velocity: minus the own velocity along the line of sight.
      const double vr = -(vx_mps * std::cos(rets[i].b) + vy_mps * std::sin(rets[i].b));
      d.items[d.count++] = {
          static_cast<float>(rets[i].r), static_cast<float>(rets[i].b), static_cast<float>(vr), 30.0F, 0, 0};
    }
    WorldInput in;
    in.ego.valid = true;
    in.ego.vx_mps = static_cast<float>(vx_mps);
    in.ego.vy_mps = static_cast<float>(vy_mps);
    in.dt_s = 0.05F;
    if (w.process(none, d, in, v) != WorldModelStatus::kOk) return 1e9;
    if (f < settle_frames || !end_in_view) continue;
    // The body frame is the world's shifted by the vehicle's position (no turn).
    double best_m = 1e9;
    for (std::uint8_t i = 0; i < v.count; ++i) {
      if (v.items[i].kind != WorldObstacleKind::kPoint) continue;
      best_m = std::min(best_m, std::hypot(static_cast<double>(v.items[i].x_m) + px - wall_x_m,
                                           static_cast<double>(v.items[i].y_m) + py - end_y_m));
    }
    worst_m = std::max(worst_m, best_m);
    ++frames_checked;
  }
  return worst_m;
}

// A doorway's jamb approached sideways, as the closed loop's oracle shows it:
// a wall across the path 2.5 m ahead, from y = -4 to its end at y = 0.6 (the
// gap beyond it), returns every 0.2 m along its visible part within 5 m, the
// end's among them (exact ranges and bearings). The vehicle flies at 0.8 m/s
// forward and 0.4 m/s left, toward the end's line. The occupancy's point
// nearest the end stays within 0.3 m of it in every frame the end is in view
// (the planner's grown disc of a point, 0.6 m, then keeps the vehicle's disc,
// 0.15 m, 0.15 m off the jamb) with world.occupancy_own_sector_pull on: the
// points' pull toward the returns of neighbouring sectors (the default) walks
// the wall's end point along the wall, away from the end (0.45 m here; 0.65 m
// in the oracle's doorway trial 2 of seed 1, flown into the jamb).
TEST(WorldModel, WithTheOwnSectorPullAWallsEndSeenFlyingSidewaysTowardItKeepsAPointAtTheEnd) {
  WorldModelConfig wc;
  wc.occupancy_own_sector_pull = true;
  int frames_checked = 0;
  const double worst_m = worst_end_point_m(wc, 2.5, 0.6, 0.8, 0.4, 45, frames_checked, 4.6, 10);
  EXPECT_GT(frames_checked, 20);
  EXPECT_LT(worst_m, 0.3) << "the point nearest the wall's end strayed this far from it";
}

// A wall's end flown past, the vehicle drifting toward the open side (0.8 m/s
// ahead, 0.2 or 0.4 m/s left; the wall 3 m ahead, its end 0.3 or 0.7 m left):
// with world.occupancy_end_hold the occupancy keeps a point within 0.2 m of
// the end in every frame the end is in view. Without it (the old pull, the
// default) the returns of the wall's neighbouring sector, all on the wall's
// side of the end point, walk it along the wall: 0.48 m and 0.45 m from the
// end here (the key: 0.12 m, 0.13 m).
TEST(WorldModel, WithTheEndHoldAWallsEndFlownPastKeepsAPointAtTheEnd) {
  WorldModelConfig wc;
  wc.occupancy_end_hold = true;
  struct Pass {
    double end_y_m, vy_mps;
  };
  for (const Pass& p : {Pass{0.3, 0.2}, Pass{0.7, 0.4}}) {
    int frames = 0;
    const double worst_m = worst_end_point_m(wc, 3.0, p.end_y_m, 0.8, p.vy_mps, 70, frames);
    EXPECT_GT(frames, 30) << "end at " << p.end_y_m;
    EXPECT_LT(worst_m, 0.2) << "end at " << p.end_y_m << ": the point nearest the wall's end strayed this far from it";
  }
}

// A wall's end seen over several frames (the vehicle flying at 0.8 m/s toward
// the wall 3 m ahead and 0.2 m/s left, toward its end 0.5 m left) with one
// stray return 0.3 m beyond the end in frame 30: with
// world.occupancy_end_keep_hits 3 the point nearest the end stays within 0.1 m
// of it in every frame the end is in view (0.08 m). Without it (the default
// pull) the neighbouring sector's returns walk the end point along the wall
// (0.68 m; 0.62 m without the stray); with the keep but a stray's point in the
// sector beyond counted as the chain's continuation, 0.26 m.
TEST(WorldModel, WithTheEndKeepAWallsEndSeenOverSeveralFramesStaysTherePastAStray) {
  WorldModelConfig wc;
  wc.occupancy_end_keep_hits = 3;
  int frames = 0;
  const double worst_m = worst_end_point_m(wc, 3.0, 0.5, 0.8, 0.2, 60, frames, 6.0, 15, 30, 0.3);
  EXPECT_GT(frames, 30);
  EXPECT_LT(worst_m, 0.1) << "the point nearest the wall's end strayed this far from it";
}
}  // namespace
}  // namespace radavoid::tracking

namespace radavoid::tracking {
namespace {

// The sector of a direction (world_sector_of_rad, used by the world model's
// occupancy and seen-empty record and by the planner's unobserved and blind
// directions) against the slice of the circle computed in double here.
TEST(WorldModel, TheSectorOfADirectionIsItsSliceOfTheCircleOneTurnEitherSide) {
  constexpr double kTwoPiD = 6.283185307179586;
  const double width = kTwoPiD / static_cast<double>(kWorldSectors);
  int checked = 0;
  for (int i = -7200; i < 14400; ++i) {  // -2 pi .. 4 pi in steps of 0.05 degrees
    const double a = static_cast<double>(i) * kTwoPiD / 7200.0 + 1e-4;
    double w = std::fmod(a, kTwoPiD);
    if (w < 0.0) w += kTwoPiD;
    const double slice = w / width;
    const double frac = slice - std::floor(slice);
    if (frac < 1e-4 || frac > 1.0 - 1e-4) continue;  // on a boundary: float may round either way
    const auto want = static_cast<std::size_t>(std::floor(slice)) % kWorldSectors;
    ASSERT_EQ(world_sector_of_rad(static_cast<float>(a)), want) << "a = " << a;
    ++checked;
  }
  EXPECT_GT(checked, 21000);
  // Each sector's own centre direction is in it.
  for (std::size_t k = 0; k < kWorldSectors; ++k) EXPECT_EQ(world_sector_of_rad(world_sector_centre_rad(k)), k);
  // Never an index past the end: NaN, infinities, far out of the turn either side.
  EXPECT_EQ(world_sector_of_rad(std::nanf("")), 0U);
  EXPECT_EQ(world_sector_of_rad(INFINITY), 0U);
  EXPECT_EQ(world_sector_of_rad(-INFINITY), 0U);
  EXPECT_LT(world_sector_of_rad(1e9F), kWorldSectors);
  EXPECT_LT(world_sector_of_rad(-1e9F), kWorldSectors);
  // Just under a full turn is the last sector, just under zero too.
  EXPECT_EQ(world_sector_of_rad(std::nextafter(static_cast<float>(kTwoPiD), 0.0F)), kWorldSectors - 1U);
  EXPECT_EQ(world_sector_of_rad(-1e-6F), kWorldSectors - 1U);
}

}  // namespace
}  // namespace radavoid::tracking
