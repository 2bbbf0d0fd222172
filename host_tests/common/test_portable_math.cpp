// common/portable_math.hpp: the project's own log, log10, exp, sin, cos,
// atan, atan2 and asin (the same bits on the host and the Cortex-M4F) against
// the C library's double functions over their domains, with the largest error
// in units in the last place stated and asserted; wrap_pi against a remainder
// worked out in double.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>

#include "common/portable_math.hpp"
#include "portable_math_vectors.hpp"

namespace radavoid::repeatable {
namespace {

// |got - ref| in units of the spacing of floats at the float nearest ref (the
// smallest normal's spacing for subnormal results).
double ulp_error(float got, double ref) {
  if (std::isnan(ref)) return std::isnan(got) ? 0.0 : 1e30;
  const auto rf = static_cast<float>(ref);
  if (std::isinf(rf)) return got == rf ? 0.0 : 1e30;
  const float a = std::fmax(std::fabs(rf), std::numeric_limits<float>::min());
  const double spacing = static_cast<double>(std::nextafter(a, std::numeric_limits<float>::infinity()) - a);
  return std::fabs(static_cast<double>(got) - ref) / spacing;
}

// Every float from m steps below to m steps above x.
template <class F>
void around(float x, int m, F&& f) {
  for (int k = 0; k < m; ++k) x = std::nextafter(x, -std::numeric_limits<float>::infinity());
  for (int k = 0; k <= 2 * m; ++k) {
    f(x);
    x = std::nextafter(x, std::numeric_limits<float>::infinity());
  }
}

TEST(PortableMath, SinCosWithinTwoAndAHalfUlpUpToTheirLimit) {
  double worst_sin = 0.0;
  double worst_cos = 0.0;
  const auto check = [&](float x) {
    float s = 0.0F;
    float c = 0.0F;
    sincosf(x, s, c);
    worst_sin = std::fmax(worst_sin, ulp_error(s, std::sin(static_cast<double>(x))));
    worst_cos = std::fmax(worst_cos, ulp_error(c, std::cos(static_cast<double>(x))));
    ASSERT_EQ(std::bit_cast<std::uint32_t>(s), std::bit_cast<std::uint32_t>(sinf(x)));
    ASSERT_EQ(std::bit_cast<std::uint32_t>(c), std::bit_cast<std::uint32_t>(cosf(x)));
  };
  // Evenly over the whole domain, densely over the angles the tracker and
  // planner use, and every float next to each multiple of pi/2 (where the
  // result is tiny and the argument reduction must be exact).
  constexpr int kN = 1000000;
  for (int i = 0; i <= kN; ++i) check(static_cast<float>(-6400.0 + 12800.0 * i / kN));
  for (int i = 0; i <= kN; ++i) check(static_cast<float>(-8.0 + 16.0 * i / kN));
  for (int k = -4074; k <= 4074; ++k) around(static_cast<float>(k * M_PI / 2.0), 24, check);
  for (float x = 1e-30F; x < 1.0F; x *= 1.37F) {
    check(x);
    check(-x);
  }
  std::printf("sin: %.3f ulp, cos: %.3f ulp\n", worst_sin, worst_cos);
  EXPECT_LE(worst_sin, 2.5);  // measured 2.01
  EXPECT_LE(worst_cos, 2.5);  // measured 2.09
}

TEST(PortableMath, SinCosSpecialValuesAndOutOfDomain) {
  EXPECT_EQ(sinf(0.0F), 0.0F);
  EXPECT_EQ(cosf(0.0F), 1.0F);
  EXPECT_TRUE(std::signbit(sinf(-0.0F)));
  EXPECT_TRUE(std::isnan(sinf(std::numeric_limits<float>::infinity())));
  EXPECT_TRUE(std::isnan(cosf(-std::numeric_limits<float>::infinity())));
  EXPECT_TRUE(std::isnan(sinf(std::numeric_limits<float>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(cosf(kMaxTrigArgument * 1.01F)));
  EXPECT_FALSE(std::isnan(cosf(kMaxTrigArgument)));
}

TEST(PortableMath, ExpWithinOneUlpOverItsRange) {
  double worst = 0.0;
  constexpr int kN = 2000000;
  for (int i = 0; i <= kN; ++i) {
    const auto x = static_cast<float>(-103.0 + 191.7 * i / kN);
    worst = std::fmax(worst, ulp_error(expf(x), std::exp(static_cast<double>(x))));
  }
  for (float x = 1e-30F; x < 1.0F; x *= 1.37F) {
    worst = std::fmax(worst, ulp_error(expf(x), std::exp(static_cast<double>(x))));
    worst = std::fmax(worst, ulp_error(expf(-x), std::exp(-static_cast<double>(x))));
  }
  std::printf("exp: %.3f ulp\n", worst);
  EXPECT_LE(worst, 1.0);  // measured 0.99
}

TEST(PortableMath, ExpSpecialValues) {
  EXPECT_EQ(expf(0.0F), 1.0F);
  EXPECT_EQ(expf(89.0F), std::numeric_limits<float>::infinity());
  EXPECT_EQ(expf(std::numeric_limits<float>::infinity()), std::numeric_limits<float>::infinity());
  EXPECT_EQ(expf(-std::numeric_limits<float>::infinity()), 0.0F);
  EXPECT_EQ(expf(-105.0F), 0.0F);
  EXPECT_TRUE(std::isnan(expf(std::numeric_limits<float>::quiet_NaN())));
  EXPECT_TRUE(std::isfinite(expf(88.72F)));
}

TEST(PortableMath, LogWithinThreeUlpOverEveryBinade) {
  double worst = 0.0;
  for (int e = -149; e <= 127; ++e) {
    for (int k = 0; k < 4096; ++k) {
      const float x = std::ldexp(1.0F + static_cast<float>(k) / 4096.0F, e);
      if (!(x > 0.0F) || std::isinf(x)) continue;
      worst = std::fmax(worst, ulp_error(logf(x), std::log(static_cast<double>(x))));
    }
  }
  around(1.0F, 20000, [&](float x) { worst = std::fmax(worst, ulp_error(logf(x), std::log(static_cast<double>(x)))); });
  std::printf("log: %.3f ulp\n", worst);
  EXPECT_LE(worst, 3.0);  // measured 2.54
}

TEST(PortableMath, LogSpecialValues) {
  EXPECT_EQ(logf(1.0F), 0.0F);
  EXPECT_EQ(logf(0.0F), -std::numeric_limits<float>::infinity());
  EXPECT_TRUE(std::isnan(logf(-1.0F)));
  EXPECT_TRUE(std::isnan(logf(std::numeric_limits<float>::quiet_NaN())));
  EXPECT_EQ(logf(std::numeric_limits<float>::infinity()), std::numeric_limits<float>::infinity());
}

TEST(PortableMath, AtanWithinTwoAndAHalfUlpEverywhere) {
  double worst = 0.0;
  const auto check = [&](float z) { worst = std::fmax(worst, ulp_error(atanf(z), std::atan(static_cast<double>(z)))); };
  constexpr int kN = 1000000;
  for (int i = 0; i <= kN; ++i) check(static_cast<float>(-4.0 + 8.0 * i / kN));
  for (float z = 1e-38F; z < 3e38F; z *= 1.01F) {
    check(z);
    check(-z);
  }
  std::printf("atan: %.3f ulp\n", worst);
  EXPECT_LE(worst, 2.5);  // measured 2.12
  EXPECT_NEAR(atanf(std::numeric_limits<float>::infinity()), kPiF / 2.0F, 1e-7F);
  EXPECT_TRUE(std::isnan(atanf(std::numeric_limits<float>::quiet_NaN())));
}

// The hash the Cortex-M4F image must reproduce (host_tests/qemu/test_portable_math_on_m4.cpp).
TEST(PortableMath, VectorsHashAsWrittenDown) {
  const std::uint32_t h = test::portable_math_vectors::hash_all();
  std::printf("portable math hash 0x%08X\n", h);
  EXPECT_EQ(h, test::portable_math_vectors::kExpectedHash);
}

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
      const double err =
          std::fabs(static_cast<double>(atan2f(y, x)) - std::atan2(static_cast<double>(y), static_cast<double>(x)));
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

// wrap_pi against a reference worked out here in double: what is left of a
// after the nearest whole number of turns of 2 kPiF (std::remainder; at a tie,
// |a| = kPiF, the even count 0: both ends stay), exact in double and a float
// for |a| below 3 kPiF, so the bits must match.
TEST(PortableMath, WrapPiTakesOffTheNearestTurnExactly) {
  const double turn = 2.0 * static_cast<double>(kPiF);
  const auto three_pi = static_cast<float>(3.0 * M_PI);  // the float nearest 3 pi, below 3 kPiF
  int checked = 0;
  const auto check = [&](float a) {
    if (!(std::fabs(a) <= three_pi)) return;
    auto ref = static_cast<float>(std::remainder(static_cast<double>(a), turn));
    if (ref == 0.0F && a != 0.0F) ref = 0.0F;  // a whole turn: x + -x is +0 in IEEE sums, remainder keeps a's sign
    ASSERT_EQ(std::bit_cast<std::uint32_t>(wrap_pi(a)), std::bit_cast<std::uint32_t>(ref)) << a;
    ++checked;
  };
  constexpr int kN = 1000000;
  for (int i = 0; i <= kN; ++i) check(static_cast<float>(-3.0 * M_PI + 6.0 * M_PI * i / kN));
  // Every float next to the ends, the turns and 0 (and -0).
  for (const float x : {kPiF, -kPiF, 2.0F * kPiF, -2.0F * kPiF, three_pi, -three_pi, 0.0F}) around(x, 64, check);
  check(-0.0F);
  EXPECT_GT(checked, kN);
  // Both ends kept; past them, the other end.
  EXPECT_EQ(wrap_pi(kPiF), kPiF);
  EXPECT_EQ(wrap_pi(-kPiF), -kPiF);
  EXPECT_LT(wrap_pi(std::nextafter(kPiF, 4.0F)), -kPiF + 1e-6F);
  EXPECT_GT(wrap_pi(std::nextafter(-kPiF, -4.0F)), kPiF - 1e-6F);
  // +-3 pi (as a float): +-pi less 2.4e-7, one turn off or on.
  EXPECT_EQ(wrap_pi(three_pi), static_cast<float>(static_cast<double>(three_pi) - turn));
  EXPECT_EQ(wrap_pi(-three_pi), static_cast<float>(static_cast<double>(-three_pi) + turn));
  EXPECT_LT(wrap_pi(three_pi), kPiF);
  // One turn at most: past 3 kPiF the result stays above pi (the callers' angles are within a turn).
  const float past = std::nextafter(3.0F * kPiF, 10.0F);
  EXPECT_EQ(wrap_pi(past), static_cast<float>(static_cast<double>(past) - turn));
  EXPECT_GT(wrap_pi(past), kPiF);
  // NaN stays NaN; +-inf stays +-inf.
  EXPECT_TRUE(std::isnan(wrap_pi(std::numeric_limits<float>::quiet_NaN())));
  EXPECT_EQ(wrap_pi(std::numeric_limits<float>::infinity()), std::numeric_limits<float>::infinity());
  EXPECT_EQ(wrap_pi(-std::numeric_limits<float>::infinity()), -std::numeric_limits<float>::infinity());
}

}  // namespace
}  // namespace radavoid::repeatable
