#pragma once
// Synthetic detection streams for the tracker tests: a vehicle flying in a
// world with point targets, radar measurements generated from the geometry
// (range, bearing, radial velocity in the radar's body frame), Gaussian
// noise with the tracker's noise model, missed detections at 1 - P_D and
// Poisson clutter; plus GOSPA and identity bookkeeping. Independent of the
// tracker's code (double precision, own geometry).

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "dsp/detection.hpp"
#include "tracking/motion.hpp"
#include "tracking/track.hpp"

namespace radavoid::tracking::test {

struct Target {
  double x0, y0;                      // world position at t = 0, m
  double vx, vy;                      // world velocity, m/s
  double t_start = 0.0, t_end = 1e9;  // exists in this interval
  [[nodiscard]] double x(double t) const { return x0 + vx * t; }
  [[nodiscard]] double y(double t) const { return y0 + vy * t; }
};

struct BodyTruth {
  int target;
  double x, y;            // body frame
  double vx_abs, vy_abs;  // target's own velocity in body axes
  double range, bearing, vr;
};

/// Vehicle: body-frame velocity and yaw rate as functions of time, set per
/// scenario; pose integrated with small sub-steps.
struct Vehicle {
  double x = 0.0, y = 0.0, yaw = 0.0;
  double body_vx = 0.0, body_vy = 0.0, yaw_rate = 0.0;
  void advance(double dt) {
    const int sub = 20;
    const double h = dt / sub;
    for (int k = 0; k < sub; ++k) {
      x += (std::cos(yaw) * body_vx - std::sin(yaw) * body_vy) * h;
      y += (std::sin(yaw) * body_vx + std::cos(yaw) * body_vy) * h;
      yaw += yaw_rate * h;
    }
  }
};

struct SensorModel {
  double p_detect = 0.9;
  double clutter_per_frame = 0.0;
  double range_sigma = 0.15, bearing_sigma = 0.035, bearing_slope = 0.1, vr_sigma = 0.25;
  double fov = 1.134, min_range = 0.5, max_range = 12.0;
  double clutter_vr_max = 6.0;
};

class Simulation {
 public:
  Simulation(std::vector<Target> targets, SensorModel sensor, unsigned seed, double dt = 0.05)
      : targets_(std::move(targets)), sensor_(sensor), rng_(seed), dt_(dt) {}

  Vehicle vehicle;
  double t = 0.0;
  std::uint64_t timestamp_us = 1'000'000;  // the clock does not start at zero

  /// Targets in the field of view, body frame, at the current time.
  [[nodiscard]] std::vector<BodyTruth> truth() const {
    std::vector<BodyTruth> out;
    const double c = std::cos(vehicle.yaw), s = std::sin(vehicle.yaw);
    const double vvx = c * vehicle.body_vx - s * vehicle.body_vy;  // vehicle world velocity
    const double vvy = s * vehicle.body_vx + c * vehicle.body_vy;
    for (std::size_t i = 0; i < targets_.size(); ++i) {
      const Target& g = targets_[i];
      if (t < g.t_start || t > g.t_end) continue;
      const double dx = g.x(t) - vehicle.x, dy = g.y(t) - vehicle.y;
      BodyTruth b{};
      b.target = static_cast<int>(i);
      b.x = c * dx + s * dy;
      b.y = -s * dx + c * dy;
      b.vx_abs = c * g.vx + s * g.vy;
      b.vy_abs = -s * g.vx + c * g.vy;
      const double rvx = c * (g.vx - vvx) + s * (g.vy - vvy);  // relative velocity, body axes
      const double rvy = -s * (g.vx - vvx) + c * (g.vy - vvy);
      b.range = std::hypot(b.x, b.y);
      b.bearing = std::atan2(b.y, b.x);
      b.vr = (b.x * rvx + b.y * rvy) / b.range;  // the rotation term is perpendicular to the line of sight
      if (b.range < sensor_.min_range || b.range > sensor_.max_range || std::fabs(b.bearing) > sensor_.fov) continue;
      out.push_back(b);
    }
    return out;
  }

  /// Detections of the current frame.
  dsp::DetectionList detections() {
    dsp::DetectionList list{};
    list.timestamp_us = timestamp_us;
    std::normal_distribution<double> g(0.0, 1.0);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<dsp::Detection> dets;
    for (const BodyTruth& b : truth()) {
      if (u(rng_) >= sensor_.p_detect) continue;
      dsp::Detection d{};
      const double sb = sensor_.bearing_sigma + sensor_.bearing_slope * std::fabs(b.bearing);
      d.range_m = static_cast<float>(b.range + sensor_.range_sigma * g(rng_));
      d.bearing_rad = static_cast<float>(b.bearing + sb * g(rng_));
      d.radial_velocity_mps = static_cast<float>(b.vr + sensor_.vr_sigma * g(rng_));
      d.snr_db = 20.0F;
      dets.push_back(d);
    }
    std::poisson_distribution<int> n_clutter(sensor_.clutter_per_frame > 0.0 ? sensor_.clutter_per_frame : 1e-12);
    const int nc = sensor_.clutter_per_frame > 0.0 ? n_clutter(rng_) : 0;
    for (int k = 0; k < nc; ++k) {
      dsp::Detection d{};
      d.range_m = static_cast<float>(sensor_.min_range + (sensor_.max_range - sensor_.min_range) * u(rng_));
      d.bearing_rad = static_cast<float>(sensor_.fov * (2.0 * u(rng_) - 1.0));
      d.radial_velocity_mps = static_cast<float>(sensor_.clutter_vr_max * (2.0 * u(rng_) - 1.0));
      d.snr_db = 20.0F;
      dets.push_back(d);
    }
    std::shuffle(dets.begin(), dets.end(), rng_);  // no order to lean on
    for (const auto& d : dets) {
      if (list.count >= kMaxDetections) break;
      list.items[list.count++] = d;
    }
    return list;
  }

  /// The vehicle's motion over the interval that ended at this frame (what a
  /// flight controller reports, sampled at the frame).
  [[nodiscard]] EgoMotion ego() const { return last_ego_; }

  void step() {
    last_ego_ = {static_cast<float>(vehicle.body_vx), static_cast<float>(vehicle.body_vy),
                 static_cast<float>(vehicle.yaw_rate), true};
    vehicle.advance(dt_);
    t += dt_;
    timestamp_us += static_cast<std::uint64_t>(std::llround(dt_ * 1e6));
  }

 private:
  std::vector<Target> targets_;
  SensorModel sensor_;
  std::mt19937 rng_;
  double dt_;
  EgoMotion last_ego_{0.0F, 0.0F, 0.0F, true};
};

/// GOSPA (c, p = 2, alpha = 2) between the confirmed tracks and the truth,
/// by exhaustive assignment (dynamic programming over subsets of the truth).
/// Also returns which track id is matched to each truth (distance < c).
struct GospaResult {
  double gospa = 0.0;
  std::vector<int> matched_id;  // per truth entry, -1 if none
  int missed = 0, false_tracks = 0;
};

inline GospaResult gospa(const TrackList& tracks, const std::vector<BodyTruth>& truth, double c = 1.0) {
  std::vector<const Track*> est;
  for (std::uint8_t i = 0; i < tracks.count; ++i)
    if (tracks.items[i].state == TrackState::kConfirmed) est.push_back(&tracks.items[i]);
  const std::size_t nt = truth.size();
  const std::size_t full = std::size_t{1} << nt;
  const double half = c * c / 2.0;
  // dp[mask] after processing some estimates: min cost with `mask` truths used.
  std::vector<double> dp(full, 1e300), next(full);
  std::vector<std::vector<int>> choice(est.size(), std::vector<int>(full, -1));
  dp[0] = 0.0;
  for (std::size_t e = 0; e < est.size(); ++e) {
    std::fill(next.begin(), next.end(), 1e300);
    for (std::size_t m = 0; m < full; ++m) {
      if (dp[m] >= 1e299) continue;
      if (dp[m] + half < next[m]) {  // estimate unmatched (false)
        next[m] = dp[m] + half;
        choice[e][m] = -1;
      }
      for (std::size_t j = 0; j < nt; ++j) {
        if (m & (std::size_t{1} << j)) continue;
        const double d =
            std::hypot(static_cast<double>(est[e]->x_m) - truth[j].x, static_cast<double>(est[e]->y_m) - truth[j].y);
        if (d >= c) continue;  // with alpha = 2 a pair at >= c is never better than two misses
        const std::size_t m2 = m | (std::size_t{1} << j);
        if (dp[m] + d * d < next[m2]) {
          next[m2] = dp[m] + d * d;
          choice[e][m2] = static_cast<int>(j);
        }
      }
    }
    dp.swap(next);
  }
  // Unused truths are misses.
  double best = 1e300;
  std::size_t best_mask = 0;
  for (std::size_t m = 0; m < full; ++m) {
    if (dp[m] >= 1e299) continue;
    int used = 0;
    for (std::size_t j = 0; j < nt; ++j) used += (m >> j) & 1U ? 1 : 0;
    const double total = dp[m] + half * static_cast<double>(nt - static_cast<std::size_t>(used));
    if (total < best) {
      best = total;
      best_mask = m;
    }
  }
  GospaResult r;
  r.gospa = std::sqrt(best);
  r.matched_id.assign(nt, -1);
  // Backtrack: the choice table stores, per estimate and resulting mask, the truth taken.
  // Re-run the DP forward with the stored choices is not needed: walk backwards.
  std::size_t m = best_mask;
  for (std::size_t e = est.size(); e-- > 0;) {
    const int j = choice[e][m];
    if (j >= 0) {
      r.matched_id[static_cast<std::size_t>(j)] = est[e]->id;
      m &= ~(std::size_t{1} << static_cast<std::size_t>(j));
    }
  }
  int matched = 0;
  for (int id : r.matched_id) matched += id >= 0 ? 1 : 0;
  r.missed = static_cast<int>(nt) - matched;
  r.false_tracks = static_cast<int>(est.size()) - matched;
  return r;
}

}  // namespace radavoid::tracking::test
