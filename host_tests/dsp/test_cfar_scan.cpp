// The CFAR scan against a reference scan written here in double precision
// from the rule in cfar.hpp (local maximum over 8 neighbours, training cells
// folded at the range edges, CA mean or OS rank), on random maps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "dsp/cfar.hpp"
#include "dsp/detector.hpp"

namespace {
using namespace radavoid;
using namespace radavoid::dsp;

struct Hit {
  std::uint32_t b;
  std::uint32_t m;
  double snr_db;
};

std::vector<Hit> reference_scan(const DetectorConfig& c, const DetectorGeometry& g, const CfarThreshold& t,
                                const std::vector<float>& map) {
  const int nb = static_cast<int>(g.range_bins);
  const int dn = static_cast<int>(g.doppler_fft_points);
  auto at = [&](int b, int m) { return static_cast<double>(map[b * dn + ((m % dn) + dn) % dn]); };
  const int st = c.range_zero_padding;
  const int gr = c.cfar_guard_range;
  const int tr = c.cfar_train_range;
  std::vector<Hit> hits;
  for (int b = static_cast<int>(t.cut_first); b <= static_cast<int>(t.cut_last); ++b) {
    for (int m = 0; m < dn; ++m) {
      const double p = at(b, m);
      // Wins ties against the lower row and the lower Doppler bin, loses them to the higher ones.
      bool peak = true;
      for (int db = -1; db <= 1; ++db) {
        for (int dm = -1; dm <= 1; ++dm) {
          if (db == 0 && dm == 0) continue;
          const double q = at(b + db, m + dm);
          const bool lower = db < 0 || (db == 0 && dm < 0);
          peak = peak && (lower ? p >= q : p > q);
        }
      }
      if (!peak) continue;
      // Range training: the cells past the guard on each side (stride = padding),
      // tr per side, a side that runs short made up from the other.
      std::vector<double> below, above;
      for (int i = 1; b - st * (gr + i) >= 0; ++i) below.push_back(at(b - st * (gr + i), m));
      for (int i = 1; b + st * (gr + i) <= nb - 1; ++i) above.push_back(at(b + st * (gr + i), m));
      int take_below = std::min<int>(tr, below.size());
      int take_above = std::min<int>(tr, above.size());
      take_above = std::min<int>(above.size(), 2 * tr - take_below);
      take_below = std::min<int>(below.size(), 2 * tr - take_above);
      std::vector<double> training(below.begin(), below.begin() + take_below);
      training.insert(training.end(), above.begin(), above.begin() + take_above);
      for (int i = 1; i <= c.cfar_train_doppler; ++i) {
        training.push_back(at(b, m + c.cfar_guard_doppler + i));
        training.push_back(at(b, m - c.cfar_guard_doppler - i));
      }
      double noise = 0.0;
      if (c.cfar_kind == CfarKind::kCellAveraging) {
        for (double v : training) noise += v;
        noise /= static_cast<double>(training.size());
      } else {
        std::sort(training.begin(), training.end());
        noise = training[std::min<std::size_t>(t.os_rank, training.size()) - 1];
      }
      if (p > t.alpha * noise && noise > 0.0) {
        hits.push_back({static_cast<std::uint32_t>(b), static_cast<std::uint32_t>(m), 10.0 * std::log10(p / noise)});
      }
    }
  }
  return hits;
}

// Exponential noise (the map's distribution is Gamma(2); any will do here) and a few targets.
std::vector<float> random_map(const DetectorGeometry& g, std::mt19937& rng, int targets) {
  std::exponential_distribution<double> noise(1.0);
  std::vector<float> map(g.range_bins * g.doppler_fft_points);
  for (auto& v : map) v = static_cast<float>(noise(rng));
  std::uniform_int_distribution<std::size_t> cell(0, map.size() - 1);
  for (int i = 0; i < targets; ++i) map[cell(rng)] = static_cast<float>(50.0 + 1000.0 * noise(rng));
  return map;
}

CfarThreshold threshold_for(const DetectorConfig& c, const DetectorGeometry& g, float alpha) {
  const unsigned n_train = 2U * (c.cfar_train_range + c.cfar_train_doppler);
  CfarThreshold t{alpha, std::max(1U, static_cast<unsigned>(std::lround(c.cfar_os_rank * n_train))), 1U,
                  g.range_bins - 2U};
  return t;
}

void expect_same_hits(const DetectorConfig& c, const DetectorGeometry& g, const CfarThreshold& t,
                      const std::vector<float>& map) {
  const std::vector<Hit> want = reference_scan(c, g, t, map);
  ASSERT_LE(want.size(), kMaxDetections);
  DetectionList out;
  cfar_scan(c, g, t, map, out);
  ASSERT_EQ(out.count, want.size());
  EXPECT_EQ(out.stats.detections_dropped, 0U);
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_EQ(out.items[i].range_bin, g.first_bin + want[i].b);
    EXPECT_EQ(out.items[i].doppler_bin, want[i].m);
    EXPECT_NEAR(out.items[i].snr_db, want[i].snr_db, 1e-4);
    EXPECT_EQ(out.items[i].range_m, 0.0F);  // left to the interpolation
    EXPECT_EQ(out.items[i].bearing_rad, 0.0F);
  }
}

TEST(CfarScan, CellAveragingAndOrderedStatisticMatchTheReference) {
  std::mt19937 rng(7);
  int total_hits = 0;
  for (CfarKind kind : {CfarKind::kCellAveraging, CfarKind::kOrderedStatistic}) {
    for (std::uint8_t padding : {1, 2}) {
      DetectorConfig c{};
      c.cfar_kind = kind;
      c.range_zero_padding = padding;
      const DetectorGeometry g = geometry(c);
      ASSERT_EQ(validate(c), DetectorStatus::kOk);
      const CfarThreshold t = threshold_for(c, g, 6.0F);
      for (int trial = 0; trial < 20; ++trial) {
        const std::vector<float> map = random_map(g, rng, 4);
        expect_same_hits(c, g, t, map);
        total_hits += static_cast<int>(reference_scan(c, g, t, map).size());
      }
    }
  }
  EXPECT_GT(total_hits, 100);  // the comparison saw hits, targets and false alarms
}

TEST(CfarScan, TrainingFoldedAtTheRangeEdges) {
  // Targets in the first and last rows under test, wide range training: the
  // training cells come from one side only.
  DetectorConfig c{};
  c.cfar_kind = CfarKind::kCellAveraging;  // the 2-D scan
  c.cfar_guard_range = 2;
  c.cfar_train_range = 6;
  const DetectorGeometry g = geometry(c);
  ASSERT_EQ(validate(c), DetectorStatus::kOk);
  const CfarThreshold t = threshold_for(c, g, 4.0F);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<float> map = random_map(g, rng, 0);
    const std::uint32_t dn = g.doppler_fft_points;
    map[t.cut_first * dn + 3] = 500.0F;
    map[t.cut_last * dn + 9] = 800.0F;
    expect_same_hits(c, g, t, map);
  }
  // One spike on a flat map: exactly one hit, SNR = spike / noise.
  std::vector<float> flat(g.range_bins * g.doppler_fft_points, 2.0F);
  flat[5 * g.doppler_fft_points + 7] = 2000.0F;
  DetectionList out;
  cfar_scan(c, g, t, flat, out);
  ASSERT_EQ(out.count, 1);
  EXPECT_EQ(out.items[0].range_bin, g.first_bin + 5U);
  EXPECT_EQ(out.items[0].doppler_bin, 7U);
  EXPECT_NEAR(out.items[0].snr_db, 30.0F, 1e-4F);
}

TEST(CfarScan, EqualNeighboursGiveOneHitAtTheHigherIndex) {
  DetectorConfig c{};
  c.cfar_kind = CfarKind::kCellAveraging;
  const DetectorGeometry g = geometry(c);
  const CfarThreshold t = threshold_for(c, g, 4.0F);
  const std::uint32_t dn = g.doppler_fft_points;
  std::vector<float> map(g.range_bins * dn, 1.0F);
  map[6 * dn + 3] = map[6 * dn + 4] = 100.0F;    // same row
  map[10 * dn + 8] = map[11 * dn + 8] = 100.0F;  // same Doppler bin
  DetectionList out;
  cfar_scan(c, g, t, map, out);
  ASSERT_EQ(out.count, 2);
  EXPECT_EQ(out.items[0].range_bin, g.first_bin + 6U);
  EXPECT_EQ(out.items[0].doppler_bin, 4U);
  EXPECT_EQ(out.items[1].range_bin, g.first_bin + 11U);
  EXPECT_EQ(out.items[1].doppler_bin, 8U);
}

TEST(CfarScan, BeyondCapacityTheStrongestAreKeptAndTheRestCounted) {
  DetectorConfig c{};
  c.cfar_kind = CfarKind::kCellAveraging;
  c.chirps_per_frame = 64;  // room for many isolated peaks
  c.cfar_train_range = 1;
  const DetectorGeometry g = geometry(c);
  ASSERT_EQ(validate(c), DetectorStatus::kOk);
  const CfarThreshold t = threshold_for(c, g, 4.0F);
  const std::uint32_t dn = g.doppler_fft_points;
  std::vector<float> map(g.range_bins * dn, 1.0F);
  std::vector<float> strengths;
  std::uint32_t k = 0;
  // Peaks 4 rows and 4 Doppler bins apart: none in another's training cells.
  for (std::uint32_t b = 3; b + 2 < g.range_bins; b += 4) {
    for (std::uint32_t m = 0; m < dn; m += 4) {
      const float v = 100.0F + static_cast<float>((k * 37U) % 101U) + 0.001F * static_cast<float>(k);  // all different
      map[b * dn + m] = v;
      strengths.push_back(v);
      ++k;
    }
  }
  ASSERT_GT(strengths.size(), kMaxDetections + 10U);
  DetectionList out;
  cfar_scan(c, g, t, map, out);
  ASSERT_EQ(out.count, kMaxDetections);
  EXPECT_EQ(out.stats.detections_dropped, strengths.size() - kMaxDetections);
  std::sort(strengths.begin(), strengths.end(), std::greater<>());
  std::vector<float> kept;
  for (std::size_t i = 0; i < out.count; ++i) {
    kept.push_back(map[(out.items[i].range_bin - g.first_bin) * dn + out.items[i].doppler_bin]);
  }
  std::sort(kept.begin(), kept.end(), std::greater<>());
  EXPECT_EQ(kept, std::vector<float>(strengths.begin(), strengths.begin() + kMaxDetections));
}

// The row scan's noise per row is the median of the row's cells, the
// (n/2)-th smallest (cfar.hpp): checked through each row's peak SNR against
// std::sort here, on rows of small integer noise (many ties) whose peak sits
// anywhere in the row, for 16 cells (the sorting network) and 32
// (std::nth_element).
TEST(CfarScan, TheRowScansNoiseIsEachRowsMedian) {
  for (const std::uint32_t chirps : {16U, 32U}) {
    DetectorConfig c{};
    c.cfar_kind = CfarKind::kDopplerRow;
    c.chirps_per_frame = static_cast<std::uint16_t>(chirps);
    ASSERT_EQ(validate(c), DetectorStatus::kOk);
    const DetectorGeometry g = geometry(c);
    const std::uint32_t dn = g.doppler_fft_points;
    ASSERT_EQ(dn, chirps);
    const float alpha = cfar_alpha(CfarKind::kOrderedStatistic, dn - 1U, dn / 2U, c.cfar_pfa);
    ASSERT_GT(alpha, 5.0F);  // no noise cell (at most 5 x the median) passes
    const float ratio = sidelobe_ratio(c.doppler_window, c.chebyshev_sidelobe_db);
    const CfarThreshold t{alpha, 1U, 1U, g.range_bins - 2U, ratio, ratio};
    std::mt19937 rng(chirps);
    std::uniform_int_distribution<int> level(1, 5);
    std::uniform_int_distribution<std::uint32_t> column(1, dn / 2U - 2U);
    for (int trial = 0; trial < 20; ++trial) {
      std::vector<float> map(g.range_bins * dn);
      for (auto& v : map) v = static_cast<float>(level(rng));
      // One peak per row, inside alternate halves of the row: no two within a
      // cell of each other (Doppler is circular), none in another's sidelobe mask.
      std::vector<std::uint32_t> peak(g.range_bins);
      for (std::uint32_t b = 0; b < g.range_bins; ++b) {
        peak[b] = column(rng) + (b % 2U) * (dn / 2U);
        map[b * dn + peak[b]] = 1000.0F;
      }
      DetectionList out;
      cfar_scan(c, g, t, map, out);
      ASSERT_EQ(out.count, t.cut_last - t.cut_first + 1U) << "trial " << trial;
      for (std::size_t i = 0; i < out.count; ++i) {
        const std::uint32_t b = out.items[i].range_bin - g.first_bin;
        EXPECT_EQ(out.items[i].doppler_bin, peak[b]);
        std::vector<float> row(map.begin() + b * dn, map.begin() + (b + 1U) * dn);
        std::sort(row.begin(), row.end());
        const double noise = static_cast<double>(row[dn / 2U - 1U]) / static_cast<double>(kGamma2MedianOverMean);
        EXPECT_NEAR(out.items[i].snr_db, 10.0 * std::log10(1000.0 / noise), 1e-4) << "row " << b;
      }
    }
  }
}

}  // namespace
