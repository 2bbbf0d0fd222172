#include "dsp/cfar.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>

#include "common/portable_math.hpp"
#include "dsp/detector.hpp"
#include "float_bits.hpp"

namespace radavoid::dsp {
namespace {
// Gamma(2) survival and density: P(X > x) = (1 + x) e^-x, f(x) = x e^-x.
float survival(float x) noexcept {
  return (1.0F + x) * std::exp(-x);
}
float density(float x) noexcept {
  return x * std::exp(-x);
}
}  // namespace

float ca_cfar_pfa(float alpha, unsigned n_train) noexcept {
  const float n = static_cast<float>(n_train);
  const float t = alpha / n;
  return std::pow(1.0F + t, -2.0F * n) * (1.0F + 2.0F * n * t / (1.0F + t));
}

float os_cfar_pfa(float alpha, unsigned n_train, unsigned rank) noexcept {
  // density of the rank-th order statistic: C F^(k-1) (1-F)^(N-k) f,
  // C = N! / ((k-1)! (N-k)!) computed as a product.
  float log_c = 0.0F;
  for (unsigned i = 1; i <= n_train; ++i) log_c += std::log(static_cast<float>(i));
  for (unsigned i = 1; i < rank; ++i) log_c -= std::log(static_cast<float>(i));
  for (unsigned i = 1; i <= n_train - rank; ++i) log_c -= std::log(static_cast<float>(i));
  constexpr unsigned kSteps = 400;  // Simpson over y in [0, 40]
  constexpr float kUpper = 40.0F;
  const float h = kUpper / static_cast<float>(kSteps);
  float sum = 0.0F;
  for (unsigned i = 1; i < kSteps; ++i) {  // the end points contribute 0 (f(0) = 0, tail negligible)
    const float y = h * static_cast<float>(i);
    const float cdf = 1.0F - survival(y);
    const float sf = survival(y);
    if (cdf <= 0.0F || sf <= 0.0F) continue;
    const float log_pdf = log_c + static_cast<float>(rank - 1) * std::log(cdf) +
                          static_cast<float>(n_train - rank) * std::log(sf) + std::log(density(y));
    const float weight = (i % 2U == 1U) ? 4.0F : 2.0F;
    sum += weight * std::exp(log_pdf) * survival(alpha * y);
  }
  return sum * h / 3.0F;
}

float cfar_alpha(CfarKind kind, unsigned n_train, unsigned rank, float pfa) noexcept {
  if (n_train < 1U || n_train > 64U || !(pfa > 0.0F && pfa < 0.5F)) return -1.0F;
  if (kind == CfarKind::kOrderedStatistic && (rank < 1U || rank > n_train)) return -1.0F;
  auto pfa_of = [&](float a) {
    return kind == CfarKind::kCellAveraging ? ca_cfar_pfa(a, n_train) : os_cfar_pfa(a, n_train, rank);
  };
  float lo = 0.0F;
  float hi = 1.0e6F;
  if (pfa_of(hi) > pfa) return -1.0F;
  // Pfa falls with alpha: bisect (geometrically once lo > 0).
  for (int i = 0; i < 32; ++i) {  // the bracket ratio shrinks as r^(1/2^i): 32 steps reach float precision
    const float mid = lo > 0.0F ? std::sqrt(lo * hi) : hi / 1024.0F;
    if (pfa_of(mid) > pfa) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return hi;
}

float window_sidelobe_db(WindowKind kind, float chebyshev_sidelobe_db) noexcept {
  switch (kind) {
    case WindowKind::kRectangular:
      return 13.26F;
    case WindowKind::kHann:
      return 31.47F;
    case WindowKind::kBlackman:
      return 58.11F;
    case WindowKind::kBlackmanHarris:
      return 92.0F;
    case WindowKind::kChebyshev:
      return chebyshev_sidelobe_db;
  }
  return 13.26F;
}

float sidelobe_ratio(WindowKind kind, float chebyshev_sidelobe_db) noexcept {
  // 10^(x / 10) = e^(x ln(10) / 10), the same bits on every platform.
  return repeatable::expf(0.230258509F * (window_sidelobe_db(kind, chebyshev_sidelobe_db) - kSidelobeMaskMarginDb));
}

namespace {

// Appends a hit; beyond kMaxDetections it replaces the weakest if stronger
// (each such hit counted as dropped).
void append_strongest(DetectionList& out, const Detection& d) noexcept {
  if (out.count < kMaxDetections) {
    out.items[out.count++] = d;
    return;
  }
  std::size_t weakest = 0;
  for (std::size_t i = 1; i < kMaxDetections; ++i) {
    if (out.items[i].snr_db < out.items[weakest].snr_db) weakest = i;
  }
  if (out.items[weakest].snr_db < d.snr_db) out.items[weakest] = d;
  ++out.stats.detections_dropped;
}

// One comparator: x, y in ascending order.
[[gnu::always_inline]] inline void order(std::uint32_t& x, std::uint32_t& y) noexcept {
  const std::uint32_t lo = x < y ? x : y;
  y = x < y ? y : x;
  x = lo;
}

// Sorts 8 words ascending: the 19-comparator network (Knuth, TAOCP 5.3.4),
// every input order the same work (written out: the words stay in registers).
[[gnu::always_inline]] inline void sort8(std::uint32_t (&v)[8]) noexcept {
  order(v[0], v[2]);
  order(v[1], v[3]);
  order(v[4], v[6]);
  order(v[5], v[7]);
  order(v[0], v[4]);
  order(v[1], v[5]);
  order(v[2], v[6]);
  order(v[3], v[7]);
  order(v[0], v[1]);
  order(v[2], v[3]);
  order(v[4], v[5]);
  order(v[6], v[7]);
  order(v[2], v[4]);
  order(v[3], v[5]);
  order(v[1], v[4]);
  order(v[3], v[6]);
  order(v[1], v[2]);
  order(v[3], v[4]);
  order(v[5], v[6]);
}

// The 8th smallest of a 16-cell row's bit patterns (row_scan's median for
// doppler_fft_points = 16), the value std::nth_element would select: both
// halves sorted, then the 8th smallest of their union is the smallest of
// max(a[i - 1], b[7 - i]) over i = 0..8 (a[-1] = b[-1] = 0).
[[gnu::always_inline]] inline std::uint32_t median16_bits(const float* row) noexcept {
  std::uint32_t a[8];
  std::uint32_t b[8];
  for (std::uint32_t i = 0; i < 8U; ++i) {
    a[i] = detail::bits_of(row + i);
    b[i] = detail::bits_of(row + 8U + i);
  }
  sort8(a);
  sort8(b);
  std::uint32_t m = a[7] < b[7] ? a[7] : b[7];
  const auto take = [&](std::uint32_t x, std::uint32_t y) {
    const std::uint32_t larger = x > y ? x : y;
    m = larger < m ? larger : m;
  };
  take(a[0], b[6]);
  take(a[1], b[5]);
  take(a[2], b[4]);
  take(a[3], b[3]);
  take(a[4], b[2]);
  take(a[5], b[1]);
  take(a[6], b[0]);
  return m;
}

constexpr std::size_t kMaxRowCells =
    kMaxChirpsPerFrame > kMinDopplerFftPoints ? kMaxChirpsPerFrame : kMinDopplerFftPoints;
static_assert(kMaxRowCells <= 64, "a row's cells are one 64-bit mask");

// A one-sided extent candidate `p` at Doppler bin m of `row` (its range
// neighbours exist; `two_below` / `two_above`: so do the rows two away):
// could a point target's Hann main lobe in its column put it there
// (cfar.hpp, kPairRatio and kSkirtRatio)? A stronger neighbour one row away,
// as the peak, with its own neighbour on the far side: their product with p
// at most kPairRatio of its square; a cell two rows away 1 / kSkirtRatio
// times stronger or more.
bool skirt_of_column(const float* row, std::uint32_t dn, std::uint32_t m, float p, bool two_below,
                     bool two_above) noexcept {
  const float up = (row + dn)[m];
  const float dw = (row - dn)[m];
  const float lim2 = p * (1.0F / kSkirtRatio);
  if (up > p) {
    const float far = two_above ? (row + 2U * dn)[m] : 0.0F;
    if (!(p * far > kPairRatio * up * up)) return true;
  }
  if (dw > p) {
    const float far = two_below ? (row - 2U * dn)[m] : 0.0F;
    if (!(p * far > kPairRatio * dw * dw)) return true;
  }
  return (two_above && (row + 2U * dn)[m] >= lim2) || (two_below && (row - 2U * dn)[m] >= lim2);
}

// A ridge cell that is not a peak, at Doppler bin m of `row` (kept bin b of
// nb; the scan has no range zero padding and b is not bin 0 or 1): a possible
// extent cell (row_scan()). Out of line: rare, and it keeps the scan's loop
// free of its values.
[[gnu::noinline]] bool extent_candidate(const float* row, std::uint32_t dn, std::uint32_t m, std::uint32_t b,
                                        std::uint32_t nb) noexcept {
  if (b + 1U >= nb) return false;  // both range neighbours needed
  const bool two_below = b >= 2U;
  const bool two_above = b + 2U < nb;
  const float p = row[m];
  const float pe = p * (1.0F / kExtentRatio);
  const float pl = p * kExtentRatio;
  const std::uint32_t hi_e = detail::bits_of(&pe);
  const std::uint32_t lo_e = detail::bits_of(&pl);
  const std::uint32_t up = detail::bits_of(row + dn + m);
  const std::uint32_t dw = detail::bits_of(row - dn + m);
  if (up > hi_e || dw > hi_e) return false;
  if (up >= lo_e && dw >= lo_e) return true;
  return (up >= lo_e || dw >= lo_e) && !skirt_of_column(row, dn, m, p, two_below, two_above);
}

}  // namespace

void row_scan(const DetectorConfig& config, const DetectorGeometry& geom, const CfarThreshold& threshold,
              std::span<const float> map, DetectionList& out) noexcept {
  const std::uint32_t dn = geom.doppler_fft_points;
  const std::uint32_t nb = geom.range_bins;
  const std::uint32_t mask = dn - 1U;
  const std::uint32_t first = threshold.cut_first;
  const std::uint32_t last = threshold.cut_last;
  const std::uint64_t full = dn >= 64U ? ~std::uint64_t{0} : (std::uint64_t{1} << dn) - 1U;
  // Per row: the median cell (as bits: the map is never negative or NaN) and the threshold.
  float median[kMaxDetectorRangeBins];
  std::uint32_t limit[kMaxDetectorRangeBins];
  std::uint32_t work[kMaxRowCells > kMaxDetectorRangeBins ? kMaxRowCells : kMaxDetectorRangeBins];
  const std::uint32_t rank = dn / 2U - 1U;  // 0-based: the (dn/2)-th smallest
  for (std::uint32_t b = first; b <= last; ++b) {
    const float* row = map.data() + static_cast<std::size_t>(b) * dn;
    std::uint32_t med_bits = 0;
    if (dn == 16U) {
      med_bits = median16_bits(row);  // the same cell, at a cost that does not depend on the data
    } else {
      for (std::uint32_t m = 0; m < dn; ++m) work[m] = detail::bits_of(row + m);
      std::nth_element(work, work + rank, work + dn);
      med_bits = work[rank];
    }
    const float med = std::bit_cast<float>(med_bits);
    median[b] = med;
    const float t = threshold.alpha * med;
    limit[b] = detail::bits_of(&t);
  }
  {
    const std::uint32_t rows = last - first + 1U;
    for (std::uint32_t i = 0; i < rows; ++i) work[i] = detail::bits_of(median + first + i);
    std::nth_element(work, work + rows / 2U, work + rows);
    out.stats.noise_floor_db = 10.0F * repeatable::log10f(std::max(std::bit_cast<float>(work[rows / 2U]), 1.0e-30F));
  }
  // The scan: ridge cells, and among them the peaks.
  std::uint64_t ridge[kMaxDetectorRangeBins];
  std::uint64_t plateau[kMaxDetectorRangeBins];  // extent cells if on a long ridge: plateaus
  const std::uint32_t st = config.range_zero_padding;
  const std::uint32_t reach_r = kSidelobeMaskBins * st;
  const std::uint32_t reach_d = std::min<std::uint32_t>(
      kSidelobeMaskBins * (dn / config.chirps_per_frame > 0U ? dn / config.chirps_per_frame : 1U), dn / 2U - 1U);
  const std::uint32_t min_rows = kMinExtentBins * st;
  const bool shoulders = config.doppler_window == WindowKind::kHann && dn == config.chirps_per_frame;
  // Bins 0 and 1 carry the per-chirp DC removal (a near target's main lobe
  // reshaped there): no extent cells in them.
  const std::uint32_t plateau_first = geom.first_bin < 2U ? 2U - geom.first_bin : 0U;
  std::uint32_t run = 0;
  bool extents = false;
  std::uint32_t plateau_lo = last + 1U;  // the rows holding plateau cells: plateau_lo..plateau_hi
  std::uint32_t plateau_hi = first;
  for (std::uint32_t b = first; b <= last; ++b) {
    const float* row = map.data() + static_cast<std::size_t>(b) * dn;
    const float* below = row - dn;
    const float* above = row + dn;
    const std::uint32_t t = limit[b];
    std::uint64_t ridge_b = 0;
    std::uint64_t plateau_b = 0;
    for (std::uint32_t m = 0; m < dn; ++m) {
      const std::uint32_t pb = detail::bits_of(row + m);
      if (pb <= t) continue;
      const std::uint32_t mp = (m + 1U) & mask;
      const std::uint32_t mm = (m - 1U) & mask;
      if (!(pb > detail::bits_of(row + mp) && pb >= detail::bits_of(row + mm))) continue;
      // Sidelobe mask: a much stronger cell nearby in the same column or row.
      const float p = row[m];
      const float pr = p * threshold.range_sidelobe_ratio;
      const float pd = p * threshold.doppler_sidelobe_ratio;
      const std::uint32_t lr = detail::bits_of(&pr);
      const std::uint32_t ld = detail::bits_of(&pd);
      bool sidelobe = false;
      const std::uint32_t lo = b >= reach_r ? b - reach_r : 0U;
      const std::uint32_t hi = std::min(b + reach_r, nb - 1U);
      for (std::uint32_t k = lo; k <= hi && !sidelobe; ++k) sidelobe = detail::bits_of(map.data() + k * dn + m) > lr;
      for (std::uint32_t i = 2; i <= reach_d && !sidelobe; ++i) {
        sidelobe = detail::bits_of(row + ((m + i) & mask)) > ld || detail::bits_of(row + ((m - i) & mask)) > ld;
      }
      if (sidelobe) continue;
      ridge_b |= std::uint64_t{1} << m;
      // A peak: also a local maximum over the 8 neighbours (ties as in cfar_scan).
      if (!(pb > detail::bits_of(above + m) && pb >= detail::bits_of(below + m) && pb > detail::bits_of(above + mp) &&
            pb > detail::bits_of(above + mm) && pb >= detail::bits_of(below + mp) &&
            pb >= detail::bits_of(below + mm))) {
        // Not a peak. A possible extent cell: no range neighbour in the
        // column more than 1 / kExtentRatio times stronger (not the skirt of
        // a stronger cell beside it); a plateau when both are at least
        // kExtentRatio times as strong, else (one of them is: a wall's end, a
        // dip of its speckle) one-sided, kept when no point target's main lobe
        // in the column explains it (skirt_of_column()). Without zero
        // padding only (padded cells beside a peak lie on its main lobe's top).
        if (st == 1U && b >= plateau_first && extent_candidate(row, dn, m, b, nb)) plateau_b |= std::uint64_t{1} << m;
        continue;
      }
      const float noise = median[b] * (1.0F / kGamma2MedianOverMean);
      // No detection against a row whose median is 0 (most of its cells
      // exactly zero: no noise, a degenerate frame), as cfar_scan: its SNR
      // would be infinite.
      if (!(noise > 0.0F)) continue;
      Detection d{};
      d.snr_db = 10.0F * repeatable::log10f(p / noise);
      d.range_bin = static_cast<std::uint16_t>(geom.first_bin + b);
      d.doppler_bin = static_cast<std::uint16_t>(m);
      append_strongest(out, d);
      if (!shoulders) continue;
      // A second target two Doppler bins away (Hann): a cell two bins off on
      // the rising slope towards this peak, above the threshold and far above
      // what this peak's main lobe puts there (kShoulderRatio), the largest of
      // its column's three rows.
      const float ps = p * kShoulderRatio;
      const std::uint32_t ls = detail::bits_of(&ps);
      for (const std::uint32_t dir : {std::uint32_t{1U}, mask}) {  // +1 and -1 (mod dn)
        const std::uint32_t q_in = (m + dir) & mask;
        const std::uint32_t q = (q_in + dir) & mask;
        const std::uint32_t q_out = (q + dir) & mask;
        const std::uint32_t qb = detail::bits_of(row + q);
        if (!(qb > t && qb > ls && qb <= detail::bits_of(row + q_in) && qb > detail::bits_of(row + q_out) &&
              qb > detail::bits_of(above + q) && qb >= detail::bits_of(below + q))) {
          continue;
        }
        Detection e{};
        e.snr_db = 10.0F * repeatable::log10f(row[q] / noise);
        e.range_bin = d.range_bin;
        e.doppler_bin = static_cast<std::uint16_t>(q);
        append_strongest(out, e);
      }
    }
    ridge[b] = ridge_b;
    plateau[b] = plateau_b;
    if (plateau_b != 0U) {
      plateau_lo = std::min(plateau_lo, b);
      plateau_hi = b;
    }
    // Extents need a run of rows with ridge cells at least min_rows long.
    run = ridge_b != 0U ? run + 1U : 0U;
    extents = extents || run >= min_rows;
  }
  if (!extents || plateau_lo > plateau_hi) return;
  // Extended reflectors: ridges of at least min_rows rows, each row's cell
  // within one Doppler bin (circular) of the previous row's. A cell lies on
  // such a ridge when min_rows consecutive rows of one include it, all within
  // min_rows - 1 rows of it: only the rows lo..hi around the plateau cells
  // are needed (the same cells as over the whole map).
  const std::uint32_t lo = plateau_lo - first >= min_rows - 1U ? plateau_lo - (min_rows - 1U) : first;
  const std::uint32_t hi = std::min(last, plateau_hi + (min_rows - 1U));
  auto widen = [&](std::uint64_t x) {
    const std::uint64_t up = ((x << 1U) | (x >> (dn - 1U))) & full;
    const std::uint64_t down = (x >> 1U) | ((x & 1U) << (dn - 1U));
    return x | up | down;
  };
  // start[b]: cells starting a ridge of >= k rows upwards (k = 1 .. min_rows;
  // k = 1: ridge[b] itself, read in place).
  std::uint64_t start[kMaxDetectorRangeBins];
  const std::uint64_t* starts = ridge;
  for (std::uint32_t k = 1; k < min_rows; ++k) {
    // Rows in ascending order: start[b + 1] is still the previous k's.
    for (std::uint32_t b = lo; b <= hi; ++b) start[b] = ridge[b] & widen(b < hi ? starts[b + 1U] : 0U);
    starts = start;
  }
  // on[b]: the cells of those ridges.
  std::uint64_t on[kMaxDetectorRangeBins];
  std::uint64_t previous = 0;
  for (std::uint32_t b = lo; b <= hi; ++b) {
    previous = starts[b] | (ridge[b] & widen(previous));
    on[b] = previous;
  }
  for (std::uint32_t b = plateau_lo; b <= plateau_hi; ++b) {
    // A row whose median is 0 gives no extent cells either (as its peaks).
    std::uint64_t extra = median[b] > 0.0F ? on[b] & plateau[b] : 0U;
    const float* row = map.data() + static_cast<std::size_t>(b) * dn;
    while (extra != 0U) {
      const auto m = static_cast<std::uint32_t>(std::countr_zero(extra));
      extra &= extra - 1U;
      if (out.count >= kMaxDetections) {
        ++out.stats.detections_dropped;
        continue;
      }
      const float noise = median[b] * (1.0F / kGamma2MedianOverMean);
      Detection d{};
      d.snr_db = 10.0F * repeatable::log10f(row[m] / noise);
      d.range_bin = static_cast<std::uint16_t>(geom.first_bin + b);
      d.doppler_bin = static_cast<std::uint16_t>(m);
      d.extent = true;
      out.items[out.count++] = d;
    }
  }
}

void cfar_scan(const DetectorConfig& config, const DetectorGeometry& geom, const CfarThreshold& threshold,
               std::span<const float> map, DetectionList& out) noexcept {
  if (config.cfar_kind == CfarKind::kDopplerRow) {
    row_scan(config, geom, threshold, map, out);
    return;
  }
  const std::uint32_t dn = geom.doppler_fft_points;
  const std::uint32_t nb = geom.range_bins;
  const unsigned gr = config.cfar_guard_range;
  const unsigned tr = config.cfar_train_range;
  const unsigned gd = config.cfar_guard_doppler;
  const unsigned td = config.cfar_train_doppler;
  const unsigned st = config.range_zero_padding;
  auto cell = [&](std::uint32_t b, std::uint32_t m) { return map[static_cast<std::size_t>(b) * dn + (m & (dn - 1U))]; };
  float training[kMaxCfarTrainingCells];
  const std::uint32_t mask = dn - 1U;
  for (std::uint32_t b = threshold.cut_first; b <= threshold.cut_last; ++b) {
    const float* row = map.data() + static_cast<std::size_t>(b) * dn;
    const float* below = row - dn;
    const float* above = row + dn;
    for (std::uint32_t m = 0; m < dn; ++m) {
      const float p = row[m];
      // Local maximum over the 8 neighbours (ties go to the higher row, then the higher Doppler bin),
      // compared as bit patterns: the map's values are never negative or NaN,
      // so their order as unsigned integers is their order as floats.
      const std::uint32_t mp = (m + 1U) & mask;
      const std::uint32_t mm = (m - 1U) & mask;
      const std::uint32_t pb = detail::bits_of(row + m);
      if (!(pb > detail::bits_of(row + mp) && pb >= detail::bits_of(row + mm) && pb > detail::bits_of(above + m) &&
            pb >= detail::bits_of(below + m) && pb > detail::bits_of(above + mp) && pb > detail::bits_of(above + mm) &&
            pb >= detail::bits_of(below + mp) && pb >= detail::bits_of(below + mm))) {
        continue;
      }
      // Training cells: range (folded to the other side at the edges), Doppler (circular).
      // Range offsets count unpadded bins (stride = zero padding), so the guard
      // covers the same main lobe whatever the padding.
      unsigned k = 0;
      const unsigned avail_lo = b >= st * gr ? (b - st * gr) / st : 0U;
      const unsigned avail_hi = nb - 1U - b >= st * gr ? (nb - 1U - b - st * gr) / st : 0U;
      unsigned take_lo = std::min(tr, avail_lo);
      unsigned take_hi = std::min(tr, avail_hi);
      if (take_lo < tr) take_hi = std::min(avail_hi, 2U * tr - take_lo);
      if (take_hi < tr) take_lo = std::min(avail_lo, 2U * tr - take_hi);
      for (unsigned i = 1; i <= take_lo; ++i) training[k++] = cell(b - st * (gr + i), m);
      for (unsigned i = 1; i <= take_hi; ++i) training[k++] = cell(b + st * (gr + i), m);
      for (unsigned i = 1; i <= td; ++i) {
        training[k++] = cell(b, m + gd + i);
        training[k++] = cell(b, m + dn - gd - i);
      }
      float noise = 0.0F;
      if (config.cfar_kind == CfarKind::kCellAveraging) {
        float sum = 0.0F;
        for (unsigned i = 0; i < k; ++i) sum += training[i];
        noise = sum / static_cast<float>(k);
      } else {
        const unsigned r = std::min(threshold.os_rank, k) - 1U;
        std::nth_element(training, training + r, training + k);
        noise = training[r];
      }
      if (!(p > threshold.alpha * noise) || !(noise > 0.0F)) continue;
      const std::uint32_t abs_bin = geom.first_bin + b;
      Detection d{};
      d.snr_db = 10.0F * repeatable::log10f(p / noise);
      d.range_bin = static_cast<std::uint16_t>(abs_bin);
      d.doppler_bin = static_cast<std::uint16_t>(m);
      append_strongest(out, d);  // beyond capacity the strongest are kept
    }
  }
}

}  // namespace radavoid::dsp
