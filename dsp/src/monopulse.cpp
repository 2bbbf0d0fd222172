#include "dsp/monopulse.hpp"

#include <algorithm>

#include "common/physics.hpp"
#include "common/portable_math.hpp"
#include "dsp/simd.hpp"

namespace radavoid::dsp {

float monopulse_bearing_rad(std::uint32_t x1, std::uint32_t x2, float wavelength_m, float rx_spacing_m,
                            float angle_offset_deg) noexcept {
  using simd::portable::hi;
  using simd::portable::lo;
  // X2 * conj(X1): its argument is psi_rx2 - psi_rx1 (docs/interfaces.md).
  const auto re = static_cast<float>(lo(x2) * lo(x1) + hi(x2) * hi(x1));
  const auto im = static_cast<float>(hi(x2) * lo(x1) - lo(x2) * hi(x1));
  const float dpsi = repeatable::atan2f(im, re);
  const float s = std::clamp(dpsi * wavelength_m / (2.0F * kPi * rx_spacing_m), -1.0F, 1.0F);
  return repeatable::asinf(s) - angle_offset_deg * (kPi / 180.0F);
}

}  // namespace radavoid::dsp
