// Multi-object scenes through the detector, measured against a float
// reference detector written here (the yardstick: per-chirp DC removal, Hann,
// 4x zero padding in range, power summed over both RX, local maxima 10 dB over
// the map median). Frames come from the physics of docs/interfaces.md's
// convention (beat frequency 2 R S / c, Doppler phase 4 pi R_k / lambda per
// chirp, bearing phase between the RX, complex white noise at a given SNR,
// 12-bit codes), made here with a deterministic generator.
//
// SNR: post-integration per RX, N M A^2 / sigma^2 (as test_detector.cpp).
// A target is found when a detection lies within half a range cell and one
// Doppler bin of it; a detection is false when no target (or wall scatterer)
// lies within 1.5 range cells and 1.5 Doppler bins of it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <vector>

#include "dsp/detector.hpp"

namespace {
using namespace radavoid;
using namespace radavoid::dsp;
using cd = std::complex<double>;

constexpr double kC = 299792458.0;

struct Point {
  double range_m = 5.0;
  double bearing_rad = 0.0;
  double velocity_mps = 0.0;
  double amplitude_lsb = 10.0;
  double phase_rad = 0.0;
};

// The detector under test: the row scan (`cfar_kind = row`; the closed loop's
// default is still CA, docs/method.md says why).
DetectorConfig row_scan() {
  DetectorConfig c{};
  c.cfar_kind = CfarKind::kDopplerRow;
  return c;
}

double wavelength(const DetectorConfig& c) {
  return kC / (static_cast<double>(c.start_frequency_hz) + 0.5 * c.bandwidth_hz);
}

// One frame of codes: every point's complex exponential by recurrence (exact
// enough in double over 256 samples), noise E|n|^2 = sigma^2, rounded and
// clamped to 0..4095 around 2048.
std::vector<std::uint16_t> make_frame(const DetectorConfig& c, const std::vector<Point>& pts, double sigma,
                                      std::mt19937& rng) {
  const std::size_t n = c.samples_per_chirp;
  const std::size_t m = c.chirps_per_frame;
  const double lambda = wavelength(c);
  const double slope = c.bandwidth_hz / (c.chirp_time_us * 1e-6);
  const double prt = c.chirp_repetition_us * 1e-6;
  std::vector<cd> x(m * 2 * n, cd{});
  for (const Point& p : pts) {
    const cd step = std::polar(1.0, 2.0 * M_PI * (2.0 * p.range_m * slope / kC) / c.sample_rate_hz);
    const double psi = 2.0 * M_PI * c.rx_spacing_m * std::sin(p.bearing_rad) / lambda;
    for (std::size_t k = 0; k < m; ++k) {
      const double rk = p.range_m + p.velocity_mps * static_cast<double>(k) * prt;
      for (std::size_t rx = 0; rx < 2; ++rx) {
        cd ph = std::polar(p.amplitude_lsb, 4.0 * M_PI * rk / lambda + (rx == 1 ? psi : 0.0) + p.phase_rad);
        cd* out = &x[(k * 2 + rx) * n];
        for (std::size_t s = 0; s < n; ++s) {
          out[s] += ph;
          ph *= step;
        }
      }
    }
  }
  std::normal_distribution<double> g(0.0, sigma / std::sqrt(2.0));
  std::vector<std::uint16_t> codes(m * n * 4);
  auto code = [](double v) {
    const long r = std::lround(v);
    return static_cast<std::uint16_t>(r < 0 ? 0 : (r > 4095 ? 4095 : r));
  };
  for (std::size_t k = 0; k < m; ++k) {
    for (std::size_t rx = 0; rx < 2; ++rx) {
      for (std::size_t s = 0; s < n; ++s) {
        const cd v = x[(k * 2 + rx) * n + s];
        codes[k * n * 4 + (2 * rx) * n + s] = code(2048.0 + v.real() + g(rng));
        codes[k * n * 4 + (2 * rx + 1) * n + s] = code(2048.0 + v.imag() + g(rng));
      }
    }
  }
  return codes;
}

// ---- The float reference detector ------------------------------------------
struct RefHit {
  double range_m;
  int doppler_bin;
};

std::vector<RefHit> reference_detect(const DetectorConfig& c, const std::vector<std::uint16_t>& codes) {
  const int n = c.samples_per_chirp;
  const int m = c.chirps_per_frame;
  const int pad = 4;
  const int nr = n * pad;
  const double slope = c.bandwidth_hz / (c.chirp_time_us * 1e-6);
  const double bin_m = kC * c.sample_rate_hz / (2.0 * slope * nr);
  const int k_first = static_cast<int>(std::ceil(c.min_range_m / bin_m));
  const int k_last = static_cast<int>(std::floor(c.max_range_m / bin_m));
  const int k0 = k_first - 1;
  const int nk = k_last + 1 - k0 + 1;
  std::vector<double> wr(n), wd(m);
  for (int i = 0; i < n; ++i) wr[i] = 0.5 - 0.5 * std::cos(2.0 * M_PI * i / n);
  for (int i = 0; i < m; ++i) wd[i] = 0.5 - 0.5 * std::cos(2.0 * M_PI * i / m);
  std::vector<double> power(static_cast<std::size_t>(nk) * m, 0.0);
  std::vector<cd> spec(static_cast<std::size_t>(nk) * m);
  for (int rx = 0; rx < 2; ++rx) {
    for (int k = 0; k < m; ++k) {
      std::vector<cd> s(n);
      cd mean{};
      for (int i = 0; i < n; ++i) {
        s[i] = cd(codes[k * n * 4 + 2 * rx * n + i], codes[k * n * 4 + (2 * rx + 1) * n + i]);
        mean += s[i];
      }
      mean /= static_cast<double>(n);
      for (int i = 0; i < n; ++i) s[i] = (s[i] - mean) * wr[i];
      for (int b = 0; b < nk; ++b) {
        cd acc{};
        const cd w = std::polar(1.0, -2.0 * M_PI * (k0 + b) / nr);
        cd ph = 1.0;
        for (int i = 0; i < n; ++i) {
          acc += s[i] * ph;
          ph *= w;
        }
        spec[b * m + k] = acc * wd[k];
      }
    }
    for (int b = 0; b < nk; ++b) {
      for (int d = 0; d < m; ++d) {
        cd acc{};
        for (int k = 0; k < m; ++k) acc += spec[b * m + k] * std::polar(1.0, -2.0 * M_PI * d * k / m);
        power[b * m + d] += std::norm(acc);
      }
    }
  }
  std::vector<double> sorted(power);
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double limit = 10.0 * sorted[sorted.size() / 2];
  std::vector<RefHit> hits;
  for (int b = 1; b + 1 < nk; ++b) {
    for (int d = 0; d < m; ++d) {
      const double p = power[b * m + d];
      if (!(p > limit)) continue;
      bool peak = true;
      for (int db = -1; db <= 1 && peak; ++db) {
        for (int dd = -1; dd <= 1; ++dd) {
          if (db == 0 && dd == 0) continue;
          const double q = power[(b + db) * m + (d + dd + m) % m];
          if (q > p || (q == p && (db > 0 || (db == 0 && dd > 0)))) peak = false;
        }
      }
      if (peak) hits.push_back({(k0 + b) * bin_m, d});
    }
  }
  return hits;
}

// ---- Scoring -----------------------------------------------------------------
struct Score {
  long targets = 0;
  long found = 0;
  long ref_found = 0;
  long frames = 0;
  long false_detections = 0;
  long ref_false = 0;
  long detections = 0;
  double pd() const { return targets > 0 ? static_cast<double>(found) / targets : 0.0; }
  double ref_pd() const { return targets > 0 ? static_cast<double>(ref_found) / targets : 0.0; }
  double fa() const { return frames > 0 ? static_cast<double>(false_detections) / frames : 0.0; }
  double ref_fa() const { return frames > 0 ? static_cast<double>(ref_false) / frames : 0.0; }
};

struct Geometry {
  double bin_m;
  double vbin_mps;
  int dn;
};

Geometry geometry_of(const DetectorConfig& c) {
  const DetectorGeometry g = geometry(c);
  return {g.range_bin_m, g.velocity_bin_mps, static_cast<int>(g.doppler_fft_points)};
}

double doppler_distance(const Geometry& g, int bin, double velocity_mps) {
  double d = std::fmod(bin - velocity_mps / g.vbin_mps, g.dn);
  if (d < 0) d += g.dn;
  return std::min(d, g.dn - d);
}

// `truth`: the targets to find; `scatterers` (a superset): what a detection
// may lie near without being false.
void score_frame(const DetectorConfig& c, const std::vector<Point>& truth, const std::vector<Point>& scatterers,
                 const DetectionList& out, const std::vector<RefHit>* ref, Score& s) {
  const Geometry g = geometry_of(c);
  ++s.frames;
  s.detections += out.count;
  for (const Point& t : truth) {
    ++s.targets;
    bool hit = false;
    for (std::size_t i = 0; i < out.count && !hit; ++i) {
      hit = std::abs(out.items[i].range_m - t.range_m) <= 0.5 * g.bin_m &&
            doppler_distance(g, out.items[i].doppler_bin, t.velocity_mps) <= 1.0;
    }
    s.found += hit ? 1 : 0;
    if (ref != nullptr) {
      bool rhit = false;
      for (const RefHit& r : *ref) {
        rhit = rhit || (std::abs(r.range_m - t.range_m) <= 0.5 * g.bin_m &&
                        doppler_distance(g, r.doppler_bin, t.velocity_mps) <= 1.0);
      }
      s.ref_found += rhit ? 1 : 0;
    }
  }
  auto near_any = [&](double range_m, int bin) {
    for (const Point& p : scatterers) {
      if (std::abs(range_m - p.range_m) <= 1.5 * g.bin_m && doppler_distance(g, bin, p.velocity_mps) <= 1.5)
        return true;
    }
    return false;
  };
  for (std::size_t i = 0; i < out.count; ++i) {
    if (!near_any(out.items[i].range_m, out.items[i].doppler_bin)) {
      ++s.false_detections;
      if (std::getenv("MT_DEBUG") != nullptr) {
        std::printf("  false: %.2f m bin %u ext %d snr %.1f | targets", out.items[i].range_m, out.items[i].doppler_bin,
                    out.items[i].extent ? 1 : 0, out.items[i].snr_db);
        for (const Point& p : scatterers) std::printf(" %.2f/%.2f", p.range_m, p.velocity_mps / g.vbin_mps);
        std::printf("\n");
      }
    }
  }
  if (ref != nullptr) {
    for (const RefHit& r : *ref) {
      if (!near_any(r.range_m, r.doppler_bin)) ++s.ref_false;
    }
  }
}

struct Rig {
  Detector detector;
  std::vector<std::uint32_t> samples;
  std::vector<float> cells;
  explicit Rig(const DetectorConfig& c) : samples(required_sample_words(c)), cells(required_cells(c)) {
    EXPECT_EQ(detector.init(c, {samples, cells}), DetectorStatus::kOk);
  }
  DetectorStatus run(const DetectorConfig& c, const std::vector<std::uint16_t>& codes, DetectionList& out) {
    return detector.process({codes, c.chirps_per_frame, c.samples_per_chirp, 0, 0}, out);
  }
};

constexpr double kSigma = 20.0;

double amplitude_for(const DetectorConfig& c, double snr_db) {
  const double nm = static_cast<double>(c.samples_per_chirp) * c.chirps_per_frame;
  return std::sqrt(std::pow(10.0, snr_db / 10.0) * (kSigma * kSigma + 2.0 / 12.0) / nm);
}

// N point targets at one velocity, spaced `min_cells`..`max_cells` range cells.
std::vector<Point> row_of_targets(const DetectorConfig& c, std::mt19937& rng, int n, double velocity_mps,
                                  double min_cells, double max_cells, double snr_db) {
  const Geometry g = geometry_of(c);
  std::uniform_real_distribution<double> gap(min_cells, max_cells), bearing(-0.6, 0.6), phase(0.0, 2.0 * M_PI);
  std::vector<double> gaps;
  double total = 0.0;
  for (int i = 0; i + 1 < n; ++i) {
    gaps.push_back(gap(rng));
    total += gaps.back();
  }
  // Inside 1.2 m .. 14.5 m (the cells under test are 0.75 .. 15 m).
  const double span_m = 14.5 - 1.2 - total * g.bin_m;
  std::uniform_real_distribution<double> start(0.0, std::max(span_m, 0.0));
  double r = 1.2 + start(rng);
  std::vector<Point> pts;
  for (int i = 0; i < n; ++i) {
    pts.push_back({r, bearing(rng), velocity_mps, amplitude_for(c, snr_db), phase(rng)});
    if (i + 1 < n) r += gaps[i] * g.bin_m;
  }
  return pts;
}

Score run_scenes(const DetectorConfig& c, int frames, unsigned seed, bool with_reference,
                 const std::function<std::vector<Point>(std::mt19937&)>& scene) {
  Rig rig(c);
  std::mt19937 rng(seed);
  Score s;
  DetectionList out;
  for (int f = 0; f < frames; ++f) {
    const std::vector<Point> pts = scene(rng);
    const auto codes = make_frame(c, pts, kSigma, rng);
    EXPECT_EQ(rig.run(c, codes, out), DetectorStatus::kOk);
    if (with_reference) {
      const std::vector<RefHit> ref = reference_detect(c, codes);
      score_frame(c, pts, pts, out, &ref, s);
    } else {
      score_frame(c, pts, pts, out, nullptr, s);
    }
  }
  return s;
}

void print(const char* what, const Score& s, bool with_reference) {
  if (with_reference) {
    std::printf("%-44s Pd %.4f FA/frame %.3f (%ld targets, %ld frames, %.2f det/target) | reference Pd %.4f FA %.3f\n",
                what, s.pd(), s.fa(), s.targets, s.frames, static_cast<double>(s.detections) / s.targets, s.ref_pd(),
                s.ref_fa());
  } else {
    std::printf("%-44s Pd %.4f FA/frame %.3f (%ld targets, %ld frames)\n", what, s.pd(), s.fa(), s.targets, s.frames);
  }
}

// ---- The scenes ------------------------------------------------------------------

// N = 2..8 obstacles >= 2.5 cells apart at one Doppler, zero included, 25 dB:
// each found in >= 97 % of frames with <= 0.1 false detections per frame; the
// reference finds them as well (the yardstick works on these frames).
TEST(MultiTarget, SameDopplerObstaclesAllFound) {
  const DetectorConfig c = row_scan();
  const Geometry g = geometry_of(c);
  for (double v : {0.0, 1.0 * g.vbin_mps, -2.4}) {
    Score total;
    for (int n = 2; n <= 8; ++n) {
      const Score s = run_scenes(c, 40, 100U + static_cast<unsigned>(n), n == 4, [&](std::mt19937& rng) {
        return row_of_targets(c, rng, n, v, 2.5, n <= 5 ? 3.5 : 2.7, 25.0);
      });
      char what[64];
      std::snprintf(what, sizeof what, "v %.2f m/s, N = %d", v, n);
      print(what, s, n == 4);
      EXPECT_GE(s.pd(), 0.97) << what;
      if (n == 4) {
        EXPECT_GE(s.ref_pd(), 0.97) << what;
      }
      total.targets += s.targets;
      total.found += s.found;
      total.frames += s.frames;
      total.false_detections += s.false_detections;
    }
    print("  all N", total, false);
    EXPECT_GE(total.pd(), 0.97);
    EXPECT_LE(total.fa(), 0.1);
  }
}

// The issue's scene: four near-static targets 2.1 to 2.4 m apart, 28 dB.
TEST(MultiTarget, FourNearStaticTargetsAsTheIssueMeasured) {
  const DetectorConfig c = row_scan();
  const Score s = run_scenes(c, 150, 7, true, [&](std::mt19937& rng) {
    std::uniform_real_distribution<double> gap(2.1, 2.4), start(1.0, 1.5), speed(-0.1, 0.1), phase(0, 2 * M_PI),
        bearing(-0.5, 0.5);
    std::vector<Point> pts;
    double r = start(rng);
    for (int i = 0; i < 4; ++i) {
      pts.push_back({r, bearing(rng), speed(rng), amplitude_for(c, 28.0), phase(rng)});
      r += gap(rng);
    }
    return pts;
  });
  print("four near-static, 2.1-2.4 m apart, 28 dB", s, true);
  EXPECT_GE(s.pd(), 0.97);
  EXPECT_LE(s.fa(), 0.1);
  EXPECT_GE(s.ref_pd(), 0.97);
}

// Two obstacles in one range cell, 2 Doppler bins apart (one of them static
// in half the frames), 25 dB: both found.
TEST(MultiTarget, TwoInOneRangeCellSplitByTwoDopplerBins) {
  const DetectorConfig c = row_scan();
  const Geometry g = geometry_of(c);
  const Score s = run_scenes(c, 300, 8, false, [&](std::mt19937& rng) {
    std::uniform_real_distribution<double> range(1.5, 14.0), bearing(-0.6, 0.6), phase(0, 2 * M_PI), sub(-0.5, 0.5);
    std::uniform_int_distribution<int> base(-5, 3);
    const double r = range(rng);
    const bool static_one = (rng() & 1U) != 0U;
    const double v0 = static_one ? 0.0 : (base(rng) + sub(rng)) * g.vbin_mps;
    const double a = amplitude_for(c, 25.0);
    return std::vector<Point>{{r, bearing(rng), v0, a, phase(rng)},
                              {r + 0.2 * sub(rng), bearing(rng), v0 + 2.0 * g.vbin_mps, a, phase(rng)}};
  });
  print("two in one range cell, 2 Doppler bins apart", s, false);
  EXPECT_GE(s.pd(), 0.97);
  EXPECT_LE(s.fa(), 0.1);
}

// Static obstacles and moving ones together (some at the same ranges).
TEST(MultiTarget, StaticAndMovingMix) {
  const DetectorConfig c = row_scan();
  const Geometry g = geometry_of(c);
  const Score s = run_scenes(c, 100, 9, false, [&](std::mt19937& rng) {
    std::vector<Point> pts = row_of_targets(c, rng, 4, 0.0, 2.5, 3.5, 25.0);
    std::uniform_real_distribution<double> range(1.5, 14.0), bearing(-0.6, 0.6), phase(0, 2 * M_PI);
    std::uniform_real_distribution<double> speed(2.5 * g.vbin_mps, 6.0 * g.vbin_mps);
    for (int i = 0; i < 3; ++i) {
      const double v = (i % 2 == 0 ? 1.0 : -1.0) * speed(rng);
      pts.push_back({i == 0 ? pts[1].range_m : range(rng), bearing(rng), v, amplitude_for(c, 25.0), phase(rng)});
    }
    return pts;
  });
  print("4 static + 3 moving", s, false);
  EXPECT_GE(s.pd(), 0.97);
  EXPECT_LE(s.fa(), 0.1);
}

// Noise only, and one very strong target (55 dB) with 25 dB ones 5 to 6 cells away: no false
// detection from the noise or from the strong one's sidelobes.
TEST(MultiTarget, NoiseAndStrongTargetSidelobesGiveFewFalseDetections) {
  const DetectorConfig c = row_scan();
  const Score noise = run_scenes(c, 400, 10, false, [](std::mt19937&) { return std::vector<Point>{}; });
  print("noise only", noise, false);
  EXPECT_LE(noise.fa(), 0.1);
  const Score strong = run_scenes(c, 200, 11, false, [&](std::mt19937& rng) {
    // 5 cells or more apart: within kSidelobeMaskBins (4) of a target 28.5 dB
    // stronger a cell is taken for its sidelobe.
    std::vector<Point> pts = row_of_targets(c, rng, 3, 0.0, 5.0, 6.0, 25.0);
    pts[1].amplitude_lsb = amplitude_for(c, 55.0);
    return pts;
  });
  print("55 dB target among 25 dB ones", strong, false);
  EXPECT_GE(strong.pd(), 0.97);
  EXPECT_LE(strong.fa(), 0.1);
}

// The 2-D CFAR kinds on the same-Doppler scene, for the record (the reason
// they are not the default: docs/method.md).
TEST(MultiTarget, TwoDimensionalCfarKindsForComparison) {
  for (CfarKind kind : {CfarKind::kCellAveraging, CfarKind::kOrderedStatistic, CfarKind::kDopplerRow}) {
    DetectorConfig c = row_scan();
    c.cfar_kind = kind;
    const Score s =
        run_scenes(c, 60, 12, false, [&](std::mt19937& rng) { return row_of_targets(c, rng, 4, 0.0, 2.8, 3.2, 25.0); });
    char what[64];
    std::snprintf(what, sizeof what, "cfar_kind %d, 4 static 2.8-3.2 cells apart", static_cast<int>(kind));
    print(what, s, false);
    if (kind == CfarKind::kDopplerRow) {
      EXPECT_GE(s.pd(), 0.97);
    } else {
      EXPECT_LT(s.pd(), 0.9);  // what the issue measured: the 2-D windows hold the other targets
    }
  }
}

// A wall across the view: scatterers every 4 cm along a line at distance D,
// bearings -60..60 degrees, static radar (zero Doppler) or approaching.
// Detections along its extent: about one per range cell it covers, from its
// nearest to its farthest range, none off it.
struct WallResult {
  double covered_cells = 0.0;   ///< mean cells the wall spans in view
  double cells_with_hit = 0.0;  ///< mean of those holding a detection
  double detections = 0.0;      ///< mean detections on the wall per frame
  double false_per_frame = 0.0;
  double near_end_error_cells = 0.0;  ///< mean |nearest detection - D|
  double far_end_error_cells = 0.0;   ///< mean |farthest detection - far end|
};

WallResult run_walls(const DetectorConfig& c, double speed_mps, int frames, unsigned seed) {
  Rig rig(c);
  const Geometry g = geometry_of(c);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> dist(2.0, 5.0), phase(0, 2 * M_PI), fade(0.5, 1.0);
  WallResult w;
  DetectionList out;
  const double theta = 60.0 * M_PI / 180.0;
  // Per range cell about 25 dB: the wall's power spread over its scatterers.
  for (int f = 0; f < frames; ++f) {
    const double d = dist(rng);
    const double half = d * std::tan(theta);
    std::vector<Point> pts;
    const int count = static_cast<int>(2.0 * half / 0.04);
    const double far = d / std::cos(theta);
    const double cells = (far - d) / g.bin_m + 1.0;
    const double a = amplitude_for(c, 25.0) * std::sqrt(cells / count) * 1.5;
    for (int i = 0; i <= count; ++i) {
      const double y = -half + 2.0 * half * i / count;
      const double r = std::hypot(d, y);
      const double b = std::atan2(y, d);
      pts.push_back({r, b, -speed_mps * d / r, a * fade(rng), phase(rng)});
    }
    const auto codes = make_frame(c, pts, kSigma, rng);
    EXPECT_EQ(rig.run(c, codes, out), DetectorStatus::kOk);
    const int first_cell = static_cast<int>(std::lround(d / g.bin_m));
    const int last_cell = static_cast<int>(std::lround(far / g.bin_m));
    std::vector<bool> hit(last_cell - first_cell + 1, false);
    double nearest = 1e9, farthest = -1e9;
    int on_wall = 0;
    for (std::size_t i = 0; i < out.count; ++i) {
      const Detection& det = out.items[i];
      const double range_m = det.range_m;
      const double cell = range_m / g.bin_m;
      const double vd = doppler_distance(g, det.doppler_bin, -speed_mps * d / std::clamp(range_m, d, far));
      if (cell < first_cell - 1.5 || cell > last_cell + 1.5 || vd > 1.5) {
        w.false_per_frame += 1.0;
        continue;
      }
      ++on_wall;
      nearest = std::min(nearest, range_m);
      farthest = std::max(farthest, range_m);
      const int k = static_cast<int>(std::lround(cell));
      if (k >= first_cell && k <= last_cell) hit[k - first_cell] = true;
    }
    w.covered_cells += static_cast<double>(hit.size());
    w.cells_with_hit += static_cast<double>(std::count(hit.begin(), hit.end(), true));
    w.detections += on_wall;
    w.near_end_error_cells += std::abs(nearest - d) / g.bin_m;
    w.far_end_error_cells += std::abs(farthest - far) / g.bin_m;
  }
  w.covered_cells /= frames;
  w.cells_with_hit /= frames;
  w.detections /= frames;
  w.false_per_frame /= frames;
  w.far_end_error_cells /= frames;
  w.near_end_error_cells /= frames;
  std::printf(
      "wall (%.1f m/s): %.2f cells covered, %.2f with a detection, %.2f detections on it, %.3f false per frame, "
      "near end mean error %.2f cells, far end mean error %.2f cells\n",
      speed_mps, w.covered_cells, w.cells_with_hit, w.detections, w.false_per_frame, w.near_end_error_cells,
      w.far_end_error_cells);
  return w;
}

// Single point targets, 25 to 55 dB, static or moving: their main lobe's
// skirt is no extent (the extent rules' point-target bounds, cfar.hpp).
TEST(MultiTarget, PointTargetsGiveNoExtentCells) {
  const DetectorConfig c = row_scan();
  const Geometry g = geometry_of(c);
  for (double snr : {25.0, 40.0, 55.0}) {
    Rig rig(c);
    std::mt19937 rng(21U + static_cast<unsigned>(snr));
    std::uniform_real_distribution<double> range(1.5, 14.0), bearing(-0.6, 0.6), phase(0, 2 * M_PI), speed(-3, 3);
    long extents = 0;
    long off_lobe = 0;
    constexpr int kFrames = 150;
    DetectionList out;
    for (int f = 0; f < kFrames; ++f) {
      const std::vector<Point> pts{
          {range(rng), bearing(rng), (f % 2) != 0 ? 0.0 : speed(rng), amplitude_for(c, snr), phase(rng)}};
      EXPECT_EQ(rig.run(c, make_frame(c, pts, kSigma, rng), out), DetectorStatus::kOk);
      for (std::size_t i = 0; i < out.count; ++i) {
        if (!out.items[i].extent) continue;
        ++extents;
        off_lobe += std::abs(out.items[i].range_m - pts[0].range_m) > g.bin_m ? 1 : 0;
      }
    }
    std::printf("point target %.0f dB: %.3f extent cells per frame, %.3f more than a cell away\n", snr,
                static_cast<double>(extents) / kFrames, static_cast<double>(off_lobe) / kFrames);
    EXPECT_LE(extents, kFrames / 20) << snr;  // measured 0.01 per frame at 25 dB, 0 above
    EXPECT_LE(off_lobe, kFrames / 50) << snr;
  }
}

TEST(MultiTarget, WallGivesDetectionsAlongItsExtent) {
  const DetectorConfig c = row_scan();
  for (double speed : {0.0, 1.5}) {
    const WallResult w = run_walls(c, speed, 60, 13U + static_cast<unsigned>(speed * 10));
    // Measured 0.89 static, 0.90 approaching (0.92 and 0.92 over 600 frames);
    // the rest mostly cells within 9 dB below a stronger neighbour, as a point
    // target's skirt would be.
    EXPECT_GE(w.cells_with_hit, 0.85 * w.covered_cells) << speed;
    EXPECT_LE(w.detections, 1.5 * w.covered_cells) << speed;
    EXPECT_GE(w.detections, 3.0) << speed;  // never a single point
    EXPECT_LE(w.near_end_error_cells, 0.75) << speed;
    EXPECT_LE(w.far_end_error_cells, 1.0) << speed;
    EXPECT_LE(w.false_per_frame, 0.1) << speed;
  }
}

// Two RX give one bearing per cell: two reflectors at different bearings in
// one range-Doppler cell (a corridor's two walls at one range) give a bearing
// between them. Detection::bearing_ambiguous says so (monopulse.hpp); one
// reflector, or two at one bearing, does not set it. 30 dB per reflector,
// static; the hit nearest the pair (within one range cell) is scored.
struct AmbiguityScore {
  int frames = 0;
  int hits = 0;
  int ambiguous = 0;
  [[nodiscard]] double share() const { return hits > 0 ? static_cast<double>(ambiguous) / hits : 0.0; }
};

AmbiguityScore ambiguity_of(const DetectorConfig& c, unsigned seed, double bearing_a, double bearing_b,
                            double max_offset_cells, bool two) {
  const Geometry g = geometry_of(c);
  Rig rig(c);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> range(1.5, 12.0), phase(0.0, 2.0 * M_PI),
      offset(-max_offset_cells, max_offset_cells);
  AmbiguityScore s;
  DetectionList out;
  for (int f = 0; f < 200; ++f) {
    const double r = range(rng);
    std::vector<Point> pts{{r, bearing_a, 0.0, amplitude_for(c, 30.0), phase(rng)}};
    if (two) pts.push_back({r + offset(rng) * g.bin_m, bearing_b, 0.0, amplitude_for(c, 30.0), phase(rng)});
    const std::vector<std::uint16_t> codes = make_frame(c, pts, kSigma, rng);
    EXPECT_EQ(rig.run(c, codes, out), DetectorStatus::kOk);
    ++s.frames;
    const Detection* best = nullptr;
    for (std::size_t i = 0; i < out.count; ++i) {
      const Detection& d = out.items[i];
      if (std::fabs(d.range_m - r) > g.bin_m) continue;
      if (best == nullptr || d.snr_db > best->snr_db) best = &d;
    }
    if (best == nullptr) continue;
    ++s.hits;
    if (best->bearing_ambiguous) ++s.ambiguous;
  }
  return s;
}

TEST(MultiTarget, ACellHoldingTwoBearingsIsMarkedAmbiguous) {
  const DetectorConfig c = row_scan();
  // One reflector anywhere in the view.
  for (const double b : {0.0, 0.5, -0.9}) {
    const AmbiguityScore one = ambiguity_of(c, 41U, b, 0.0, 0.0, false);
    std::printf("  one reflector at %.1f rad: %d hits in %d frames, %.3f ambiguous\n", b, one.hits, one.frames,
                one.share());
    EXPECT_GE(one.hits, 195);
    EXPECT_LE(one.share(), 0.02) << b;
  }
  // Two at one bearing (a person's torso and arm), up to 0.4 cell apart.
  const AmbiguityScore same = ambiguity_of(c, 42U, 0.3, 0.3, 0.4, true);
  // (Measured 0.021: where their echoes cancel, the cells are near the noise.)
  std::printf("  two at one bearing: %d hits, %.3f ambiguous\n", same.hits, same.share());
  EXPECT_LE(same.share(), 0.05);
  // A corridor: two walls at +-30 degrees at one range (up to 0.3 cell apart),
  // and a pole 20 degrees from a wall.
  const AmbiguityScore corridor = ambiguity_of(c, 43U, 0.52, -0.52, 0.3, true);
  const AmbiguityScore pole = ambiguity_of(c, 44U, 0.1, 0.45, 0.3, true);
  std::printf("  corridor +-30 deg: %d hits, %.3f ambiguous; pole and wall 20 deg apart: %d hits, %.3f\n",
              corridor.hits, corridor.share(), pole.hits, pole.share());
  // (Measured 0.865 and 0.665: the rest are cells where one reflector's echo
  // dominates, or both fall on one bearing's fit by chance.)
  EXPECT_GE(corridor.share(), 0.8);
  EXPECT_GE(pole.share(), 0.6);
  // The 2-D CFAR kinds leave the flag alone.
  DetectorConfig ca = c;
  ca.cfar_kind = CfarKind::kCellAveraging;
  EXPECT_EQ(ambiguity_of(ca, 43U, 0.52, -0.52, 0.3, true).ambiguous, 0);
}

// A pole behind a pole (the `paper` set's two poles, one ahead of the other
// and 20 degrees apart: seed 7 trial 41 in the closed loop): the farther pole
// 1.3 to 1.8 range cells behind the nearer, both static, 50 dB at the nearer
// and R^-4 beyond. Where the farther pole is a peak of its own, its cell holds
// one reflector; the nearer pole's main lobe fills only the range cell between
// them. Scored: the farther pole's peak (within half a cell), and whether it
// is marked bearing_ambiguous; the nearer pole's cell still fits its bearing.
TEST(MultiTarget, APoleBehindAPoleIsAPeakWithItsOwnBearing) {
  const DetectorConfig c = row_scan();
  const Geometry g = geometry_of(c);
  Rig rig(c);
  std::mt19937 rng(78U);
  std::uniform_real_distribution<double> first(2.0, 6.0), gap(1.3, 1.8), side(0.25, 0.45), phase(0, 2 * M_PI);
  constexpr int kFrames = 200;
  int far_peaks = 0;
  int far_marked = 0;
  int near_peaks = 0;
  int near_marked = 0;
  DetectionList out;
  for (int f = 0; f < kFrames; ++f) {
    const double r0 = first(rng);
    const double r1 = r0 + gap(rng) * g.bin_m;
    const double b0 = ((f % 2) != 0 ? 1.0 : -1.0) * side(rng);
    const std::vector<Point> pts{{r0, b0, 0.0, amplitude_for(c, 50.0), phase(rng)},
                                 {r1, 0.0, 0.0, amplitude_for(c, 50.0 - 40.0 * std::log10(r1 / r0)), phase(rng)}};
    EXPECT_EQ(rig.run(c, make_frame(c, pts, kSigma, rng), out), DetectorStatus::kOk);
    for (std::size_t i = 0; i < out.count; ++i) {
      const Detection& d = out.items[i];
      if (d.extent) continue;
      if (std::abs(d.range_m - r1) <= 0.5 * g.bin_m) {
        ++far_peaks;
        far_marked += d.bearing_ambiguous ? 1 : 0;
      } else if (std::abs(d.range_m - r0) <= 0.5 * g.bin_m) {
        ++near_peaks;
        near_marked += d.bearing_ambiguous ? 1 : 0;
      }
    }
  }
  std::printf("pole behind a pole: the far pole a peak in %d of %d frames, %d of them marked; the near one %d, %d\n",
              far_peaks, kFrames, far_marked, near_peaks, near_marked);
  // Measured 35 of 200 (the rest of the frames the nearer pole's main lobe
  // leaves the farther no range maximum: an extent cell, or nothing); none
  // marked (before the test took the better of the two neighbours: 35 of 35,
  // and the nearer pole 98 of 200).
  EXPECT_GE(far_peaks, kFrames / 8);
  EXPECT_LE(far_marked, far_peaks / 20);
  EXPECT_GE(near_peaks, kFrames * 97 / 100);
  EXPECT_LE(near_marked, near_peaks / 20);
}

}  // namespace

namespace {

// Poles in a row along the line of sight (the `slalom` set's geometry: 3 to 5
// poles 1.2 to 2.0 m apart ahead, alternately up to 0.3 m either side of the
// line, the first 1.5 to 2.5 m away, 50 dB there and R^-4 beyond, static).
// Their spacing, 1.6 to 2.7 range cells, and the fall of their echoes with
// range leave few range maxima: the cells between and on the farther poles
// form a plateau, reported as extent cells. Scored: where an extent cell puts
// a point (its cell centre, its monopulse bearing) against the poles' surfaces
// (radius 0.2 m), and that each is marked bearing_ambiguous (detection.hpp).
TEST(MultiTarget, PolesInARowAlongTheLineOfSightGiveExtentCellsWithoutADirection) {
  const DetectorConfig c = row_scan();
  Rig rig(c);
  std::mt19937 rng(77U);
  std::uniform_real_distribution<double> first(1.5, 2.5), spacing(1.2, 2.0), side(0.0, 0.3), phase(0, 2 * M_PI);
  constexpr int kFrames = 200;
  constexpr double kRadius_m = 0.2;
  long extents = 0;
  long unmarked = 0;
  long off = 0;  // more than 0.3 m from every pole's surface
  long nearest_found = 0;
  DetectionList out;
  for (int f = 0; f < kFrames; ++f) {
    const int n = 3 + f % 3;
    const double x0 = first(rng);
    const double dx = spacing(rng);
    double sign = (f % 2) != 0 ? 1.0 : -1.0;
    std::vector<Point> pts;
    for (int i = 0; i < n; ++i) {
      const double x = x0 + i * dx;
      const double y = sign * side(rng);
      sign = -sign;
      const double r = std::hypot(x, y);
      const double snr = 50.0 - 40.0 * std::log10(r / x0);
      pts.push_back({r, std::atan2(y, x), 0.0, amplitude_for(c, snr), phase(rng)});
    }
    EXPECT_EQ(rig.run(c, make_frame(c, pts, kSigma, rng), out), DetectorStatus::kOk);
    const Geometry g = geometry_of(c);
    bool found = false;
    for (std::size_t i = 0; i < out.count; ++i) {
      const Detection& d = out.items[i];
      if (!d.extent) {
        found = found || std::abs(d.range_m - pts[0].range_m) <= 0.5 * g.bin_m;
        continue;
      }
      ++extents;
      unmarked += d.bearing_ambiguous ? 0 : 1;
      const double px = d.range_m * std::cos(d.bearing_rad);
      const double py = d.range_m * std::sin(d.bearing_rad);
      double nearest = 1e9;
      for (const Point& p : pts) {
        const double qx = p.range_m * std::cos(p.bearing_rad);
        const double qy = p.range_m * std::sin(p.bearing_rad);
        nearest = std::min(nearest, std::hypot(px - qx, py - qy) - kRadius_m);
      }
      off += nearest > 0.3 ? 1 : 0;
    }
    nearest_found += found ? 1 : 0;
  }
  std::printf(
      "poles in a row: %.2f extent cells per frame, %.3f of them more than 0.3 m from every pole, "
      "%ld unmarked; nearest pole found in %.3f of frames\n",
      static_cast<double>(extents) / kFrames, extents > 0 ? static_cast<double>(off) / extents : 0.0, unmarked,
      static_cast<double>(nearest_found) / kFrames);
  // Measured 4.8 extent cells per frame, 0.51 of them more than 0.3 m from
  // every pole: as points they would stand between the poles.
  EXPECT_GE(extents, kFrames);  // the plateau: at least one per frame
  EXPECT_GE(off, extents * 3 / 10);
  EXPECT_EQ(unmarked, 0);
  EXPECT_GE(nearest_found, kFrames * 97 / 100);
}

}  // namespace
