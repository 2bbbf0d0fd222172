// libccd's answer for a swept disc against a disc, compared with the analytic
// one: contact exactly when the obstacle centre is within r1 + r2 of the
// swept segment.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "avoidance/swept_disc_check.hpp"

namespace radavoid::avoidance {
namespace {

double segment_point_distance(double ax, double ay, double bx, double by, double px, double py) {
  const double vx = bx - ax, vy = by - ay;
  const double len2 = vx * vx + vy * vy;
  const double t = len2 > 0.0 ? std::clamp(((px - ax) * vx + (py - ay) * vy) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(ax + t * vx - px, ay + t * vy - py);
}

TEST(SweptDiscCheck, AgreesWithAnalyticDistanceOnRandomGeometry) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> pos(-3.0F, 3.0F);
  std::uniform_real_distribution<float> rad(0.05F, 0.8F);
  int contacts = 0;
  int checked = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    const SweptDisc v{{pos(rng), pos(rng)}, {pos(rng), pos(rng)}, rad(rng)};
    const Disc o{{pos(rng), pos(rng)}, rad(rng)};
    const double d = segment_point_distance(v.start.x_m, v.start.y_m, v.end.x_m, v.end.y_m, o.centre.x_m, o.centre.y_m);
    const double margin = d - (static_cast<double>(v.radius_m) + static_cast<double>(o.radius_m));
    if (std::fabs(margin) < 2e-3) continue;  // too close to the boundary for float
    ++checked;
    const bool want = margin < 0.0;
    contacts += want ? 1 : 0;
    EXPECT_EQ(swept_disc_contact(v, o), want ? ContactStatus::kContact : ContactStatus::kClear)
        << "trial " << trial << " margin " << margin;
  }
  EXPECT_GT(checked, 4900);
  EXPECT_GT(contacts, 300);  // both outcomes really exercised
}

TEST(SweptDiscCheck, StationaryVehicleIsADisc) {
  const SweptDisc hover{{0.0F, 0.0F}, {0.0F, 0.0F}, 0.15F};
  EXPECT_EQ(swept_disc_contact(hover, {{0.39F, 0.0F}, 0.25F}), ContactStatus::kContact);
  EXPECT_EQ(swept_disc_contact(hover, {{0.41F, 0.0F}, 0.25F}), ContactStatus::kClear);
}

TEST(SweptDiscCheck, InvalidInputIsReportedNotGuessed) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const SweptDisc ok{{0.0F, 0.0F}, {1.0F, 0.0F}, 0.15F};
  EXPECT_EQ(swept_disc_contact({{nan, 0.0F}, {1.0F, 0.0F}, 0.15F}, {{1.0F, 0.0F}, 0.25F}),
            ContactStatus::kInvalidInput);
  EXPECT_EQ(swept_disc_contact(ok, {{1.0F, 0.0F}, 0.0F}), ContactStatus::kInvalidInput);
  EXPECT_EQ(swept_disc_contact(ok, {{1.0F, 0.0F}, -1.0F}), ContactStatus::kInvalidInput);
  EXPECT_EQ(
      swept_disc_contact({{0.0F, 0.0F}, {1.0F, 0.0F}, std::numeric_limits<float>::infinity()}, {{1.0F, 0.0F}, 0.25F}),
      ContactStatus::kInvalidInput);
}

// Independent reference for the ellipse: the k-sigma ellipse boundary sampled
// densely (x = c + k L (cos t, sin t), L the Cholesky factor of Sigma), the
// distance from the swept segment to it, and a test of the segment's points
// against the ellipse's interior (Mahalanobis distance <= k).
struct EllipseReference {
  bool contact;
  double margin_m;  // distance to the contact boundary (for skipping near ties)
};

EllipseReference ellipse_reference(const SweptDisc& v, const InflatedEllipse& e) {
  const double a = e.cov_m2[0][0], b = e.cov_m2[0][1], d = e.cov_m2[1][1];
  const double k = e.k_sigma, cx = e.centre.x_m, cy = e.centre.y_m;
  const double ax = v.start.x_m, ay = v.start.y_m, bx = v.end.x_m, by = v.end.y_m;
  const double l00 = std::sqrt(a), l10 = b / l00, l11 = std::sqrt(d - l10 * l10);
  double dist = 1e9;
  for (int i = 0; i < 4000; ++i) {
    const double t = 2.0 * M_PI * i / 4000.0;
    const double ux = k * std::cos(t), uy = k * std::sin(t);
    const double px = cx + l00 * ux, py = cy + l10 * ux + l11 * uy;
    dist = std::min(dist, segment_point_distance(ax, ay, bx, by, px, py));
  }
  bool inside = false;
  for (int i = 0; i <= 400 && !inside; ++i) {
    const double s = i / 400.0;
    const double x = ax + s * (bx - ax) - cx;
    const double y = ay + s * (by - ay) - cy;
    // Solve L z = (x, y); inside when |z| <= k.
    const double z0 = x / l00, z1 = (y - l10 * z0) / l11;
    inside = std::hypot(z0, z1) <= k;
  }
  const double r = static_cast<double>(v.radius_m) + static_cast<double>(e.radius_m);
  return {inside || dist <= r, inside ? 1.0 : std::fabs(dist - r)};
}

TEST(SweptEllipseCheck, AgreesWithSampledReferenceOnRandomGeometry) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> pos(-3.0F, 3.0F);
  std::uniform_real_distribution<float> sig(0.05F, 0.6F);
  std::uniform_real_distribution<float> rho(-0.9F, 0.9F);
  std::uniform_real_distribution<float> rad(0.1F, 0.6F);
  int contacts = 0;
  int checked = 0;
  for (int trial = 0; trial < 600; ++trial) {
    const SweptDisc v{{pos(rng), pos(rng)}, {pos(rng), pos(rng)}, rad(rng)};
    InflatedEllipse e{};
    e.centre = {pos(rng), pos(rng)};
    e.radius_m = 0.0F;
    e.k_sigma = 2.0F;
    const float sx = sig(rng), sy = sig(rng), c = rho(rng);
    e.cov_m2[0][0] = sx * sx;
    e.cov_m2[1][1] = sy * sy;
    e.cov_m2[0][1] = e.cov_m2[1][0] = c * sx * sy;
    const EllipseReference ref = ellipse_reference(v, e);
    if (ref.margin_m < 5e-3) continue;
    ++checked;
    contacts += ref.contact ? 1 : 0;
    EXPECT_EQ(swept_disc_ellipse_contact(v, e), ref.contact ? ContactStatus::kContact : ContactStatus::kClear)
        << "trial " << trial;
  }
  EXPECT_GT(checked, 550);
  EXPECT_GT(contacts, 60);
  EXPECT_LT(contacts, checked - 60);
}

TEST(SweptEllipseCheck, ElongatedEllipseIsNarrowerThanItsBoundingCircle) {
  // sigma 0.5 m along x, 0.05 m along y, k = 2: the ellipse reaches 1 m along
  // x but only 0.1 m along y. A path 0.3 m to the side with radius 0.15 m
  // clears it, although it is inside the circle of the largest sigma.
  InflatedEllipse e{};
  e.centre = {3.0F, 0.0F};
  e.k_sigma = 2.0F;
  e.cov_m2[0][0] = 0.25F;
  e.cov_m2[1][1] = 0.0025F;
  EXPECT_EQ(swept_disc_ellipse_contact({{0.0F, 0.3F}, {6.0F, 0.3F}, 0.15F}, e), ContactStatus::kClear);
  EXPECT_EQ(swept_disc_ellipse_contact({{0.0F, 0.2F}, {6.0F, 0.2F}, 0.15F}, e), ContactStatus::kContact);
  // Head-on toward the long axis: contact once the path reaches x = 3 - 1 - 0.15.
  EXPECT_EQ(swept_disc_ellipse_contact({{0.0F, 0.0F}, {1.8F, 0.0F}, 0.15F}, e), ContactStatus::kClear);
  EXPECT_EQ(swept_disc_ellipse_contact({{0.0F, 0.0F}, {1.9F, 0.0F}, 0.15F}, e), ContactStatus::kContact);
}

TEST(SweptEllipseCheck, InvalidCovarianceIsReported) {
  InflatedEllipse e{};
  e.centre = {1.0F, 0.0F};
  e.k_sigma = 2.0F;
  e.cov_m2[0][0] = 0.01F;
  e.cov_m2[1][1] = 0.01F;
  const SweptDisc v{{0.0F, 0.0F}, {1.0F, 0.0F}, 0.15F};
  e.cov_m2[0][1] = 0.05F;  // not symmetric
  EXPECT_EQ(swept_disc_ellipse_contact(v, e), ContactStatus::kInvalidInput);
  e.cov_m2[1][0] = 0.05F;  // symmetric but indefinite (det < 0)
  EXPECT_EQ(swept_disc_ellipse_contact(v, e), ContactStatus::kInvalidInput);
  e.cov_m2[0][1] = e.cov_m2[1][0] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(swept_disc_ellipse_contact(v, e), ContactStatus::kInvalidInput);
  e.cov_m2[0][1] = e.cov_m2[1][0] = 0.0F;
  e.k_sigma = -1.0F;
  EXPECT_EQ(swept_disc_ellipse_contact(v, e), ContactStatus::kInvalidInput);
}

}  // namespace
}  // namespace radavoid::avoidance
