#pragma once
/// @file
/// Single-precision elementary functions written out in basic IEEE operations,
/// so the detector, the tracker, the planner and the application compute the
/// same bits on the host and on the Cortex-M4F. The C libraries differ in the
/// last bit of these functions (glibc on the host, newlib on the target);
/// +, -, *, / and sqrt are correctly rounded on both, and so is fmadd below.
///
/// Every library that includes this header is compiled with -ffp-contract=off
/// (radavoid_dsp, radavoid_tracking, radavoid_avoidance,
/// radavoid_firmware_core), so no multiply-add is fused on one platform and
/// not on the other; the functions are always inlined, so each caller gets
/// them with its own translation unit's flags (a translation unit built with
/// contraction on, such as a test, cannot lend the libraries its copy).
///
/// Accuracy (host_tests/common/test_portable_math.cpp, against the C library's
/// double functions, in units in the last place of the float result):
/// (measured maximum, asserted bound)
///   log10f  within 2e-7 absolute (relative for |log10 x| > 1), normal and subnormal x
///   logf    2.54 ulp, <= 3 ulp, every x > 0 (normal and subnormal)
///   expf    0.99 ulp, <= 1 ulp, -103 <= x <= 88.7 (subnormal results: in ulp of the smallest normal)
///   sinf, cosf, sincosf  2.01 / 2.09 ulp, <= 2.5 ulp, |x| <= kMaxTrigArgument (6 400 rad)
///   atanf   2.12 ulp, <= 2.5 ulp, every x
///   atan2f  within 4e-7 rad, asinf within 4e-7 rad
///   wrap_pi exact
/// Out of their domain: NaN in, NaN out; logf/log10f(x < 0) NaN, (+-0) -inf;
/// expf overflows to +inf above 88.72 and gives 0 below -103.97; sinf and cosf
/// of |x| > kMaxTrigArgument (and of +-inf) are NaN (the reduction would no
/// longer be exact there), which the application's finite checks catch.

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>

namespace radavoid::repeatable {

#define RADAVOID_REPEATABLE_INLINE [[nodiscard]] [[gnu::always_inline]] inline

inline constexpr float kPiF = 3.14159265358979323846F;

/// Largest |x| sinf, cosf and sincosf reduce exactly (4096 quarter turns).
inline constexpr float kMaxTrigArgument = 6400.0F;

/// a * b + c rounded once (IEEE fusedMultiplyAdd): VFMA on the Cortex-M4F,
/// the C library's correctly rounded fmaf on the host, so the same bits on
/// both. Hot loops use it explicitly where GCC would have fused on the target
/// only (the libraries are built with -ffp-contract=off).
RADAVOID_REPEATABLE_INLINE float fmadd(float a, float b, float c) noexcept {
  return std::fma(a, b, c);
}

namespace detail {

/// x = 2^e m with m in [sqrt(1/2), sqrt(2)], and ln(m); x > 0 finite.
struct LogParts {
  float e;
  float ln_m;
};
RADAVOID_REPEATABLE_INLINE LogParts log_parts(float x) noexcept {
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
  return {static_cast<float>(e), 2.0F * t * p};
}

/// Rounds |v| < 2^22 to the nearest integer (ties to even) with two exact
/// additions: no library call, the same on every IEEE single-precision unit.
RADAVOID_REPEATABLE_INLINE float round_to_integer(float v) noexcept {
  constexpr float kShifter = 12582912.0F;  // 1.5 * 2^23
  return (v + kShifter) - kShifter;
}

/// Taylor polynomials of sin and cos on |r| <= pi/4 (+ a little): the first
/// omitted terms are below 2.5e-9 relative (sin) and 1.2e-10 (cos).
RADAVOID_REPEATABLE_INLINE float sin_poly(float r) noexcept {
  const float r2 = r * r;
  float p = 1.0F / 362880.0F;
  p = p * r2 - 1.0F / 5040.0F;
  p = p * r2 + 1.0F / 120.0F;
  p = p * r2 - 1.0F / 6.0F;
  return r + r * r2 * p;
}
RADAVOID_REPEATABLE_INLINE float cos_poly(float r) noexcept {
  const float r2 = r * r;
  float p = -1.0F / 3628800.0F;
  p = p * r2 + 1.0F / 40320.0F;
  p = p * r2 - 1.0F / 720.0F;
  p = p * r2 + 1.0F / 24.0F;
  // 1 - r^2/2 + r^4 p: the small terms first, then the one rounding to 1.
  return 1.0F - (0.5F * r2 - r2 * r2 * p);
}

}  // namespace detail

/// log10(x); -inf for +-0, NaN for x < 0 or NaN, +inf for +inf.
RADAVOID_REPEATABLE_INLINE float log10f(float x) noexcept {
  if (!(x > 0.0F)) return x == 0.0F ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::quiet_NaN();
  if (x == std::numeric_limits<float>::infinity()) return x;
  const detail::LogParts l = detail::log_parts(x);
  // log10(x) = e log10(2) + ln(m) log10(e); log10(2) split in two so e x hi is exact.
  constexpr float kLog10_2Hi = 0.301025390625F;  // 4932 / 2^14: e x hi is exact
  constexpr float kLog10_2Lo = 4.6050389e-6F;    // log10(2) - hi
  constexpr float kLog10E = 0.43429448F;
  return l.e * kLog10_2Hi + (l.e * kLog10_2Lo + l.ln_m * kLog10E);
}

/// ln(x); -inf for +-0, NaN for x < 0 or NaN, +inf for +inf.
RADAVOID_REPEATABLE_INLINE float logf(float x) noexcept {
  if (!(x > 0.0F)) return x == 0.0F ? -std::numeric_limits<float>::infinity() : std::numeric_limits<float>::quiet_NaN();
  if (x == std::numeric_limits<float>::infinity()) return x;
  const detail::LogParts l = detail::log_parts(x);
  constexpr float kLn2Hi = 0.693115234375F;  // 12 significant bits: e x hi is exact
  constexpr float kLn2Lo = 3.19461833e-5F;   // ln(2) - hi
  return l.e * kLn2Hi + (l.e * kLn2Lo + l.ln_m);
}

/// e^x; +inf above 88.72, 0 below -103.97, NaN for NaN.
RADAVOID_REPEATABLE_INLINE float expf(float x) noexcept {
  if (x != x) return x;
  if (x > 88.7228394F) return std::numeric_limits<float>::infinity();
  if (x < -103.972084F) return 0.0F;
  // x = k ln2 + r, |r| <= ln2 / 2 (+ a little); k x ln2hi is exact (|k| < 2^12).
  constexpr float kInvLn2 = 1.44269502F;
  constexpr float kLn2Hi = 0.693115234375F;
  constexpr float kLn2Lo = 3.19461833e-5F;
  const float kf = detail::round_to_integer(x * kInvLn2);
  const float r = (x - kf * kLn2Hi) - kf * kLn2Lo;
  // e^r - 1 = r + r^2 (1/2 + r/6 + ... + r^6/5040): the first omitted term is < 6e-10.
  float p = 1.0F / 5040.0F;
  p = p * r + 1.0F / 720.0F;
  p = p * r + 1.0F / 120.0F;
  p = p * r + 1.0F / 24.0F;
  p = p * r + 1.0F / 6.0F;
  p = p * r + 0.5F;
  const float er = 1.0F + (r + r * r * p);
  // Scale by 2^k in two exact steps, so k down to -150 and up to 128 need no
  // subnormal or infinite power of two.
  auto k = static_cast<std::int32_t>(kf);
  const std::int32_t k1 = k / 2;
  k -= k1;
  const float s1 = std::bit_cast<float>(static_cast<std::uint32_t>(k1 + 127) << 23U);
  const float s2 = std::bit_cast<float>(static_cast<std::uint32_t>(k + 127) << 23U);
  return er * s1 * s2;
}

/// sin(x) and cos(x) together; NaN for |x| > kMaxTrigArgument, +-inf and NaN.
inline void sincosf(float x, float& sin_out, float& cos_out) noexcept;

/// sin(x); NaN for |x| > kMaxTrigArgument, +-inf and NaN.
RADAVOID_REPEATABLE_INLINE float sinf(float x) noexcept {
  float s = 0.0F;
  float c = 0.0F;
  sincosf(x, s, c);
  return s;
}

/// cos(x); NaN for |x| > kMaxTrigArgument, +-inf and NaN.
RADAVOID_REPEATABLE_INLINE float cosf(float x) noexcept {
  float s = 0.0F;
  float c = 0.0F;
  sincosf(x, s, c);
  return c;
}

[[gnu::always_inline]] inline void sincosf(float x, float& sin_out, float& cos_out) noexcept {
  if (!(x >= -kMaxTrigArgument && x <= kMaxTrigArgument)) {
    sin_out = std::numeric_limits<float>::quiet_NaN();
    cos_out = sin_out;
    return;
  }
  if (x == 0.0F) {  // sin keeps the sign of -0 (the polynomial would give +0)
    sin_out = x;
    cos_out = 1.0F;
    return;
  }
  // x = k pi/2 + r with pi/2 = P1 + P2 + P3 + P4 (8, 12, 12, 24 significant
  // bits): k P1, k P2, k P3 are exact for |k| <= 4096, and each subtraction is
  // exact (Sterbenz) exactly when r is small against the term, so r is good to
  // about 2^-56 k absolute even next to a multiple of pi/2.
  constexpr float kTwoOverPi = 0.636619747F;
  constexpr float kP1 = 1.5703125F;
  constexpr float kP2 = 4.83870506e-4F;
  constexpr float kP3 = -4.37139533e-8F;
  constexpr float kP4 = 2.56334407e-12F;
  const float kf = detail::round_to_integer(x * kTwoOverPi);
  // (k = 0: r = x itself.)
  const float r = kf == 0.0F ? x : (((x - kf * kP1) - kf * kP2) - kf * kP3) - kf * kP4;
  const float s = detail::sin_poly(r);
  const float c = detail::cos_poly(r);
  switch (static_cast<std::int32_t>(kf) & 3) {
    case 0:
      sin_out = s;
      cos_out = c;
      break;
    case 1:
      sin_out = c;
      cos_out = -s;
      break;
    case 2:
      sin_out = -s;
      cos_out = -c;
      break;
    default:
      sin_out = -c;
      cos_out = s;
      break;
  }
}

/// atan(z) for |z| <= 1.
RADAVOID_REPEATABLE_INLINE float atan_unit(float z) noexcept {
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
RADAVOID_REPEATABLE_INLINE float atan2f(float y, float x) noexcept {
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

/// atan(z) in [-pi/2, pi/2]; NaN for NaN.
RADAVOID_REPEATABLE_INLINE float atanf(float z) noexcept {
  return atan2f(z, 1.0F);
}

/// asin(s) for s in [-1, 1] (clamped), from atan2 and a correctly rounded sqrt.
RADAVOID_REPEATABLE_INLINE float asinf(float s) noexcept {
  if (s != s) return s;
  if (s > 1.0F) s = 1.0F;
  if (s < -1.0F) s = -1.0F;
  return atan2f(s, std::sqrt((1.0F - s) * (1.0F + s)));
}

/// An angle within a turn of [-pi, pi] into [-pi, pi]: a turn taken off above pi, or added below
/// -pi (|a| <= 3 pi: a difference of two angles in [0, 2 pi), or of a heading and a bearing).
/// Exact (Sterbenz: pi <= |a| <= 4 pi), so the same bits everywhere; pi and -pi both stay as they
/// are, NaN stays NaN, +-inf stays +-inf, and |a| > 3 pi is left outside [-pi, pi].
RADAVOID_REPEATABLE_INLINE float wrap_pi(float a) noexcept {
  if (a > kPiF) a -= 2.0F * kPiF;
  if (a < -kPiF) a += 2.0F * kPiF;
  return a;
}

#undef RADAVOID_REPEATABLE_INLINE

}  // namespace radavoid::repeatable
