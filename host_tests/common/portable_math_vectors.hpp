#pragma once
// The same arguments through every function of common/portable_math.hpp on
// the host (host_tests/common/test_portable_math.cpp) and on the emulated
// Cortex-M4F (host_tests/qemu/test_portable_math_on_m4.cpp): a hash of the
// result bits, which both compare with kExpectedHash. The host's value is the
// one written down here; the M4F must reproduce it bit for bit. Both
// translation units are compiled with -ffp-contract=off, as the libraries are.
#include <bit>
#include <cstdint>

#include "common/portable_math.hpp"

namespace radavoid::test::portable_math_vectors {

inline constexpr std::uint32_t kExpectedHash = 0xC8CD90ACU;
inline constexpr int kPoints = 4096;

struct Hasher {
  std::uint32_t h = 2166136261U;  // FNV-1a
  void add(float v) noexcept {
    const std::uint32_t b = std::bit_cast<std::uint32_t>(v);
    for (unsigned k = 0; k < 32U; k += 8U) {
      h ^= (b >> k) & 0xFFU;
      h *= 16777619U;
    }
  }
};

/// The i-th of kPoints arguments spread over [lo, hi] (float arithmetic only).
inline float spread(int i, float lo, float hi) noexcept {
  return lo + (hi - lo) * (static_cast<float>(i) / static_cast<float>(kPoints - 1));
}

/// The hash of every function on kPoints arguments each, across its domain
/// (and a few arguments outside it).
inline std::uint32_t hash_all() noexcept {
  Hasher h;
  for (int i = 0; i < kPoints; ++i) {
    float s = 0.0F;
    float c = 0.0F;
    repeatable::sincosf(spread(i, -7.0F, 7.0F), s, c);
    h.add(s);
    h.add(c);
    h.add(repeatable::sinf(spread(i, -6400.0F, 6400.0F)));
    h.add(repeatable::cosf(spread(i, -100.0F, 100.0F)));
    h.add(repeatable::expf(spread(i, -104.0F, 89.0F)));
    h.add(repeatable::expf(spread(i, -2.0F, 2.0F)));
    const float pos = spread(i, 0.0F, 1.0F);
    h.add(repeatable::logf(pos * pos * pos * 1.0e3F));
    h.add(repeatable::log10f(pos * 7.0e4F));
    h.add(repeatable::logf(static_cast<float>(i + 1) * 1.0e-42F));  // subnormal arguments
    h.add(repeatable::atanf(spread(i, -50.0F, 50.0F)));
    h.add(repeatable::atan2f(spread(i, -3.0F, 3.0F), spread((i * 7) % kPoints, -2.0F, 2.0F)));
    h.add(repeatable::asinf(spread(i, -1.0F, 1.0F)));
    h.add(repeatable::fmadd(spread(i, -3.0F, 3.0F), 1.1F, -0.7F));
  }
  return h.h;
}

}  // namespace radavoid::test::portable_math_vectors
