// The q15 FFT against a double-precision DFT computed here.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <cstdint>
#include <random>
#include <vector>

#include "dsp/fft.hpp"
#include "dsp/simd.hpp"

namespace {
using namespace radavoid::dsp;
using cd = std::complex<double>;

std::uint32_t pack(int re, int im) {
  return radavoid::dsp::simd::portable::pack(re, im);
}
cd unpack(std::uint32_t w) {
  return {static_cast<double>(simd::portable::lo(w)), static_cast<double>(simd::portable::hi(w))};
}

std::vector<cd> dft(const std::vector<std::uint32_t>& x) {
  const std::size_t n = x.size();
  std::vector<cd> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    cd s{};
    for (std::size_t t = 0; t < n; ++t) {
      const double a = -2.0 * M_PI * static_cast<double>((k * t) % n) / static_cast<double>(n);
      s += unpack(x[t]) * cd(std::cos(a), std::sin(a));
    }
    out[k] = s;
  }
  return out;
}

// SNR of the FFT output (scaled by its block exponent) against the DFT, in dB.
double fft_snr_db(const std::vector<std::uint32_t>& input, unsigned log2n, bool natural = true) {
  const std::size_t n = input.size();
  constexpr std::uint32_t kGuard = 0xDEADBEEF;
  std::vector<std::uint32_t> buf(input);
  buf.resize(n + 8, kGuard);
  int e = -1;
  EXPECT_EQ(cfft_q15(buf, log2n, natural, e), FftStatus::kOk);
  for (std::size_t i = n; i < n + 8; ++i) EXPECT_EQ(buf[i], kGuard) << "guard word " << i;
  const auto ref = dft(input);
  double sig = 0.0;
  double err = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t pos = natural ? k : bit_reverse_index(static_cast<std::uint32_t>(k), log2n);
    const cd y = unpack(buf[pos]) * std::ldexp(1.0, e);
    sig += std::norm(ref[k]);
    err += std::norm(ref[k] - y);
  }
  return 10.0 * std::log10(sig / err);
}

std::vector<std::uint32_t> random_input(std::size_t n, int amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> u(-amplitude, amplitude);
  std::vector<std::uint32_t> x(n);
  for (auto& v : x) v = pack(u(rng), u(rng));
  return x;
}

std::vector<std::uint32_t> tone_input(std::size_t n, double cycles, double amplitude) {
  std::vector<std::uint32_t> x(n);
  for (std::size_t t = 0; t < n; ++t) {
    const double a = 2.0 * M_PI * cycles * static_cast<double>(t) / static_cast<double>(n);
    x[t] = pack(static_cast<int>(std::lround(amplitude * std::cos(a))),
                static_cast<int>(std::lround(amplitude * std::sin(a))));
  }
  return x;
}

class FftSizes : public ::testing::TestWithParam<unsigned> {};

// CMSIS-DSP's arm_cfft_q15 reaches 49 to 65 dB (docs/benchmarks.md): at least 49 dB at every size.
TEST_P(FftSizes, FullScaleRandomInputAtLeast49dB) {
  const unsigned l = GetParam();
  const double snr = fft_snr_db(random_input(1U << l, 32767, 11U + l), l);
  RecordProperty("snr_db", std::to_string(snr));
  std::printf("cfft_q15 N=%u full-scale random: %.1f dB\n", 1U << l, snr);
  EXPECT_GE(snr, 49.0);
}

TEST_P(FftSizes, ToneAtLeast49dB) {
  const unsigned l = GetParam();
  const double snr = fft_snr_db(tone_input(1U << l, 3.3, 30000.0), l);
  std::printf("cfft_q15 N=%u tone: %.1f dB\n", 1U << l, snr);
  EXPECT_GE(snr, 49.0);
}

// Block floating point: a weak input (about 6 bits) keeps its precision
// instead of being shifted away by fixed 1/N scaling.
TEST_P(FftSizes, WeakInputKeepsPrecision) {
  const unsigned l = GetParam();
  const double snr = fft_snr_db(random_input(1U << l, 40, 5U + l), l);
  std::printf("cfft_q15 N=%u weak (+-40 LSB) random: %.1f dB\n", 1U << l, snr);
  EXPECT_GE(snr, 49.0);
}

TEST_P(FftSizes, BitReversedOrderMatchesNatural) {
  const unsigned l = GetParam();
  const auto x = random_input(1U << l, 20000, 3U);
  EXPECT_GE(fft_snr_db(x, l, false), 49.0);
}

INSTANTIATE_TEST_SUITE_P(Sizes16To512, FftSizes, ::testing::Values(4U, 5U, 6U, 7U, 8U, 9U));

TEST(Fft, RejectsBadSizeAndShortBuffer) {
  std::vector<std::uint32_t> buf(64, 0U);
  int e = 0;
  EXPECT_EQ(cfft_q15(buf, 3, true, e), FftStatus::kBadSize);
  EXPECT_EQ(cfft_q15(buf, 10, true, e), FftStatus::kBadSize);
  EXPECT_EQ(cfft_q15(buf, 7, true, e), FftStatus::kBufferTooSmall);
}

// Positive frequency in a low bin (forward transform, exp(-j...)).
TEST(Fft, PositiveToneLandsInItsBin) {
  auto x = tone_input(64, 5.0, 8000.0);
  int e = 0;
  ASSERT_EQ(cfft_q15(x, 6, true, e), FftStatus::kOk);
  std::size_t best = 0;
  for (std::size_t k = 0; k < 64; ++k) {
    if (std::norm(unpack(x[k])) > std::norm(unpack(x[best]))) best = k;
  }
  EXPECT_EQ(best, 5U);
  // Peak = N * A = 64 * 8000.
  EXPECT_NEAR(std::abs(unpack(x[5])) * std::ldexp(1.0, e), 64.0 * 8000.0, 64.0 * 8000.0 * 2e-3);
}

// The portable SIMD shim against the instructions' definitions (saturation, halving).
TEST(Simd, LaneOperationsMatchDefinitions) {
  const std::uint32_t a = pack(30000, -30000);
  const std::uint32_t b = pack(10000, 10000);
  EXPECT_EQ(simd::qadd16(a, b), pack(32767, -20000));
  EXPECT_EQ(simd::qsub16(a, b), pack(20000, -32768));
  EXPECT_EQ(simd::shadd16(pack(-3, 5), pack(0, 0)), pack(-2, 2));  // floor
  EXPECT_EQ(simd::qsax(pack(1, 2), pack(10, 20)), pack(1 + 20, 2 - 10));
  EXPECT_EQ(simd::qasx(pack(1, 2), pack(10, 20)), pack(1 - 20, 2 + 10));
  EXPECT_EQ(simd::smusd(pack(3, 4), pack(5, 6)), 3 * 5 - 4 * 6);
  EXPECT_EQ(simd::smuadx(pack(3, 4), pack(5, 6)), 3 * 6 + 4 * 5);
  EXPECT_EQ(simd::headroom_bits(simd::magnitude_bits(pack(1, -1))), 14U);
  EXPECT_EQ(simd::headroom_bits(simd::magnitude_bits(pack(0, 16384))), 0U);
  EXPECT_EQ(simd::headroom_bits(simd::magnitude_bits(pack(-4096, 0))), 3U);
  // Unsigned lanes (the code scan): saturating subtract, wrapping add, max and min from them.
  EXPECT_EQ(simd::uqsub16(0x0FFF0005U, 0x00100009U), 0x0FEF0000U);
  EXPECT_EQ(simd::add16(0xFFFF0001U, 0x00020003U), 0x00010004U);
  const std::uint32_t x = 0x0123F000U;
  const std::uint32_t y = 0x0FFF0002U;
  EXPECT_EQ(simd::add16(y, simd::uqsub16(x, y)), 0x0FFFF000U);  // lane-wise max
  EXPECT_EQ(simd::sub16(y, simd::uqsub16(y, x)), 0x01230002U);  // lane-wise min
  EXPECT_EQ(simd::pack_shr(-8192, 4096, 3), pack(-1024, 512));
  EXPECT_EQ(simd::pack_shr((1 << 27) - 1, -(1 << 27), 12), pack(32767, -32768));
}

}  // namespace

#include "fft_vectors.hpp"

namespace {
// Bit identity with the Cortex-M4 build: the QEMU image checks the same hash.
TEST(Fft, OutputHashMatchesTheTargetBuild) {
  std::vector<std::uint32_t> buf(512);
  const std::uint32_t h = fft_vectors::hash_all(buf);
  std::printf("fft hash 0x%08X\n", h);
  EXPECT_EQ(h, fft_vectors::kExpectedFftHash);
  std::vector<std::int32_t> buf31(1024);
  const std::uint32_t h31 = fft_vectors::hash_all_q31(buf31);
  std::printf("fft q31 hash 0x%08X\n", h31);
  EXPECT_EQ(h31, fft_vectors::kExpectedFftQ31Hash);
}
}  // namespace

namespace {
// q31: against the double DFT, far beyond q15 (CMSIS-DSP's arm_cfft_q31: about 150 dB).
class FftQ31Sizes : public ::testing::TestWithParam<unsigned> {};
TEST_P(FftQ31Sizes, RandomInputAtLeast120dB) {
  const unsigned l = GetParam();
  const std::size_t n = 1U << l;
  std::mt19937 rng(40 + l);
  std::uniform_int_distribution<std::int32_t> u(-(1 << 30), 1 << 30);
  std::vector<std::int32_t> x(2 * n + 4, 0x5A5A5A5A);
  std::vector<cd> in(n);
  for (std::size_t t = 0; t < n; ++t) {
    x[2 * t] = u(rng);
    x[2 * t + 1] = u(rng);
    in[t] = cd(x[2 * t], x[2 * t + 1]);
  }
  int e = -1;
  ASSERT_EQ(cfft_q31(x, l, true, e), FftStatus::kOk);
  for (std::size_t i = 2 * n; i < 2 * n + 4; ++i) EXPECT_EQ(x[i], 0x5A5A5A5A);
  double sig = 0.0, err = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    cd ref{};
    for (std::size_t t = 0; t < n; ++t) {
      const double a = -2.0 * M_PI * static_cast<double>((k * t) % n) / static_cast<double>(n);
      ref += in[t] * cd(std::cos(a), std::sin(a));
    }
    const cd y = cd(x[2 * k], x[2 * k + 1]) * std::ldexp(1.0, e);
    sig += std::norm(ref);
    err += std::norm(ref - y);
  }
  const double snr = 10.0 * std::log10(sig / err);
  std::printf("cfft_q31 N=%zu random: %.1f dB\n", n, snr);
  EXPECT_GE(snr, 120.0);
}
INSTANTIATE_TEST_SUITE_P(Sizes16To512, FftQ31Sizes, ::testing::Values(4U, 5U, 6U, 7U, 8U, 9U));

TEST(FftQ31, RejectsBadSizeAndShortBuffer) {
  std::vector<std::int32_t> buf(64, 0);
  int e = 0;
  EXPECT_EQ(cfft_q31(buf, 3, true, e), FftStatus::kBadSize);
  EXPECT_EQ(cfft_q31(buf, 6, true, e), FftStatus::kBufferTooSmall);  // 64 points need 128 words
}
}  // namespace

// The pruned transform (only some outputs, times a gain) against the full
// transform at the same positions: the same bits, the same exponent, and
// nothing written outside the planned slots. Every size, every scaling path
// (amplitudes from weak to full scale), contiguous bin ranges as the detector
// uses and scattered bins.
namespace {
std::uint32_t times_gain(std::uint32_t x, std::int32_t gain) {
  if (gain == 32768) return x;
  const std::int32_t re = (simd::portable::lo(x) * gain) >> 15;
  const std::int32_t im = (simd::portable::hi(x) * gain) >> 15;
  return simd::portable::pack(re, im);
}
}  // namespace

TEST(Fft, PrunedTransformGivesTheFullTransformsBits) {
  std::mt19937 rng(7);
  for (unsigned l = kFftMinLog2; l <= kFftMaxLog2; ++l) {
    const std::uint32_t n = 1U << l;
    for (const int amplitude : {3, 200, 4000, 32767}) {
      for (int trial = 0; trial < 6; ++trial) {
        std::uniform_int_distribution<int> v(-amplitude, amplitude);
        std::vector<std::uint32_t> x(n);
        for (auto& w : x) w = pack(v(rng), v(rng));
        // The wanted bins: a contiguous range (trials 0..2) or a random subset.
        std::vector<std::uint32_t> bins;
        if (trial < 3) {
          const std::uint32_t first = std::uniform_int_distribution<std::uint32_t>(0, n / 2)(rng);
          const std::uint32_t count = std::uniform_int_distribution<std::uint32_t>(1, n - first)(rng);
          for (std::uint32_t k = first; k < first + count; ++k) bins.push_back(k);
        } else {
          for (std::uint32_t k = 0; k < n; ++k) {
            if (rng() % 3U == 0U) bins.push_back(k);
          }
        }
        constexpr std::size_t kStride = 3;  // every third word of out is a slot
        std::vector<FftOutput> outputs;
        for (std::size_t i = 0; i < bins.size(); ++i) {
          outputs.push_back(
              {static_cast<std::uint16_t>(bit_reverse_index(bins[i], l)), static_cast<std::uint16_t>(i * kStride)});
        }
        const FftOutputPlan plan = plan_pruned_outputs(outputs, l);
        ASSERT_EQ(plan.kind_end[3], outputs.size());
        const std::int32_t gain =
            std::array<std::int32_t, 4>{32768, 32767, 12345, 0}[static_cast<std::size_t>(trial) % 4U];
        std::vector<std::uint32_t> full = x;
        int e_full = 0;
        cfft_q15_known_headroom(full.data(), l, block_headroom(full), false, e_full);
        constexpr std::uint32_t kGuard = 0xDEADBEEFU;
        std::vector<std::uint32_t> out(bins.size() * kStride + 1, kGuard);
        std::vector<std::uint32_t> work = x;
        int e = 0;
        cfft_q15_pruned(work.data(), l, block_headroom(x), plan, gain, out.data(), e);
        EXPECT_EQ(e, e_full) << "N " << n;
        for (std::size_t i = 0; i < bins.size(); ++i) {
          EXPECT_EQ(out[i * kStride], times_gain(full[bit_reverse_index(bins[i], l)], gain))
              << "N " << n << " bin " << bins[i] << " gain " << gain;
          EXPECT_EQ(out[i * kStride + 1], kGuard);  // out has bins * stride + 1 words
          if (i * kStride + 2 < out.size()) {
            EXPECT_EQ(out[i * kStride + 2], kGuard);
          }
        }
        EXPECT_EQ(out.back(), kGuard);
      }
    }
  }
}

// The windowed transform (the window applied as the first stage reads the
// codes) against the window applied first, here in plain integer arithmetic
// ((d * w) >> 16 per lane, the definition of SMULWB / SMULWT), and the full
// transform: the same bits at every wanted bin and the same exponent, for
// every size, both channel orders in memory, codes from a weak chirp to one
// swinging the whole 12-bit range, at the scale the range stage uses.
TEST(Fft, WindowedTransformGivesTheWindowedInputsFullTransformsBits) {
  std::mt19937 rng(16);
  for (unsigned l = kFftMinLog2; l <= kFftMaxLog2; ++l) {
    const std::uint32_t n = 1U << l;
    for (const int swing : {3, 60, 900, 2047, 2100}) {
      for (int trial = 0; trial < 4; ++trial) {
        // I and Q blocks side by side (Q first on odd trials), one code of offset: the pair loads
        // are unaligned on trials 2 and 3.
        std::vector<std::uint16_t> codes(2 * n + 2);
        const std::size_t offset = trial >= 2 ? 1U : 0U;
        std::uniform_int_distribution<int> v(std::max(0, 2048 - swing), std::min(4095, 2048 + swing));
        for (auto& c : codes) c = static_cast<std::uint16_t>(v(rng));
        const std::uint16_t* ci = codes.data() + offset + ((trial % 2) != 0 ? n : 0U);
        const std::uint16_t* cq = codes.data() + offset + ((trial % 2) != 0 ? 0U : n);
        // The range stage's scale: the chirp's mean, its largest deviation d < 2^b, shift min(14, b + 3).
        std::int64_t si = 0;
        std::int64_t sq = 0;
        for (std::uint32_t k = 0; k < n; ++k) {
          si += ci[k];
          sq += cq[k];
        }
        const auto mi = static_cast<std::int32_t>((si + n / 2) >> l);
        const auto mq = static_cast<std::int32_t>((sq + n / 2) >> l);
        std::int32_t dev = 0;
        for (std::uint32_t k = 0; k < n; ++k) dev = std::max({dev, std::abs(ci[k] - mi), std::abs(cq[k] - mq)});
        if (dev == 0) continue;
        unsigned b = 0;
        while ((1 << b) <= dev) ++b;
        const unsigned shift = std::min(14U, b + 3U);
        const unsigned headroom = shift - std::min(b, shift);
        ASSERT_GE(headroom, 1U);
        ASSERT_LE(headroom, 3U);
        // A Hann-like q15 window times 2^(16 - shift).
        std::vector<std::int32_t> window(n);
        for (std::uint32_t k = 0; k < n; ++k) {
          const double w = 0.5 - 0.5 * std::cos(2.0 * 3.14159265358979 * k / n);
          window[k] = static_cast<std::int32_t>(std::lround(w * 32767.0)) * (1 << (16U - shift));
        }
        std::vector<std::uint32_t> x(n);
        for (std::uint32_t k = 0; k < n; ++k) {
          const auto re = static_cast<std::int32_t>((static_cast<std::int64_t>(ci[k] - mi) * window[k]) >> 16);
          const auto im = static_cast<std::int32_t>((static_cast<std::int64_t>(cq[k] - mq) * window[k]) >> 16);
          x[k] = pack(re, im);
        }
        ASSERT_GE(block_headroom(x), headroom);
        std::vector<std::uint32_t> full = x;
        int e_full = 0;
        cfft_q15_known_headroom(full.data(), l, headroom, false, e_full);
        std::vector<FftOutput> outputs;
        for (std::uint32_t k = 0; k < n; ++k) {
          outputs.push_back({static_cast<std::uint16_t>(bit_reverse_index(k, l)), static_cast<std::uint16_t>(k)});
        }
        const FftOutputPlan plan = plan_pruned_outputs(outputs, l);
        const std::int32_t gain = trial % 2 == 0 ? 32768 : 23170;
        std::vector<std::uint32_t> out(n, 0xDEADBEEFU);
        std::vector<std::uint32_t> work(n, 0U);
        const WindowedCodes input{ci, cq, static_cast<std::uint32_t>(mi) * 0x10001U,
                                  static_cast<std::uint32_t>(mq) * 0x10001U, window.data()};
        int e = 0;
        cfft_q15_pruned_windowed(input, work.data(), l, headroom, plan, gain, out.data(), e);
        EXPECT_EQ(e, e_full) << "N " << n << " swing " << swing;
        for (std::uint32_t k = 0; k < n; ++k) {
          ASSERT_EQ(out[k], times_gain(full[bit_reverse_index(k, l)], gain))
              << "N " << n << " swing " << swing << " bin " << k << " trial " << trial;
        }
      }
    }
  }
}
