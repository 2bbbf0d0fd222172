// dsp/portable_math.hpp: the detector's own log10, atan2 and asin (the same
// bits on the host and the Cortex-M4F) against the C library's double
// functions, over their whole use.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "dsp/portable_math.hpp"

namespace radavoid::dsp::repeatable {
namespace {

TEST(PortableMath, Log10WithinTwoTenthsOfAMicroOverEveryBinade) {
  double worst = 0.0;
  // Every exponent of the normal range and a few subnormals, 997 mantissas each.
  for (int e = -140; e <= 127; ++e) {
    for (int k = 0; k < 997; ++k) {
      const float x = std::ldexp(1.0F + static_cast<float>(k) / 997.0F, e);
      if (!(x > 0.0F) || std::isinf(x)) continue;
      const double err = std::fabs(static_cast<double>(log10f(x)) - std::log10(static_cast<double>(x)));
      worst = std::fmax(worst, err / std::fmax(1.0, std::fabs(std::log10(static_cast<double>(x)))));
    }
  }
  EXPECT_LT(worst, 2e-7);
}

TEST(PortableMath, Log10SpecialValues) {
  EXPECT_EQ(log10f(1.0F), 0.0F);
  EXPECT_EQ(log10f(0.0F), -std::numeric_limits<float>::infinity());
  EXPECT_TRUE(std::isnan(log10f(-1.0F)));
  EXPECT_TRUE(std::isnan(log10f(std::numeric_limits<float>::quiet_NaN())));
  EXPECT_EQ(log10f(std::numeric_limits<float>::infinity()), std::numeric_limits<float>::infinity());
  EXPECT_NEAR(log10f(1000.0F), 3.0F, 3e-7F);
}

TEST(PortableMath, Atan2WithinFourTenthsOfAMicroradianAllRound) {
  double worst = 0.0;
  for (int i = 0; i < 3600; ++i) {
    const double a = -M_PI + (2.0 * M_PI) * (i + 0.37) / 3600.0;
    for (const double r : {1e-3, 1.0, 5e3}) {
      const auto y = static_cast<float>(r * std::sin(a));
      const auto x = static_cast<float>(r * std::cos(a));
      const double err = std::fabs(static_cast<double>(atan2f(y, x)) - std::atan2(static_cast<double>(y), static_cast<double>(x)));
      worst = std::fmax(worst, err);
    }
  }
  EXPECT_LT(worst, 4e-7);
}

TEST(PortableMath, Atan2AxesAndZero) {
  EXPECT_EQ(atan2f(0.0F, 0.0F), 0.0F);
  EXPECT_EQ(atan2f(0.0F, 2.0F), 0.0F);
  EXPECT_NEAR(atan2f(1.0F, 0.0F), kPiF / 2.0F, 1e-7F);
  EXPECT_NEAR(atan2f(-1.0F, 0.0F), -kPiF / 2.0F, 1e-7F);
  EXPECT_NEAR(atan2f(0.0F, -1.0F), kPiF, 1e-7F);
  EXPECT_TRUE(std::isnan(atan2f(std::numeric_limits<float>::quiet_NaN(), 1.0F)));
}

TEST(PortableMath, AsinWithinFourTenthsOfAMicroradianAndClamped) {
  double worst = 0.0;
  for (int i = 0; i <= 4000; ++i) {
    const float s = -1.0F + 2.0F * static_cast<float>(i) / 4000.0F;
    worst = std::fmax(worst, std::fabs(static_cast<double>(asinf(s)) - std::asin(static_cast<double>(s))));
  }
  EXPECT_LT(worst, 4e-7);
  EXPECT_NEAR(asinf(1.5F), kPiF / 2.0F, 1e-7F);
  EXPECT_NEAR(asinf(-1.5F), -kPiF / 2.0F, 1e-7F);
}

}  // namespace
}  // namespace radavoid::dsp::repeatable
