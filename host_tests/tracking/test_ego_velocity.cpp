// Radar-only ego velocity: static detections obey
// v_r = -(v_x cos(theta) + v_y sin(theta)); moving objects are outliers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "tracking/ego_velocity.hpp"

namespace radavoid::tracking {
namespace {

struct Scene {
  dsp::DetectionList list{};
  void add(float range_m, float bearing_rad, float vr_mps) {
    auto& d = list.items[list.count++];
    d.range_m = range_m;
    d.bearing_rad = bearing_rad;
    d.radial_velocity_mps = vr_mps;
    d.snr_db = 20.0F;
  }
};

float static_vr(float vx, float vy, float bearing) {
  return -(vx * std::cos(bearing) + vy * std::sin(bearing));
}

EgoVelocityEstimator make() {
  EgoVelocityEstimator e;
  EXPECT_EQ(e.init({}), EgoVelocityStatus::kOk);
  return e;
}

TEST(EgoVelocity, WithinATenthOfAMetrePerSecondFromFiveOrMoreStaticDetectionsAmongMovers) {
  // Interpolated Doppler noise 0.03 m/s (1 sigma; a strong static return at
  // 20 dB SNR gives about bin / (pi sqrt(2 SNR)) = 0.78 / 44 = 0.018 m/s with
  // 16 chirps; at 0.05 m/s, 5 detections give sigma(v_y) = 0.04 m/s and 0.1 is
  // only 2.4 sigma), 5 to 12 static
  // detections spread over the +-60 deg field of view (each uniform in its own
  // equal sector: a scene with objects across the view, not all in one
  // direction, where v_y would be unobservable), plus 0 to 4 moving objects
  // anywhere, their radial velocities 0.5 to 3 m/s off the static model.
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> bearing(-1.05F, 1.05F);
  std::uniform_real_distribution<float> speed(-3.0F, 3.0F);
  std::uniform_real_distribution<float> offset(0.5F, 3.0F);
  std::uniform_int_distribution<int> n_static(5, 12), n_moving(0, 4), sign(0, 1);
  std::normal_distribution<float> noise(0.0F, 0.03F);
  EgoVelocityEstimator est;
  EgoVelocityConfig c;
  c.radial_velocity_sigma_mps = 0.1F;  // a floor above the 0.03 m/s noise
  c.inlier_threshold_mps = 0.3F;       // 10 sigma of the noise, below the movers' 0.5 m/s
  ASSERT_EQ(est.init(c), EgoVelocityStatus::kOk);
  double nees = 0.0;
  const int trials = 1000;
  for (int t = 0; t < trials; ++t) {
    const float vx = speed(rng), vy = 0.5F * speed(rng);
    Scene s;
    const int ns = n_static(rng), nm = n_moving(rng);
    for (int k = 0; k < ns; ++k) {
      const float sector = 2.1F / static_cast<float>(ns);
      const float b = -1.05F + sector * (static_cast<float>(k) + 0.5F * (1.0F + bearing(rng) / 1.05F));
      s.add(3.0F, b, static_vr(vx, vy, b) + noise(rng));
    }
    for (int k = 0; k < nm; ++k) {
      const float b = bearing(rng);
      s.add(4.0F, b, static_vr(vx, vy, b) + (sign(rng) ? 1.0F : -1.0F) * offset(rng));
    }
    EgoVelocityEstimate out;
    const EgoVelocityStatus st = est.estimate(s.list, out);
    if (ns < 2 * nm) {
      continue;  // fewer than half static: validity not promised
    }
    ASSERT_EQ(st, EgoVelocityStatus::kOk) << t;
    ASSERT_TRUE(out.valid);
    EXPECT_LE(std::fabs(out.vx_mps - vx), 0.1F) << t;
    EXPECT_LE(std::fabs(out.vy_mps - vy), 0.1F) << t;
    EXPECT_EQ(out.inliers, ns) << t;
    // Normalised error with the reported covariance (2 dof).
    const double ex = out.vx_mps - vx, ey = out.vy_mps - vy;
    const double a = out.cov_m2ps2[0][0], b = out.cov_m2ps2[0][1], d = out.cov_m2ps2[1][1];
    const double det = a * d - b * b;
    nees += (d * ex * ex - 2.0 * b * ex * ey + a * ey * ey) / det;
  }
  // The variance is floored at the configured 0.1 m/s while the noise here
  // is 0.03 m/s: the reported covariance is conservative, never optimistic.
  EXPECT_LT(nees / trials, 2.0);
}

TEST(EgoVelocity, ReportedVarianceMatchesTheScatterWhenTheFloorIsTheTrueNoise) {
  // With the configured sigma equal to the real one, the normalised error
  // would be chi-square(2), mean 2; the variance is max(residual variance,
  // configured floor), which makes it slightly conservative (mean a little
  // below 2). A covariance wrong by a factor of 1.5 either way fails.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> bearing(-1.0F, 1.0F);
  std::normal_distribution<float> noise(0.0F, 0.2F);
  EgoVelocityEstimator est;
  EgoVelocityConfig c;
  c.radial_velocity_sigma_mps = 0.2F;
  c.inlier_threshold_mps = 1.0F;
  ASSERT_EQ(est.init(c), EgoVelocityStatus::kOk);
  double nees = 0.0;
  int n = 0;
  for (int t = 0; t < 2000; ++t) {
    Scene s;
    for (int k = 0; k < 10; ++k) {
      const float b = bearing(rng);
      s.add(5.0F, b, static_vr(1.0F, 0.3F, b) + noise(rng));
    }
    EgoVelocityEstimate out;
    if (est.estimate(s.list, out) != EgoVelocityStatus::kOk) continue;
    const double ex = static_cast<double>(out.vx_mps) - 1.0, ey = static_cast<double>(out.vy_mps) - 0.3;
    const double a = out.cov_m2ps2[0][0], b = out.cov_m2ps2[0][1], d = out.cov_m2ps2[1][1];
    nees += (d * ex * ex - 2.0 * b * ex * ey + a * ey * ey) / (a * d - b * b);
    ++n;
  }
  ASSERT_GT(n, 1900);
  EXPECT_GT(nees / n, 1.5);
  EXPECT_LT(nees / n, 2.2);
}

TEST(EgoVelocity, TooFewDetectionsAreInvalid) {
  auto est = make();
  Scene s;
  for (int k = 0; k < 4; ++k)
    s.add(3.0F, 0.3F * static_cast<float>(k) - 0.4F, static_vr(1.0F, 0.0F, 0.3F * static_cast<float>(k) - 0.4F));
  EgoVelocityEstimate out;
  EXPECT_EQ(est.estimate(s.list, out), EgoVelocityStatus::kTooFewDetections);
  EXPECT_FALSE(out.valid);
}

// A hit marked bearing_ambiguous (the row scan: its cell holds reflectors at
// several bearings, its one monopulse bearing lies between them) does not obey
// v_r = -(v_x cos + v_y sin) at its bearing: it stays out of the fit. Five
// static points at the true velocity (1, 0) m/s, and eight marked hits whose
// bearings are off so that they agree with (1, 0.6) among themselves: unmarked
// they would outvote the five (the check that the test can fail).
TEST(EgoVelocity, HitsMarkedBearingAmbiguousStayOutOfTheFit) {
  for (const bool marked : {true, false}) {
    auto est = make();
    Scene s;
    for (int k = 0; k < 5; ++k) {
      const float b = 0.4F * static_cast<float>(k) - 0.8F;
      s.add(3.0F, b, static_vr(1.0F, 0.0F, b));
    }
    for (int k = 0; k < 8; ++k) {
      const float b = 0.2F * static_cast<float>(k) - 0.7F;
      s.add(4.0F, b, static_vr(1.0F, 0.6F, b));
      s.list.items[s.list.count - 1].bearing_ambiguous = marked;
    }
    EgoVelocityEstimate out;
    ASSERT_EQ(est.estimate(s.list, out), EgoVelocityStatus::kOk) << marked;
    ASSERT_TRUE(out.valid);
    EXPECT_EQ(out.usable, marked ? 5U : 13U);
    if (marked) {
      EXPECT_NEAR(out.vx_mps, 1.0F, 0.01F);
      EXPECT_NEAR(out.vy_mps, 0.0F, 0.01F);
    } else {
      EXPECT_GT(out.vy_mps, 0.1F);  // pulled toward the marked hits' 0.6 (measured 0.32)
    }
  }
}

TEST(EgoVelocity, BearingsAllAlikeAreIllConditioned) {
  // Every detection at nearly the same bearing: v_y is unobservable.
  auto est = make();
  Scene s;
  for (int k = 0; k < 8; ++k) {
    const float b = 0.2F + 0.002F * static_cast<float>(k);
    s.add(3.0F, b, static_vr(1.0F, 0.5F, b));
  }
  EgoVelocityEstimate out;
  const auto st = est.estimate(s.list, out);
  EXPECT_TRUE(st == EgoVelocityStatus::kIllConditioned || st == EgoVelocityStatus::kNoConsensus);
  EXPECT_FALSE(out.valid);
}

TEST(EgoVelocity, MostlyMovingDetectionsGiveNoConsensus) {
  // Two static detections and six movers with unrelated radial velocities.
  auto est = make();
  Scene s;
  s.add(3.0F, -0.5F, static_vr(1.0F, 0.0F, -0.5F));
  s.add(3.0F, 0.5F, static_vr(1.0F, 0.0F, 0.5F));
  const float vr[6] = {2.5F, -3.0F, 0.7F, 4.1F, -1.9F, 3.3F};
  for (int k = 0; k < 6; ++k) s.add(5.0F, -0.9F + 0.35F * static_cast<float>(k), vr[k]);
  EgoVelocityEstimate out;
  EXPECT_EQ(est.estimate(s.list, out), EgoVelocityStatus::kNoConsensus);
  EXPECT_FALSE(out.valid);
}

TEST(EgoVelocity, NonFiniteAndOutOfRangeDetectionsAreRejectedAndCounted) {
  auto est = make();
  Scene s;
  for (int k = 0; k < 6; ++k) {
    const float b = -0.8F + 0.3F * static_cast<float>(k);
    s.add(3.0F, b, static_vr(0.7F, -0.2F, b));
  }
  s.add(std::numeric_limits<float>::quiet_NaN(), 0.1F, 0.0F);
  s.add(3.0F, std::numeric_limits<float>::infinity(), 0.0F);
  s.add(3.0F, 2.0F, 0.0F);   // beyond +-90 deg
  s.add(-1.0F, 0.0F, 0.0F);  // negative range
  s.add(3.0F, 0.0F, 500.0F);
  EgoVelocityEstimate out;
  ASSERT_EQ(est.estimate(s.list, out), EgoVelocityStatus::kOk);
  EXPECT_EQ(est.counters().detections_rejected, 5U);
  EXPECT_EQ(out.usable, 6U);
  EXPECT_NEAR(out.vx_mps, 0.7F, 1e-4F);
  EXPECT_NEAR(out.vy_mps, -0.2F, 1e-4F);
}

TEST(EgoVelocity, InvalidConfigurationIsRefused) {
  EgoVelocityEstimator est;
  EgoVelocityConfig c;
  c.ransac_iterations = 0;
  EXPECT_EQ(est.init(c), EgoVelocityStatus::kInvalidConfig);
  c = {};
  c.inlier_threshold_mps = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(est.init(c), EgoVelocityStatus::kInvalidConfig);
  EgoVelocityEstimate out;
  EXPECT_EQ(est.estimate(dsp::DetectionList{}, out), EgoVelocityStatus::kNotInitialised);
}

// --- fuse(): the static returns one by one against a prior (the predicted own velocity) ---
// The physics written here: a static reflector at bearing theta and elevation
// el has v_r = -cos(el) (v_x cos(theta) + v_y sin(theta)); a pole's glint is at
// the radar's height (el = 0), the floor at range R from height h at
// el = -asin(h / R).

namespace prior_fusion {

constexpr float kHeight_m = 1.0F;

float pole_vr(float vx, float vy, float bearing) {
  return static_vr(vx, vy, bearing);
}
float floor_vr(float vx, float vy, float bearing, float range_m) {
  const float s = kHeight_m / range_m;
  return std::sqrt(1.0F - s * s) * static_vr(vx, vy, bearing);
}

EgoVelocityPrior prior_at(float vx, float vy, float sigma) {
  EgoVelocityPrior p;
  p.vx_mps = vx;
  p.vy_mps = vy;
  p.cov_m2ps2[0][0] = p.cov_m2ps2[1][1] = sigma * sigma;
  p.cov_m2ps2[0][1] = p.cov_m2ps2[1][0] = 0.0F;
  p.height_m = kHeight_m;
  return p;
}

EgoVelocityEstimator make(float noise_sigma) {
  EgoVelocityEstimator e;
  EgoVelocityConfig c;
  c.prior_fusion = true;
  c.radial_velocity_sigma_mps = noise_sigma;
  EXPECT_EQ(e.init(c), EgoVelocityStatus::kOk);
  return e;
}

TEST(EgoVelocityFusion, ThreeStaticReturnsGiveTheVelocityWithinTheirNoisesBound) {
  // Two poles and a floor patch (6 m) at -0.6, 0.1 and 0.6 rad, Doppler
  // noise 0.05 m/s, the prior up to 0.3 m/s off per axis (its sigma 0.3). The bound from
  // the physics alone: the information of three unit rows at those bearings
  // over 0.05^2 plus the prior's, (P0^-1 + sum u u^T / s^2)^-1, computed here.
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> speed(-1.5F, 1.5F);
  std::normal_distribution<float> noise(0.0F, 0.05F);
  std::uniform_real_distribution<float> prior_err(-0.3F, 0.3F);  // within the gate (3 sigma of 0.3 m/s)
  EgoVelocityEstimator est = make(0.05F);
  const float bearings[3] = {-0.6F, 0.1F, 0.6F};
  double info[3] = {1.0 / 0.09, 0.0, 1.0 / 0.09};
  for (const float bf : bearings) {
    const double b = bf;
    info[0] += std::cos(b) * std::cos(b) / 0.0025;
    info[1] += std::cos(b) * std::sin(b) / 0.0025;
    info[2] += std::sin(b) * std::sin(b) / 0.0025;
  }
  const double det = info[0] * info[2] - info[1] * info[1];
  const double bound_x = std::sqrt(info[2] / det);
  const double bound_y = std::sqrt(info[0] / det);
  ASSERT_LT(bound_x, 0.05);  // far below the prior's 0.3: the returns carry it
  ASSERT_LT(bound_y, 0.07);
  double nees = 0.0;
  const int trials = 400;
  for (int t = 0; t < trials; ++t) {
    const float vx = speed(rng), vy = 0.5F * speed(rng);
    Scene s;
    s.add(4.0F, bearings[0], pole_vr(vx, vy, bearings[0]) + noise(rng));
    s.add(6.0F, bearings[1], floor_vr(vx, vy, bearings[1], 6.0F) + noise(rng));
    s.add(3.0F, bearings[2], pole_vr(vx, vy, bearings[2]) + noise(rng));
    EgoVelocityEstimate out;
    ASSERT_EQ(est.fuse(s.list, prior_at(vx + prior_err(rng), vy + prior_err(rng), 0.3F), nullptr, out),
              EgoVelocityStatus::kOk);
    ASSERT_TRUE(out.valid);
    EXPECT_EQ(out.inliers, 3);
    // Within 4 sigma of the noise's bound (the elevation's spread widens it by under 20 %).
    EXPECT_LE(std::fabs(out.vx_mps - vx), 4.0 * 1.2 * bound_x) << t;
    EXPECT_LE(std::fabs(out.vy_mps - vy), 4.0 * 1.2 * bound_y) << t;
    EXPECT_LE(std::sqrt(out.cov_m2ps2[0][0]), 1.2 * bound_x) << t;
    EXPECT_LE(std::sqrt(out.cov_m2ps2[1][1]), 1.2 * bound_y) << t;
    const double ex = out.vx_mps - vx, ey = out.vy_mps - vy;
    const double a = out.cov_m2ps2[0][0], b = out.cov_m2ps2[0][1], c = out.cov_m2ps2[1][1];
    nees += (c * ex * ex - 2.0 * b * ex * ey + a * ey * ey) / (a * c - b * b);
  }
  // The reported covariance is the error's (2 dof: mean 2), not optimistic.
  EXPECT_LT(nees / trials, 2.6);
  EXPECT_GT(nees / trials, 1.0);
}

TEST(EgoVelocityFusion, AMoverAmongStaticsIsGatedOut) {
  // Three statics and a walker whose radial velocity is 0.6 m/s off the
  // static model: inside the prior's gate (3 x 0.3 m/s), so only the
  // consensus among the returns can leave it out.
  EgoVelocityEstimator est = make(0.05F);
  const float vx = 1.0F, vy = 0.2F;
  Scene s;
  s.add(4.0F, -0.5F, pole_vr(vx, vy, -0.5F));
  s.add(3.5F, 0.05F, pole_vr(vx, vy, 0.05F) + 0.6F);  // the walker
  s.add(5.0F, 0.2F, pole_vr(vx, vy, 0.2F) + 0.02F);
  s.add(6.0F, 0.55F, pole_vr(vx, vy, 0.55F) - 0.02F);
  EgoVelocityEstimate out;
  ASSERT_EQ(est.fuse(s.list, prior_at(vx - 0.2F, vy + 0.15F, 0.3F), nullptr, out), EgoVelocityStatus::kOk);
  EXPECT_EQ(out.inliers, 3);
  EXPECT_NEAR(out.vx_mps, vx, 0.05F);
  EXPECT_NEAR(out.vy_mps, vy, 0.1F);
  // The same walker alone in the world model's movers: not used at all.
  WorldView movers;
  movers.count = 1;
  movers.items[0].x_m = 3.5F * std::cos(0.05F);
  movers.items[0].y_m = 3.5F * std::sin(0.05F);
  movers.items[0].is_static = false;
  Scene walker;
  walker.add(3.5F, 0.05F, pole_vr(vx, vy, 0.05F) + 0.6F);
  EXPECT_EQ(est.fuse(walker.list, prior_at(vx, vy, 0.3F), &movers, out), EgoVelocityStatus::kTooFewDetections);
  EXPECT_FALSE(out.valid);
  EXPECT_EQ(out.vx_mps, vx);
}

TEST(EgoVelocityFusion, OneReturnConstrainsOnlyItsLineOfSight) {
  // One pole at 45 deg: the velocity along its line of sight moves to what
  // the return says; across it the prior stays, with the prior's variance.
  EgoVelocityEstimator est = make(0.05F);
  const float vx = 1.2F, vy = -0.3F;
  const float b = 0.785398F;
  Scene s;
  s.add(5.0F, b, pole_vr(vx, vy, b));
  const EgoVelocityPrior p = prior_at(vx + 0.25F, vy - 0.2F, 0.3F);
  EgoVelocityEstimate out;
  ASSERT_EQ(est.fuse(s.list, p, nullptr, out), EgoVelocityStatus::kOk);
  ASSERT_TRUE(out.valid);
  EXPECT_EQ(out.inliers, 1);
  const float ux = std::cos(b), uy = std::sin(b);
  const float along = out.vx_mps * ux + out.vy_mps * uy;
  const float across = -out.vx_mps * uy + out.vy_mps * ux;
  // Along: the truth within the return's noise (0.05, 3 sigma, and the floor's 2 % elevation spread).
  EXPECT_NEAR(along, vx * ux + vy * uy, 0.15F);
  // Across: the prior's, unchanged, and its variance 0.3^2.
  EXPECT_NEAR(across, -p.vx_mps * uy + p.vy_mps * ux, 1e-5F);
  const float var_across =
      out.cov_m2ps2[0][0] * uy * uy - 2.0F * out.cov_m2ps2[0][1] * ux * uy + out.cov_m2ps2[1][1] * ux * ux;
  EXPECT_NEAR(var_across, 0.09F, 1e-4F);
  const float var_along =
      out.cov_m2ps2[0][0] * ux * ux + 2.0F * out.cov_m2ps2[0][1] * ux * uy + out.cov_m2ps2[1][1] * uy * uy;
  EXPECT_LT(var_along, 0.01F);
  // Straight ahead: vy stays exactly the prior's.
  Scene ahead;
  ahead.add(5.0F, 0.0F, pole_vr(vx, vy, 0.0F));
  ASSERT_EQ(est.fuse(ahead.list, p, nullptr, out), EgoVelocityStatus::kOk);
  EXPECT_NEAR(out.vy_mps, p.vy_mps, 1e-6F);
  EXPECT_NEAR(out.cov_m2ps2[1][1], p.cov_m2ps2[1][1], 1e-6F);
  EXPECT_NEAR(out.vx_mps, vx, 0.15F);
}

TEST(EgoVelocityFusion, WithoutStaticReturnsThePriorIsUnchangedAndMarked) {
  EgoVelocityEstimator est = make(0.05F);
  const EgoVelocityPrior p = prior_at(0.8F, 0.1F, 0.3F);
  EgoVelocityEstimate out;
  // Nothing at all.
  Scene none;
  EXPECT_EQ(est.fuse(none.list, p, nullptr, out), EgoVelocityStatus::kTooFewDetections);
  EXPECT_FALSE(out.valid);
  EXPECT_EQ(out.inliers, 0);
  EXPECT_EQ(out.vx_mps, p.vx_mps);
  EXPECT_EQ(out.vy_mps, p.vy_mps);
  EXPECT_EQ(out.cov_m2ps2[0][0], p.cov_m2ps2[0][0]);
  // Only the leakage (0.26 m, Doppler 0) and a mover 2 m/s off the static model: nothing within the gate.
  Scene movers;
  movers.add(0.26F, 0.0F, 0.0F);
  movers.add(4.0F, 0.1F, pole_vr(0.8F, 0.1F, 0.1F) + 2.0F);
  EXPECT_EQ(est.fuse(movers.list, p, nullptr, out), EgoVelocityStatus::kNoConsensus);
  EXPECT_FALSE(out.valid);
  EXPECT_EQ(out.vx_mps, p.vx_mps);
  EXPECT_EQ(out.vy_mps, p.vy_mps);
  EXPECT_EQ(out.cov_m2ps2[1][1], p.cov_m2ps2[1][1]);
  // A prior that is no prior.
  EgoVelocityPrior bad = p;
  bad.cov_m2ps2[0][0] = 0.0F;
  EXPECT_EQ(est.fuse(movers.list, bad, nullptr, out), EgoVelocityStatus::kInvalidPrior);
  EXPECT_FALSE(out.valid);
  // A weak prior asks for two returns apart in bearing: one alone leaves it unchanged.
  EgoVelocityPrior weak = prior_at(0.0F, 0.0F, 1.0F);
  weak.min_returns = 2;
  Scene one;
  one.add(4.0F, 0.1F, pole_vr(0.8F, 0.1F, 0.1F));
  EXPECT_NE(est.fuse(one.list, weak, nullptr, out), EgoVelocityStatus::kOk);
  EXPECT_FALSE(out.valid);
  EXPECT_EQ(out.vx_mps, 0.0F);
  one.add(5.0F, -0.5F, pole_vr(0.8F, 0.1F, -0.5F));
  ASSERT_EQ(est.fuse(one.list, weak, nullptr, out), EgoVelocityStatus::kOk);
  EXPECT_NEAR(out.vx_mps, 0.8F, 0.1F);
}

}  // namespace prior_fusion

}  // namespace
}  // namespace radavoid::tracking
