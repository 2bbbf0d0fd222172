// The monopulse bearing against a double-precision reference written here:
// theta = asin(arg(X2 conj(X1)) lambda / (2 pi d)) - offset, on q15 cells.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "dsp/monopulse.hpp"
#include "dsp/simd.hpp"

namespace {
using namespace radavoid;
using namespace radavoid::dsp;

constexpr double kLambda = 0.01239;   // about 24.2 GHz
constexpr double kSpacing = 0.00622;  // the Position2Go's RX spacing

std::uint32_t cell(double amplitude, double phase) {
  return simd::portable::pack(static_cast<std::int32_t>(std::lround(amplitude * std::cos(phase))),
                              static_cast<std::int32_t>(std::lround(amplitude * std::sin(phase))));
}

double reference(std::uint32_t x1, std::uint32_t x2, double lambda, double spacing, double offset_deg) {
  using simd::portable::hi;
  using simd::portable::lo;
  const double re = static_cast<double>(lo(x2)) * lo(x1) + static_cast<double>(hi(x2)) * hi(x1);
  const double im = static_cast<double>(hi(x2)) * lo(x1) - static_cast<double>(lo(x2)) * hi(x1);
  const double s = std::atan2(im, re) * lambda / (2.0 * M_PI * spacing);
  return std::asin(std::fmax(-1.0, std::fmin(1.0, s))) - offset_deg * M_PI / 180.0;
}

TEST(Monopulse, MatchesTheReferenceAndRecoversTheBearing) {
  for (double theta = -1.2; theta <= 1.2; theta += 0.05) {
    for (double phase1 : {0.0, 1.0, -2.5, 3.0}) {
      for (double amplitude : {300.0, 20000.0}) {
        const double dpsi = 2.0 * M_PI * kSpacing * std::sin(theta) / kLambda;
        const std::uint32_t x1 = cell(amplitude, phase1);
        const std::uint32_t x2 = cell(0.9 * amplitude, phase1 + dpsi);
        const float got =
            monopulse_bearing_rad(x1, x2, static_cast<float>(kLambda), static_cast<float>(kSpacing), 0.0F);
        EXPECT_NEAR(got, reference(x1, x2, kLambda, kSpacing, 0.0), 2e-6) << theta;
        // The quantised phases: 1 / amplitude rad each, times about 1 / (cos(theta) 3.15).
        EXPECT_NEAR(got, theta, 4.0 / (amplitude * std::cos(theta))) << theta << " " << amplitude;
      }
    }
  }
}

TEST(Monopulse, PositiveToTheLeftWhenRx2Leads) {
  // docs/interfaces.md: psi_rx2 - psi_rx1 = 2 pi d sin(theta) / lambda, theta positive to the left.
  const std::uint32_t x1 = cell(10000.0, 0.4);
  EXPECT_GT(monopulse_bearing_rad(x1, cell(10000.0, 0.9), kLambda, kSpacing, 0.0F), 0.1F);
  EXPECT_LT(monopulse_bearing_rad(x1, cell(10000.0, -0.1), kLambda, kSpacing, 0.0F), -0.1F);
}

TEST(Monopulse, OffsetSubtractedAndImpossiblePhasesClampedToNinetyDegrees) {
  const std::uint32_t x1 = cell(10000.0, 0.0);
  const std::uint32_t x2 = cell(10000.0, 0.5);
  const float plain = monopulse_bearing_rad(x1, x2, kLambda, kSpacing, 0.0F);
  EXPECT_NEAR(monopulse_bearing_rad(x1, x2, kLambda, kSpacing, 10.0F), plain - 10.0 * M_PI / 180.0, 1e-6);
  EXPECT_NEAR(monopulse_bearing_rad(x1, x2, kLambda, kSpacing, -5.0F), plain + 5.0 * M_PI / 180.0, 1e-6);
  // A phase difference larger than 2 pi d / lambda allows (d = 1 mm: 0.51 rad at 90 degrees).
  EXPECT_NEAR(monopulse_bearing_rad(x1, cell(10000.0, 1.0), kLambda, 0.001F, 0.0F), M_PI / 2.0, 1e-6);
  EXPECT_NEAR(monopulse_bearing_rad(x1, cell(10000.0, -1.0), kLambda, 0.001F, 0.0F), -M_PI / 2.0, 1e-6);
  // Equal phases: boresight.
  EXPECT_EQ(monopulse_bearing_rad(x1, x1, kLambda, kSpacing, 0.0F), 0.0F);
}

// monopulse_ambiguous against its definition in double: three range cells
// (the hit's bin in the middle), misfit 1 - 2 |R12| / (R11 + R22) above
// kMaxBearingMisfit. The middle cell at the largest cube word, -32768 - 32768j
// in both RX: its X2 conj(X1) has real part 2^31, which an int sum (SMUAD)
// wraps to -2^31; one bearing there (X2 = X1 in all three cells) is still one
// bearing, and X2's phase turning from cell to cell is still two.
TEST(Monopulse, TheBearingTestHoldsAtTheLargestCubeWord) {
  const std::uint32_t extreme = simd::portable::pack(-32768, -32768);
  const float scale[3][kNumRx] = {{1.0F, 1.0F}, {0.5F, 0.5F}, {1.0F, 1.0F}};
  const auto misfit = [&](const std::uint32_t(&cells)[3][kNumRx]) {
    using simd::portable::hi;
    using simd::portable::lo;
    double r11 = 0.0, r22 = 0.0, re = 0.0, im = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double s = scale[k][0];  // both RX alike here
      const double a1 = lo(cells[k][0]) * s, b1 = hi(cells[k][0]) * s;
      const double a2 = lo(cells[k][1]) * s, b2 = hi(cells[k][1]) * s;
      r11 += a1 * a1 + b1 * b1;
      r22 += a2 * a2 + b2 * b2;
      re += a2 * a1 + b2 * b1;
      im += b2 * a1 - a2 * b1;
    }
    return 1.0 - 2.0 * std::hypot(re, im) / (r11 + r22);
  };
  // [bin][rx], one Doppler cell: RX2 one word after RX1, the next bin two.
  const std::uint32_t one[3][kNumRx] = {
      {cell(10000.0, 0.3), cell(10000.0, 0.3)}, {extreme, extreme}, {cell(12000.0, -1.0), cell(12000.0, -1.0)}};
  EXPECT_LT(misfit(one), 1e-9);
  EXPECT_FALSE(monopulse_ambiguous(&one[1][0], 1, kNumRx, &scale[1]));
  const std::uint32_t two[3][kNumRx] = {
      {cell(10000.0, 0.3), cell(10000.0, 1.3)}, {extreme, extreme}, {cell(12000.0, -1.0), cell(12000.0, 0.5)}};
  EXPECT_GT(misfit(two), kMaxBearingMisfit);
  EXPECT_TRUE(monopulse_ambiguous(&two[1][0], 1, kNumRx, &scale[1]));
}

}  // namespace
