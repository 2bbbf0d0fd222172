// Own q15 complex FFT with block floating point (see fft.hpp).
//
// Overflow bound. Let m be the largest |component| of a stage's input. A
// radix-4 butterfly's sums before the twiddles have components <= 4 m; a
// complex magnitude is at most sqrt(2) m on input and at most 4 sqrt(2) m
// after the butterfly, which the twiddle rotation keeps. With m < 2^12 that is
// < 23171 < 2^15, so: a twiddled stage runs unscaled when the input headroom
// is >= 3 bits and otherwise halves (3 - headroom) times; the last radix-4
// stage (no twiddles, growth exactly 4 per component) needs 2 bits, the
// radix-2 stage 1 bit. Saturating adds are used all the same.
#include "dsp/fft.hpp"

#include <array>

#include "common/assert.hpp"
#include "dsp/simd.hpp"

namespace radavoid::dsp {
namespace {

using simd::u32;

// ---- compile-time tables ------------------------------------------------
// Evaluated by the compiler only (double precision at compile time, never at
// run time): twiddles W_512^n = exp(-j 2 pi n / 512) as q15, n = 0..383.
constexpr double kPiD = 3.14159265358979323846;
constexpr double sin_series(double x) {  // |x| <= pi/4 after reduction
  double term = x;
  double sum = x;
  for (int i = 1; i < 12; ++i) {
    term *= -x * x / ((2.0 * i) * (2.0 * i + 1.0));
    sum += term;
  }
  return sum;
}
constexpr double cos_series(double x) {
  double term = 1.0;
  double sum = 1.0;
  for (int i = 1; i < 12; ++i) {
    term *= -x * x / ((2.0 * i - 1.0) * (2.0 * i));
    sum += term;
  }
  return sum;
}
// cos and sin of 2 pi n / 512 from octant symmetry.
constexpr void cos_sin_512(int n, double& c, double& s) {
  const int oct = (n / 64) % 8;
  const int r = n % 64;
  const double a = 2.0 * kPiD * r / 512.0;  // 0 <= a < pi/4
  const double ca = cos_series(a);
  const double sa = sin_series(a);
  const double cb = cos_series(kPiD / 4.0 - a);  // for the mirrored octants
  const double sb = sin_series(kPiD / 4.0 - a);
  switch (oct) {
    case 0:
      c = ca;
      s = sa;
      break;
    case 1:
      c = sb;
      s = cb;
      break;
    case 2:
      c = -sa;
      s = ca;
      break;
    case 3:
      c = -cb;
      s = sb;
      break;
    case 4:
      c = -ca;
      s = -sa;
      break;
    case 5:
      c = -sb;
      s = -cb;
      break;
    case 6:
      c = sa;
      s = -ca;
      break;
    default:
      c = cb;
      s = -sb;
      break;
  }
}
constexpr std::int32_t to_q15(double v) {
  const double scaled = v * 32768.0;
  std::int32_t r = static_cast<std::int32_t>(scaled + (scaled >= 0.0 ? 0.5 : -0.5));
  return r > 32767 ? 32767 : (r < -32768 ? -32768 : r);
}
constexpr std::size_t kTwiddleCount = 384;
constexpr std::array<u32, kTwiddleCount> make_twiddles() {
  std::array<u32, kTwiddleCount> t{};
  for (std::size_t n = 0; n < kTwiddleCount; ++n) {
    double c = 0.0;
    double s = 0.0;
    cos_sin_512(static_cast<int>(n), c, s);
    t[n] = simd::portable::pack(to_q15(c), to_q15(-s));  // exp(-j theta) = cos - j sin
  }
  return t;
}
constexpr std::array<u32, kTwiddleCount> kTwiddles = make_twiddles();

// q31 twiddles W_512^n = exp(-j 2 pi n / 512), n = 0..255 (radix-2 needs k < N/2).
constexpr std::int32_t to_q31(double v) {
  const double scaled = v * 2147483648.0;
  if (scaled >= 2147483647.0) return 2147483647;
  if (scaled <= -2147483648.0) return -2147483647 - 1;
  return static_cast<std::int32_t>(scaled + (scaled >= 0.0 ? 0.5 : -0.5));
}
struct TwiddleQ31 {
  std::int32_t re;
  std::int32_t im;
};
constexpr std::array<TwiddleQ31, 256> make_twiddles_q31() {
  std::array<TwiddleQ31, 256> t{};
  for (std::size_t n = 0; n < 256; ++n) {
    double c = 0.0;
    double s = 0.0;
    cos_sin_512(static_cast<int>(n), c, s);
    t[n] = {to_q31(c), to_q31(-s)};
  }
  return t;
}
constexpr std::array<TwiddleQ31, 256> kTwiddlesQ31 = make_twiddles_q31();

// Per stage of sub-length L = 8..512: the triplets (W_L^k, W_L^2k, W_L^3k),
// k = 0..L/4-1, contiguous, so a butterfly reads its three twiddles in order.
// Offsets: the table of L = 2^l starts at kStageOffset[l].
constexpr std::size_t kStageWords = 3 * (2 + 4 + 8 + 16 + 32 + 64 + 128);
constexpr std::array<std::size_t, 10> kStageOffset = {0, 0, 0, 0, 3 * 2, 3 * 6, 3 * 14, 3 * 30, 3 * 62, 3 * 126};
constexpr std::array<u32, kStageWords> make_stage_twiddles() {
  std::array<u32, kStageWords> t{};
  for (unsigned l = 3; l <= 9; ++l) {
    const std::size_t base = l == 3 ? 0 : kStageOffset[l];
    const std::uint32_t step = 512U >> l;
    for (std::uint32_t k = 0; k < (1U << l) / 4; ++k) {
      t[base + 3 * k] = kTwiddles[k * step];
      t[base + 3 * k + 1] = kTwiddles[2 * k * step];
      t[base + 3 * k + 2] = kTwiddles[3 * k * step];
    }
  }
  return t;
}
constexpr std::array<u32, kStageWords> kStageTwiddles = make_stage_twiddles();

// Bit-reversal swap pairs (i < rev(i)) per size.
constexpr std::size_t swap_count(unsigned log2n) {
  std::size_t c = 0;
  for (std::uint32_t i = 0; i < (1U << log2n); ++i) {
    if (i < bit_reverse_index(i, log2n)) ++c;
  }
  return c;
}
template <unsigned L>
constexpr std::array<std::uint16_t, 2 * swap_count(L)> make_swaps() {
  std::array<std::uint16_t, 2 * swap_count(L)> t{};
  std::size_t c = 0;
  for (std::uint32_t i = 0; i < (1U << L); ++i) {
    const std::uint32_t j = bit_reverse_index(i, L);
    if (i < j) {
      t[c++] = static_cast<std::uint16_t>(i);
      t[c++] = static_cast<std::uint16_t>(j);
    }
  }
  return t;
}
constexpr auto kSwaps4 = make_swaps<4>();
constexpr auto kSwaps5 = make_swaps<5>();
constexpr auto kSwaps6 = make_swaps<6>();
constexpr auto kSwaps7 = make_swaps<7>();
constexpr auto kSwaps8 = make_swaps<8>();
constexpr auto kSwaps9 = make_swaps<9>();

const std::uint16_t* swap_table(unsigned log2n, std::size_t& pairs) noexcept {
  switch (log2n) {
    case 4:
      pairs = kSwaps4.size() / 2;
      return kSwaps4.data();
    case 5:
      pairs = kSwaps5.size() / 2;
      return kSwaps5.data();
    case 6:
      pairs = kSwaps6.size() / 2;
      return kSwaps6.data();
    case 7:
      pairs = kSwaps7.size() / 2;
      return kSwaps7.data();
    case 8:
      pairs = kSwaps8.size() / 2;
      return kSwaps8.data();
    default:
      pairs = kSwaps9.size() / 2;
      return kSwaps9.data();
  }
}

void bit_reverse_permute(u32* d, unsigned log2n) noexcept {
  std::size_t pairs = 0;
  const std::uint16_t* p = swap_table(log2n, pairs);
  // Every size has an even number of pairs: two swaps per iteration.
  static_assert(kSwaps4.size() % 4 == 0 && kSwaps5.size() % 4 == 0 && kSwaps6.size() % 4 == 0 &&
                kSwaps7.size() % 4 == 0 && kSwaps8.size() % 4 == 0 && kSwaps9.size() % 4 == 0);
  for (std::size_t k = 0; k < pairs; k += 2) {
    const std::uint16_t i0 = p[2 * k];
    const std::uint16_t j0 = p[2 * k + 1];
    const std::uint16_t i1 = p[2 * k + 2];
    const std::uint16_t j1 = p[2 * k + 3];
    const u32 a0 = d[i0];
    const u32 b0 = d[j0];
    const u32 a1 = d[i1];
    const u32 b1 = d[j1];
    d[i0] = b0;
    d[j0] = a0;
    d[i1] = b1;
    d[j1] = a1;
  }
}

// The same on interleaved (re, im) int32 pairs.
void bit_reverse_permute_q31(std::int32_t* d, unsigned log2n) noexcept {
  std::size_t pairs = 0;
  const std::uint16_t* p = swap_table(log2n, pairs);
  for (std::size_t k = 0; k < pairs; ++k) {
    std::int32_t* a = d + 2U * p[2 * k];
    std::int32_t* b = d + 2U * p[2 * k + 1];
    const std::int32_t re = a[0];
    const std::int32_t im = a[1];
    a[0] = b[0];
    a[1] = b[1];
    b[0] = re;
    b[1] = im;
  }
}

// ---- butterflies ----------------------------------------------------------
// Scale S = halvings in this stage (0, 1, 2), applied in the two add layers.
template <unsigned S>
inline void radix4_sums(u32 a, u32 b, u32 c, u32 d, u32& y0, u32& y1, u32& y2, u32& y3) noexcept {
  u32 s0 = 0;
  u32 d0 = 0;
  u32 s1 = 0;
  u32 d1 = 0;
  if constexpr (S >= 1) {
    s0 = simd::shadd16(a, c);
    d0 = simd::shsub16(a, c);
    s1 = simd::shadd16(b, d);
    d1 = simd::shsub16(b, d);
  } else {
    s0 = simd::qadd16(a, c);
    d0 = simd::qsub16(a, c);
    s1 = simd::qadd16(b, d);
    d1 = simd::qsub16(b, d);
  }
  if constexpr (S >= 2) {
    y0 = simd::shadd16(s0, s1);
    y2 = simd::shsub16(s0, s1);
    y1 = simd::shsax(d0, d1);  // d0 - j d1
    y3 = simd::shasx(d0, d1);  // d0 + j d1
  } else {
    y0 = simd::qadd16(s0, s1);
    y2 = simd::qsub16(s0, s1);
    y1 = simd::qsax(d0, d1);
    y3 = simd::qasx(d0, d1);
  }
}

// y * w, rounded to nearest (the 2^14 accumulator), re and im in q15.
inline u32 twiddle(u32 y, u32 w) noexcept {
  constexpr std::int32_t kHalf = 1 << 14;
  return simd::pack_q30(simd::smlsd(y, w, kHalf), simd::smladx(y, w, kHalf));
}

// A radix-4 butterfly's outputs to legs 0, Q, 2Q, 3Q of p (y0, y2, y1, y3:
// bit-reversed order), their magnitude bits OR-ed into acc: without twiddles
// (k = 0), or times the three twiddles at t (W^k, W^2k, W^3k).
template <std::uint32_t Q>
[[gnu::always_inline]] inline void untwiddled_outputs(u32* p, u32 y0, u32 y1, u32 y2, u32 y3, u32& acc) noexcept {
  p[0] = y0;
  p[Q] = y2;
  p[2 * Q] = y1;
  p[3 * Q] = y3;
  acc |= simd::magnitude_bits(y0) | simd::magnitude_bits(y1) | simd::magnitude_bits(y2) | simd::magnitude_bits(y3);
}
template <std::uint32_t Q>
[[gnu::always_inline]] inline void twiddled_outputs(u32* p, u32 y0, u32 y1, u32 y2, u32 y3, const u32* t,
                                                    u32& acc) noexcept {
  const u32 z1 = twiddle(y2, t[1]);
  const u32 z2 = twiddle(y1, t[0]);
  const u32 z3 = twiddle(y3, t[2]);
  p[0] = y0;
  p[Q] = z1;
  p[2 * Q] = z2;
  p[3 * Q] = z3;
  acc |= simd::magnitude_bits(y0) | simd::magnitude_bits(z1) | simd::magnitude_bits(z2) | simd::magnitude_bits(z3);
}

// One twiddled radix-4 stage of sub-length L = 4Q over the whole buffer of N
// words; returns the OR of magnitude bits of everything written. N and Q are
// compile-time constants: the four legs of a butterfly are one pointer with
// immediate offsets, which keeps the loop's state in registers.
template <unsigned S, std::uint32_t N, std::uint32_t Q>
[[gnu::always_inline]] inline u32 radix4_stage(u32* d, const u32* tw) noexcept {
  u32 acc = 0;
  u32* const stop = d + N;
  for (u32* group = d; group < stop; group += 4 * Q) {
    {
      // k = 0: every twiddle is W^0 = 1. The rounded product by the table's
      // 32767 returns every component v with |v| <= 2^14 unchanged, and the
      // sums stay within that (the bound at the top): no product, same bits.
      u32 y0 = 0;
      u32 y1 = 0;
      u32 y2 = 0;
      u32 y3 = 0;
      radix4_sums<S>(group[0], group[Q], group[2 * Q], group[3 * Q], y0, y1, y2, y3);
      untwiddled_outputs<Q>(group, y0, y1, y2, y3, acc);
    }
    const u32* t = tw + 3;
    u32* const end = group + Q;
    for (u32* p = group + 1; p < end; ++p) {
      u32 y0 = 0;
      u32 y1 = 0;
      u32 y2 = 0;
      u32 y3 = 0;
      radix4_sums<S>(p[0], p[Q], p[2 * Q], p[3 * Q], y0, y1, y2, y3);
      twiddled_outputs<Q>(p, y0, y1, y2, y3, t, acc);
      t += 3;
    }
  }
  return acc;
}

// The first stage (sub-length N, one group) of the words WindowedCodes
// describes: each input word made as it is read, two butterflies (p, p + 1)
// per iteration from the same code pairs (SMULWB for p, SMULWT for p + 1), the
// butterflies and their outputs radix4_stage's.
template <unsigned S, std::uint32_t N>
[[gnu::always_inline]] inline u32 radix4_first_windowed(u32* d, const u32* tw, const WindowedCodes& in) noexcept {
  constexpr std::uint32_t Q = N / 4;
  static_assert(Q % 2U == 0U);
  const std::uint16_t* const ci = in.codes_i;
  const std::uint16_t* const cq = in.codes_q;
  const u32 mi = in.mean_i2;
  const u32 mq = in.mean_q2;
  const std::int32_t* const win = in.window;
  u32 acc = 0;
  const u32* t = tw;
  // Fully unrolled up to 64 points (no counter, no test for p = 0 left; the
  // larger sizes are not worth their code).
#if defined(__clang__)  // clang (the fuzz build) takes the lambda's attribute for its type and ignores it
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wignored-attributes"
#endif
  const auto pair = [&](std::uint32_t p) [[gnu::always_inline]] {
    // Butterfly p + 1's inputs wait in their own words (its outputs' places).
    u32 xa[4];
    for (std::uint32_t l = 0; l < 4U; ++l) {
      const std::uint32_t k = p + l * Q;
      const u32 vi = simd::sub16(simd::load_pair(ci + k), mi);
      const u32 vq = simd::sub16(simd::load_pair(cq + k), mq);
      xa[l] = simd::pack16(simd::smulwb(win[k], vi), simd::smulwb(win[k], vq));
      d[k + 1U] = simd::pack16(simd::smulwt(win[k + 1U], vi), simd::smulwt(win[k + 1U], vq));
    }
    u32 y0 = 0;
    u32 y1 = 0;
    u32 y2 = 0;
    u32 y3 = 0;
    radix4_sums<S>(xa[0], xa[1], xa[2], xa[3], y0, y1, y2, y3);
    if (p == 0U) {
      untwiddled_outputs<Q>(d, y0, y1, y2, y3, acc);  // k = 0: every twiddle is 1
    } else {
      twiddled_outputs<Q>(d + p, y0, y1, y2, y3, t, acc);
    }
    t += 3;
    radix4_sums<S>(d[p + 1U], d[p + 1U + Q], d[p + 1U + 2 * Q], d[p + 1U + 3 * Q], y0, y1, y2, y3);
    twiddled_outputs<Q>(d + p + 1U, y0, y1, y2, y3, t, acc);
    t += 3;
  };
#if defined(__clang__)
#pragma clang diagnostic pop
#endif
  if constexpr (Q <= 16U) {
#pragma GCC unroll 8
    for (std::uint32_t p = 0; p < Q; p += 2) pair(p);
  } else {
    for (std::uint32_t p = 0; p < Q; p += 2) pair(p);
  }
  return acc;
}

// The last radix-4 stage (L = 4, all twiddles 1).
template <unsigned S>
[[gnu::always_inline]] inline u32 radix4_last(u32* d, std::uint32_t n) noexcept {
  u32 acc = 0;
  for (std::uint32_t base = 0; base < n; base += 4) {
    u32* p = d + base;
    u32 x0 = 0;
    u32 x1 = 0;
    u32 x2 = 0;
    u32 x3 = 0;
    simd::load4(p, x0, x1, x2, x3);
    u32 y0 = 0;
    u32 y1 = 0;
    u32 y2 = 0;
    u32 y3 = 0;
    radix4_sums<S>(x0, x1, x2, x3, y0, y1, y2, y3);
    simd::store4(p, y0, y2, y1, y3);
    acc |= simd::magnitude_bits(y0) | simd::magnitude_bits(y1) | simd::magnitude_bits(y2) | simd::magnitude_bits(y3);
  }
  return acc;
}

template <unsigned S>
[[gnu::always_inline]] inline void radix2_last(u32* d, std::uint32_t n) noexcept {
  for (std::uint32_t base = 0; base < n; base += 4) {  // two butterflies per iteration
    const u32 a0 = d[base];
    const u32 b0 = d[base + 1];
    const u32 a1 = d[base + 2];
    const u32 b1 = d[base + 3];
    if constexpr (S >= 1) {
      d[base] = simd::shadd16(a0, b0);
      d[base + 1] = simd::shsub16(a0, b0);
      d[base + 2] = simd::shadd16(a1, b1);
      d[base + 3] = simd::shsub16(a1, b1);
    } else {
      d[base] = simd::qadd16(a0, b0);
      d[base + 1] = simd::qsub16(a0, b0);
      d[base + 2] = simd::qadd16(a1, b1);
      d[base + 3] = simd::qsub16(a1, b1);
    }
  }
}

void halve_block(u32* d, std::uint32_t n) noexcept {
  for (std::uint32_t i = 0; i < n; ++i) d[i] = simd::shadd16(d[i], 0U);
}

void normalise_block(u32* d, std::uint32_t n, unsigned s) noexcept {
  for (std::uint32_t i = 0; i < n; ++i) d[i] = simd::lsl16(d[i], s);
}

unsigned scan_headroom(const u32* d, std::uint32_t n) noexcept {
  u32 acc = 0;
  for (std::uint32_t i = 0; i < n; i += 4) {  // n is a multiple of 4
    acc |= simd::magnitude_bits(d[i]) | simd::magnitude_bits(d[i + 1]) | simd::magnitude_bits(d[i + 2]) |
           simd::magnitude_bits(d[i + 3]);
  }
  return simd::headroom_bits(acc);
}

}  // namespace

unsigned block_headroom(std::span<const std::uint32_t> data) noexcept {
  return scan_headroom(data.data(), static_cast<std::uint32_t>(data.size()));
}

namespace {

// The twiddled radix-4 stages of sub-length 2^kStageLog2 down to 16 (8 when
// log2(N) is odd: a radix-2 stage follows instead of the twiddle-free
// radix-4 one), each scaled from the headroom the previous one measured.
template <unsigned kLog2N, unsigned kStageLog2>
[[gnu::always_inline]] inline void twiddled_stages(u32* data, unsigned& headroom, int& exponent) noexcept {
  constexpr unsigned kLastTwiddledLog2 = (kLog2N & 1U) != 0U ? 3U : 4U;
  if constexpr (kStageLog2 >= kLastTwiddledLog2) {
    constexpr std::uint32_t n = 1U << kLog2N;
    constexpr std::uint32_t q = (1U << kStageLog2) / 4U;
    unsigned s = headroom >= 3 ? 0U : 3U - headroom;
    if (s == 3) {
      halve_block(data, n);
      exponent += 1;
      s = 2;
    }
    const u32* tw = kStageTwiddles.data() + (kStageLog2 == 3 ? 0 : kStageOffset[kStageLog2]);
    u32 acc = 0;
    switch (s) {
      case 0:
        acc = radix4_stage<0, n, q>(data, tw);
        break;
      case 1:
        acc = radix4_stage<1, n, q>(data, tw);
        break;
      default:
        acc = radix4_stage<2, n, q>(data, tw);
        break;
    }
    exponent += static_cast<int>(s);
    headroom = simd::headroom_bits(acc);
    twiddled_stages<kLog2N, kStageLog2 - 2U>(data, headroom, exponent);
  }
}

// Block floating point on the way in, then the twiddled stages; returns the
// headroom the last stage starts from.
template <unsigned kLog2N>
[[gnu::always_inline]] inline unsigned cfft_q15_front(std::uint32_t* data, unsigned input_headroom,
                                                      int& exponent) noexcept {
  constexpr std::uint32_t n = 1U << kLog2N;
  unsigned headroom = input_headroom;
  // A weak block (all-zero excepted) is shifted up to 3 bits of headroom, so
  // the twiddles' rounding stays far below it; the exponent goes negative.
  if (headroom > 3U && headroom < 15U) {
    const unsigned up = headroom - 3U;
    normalise_block(data, n, up);
    exponent -= static_cast<int>(up);
    headroom = 3U;
  }
  twiddled_stages<kLog2N, kLog2N>(data, headroom, exponent);
  return headroom;
}

// Halvings of the last stage: radix-2 needs 1 bit of headroom, the
// twiddle-free radix-4 stage 2 bits.
template <unsigned kLog2N>
constexpr unsigned last_stage_shift(unsigned headroom) noexcept {
  if constexpr ((kLog2N & 1U) != 0U) {
    return headroom >= 1 ? 0U : 1U;
  } else {
    return headroom >= 2 ? 0U : 2U - headroom;
  }
}

// The transform for one size: the size a compile-time constant, so the
// stage loops are fully known to the compiler (unrolled for the small sizes).
template <unsigned kLog2N>
void cfft_q15_fixed(std::uint32_t* data, unsigned input_headroom, bool bit_reverse, int& block_exponent) noexcept {
  constexpr std::uint32_t n = 1U << kLog2N;
  int exponent = 0;
  const unsigned s = last_stage_shift<kLog2N>(cfft_q15_front<kLog2N>(data, input_headroom, exponent));
  if constexpr ((kLog2N & 1U) != 0U) {
    if (s == 0) {
      radix2_last<0>(data, n);
    } else {
      radix2_last<1>(data, n);
    }
  } else {
    switch (s) {
      case 0:
        (void)radix4_last<0>(data, n);
        break;
      case 1:
        (void)radix4_last<1>(data, n);
        break;
      default:
        (void)radix4_last<2>(data, n);
        break;
    }
  }
  exponent += static_cast<int>(s);
  if (bit_reverse) bit_reverse_permute(data, kLog2N);
  block_exponent = exponent;
}

// The last stage for the planned outputs only. Kinds (radix-4, position
// p & 3): 0 y0 = s0 + s1, 1 y2 = s0 - s1, 2 y1 = d0 - j d1, 3 y3 = d0 + j d1
// on the butterfly of words (p & ~3) .. (p | 3); radix-2 (p & 1): 0 a + b,
// 1 a - b on words (p & ~1), (p | 1): the operations of radix4_last and
// radix2_last, so the same bits. The plan holds p & ~3 (p & ~1). Then times gain / 32768 (SMULWB / SMULWT of
// 2 gain: (x * 2 gain) >> 16).
template <unsigned S, unsigned kKind, bool kGain>
[[gnu::always_inline]] inline void pruned_outputs(const u32* d, const FftOutput* o, const FftOutput* end,
                                                  std::int32_t gain2, u32* out, bool radix4) noexcept {
  for (; o < end; ++o) {
    const std::uint32_t p = o->position;
    u32 v = 0;
    if (radix4) {
      u32 a = 0;
      u32 b = 0;
      u32 c = 0;
      u32 e = 0;
      simd::load4(d + p, a, b, c, e);
      if constexpr (kKind < 2) {
        const u32 s0 = S >= 1 ? simd::shadd16(a, c) : simd::qadd16(a, c);
        const u32 s1 = S >= 1 ? simd::shadd16(b, e) : simd::qadd16(b, e);
        if constexpr (kKind == 0) {
          v = S >= 2 ? simd::shadd16(s0, s1) : simd::qadd16(s0, s1);
        } else {
          v = S >= 2 ? simd::shsub16(s0, s1) : simd::qsub16(s0, s1);
        }
      } else {
        const u32 d0 = S >= 1 ? simd::shsub16(a, c) : simd::qsub16(a, c);
        const u32 d1 = S >= 1 ? simd::shsub16(b, e) : simd::qsub16(b, e);
        if constexpr (kKind == 2) {
          v = S >= 2 ? simd::shsax(d0, d1) : simd::qsax(d0, d1);
        } else {
          v = S >= 2 ? simd::shasx(d0, d1) : simd::qasx(d0, d1);
        }
      }
    } else {
      const u32 a = d[p];
      const u32 b = d[p + 1U];
      if constexpr (kKind == 0) {
        v = S >= 1 ? simd::shadd16(a, b) : simd::qadd16(a, b);
      } else {
        v = S >= 1 ? simd::shsub16(a, b) : simd::qsub16(a, b);
      }
    }
    if constexpr (kGain) v = simd::pack16(simd::smulwb(gain2, v), simd::smulwt(gain2, v));
    out[o->slot] = v;
  }
}

template <unsigned S, bool kGain>
void pruned_last(const u32* d, const FftOutputPlan& plan, std::int32_t gain2, u32* out, bool radix4) noexcept {
  const FftOutput* o = plan.outputs.data();
  pruned_outputs<S, 0, kGain>(d, o, o + plan.kind_end[0], gain2, out, radix4);
  pruned_outputs<S, 1, kGain>(d, o + plan.kind_end[0], o + plan.kind_end[1], gain2, out, radix4);
  if (radix4) {
    pruned_outputs<S, 2, kGain>(d, o + plan.kind_end[1], o + plan.kind_end[2], gain2, out, true);
    pruned_outputs<S, 3, kGain>(d, o + plan.kind_end[2], o + plan.kind_end[3], gain2, out, true);
  }
}

// The last stage of the pruned transforms, scaled from the headroom it starts from.
template <unsigned kLog2N>
[[gnu::always_inline]] inline void pruned_tail(std::uint32_t* data, unsigned headroom, const FftOutputPlan& plan,
                                               std::int32_t gain, std::uint32_t* out, int exponent,
                                               int& block_exponent) noexcept {
  const unsigned s = last_stage_shift<kLog2N>(headroom);
  constexpr bool kRadix4 = (kLog2N & 1U) == 0U;
  const std::int32_t gain2 = 2 * gain;
  if (gain == 32768) {
    switch (s) {
      case 0:
        pruned_last<0, false>(data, plan, gain2, out, kRadix4);
        break;
      case 1:
        pruned_last<1, false>(data, plan, gain2, out, kRadix4);
        break;
      default:
        pruned_last<2, false>(data, plan, gain2, out, kRadix4);
        break;
    }
  } else {
    switch (s) {
      case 0:
        pruned_last<0, true>(data, plan, gain2, out, kRadix4);
        break;
      case 1:
        pruned_last<1, true>(data, plan, gain2, out, kRadix4);
        break;
      default:
        pruned_last<2, true>(data, plan, gain2, out, kRadix4);
        break;
    }
  }
  block_exponent = exponent + static_cast<int>(s);
}

template <unsigned kLog2N>
void cfft_q15_pruned_fixed(std::uint32_t* data, unsigned input_headroom, const FftOutputPlan& plan, std::int32_t gain,
                           std::uint32_t* out, int& block_exponent) noexcept {
  int exponent = 0;
  const unsigned headroom = cfft_q15_front<kLog2N>(data, input_headroom, exponent);
  pruned_tail<kLog2N>(data, headroom, plan, gain, out, exponent, block_exponent);
}

// cfft_q15_pruned_fixed with the first stage reading the windowed codes
// (input headroom 1..3: no input shift, at most 2 halvings in the first stage).
template <unsigned kLog2N>
void cfft_q15_pruned_windowed_fixed(const WindowedCodes& in, std::uint32_t* data, unsigned input_headroom,
                                    const FftOutputPlan& plan, std::int32_t gain, std::uint32_t* out,
                                    int& block_exponent) noexcept {
  constexpr std::uint32_t n = 1U << kLog2N;
  const unsigned s = 3U - input_headroom;
  const u32* tw = kStageTwiddles.data() + (kLog2N == 3 ? 0 : kStageOffset[kLog2N]);
  u32 acc = 0;
  switch (s) {
    case 0:
      acc = radix4_first_windowed<0, n>(data, tw, in);
      break;
    case 1:
      acc = radix4_first_windowed<1, n>(data, tw, in);
      break;
    default:
      acc = radix4_first_windowed<2, n>(data, tw, in);
      break;
  }
  int exponent = static_cast<int>(s);
  unsigned headroom = simd::headroom_bits(acc);
  twiddled_stages<kLog2N, kLog2N - 2U>(data, headroom, exponent);
  pruned_tail<kLog2N>(data, headroom, plan, gain, out, exponent, block_exponent);
}

}  // namespace

void cfft_q15_known_headroom(std::uint32_t* data, unsigned log2n, unsigned input_headroom, bool bit_reverse,
                             int& block_exponent) noexcept {
  RADAVOID_ASSERT(log2n >= kFftMinLog2 && log2n <= kFftMaxLog2 && data != nullptr && input_headroom <= 15U);
  switch (log2n) {
    case 4:
      cfft_q15_fixed<4>(data, input_headroom, bit_reverse, block_exponent);
      break;
    case 5:
      cfft_q15_fixed<5>(data, input_headroom, bit_reverse, block_exponent);
      break;
    case 6:
      cfft_q15_fixed<6>(data, input_headroom, bit_reverse, block_exponent);
      break;
    case 7:
      cfft_q15_fixed<7>(data, input_headroom, bit_reverse, block_exponent);
      break;
    case 8:
      cfft_q15_fixed<8>(data, input_headroom, bit_reverse, block_exponent);
      break;
    default:
      cfft_q15_fixed<9>(data, input_headroom, bit_reverse, block_exponent);
      break;
  }
}

FftOutputPlan plan_pruned_outputs(std::span<FftOutput> outputs, unsigned log2n) noexcept {
  RADAVOID_ASSERT(log2n >= kFftMinLog2 && log2n <= kFftMaxLog2 && outputs.size() <= (std::size_t{1} << log2n));
  const std::uint32_t kind_mask = (log2n & 1U) == 0U ? 3U : 1U;
  FftOutputPlan plan{};
  plan.outputs = outputs;
  // A stable partition by kind (at most N entries: a simple insertion pass per kind).
  std::size_t done = 0;
  for (std::uint32_t kind = 0; kind < 4U; ++kind) {
    for (std::size_t i = done; i < outputs.size(); ++i) {
      if ((outputs[i].position & kind_mask) != kind) continue;
      const FftOutput moved = outputs[i];
      for (std::size_t j = i; j > done; --j) outputs[j] = outputs[j - 1];
      outputs[done++] = moved;
    }
    plan.kind_end[kind] = static_cast<std::uint16_t>(done);
  }
  for (FftOutput& o : outputs) o.position = static_cast<std::uint16_t>(o.position & ~kind_mask);
  return plan;
}

void cfft_q15_pruned(std::uint32_t* data, unsigned log2n, unsigned input_headroom, const FftOutputPlan& plan,
                     std::int32_t gain, std::uint32_t* out, int& block_exponent) noexcept {
  RADAVOID_ASSERT(log2n >= kFftMinLog2 && log2n <= kFftMaxLog2 && data != nullptr && out != nullptr &&
                  input_headroom <= 15U && gain >= 0 && gain <= 32768 && plan.kind_end[3] <= plan.outputs.size());
  cfft_q15_pruned_prechecked(data, log2n, input_headroom, plan, gain, out, block_exponent);
}

void cfft_q15_pruned_prechecked(std::uint32_t* data, unsigned log2n, unsigned input_headroom, const FftOutputPlan& plan,
                                std::int32_t gain, std::uint32_t* out, int& block_exponent) noexcept {
  switch (log2n) {
    case 4:
      cfft_q15_pruned_fixed<4>(data, input_headroom, plan, gain, out, block_exponent);
      break;
    case 5:
      cfft_q15_pruned_fixed<5>(data, input_headroom, plan, gain, out, block_exponent);
      break;
    case 6:
      cfft_q15_pruned_fixed<6>(data, input_headroom, plan, gain, out, block_exponent);
      break;
    case 7:
      cfft_q15_pruned_fixed<7>(data, input_headroom, plan, gain, out, block_exponent);
      break;
    case 8:
      cfft_q15_pruned_fixed<8>(data, input_headroom, plan, gain, out, block_exponent);
      break;
    default:
      cfft_q15_pruned_fixed<9>(data, input_headroom, plan, gain, out, block_exponent);
      break;
  }
}

void cfft_q15_pruned_windowed(const WindowedCodes& input, std::uint32_t* data, unsigned log2n, unsigned input_headroom,
                              const FftOutputPlan& plan, std::int32_t gain, std::uint32_t* out,
                              int& block_exponent) noexcept {
  RADAVOID_ASSERT(input_headroom >= 1U && input_headroom <= 3U);
  switch (log2n) {
    case 4:
      cfft_q15_pruned_windowed_fixed<4>(input, data, input_headroom, plan, gain, out, block_exponent);
      break;
    case 5:
      cfft_q15_pruned_windowed_fixed<5>(input, data, input_headroom, plan, gain, out, block_exponent);
      break;
    case 6:
      cfft_q15_pruned_windowed_fixed<6>(input, data, input_headroom, plan, gain, out, block_exponent);
      break;
    case 7:
      cfft_q15_pruned_windowed_fixed<7>(input, data, input_headroom, plan, gain, out, block_exponent);
      break;
    case 8:
      cfft_q15_pruned_windowed_fixed<8>(input, data, input_headroom, plan, gain, out, block_exponent);
      break;
    default:
      cfft_q15_pruned_windowed_fixed<9>(input, data, input_headroom, plan, gain, out, block_exponent);
      break;
  }
}

// ---- q31 -------------------------------------------------------------------
// Radix-2 decimation in frequency on interleaved (re, im) int32 pairs, with
// the same block-floating-point rule: a stage halves its input when the
// headroom is below 2 bits (|y| <= 2 sqrt(2) m < 2^31 for m < 2^29).
namespace {
// a * b in q31 through the high word (SMMULR on the Cortex-M4): q30, rounded, then doubled.
inline std::int32_t mul_q31(std::int32_t a, std::int32_t b) noexcept {
  const auto hi = static_cast<std::int32_t>((static_cast<std::int64_t>(a) * b + (std::int64_t{1} << 31)) >> 32);
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(hi) << 1);
}
inline std::uint32_t magnitude_bits32(std::int32_t v) noexcept {
  const auto u = static_cast<std::uint32_t>(v);
  return u ^ (u << 1);
}
inline unsigned headroom32(std::uint32_t acc) noexcept {
  for (unsigned b = 31; b >= 1; --b) {
    if ((acc >> b) & 1U) return 31U - b;
  }
  return 31U;
}
}  // namespace

FftStatus cfft_q31(std::span<std::int32_t> data, unsigned log2n, bool bit_reverse, int& block_exponent) noexcept {
  if (log2n < kFftMinLog2 || log2n > kFftMaxLog2) return FftStatus::kBadSize;
  const std::uint32_t n = 1U << log2n;
  if (data.size() < 2U * n) return FftStatus::kBufferTooSmall;
  std::int32_t* d = data.data();
  std::uint32_t acc = 0;
  for (std::uint32_t i = 0; i < 2U * n; ++i) acc |= magnitude_bits32(d[i]);
  unsigned headroom = headroom32(acc);
  int exponent = 0;
  std::uint32_t tw_step = 512U / n;
  for (std::uint32_t half = n / 2; half >= 1U; half /= 2, tw_step *= 2) {
    const unsigned s = headroom >= 2U ? 0U : 2U - headroom;  // 0..2 halvings, on the inputs
    exponent += static_cast<int>(s);
    acc = 0;
    for (std::uint32_t group = 0; group < n; group += 2U * half) {
      std::int32_t* a = d + 2U * group;
      std::int32_t* b = a + 2U * half;
      const TwiddleQ31* w = kTwiddlesQ31.data();
      for (std::uint32_t k = 0; k < half; ++k, a += 2, b += 2, w += tw_step) {
        // Inputs halved first: the sums then stay below 2^31 (headroom >= 2 after the shift).
        const std::int32_t ar = a[0] >> s;
        const std::int32_t ai = a[1] >> s;
        const std::int32_t br = b[0] >> s;
        const std::int32_t bi = b[1] >> s;
        const std::int32_t dr = ar - br;
        const std::int32_t di = ai - bi;
        a[0] = ar + br;
        a[1] = ai + bi;
        b[0] = mul_q31(dr, w->re) - mul_q31(di, w->im);
        b[1] = mul_q31(dr, w->im) + mul_q31(di, w->re);
        acc |= magnitude_bits32(a[0]) | magnitude_bits32(a[1]) | magnitude_bits32(b[0]) | magnitude_bits32(b[1]);
      }
    }
    headroom = headroom32(acc);
  }
  if (bit_reverse) bit_reverse_permute_q31(d, log2n);
  block_exponent = exponent;
  return FftStatus::kOk;
}

FftStatus cfft_q15(std::span<std::uint32_t> data, unsigned log2n, bool bit_reverse, int& block_exponent) noexcept {
  if (log2n < kFftMinLog2 || log2n > kFftMaxLog2) return FftStatus::kBadSize;
  const std::uint32_t n = 1U << log2n;
  if (data.size() < n) return FftStatus::kBufferTooSmall;
  cfft_q15_known_headroom(data.data(), log2n, scan_headroom(data.data(), n), bit_reverse, block_exponent);
  return FftStatus::kOk;
}

}  // namespace radavoid::dsp
