#pragma once
/// @file
/// Single-precision log10, atan2 and asin written out in basic IEEE
/// operations, so the detector gives bit-identical detections on the host and
/// on the Cortex-M4F (issue 8). The C libraries differ in the last bit of
/// these functions (glibc on the host, newlib on the target); +, -, *, / and
/// sqrt are correctly rounded on both. The detector's library is compiled with
/// -ffp-contract=off (dsp/CMakeLists.txt), so no multiply-add is fused on one
/// platform and not on the other.
///
/// Accuracy (host_tests/dsp/test_portable_math.cpp, against the double
/// functions): log10 within 2e-7 absolute for normal arguments, atan2 within
/// 4e-7 rad, asin within 4e-7 rad.

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace radavoid::dsp::repeatable {

inline constexpr float kPiF = 3.14159265358979323846F;

/// a * b + c rounded once (IEEE fusedMultiplyAdd): VFMA on the Cortex-M4F,
/// the C library's correctly rounded fmaf on the host, so the same bits on
/// both. The detector's hot loops use it explicitly where GCC would have fused
/// on the target only (the library is built with -ffp-contract=off).
[[nodiscard]] inline float fmadd(float a, float b, float c) noexcept { return std::fma(a, b, c); }

/// log10(x); -inf for +-0, NaN for x < 0 or NaN, +inf for +inf.
[[nodiscard]] inline float log10f(float x) noexcept {
  if (!(x > 0.0F)) return x == 0.0F ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::quiet_NaN();
  if (x == std::numeric_limits<float>::infinity()) return x;
  std::int32_t e = 0;
  if (x < std::numeric_limits<float>::min()) {  // subnormal: scale by 2^24 (exact)
    x *= 16777216.0F;
    e = -24;
  }
  const std::uint32_t bits = std::bit_cast<std::uint32_t>(x);
  e += static_cast<std::int32_t>(bits >> 23U) - 127;
  float m = std::bit_cast<float>((bits & 0x007FFFFFU) | 0x3F800000U);  // [1, 2)
  if (m > 1.41421356F) {
    m *= 0.5F;
    ++e;
  }
  // ln(m) = 2 atanh(t), t = (m - 1) / (m + 1), |t| <= 0.1716: the series to
  // t^11 leaves < 2e-10.
  const float t = (m - 1.0F) / (m + 1.0F);
  const float t2 = t * t;
  float p = 1.0F / 11.0F;
  p = p * t2 + 1.0F / 9.0F;
  p = p * t2 + 1.0F / 7.0F;
  p = p * t2 + 1.0F / 5.0F;
  p = p * t2 + 1.0F / 3.0F;
  p = p * t2 + 1.0F;
  const float ln_m = 2.0F * t * p;
  // log10(x) = e log10(2) + ln(m) log10(e); log10(2) split in two so e x hi is exact.
  constexpr float kLog10_2Hi = 0.301025390625F;  // 4932 / 2^14: e x hi is exact
  constexpr float kLog10_2Lo = 4.6050389e-6F;  // log10(2) - hi
  constexpr float kLog10E = 0.43429448F;
  const auto ef = static_cast<float>(e);
  return ef * kLog10_2Hi + (ef * kLog10_2Lo + ln_m * kLog10E);
}

/// atan(z) for |z| <= 1.
[[nodiscard]] inline float atan_unit(float z) noexcept {
  // Reduce to |u| <= tan(pi/12) with atan(z) = pi/6 + atan((z - 1/sqrt3) / (1 + z/sqrt3)).
  constexpr float kTanPi12 = 0.26794919F;
  constexpr float kInvSqrt3 = 0.57735027F;
  const bool neg = z < 0.0F;
  float a = neg ? -z : z;
  float base = 0.0F;
  if (a > kTanPi12) {
    a = (a - kInvSqrt3) / (1.0F + a * kInvSqrt3);
    base = kPiF / 6.0F;
  }
  // atan(u) = u - u^3/3 + ... - u^11/11 + u^13/13: the next term is < 1e-9.
  const float u2 = a * a;
  float p = 1.0F / 13.0F;
  p = p * u2 - 1.0F / 11.0F;
  p = p * u2 + 1.0F / 9.0F;
  p = p * u2 - 1.0F / 7.0F;
  p = p * u2 + 1.0F / 5.0F;
  p = p * u2 - 1.0F / 3.0F;
  const float r = base + (a + a * u2 * p);
  return neg ? -r : r;
}

/// atan2(y, x) in [-pi, pi]; 0 for (0, 0), NaN when either is NaN.
[[nodiscard]] inline float atan2f(float y, float x) noexcept {
  if (y != y || x != x) return std::numeric_limits<float>::quiet_NaN();
  const float ax = x < 0.0F ? -x : x;
  const float ay = y < 0.0F ? -y : y;
  if (ax == 0.0F && ay == 0.0F) return 0.0F;
  float r = 0.0F;
  if (ay <= ax) {
    r = ax == std::numeric_limits<float>::infinity() ? (ay == ax ? kPiF / 4.0F : 0.0F) : atan_unit(ay / ax);
  } else {
    r = kPiF / 2.0F - atan_unit(ax / ay);
  }
  if (x < 0.0F) r = kPiF - r;
  return y < 0.0F ? -r : r;
}

/// asin(s) for s in [-1, 1] (clamped), from atan2 and a correctly rounded sqrt.
[[nodiscard]] inline float asinf(float s) noexcept {
  if (s != s) return s;
  if (s > 1.0F) s = 1.0F;
  if (s < -1.0F) s = -1.0F;
  return atan2f(s, std::sqrt((1.0F - s) * (1.0F + s)));
}

}  // namespace radavoid::dsp::repeatable
