#pragma once
/// @file
/// The one place where the Cortex-M4 DSP instructions are chosen. Each
/// function below is one instruction on a core with the DSP extension
/// (`__ARM_FEATURE_DSP`: the XMC4700 and QEMU's Cortex-M4F, through GCC's ACLE
/// intrinsics of <arm_acle.h>) and a portable C++ equivalent elsewhere (the
/// host) that gives bit-identical results for every input.
///
/// Packed complex q15 words: real part in bits 15..0, imaginary in 31..16
/// (the layout of CMSIS-DSP's q15 complex buffers).

#include <cstdint>
#include <cstring>

#if defined(__ARM_FEATURE_DSP) && __ARM_FEATURE_DSP
#include <arm_acle.h>
#define RADAVOID_DSP_INTRINSICS 1
#else
#define RADAVOID_DSP_INTRINSICS 0
#endif

namespace radavoid::dsp::simd {

using u32 = std::uint32_t;

namespace portable {
[[nodiscard]] constexpr std::int32_t lo(u32 x) noexcept {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(x & 0xFFFFU));
}
[[nodiscard]] constexpr std::int32_t hi(u32 x) noexcept {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(x >> 16));
}
[[nodiscard]] constexpr u32 pack(std::int32_t l, std::int32_t h) noexcept {
  return (static_cast<u32>(l) & 0xFFFFU) | (static_cast<u32>(h) << 16);
}
[[nodiscard]] constexpr std::int32_t sat16(std::int32_t v) noexcept {
  return v > 32767 ? 32767 : (v < -32768 ? -32768 : v);
}
}  // namespace portable

#if RADAVOID_DSP_INTRINSICS
/// Lane-wise saturating add / subtract.
[[nodiscard]] inline u32 qadd16(u32 a, u32 b) noexcept {
  return static_cast<u32>(__qadd16(static_cast<int16x2_t>(a), static_cast<int16x2_t>(b)));
}
[[nodiscard]] inline u32 qsub16(u32 a, u32 b) noexcept {
  return static_cast<u32>(__qsub16(static_cast<int16x2_t>(a), static_cast<int16x2_t>(b)));
}
/// Lane-wise halving add / subtract ((a + b) >> 1, floor).
[[nodiscard]] inline u32 shadd16(u32 a, u32 b) noexcept {
  return static_cast<u32>(__shadd16(static_cast<int16x2_t>(a), static_cast<int16x2_t>(b)));
}
[[nodiscard]] inline u32 shsub16(u32 a, u32 b) noexcept {
  return static_cast<u32>(__shsub16(static_cast<int16x2_t>(a), static_cast<int16x2_t>(b)));
}
[[nodiscard]] inline u32 shsax(u32 a, u32 b) noexcept {
  return static_cast<u32>(__shsax(static_cast<int16x2_t>(a), static_cast<int16x2_t>(b)));
}
[[nodiscard]] inline u32 shasx(u32 a, u32 b) noexcept {
  return static_cast<u32>(__shasx(static_cast<int16x2_t>(a), static_cast<int16x2_t>(b)));
}
/// Exchange, add/subtract: lo = sat(a.lo + b.hi), hi = sat(a.hi - b.lo) (a * -j*b added).
[[nodiscard]] inline u32 qsax(u32 a, u32 b) noexcept {
  return static_cast<u32>(__qsax(static_cast<int16x2_t>(a), static_cast<int16x2_t>(b)));
}
/// lo = sat(a.lo - b.hi), hi = sat(a.hi + b.lo) (a + j*b).
[[nodiscard]] inline u32 qasx(u32 a, u32 b) noexcept {
  return static_cast<u32>(__qasx(static_cast<int16x2_t>(a), static_cast<int16x2_t>(b)));
}
/// Dual multiply: a.lo*b.lo + a.hi*b.hi; a.lo*b.lo - a.hi*b.hi; a.lo*b.hi + a.hi*b.lo.
[[nodiscard]] inline std::int32_t smuad(u32 a, u32 b) noexcept {
  return __smuad(static_cast<int16x2_t>(a), static_cast<int16x2_t>(b));
}
[[nodiscard]] inline std::int32_t smusd(u32 a, u32 b) noexcept {
  return __smusd(static_cast<int16x2_t>(a), static_cast<int16x2_t>(b));
}
[[nodiscard]] inline std::int32_t smuadx(u32 a, u32 b) noexcept {
  return __smuadx(static_cast<int16x2_t>(a), static_cast<int16x2_t>(b));
}
/// Lane-wise wrapping subtract (SSUB16 / USUB16 give the same lanes).
[[nodiscard]] inline u32 sub16(u32 a, u32 b) noexcept {
  return static_cast<u32>(__ssub16(static_cast<int16x2_t>(a), static_cast<int16x2_t>(b)));
}
/// Lane-wise unsigned saturating subtract: a - b per lane, 0 where b > a.
[[nodiscard]] inline u32 uqsub16(u32 a, u32 b) noexcept {
  return static_cast<u32>(__uqsub16(static_cast<uint16x2_t>(a), static_cast<uint16x2_t>(b)));
}
/// Lane-wise wrapping add (SADD16 / UADD16 give the same lanes).
[[nodiscard]] inline u32 add16(u32 a, u32 b) noexcept {
  return static_cast<u32>(__uadd16(static_cast<uint16x2_t>(a), static_cast<uint16x2_t>(b)));
}
/// Each signed lane saturated to 0..1 (USAT16 #1): 1 where the lane is >= 1, else 0.
[[nodiscard]] inline u32 usat16_1(u32 a) noexcept {
  // The builtin itself: arm_acle.h's __usat16 macro stores the builtin's
  // unsigned result in a signed variable (-Wsign-conversion).
  return static_cast<u32>(__builtin_arm_usat16(static_cast<int16x2_t>(a), 1));
}
/// a.lo*b.lo + a.hi*b.hi + acc.
[[nodiscard]] inline std::int32_t smlad(u32 a, u32 b, std::int32_t acc) noexcept {
  return __smlad(static_cast<int16x2_t>(a), static_cast<int16x2_t>(b), acc);
}
/// The same with an accumulator: a.lo*b.lo - a.hi*b.hi + acc; a.lo*b.hi + a.hi*b.lo + acc.
[[nodiscard]] inline std::int32_t smlsd(u32 a, u32 b, std::int32_t acc) noexcept {
  return __smlsd(static_cast<int16x2_t>(a), static_cast<int16x2_t>(b), acc);
}
[[nodiscard]] inline std::int32_t smladx(u32 a, u32 b, std::int32_t acc) noexcept {
  return __smladx(static_cast<int16x2_t>(a), static_cast<int16x2_t>(b), acc);
}
#else
[[nodiscard]] constexpr u32 qadd16(u32 a, u32 b) noexcept {
  using namespace portable;
  return pack(sat16(lo(a) + lo(b)), sat16(hi(a) + hi(b)));
}
[[nodiscard]] constexpr u32 qsub16(u32 a, u32 b) noexcept {
  using namespace portable;
  return pack(sat16(lo(a) - lo(b)), sat16(hi(a) - hi(b)));
}
[[nodiscard]] constexpr u32 shadd16(u32 a, u32 b) noexcept {
  using namespace portable;
  return pack((lo(a) + lo(b)) >> 1, (hi(a) + hi(b)) >> 1);
}
[[nodiscard]] constexpr u32 shsub16(u32 a, u32 b) noexcept {
  using namespace portable;
  return pack((lo(a) - lo(b)) >> 1, (hi(a) - hi(b)) >> 1);
}
[[nodiscard]] constexpr u32 qsax(u32 a, u32 b) noexcept {
  using namespace portable;
  return pack(sat16(lo(a) + hi(b)), sat16(hi(a) - lo(b)));
}
[[nodiscard]] constexpr u32 qasx(u32 a, u32 b) noexcept {
  using namespace portable;
  return pack(sat16(lo(a) - hi(b)), sat16(hi(a) + lo(b)));
}
[[nodiscard]] constexpr u32 shsax(u32 a, u32 b) noexcept {
  using namespace portable;
  return pack((lo(a) + hi(b)) >> 1, (hi(a) - lo(b)) >> 1);
}
[[nodiscard]] constexpr u32 shasx(u32 a, u32 b) noexcept {
  using namespace portable;
  return pack((lo(a) - hi(b)) >> 1, (hi(a) + lo(b)) >> 1);
}
// The sums below cannot leave int32 except for smuad(0x80008000, 0x80008000)
// (2^31), where the instruction wraps (and sets Q): wrap the same way.
[[nodiscard]] constexpr std::int32_t smuad(u32 a, u32 b) noexcept {
  using namespace portable;
  return static_cast<std::int32_t>(static_cast<u32>(lo(a) * lo(b)) + static_cast<u32>(hi(a) * hi(b)));
}
[[nodiscard]] constexpr std::int32_t smusd(u32 a, u32 b) noexcept {
  using namespace portable;
  return lo(a) * lo(b) - hi(a) * hi(b);
}
[[nodiscard]] constexpr std::int32_t smuadx(u32 a, u32 b) noexcept {
  using namespace portable;
  return static_cast<std::int32_t>(static_cast<u32>(lo(a) * hi(b)) + static_cast<u32>(hi(a) * lo(b)));
}
[[nodiscard]] constexpr u32 sub16(u32 a, u32 b) noexcept {
  using namespace portable;
  return pack(lo(a) - lo(b), hi(a) - hi(b));
}
[[nodiscard]] constexpr u32 uqsub16(u32 a, u32 b) noexcept {
  const u32 al = a & 0xFFFFU;
  const u32 bl = b & 0xFFFFU;
  const u32 ah = a >> 16;
  const u32 bh = b >> 16;
  return (al > bl ? al - bl : 0U) | ((ah > bh ? ah - bh : 0U) << 16);
}
[[nodiscard]] constexpr u32 add16(u32 a, u32 b) noexcept {
  return ((a + b) & 0xFFFFU) | (((a >> 16) + (b >> 16)) << 16);
}
[[nodiscard]] constexpr u32 usat16_1(u32 a) noexcept {
  using namespace portable;
  return (lo(a) >= 1 ? 1U : 0U) | (hi(a) >= 1 ? 0x10000U : 0U);
}
// Only called with |products| < 2^30 and a small accumulator: no wrap.
[[nodiscard]] constexpr std::int32_t smlad(u32 a, u32 b, std::int32_t acc) noexcept {
  using namespace portable;
  return lo(a) * lo(b) + hi(a) * hi(b) + acc;
}
[[nodiscard]] constexpr std::int32_t smlsd(u32 a, u32 b, std::int32_t acc) noexcept {
  using namespace portable;
  return lo(a) * lo(b) - hi(a) * hi(b) + acc;
}
[[nodiscard]] constexpr std::int32_t smladx(u32 a, u32 b, std::int32_t acc) noexcept {
  using namespace portable;
  return lo(a) * hi(b) + hi(a) * lo(b) + acc;
}
#endif

/// Packs two 32-bit products (q30, from smlsd/smladx) as q15: lo = re >> 15,
/// hi = im >> 15 (truncation; the callers add 2^14 first to round), as
/// `ASR t, re, #15; PKHBT rd, t, im, LSL #1`.
#if RADAVOID_DSP_INTRINSICS
[[nodiscard]] inline u32 pack_q30(std::int32_t re, std::int32_t im) noexcept {
  u32 r;
  asm("pkhbt %0, %1, %2, lsl #1" : "=r"(r) : "r"(re >> 15), "r"(im));
  return r;
}
#else
[[nodiscard]] constexpr u32 pack_q30(std::int32_t re, std::int32_t im) noexcept {
  return (static_cast<u32>(re >> 15) & 0xFFFFU) | ((static_cast<u32>(im) << 1) & 0xFFFF0000U);
}
#endif

/// 16 x 16 products of chosen halves, bottom x bottom and top x top (GCC
/// emits SMULBB / SMULTT for these on the Cortex-M4; GCC 12's <arm_acle.h>
/// has no intrinsic for them).
[[nodiscard]] constexpr std::int32_t smulbb(u32 a, u32 b) noexcept {
  return portable::lo(a) * portable::lo(b);
}
[[nodiscard]] constexpr std::int32_t smultt(u32 a, u32 b) noexcept {
  return portable::hi(a) * portable::hi(b);
}

/// Packs re >> 12 and im >> 12 (|values| < 2^27) as q15, as
/// `ASR t, re, #12; PKHBT rd, t, im, LSL #4`.
#if RADAVOID_DSP_INTRINSICS
[[nodiscard]] inline u32 pack_shr12(std::int32_t re, std::int32_t im) noexcept {
  u32 r;
  asm("pkhbt %0, %1, %2, lsl #4" : "=r"(r) : "r"(re >> 12), "r"(im));
  return r;
}
#else
[[nodiscard]] constexpr u32 pack_shr12(std::int32_t re, std::int32_t im) noexcept {
  return (static_cast<u32>(re >> 12) & 0xFFFFU) | ((static_cast<u32>(im) << 4) & 0xFFFF0000U);
}
#endif

/// Packs re >> s and im >> s (s = 0..12, both results fit in 16 bits) as q15,
/// as `ASR t, re, s; LSL u, im, 16 - s; PKHBT rd, t, u`.
#if RADAVOID_DSP_INTRINSICS
[[nodiscard]] inline u32 pack_shr(std::int32_t re, std::int32_t im, unsigned s) noexcept {
  u32 r;
  asm("pkhbt %0, %1, %2" : "=r"(r) : "r"(re >> s), "r"(static_cast<u32>(im) << (16U - s)));
  return r;
}
#else
[[nodiscard]] constexpr u32 pack_shr(std::int32_t re, std::int32_t im, unsigned s) noexcept {
  return (static_cast<u32>(re >> s) & 0xFFFFU) | ((static_cast<u32>(im) << (16U - s)) & 0xFFFF0000U);
}
#endif

/// 32 x 16 bit products, the top 32 bits of the 48-bit result:
/// (a * b.lo) >> 16 and (a * b.hi) >> 16 (SMULWB / SMULWT).
#if RADAVOID_DSP_INTRINSICS
[[nodiscard]] inline std::int32_t smulwb(std::int32_t a, u32 b) noexcept {
  std::int32_t r;
  asm("smulwb %0, %1, %2" : "=r"(r) : "r"(a), "r"(b));
  return r;
}
[[nodiscard]] inline std::int32_t smulwt(std::int32_t a, u32 b) noexcept {
  std::int32_t r;
  asm("smulwt %0, %1, %2" : "=r"(r) : "r"(a), "r"(b));
  return r;
}
#else
[[nodiscard]] constexpr std::int32_t smulwb(std::int32_t a, u32 b) noexcept {
  return static_cast<std::int32_t>((static_cast<std::int64_t>(a) * portable::lo(b)) >> 16);
}
[[nodiscard]] constexpr std::int32_t smulwt(std::int32_t a, u32 b) noexcept {
  return static_cast<std::int32_t>((static_cast<std::int64_t>(a) * portable::hi(b)) >> 16);
}
#endif

/// Packs the low halves of re and im as one word (`PKHBT rd, re, im, LSL #16`).
#if RADAVOID_DSP_INTRINSICS
[[nodiscard]] inline u32 pack16(std::int32_t re, std::int32_t im) noexcept {
  u32 r;
  asm("pkhbt %0, %1, %2, lsl #16" : "=r"(r) : "r"(re), "r"(im));
  return r;
}
#else
[[nodiscard]] constexpr u32 pack16(std::int32_t re, std::int32_t im) noexcept {
  return portable::pack(re, im);
}
#endif

/// Lane-wise shift left of both halves by s (the caller guarantees no overflow).
[[nodiscard]] constexpr u32 lsl16(u32 x, unsigned s) noexcept {
  return portable::pack(portable::lo(x) * (1 << s), portable::hi(x) * (1 << s));
}

/// Lane-wise arithmetic shift right of both halves by s (0..15).
[[nodiscard]] constexpr u32 asr16(u32 x, unsigned s) noexcept {
  return portable::pack(portable::lo(x) >> s, portable::hi(x) >> s);
}

/// Two 16-bit codes as one word, p[0] in the low lane (a plain LDR on the
/// target, which the Cortex-M4 allows unaligned).
[[nodiscard]] inline u32 load_pair(const std::uint16_t* p) noexcept {
  u32 w;
  std::memcpy(&w, p, sizeof(w));
  return w;
}

/// Four consecutive words from a word-aligned p (one LDM on the target, which
/// fills its registers in ascending order: four fixed ones).
#if RADAVOID_DSP_INTRINSICS
[[gnu::always_inline]] inline void load4(const u32* p, u32& a, u32& b, u32& c, u32& d) noexcept {
  register u32 r0 asm("r2");
  register u32 r1 asm("r3");
  register u32 r2 asm("r4");
  register u32 r3 asm("r5");
  asm("ldm %[p], {%[a], %[b], %[c], %[d]}"
      : [a] "=r"(r0), [b] "=r"(r1), [c] "=r"(r2), [d] "=r"(r3)
      : [p] "r"(p), "m"(*reinterpret_cast<const u32(*)[4]>(p)));
  a = r0;
  b = r1;
  c = r2;
  d = r3;
}
#else
inline void load4(const u32* p, u32& a, u32& b, u32& c, u32& d) noexcept {
  a = p[0];
  b = p[1];
  c = p[2];
  d = p[3];
}
#endif

/// Four words to a word-aligned p, a to p[0] (one STM on the target).
#if RADAVOID_DSP_INTRINSICS
[[gnu::always_inline]] inline void store4(u32* p, u32 a, u32 b, u32 c, u32 d) noexcept {
  register u32 r0 asm("r2") = a;
  register u32 r1 asm("r3") = b;
  register u32 r2 asm("r4") = c;
  register u32 r3 asm("r5") = d;
  asm("stm %[p], {%[a], %[b], %[c], %[d]}"
      : "=m"(*reinterpret_cast<u32(*)[4]>(p))
      : [p] "r"(p), [a] "r"(r0), [b] "r"(r1), [c] "r"(r2), [d] "r"(r3));
}
#else
inline void store4(u32* p, u32 a, u32 b, u32 c, u32 d) noexcept {
  p[0] = a;
  p[1] = b;
  p[2] = c;
  p[3] = d;
}
#endif

/// Bits that reveal how many lanes' magnitudes use: OR these over a block,
/// then `headroom_bits()` says how many redundant sign bits every lane had.
[[nodiscard]] constexpr u32 magnitude_bits(u32 x) noexcept {
  return x ^ (x << 1);
}

/// Redundant sign bits common to every lane of every word whose
/// magnitude_bits() were OR-ed into `acc` (15 for an all-zero block).
[[nodiscard]] constexpr unsigned headroom_bits(u32 acc) noexcept {
  const u32 m = (acc & 0xFFFEFFFEU);             // bit 16 mixes lanes, bit 0 is meaningless
  const u32 either = (m & 0xFFFFU) | (m >> 16);  // bit b set: some lane differs between bits b and b-1
  // The highest differing pair (b, b-1) leaves 15 - b redundant sign bits
  // (CLZ on the target: 31 - clz = b).
  return either == 0U ? 15U : 15U - (31U - static_cast<unsigned>(__builtin_clz(either)));
}

}  // namespace radavoid::dsp::simd
