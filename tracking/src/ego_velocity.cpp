#include "tracking/ego_velocity.hpp"

#include <cmath>
#include <limits>

#include "common/portable_math.hpp"
#include "tracking/ego_velocity_keys.hpp"

namespace radavoid::tracking {
namespace {

constexpr float kHalfPi = 1.57079632679F;

void bump(std::uint32_t& counter) noexcept {
  if (counter != std::numeric_limits<std::uint32_t>::max()) ++counter;
}

// A return the estimate can use at all: finite, in front (|bearing| <= 90
// degrees), within the configured range and radial speed; else counted in
// `rejected` (estimate() and fuse() alike).
bool measurable(const dsp::Detection& d, const EgoVelocityConfig& c, std::uint32_t& rejected) noexcept {
  const bool ok = std::isfinite(d.range_m) && std::isfinite(d.bearing_rad) && std::isfinite(d.radial_velocity_mps) &&
                  d.range_m > 0.0F && d.range_m <= c.max_range_m && std::fabs(d.bearing_rad) <= kHalfPi &&
                  std::fabs(d.radial_velocity_mps) <= c.max_radial_velocity_mps;
  if (!ok) bump(rejected);
  return ok;
}

struct Fit {
  float vx = 0.0F;
  float vy = 0.0F;
  float n00 = 0.0F, n01 = 0.0F, n11 = 0.0F;  // normal matrix A^T A
  bool ok = false;
};

}  // namespace

EgoVelocityStatus EgoVelocityEstimator::init(const EgoVelocityConfig& c) noexcept {
  initialised_ = false;
  // Each field's own range: ego_velocity_keys.hpp (no rule joins fields).
  const bool ok = keys::first_out_of_range(kEgoVelocityKeys, c) == nullptr &&
                  keys::first_out_of_range(kEgoVelocityLimits, c) == nullptr;
  if (!ok) return EgoVelocityStatus::kInvalidConfig;
  config_ = c;
  counters_ = {};
  rng_state_ = 0x2545F491U;
  initialised_ = true;
  return EgoVelocityStatus::kOk;
}

EgoVelocityStatus EgoVelocityEstimator::estimate(const dsp::DetectionList& detections,
                                                 EgoVelocityEstimate& out) noexcept {
  out = {};
  if (!initialised_) return EgoVelocityStatus::kNotInitialised;
  bump(counters_.estimates);

  std::size_t n = 0;
  const std::size_t count = detections.count <= kMaxDetections ? detections.count : kMaxDetections;
  for (std::size_t j = 0; j < count; ++j) {
    const dsp::Detection& d = detections.items[j];
    if (!measurable(d, config_, counters_.detections_rejected)) continue;
    // An extended reflector's ridge cell (dsp::row_scan) is no point: its cell
    // may hold several directions (a wall, the floor), so its bearing does not
    // go with its radial velocity. Nor does a hit whose cell holds several
    // bearings (bearing_ambiguous: every extent cell, and peaks whose cells
    // do not fit one bearing): its bearing lies between its reflectors.
    if (d.extent || d.bearing_ambiguous) continue;
    repeatable::sincosf(d.bearing_rad, sin_[n], cos_[n]);
    vr_[n] = d.radial_velocity_mps;
    ++n;
  }
  out.usable = static_cast<std::uint8_t>(n);
  const auto fail = [&](EgoVelocityStatus s) {
    bump(counters_.invalid_estimates);
    return s;
  };
  if (n < config_.min_inliers || n < 2) return fail(EgoVelocityStatus::kTooFewDetections);

  const float thr = config_.inlier_threshold_mps;
  const auto residual = [&](std::size_t j, float vx, float vy) { return vr_[j] + vx * cos_[j] + vy * sin_[j]; };
  const auto count_inliers = [&](float vx, float vy) {
    std::size_t k = 0;
    for (std::size_t j = 0; j < n; ++j) k += std::fabs(residual(j, vx, vy)) <= thr ? 1U : 0U;
    return k;
  };
  // Least squares on the inliers of (vx, vy): minimise sum (v_r + A v)^2 with
  // rows A_j = (cos, sin): (A^T A) v = -A^T v_r.
  const auto refit = [&](float vx, float vy) {
    Fit f;
    float b0 = 0.0F, b1 = 0.0F;
    for (std::size_t j = 0; j < n; ++j) {
      if (std::fabs(residual(j, vx, vy)) > thr) continue;
      f.n00 += cos_[j] * cos_[j];
      f.n01 += cos_[j] * sin_[j];
      f.n11 += sin_[j] * sin_[j];
      b0 -= cos_[j] * vr_[j];
      b1 -= sin_[j] * vr_[j];
    }
    const float det = f.n00 * f.n11 - f.n01 * f.n01;
    if (!(det > 1e-6F)) return f;
    f.vx = (f.n11 * b0 - f.n01 * b1) / det;
    f.vy = (f.n00 * b1 - f.n01 * b0) / det;
    f.ok = std::isfinite(f.vx) && std::isfinite(f.vy);
    return f;
  };

  // RANSAC: hypotheses from pairs of detections in a fixed pseudo-random
  // order (xorshift32), so results are repeatable.
  std::size_t best_inliers = 0;
  float best_vx = 0.0F, best_vy = 0.0F;
  for (std::uint16_t it = 0; it < config_.ransac_iterations; ++it) {
    rng_state_ ^= rng_state_ << 13;
    rng_state_ ^= rng_state_ >> 17;
    rng_state_ ^= rng_state_ << 5;
    const std::size_t a = rng_state_ % n;
    const std::size_t b = (a + 1U + (rng_state_ >> 8) % (n - 1U)) % n;
    // Solve [c_a s_a; c_b s_b] v = -[vr_a; vr_b].
    const float det = cos_[a] * sin_[b] - sin_[a] * cos_[b];  // sin(theta_b - theta_a)
    if (std::fabs(det) < 0.05F) continue;                     // bearings within 3 deg: no information
    const float vx = (-vr_[a] * sin_[b] + vr_[b] * sin_[a]) / det;
    const float vy = (-vr_[b] * cos_[a] + vr_[a] * cos_[b]) / det;
    const std::size_t k = count_inliers(vx, vy);
    if (k > best_inliers) {
      best_inliers = k;
      best_vx = vx;
      best_vy = vy;
    }
  }
  if (best_inliers < 2) return fail(EgoVelocityStatus::kNoConsensus);
  Fit f = refit(best_vx, best_vy);
  if (f.ok) {
    const Fit g = refit(f.vx, f.vy);  // once more with the refined inlier set
    if (g.ok) f = g;
  }
  if (!f.ok) return fail(EgoVelocityStatus::kIllConditioned);
  const std::size_t inliers = count_inliers(f.vx, f.vy);
  out.vx_mps = f.vx;
  out.vy_mps = f.vy;
  out.inliers = static_cast<std::uint8_t>(inliers);
  // Covariance sigma^2 (A^T A)^-1, sigma^2 from the residuals, floored at the
  // configured detection noise.
  float ss = 0.0F;
  for (std::size_t j = 0; j < n; ++j) {
    const float e = residual(j, f.vx, f.vy);
    if (std::fabs(e) <= thr) ss += e * e;
  }
  float var = inliers > 2 ? ss / static_cast<float>(inliers - 2U) : 0.0F;
  const float floor = config_.radial_velocity_sigma_mps * config_.radial_velocity_sigma_mps;
  if (var < floor) var = floor;
  const float det = f.n00 * f.n11 - f.n01 * f.n01;
  out.cov_m2ps2[0][0] = var * f.n11 / det;
  out.cov_m2ps2[1][1] = var * f.n00 / det;
  out.cov_m2ps2[0][1] = out.cov_m2ps2[1][0] = -var * f.n01 / det;

  if (inliers < config_.min_inliers ||
      static_cast<float>(inliers) < config_.min_inlier_fraction * static_cast<float>(n)) {
    return fail(EgoVelocityStatus::kNoConsensus);
  }
  const float max_var = config_.max_velocity_sigma_mps * config_.max_velocity_sigma_mps;
  if (!(out.cov_m2ps2[0][0] <= max_var && out.cov_m2ps2[1][1] <= max_var)) {
    return fail(EgoVelocityStatus::kIllConditioned);
  }
  out.valid = true;
  return EgoVelocityStatus::kOk;
}

namespace {

/// A 2x2 symmetric matrix [a b; b c].
struct Sym2 {
  float a = 0.0F, b = 0.0F, c = 0.0F;
};

/// The inverse of a positive definite m; false when it is not.
bool invert(const Sym2& m, Sym2& out) noexcept {
  const float det = m.a * m.c - m.b * m.b;
  if (!(m.a > 0.0F) || !(det > 1e-12F) || !std::isfinite(det)) return false;
  out = {m.c / det, -m.b / det, m.a / det};
  return true;
}

/// h^T P h for h = (x, y).
float quad(const Sym2& p, float x, float y) noexcept {
  return p.a * x * x + 2.0F * p.b * x * y + p.c * y * y;
}

}  // namespace

EgoVelocityStatus EgoVelocityEstimator::fuse(const dsp::DetectionList& detections, const EgoVelocityPrior& prior,
                                             const WorldView* movers, EgoVelocityEstimate& out) noexcept {
  out = {};
  out.vx_mps = prior.vx_mps;
  out.vy_mps = prior.vy_mps;
  out.cov_m2ps2[0][0] = prior.cov_m2ps2[0][0];
  out.cov_m2ps2[0][1] = prior.cov_m2ps2[0][1];
  out.cov_m2ps2[1][0] = prior.cov_m2ps2[1][0];
  out.cov_m2ps2[1][1] = prior.cov_m2ps2[1][1];
  if (!initialised_) return EgoVelocityStatus::kNotInitialised;
  bump(counters_.estimates);
  const auto fail = [&](EgoVelocityStatus s) {
    bump(counters_.invalid_estimates);
    return s;
  };
  const Sym2 p0{prior.cov_m2ps2[0][0], 0.5F * (prior.cov_m2ps2[0][1] + prior.cov_m2ps2[1][0]), prior.cov_m2ps2[1][1]};
  Sym2 info0;  // the prior's information, P0^-1
  if (!std::isfinite(prior.vx_mps) || !std::isfinite(prior.vy_mps) || !std::isfinite(p0.b) || !invert(p0, info0)) {
    return fail(EgoVelocityStatus::kInvalidPrior);
  }
  const float vx0 = prior.vx_mps;
  const float vy0 = prior.vy_mps;
  const bool height_known = std::isfinite(prior.height_m) && prior.height_m > 0.0F;
  const float cos_lowest = repeatable::cosf(kMaxStaticElevation_rad);
  const float noise_var = config_.radial_velocity_sigma_mps * config_.radial_velocity_sigma_mps;
  const float gate2 = config_.prior_gate_sigma * config_.prior_gate_sigma;

  // The usable returns, each with its model row h = -c_mid (cos, sin) and
  // its variance: the Doppler noise plus the elevation's spread, uniform over
  // [c_lo, 1]: ((1 - c_lo) / sqrt(12))^2 times the prior's horizontal speed
  // along the line of sight squared.
  std::size_t n = 0;
  const std::size_t count = detections.count <= kMaxDetections ? detections.count : kMaxDetections;
  for (std::size_t j = 0; j < count; ++j) {
    const dsp::Detection& d = detections.items[j];
    if (!measurable(d, config_, counters_.detections_rejected)) continue;
    // A ridge cell or a hit whose bearing fits no one direction: its bearing
    // does not go with its radial velocity. The near range: the leakage.
    if (d.extent || d.bearing_ambiguous || d.range_m < config_.min_range_m) continue;
    repeatable::sincosf(d.bearing_rad, sin_[n], cos_[n]);
    if (movers != nullptr) {
      const float x = d.range_m * cos_[n];
      const float y = d.range_m * sin_[n];
      bool mover = false;
      bool at_static = false;
      const std::size_t m = movers->count <= kMaxWorldObstacles ? movers->count : kMaxWorldObstacles;
      for (std::size_t k = 0; k < m && !mover; ++k) {
        const WorldObstacle& o = movers->items[k];
        const float dx = o.x_m - x;
        const float dy = o.y_m - y;
        const bool near = dx * dx + dy * dy < kMoverExclusion_m * kMoverExclusion_m;
        mover = near && !o.is_static;
        at_static = at_static || (near && o.is_static);
      }
      if (mover || (config_.static_tracks_only && !at_static)) continue;
    }
    vr_[n] = d.radial_velocity_mps;
    float c_lo = cos_lowest;
    if (height_known && d.range_m > prior.height_m) {
      const float s = prior.height_m / d.range_m;  // sin of the floor's depression at this range
      const float c_floor = std::sqrt(1.0F - s * s);
      if (c_floor > c_lo) c_lo = c_floor;
    }
    c_mid_[n] = 0.5F * (1.0F + c_lo);
    const float along = vx0 * cos_[n] + vy0 * sin_[n];
    const float spread = (1.0F - c_lo) * 0.28867513F * along;  // 1 / sqrt(12)
    var_[n] = noise_var + spread * spread;
    ++n;
  }
  out.usable = static_cast<std::uint8_t>(n);
  if (n == 0) return fail(EgoVelocityStatus::kTooFewDetections);

  // Row j: h = -c_mid (cos, sin); the innovation against velocity (vx, vy).
  const auto hx = [&](std::size_t j) { return -c_mid_[j] * cos_[j]; };
  const auto hy = [&](std::size_t j) { return -c_mid_[j] * sin_[j]; };
  const auto innovation = [&](std::size_t j, float vx, float vy) { return vr_[j] - (hx(j) * vx + hy(j) * vy); };
  const auto consistent = [&](std::size_t j, float vx, float vy, const Sym2& p) {
    const float e = innovation(j, vx, vy);
    return e * e <= gate2 * (quad(p, hx(j), hy(j)) + var_[j]);
  };
  // Gated against the prior.
  std::size_t gated = 0;
  for (std::size_t j = 0; j < n; ++j) {
    keep_[j] = consistent(j, vx0, vy0, p0);
    gated += keep_[j] ? 1U : 0U;
  }
  if (gated == 0) return fail(EgoVelocityStatus::kNoConsensus);

  // The information form over the set keep_: (P0^-1 + sum h h^T / var) v = P0^-1 v0 + sum h vr / var.
  float vx = vx0, vy = vy0;
  Sym2 post = p0;
  std::size_t used = 0;
  const auto solve = [&]() {
    Sym2 info = info0;
    float b0 = info0.a * vx0 + info0.b * vy0;
    float b1 = info0.b * vx0 + info0.c * vy0;
    used = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (!keep_[j]) continue;
      const float w = 1.0F / var_[j];
      const float h0 = hx(j), h1 = hy(j);
      info.a += w * h0 * h0;
      info.b += w * h0 * h1;
      info.c += w * h1 * h1;
      b0 += w * h0 * vr_[j];
      b1 += w * h1 * vr_[j];
      ++used;
    }
    Sym2 cov;
    if (!invert(info, cov)) return false;
    post = cov;
    vx = cov.a * b0 + cov.b * b1;
    vy = cov.b * b0 + cov.c * b1;
    return std::isfinite(vx) && std::isfinite(vy);
  };
  const auto all_agree = [&]() {
    for (std::size_t j = 0; j < n; ++j) {
      if (keep_[j] && !consistent(j, vx, vy, post)) return false;
    }
    return true;
  };
  // First every gated return together: when each agrees with what they give
  // (no mover among them), that is the set.
  if (!solve() || !all_agree()) {
    // Consensus: each gated return in turn fused alone with the prior (a
    // scalar Kalman update); the one whose posterior the most usable returns
    // agree with wins (a tie: the smaller normalised innovation), and they
    // are the set. A mover that passed the prior's gate disagrees with the
    // statics.
    std::size_t best = n;
    std::size_t best_support = 0;
    float best_nis = 0.0F;
    float best_vx = vx0, best_vy = vy0;
    Sym2 best_p = p0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!keep_[i]) continue;
      const float h0 = hx(i), h1 = hy(i);
      const float ph0 = p0.a * h0 + p0.b * h1;  // P0 h
      const float ph1 = p0.b * h0 + p0.c * h1;
      const float s = h0 * ph0 + h1 * ph1 + var_[i];
      const float e = innovation(i, vx0, vy0);
      const float sx = vx0 + ph0 * e / s;
      const float sy = vy0 + ph1 * e / s;
      const Sym2 p{p0.a - ph0 * ph0 / s, p0.b - ph0 * ph1 / s, p0.c - ph1 * ph1 / s};
      std::size_t support = 0;
      for (std::size_t j = 0; j < n; ++j) support += consistent(j, sx, sy, p) ? 1U : 0U;
      const float nis = e * e / s;
      if (best == n || support > best_support || (support == best_support && nis < best_nis)) {
        best = i;
        best_support = support;
        best_nis = nis;
        best_vx = sx;
        best_vy = sy;
        best_p = p;
      }
    }
    for (std::size_t j = 0; j < n; ++j) keep_[j] = j == best || consistent(j, best_vx, best_vy, best_p);
    if (!solve()) return fail(EgoVelocityStatus::kIllConditioned);
    // Once more: a return the winner's posterior let in that the fused set contradicts goes (the winner stays).
    bool changed = false;
    for (std::size_t j = 0; j < n; ++j) {
      if (keep_[j] && j != best && !consistent(j, vx, vy, post)) {
        keep_[j] = false;
        changed = true;
      }
    }
    if (changed && !solve()) return fail(EgoVelocityStatus::kIllConditioned);
  }
  if (used < prior.min_returns) return fail(EgoVelocityStatus::kNoConsensus);
  if (prior.min_returns >= 2) {
    // Two of them apart in bearing: the widest pair, |sin(theta_a - theta_b)|.
    float widest = 0.0F;
    for (std::size_t a = 0; a < n; ++a) {
      for (std::size_t b = a + 1; keep_[a] && b < n; ++b) {
        if (keep_[b]) widest = std::fmax(widest, std::fabs(cos_[a] * sin_[b] - sin_[a] * cos_[b]));
      }
    }
    if (widest < repeatable::sinf(kMinPairSpread_rad)) return fail(EgoVelocityStatus::kIllConditioned);
  }
  out.vx_mps = vx;
  out.vy_mps = vy;
  out.cov_m2ps2[0][0] = post.a;
  out.cov_m2ps2[0][1] = out.cov_m2ps2[1][0] = post.b;
  out.cov_m2ps2[1][1] = post.c;
  out.inliers = static_cast<std::uint8_t>(used);
  out.valid = true;
  return EgoVelocityStatus::kOk;
}

}  // namespace radavoid::tracking
