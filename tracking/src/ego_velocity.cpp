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
    const bool ok = std::isfinite(d.range_m) && std::isfinite(d.bearing_rad) && std::isfinite(d.radial_velocity_mps) &&
                    d.range_m > 0.0F && d.range_m <= config_.max_range_m && std::fabs(d.bearing_rad) <= kHalfPi &&
                    std::fabs(d.radial_velocity_mps) <= config_.max_radial_velocity_mps;
    if (!ok) {
      bump(counters_.detections_rejected);
      continue;
    }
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

}  // namespace radavoid::tracking
