// The tracker on synthetic detection streams (scenario.hpp): GOSPA per frame,
// identity switches, false confirmed tracks, ego motion, bad input, capacity.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <set>

#include "scenario.hpp"
#include "tracking/ego_velocity.hpp"
#include "tracking/tracker.hpp"

namespace radavoid::tracking {
namespace {

using test::BodyTruth;
using test::SensorModel;
using test::Simulation;
using test::Target;

struct RunStats {
  double mean_gospa = 0.0;
  double p95_gospa = 0.0;
  double max_gospa = 0.0;
  int id_switches = 0;
  int false_confirmed_ids = 0;  // confirmed ids never matched to any truth
  int frames = 0;
  double max_abs_speed_static = 0.0;  // largest |v_abs| of a track matched to a static target
  double static_vel_nees = 0.0;       // mean v_abs^T Cov^-1 v_abs over those (2 dof: 2 if consistent)
  int static_samples = 0;
};

// Runs `frames` frames; GOSPA statistics from frame `warmup` on.
RunStats run(Simulation& sim, Tracker& tracker, int frames, int warmup,
             const std::function<void(Simulation&, int)>& drive = nullptr, const std::set<int>& static_targets = {}) {
  RunStats st;
  std::vector<double> g;
  std::map<int, int> last_id_of_truth;
  std::set<int> confirmed_ids, matched_ids;
  TrackList out;
  for (int f = 0; f < frames; ++f) {
    if (drive) drive(sim, f);
    const dsp::DetectionList dets = sim.detections();
    const TrackerStatus s = tracker.process(dets, sim.ego(), out);
    EXPECT_TRUE(s == TrackerStatus::kOk) << "frame " << f;
    const std::vector<BodyTruth> truth = sim.truth();
    const test::GospaResult r = test::gospa(out, truth);
    for (std::uint8_t i = 0; i < out.count; ++i) {
      const Track& t = out.items[i];
      EXPECT_TRUE(std::isfinite(t.x_m) && std::isfinite(t.vx_mps) && std::isfinite(t.pos_cov_m2[0][0]));
      if (t.state == TrackState::kConfirmed) confirmed_ids.insert(t.id);
    }
    for (std::size_t j = 0; j < truth.size(); ++j) {
      const int id = r.matched_id[j];
      if (id < 0) continue;
      matched_ids.insert(id);
      auto it = last_id_of_truth.find(truth[j].target);
      if (it != last_id_of_truth.end() && it->second != id) ++st.id_switches;
      last_id_of_truth[truth[j].target] = id;
      if (f >= warmup && static_targets.count(truth[j].target)) {
        for (std::uint8_t i = 0; i < out.count; ++i) {
          if (out.items[i].id != id) continue;
          const Track& t = out.items[i];
          const double vx = t.vx_abs_mps, vy = t.vy_abs_mps;
          st.max_abs_speed_static = std::max(st.max_abs_speed_static, std::hypot(vx, vy));
          const double a = t.vel_cov_m2ps2[0][0], b = t.vel_cov_m2ps2[0][1], d = t.vel_cov_m2ps2[1][1];
          st.static_vel_nees += (d * vx * vx - 2.0 * b * vx * vy + a * vy * vy) / (a * d - b * b);
          ++st.static_samples;
        }
      }
    }
    if (f >= warmup) g.push_back(r.gospa);
    sim.step();
  }
  if (st.static_samples > 0) st.static_vel_nees /= st.static_samples;
  for (int id : confirmed_ids) st.false_confirmed_ids += matched_ids.count(id) ? 0 : 1;
  st.frames = static_cast<int>(g.size());
  if (!g.empty()) {
    double sum = 0.0;
    for (double v : g) sum += v;
    st.mean_gospa = sum / static_cast<double>(g.size());
    std::sort(g.begin(), g.end());
    st.p95_gospa = g[static_cast<std::size_t>(0.95 * static_cast<double>(g.size() - 1))];
    st.max_gospa = g.back();
  }
  return st;
}

Tracker make(const TrackerConfig& c = {}) {
  Tracker t;
  EXPECT_EQ(t.init(c), TrackerStatus::kOk);
  return t;
}

void print(const char* name, const RunStats& s) {
  std::printf(
      "%s: mean GOSPA %.3f m, p95 %.3f m, max %.3f m, id switches %d, false confirmed %d, max |v_abs| static %.3f "
      "(NEES %.2f)\n",
      name, s.mean_gospa, s.p95_gospa, s.max_gospa, s.id_switches, s.false_confirmed_ids, s.max_abs_speed_static,
      s.static_vel_nees);
}

// GOSPA bounds (c = 1 m, p = 2, alpha = 2). One missed or false target alone
// costs sqrt(c^2 / 2) = 0.71 m; a well-localised target (error about the
// measurement's 0.15 to 0.3 m) costs 0.1 to 0.3 m. The bounds hold with a
// margin for 20 seeds of each scenario (checked when they were set; the
// tests run one seed to stay fast).
constexpr double kOneMiss = 0.7071;

TEST(Tracker, CrossingTargetsSeparatedInDopplerKeepTheirIdentities) {
  // A approaches, B recedes; their paths cross at t = 2.5 s at (5.5, 0.5)
  // with radial velocities about -1 and +1 m/s (8 sigma of Doppler apart).
  Simulation sim({{8.0, 1.5, -1.0, -0.4}, {3.0, -1.5, 1.0, 0.4}}, SensorModel{}, 1U);
  Tracker tr = make();
  const RunStats s = run(sim, tr, 100, 20);
  print("crossing", s);
  EXPECT_EQ(s.id_switches, 0);
  EXPECT_LT(s.mean_gospa, 0.25);
  EXPECT_LT(s.p95_gospa, 0.5);  // no missed or false target in 95 % of the frames
  EXPECT_EQ(s.false_confirmed_ids, 0);
}

TEST(Tracker, CrossingTargetsSeparatedInSpaceKeepTheirIdentities) {
  // Tangential crossing, both at about the same radial velocity: they pass
  // 1.5 m apart (closest approach), so position separates them.
  Simulation sim({{6.0, -3.0, 0.0, 1.0}, {7.5, 3.0, 0.0, -1.0}}, SensorModel{}, 2U);
  Tracker tr = make();
  const RunStats s = run(sim, tr, 110, 20);
  print("crossing in space", s);
  EXPECT_EQ(s.id_switches, 0);
  EXPECT_LT(s.mean_gospa, 0.3);
  EXPECT_LT(s.p95_gospa, 0.6);
  EXPECT_EQ(s.false_confirmed_ids, 0);
}

TEST(Tracker, TwoTargetsAtTheSameRangeAreBothTracked) {
  // Two static poles at 6 m, bearings +-0.3 rad (3.5 m apart), vehicle
  // approaching at 0.8 m/s: same range, same radial velocity every frame.
  Simulation sim(
      {{6.0 * std::cos(0.3), 6.0 * std::sin(0.3), 0.0, 0.0}, {6.0 * std::cos(0.3), -6.0 * std::sin(0.3), 0.0, 0.0}},
      SensorModel{}, 3U);
  sim.vehicle.body_vx = 0.8;
  Tracker tr = make();
  const RunStats s = run(sim, tr, 80, 20, nullptr, {0, 1});
  print("same range", s);
  EXPECT_EQ(s.id_switches, 0);
  EXPECT_LT(s.mean_gospa, 0.3);
  EXPECT_LT(s.max_gospa, kOneMiss);  // both poles tracked in every frame after the warm-up
  EXPECT_LT(s.max_abs_speed_static, 1.0);
  EXPECT_LT(s.static_vel_nees, 3.0);  // reported velocity covariance not optimistic (2 if exact)
}

TEST(Tracker, ClutterAndMissedDetectionsKeepGospaLow) {
  // Three targets (one static, two walking), P_D = 0.9, one clutter detection
  // per frame on average, hovering vehicle, 30 s.
  SensorModel sensor;
  sensor.clutter_per_frame = 1.0;
  Simulation sim({{5.0, 0.0, 0.0, 0.0}, {8.0, 3.0, -0.3, -0.5}, {3.0, -2.0, 0.5, 0.2}}, sensor, 4U);
  Tracker tr = make();
  const RunStats s = run(sim, tr, 600, 30);
  print("clutter + misses", s);
  EXPECT_LT(s.mean_gospa, 0.3);
  EXPECT_LT(s.p95_gospa, kOneMiss + 0.05);  // at most one target missing in 95 % of the frames
  EXPECT_LE(s.false_confirmed_ids, 1);
  EXPECT_LE(s.id_switches, 1);
}

TEST(Tracker, VehicleTurningAndStoppingKeepsStaticObjectsStatic) {
  // Poles around the vehicle; it flies at 1 m/s, turns left at 0.4 rad/s for
  // 3 s, decelerates to a stop over 2 s and hovers. Ego motion from the
  // flight controller (truth).
  Simulation sim({{6.0, 1.0, 0.0, 0.0}, {7.0, -2.0, 0.0, 0.0}, {5.0, 4.0, 0.0, 0.0}, {9.0, 2.0, 0.0, 0.0}},
                 SensorModel{}, 5U);
  const auto drive = [](Simulation& s, int f) {
    const double t = f * 0.05;
    s.vehicle.body_vx = t < 5.0 ? 1.0 : (t < 7.0 ? 1.0 - (t - 5.0) / 2.0 : 0.0);
    s.vehicle.yaw_rate = (t >= 1.0 && t < 4.0) ? 0.4 : 0.0;
  };
  Tracker tr = make();
  const RunStats s = run(sim, tr, 180, 20, drive, {0, 1, 2, 3});
  print("turn and stop", s);
  EXPECT_LT(s.mean_gospa, 0.3);
  EXPECT_LT(s.p95_gospa, 0.8);
  EXPECT_LT(s.max_abs_speed_static, 1.0);
  EXPECT_LT(s.static_vel_nees, 3.0);
  EXPECT_EQ(s.false_confirmed_ids, 0);
  EXPECT_EQ(s.id_switches, 0);
}

TEST(Tracker, EgoVelocityFromTheRadarItselfTracksAsWellAsTheFlightController) {
  // No velocity from the flight controller: the radar-only estimate gives
  // v_x, v_y and their sigma each frame, the yaw rate comes from the gyro
  // (truth here). Fourteen poles 9 to 11 m around the start (world bearings
  // -50 to 120 deg) so that enough stay in view through the 69 deg left
  // turn; flight as above. The same detection stream is tracked once with
  // the true ego velocity (a perfect flight controller) and once with the
  // radar's own estimate.
  std::vector<Target> poles;
  for (int k = 0; k < 14; ++k) {
    const double a = (-50.0 + 170.0 * k / 13.0) * 3.14159265 / 180.0, r = 9.0 + 0.5 * (k % 5);
    poles.push_back({r * std::cos(a), r * std::sin(a), 0.0, 0.0});
  }
  struct Result {
    double mean_gospa = 0.0, max_speed = 0.0, max_norm_err = 0.0;
    int valid = 0;
  };
  auto fly = [&](bool radar_ego) {
    Simulation sim(poles, SensorModel{}, 8U);
    Tracker tr = make();
    EgoVelocityEstimator est;
    EXPECT_EQ(est.init({}), EgoVelocityStatus::kOk);
    TrackList out;
    Result r;
    int n = 0;
    for (int f = 0; f < 160; ++f) {
      const double t = f * 0.05;
      sim.vehicle.body_vx = t < 5.0 ? 1.0 : (t < 7.0 ? 1.0 - (t - 5.0) / 2.0 : 0.0);
      sim.vehicle.yaw_rate = (t >= 1.0 && t < 4.0) ? 0.4 : 0.0;
      const dsp::DetectionList dets = sim.detections();
      EgoMotion ego = sim.ego();
      if (radar_ego) {
        EgoVelocityEstimate e;
        ego.valid = est.estimate(dets, e) == EgoVelocityStatus::kOk;
        ego.vx_mps = e.vx_mps;
        ego.vy_mps = e.vy_mps;
        ego.velocity_sigma_mps = std::sqrt(std::max(e.cov_m2ps2[0][0], e.cov_m2ps2[1][1]));
        if (ego.valid && f > 0) {  // (frame 0: the simulated vehicle already flies at 1 m/s)
          ++r.valid;
          const double err = std::fabs(static_cast<double>(e.vx_mps) - sim.vehicle.body_vx);
          r.max_norm_err = std::max(r.max_norm_err, err / std::sqrt(static_cast<double>(e.cov_m2ps2[0][0])));
        }
      }
      EXPECT_NE(tr.process(dets, ego, out), TrackerStatus::kNotInitialised);
      if (f >= 20) {
        r.mean_gospa += test::gospa(out, sim.truth()).gospa;
        ++n;
        for (std::uint8_t i = 0; i < out.count; ++i) {
          if (out.items[i].state != TrackState::kConfirmed) continue;
          r.max_speed = std::max(r.max_speed, std::hypot(static_cast<double>(out.items[i].vx_abs_mps),
                                                         static_cast<double>(out.items[i].vy_abs_mps)));
        }
      }
      sim.step();
    }
    r.mean_gospa /= n;
    return r;
  };
  const Result fc = fly(false);
  const Result radar = fly(true);
  std::printf(
      "ego from FC: mean GOSPA %.3f, max |v_abs| %.3f; from radar: %d of 159 frames valid, max |vx err| / sigma "
      "%.2f, mean GOSPA %.3f, max |v_abs| %.3f\n",
      fc.mean_gospa, fc.max_speed, radar.valid, radar.max_norm_err, radar.mean_gospa, radar.max_speed);
  EXPECT_GE(radar.valid, 140);
  EXPECT_LT(radar.max_norm_err, 4.0);  // the reported sigma is honest
  EXPECT_LT(radar.mean_gospa, 1.2 * fc.mean_gospa);
  EXPECT_LT(radar.max_speed, 1.5 * fc.max_speed + 0.2);
}

TEST(Tracker, AtMostOneFalseConfirmedTrackPerThousandFramesOfClutter) {
  // Clutter only, one detection per frame on average, vehicle moving forward:
  // 3 000 frames.
  SensorModel sensor;
  sensor.clutter_per_frame = 1.0;
  Simulation sim({}, sensor, 6U);
  sim.vehicle.body_vx = 0.5;
  Tracker tr = make();
  TrackList out;
  std::set<int> confirmed;
  for (int f = 0; f < 3000; ++f) {
    ASSERT_EQ(tr.process(sim.detections(), sim.ego(), out), TrackerStatus::kOk);
    for (std::uint8_t i = 0; i < out.count; ++i)
      if (out.items[i].state == TrackState::kConfirmed) confirmed.insert(out.items[i].id);
    sim.step();
  }
  std::printf("clutter only: %zu confirmed ids in 3000 frames, %u births\n", confirmed.size(), tr.counters().births);
  EXPECT_LE(confirmed.size(), 3U);
  EXPECT_GT(tr.counters().births, 2000U);  // the clutter really reached the tracker
}

// --- Single-target behaviour, bad input, capacity -------------------------

dsp::DetectionList one(std::uint64_t t_us, float range_m, float bearing_rad, float vr_mps) {
  dsp::DetectionList l{};
  l.timestamp_us = t_us;
  l.count = 1;
  l.items[0].range_m = range_m;
  l.items[0].bearing_rad = bearing_rad;
  l.items[0].radial_velocity_mps = vr_mps;
  l.items[0].snr_db = 20.0F;
  return l;
}

TEST(Tracker, ABearingOutlierFarToTheSideIsNotTakenByACloseTrack) {
  // An object 0.75 m away at 52 deg, tracked for 1.5 s (noise-free). Then one
  // detection at its range and radial velocity but at 86 deg: a close
  // walker's return at the wrong bearing, as the closed loop gives them (81
  // and 86 deg for a walker at 50 deg). The bearing sigma at the object's
  // true angle (0.035 + 0.1 x 0.91 = 0.126 rad) puts it 4.6 sigma off: no
  // association. Taken from the outlier's own bearing (0.184 rad: 3.2 sigma)
  // it passed the gate, pulled the track toward the edge of the view, and a
  // few such frames ended it.
  Tracker tr = make();
  TrackList out;
  const float b0 = 52.0F * 0.0174533F;
  std::uint64_t t_us = 1'000'000U;
  for (int f = 0; f < 30; ++f, t_us += 50'000U) {
    ASSERT_EQ(tr.process(one(t_us, 0.75F, b0, 0.0F), EgoMotion{0.0F, 0.0F, 0.0F, true}, out), TrackerStatus::kOk);
  }
  ASSERT_EQ(out.count, 1);
  ASSERT_EQ(out.items[0].state, TrackState::kConfirmed);
  const std::uint16_t id = out.items[0].id;
  ASSERT_EQ(tr.process(one(t_us, 0.75F, 86.0F * 0.0174533F, 0.0F), EgoMotion{0.0F, 0.0F, 0.0F, true}, out),
            TrackerStatus::kOk);
  const Track* t = nullptr;
  for (std::uint8_t i = 0; i < out.count; ++i) {
    if (out.items[i].id == id) t = &out.items[i];
  }
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->misses, 1U) << "the outlier was associated";
  EXPECT_NEAR(std::atan2(t->y_m, t->x_m), b0, 0.02F);
}

TEST(Tracker, StaticObjectAheadIsConfirmedWithZeroAbsoluteVelocity) {
  // Vehicle flying at 1 m/s toward a pole 6 m ahead (noise-free radar): the
  // track closes at 1 m/s relative, 0 over ground.
  Tracker tr = make();
  TrackList out;
  const EgoMotion ego{1.0F, 0.0F, 0.0F, true};
  float x = 6.0F;
  for (int f = 0; f < 40; ++f) {
    ASSERT_EQ(tr.process(one(1'000'000U + static_cast<std::uint64_t>(f) * 50'000U, x, 0.0F, -1.0F), ego, out),
              TrackerStatus::kOk);
    x -= 0.05F;
  }
  ASSERT_EQ(out.count, 1);
  const Track& t = out.items[0];
  EXPECT_EQ(t.state, TrackState::kConfirmed);
  EXPECT_NEAR(t.x_m, x + 0.05F, 0.01F);
  EXPECT_NEAR(t.y_m, 0.0F, 0.01F);
  EXPECT_NEAR(t.vx_abs_mps, 0.0F, 0.05F);
  EXPECT_NEAR(t.vx_mps, -1.0F, 0.05F);
  EXPECT_TRUE(t.abs_velocity_valid);
  EXPECT_EQ(t.misses, 0U);
}

TEST(Tracker, MeasurementNoiseGrowsWithLowSnrAndTowardTheEdgeOfTheView) {
  // A new track's position covariance is J R J^T of its detection. At 10 dB
  // below the reference SNR every variance is 10x; off boresight the bearing
  // sigma is sigma0 + slope |theta| (the paper: errors grow about linearly).
  const TrackerConfig c;
  auto birth_cov = [&](float bearing, float snr_db, float& radial, float& cross) {
    Tracker tr = make(c);
    TrackList out;
    dsp::DetectionList l = one(1'000'000U, 5.0F, bearing, 0.0F);
    l.items[0].snr_db = snr_db;
    EXPECT_EQ(tr.process(l, EgoMotion{}, out), TrackerStatus::kOk);
    const float ux = std::cos(bearing), uy = std::sin(bearing);
    const auto& P = out.items[0].pos_cov_m2;
    radial = ux * ux * P[0][0] + 2.0F * ux * uy * P[0][1] + uy * uy * P[1][1];
    cross = uy * uy * P[0][0] - 2.0F * ux * uy * P[0][1] + ux * ux * P[1][1];
  };
  float r0, c0, r1, c1, r2, c2;
  birth_cov(0.0F, c.snr_reference_db + 5.0F, r0, c0);
  birth_cov(0.0F, c.snr_reference_db - 10.0F, r1, c1);
  birth_cov(0.6F, c.snr_reference_db + 5.0F, r2, c2);
  EXPECT_NEAR(r0, c.range_sigma_m * c.range_sigma_m, 1e-6F);
  EXPECT_NEAR(c0, 25.0F * c.bearing_sigma_rad * c.bearing_sigma_rad, 1e-5F);
  EXPECT_NEAR(r1 / r0, 10.0F, 1e-3F);
  EXPECT_NEAR(c1 / c0, 10.0F, 1e-3F);
  const float sb = c.bearing_sigma_rad + c.bearing_sigma_slope * 0.6F;
  EXPECT_NEAR(c2, 25.0F * sb * sb, 1e-5F);
  EXPECT_NEAR(r2, r0, 1e-6F);
}

TEST(Tracker, UnknownEgoMotionIsFlaggedOnTheTracks) {
  Tracker tr = make();
  TrackList out;
  ASSERT_EQ(tr.process(one(1'000'000U, 5.0F, 0.1F, 0.0F), EgoMotion{}, out), TrackerStatus::kOk);
  ASSERT_EQ(out.count, 1);
  EXPECT_FALSE(out.items[0].abs_velocity_valid);
  EXPECT_EQ(tr.counters().ego_unknown_frames, 1U);
}

TEST(Tracker, ExtentCellsOfAWallNeverStartOrFeedATrack) {
  // A wall 4 m ahead, seen as dsp::row_scan reports it: its peak (the nearest
  // point, straight ahead) and extent cells one per range cell along it on
  // both sides. The extent cells are no point targets: only the peak gives a
  // track, and the track stays on the peak. The same cells without the flag
  // (the wiring this test guards against) give tracks of their own.
  for (const bool flagged : {true, false}) {
    Tracker tr = make();
    TrackList out;
    const EgoMotion ego{0.0F, 0.0F, 0.0F, true};
    for (int f = 0; f < 40; ++f) {
      dsp::DetectionList l = one(1'000'000U + static_cast<std::uint64_t>(f) * 50'000U, 4.0F, 0.0F, 0.0F);
      l.items[0].range_bin = 5;    // 0.75 m cells; the extent cells are in bins 5 and 6
      l.items[0].doppler_bin = 3;  // a peak at another Doppler: not on the wall's ridge
      for (const float y : {-2.5F, -1.5F, 1.5F, 2.5F}) {
        dsp::Detection& d = l.items[l.count++];
        d.range_m = std::hypot(4.0F, y);
        d.bearing_rad = std::atan2(y, 4.0F);
        d.snr_db = 20.0F;
        d.range_bin = static_cast<std::uint16_t>(d.range_m / 0.75F);
        d.doppler_bin = 0;
        d.extent = flagged;
      }
      ASSERT_EQ(tr.process(l, ego, out), TrackerStatus::kOk);
    }
    if (!flagged) {
      EXPECT_EQ(out.count, 5);
      EXPECT_EQ(tr.counters().extent_cells_skipped, 0U);
      continue;
    }
    ASSERT_EQ(out.count, 1);
    EXPECT_EQ(tr.counters().births, 1U);
    EXPECT_EQ(tr.counters().extent_cells_skipped, 160U);
    EXPECT_EQ(out.items[0].state, TrackState::kConfirmed);
    EXPECT_NEAR(out.items[0].x_m, 4.0F, 1e-3F);
    EXPECT_NEAR(out.items[0].y_m, 0.0F, 1e-3F);
  }
}

TEST(Tracker, APeakNextToAnExtentCellStartsATrackUnlessItsCellHoldsTwoBearings) {
  // A peak 3 m ahead (range bin 4) with extent cells in bins 5 and 6 at its
  // Doppler: as the row scan reports two poles two range cells apart (the
  // cell between them a ridge) or a wall's nearest point. The peak is a point
  // target and gets a track; marked bearing_ambiguous (its cell holds the
  // wall on both sides, or two walls of a corridor) it starts none.
  for (const bool ambiguous : {false, true}) {
    Tracker tr = make();
    TrackList out;
    const EgoMotion ego{0.0F, 0.0F, 0.0F, true};
    for (int f = 0; f < 30; ++f) {
      dsp::DetectionList l = one(1'000'000U + static_cast<std::uint64_t>(f) * 50'000U, 3.0F, 0.0F, 0.0F);
      l.items[0].range_bin = 4;
      l.items[0].doppler_bin = 0;
      l.items[0].bearing_ambiguous = ambiguous;
      for (const float y : {-2.0F, 2.0F, -2.8F, 2.8F}) {
        dsp::Detection& d = l.items[l.count++];
        d.range_m = std::hypot(3.0F, y);
        d.bearing_rad = std::atan2(y, 3.0F);
        d.snr_db = 20.0F;
        d.range_bin = static_cast<std::uint16_t>(std::fabs(y) < 2.5F ? 5 : 6);
        d.extent = true;
      }
      ASSERT_EQ(tr.process(l, ego, out), TrackerStatus::kOk);
    }
    if (ambiguous) {
      EXPECT_EQ(out.count, 0);
      EXPECT_EQ(tr.counters().births_on_ridge, 30U);
    } else {
      ASSERT_EQ(out.count, 1);
      EXPECT_EQ(tr.counters().births_on_ridge, 0U);
      EXPECT_EQ(out.items[0].state, TrackState::kConfirmed);
      EXPECT_NEAR(out.items[0].x_m, 3.0F, 1e-3F);
    }
  }
}

TEST(Tracker, AnAmbiguousHitMovesAStaticTrackOutsideTheBeamInRangeNotInBearing) {
  // A pole 2 m away at -45 deg (outside the antenna's beam, as a pole the
  // vehicle passes), tracked for 1 s. Then 5 frames of hits at its range but
  // at -30 deg: marked bearing_ambiguous (a cell holding it and a neighbour
  // at the same range) they leave the track's bearing within 3.5 deg (2.2);
  // unmarked they pull it more than 10 deg towards -30 (13.4).
  for (const bool ambiguous : {false, true}) {
    Tracker tr = make();
    TrackList out;
    const EgoMotion ego{0.0F, 0.0F, 0.0F, true};
    const float pole = -0.785398F;
    const float hit = -0.523599F;
    std::uint64_t t = 1'000'000U;
    for (int f = 0; f < 20; ++f, t += 50'000U)
      ASSERT_EQ(tr.process(one(t, 2.0F, pole, 0.0F), ego, out), TrackerStatus::kOk);
    ASSERT_EQ(out.count, 1);
    for (int f = 0; f < 5; ++f, t += 50'000U) {
      dsp::DetectionList l = one(t, 2.1F, hit, 0.0F);
      l.items[0].bearing_ambiguous = ambiguous;
      ASSERT_EQ(tr.process(l, ego, out), TrackerStatus::kOk);
    }
    ASSERT_EQ(out.count, 1);
    const float bearing = std::atan2(out.items[0].y_m, out.items[0].x_m);
    EXPECT_NEAR(std::hypot(out.items[0].x_m, out.items[0].y_m), 2.1F, 0.08F);  // the range is taken
    if (ambiguous) {
      EXPECT_LT(std::fabs(bearing - pole), 0.061F) << bearing - pole;
    } else {
      EXPECT_GT(bearing - pole, 0.175F) << bearing - pole;
    }
  }
}

TEST(Tracker, OnlyDetectionsAtOrAboveTheBirthSnrStartTracksWeakerOnesStillFeedThem) {
  TrackerConfig c;
  c.birth_min_snr_db = 25.0F;
  Tracker tr = make(c);
  TrackList out;
  const EgoMotion ego{0.0F, 0.0F, 0.0F, true};
  std::uint64_t t_us = 1'000'000U;
  dsp::DetectionList l = one(t_us, 5.0F, 0.0F, 0.0F);  // 20 dB
  for (int f = 0; f < 10; ++f, t_us += 50'000U) {
    l.timestamp_us = t_us;
    ASSERT_EQ(tr.process(l, ego, out), TrackerStatus::kOk);
  }
  EXPECT_EQ(out.count, 0);
  EXPECT_EQ(tr.counters().births_weak, 10U);
  l.items[0].snr_db = 25.0F;  // one strong detection starts it
  l.timestamp_us = t_us;
  t_us += 50'000U;
  ASSERT_EQ(tr.process(l, ego, out), TrackerStatus::kOk);
  ASSERT_EQ(out.count, 1);
  l.items[0].snr_db = 12.0F;  // weak ones keep it and confirm it
  for (int f = 0; f < 20; ++f, t_us += 50'000U) {
    l.timestamp_us = t_us;
    ASSERT_EQ(tr.process(l, ego, out), TrackerStatus::kOk);
  }
  ASSERT_EQ(out.count, 1);
  EXPECT_EQ(out.items[0].state, TrackState::kConfirmed);
  EXPECT_EQ(out.items[0].misses, 0U);
  EXPECT_EQ(tr.counters().births, 1U);
}

TEST(Tracker, NonFiniteAndOutOfRangeDetectionsAreRejectedAndCounted) {
  Tracker tr = make();
  TrackList out;
  dsp::DetectionList l = one(1'000'000U, 5.0F, 0.0F, 0.0F);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float bad[][4] = {{nan, 0.0F, 0.0F, 20.0F},   {5.0F, nan, 0.0F, 20.0F},    {5.0F, 0.0F, nan, 20.0F},
                          {5.0F, 0.0F, 0.0F, nan},    {-1.0F, 0.0F, 0.0F, 20.0F},  {5.0F, 2.0F, 0.0F, 20.0F},
                          {5.0F, 0.0F, 99.0F, 20.0F}, {2000.0F, 0.0F, 0.0F, 20.0F}};
  for (const auto& b : bad) {
    auto& d = l.items[l.count++];
    d.range_m = b[0];
    d.bearing_rad = b[1];
    d.radial_velocity_mps = b[2];
    d.snr_db = b[3];
  }
  EXPECT_EQ(tr.process(l, EgoMotion{}, out), TrackerStatus::kInputRejected);
  EXPECT_EQ(tr.counters().detections_rejected, 8U);
  ASSERT_EQ(out.count, 1);  // the good detection still starts a track
  EXPECT_NEAR(out.items[0].x_m, 5.0F, 1e-5F);
}

TEST(Tracker, DetectionCountAboveCapacityIsClampedAndCounted) {
  Tracker tr = make();
  TrackList out;
  dsp::DetectionList l = one(1'000'000U, 5.0F, 0.0F, 0.0F);
  l.count = 200;  // corrupt: more than the list holds
  EXPECT_EQ(tr.process(l, EgoMotion{}, out), TrackerStatus::kInputRejected);
  EXPECT_EQ(tr.counters().detection_count_invalid, 1U);
}

TEST(Tracker, ZeroAndNegativeTimeStepsAreRejectedWithTracksUnchanged) {
  Tracker tr = make();
  TrackList out;
  ASSERT_EQ(tr.process(one(2'000'000U, 5.0F, 0.0F, 0.0F), EgoMotion{}, out), TrackerStatus::kOk);
  const float x0 = out.items[0].x_m;
  EXPECT_EQ(tr.process(one(2'000'000U, 7.0F, 0.0F, 0.0F), EgoMotion{}, out), TrackerStatus::kBadTimestep);
  EXPECT_EQ(tr.process(one(1'000'000U, 7.0F, 0.0F, 0.0F), EgoMotion{}, out), TrackerStatus::kBadTimestep);
  EXPECT_EQ(tr.counters().frames_rejected_timestep, 2U);
  ASSERT_EQ(out.count, 1);
  EXPECT_EQ(out.items[0].x_m, x0);
  EXPECT_EQ(out.timestamp_us, 2'000'000U);
  EXPECT_EQ(tr.track_count(), 1);
}

TEST(Tracker, HugeTimeGapDropsTheTracksAndRestarts) {
  // The reference code's first step was 1.6e9 s (timestamps from zero): a
  // gap above max_dt_s must never be predicted over.
  Tracker tr = make();
  TrackList out;
  ASSERT_EQ(tr.process(one(1'000'000U, 5.0F, 0.0F, 0.0F), EgoMotion{}, out), TrackerStatus::kOk);
  EXPECT_EQ(tr.process(one(1'600'000'000'000'000U, 4.0F, 0.2F, 0.0F), EgoMotion{}, out), TrackerStatus::kTimeGapReset);
  EXPECT_EQ(tr.counters().time_gap_resets, 1U);
  ASSERT_EQ(out.count, 1);  // only the new detection's track
  EXPECT_NEAR(out.items[0].x_m, 4.0F * std::cos(0.2F), 1e-4F);
  EXPECT_EQ(out.items[0].age_frames, 0U);
  // The clock jumping far back (a restarted source) restarts too, instead of
  // rejecting every later frame.
  EXPECT_EQ(tr.process(one(500'000U, 6.0F, 0.0F, 0.0F), EgoMotion{}, out), TrackerStatus::kTimeGapReset);
  EXPECT_EQ(tr.process(one(550'000U, 6.0F, 0.0F, 0.0F), EgoMotion{}, out), TrackerStatus::kOk);
  EXPECT_EQ(tr.counters().time_gap_resets, 2U);
  EXPECT_EQ(tr.counters().frames_rejected_timestep, 0U);
}

TEST(Tracker, ImplausibleEgoMotionIsRejectedAndCounted) {
  Tracker tr = make();
  TrackList out;
  const EgoMotion bad{std::numeric_limits<float>::infinity(), 0.0F, 0.0F, true};
  EXPECT_EQ(tr.process(one(1'000'000U, 5.0F, 0.0F, 0.0F), bad, out), TrackerStatus::kInputRejected);
  EXPECT_EQ(tr.counters().ego_rejected, 1U);
  ASSERT_EQ(out.count, 1);
  EXPECT_FALSE(out.items[0].abs_velocity_valid);
  EXPECT_TRUE(std::isfinite(out.items[0].vx_mps));
}

TEST(Tracker, GarbageInputNeverMakesTheStateNonFinite) {
  // Random bit patterns as detections, random time steps (some zero,
  // negative, huge) and random ego motion, 400 frames, both models.
  for (const MotionModel model : {MotionModel::kConstantVelocity, MotionModel::kConstantAcceleration}) {
    TrackerConfig c;
    c.motion_model = model;
    Tracker tr = make(c);
    std::mt19937 rng(99);
    std::uniform_int_distribution<std::uint32_t> bits;
    std::uniform_real_distribution<float> u(-1.0F, 1.0F);
    TrackList out;
    std::uint64_t t_us = 1'000'000U;
    for (int f = 0; f < 400; ++f) {
      dsp::DetectionList l{};
      l.count = static_cast<std::uint8_t>(bits(rng) % (kMaxDetections + 1));
      for (std::size_t j = 0; j < l.count; ++j) {
        auto& d = l.items[j];
        if (bits(rng) % 2 == 0) {  // plausible values
          d.range_m = 6.0F + 6.0F * u(rng);
          d.bearing_rad = 1.2F * u(rng);
          d.radial_velocity_mps = 5.0F * u(rng);
          d.snr_db = 10.0F + 20.0F * u(rng);
        } else {  // any float, NaN and infinities included
          const std::uint32_t w[4] = {bits(rng), bits(rng), bits(rng), bits(rng)};
          std::memcpy(&d.range_m, &w[0], 4);
          std::memcpy(&d.bearing_rad, &w[1], 4);
          std::memcpy(&d.radial_velocity_mps, &w[2], 4);
          std::memcpy(&d.snr_db, &w[3], 4);
        }
      }
      const std::uint32_t step = bits(rng) % 10;
      t_us = step == 0 ? t_us : (step == 1 ? t_us - 1000U : (step == 2 ? t_us + 5'000'000U : t_us + 50'000U));
      l.timestamp_us = t_us;
      const EgoMotion ego{3.0F * u(rng), 3.0F * u(rng),
                          (bits(rng) % 50 == 0) ? std::numeric_limits<float>::quiet_NaN() : u(rng), bits(rng) % 4 != 0};
      (void)tr.process(l, ego, out);
      ASSERT_LE(out.count, kMaxTracks);
      for (std::uint8_t i = 0; i < tr.track_count(); ++i) {
        ASSERT_TRUE(tr.slot(i).x.allFinite()) << f;
        ASSERT_TRUE(tr.slot(i).P.allFinite()) << f;
      }
      for (std::uint8_t i = 0; i < out.count; ++i) {
        const Track& t = out.items[i];
        ASSERT_TRUE(std::isfinite(t.x_m) && std::isfinite(t.y_m) && std::isfinite(t.vx_mps) &&
                    std::isfinite(t.vy_mps) && std::isfinite(t.vx_abs_mps) && std::isfinite(t.pos_cov_m2[0][0]) &&
                    std::isfinite(t.vel_cov_m2ps2[1][1]))
            << f;
      }
    }
    EXPECT_GT(tr.counters().detections_rejected, 1000U);
    EXPECT_GT(tr.counters().births, 100U);  // the plausible half really made tracks
  }
}

TEST(Tracker, MoreObjectsThanTrackSlotsCountsTheOverflow) {
  // 32 well separated objects in one frame: 16 tracks, 16 births refused.
  Tracker tr = make();
  TrackList out;
  dsp::DetectionList l{};
  l.timestamp_us = 1'000'000U;
  for (std::size_t j = 0; j < kMaxDetections; ++j) {
    auto& d = l.items[l.count++];
    d.range_m = 1.0F + 0.35F * static_cast<float>(j);
    d.bearing_rad = (j % 2 == 0 ? 0.5F : -0.5F);
    d.radial_velocity_mps = 0.0F;
    d.snr_db = 20.0F;
  }
  EXPECT_EQ(tr.process(l, EgoMotion{}, out), TrackerStatus::kOk);
  EXPECT_EQ(out.count, kMaxTracks);
  EXPECT_EQ(tr.counters().births, kMaxTracks);
  EXPECT_EQ(tr.counters().births_dropped_full, kMaxDetections - kMaxTracks);
  // Ids are distinct.
  std::set<int> ids;
  for (std::uint8_t i = 0; i < out.count; ++i) ids.insert(out.items[i].id);
  EXPECT_EQ(ids.size(), kMaxTracks);
}

TEST(Tracker, IdsAreNotReusedAfterADeath) {
  Tracker tr = make();
  TrackList out;
  std::uint64_t t = 1'000'000U;
  ASSERT_EQ(tr.process(one(t, 5.0F, 0.0F, 0.0F), EgoMotion{}, out), TrackerStatus::kOk);
  const int first = out.items[0].id;
  // No detections: the tentative track's covariance grows until it dies.
  dsp::DetectionList empty{};
  for (int f = 0; f < 40 && tr.track_count() > 0; ++f) {
    t += 50'000U;
    empty.timestamp_us = t;
    ASSERT_EQ(tr.process(empty, EgoMotion{}, out), TrackerStatus::kOk);
  }
  ASSERT_EQ(tr.track_count(), 0);
  EXPECT_EQ(tr.counters().deaths_covariance, 1U);
  t += 50'000U;
  ASSERT_EQ(tr.process(one(t, 5.0F, 0.0F, 0.0F), EgoMotion{}, out), TrackerStatus::kOk);
  EXPECT_NE(out.items[0].id, first);
}

TEST(Tracker, TrackLeavingTheFieldOfViewDies) {
  // A confirmed track on an object that walks out to the side at 2 m/s
  // (default: no coasting outside the view).
  Tracker tr = make();
  TrackList out;
  std::uint64_t t = 1'000'000U;
  double y = 0.0;
  bool confirmed = false;
  for (int f = 0; f < 200 && tr.counters().deaths_fov == 0; ++f) {
    const double r = std::hypot(3.0, y), b = std::atan2(y, 3.0);
    const float vr = static_cast<float>(2.0 * y / r);
    dsp::DetectionList l = one(t, static_cast<float>(r), static_cast<float>(b), vr);
    if (std::fabs(b) > 1.134) l.count = 0;  // outside the radar's view: no detection
    ASSERT_EQ(tr.process(l, EgoMotion{0.0F, 0.0F, 0.0F, true}, out), TrackerStatus::kOk);
    for (std::uint8_t i = 0; i < out.count; ++i) confirmed = confirmed || out.items[i].state == TrackState::kConfirmed;
    y += 0.1;
    t += 50'000U;
  }
  EXPECT_TRUE(confirmed);
  EXPECT_EQ(tr.counters().deaths_fov, 1U);
  EXPECT_EQ(tr.track_count(), 0);
}

TEST(Tracker, CoastingConfirmedTrackPassingOutOfTheViewIsPredictedWithTheEgoMotionThenDies) {
  // The vehicle flies at 1 m/s past a static pole 0.8 m to its left (noise-
  // free radar). Body frame: the pole is at (3 - t, 0.8); it leaves the 65
  // degree view at x = 0.8 / tan(65 deg) = 0.37 m. Outside, no detections:
  // the track goes on following the kinematics until its covariance grows
  // past delete_pos_sigma_m.
  TrackerConfig c{};
  c.coast_outside_fov = true;
  Tracker tr = make(c);
  TrackList out;
  const EgoMotion ego{1.0F, 0.0F, 0.0F, true};
  const float fov = TrackerConfig{}.fov_half_angle_rad;
  const float x_exit = 0.8F / std::tan(fov);
  bool was_confirmed = false;
  int frames_outside = 0;
  int frames_kept_outside = 0;
  for (int f = 0; f < 200; ++f) {
    const float t = 0.05F * static_cast<float>(f);
    const float x = 3.0F - t;
    const float r = std::hypot(x, 0.8F);
    const float b = std::atan2(0.8F, x);
    dsp::DetectionList l = one(1'000'000U + static_cast<std::uint64_t>(f) * 50'000U, r, b, -x / r);
    const bool outside = std::fabs(b) > fov;
    if (outside) l.count = 0;
    ASSERT_EQ(tr.process(l, ego, out), TrackerStatus::kOk);
    if (!outside) {
      if (out.count == 1 && out.items[0].state == TrackState::kConfirmed) was_confirmed = true;
      continue;
    }
    ++frames_outside;
    if (out.count == 0) break;
    ++frames_kept_outside;
    EXPECT_LT(out.items[0].x_m, x_exit + 0.05F);
    EXPECT_NEAR(out.items[0].x_m, x, 0.05F) << "frame " << f;
    EXPECT_NEAR(out.items[0].y_m, 0.8F, 0.05F) << "frame " << f;
  }
  ASSERT_TRUE(was_confirmed);
  EXPECT_GE(frames_kept_outside, 10);   // at least 0.5 s: the pole is beside the vehicle
  EXPECT_LT(frames_kept_outside, 100);  // and it does not live forever
  EXPECT_EQ(frames_kept_outside + 1, frames_outside);
  EXPECT_EQ(tr.counters().deaths_fov, 0U);
  EXPECT_EQ(tr.counters().deaths_covariance, 1U);
  EXPECT_GE(tr.counters().coasting_outside_fov, static_cast<std::uint32_t>(frames_kept_outside));
}

// --- Movers (Doppler over ground) -------------------------------------------

TEST(Tracker, AWalkerOnACollisionCourseFromBeyondTheViewIsTrackedThereAStaticPoleThereIsNot) {
  // The vehicle flies along x at 0.5 m/s (ego known). A walker closes in at
  // 1.2 m/s relative on a collision course from -78 deg: its bearing stays at
  // -78 deg, beyond the 65 degree view, until it is beside the vehicle (the
  // people set's late walkers). Its radial velocity over ground, -1.2 + 0.5
  // cos 78 deg = -1.10 m/s, is a mover's (its velocity across the line of
  // sight starts at 0 over ground and converges in 0.5 s). A static pole at
  // +78 deg, 5 m, has a radial velocity over ground of 0: no track out there.
  // Noise-free.
  Tracker tr = make();
  TrackList out;
  const EgoMotion ego{0.5F, 0.0F, 0.0F, true};
  const float bw = -78.0F * 0.0174533F;
  const float cw = std::cos(bw), sw = std::sin(bw);
  const float px0 = 5.0F * std::cos(-bw), py = 5.0F * std::sin(-bw);
  int first_confirmed = -1;
  for (int f = 0; f < 40; ++f) {
    const float t = 0.05F * static_cast<float>(f);
    dsp::DetectionList l = one(1'000'000U + static_cast<std::uint64_t>(f) * 50'000U, 4.0F - 1.2F * t, bw, -1.2F);
    const float px = px0 - 0.5F * t;
    const float rp = std::hypot(px, py);
    l.items[1] = l.items[0];
    l.items[1].range_m = rp;
    l.items[1].bearing_rad = std::atan2(py, px);
    l.items[1].radial_velocity_mps = -0.5F * px / rp;
    l.count = 2;
    ASSERT_EQ(tr.process(l, ego, out), TrackerStatus::kOk);
    for (std::uint8_t i = 0; i < out.count; ++i) {
      const Track& k = out.items[i];
      ASSERT_LT(k.y_m, 0.0F) << "a track on the static pole beyond the view, frame " << f;
      if (k.state != TrackState::kConfirmed) continue;
      if (first_confirmed < 0) first_confirmed = f;
      const float r = 4.0F - 1.2F * t;
      EXPECT_NEAR(k.x_m, r * cw, 0.1F) << "frame " << f;
      EXPECT_NEAR(k.y_m, r * sw, 0.1F) << "frame " << f;
      // Over ground: v_ego + the relative velocity -1.2 u.
      if (f < 10) continue;
      EXPECT_NEAR(k.vx_abs_mps, 0.5F - 1.2F * cw, 0.3F) << "frame " << f;
      EXPECT_NEAR(k.vy_abs_mps, -1.2F * sw, 0.3F) << "frame " << f;
    }
  }
  std::printf("walker at -78 deg: confirmed at frame %d; %u wide births\n", first_confirmed,
              tr.counters().births_mover_wide);
  ASSERT_GE(first_confirmed, 0) << "the walker beyond the view was never tracked";
  EXPECT_LE(first_confirmed, 10);  // within 0.5 s, 3.4 m away
  EXPECT_EQ(tr.counters().births_mover_wide, 1U);
}

// The vehicle flies along x at 0.5 m/s (noise-free). A return first at 2.5 m
// and 50 deg, of a walker crossing at walker_vy_mps over ground (0: a static
// pole): the frame its track is first confirmed with c, -1 if not in 2 s.
int frames_to_confirm(const TrackerConfig& c, float walker_vy_mps) {
  const EgoMotion ego{0.5F, 0.0F, 0.0F, true};
  Tracker tr = make(c);
  TrackList out;
  const float b0 = 50.0F * 0.0174533F;
  float x = 2.5F * std::cos(b0), y = 2.5F * std::sin(b0);
  for (int f = 0; f < 40; ++f) {
    const float r = std::hypot(x, y);
    const float vr = (-0.5F * x + walker_vy_mps * y) / r;  // relative velocity (-0.5, vy), radially
    EXPECT_EQ(tr.process(one(1'000'000U + static_cast<std::uint64_t>(f) * 50'000U, r, std::atan2(y, x), vr), ego, out),
              TrackerStatus::kOk);
    if (out.count == 1 && out.items[0].state == TrackState::kConfirmed) return f;
    x -= 0.5F * 0.05F;
    y += walker_vy_mps * 0.05F;
  }
  return -1;
}

TEST(Tracker, AReturnWithAMoversDopplerIsConfirmedSoonerThanAStaticOneAtTheSamePlace) {
  // The vehicle flies along x at 0.5 m/s. At 2.5 m and 50 deg: once a walker
  // crossing to the right at 1 m/s over ground (radial velocity over ground
  // -0.77 m/s), once a static pole (0). Noise-free, the same geometry for
  // both in the first frames: only the Doppler differs. The walker's track is
  // confirmed after mover_confirm_hits detections at mover_confirm_cov_ratio,
  // the pole's no sooner than before (confirm_cov_ratio).
  TrackerConfig c{};
  c.mover_confirm_cov_ratio = 0.6F;  // the default
  // The own velocity is valid from the first frame here: its settling
  // (tracker.mover_confirm_ego_frames) has its own tests below.
  c.mover_confirm_ego_frames = 0;
  const int walker = frames_to_confirm(c, -1.0F);
  const int pole = frames_to_confirm(c, 0.0F);
  std::printf("confirmed at frame: walker %d, static pole %d\n", walker, pole);
  ASSERT_GE(walker, 0);
  ASSERT_GE(pole, 0);
  EXPECT_EQ(walker, TrackerConfig{}.mover_confirm_hits - 1);  // the birth and two updates
  EXPECT_GE(pole, walker + 3);
}

TEST(Tracker, TheMoversEarlyConfirmationCountsOnlyHitsAtItsOwnRadialSpeed) {
  // The geometry of the test above (vehicle along x at 0.5 m/s, the return at
  // 2.5 m and 50 deg, noise-free), mover_confirm_cov_ratio 0.6 on. A walker
  // crossing at 1 m/s closes at 1 x sin(50 deg) = 0.77 m/s over ground, one
  // at 0.65 m/s at 0.50 m/s: both movers (tracker.mover_min_radial_speed_mps
  // 0.4). With tracker.mover_confirm_min_radial_speed_mps 0.6 only the fast
  // one is confirmed early (the birth and two updates); the slow one's
  // confirmation waits like a static pole's, at confirm_cov_ratio. With the
  // key at 0 (every mover hit) both are confirmed early.
  const auto confirm_at = [](float walker_vy_mps, float confirm_min_mps) {
    TrackerConfig c{};
    c.mover_confirm_cov_ratio = 0.6F;
    c.mover_confirm_min_radial_speed_mps = confirm_min_mps;
    c.mover_confirm_ego_frames = 0;  // the own velocity valid from the first frame
    return frames_to_confirm(c, walker_vy_mps);
  };
  const int early = TrackerConfig{}.mover_confirm_hits - 1;
  const int pole = confirm_at(0.0F, 0.6F);
  const int fast = confirm_at(-1.0F, 0.6F);
  const int slow = confirm_at(-0.65F, 0.6F);
  const int slow_every_hit = confirm_at(-0.65F, 0.0F);
  std::printf("confirmed at frame: pole %d, 0.77 m/s walker %d, 0.50 m/s walker %d (key 0: %d)\n", pole, fast, slow,
              slow_every_hit);
  ASSERT_GE(pole, early + 3);
  EXPECT_EQ(fast, early);
  EXPECT_EQ(slow_every_hit, early);
  EXPECT_GE(slow, early + 3);
}

// The early confirmation's configuration (tracker.mover_confirm_cov_ratio 0.6,
// tracker.mover_confirm_min_radial_speed_mps 0.6) with
// tracker.mover_confirm_ego_frames ego_frames.
TrackerConfig early_confirmation(std::uint8_t ego_frames) {
  TrackerConfig c{};
  c.mover_confirm_cov_ratio = 0.6F;
  c.mover_confirm_min_radial_speed_mps = 0.6F;
  c.mover_confirm_ego_frames = ego_frames;
  return c;
}

// The closed loop's stream start (doorway seed 7, trials 9 and 42): the
// vehicle starts from rest toward a wall 3.7 m ahead, the pilot's 1.2 m/s
// set-point through the FC's velocity lag (tau 0.4 s): v(t) = 1.2 (1 -
// exp(-t / 0.4)), as the simulator's trials start. The wall's nearest point
// returns straight ahead (noise-free, radial velocity -v). For the first 10
// frames the own velocity is unknown; then our stream starts and the command
// model's lag starts from 0 toward the same 1.2 m/s, claimed at OwnMotion's 0.3
// m/s sigma: 1.2 (1 - 0.875^(n+1)) in the n-th frame of the stream (0.875 = 1 -
// 50 ms / 0.4 s). The wall's counters over 40 frames (2 s): confirmations and
// of them the mover rule's.
struct StreamStartWall {
  std::uint32_t confirmations = 0;
  std::uint32_t confirmations_mover = 0;
};
StreamStartWall stream_start_wall(const TrackerConfig& c) {
  Tracker tr = make(c);
  TrackList out;
  constexpr float kSetpoint = 1.2F;
  constexpr float kTau = 0.4F;
  float lag = 1.0F;
  for (int f = 0; f < 40; ++f) {
    const float t = 0.05F * static_cast<float>(f + 1);
    const float v = kSetpoint * (1.0F - std::exp(-t / kTau));
    const float range = 3.7F - kSetpoint * (t - kTau * (1.0F - std::exp(-t / kTau)));
    EgoMotion ego{};
    if (f >= 10) {
      lag *= 0.875F;
      ego = EgoMotion{kSetpoint * (1.0F - lag), 0.0F, 0.0F, true, 0.3F};
    }
    EXPECT_EQ(tr.process(one(1'000'000U + static_cast<std::uint64_t>(f) * 50'000U, range, 0.0F, -v), ego, out),
              TrackerStatus::kOk);
  }
  return {tr.counters().confirmations, tr.counters().confirmations_mover};
}

TEST(Tracker, AWallAheadAtTheStreamsStartIsNoMoverWhileTheOwnVelocityHasJustStarted) {
  // The wall above: in the stream's third frame the model's own velocity is
  // 0.40 m/s against the true 0.96, so the wall closes at 0.57 m/s over ground
  // (its track's filtered estimate 0.64 m/s, beyond 1.5 sigma of the claimed
  // noise): three mover hits in a row at 0.6 m/s or more. With
  // tracker.mover_confirm_ego_frames 0 (the early confirmation as it was) its
  // track is confirmed there as a mover's (as in the closed loop: 0.66 m/s);
  // with 5 the hits of the stream's first 4 frames do not count, and by the
  // fifth the lag is at 0.58 m/s against 1.02 (the wall at 0.43 m/s over
  // ground, under 0.6). The wall's track is confirmed either way, a frame
  // later as a static object's.
  const StreamStartWall old_rule = stream_start_wall(early_confirmation(0));
  const StreamStartWall settled = stream_start_wall(early_confirmation(5));
  std::printf("wall at the stream's start: %u/%u confirmations by the mover rule (ego frames 0), %u/%u (5)\n",
              old_rule.confirmations_mover, old_rule.confirmations, settled.confirmations_mover, settled.confirmations);
  EXPECT_EQ(old_rule.confirmations_mover, 1U);  // the case this guards against
  EXPECT_EQ(settled.confirmations, 1U);
  EXPECT_EQ(settled.confirmations_mover, 0U);
}

// The vehicle flies along x at 0.5 m/s with a settled own velocity: 20 quiet
// frames, then one noise-free return per frame of a reflector first at
// range0_m and bearing0_deg moving along y at vy_mps over ground. The frame
// (from the first return, 0) at which its track is confirmed; -1: never in 40.
int frames_to_confirm(const TrackerConfig& c, float range0_m, float bearing0_deg, float vy_mps) {
  const EgoMotion ego{0.5F, 0.0F, 0.0F, true};
  Tracker tr = make(c);
  TrackList out;
  constexpr int kQuiet = 20;
  const float b0 = bearing0_deg * 0.0174533F;
  float x = range0_m * std::cos(b0), y = range0_m * std::sin(b0);
  for (int f = 0; f < kQuiet + 40; ++f) {
    const std::uint64_t t_us = 1'000'000U + static_cast<std::uint64_t>(f) * 50'000U;
    if (f < kQuiet) {
      dsp::DetectionList none{};
      none.timestamp_us = t_us;
      EXPECT_EQ(tr.process(none, ego, out), TrackerStatus::kOk);
      continue;
    }
    const float r = std::hypot(x, y);
    const float vr = (-0.5F * x + vy_mps * y) / r;
    EXPECT_EQ(tr.process(one(t_us, r, std::atan2(y, x), vr), ego, out), TrackerStatus::kOk);
    if (out.count == 1 && out.items[0].state == TrackState::kConfirmed) return f - kQuiet;
    x -= 0.5F * 0.05F;
    y += vy_mps * 0.05F;
  }
  return -1;
}

TEST(Tracker, AWalkerCrossingAt1MpsIsStillConfirmedEarlyOnceTheOwnVelocityHasSettled) {
  // The vehicle flies along x at 0.5 m/s with a valid own velocity (noise-free)
  // for 20 frames, seeing nothing. Then a walker crossing to the right at 1
  // m/s over ground is seen first at 2.5 m and 50 deg (radial velocity over
  // ground -0.77 m/s): with tracker.mover_confirm_ego_frames 5 its track is
  // confirmed by the birth and two updates (mover_confirm_hits), as without the
  // key; a static pole at the same place is confirmed at least 3 frames later.
  const auto confirm_at = [](std::uint8_t ego_frames, float walker_vy_mps) {
    return frames_to_confirm(early_confirmation(ego_frames), 2.5F, 50.0F, walker_vy_mps);
  };
  const int walker = confirm_at(5, -1.0F);
  const int walker_key_off = confirm_at(0, -1.0F);
  const int pole = confirm_at(5, 0.0F);
  std::printf("confirmed at the walker's frame: %d (ego frames 0: %d), static pole %d\n", walker, walker_key_off, pole);
  ASSERT_GE(walker, 0);
  ASSERT_GE(pole, 0);
  EXPECT_EQ(walker, TrackerConfig{}.mover_confirm_hits - 1);
  EXPECT_EQ(walker, walker_key_off);
  EXPECT_GE(pole, walker + 3);
}

TEST(Tracker, AMoversReturnNearerThanTheEarlyConfirmationsRangeWaitsForTheStaticRule) {
  // The vehicle flies along x at 0.5 m/s with a settled own velocity (20
  // quiet frames). A return first at 0.8 m and 40 deg moving away sideways at
  // 1.2 m/s over ground (along +y; radial velocity over ground 1.2 sin(40 deg) =
  // 0.77 m/s), noise-free: the closed loop's near-range returns (0.2 to 1.2 m,
  // 0.7 to 1.8 m/s over ground, no walker in the set) look like this. With
  // tracker.mover_confirm_min_range_m 0 it is confirmed by the birth and two
  // updates; with 1 m (the default) when the early confirmation's ratio is
  // off as well (mover_confirm_cov_ratio = confirm_cov_ratio), later.
  const auto confirm_at = [](float min_range_m, bool early_ratio) {
    TrackerConfig c = early_confirmation(5);
    c.mover_confirm_min_range_m = min_range_m;
    if (!early_ratio) c.mover_confirm_cov_ratio = c.confirm_cov_ratio;
    return frames_to_confirm(c, 0.8F, 40.0F, 1.2F);
  };
  const int off = confirm_at(0.0F, true);
  const int gated = confirm_at(TrackerConfig{}.mover_confirm_min_range_m, true);
  const int static_rule = confirm_at(0.0F, false);
  std::printf("near mover's return confirmed at frame %d (min range 0), %d (default), %d (static rule)\n", off, gated,
              static_rule);
  EXPECT_EQ(off, TrackerConfig{}.mover_confirm_hits - 1);
  EXPECT_EQ(gated, static_rule);
  EXPECT_GT(gated, off);
}

TEST(Tracker, InvalidConfigurationIsRefusedAndProcessReportsIt) {
  Tracker tr;
  TrackList out;
  EXPECT_EQ(tr.process(one(1U, 5.0F, 0.0F, 0.0F), EgoMotion{}, out), TrackerStatus::kNotInitialised);
  TrackerConfig c;
  c.detection_probability = 1.0F;  // log(0)
  EXPECT_EQ(tr.init(c), TrackerStatus::kInvalidConfig);
  c = {};
  c.max_range_m = c.min_range_m;
  EXPECT_EQ(tr.init(c), TrackerStatus::kInvalidConfig);
  c = {};
  c.range_sigma_m = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(tr.init(c), TrackerStatus::kInvalidConfig);
  EXPECT_EQ(tr.process(one(1U, 5.0F, 0.0F, 0.0F), EgoMotion{}, out), TrackerStatus::kNotInitialised);
  EXPECT_EQ(tr.init({}), TrackerStatus::kOk);
}

TEST(Tracker, ConstantAccelerationModelTracksAnAcceleratingTarget) {
  // A target accelerating at 0.8 m/s^2 across the view: the CA model follows
  // it, the CV model lags measurably more.
  auto run_model = [](MotionModel m) {
    TrackerConfig c;
    c.motion_model = m;
    Tracker tr = make(c);
    TrackList out;
    double sum = 0.0;
    int n = 0;
    for (int f = 0; f < 80; ++f) {
      const double t = f * 0.05;
      const double x = 7.0 - 0.5 * 0.8 * t * t, vx = -0.8 * t;  // body frame, hovering vehicle
      const double y = 1.0;
      dsp::DetectionList l =
          one(1'000'000U + static_cast<std::uint64_t>(f) * 50'000U, static_cast<float>(std::hypot(x, y)),
              static_cast<float>(std::atan2(y, x)), static_cast<float>(vx * x / std::hypot(x, y)));
      EXPECT_EQ(tr.process(l, EgoMotion{0.0F, 0.0F, 0.0F, true}, out), TrackerStatus::kOk);
      if (f >= 40 && out.count == 1) {
        sum += std::fabs(static_cast<double>(out.items[0].vx_abs_mps) - vx);
        ++n;
      }
    }
    EXPECT_EQ(n, 40);
    return sum / n;
  };
  const double ca = run_model(MotionModel::kConstantAcceleration);
  const double cv = run_model(MotionModel::kConstantVelocity);
  std::printf("velocity error on 0.8 m/s^2: CA %.3f m/s, CV %.3f m/s\n", ca, cv);
  EXPECT_LT(ca, 0.1);
  EXPECT_LT(ca, cv);
}

}  // namespace
}  // namespace radavoid::tracking
