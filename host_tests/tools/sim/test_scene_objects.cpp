// Scene objects: extended poles, walking people, walls, the floor, the trajectory.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "sim_test_support.hpp"

namespace radavoid::sim::test {
namespace {

const hal::RadarConfig kRadar{};
const double kSlope = 200e6 / 300e-6;
const double kFs = 213333.0;
const double kPrt = 500e-6;
const double kLambda0 = kC / 24.025e9;
const double kLambdaCenter = kC / 24.125e9;

/// Range of the strongest component of chirp k of RX1, by a finely sampled DFT.
double peak_range_m(const ComplexFrame& f, std::size_t k) {
  double best_p = -1.0;
  double best_f = 0.0;
  for (double freq = 0.0; freq < 0.45 * kFs; freq += 20.0) {
    const double p = std::norm(tone_phasor(f, 0, k, freq, kFs));
    if (p > best_p) {
      best_p = p;
      best_f = freq;
    }
  }
  return best_f * kC / (2.0 * kSlope);
}

TEST(Pole, ScatteringPointsLieOnTheVisibleSurface) {
  IfSynthesizer synth;
  ASSERT_EQ(synth.configure(kRadar, clean_params(), 1), SimStatus::kOk);
  Scene scene;
  scene.poles.push_back({4.0, 1.0, 0.25, 2.0, 1.0, 0.0, 0.0});
  std::vector<Scatterer> points;
  const Vec3 radar{0.0, 0.0, 1.0};
  synth.point_scatterers(scene, 0.0, radar, points);
  ASSERT_EQ(points.size(),
            std::size_t{1 + clean_params().pole_points_around * clean_params().pole_points_up});  // glint + diffuse
  const Vec3 centre{4.0, 1.0, 0.0};
  const Vec3 to_radar{radar.x - centre.x, radar.y - centre.y, 0.0};
  double nearest = 1e9;
  double rcs_sum = 0.0;
  for (const auto& p : points) {
    const Vec3 r{p.position_m.x - centre.x, p.position_m.y - centre.y, 0.0};
    EXPECT_NEAR(norm(r), 0.25, 1e-9);  // on the cylinder
    EXPECT_GT(dot(r, to_radar), 0.0);  // on the side facing the radar
    EXPECT_GE(p.position_m.z, 0.0);
    EXPECT_LE(p.position_m.z, 2.0);
    nearest = std::min(nearest, std::hypot(p.position_m.x - radar.x, p.position_m.y - radar.y));
    rcs_sum += p.rcs_m2;
  }
  EXPECT_NEAR(nearest, std::hypot(4.0, 1.0) - 0.25, 1e-9);  // the front of the pole, not its axis
  EXPECT_NEAR(rcs_sum, 1.0, 1e-9);
  // the glint: nearest point, at the radar's height, with the specular share
  EXPECT_NEAR(std::hypot(points[0].position_m.x, points[0].position_m.y), std::hypot(4.0, 1.0) - 0.25, 1e-9);
  EXPECT_NEAR(points[0].position_m.z, radar.z, 1e-12);
  EXPECT_NEAR(points[0].rcs_m2, 1.0 - clean_params().pole_diffuse_fraction, 1e-12);
}

TEST(Pole, EchoComesFromTheFrontSurfaceNotTheAxis) {
  Scene scene;
  scene.poles.push_back({4.0, 0.0, 0.4, 2.0, 5.0, 0.0, 0.0});
  const auto f = decode(kRadar, frame_of(scene, clean_params()));
  const double r = peak_range_m(f, 0);
  EXPECT_LT(std::abs(r - (4.0 - 0.4)), std::abs(r - 4.0));
  EXPECT_NEAR(r, 4.0 - 0.4, 0.1);
}

TEST(Pole, MovingPoleHasTheDopplerOfItsVelocity) {
  Scene scene;
  const double v_mps = -0.8;  // toward the radar along x
  scene.poles.push_back({5.0, 0.0, 0.25, 2.0, 5.0, v_mps, 0.0});
  const auto f = decode(kRadar, frame_of(scene, clean_params()));
  const double freq = 2.0 * 4.75 * kSlope / kC;
  std::complex<double> acc{};
  for (std::size_t k = 0; k + 1 < f.chirps; ++k) {
    acc += tone_phasor(f, 0, k + 1, freq, kFs) * std::conj(tone_phasor(f, 0, k, freq, kFs));
  }
  const double expected = 4.0 * kPi * v_mps * kPrt / kLambda0;
  EXPECT_NEAR(std::arg(acc), expected, 0.02 * std::abs(expected));
}

TEST(Person, LimbsSwingAsPendulumsAtTheStrideFrequency) {
  const SimParams params = clean_params();
  IfSynthesizer synth;
  ASSERT_EQ(synth.configure(kRadar, params, 1), SimStatus::kOk);
  Scene scene;
  const double v_mps = params.person.nominal_speed_mps;
  scene.people.push_back({3.0, 0.0, v_mps, 0.0, 0.0});
  std::vector<Scatterer> pts;
  synth.point_scatterers(scene, 0.0, {0.0, 0.0, 1.0}, pts);  // gait phase 0: limbs vertical, swinging fastest
  ASSERT_EQ(pts.size(), 6U);                                 // torso, head, two arms, two legs
  EXPECT_NEAR(pts[0].velocity_mps.x, v_mps, 1e-12);          // the torso walks
  const double omega = 2.0 * kPi * params.person.stride_frequency_hz;
  const double leg_tip_speed = 0.28 * params.person.height_m * params.person.leg_swing_deg * kDeg * omega;
  const double arm_tip_speed = 0.30 * params.person.height_m * params.person.arm_swing_deg * kDeg * omega;
  std::vector<double> vx;
  for (std::size_t i = 2; i < 6; ++i) vx.push_back(pts[i].velocity_mps.x);
  std::sort(vx.begin(), vx.end());
  EXPECT_NEAR(vx.front(), v_mps - std::max(leg_tip_speed, arm_tip_speed), 1e-9);
  EXPECT_NEAR(vx.back(), v_mps + std::max(leg_tip_speed, arm_tip_speed), 1e-9);
  // half a gait cycle later the limbs have swapped
  std::vector<Scatterer> later;
  synth.point_scatterers(scene, 0.5 / params.person.stride_frequency_hz, {0.0, 0.0, 1.0}, later);
  EXPECT_NEAR(later[4].velocity_mps.x - v_mps, -(pts[4].velocity_mps.x - v_mps), 1e-9);
  // a standing person does not swing
  Scene standing;
  standing.people.push_back({3.0, 0.0, 0.0, 0.0, 0.0});
  synth.point_scatterers(standing, 0.3, {0.0, 0.0, 1.0}, pts);
  for (const auto& p : pts) EXPECT_EQ(norm(p.velocity_mps), 0.0);
}

/// Fraction of the slow-time energy at range `r_m` outside the strongest Doppler bin and its neighbours.
double doppler_spread(const ComplexFrame& f, double r_m) {
  const double freq = 2.0 * r_m * kSlope / kC;
  if (f.chirps < 3) return 0.0;
  std::vector<std::complex<double>> slow(f.chirps);
  for (std::size_t k = 0; k < f.chirps; ++k) slow[k] = tone_phasor(f, 0, k, freq, kFs);
  std::array<double, kMaxChirpsPerFrame> spec{};
  double total = 0.0;
  for (std::size_t b = 0; b < f.chirps; ++b) {
    std::complex<double> acc{};
    for (std::size_t k = 0; k < f.chirps; ++k) {
      acc += slow[k] * std::polar(1.0, -2.0 * kPi * static_cast<double>(b * k) / static_cast<double>(f.chirps));
    }
    spec[b] = std::norm(acc);
    total += spec[b];
  }
  const auto peak = static_cast<std::size_t>(
      std::max_element(spec.begin(), spec.begin() + static_cast<std::ptrdiff_t>(f.chirps)) - spec.begin());
  const std::size_t n = f.chirps;
  const double main = spec[peak] + spec[(peak + 1) % n] + spec[(peak + n - 1) % n];
  return (total - main) / total;
}

TEST(Person, LimbMotionSpreadsTheDoppler) {
  // Walking toward the radar; compared with a torso-only walker (limb RCS zero).
  Scene scene;
  scene.people.push_back({4.0, 0.0, -1.4, 0.0, 0.0});
  SimParams with_limbs = clean_params();
  with_limbs.person.torso_rcs_m2 = 0.3;
  SimParams torso_only = with_limbs;
  torso_only.person.arm_rcs_m2 = 0.0;
  torso_only.person.leg_rcs_m2 = 0.0;
  torso_only.person.head_rcs_m2 = 0.0;
  const double spread_limbs = doppler_spread(decode(kRadar, frame_of(scene, with_limbs)), 4.0);
  const double spread_torso = doppler_spread(decode(kRadar, frame_of(scene, torso_only)), 4.0);
  EXPECT_GT(spread_limbs, 2.0 * spread_torso);
  EXPECT_GT(spread_limbs, 0.05);
}

TEST(Wall, SpecularReturnIsTheMirrorImageOfTheRadar) {
  SimParams p = clean_params();
  p.clutter.wall_gamma_db = -300.0;  // only the specular part
  Scene scene;
  const double d_m = 3.0;
  const double gamma = 0.5;
  scene.walls.push_back({d_m, -5.0, d_m, 5.0, 2.5, gamma, 0.0, 0.0});
  hal::RadarConfig radar = kRadar;
  radar.pga_gain_code = 0;
  const auto f = decode(radar, frame_of(scene, p, radar));
  // The echo of a plane is a one-way link to the radar's image at 2 d (Friis), times |Gamma|^2.
  const double pt_w = 1e-3 * std::pow(10.0, 1.1);
  const double g = std::pow(10.0, 1.2);
  const double pr_w =
      pt_w * g * g * gamma * gamma * kLambdaCenter * kLambdaCenter / std::pow(4.0 * kPi * 2.0 * d_m, 2.0);
  const double amplitude = std::sqrt(2.0 * 50.0 * pr_w) * std::pow(10.0, 26.0 / 20.0) * 4096.0 / 3.3;
  EXPECT_NEAR(std::sqrt(mean_power(f, 0)), amplitude, 0.01 * amplitude);
  const double expected_hz = 2.0 * d_m * kSlope / kC;
  EXPECT_NEAR(tone_frequency_hz(f, 0, 3, kFs), expected_hz, 1e-3 * expected_hz);
}

TEST(Wall, DiffuseCellsAddAReturnSpreadAlongTheWall) {
  SimParams p = clean_params();
  Scene scene;
  scene.walls.push_back({3.0, -2.0, 3.0, 2.0, 2.5, 0.3, 0.0, 0.0});
  IfSynthesizer synth;
  ASSERT_EQ(synth.configure(kRadar, p, 1), SimStatus::kOk);
  std::vector<Scatterer> cells;
  synth.clutter_cells(scene, 0.0, {0.0, 0.0, 1.0}, 0.0, cells);
  const std::size_t expected =
      static_cast<std::size_t>(std::ceil(4.0 / p.clutter.wall_cell_m) * std::ceil(2.5 / p.clutter.wall_cell_m));
  ASSERT_EQ(cells.size(), expected);  // floor off: all cells are wall cells
  for (const auto& c : cells) {
    EXPECT_NEAR(c.position_m.x, 3.0, 1e-12);
    EXPECT_LE(std::abs(c.position_m.y), 2.0);
    EXPECT_GT(c.rcs_m2, 0.0);
  }
}

TEST(Floor, StaticFloorGivesIdenticalChirpsAndMovingRadarDoesNot) {
  SimParams p = clean_params();
  p.clutter.floor_enabled = true;
  p.mount.tilt_up_deg = -20.0;  // look at the floor
  hal::RadarConfig radar = kRadar;
  radar.pga_gain_code = 7;
  const auto codes = frame_of(Scene{}, p, radar);
  const std::size_t chirp = 4 * radar.samples_per_chirp;
  ASSERT_GT(mean_power(decode(radar, codes), 0), 1.0);  // the floor is seen
  for (std::size_t k = 1; k < radar.chirps_per_frame; ++k) {
    EXPECT_TRUE(std::equal(codes.begin(), codes.begin() + static_cast<std::ptrdiff_t>(chirp),
                           codes.begin() + static_cast<std::ptrdiff_t>(k * chirp)));
  }
  VehicleState moving = vehicle_at_origin();
  moving.velocity_mps = {2.0, 0.0, 0.0};
  const auto moving_codes = frame_of(Scene{}, p, radar, moving);
  EXPECT_FALSE(std::equal(moving_codes.begin(), moving_codes.begin() + static_cast<std::ptrdiff_t>(chirp),
                          moving_codes.begin() + static_cast<std::ptrdiff_t>(15 * chirp)));
}

TEST(Floor, TiltingTheBeamDownSeesMoreFloor) {
  SimParams up = clean_params();
  up.clutter.floor_enabled = true;
  up.mount.tilt_up_deg = 10.0;
  SimParams down = up;
  down.mount.tilt_up_deg = -20.0;
  hal::RadarConfig radar = kRadar;
  radar.pga_gain_code = 7;
  const double p_up = mean_power(decode(radar, frame_of(Scene{}, up, radar)), 0);
  const double p_down = mean_power(decode(radar, frame_of(Scene{}, down, radar)), 0);
  EXPECT_GT(p_down, 10.0 * p_up);
}

TEST(Floor, ClutterIsFixedPerSeed) {
  SimParams p = clean_params();
  p.clutter.floor_enabled = true;
  p.mount.tilt_up_deg = -20.0;
  hal::RadarConfig radar = kRadar;
  radar.pga_gain_code = 7;
  const auto a = frame_of(Scene{}, p, radar, vehicle_at_origin(), 5);
  const auto b = frame_of(Scene{}, p, radar, vehicle_at_origin(), 5);
  const auto c = frame_of(Scene{}, p, radar, vehicle_at_origin(), 6);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(Trajectory, FliesTheWaypointsAtConstantSpeed) {
  const Trajectory path({{0.0, 0.0, 1.0}, {4.0, 0.0, 1.0}, {4.0, 3.0, 1.0}}, 2.0);
  EXPECT_DOUBLE_EQ(path.duration_s(), 3.5);
  const VehicleState a = path.state_at(1.0);
  EXPECT_NEAR(a.position_m.x, 2.0, 1e-12);
  EXPECT_NEAR(a.velocity_mps.x, 2.0, 1e-12);
  EXPECT_NEAR(a.yaw_rad, 0.0, 1e-12);
  const VehicleState b = path.state_at(2.5);
  EXPECT_NEAR(b.position_m.x, 4.0, 1e-12);
  EXPECT_NEAR(b.position_m.y, 1.0, 1e-12);
  EXPECT_NEAR(b.velocity_mps.y, 2.0, 1e-12);
  EXPECT_NEAR(b.yaw_rad, kPi / 2.0, 1e-12);
  const VehicleState end = path.state_at(10.0);
  EXPECT_NEAR(end.position_m.y, 3.0, 1e-12);
  EXPECT_EQ(norm(end.velocity_mps), 0.0);
}

TEST(Vehicle, YawTurnsTheFieldOfView) {
  // A target straight ahead of a vehicle yawed by 90 deg lies on the arena's +y axis.
  VehicleState v = vehicle_at_origin();
  v.yaw_rad = kPi / 2.0;
  const auto ahead = decode(kRadar, frame_of(one_point({0.0, 4.0, 1.0}, 50.0), clean_params(), kRadar, v));
  const auto side = decode(kRadar, frame_of(one_point({4.0, 0.0, 1.0}, 50.0), clean_params(), kRadar, v));
  // boresight vs 90 deg off: the pattern (76 deg HPBW) makes the second much weaker
  EXPECT_GT(mean_power(ahead, 0), 30.0 * mean_power(side, 0));
}

}  // namespace
}  // namespace radavoid::sim::test

namespace radavoid::sim::test {
namespace {

TEST(Occlusion, PoleBehindAPoleIsHidden) {
  Scene front;
  front.poles.push_back({3.0, 0.0, 0.25, 2.0, 1.0, 0.0, 0.0});
  Scene both = front;
  both.poles.push_back({6.0, 0.0, 0.25, 2.0, 1.0, 0.0, 0.0});
  Scene offset = front;
  offset.poles.push_back({6.0, 1.5, 0.25, 2.0, 1.0, 0.0, 0.0});
  const SimParams p = clean_params();
  EXPECT_EQ(frame_of(both, p), frame_of(front, p));    // the rear pole's echo is entirely in the shadow
  EXPECT_NE(frame_of(offset, p), frame_of(front, p));  // out of the shadow it is seen
  SimParams no_occlusion = p;
  no_occlusion.occlusion_enabled = false;
  EXPECT_NE(frame_of(both, no_occlusion), frame_of(front, no_occlusion));
}

TEST(Occlusion, WallHidesWhatIsBehindItButNotWhatIsAboveIt) {
  SimParams p = clean_params();
  p.clutter.wall_gamma_db = -300.0;
  Scene wall;
  wall.walls.push_back({4.0, -1.0, 4.0, 1.0, 1.5, 0.3, 0.0, 0.0});
  Scene behind = wall;
  behind.points.push_back({{6.0, 0.2, 1.0}, {}, 10.0});
  Scene above = wall;
  above.points.push_back({{6.0, 0.2, 3.0}, {}, 10.0});  // line of sight crosses x = 4 m at z = 2 m > 1.5 m
  EXPECT_EQ(frame_of(behind, p), frame_of(wall, p));
  EXPECT_NE(frame_of(above, p), frame_of(wall, p));
}

TEST(Occlusion, ANearPoleShowsOnlyTheSurfaceFacingTheRadar) {
  IfSynthesizer synth;
  ASSERT_EQ(synth.configure(kRadar, clean_params(), 1), SimStatus::kOk);
  Scene scene;
  scene.poles.push_back({0.75, 0.0, 0.5, 2.0, 1.0, 0.0, 0.0});  // radar 0.25 m from the surface
  std::vector<Scatterer> pts;
  const Vec3 radar{0.0, 0.0, 1.0};
  synth.point_scatterers(scene, 0.0, radar, pts);
  ASSERT_FALSE(pts.empty());
  EXPECT_LT(pts.size(), std::size_t{1 + clean_params().pole_points_around * clean_params().pole_points_up});
  for (const auto& s : pts) {
    const Vec3 normal{s.position_m.x - 0.75, s.position_m.y, 0.0};
    const Vec3 to_radar{radar.x - s.position_m.x, radar.y - s.position_m.y, 0.0};
    EXPECT_GT(dot(normal, to_radar), 0.0);  // the surface faces the radar
  }
}

}  // namespace
}  // namespace radavoid::sim::test
