#pragma once
/// @file
/// The avoidance planner: from the tracker's confirmed tracks, the vehicle's
/// own velocity and the desired velocity (pilot's or mission's), the velocity
/// to fly this control step. Two modes (docs/method.md section 4):
///  - kVelocityObstacle: a truncated velocity obstacle for every confirmed
///    track; the admissible velocity closest to the desired one inside the
///    speed limit (with hysteresis on the side each obstacle is passed, and a
///    penalty for merely postponing a collision beyond the horizon); when
///    every choice collides, the one with the latest time to collision
///    (braking is a candidate). Inside a grown disc a velocity is admissible
///    only if it leaves fast enough to be out within the horizon; otherwise
///    the least closing speed is the least bad.
///    The output moves from the previous command (from the measured own
///    velocity after a gap) toward that choice by at most max_accel * dt per
///    step: the reachable set of this control period.
///    (Restricting the choice itself to that small disc, 4 cm/s at 50 Hz,
///    makes it greedy: on a head-on approach it creeps to a stop against the
///    truncation cap instead of going round.)
///  - kSidestep: the paper's baseline. On an imminent collision with the
///    nearest obstacle, stop going forward and translate sideways, away from
///    it, by a configured distance; then resume the desired velocity.
/// Body frame throughout (x forward, y left), SI units. Tentative tracks are
/// ignored. No heap; every loop bounded by kMaxPlannerObstacles / kMaxAvoidanceCandidates.

#include <cstdint>

#include "avoidance/velocity_obstacle.hpp"
#include "common/capacities.hpp"
#include "tracking/track.hpp"
#include "tracking/world_model.hpp"

namespace radavoid::avoidance {

enum class PlannerMode : std::uint8_t {
  kVelocityObstacle = 0,
  kSidestep = 1,
};

/// Side preferred when the geometry gives no reason to choose (a symmetric
/// head-on approach). The paper's example turns right.
enum class PreferredSide : std::uint8_t {
  kRight = 0,
  kLeft = 1,
};

/// Key names in brackets (kPlannerLimits' fields have no key yet); each field's
/// range: planner_keys.hpp, checked by init() with the rules joining fields.
struct PlannerConfig {
  PlannerMode mode = PlannerMode::kVelocityObstacle;  ///< [avoid_mode = vo | sidestep]
  float vehicle_radius_m = 0.15F;                     ///< [vehicle_radius_m]
  float obstacle_radius_m = 0.25F;                    ///< [obstacle_radius_m] tracks carry no size (poles: 0.25)
  float safety_margin_m = 0.2F;                       ///< [safety_margin_m]
  float k_sigma = 2.0F;                               ///< [avoid_k_sigma] growth per position sigma
  float horizon_s = 3.0F;                             ///< [avoid_horizon_s] truncation of the obstacles
  /// [max_speed_mps] the largest commanded speed, and the speed of the
  /// avoidance's candidate ring; with follow_cruise a desired velocity
  /// faster than this (the mission's cruise speed) raises the step's limit to
  /// its speed while it passes every obstacle with room to spare: the planner
  /// does not make a free flight slower than its cruise.
  float max_speed_mps = 1.0F;
  /// [avoid_follow_cruise] the step's speed limit follows a desired speed
  /// above max_speed_mps in free space (off: every command at most
  /// max_speed_mps).
  bool follow_cruise = false;
  float max_accel_mps2 = 2.0F;   ///< [max_accel_mps2] reachable set = |v - v_own| <= a dt
  float max_dt_s = 0.2F;         ///< [avoid_max_dt_s] a longer step is invalid input
  float hysteresis_mps = 0.15F;  ///< [avoid_hysteresis_mps] cost added for switching side
  float hysteresis_s = 0.3F;     ///< [avoid_hysteresis_ttc_s] same when every choice collides
  /// [avoid_defer_penalty_mps] cost added to a velocity that is
  /// admissible only because its collision lies beyond the horizon (it still
  /// heads for an obstacle the desired velocity runs into). Without it the
  /// closest admissible velocity is often "slow down", and the vehicle creeps
  /// up to the obstacle and stops instead of going round.
  float defer_penalty_mps = 0.5F;
  /// [avoid_front_penalty_mps] cost added to a velocity that passes a mover
  /// (over 0.3 m/s) in front of it: a crossing person is passed behind.
  float front_penalty_mps = 0.6F;
  /// [avoid_mover_headway_s] a mover (over 0.3 m/s) is grown along its
  /// velocity by the path it walks in this time (discs at its predicted
  /// positions, not reaching the vehicle): a velocity that crosses its path
  /// ahead of it with less headway collides, so it is passed behind (its
  /// velocity obstacle widened on the side toward which it moves). 0: off.
  float mover_headway_s = 1.0F;
  /// [avoid_mover_behind] a velocity whose component along a crossing
  /// mover's direction of travel (over 0.3 m/s, more than 45 degrees off the
  /// desired direction, one the desired velocity runs into) is smaller than
  /// the mover's speed, and which puts the vehicle ahead of it at closest
  /// approach, ranks below every other candidate, admissible or not: the
  /// mover is passed behind or waited for, never outrun by a slower vehicle
  /// (the front penalty binds among admissible candidates only, and a
  /// track's velocity error can leave the pass in front the only one).
  /// On: `crossing` 100 % on three seeds of 100 trials (99 / 100 / 97 off),
  /// the other sets level (docs/method.md).
  bool mover_behind = true;
  /// [avoid_unobserved_age_s] a direction (world sector) the radar has not
  /// had in view for longer than this is unobserved ...
  float unobserved_age_s = 1.5F;
  /// [avoid_unobserved_speed_mps] ... and no velocity toward it is faster than this.
  float unobserved_speed_mps = 0.3F;
  std::uint16_t side_memory_steps = 50;                  ///< [avoid_side_memory] steps a side is remembered
  PreferredSide preferred_side = PreferredSide::kRight;  ///< [avoid_preferred_side]
  bool use_exact_ellipse = true;  ///< [avoid_exact_ellipse]: refine anisotropic tracks with libccd
  /// [avoid_way_round] (off by default: with the radar's picture it still loses on
  /// `wall` and `doorway`) world path: a wall (occupancy points) blocking the
  /// desired direction within the look-ahead is gone round by the open
  /// direction that gets farthest along the desired one (docs/method.md section 4).
  bool way_round = false;
  /// [avoid_gap_guide] world path: when the occupancy's points of a wall (a
  /// point with a filled neighbour; a lone point is the velocity obstacles'
  /// alone) block the desired direction, fly through the best opening (a gap
  /// between two static obstacles at least 2 (vehicle_radius_m +
  /// safety_margin_m) wide, tested on the obstacles themselves, the discs in
  /// the passage's way shrunk to it; or a wall's end, passed outside the last
  /// obstacle's grown disc) along a passage clear of every static obstacle
  /// (docs/method.md section 4).
  bool gap_guide = false;
  /// [avoid_gap_seen_empty] the gap guide's openings (and wall ends) only
  /// where the world model's seen-empty record of their direction is younger
  /// than seen_empty_age_s and reaches past them (kGapBeyond_m): a gap is
  /// one the radar looked through, not one where nothing looked.
  bool gap_seen_empty = false;
  /// [avoid_seen_empty_speed] world path: no velocity toward a direction
  /// faster than stops (at half max_accel_mps2) within its seen-empty range
  /// less the vehicle and its margin; a record older than seen_empty_age_s
  /// allows unobserved_speed_mps only (the vehicle slows to look first).
  bool seen_empty_speed = false;
  float seen_empty_age_s = 3.0F;  ///< [avoid_seen_empty_age_s]
  /// [avoid_blind_travel_m] world path (part `collide`): no velocity toward a
  /// direction (world sector) faster than stops (at half max_accel_mps2)
  /// within this distance of where the vehicle was when that direction was
  /// last in the radar's view (the world model's blind_m): the vehicle never
  /// flies farther than this into what it has not looked at (a wall beside it,
  /// parallel to its path, returns only square on, outside the view). 0: off.
  float blind_travel_m = 1.6F;
  /// [avoid_wall_follow] world path: when a wall (four or more occupancy
  /// points in line about the obstacle blocking the desired direction, or
  /// anything static the vehicle has waited in front of for 2 s) blocks it,
  /// follow the wall along its face on one side, chosen once (the side whose
  /// seen end is nearer the desired line, else the side already turned to,
  /// else preferred_side) and kept, at the desired speed (toward an
  /// unobserved direction at most unobserved_speed_mps), until the desired
  /// direction is clear of it; after wall_follow_leg_m along it the other
  /// side once, and after that leg a stop (a wall with no way round)
  /// (docs/method.md section 4).
  bool wall_follow = false;
  float wall_follow_leg_m = 1.5F;  ///< [avoid_wall_follow_leg_m] the first side's leg, m
  /// [avoid_wall_follow_look_deg] while following, the nose is asked to turn
  /// this far from the face's normal toward the way it follows
  /// (VelocityCommand::look): with the 65 degree half view both the wall's
  /// foot and the way along it are then in view, so the way along it is
  /// observed and flown at the desired speed. 0: the heading stays held.
  float wall_follow_look_deg = 35.0F;
  /// [avoid_wall_follow_blocking] (part `lookfirst`) the wall follow starts
  /// only at a wall that blocks the way: the desired path crosses the line of
  /// its points within the look-ahead, inside the stretch they cover grown by
  /// the vehicle and its margin (not a side wall along the path, not a
  /// partition whose end the path clears); waited in front of something
  /// static (a wall seen as one return), only when the path meets its body
  /// with the margin (not its sigma growth) within the look-ahead.
  bool wall_follow_blocking = false;
  /// [avoid_look_travel] (part `lookfirst`) world path: a velocity toward a
  /// direction not in view, held at unobserved_speed_mps, asks the nose to
  /// turn toward it (VelocityCommand::look) until that direction is
  /// kLookTravelKeep_rad off the nose, inside the view, and keeps asking while
  /// the vehicle travels that way: it looks before it flies sideways fast
  /// (the look ends when the travel slows or turns ahead, and the heading
  /// comes back to the held one).
  bool look_travel = false;
  /// [avoid_wall_follow_blind] (part `wallside`) with blind_travel_m > 0:
  /// the wall follow's leg also ends where the blind travel stops it (the
  /// way along the face flown so far into what the radar has not looked at
  /// that what is left of blind_travel_m stops almost nothing: the other
  /// side, then a stop), and its speed along the face is the desired one,
  /// bounded by the blind travel's stopping rule instead of
  /// unobserved_speed_mps. The radar does not see where a flat wall ends (its
  /// specular point slides with the vehicle), so the side is a guess: this
  /// keeps a wrong guess short (a side wall never looked at is not reached)
  /// and a right one quick.
  bool wall_follow_blind = false;
  /// [avoid_blind_escape] (part `wallside`) with blind_travel_m > 0: inside
  /// an obstacle's grown disc (the nearest such, not a point), the velocity
  /// obstacles may also leave it straight away from it toward a sector whose
  /// blind travel is spent (slowly: 0.2 m/s, or the least speed that leaves
  /// within the horizon if higher; only while inside, so no farther than its
  /// edge, and only up to 0.2 m past blind_travel_m that way):
  /// the escape from a known obstacle outranks the blind-travel limit, which
  /// otherwise holds the vehicle hovering inside the disc.
  bool blind_escape = false;
  /// [avoid_blind_near_m] (part `blindleg`) with blind_travel_m > 0: a
  /// sector's blind travel binds only while something the view holds (an
  /// object, a remembered occupancy point, a fill) lies within this distance
  /// of the vehicle and within 60 degrees of that sector's direction: a
  /// forward-left leg round a pole, flown in view, is not cut back into the
  /// pole's cone by an abeam sector with nothing near on that side. 0: every
  /// spent sector binds (as before).
  float blind_near_m = 0.0F;
  /// [avoid_blind_in_view_deg] (part `blindleg`) with blind_travel_m > 0:
  /// a velocity within this angle of the nose (flying into what is in view)
  /// passes the blind-travel limit uncut. 0: off.
  float blind_in_view_deg = 45.0F;
  /// [avoid_blind_abeam_m] (part `abeam`) with blind_in_view_deg: a velocity
  /// the in-view rule passes still has its sideways part (along the body's
  /// left or right) cut to what stops (at half max_accel_mps2) within this
  /// distance of the sideways travel since that side was last in the
  /// radar's view (the world model's blind_m read at the heading +-90
  /// degrees, not at a sector's centre); and a wall follow's leg with
  /// avoid_wall_follow_blind ends when the cuts leave it less than half its
  /// speed. A side wall parallel to the path returns only square on, abeam:
  /// flying forward-diagonally into it is flying into what was never seen,
  /// however close to the nose the velocity points (room seed 3 with the
  /// blind leg: side walls hit at 28-44 degrees off the nose). 0: off.
  float blind_abeam_m = 0.0F;
  /// [avoid_growth_pass] inside an occupancy point's disc grown by its sigma
  /// (k_sigma x sigma) but outside its body + vehicle + margin, with another
  /// such point on the opposite side (more than 120 degrees off: a passage
  /// between them), a velocity is admissible when its path keeps out of
  /// that ungrown disc over the horizon: the growth is not escaped. A
  /// doorway's jambs leave the view as the vehicle reaches the wall and their
  /// sigma grows with the own-velocity error (0.1 -> 0.37 m in 1.8 s) until
  /// their grown discs take the vehicle in from both sides; off, only leaving
  /// one fast enough is admissible: the vehicle backs out of the doorway, the
  /// jambs come into view, it goes in again, and so on (oracle doorway trial
  /// 62 of seed 1, 30 s). One point's growth alone (sliding along a wall) is
  /// escaped as before: there the margin hides a misplaced wall end.
  bool growth_pass = false;
  /// [avoid_passage_open] an opening: two occupancy points (not fills) among
  /// the kPlannerPassagePoints nearest whose bodies + vehicle + margins leave
  /// at least kPassageMinOpen_m between them, at most kPassageMaxSpan_m
  /// apart, with no other of those points' or fills' body + vehicle + margin
  /// on the line between them, its middle's direction seen empty (recently,
  /// avoid_seen_empty_age_s) to kPassageBeyond_m past it. Of that opening (the width its ungrown discs
  /// leave) this fraction is kept open as the points grow: the two points'
  /// grown discs are cut to their body + vehicle + margin + (1 - this) x half
  /// the opening, and every point or fill within kPassageBeside_m of either
  /// reaches no farther into the opening than that one's cut disc. The
  /// opening is found on the ungrown discs, so once found it stays found
  /// while its points' sigma grows (a doorway's jambs out of view: 0.1 ->
  /// 0.37 m in 1.8 s, their grown discs and their neighbours' closing the
  /// gap from both sides). 0: off; 1: only the bodies + margins bind there.
  float passage_open = 0.0F;
  // Sidestep mode (the paper's values: trigger 2 s, 0.5 m/s, about 1 m).
  float sidestep_trigger_s = 2.0F;   ///< [sidestep_trigger_s] time to collision that triggers
  float sidestep_distance_m = 1.0F;  ///< [sidestep_distance_m]
  float sidestep_speed_mps = 0.5F;   ///< [sidestep_speed_mps] at most max_speed_mps
};

enum class [[nodiscard]] PlannerStatus : std::uint8_t{
    kOk = 0,          ///< `out` holds a valid velocity
    kInvalidConfig,   ///< init(): a value outside its documented range; the planner stays unusable
    kNotInitialised,  ///< process() before a successful init(); out.valid = false
    kInvalidInput,    ///< non-finite or out-of-range input (a confirmed track, a velocity, dt);
                      ///< out.valid = false ("no command"), counted in counters().invalid_input
};

/// The planner's output for one control step.
struct VelocityCommand {
  float vx_mps = 0.0F;  ///< body frame
  float vy_mps = 0.0F;
  bool valid = false;     ///< false: "no command"
  bool avoiding = false;  ///< differs from the desired velocity because of an obstacle
  /// VO: no admissible choice; this one collides latest (with avoid_mover_behind
  /// also when the only admissible ones outran a crossing mover)
  bool all_colliding = false;
  float min_ttc_s = kNoCollision_s;   ///< time to collision of the chosen velocity (inf: none in horizon)
  std::uint16_t threat_track_id = 0;  ///< the track that constrains the choice (when avoiding)
  /// The wall follow asks the nose to look where it goes: the nose's wanted
  /// direction relative to its current one, rad, positive to the left
  /// (counter-clockwise seen from above), at most 90 degrees either way.
  bool look = false;
  float look_rad = 0.0F;
  std::uint64_t timestamp_us = 0;  ///< the track list's timestamp
};

struct PlannerCounters {
  std::uint32_t steps = 0;
  std::uint32_t invalid_input = 0;  ///< steps refused for bad input
  std::uint32_t avoiding_steps = 0;
  std::uint32_t all_colliding_steps = 0;
  std::uint32_t ccd_checks = 0;            ///< exact libccd checks run
  std::uint32_t ccd_budget_exhausted = 0;  ///< undecided checks counted as collisions (budget spent)
  std::uint32_t sidesteps = 0;             ///< sidestep manoeuvres started
  std::uint32_t side_switches = 0;         ///< VO: the manoeuvre's side flipped while avoiding
  std::uint32_t near_brake_steps = 0;      ///< steps braked for near-range evidence (a clipped frame)
  std::uint32_t guided_steps = 0;          ///< world path: the desired direction blocked, the way round flown
  std::uint32_t guide_side_switches = 0;   ///< the way round's side flipped
  std::uint32_t gap_steps = 0;             ///< gap guide: steps flown toward an opening
  std::uint32_t gap_switches = 0;          ///< gap guide: the opening changed while one was followed
  std::uint32_t mover_fronts = 0;          ///< discs added at movers' predicted positions (avoid_mover_headway_s)
  std::uint32_t mover_fronts_full = 0;     ///< movers whose front discs found no room (kMaxPlannerObstacles)
  std::uint32_t passage_steps = 0;         ///< avoid_passage_open: steps with a disc cut beside an opening
  // Part "wallend" (avoid_wall_follow):
  std::uint32_t follow_steps = 0;      ///< steps flown along a wall blocking the desired direction
  std::uint32_t follow_reversals = 0;  ///< the followed side given up for the other (leg spent, or a corner)
  std::uint32_t follow_stops = 0;      ///< walls followed both ways to no end: stopped in front of them
  // Part "lookfirst":
  std::uint32_t follow_starts = 0;  ///< wall follows started (a side chosen)
  std::uint32_t travel_looks = 0;   ///< looks toward the travel started (avoid_look_travel)
  std::uint32_t look_steps = 0;     ///< steps with a look request (wall follow or travel)
};

class Planner {
 public:
  /// Checks and stores the configuration; resets every state.
  PlannerStatus init(const PlannerConfig& config) noexcept;

  /// One control step. `own_velocity_mps` is the vehicle's measured velocity,
  /// `desired_velocity_mps` what the pilot or mission asks for (the step's
  /// speed limit: max_speed_mps, or its own speed when faster, up to 20 m/s), `dt_s` the time since the previous step
  /// (0, max_dt_s]. Never allocates; on any status but kOk, out.valid is false.
  PlannerStatus process(const tracking::TrackList& tracks, Vec2 own_velocity_mps, Vec2 desired_velocity_mps, float dt_s,
                        VelocityCommand& out) noexcept;
  /// The same on the world model's view: a velocity obstacle for every
  /// remembered object and every occupancy point (the gap between
  /// neighbouring sectors' points up to 1 m filled, so a wall is one
  /// obstacle); no velocity faster than unobserved_speed_mps toward a
  /// direction not in view for unobserved_age_s; no forward speed while the
  /// view reports near-range evidence (a clipped frame). The firmware's path.
  PlannerStatus process(const tracking::WorldView& world, Vec2 own_velocity_mps, Vec2 desired_velocity_mps, float dt_s,
                        VelocityCommand& out) noexcept;

  /// Forgets the remembered sides, any sidestep in progress and the previous
  /// command (for example when the pilot re-engages the override).
  void reset() noexcept;

  [[nodiscard]] const PlannerCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] bool sidestep_active() const noexcept { return sidestep_.active; }

 private:
  /// One confirmed track prepared for the checks.
  struct Obstacle {
    Vec2 pos_m;            ///< centre relative to the vehicle
    Vec2 vel_mps;          ///< the obstacle's own velocity
    float radius_base_m;   ///< vehicle + obstacle + margin
    float radius_outer_m;  ///< vehicle + obstacle + margin + k * largest sigma
    float radius_inner_m;  ///< vehicle + obstacle + margin + k * smallest sigma
    float cov_m2[2][2];
    std::uint16_t id;
    bool anisotropic;  ///< the two differ enough for the exact ellipse check to matter
    bool is_point;     ///< an occupancy point (no side memory of its own)
    bool is_front;     ///< a mover's predicted position (add_mover_fronts): blocks, never ranks a collision
    bool surface;      ///< the world model's surface evidence (tracking::WorldObstacle::surface)
    bool growth_pass;  ///< avoid_growth_pass this step: only its body + vehicle + margin decides (prepare_growth)
  };

  struct SideMemory {
    std::uint16_t id = 0;
    std::int8_t side = 0;  ///< +1: obstacle passed on the vehicle's right (vehicle goes left), -1, 0 free
    std::uint16_t idle_steps = 0;
    bool used = false;
  };
  struct Sidestep {
    bool active = false;
    float side = 0.0F;  ///< +1 left, -1 right (body y)
    float travelled_m = 0.0F;
    float elapsed_s = 0.0F;
    std::uint16_t track_id = 0;
  };
  struct Evaluation {
    bool admissible = true;
    float score_s = kNoCollision_s;  ///< min over obstacles: ttc, or minus the closing speed inside
    std::uint16_t worst_id = 0;
    bool front_only = false;  ///< inadmissible only for movers' front discs: score_s = horizon + their ttc
  };

  /// surface: the world model's surface evidence (tracking::WorldObstacle::surface).
  [[nodiscard]] bool add_obstacle(Vec2 p, Vec2 v, const float cov[2][2], float radius_m, std::uint16_t id,
                                  bool is_point, bool surface = false) noexcept;
  [[nodiscard]] PlannerStatus refuse() noexcept;
  void add_mover_fronts(Vec2 desired) noexcept;
  [[nodiscard]] PlannerStatus run(Vec2 own, Vec2 desired, float dt_s, std::uint64_t timestamp_us,
                                  VelocityCommand& out) noexcept;
  [[nodiscard]] Vec2 limit_unobserved(Vec2 v) const noexcept;
  [[nodiscard]] Vec2 limit_near(Vec2 v) const noexcept;
  /// Blind travel (avoid_blind_travel_m): the sectors that bind this step, from blind_m_.
  void prepare_blind() noexcept;
  /// v with its component toward each binding sector cut to what stops within the rest of the distance.
  [[nodiscard]] Vec2 limit_blind(Vec2 v) const noexcept;
  /// avoid_blind_abeam_m: the sideways travel toward body direction angle a_rad (world, rad) since seen.
  [[nodiscard]] float blind_toward(float a_rad) const noexcept;
  /// avoid_blind_near_m: an obstacle within blind_near_m toward `dir` (body frame, unit).
  [[nodiscard]] bool something_near_toward(Vec2 dir) const noexcept;
  [[nodiscard]] bool unobserved(Vec2 v) const noexcept;
  /// The world sector the body direction v points into.
  [[nodiscard]] std::size_t sector_toward(Vec2 v) const noexcept;
  /// Whether the direction of p was seen empty, recently, at least to range_m (true without directions).
  [[nodiscard]] bool seen_empty(Vec2 p, float range_m) const noexcept;
  [[nodiscard]] Vec2 guide(Vec2 desired, bool& guided) noexcept;
  [[nodiscard]] Vec2 gap_guide(Vec2 desired, bool& guided) noexcept;
  /// The wall follow (avoid_wall_follow): the velocity along the wall that
  /// blocks the desired direction, or `desired` (guided false).
  [[nodiscard]] Vec2 wall_follow(Vec2 desired, bool& guided) noexcept;
  /// The look toward the travel v (avoid_look_travel): sets this step's look request.
  void look_travel(Vec2 v) noexcept;
  /// Whether the static obstacle i is part of a wall: kFollowWallPoints
  /// occupancy points within kFollowWallReach_m of it, on a line across
  /// the unit direction `along` (the desired one).
  /// With reach_m > 0 (avoid_wall_follow_blocking) also: the path along
  /// `along` crosses their line within reach_m, inside the stretch they cover
  /// (grown by the vehicle and its margin).
  [[nodiscard]] bool is_wall(std::uint8_t i, Vec2 along, float reach_m) const noexcept;
  /// is_wall: the line's occupancy points within kFollowWallReach_m of p
  /// (and the static objects on it) leave no gap along it (unit u through
  /// mean) the vehicle with its margin either side could pass.
  /// A static obstacle's own disc: not a mover's front disc, not faster than kMoverSpeed_mps.
  [[nodiscard]] static bool static_body(const Obstacle& o) noexcept;
  [[nodiscard]] bool continuous(Vec2 p, Vec2 u, Vec2 mean) const noexcept;
  /// is_wall: with surface points on the line, a surface object at the foot
  /// of the perpendicular from the vehicle (a specular point, not a glint).
  [[nodiscard]] bool specular_at_foot(Vec2 u, Vec2 mean) const noexcept;
  /// The index of the nearest static obstacle whose grown disc the unit
  /// direction g enters within look_m (-1: none) and that distance (look_m: none).
  [[nodiscard]] int nearest_static_along(Vec2 g, float look_m, float& distance_m) const noexcept;
  [[nodiscard]] float free_distance_m(Vec2 u, float cap_m) const noexcept;
  [[nodiscard]] Vec2 clamp_speed(Vec2 v) const noexcept;
  void set_speed_limit(Vec2 desired_mps) noexcept;
  [[nodiscard]] Vec2 limit_raised_speed(Vec2 desired) const noexcept;
  [[nodiscard]] Vec2 rate_limit(Vec2 target) const noexcept;
  [[nodiscard]] float escape_speed_mps(const Obstacle& o) const noexcept;
  /// avoid_growth_pass: marks the occupancy points whose grown disc holds the
  /// vehicle, their ungrown one not, that have such a point on the opposite
  /// side (more than kGrowthOpposite off their direction): a passage.
  void prepare_growth() noexcept;
  [[nodiscard]] static bool growth_only(const Obstacle& o) noexcept { return o.growth_pass; }
  /// avoid_passage_open: finds the openings between occupancy points and
  /// cuts the grown discs beside them (PlannerConfig::passage_open).
  void prepare_passage() noexcept;
  [[nodiscard]] bool collides_outer(const Obstacle& o, Vec2 v) const noexcept;
  [[nodiscard]] Evaluation evaluate(Vec2 v) noexcept;
  [[nodiscard]] std::int8_t side_of(const Obstacle& o, Vec2 v) const noexcept;
  [[nodiscard]] SideMemory* memory_for(std::uint16_t id) noexcept;
  void plan_vo(Vec2 desired, VelocityCommand& out) noexcept;
  void plan_sidestep(Vec2 desired, float dt_s, VelocityCommand& out) noexcept;

  PlannerConfig config_{};
  bool initialised_ = false;
  PlannerCounters counters_{};
  Obstacle obstacles_[kMaxPlannerObstacles]{};
  std::uint8_t obstacle_count_ = 0;
  SideMemory sides_[kMaxTracks]{};
  Sidestep sidestep_{};
  Vec2 ring_dirs_[kAvoidanceRingSamples]{};
  Vec2 guide_dirs_[kPlannerGuideDirections]{};  ///< (cos, sin) of the fan's offsets from the desired direction
  bool guide_enabled_ = false;                  ///< the way round: world path only
  std::int8_t guide_side_ = 0;                  ///< the way round's side: +1 left of the desired direction, -1 right
  std::uint16_t guide_idle_steps_ = 0;
  std::uint16_t guide_key_ = 0;  ///< the obstacle blocking the desired direction when the side was chosen
  bool gap_active_ = false;      ///< gap guide: an opening is being flown through
  std::int8_t gap_side_ = 0;     ///< its side: +1 left of the desired direction, -1 right
  Vec2 gap_centre_w_{};          ///< its centre relative to the vehicle, world-aligned axes (predicted each step)
  // The wall follow's state (part "wallend").
  std::int8_t follow_side_ = 0;          ///< +1: along the wall to the left of the desired direction, -1 right, 0 none
  std::uint8_t follow_leg_ = 0;          ///< 1 the first side, 2 the other, 3 stopped (no way round found)
  float follow_travel_m_ = 0.0F;         ///< flown along the leg's direction since it began
  float follow_leg_limit_m_ = 0.0F;      ///< the leg ends after this
  Vec2 follow_dir_w_{};                  ///< the leg's direction along the wall, world-aligned axes
  std::uint16_t follow_idle_steps_ = 0;  ///< steps with no wall in the desired direction
  float follow_stuck_s_ = 0.0F;          ///< waited in front of a static obstacle (kFollowStuck_s)
  bool follow_look_ = false;             ///< this step's look request (VelocityCommand::look)
  float follow_look_rad_ = 0.0F;
  bool travel_look_ = false;   ///< avoid_look_travel: the nose is turned toward the travel (held while it lasts)
  bool look_allowed_ = false;  ///< this step: avoid_look_travel on, world path, no mover near
  float dt_s_ = 0.0F;
  Vec2 own_{};
  Vec2 last_cmd_{};          ///< previous output (the rate limiter's reference)
  bool last_valid_ = false;  ///< the previous step gave a command
  float dv_max_mps_ = 0.0F;
  float speed_limit_mps_ = 0.0F;  ///< this step's: max_speed_mps, or the desired speed when faster
  std::uint32_t ccd_left_ = 0;
  std::int8_t turn_side_ = 0;  ///< the manoeuvre's side: +1 left of the desired velocity, -1 right, 0 none
  std::uint16_t turn_idle_steps_ = 0;
  bool directions_known_ = false;
  bool near_obstacle_ = false;
  float heading_rad_ = 0.0F;
  float observed_age_s_[kWorldSectors]{};
  float free_range_m_[kWorldSectors]{};  ///< the view's seen-empty record
  float free_age_s_[kWorldSectors]{};
  float blind_in_view_cos_ = 1.0F;            ///< cos(blind_in_view_deg); 1: off
  float blind_m_[kWorldSectors]{};            ///< the view's blind travel (WorldView::blind_m)
  Vec2 blind_dir_[kWorldSectors]{};           ///< this step's binding sectors: their direction, body frame
  float blind_allowed_mps_[kWorldSectors]{};  ///< ... and the largest speed along it
  std::uint8_t blind_count_ = 0;
  Vec2 abeam_dir_[2]{};           ///< avoid_blind_abeam_m: this step's binding sides (left, right), body frame
  float abeam_allowed_mps_[2]{};  ///< ... and the largest speed toward each
  std::uint8_t abeam_count_ = 0;
};

}  // namespace radavoid::avoidance
