#include "dsp/window.hpp"

#include <algorithm>
#include <cmath>

#include "common/physics.hpp"

namespace radavoid::dsp {

float window_value(WindowKind kind, std::uint32_t n, std::uint32_t len) noexcept {
  if (len == 0U) return 0.0F;
  const float x = 2.0F * kPi * static_cast<float>(n) / static_cast<float>(len);
  switch (kind) {
    case WindowKind::kRectangular:
      return 1.0F;
    case WindowKind::kHann:
      return 0.5F - 0.5F * std::cos(x);
    case WindowKind::kBlackman:
      return 0.42F - 0.5F * std::cos(x) + 0.08F * std::cos(2.0F * x);
    case WindowKind::kBlackmanHarris:
      return 0.35875F - 0.48829F * std::cos(x) + 0.14128F * std::cos(2.0F * x) - 0.01168F * std::cos(3.0F * x);
    case WindowKind::kChebyshev:
      return 0.0F;
  }
  return 0.0F;
}

namespace {

// Chebyshev polynomial T_m(x) for x >= 0.
float chebyshev_poly(std::uint32_t m, float x) noexcept {
  const auto mf = static_cast<float>(m);
  if (x <= 1.0F) return std::cos(mf * std::acos(x));
  return std::cosh(mf * std::acosh(x));
}

// The Dolph-Chebyshev window of length len, order m = len - 1, for the
// sidelobe ratio r = 10^(A / 20): its spectrum sampled at theta_k = 2 pi k / len
// is W_k = T_m(x0 cos(pi k / len)), x0 = cosh(acosh(r) / m), and the window is
// the inverse DFT centred at m / 2. W_(len-k) cos(.) equals W_k cos(.) (both
// signs flip together) and W_(len/2) = T_m(0) = 0 for even len, so
//   w(n) ~ W_0 + 2 sum_(k=1)^((len-1)/2) W_k cos(pi k (2n - m) / len)
// (unnormalised). The angle's index is reduced in integers (exact for any len).
float chebyshev_value(std::uint32_t n, std::uint32_t len, float x0, float r) noexcept {
  const std::uint32_t m = len - 1U;
  const std::uint32_t q = 2U * n >= m ? 2U * n - m : m - 2U * n;  // cos is even
  float sum = r;                                                  // W_0 = T_m(x0) = r
  for (std::uint32_t k = 1; 2U * k < len; ++k) {
    const std::uint32_t p = (k * q) % (2U * len);  // angle pi p / len in [0, 2 pi)
    const float wk = chebyshev_poly(m, x0 * std::cos(kPi * static_cast<float>(k) / static_cast<float>(len)));
    sum += 2.0F * wk * std::cos(kPi * static_cast<float>(p) / static_cast<float>(len));
  }
  return sum;
}

bool design_chebyshev(std::span<std::int16_t> out, float sidelobe_db) noexcept {
  const auto len = static_cast<std::uint32_t>(out.size());
  if (len < 2U || !(sidelobe_db >= kMinChebyshevSidelobeDb && sidelobe_db <= kMaxChebyshevSidelobeDb)) return false;
  const float r = std::pow(10.0F, sidelobe_db / 20.0F);
  const float x0 = std::cosh(std::acosh(r) / static_cast<float>(len - 1U));
  // Symmetric: compute the first half, mirror. Normalise to the largest value.
  const std::uint32_t half = (len + 1U) / 2U;
  float peak = 0.0F;
  for (std::uint32_t n = 0; n < half; ++n) peak = std::max(peak, chebyshev_value(n, len, x0, r));
  if (!(peak > 0.0F)) return false;
  for (std::uint32_t n = 0; n < half; ++n) {
    float v = chebyshev_value(n, len, x0, r) / peak * 32767.0F;
    v = v < 0.0F ? 0.0F : (v > 32767.0F ? 32767.0F : v);
    const auto q = static_cast<std::int16_t>(std::lround(v));
    out[n] = q;
    out[len - 1U - n] = q;
  }
  return true;
}

}  // namespace

bool design_window(WindowKind kind, std::span<std::int16_t> out, float chebyshev_sidelobe_db) noexcept {
  if (out.empty() || static_cast<std::uint8_t>(kind) > static_cast<std::uint8_t>(WindowKind::kChebyshev)) {
    return false;
  }
  if (kind == WindowKind::kChebyshev) return design_chebyshev(out, chebyshev_sidelobe_db);
  const auto len = static_cast<std::uint32_t>(out.size());
  for (std::uint32_t n = 0; n < len; ++n) {
    float v = window_value(kind, n, len) * 32767.0F;
    v = v < 0.0F ? 0.0F : (v > 32767.0F ? 32767.0F : v);
    out[n] = static_cast<std::int16_t>(std::lround(v));
  }
  return true;
}

}  // namespace radavoid::dsp
