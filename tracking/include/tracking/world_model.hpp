#pragma once
/// @file
/// The local world model (docs/method.md section 3b), between the tracker and
/// the planner: what is around the vehicle, beyond the radar's 65 degree view.
///
///  - The vehicle's pose in a world-fixed frame (the body frame at the first
///    frame), dead-reckoned from its own velocity over ground and its yaw rate
///    (OwnMotion's EgoMotion).
///  - Objects: every confirmed track is copied into the world frame and kept
///    after the tracker lets it go (it leaves the view, the frames stop). Its
///    position uncertainty grows with the time and the distance flown since
///    it was last seen; past world.max_sigma_m or world.max_age_s it is
///    forgotten. An object in full view that no track explains any more for
///    world.in_view_grace_s is gone. Each object is decided static or moving
///    from its own data: the static hypothesis (one fixed world position,
///    the weighted mean of its measurements) against the moving one (the
///    track's own motion), by the Mahalanobis residual of each new world
///    position from the static anchor, with hysteresis. A static object is
///    reported at its anchor with zero velocity over ground; a moving one at
///    the track's position, dead-reckoned with its velocity once out of view.
///  - Occupancy: kWorldSectors world-aligned polar sectors round the vehicle
///    (as PX4's OBSTACLE_DISTANCE keeps them, here with the nearest return's
///    world position and its age), filled from the detections themselves whose
///    radial velocity fits a static reflector: extended obstacles (walls) that
///    give no track. Each sector also keeps when its direction was last in
///    the radar's view (the planner refuses to fly fast into a direction not
///    seen recently).
///  - Seen empty: per sector, how far the radar last looked through it and
///    saw nothing (no return in that direction up to that range, within the
///    view), and when: the free range of a look is its nearest return in the
///    sector (any return: static, moving, a range without a direction caps
///    every sector of the view), capped by the points and objects the model
///    keeps there; out of view it shrinks with the distance flown. "No point
///    there" because nothing looked is not "seen empty".
///  - Near-range evidence: a frame the detector refused because it clipped
///    (or, with the "sat" branch's flag, a saturated frame) says something
///    strong is close ahead; it is held for world.near_hold_s.
///
/// Output: a WorldView in the body frame of this frame (the planner's input).
/// Static memory, every loop bounded by kMaxWorldObjects, kMaxTracks,
/// kMaxDetections, kWorldSectors. Portable.

#include <cstdint>

#include "common/capacities.hpp"
#include "common/physics.hpp"
#include "dsp/detection.hpp"
#include "tracking/motion.hpp"
#include "tracking/track.hpp"

namespace radavoid::tracking {

/// Key names in brackets; ranges in world_model_keys.hpp.
struct WorldModelConfig {
  float max_age_s = 6.0F;             ///< [world.max_age_s] an object unseen this long is forgotten
  float max_sigma_m = 0.6F;           ///< [world.max_sigma_m] ... or once its position sigma passes this
  float drift_per_m = 0.03F;          ///< [world.drift_per_m] position sigma growth per metre flown unseen
  float ego_corr_time_s = 0.3F;       ///< [world.ego_corr_time_s] correlation time of the own-velocity error
  float in_view_grace_s = 0.6F;       ///< [world.in_view_grace_s] in full view without a track this long: gone
  float static_gate_sq = 9.21F;       ///< [world.static_gate_sq] chi-square 2 dof 99 %: residual fits "static"
  float static_llr_threshold = 4.0F;  ///< [world.static_llr] log-likelihood ratio above which an object is static
  float static_floor_m = 0.08F;       ///< residual sigma floor of the static test (tracker bias), m
  /// [world.static_speed_mps] velocity sigma over ground of a static object's track (the own-velocity error)
  float static_speed_mps = 0.2F;
  float occupancy_static_tol_mps = 0.35F;  ///< [world.occupancy_static_tol_mps] radial-velocity fit of a static return
  float occupancy_max_range_m = 5.0F;      ///< [world.occupancy_max_range_m] farther returns are left to the tracks
  /// [world.occupancy_min_new_range_m] nearer returns only refresh points (the floor comes back from about the height)
  float occupancy_min_new_range_m = 1.4F;
  /// [world.occupancy_new_view_min_range_m] a return nearer than occupancy_min_new_range_m starts
  /// a point from this range in a sector that came into view (a turn, refused frames) where this
  /// return was already nearer than occupancy_min_new_range_m: never in view from farther, it was
  /// not seen first from farther. At or above occupancy_min_new_range_m: off.
  float occupancy_new_view_min_range_m = 0.3F;
  /// [world.occupancy_new_view_max_bearing_rad] ... and only within this far off the nose (60 deg),
  /// past 45 deg only with no confirmed point or static return of the last 0.5 s at about its range
  /// (0.3 m) past 45 deg on the other side: at the view's edge a close wall's phase wraps round
  /// (its return at -65 deg reported at +70 deg, on the side the nose turns toward, where the
  /// sectors come into view).
  float occupancy_new_view_max_bearing_rad = 1.05F;
  float occupancy_max_age_s = 10.0F;    ///< [world.occupancy_max_age_s] a sector's point unseen this long is dropped
  float occupancy_in_view_s = 1.0F;     ///< in view and not hit again this long: dropped
  float occupancy_merge_m = 0.35F;      ///< a return this close to a sector's point refreshes it
  std::uint8_t occupancy_min_hits = 3;  ///< [world.occupancy_min_hits] hits before a point is an obstacle
  /// [world.occupancy_min_snr_db] weaker returns are left out (the floor's diffuse return, not an obstacle)
  float occupancy_min_snr_db = 0.0F;
  float point_sigma_m = 0.1F;         ///< position sigma of an occupancy point when seen
  float fov_half_angle_rad = 1.134F;  ///< the radar's view (the tracker's), 65 deg
  float min_range_m = 0.3F;
  float max_range_m = 12.0F;
  float near_hold_s = 0.5F;  ///< [world.near_hold_s] near-range evidence is held this long
  /// [world.free_max_range_m] farthest range a look with no return counts as seen empty
  float free_max_range_m = 5.0F;
  /// [world.surface_test] decide tracks on a wall's specular point (sliding along it with the
  /// vehicle) surfaces: reported static, their plane's segment into the occupancy. Off: not tested.
  bool surface_test = true;
  /// [world.surface_extend_m] a surface (surface_test) continues along its plane this far beyond
  /// the specular points seen, into the occupancy, up to where its return was looked for square
  /// on and missing (its end). 0: only the stretch seen.
  float surface_extend_m = 1.0F;
  /// [world.surface_lead_m] ... at the end the vehicle's foot is nearer (the one it slides toward), at most this.
  float surface_lead_m = 0.1F;
  /// [world.surface_keep] (part `surfends`) a surface stays static and its ends stay obstacles:
  /// the track of a surface object on its plane is the surface's (at rest there, at its end or
  /// sliding on past it, it is no evidence against it; it is reported on the plane within its
  /// extent, never dead-reckoned, forgotten as a static object, continued only by a track on its
  /// plane); a track that leaves the plane starts afresh; and a surface's occupancy points
  /// outlive it as ordinary static points (its ends among them). Off: the surface's points go
  /// with it, its track decides it as before.
  bool surface_keep = false;
  /// [world.surface_range_keep] a surface object no track measures this frame is kept (as if
  /// seen: not forgotten, not gone from the view) while a detection without a direction
  /// (Detection::bearing_ambiguous, the row scan's) has a range whose circle round the vehicle
  /// crosses the surface's segment in the occupancy inside the view: the range is the
  /// wall's, wherever in the view the return came from; its points stay with it. The same for a
  /// surface whose track only predicts: kept, standing still (no velocity from the coasting
  /// track). Off: such a return keeps nothing (a wall flown at whose hits are all marked dies
  /// with its track).
  bool surface_range_keep = false;
  /// [world.surface_range_plane] ... and so does a return with its direction on the surface's
  /// plane (within 0.3 m), on its segment, in view (a new track on the wall's specular point
  /// that no longer follows the surface's object). Only with surface_range_keep.
  bool surface_range_plane = false;
  /// [world.surface_range_seen] ... and such a return resets the surface's drift and caps its
  /// position sigma at point_sigma_m (the range measured the distance to its plane; a coasting
  /// track's covariance is not the wall's), also while its track only predicts. Only with
  /// surface_range_keep.
  bool surface_range_seen = false;
  /// [world.occupancy_own_sector_pull] a return moves only its own sector's point (30 % toward
  /// it); a neighbouring sector's point within the merge distance is refreshed, not moved. Off:
  /// moved too, which walks a wall's end point along the wall away from the end (returns on one
  /// side of it only: 0.45 to 0.65 m when flying sideways toward a doorway's jamb) but draws a
  /// wall's stray radar points beyond its end back into it (the radar's `room` worse with it on:
  /// 28 % / 22 collisions against 32 % / 18 at seed 1, 25 / 32 against 38 / 21 at seed 7; the
  /// dead-reckoning drift it also corrects is 0.2 to 0.6 m in the first second, before the own
  /// velocity is known, then 0.01 to 0.04 m/s, while the pull moves points 0.1 to 0.6 m/s).
  bool occupancy_own_sector_pull = false;
  /// [world.occupancy_end_hold] a return does not move a neighbouring sector's point that ends a
  /// chain (no point within 0.6 m of it in the sector beyond, away from the return's) when that
  /// point got a return of its own sector this frame: it is refreshed, and its own returns place it.
  /// At a wall's seen end every return lies on the wall's side, and the pull walked the end point
  /// along the wall away from the end (0.45 m flying sideways toward a doorway's jamb, 0.65 m in
  /// 2 s in the oracle's doorway trial 2 of seed 1). A point without a return of its own is pulled
  /// as before: on the radar that pull draws a wall's stray points beyond its end (bearing noise)
  /// back into it (without it, as with occupancy_own_sector_pull, the end-most point lay past the
  /// end in 14 to 20 % of the frames against 8 %, and `room` lost). On the radar it never
  /// holds (a radar point seldom has a return of its own and a neighbour's within 0.35 m in one
  /// frame: every trial of the 7 sets the same, 100 trials at seed 1, wall doorway room at 7);
  /// with the oracle's returns the wall-end collisions go, and openings under 1.2 m stay shut
  /// (doorway success 69 / 65 % -> 60 / 59 %, seeds 1 / 7; wall 93 / 94 -> 100 / 98).
  bool occupancy_end_hold = false;
  /// [world.occupancy_end_keep_hits] the radar's end hold: a return neither moves nor refreshes a
  /// neighbouring sector's point that ends a chain (no confirmed point within 0.6 m of it in the
  /// sector beyond, away from the return's) once that point got this many returns of its own
  /// sector (over several frames: where returns repeatedly came); the return is its own sector's (a
  /// one-frame stray beyond a wall's end starts a point that is never confirmed). A point with
  /// fewer is pulled as before. On the radar a wall's end has at most one return within 0.7 m of it
  /// in a frame (doorway seed 1's jamb collisions: 0 or 1 in every frame the end is in view), so
  /// occupancy_end_hold (a return of its own in the same frame) never holds there. Refreshing the
  /// held point instead left the return's own sector empty (a hole in a wall ahead: room seed 1
  /// 30 % / 28 collisions against 32 / 18, most new ones into walls' middles). Measured a trade
  /// (100 trials, VO, seeds 1 / 7, keep 3: room 34/16 and 38/30 against 32/18 and 38/21,
  /// doorway 54/4 and 52/6 against 52/7 and 53/3, wall 69/1 and 72/3 against 64/2 and 76/0). 0: off.
  std::uint8_t occupancy_end_keep_hits = 0;
  /// [world.surface_points_outlive] a surface object that ends (forgotten on its age or sigma,
  /// gone from the view, decided no surface, its slot taken) leaves all its occupancy points as
  /// ordinary static points, which age from there like any other (dropped unseen in view, past
  /// occupancy_max_age_s or max_sigma_m). Off: they go in the frame it ends (surface_keep keeps
  /// its ends only). doorway seed 1 trials 7 and 76: the wall beside a jamb, 5 and 6 confirmed
  /// points, gone in one frame (forgotten on its coasting track's sigma after 1.25 s unseen;
  /// decided no surface), the vehicle then turned into it. A surface whose segment an end found
  /// since shortens still loses the points beyond that end.
  bool surface_points_outlive = false;
  /// [world.occupancy_object_refresh] a static return near a static object tracked this frame
  /// (kept out of the occupancy as that object's) still refreshes a confirmed point within the
  /// merge distance in its sector or a neighbour (not moved, no hit counted): the point is
  /// not dropped as "in view, nothing confirms it" while the object's track takes its returns.
  /// doorway seed 1 trial 42: the jamb end's point, right to 0.02 m, got no return for 3 s (a
  /// static track sat on the end and took them all), was dropped, and the track then slid off
  /// the end (decided moving): nothing was left at the end. Off: such a return is the object's only.
  bool occupancy_object_refresh = false;
  /// [world.static_forget_anchor] (part `surfends`) a static object's forgetting bound
  /// (max_sigma_m) is checked on the variance it is reported with, its anchor's, not on its last
  /// track's covariance (which grows as the track coasts out of the view: an obstacle seen for
  /// seconds was forgotten the frame its track ended). Off: the last track's.
  bool static_forget_anchor = true;
  /// [world.keep_anchor_m] (part `collide`) a static object decided moving again
  /// (its track slid off: a wall's end seen past its last specular point, a
  /// track taken over by another return) leaves its static position in the
  /// occupancy as a confirmed point when it is within this range of the
  /// vehicle: what was there is not known to be gone. 0: off.
  float keep_anchor_m = 0.0F;
};

enum class [[nodiscard]] WorldModelStatus : std::uint8_t{
    kOk = 0,
    kInvalidConfig,   ///< init(): a value outside its range; the model stays unusable
    kNotInitialised,  ///< process() before init(); output empty
    kInvalidInput,    ///< non-finite own motion or dt out of (0, 1] s: the model is reset, output empty (counted)
};

/// What the world model is given each frame besides the tracks and detections.
struct WorldInput {
  EgoMotion ego{};             ///< own velocity over ground and yaw rate (body frame)
  float dt_s = 0.05F;          ///< since the previous frame, (0, 1]
  bool frame_accepted = true;  ///< the detector accepted the frame (the view was observed)
  /// Evidence of an obstacle close ahead this frame (a clipped or saturated
  /// frame); near_range_m its range when known (0: unknown, min_range_m assumed).
  bool near_obstacle = false;
  float near_range_m = 0.0F;
};

enum class WorldObstacleKind : std::uint8_t {
  kObject = 0,  ///< a remembered track (pole, person)
  kPoint = 1,   ///< an occupancy sector's point (part of something extended)
};

/// The centre direction of world sector k (world frame, counter-clockwise from
/// the world x axis), rad in [0, 2 pi): the sectors are kWorldSectors equal
/// slices of the circle round the vehicle.
inline float world_sector_centre_rad(std::size_t k) noexcept {
  return (static_cast<float>(k) + 0.5F) * (2.0F * kPi / static_cast<float>(kWorldSectors));
}

/// The world sector holding direction a_rad (world frame, counter-clockwise
/// from the world x axis). a_rad is a heading plus a bearing or an atan2, so
/// within one turn of [0, 2 pi): wrapped by one turn; anything else (NaN, or
/// farther out) is sector 0, never an index past the end.
inline std::size_t world_sector_of_rad(float a_rad) noexcept {
  constexpr float kTwoPi = 2.0F * kPi;
  if (a_rad >= kTwoPi) a_rad -= kTwoPi;
  if (a_rad < 0.0F) a_rad += kTwoPi;
  if (!(a_rad >= 0.0F && a_rad < kTwoPi)) return 0U;
  const auto k = static_cast<std::size_t>(a_rad * (static_cast<float>(kWorldSectors) / kTwoPi));
  return k < kWorldSectors ? k : kWorldSectors - 1U;
}

/// The occupancy points' ids (WorldObstacle::id): this plus their sector;
/// the objects' ids stay below it.
inline constexpr std::uint16_t kWorldPointIdBase = 0x8000U;

/// One obstacle for the planner, body frame of this frame.
struct WorldObstacle {
  float x_m = 0.0F;
  float y_m = 0.0F;
  float vx_mps = 0.0F;  ///< over ground, body axes (0 for static)
  float vy_mps = 0.0F;
  float pos_cov_m2[2][2] = {{0.0F, 0.0F}, {0.0F, 0.0F}};
  float radius_m = 0.0F;  ///< 0: the planner's obstacle_radius_m (objects); points carry their own
  std::uint16_t id = 0;   ///< objects: 1..; points: kWorldPointIdBase + sector
  WorldObstacleKind kind = WorldObstacleKind::kObject;
  bool is_static = false;
  bool in_view = false;  ///< updated from a track this frame
  /// A surface's evidence: an object decided a wall's specular point, or a
  /// point put into the occupancy from such a surface's plane (fill_surfaces).
  bool surface = false;
};

struct WorldView {
  WorldObstacle items[kMaxWorldObstacles]{};
  std::uint8_t count = 0;
  /// Age of the last observation of each world-aligned sector, seconds
  /// (sector k covers world bearings [k, k+1) * 2 pi / kWorldSectors from the
  /// world x axis); the planner turns these into body directions with heading_rad.
  float observed_age_s[kWorldSectors]{};
  float heading_rad = 0.0F;  ///< vehicle heading in the world frame (CCW)
  bool near_obstacle = false;
  float near_range_m = 0.0F;
  bool directions_known = false;  ///< false: observed_age_s carries no information (everything allowed)
  /// Seen empty: each world-aligned sector (as observed_age_s) was looked
  /// through free_age_s ago and held no return up to free_range_m from the
  /// vehicle (shrunk since by the distance flown; 0: never seen empty).
  float free_range_m[kWorldSectors]{};
  float free_age_s[kWorldSectors]{};
  /// Blind travel: how far the vehicle has flown toward each world-aligned
  /// sector's centre direction (as observed_age_s) since that sector was last
  /// in the radar's view, m (the displacement's component along it; negative:
  /// away). 0 while in view. What lies there was never looked at from here:
  /// a wall beside the vehicle, parallel to its path, is seen only square on.
  float blind_m[kWorldSectors]{};
  std::uint64_t timestamp_us = 0;
};

struct WorldModelCounters {
  std::uint32_t frames = 0;
  std::uint32_t invalid_input = 0;
  std::uint32_t objects_created = 0;
  std::uint32_t objects_dropped_full = 0;  ///< a new object replaced the least certain one
  std::uint32_t objects_forgotten = 0;     ///< age or uncertainty bound
  std::uint32_t objects_gone = 0;          ///< in view, no track
  std::uint32_t objects_continued = 0;     ///< a new track took over an object whose track was lost
  std::uint32_t static_decisions = 0;      ///< moving -> static transitions
  std::uint32_t surface_decisions = 0;     ///< an object decided a surface's specular point
  std::uint32_t occupancy_points = 0;      ///< returns put into a sector
  std::uint32_t near_frames = 0;           ///< frames with near-range evidence
  std::uint32_t anchors_kept = 0;          ///< static positions kept as points (keep_anchor_m)
};

class WorldModel {
 public:
  WorldModelStatus init(const WorldModelConfig& config) noexcept;
  void reset() noexcept;
  /// One frame: `tracks` (the tracker's output of this frame), `detections`
  /// (this frame's; empty when refused), `in` the own motion. Writes the view.
  WorldModelStatus process(const TrackList& tracks, const dsp::DetectionList& detections, const WorldInput& in,
                           WorldView& out) noexcept;

  [[nodiscard]] const WorldModelCounters& counters() const noexcept { return counters_; }
  /// Dead-reckoned pose (world frame), for tests and logs.
  [[nodiscard]] float pose_x_m() const noexcept { return px_; }
  [[nodiscard]] float pose_y_m() const noexcept { return py_; }
  [[nodiscard]] float heading_rad() const noexcept { return psi_; }

  struct Object {
    float x_m = 0.0F;  ///< world frame: last measured (moving) position
    float y_m = 0.0F;
    float vx_mps = 0.0F;  ///< world frame, over ground
    float vy_mps = 0.0F;
    float cov_m2[2][2] = {{0.0F, 0.0F}, {0.0F, 0.0F}};  ///< at the last sighting
    float vel_var_m2ps2 = 0.0F;                         ///< per axis
    float anchor_x_m = 0.0F;                            ///< static hypothesis: the mean world position
    float anchor_y_m = 0.0F;
    float anchor_n = 0.0F;      ///< measurements in the anchor (capped)
    float prior_vx_mps = 0.0F;  ///< world frame: the velocity before a new track continued the object
    float prior_vy_mps = 0.0F;
    float prior_var_m2ps2 = 0.0F;  ///< its variance at prior_s; 0: no prior
    float prior_s = 0.0F;
    float seen_s = 0.0F;        ///< model time of the last sighting
    float odo_seen_m = 0.0F;    ///< odometer at the last sighting
    float drift_var_m2 = 0.0F;  ///< dead-reckoning variance accumulated since then
    float unseen_in_view_s = 0.0F;
    std::uint16_t track_id = 0;
    std::uint16_t id = 0;
    float static_llr = 0.0F;  ///< log-likelihood ratio static : moving (forgetting sum)
    /// The specular point of a flat surface (a wall's nearest point, which
    /// slides along it as the vehicle moves): its plane, world frame. The unit
    /// normal (from the vehicle toward the surface: the line of sight),
    /// the plane's offset along it, and the extent along the plane's tangent
    /// (-normal_y, normal_x) that the track's positions covered.
    float surface_llr = 0.0F;  ///< log-likelihood ratio specular point : static point (forgetting sum)
    float normal_x = 1.0F;
    float normal_y = 0.0F;
    float plane_m = 0.0F;
    float extent_lo_m = 0.0F;
    float extent_hi_m = 0.0F;
    float ref_x_m = 0.0F;  ///< the specular test's window: the track's world position at its start
    float ref_y_m = 0.0F;
    float ref_own_x_m = 0.0F;  ///< the vehicle's then
    float ref_own_y_m = 0.0F;
    float ref_s = 0.0F;           ///< model time then
    float radial_sum_mps = 0.0F;  ///< the window's sum of |velocity over ground along the line of sight|
    float radial_n = 0.0F;
    /// The surface's ends, along the tangent as extent_lo_m / extent_hi_m: the
    /// nearest places beyond the extent where the vehicle stood square on to
    /// the plane, in view and range, and got no return from it (the foot of
    /// its perpendicular off the surface). +-1e9: not found yet.
    float absent_lo_m = -1e9F;
    float absent_hi_m = 1e9F;
    std::uint8_t absent_frames = 0;  ///< consecutive frames square on without a return
    bool is_surface = false;         ///< decided a surface's specular point: reported as occupancy, not as an object
    bool plane_known = false;        ///< the plane fields hold a measurement
    bool measured_now = false;       ///< its track had a detection this frame
    bool is_static = false;
    bool used = false;
    bool seen_now = false;
  };
  [[nodiscard]] const Object& object(std::size_t i) const noexcept { return objects_[i]; }

 private:
  struct Sector {
    float x_m = 0.0F;  ///< world frame
    float y_m = 0.0F;
    float seen_s = 0.0F;
    float drift_var_m2 = 0.0F;
    float unseen_in_view_s = 0.0F;
    std::uint8_t hits = 0;
    bool used = false;
    std::uint16_t surface_id = 0;  ///< a surface's point (below): that surface object's id; 0: none
    float cand_x_m = 0.0F;         ///< a nearer return not confirmed yet
    float cand_y_m = 0.0F;
    std::uint8_t cand_hits = 0;
    bool surface = false;       ///< put there from a surface's plane (on its centre ray): returns refresh, not move it
    bool surface_end = false;   ///< ... at one of the ends of its segment
    std::uint8_t own_hits = 0;  ///< returns of its own sector that refreshed it (occupancy_end_keep_hits)
  };

  void dead_reckon(const WorldInput& in) noexcept;
  void update_objects(const TrackList& tracks, const dsp::DetectionList& detections) noexcept;
  [[nodiscard]] Object* continued_object(const bool (&followed)[kMaxWorldObjects], float wx_m, float wy_m,
                                         float track_var_m2) noexcept;
  void update_occupancy(const dsp::DetectionList& detections, const WorldInput& in) noexcept;
  /// This frame's static returns as update_occupancy keeps them (world position, sector), for the
  /// end hold's test.
  struct FrameReturns {
    const float* x_m = nullptr;
    const float* y_m = nullptr;
    const std::uint8_t* sector = nullptr;
    std::size_t count = 0;
  };
  /// One static return at a world position into its sector ks (sector_of(wx_m, wy_m), which the
  /// callers have at hand; range_m from the vehicle); it refreshes a point within the merge distance
  /// in its sector or, unless own_sector_only, a neighbouring one.
  /// A surface point (from the plane of the surface object surface_id, 0: none) starts a point at any range.
  /// `frame`: this frame's returns (the end hold; nullptr: no hold).
  void add_return(float wx_m, float wy_m, std::size_t ks, float range_m, bool own_sector_only,
                  std::uint16_t surface_id = 0, const FrameReturns* frame = nullptr) noexcept;
  /// The end hold (occupancy_end_hold): the point of sector k_point, a neighbour of the return's
  /// sector ks, ends a chain (no point within kContinuation_m in the sector beyond it, away from
  /// ks) and a return of `frame` in its own sector lies within the merge distance of it.
  [[nodiscard]] bool end_held(std::size_t k_point, std::size_t ks, const FrameReturns& frame) const noexcept;
  /// The point of sector k_point, a neighbour of the return's sector ks, ends a chain: no point
  /// within kContinuation_m of it in the sector beyond it, away from ks, with min_hits_beyond hits.
  [[nodiscard]] bool chain_end(std::size_t k_point, std::size_t ks, std::uint8_t min_hits_beyond) const noexcept;
  /// The points of the segment a-b on the centre rays of the sectors strictly between a's and b's.
  void fill_between(float ax_m, float ay_m, float bx_m, float by_m, std::uint16_t surface_id = 0) noexcept;
  /// The specular-point test of one object's new world position (update_objects).
  void update_surface(Object& obj, float wx_m, float wy_m) noexcept;
  /// Every surface object seen this frame: its plane's segment into the occupancy.
  void fill_surfaces() noexcept;
  /// Looks square on at each surface's plane this frame: a missing return off its extent is its end.
  void update_surface_ends(const dsp::DetectionList& detections, const WorldInput& in) noexcept;
  /// The vehicle's foot on a surface's plane: its distance to the plane along the normal, its place
  /// along the plane (as extent_lo_m / extent_hi_m), and the foot's world position.
  struct Foot {
    float d_m = 0.0F;
    float along_m = 0.0F;
    float x_m = 0.0F;
    float y_m = 0.0F;
  };
  [[nodiscard]] Foot foot_on(const Object& o) const noexcept;
  /// Decided a surface, and surfaces extended (surface_extend_m > 0): only its specular points move
  /// it, its normal stays the window's, and its return is expected only where the vehicle's foot is.
  [[nodiscard]] bool extended_surface(const Object& o) const noexcept {
    return o.is_surface && config_.surface_extend_m > 0.0F;
  }
  /// An object's return is expected this frame, the object at world (wx_m, wy_m): a surface's
  /// (with surface_extend_m) while the vehicle's foot is on its extent and in view (seen
  /// obliquely, past its end, a wall gives none), any other object's while it is in view.
  [[nodiscard]] bool return_expected(const Object& o, float wx_m, float wy_m) const noexcept;
  /// A surface's segment along its plane that fill_surfaces puts into the occupancy (as extent_lo_m).
  void surface_span(const Object& o, float& lo_m, float& hi_m) const noexcept;
  /// (surface_range_keep) A detection of `detections` without a direction whose range circle
  /// crosses the surface's segment (surface_span) at a place in view.
  [[nodiscard]] bool range_on_surface(const Object& o, const dsp::DetectionList& detections) const noexcept;
  /// (surface_range_keep) A surface kept by a return's range, tracked or not: seen now, standing
  /// still; with surface_range_seen its drift and sigma a return's too.
  void range_seen(Object& o) noexcept;
  /// (occupancy_object_refresh) A static object's return at world (wx_m, wy_m), sector ks: a confirmed point within
  /// the merge distance in ks or a neighbour is refreshed (seen now), not moved.
  void refresh_point(float wx_m, float wy_m, std::size_t ks) noexcept;
  /// The first point within the merge distance of world (wx_m, wy_m) with at least min_hits hits, in
  /// sector ks or (reach 3) either neighbour, in that order; nullptr if none.
  Sector* point_near(float wx_m, float wy_m, std::size_t ks, std::size_t reach, std::uint8_t min_hits) noexcept;
  /// A static position kept as a confirmed occupancy point (keep_anchor_m), unless its sector holds a nearer one.
  void keep_point(float wx_m, float wy_m) noexcept;
  /// A return (world position, range) past occupancy_new_view_max_bearing_rad off the nose that may be the
  /// wrapped phase of a confirmed point at about its range past that bearing on the other side.
  [[nodiscard]] bool wrap_ghost(float wx_m, float wy_m, float range_m) const noexcept;
  /// wrap_ghost's test of one reflector at world (wx_m, wy_m): past kWrapCheckBearing_rad on the other side
  /// of the return (body bearing bearing_rad), within kWrapRange_m of its range.
  [[nodiscard]] bool wraps_to(float wx_m, float wy_m, float bearing_rad, float range_m) const noexcept;
  /// The blind travel of this frame (after the view's directions are marked observed).
  void update_blind(const WorldInput& in) noexcept;
  /// The seen-empty record of this frame (after the occupancy and surfaces).
  void update_free(const dsp::DetectionList& detections, const WorldInput& in) noexcept;
  void write_view(WorldView& out) const noexcept;
  [[nodiscard]] std::size_t sector_of(float wx_m, float wy_m) const noexcept;
  [[nodiscard]] bool in_view(float wx_m, float wy_m) const noexcept;
  void to_world(float bx, float by, float& wx, float& wy) const noexcept;
  void to_body(float wx, float wy, float& bx, float& by) const noexcept;

  WorldModelConfig config_{};
  bool initialised_ = false;
  WorldModelCounters counters_{};
  float t_s_ = 0.0F;
  float dt_s_ = 0.0F;
  float px_ = 0.0F;
  float py_ = 0.0F;
  float psi_ = 0.0F;
  float cos_psi_ = 1.0F;
  float sin_psi_ = 0.0F;
  float odo_m_ = 0.0F;
  float frame_drift_var_m2_ = 0.0F;  ///< this frame's dead-reckoning variance increment
  float near_s_ = -1.0F;             ///< model time of the last near-range evidence
  float near_range_m_ = 0.0F;
  std::uint16_t next_id_ = 0;
  bool directions_known_ = false;
  Object objects_[kMaxWorldObjects]{};
  Sector sectors_[kWorldSectors]{};
  float observed_s_[kWorldSectors]{};
  float free_m_[kWorldSectors]{};  ///< seen empty to this range from the vehicle
  float free_s_[kWorldSectors]{};  ///< model time of the look that set it
  float step_m_ = 0.0F;            ///< distance flown this frame
  float step_wx_m_ = 0.0F;         ///< this frame's displacement, world frame
  float step_wy_m_ = 0.0F;
  /// The blind travel (update_blind): the distance flown toward each sector since it was last in
  /// view, along the sector's centre direction.
  float blind_m_[kWorldSectors]{};  ///< WorldView::blind_m
  /// Each sector's centre direction, a unit vector in the world frame (set in init; the blind
  /// travel and fill_between's rays).
  float sector_ux_[kWorldSectors]{};
  float sector_uy_[kWorldSectors]{};
  /// The new-view start (add_return): where the vehicle was (world frame) when each sector was last
  /// out of the view or the frame refused: it has been in view since from there (far away: in view
  /// since the start).
  float entry_x_m_[kWorldSectors]{};
  float entry_y_m_[kWorldSectors]{};
  /// The wrapped-phase test (wrap_ghost): each sector's latest static return (world frame) and its
  /// model time.
  float last_x_m_[kWorldSectors]{};
  float last_y_m_[kWorldSectors]{};
  float last_s_[kWorldSectors]{};
};

}  // namespace radavoid::tracking
