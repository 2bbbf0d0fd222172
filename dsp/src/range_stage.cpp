#include "dsp/range_stage.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "common/assert.hpp"
#include "common/physics.hpp"
#include "dsp/detector.hpp"
#include "dsp/simd.hpp"
#include "dsp/window.hpp"
#include "float_bits.hpp"

namespace radavoid::dsp {
namespace {

using simd::u32;

using simd::load_pair;  // the blocks start at even offsets

// Sum, largest and smallest code of one block of n codes (n a multiple of
// 8), two codes per word: per lane max(a, b) = b + (a -sat b) and
// min(a, b) = a - (a -sat b) (the portable form; the target's below).
struct BlockScan {
  std::uint32_t sum;
  std::uint32_t max_code;
  std::uint32_t min_code;
};
inline BlockScan scan_block_portable(const std::uint16_t* p, std::uint32_t n) noexcept {
  std::int32_t sum = 0;
  u32 hi = 0U;
  u32 lo = 0xFFFFFFFFU;
  constexpr u32 kOnes = 0x00010001U;
  for (const std::uint16_t* const end = p + n; p < end; p += 8) {  // four words per iteration
    const u32 w[4] = {load_pair(p), load_pair(p + 2), load_pair(p + 4), load_pair(p + 6)};
    for (const u32 x : w) {
      sum = simd::smlad(x, kOnes, sum);  // codes < 2^15: signed lanes are the codes (else rejected)
      hi = simd::add16(hi, simd::uqsub16(x, hi));
      lo = simd::sub16(lo, simd::uqsub16(lo, x));
    }
  }
  return {static_cast<std::uint32_t>(sum), std::max(hi & 0xFFFFU, hi >> 16), std::min(lo & 0xFFFFU, lo >> 16)};
}

#if RADAVOID_DSP_INTRINSICS
// The same on the target for a word-aligned block of a multiple of 16 codes:
// eight words per iteration, read by two LDMs; per pair of words one USUB16
// and two SELs give their lane-wise maximum and minimum (the GE flags say
// which lane is larger), so four words cost 14 instructions for both extremes
// where the saturating form above costs 16, and 4 SMLADs for the sum.
inline BlockScan scan_block_words(const std::uint16_t* p, std::uint32_t n) noexcept {
  const auto* w = static_cast<const u32*>(__builtin_assume_aligned(static_cast<const void*>(p), 4));
  const u32* const end = w + n / 2U;
  std::int32_t sum = 0;
  u32 hi = 0U;
  u32 lo = 0xFFFFFFFFU;
  // LDM fills its registers in ascending order: four fixed ones.
  register u32 a asm("r2");
  register u32 b asm("r3");
  register u32 c asm("r4");
  register u32 d asm("r5");
  u32 t = 0U;
#define RADAVOID_SCAN4                                    \
  "ldmia %[w]!, {%[a], %[b], %[c], %[d]}\n\t"             \
  "smlad %[sum], %[a], %[ones], %[sum]\n\t"               \
  "smlad %[sum], %[b], %[ones], %[sum]\n\t"               \
  "smlad %[sum], %[c], %[ones], %[sum]\n\t"               \
  "smlad %[sum], %[d], %[ones], %[sum]\n\t"               \
  "usub16 %[t], %[a], %[b]\n\t" /* GE: a >= b per lane */ \
  "sel %[t], %[a], %[b]\n\t"    /* t = max(a, b) */       \
  "sel %[b], %[b], %[a]\n\t"    /* b = min(a, b) */       \
  "usub16 %[a], %[c], %[d]\n\t"                           \
  "sel %[a], %[c], %[d]\n\t" /* a = max(c, d) */          \
  "sel %[d], %[d], %[c]\n\t" /* d = min(c, d) */          \
  "usub16 %[c], %[t], %[a]\n\t"                           \
  "sel %[t], %[t], %[a]\n\t" /* t = max of the four */    \
  "usub16 %[c], %[b], %[d]\n\t"                           \
  "sel %[b], %[d], %[b]\n\t" /* b = min of the four */    \
  "usub16 %[c], %[t], %[hi]\n\t"                          \
  "sel %[hi], %[t], %[hi]\n\t"                            \
  "usub16 %[c], %[lo], %[b]\n\t"                          \
  "sel %[lo], %[b], %[lo]\n\t"
  asm volatile("1:\n\t" RADAVOID_SCAN4 RADAVOID_SCAN4
               "cmp %[w], %[end]\n\t"
               "bne 1b\n\t"
               : [w] "+r"(w), [sum] "+r"(sum), [hi] "+r"(hi), [lo] "+r"(lo), [a] "=&r"(a), [b] "=&r"(b), [c] "=&r"(c),
                 [d] "=&r"(d), [t] "=&r"(t)
               : [end] "r"(end), [ones] "r"(0x00010001U)
               : "cc", "memory");
#undef RADAVOID_SCAN4
  return {static_cast<std::uint32_t>(sum), std::max(hi & 0xFFFFU, hi >> 16), std::min(lo & 0xFFFFU, lo >> 16)};
}
#endif

// Whether the target's block kernels can read a frame's blocks: every block
// starts at an even code, so all are word-aligned when the first is.
inline bool word_blocks(const std::uint16_t* codes, std::uint32_t n) noexcept {
  return (reinterpret_cast<std::uintptr_t>(codes) & 3U) == 0U && n >= 16U && n % 16U == 0U;
}

// `words`: word_blocks() of the frame.
inline BlockScan scan_block(const std::uint16_t* p, std::uint32_t n, [[maybe_unused]] bool words) noexcept {
#if RADAVOID_DSP_INTRINSICS
  if (words) return scan_block_words(p, n);
#endif
  return scan_block_portable(p, n);
}

// Exact count of codes at 0 or 4095 in one block.
inline std::uint32_t count_clipped(const std::uint16_t* p, std::uint32_t n) noexcept {
  std::uint32_t clipped = 0;
  for (std::uint32_t k = 0; k < n; ++k) clipped += (static_cast<std::uint32_t>(p[k]) - 1U) >= 4094U ? 1U : 0U;
  return clipped;
}

// One ADC channel over the frame: the sum of its codes and its extremes.
struct ChannelScan {
  std::uint32_t sum = 0;  // at most 64 chirps x 256 codes below 2^12: < 2^26
  std::uint32_t lo = 0xFFFFU;
  std::uint32_t hi = 0U;
};
inline void add_block(ChannelScan& ch, const BlockScan& s) noexcept {
  ch.sum += s.sum;
  ch.lo = std::min(ch.lo, s.min_code);
  ch.hi = std::max(ch.hi, s.max_code);
}
// The frame's channels, and the first block (chirp x RX in the range stage's
// order) added to them.
struct FrameChannels {
  ChannelScan ch[kNumAdcChannels]{};
  std::uint32_t first_added = 0;
  bool started = false;
};
// One RX's I and Q blocks of chirp-RX block k added (out of the range stage's
// hot loop and its registers: called only on a frame that swings that far).
// The scans by value (no address taken: they stay in the hot loop's registers).
[[gnu::noinline]] void add_blocks(FrameChannels& f, std::uint32_t k, std::uint32_t ch_i, BlockScan si,
                                  BlockScan sq) noexcept {
  if (!f.started) {
    f.started = true;
    f.first_added = k;
  }
  add_block(f.ch[ch_i], si);
  add_block(f.ch[ch_i ^ 1U], sq);
}

#if RADAVOID_DSP_INTRINSICS
// count_tops<true, true> (below) on the target, over one channel's blocks of
// every chirp (`chirps` blocks of n codes, `stride` codes apart; n a multiple
// of 16, the blocks word-aligned): eight words per iteration, read by two
// LDMs, 6 instructions per word for both sides and 0.5 for the loads and the
// loop. The low top's indicators add up in bits 0..7 of each lane, the high
// top's (shifted by 8) in bits 8..15: at most n / 2 <= 128 per lane and block,
// taken out after each block. Out of line: its registers its own.
[[gnu::noinline]] void count_tops_both_words(const std::uint16_t* p, std::uint32_t n, std::uint32_t chirps,
                                             std::uint32_t stride, u32 lo_limit, u32 hi_limit, u32& n_lo2,
                                             u32& n_hi2) noexcept {
  RADAVOID_ASSERT(n >= 16U && n <= 256U && n % 16U == 0U);
  u32 lo_sum = 0U;
  u32 hi_sum = 0U;
  for (std::uint32_t k = 0; k < chirps; ++k, p += stride) {
    const auto* w = static_cast<const u32*>(__builtin_assume_aligned(static_cast<const void*>(p), 4));
    const u32* const end = w + n / 2U;
    u32 acc = 0U;
    register u32 a asm("r2");
    register u32 b asm("r3");
    register u32 c asm("r4");
    register u32 d asm("r5");
    u32 t = 0U;
    // clang-format off
#define RADAVOID_TOPS1(x)                        \
    "ssub16 %[t], %[lim_lo], " x "\n\t"          \
    "ssub16 " x ", " x ", %[lim_hi]\n\t"         \
    "usat16 %[t], #1, %[t]\n\t"                 \
    "usat16 " x ", #1, " x "\n\t"               \
    "add %[acc], %[acc], %[t]\n\t"              \
    "add %[acc], %[acc], " x ", lsl #8\n\t"
#define RADAVOID_TOPS4                                  \
    "ldmia %[w]!, {%[a], %[b], %[c], %[d]}\n\t"        \
    RADAVOID_TOPS1("%[a]") RADAVOID_TOPS1("%[b]") RADAVOID_TOPS1("%[c]") RADAVOID_TOPS1("%[d]")
    // clang-format on
    asm volatile("1:\n\t" RADAVOID_TOPS4 RADAVOID_TOPS4
                 "cmp %[w], %[end]\n\t"
                 "bne 1b\n\t"
                 : [w] "+r"(w), [acc] "+r"(acc), [a] "=&r"(a), [b] "=&r"(b), [c] "=&r"(c), [d] "=&r"(d), [t] "=&r"(t)
                 : [end] "r"(end), [lim_lo] "r"(lo_limit), [lim_hi] "r"(hi_limit)
                 : "cc", "memory");
#undef RADAVOID_TOPS4
#undef RADAVOID_TOPS1
    lo_sum += acc & 0x00FF00FFU;
    hi_sum += (acc >> 8U) & 0x00FF00FFU;
  }
  n_lo2 += lo_sum;
  n_hi2 += hi_sum;
}
#endif

// The flat-top counts of one block of n codes (n a multiple of 8, the block
// word-aligned), two codes per word: a lane of lo_limit - x or x - hi_limit is
// at least 1 exactly when the code is on that top (codes and limits below
// 2^12: no lane overflows); USAT16 #1 makes it 1 or 0, and the lanes add up
// (at most 2^15 codes per channel: no carry). Four words per iteration, read
// as two LDRDs.
template <bool kLo, bool kHi>
[[gnu::always_inline]] inline void count_tops(const std::uint16_t* p, std::uint32_t n, u32 lo_limit, u32 hi_limit,
                                              u32& n_lo2, u32& n_hi2) noexcept {
  const auto* q = static_cast<const std::uint16_t*>(__builtin_assume_aligned(p, 4));
  u32 lo_acc = n_lo2;
  u32 hi_acc = n_hi2;
  for (const std::uint16_t* const end = q + n; q < end; q += 8) {
    u32 w[4];
    std::memcpy(w, q, sizeof(w));
    for (const u32 x : w) {
      if constexpr (kLo) lo_acc += simd::usat16_1(simd::sub16(lo_limit, x));
      if constexpr (kHi) hi_acc += simd::usat16_1(simd::sub16(x, hi_limit));
    }
  }
  n_lo2 = lo_acc;
  n_hi2 = hi_acc;
}

// Codes on the flat tops of one ADC channel (ch = its block in the chirp,
// 0..3), its sum and extremes over the frame already taken by the range
// stage's own block scan: the codes within the tolerance of each extreme, a
// flat top when they hold more than the configured share and the extreme lies
// at least the configured swing from the channel's mean (a side without that
// swing is not counted at all). Codes on the rails (0, 4095) are left to
// count_clipped. One read of the channel's codes, 2 instructions per code and
// side counted (two codes per word), and none for a channel without the swing;
// only for a frame whose chirps swing that far (the caller's gate); kept out of
// line, out of the hot loop's registers.
[[gnu::noinline]] std::uint32_t count_flat_tops(const DetectorConfig& config, const std::uint16_t* codes,
                                                std::uint32_t ch, const ChannelScan& scan) noexcept {
  const std::uint32_t n = config.samples_per_chirp;
  const std::uint32_t chirps = config.chirps_per_frame;
  const std::uint32_t lo = scan.lo;
  const std::uint32_t hi = scan.hi;
  const std::uint32_t total = n * chirps;
  const std::uint32_t mean = scan.sum / total;
  const std::uint32_t swing = config.flat_top_min_swing_codes;
  const bool lo_side = mean >= lo + swing;
  const bool hi_side = hi >= mean + swing;
  if (!lo_side && !hi_side) return 0U;
  const std::uint32_t tol = config.flat_top_tolerance_codes;
  const std::uint32_t lo_top = lo + tol;                  // codes <= lo_top: on the low flat top
  const std::uint32_t hi_top = hi > tol ? hi - tol : 0U;  // codes >= hi_top: on the high one
  // Two codes per word: a lane of (lo_top + 1) - x or x - (hi_top - 1) is at
  // least 1 exactly when the code is on that top (codes and limits below 2^12:
  // no lane overflows); USAT16 #1 makes it 1 or 0, and the lanes add up (at
  // most 2^15 codes per channel: no carry). A side without its swing is not
  // read (its limit passes no lane).
  constexpr u32 kOnes = 0x00010001U;
  const u32 lo_limit = lo_side ? (lo_top + 1U) * kOnes : 0U;
  const u32 hi_limit = hi_side ? ((hi_top - 1U) & 0xFFFFU) * kOnes : 0x7FFF7FFFU;
  u32 n_lo2 = 0U;
  u32 n_hi2 = 0U;
  // Word-aligned codes (every block starts at an even code, so all of them
  // are when the first is): two words per load.
  const bool aligned = (reinterpret_cast<std::uintptr_t>(codes) & 3U) == 0U;
#if RADAVOID_DSP_INTRINSICS
  const bool words = word_blocks(codes, n) && n <= 256U && lo_side && hi_side;  // the usual saturated channel
  if (words) {
    count_tops_both_words(codes + static_cast<std::size_t>(ch) * n, n, chirps, kNumAdcChannels * n, lo_limit, hi_limit,
                          n_lo2, n_hi2);
  }
#else
  constexpr bool words = false;
#endif
  for (std::uint32_t c = 0; c < (words ? 0U : chirps); ++c) {
    const std::uint16_t* p = codes + (static_cast<std::size_t>(c) * kNumAdcChannels + ch) * n;
    if (aligned) {
      if (lo_side && hi_side) {
        count_tops<true, true>(p, n, lo_limit, hi_limit, n_lo2, n_hi2);
      } else if (lo_side) {
        count_tops<true, false>(p, n, lo_limit, hi_limit, n_lo2, n_hi2);
      } else {
        count_tops<false, true>(p, n, lo_limit, hi_limit, n_lo2, n_hi2);
      }
    } else {
      for (std::uint32_t k = 0; k < n; k += 2) {
        const u32 x = load_pair(p + k);
        if (lo_side) n_lo2 += simd::usat16_1(simd::sub16(lo_limit, x));
        if (hi_side) n_hi2 += simd::usat16_1(simd::sub16(x, hi_limit));
      }
    }
  }
  std::uint32_t n_lo = (n_lo2 & 0xFFFFU) + (n_lo2 >> 16U);
  std::uint32_t n_hi = (n_hi2 & 0xFFFFU) + (n_hi2 >> 16U);
  // Codes on the rails are count_clipped's: only a channel whose extreme is a rail has any to take out.
  if ((lo_side && lo == 0U) || (hi_side && hi >= 4095U)) {
    for (std::uint32_t c = 0; c < chirps; ++c) {
      const std::uint16_t* p = codes + (static_cast<std::size_t>(c) * kNumAdcChannels + ch) * n;
      for (std::uint32_t k = 0; k < n; ++k) {
        n_lo -= p[k] == 0U ? 1U : 0U;
        n_hi -= p[k] >= 4095U ? 1U : 0U;
      }
    }
  }
  const float least = config.flat_top_min_share * static_cast<float>(total);
  std::uint32_t flat = 0;
  if (lo_side && static_cast<float>(n_lo) > least) flat += n_lo;
  if (hi_side && static_cast<float>(n_hi) > least) flat += n_hi;
  return flat;
}

// Bits needed for v: v < 2^bits.
inline unsigned bit_width(std::uint32_t v) noexcept {
  return static_cast<unsigned>(std::bit_width(v));
}

// The leakage guard works on the map of a frame without clutter removal
// (which takes the static leakage out itself) and a known leakage path.
inline bool leakage_guard_on(const DetectorConfig& config) noexcept {
  return config.leakage_range_m > 0.0F && config.clutter_removal == ClutterRemoval::kOff;
}

}  // namespace

// Scaling: see the header.
RangeStageResult range_stage(const DetectorConfig& config, const DetectorGeometry& geom, const RangeStageTables& tables,
                             const std::uint16_t* codes, std::uint32_t* fft_buffer, std::uint32_t* cube,
                             std::int8_t (*chirp_exponent)[kNumRx]) noexcept {
  // cfft_q15_pruned's preconditions, once per frame: the size, the buffers
  // and the plan here; the input headroom (below kMaxRangeShift <= 15) and the
  // gain (a q15 Doppler weight, checked per chirp) by construction.
  static_assert(kMaxRangeShift <= 15U);
  RADAVOID_ASSERT(tables.range_log2 >= kFftMinLog2 && tables.range_log2 <= kFftMaxLog2 && fft_buffer != nullptr &&
                  cube != nullptr && tables.plan.kind_end[3] <= tables.plan.outputs.size());
  std::uint32_t any = 0;
  std::uint32_t ored = 0;
  std::uint32_t clipped = 0;
  std::uint32_t mean_power = 0;
  const std::uint32_t n = config.samples_per_chirp;
  const auto log2n = static_cast<unsigned>(std::countr_zero(n));  // n is a power of two
  const std::uint32_t chirps = config.chirps_per_frame;
  const std::uint32_t dn = geom.doppler_fft_points;
  u32* buf = fft_buffer;
  const std::uint32_t bins = geom.range_bins;
  const std::size_t cube_stride = static_cast<std::size_t>(kNumRx) * dn;
  const bool window_in_range_stage = config.clutter_removal == ClutterRemoval::kOff;
  const bool unpadded = geom.range_fft_points == n;  // the windowed first stage (no zero padding)
  // Flat tops (see the header): each channel's sum and extremes over the
  // frame, from the block scans below, once the deviations OR-ed reach the
  // minimum swing (nothing to add on a frame that never does); the blocks
  // before (chirp x RX in the loop's order) are scanned again at the end, only
  // for a frame that needs the count.
  const std::uint32_t swing = config.flat_top_min_swing_codes;
  FrameChannels channels{};
  constexpr auto kRx = static_cast<std::uint32_t>(kNumRx);
  const bool words = word_blocks(codes, n);
  // Per RX, its I and Q blocks in a chirp (the swaps applied once).
  std::uint32_t block_i[kNumRx];
  std::uint32_t block_q[kNumRx];
  for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
    const std::uint32_t phys_rx = config.rx_swap ? 1U - rx : rx;
    block_i[rx] = (2U * phys_rx + (config.iq_swap ? 1U : 0U)) * n;
    block_q[rx] = (2U * phys_rx + (config.iq_swap ? 0U : 1U)) * n;
  }
  for (std::uint32_t c = 0; c < chirps; ++c) {
    const std::uint16_t* chirp = codes + static_cast<std::size_t>(c) * n * kNumAdcChannels;
    // A chirp with Doppler weight 0 (the first of the periodic Hann and
    // Blackman windows) only needs its codes checked when no clutter mean is taken.
    const bool unused_chirp = tables.doppler_window[c] == 0 && config.clutter_removal == ClutterRemoval::kOff;
    for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
      const std::uint16_t* pi = chirp + block_i[rx];
      const std::uint16_t* pq = chirp + block_q[rx];
      const BlockScan si = scan_block(pi, n, words);
      const BlockScan sq = scan_block(pq, n, words);
      ored |= si.max_code | sq.max_code;
      if (si.min_code == 0U || si.max_code >= 4095U) clipped += count_clipped(pi, n);
      if (sq.min_code == 0U || sq.max_code >= 4095U) clipped += count_clipped(pq, n);
      const u32 mean_i = (si.sum + n / 2U) >> log2n;
      const u32 mean_q = (sq.sum + n / 2U) >> log2n;
      // The leakage guard's scale (LeakageGuard): the last chirp's channel
      // means. Unsigned: a chirp with codes over 12 bits (a rejected frame)
      // wraps here instead of overflowing; its frame never uses the scale.
      if (c + 1U == chirps) {
        const u32 di = mean_i - 2048U;
        const u32 dq = mean_q - 2048U;
        mean_power += di * di + dq * dq;
      }
      if (((si.max_code | sq.max_code) & 0xF000U) != 0U) continue;  // rejected frame: skip the arithmetic
      const std::uint32_t dev =
          std::max({si.max_code - mean_i, mean_i - si.min_code, sq.max_code - mean_q, mean_q - sq.min_code});
      any |= dev;
      if (any >= swing) [[unlikely]]
        add_blocks(channels, c * kRx + rx, block_i[rx] / n, si, sq);
      u32* dst = cube + static_cast<std::size_t>(rx) * dn + c;
      if (unused_chirp) {
        // Its Doppler weight is 0 and no clutter mean needs it: no transform
        // (the lowest exponent, so it never sets the frame's exponent).
        for (std::uint32_t b2 = 0; b2 < geom.range_bins; ++b2) dst[static_cast<std::size_t>(b2) * kNumRx * dn] = 0U;
        chirp_exponent[c][rx] = kNoChirpExponent;
        continue;
      }
      const unsigned b = bit_width(dev);
      const unsigned shift = std::min(kMaxRangeShift, b + 3U);
      const u32 mean_i2 = mean_i | (mean_i << 16);
      const u32 mean_q2 = mean_q | (mean_q << 16);
      // (d * w) >> shift as one SMULWB / SMULWT with the window scaled for this shift.
      const std::int32_t* win =
          tables.window_scaled + (std::max(shift, kMinRangeShift) - kMinRangeShift) * static_cast<std::size_t>(n);
      int e = 0;
      if (dev == 0U) {
        // A constant chirp is all zeros: the lowest exponent, so it never
        // sets the frame's exponent.
        e = kNoChirpExponent;
        for (std::uint32_t b2 = 0; b2 < bins; ++b2) dst[b2 * cube_stride] = 0U;
      } else {
        // Only the kept bins leave the last stage, straight into the cube;
        // without clutter removal times the chirp's Doppler weight,
        // (x * w) >> 15 per lane, as the Doppler stage would (the same bits).
        const std::int32_t gain = window_in_range_stage ? tables.doppler_window[c] : 32768;
        RADAVOID_ASSERT(gain >= 0);
        // Codes minus their mean fit in 13 bits; times the q15 window < 2^(b + 15): at least
        // shift - b bits of headroom (2 or 3).
        const unsigned headroom = shift - std::min(b, shift);
        if (unpadded) {
          // The window applied as the FFT's first stage reads the codes.
          cfft_q15_pruned_windowed({pi, pq, mean_i2, mean_q2, win}, buf, tables.range_log2, headroom, tables.plan, gain,
                                   dst, e);
        } else {
          const std::uint16_t* ci_codes = pi;
          const std::uint16_t* cq_codes = pq;
          u32* out = buf;
          for (const std::int32_t* const win_end = win + n; win < win_end;
               win += 4, ci_codes += 4, cq_codes += 4, out += 4) {
            const u32 ci0 = simd::sub16(load_pair(ci_codes), mean_i2);
            const u32 cq0 = simd::sub16(load_pair(cq_codes), mean_q2);
            const u32 ci1 = simd::sub16(load_pair(ci_codes + 2), mean_i2);
            const u32 cq1 = simd::sub16(load_pair(cq_codes + 2), mean_q2);
            out[0] = simd::pack16(simd::smulwb(win[0], ci0), simd::smulwb(win[0], cq0));
            out[1] = simd::pack16(simd::smulwt(win[1], ci0), simd::smulwt(win[1], cq0));
            out[2] = simd::pack16(simd::smulwb(win[2], ci1), simd::smulwb(win[2], cq1));
            out[3] = simd::pack16(simd::smulwt(win[3], ci1), simd::smulwt(win[3], cq1));
          }
          for (std::uint32_t k = n; k < geom.range_fft_points; ++k) buf[k] = 0U;
          cfft_q15_pruned_prechecked(buf, tables.range_log2, headroom, tables.plan, gain, dst, e);
        }
        e += static_cast<int>(shift) - static_cast<int>(kReferenceRangeShift);
      }
      chirp_exponent[c][rx] = static_cast<std::int8_t>(e);
    }
  }
  // Flat tops: only a frame in which some chirp's code lies at least the
  // minimum swing from its mean can hold one; `any` (the deviations OR-ed) is
  // at least the largest deviation, so this gate never misses such a frame and
  // costs a compare on the others. A rejected (invalid-code) frame skips it.
  std::uint32_t flat_top = 0;
  if (any >= swing && (ored & 0xF000U) == 0U) {
    // The blocks before the aggregation started (both channels of an RX): scanned again.
    const std::uint32_t first_added = channels.started ? channels.first_added : chirps * kRx;
    for (std::uint32_t k = 0; k < first_added; ++k) {
      const std::uint32_t rx = k % kRx;
      const std::uint32_t ch = 2U * (config.rx_swap ? 1U - rx : rx);
      const std::uint16_t* block = codes + (static_cast<std::size_t>(k / kRx) * kNumAdcChannels + ch) * n;
      add_block(channels.ch[ch], scan_block(block, n, words));
      add_block(channels.ch[ch + 1U], scan_block(block + n, n, words));
    }
    for (std::uint32_t ch = 0; ch < kNumAdcChannels; ++ch) {
      flat_top += count_flat_tops(config, codes, ch, channels.ch[ch]);
    }
  }
  return {any, ored, clipped, flat_top, mean_power};
}

// The leakage's remainder per unit chirp-mean power: a tone of the path's
// beat (theta per sample), its chirp mean 1, minus that mean, windowed, at each
// bin below kLeakageMapBins; times the Doppler window's gain at Doppler 0 and
// +-1 (the same on every chirp). At init() only: the C library's cos and sin
// are fine here.
bool design_leakage_guard(const DetectorConfig& config, const DetectorGeometry& geom,
                          std::span<const std::int16_t> range_window, std::span<const std::int16_t> doppler_window,
                          LeakageGuard& guard) noexcept {
  guard = {};
  guard.enabled = leakage_guard_on(config);
  guard.margin = std::pow(10.0F, config.leakage_guard_db / 10.0F);
  if (!guard.enabled) return true;
  const std::uint32_t n = config.samples_per_chirp;
  const std::uint32_t chirps = config.chirps_per_frame;
  RADAVOID_ASSERT(range_window.size() >= n && doppler_window.size() >= chirps && chirps <= kMaxChirpsPerFrame);
  // The window the stages apply: a closed-form kind's float value (its q15
  // table is that value rounded; the guard's bits as designed from it before),
  // a Chebyshev window's q15 table itself (no closed form per sample:
  // window_value gives 0 for it, which left every table 0 and the guard inert).
  const auto window_at = [](WindowKind kind, std::span<const std::int16_t> table, std::uint32_t k,
                            std::uint32_t len) noexcept {
    return kind == WindowKind::kChebyshev ? static_cast<float>(table[k]) / 32767.0F : window_value(kind, k, len);
  };
  const float slope_hz_per_s =
      static_cast<float>(config.bandwidth_hz) / (static_cast<float>(config.chirp_time_us) * 1e-6F);
  const float theta = 2.0F * kPi * 2.0F * config.leakage_range_m * slope_hz_per_s / kSpeedOfLight_mps /
                      static_cast<float>(config.sample_rate_hz);
  float mr = 0.0F;
  float mi = 0.0F;
  for (std::uint32_t k = 0; k < n; ++k) {
    mr += std::cos(theta * static_cast<float>(k));
    mi += std::sin(theta * static_cast<float>(k));
  }
  mr /= static_cast<float>(n);
  mi /= static_cast<float>(n);
  const float mean2 = mr * mr + mi * mi;  // > 0.5 for a path up to 0.3 m
  // The Doppler window's main lobe: a static echo's power |W(f)|^2 on a grid
  // of a quarter Doppler cell from 0 to its first local minimum (the first
  // null; the main lobe falls monotonically to it, and a sidelobe is about a
  // cell wide or wider, so the grid's first minimum lies at the null within a
  // quarter cell), the cells strictly inside it (Hann at 16 chirps: the null
  // at 2, cells +-1; a Chebyshev window of 60 dB: at 2.53, cells +-1 and +-2,
  // whose leakage the guard missed with +-1 only). Each grid point's sum by a
  // rotation per chirp (init only; the null needs no more precision). The
  // window's value per chirp taken once, for the search and the table below.
  const std::uint32_t dn = geom.doppler_fft_points;
  const std::uint32_t max_span = std::min(kLeakageMaxDopplerSpan, dn / 2U - 1U);
  float doppler_weight[kMaxChirpsPerFrame];
  for (std::uint32_t c = 0; c < chirps; ++c)
    doppler_weight[c] = window_at(config.doppler_window, doppler_window, c, chirps);
  const auto doppler_power = [&](std::uint32_t quarter_cells) noexcept {
    const float step = 2.0F * kPi * static_cast<float>(quarter_cells) / (4.0F * static_cast<float>(dn));
    const float step_re = std::cos(step);
    const float step_im = std::sin(step);
    float rot_re = 1.0F;
    float rot_im = 0.0F;
    float re = 0.0F;
    float im = 0.0F;
    for (std::uint32_t c = 0; c < chirps; ++c) {
      const float w = doppler_weight[c];
      re += w * rot_re;
      im += w * rot_im;
      const float next_re = rot_re * step_re - rot_im * step_im;
      rot_im = rot_re * step_im + rot_im * step_re;
      rot_re = next_re;
    }
    return re * re + im * im;
  };
  std::uint32_t null_quarters = 1U;
  float here = doppler_power(1U);
  for (std::uint32_t q = 2U; q <= 4U * (max_span + 1U); ++q) {
    const float next = doppler_power(q);
    if (next >= here) break;
    here = next;
    null_quarters = q;
  }
  // The cells m < the null (null_quarters / 4 cells), at least +-1.
  guard.doppler_span = std::clamp<std::uint32_t>((null_quarters + 3U) / 4U - 1U, 1U, max_span);
  const std::uint32_t cells = 2U * guard.doppler_span + 1U;
  // The Doppler window's transform at Doppler 0, +1, -1, +2, ...: one pass
  // over the chirps for them all (each sum in the same order as alone: the
  // same bits); at Doppler 0 the angle is 0 (cos 1, sin 0, as the library
  // gives them).
  float doppler_w[kLeakageDopplerCells][2] = {};
  for (std::uint32_t c = 0; c < chirps; ++c) {
    const float w = doppler_weight[c];
    doppler_w[0][0] += w * 1.0F;
    doppler_w[0][1] -= w * 0.0F;
    // Doppler -m's angle is +m's negated (exactly): one cos and sin serve
    // both, the same bits (cos even and sin odd bit for bit in glibc and
    // newlib at every angle here: c < 64, m <= 7, 16 to 64 points).
    // Not unrolled: init code, 1.4 KB of flash less.
#pragma GCC unroll 1
    for (std::uint32_t m = 1; m <= guard.doppler_span; ++m) {
      const float f = static_cast<float>(m) / static_cast<float>(dn);
      const float cos_a = std::cos(2.0F * kPi * f * static_cast<float>(c));
      const float sin_a = std::sin(2.0F * kPi * f * static_cast<float>(c));
      doppler_w[2U * m - 1U][0] += w * cos_a;
      doppler_w[2U * m - 1U][1] -= w * sin_a;
      doppler_w[2U * m][0] += w * cos_a;
      doppler_w[2U * m][1] += w * sin_a;
    }
  }
  float doppler_gain[kLeakageDopplerCells] = {};
  for (std::uint32_t m = 0; m < cells; ++m)
    doppler_gain[m] = doppler_w[m][0] * doppler_w[m][0] + doppler_w[m][1] * doppler_w[m][1];
  for (std::uint32_t m = 0; m < cells; ++m) {
    guard.doppler_ratio[m][0] = doppler_w[m][0] / doppler_w[0][0];  // W(0) is real (the window's sum)
    guard.doppler_ratio[m][1] = doppler_w[m][1] / doppler_w[0][0];
  }
  // A Doppler +-m cell is the leakage's only while it stands to its bin's
  // Doppler 0 cell as a static echo does (the Doppler window's ratio, within
  // kLeakageSpillTolerance): a mover there stands higher.
  for (std::uint32_t m = 1; m < cells; ++m)
    guard.spill_below[m] = kLeakageSpillTolerance * doppler_gain[m] / doppler_gain[0];
  // The tone, its mean taken out, windowed, transformed at each bin below
  // kLeakageMapBins: one pass over the samples for all the bins (each bin's
  // sum in the same order as alone: the same bits), the tone and the window
  // once per sample; at b k = 0 the angle is -0 (cos 1, sin -0, as the
  // library gives them).
  float zr_bin[kLeakageMapBins] = {};
  float zi_bin[kLeakageMapBins] = {};
  for (std::uint32_t k = 0; k < n; ++k) {
    const float w = window_at(config.range_window, range_window, k, n);
    const float xr = std::cos(theta * static_cast<float>(k)) - mr;
    const float xi = std::sin(theta * static_cast<float>(k)) - mi;
    // Not unrolled: init code, 0.7 KB of flash less.
#pragma GCC unroll 1
    for (std::uint32_t b = 0; b < kLeakageMapBins; ++b) {
      const float a = -2.0F * kPi * static_cast<float>(b * k) / static_cast<float>(geom.range_fft_points);
      const float cos_a = b * k == 0U ? 1.0F : std::cos(a);
      const float sin_a = b * k == 0U ? -0.0F : std::sin(a);
      zr_bin[b] += w * (xr * cos_a - xi * sin_a);
      zi_bin[b] += w * (xr * sin_a + xi * cos_a);
    }
  }
  float norm = 0.0F;
  for (std::uint32_t b = 0; b < kLeakageMapBins; ++b) {
    const float zr = zr_bin[b];
    const float zi = zi_bin[b];
    for (std::uint32_t m = 0; m < cells; ++m) {
      const float r = (zr * zr + zi * zi) / mean2 * doppler_gain[m];
      guard.remainder[b][m] = r;
      guard.clear_below[b][m] = b < kLeakageGuardBins ? guard.margin * r : r;
    }
    if (b < kLeakageGuardBins) {
      // (zr + i zi) / (mr + i mi) times the Doppler window's gain at 0 (real).
      guard.shape[b][0] = (zr * mr + zi * mi) / mean2 * doppler_w[0][0];
      guard.shape[b][1] = (zi * mr - zr * mi) / mean2 * doppler_w[0][0];
      if (b >= geom.first_bin && b < geom.first_bin + geom.range_bins) norm += guard.remainder[b][0];
    }
  }
  guard.shape_inv_norm = norm > 0.0F ? 1.0F / norm : 0.0F;
  // A guard that is on must be able to act: a finite design with some
  // leakage predicted at Doppler 0 in the bins it clears (else it would be on
  // and silently do nothing). validate()'s rules keep every valid
  // configuration here (kMinLeakageRange_m); this is what init() checks.
  bool acts = false;
  bool finite = std::isfinite(guard.shape_inv_norm);
  for (std::uint32_t b = 0; b < kLeakageMapBins; ++b) {
    acts = acts || (b < kLeakageGuardBins && guard.remainder[b][0] > 0.0F);
    for (std::uint32_t m = 0; m < cells; ++m) finite = finite && std::isfinite(guard.clear_below[b][m]);
  }
  for (std::uint32_t m = 0; m < cells; ++m) {
    finite = finite && std::isfinite(guard.spill_below[m]) && std::isfinite(guard.doppler_ratio[m][0]) &&
             std::isfinite(guard.doppler_ratio[m][1]);
  }
  return acts && finite;
}

namespace {
// subtract_leakage for a guard of Doppler span 1 (kWide false: Hann at 16
// chirps and more, the default; the same code as before the span was the
// window's) or wider (the cells +-2 .. +-doppler_span as well).
template <bool kWide>
std::uint32_t subtract_leakage_cells(const DetectorGeometry& geom, const LeakageGuard& guard, float power, float* map,
                                     std::uint32_t cancelled_bins) noexcept {
  const std::uint32_t dn = geom.doppler_fft_points;
  const std::uint32_t last = std::min<std::uint32_t>(kLeakageMapBins, geom.first_bin + geom.range_bins);
  const std::uint32_t outside = kWide ? guard.doppler_span + 1U : 2U;
  std::uint32_t cleared = 0;
  for (std::uint32_t b = geom.first_bin; b < last; ++b) {
    if (((cancelled_bins >> (b - geom.first_bin)) & 1U) != 0U) continue;
    float* row = map + static_cast<std::size_t>(b - geom.first_bin) * dn;
    // The level a cleared cell takes: the lower of the bin's Doppler
    // +-(span + 1) cells (past the Doppler window's main lobe: Hann's gain is
    // 0 at +-2), so that the cells around it see noise in their training
    // cells, not a hole.
    const float fill = std::min(row[outside], row[dn - outside]);
    const float zero_doppler = row[0];  // before it is cleared: the Doppler +-m cells' spill test
    const auto one = [&](float& cell, std::uint32_t j) {
      const float p = cell;
      const bool leakage = p < power * guard.clear_below[b][j] && (j == 0U || p < zero_doppler * guard.spill_below[j]);
      cell = leakage ? fill : std::max(p - power * guard.remainder[b][j], fill);
      cleared += leakage ? 1U : 0U;
    };
    one(row[0], 0U);
    one(row[1], 1U);
    one(row[dn - 1U], 2U);
    if constexpr (kWide) {
      for (std::uint32_t m = 2U; m <= guard.doppler_span; ++m) {
        one(row[m], 2U * m - 1U);
        one(row[dn - m], 2U * m);
      }
    }
  }
  return cleared;
}
}  // namespace

std::uint32_t subtract_leakage(const DetectorGeometry& geom, const LeakageGuard& guard, float power, float* map,
                               std::uint32_t cancelled_bins) noexcept {
  if (!guard.enabled) return 0;
  return guard.doppler_span > 1U ? subtract_leakage_cells<true>(geom, guard, power, map, cancelled_bins)
                                 : subtract_leakage_cells<false>(geom, guard, power, map, cancelled_bins);
}

namespace {
// One cube word (q15 re, im) as a value times `scale`, and back (rounded, clamped).
inline std::int32_t rounded_q15(float v) noexcept {
  const float r = v + (v >= 0.0F ? 0.5F : -0.5F);
  return static_cast<std::int32_t>(std::clamp(r, -32768.0F, 32767.0F));
}
inline std::uint32_t cube_word(float re, float im) noexcept {
  return simd::portable::pack(rounded_q15(re), rounded_q15(im));
}
}  // namespace

namespace {
// The leakage out of Doppler +-2 .. +-doppler_span (a guard wider than 1) of
// the bins cancel_leakage cancelled (`cancelled_bins`), with the
// estimate it left: the same values as in its loop (each bin's estimate is
// final once its turn is over, and no other cell reads these), so one copy of
// the learning code serves every span. Out of line: the span-1 path stays as
// it was.
[[gnu::noinline]] void cancel_leakage_wide(const DetectorGeometry& geom, const LeakageGuard& guard,
                                           const LeakageCube& in, const LeakageEstimate& est,
                                           std::uint32_t cancelled_bins) noexcept {
  const std::uint32_t dn = geom.doppler_fft_points;
  const std::uint32_t last = std::min<std::uint32_t>(kLeakageGuardBins, geom.first_bin + geom.range_bins);
  for (std::uint32_t b = geom.first_bin; b < last; ++b) {
    const std::uint32_t kb = b - geom.first_bin;
    if (((cancelled_bins >> kb) & 1U) == 0U) continue;
    float inv_scale[kNumRx];
    for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
      inv_scale[rx] = detail::pow2f(-(in.frame_exponent + in.doppler_exponent[kb][rx] - 3));
    }
    for (std::uint32_t j = 3U; j < 2U * guard.doppler_span + 1U; ++j) {
      const std::uint32_t m = (j + 1U) / 2U;
      const std::uint32_t at = in.doppler_position[(j & 1U) != 0U ? m : dn - m];
      const float gr = guard.doppler_ratio[j][0];
      const float gi = guard.doppler_ratio[j][1];
      for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
        std::uint32_t& w = in.cube[(static_cast<std::size_t>(kb) * kNumRx + rx) * dn + at];
        const float lr = est.re[b][rx] * gr - est.im[b][rx] * gi;
        const float li = est.re[b][rx] * gi + est.im[b][rx] * gr;
        const float vr = static_cast<float>(simd::portable::lo(w)) - lr * inv_scale[rx];
        const float vi = static_cast<float>(simd::portable::hi(w)) - li * inv_scale[rx];
        w = cube_word(vr, vi);
      }
    }
  }
}
}  // namespace

// The leakage out of Doppler 0 and +-1 here (a guard of Doppler span 1: Hann
// at 16 chirps and more, the default; the same code as before the span was the
// window's), then cancel_leakage_wide for the cells of a wider span.
LeakageScale cancel_leakage(const DetectorGeometry& geom, const LeakageGuard& guard, std::uint32_t chirp_mean_power,
                            bool learn, const LeakageCube& in, LeakageEstimate& est) noexcept {
  if (!guard.enabled) return {};
  const std::uint32_t dn = geom.doppler_fft_points;
  const std::uint32_t last = std::min<std::uint32_t>(kLeakageGuardBins, geom.first_bin + geom.range_bins);
  // The cube positions of the guard's Doppler cells 0, +1, -1.
  constexpr std::uint32_t kCells = 3U;
  const std::uint32_t position[kCells] = {in.doppler_position[0], in.doppler_position[1], in.doppler_position[dn - 1U]};
  // The Doppler 0 cells of the bins below kLeakageGuardBins, in the power map's unit.
  float xr[kLeakageGuardBins][kNumRx];
  float xi[kLeakageGuardBins][kNumRx];
  float inv_scale[kLeakageGuardBins][kNumRx];
  float cell_power[kLeakageGuardBins];
  for (std::uint32_t b = geom.first_bin; b < last; ++b) {
    const std::uint32_t kb = b - geom.first_bin;
    float p = 0.0F;
    for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
      const int e = in.frame_exponent + in.doppler_exponent[kb][rx] - 3;
      const float scale = detail::pow2f(e);
      inv_scale[b][rx] = detail::pow2f(-e);
      const std::uint32_t w = in.cube[(static_cast<std::size_t>(kb) * kNumRx + rx) * dn + position[0]];
      xr[b][rx] = static_cast<float>(simd::portable::lo(w)) * scale;
      xi[b][rx] = static_cast<float>(simd::portable::hi(w)) * scale;
      p += xr[b][rx] * xr[b][rx] + xi[b][rx] * xi[b][rx];
    }
    cell_power[b] = p;
  }
  LeakageScale scale{0U, static_cast<float>(chirp_mean_power), chirp_mean_power <= kLeakageMeansRemovedPower};
  // Chirp means removed (LeakageScale): the cells fitted to the leakage's
  // shape per RX, c = sum of conj(shape) x; the fit explains |c|^2 / |shape|^2
  // of their power, with chirp means of power |c|^2 / |shape|^4.
  bool seeds = true;
  if (scale.means_removed) {
    float fitted = 0.0F;
    float total = 0.0F;
    for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
      float cr = 0.0F;
      float ci = 0.0F;
      for (std::uint32_t b = geom.first_bin; b < last; ++b) {
        cr += guard.shape[b][0] * xr[b][rx] + guard.shape[b][1] * xi[b][rx];
        ci += guard.shape[b][0] * xi[b][rx] - guard.shape[b][1] * xr[b][rx];
      }
      fitted += cr * cr + ci * ci;
    }
    for (std::uint32_t b = geom.first_bin; b < last; ++b) total += cell_power[b];
    const float explained = fitted * guard.shape_inv_norm;
    seeds = total > 0.0F && explained >= (1.0F - kLeakageShapeTolerance) * total;
    scale.power = seeds ? explained * guard.shape_inv_norm : est.mean_power;
  }
  const float power = scale.power;
  // A gain step (or the first frame): start over.
  const bool same_gain = power < est.mean_power * kLeakageGainStep && power * kLeakageGainStep > est.mean_power;
  // A chirp-mean power off the learnt one: a near mover moves the last
  // chirp's means for a frame or two, a gain step for good; the frame is left
  // to the power guard, and the estimate starts over after kLeakageSeedFrames
  // such frames in a row (and on the first frame).
  if (!same_gain) {
    if (learn && seeds && (est.mean_power == 0.0F || ++est.off_gain_frames >= kLeakageSeedFrames)) {
      est = {};
      est.mean_power = power;
    }
    return scale;
  }
  est.off_gain_frames = 0U;
  bool learnt = false;
  for (std::uint32_t b = geom.first_bin; b < last; ++b) {
    const std::uint32_t kb = b - geom.first_bin;
    float d2 = 0.0F;
    float ref = 0.0F;
    for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
      const float er = xr[b][rx] - est.re[b][rx];
      const float ei = xi[b][rx] - est.im[b][rx];
      d2 += er * er + ei * ei;
      ref += est.re[b][rx] * est.re[b][rx] + est.im[b][rx] * est.im[b][rx];
    }
    std::uint8_t& confidence = est.confidence[b];
    if (learn) {
      if (ref > 0.0F && d2 <= kLeakageTolerance * ref) {
        for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
          est.re[b][rx] += kLeakageAverageWeight * (xr[b][rx] - est.re[b][rx]);
          est.im[b][rx] += kLeakageAverageWeight * (xi[b][rx] - est.im[b][rx]);
        }
        confidence = static_cast<std::uint8_t>(std::min<std::uint32_t>(confidence + 1U, kLeakageHoldFrames));
        learnt = true;
        est.held_frames[b] = 0U;
      } else if (confidence >= kLeakageSeedFrames && est.held_frames[b] < kLeakageHoldFrames) {
        ++est.held_frames[b];  // held: something else stands in the cell
      } else if (seeds && cell_power[b] <= power * guard.margin * guard.remainder[b][0]) {
        for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {  // a new candidate: the power guard explains the cell
          est.re[b][rx] = xr[b][rx];
          est.im[b][rx] = xi[b][rx];
        }
        confidence = 0U;
        est.held_frames[b] = 0U;
      } else {
        confidence = 0U;  // held too long, and the cell is not the leakage's either
      }
    }
    if (confidence < kLeakageSeedFrames) continue;
    // The leakage out of Doppler 0 and +-1, both RX (a static echo's Doppler ratios).
    for (std::uint32_t j = 0; j < kCells; ++j) {
      const float gr = guard.doppler_ratio[j][0];
      const float gi = guard.doppler_ratio[j][1];
      for (std::uint32_t rx = 0; rx < kNumRx; ++rx) {
        std::uint32_t& w = in.cube[(static_cast<std::size_t>(kb) * kNumRx + rx) * dn + position[j]];
        const float lr = est.re[b][rx] * gr - est.im[b][rx] * gi;
        const float li = est.re[b][rx] * gi + est.im[b][rx] * gr;
        const float vr = static_cast<float>(simd::portable::lo(w)) - lr * inv_scale[b][rx];
        const float vi = static_cast<float>(simd::portable::hi(w)) - li * inv_scale[b][rx];
        w = cube_word(vr, vi);
      }
    }
    scale.cancelled_bins |= 1U << kb;
  }
  if (learnt) est.mean_power += kLeakageAverageWeight * (power - est.mean_power);
  if (guard.doppler_span > 1U) cancel_leakage_wide(geom, guard, in, est, scale.cancelled_bins);
  return scale;
}

}  // namespace radavoid::dsp
