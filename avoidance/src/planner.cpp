#include "avoidance/planner.hpp"

#include <cmath>

#include "avoidance/planner_keys.hpp"
#include "avoidance/swept_disc_check.hpp"
#include "common/physics.hpp"
#include "common/portable_math.hpp"

namespace radavoid::avoidance {
namespace {

// Inserts obstacle index `i` with `key` into the first `n` entries of
// `keys` / `order`, kept ascending by key (n grows by one; the caller's
// arrays hold kMaxPlannerObstacles, one entry per obstacle at most).
void insert_by_key(float* keys, std::uint8_t* order, std::size_t& n, float key, std::uint8_t i) noexcept {
  std::size_t j = n++;
  for (; j > 0 && keys[j - 1] > key; --j) {
    keys[j] = keys[j - 1];
    order[j] = order[j - 1];
  }
  keys[j] = key;
  order[j] = i;
}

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

/// avoid_growth_pass: two points are on opposite sides of the vehicle when
/// the cosine of the angle between their directions is below this (120 deg).
constexpr float kGrowthOpposite = -0.5F;
// avoid_passage_open (Planner::prepare_passage): an opening's least width
// between its two points' ungrown discs, their greatest distance, and the
// reach beside either point within which the discs are cut.
constexpr float kPassageMinOpen_m = 0.1F;
constexpr float kPassageMaxSpan_m = 2.2F;
constexpr float kPassageBeside_m = 1.5F;
// An opening's middle direction seen empty at least this beyond its line.
constexpr float kPassageBeyond_m = 0.3F;
// Outward push of the cone legs, so a projected velocity really tests clear.
constexpr float kLegPushFactor = 1.002F;
constexpr float kLegPush_m = 0.002F;
// Anisotropy (k * (sigma_max - sigma_min)) below which the circle is exact enough.
constexpr float kAnisotropy_m = 0.02F;
// Side tie-break for a geometry that gives no reason to choose (symmetric head-on).
constexpr float kPreferenceCost = 1e-4F;
// |cross| below which a candidate passes "through the middle" (no side).
constexpr float kSideDeadband = 1e-4F;
// |cross(desired, chosen)| below which the manoeuvre has no side, m^2/s^2.
constexpr float kTurnDeadband = 0.02F;
// An obstacle faster than this over ground is a mover (passed behind).
constexpr float kMoverSpeed_mps = 0.3F;
// A mover's front discs (avoid_mover_headway_s) stop this short of the
// vehicle's position; a path ahead shorter than kFrontMinExtent_m adds none.
constexpr float kFrontClear_m = 0.1F;
constexpr float kFrontMinExtent_m = 0.1F;
constexpr float kFrontAlongCos = 0.7071F;  // 45 degrees
// Gaps between neighbouring sector points up to this are filled.
constexpr float kMaxGapFill_m = 1.0F;
// A sector point this far outside an object's radius is that object.
constexpr float kPointMergeMargin_m = 0.15F;
// The way round (world path): free distance counted at most this far (the
// occupancy reaches 5 m); the shortest look-ahead; the offset a switch of
// side must gain.
constexpr float kGuideCap_m = 4.0F;
// Near-range evidence without a range: the radar's shortest (the world model's min_range_m).
constexpr float kNearDefaultRange_m = 0.5F;
// An obstacle whose surface is within this of the near range explains the evidence.
constexpr float kNearExplained_m = 0.3F;
constexpr float kGuideMinLook_m = 1.0F;
constexpr float kGuideStep_rad = 7.5F * kPi / 180.0F;
constexpr float kGuideSwitchCost_m = 1.2F;
// The way round's side memory key of the occupancy's points (one structure).
constexpr std::uint16_t kGuidePointsKey = 0xFFFFU;
// The occupancy points' ids: this plus their sector (tracking::WorldView).
constexpr std::uint16_t kPointKey = tracking::kWorldPointIdBase;
// The fills' ids: this plus the first point's sector.
constexpr std::uint16_t kFillKey = 0xC000U;
// The gap guide (world path): an opening is a gap between two static
// obstacles neighbouring in bearing, wider than the fill closes, or the open
// side of the first or last one (a wall's end) or of one whose neighbour is
// farther round than kGapOpenAngle_rad. The passage: from the vehicle to a
// point kGapApproach_m before the opening's centre (along its normal), then
// to kGapBeyond_m past it. Every static obstacle must stay its body +
// vehicle + margin from it (or no nearer than it already is); their grown
// discs are shrunk to kGapCorridor_m short of it. A followed opening
// matched within kGapMatch_m of its predicted centre is preferred by
// kGapSwitchCost_m of detour; it is let go kGapPassed_m past its line.
constexpr float kGapOpenAngle_rad = 60.0F * kPi / 180.0F;
constexpr float kGapApproach_m = 0.5F;
constexpr float kGapBeyond_m = 0.6F;
constexpr float kGapCorridor_m = 0.05F;
constexpr float kGapMatch_m = 0.5F;
constexpr float kGapSwitchCost_m = 1.0F;
constexpr float kGapPassed_m = 0.3F;
// A wall end's passage point: this much beyond the last obstacle's grown disc.
constexpr float kGapEndExtra_m = 0.1F;
// Extra width a gap between two occupancy points must have.
constexpr float kPointGapExtra_m = 0.2F;
// Closest approach allowed whatever the vehicle's position: body + vehicle + this.
constexpr float kGapMinClear_m = 0.05F;

// The wall follow (avoid_wall_follow, part "wallend"). A wall: this many
// occupancy points (not fills) within kFollowWallReach_m of the
// obstacle blocking the desired direction, on a line (is_wall). The follow starts once the wall's grown
// disc is within kFollowStart_m along the desired direction, keeps the
// face's grown disc kFollowStandoff_m away (closing or opening at
// kFollowStandoffGain_per_s per metre off, at most kFollowStandoffSpeed_mps),
// chooses the side whose seen end is kFollowEndMargin_m nearer the desired
// line, and ends a leg where the face's way on turns toward the side
// followed by more than asin(kFollowCornerSin) (a corner). Not a wall: points
// with a gap along their line the vehicle could pass (two poles), nor a
// surface's segment whose specular point is off the foot of the
// perpendicular from the vehicle (Planner::continuous, specular_at_foot).
constexpr std::size_t kFollowWallPoints = 4;
constexpr float kFollowWallReach_m = 1.2F;
constexpr float kFollowWallThick_m = 0.1F;
constexpr float kFollowWallLong_m = 0.25F;
constexpr float kFollowWallAlongCos = 0.7071F;
// A wall's specular point (Planner::specular_at_foot): within this of the
// foot of the perpendicular along the line, and of the line across it.
constexpr float kFollowSpecularFoot_m = 0.3F;
constexpr float kFollowSpecularOff_m = 0.3F;
constexpr float kFollowStart_m = 0.8F;
constexpr float kFollowStandoff_m = 0.1F;
constexpr float kFollowStandoffGain_per_s = 1.0F;
constexpr float kFollowStandoffSpeed_mps = 0.3F;
// Opening the standoff: at most this (the velocity obstacles keep the disc).
constexpr float kFollowBackSpeed_mps = 0.1F;
constexpr float kFollowEndMargin_m = 0.3F;
constexpr float kFollowCornerSin = 0.866F;
// Slower than this for kFollowStuck_s in front of a static obstacle: followed as a wall.
constexpr float kFollowStuckSpeed_mps = 0.1F;
constexpr float kFollowStuck_s = 2.0F;
// avoid_wall_follow_blind: a leg ends when the blind travel's stopping rule
// leaves less than this speed along the way it follows.
constexpr float kFollowBlindEnd_mps = 0.05F;
// ... and with avoid_blind_abeam_m when less than this share of its speed.
constexpr float kFollowAbeamEndShare = 0.5F;
// avoid_blind_escape: leaving a grown disc the vehicle is inside, toward a
// blind-spent sector, at most this fast (or the escape's least speed if higher).
constexpr float kBlindEscape_mps = 0.2F;
// ... and no farther than this past avoid_blind_travel_m toward the escape's
// sector (a disc that moves with the vehicle, a track drifting along, is not
// left: in room the escape ran into the outer walls).
constexpr float kBlindEscapeExtra_m = 0.2F;
// avoid_blind_near_m: "on that side" is within this angle of the binding
// sector's direction (cosine; 60 degrees: the sector and a sector's width
// either side beyond the 90 degrees abeam, not what lies ahead).
constexpr float kBlindNearCos = 0.5F;

// The look toward the travel (avoid_look_travel, part "lookfirst"): it
// starts for a velocity toward an unobserved direction held at
// unobserved_speed_mps (at least kLookTravelCapShare of it) and turns the
// nose until the travel is kLookTravelKeep_rad off it (the view's half
// angle is 65 degrees, its sectors 10 degrees wide: well inside); it is held
// while the travel is faster than kLookTravelHold_mps and more than
// kLookTravelEnd_rad off the nose, at most 90 degrees of turn per request.
constexpr float kLookTravelCapShare = 0.9F;
constexpr float kLookTravelKeep_rad = 35.0F * kPi / 180.0F;
constexpr float kLookTravelEnd_rad = 20.0F * kPi / 180.0F;
constexpr float kLookTravelHold_mps = 0.15F;
// With the look toward the travel, a direction more than this off the nose
// counts as unobserved (the view's edge); cos of 45 degrees.
constexpr float kLookSeenCos = 0.7071F;
// No look toward the travel starts while a mover is nearer than this.
constexpr float kLookTravelMoverRange_m = 4.0F;

// The largest speed limit a desired velocity can raise the step's to (the
// ceiling of max_speed_mps and of the mission's cruise_speed_mps).
constexpr float kSpeedCeiling_mps = 20.0F;
// A desired velocity faster than max_speed_mps keeps its speed only while it
// passes every obstacle's grown disc by this much more within the horizon
// (a wall's jamb seen late, a pole's position off by its sigma): near
// obstacles the speed stays at max_speed_mps.
constexpr float kRaisedSpeedClear_m = 0.5F;

// Distance from point p to the segment [a, b].
float segment_distance_m(Vec2 p, Vec2 a, Vec2 b) noexcept {
  const Vec2 ab = b - a;
  const float l2 = dot(ab, ab);
  float t = l2 > 0.0F ? dot(p - a, ab) / l2 : 0.0F;
  t = t < 0.0F ? 0.0F : (t > 1.0F ? 1.0F : t);
  return norm(p - (a + t * ab));
}

// The turn between the body and the world frame at the vehicle's heading
// (world = R(heading) body), its sine and cosine taken once (the gap guide's
// and the wall follow's remembered world-frame places).
struct HeadingTurn {
  float sh = 0.0F;
  float ch = 1.0F;
  explicit HeadingTurn(float heading_rad) noexcept { repeatable::sincosf(heading_rad, sh, ch); }
  [[nodiscard]] Vec2 to_world(Vec2 b) const noexcept { return Vec2{ch * b.x - sh * b.y, sh * b.x + ch * b.y}; }
  [[nodiscard]] Vec2 to_body(Vec2 w) const noexcept { return Vec2{ch * w.x + sh * w.y, -sh * w.x + ch * w.y}; }
};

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
  blind_in_view_cos_ = 1.0F;  // off
  if (c.blind_in_view_deg > 0.0F) {
    float sin_v = 0.0F;
    repeatable::sincosf(c.blind_in_view_deg * (kPi / 180.0F), sin_v, blind_in_view_cos_);
  }
  // The way round's fan: 0, then +-1, +-2 ... steps (left first).
  for (std::size_t k = 0; k < kPlannerGuideDirections; ++k) {
    const float steps = static_cast<float>((k + 1U) / 2U);
    const float a = (k % 2U == 1U ? 1.0F : -1.0F) * steps * kGuideStep_rad;
    float sin_a = 0.0F;
    float cos_a = 1.0F;
    repeatable::sincosf(a, sin_a, cos_a);
    guide_dirs_[k] = {cos_a, sin_a};
  }
  counters_ = {};
  reset();
  initialised_ = true;
  return PlannerStatus::kOk;
}

void Planner::reset() noexcept {
  for (auto& s : sides_) s = {};
  turn_side_ = 0;
  turn_idle_steps_ = 0;
  guide_side_ = 0;
  guide_idle_steps_ = 0;
  guide_key_ = 0;
  gap_active_ = false;
  follow_side_ = 0;
  follow_leg_ = 0;
  follow_idle_steps_ = 0;
  follow_stuck_s_ = 0.0F;
  travel_look_ = false;
  sidestep_ = {};
  obstacle_count_ = 0;
  last_valid_ = false;
}

Vec2 Planner::clamp_speed(Vec2 v) const noexcept {
  const float s = norm(v);
  return s > speed_limit_mps_ ? (speed_limit_mps_ / s) * v : v;
}

void Planner::set_speed_limit(Vec2 desired_mps) noexcept {
  // The mission's cruise speed is what the flight is measured against (the
  // straight flight's time): a cap below it would make every flight late.
  // Bounded by the keys' ceiling (max_speed_mps and cruise_speed_mps alike).
  const float s = norm(desired_mps);
  speed_limit_mps_ = config_.follow_cruise && s > config_.max_speed_mps
                         ? (s < kSpeedCeiling_mps ? s : kSpeedCeiling_mps)
                         : config_.max_speed_mps;
}

Vec2 Planner::limit_raised_speed(Vec2 desired) const noexcept {
  // The step's limit above max_speed_mps (a cruise faster than it) holds in
  // free space only: a desired velocity that comes within
  // kRaisedSpeedClear_m of any obstacle's grown disc inside the horizon (or
  // heads into a direction not seen lately) flies at max_speed_mps, with
  // the stopping distance of the speed the avoidance is tuned for.
  if (!(speed_limit_mps_ > config_.max_speed_mps)) return desired;
  bool clear = !unobserved(desired);
  for (std::uint8_t i = 0; i < obstacle_count_ && clear; ++i) {
    const Obstacle& o = obstacles_[i];
    clear = !(time_to_collision_s(o.pos_m, desired - o.vel_mps, o.radius_outer_m + kRaisedSpeedClear_m) <=
              config_.horizon_s);
  }
  const float s = norm(desired);
  if (clear || !(s > config_.max_speed_mps)) return desired;
  // The step's limit stays: the output slows to this at max_accel_mps2.
  return (config_.max_speed_mps / s) * desired;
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

void Planner::prepare_growth() noexcept {
  if (!config_.growth_pass) return;
  std::uint8_t in_growth[kPlannerGrowthPoints];
  std::size_t n = 0;
  for (std::uint8_t i = 0; i < obstacle_count_ && n < kPlannerGrowthPoints; ++i) {
    const Obstacle& o = obstacles_[i];
    const float d2 = dot(o.pos_m, o.pos_m);
    if (o.is_point && !o.is_front && d2 > o.radius_base_m * o.radius_base_m &&
        d2 <= o.radius_outer_m * o.radius_outer_m) {
      in_growth[n++] = i;
    }
  }
  // Opposite: the angle between their directions over 120 degrees.
  for (std::size_t a = 0; a < n; ++a) {
    Obstacle& oa = obstacles_[in_growth[a]];
    for (std::size_t b = a + 1; b < n; ++b) {
      Obstacle& ob = obstacles_[in_growth[b]];
      if (dot(oa.pos_m, ob.pos_m) < kGrowthOpposite * norm(oa.pos_m) * norm(ob.pos_m)) {
        oa.growth_pass = true;
        ob.growth_pass = true;
      }
    }
  }
}

void Planner::prepare_passage() noexcept {
  if (!(config_.passage_open > 0.0F)) return;
  // The nearest static occupancy points and fills, by distance.
  float dist_m[kPlannerPassagePoints];
  std::uint8_t nearest[kPlannerPassagePoints];
  std::size_t n = 0;
  for (std::uint8_t i = 0; i < obstacle_count_; ++i) {
    const Obstacle& o = obstacles_[i];
    if (!o.is_point || !static_body(o)) continue;
    const float d = norm(o.pos_m);
    if (n == kPlannerPassagePoints && !(d < dist_m[n - 1U])) continue;
    std::size_t j = n < kPlannerPassagePoints ? n++ : n - 1U;
    for (; j > 0U && dist_m[j - 1U] > d; --j) {
      dist_m[j] = dist_m[j - 1U];
      nearest[j] = nearest[j - 1U];
    }
    dist_m[j] = d;
    nearest[j] = i;
  }
  // The openings: two points (not fills) whose ungrown discs leave a way
  // between them that no other near point's or fill's ungrown disc closes
  // (meets the stretch of the line between them outside their two discs).
  struct Opening {
    std::uint8_t a;
    std::uint8_t b;
    float cut_a_m;  ///< a's disc at most this
    float cut_b_m;
    Vec2 u;  ///< unit, from a to b
  };
  Opening openings[kPlannerPassageOpenings];
  std::size_t n_open = 0;
  const float keep = 0.5F * (1.0F - config_.passage_open);
  for (std::size_t ka = 0; ka < n; ++ka) {
    const Obstacle& oa = obstacles_[nearest[ka]];
    if (oa.id >= kFillKey) continue;
    for (std::size_t kb = ka + 1U; kb < n && n_open < kPlannerPassageOpenings; ++kb) {
      const Obstacle& ob = obstacles_[nearest[kb]];
      if (ob.id >= kFillKey) continue;
      const Vec2 ab = ob.pos_m - oa.pos_m;
      const float span_m = norm(ab);
      if (!(span_m <= kPassageMaxSpan_m)) continue;
      const float width_m = span_m - oa.radius_base_m - ob.radius_base_m;
      if (!(width_m >= kPassageMinOpen_m)) continue;
      const Vec2 u = (1.0F / span_m) * ab;
      bool blocked = false;
      for (std::size_t kc = 0; kc < n && !blocked; ++kc) {
        if (kc == ka || kc == kb) continue;
        const Obstacle& oc = obstacles_[nearest[kc]];
        // On the stretch the two ungrown discs leave free.
        const float lo_m = oa.radius_base_m;
        const float hi_m = span_m - ob.radius_base_m;
        float t = dot(oc.pos_m - oa.pos_m, u);
        t = t < lo_m ? lo_m : (t > hi_m ? hi_m : t);
        blocked = norm(oc.pos_m - (oa.pos_m + t * u)) < oc.radius_base_m;
      }
      // Looked through: a continuous wall sampled sparsely (one point per
      // sector, far apart where it is seen at a slant) is not an opening.
      const Vec2 mid = 0.5F * (oa.pos_m + ob.pos_m);
      if (blocked || !seen_empty(mid, norm(mid) + kPassageBeyond_m)) continue;
      openings[n_open++] = {nearest[ka], nearest[kb], oa.radius_base_m + keep * width_m,
                            ob.radius_base_m + keep * width_m, u};
    }
  }
  bool cut = false;
  // Each point or fill beside an opening reaches no farther into it (along
  // the line between its two points) than the nearer one's cut disc.
  for (std::size_t k = 0; k < n_open; ++k) {
    const Opening& g = openings[k];
    const Vec2 pa = obstacles_[g.a].pos_m;
    const Vec2 pb = obstacles_[g.b].pos_m;
    const Vec2 mid = 0.5F * (pa + pb);
    for (std::uint8_t i = 0; i < obstacle_count_; ++i) {
      Obstacle& o = obstacles_[i];
      if (!o.is_point || !static_body(o)) continue;
      const bool on_a = dot(o.pos_m - mid, g.u) < 0.0F;
      const Vec2 jamb = on_a ? pa : pb;
      const Vec2 into = on_a ? g.u : -1.0F * g.u;
      if (!(norm(o.pos_m - jamb) <= kPassageBeside_m)) continue;
      float r_m = (on_a ? g.cut_a_m : g.cut_b_m) + dot(jamb - o.pos_m, into);
      if (r_m < o.radius_base_m) r_m = o.radius_base_m;
      if (!(r_m < o.radius_outer_m)) continue;
      o.radius_outer_m = r_m;
      if (o.radius_inner_m > r_m) o.radius_inner_m = r_m;
      o.anisotropic = false;
      cut = true;
    }
  }
  if (cut) ++counters_.passage_steps;
}

bool Planner::collides_outer(const Obstacle& o, Vec2 v) const noexcept {
  const Vec2 w = v - o.vel_mps;
  const float ttc = time_to_collision_s(o.pos_m, w, o.radius_outer_m);
  if (!(ttc <= config_.horizon_s)) return false;
  if (ttc > 0.0F) return true;
  if (growth_only(o)) return time_to_collision_s(o.pos_m, w, o.radius_base_m) <= config_.horizon_s;
  return closing_speed_mps(o.pos_m, w) > -escape_speed_mps(o);  // inside: not leaving fast enough
}

Planner::Evaluation Planner::evaluate(Vec2 v) noexcept {
  Evaluation ev;
  // A mover's front discs make a velocity inadmissible; among inadmissible
  // ones any that meets only them ranks above every real collision.
  float front_s = kNoCollision_s;
  std::uint16_t front_id = 0;
  for (std::uint8_t i = 0; i < obstacle_count_; ++i) {
    const Obstacle& o = obstacles_[i];
    const Vec2 w = v - o.vel_mps;
    // Analytic first: the disc grown by the largest sigma is a superset of
    // the exact shape, so "clear" here is final.
    const float ttc = time_to_collision_s(o.pos_m, w, o.radius_outer_m);
    if (!(ttc <= config_.horizon_s)) continue;
    float score = ttc;
    if (ttc <= 0.0F && growth_only(o)) {
      // (avoid_growth_pass) Inside an occupancy point's sigma growth only:
      // its body + vehicle + margin decides, the growth is not escaped.
      const float ttc_base = time_to_collision_s(o.pos_m, w, o.radius_base_m);
      if (!(ttc_base <= config_.horizon_s)) continue;
      score = ttc_base;
    } else if (ttc <= 0.0F) {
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
          const SweptDisc path{{0.0F, 0.0F}, {w.x * config_.horizon_s, w.y * config_.horizon_s}, o.radius_base_m};
          contact = swept_disc_ellipse_contact(path, e) != ContactStatus::kClear;
        } else {
          ++counters_.ccd_budget_exhausted;
        }
        if (!contact) continue;
      }
    }
    ev.admissible = false;
    if (o.is_front) {
      if (score < front_s) {
        front_s = score;
        front_id = o.id;
      }
      continue;
    }
    if (score < ev.score_s) {
      ev.score_s = score;
      ev.worst_id = o.id;
    }
  }
  if (!ev.admissible && !std::isfinite(ev.score_s)) {
    ev.front_only = true;
    ev.score_s = config_.horizon_s + (front_s > 0.0F ? front_s : 0.0F);
    ev.worst_id = front_id;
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

bool Planner::add_obstacle(Vec2 p, Vec2 v, const float cov[2][2], float radius_m, std::uint16_t id, bool is_point,
                           bool surface) noexcept {
  if (!finite(p) || !finite(v) || !valid_covariance(cov) || !std::isfinite(radius_m)) return false;
  if (obstacle_count_ >= kMaxPlannerObstacles) return true;  // capacity: cannot happen with the view's bound
  const float a = cov[0][0];
  const float d = cov[1][1];
  const float b = 0.5F * (cov[0][1] + cov[1][0]);
  const float mean = 0.5F * (a + d);
  const float half = 0.5F * (a - d);
  const float r = std::sqrt(half * half + b * b);
  const float sigma_max = std::sqrt(mean + r);
  const float sigma_min = std::sqrt(mean - r > 0.0F ? mean - r : 0.0F);
  const float base_m = config_.vehicle_radius_m + radius_m + config_.safety_margin_m;
  const float outer_m = base_m + config_.k_sigma * sigma_max;
  // Out of reach within the horizon: it cannot constrain this step's choice.
  const float reach_m = (speed_limit_mps_ + norm(v)) * config_.horizon_s;
  if (norm(p) - outer_m > reach_m) return true;
  Obstacle& o = obstacles_[obstacle_count_++];
  o.pos_m = p;
  o.vel_mps = v;
  o.radius_base_m = base_m;
  o.radius_outer_m = outer_m;
  o.radius_inner_m = base_m + config_.k_sigma * sigma_min;
  o.cov_m2[0][0] = a;
  o.cov_m2[1][1] = d;
  o.cov_m2[0][1] = b;
  o.cov_m2[1][0] = b;
  o.id = id;
  o.is_point = is_point;
  o.is_front = false;
  o.surface = surface;
  o.growth_pass = false;
  o.anisotropic = config_.use_exact_ellipse && config_.k_sigma * (sigma_max - sigma_min) > kAnisotropy_m;
  return true;
}

PlannerStatus Planner::process(const tracking::TrackList& tracks, Vec2 own_velocity_mps, Vec2 desired_velocity_mps,
                               float dt_s, VelocityCommand& out) noexcept {
  out = {};
  if (!initialised_) return PlannerStatus::kNotInitialised;
  ++counters_.steps;
  if (!finite(own_velocity_mps) || !finite(desired_velocity_mps) || !in_range_open_lo(dt_s, 0.0F, config_.max_dt_s) ||
      tracks.count > kMaxTracks) {
    return refuse();
  }
  set_speed_limit(desired_velocity_mps);
  // Every confirmed track must be sound: a NaN obstacle silently skipped
  // would be a silently wrong command.
  obstacle_count_ = 0;
  for (std::uint8_t i = 0; i < tracks.count; ++i) {
    const tracking::Track& t = tracks.items[i];
    if (t.state == tracking::TrackState::kTentative) continue;
    if (t.state != tracking::TrackState::kConfirmed) return refuse();
    if (!add_obstacle({t.x_m, t.y_m}, {t.vx_abs_mps, t.vy_abs_mps}, t.pos_cov_m2, config_.obstacle_radius_m, t.id,
                      false)) {
      return refuse();
    }
  }
  directions_known_ = false;
  near_obstacle_ = false;
  guide_enabled_ = false;
  blind_count_ = 0;
  abeam_count_ = 0;
  return run(own_velocity_mps, desired_velocity_mps, dt_s, tracks.timestamp_us, out);
}

PlannerStatus Planner::process(const tracking::WorldView& world, Vec2 own_velocity_mps, Vec2 desired_velocity_mps,
                               float dt_s, VelocityCommand& out) noexcept {
  out = {};
  if (!initialised_) return PlannerStatus::kNotInitialised;
  ++counters_.steps;
  if (!finite(own_velocity_mps) || !finite(desired_velocity_mps) || !in_range_open_lo(dt_s, 0.0F, config_.max_dt_s) ||
      world.count > kMaxWorldObstacles || !std::isfinite(world.heading_rad)) {
    return refuse();
  }
  set_speed_limit(desired_velocity_mps);
  obstacle_count_ = 0;
  // Objects first (remembered tracks), then the occupancy's points: a point
  // inside an object's disc is that object (not checked twice); the gap
  // between two neighbouring sectors' points closer than kMaxGapFill_m is
  // filled (a wall stays one continuous obstacle).
  for (std::uint8_t i = 0; i < world.count; ++i) {
    const tracking::WorldObstacle& w = world.items[i];
    if (w.kind != tracking::WorldObstacleKind::kObject) continue;
    if (!add_obstacle({w.x_m, w.y_m}, {w.vx_mps, w.vy_mps}, w.pos_cov_m2,
                      w.radius_m > 0.0F ? w.radius_m : config_.obstacle_radius_m, w.id, false, w.surface)) {
      return refuse();
    }
  }
  const std::uint8_t objects = obstacle_count_;
  bool have_prev = false;
  bool have_first = false;
  const tracking::WorldObstacle* prev = nullptr;
  const tracking::WorldObstacle* first = nullptr;
  const auto fill = [&](const tracking::WorldObstacle& a, const tracking::WorldObstacle& b) {
    const std::uint16_t ka = static_cast<std::uint16_t>(a.id - kPointKey);
    const std::uint16_t kb = static_cast<std::uint16_t>(b.id - kPointKey);
    if ((ka + 1U) % kWorldSectors != kb) return true;  // not neighbours
    const Vec2 pa{a.x_m, a.y_m};
    const Vec2 pb{b.x_m, b.y_m};
    const float gap_m = norm(pb - pa);
    if (!(gap_m <= kMaxGapFill_m)) return true;
    const float cov[2][2] = {{0.5F * (a.pos_cov_m2[0][0] + b.pos_cov_m2[0][0]), 0.0F},
                             {0.0F, 0.5F * (a.pos_cov_m2[1][1] + b.pos_cov_m2[1][1])}};
    if (!config_.gap_guide) {
      // Without the gap guide: a disc of half the gap, which closes openings
      // narrower than two grown discs to the velocity obstacles.
      const float r_m = a.radius_m > 0.5F * gap_m ? a.radius_m : 0.5F * gap_m;
      return add_obstacle(0.5F * (pa + pb), {0.0F, 0.0F}, cov, r_m, static_cast<std::uint16_t>(kFillKey + ka), true);
    }
    // With it: filled unless the vehicle with its margin either side fits
    // between the two (an opening for the gap guide).
    const float width_m = gap_m - a.radius_m - b.radius_m;
    if (width_m >= 2.0F * (config_.vehicle_radius_m + config_.safety_margin_m)) return true;
    // The points' own radius: the three discs (0.4 m and more, grown) overlap
    // for any gap up to kMaxGapFill_m, so the wall is continuous; a disc of
    // half the gap would grow it a second time (a 0.7 m gap's disc: 0.9 m
    // against the points' 0.6 m) and close openings beside it.
    return add_obstacle(0.5F * (pa + pb), {0.0F, 0.0F}, cov, a.radius_m, static_cast<std::uint16_t>(kFillKey + ka),
                        true);
  };
  for (std::uint8_t i = 0; i < world.count; ++i) {
    const tracking::WorldObstacle& w = world.items[i];
    if (w.kind != tracking::WorldObstacleKind::kPoint) continue;
    if (w.id < kPointKey || w.id >= kPointKey + kWorldSectors) return refuse();
    const Vec2 p{w.x_m, w.y_m};
    bool inside = false;
    for (std::uint8_t j = 0; j < objects && !inside; ++j) {
      inside = norm(p - obstacles_[j].pos_m) < config_.obstacle_radius_m + kPointMergeMargin_m;
    }
    if (!inside && !add_obstacle(p, {w.vx_mps, w.vy_mps}, w.pos_cov_m2, w.radius_m, w.id, true, w.surface)) {
      return refuse();
    }
    if (have_prev && !fill(*prev, w)) return refuse();
    if (!have_first) {
      first = &w;
      have_first = true;
    }
    prev = &w;
    have_prev = true;
  }
  if (have_prev && first != prev && !fill(*prev, *first)) return refuse();
  directions_known_ = world.directions_known;
  heading_rad_ = world.heading_rad;
  for (std::size_t k = 0; k < kWorldSectors; ++k) {
    observed_age_s_[k] = world.observed_age_s[k];
    free_range_m_[k] = world.free_range_m[k];
    free_age_s_[k] = world.free_age_s[k];
    blind_m_[k] = world.blind_m[k];
  }
  // Near-range evidence (a clipped or saturated frame) that an obstacle the
  // view holds explains (its surface within kNearExplained_m of the near
  // range) is that obstacle, already avoided: braking for it too would stop
  // a slalom beside every pole. Unexplained, it brakes.
  near_obstacle_ = world.near_obstacle;
  if (near_obstacle_) {
    const float near_m = world.near_range_m > 0.0F ? world.near_range_m : kNearDefaultRange_m;
    for (std::uint8_t i = 0; i < obstacle_count_ && near_obstacle_; ++i) {
      const Obstacle& o = obstacles_[i];
      const float body_m = o.radius_base_m - config_.vehicle_radius_m - config_.safety_margin_m;
      near_obstacle_ = !(norm(o.pos_m) - body_m <= near_m + kNearExplained_m);
    }
  }
  guide_enabled_ = true;
  return run(own_velocity_mps, desired_velocity_mps, dt_s, world.timestamp_us, out);
}

PlannerStatus Planner::refuse() noexcept {
  ++counters_.invalid_input;
  obstacle_count_ = 0;
  last_valid_ = false;  // the next command starts from the measured velocity
  return PlannerStatus::kInvalidInput;
}

void Planner::add_mover_fronts(Vec2 desired) noexcept {
  // A mover's velocity obstacle widened on the side toward which it moves:
  // kPlannerMoverFrontDiscs discs at its predicted positions p + v s, s up to
  // mover_headway_s, each moving with it and grown like it. In the relative
  // frame they make a capsule from the mover along its path, so a velocity
  // that crosses the path ahead of it with less headway collides; the behind
  // side (against its velocity) is unchanged. The capsule stops
  // kFrontClear_m short of the vehicle's disc: where the mover's path runs
  // through the vehicle, getting out of its way is its own disc's matter
  // (a disc already round the vehicle would leave no admissible velocity).
  // A mover walking along the desired direction (within 45 degrees, either
  // way) is overtaken or met, not crossed: none (toward the vehicle they
  // would close every way past it but back).
  if (!(config_.mover_headway_s > 0.0F)) return;
  const float desired_mps = norm(desired);
  const std::uint8_t n = obstacle_count_;
  std::size_t added = 0;
  for (std::uint8_t i = 0; i < n; ++i) {
    const Obstacle o = obstacles_[i];
    const float v2 = dot(o.vel_mps, o.vel_mps);
    if (o.is_point || !(v2 > kMoverSpeed_mps * kMoverSpeed_mps)) continue;
    if (std::fabs(dot(o.vel_mps, desired)) > kFrontAlongCos * std::sqrt(v2) * desired_mps) continue;
    const float r_m = o.radius_outer_m;
    const float c = dot(o.pos_m, o.pos_m) - (r_m + kFrontClear_m) * (r_m + kFrontClear_m);
    if (c <= 0.0F) continue;  // the vehicle at the mover: its own disc decides
    // First s > 0 with |p + v s| = r + clear (the path reaching the vehicle).
    float s_max = config_.mover_headway_s;
    const float b = dot(o.pos_m, o.vel_mps);
    const float disc = b * b - v2 * c;
    if (b < 0.0F && disc >= 0.0F) {
      const float s_in = c / (-b + std::sqrt(disc));
      if (s_in < s_max) s_max = s_in;
    }
    if (!(s_max * std::sqrt(v2) > kFrontMinExtent_m)) continue;
    if (obstacle_count_ + kPlannerMoverFrontDiscs > kMaxPlannerObstacles ||
        added + kPlannerMoverFrontDiscs > kMaxPlannerMoverFronts) {
      ++counters_.mover_fronts_full;
      continue;
    }
    for (std::size_t k = 1; k <= kPlannerMoverFrontDiscs; ++k) {
      Obstacle& g = obstacles_[obstacle_count_++];
      g = o;
      g.pos_m = o.pos_m + (s_max * static_cast<float>(k) / static_cast<float>(kPlannerMoverFrontDiscs)) * o.vel_mps;
      g.radius_base_m = r_m;
      g.radius_inner_m = r_m;
      g.anisotropic = false;
      g.is_point = true;  // no side memory of its own: the mover's is the one
      g.is_front = true;
      ++added;
      ++counters_.mover_fronts;
    }
  }
}

std::size_t Planner::sector_toward(Vec2 v) const noexcept {
  return tracking::world_sector_of_rad(heading_rad_ + repeatable::atan2f(v.y, v.x));
}

bool Planner::unobserved(Vec2 v) const noexcept {
  if (!directions_known_) return false;
  // With the look toward the travel, a direction at the view's edge (more
  // than kLookSeen_rad off the nose) is not seen well enough to fly into
  // fast either: the antenna's gain there is low, and a wall square on to it
  // is not detected (a side wall reached sideways at 0.8 m/s, 60 degrees off
  // the nose, never in the model); the look turns the nose toward it first.
  if (look_allowed_ && v.x < kLookSeenCos * norm(v)) return true;
  return observed_age_s_[sector_toward(v)] > config_.unobserved_age_s;
}

bool Planner::seen_empty(Vec2 p, float range_m) const noexcept {
  if (!directions_known_) return true;
  const std::size_t k = sector_toward(p);
  return free_age_s_[k] <= config_.seen_empty_age_s && free_range_m_[k] >= range_m;
}

Vec2 Planner::limit_unobserved(Vec2 v) const noexcept {
  if (!directions_known_) return v;
  const float s = norm(v);
  if (config_.seen_empty_speed && s > config_.unobserved_speed_mps) {
    // Stopping within the seen-empty range (less the vehicle and its margin)
    // at half the largest acceleration; a stale record: not seen.
    const std::size_t k = sector_toward(v);
    float allowed = config_.unobserved_speed_mps;
    if (free_age_s_[k] <= config_.seen_empty_age_s) {
      const float room_m = free_range_m_[k] - config_.vehicle_radius_m - config_.safety_margin_m;
      const float stop_mps = room_m > 0.0F ? std::sqrt(config_.max_accel_mps2 * room_m) : 0.0F;
      allowed = stop_mps > allowed ? stop_mps : allowed;
    }
    if (s > allowed) return (allowed / s) * v;
  }
  if (!(s > config_.unobserved_speed_mps) || !unobserved(v)) return v;
  return (config_.unobserved_speed_mps / s) * v;
}

void Planner::prepare_blind() noexcept {
  // A sector binds when the speed that still stops within the rest of the
  // blind distance (at half max_accel_mps2, as the seen-empty speed) is below
  // this step's speed limit; nothing binds without the world's directions.
  blind_count_ = 0;
  abeam_count_ = 0;
  if (!directions_known_ || !(config_.blind_travel_m > 0.0F) || config_.mode != PlannerMode::kVelocityObstacle) return;
  // Only the sectors abeam and behind (more than 90 degrees off the nose):
  // flying forward, what lies ahead to the side was in view from farther
  // back (a sector at 75 degrees gains a quarter of the distance flown
  // straight ahead, which would end with every velocity with a forward part
  // cut); flying sideways or backward, nothing there was.
  for (std::size_t k = 0; k < kWorldSectors; ++k) {
    const float room_m = config_.blind_travel_m - blind_m_[k];
    const float allowed_mps = room_m > 0.0F ? std::sqrt(config_.max_accel_mps2 * room_m) : 0.0F;
    if (!(allowed_mps < speed_limit_mps_)) continue;
    const float a = repeatable::wrap_pi(tracking::world_sector_centre_rad(k) - heading_rad_);
    if (std::fabs(a) < 0.5F * kPi) continue;
    float sin_a = 0.0F;
    float cos_a = 1.0F;
    repeatable::sincosf(a, sin_a, cos_a);
    const Vec2 dir{cos_a, sin_a};
    if (config_.blind_near_m > 0.0F && !something_near_toward(dir)) continue;
    blind_dir_[blind_count_] = dir;
    blind_allowed_mps_[blind_count_] = allowed_mps;
    ++blind_count_;
  }
  // avoid_blind_abeam_m: the body's left and right, from the sideways travel
  // since each was last in view, read exactly abeam (a sector's centre leans
  // 5 degrees ahead or back: 0.09 m per metre flown ahead); binding only
  // below this step's limit, and only on what the in-view rule passes.
  const auto bind_abeam = [&](float world_rad, float budget_m) {
    const float room_m = budget_m - blind_toward(world_rad);
    const float allowed_mps = room_m > 0.0F ? std::sqrt(config_.max_accel_mps2 * room_m) : 0.0F;
    if (!(allowed_mps < speed_limit_mps_) || abeam_count_ >= 2U) return;
    float sin_a = 0.0F;
    float cos_a = 1.0F;
    repeatable::sincosf(world_rad - heading_rad_, sin_a, cos_a);
    abeam_dir_[abeam_count_] = {cos_a, sin_a};
    abeam_allowed_mps_[abeam_count_] = allowed_mps;
    ++abeam_count_;
  };
  if (config_.blind_abeam_m > 0.0F) {
    bind_abeam(heading_rad_ + 0.5F * kPi, config_.blind_abeam_m);
    bind_abeam(heading_rad_ - 0.5F * kPi, config_.blind_abeam_m);
  }
}

float Planner::blind_toward(float a_rad) const noexcept {
  // Between the two sectors whose centres bracket a_rad, linearly: with both
  // last seen at once, each holds the displacement along its centre, and the
  // mean of the two at a sector's edge is that along the edge to within
  // 1 - cos(half a sector) (0.4 % with 36 sectors).
  constexpr float kTwoPi = 2.0F * kPi;
  constexpr float kSectors = static_cast<float>(kWorldSectors);
  float u = repeatable::wrap_pi(a_rad) * (kSectors / kTwoPi) - 0.5F;
  if (u < 0.0F) u += kSectors;
  auto k0 = static_cast<std::size_t>(u);
  if (k0 >= kWorldSectors) k0 = kWorldSectors - 1U;
  const float f = u - static_cast<float>(k0);
  const std::size_t k1 = k0 + 1U < kWorldSectors ? k0 + 1U : 0U;
  return (1.0F - f) * blind_m_[k0] + f * blind_m_[k1];
}

bool Planner::something_near_toward(Vec2 dir) const noexcept {
  // avoid_blind_near_m: an obstacle the view holds (an object, a remembered
  // occupancy point or a fill between two) whose centre lies within
  // blind_near_m of the vehicle and within 60 degrees of the direction.
  const float near2_m2 = config_.blind_near_m * config_.blind_near_m;
  for (std::uint8_t i = 0; i < obstacle_count_; ++i) {
    const Vec2 p = obstacles_[i].pos_m;
    const float d2_m2 = dot(p, p);
    if (!(d2_m2 <= near2_m2)) continue;
    const float along_m = dot(p, dir);
    if (along_m > 0.0F && along_m * along_m >= kBlindNearCos * kBlindNearCos * d2_m2) return true;
  }
  return false;
}

Vec2 Planner::limit_blind(Vec2 v) const noexcept {
  // avoid_blind_in_view_deg: a velocity this close to the nose flies into
  // what is in view (ahead), not into the blind sectors abeam; with
  // avoid_blind_abeam_m its sideways part still stops within that distance
  // of the sideways travel since that side was last in view (a side wall
  // parallel to the path is seen only abeam, however close to the nose the
  // velocity points).
  if (blind_in_view_cos_ < 1.0F && v.x > 0.0F && v.x * v.x >= blind_in_view_cos_ * blind_in_view_cos_ * dot(v, v)) {
    for (std::uint8_t i = 0; i < abeam_count_; ++i) {
      const float c = dot(v, abeam_dir_[i]);
      if (c > abeam_allowed_mps_[i]) v = v - (c - abeam_allowed_mps_[i]) * abeam_dir_[i];
    }
    return v;
  }
  // The component along each binding sector's direction cut to its allowed
  // speed; a second pass for what cutting one sector gave its neighbours
  // (the cuts only remove speed toward binding sectors: hovering always passes).
  for (int pass = 0; pass < 2; ++pass) {
    for (std::uint8_t i = 0; i < blind_count_; ++i) {
      const float c = dot(v, blind_dir_[i]);
      if (c > blind_allowed_mps_[i]) v = v - (c - blind_allowed_mps_[i]) * blind_dir_[i];
    }
  }
  return v;
}

Vec2 Planner::limit_near(Vec2 v) const noexcept {
  // Something strong close ahead (a clipped frame): no forward speed.
  if (near_obstacle_ && v.x > 0.0F) v.x = 0.0F;
  return v;
}

PlannerStatus Planner::run(Vec2 own_velocity_mps, Vec2 desired_velocity_mps, float dt_s, std::uint64_t timestamp_us,
                           VelocityCommand& out) noexcept {
  own_ = own_velocity_mps;
  dt_s_ = dt_s;
  dv_max_mps_ = config_.max_accel_mps2 * dt_s;
  ccd_left_ = static_cast<std::uint32_t>(kMaxCcdChecksPerStep);
  // The look toward the travel (avoid_look_travel): world path, VO. A mover
  // near (a walker the vehicle gets out of the way of) stays in view instead:
  // turning the nose away from it loses its track (crossing: 6 collisions in
  // 100 with the look, against 1); so does the cap at the view's edge.
  look_allowed_ =
      config_.look_travel && guide_enabled_ && directions_known_ && config_.mode == PlannerMode::kVelocityObstacle;
  for (std::uint8_t i = 0; i < obstacle_count_ && look_allowed_; ++i) {
    const Obstacle& o = obstacles_[i];
    look_allowed_ =
        !(dot(o.vel_mps, o.vel_mps) > kMoverSpeed_mps * kMoverSpeed_mps && norm(o.pos_m) < kLookTravelMoverRange_m);
  }
  prepare_passage();
  prepare_blind();
  Vec2 desired = limit_blind(limit_near(limit_unobserved(clamp_speed(desired_velocity_mps))));
  if (config_.mode == PlannerMode::kSidestep) {
    plan_sidestep(desired, dt_s, out);
  } else {
    desired = limit_raised_speed(desired);
    add_mover_fronts(desired);
    prepare_growth();
    plan_vo(desired, out);
  }
  if (near_obstacle_) {
    out.avoiding = true;
    ++counters_.near_brake_steps;
  }
  out.valid = true;
  out.timestamp_us = timestamp_us;
  last_cmd_ = {out.vx_mps, out.vy_mps};
  last_valid_ = true;
  if (out.avoiding) ++counters_.avoiding_steps;
  if (out.all_colliding) ++counters_.all_colliding_steps;
  return PlannerStatus::kOk;
}

float Planner::free_distance_m(Vec2 u, float cap_m) const noexcept {
  // How far the vehicle's centre can fly along the unit direction u before
  // it enters a static obstacle's grown disc (movers are the velocity
  // obstacles' alone: where they will be is not where they are).
  float best_m = cap_m;
  for (std::uint8_t i = 0; i < obstacle_count_; ++i) {
    const Obstacle& o = obstacles_[i];
    if (dot(o.vel_mps, o.vel_mps) > kMoverSpeed_mps * kMoverSpeed_mps) continue;
    const float b = dot(o.pos_m, u);
    const float r = o.radius_outer_m;
    const float c = dot(o.pos_m, o.pos_m) - r * r;
    if (c <= 0.0F) {
      if (b > 0.0F) return 0.0F;  // inside, going deeper
      continue;
    }
    if (b <= 0.0F || b - r >= best_m) continue;  // behind, or not nearer than the best
    const float disc = b * b - c;
    if (disc < 0.0F) continue;
    const float t = b - std::sqrt(disc);
    if (t < best_m) best_m = t;
  }
  return best_m;
}

Vec2 Planner::guide(Vec2 desired, bool& guided) noexcept {
  // The way round (world path): when a wall (the occupancy's points) blocks
  // the desired direction within the look-ahead (the distance flown in the
  // horizon, at least kGuideMinLook_m), the direction of a fan (the desired
  // one and 12 either side, 7.5 degrees apart) that gets farthest along the
  // desired one is flown instead: its free distance (to the first grown
  // disc, at most kGuideCap_m; a direction not seen for unobserved_age_s
  // counts only the look-ahead: unknown is not free) times the cosine of its
  // offset. A gap narrower than the grown vehicle is closed (the discs
  // overlap); a wall is gone round by its open end and a doorway found
  // before the velocity obstacles would only slide along the nearest part.
  // Switching the side (left or right of the desired direction) while the
  // same structure blocks costs kGuideSwitchCost_m of progress (no chatter in
  // front of a symmetric wall). The speed is the one that still stops within
  // the chosen direction's free distance.
  guided = false;
  const float s = norm(desired);
  const auto idle = [&]() {
    if (guide_side_ != 0 && ++guide_idle_steps_ > config_.side_memory_steps) guide_side_ = 0;
  };
  if (!guide_enabled_ || !config_.way_round || !(s > 0.05F) || obstacle_count_ == 0U) {
    idle();
    return desired;
  }
  const Vec2 g = (1.0F / s) * desired;
  float look_m = s * config_.horizon_s;
  look_m = look_m < kGuideMinLook_m ? kGuideMinLook_m : (look_m > kGuideCap_m ? kGuideCap_m : look_m);
  if (free_distance_m(g, look_m) >= look_m) {
    idle();
    return desired;
  }
  // The side is remembered for one blocking obstacle (a wall's points are
  // one). Only a structure of the occupancy's points (a wall) is gone round
  // this way: a pole or a person is the velocity obstacles' alone (they pass
  // it as close as the margin allows, and keep near the line).
  float blocker_m = look_m;
  const int nearest = nearest_static_along(g, look_m, blocker_m);
  std::uint16_t blocker = 0;
  if (nearest >= 0) blocker = obstacles_[nearest].is_point ? kGuidePointsKey : obstacles_[nearest].id;
  if (blocker != guide_key_) {
    guide_side_ = 0;
    guide_key_ = blocker;
  }
  if (blocker != kGuidePointsKey) return desired;
  guided = true;
  ++counters_.guided_steps;
  // The fan: the direction that gets farthest along the desired one (free
  // distance times the cosine of its offset).
  const std::int8_t tie_side = config_.preferred_side == PreferredSide::kRight ? -1 : 1;
  std::size_t best = 0;
  float best_score = blocker_m;
  float best_free_m = blocker_m;
  for (std::size_t k = 1; k < kPlannerGuideDirections; ++k) {
    const Vec2 c = guide_dirs_[k];
    const Vec2 u{c.x * g.x - c.y * g.y, c.y * g.x + c.x * g.y};
    float d_m = free_distance_m(u, kGuideCap_m);
    // A direction the radar has not seen lately is not known to be free.
    if (d_m > look_m && unobserved(u)) d_m = look_m;
    const std::int8_t side = c.y > 0.0F ? 1 : -1;
    float score = d_m * c.x;
    if (guide_side_ != 0 && side != guide_side_) score -= kGuideSwitchCost_m;
    if (guide_side_ == 0 && side != tie_side) score -= kPreferenceCost;
    if (score > best_score) {
      best = k;
      best_score = score;
      best_free_m = d_m;
    }
  }
  if (best != 0U) {
    const std::int8_t side = guide_dirs_[best].y > 0.0F ? 1 : -1;
    if (guide_side_ != 0 && side != guide_side_) ++counters_.guide_side_switches;
    guide_side_ = side;
    guide_idle_steps_ = 0;
  }
  const Vec2 c = guide_dirs_[best];
  const Vec2 u{c.x * g.x - c.y * g.y, c.y * g.x + c.x * g.y};
  // Stopping within the free distance at half the largest acceleration.
  const float stop_mps = std::sqrt(config_.max_accel_mps2 * best_free_m);
  return (s < stop_mps ? s : stop_mps) * u;
}

int Planner::nearest_static_along(Vec2 g, float look_m, float& distance_m) const noexcept {
  // The nearest static obstacle (movers are the velocity obstacles' alone)
  // whose grown disc the unit direction g enters within look_m.
  int nearest = -1;
  distance_m = look_m;
  for (std::uint8_t i = 0; i < obstacle_count_; ++i) {
    const Obstacle& o = obstacles_[i];
    if (dot(o.vel_mps, o.vel_mps) > kMoverSpeed_mps * kMoverSpeed_mps) continue;
    const float t = time_to_collision_s(o.pos_m, g, o.radius_outer_m);  // at 1 m/s: a distance
    if (t < distance_m) {
      distance_m = t;
      nearest = i;
    }
  }
  return nearest;
}

Vec2 Planner::gap_guide(Vec2 desired, bool& guided) noexcept {
  // The gap guide (constants above): when a wall (the occupancy's points)
  // blocks the desired direction within the look-ahead, the velocity
  // obstacles alone slide along the nearest discs or stop in front of them
  // (stopping is the admissible velocity closest to one into the wall), and
  // a gap narrower than two grown discs (1.2 m for the points' 0.6 m) is
  // closed to them. So the openings are tested on the obstacles themselves:
  // a gap is passable when it is at least 2 (vehicle_radius_m +
  // safety_margin_m) wide and a passage through its middle keeps every
  // static obstacle that far away; the best (shortest detour toward the
  // desired direction, the one followed preferred) is flown, and the discs
  // that reach into its passage are shrunk to it for this step.
  guided = false;
  if (!guide_enabled_ || !config_.gap_guide) {
    gap_active_ = false;
    return desired;
  }
  const HeadingTurn turn(heading_rad_);
  if (gap_active_) gap_centre_w_ = gap_centre_w_ - dt_s_ * turn.to_world(own_);
  const float s = norm(desired);
  if (!(s > 0.05F) || obstacle_count_ == 0U) {
    gap_active_ = false;
    return desired;
  }
  const Vec2 g = (1.0F / s) * desired;
  float look_m = s * config_.horizon_s;
  look_m = look_m < kGuideMinLook_m ? kGuideMinLook_m : (look_m > kGuideCap_m ? kGuideCap_m : look_m);
  const Vec2 followed = turn.to_body(gap_centre_w_);
  // Guided while the points block the desired direction, and through an
  // opening already close (its line within kGapApproach_m): the desired
  // direction may clear halfway through it.
  float blocker_m = look_m;
  const int blocker = nearest_static_along(g, look_m, blocker_m);
  // A guide starts only for a wall: a fill, or a point with a filled
  // neighbour (two neighbouring sectors' points the vehicle does not fit
  // between). A lone point (a pole's, or a wall seen at one return) is the
  // velocity obstacles' alone: between lone points the guide took the room
  // between a slalom's poles for openings. An opening followed is followed
  // while any point blocks.
  bool points_block = false;
  if (blocker >= 0 && obstacles_[blocker].is_point) {
    const std::uint16_t id = obstacles_[blocker].id;
    const auto sector = static_cast<std::uint16_t>(id - kPointKey);
    const auto before = static_cast<std::uint16_t>((sector + kWorldSectors - 1U) % kWorldSectors);
    points_block = gap_active_ || id >= kFillKey;
    for (std::uint8_t i = 0; i < obstacle_count_ && !points_block && id < kFillKey; ++i) {
      const std::uint16_t f = obstacles_[i].id;
      points_block = obstacles_[i].is_point && (f == kFillKey + sector || f == kFillKey + before);
    }
  }
  if (!points_block && !(gap_active_ && norm(followed) < kGapApproach_m + kGapBeyond_m)) {
    gap_active_ = false;
    return desired;
  }
  const float clear_m = config_.vehicle_radius_m + config_.safety_margin_m;
  const auto body_m = [&](const Obstacle& o) {
    return o.radius_base_m - config_.vehicle_radius_m - config_.safety_margin_m;
  };
  const auto is_static = [&](const Obstacle& o) {
    return dot(o.vel_mps, o.vel_mps) <= kMoverSpeed_mps * kMoverSpeed_mps;
  };
  // The static obstacles (not the fills) by bearing.
  std::uint8_t order[kMaxPlannerObstacles];
  float bearing[kMaxPlannerObstacles];
  std::size_t n = 0;
  for (std::uint8_t i = 0; i < obstacle_count_; ++i) {
    const Obstacle& o = obstacles_[i];
    if ((o.is_point && o.id >= kFillKey) || !is_static(o)) continue;  // not the fills
    insert_by_key(bearing, order, n, repeatable::atan2f(o.pos_m.y, o.pos_m.x), i);
  }
  // The openings, the kMaxPlannerGapCandidates shortest detours kept.
  struct Opening {
    Vec2 centre;
    Vec2 normal;  ///< unit, away from the vehicle
    float cost_m;
    bool end;  ///< a wall's end (the open side of the last obstacle seen), not a gap between two
  };
  Opening cand[kMaxPlannerGapCandidates];
  std::size_t n_cand = 0;
  const Vec2 far = kGuideCap_m * g;
  const std::int8_t tie_side = config_.preferred_side == PreferredSide::kRight ? -1 : 1;
  const auto consider = [&](Vec2 c, Vec2 nrm, bool check_seen, bool end) {
    if (!(dot(c, g) > 0.0F)) return;  // behind: not a way on
    if (check_seen && unobserved(c)) return;
    // Seen empty beyond it (a followed opening keeps its look: close by, its edges leave the view).
    const bool was_followed = gap_active_ && norm(c - followed) < kGapMatch_m;
    if (config_.gap_seen_empty && !was_followed && !seen_empty(c, norm(c) + kGapBeyond_m)) return;
    float cost = norm(c) + norm(far - c);
    // The followed opening is preferred; one on the other side of the
    // desired direction costs as much again (the picture of a wall grows as
    // it is approached: its ends move by more than the match distance).
    const std::int8_t side = cross(g, c) > 0.0F ? 1 : -1;
    if (gap_active_ && norm(c - followed) < kGapMatch_m) cost -= kGapSwitchCost_m;
    if (gap_active_ && side != gap_side_) cost += kGapSwitchCost_m;
    if (!gap_active_ && side != tie_side) cost += kPreferenceCost;
    std::size_t j = n_cand < kMaxPlannerGapCandidates ? n_cand++ : kMaxPlannerGapCandidates;
    for (; j > 0 && cand[j - 1].cost_m > cost; --j) {
      if (j < kMaxPlannerGapCandidates) cand[j] = cand[j - 1];
    }
    if (j < kMaxPlannerGapCandidates) cand[j] = {c, nrm, cost, end};
  };
  const auto end_of = [&](const Obstacle& o, float side) {
    const float d = norm(o.pos_m);
    if (!(d > 0.0F)) return;
    const Vec2 u = (1.0F / d) * o.pos_m;
    const Vec2 t{-side * u.y, side * u.x};
    // The radar's picture of a wall ends where its returns end, not
    // necessarily where the wall does (a flat wall returns at its specular
    // point; the parts seen at an angle return little): the end is passed
    // outside the last obstacle's grown disc, not at the margin from its body.
    consider(o.pos_m + (o.radius_outer_m + kGapEndExtra_m) * t, u, true, true);
  };
  for (std::size_t k = 0; k < n; ++k) {
    const Obstacle& a = obstacles_[order[k]];
    if (k == 0U) end_of(a, -1.0F);
    if (k + 1U == n) {
      end_of(a, 1.0F);
      continue;
    }
    const Obstacle& b = obstacles_[order[k + 1U]];
    if (bearing[k + 1U] - bearing[k] > kGapOpenAngle_rad) {
      end_of(a, 1.0F);
      end_of(b, -1.0F);
    }
    const Vec2 ab = b.pos_m - a.pos_m;
    const float d = norm(ab);
    float width_m = d - body_m(a) - body_m(b);
    // A point stands for the returns within the world model's merge
    // distance (0.35 m) of it: a wall's edge may reach past it into the gap
    // (a 0.5 m gap seen as 0.8 m). Between two points the width must spare
    // kPointGapExtra_m more.
    if (a.is_point && b.is_point) width_m -= kPointGapExtra_m;
    if (!(width_m >= 2.0F * clear_m)) continue;  // too narrow (a wall's neighbouring points are filled)
    const Vec2 u = (1.0F / d) * ab;
    // b lies counter-clockwise of a (less than 180 degrees): (u.y, -u.x) points away.
    consider(a.pos_m + (body_m(a) + 0.5F * width_m) * u, {u.y, -u.x}, false, false);
  }
  // The first opening with a clear passage.
  for (std::size_t q = 0; q < n_cand; ++q) {
    const Opening& op = cand[q];
    const float ahead_m = dot(op.centre, op.normal);
    if (ahead_m < -kGapPassed_m) continue;
    const Vec2 exit = op.centre + kGapBeyond_m * op.normal;
    const bool two = ahead_m > kGapApproach_m + 0.1F;
    const Vec2 entry = two ? op.centre - kGapApproach_m * op.normal : Vec2{0.0F, 0.0F};
    const auto path_m = [&](Vec2 p) {
      const float d1 = segment_distance_m(p, {0.0F, 0.0F}, entry);
      const float d2 = segment_distance_m(p, entry, exit);
      return two ? (d1 < d2 ? d1 : d2) : d2;
    };
    bool clear = true;
    for (std::uint8_t i = 0; i < obstacle_count_ && clear; ++i) {
      const Obstacle& o = obstacles_[i];
      if (!is_static(o)) continue;
      const float need_full = body_m(o) + clear_m;
      const float now_m = norm(o.pos_m) - 0.02F;
      const float need_min = body_m(o) + config_.vehicle_radius_m + kGapMinClear_m;
      float need = now_m < need_full ? now_m : need_full;
      need = need > need_min ? need : need_min;
      clear = path_m(o.pos_m) >= need;
    }
    if (!clear) continue;
    // Chosen: shrink the discs reaching into the passage (a wall's end keeps
    // them: its passage runs outside the last one's grown disc).
    for (std::uint8_t i = 0; i < obstacle_count_ && !op.end; ++i) {
      Obstacle& o = obstacles_[i];
      if (!is_static(o)) continue;
      const float cap_m = path_m(o.pos_m) - kGapCorridor_m;
      if (cap_m >= o.radius_outer_m) continue;
      o.radius_outer_m = cap_m;
      if (o.radius_base_m > cap_m) o.radius_base_m = cap_m;
      if (o.radius_inner_m > cap_m) o.radius_inner_m = cap_m;
      o.anisotropic = false;
    }
    if (gap_active_ && !(norm(op.centre - followed) < kGapMatch_m)) ++counters_.gap_switches;
    gap_active_ = true;
    gap_side_ = cross(g, op.centre) > 0.0F ? 1 : -1;
    gap_centre_w_ = turn.to_world(op.centre);
    ++counters_.gap_steps;
    guided = true;
    const Vec2 aim = two ? entry : exit;
    const float aim_m = norm(aim);
    if (!(aim_m > 1e-3F)) return desired;
    const Vec2 u = (1.0F / aim_m) * aim;
    // Stopping within the free distance along the aim at half the largest acceleration.
    const float free_m = free_distance_m(u, kGuideCap_m);
    const float stop_mps = std::sqrt(config_.max_accel_mps2 * free_m);
    return (s < stop_mps ? s : stop_mps) * u;
  }
  gap_active_ = false;
  return desired;
}

void Planner::look_travel(Vec2 v) noexcept {
  // Looking before flying sideways (avoid_look_travel): with the heading
  // held, a direction more than about 60 degrees off the nose is out of the
  // view, and the velocity toward it is held at unobserved_speed_mps; a wall
  // beside the path is never seen. So a velocity held there turns the nose
  // toward it, and the nose stays turned while the travel lasts: the
  // direction flown is in view (observed: the cap lifts; its blind travel
  // starts again from 0), the vehicle sees what it flies toward. A wall
  // follow's own look comes first.
  if (follow_look_ || !look_allowed_) {
    travel_look_ = false;
    return;
  }
  const float speed = norm(v);
  const float bearing = speed > 1e-3F ? repeatable::atan2f(v.y, v.x) : 0.0F;
  const float off = std::fabs(bearing);
  if (!travel_look_) {
    const bool held = speed >= kLookTravelCapShare * config_.unobserved_speed_mps && unobserved(v);
    if (!held || !(off > kLookTravelKeep_rad)) return;

    travel_look_ = true;
    ++counters_.travel_looks;
  } else if (!(speed > kLookTravelHold_mps) || !(off > kLookTravelEnd_rad)) {
    travel_look_ = false;
    return;
  }
  // The nose's wanted direction, from where it points now: the travel kLookTravelKeep_rad off it.
  float a = bearing > 0.0F ? bearing - kLookTravelKeep_rad : bearing + kLookTravelKeep_rad;
  if (bearing > 0.0F ? a < 0.0F : a > 0.0F) a = 0.0F;
  const float cap = 0.5F * kPi;
  follow_look_ = true;
  follow_look_rad_ = a > cap ? cap : (a < -cap ? -cap : a);
}

bool Planner::static_body(const Obstacle& o) noexcept {
  return !o.is_front && !(dot(o.vel_mps, o.vel_mps) > kMoverSpeed_mps * kMoverSpeed_mps);
}

bool Planner::continuous(Vec2 p, Vec2 u, Vec2 mean) const noexcept {
  // Along the line (unit u through mean): the stretches the occupancy points
  // within kFollowWallReach_m of p cover (each its own radius either side),
  // and the static objects on the line (their disc across it). A wall's
  // points follow one another; two poles' leave a stretch between them
  // uncovered, wider than the vehicle with its margin either side (and the
  // points' kPointGapExtra_m, as for an opening): no wall.
  const float clear_m = config_.vehicle_radius_m + config_.safety_margin_m;
  const float pass_m = 2.0F * clear_m + kPointGapExtra_m;
  const auto covers = [&](const Obstacle& o, float& lo, float& hi) {
    if (!static_body(o)) return false;
    if (o.is_point && o.id >= kFillKey) return false;  // the fills: in line with their points whatever they are
    const float own_m = o.radius_base_m - clear_m;
    const Vec2 d = o.pos_m - mean;
    if (o.is_point ? norm(o.pos_m - p) > kFollowWallReach_m : std::fabs(cross(u, d)) > own_m) return false;
    const float a = dot(d, u);
    if (!o.is_point && norm(o.pos_m - p) > kFollowWallReach_m + own_m) return false;
    lo = a - own_m;
    hi = a + own_m;
    return true;
  };
  // Each obstacle's stretch once (n of them), then the gaps between them.
  float lo_m[kMaxPlannerObstacles];
  float hi_m[kMaxPlannerObstacles];
  std::uint8_t n = 0;
  float first_m = 0.0F;
  float last_m = 0.0F;
  for (std::uint8_t j = 0; j < obstacle_count_; ++j) {
    float lo = 0.0F;
    float hi = 0.0F;
    if (!covers(obstacles_[j], lo, hi)) continue;
    first_m = n == 0U || lo < first_m ? lo : first_m;
    last_m = n == 0U || hi > last_m ? hi : last_m;
    lo_m[n] = lo;
    hi_m[n] = hi;
    ++n;
  }
  // A gap begins at a stretch's end that no other stretch covers for pass_m on.
  for (std::uint8_t j = 0; j < n; ++j) {
    if (!(hi_m[j] < last_m)) continue;
    bool covered = false;
    for (std::uint8_t k = 0; k < n && !covered; ++k) {
      if (k == j) continue;
      covered = lo_m[k] < hi_m[j] + pass_m && hi_m[k] > hi_m[j];
    }
    if (!covered) return false;
  }
  return n > 0U && last_m > first_m;
}

bool Planner::specular_at_foot(Vec2 u, Vec2 mean) const noexcept {
  // The world model's surface evidence (a surface's segment put into the
  // occupancy) is one track's: a wall's specular point, which lies at the
  // foot of the perpendicular from the vehicle to its plane. Two poles in
  // one range cell give a return whose bearing glints between them; its
  // track slides as a specular point would and is decided a surface, its
  // segment joining the poles; but it stays between the poles, off the foot.
  // With surface points on the line: a surface object on it (within
  // kFollowSpecularOff_m of the line) within kFollowSpecularFoot_m of the foot along it.
  bool surface_points = false;
  for (std::uint8_t j = 0; j < obstacle_count_ && !surface_points; ++j) {
    const Obstacle& o = obstacles_[j];
    surface_points =
        o.is_point && o.surface && o.id < kFillKey && std::fabs(cross(u, o.pos_m - mean)) <= kFollowSpecularOff_m;
  }
  if (!surface_points) return true;
  const Vec2 foot = mean - dot(mean, u) * u;
  for (std::uint8_t j = 0; j < obstacle_count_; ++j) {
    const Obstacle& o = obstacles_[j];
    if (o.is_point || !o.surface) continue;
    const Vec2 d = o.pos_m - foot;
    if (std::fabs(cross(u, d)) <= kFollowSpecularOff_m && std::fabs(dot(d, u)) <= kFollowSpecularFoot_m) return true;
  }
  return false;
}

bool Planner::is_wall(std::uint8_t i, Vec2 along, float reach_m) const noexcept {
  // The occupancy points (not the fills: a fill is in line with its two
  // points whatever they are) within kFollowWallReach_m of the obstacle: at
  // least kFollowWallPoints of them, on a line (their spread
  // across it, as a standard deviation, at most kFollowWallThick_m, along it
  // at least kFollowWallLong_m). A pole's scattered returns are no wall.
  const Vec2 p = obstacles_[i].pos_m;
  const auto near = [&](const Obstacle& o) {
    return o.is_point && !o.is_front && o.id < kFillKey && norm(o.pos_m - p) <= kFollowWallReach_m;
  };
  std::size_t n = 0;
  Vec2 sum{};
  for (std::uint8_t j = 0; j < obstacle_count_; ++j) {
    if (!near(obstacles_[j])) continue;
    ++n;
    sum = sum + obstacles_[j].pos_m;
  }
  if (n < kFollowWallPoints) return false;
  const Vec2 mean = (1.0F / static_cast<float>(n)) * sum;
  float sxx = 0.0F;
  float sxy = 0.0F;
  float syy = 0.0F;
  for (std::uint8_t j = 0; j < obstacle_count_; ++j) {
    if (!near(obstacles_[j])) continue;
    const Vec2 d = obstacles_[j].pos_m - mean;
    sxx += d.x * d.x;
    sxy += d.x * d.y;
    syy += d.y * d.y;
  }
  const float inv = 1.0F / static_cast<float>(n);
  const float half = 0.5F * (sxx - syy) * inv;
  const float mid = 0.5F * (sxx + syy) * inv;
  const float r = std::sqrt(half * half + sxy * sxy * inv * inv);
  if (!(mid - r <= kFollowWallThick_m * kFollowWallThick_m && mid + r >= kFollowWallLong_m * kFollowWallLong_m)) {
    return false;
  }
  // Across the desired direction (within 45 degrees of square to it), not
  // along it: a slalom's row of poles is in line too.
  const float lambda = mid + r;
  Vec2 major{sxy * inv, lambda - sxx * inv};  // (A - lambda I) null vector
  if (!(norm(major) > 1e-6F)) major = {lambda - syy * inv, sxy * inv};
  const float m = norm(major);
  if (m > 1e-6F && std::fabs(dot(major, along)) > kFollowWallAlongCos * m) return false;
  if (m > 1e-6F) {
    const Vec2 u = (1.0F / m) * major;  // the points' line
    if (!(continuous(p, u, mean) && specular_at_foot(u, mean))) return false;
  }
  if (!(reach_m > 0.0F) || !(m > 1e-6F)) return true;
  // It blocks the way (avoid_wall_follow_blocking): the path along `along`
  // crosses the line through the points within reach_m, inside the stretch
  // the points cover grown by the vehicle and its margin (not the k sigma
  // growth: a partition whose end the path clears by its margin is passed by
  // the velocity obstacles, not followed). A side wall (its line met far
  // ahead or behind) and a wall beside the path do not.
  const Vec2 u = (1.0F / m) * major;
  const float across = cross(u, along);  // sin of the path's angle to the line
  if (!(std::fabs(across) > 1e-3F)) return false;
  const float t_m = cross(u, mean) / across;  // origin + t along meets mean + s u
  if (!(t_m > 0.0F && t_m <= reach_m)) return false;
  const float s_cross = dot(t_m * along - mean, u);
  float lo = 0.0F;
  float hi = 0.0F;
  for (std::uint8_t j = 0; j < obstacle_count_; ++j) {
    if (!near(obstacles_[j])) continue;
    const float a = dot(obstacles_[j].pos_m - mean, u);
    lo = a < lo ? a : lo;
    hi = a > hi ? a : hi;
  }
  const float clear_m = config_.vehicle_radius_m + config_.safety_margin_m;
  return s_cross >= lo - clear_m && s_cross <= hi + clear_m;
}

Vec2 Planner::wall_follow(Vec2 desired, bool& guided) noexcept {
  // The velocity obstacles choose the admissible velocity nearest the
  // desired one: in front of a wall whose end the radar has not seen that is
  // a slide along its nearest part toward whichever side looks open (the
  // far end as often as the near one: the radar sees a flat wall at its
  // specular point only), and a stop wherever the goal comes to lie behind
  // the slide (hovering is then nearer the desired velocity than going on),
  // at the wall's end too, short of the room to pass it. So a wall blocking
  // the desired direction is followed along its face on one side, chosen
  // once and kept, until the desired direction is clear of it: the side
  // whose seen end is nearer the desired line, else the one the manoeuvre
  // already turned to, else preferred_side. After wall_follow_leg_m along it
  // the other side, once, for twice that beyond where the follow began; after
  // that a stop (a wall with no way round). The speed is the desired one,
  // toward an unobserved direction at most unobserved_speed_mps (with yaw
  // hold the face's direction is one); the velocity obstacles refine it.
  guided = false;
  follow_look_ = false;
  if (!guide_enabled_ || !config_.wall_follow) {
    follow_side_ = 0;
    follow_leg_ = 0;
    return desired;
  }
  const HeadingTurn turn(heading_rad_);
  if (follow_leg_ == 1U || follow_leg_ == 2U) follow_travel_m_ += dt_s_ * dot(turn.to_world(own_), follow_dir_w_);
  const auto idle = [&]() {
    if (follow_side_ != 0 && ++follow_idle_steps_ > config_.side_memory_steps) {
      follow_side_ = 0;
      follow_leg_ = 0;
      follow_stuck_s_ = 0.0F;
    }
    return desired;
  };
  const float s = norm(desired);
  if (!(s > 0.05F)) return idle();
  const Vec2 g = (1.0F / s) * desired;
  float look_m = s * config_.horizon_s;
  look_m = look_m < kGuideMinLook_m ? kGuideMinLook_m : (look_m > kGuideCap_m ? kGuideCap_m : look_m);
  float blocker_m = look_m;
  const int nearest = obstacle_count_ == 0U ? -1 : nearest_static_along(g, look_m, blocker_m);
  if (nearest < 0) {
    follow_stuck_s_ = 0.0F;
    // Stopped at a wall with no way round: stopped until the desired
    // direction is seen empty (the wall's picture may fade or turn into a
    // mover while the vehicle waits in front of it).
    if (follow_leg_ >= 3U && !seen_empty(g, look_m)) {
      guided = true;
      return {0.0F, 0.0F};
    }
    return idle();
  }
  // A wall (its occupancy points), the wall being followed, or anything
  // static the vehicle has waited in front of for kFollowStuck_s (a wall
  // seen as one return, not yet judged a surface, looks like a pole).
  const bool close = blocker_m <= kFollowStart_m;
  follow_stuck_s_ = close && norm(own_) < kFollowStuckSpeed_mps ? follow_stuck_s_ + dt_s_ : 0.0F;
  if (follow_side_ == 0 &&
      !(close &&
        (is_wall(static_cast<std::uint8_t>(nearest), g, config_.wall_follow_blocking ? look_m : 0.0F) ||
         (follow_stuck_s_ >= kFollowStuck_s &&
          (!config_.wall_follow_blocking ||
           time_to_collision_s(obstacles_[nearest].pos_m, g, obstacles_[nearest].radius_base_m) <= look_m))))) {
    return desired;
  }
  follow_idle_steps_ = 0;
  if (follow_side_ == 0) {
    // The seen extent either side of the desired line, over the static
    // obstacles at the blocker's depth (within kFollowWallReach_m of it along g).
    const Vec2 left{-g.y, g.x};
    const Vec2 pb = obstacles_[nearest].pos_m;
    float ext_left_m = 0.0F;
    float ext_right_m = 0.0F;
    for (std::uint8_t i = 0; i < obstacle_count_; ++i) {
      const Obstacle& o = obstacles_[i];
      if (!static_body(o) || std::fabs(dot(o.pos_m - pb, g)) > kFollowWallReach_m) continue;
      const float l = dot(o.pos_m, left);
      if (l + o.radius_outer_m > ext_left_m) ext_left_m = l + o.radius_outer_m;
      if (o.radius_outer_m - l > ext_right_m) ext_right_m = o.radius_outer_m - l;
    }
    std::int8_t side = config_.preferred_side == PreferredSide::kRight ? -1 : 1;
    if (ext_left_m + kFollowEndMargin_m < ext_right_m) {
      side = 1;
    } else if (ext_right_m + kFollowEndMargin_m < ext_left_m) {
      side = -1;
    } else if (turn_side_ != 0) {
      side = turn_side_;
    }
    follow_side_ = side;
    ++counters_.follow_starts;
    follow_leg_ = 1;
    follow_travel_m_ = 0.0F;
    follow_leg_limit_m_ = config_.wall_follow_leg_m;
    follow_dir_w_ = {};
  }
  guided = true;
  ++counters_.follow_steps;
  // The face: the static obstacle whose grown disc is nearest.
  int face = -1;
  float face_gap_m = 0.0F;
  for (std::uint8_t i = 0; i < obstacle_count_; ++i) {
    const Obstacle& o = obstacles_[i];
    if (!static_body(o)) continue;
    const float gap_m = norm(o.pos_m) - o.radius_outer_m;
    if (face < 0 || gap_m < face_gap_m) {
      face = i;
      face_gap_m = gap_m;
    }
  }
  const Vec2 pf = obstacles_[face].pos_m;  // face >= 0: the blocker is static
  const float df = norm(pf);
  const Vec2 n = df > 1e-3F ? (1.0F / df) * pf : g;
  // The nose: the face's normal turned wall_follow_look_deg toward the way
  // along it (square on to the face once stopped), at most 90 degrees from
  // where it points now.
  const auto look = [&](float toward) {
    if (!(config_.wall_follow_look_deg > 0.0F)) return;
    // With avoid_look_travel: the way along the face kLookTravelKeep_rad off the nose (inside the
    // well-seen part of the view), the face's normal the rest of the right angle.
    const float look_rad =
        config_.look_travel ? 0.5F * kPi - kLookTravelKeep_rad : config_.wall_follow_look_deg * (kPi / 180.0F);
    float a = repeatable::atan2f(n.y, n.x) + toward * look_rad;
    const float cap = 0.5F * kPi;
    follow_look_ = true;
    follow_look_rad_ = a > cap ? cap : (a < -cap ? -cap : a);
  };
  if (follow_leg_ >= 3U) {  // followed both ways to no end: stop in front of it
    look(0.0F);
    return {0.0F, 0.0F};
  }
  const float side_f = static_cast<float>(follow_side_);
  Vec2 t{-side_f * n.y, side_f * n.x};
  const Vec2 t_w = turn.to_world(t);
  if (!(dot(follow_dir_w_, follow_dir_w_) > 0.0F)) follow_dir_w_ = t_w;
  // A corner: the face's way on turned toward the side followed (a wall
  // across the way along it). Going round the wall's end turns it the other
  // way (toward the wall), which is what the follow is for.
  const bool corner = side_f * cross(follow_dir_w_, t_w) > kFollowCornerSin;
  // With avoid_wall_follow_blind the blind travel spent along the way
  // followed ends the leg too, as its length does.
  // With avoid_blind_abeam_m, also when the cuts leave less than half its
  // speed along it: a leg ahead of abeam (round a pole's face) keeps its part
  // along the nose, which the velocity obstacles then refuse (a hover).
  const bool blind_cut = config_.wall_follow_blind && (blind_count_ > 0U || abeam_count_ > 0U);
  const float along_mps = blind_cut ? dot(limit_blind(s * t), t) : 0.0F;
  const bool blind_end =
      blind_cut && (along_mps < kFollowBlindEnd_mps || (abeam_count_ > 0U && along_mps < kFollowAbeamEndShare * s));
  if (follow_travel_m_ >= follow_leg_limit_m_ || corner || blind_end) {
    // The leg is spent, or the face turned (a corner): the other side once, then a stop.
    if (follow_leg_ == 1U) {
      ++counters_.follow_reversals;
      follow_side_ = static_cast<std::int8_t>(-follow_side_);
      follow_leg_ = 2;
      follow_leg_limit_m_ = (follow_travel_m_ > 0.0F ? follow_travel_m_ : 0.0F) + 2.0F * config_.wall_follow_leg_m;
      follow_travel_m_ = 0.0F;
      t = -1.0F * t;
      follow_dir_w_ = -1.0F * t_w;
    } else {
      ++counters_.follow_stops;
      follow_leg_ = 3;
      look(0.0F);
      return {0.0F, 0.0F};
    }
  }
  look(static_cast<float>(follow_side_));
  float vn = kFollowStandoffGain_per_s * (face_gap_m - kFollowStandoff_m);
  vn = vn > kFollowStandoffSpeed_mps ? kFollowStandoffSpeed_mps
                                     : (vn < -kFollowBackSpeed_mps ? -kFollowBackSpeed_mps : vn);
  const Vec2 v = clamp_speed(s * t + vn * n);
  // With avoid_wall_follow_blind the blind travel's stopping rule (limit_blind, in plan_vo) bounds it.
  return config_.wall_follow_blind && config_.blind_travel_m > 0.0F ? v : limit_unobserved(v);
}

void Planner::plan_vo(Vec2 desired_in, VelocityCommand& out) noexcept {
  bool guided = false;
  follow_look_ = false;
  Vec2 desired = gap_guide(desired_in, guided);
  if (!guided) desired = wall_follow(desired_in, guided);
  if (!guided) desired = guide(desired_in, guided);
  desired = limit_blind(desired);
  bool active[kMaxPlannerObstacles] = {};
  Vec2 target = desired;
  const Evaluation ev_desired = evaluate(desired);
  if (!ev_desired.admissible) {
    // Going round: the candidates at most max_speed_mps (a free flight keeps
    // its cruise; the rate limiter slows down to them at max_accel_mps2).
    const float step_limit_mps = speed_limit_mps_;
    if (speed_limit_mps_ > config_.max_speed_mps) speed_limit_mps_ = config_.max_speed_mps;
    Vec2 cand[kMaxAvoidanceCandidates];
    std::size_t n = 0;
    const auto add = [&](Vec2 v) {
      if (n < kMaxAvoidanceCandidates) cand[n++] = limit_blind(limit_near(limit_unobserved(clamp_speed(v))));
    };
    add({0.0F, 0.0F});  // braking to a hover
    add(own_);
    add(0.75F * desired);  // slowing down: the truncation cap
    add(0.5F * desired);
    add(0.25F * desired);
    for (const Vec2& d : ring_dirs_) add(speed_limit_mps_ * d);
    // The obstacles the desired velocity runs into, the nearest (surface
    // distance) first: the first kMaxPlannerConeObstacles add their cone edges.
    std::uint8_t order[kMaxPlannerObstacles];
    float gap_m[kMaxPlannerObstacles];
    std::size_t n_active = 0;
    for (std::uint8_t i = 0; i < obstacle_count_; ++i) {
      active[i] = collides_outer(obstacles_[i], desired);
      if (!active[i]) continue;
      insert_by_key(gap_m, order, n_active, norm(obstacles_[i].pos_m) - obstacles_[i].radius_outer_m, i);
    }
    bool escaped = false;  // avoid_blind_escape: from the nearest disc the vehicle is inside only
    for (std::size_t k = 0; k < n_active && k < kMaxPlannerConeObstacles; ++k) {
      const Obstacle& o = obstacles_[order[k]];
      // (avoid_growth_pass) Inside a point's growth only: the cone of its body + margin.
      const float cone_r_m = growth_only(o) ? o.radius_base_m : o.radius_outer_m;
      const ConeLegs legs = cone_legs(o.pos_m, cone_r_m * kLegPushFactor + kLegPush_m);
      if (legs.valid) {
        // The closest point of each leg (apex at the obstacle's velocity);
        // past the speed limit, where the leg meets the speed circle.
        for (const Vec2 dir : {legs.left, legs.right}) {
          Vec2 q = project_on_ray(desired, o.vel_mps, dir);
          if (norm(q) > speed_limit_mps_) {
            const float bb = dot(o.vel_mps, dir);
            const float cc = dot(o.vel_mps, o.vel_mps) - speed_limit_mps_ * speed_limit_mps_;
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
        add(o.vel_mps - speed_limit_mps_ * u);
        if (config_.blind_escape && blind_count_ > 0U && !o.is_point && !escaped && n < kMaxAvoidanceCandidates) {
          escaped = true;
          // The escape from a known obstacle outranks the blind travel:
          // straight away from it, slow, without its limit (only while inside
          // the disc, so no farther than out of it; not the least escape
          // speed, which only nears the edge: depth / horizon_s).
          const float leave_mps = kLegPushFactor * escape_speed_mps(o) + kLegPush_m;
          const float s = leave_mps > kBlindEscape_mps ? leave_mps : kBlindEscape_mps;
          const Vec2 away = o.vel_mps - s * u;
          if (blind_m_[sector_toward(away)] < config_.blind_travel_m + kBlindEscapeExtra_m) {
            cand[n++] = limit_near(limit_unobserved(clamp_speed(away)));
          }
        }
      }
    }
    // Score: admissible candidates by distance to the desired velocity,
    // colliding ones by their latest time to collision; switching the side an
    // obstacle is passed on costs hysteresis in either case.
    bool best_admissible = false;
    bool best_outrun = false;  // avoid_mover_behind: the best so far outruns a faster mover
    float best_cost = 0.0F;
    Evaluation best_ev{};
    Vec2 best{};
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2 v = cand[k];
      const Evaluation ev = evaluate(v);
      float switches = 0.0F;
      float unpreferred = 0.0F;
      bool deferred = false;
      float in_front = 0.0F;
      bool outrun = false;
      for (std::uint8_t i = 0; i < obstacle_count_; ++i) {
        if (!active[i]) continue;
        const Obstacle& o = obstacles_[i];
        // Admissible only because the collision lies beyond the horizon?
        deferred = deferred || std::isfinite(time_to_collision_s(o.pos_m, v - o.vel_mps, o.radius_outer_m));
        if (o.is_point) continue;  // the points' side: the turn side below
        const float vo2 = dot(o.vel_mps, o.vel_mps);
        if (vo2 > kMoverSpeed_mps * kMoverSpeed_mps) {
          // A mover: where is the vehicle, relative to it, at closest approach?
          // Ahead of it (along its velocity) is passing in front.
          const Vec2 w = v - o.vel_mps;
          const float w2 = dot(w, w);
          const float t = w2 > 0.0F ? dot(o.pos_m, w) / w2 : 0.0F;
          const bool ahead = t > 0.0F && dot((t > 0.0F ? t : 0.0F) * w - o.pos_m, o.vel_mps) > 0.0F;
          if (ahead) in_front += 1.0F;
          // avoid_mover_behind: ahead of a crossing mover (not one walking
          // along the desired direction, either way) and slower along its
          // way than it is: it catches the vehicle up.
          if (config_.mover_behind && ahead && dot(v, o.vel_mps) < vo2 &&
              !(std::fabs(dot(o.vel_mps, desired)) > kFrontAlongCos * std::sqrt(vo2) * norm(desired))) {
            outrun = true;
          }
        }
        const std::int8_t s = side_of(o, v);
        const SideMemory* m = memory_for(obstacles_[i].id);
        if (m != nullptr && m->side != 0) {
          if (s != 0 && s != m->side) switches += 1.0F;
        } else {
          const std::int8_t avoid_side = config_.preferred_side == PreferredSide::kRight ? 1 : -1;
          if (s == avoid_side) unpreferred += 1.0F;
        }
      }
      // The side of the whole manoeuvre (left or right of the desired
      // velocity): switching it costs hysteresis too (walls are many points).
      const float turn = cross(desired_in, v);
      if (turn_side_ != 0 && ((turn_side_ > 0 && turn < -kTurnDeadband) || (turn_side_ < 0 && turn > kTurnDeadband))) {
        switches += 1.0F;
      }
      float cost = 0.0F;
      if (ev.admissible) {
        cost = norm(v - desired) + config_.hysteresis_mps * switches + kPreferenceCost * unpreferred +
               (deferred ? config_.defer_penalty_mps : 0.0F) + config_.front_penalty_mps * in_front;
      } else {
        // Maximise the score: lower cost is better.
        cost = -ev.score_s + config_.hysteresis_s * switches + kPreferenceCost * unpreferred;
      }
      const bool better = k == 0 || (!outrun && best_outrun) ||
                          (outrun == best_outrun && ((ev.admissible && !best_admissible) ||
                                                     (ev.admissible == best_admissible && cost < best_cost)));
      if (better) {
        best_outrun = outrun;
        best_admissible = ev.admissible;
        best_cost = cost;
        best = v;
        best_ev = ev;
      }
    }
    speed_limit_mps_ = step_limit_mps;
    target = best;
    out.avoiding = true;
    out.all_colliding = !best_admissible && !best_ev.front_only;
    out.threat_track_id = best_admissible ? ev_desired.worst_id : best_ev.worst_id;
  }
  if (guided) out.avoiding = true;
  look_travel(target);
  out.look = follow_look_;
  out.look_rad = follow_look_ ? follow_look_rad_ : 0.0F;
  if (out.look) ++counters_.look_steps;
  // Remember the side of the manoeuvre, and of every object the desired velocity runs into.
  const float turn = cross(desired_in, target);
  const std::int8_t turn_now = turn > kTurnDeadband ? 1 : (turn < -kTurnDeadband ? -1 : 0);
  if (out.avoiding && turn_now != 0) {
    if (turn_side_ != 0 && turn_now != turn_side_) ++counters_.side_switches;
    turn_side_ = turn_now;
    turn_idle_steps_ = 0;
  } else if (turn_side_ != 0 && ++turn_idle_steps_ > config_.side_memory_steps) {
    turn_side_ = 0;
  }
  for (std::uint8_t i = 0; i < obstacle_count_; ++i) {
    if (!active[i] || obstacles_[i].is_point) continue;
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
    for (std::uint8_t i = 0; i < obstacle_count_; ++i) {
      seen = seen || (active[i] && !obstacles_[i].is_point && obstacles_[i].id == m.id);
    }
    if (!seen && ++m.idle_steps > config_.side_memory_steps) m = {};
  }
  const Vec2 v = rate_limit(target);
  out.vx_mps = v.x;
  out.vy_mps = v.y;
  const Evaluation ev_out = evaluate(v);
  out.min_ttc_s =
      ev_out.admissible || ev_out.front_only ? kNoCollision_s : (ev_out.score_s > 0.0F ? ev_out.score_s : 0.0F);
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
