// Saturation inside the ADC range, as the real Position2Go shows it: the
// receiver chain's flat tops at codes 12..15 and 4048..4052 (issue 16; 18 to
// 46 % of the codes of the four saturated public recordings sit on them).
// The frames are the double-precision tones of synthetic_frame.hpp passed
// through a soft limit at those levels; the expectations come from the frame
// itself (its codes on the flat tops, counted here) and from physics (the beat
// frequency 2RS/c of the tone, which saturation keeps).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "dsp/detector.hpp"
#include "synthetic_frame.hpp"

namespace {

using radavoid::dsp::DetectionList;
using radavoid::dsp::DetectorConfig;
using radavoid::dsp::DetectorStatus;

// The board's limits: each code at or below the low level (at or above the high
// one) sits on a level drawn from 12..15 (4048..4052), as the recordings show.
std::vector<std::uint16_t> saturate(std::vector<std::uint16_t> codes, std::mt19937& rng) {
  std::uniform_int_distribution<int> low(12, 15);
  std::uniform_int_distribution<int> high(4048, 4052);
  for (auto& v : codes) {
    if (v <= 15) v = static_cast<std::uint16_t>(low(rng));
    if (v >= 4048) v = static_cast<std::uint16_t>(high(rng));
  }
  return codes;
}

std::size_t codes_on_the_levels(const std::vector<std::uint16_t>& codes) {
  return static_cast<std::size_t>(
      std::count_if(codes.begin(), codes.end(), [](std::uint16_t v) { return (v >= 12 && v <= 15) || v >= 4048; }));
}

const radavoid::dsp::Detection* nearest(const DetectionList& l) {
  const radavoid::dsp::Detection* best = nullptr;
  for (std::size_t i = 0; i < l.count; ++i) {
    if (best == nullptr || l.items[i].range_m < best->range_m) best = &l.items[i];
  }
  return best;
}

struct Case {
  double range_m;
  double amplitude_lsb;  // complex amplitude: per component peak
  double low_share;      // the flat-top share it gives (checked, so the case means what it says)
  double high_share;
};

// From 18 % (the least saturated recording) to 46 % (the most): amplitude A
// over the limit L = 2036 puts 1 - (2 / pi) asin(L / A) of the codes on the levels.
TEST(Saturation, FlatTopsAt14And4050CountedApartFromTheRailsAndTheFrameFlagged) {
  const DetectorConfig c{};
  synth::Rig rig;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  const Case cases[] = {{3.07, 2150.0, 0.15, 0.25},
                        {2.20, 2450.0, 0.25, 0.40},
                        {3.45, 2680.0, 0.36, 0.47},
                        {1.2, 2400.0, 0.22, 0.40},
                        {6.0, 2400.0, 0.22, 0.40}};
  std::mt19937 rng(16);
  for (const Case& k : cases) {
    synth::Scene s;
    s.noise_sigma_lsb = 4.0;
    s.targets = {{k.range_m, 0.1, 0.0, k.amplitude_lsb}};
    const auto codes = saturate(synth::make_frame(c, s, rng), rng);
    const std::size_t on_levels = codes_on_the_levels(codes);
    const double share = static_cast<double>(on_levels) / static_cast<double>(codes.size());
    ASSERT_GT(share, k.low_share) << k.range_m;
    ASSERT_LT(share, k.high_share) << k.range_m;
    DetectionList out;
    ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk) << k.range_m;
    EXPECT_EQ(out.stats.clipped_samples, 0U);  // nothing on the rails
    // Every code on the levels is on a flat top; the tolerance (4 codes from
    // the channel's extreme) may add a code of the steep flank now and then.
    EXPECT_GE(out.stats.flat_top_samples, on_levels) << k.range_m;
    EXPECT_LE(out.stats.flat_top_samples, on_levels + codes.size() / 200U) << k.range_m;
    EXPECT_TRUE(out.saturated);
    // Saturation keeps the beat frequency: the nearest detection is the tone,
    // f_b = 2 R S / c, within a tenth of a range bin (0.75 m) plus the
    // interpolation's bias below 3 m (interpolation.hpp).
    const auto* d = nearest(out);
    ASSERT_NE(d, nullptr) << k.range_m;
    const double tolerance_m = k.range_m < 3.0 ? 0.12 : 0.075;
    EXPECT_NEAR(d->range_m, k.range_m, tolerance_m) << "amplitude " << k.amplitude_lsb;
  }
  EXPECT_EQ(rig.detector.counters().saturated_frames, std::size(cases));
}

TEST(Saturation, FlatTopsDoNotRejectTheFrameEvenWithNoClippingAllowed) {
  DetectorConfig c{};
  c.max_clipped_fraction = 0.0F;  // the rails: not one code
  synth::Rig rig;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  std::mt19937 rng(3);
  synth::Scene s;
  s.noise_sigma_lsb = 4.0;
  s.targets = {{2.2, 0.0, 0.0, 2500.0}};
  const auto codes = saturate(synth::make_frame(c, s, rng), rng);
  DetectionList out;
  ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
  EXPECT_TRUE(out.saturated);
  EXPECT_GT(out.stats.flat_top_samples, codes.size() / 5U);
  ASSERT_GE(out.count, 1U);
}

// Strong clean signals are not flat tops: a tone swinging nearly the whole
// range, two tones, a tone on a large DC offset, noise alone.
TEST(Saturation, StrongUnsaturatedFramesHaveNoFlatTops) {
  const DetectorConfig c{};
  synth::Rig rig;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  std::mt19937 rng(7);
  std::vector<synth::Scene> scenes(4);
  scenes[0].targets = {{2.2, 0.0, 0.0, 1950.0}};
  scenes[1].targets = {{2.2, 0.0, 0.0, 900.0}, {5.6, 0.0, 0.5, 900.0}};
  scenes[2].targets = {{4.0, 0.2, 0.0, 1500.0}};
  scenes[2].dc_i = 2500.0;
  scenes[3].noise_sigma_lsb = 200.0;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    scenes[i].noise_sigma_lsb = std::max(scenes[i].noise_sigma_lsb, 3.0);
    const auto codes = synth::make_frame(c, scenes[i], rng);
    ASSERT_EQ(*std::min_element(codes.begin(), codes.end()) > 0, true) << i;
    DetectionList out;
    ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk) << i;
    EXPECT_EQ(out.stats.flat_top_samples, 0U) << i;
    EXPECT_FALSE(out.saturated) << i;
  }
  EXPECT_EQ(rig.detector.counters().saturated_frames, 0U);
}

// The configuration decides: a share above what the frame shows, or a swing
// larger than its excursion, and the same frame has no flat tops.
TEST(Saturation, TheConfiguredShareAndSwingDecide) {
  std::mt19937 rng(9);
  DetectorConfig c{};
  synth::Scene s;
  s.noise_sigma_lsb = 4.0;
  s.targets = {{3.0, 0.0, 0.0, 2150.0}};  // about 18 % on the levels: 9 % at each extreme
  const auto codes = saturate(synth::make_frame(c, s, rng), rng);
  for (const float share : {0.05F, 0.2F}) {
    for (const std::uint16_t swing : {std::uint16_t{1024}, std::uint16_t{2040}}) {
      c.flat_top_min_share = share;
      c.flat_top_min_swing_codes = swing;
      synth::Rig rig;
      ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
      DetectionList out;
      ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
      const bool flat = share < 0.1F && swing < 2030;
      EXPECT_EQ(out.stats.flat_top_samples > 0U, flat) << share << " " << swing;
      EXPECT_EQ(out.saturated, flat);
    }
  }
}

}  // namespace

// Clipped on one side only (asymmetric clipping): every fifth code of each
// channel on the high levels, the others near mid-scale, so the low extreme
// lies within the swing of the mean and only the high side is read. Exactly
// the codes on the levels are counted.
TEST(Saturation, AFlatTopOnOneSideAloneIsCounted) {
  const DetectorConfig c{};
  synth::Rig rig;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  std::mt19937 rng(21);
  synth::Scene s;
  s.noise_sigma_lsb = 4.0;
  s.targets = {{3.0, 0.1, 0.0, 100.0}};
  auto codes = synth::make_frame(c, s, rng);
  std::uniform_int_distribution<int> high(4048, 4052);
  for (std::size_t k = 0; k < codes.size(); k += 5) codes[k] = static_cast<std::uint16_t>(high(rng));
  const std::size_t on_high =
      static_cast<std::size_t>(std::count_if(codes.begin(), codes.end(), [](std::uint16_t v) { return v >= 4048; }));
  ASSERT_GT(*std::min_element(codes.begin(), codes.end()), 1800U);  // no low flat top, no low swing
  DetectionList out;
  ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
  EXPECT_TRUE(out.saturated);
  EXPECT_EQ(out.stats.flat_top_samples, on_high);
}

// A saturated frame's many peaks (the row scan passes the clipped echo's
// harmonics): the nearest and the strongest get the full range refinement,
// every other peak the three-point offset, counted; the nearest range is the
// tone's (f_b = 2 R S / c) as on a clean frame, and the frame is flagged.
TEST(Saturation, OnlyTheNearestAndStrongestPeaksOfASaturatedFrameAreRefined) {
  DetectorConfig c{};
  c.cfar_kind = radavoid::dsp::CfarKind::kDopplerRow;
  synth::Rig rig;
  ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
  std::mt19937 rng(16);
  synth::Scene s;
  s.noise_sigma_lsb = 4.0;
  s.targets = {{1.9, 0.0, 0.0, 2680.0}, {5.6, 0.2, 0.0, 300.0}};
  const auto codes = saturate(synth::make_frame(c, s, rng), rng);
  DetectionList out;
  ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk);
  ASSERT_TRUE(out.saturated);
  std::uint32_t peaks = 0;
  for (std::size_t i = 0; i < out.count; ++i) peaks += out.items[i].extent ? 0U : 1U;
  ASSERT_GT(peaks, 2U) << "the case needs more peaks than are refined";
  // The clipped echo is both the nearest and the strongest: one peak refined.
  EXPECT_EQ(out.stats.coarse_ranges, peaks - 1U);
  EXPECT_EQ(rig.detector.counters().coarse_ranges, peaks - 1U);
  const auto* d = nearest(out);
  ASSERT_NE(d, nullptr);
  EXPECT_NEAR(d->range_m, 1.9, 0.12);
  // Every peak still within half a range bin of its cell (the three-point
  // offset is clamped to [-0.5, 0.5] bins).
  const float bin_m = rig.detector.derived().range_bin_m;
  for (std::size_t i = 0; i < out.count; ++i) {
    EXPECT_LE(std::fabs(out.items[i].range_m - static_cast<float>(out.items[i].range_bin) * bin_m),
              0.5F * bin_m + 1e-4F);
  }
  // The same frame unsaturated (the tone below the levels): every peak refined.
  s.targets[0].amplitude_lsb = 1500.0;
  const auto clean = synth::make_frame(c, s, rng);
  ASSERT_EQ(rig.detector.process(synth::view(c, clean), out), DetectorStatus::kOk);
  EXPECT_FALSE(out.saturated);
  EXPECT_EQ(out.stats.coarse_ranges, 0U);
}

namespace {

// The flat-top count as the header defines it, written plainly (every code
// read per question): the frame gate (some chirp's I or Q lies the swing from
// its rounded mean: the deviations OR-ed, as range_stage() documents), then
// per ADC channel its extremes and mean over the frame, each side with the
// swing counted (codes within the tolerance of the extreme, rails left out),
// kept when more than the share.
std::uint32_t reference_flat_tops(const DetectorConfig& c, const std::vector<std::uint16_t>& codes) {
  const std::size_t n = c.samples_per_chirp;
  const std::size_t chirps = c.chirps_per_frame;
  auto block = [&](std::size_t chirp, std::size_t ch) { return codes.data() + (chirp * 4 + ch) * n; };
  std::uint32_t any = 0;
  for (std::size_t k = 0; k < chirps; ++k) {
    for (std::size_t rx = 0; rx < 2; ++rx) {
      std::uint32_t dev = 0;  // the largest deviation of the RX's I and Q from their rounded means
      for (std::size_t ch = 2 * rx; ch < 2 * rx + 2; ++ch) {
        const std::uint16_t* p = block(k, ch);
        std::uint32_t sum = 0;
        for (std::size_t i = 0; i < n; ++i) sum += p[i];
        const std::uint32_t mean = (sum + static_cast<std::uint32_t>(n / 2)) / static_cast<std::uint32_t>(n);
        for (std::size_t i = 0; i < n; ++i) dev = std::max<std::uint32_t>(dev, p[i] > mean ? p[i] - mean : mean - p[i]);
      }
      any |= dev;
    }
  }
  if (any < c.flat_top_min_swing_codes) return 0;
  std::uint32_t flat = 0;
  for (std::size_t ch = 0; ch < 4; ++ch) {
    std::uint32_t lo = 4095, hi = 0, sum = 0;
    for (std::size_t k = 0; k < chirps; ++k) {
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t v = block(k, ch)[i];
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        sum += v;
      }
    }
    const auto total = static_cast<std::uint32_t>(n * chirps);
    const std::uint32_t mean = sum / total;
    const std::uint32_t tol = c.flat_top_tolerance_codes;
    std::uint32_t on_lo = 0, on_hi = 0;
    for (std::size_t k = 0; k < chirps; ++k) {
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t v = block(k, ch)[i];
        if (v != 0 && v <= lo + tol) ++on_lo;
        if (v < 4095 && v + tol >= hi) ++on_hi;
      }
    }
    const float least = c.flat_top_min_share * static_cast<float>(total);
    if (mean >= lo + c.flat_top_min_swing_codes && static_cast<float>(on_lo) > least) flat += on_lo;
    if (hi >= mean + c.flat_top_min_swing_codes && static_cast<float>(on_hi) > least) flat += on_hi;
  }
  return flat;
}

}  // namespace

// The range stage takes each channel's extremes from its own block scan, from
// the first chirp that swings on, and reads the earlier ones again only when
// the frame needs the count: the count is the definition's, code for code, on
// frames whose swing starts late, whose extreme moves late in the frame, with
// codes on the rails, with the RX and I/Q order swapped, and without the swing.
TEST(Saturation, TheFlatTopCountIsTheDefinitionsOnEveryFrame) {
  std::mt19937 rng(31);
  int flagged = 0;
  for (int variant = 0; variant < 12; ++variant) {
    DetectorConfig c{};
    c.rx_swap = (variant & 1) != 0;
    c.iq_swap = (variant & 2) != 0;
    if (variant >= 8) c.flat_top_tolerance_codes = static_cast<std::uint16_t>(variant - 7);
    synth::Rig rig;
    ASSERT_EQ(rig.init(c), DetectorStatus::kOk);
    synth::Scene s;
    s.noise_sigma_lsb = 4.0;
    s.targets = {{2.5, 0.0, 0.1, variant % 3 == 2 ? 900.0 : 2600.0}, {6.0, 0.3, -0.2, 400.0}};
    auto codes = saturate(synth::make_frame(c, s, rng), rng);
    const std::size_t n = c.samples_per_chirp;
    const std::size_t chirp_codes = n * 4;
    if (variant % 4 >= 1) {
      // The first 3, 6 or 9 chirps (odd variants: and the next chirp's first RX) without the swing.
      const std::size_t quiet = static_cast<std::size_t>(variant % 4) * 3U * chirp_codes + (variant % 2) * 2U * n;
      for (std::size_t k = 0; k < quiet; ++k) codes[k] = static_cast<std::uint16_t>(2048 + (codes[k] - 2048) / 8);
    }
    if (variant % 3 == 0) {
      // The low extreme of channel 2 moves down late in the frame; one code at each rail.
      codes[11 * chirp_codes + 2 * n + 5] = 9;
      codes[13 * chirp_codes + 3 * n + 7] = 0;
      codes[14 * chirp_codes + 1 * n + 3] = 4095;
    }
    DetectionList out;
    ASSERT_EQ(rig.detector.process(synth::view(c, codes), out), DetectorStatus::kOk) << variant;
    const std::uint32_t expected = reference_flat_tops(c, codes);
    EXPECT_EQ(out.stats.flat_top_samples, expected) << variant;
    flagged += expected > 0 ? 1 : 0;
  }
  EXPECT_GE(flagged, 8);  // the frames mean what they say: most have flat tops
}
