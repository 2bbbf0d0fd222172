#include "sim/frame_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

namespace radavoid::sim {
namespace {

constexpr double kC_mps = 299'792'458.0;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr std::size_t kPadding = 4;
constexpr double kMinRange_m = 0.3;
constexpr double kMaxRange_m = 15.0;
constexpr double kMidCode = 2048.0;
/// Median of a sum of two independent exponential variables of mean 1 (Gamma(2, 1)).
constexpr double kGamma2Median = 1.678347;

[[nodiscard]] bool power_of_two(std::size_t v) noexcept {
  return v != 0 && (v & (v - 1)) == 0;
}

/// In-place radix-2 forward DFT, X[k] = sum x[n] e^{-j 2 pi k n / M}.
void fft(std::vector<std::complex<double>>& x) {
  const std::size_t m = x.size();
  for (std::size_t i = 1, j = 0; i < m; ++i) {
    std::size_t bit = m >> 1U;
    for (; (j & bit) != 0; bit >>= 1U) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(x[i], x[j]);
  }
  for (std::size_t len = 2; len <= m; len <<= 1U) {
    const std::complex<double> w_len = std::polar(1.0, -kTwoPi / static_cast<double>(len));
    for (std::size_t start = 0; start < m; start += len) {
      std::complex<double> w{1.0, 0.0};
      for (std::size_t k = 0; k < len / 2; ++k) {
        const std::complex<double> t = w * x[start + k + len / 2];
        x[start + k + len / 2] = x[start + k] - t;
        x[start + k] += t;
        w *= w_len;
      }
    }
  }
}

[[nodiscard]] double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double hi = v[mid];
  if (v.size() % 2 == 1) return hi;
  const double lo = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lo + hi);
}

[[nodiscard]] double db(double ratio) noexcept {
  return 10.0 * std::log10(std::max(ratio, 1e-30));
}

}  // namespace

bool frame_statistics(std::span<const std::uint16_t> codes, const hal::RadarConfig& radar, FrameStatistics& out) {
  const std::size_t n = radar.samples_per_chirp;
  const std::size_t k_chirps = radar.chirps_per_frame;
  if (codes.size() != hal::frame_code_count(radar) || !power_of_two(n) || k_chirps == 0) return false;
  out = FrameStatistics{};
  const std::size_t m = n * kPadding;
  std::vector<double> w(n);
  std::vector<double> wd(k_chirps);
  for (std::size_t i = 0; i < n; ++i)
    w[i] = 0.5 - 0.5 * std::cos(kTwoPi * static_cast<double>(i) / static_cast<double>(n));
  for (std::size_t i = 0; i < k_chirps; ++i) {
    wd[i] = 0.5 - 0.5 * std::cos(kTwoPi * static_cast<double>(i) / static_cast<double>(k_chirps));
  }
  // range spectra [rx][chirp][bin]
  std::vector<std::complex<double>> range(2 * k_chirps * m);
  std::vector<std::complex<double>> buf(m);
  for (std::size_t rx = 0; rx < 2; ++rx) {
    for (std::size_t k = 0; k < k_chirps; ++k) {
      const std::uint16_t* chirp = codes.data() + k * 4 * n;
      const std::uint16_t* i_ch = chirp + (2 * rx) * n;
      const std::uint16_t* q_ch = chirp + (2 * rx + 1) * n;
      std::complex<double> mean{};
      for (std::size_t i = 0; i < n; ++i)
        mean += std::complex<double>{static_cast<double>(i_ch[i]), static_cast<double>(q_ch[i])};
      mean /= static_cast<double>(n);
      std::fill(buf.begin(), buf.end(), std::complex<double>{});
      for (std::size_t i = 0; i < n; ++i) {
        buf[i] = w[i] * (std::complex<double>{static_cast<double>(i_ch[i]), static_cast<double>(q_ch[i])} - mean);
      }
      fft(buf);
      std::copy(buf.begin(), buf.end(), range.begin() + static_cast<std::ptrdiff_t>((rx * k_chirps + k) * m));
    }
  }
  // Doppler per bin; power map [doppler][bin], RX added
  std::vector<double> power(k_chirps * m, 0.0);
  std::vector<std::complex<double>> col(k_chirps);
  const bool k_pow2 = power_of_two(k_chirps);
  for (std::size_t rx = 0; rx < 2; ++rx) {
    for (std::size_t b = 0; b < m; ++b) {
      for (std::size_t k = 0; k < k_chirps; ++k) col[k] = wd[k] * range[(rx * k_chirps + k) * m + b];
      if (k_pow2) {
        fft(col);
        for (std::size_t d = 0; d < k_chirps; ++d) power[d * m + b] += std::norm(col[d]);
      } else {
        for (std::size_t d = 0; d < k_chirps; ++d) {
          std::complex<double> s{};
          for (std::size_t k = 0; k < k_chirps; ++k) {
            s += col[k] * std::polar(1.0, -kTwoPi * static_cast<double>(d * k) / static_cast<double>(k_chirps));
          }
          power[d * m + b] += std::norm(s);
        }
      }
    }
  }
  const double slope_hz_per_s =
      static_cast<double>(radar.bandwidth_hz) / (static_cast<double>(radar.chirp_time_us) * 1e-6);
  const double bin_m =
      kC_mps * static_cast<double>(radar.sample_rate_hz) / (2.0 * slope_hz_per_s * static_cast<double>(m));
  const auto b0 = static_cast<std::size_t>(std::max(0.0, std::ceil(kMinRange_m / bin_m) - 1.0));
  const std::size_t b1 = std::min(static_cast<std::size_t>(std::floor(kMaxRange_m / bin_m)) + 1, m / 2 - 1);
  std::vector<double> cells;
  std::vector<double> zero;
  for (std::size_t d = 0; d < k_chirps; ++d) {
    for (std::size_t b = b0; b <= b1; ++b) cells.push_back(power[d * m + b]);
  }
  double peak = 0.0;
  for (std::size_t b = b0; b <= b1; ++b) {
    zero.push_back(power[b]);
    if (power[b] > peak) {
      peak = power[b];
      out.peak_range_m = static_cast<double>(b) * bin_m;
    }
  }
  const double med = median_of(cells);
  double sum_w2 = 0.0;
  double sum_wd2 = 0.0;
  for (double v : w) sum_w2 += v * v;
  for (double v : wd) sum_wd2 += v * v;
  out.map_median_db = db(med);
  out.noise_rms_codes = std::sqrt(med / (kGamma2Median * 2.0 * sum_w2 * sum_wd2));
  out.peak_over_median_db = db(peak / med);
  out.ridge_over_median_db = db(median_of(zero) / med);
  out.near_range_over_median_db = db(power[1] / med);
  // channels: means, flat tops, rails
  std::size_t flat = 0;
  std::size_t rails = 0;
  double top_sum_sq = 0.0;
  std::size_t top_dof = 0;
  for (std::size_t ch = 0; ch < 4; ++ch) {
    double sum = 0.0;
    std::uint16_t lo = 4095;
    std::uint16_t hi = 0;
    for (std::size_t k = 0; k < k_chirps; ++k) {
      const std::uint16_t* c = codes.data() + (k * 4 + ch) * n;
      for (std::size_t i = 0; i < n; ++i) {
        sum += c[i];
        lo = std::min(lo, c[i]);
        hi = std::max(hi, c[i]);
        rails += (c[i] == 0 || c[i] == 4095) ? 1U : 0U;
      }
    }
    const double count = static_cast<double>(n * k_chirps);
    const double mean = sum / count;
    out.channel_mean_codes[ch] = mean - kMidCode;
    std::size_t near_lo = 0;
    std::size_t near_hi = 0;
    for (std::size_t k = 0; k < k_chirps; ++k) {
      const std::uint16_t* c = codes.data() + (k * 4 + ch) * n;
      for (std::size_t i = 0; i < n; ++i) {
        near_lo += c[i] <= lo + 4 ? 1U : 0U;
        near_hi += c[i] + 4 >= hi ? 1U : 0U;
      }
    }
    const bool lo_top = mean - lo >= 1024.0 && static_cast<double>(near_lo) > 0.05 * count;
    const bool hi_top = hi - mean >= 1024.0 && static_cast<double>(near_hi) > 0.05 * count;
    if (lo_top) flat += near_lo;
    if (hi_top) flat += near_hi;
    // samples on a flat top in every chirp: their spread from chirp to chirp
    for (std::size_t i = 0; i < n && k_chirps > 1; ++i) {
      bool all_lo = lo_top;
      bool all_hi = hi_top;
      double s1 = 0.0;
      for (std::size_t k = 0; k < k_chirps; ++k) {
        const std::uint16_t c = codes[(k * 4 + ch) * n + i];
        all_lo = all_lo && c <= lo + 4;
        all_hi = all_hi && c + 4 >= hi;
        s1 += c;
      }
      if (!all_lo && !all_hi) continue;
      const double m1 = s1 / static_cast<double>(k_chirps);
      for (std::size_t k = 0; k < k_chirps; ++k) {
        const double d = static_cast<double>(codes[(k * 4 + ch) * n + i]) - m1;
        top_sum_sq += d * d;
      }
      top_dof += k_chirps - 1;
    }
  }
  out.flat_top_share = static_cast<double>(flat) / static_cast<double>(codes.size());
  out.flat_top_noise_rms_codes = top_dof == 0 ? 0.0 : std::sqrt(top_sum_sq / static_cast<double>(top_dof));
  out.rail_share = static_cast<double>(rails) / static_cast<double>(codes.size());
  return true;
}

void StatisticsSummary::add(const FrameStatistics& s) noexcept {
  ++frames;
  mean.map_median_db += s.map_median_db;
  mean.noise_rms_codes += s.noise_rms_codes;
  mean.peak_over_median_db += s.peak_over_median_db;
  mean.peak_range_m += s.peak_range_m;
  mean.ridge_over_median_db += s.ridge_over_median_db;
  mean.near_range_over_median_db += s.near_range_over_median_db;
  for (std::size_t c = 0; c < 4; ++c) mean.channel_mean_codes[c] += s.channel_mean_codes[c];
  mean.flat_top_share += s.flat_top_share;
  mean.flat_top_noise_rms_codes += s.flat_top_noise_rms_codes;
  mean.rail_share += s.rail_share;
}

FrameStatistics StatisticsSummary::result() const noexcept {
  if (frames == 0) return {};
  const double f = 1.0 / static_cast<double>(frames);
  FrameStatistics r = mean;
  r.map_median_db *= f;
  r.noise_rms_codes *= f;
  r.peak_over_median_db *= f;
  r.peak_range_m *= f;
  r.ridge_over_median_db *= f;
  r.near_range_over_median_db *= f;
  for (auto& c : r.channel_mean_codes) c *= f;
  r.flat_top_share *= f;
  r.flat_top_noise_rms_codes *= f;
  r.rail_share *= f;
  return r;
}

}  // namespace radavoid::sim
