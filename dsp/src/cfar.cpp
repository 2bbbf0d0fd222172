#include "dsp/cfar.hpp"

#include <algorithm>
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

void cfar_scan(const DetectorConfig& config, const DetectorGeometry& geom, const CfarThreshold& threshold,
               std::span<const float> map, DetectionList& out) noexcept {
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
      if (out.count < kMaxDetections) {
        out.items[out.count++] = d;
      } else {
        // Keep the strongest: replace the weakest if this one is stronger.
        std::size_t weakest = 0;
        for (std::size_t i = 1; i < kMaxDetections; ++i) {
          if (out.items[i].snr_db < out.items[weakest].snr_db) weakest = i;
        }
        if (out.items[weakest].snr_db < d.snr_db) out.items[weakest] = d;
        ++out.stats.detections_dropped;
      }
    }
  }
}

}  // namespace radavoid::dsp
