#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "dsp/cfar.hpp"
#include "dsp/window.hpp"

namespace {
using namespace radavoid::dsp;

// Periodic windows from their textbook definitions, as q15.
TEST(Window, CoefficientsMatchDefinitions) {
  for (std::size_t len : {16U, 64U, 256U}) {
    std::vector<std::int16_t> w(len);
    ASSERT_TRUE(design_window(WindowKind::kHann, w));
    for (std::size_t n = 0; n < len; ++n) {
      const double ref = 0.5 - 0.5 * std::cos(2.0 * M_PI * n / len);
      EXPECT_NEAR(w[n], ref * 32767.0, 1.0) << n;
    }
    ASSERT_TRUE(design_window(WindowKind::kBlackman, w));
    for (std::size_t n = 0; n < len; ++n) {
      const double x = 2.0 * M_PI * n / len;
      EXPECT_NEAR(w[n], (0.42 - 0.5 * std::cos(x) + 0.08 * std::cos(2 * x)) * 32767.0, 1.0) << n;
    }
    ASSERT_TRUE(design_window(WindowKind::kBlackmanHarris, w));
    EXPECT_NEAR(w[len / 2], 32767.0, 2.0);  // 0.35875 + 0.48829 + 0.14128 + 0.01168 = 1
    EXPECT_LE(w[0], 2);                     // 6e-5
  }
  std::vector<std::int16_t> none;
  EXPECT_FALSE(design_window(WindowKind::kHann, none));
}

// |DTFT| of a q15 window at theta (double precision).
double dtft_magnitude(const std::vector<std::int16_t>& w, double theta) {
  double re = 0.0;
  double im = 0.0;
  for (std::size_t n = 0; n < w.size(); ++n) {
    re += w[n] * std::cos(theta * static_cast<double>(n));
    im -= w[n] * std::sin(theta * static_cast<double>(n));
  }
  return std::hypot(re, im);
}

// Dolph-Chebyshev of order m = N - 1 for the ratio r = 10^(A/20): every
// sidelobe at -A dB, first null at theta0 = 2 acos(cos(pi / 2m) / x0),
// x0 = cosh(acosh(r) / m) (the zero of T_m(x0 cos(theta / 2)) nearest 0).
TEST(Window, ChebyshevSidelobesAndMainLobeMatchAnalyticDesign) {
  for (std::size_t len : {16U, 64U, 256U}) {
    for (float a_db : {40.0F, 60.0F, 80.0F}) {
      std::vector<std::int16_t> w(len);
      ASSERT_TRUE(design_window(WindowKind::kChebyshev, w, a_db));
      for (std::size_t n = 0; n < len; ++n) EXPECT_EQ(w[n], w[len - 1 - n]) << n;  // symmetric
      EXPECT_EQ(*std::max_element(w.begin(), w.end()), 32767);
      const double m = static_cast<double>(len - 1);
      const double x0 = std::cosh(std::acosh(std::pow(10.0, a_db / 20.0)) / m);
      const double theta0 = 2.0 * std::acos(std::cos(M_PI / (2.0 * m)) / x0);
      const int grid = 8192;
      const double step = M_PI / grid;
      const double peak = dtft_magnitude(w, 0.0);
      // The first local minimum of |W| is the first null.
      int null_index = 1;
      double prev = peak;
      for (int i = 1; i <= grid; ++i) {
        const double v = dtft_magnitude(w, i * step);
        if (v > prev) {
          null_index = i - 1;
          break;
        }
        prev = v;
      }
      // The rounded coefficients move the shallow nulls of the 80 dB designs a little.
      EXPECT_NEAR(null_index * step, theta0, 2.0 * step + 2e-3 * theta0) << len << " " << a_db;
      double sidelobe = 0.0;
      for (int i = null_index; i <= grid; ++i) sidelobe = std::max(sidelobe, dtft_magnitude(w, i * step));
      // Rounding to q15 changes the spectrum by at most 0.5 LSB per coefficient
      // (0.5 N); allow as much again for the float design.
      EXPECT_NEAR(sidelobe, peak * std::pow(10.0, -a_db / 20.0), 1.0 * static_cast<double>(len)) << len << " " << a_db;
      if (a_db <= 60.0F) {
        EXPECT_NEAR(20.0 * std::log10(sidelobe / peak), -a_db, 0.2) << len << " " << a_db;
      }
    }
  }
}

TEST(Window, ChebyshevRejectsLevelsAndLengthsItCannotHold) {
  std::vector<std::int16_t> w(64);
  EXPECT_FALSE(design_window(WindowKind::kChebyshev, w, kMinChebyshevSidelobeDb - 1.0F));
  EXPECT_FALSE(design_window(WindowKind::kChebyshev, w, kMaxChebyshevSidelobeDb + 1.0F));
  EXPECT_FALSE(design_window(WindowKind::kChebyshev, w, std::nanf("")));
  std::vector<std::int16_t> one(1);
  EXPECT_FALSE(design_window(WindowKind::kChebyshev, one, 60.0F));
  EXPECT_TRUE(design_window(WindowKind::kChebyshev, w, kMaxChebyshevSidelobeDb));
}

// Gamma(2) cells (sum of two exponential powers), by simulation.
double simulated_pfa(CfarKind kind, unsigned n_train, unsigned rank, float alpha, int trials, unsigned seed) {
  std::mt19937 rng(seed);
  std::gamma_distribution<double> g(2.0, 1.0);
  std::vector<double> train(n_train);
  int hits = 0;
  for (int t = 0; t < trials; ++t) {
    for (auto& v : train) v = g(rng);
    double noise = 0.0;
    if (kind == CfarKind::kCellAveraging) {
      for (double v : train) noise += v;
      noise /= n_train;
    } else {
      std::nth_element(train.begin(), train.begin() + (rank - 1), train.end());
      noise = train[rank - 1];
    }
    if (g(rng) > alpha * noise) ++hits;
  }
  return static_cast<double>(hits) / trials;
}

TEST(Cfar, CellAveragingFactorGivesConfiguredPfa) {
  const float alpha = cfar_alpha(CfarKind::kCellAveraging, 12, 0, 1e-2F);
  ASSERT_GT(alpha, 0.0F);
  EXPECT_NEAR(ca_cfar_pfa(alpha, 12), 1e-2, 1e-4);
  EXPECT_NEAR(simulated_pfa(CfarKind::kCellAveraging, 12, 0, alpha, 200000, 1), 1e-2, 1e-3);
}

TEST(Cfar, OrderedStatisticFactorGivesConfiguredPfa) {
  const float alpha = cfar_alpha(CfarKind::kOrderedStatistic, 12, 9, 1e-2F);
  ASSERT_GT(alpha, 0.0F);
  EXPECT_NEAR(os_cfar_pfa(alpha, 12, 9), 1e-2, 2e-4);
  EXPECT_NEAR(simulated_pfa(CfarKind::kOrderedStatistic, 12, 9, alpha, 200000, 2), 1e-2, 1e-3);
}

TEST(Cfar, SmallerPfaNeedsLargerFactorAndBadArgumentsRejected) {
  EXPECT_GT(cfar_alpha(CfarKind::kCellAveraging, 12, 0, 1e-6F), cfar_alpha(CfarKind::kCellAveraging, 12, 0, 1e-3F));
  EXPECT_LT(cfar_alpha(CfarKind::kCellAveraging, 0, 0, 1e-3F), 0.0F);
  EXPECT_LT(cfar_alpha(CfarKind::kOrderedStatistic, 12, 13, 1e-3F), 0.0F);
  EXPECT_LT(cfar_alpha(CfarKind::kCellAveraging, 12, 0, std::nanf("")), 0.0F);
}

}  // namespace
