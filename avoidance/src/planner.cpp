#include "avoidance/planner.hpp"

#include <cmath>

#include "avoidance/planner_keys.hpp"
#include "avoidance/swept_disc_check.hpp"
#include "common/physics.hpp"
#include "common/portable_math.hpp"

namespace radavoid::avoidance {
namespace {

bool finite(Vec2 v) noexcept {
  return std::isfinite(v.x) && std::isfinite(v.y);
}

bool in_range_open_lo(float v, float lo, float hi) noexcept {
  return std::isfinite(v) && v > lo && v <= hi;
}

// A covariance the tracker could have produced: finite, symmetric, PSD.
bool valid_covariance(const float c[2][2]) noexcept {
  const float a = c[0][0];
  const float b = c[0][1];
  const float b2 = c[1][0];
  const float d = c[1][1];
  if (!std::isfinite(a) || !std::isfinite(b) || !std::isfinite(b2) || !std::isfinite(d)) return false;
  if (a < 0.0F || d < 0.0F) return false;
  const float scale = a + d;
  if (std::fabs(b - b2) > 1e-6F + 1e-4F * scale) return false;
  return a * d - b * b2 >= -1e-6F * scale * scale;
}

// Outward push of the cone legs, so a projected velocity really tests clear.
constexpr float kLegPushFactor = 1.002F;
constexpr float kLegPush_m = 0.002F;
// Anisotropy (k * (sigma_max - sigma_min)) below which the circle is exact enough.
constexpr float kAnisotropy_m = 0.02F;
// Side tie-break for a geometry that gives no reason to choose (symmetric head-on).
constexpr float kPreferenceCost = 1e-4F;
// |cross| below which a candidate passes "through the middle" (no side).
constexpr float kSideDeadband = 1e-4F;

}  // namespace

PlannerStatus Planner::init(const PlannerConfig& c) noexcept {
  initialised_ = false;
  // Each field's own range: planner_keys.hpp; here only the rules joining fields.
  const bool ok = keys::first_out_of_range(kPlannerKeys, c) == nullptr &&
                  keys::first_out_of_range(kPlannerLimits, c) == nullptr && c.sidestep_speed_mps <= c.max_speed_mps;
  if (!ok) return PlannerStatus::kInvalidConfig;
  config_ = c;
  for (std::size_t k = 0; k < kAvoidanceRingSamples; ++k) {
    const float a = 2.0F * kPi * static_cast<float>(k) / static_cast<float>(kAvoidanceRingSamples);
    float sin_a = 0.0F;
    float cos_a = 1.0F;
    repeatable::sincosf(a, sin_a, cos_a);
    ring_dirs_[k] = {cos_a, sin_a};
  }
  counters_ = {};
  reset();
  initialised_ = true;
  return PlannerStatus::kOk;
}

void Planner::reset() noexcept {
  for (auto& s : sides_) s = {};
  sidestep_ = {};
  obstacle_count_ = 0;
  last_valid_ = false;
}

Vec2 Planner::clamp_speed(Vec2 v) const noexcept {
  const float s = norm(v);
  return s > config_.max_speed_mps ? (config_.max_speed_mps / s) * v : v;
}

Vec2 Planner::rate_limit(Vec2 target) const noexcept {
  // The reachable set of this control period: |v - v_ref| <= a_max dt,
  // intersected with the speed disc. v_ref is the previous command while
  // commands are continuous, the measured velocity otherwise. (Centring on
  // the measured velocity every step would divide the acceleration by the
  // FC's lag: with a 0.2 s velocity loop and 20 ms steps, 2 m/s^2 becomes
  // 0.2 m/s^2.) Clamping to the first disc, then projecting onto the second
  // keeps both whenever v_ref is inside the speed limit (the projection onto
  // a convex set is non-expansive); otherwise the speed limit wins.
  const Vec2 ref = last_valid_ ? last_cmd_ : own_;
  Vec2 step = target - ref;
  const float len = norm(step);
  if (len > dv_max_mps_) step = (dv_max_mps_ / len) * step;
  return clamp_speed(ref + step);
}

float Planner::escape_speed_mps(const Obstacle& o) const noexcept {
  const float depth_m = o.radius_outer_m - norm(o.pos_m);
  return depth_m > 0.0F ? depth_m / config_.horizon_s : 0.0F;
}

bool Planner::collides_outer(const Obstacle& o, Vec2 v) const noexcept {
  const Vec2 w = v - o.vel_mps;
  const float ttc = time_to_collision_s(o.pos_m, w, o.radius_outer_m);
  if (!(ttc <= config_.horizon_s)) return false;
  if (ttc > 0.0F) return true;
  return closing_speed_mps(o.pos_m, w) > -escape_speed_mps(o);  // inside: not leaving fast enough
}

Planner::Evaluation Planner::evaluate(Vec2 v) noexcept {
  Evaluation ev;
  const float base_radius_m = config_.vehicle_radius_m + config_.obstacle_radius_m + config_.safety_margin_m;
  for (std::uint8_t i = 0; i < obstacle_count_; ++i) {
    const Obstacle& o = obstacles_[i];
    const Vec2 w = v - o.vel_mps;
    // Analytic first: the disc grown by the largest sigma is a superset of
    // the exact shape, so "clear" here is final.
    const float ttc = time_to_collision_s(o.pos_m, w, o.radius_outer_m);
    if (!(ttc <= config_.horizon_s)) continue;
    float score = ttc;
    if (ttc <= 0.0F) {
      // Already inside the grown disc: admissible only when leaving fast
      // enough to be out within the horizon; otherwise a collision, worse
      // the faster it closes.
      const float closing = closing_speed_mps(o.pos_m, w);
      if (closing <= -escape_speed_mps(o)) continue;
      score = -closing;
    } else if (o.anisotropic) {
      // The disc grown by the smallest sigma is a subset of the exact shape:
      // contact with it is final. In between, only the exact k-sigma ellipse
      // decides; that has no closed form against a swept disc, so libccd.
      const float ttc_inner = time_to_collision_s(o.pos_m, w, o.radius_inner_m);
      if (!(ttc_inner <= config_.horizon_s)) {
        bool contact = true;  // budget spent: undecided counts as a collision
        if (ccd_left_ > 0U) {
          --ccd_left_;
          ++counters_.ccd_checks;
          InflatedEllipse e{};
          e.centre = {o.pos_m.x, o.pos_m.y};
          e.radius_m = 0.0F;
          e.k_sigma = config_.k_sigma;
          for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 2; ++c) e.cov_m2[r][c] = o.cov_m2[r][c];
          const SweptDisc path{{0.0F, 0.0F}, {w.x * config_.horizon_s, w.y * config_.horizon_s}, base_radius_m};
          contact = swept_disc_ellipse_contact(path, e) != ContactStatus::kClear;
        } else {
          ++counters_.ccd_budget_exhausted;
        }
        if (!contact) continue;
      }
    }
    ev.admissible = false;
    if (score < ev.score_s) {
      ev.score_s = score;
      ev.worst_id = o.id;
    }
  }
  return ev;
}

std::int8_t Planner::side_of(const Obstacle& o, Vec2 v) const noexcept {
  // cross(p, w) > 0: the relative velocity points left of the line of sight,
  // the vehicle passes with the obstacle on its right.
  const float c = cross(o.pos_m, v - o.vel_mps);
  if (c > kSideDeadband) return 1;
  if (c < -kSideDeadband) return -1;
  return 0;
}

Planner::SideMemory* Planner::memory_for(std::uint16_t id) noexcept {
  for (auto& m : sides_)
    if (m.used && m.id == id) return &m;
  return nullptr;
}

PlannerStatus Planner::process(const tracking::TrackList& tracks, Vec2 own_velocity_mps, Vec2 desired_velocity_mps,
                               float dt_s, VelocityCommand& out) noexcept {
  out = {};
  if (!initialised_) return PlannerStatus::kNotInitialised;
  ++counters_.steps;
  const auto refuse = [&]() {
    ++counters_.invalid_input;
    obstacle_count_ = 0;
    last_valid_ = false;  // the next command starts from the measured velocity
    return PlannerStatus::kInvalidInput;
  };
  if (!finite(own_velocity_mps) || !finite(desired_velocity_mps) || !in_range_open_lo(dt_s, 0.0F, config_.max_dt_s) ||
      tracks.count > kMaxTracks) {
    return refuse();
  }
  // Every confirmed track must be sound: a NaN obstacle silently skipped
  // would be a silently wrong command.
  const float base_radius_m = config_.vehicle_radius_m + config_.obstacle_radius_m + config_.safety_margin_m;
  obstacle_count_ = 0;
  for (std::uint8_t i = 0; i < tracks.count; ++i) {
    const tracking::Track& t = tracks.items[i];
    if (t.state == tracking::TrackState::kTentative) continue;
    if (t.state != tracking::TrackState::kConfirmed) return refuse();
    const Vec2 p{t.x_m, t.y_m};
    const Vec2 v{t.vx_abs_mps, t.vy_abs_mps};
    if (!finite(p) || !finite(v) || !valid_covariance(t.pos_cov_m2)) return refuse();
    const float a = t.pos_cov_m2[0][0];
    const float d = t.pos_cov_m2[1][1];
    const float b = 0.5F * (t.pos_cov_m2[0][1] + t.pos_cov_m2[1][0]);
    const float mean = 0.5F * (a + d);
    const float half = 0.5F * (a - d);
    const float r = std::sqrt(half * half + b * b);
    const float sigma_max = std::sqrt(mean + r);
    const float sigma_min = std::sqrt(mean - r > 0.0F ? mean - r : 0.0F);
    Obstacle& o = obstacles_[obstacle_count_++];
    o.pos_m = p;
    o.vel_mps = v;
    o.radius_outer_m = base_radius_m + config_.k_sigma * sigma_max;
    o.radius_inner_m = base_radius_m + config_.k_sigma * sigma_min;
    for (int rr = 0; rr < 2; ++rr)
      for (int cc = 0; cc < 2; ++cc) o.cov_m2[rr][cc] = t.pos_cov_m2[rr][cc];
    o.cov_m2[0][1] = b;
    o.cov_m2[1][0] = b;
    o.id = t.id;
    o.anisotropic = config_.use_exact_ellipse && config_.k_sigma * (sigma_max - sigma_min) > kAnisotropy_m;
  }
  own_ = own_velocity_mps;
  dv_max_mps_ = config_.max_accel_mps2 * dt_s;
  ccd_left_ = static_cast<std::uint32_t>(kMaxCcdChecksPerStep);
  const Vec2 desired = clamp_speed(desired_velocity_mps);
  if (config_.mode == PlannerMode::kSidestep) {
    plan_sidestep(desired, dt_s, out);
  } else {
    plan_vo(desired, out);
  }
  out.valid = true;
  out.timestamp_us = tracks.timestamp_us;
  last_cmd_ = {out.vx_mps, out.vy_mps};
  last_valid_ = true;
  if (out.avoiding) ++counters_.avoiding_steps;
  if (out.all_colliding) ++counters_.all_colliding_steps;
  return PlannerStatus::kOk;
}

void Planner::plan_vo(Vec2 desired, VelocityCommand& out) noexcept {
  bool active[kMaxTracks] = {};
  Vec2 target = desired;
  const Evaluation ev_desired = evaluate(desired);
  if (!ev_desired.admissible) {
    Vec2 cand[kMaxAvoidanceCandidates];
    std::size_t n = 0;
    const auto add = [&](Vec2 v) {
      if (n < kMaxAvoidanceCandidates) cand[n++] = clamp_speed(v);
    };
    add({0.0F, 0.0F});  // braking to a hover
    add(own_);
    add(0.75F * desired);  // slowing down: the truncation cap
    add(0.5F * desired);
    add(0.25F * desired);
    for (const Vec2& d : ring_dirs_) add(config_.max_speed_mps * d);
    for (std::uint8_t i = 0; i < obstacle_count_; ++i) {
      const Obstacle& o = obstacles_[i];
      active[i] = collides_outer(o, desired);
      if (!active[i]) continue;
      const ConeLegs legs = cone_legs(o.pos_m, o.radius_outer_m * kLegPushFactor + kLegPush_m);
      if (legs.valid) {
        // The closest point of each leg (apex at the obstacle's velocity);
        // past the speed limit, where the leg meets the speed circle.
        for (const Vec2 dir : {legs.left, legs.right}) {
          Vec2 q = project_on_ray(desired, o.vel_mps, dir);
          if (norm(q) > config_.max_speed_mps) {
            const float bb = dot(o.vel_mps, dir);
            const float cc = dot(o.vel_mps, o.vel_mps) - config_.max_speed_mps * config_.max_speed_mps;
            const float disc = bb * bb - cc;
            if (disc < 0.0F) continue;
            const float t = -bb + std::sqrt(disc);
            if (t < 0.0F) continue;
            q = o.vel_mps + t * dir;
          }
          add(q);
        }
      } else {
        // Inside the grown disc: drop the closing component, or move straight away.
        const float d = norm(o.pos_m);
        const Vec2 u = d > 0.0F ? (1.0F / d) * o.pos_m : Vec2{1.0F, 0.0F};
        const Vec2 w = desired - o.vel_mps;
        add(desired - (dot(w, u) + kLegPushFactor * escape_speed_mps(o) + kLegPush_m) * u);
        add(o.vel_mps - config_.max_speed_mps * u);
      }
    }
    // Score: admissible candidates by distance to the desired velocity,
    // colliding ones by their latest time to collision; switching the side an
    // obstacle is passed on costs hysteresis in either case.
    bool best_admissible = false;
    float best_cost = 0.0F;
    Evaluation best_ev{};
    Vec2 best{};
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2 v = cand[k];
      const Evaluation ev = evaluate(v);
      float switches = 0.0F;
      float unpreferred = 0.0F;
      bool deferred = false;
      for (std::uint8_t i = 0; i < obstacle_count_; ++i) {
        if (!active[i]) continue;
        // Admissible only because the collision lies beyond the horizon?
        deferred = deferred || std::isfinite(time_to_collision_s(obstacles_[i].pos_m, v - obstacles_[i].vel_mps,
                                                                 obstacles_[i].radius_outer_m));
        const std::int8_t s = side_of(obstacles_[i], v);
        const SideMemory* m = memory_for(obstacles_[i].id);
        if (m != nullptr && m->side != 0) {
          if (s != 0 && s != m->side) switches += 1.0F;
        } else {
          const std::int8_t avoid_side = config_.preferred_side == PreferredSide::kRight ? 1 : -1;
          if (s == avoid_side) unpreferred += 1.0F;
        }
      }
      float cost = 0.0F;
      if (ev.admissible) {
        cost = norm(v - desired) + config_.hysteresis_mps * switches + kPreferenceCost * unpreferred +
               (deferred ? config_.defer_penalty_mps : 0.0F);
      } else {
        // Maximise the score: lower cost is better.
        cost = -ev.score_s + config_.hysteresis_s * switches + kPreferenceCost * unpreferred;
      }
      const bool better =
          k == 0 || (ev.admissible && !best_admissible) || (ev.admissible == best_admissible && cost < best_cost);
      if (better) {
        best_admissible = ev.admissible;
        best_cost = cost;
        best = v;
        best_ev = ev;
      }
    }
    target = best;
    out.avoiding = true;
    out.all_colliding = !best_admissible;
    out.threat_track_id = best_admissible ? ev_desired.worst_id : best_ev.worst_id;
  }
  // Remember the side of every obstacle the desired velocity runs into.
  for (std::uint8_t i = 0; i < obstacle_count_; ++i) {
    if (!active[i]) continue;
    const std::int8_t s = side_of(obstacles_[i], target);
    SideMemory* m = memory_for(obstacles_[i].id);
    if (m == nullptr) {
      // A free slot, else the one idle longest.
      SideMemory* pick = &sides_[0];
      for (auto& cand : sides_) {
        if (!cand.used) {
          pick = &cand;
          break;
        }
        if (cand.idle_steps > pick->idle_steps) pick = &cand;
      }
      m = pick;
      *m = {obstacles_[i].id, 0, 0, true};
    }
    if (s != 0) m->side = s;
    m->idle_steps = 0;
  }
  for (auto& m : sides_) {
    if (!m.used) continue;
    bool seen = false;
    for (std::uint8_t i = 0; i < obstacle_count_; ++i) seen = seen || (active[i] && obstacles_[i].id == m.id);
    if (!seen && ++m.idle_steps > config_.side_memory_steps) m = {};
  }
  const Vec2 v = rate_limit(target);
  out.vx_mps = v.x;
  out.vy_mps = v.y;
  const Evaluation ev_out = evaluate(v);
  out.min_ttc_s = ev_out.admissible ? kNoCollision_s : (ev_out.score_s > 0.0F ? ev_out.score_s : 0.0F);
}

void Planner::plan_sidestep(Vec2 desired, float dt_s, VelocityCommand& out) noexcept {
  if (!sidestep_.active) {
    // The nearest confirmed obstacle (surface distance) and its time to
    // collision at the vehicle's own velocity.
    const Obstacle* nearest = nullptr;
    float best_m = 0.0F;
    for (std::uint8_t i = 0; i < obstacle_count_; ++i) {
      const float gap_m = norm(obstacles_[i].pos_m) - obstacles_[i].radius_outer_m;
      if (nearest == nullptr || gap_m < best_m) {
        nearest = &obstacles_[i];
        best_m = gap_m;
      }
    }
    if (nearest != nullptr) {
      const Vec2 w = own_ - nearest->vel_mps;
      // Inside the grown disc (ttc 0) triggers too unless moving away: the margin
      // is violated. Inside but moving away (an obstacle passed, whose disc
      // grew with its sigma) is no imminent collision.
      const float ttc = time_to_collision_s(nearest->pos_m, w, nearest->radius_outer_m);
      const bool closing = ttc > 0.0F || closing_speed_mps(nearest->pos_m, w) >= 0.0F;
      if (ttc < config_.sidestep_trigger_s && closing) {
        constexpr float kCentre_m = 0.05F;  // closer to the axis than this: the preferred side
        float side = config_.preferred_side == PreferredSide::kRight ? -1.0F : 1.0F;
        if (nearest->pos_m.y > kCentre_m) side = -1.0F;
        if (nearest->pos_m.y < -kCentre_m) side = 1.0F;
        sidestep_ = {true, side, 0.0F, 0.0F, nearest->id};
        ++counters_.sidesteps;
      }
    }
  }
  Vec2 target = desired;
  if (sidestep_.active) {
    // Distance actually flown sideways, from the measured velocity; a
    // timeout of twice the nominal duration (+1 s) ends it whatever happens,
    // so the manoeuvre can never latch.
    // It ends a braking distance early, so the vehicle comes to rest at
    // about the configured offset.
    const float side_speed_mps = sidestep_.side * own_.y;
    sidestep_.travelled_m += side_speed_mps * dt_s;
    sidestep_.elapsed_s += dt_s;
    const float braking_m =
        side_speed_mps > 0.0F ? side_speed_mps * side_speed_mps / (2.0F * config_.max_accel_mps2) : 0.0F;
    const float timeout_s = 2.0F * config_.sidestep_distance_m / config_.sidestep_speed_mps + 1.0F;
    if (sidestep_.travelled_m + braking_m >= config_.sidestep_distance_m || sidestep_.elapsed_s >= timeout_s) {
      sidestep_ = {};
    } else {
      target = {0.0F, sidestep_.side * config_.sidestep_speed_mps};
      out.avoiding = true;
      out.threat_track_id = sidestep_.track_id;
    }
  }
  const Vec2 v = rate_limit(target);
  out.vx_mps = v.x;
  out.vy_mps = v.y;
  const Evaluation ev_out = evaluate(v);
  out.min_ttc_s = ev_out.admissible ? kNoCollision_s : (ev_out.score_s > 0.0F ? ev_out.score_s : 0.0F);
}

}  // namespace radavoid::avoidance
