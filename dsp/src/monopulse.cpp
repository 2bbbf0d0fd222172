#include "dsp/monopulse.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>

#include "common/physics.hpp"
#include "common/portable_math.hpp"
#include "dsp/simd.hpp"

namespace radavoid::dsp {

float monopulse_bearing_rad(std::uint32_t x1, std::uint32_t x2, float wavelength_m, float rx_spacing_m,
                            float angle_offset_deg) noexcept {
  using simd::portable::hi;
  using simd::portable::lo;
  // X2 * conj(X1): its argument is psi_rx2 - psi_rx1 (docs/interfaces.md).
  // Each product fits an int; their sum may not (two of -32768 squared), so
  // the sums are taken in float.
  const float re = static_cast<float>(lo(x2) * lo(x1)) + static_cast<float>(hi(x2) * hi(x1));
  const float im = static_cast<float>(hi(x2) * lo(x1)) - static_cast<float>(lo(x2) * hi(x1));
  const float dpsi = repeatable::atan2f(im, re);
  const float s = std::clamp(dpsi * wavelength_m / (2.0F * kPi * rx_spacing_m), -1.0F, 1.0F);
  return repeatable::asinf(s) - angle_offset_deg * (kPi / 180.0F);
}

bool monopulse_ambiguous(const std::uint32_t* rx1, std::size_t rx2_offset, std::size_t bin_stride,
                         const float (*scale)[kNumRx]) noexcept {
  // Per range cell b - 1, b, b + 1: |X1|^2 + |X2|^2 and X2 conj(X1).
  float power[3];
  float re[3];
  float im[3];
  const std::uint32_t* c = rx1 - bin_stride;
  for (int k = -1; k <= 1; ++k, c += bin_stride) {
    const std::uint32_t x1 = c[0];
    const std::uint32_t x2 = c[rx2_offset];
    const float s1 = scale[k][0];
    const float s2 = scale[k][1];
    const float s12 = s1 * s2;
    // |X1|^2, |X2|^2 (as the power map: unsigned), and X2 conj(X1) with its
    // imaginary part negated (X1's halves swapped): the same |R12|.
    const auto p1 = static_cast<std::uint32_t>(simd::smuad(x1, x1));
    const auto p2 = static_cast<std::uint32_t>(simd::smuad(x2, x2));
    const std::uint32_t x1_swapped = (x1 >> 16U) | (x1 << 16U);
    power[k + 1] = static_cast<float>(p1) * (s1 * s1) + static_cast<float>(p2) * (s2 * s2);
    // X2 conj(X1)'s real part wraps (as SMUAD does) only for two products of
    // -32768 squared, 2^31 read as -2^31: no true sum reaches -2^31
    // (2 x -32768 x 32767 at least), so that one value is read back as 2^31.
    const std::int32_t dot = simd::smuad(x2, x1);
    re[k + 1] = (dot == std::numeric_limits<std::int32_t>::min() ? 2147483648.0F : static_cast<float>(dot)) * s12;
    im[k + 1] = static_cast<float>(simd::smusd(x2, x1_swapped)) * s12;
  }
  // Over the hit's cell and one neighbour: 2 |R12| < (1 - misfit) (R11 + R22),
  // squared (both sides >= 0). Ambiguous when neither neighbour fits: another
  // reflector's main lobe in one neighbour (a pole 1.5 cells nearer) is not
  // this cell's second bearing.
  const auto misfit = [&](int k) {
    const float fit = (1.0F - kMaxBearingMisfit) * (power[1] + power[k]);
    const float x = re[1] + re[k];
    const float y = im[1] + im[k];
    return 4.0F * (x * x + y * y) < fit * fit;
  };
  return misfit(0) && misfit(2);
}

}  // namespace radavoid::dsp
