#include "tracking/world_model.hpp"

#include <cmath>

#include "common/physics.hpp"
#include "common/portable_math.hpp"
#include "tracking/world_model_keys.hpp"

namespace radavoid::tracking {
namespace {
constexpr float kTwoPi = 2.0F * kPi;
/// Anchor weight cap: the static mean follows a slow drift of the dead reckoning.
constexpr float kAnchorMaxN = 40.0F;
/// Variance of a measurement of weight 1 in the anchor (10 cm sigma).
constexpr float kAnchorRefVar_m2 = 0.01F;
/// The static/moving split of a track's speed over ground, m/s: above the
/// speeds static poles' tracks show (the own-velocity error: 80 % of them
/// below 0.2 m/s in the closed loop), below the slowest walker (0.6 m/s).
constexpr float kSplitSpeed_mps = 0.35F;
/// Largest weight of one frame's speed for "static" (a track at rest) and against it.
constexpr float kMaxVelocityCredit = 1.5F;
constexpr float kMaxVelocityLlr = 3.0F;
/// Forgetting factor of the static/moving log-likelihood ratio per frame.
constexpr float kLlrForgetting = 0.9F;
/// Largest weight of one anchor residual against "static".
constexpr float kMaxPositionLlr = 5.0F;
/// Object sigma used when a track carries a degenerate covariance.
constexpr float kMinObjectVar_m2 = 1e-4F;
/// Largest velocity variance carried (a track whose ego motion is unknown).
constexpr float kUnknownVelVar_m2ps2 = 4.0F;
/// A near return this close to a neighbouring sector's confirmed point continues it.
constexpr float kContinuation_m = 0.6F;
/// A sector in view since the start came into view from this far away (world frame, m).
constexpr float kFarAway_m = 1e6F;
/// A return beyond the new-view bearing this near in range to a point past the other edge may be its wrapped phase.
constexpr float kWrapRange_m = 0.3F;
/// Off the nose past this bearing (45 deg), the wrapped-phase test applies (rad).
constexpr float kWrapCheckBearing_rad = 0.785F;
/// ... or to a static return of a sector this recent (s).
constexpr float kWrapMemory_s = 0.5F;
/// Margins inside the view for "it should be seen there".
constexpr float kViewMargin_rad = 0.2F;
constexpr float kViewMargin_m = 0.3F;
/// A new track this far at most from where an unfollowed object is expected continues it, m.
constexpr float kContinueMax_m = 0.8F;
/// Random-walk rate of a walker's velocity (a prior velocity ages with it), m^2/s^3.
constexpr float kVelocityWalk_m2ps3 = 0.5F;
/// Returns closer than this to an object tracked this frame belong to it.
constexpr float kObjectExclusion_m = 0.6F;
/// Two returns of neighbouring range cells of one ridge farther apart than
/// this are not taken for one surface (a 0.75 m cell along a wall at 68 deg
/// incidence).
constexpr float kMaxChainGap_m = 2.0F;

/// The specular-point test (WorldModel::update_surface): a window closes
/// once the vehicle or the track has moved this far across the line of sight
/// (or after kSurfaceWindow_s: no decision), m.
constexpr float kSurfaceWindow_m = 0.3F;
constexpr float kSurfaceWindow_s = 4.0F;
/// The share of the vehicle's motion across the line of sight the track
/// follows: a specular point's is 1, a static point's 0 (a pole's glint: its
/// radius over its range); the track's position sigma across the line of
/// sight (about 5 cm at the ranges that matter) makes it +-0.25: two sigma
/// either side. (Up to 2, a walker crossing the path, its line of sight
/// turning slowly as it closes, crossing it 1.5 to 1.9 times as fast as the
/// vehicle, was taken for a surface: part "behind".)
constexpr float kFollowMin = 0.5F;
constexpr float kFollowMax = 1.5F;
/// With surface_keep the bound is the old 2: a 45 deg wall flown past to its
/// end gives windows between 1.5 and 2 as its point reaches the end (test
/// WorldModel.AWallsEndStays...), and keeping surfaces is that key's aim; a
/// walker crossing the path can then be taken for a surface again.
constexpr float kFollowMaxSurfaceKeep = 2.0F;
/// Largest mean speed over ground along the line of sight of a specular point's track, m/s.
constexpr float kSurfaceRadial_mps = 0.3F;
/// Weight of one window's decision; the sum is capped at +-kSurfaceLlrCap.
/// One window decides (a pole taken for a wall becomes a segment about its
/// own width); a contrary one undoes it.
constexpr float kSurfaceCredit = 2.5F;
constexpr float kSurfaceLlrCap = 5.0F;
/// The sum at or above which an object is a surface's specular point (below 0: not).
constexpr float kSurfaceLlrThreshold = 2.5F;
/// Gain of the plane's normal and offset per measurement.
constexpr float kPlaneGain = 0.2F;
/// A surface's segment reaches this far beyond the specular points seen, m: a
/// flat reflector that gives a specular return is wider than that point (its
/// Fresnel zone, about 0.1 m at 2 m). More (0.3 m) made the vehicle stop in
/// front of a wall whose end it had seen (wall 58 -> 44 %, 100 trials).
constexpr float kSurfaceMargin_m = 0.1F;
/// Longest segment of one surface put into the occupancy, m.
constexpr float kMaxSurfaceExtent_m = 6.0F;
/// A surface's end (WorldModel::update_surface_ends): this many consecutive
/// frames square on to its plane off its extent without a return near the
/// foot of the perpendicular (range within kSurfaceFootRange_m, bearing
/// within kSurfaceFootBearing_rad of the normal's). A specular return is the
/// strongest a wall gives: one missing frame is noise, three are its end.
constexpr std::uint8_t kSurfaceAbsentFrames = 3;
constexpr float kSurfaceFootRange_m = 0.4F;
constexpr float kSurfaceFootBearing_rad = 0.25F;
/// A specular point seen this far beyond a surface's end belongs to the next
/// stretch of the plane (a doorway's other jamb): the object follows that one.
constexpr float kSurfaceNextPiece_m = 0.05F;
/// A surface's specular point: along the plane within this of the vehicle's
/// place (the foot of its perpendicular; the track's sigma across the line of
/// sight is about 0.05 m at 1 m), and within this of the plane, m.
constexpr float kSurfaceFootTol_m = 0.15F;
constexpr float kSurfacePlaneTol_m = 0.3F;
/// (surface_range_keep) A return without a direction this much nearer than a
/// surface's plane is still taken at the plane (about one range cell), m.
constexpr float kSurfaceRangeTol_m = 0.2F;

bool finite2(float a, float b) noexcept {
  return std::isfinite(a) && std::isfinite(b);
}

float wrap_2pi(float a) noexcept {
  // Bounded: inputs are headings plus one frame's turn or an atan2.
  if (a >= kTwoPi) a -= kTwoPi;
  if (a < 0.0F) a += kTwoPi;
  if (!(a >= 0.0F && a < kTwoPi)) a = 0.0F;
  return a;
}

/// A surface's plane (WorldModel::Object's normal and offset) and a world
/// position: the position's place along the plane's tangent (-normal_y,
/// normal_x), and its distance to the plane along the normal (positive: the
/// plane lies ahead of it along the normal, as from the vehicle that saw it).
float along_plane(const WorldModel::Object& o, float x_m, float y_m) noexcept {
  return -o.normal_y * x_m + o.normal_x * y_m;
}
float to_plane(const WorldModel::Object& o, float x_m, float y_m) noexcept {
  return o.plane_m - (o.normal_x * x_m + o.normal_y * y_m);
}

/// A world position on a surface's plane (within kSurfacePlaneTol_m) along its
/// extent, or at most reach_m beyond either end.
bool on_surface(const WorldModel::Object& o, float x_m, float y_m, float reach_m) noexcept {
  if (!o.plane_known || std::fabs(to_plane(o, x_m, y_m)) > kSurfacePlaneTol_m) return false;
  const float along = along_plane(o, x_m, y_m);
  return along >= o.extent_lo_m - reach_m && along <= o.extent_hi_m + reach_m;
}

}  // namespace

WorldModelStatus WorldModel::init(const WorldModelConfig& c) noexcept {
  initialised_ = false;
  const bool ok = keys::first_out_of_range(kWorldModelKeys, c) == nullptr &&
                  keys::first_out_of_range(kWorldModelLimits, c) == nullptr && c.min_range_m < c.max_range_m;
  if (!ok) return WorldModelStatus::kInvalidConfig;
  config_ = c;
  for (std::size_t k = 0; k < kWorldSectors; ++k) {
    repeatable::sincosf(world_sector_centre_rad(k), sector_uy_[k], sector_ux_[k]);
  }
  counters_ = {};
  reset();
  initialised_ = true;
  return WorldModelStatus::kOk;
}

void WorldModel::reset() noexcept {
  t_s_ = 0.0F;
  px_ = py_ = psi_ = 0.0F;
  cos_psi_ = 1.0F;
  sin_psi_ = 0.0F;
  odo_m_ = 0.0F;
  near_s_ = -1.0F;
  directions_known_ = false;
  for (auto& o : objects_) o = {};
  for (auto& s : sectors_) s = {};
  for (auto& t : observed_s_) t = -1e9F;
  for (auto& f : free_m_) f = 0.0F;
  for (auto& t : free_s_) t = -1e9F;
  for (auto& b : blind_m_) b = 0.0F;
  for (auto& e : entry_x_m_) e = kFarAway_m;
  for (auto& e : entry_y_m_) e = kFarAway_m;
  for (auto& t : last_s_) t = -1e9F;
  step_wx_m_ = step_wy_m_ = 0.0F;
}

void WorldModel::to_world(float bx, float by, float& wx, float& wy) const noexcept {
  wx = px_ + cos_psi_ * bx - sin_psi_ * by;
  wy = py_ + sin_psi_ * bx + cos_psi_ * by;
}

void WorldModel::to_body(float wx, float wy, float& bx, float& by) const noexcept {
  const float dx = wx - px_;
  const float dy = wy - py_;
  bx = cos_psi_ * dx + sin_psi_ * dy;
  by = -sin_psi_ * dx + cos_psi_ * dy;
}

std::size_t WorldModel::sector_of(float wx_m, float wy_m) const noexcept {
  return world_sector_of_rad(repeatable::atan2f(wy_m - py_, wx_m - px_));
}

bool WorldModel::in_view(float wx_m, float wy_m) const noexcept {
  float bx = 0.0F;
  float by = 0.0F;
  to_body(wx_m, wy_m, bx, by);
  // Well inside the view only: near its edges the detector may miss what is there.
  const float r = std::sqrt(bx * bx + by * by);
  if (r < config_.min_range_m + kViewMargin_m || r > config_.max_range_m) return false;
  return std::fabs(repeatable::atan2f(by, bx)) < config_.fov_half_angle_rad - kViewMargin_rad;
}

void WorldModel::dead_reckon(const WorldInput& in) noexcept {
  const float dt = in.dt_s;
  dt_s_ = dt;
  t_s_ += dt;
  float vx = 0.0F;
  float vy = 0.0F;
  float sigma_v = 2.0F;  // unknown own motion: zero assumed, with a large error
  if (in.ego.valid) {
    vx = in.ego.vx_mps;
    vy = in.ego.vy_mps;
    sigma_v = in.ego.velocity_sigma_mps > 0.0F ? in.ego.velocity_sigma_mps : 0.1F;
  }
  // Heading at mid-step for the translation (a turn at constant rate).
  const float dpsi = in.ego.yaw_rate_rps * dt;
  float s_mid = 0.0F;
  float c_mid = 1.0F;
  repeatable::sincosf(wrap_2pi(psi_ + 0.5F * dpsi), s_mid, c_mid);
  step_wx_m_ = (c_mid * vx - s_mid * vy) * dt;
  step_wy_m_ = (s_mid * vx + c_mid * vy) * dt;
  px_ += step_wx_m_;
  py_ += step_wy_m_;
  psi_ = wrap_2pi(psi_ + dpsi);
  repeatable::sincosf(psi_, sin_psi_, cos_psi_);
  const float step_m = std::sqrt(vx * vx + vy * vy) * dt;
  odo_m_ += step_m;
  step_m_ = step_m;
  // A velocity error correlated over ego_corr_time_s integrates to a random
  // walk of variance rate 2 sigma^2 tau.
  frame_drift_var_m2_ = 2.0F * sigma_v * sigma_v * config_.ego_corr_time_s * dt;
}

WorldModel::Object* WorldModel::continued_object(const bool (&followed)[kMaxWorldObjects], float wx_m, float wy_m,
                                                 float track_var_m2) noexcept {
  // A confirmed track that no object follows yet, where an object no track
  // follows any more is expected: the same obstacle (a walker whose track
  // was lost close to the vehicle and born again). The nearest such object
  // within the gate, its expected position grown with the time unseen.
  Object* best = nullptr;
  float best_d2 = config_.static_gate_sq;
  const float floor2 = config_.static_floor_m * config_.static_floor_m;
  for (std::size_t k = 0; k < kMaxWorldObjects; ++k) {
    Object& o = objects_[k];
    if (!o.used || o.seen_now || followed[k]) continue;
    // A surface (surface_keep) is continued only by a track on its plane, along its extent and extension.
    const bool surface = config_.surface_keep && o.is_surface;
    if (surface && !on_surface(o, wx_m, wy_m, config_.surface_extend_m + kSurfaceMargin_m)) continue;
    const float unseen_s = t_s_ - o.seen_s;
    const bool at_anchor = o.is_static && !surface;
    const float ex = at_anchor ? o.anchor_x_m : o.x_m + (surface ? 0.0F : o.vx_mps * unseen_s);
    const float ey = at_anchor ? o.anchor_y_m : o.y_m + (surface ? 0.0F : o.vy_mps * unseen_s);
    const float var = track_var_m2 + 0.5F * (o.cov_m2[0][0] + o.cov_m2[1][1]) + o.drift_var_m2 + floor2 +
                      (o.is_static || surface ? 0.0F : o.vel_var_m2ps2 * unseen_s * unseen_s);
    const float dx = wx_m - ex;
    const float dy = wy_m - ey;
    const float dist2 = dx * dx + dy * dy;
    if (dist2 > kContinueMax_m * kContinueMax_m) continue;
    const float d2 = dist2 / var;
    if (d2 <= best_d2) {
      best_d2 = d2;
      best = &o;
    }
  }
  if (best == nullptr) return nullptr;
  if (!best->is_static) {
    best->prior_vx_mps = best->vx_mps;
    best->prior_vy_mps = best->vy_mps;
    best->prior_var_m2ps2 = best->vel_var_m2ps2;
    best->prior_s = best->seen_s;
  }
  ++counters_.objects_continued;
  return best;
}

void WorldModel::update_objects(const TrackList& tracks, const dsp::DetectionList& detections) noexcept {
  for (auto& o : objects_) o.seen_now = o.measured_now = false;
  const std::uint8_t n = tracks.count <= kMaxTracks ? tracks.count : static_cast<std::uint8_t>(kMaxTracks);
  // Objects a confirmed track of this frame follows (none of them can be continued by another track).
  bool followed[kMaxWorldObjects]{};
  for (std::size_t k = 0; k < kMaxWorldObjects; ++k) {
    for (std::uint8_t i = 0; i < n && objects_[k].used; ++i) {
      followed[k] = followed[k] ||
                    (tracks.items[i].state == TrackState::kConfirmed && tracks.items[i].id == objects_[k].track_id);
    }
  }
  for (std::uint8_t i = 0; i < n; ++i) {
    const Track& t = tracks.items[i];
    if (t.state != TrackState::kConfirmed) continue;
    if (!finite2(t.x_m, t.y_m) || !finite2(t.vx_abs_mps, t.vy_abs_mps)) continue;
    float wx = 0.0F;
    float wy = 0.0F;
    to_world(t.x_m, t.y_m, wx, wy);
    // Covariance to the world frame: R P R^T.
    const float c = cos_psi_;
    const float s = sin_psi_;
    const float a = t.pos_cov_m2[0][0];
    const float b = 0.5F * (t.pos_cov_m2[0][1] + t.pos_cov_m2[1][0]);
    const float d = t.pos_cov_m2[1][1];
    if (!finite2(a, d) || !std::isfinite(b)) continue;
    const float wa = c * c * a - 2.0F * c * s * b + s * s * d;
    const float wb = c * s * (a - d) + (c * c - s * s) * b;
    const float wd = s * s * a + 2.0F * c * s * b + c * c * d;
    Object* obj = nullptr;
    for (auto& o : objects_) {
      if (o.used && o.track_id == t.id) {
        obj = &o;
        break;
      }
    }
    if (obj == nullptr) {
      obj = continued_object(followed, wx, wy, 0.5F * (wa + wd));
      if (obj != nullptr) obj->track_id = t.id;
    }
    if (obj == nullptr) {
      // A free slot, else the least certain (oldest sighting) one.
      Object* pick = nullptr;
      for (auto& o : objects_) {
        if (!o.used) {
          pick = &o;
          break;
        }
        if (!o.seen_now && (pick == nullptr || o.seen_s < pick->seen_s)) pick = &o;
      }
      if (pick == nullptr) continue;  // every slot updated this frame (cannot happen: kMaxWorldObjects >= kMaxTracks)
      if (pick->used) ++counters_.objects_dropped_full;
      *pick = {};
      pick->used = true;
      pick->track_id = t.id;
      next_id_ = static_cast<std::uint16_t>(next_id_ >= 0x7FFFU ? 1U : next_id_ + 1U);
      pick->id = next_id_;
      pick->anchor_x_m = wx;
      pick->anchor_y_m = wy;
      pick->anchor_n = kAnchorRefVar_m2 / (0.5F * (wa + wd) + kMinObjectVar_m2);
      ++counters_.objects_created;
      obj = pick;
    } else if (t.misses == 0) {
      // The static test: the residual of this world position from the anchor
      // (a track without a detection this frame is its prediction: no evidence).
      const float rx = wx - obj->anchor_x_m;
      const float ry = wy - obj->anchor_y_m;
      const float floor2 = config_.static_floor_m * config_.static_floor_m;
      const float anchor_var = kAnchorRefVar_m2 / obj->anchor_n;
      const float sa = wa + anchor_var + floor2 + obj->drift_var_m2;
      const float sb = wb;
      const float sd = wd + anchor_var + floor2 + obj->drift_var_m2;
      const float det = sa * sd - sb * sb;
      const float d2 = det > 0.0F ? (sd * rx * rx - 2.0F * sb * rx * ry + sa * ry * ry) / det : 1e9F;
      // Model comparison, static against moving, summed with a forgetting
      // factor: the track's speed over ground against the split between a
      // static object's (zero up to the own-velocity error) and a walker's,
      // in units of its variance (pv + static_speed_mps^2), plus the anchor
      // residual's fit. The moving hypothesis is a walker's speed, not a
      // zero-mean spread of speeds: with the velocity variance a close
      // walker's track carries (pv about 0.2 m^2/s^2), that spread made a
      // walker at up to 1 m/s likelier static than moving, frame after
      // frame; the forgetting sum turned that weak evidence into a firm
      // "static", the walker was reported standing at its anchor and the
      // planner passed in front of it.
      float dllr = 0.0F;
      float kept_x = obj->anchor_x_m;
      float kept_y = obj->anchor_y_m;
      if (t.abs_velocity_valid) {
        const float speed2 = t.vx_abs_mps * t.vx_abs_mps + t.vy_abs_mps * t.vy_abs_mps;
        const float pv = 0.5F * (t.vel_cov_m2ps2[0][0] + t.vel_cov_m2ps2[1][1]);
        const float vs = pv + config_.static_speed_mps * config_.static_speed_mps;
        const float split2 = kSplitSpeed_mps * kSplitSpeed_mps;
        float dv = 0.0F;
        if (speed2 < split2) {
          dv = kMaxVelocityCredit * (1.0F - speed2 / split2);
        } else {
          dv = -0.5F * (speed2 - split2) / vs;
          dv = dv < -kMaxVelocityLlr ? -kMaxVelocityLlr : dv;
        }
        dllr += dv;
      }
      const float dpos = 0.5F * (0.5F * config_.static_gate_sq - d2);
      dllr += dpos < -kMaxPositionLlr ? -kMaxPositionLlr : (dpos > 1.0F ? 1.0F : dpos);
      obj->static_llr = kLlrForgetting * obj->static_llr + dllr;
      if (d2 <= config_.static_gate_sq) {
        // Information-weighted mean: a measurement near the edge of the view
        // (a large bearing sigma) moves the anchor little. The weight is
        // capped so the anchor still follows a slow drift of the dead reckoning.
        const float w = kAnchorRefVar_m2 / (0.5F * (wa + wd) + kMinObjectVar_m2);
        const float nn = obj->anchor_n + w < kAnchorMaxN ? obj->anchor_n + w : kAnchorMaxN;
        const float gain = w / (obj->anchor_n + w);
        obj->anchor_x_m += gain * (wx - obj->anchor_x_m);
        obj->anchor_y_m += gain * (wy - obj->anchor_y_m);
        obj->anchor_n = nn;
      } else if (obj->static_llr < 0.0F) {
        // (keep_anchor_m) The static position as it stood, before the anchor starts again here.
        kept_x = obj->anchor_x_m;
        kept_y = obj->anchor_y_m;
        obj->anchor_x_m = wx;
        obj->anchor_y_m = wy;
        obj->anchor_n = kAnchorRefVar_m2 / (0.5F * (wa + wd) + kMinObjectVar_m2);
      }
      const bool was_static = obj->is_static;
      // Hysteresis: static above +threshold, moving again below 0.
      if (obj->static_llr > config_.static_llr_threshold) obj->is_static = true;
      if (obj->static_llr < 0.0F) obj->is_static = false;
      if (obj->is_static && !was_static) ++counters_.static_decisions;
      if (was_static && !obj->is_static && !obj->is_surface) {
        const float ax = kept_x - px_;
        const float ay = kept_y - py_;
        if (ax * ax + ay * ay < config_.keep_anchor_m * config_.keep_anchor_m) keep_point(kept_x, kept_y);
      }
    }
    obj->x_m = wx;
    obj->y_m = wy;
    obj->cov_m2[0][0] = wa > kMinObjectVar_m2 ? wa : kMinObjectVar_m2;
    obj->cov_m2[0][1] = obj->cov_m2[1][0] = wb;
    obj->cov_m2[1][1] = wd > kMinObjectVar_m2 ? wd : kMinObjectVar_m2;
    if (t.abs_velocity_valid) {
      obj->vx_mps = c * t.vx_abs_mps - s * t.vy_abs_mps;
      obj->vy_mps = s * t.vx_abs_mps + c * t.vy_abs_mps;
      const float vv = 0.5F * (t.vel_cov_m2ps2[0][0] + t.vel_cov_m2ps2[1][1]);
      obj->vel_var_m2ps2 = std::isfinite(vv) && vv < kUnknownVelVar_m2ps2 ? vv : kUnknownVelVar_m2ps2;
      if (obj->prior_var_m2ps2 > 0.0F) {
        // A track that continues an object another track followed: the new
        // track knows little of the motion across the line of sight yet; the
        // object's velocity from before (independent data), aged as a random
        // walk, is fused with it until the new track knows better.
        const float pvar = obj->prior_var_m2ps2 + kVelocityWalk_m2ps3 * (t_s_ - obj->prior_s);
        if (pvar >= 0.5F * kUnknownVelVar_m2ps2 || pvar >= 4.0F * obj->vel_var_m2ps2) {
          obj->prior_var_m2ps2 = 0.0F;
        } else {
          const float g = obj->vel_var_m2ps2 / (obj->vel_var_m2ps2 + pvar);
          obj->vx_mps += g * (obj->prior_vx_mps - obj->vx_mps);
          obj->vy_mps += g * (obj->prior_vy_mps - obj->vy_mps);
          obj->vel_var_m2ps2 = obj->vel_var_m2ps2 * pvar / (obj->vel_var_m2ps2 + pvar);
        }
      }
    } else {
      obj->vx_mps = obj->vy_mps = 0.0F;
      obj->vel_var_m2ps2 = kUnknownVelVar_m2ps2;
    }
    obj->seen_s = t_s_;
    obj->odo_seen_m = odo_m_;
    obj->drift_var_m2 = 0.0F;
    // A track the tracker only predicts, in view: the object may be gone.
    // (surface_range_keep) ... unless a return without a direction may be the surface's.
    const bool range_kept = config_.surface_range_keep && t.misses > 0 && range_on_surface(*obj, detections);
    if (range_kept) range_seen(*obj);
    obj->unseen_in_view_s =
        t.misses == 0 || range_kept || !return_expected(*obj, wx, wy) ? 0.0F : obj->unseen_in_view_s + dt_s_;
    obj->seen_now = true;
    if (t.misses == 0) {
      obj->measured_now = true;
      update_surface(*obj, wx, wy);
    }
    if (obj->unseen_in_view_s > config_.in_view_grace_s) {
      ++counters_.objects_gone;
      *obj = {};
    }
  }
}

void WorldModel::update_surface(Object& o, float wx, float wy) noexcept {
  if (!config_.surface_test) return;
  // A wall's specular point: the radar sees a flat surface at the foot of the
  // perpendicular from the vehicle, so the track on it lies on the surface's
  // plane, its line of sight is the plane's normal, and as the vehicle moves
  // across the line of sight the point slides along the plane with it (its
  // world bearing stays), where a static point stays put (its bearing turns).
  // The range rate is a static point's either way. The test, over a window
  // that closes once the vehicle or the track has moved kSurfaceWindow_m
  // across the line of sight (at the window's start): the share of the
  // vehicle's motion the track followed. A specular point follows all of it,
  // a static point none (a pole's glint its radius over its range), a walker
  // moves on its own.
  const float dx = wx - px_;
  const float dy = wy - py_;
  const float r = std::sqrt(dx * dx + dy * dy);
  if (!(r > 1e-3F)) return;
  const float ux = dx / r;
  const float uy = dy / r;
  const auto restart = [&]() {
    o.ref_x_m = wx;
    o.ref_y_m = wy;
    o.ref_own_x_m = px_;
    o.ref_own_y_m = py_;
    o.ref_s = t_s_;
    o.radial_sum_mps = 0.0F;
    o.radial_n = 0.0F;
  };
  // (surface_keep) A surface's track that leaves its plane is the surface's no
  // more (a mover passing, a return off the wall): it starts afresh, as a new
  // object would; the surface's points stay in the occupancy (fill_surfaces).
  if (config_.surface_keep && o.is_surface && std::fabs(to_plane(o, wx, wy)) > kSurfacePlaneTol_m) {
    o.is_surface = false;
    o.surface_llr = 0.0F;
    o.plane_known = false;
    o.static_llr = 0.0F;
    o.is_static = false;
    o.anchor_x_m = wx;
    o.anchor_y_m = wy;
    o.anchor_n = 1.0F;
  }
  if (!o.plane_known) {
    o.normal_x = ux;
    o.normal_y = uy;
    o.plane_m = ux * wx + uy * wy;
    o.extent_lo_m = o.extent_hi_m = along_plane(o, wx, wy);
    o.plane_known = true;
    restart();
    return;
  }
  // A specular point has a static point's range rate: no speed over ground
  // along the line of sight (a walker on a collision course keeps its bearing
  // too, but closes faster than a static point would).
  o.radial_sum_mps += std::fabs(o.vx_mps * ux + o.vy_mps * uy);
  o.radial_n += 1.0F;
  // Across the line of sight at the window's start.
  const float rx = o.ref_x_m - o.ref_own_x_m;
  const float ry = o.ref_y_m - o.ref_own_y_m;
  const float rr = std::sqrt(rx * rx + ry * ry);
  const float tx = rr > 1e-3F ? -ry / rr : -uy;
  const float ty = rr > 1e-3F ? rx / rr : ux;
  const float own_m = tx * (px_ - o.ref_own_x_m) + ty * (py_ - o.ref_own_y_m);
  const float track_m = tx * (wx - o.ref_x_m) + ty * (wy - o.ref_y_m);
  const bool own_moved = std::fabs(own_m) >= kSurfaceWindow_m;
  const bool track_moved = std::fabs(track_m) >= 2.0F * kSurfaceWindow_m;
  if (own_moved || track_moved || t_s_ - o.ref_s > kSurfaceWindow_s) {
    float d = 0.0F;
    if (own_moved) {
      const float ratio = track_m / own_m;
      const bool radial_static = o.radial_sum_mps <= kSurfaceRadial_mps * o.radial_n;
      const float follow_max = config_.surface_keep ? kFollowMaxSurfaceKeep : kFollowMax;
      const bool follows = ratio > kFollowMin && ratio < follow_max && radial_static;
      // (surface_keep) A surface's track at rest on its plane (at the wall's
      // end, its specular point gone past it, or on a pole against it) is no
      // evidence against it: static either way.
      const bool rests_on_it = config_.surface_keep && o.is_surface && radial_static &&
                               std::fabs(ratio) <= kFollowMin && std::fabs(to_plane(o, wx, wy)) <= kSurfacePlaneTol_m;
      d = follows ? kSurfaceCredit : (rests_on_it ? 0.0F : -kSurfaceCredit);
    } else if (track_moved) {
      d = -kSurfaceCredit;  // it moved on its own (twice the window: a wall's track is noisy across the line of sight)
    }
    const float llr = o.surface_llr + d;
    o.surface_llr = llr > kSurfaceLlrCap ? kSurfaceLlrCap : (llr < -kSurfaceLlrCap ? -kSurfaceLlrCap : llr);
    const bool was = o.is_surface;
    if (o.surface_llr >= kSurfaceLlrThreshold) o.is_surface = true;
    if (o.surface_llr < 0.0F) o.is_surface = false;
    if (o.is_surface && !was) {
      ++counters_.surface_decisions;
      // The window's specular points were on it.
      o.extent_lo_m = o.extent_hi_m = along_plane(o, o.ref_x_m, o.ref_y_m);
    }
    restart();
  }
  // Decided a surface, only a specular point (its line of sight along the
  // normal, on the plane) moves the plane and the extent: a track that
  // slides on to a wall's end (its diffuse edge, seen obliquely) would turn
  // the normal toward itself and carry the extent past the end.
  // A specular point is the foot of the perpendicular from the vehicle: its
  // place along the plane is the vehicle's.
  if (extended_surface(o) && (std::fabs(along_plane(o, wx, wy) - along_plane(o, px_, py_)) > kSurfaceFootTol_m ||
                              std::fabs(to_plane(o, wx, wy)) > kSurfacePlaneTol_m)) {
    return;
  }
  float nx = o.normal_x + kPlaneGain * (ux - o.normal_x);
  float ny = o.normal_y + kPlaneGain * (uy - o.normal_y);
  const float nn = std::sqrt(nx * nx + ny * ny);
  // Decided, with the extension: the normal stays the one the window measured
  // (each later point's line of sight would turn it a little toward itself).
  if (nn > 1e-3F && !extended_surface(o)) {
    o.normal_x = nx / nn;
    o.normal_y = ny / nn;
  }
  o.plane_m -= kPlaneGain * to_plane(o, wx, wy);
  const float along = along_plane(o, wx, wy);
  if (!o.is_surface) {
    o.extent_lo_m = o.extent_hi_m = along;  // the extent counts from the decision
    o.absent_lo_m = -1e9F;
    o.absent_hi_m = 1e9F;
    o.absent_frames = 0;
    return;
  }
  // Past an end found before (the track went on across a gap): the object is
  // the plane's next stretch, which begins beyond that end.
  if (along > o.absent_hi_m + kSurfaceNextPiece_m && o.extent_hi_m < o.absent_hi_m) {
    o.extent_lo_m = o.extent_hi_m = along;
    o.absent_lo_m = o.absent_hi_m;
    o.absent_hi_m = 1e9F;
  } else if (along < o.absent_lo_m - kSurfaceNextPiece_m && o.extent_lo_m > o.absent_lo_m) {
    o.extent_lo_m = o.extent_hi_m = along;
    o.absent_hi_m = o.absent_lo_m;
    o.absent_lo_m = -1e9F;
  }
  if (along < o.extent_lo_m) o.extent_lo_m = along;
  if (along > o.extent_hi_m) o.extent_hi_m = along;
  // A long surface followed: the end farther from the point now gives way.
  if (o.extent_hi_m - o.extent_lo_m > kMaxSurfaceExtent_m) {
    if (o.extent_hi_m - along > along - o.extent_lo_m) {
      o.extent_hi_m = o.extent_lo_m + kMaxSurfaceExtent_m;
    } else {
      o.extent_lo_m = o.extent_hi_m - kMaxSurfaceExtent_m;
    }
  }
}

WorldModel::Foot WorldModel::foot_on(const Object& o) const noexcept {
  Foot f;
  f.d_m = to_plane(o, px_, py_);
  f.along_m = along_plane(o, px_, py_);
  f.x_m = px_ + f.d_m * o.normal_x;
  f.y_m = py_ + f.d_m * o.normal_y;
  return f;
}

bool WorldModel::return_expected(const Object& o, float wx, float wy) const noexcept {
  if (!extended_surface(o)) return in_view(wx, wy);
  if (!o.plane_known) return false;
  const Foot f = foot_on(o);
  if (!(f.d_m > 0.0F) || f.along_m < o.extent_lo_m || f.along_m > o.extent_hi_m) return false;
  return in_view(f.x_m, f.y_m);
}

void WorldModel::update_surface_ends(const dsp::DetectionList& detections, const WorldInput& in) noexcept {
  // A wall returns at the foot of the perpendicular from the vehicle while
  // that foot is on it; seen obliquely it gives (almost) nothing, so a
  // direction seen empty ends nothing. Square on it is the strongest return
  // there is: the vehicle standing off the surface's extent, its plane's foot
  // in view and range, and no return there for kSurfaceAbsentFrames frames,
  // the surface does not reach the vehicle's place along it. The nearest such
  // place beyond each end of the extent bounds the surface's extension.
  if (config_.surface_extend_m <= 0.0F || !in.frame_accepted) return;
  const std::uint8_t n =
      detections.count <= kMaxDetections ? detections.count : static_cast<std::uint8_t>(kMaxDetections);
  for (Object& o : objects_) {
    if (!o.used || !o.is_surface || !o.plane_known) continue;
    const Foot foot = foot_on(o);
    const float d = foot.d_m;
    const float along = foot.along_m;
    if (!(d > 0.0F) || d > config_.occupancy_max_range_m || !in_view(foot.x_m, foot.y_m) ||
        (along >= o.extent_lo_m && along <= o.extent_hi_m)) {
      o.absent_frames = 0;
      continue;
    }
    float bx = 0.0F;
    float by = 0.0F;
    to_body(foot.x_m, foot.y_m, bx, by);
    const float foot_bearing = repeatable::atan2f(by, bx);
    bool returned = false;
    for (std::uint8_t i = 0; i < n && !returned; ++i) {
      const dsp::Detection& det = detections.items[i];
      if (!std::isfinite(det.range_m) || !std::isfinite(det.bearing_rad)) continue;
      const bool at_range = std::fabs(det.range_m - d) < kSurfaceFootRange_m;
      // A range without a direction may be the wall's: counted as a return.
      returned =
          at_range && (det.bearing_ambiguous || std::fabs(det.bearing_rad - foot_bearing) < kSurfaceFootBearing_rad);
    }
    if (returned) {
      o.absent_frames = 0;
      continue;
    }
    if (o.absent_frames < 255U) ++o.absent_frames;
    if (o.absent_frames < kSurfaceAbsentFrames) continue;
    if (along > o.extent_hi_m && along < o.absent_hi_m) o.absent_hi_m = along;
    if (along < o.extent_lo_m && along > o.absent_lo_m) o.absent_lo_m = along;
  }
}

void WorldModel::surface_span(const Object& o, float& lo_m, float& hi_m) const noexcept {
  const float extend = config_.surface_extend_m;
  float lo = o.extent_lo_m - kSurfaceMargin_m;
  float hi = o.extent_hi_m + kSurfaceMargin_m;
  if (extend > 0.0F) {
    // The end the vehicle's foot is nearer (the one it slides toward) by
    // surface_lead_m, the other by surface_extend_m.
    const float along_v = foot_on(o).along_m;
    const bool hi_leads = o.extent_hi_m - along_v < along_v - o.extent_lo_m;
    const float lead = config_.surface_lead_m < extend ? config_.surface_lead_m : extend;
    const float lo_ext = o.extent_lo_m - (hi_leads ? extend : lead);
    const float hi_ext = o.extent_hi_m + (hi_leads ? lead : extend);
    lo = lo_ext > o.absent_lo_m ? lo_ext : (o.absent_lo_m < lo ? o.absent_lo_m : lo);
    hi = hi_ext < o.absent_hi_m ? hi_ext : (o.absent_hi_m > hi ? o.absent_hi_m : hi);
  }
  lo_m = lo;
  hi_m = hi;
}

bool WorldModel::range_on_surface(const Object& o, const dsp::DetectionList& detections) const noexcept {
  // A return without a direction (two reflectors in its cell, or a wall at an
  // angle) still has its range: something is at that range somewhere in the
  // view. On a surface's plane, at distance d along the normal, the range r
  // lies at +-sqrt(r^2 - d^2) along the plane from the vehicle's foot; where
  // that place is on the surface's segment and in view, the return may be the
  // surface's, and is taken for it.
  if (!o.used || !o.is_surface || !o.plane_known) return false;
  const Foot f = foot_on(o);
  if (!(f.d_m > 0.0F) || f.d_m > config_.occupancy_max_range_m) return false;
  float lo = 0.0F;
  float hi = 0.0F;
  surface_span(o, lo, hi);
  const float tx = -o.normal_y;
  const float ty = o.normal_x;
  const std::uint8_t n =
      detections.count <= kMaxDetections ? detections.count : static_cast<std::uint8_t>(kMaxDetections);
  for (std::uint8_t i = 0; i < n; ++i) {
    const dsp::Detection& det = detections.items[i];
    if (!std::isfinite(det.range_m) || !std::isfinite(det.bearing_rad)) continue;
    const float r = det.range_m;
    if (!det.bearing_ambiguous) {
      // (surface_range_plane) A return with its direction: on the plane, on the segment, in view.
      if (!config_.surface_range_plane) continue;
      float dsin = 0.0F;
      float dcos = 1.0F;
      repeatable::sincosf(det.bearing_rad, dsin, dcos);
      float wx = 0.0F;
      float wy = 0.0F;
      to_world(r * dcos, r * dsin, wx, wy);
      const float along = along_plane(o, wx, wy);
      if (std::fabs(to_plane(o, wx, wy)) <= kSurfacePlaneTol_m && along >= lo && along <= hi && in_view(wx, wy))
        return true;
      continue;
    }
    if (r < f.d_m - kSurfaceRangeTol_m) continue;  // nearer than the plane: not the surface's
    const float h = r > f.d_m ? std::sqrt(r * r - f.d_m * f.d_m) : 0.0F;
    for (const float s : {-h, h}) {
      const float along = f.along_m + s;
      if (along < lo || along > hi) continue;
      if (in_view(f.x_m + s * tx, f.y_m + s * ty)) return true;
    }
  }
  return false;
}

void WorldModel::range_seen(Object& o) noexcept {
  // Seen where it is, and a surface stands: no velocity to dead-reckon it with.
  o.seen_s = t_s_;
  o.vx_mps = o.vy_mps = 0.0F;
  o.vel_var_m2ps2 = 0.0F;
  if (!config_.surface_range_seen) return;
  // (surface_range_seen) The range measured the vehicle's distance to the plane: the drift
  // since the last sighting is observed, and the object's sigma is a return's, not a
  // coasting track's.
  o.odo_seen_m = odo_m_;
  o.drift_var_m2 = 0.0F;
  const float v2 = config_.point_sigma_m * config_.point_sigma_m;
  if (o.cov_m2[0][0] > v2 || o.cov_m2[1][1] > v2) {
    o.cov_m2[0][0] = o.cov_m2[1][1] = v2;
    o.cov_m2[0][1] = o.cov_m2[1][0] = 0.0F;
  }
}

void WorldModel::fill_surfaces() noexcept {
  // Each surface (seen this frame, or remembered with surface_extend_m): the
  // segment of its plane the specular points covered, kSurfaceMargin_m beyond
  // at each end, or surface_extend_m beyond up to the ends found, one point
  // per sector it crosses (the nearest of the sector's, as a return would be).
  const float extend = config_.surface_extend_m;
  for (const Object& o : objects_) {
    if (!o.used || !o.is_surface || !(o.measured_now || extend > 0.0F)) continue;
    const float cx = o.normal_x * o.plane_m;
    const float cy = o.normal_y * o.plane_m;
    const float tx = -o.normal_y;
    const float ty = o.normal_x;
    float lo = 0.0F;
    float hi = 0.0F;
    surface_span(o, lo, hi);
    const float ax = cx + lo * tx;
    const float ay = cy + lo * ty;
    const float bx = cx + hi * tx;
    const float by = cy + hi * ty;
    const auto range = [&](float x, float y) { return std::sqrt((x - px_) * (x - px_) + (y - py_) * (y - py_)); };
    if (range(ax, ay) > config_.occupancy_max_range_m && range(bx, by) > config_.occupancy_max_range_m) continue;
    for (Sector& sec : sectors_) sec.surface_end = sec.surface_end && sec.surface_id != o.id;
    const std::size_t ka = sector_of(ax, ay);
    const std::size_t kb = sector_of(bx, by);
    add_return(ax, ay, ka, range(ax, ay), false, o.id);
    add_return(bx, by, kb, range(bx, by), false, o.id);
    fill_between(ax, ay, bx, by, o.id);
    for (const std::size_t k : {ka, kb}) {
      sectors_[k].surface_end = sectors_[k].surface_end || (sectors_[k].surface && sectors_[k].surface_id == o.id);
    }
  }
  // With the extension every surface is filled each frame: a surface's point
  // not filled again lies beyond an end found since, and goes; or its surface
  // is forgotten or no longer one: without surface_keep it goes too, with it
  // the points at its segment's ends stay ordinary static points (the wall's
  // ends are still there; the points between them went too: kept, the
  // vehicle went round more and met the side walls abeam it never saw,
  // room seed 1 collisions 19 -> 30 in 100 trials); with
  // surface_points_outlive all of them stay, and age from here.
  if (extend > 0.0F) {
    for (Sector& sec : sectors_) {
      if (!sec.used || !sec.surface || sec.seen_s >= t_s_) continue;
      bool alive = false;
      for (const Object& o : objects_) alive = alive || (o.used && o.is_surface && o.id == sec.surface_id);
      if (!alive && (config_.surface_points_outlive || (config_.surface_keep && sec.surface_end))) {
        sec.surface = false;
        sec.surface_id = 0;
        sec.surface_end = false;
      } else {
        sec = {};
      }
    }
  }
}

void WorldModel::update_occupancy(const dsp::DetectionList& detections, const WorldInput& in) noexcept {
  // Re-bin the points kept: the vehicle moved, a point's bearing changed.
  // The nearer point wins a sector (the planner needs the nearest in each direction).
  Sector moved[kWorldSectors]{};
  for (const Sector& s : sectors_) {
    if (!s.used) continue;
    const std::size_t k = sector_of(s.x_m, s.y_m);
    if (moved[k].used) {
      Sector& m = moved[k];
      const float dx = s.x_m - m.x_m;
      const float dy = s.y_m - m.y_m;
      if (dx * dx + dy * dy <= config_.occupancy_merge_m * config_.occupancy_merge_m) {
        // One reflector seen from two sectors: one point, the better confirmed.
        Sector keep = s.hits > m.hits ? s : m;
        keep.seen_s = s.seen_s > m.seen_s ? s.seen_s : m.seen_s;
        keep.unseen_in_view_s = s.unseen_in_view_s < m.unseen_in_view_s ? s.unseen_in_view_s : m.unseen_in_view_s;
        m = keep;
        continue;
      }
      // Else the nearer, unless only the farther one is confirmed.
      const float dn = (s.x_m - px_) * (s.x_m - px_) + (s.y_m - py_) * (s.y_m - py_);
      const float dm = (m.x_m - px_) * (m.x_m - px_) + (m.y_m - py_) * (m.y_m - py_);
      const bool s_confirmed = s.hits >= config_.occupancy_min_hits;
      const bool m_confirmed = m.hits >= config_.occupancy_min_hits;
      if (s_confirmed == m_confirmed ? dn >= dm : m_confirmed) continue;
    }
    moved[k] = s;
  }
  for (std::size_t k = 0; k < kWorldSectors; ++k) sectors_[k] = moved[k];
  // Age, uncertainty, and points in view that nothing confirms any more.
  const float dt = in.dt_s;
  for (auto& s : sectors_) {
    if (!s.used) continue;
    s.drift_var_m2 += frame_drift_var_m2_;
    if (in.frame_accepted && in_view(s.x_m, s.y_m)) {
      s.unseen_in_view_s += dt;
    }
    const float sigma2 = config_.point_sigma_m * config_.point_sigma_m + s.drift_var_m2;
    // A confirmed point (a wall's few returns per frame rarely fall in the
    // same sector) waits three times longer in view than a new one.
    const float in_view_limit_s =
        s.hits >= config_.occupancy_min_hits ? 3.0F * config_.occupancy_in_view_s : config_.occupancy_in_view_s;
    if (t_s_ - s.seen_s > config_.occupancy_max_age_s || s.unseen_in_view_s > in_view_limit_s ||
        sigma2 > config_.max_sigma_m * config_.max_sigma_m) {
      s = {};
    }
  }
  // The view was observed this frame. A sector out of it (or every sector, the frame refused)
  // comes into view from here.
  for (std::size_t k = 0; k < kWorldSectors; ++k) {
    const float rel = repeatable::wrap_pi(world_sector_centre_rad(k) - psi_);
    if (in.frame_accepted && std::fabs(rel) < config_.fov_half_angle_rad) {
      observed_s_[k] = t_s_;
    } else {
      entry_x_m_[k] = px_;
      entry_y_m_[k] = py_;
    }
  }
  if (in.frame_accepted) directions_known_ = true;
  // New returns that fit a static reflector.
  const std::uint8_t n =
      detections.count <= kMaxDetections ? detections.count : static_cast<std::uint8_t>(kMaxDetections);
  float ret_x[kMaxDetections];
  float ret_y[kMaxDetections];
  float ret_range[kMaxDetections];
  std::uint8_t ret_sector[kMaxDetections];
  std::uint16_t ret_bin[kMaxDetections];
  bool ret_extent[kMaxDetections];
  std::size_t returns = 0;
  for (std::uint8_t i = 0; i < n; ++i) {
    const dsp::Detection& d = detections.items[i];
    if (!std::isfinite(d.range_m) || !std::isfinite(d.bearing_rad) || !std::isfinite(d.radial_velocity_mps)) continue;
    if (d.range_m < config_.min_range_m || d.range_m > config_.occupancy_max_range_m) continue;
    if (!(d.snr_db >= config_.occupancy_min_snr_db)) continue;
    // A range without a direction (a cell holding several bearings, the
    // reported one between them): no point (a corridor ghost otherwise).
    if (d.bearing_ambiguous) continue;
    float sb = 0.0F;
    float cb = 1.0F;
    repeatable::sincosf(d.bearing_rad, sb, cb);
    if (in.ego.valid) {
      // A static reflector recedes at minus the own velocity along the line of sight.
      const float expected = -(in.ego.vx_mps * cb + in.ego.vy_mps * sb);
      if (std::fabs(d.radial_velocity_mps - expected) > config_.occupancy_static_tol_mps) continue;
    }
    float wx = 0.0F;
    float wy = 0.0F;
    to_world(d.range_m * cb, d.range_m * sb, wx, wy);
    // A return near an object tracked this frame is that object's (a person
    // crossing the line of sight has the radial velocity of a static point).
    bool near_object = false;
    bool near_mover = false;
    for (const Object& o : objects_) {
      if (!o.used || !o.seen_now || o.is_surface) continue;
      const float dx = wx - o.x_m;
      const float dy = wy - o.y_m;
      const bool near = dx * dx + dy * dy < kObjectExclusion_m * kObjectExclusion_m;
      near_object = near_object || near;
      near_mover = near_mover || (near && !o.is_static);
    }
    if (near_object) {
      // (occupancy_object_refresh) A static object's return: what the occupancy keeps there is still there.
      if (config_.occupancy_object_refresh && !near_mover) refresh_point(wx, wy, sector_of(wx, wy));
      continue;
    }
    ret_x[returns] = wx;
    ret_y[returns] = wy;
    ret_range[returns] = d.range_m;
    ret_sector[returns] = static_cast<std::uint8_t>(sector_of(wx, wy));
    ret_bin[returns] = d.range_bin;
    ret_extent[returns] = d.extent;
    ++returns;
  }
  // Into the sectors, in the detections' order, each knowing the frame's
  // others (the end hold: a return of a point's own sector later in the list).
  const FrameReturns frame{ret_x, ret_y, ret_sector, returns};
  for (std::size_t i = 0; i < returns; ++i) {
    // Each sector's latest static return (the wrapped-phase test).
    const std::size_t kr = ret_sector[i];
    last_x_m_[kr] = ret_x[i];
    last_y_m_[kr] = ret_y[i];
    last_s_[kr] = t_s_;
    add_return(ret_x[i], ret_y[i], kr, ret_range[i], false, 0, &frame);
  }
  // An extended reflector (dsp::row_scan's extent cells, one per range cell
  // along it, and its peak) is one continuous obstacle: between the returns of
  // two neighbouring range cells of one ridge, at least one an extent cell, the
  // sectors the segment joining them crosses get the segment's point on their
  // centre ray. Without it a wall seen at an angle (its cells 0.75 m apart in
  // range, farther along the wall) would leave gaps a planner flies into.
  for (std::size_t i = 0; i < returns; ++i) {
    for (std::size_t j = i + 1U; j < returns; ++j) {
      if (!ret_extent[i] && !ret_extent[j]) continue;
      const int dbin = static_cast<int>(ret_bin[i]) - static_cast<int>(ret_bin[j]);
      if (dbin != 1 && dbin != -1) continue;
      fill_between(ret_x[i], ret_y[i], ret_x[j], ret_y[j]);
    }
  }
}

void WorldModel::fill_between(float ax, float ay, float bx, float by, std::uint16_t surface_id) noexcept {
  const bool surface = surface_id != 0U;
  const float sx = bx - ax;
  const float sy = by - ay;
  if (!surface && sx * sx + sy * sy > kMaxChainGap_m * kMaxChainGap_m) return;  // not one surface
  const std::size_t ka = sector_of(ax, ay);
  const std::size_t kb = sector_of(bx, by);
  // The shorter way round from ka to kb; the sectors strictly between.
  const std::size_t fwd = (kb + kWorldSectors - ka) % kWorldSectors;
  const bool up = fwd <= kWorldSectors / 2U;
  const std::size_t steps = up ? fwd : kWorldSectors - fwd;
  for (std::size_t s = 1; s < steps && s < kWorldSectors / 2U; ++s) {
    const std::size_t k = up ? (ka + s) % kWorldSectors : (ka + kWorldSectors - s) % kWorldSectors;
    const float ux = sector_ux_[k];
    const float uy = sector_uy_[k];
    // The ray p + r u meets a + t (b - a): r u - t s = a - p.
    const float qx = ax - px_;
    const float qy = ay - py_;
    const float det = -ux * sy + uy * sx;
    if (std::fabs(det) < 1e-6F) continue;
    const float t = (ux * qy - uy * qx) / det;
    const float r = (qx * -sy + qy * sx) / det;
    if (!(t >= 0.0F && t <= 1.0F && r > 0.0F)) continue;
    // A point of its own sector only (the segment's neighbouring points are
    // closer to each other than the merge distance near the vehicle).
    add_return(ax + t * sx, ay + t * sy, k, r, true, surface_id);
  }
}

bool WorldModel::chain_end(std::size_t k_point, std::size_t ks, std::uint8_t min_hits_beyond) const noexcept {
  const Sector& p = sectors_[k_point];
  const std::size_t kf = k_point == (ks + 1U) % kWorldSectors ? (k_point + 1U) % kWorldSectors
                                                              : (k_point + kWorldSectors - 1U) % kWorldSectors;
  const Sector& beyond = sectors_[kf];
  const float bx = beyond.x_m - p.x_m;
  const float by = beyond.y_m - p.y_m;
  return !(beyond.used && beyond.hits >= min_hits_beyond &&
           bx * bx + by * by <= kContinuation_m * kContinuation_m);  // else inside a chain
}

bool WorldModel::end_held(std::size_t k_point, std::size_t ks, const FrameReturns& frame) const noexcept {
  const Sector& p = sectors_[k_point];
  if (!chain_end(k_point, ks, 0U)) return false;
  const float merge2 = config_.occupancy_merge_m * config_.occupancy_merge_m;
  for (std::size_t j = 0; j < frame.count; ++j) {
    const float ox = frame.x_m[j] - p.x_m;
    const float oy = frame.y_m[j] - p.y_m;
    if (frame.sector[j] == k_point && ox * ox + oy * oy <= merge2) return true;
  }
  return false;
}

void WorldModel::add_return(float wx, float wy, std::size_t ks, float range_m, bool own_sector_only,
                            std::uint16_t surface_id, const FrameReturns* frame) noexcept {
  const bool surface = surface_id != 0U;
  const float merge2 = config_.occupancy_merge_m * config_.occupancy_merge_m;
  Sector& s = sectors_[ks];
  ++counters_.occupancy_points;
  // A point within merge distance, in this sector or a neighbour (a
  // reflector near a sector boundary): refreshed.
  Sector* same = point_near(wx, wy, ks, own_sector_only ? 1U : 3U, 0U);
  // With occupancy_end_keep_hits a neighbouring sector's chain end that its own returns placed
  // over several frames (the sector beyond holding no confirmed point: a stray there is no
  // continuation) is neither moved nor refreshed: the return is its own sector's (a one-frame
  // stray starts a point that is never confirmed; a wall's next part, its own sector's point).
  if (same != nullptr && same != &s && config_.occupancy_end_keep_hits > 0U &&
      same->own_hits >= config_.occupancy_end_keep_hits &&
      chain_end(static_cast<std::size_t>(same - sectors_), ks, config_.occupancy_min_hits)) {
    same = nullptr;
  }
  if (same != nullptr) {
    // A surface's point stays on its sector's centre ray (pulled toward a
    // return in the next sector, it would leave its own and merge there);
    // with occupancy_own_sector_pull only the own sector's returns move a point;
    // with occupancy_end_hold not a chain's end point that has returns of its own.
    const bool held = same != &s && config_.occupancy_end_hold && frame != nullptr &&
                      end_held(static_cast<std::size_t>(same - sectors_), ks, *frame);
    if ((!same->surface || surface) && (same == &s || !config_.occupancy_own_sector_pull) && !held) {
      same->x_m += 0.3F * (wx - same->x_m);
      same->y_m += 0.3F * (wy - same->y_m);
    }
    if (surface && (own_sector_only || config_.surface_extend_m > 0.0F)) {
      same->surface = true;
      same->surface_id = surface_id;
    }
    if (same->hits < 255U) ++same->hits;
    if (same == &s && same->own_hits < 255U) ++same->own_hits;
    if (surface && same->hits < config_.occupancy_min_hits) same->hits = config_.occupancy_min_hits;
    same->seen_s = t_s_;
    same->drift_var_m2 = 0.0F;
    same->unseen_in_view_s = 0.0F;
    return;
  }
  if (s.used) {
    const float dn = (wx - px_) * (wx - px_) + (wy - py_) * (wy - py_);
    const float dm = (s.x_m - px_) * (s.x_m - px_) + (s.y_m - py_) * (s.y_m - py_);
    if (dn >= dm) {
      // Farther than what the sector holds; at about its range, the same
      // structure (a wall's other part): the point is still there.
      if (std::sqrt(dn) - std::sqrt(dm) < config_.occupancy_merge_m) s.unseen_in_view_s = 0.0F;
      return;
    }
  }
  // New points only from far enough: the floor's return under the vehicle
  // (about its height in range) fits no horizontal static point but comes
  // close; nearer, a point is only refreshed (what is close was seen first
  // from farther).
  // Nearer, a return continuing a confirmed point of a neighbouring sector
  // (a wall approached) starts one too; and so does one from at least
  // occupancy_new_view_min_range_m in a sector that came into view where the
  // return was already that near (after a turn: a wall turned toward close by
  // was never in view from farther).
  if (range_m < config_.occupancy_min_new_range_m && !surface) {
    const float ex = wx - entry_x_m_[ks];
    const float ey = wy - entry_y_m_[ks];
    bool continues = range_m >= config_.occupancy_new_view_min_range_m &&
                     ex * ex + ey * ey < config_.occupancy_min_new_range_m * config_.occupancy_min_new_range_m &&
                     !wrap_ghost(wx, wy, range_m);
    for (const std::size_t j : {(ks + 1U) % kWorldSectors, (ks + kWorldSectors - 1U) % kWorldSectors}) {
      const Sector& n2 = sectors_[j];
      const float dx = wx - n2.x_m;
      const float dy = wy - n2.y_m;
      continues = continues || (n2.used && n2.hits >= config_.occupancy_min_hits &&
                                dx * dx + dy * dy < kContinuation_m * kContinuation_m);
    }
    if (!continues) return;
  }
  if (s.used && s.hits >= config_.occupancy_min_hits) {
    // A nearer return than a confirmed point: a candidate, which replaces
    // it once confirmed itself (one return of clutter erases nothing).
    const float dx = wx - s.cand_x_m;
    const float dy = wy - s.cand_y_m;
    if (s.cand_hits > 0U && dx * dx + dy * dy <= merge2) {
      ++s.cand_hits;
    } else {
      s.cand_x_m = wx;
      s.cand_y_m = wy;
      s.cand_hits = 1;
    }
    if (s.cand_hits >= config_.occupancy_min_hits) {
      s = {s.cand_x_m, s.cand_y_m, t_s_, 0.0F, 0.0F, s.cand_hits, true};
      s.own_hits = s.hits;
    }
    return;
  }
  // A surface's point comes from a confirmed track decided a surface: no
  // clutter to wait out (its points change sectors every few frames close by).
  s = {wx, wy, t_s_, 0.0F, 0.0F, surface ? config_.occupancy_min_hits : std::uint8_t{1}, true};
  s.own_hits = 1;
  s.surface = surface && (own_sector_only || config_.surface_extend_m > 0.0F);
  s.surface_id = s.surface ? surface_id : std::uint16_t{0};
}

WorldModel::Sector* WorldModel::point_near(float wx, float wy, std::size_t ks, std::size_t reach,
                                           std::uint8_t min_hits) noexcept {
  const float merge2 = config_.occupancy_merge_m * config_.occupancy_merge_m;
  const std::size_t near_sectors[3] = {ks, (ks + 1U) % kWorldSectors, (ks + kWorldSectors - 1U) % kWorldSectors};
  for (std::size_t q = 0; q < reach && q < 3U; ++q) {
    Sector& c = sectors_[near_sectors[q]];
    const float dx = wx - c.x_m;
    const float dy = wy - c.y_m;
    if (c.used && c.hits >= min_hits && dx * dx + dy * dy <= merge2) return &c;
  }
  return nullptr;
}

void WorldModel::refresh_point(float wx, float wy, std::size_t ks) noexcept {
  Sector* c = point_near(wx, wy, ks, 3U, config_.occupancy_min_hits);
  if (c == nullptr) return;
  c->seen_s = t_s_;
  c->drift_var_m2 = 0.0F;
  c->unseen_in_view_s = 0.0F;
}

bool WorldModel::wrap_ghost(float wx, float wy, float range_m) const noexcept {
  float bx = 0.0F;
  float by = 0.0F;
  to_body(wx, wy, bx, by);
  const float b = repeatable::atan2f(by, bx);
  if (std::fabs(b) > config_.occupancy_new_view_max_bearing_rad) return true;  // the view's edge: wrapped often
  const float edge = kWrapCheckBearing_rad;
  if (std::fabs(b) <= edge) return false;
  // Beyond it, the phase of a reflector at the other edge may have wrapped
  // round: a confirmed point, or a static return of the last kWrapMemory_s (a
  // wall's near part is seldom a point), at about this range past the other side's edge.
  for (const Sector& c : sectors_) {
    if (c.used && c.hits >= config_.occupancy_min_hits && wraps_to(c.x_m, c.y_m, b, range_m)) return true;
  }
  for (std::size_t k = 0; k < kWorldSectors; ++k) {
    if (t_s_ - last_s_[k] <= kWrapMemory_s && wraps_to(last_x_m_[k], last_y_m_[k], b, range_m)) return true;
  }
  return false;
}

bool WorldModel::wraps_to(float wx, float wy, float bearing_rad, float range_m) const noexcept {
  const float edge = kWrapCheckBearing_rad;
  float cx = 0.0F;
  float cy = 0.0F;
  to_body(wx, wy, cx, cy);
  const float cb = repeatable::atan2f(cy, cx);
  const float cr = std::sqrt(cx * cx + cy * cy);
  return ((cb > edge && bearing_rad < -edge) || (cb < -edge && bearing_rad > edge)) &&
         std::fabs(cr - range_m) < kWrapRange_m;
}

void WorldModel::keep_point(float wx, float wy) noexcept {
  Sector& s = sectors_[sector_of(wx, wy)];
  if (s.used) {
    const float dn = (wx - px_) * (wx - px_) + (wy - py_) * (wy - py_);
    const float dm = (s.x_m - px_) * (s.x_m - px_) + (s.y_m - py_) * (s.y_m - py_);
    if (dm <= dn && s.hits >= config_.occupancy_min_hits) return;  // a nearer confirmed point: the planner's nearest
  }
  s = {wx, wy, t_s_, 0.0F, 0.0F, config_.occupancy_min_hits, true};
  ++counters_.anchors_kept;
}

void WorldModel::update_blind(const WorldInput& in) noexcept {
  // Every sector gains this frame's displacement along its centre direction;
  // one in view this frame (as observed_age_s counts it) starts again from 0.
  // A refused frame observed nothing.
  for (std::size_t k = 0; k < kWorldSectors; ++k) {
    blind_m_[k] += step_wx_m_ * sector_ux_[k] + step_wy_m_ * sector_uy_[k];
    if (in.frame_accepted && observed_s_[k] == t_s_) blind_m_[k] = 0.0F;
  }
}

void WorldModel::update_free(const dsp::DetectionList& detections, const WorldInput& in) noexcept {
  // What every sector held before this frame's look: shrunk by the distance
  // flown (seen from elsewhere, the free range along a direction is at
  // least this much shorter), and never past what the model keeps there
  // (a point, an object): behind an obstacle nothing was seen.
  float look_m[kWorldSectors];
  bool looked[kWorldSectors];
  for (std::size_t k = 0; k < kWorldSectors; ++k) {
    const float f = free_m_[k] - step_m_;
    free_m_[k] = f > 0.0F ? f : 0.0F;
    // Looked through this frame: the sector's centre well inside the view.
    const float rel = repeatable::wrap_pi(world_sector_centre_rad(k) - psi_);
    looked[k] = in.frame_accepted && std::fabs(rel) < config_.fov_half_angle_rad - kViewMargin_rad;
    look_m[k] = config_.free_max_range_m;
  }
  const auto cap = [&](std::size_t k, float r_m) {
    if (r_m < look_m[k]) look_m[k] = r_m > 0.0F ? r_m : 0.0F;
    if (r_m < free_m_[k]) free_m_[k] = r_m > 0.0F ? r_m : 0.0F;
  };
  for (std::size_t k = 0; k < kWorldSectors; ++k) {
    const Sector& sec = sectors_[k];
    if (!sec.used) continue;
    const float dx = sec.x_m - px_;
    const float dy = sec.y_m - py_;
    cap(k, std::sqrt(dx * dx + dy * dy) - config_.point_sigma_m);  // binned in its sector this frame
  }
  for (const Object& o : objects_) {
    if (!o.used) continue;
    const float wx = o.is_static && !o.is_surface ? o.anchor_x_m : o.x_m;
    const float wy = o.is_static && !o.is_surface ? o.anchor_y_m : o.y_m;
    const float dx = wx - px_;
    const float dy = wy - py_;
    const float r = std::sqrt(dx * dx + dy * dy);
    // Its body (a pole's, a person's, about 0.25 m) reaches into the neighbours close by.
    const std::size_t k = sector_of(wx, wy);
    cap(k, r - kObjectExclusion_m);
    if (r < 3.0F) {
      cap((k + 1U) % kWorldSectors, r - kObjectExclusion_m);
      cap((k + kWorldSectors - 1U) % kWorldSectors, r - kObjectExclusion_m);
    }
  }
  if (in.frame_accepted) {
    // Every return of this frame: its sector is not empty beyond it; a range
    // without a direction (bearing_ambiguous) caps every sector looked through.
    const std::uint8_t n =
        detections.count <= kMaxDetections ? detections.count : static_cast<std::uint8_t>(kMaxDetections);
    for (std::uint8_t i = 0; i < n; ++i) {
      const dsp::Detection& d = detections.items[i];
      if (!std::isfinite(d.range_m) || !std::isfinite(d.bearing_rad)) continue;
      if (d.bearing_ambiguous) {
        for (std::size_t k = 0; k < kWorldSectors; ++k) {
          if (looked[k]) cap(k, d.range_m);
        }
        continue;
      }
      // Its world bearing: the heading plus its bearing (from the vehicle, no atan2 needed).
      cap(world_sector_of_rad(psi_ + d.bearing_rad), d.range_m);
    }
  }
  for (std::size_t k = 0; k < kWorldSectors; ++k) {
    if (!looked[k]) continue;
    free_m_[k] = look_m[k];
    free_s_[k] = t_s_;
  }
}

void WorldModel::write_view(WorldView& out) const noexcept {
  out.count = 0;
  out.heading_rad = psi_;
  out.directions_known = directions_known_;
  for (std::size_t k = 0; k < kWorldSectors; ++k) {
    out.observed_age_s[k] = t_s_ - observed_s_[k];
    out.free_range_m[k] = free_m_[k];
    out.free_age_s[k] = t_s_ - free_s_[k];
    out.blind_m[k] = blind_m_[k];
  }
  out.near_obstacle = near_s_ >= 0.0F && t_s_ - near_s_ <= config_.near_hold_s;
  out.near_range_m = near_range_m_;
  const float c = cos_psi_;
  const float s = sin_psi_;
  for (const Object& o : objects_) {
    if (!o.used || out.count >= kMaxWorldObstacles) continue;
    WorldObstacle& w = out.items[out.count++];
    const float since_m = odo_m_ - o.odo_seen_m;
    const float grow = o.drift_var_m2 + (config_.drift_per_m * since_m) * (config_.drift_per_m * since_m);
    // A surface's specular point: where it was last seen, static (it slides
    // with the vehicle, it is not a mover to pass behind or in front of).
    const bool at_anchor = o.is_static && !o.is_surface;
    float wx = at_anchor ? o.anchor_x_m : o.x_m;
    float wy = at_anchor ? o.anchor_y_m : o.y_m;
    if (config_.surface_keep && o.is_surface && o.plane_known) {
      // On its plane, within the stretch its specular points covered: a
      // track slid on past the wall's end leaves the surface at that end.
      float along = along_plane(o, wx, wy);
      const float lo = o.extent_lo_m - kSurfaceMargin_m;
      const float hi = o.extent_hi_m + kSurfaceMargin_m;
      along = along < lo ? lo : (along > hi ? hi : along);
      wx = o.normal_x * o.plane_m - o.normal_y * along;
      wy = o.normal_y * o.plane_m + o.normal_x * along;
    }
    float vel_var_pos = 0.0F;
    if (!o.is_static && !o.is_surface) {
      const float unseen_s = t_s_ - o.seen_s;
      wx += o.vx_mps * unseen_s;
      wy += o.vy_mps * unseen_s;
      vel_var_pos = o.vel_var_m2ps2 * unseen_s * unseen_s;
    }
    to_body(wx, wy, w.x_m, w.y_m);
    // R^T C R, plus the isotropic growth.
    // A static object: the anchor's variance (many measurements), at least the static test's floor.
    const float floor2 = config_.static_floor_m * config_.static_floor_m;
    const float anchor_var = kAnchorRefVar_m2 / o.anchor_n > floor2 ? kAnchorRefVar_m2 / o.anchor_n : floor2;
    const float a = at_anchor ? anchor_var : o.cov_m2[0][0];
    const float b = at_anchor ? 0.0F : o.cov_m2[0][1];
    const float d = at_anchor ? anchor_var : o.cov_m2[1][1];
    const float g = grow + vel_var_pos;
    w.pos_cov_m2[0][0] = c * c * a + 2.0F * c * s * b + s * s * d + g;
    w.pos_cov_m2[0][1] = w.pos_cov_m2[1][0] = -c * s * a + (c * c - s * s) * b + c * s * d;
    w.pos_cov_m2[1][1] = s * s * a - 2.0F * c * s * b + c * c * d + g;
    if (o.is_static || o.is_surface) {
      w.vx_mps = w.vy_mps = 0.0F;
    } else {
      w.vx_mps = c * o.vx_mps + s * o.vy_mps;
      w.vy_mps = -s * o.vx_mps + c * o.vy_mps;
    }
    w.radius_m = 0.0F;
    w.id = o.id;
    w.kind = WorldObstacleKind::kObject;
    w.is_static = o.is_static || o.is_surface;
    w.in_view = o.seen_now;
    w.surface = o.is_surface;
  }
  for (std::size_t k = 0; k < kWorldSectors; ++k) {
    const Sector& sec = sectors_[k];
    if (!sec.used || sec.hits < config_.occupancy_min_hits || out.count >= kMaxWorldObstacles) continue;
    WorldObstacle& w = out.items[out.count++];
    to_body(sec.x_m, sec.y_m, w.x_m, w.y_m);
    const float var = config_.point_sigma_m * config_.point_sigma_m + sec.drift_var_m2;
    w.pos_cov_m2[0][0] = w.pos_cov_m2[1][1] = var;
    w.pos_cov_m2[0][1] = w.pos_cov_m2[1][0] = 0.0F;
    w.vx_mps = w.vy_mps = 0.0F;
    w.radius_m = 0.05F;
    w.id = static_cast<std::uint16_t>(kWorldPointIdBase + k);
    w.kind = WorldObstacleKind::kPoint;
    w.is_static = true;
    w.in_view = sec.unseen_in_view_s == 0.0F && sec.seen_s == t_s_;
    w.surface = sec.surface;
  }
}

WorldModelStatus WorldModel::process(const TrackList& tracks, const dsp::DetectionList& detections,
                                     const WorldInput& in, WorldView& out) noexcept {
  out.count = 0;
  out.timestamp_us = tracks.timestamp_us;
  out.near_obstacle = false;
  out.directions_known = false;
  if (!initialised_) return WorldModelStatus::kNotInitialised;
  ++counters_.frames;
  const bool ego_ok = !in.ego.valid || (finite2(in.ego.vx_mps, in.ego.vy_mps) && std::isfinite(in.ego.yaw_rate_rps) &&
                                        std::isfinite(in.ego.velocity_sigma_mps));
  if (!ego_ok || !std::isfinite(in.ego.yaw_rate_rps) || !(in.dt_s > 0.0F && in.dt_s <= 1.0F) ||
      !std::isfinite(in.near_range_m)) {
    ++counters_.invalid_input;
    reset();
    return WorldModelStatus::kInvalidInput;
  }
  dead_reckon(in);
  update_objects(tracks, detections);
  // Objects not updated: their uncertainty grows; forgotten past the bounds
  // or when in full view with no track for in_view_grace_s.
  for (auto& o : objects_) {
    if (!o.used || o.seen_now) continue;
    o.drift_var_m2 += frame_drift_var_m2_;
    // (surface_range_keep) A surface whose range a return without a direction gives: seen.
    const bool range_kept = config_.surface_range_keep && in.frame_accepted && range_on_surface(o, detections);
    if (range_kept) range_seen(o);
    const float since_m = odo_m_ - o.odo_seen_m;
    const float unseen_s = t_s_ - o.seen_s;
    // A surface (surface_keep) stays where it was last seen, as a static object would.
    const bool surface = config_.surface_keep && o.is_surface;
    // (static_forget_anchor) A static object is reported at its anchor with the
    // anchor's variance (write_view), not with its last sighting's: a track's
    // covariance grows as it coasts out of the view, and a pole seen for
    // seconds was forgotten the frame its track ended.
    const float floor2 = config_.static_floor_m * config_.static_floor_m;
    const float anchor_var = kAnchorRefVar_m2 / o.anchor_n > floor2 ? kAnchorRefVar_m2 / o.anchor_n : floor2;
    const float seen_var = config_.static_forget_anchor && o.is_static && !o.is_surface
                               ? anchor_var
                               : 0.5F * (o.cov_m2[0][0] + o.cov_m2[1][1]);
    const float var = seen_var + o.drift_var_m2 + (config_.drift_per_m * since_m) * (config_.drift_per_m * since_m) +
                      (o.is_static || surface ? 0.0F : o.vel_var_m2ps2 * unseen_s * unseen_s);
    const bool at_anchor = o.is_static && !surface;
    float wx = at_anchor ? o.anchor_x_m : o.x_m + (surface ? 0.0F : o.vx_mps * unseen_s);
    float wy = at_anchor ? o.anchor_y_m : o.y_m + (surface ? 0.0F : o.vy_mps * unseen_s);
    // A surface's last specular point is no return to expect seen obliquely
    // (its end passed): only while the vehicle's foot is on its extent.
    if (range_kept) {
      o.unseen_in_view_s = 0.0F;
    } else if (in.frame_accepted && return_expected(o, wx, wy)) {
      o.unseen_in_view_s += in.dt_s;
    }
    if (unseen_s > config_.max_age_s || var > config_.max_sigma_m * config_.max_sigma_m) {
      ++counters_.objects_forgotten;
      o = {};
    } else if (o.unseen_in_view_s > config_.in_view_grace_s) {
      ++counters_.objects_gone;
      o = {};
    }
  }
  update_occupancy(detections, in);
  update_blind(in);
  update_surface_ends(detections, in);
  fill_surfaces();
  update_free(detections, in);
  if (in.near_obstacle) {
    ++counters_.near_frames;
    near_s_ = t_s_;
    near_range_m_ = in.near_range_m > config_.min_range_m ? in.near_range_m : config_.min_range_m;
  }
  write_view(out);
  return WorldModelStatus::kOk;
}

}  // namespace radavoid::tracking
