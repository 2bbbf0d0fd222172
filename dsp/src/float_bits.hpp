#pragma once
// Private to dsp/src: float helpers the detector's stages share.

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>

namespace radavoid::dsp::detail {

// 2^k as a float without a library call, k clamped to the normal range.
inline float pow2f(int k) noexcept {
  k = std::clamp(k, -126, 127);
  return std::bit_cast<float>(static_cast<std::uint32_t>(k + 127) << 23);
}

// The bits of a float (a plain LDR): for non-negative, non-NaN values their
// order as unsigned integers is the values' order, and an integer compare
// is cheaper than VCMP + VMRS.
inline std::uint32_t bits_of(const float* p) noexcept {
  std::uint32_t v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}

}  // namespace radavoid::dsp::detail
