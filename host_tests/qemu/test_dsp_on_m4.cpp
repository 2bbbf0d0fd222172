// The DSP on the emulated Cortex-M4F: the FFT with the DSP instructions gives
// the host's outputs bit for bit (same hash as host_tests/dsp/test_fft.cpp),
// and the detector finds a synthetic target at the right range, velocity and
// bearing on the target's instruction set and float unit.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "../dsp/fft_vectors.hpp"
#include "common/physics.hpp"
#include "dsp/detector.hpp"
#include "dsp/fft.hpp"
#include "dsp/simd.hpp"
#include "qtest.hpp"

namespace {
using namespace radavoid;

std::uint32_t g_fft_buffer[512];
std::int32_t g_fft_q31_buffer[1024];

void fft_bit_identical_to_host() {
  QCHECK(RADAVOID_DSP_INTRINSICS == 1);  // this image really uses the DSP instructions
  QCHECK(fft_vectors::hash_all(g_fft_buffer) == fft_vectors::kExpectedFftHash);
  QCHECK(fft_vectors::hash_all_q31(g_fft_q31_buffer) == fft_vectors::kExpectedFftQ31Hash);
}

void simd_shim_matches_portable() {
  // Each intrinsic against the portable definition on edge values.
  const std::uint32_t v[] = {0x00000000U, 0x7FFF8000U, 0x80007FFFU, 0x12345678U, 0xFFFF0001U, 0x40004000U};
  for (std::uint32_t a : v) {
    for (std::uint32_t b : v) {
      using namespace dsp::simd;
      const auto lo = [](std::uint32_t x) { return portable::lo(x); };
      const auto hi = [](std::uint32_t x) { return portable::hi(x); };
      QCHECK(qadd16(a, b) == portable::pack(portable::sat16(lo(a) + lo(b)), portable::sat16(hi(a) + hi(b))));
      QCHECK(shsub16(a, b) == portable::pack((lo(a) - lo(b)) >> 1, (hi(a) - hi(b)) >> 1));
      QCHECK(qsax(a, b) == portable::pack(portable::sat16(lo(a) + hi(b)), portable::sat16(hi(a) - lo(b))));
      QCHECK(shasx(a, b) == portable::pack((lo(a) - hi(b)) >> 1, (hi(a) + lo(b)) >> 1));
      QCHECK(smusd(a, b) == lo(a) * lo(b) - hi(a) * hi(b));
      // Unsigned lanes: saturating subtract (the code scan's max / min) and wrapping add.
      const std::uint32_t ua[2] = {a & 0xFFFFU, a >> 16};
      const std::uint32_t ub[2] = {b & 0xFFFFU, b >> 16};
      QCHECK(uqsub16(a, b) == ((ua[0] > ub[0] ? ua[0] - ub[0] : 0U) | ((ua[1] > ub[1] ? ua[1] - ub[1] : 0U) << 16)));
      QCHECK(add16(a, b) == (((ua[0] + ub[0]) & 0xFFFFU) | (((ua[1] + ub[1]) & 0xFFFFU) << 16)));
      // The range stage's packing: products below 2^(b + 15), shifted by s = b + 3 (here b = 12 - s).
      const auto re = static_cast<std::int32_t>(a) >> 4;
      const auto im = static_cast<std::int32_t>(b) >> 4;
      for (unsigned s = 0; s <= 12U; s += 4U) {
        const std::int32_t r = re >> (12U - s);
        const std::int32_t i = im >> (12U - s);
        QCHECK(pack_shr(r, i, s) == portable::pack(r >> s, i >> s));
      }
      // The range window product: 32 x 16 bit, top 32 bits of 48 (any 32-bit a), and the packing.
      const auto wa = static_cast<std::int32_t>(a);
      QCHECK(smulwb(wa, b) == static_cast<std::int32_t>((static_cast<std::int64_t>(wa) * lo(b)) >> 16));
      QCHECK(smulwt(wa, b) == static_cast<std::int32_t>((static_cast<std::int64_t>(wa) * hi(b)) >> 16));
      QCHECK(pack16(wa, static_cast<std::int32_t>(b)) == ((a & 0xFFFFU) | (b << 16)));
    }
  }
}

// The pruned transform on the target: every kept output has the full
// transform's bits (times the gain), for an even and an odd size.
std::uint32_t g_pruned_out[64];
void pruned_fft_matches_full_transform() {
  for (unsigned l : {6U, 7U}) {
    const std::uint32_t n = 1U << l;
    for (std::int32_t gain : {32768, 20000}) {
      const std::span<std::uint32_t> full(g_fft_buffer, n);
      fft_vectors::fill(full, 5U * l, 12U);
      std::uint32_t input[128];
      for (std::uint32_t i = 0; i < n; ++i) input[i] = full[i];
      int e_full = 0;
      dsp::cfft_q15_known_headroom(full.data(), l, dsp::block_headroom(full), false, e_full);
      dsp::FftOutput outputs[22];  // bins 0..21, as the detector keeps them
      for (std::uint16_t b = 0; b < 22U; ++b) {
        outputs[b] = {static_cast<std::uint16_t>(dsp::bit_reverse_index(b, l)), static_cast<std::uint16_t>(2U * b)};
      }
      const dsp::FftOutputPlan plan = dsp::plan_pruned_outputs(outputs, l);
      int e = 0;
      dsp::cfft_q15_pruned(input, l, dsp::block_headroom({input, n}), plan, gain, g_pruned_out, e);
      QCHECK(e == e_full);
      for (std::uint32_t b = 0; b < 22U; ++b) {
        const std::uint32_t x = full[dsp::bit_reverse_index(b, l)];
        const std::uint32_t want = gain == 32768 ? x
                                                 : dsp::simd::portable::pack((dsp::simd::portable::lo(x) * gain) >> 15,
                                                                             (dsp::simd::portable::hi(x) * gain) >> 15);
        QCHECK(g_pruned_out[2U * b] == want);
      }
    }
  }
}

// A point target from docs/interfaces.md's convention, generated in float here.
std::uint16_t g_codes[16 * 64 * 4];
std::uint32_t g_samples[4096];
float g_cells[2048];

// The frame in g_codes through the detector as it is (word-aligned: the
// target's LDM kernels for the code scan and the flat-top count) and one code
// further on (odd-aligned: their portable forms): the same counts, detections
// and power map, bit for bit.
std::uint16_t g_shifted[16 * 64 * 4 + 1];
float g_map[2048];
bool same_at_odd_alignment(dsp::Detector& detector, std::uint16_t chirps, std::uint16_t n) {
  const std::size_t count = static_cast<std::size_t>(chirps) * n * 4U;
  static dsp::DetectionList a;
  static dsp::DetectionList b;
  if (detector.process({std::span<const std::uint16_t>(g_codes, count), chirps, n, 20, 0}, a) !=
      dsp::DetectorStatus::kOk) {
    return false;
  }
  const std::span<const float> map = detector.power_map();
  if (map.size() > 2048U) return false;
  std::copy(map.begin(), map.end(), g_map);
  for (std::size_t i = 0; i < count; ++i) g_shifted[i + 1U] = g_codes[i];
  if (detector.process({std::span<const std::uint16_t>(g_shifted + 1, count), chirps, n, 20, 0}, b) !=
      dsp::DetectorStatus::kOk) {
    return false;
  }
  bool same = a.count == b.count && a.saturated == b.saturated &&
              a.stats.flat_top_samples == b.stats.flat_top_samples &&
              a.stats.clipped_samples == b.stats.clipped_samples;
  for (std::size_t i = 0; same && i < a.count; ++i) {
    same = a.items[i].range_bin == b.items[i].range_bin && a.items[i].doppler_bin == b.items[i].doppler_bin &&
           a.items[i].range_m == b.items[i].range_m && a.items[i].bearing_rad == b.items[i].bearing_rad;
  }
  const std::span<const float> map_b = detector.power_map();
  for (std::size_t i = 0; same && i < map_b.size(); ++i) same = map_b[i] == g_map[i];
  return same;
}

void detector_finds_target() {
  const dsp::DetectorConfig c{};
  const float range_m = 6.3F;
  const float velocity_mps = -2.2F;
  const float bearing_rad = 0.35F;
  const float lambda = kSpeedOfLight_mps / (24.025e9F + 0.1e9F);
  const float slope = 200e6F / 300e-6F;
  const float fb = 2.0F * range_m * slope / kSpeedOfLight_mps;
  std::uint32_t s = 1;
  for (std::uint32_t k = 0; k < 16; ++k) {
    for (std::uint32_t rx = 0; rx < 2; ++rx) {
      for (std::uint32_t n = 0; n < 64; ++n) {
        const float rk = range_m + velocity_mps * static_cast<float>(k) * 500e-6F;
        const float psi = rx == 1 ? 2.0F * kPi * c.rx_spacing_m * std::sin(bearing_rad) / lambda : 0.0F;
        const float ph = 2.0F * kPi * fb * static_cast<float>(n) / 213333.0F + 4.0F * kPi * rk / lambda + psi;
        s = s * 1664525U + 1013904223U;
        const float noise_i = static_cast<float>(static_cast<std::int32_t>(s >> 28) - 8);
        s = s * 1664525U + 1013904223U;
        const float noise_q = static_cast<float>(static_cast<std::int32_t>(s >> 28) - 8);
        g_codes[k * 256 + (2 * rx) * 64 + n] =
            static_cast<std::uint16_t>(std::lround(2048.0F + 200.0F * std::cos(ph) + noise_i));
        g_codes[k * 256 + (2 * rx + 1) * 64 + n] =
            static_cast<std::uint16_t>(std::lround(2048.0F + 200.0F * std::sin(ph) + noise_q));
      }
    }
  }
  QCHECK(dsp::required_sample_words(c) <= 4096U);
  QCHECK(dsp::required_cells(c) <= 2048U);
  static dsp::Detector detector;
  QCHECK(detector.init(c, {g_samples, g_cells}) == dsp::DetectorStatus::kOk);
  static dsp::DetectionList out;
  QCHECK(detector.process({g_codes, 16, 64, 7, 1000}, out) == dsp::DetectorStatus::kOk);
  QCHECK(out.count >= 1U);
  bool found = false;
  for (std::uint32_t i = 0; i < out.count; ++i) {
    const auto& d = out.items[i];
    if (std::fabs(d.range_m - range_m) < 0.05F && std::fabs(d.radial_velocity_mps - velocity_mps) < 0.2F &&
        std::fabs(d.bearing_rad - bearing_rad) < 0.03F) {
      found = true;
    }
  }
  QCHECK(found);
  QCHECK(out.frame_sequence == 7U);
  QCHECK(same_at_odd_alignment(detector, 16, 64));
  // Bad input on the target too: a short frame is rejected and counted.
  QCHECK(detector.process({std::span<const std::uint16_t>(g_codes, 100), 16, 64, 8, 0}, out) ==
         dsp::DetectorStatus::kWrongFrameSize);
  QCHECK(detector.counters().wrong_size == 1U);
}

// The flat-top count of dsp::RangeStageResult written out: per ADC channel,
// the codes within the tolerance of its own extreme (rails left out), when
// they are more than the share of its codes and the extreme lies the swing
// from its mean.
std::uint32_t flat_tops_by_definition(const dsp::DetectorConfig& c, const std::uint16_t* codes, std::uint32_t chirps,
                                      std::uint32_t n) {
  std::uint32_t flat = 0;
  for (std::uint32_t ch = 0; ch < 4U; ++ch) {
    std::uint32_t lo = 0xFFFFU;
    std::uint32_t hi = 0;
    std::uint32_t sum = 0;
    for (std::uint32_t k = 0; k < chirps; ++k) {
      for (std::uint32_t i = 0; i < n; ++i) {
        const std::uint32_t v = codes[(k * 4U + ch) * n + i];
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        sum += v;
      }
    }
    const std::uint32_t mean = sum / (chirps * n);
    std::uint32_t n_lo = 0;
    std::uint32_t n_hi = 0;
    for (std::uint32_t k = 0; k < chirps; ++k) {
      for (std::uint32_t i = 0; i < n; ++i) {
        const std::uint32_t v = codes[(k * 4U + ch) * n + i];
        n_lo += v <= lo + c.flat_top_tolerance_codes && v != 0U ? 1U : 0U;
        n_hi += v + c.flat_top_tolerance_codes >= hi && v < 4095U ? 1U : 0U;
      }
    }
    const float least = c.flat_top_min_share * static_cast<float>(chirps * n);
    if (mean >= lo + c.flat_top_min_swing_codes && static_cast<float>(n_lo) > least) flat += n_lo;
    if (hi >= mean + c.flat_top_min_swing_codes && static_cast<float>(n_hi) > least) flat += n_hi;
  }
  return flat;
}

// Saturation inside the ADC range on the target (part "sat" of issue 16): a
// static tone far past the IF chain's limits, put on flat tops at 14 and 4050
// as the real board does; counted apart from the rails, the frame flagged and
// still measured at the tone's range.
void detector_counts_flat_tops() {
  const dsp::DetectorConfig c{};
  const float range_m = 3.0F;
  const float slope = 200e6F / 300e-6F;
  const float fb = 2.0F * range_m * slope / kSpeedOfLight_mps;
  std::uint32_t on_levels = 0;
  for (std::uint32_t k = 0; k < 16; ++k) {
    for (std::uint32_t ch = 0; ch < 4; ++ch) {
      for (std::uint32_t n = 0; n < 64; ++n) {
        const float ph = 2.0F * kPi * fb * static_cast<float>(n) / 213333.0F + (ch % 2U == 1U ? -0.5F * kPi : 0.0F);
        const float v = std::clamp(2048.0F + 2400.0F * std::cos(ph), 14.0F, 4050.0F);
        const auto code = static_cast<std::uint16_t>(std::lround(v));
        on_levels += (code == 14U || code == 4050U) ? 1U : 0U;
        g_codes[k * 256 + ch * 64 + n] = code;
      }
    }
  }
  static dsp::Detector detector;
  QCHECK(detector.init(c, {g_samples, g_cells}) == dsp::DetectorStatus::kOk);
  static dsp::DetectionList out;
  QCHECK(detector.process({g_codes, 16, 64, 9, 0}, out) == dsp::DetectorStatus::kOk);
  QCHECK(on_levels > 16U * 64U * 4U / 5U);  // the share of the saturated public recordings: 18 to 47 %
  QCHECK(out.saturated);
  QCHECK(out.stats.clipped_samples == 0U);
  QCHECK(out.stats.flat_top_samples >= on_levels &&
         out.stats.flat_top_samples <= on_levels + 128U);  // a flank code repeats in all 16 chirps
  // The count code for code as the definition says (the target's LDM kernels read these codes).
  QCHECK(out.stats.flat_top_samples == flat_tops_by_definition(c, g_codes, 16, 64));
  bool found = false;
  for (std::uint32_t i = 0; i < out.count; ++i) found = found || std::fabs(out.items[i].range_m - range_m) < 0.1F;
  QCHECK(found);
  // A flat top on one side only, and a frame that starts at an odd code (the portable paths).
  for (std::uint32_t i = 0; i < 16U * 64U * 4U; ++i) g_codes[i] = std::max<std::uint16_t>(g_codes[i], 1500U);
  QCHECK(detector.process({g_codes, 16, 64, 10, 0}, out) == dsp::DetectorStatus::kOk);
  QCHECK(out.stats.flat_top_samples > 0U && out.stats.flat_top_samples == flat_tops_by_definition(c, g_codes, 16, 64));
  QCHECK(same_at_odd_alignment(detector, 16, 64));
  // The unclamped tone again (two-sided tops): the same on both paths.
  for (std::uint32_t k = 0; k < 16; ++k) {
    for (std::uint32_t ch = 0; ch < 4; ++ch) {
      for (std::uint32_t n = 0; n < 64; ++n) {
        const float ph = 2.0F * kPi * fb * static_cast<float>(n) / 213333.0F + (ch % 2U == 1U ? -0.5F * kPi : 0.0F);
        g_codes[k * 256 + ch * 64 + n] =
            static_cast<std::uint16_t>(std::lround(std::clamp(2048.0F + 2400.0F * std::cos(ph), 14.0F, 4050.0F)));
      }
    }
  }
  QCHECK(same_at_odd_alignment(detector, 16, 64));
}

}  // namespace

extern "C" int app_main() {
  simd_shim_matches_portable();
  fft_bit_identical_to_host();
  pruned_fft_matches_full_transform();
  detector_finds_target();
  detector_counts_flat_tops();
  radavoid::qtest::finish();
}
