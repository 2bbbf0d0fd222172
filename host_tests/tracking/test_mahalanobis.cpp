// Mahalanobis distance against an independent double-precision evaluation
// (explicit inverse) on random symmetric positive-definite matrices.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "tracking/mahalanobis.hpp"

namespace radavoid::tracking {
namespace {

// Reference: nu^T S^-1 nu with the adjugate inverse of a 3x3, in double.
double reference_d2(const double s[3][3], const double nu[3]) {
  const double a = s[0][0], b = s[0][1], c = s[0][2], d = s[1][0], e = s[1][1], f = s[1][2], g = s[2][0], h = s[2][1],
               i = s[2][2];
  const double det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
  const double inv[3][3] = {{(e * i - f * h) / det, (c * h - b * i) / det, (b * f - c * e) / det},
                            {(f * g - d * i) / det, (a * i - c * g) / det, (c * d - a * f) / det},
                            {(d * h - e * g) / det, (b * g - a * h) / det, (a * e - b * d) / det}};
  double d2 = 0.0;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) d2 += nu[r] * inv[r][k] * nu[k];
  return d2;
}

TEST(Mahalanobis, MatchesDoublePrecisionReferenceOnRandomCovariances) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    // S = A A^T + 0.05 I: symmetric positive definite, condition number bounded.
    double a[3][3], s[3][3], nu[3];
    for (auto& row : a)
      for (double& v : row) v = u(rng);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        s[r][c] = (r == c) ? 0.05 : 0.0;
        for (int k = 0; k < 3; ++k) s[r][c] += a[r][k] * a[c][k];
      }
    for (double& v : nu) v = u(rng);
    MeasurementMatrix sf;
    MeasurementVector nuf;
    for (int r = 0; r < 3; ++r) {
      nuf(r) = static_cast<float>(nu[r]);
      for (int c = 0; c < 3; ++c) sf(r, c) = static_cast<float>(s[r][c]);
    }
    const auto got = mahalanobis_squared(nuf, sf);
    ASSERT_TRUE(got.valid) << trial;
    const double want = reference_d2(s, nu);
    EXPECT_NEAR(got.distance_squared, want, 1e-3 * std::max(1.0, want)) << trial;
  }
}

TEST(Mahalanobis, RefusesNonFiniteAsymmetricAndIndefiniteInput) {
  MeasurementVector nu(1.0F, 2.0F, 3.0F);
  MeasurementMatrix s = MeasurementMatrix::Identity();
  EXPECT_TRUE(mahalanobis_squared(nu, s).valid);
  EXPECT_FLOAT_EQ(mahalanobis_squared(nu, s).distance_squared, 14.0F);

  MeasurementVector bad = nu;
  bad(1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(mahalanobis_squared(bad, s).valid);

  MeasurementMatrix asym = s;
  asym(0, 1) = 0.5F;
  EXPECT_FALSE(mahalanobis_squared(nu, asym).valid);

  MeasurementMatrix indefinite = s;
  indefinite(2, 2) = -1.0F;
  EXPECT_FALSE(mahalanobis_squared(nu, indefinite).valid);

  MeasurementMatrix inf = s;
  inf(0, 0) = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(mahalanobis_squared(nu, inf).valid);
}

}  // namespace
}  // namespace radavoid::tracking
