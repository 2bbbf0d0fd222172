// DSP figures for tools/bench: the q15 FFT per size (forward, natural order,
// including the input headroom scan and the bit reversal, as CMSIS-DSP's
// arm_cfft_q15 with bit reversal on), the whole detection stage per frame
// geometry, and the detector's working RAM.
#include <cmath>
#include <cstdint>

#include "bench.hpp"
#include "common/physics.hpp"
#include "dsp/detector.hpp"
#include "dsp/fft.hpp"

namespace radavoid::bench {
namespace {

std::uint32_t g_fft_input[512];
std::uint32_t g_fft_work[512];
std::uint16_t g_codes[16 * 128 * 4];
std::uint32_t g_samples[16384];
float g_cells[8192];
dsp::Detector g_detector;
dsp::DetectionList g_out;

// Full-scale-ish random input (LCG), 14 bits: the block exponent logic runs as in use.
void make_fft_input() {
  std::uint32_t s = 12345;
  for (auto& w : g_fft_input) {
    s = s * 1664525U + 1013904223U;
    const auto re = static_cast<std::int32_t>(static_cast<std::int16_t>(s >> 16)) >> 2;
    s = s * 1664525U + 1013904223U;
    const auto im = static_cast<std::int32_t>(static_cast<std::int16_t>(s >> 16)) >> 2;
    w = (static_cast<std::uint32_t>(re) & 0xFFFFU) | (static_cast<std::uint32_t>(im) << 16);
  }
}

// Three targets and noise, docs/interfaces.md's convention.
void make_frame(const dsp::DetectorConfig& c, float amplitude) {
  const float lambda = kSpeedOfLight_mps / (24.125e9F);
  const float slope = static_cast<float>(c.bandwidth_hz) / (static_cast<float>(c.chirp_time_us) * 1e-6F);
  const float ranges[3] = {2.7F, 6.1F, 9.4F};
  const float speeds[3] = {-1.5F, 0.4F, 2.2F};
  const float angles[3] = {0.3F, -0.2F, 0.05F};
  const std::uint32_t n = c.samples_per_chirp;
  std::uint32_t s = 99;
  for (std::uint32_t k = 0; k < c.chirps_per_frame; ++k) {
    for (std::uint32_t rx = 0; rx < 2; ++rx) {
      for (std::uint32_t i = 0; i < n; ++i) {
        float re = 0.0F;
        float im = 0.0F;
        for (int t = 0; t < 3; ++t) {
          const float fb = 2.0F * ranges[t] * slope / kSpeedOfLight_mps;
          const float rk =
              ranges[t] + speeds[t] * static_cast<float>(k) * static_cast<float>(c.chirp_repetition_us) * 1e-6F;
          const float psi = rx == 1 ? 2.0F * kPi * c.rx_spacing_m * std::sin(angles[t]) / lambda : 0.0F;
          const float ph = 2.0F * kPi * fb * static_cast<float>(i) / static_cast<float>(c.sample_rate_hz) +
                           4.0F * kPi * rk / lambda + psi;
          re += amplitude * std::cos(ph);
          im += amplitude * std::sin(ph);
        }
        s = s * 1664525U + 1013904223U;
        re += static_cast<float>(static_cast<std::int32_t>(s >> 27) - 16);
        s = s * 1664525U + 1013904223U;
        im += static_cast<float>(static_cast<std::int32_t>(s >> 27) - 16);
        g_codes[k * n * 4 + 2 * rx * n + i] = static_cast<std::uint16_t>(std::lround(2048.0F + re));
        g_codes[k * n * 4 + (2 * rx + 1) * n + i] = static_cast<std::uint16_t>(std::lround(2048.0F + im));
      }
    }
  }
}

// What a frame costs by stage (default 16 x 64): the range stage alone (the
// three-target frame with its last code of chirp 0 above 12 bits is rejected
// right after it; that one RX of one chirp skips the arithmetic), a frame of
// noise only (no detection to interpolate), and the three-target frame.
// kSaturated: the three targets 16 times stronger, on flat tops at codes 14
// and 4050 as the real board saturates (about a third of the codes there, as
// in the saturated public recordings).
enum class FrameContent : std::uint8_t { kTargets, kNoiseOnly, kRejectedAfterRangeStage, kSaturated };

void bench_frame(const char* name, const dsp::DetectorConfig& c, const char* ram_name,
                 FrameContent content = FrameContent::kTargets) {
  if (g_detector.init(c, {g_samples, g_cells}) != dsp::DetectorStatus::kOk) {
    report(name, 0, "instr (init failed)");
    return;
  }
  make_frame(c, content == FrameContent::kNoiseOnly ? 0.0F : 150.0F);
  if (content == FrameContent::kRejectedAfterRangeStage) g_codes[c.samples_per_chirp * 4U - 1U] = 0x1000U;
  const std::size_t count = static_cast<std::size_t>(c.chirps_per_frame) * c.samples_per_chirp * 4U;
  if (content == FrameContent::kSaturated) {
    for (std::size_t i = 0; i < count; ++i) {
      const std::int32_t v = 2048 + 16 * (static_cast<std::int32_t>(g_codes[i]) - 2048);
      g_codes[i] = static_cast<std::uint16_t>(v < 14 ? 14 : (v > 4050 ? 4050 : v));
    }
  }
  const dsp::FrameView frame{std::span<const std::uint16_t>(g_codes, count), c.chirps_per_frame, c.samples_per_chirp, 0,
                             0};
  volatile int detections = 0;
  report(name,
         instructions_per_call(
             [&] {
               (void)g_detector.process(frame, g_out);
               detections = g_out.count;
             },
             5),
         "instr");
  (void)detections;
  if (ram_name != nullptr) {
    const std::size_t bytes = dsp::required_sample_words(c) * sizeof(std::uint32_t) +
                              dsp::required_cells(c) * sizeof(float) + sizeof(dsp::Detector);
    report(ram_name, bytes, "bytes");
  }
}

}  // namespace

void run_dsp_benchmarks() noexcept {
  make_fft_input();
  for (unsigned l = dsp::kFftMinLog2; l <= dsp::kFftMaxLog2; ++l) {
    const std::uint32_t n = 1U << l;
    int e = 0;
    const std::uint64_t instr = instructions_per_call(
        [&] {
          for (std::uint32_t i = 0; i < n; ++i) g_fft_work[i] = g_fft_input[i];
          (void)dsp::cfft_q15(std::span<std::uint32_t>(g_fft_work, n), l, true, e);
        },
        200);
    // The copy of the input (n loads and stores) is not part of the transform.
    const std::uint64_t copy = instructions_per_call(
        [&] {
          for (std::uint32_t i = 0; i < n; ++i) g_fft_work[i] = g_fft_input[i];
        },
        200);
    static const char* const kNames[] = {"cfft_q15_16",  "cfft_q15_32",  "cfft_q15_64",
                                         "cfft_q15_128", "cfft_q15_256", "cfft_q15_512"};
    report(kNames[l - dsp::kFftMinLog2], instr > copy ? instr - copy : 0, "instr");
  }
  // q31 (portable C++, radix-2): for comparison with arm_cfft_q31.
  static std::int32_t q31_input[1024];
  static std::int32_t q31_work[1024];
  for (std::uint32_t i = 0; i < 1024; ++i) {
    q31_input[i] = static_cast<std::int32_t>(g_fft_input[i / 2] << (i % 2 == 0 ? 16 : 0)) >> 2;
  }
  for (unsigned l : {6U, 8U}) {
    const std::uint32_t words = 2U << l;
    int e = 0;
    const std::uint64_t instr = instructions_per_call(
        [&] {
          for (std::uint32_t i = 0; i < words; ++i) q31_work[i] = q31_input[i];
          (void)dsp::cfft_q31(std::span<std::int32_t>(q31_work, words), l, true, e);
        },
        50);
    const std::uint64_t copy = instructions_per_call(
        [&] {
          for (std::uint32_t i = 0; i < words; ++i) q31_work[i] = q31_input[i];
        },
        50);
    report(l == 6U ? "cfft_q31_64" : "cfft_q31_256", instr > copy ? instr - copy : 0, "instr");
  }
  dsp::DetectorConfig c64{};
  bench_frame("frame_dsp_16x64", c64, "dsp_ram_16x64");
  bench_frame("frame_dsp_16x64_range_stage", c64, nullptr, FrameContent::kRejectedAfterRangeStage);
  bench_frame("frame_dsp_16x64_noise_only", c64, nullptr, FrameContent::kNoiseOnly);
  bench_frame("frame_dsp_16x64_saturated", c64, nullptr, FrameContent::kSaturated);
  dsp::DetectorConfig pad4{};
  pad4.range_zero_padding = 4;
  bench_frame("frame_dsp_16x64_pad4", pad4, "dsp_ram_16x64_pad4");
  dsp::DetectorConfig near{};
  near.max_range_m = 10.0F;  // the Doppler stage and the detection scale with the kept range bins
  bench_frame("frame_dsp_16x64_10m", near, nullptr);
  dsp::DetectorConfig os{};
  os.cfar_kind = dsp::CfarKind::kOrderedStatistic;
  bench_frame("frame_dsp_16x64_os", os, nullptr);
  dsp::DetectorConfig row{};
  row.cfar_kind = dsp::CfarKind::kDopplerRow;  // the multi-target row scan (docs/method.md)
  bench_frame("frame_dsp_16x64_row", row, "dsp_ram_16x64_row");
  bench_frame("frame_dsp_16x64_row_saturated", row, nullptr, FrameContent::kSaturated);
  // One-off cost of init() (window design, CFAR factor; OS-CFAR integrates numerically).
  report("detector_init_ca_16x64",
         instructions_per_call(
             [&] {
               (void)g_detector.init(c64, {g_samples, g_cells});
             },
             2),
         "instr");
  report("detector_init_os_16x64",
         instructions_per_call(
             [&] {
               (void)g_detector.init(os, {g_samples, g_cells});
             },
             1),
         "instr");
  dsp::DetectorConfig cheb{};
  cheb.range_window = dsp::WindowKind::kChebyshev;
  cheb.doppler_window = dsp::WindowKind::kChebyshev;
  bench_frame("frame_dsp_16x64_chebyshev", cheb, nullptr);
  report("detector_init_chebyshev_16x64",
         instructions_per_call(
             [&] {
               (void)g_detector.init(cheb, {g_samples, g_cells});
             },
             1),
         "instr");
  dsp::DetectorConfig c128{};
  c128.samples_per_chirp = 128;
  c128.sample_rate_hz = 426666;  // 128 samples in the 300 us chirp
  bench_frame("frame_dsp_16x128", c128, "dsp_ram_16x128");
  dsp::DetectorConfig row128 = c128;
  row128.cfar_kind = dsp::CfarKind::kDopplerRow;
  bench_frame("frame_dsp_16x128_row", row128, nullptr);
}

}  // namespace radavoid::bench
