#pragma once
/// @file
/// The firmware's configuration: every stage's parameters in one struct,
/// filled from the documented key = value text (docs/configuration.md,
/// generated from the key tables) — a file on the host, the serial
/// configuration command on the board — with each key's type and range
/// checked against the stage's own key table, and the rules joining keys
/// checked by each stage's own validation.
///
/// Loading is transactional: a text with any error changes nothing.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include "avoidance/command_shaper.hpp"
#include "avoidance/planner.hpp"
#include "common/capacities.hpp"
#include "common/config_key.hpp"
#include "common/text_writer.hpp"
#include "dsp/detector.hpp"
#include "firmware/app/gain_control.hpp"
#include "firmware/msp/link.hpp"
#include "hal/fc_uart_config.hpp"
#include "hal/radar_front_end.hpp"
#include "tracking/ego_velocity.hpp"
#include "tracking/tracker.hpp"
#include "tracking/world_model.hpp"

namespace radavoid::fw::config {

/// The application's own settings (firmware/app); ranges: kAppKeys in config.cpp.
struct AppConfig {
  float cruise_speed_mps = 0.8F;              ///< [cruise_speed_mps] desired speed straight ahead (paper: 0.8)
  std::uint32_t log_health_period_ms = 1000;  ///< [log_health_period_ms]
  bool log_detections = true;                 ///< [log_detections]
  bool log_tracks = true;                     ///< [log_tracks]
  bool log_commands = true;                   ///< [log_commands]
  /// [fc_velocity_lag_s] time constant of the FC's velocity loop, for
  /// the own-velocity estimate from the commands (iNav position hold ~0.4 s).
  float fc_velocity_lag_s = 0.4F;
  /// [track_return_gain_per_s] sideways speed back to the original line
  /// per metre of offset (0: keep flying parallel after an avoidance).
  float track_return_gain_per_s = 0.5F;
  /// [goal_ahead_m, goal_left_m] the mission's goal, from the engagement
  /// point (mission.hpp), along the line then (ahead) and to its left; goal_ahead_m 0:
  /// no goal (straight ahead and back onto the line). With a goal the desired
  /// velocity aims at it at the cruise speed until it is passed (mission.hpp).
  float goal_ahead_m = 0.0F;
  float goal_left_m = 0.0F;
  /// [goal_radius_m] the goal counts as reached within this distance (the
  /// simulator's success radius); then on along the line.
  float goal_radius_m = 0.5F;
  /// Part "ownvel". [own_velocity_pilot] in velocity mode, before our
  /// commands stream, the own velocity follows the pilot's sticks the FC
  /// reports (MSP_RC) through fc_velocity_lag_s (own_motion.hpp). Off: on
  /// in the closed loop `crossing` lost on-time trials (docs/method.md).
  bool own_velocity_pilot = false;
  /// [mission_from_engagement] the mission dead-reckons from the pilot's
  /// engagement (the frames before our stream started included), not from
  /// the stream's first frame (mission.hpp).
  bool mission_from_engagement = false;
  /// Part "abeam". [yaw_turn_per_frame] the own yaw rate (tracking::EgoMotion)
  /// is the FC heading's turn since its last sample, given in the frame the
  /// sample arrives, over that frame's interval: the world model and the tracker integrate it over that
  /// interval, so the turn they integrate is the FC's (on: a correction; off
  /// reproduces the runs measured before it). Off: the change over
  /// the interval between the two heading samples, given only in the frame a
  /// new sample arrives: with a sample every other frame (the MSP telemetry
  /// turns) the world model turned half as far as the vehicle (room: 44
  /// against 97 degrees), which every look of the nose (avoid_wall_follow_look_deg,
  /// avoid_look_travel) carried into the model.
  bool yaw_turn_per_frame = true;
  /// [agc, agc_min_gain_code, agc_hold_frames] gain control of the IF amplifier
  /// (max_gain_code is the radar's pga_gain_code, set by derived()).
  GainControlConfig agc{};
};

/// Every stage's configuration. Some values exist in two stages and have one
/// key each (the radar geometry and timing, the RC limits): the key sets the
/// field listed in keys(), and `derived()` copies it into the other stages.
struct FirmwareConfig {
  hal::RadarConfig radar{};
  dsp::DetectorConfig detector{};
  tracking::TrackerConfig tracker{};
  tracking::EgoVelocityConfig ego{};
  tracking::WorldModelConfig world{};  ///< world.* keys; its view (fov, ranges) from `tracker` by derived()
  avoidance::PlannerConfig planner{};
  avoidance::ShaperConfig shaper{};
  msp::LinkConfig link{};
  AppConfig app{};
  hal::FcUartConfig fc_uart{};  ///< the board's FC UART (hal/fc_uart_config.hpp); off by default

  /// The configuration each stage is given: the detector's geometry and
  /// timing from `radar`, the shaper's RC limits from `link`,
  /// the AGC's highest gain from `radar`.
  [[nodiscard]] FirmwareConfig derived() const noexcept;
};

enum class [[nodiscard]] ConfigStatus : std::uint8_t{
    kOk = 0,
    kRejected,  ///< at least one error; the configuration is unchanged
};

enum class ConfigErrorKind : std::uint8_t {
  kMalformedLine,  ///< no '=', empty key or value, or a line longer than kMaxConfigLineChars
  kUnknownKey,
  kBadValue,      ///< not a number / boolean of the key's type
  kOutOfRange,    ///< outside the key's allowed range (or not a power of two where required)
  kDuplicateKey,  ///< the same key twice in one text
  kInconsistent,  ///< each value in range, but together impossible (detail says which rule)
  kTextTooLong,   ///< more than kMaxConfigTextBytes
};

struct ConfigError {
  ConfigErrorKind kind = ConfigErrorKind::kMalformedLine;
  std::uint16_t line = 0;        ///< 1-based; 0 when not tied to a line
  std::int16_t key_index = -1;   ///< into keys(), -1 when unknown
  std::array<char, 40> key{};    ///< the key as written (cut at 39 chars)
  std::array<char, 40> value{};  ///< the value as written (cut at 39 chars)
  const char* detail = "";       ///< static text for kInconsistent
};

struct ConfigReport {
  std::array<ConfigError, kMaxConfigErrors> errors{};
  std::uint8_t count = 0;          ///< errors kept (the first kMaxConfigErrors)
  std::uint32_t errors_total = 0;  ///< all errors found
  std::uint16_t keys_set = 0;
};

/// A key's name, type, range and meaning (common/config_key.hpp). Each
/// stage's keys are in a table beside its configuration struct
/// (hal/radar_config_keys.hpp, dsp/detector_keys.hpp, tracking/tracker_keys.hpp,
/// tracking/ego_velocity_keys.hpp, tracking/world_model_keys.hpp, avoidance/planner_keys.hpp,
/// avoidance/command_shaper_keys.hpp, firmware/msp/link_keys.hpp,
/// firmware/app/gain_control_keys.hpp, hal/fc_uart_config.hpp; the application's own in config.cpp):
/// the stage checks the same ranges, so each is written once.
using KeyInfo = keys::KeyInfo;
using KeyType = keys::KeyType;

/// Every key, in the order `write_config_text` prints them (the stages'
/// tables one after the other): indexable and iterable like a span.
class KeyList {
 public:
  class Iterator {
   public:
    constexpr explicit Iterator(std::size_t i) noexcept : i_(i) {}
    const KeyInfo& operator*() const noexcept { return KeyList{}[i_]; }
    Iterator& operator++() noexcept {
      ++i_;
      return *this;
    }
    bool operator==(const Iterator&) const noexcept = default;

   private:
    std::size_t i_;
  };
  [[nodiscard]] std::size_t size() const noexcept;
  [[nodiscard]] bool empty() const noexcept { return size() == 0; }
  [[nodiscard]] const KeyInfo& operator[](std::size_t i) const noexcept;  ///< i < size()
  [[nodiscard]] Iterator begin() const noexcept { return Iterator(0); }
  [[nodiscard]] Iterator end() const noexcept { return Iterator(size()); }
};

[[nodiscard]] KeyList keys() noexcept;

/// Applies a whole key = value text. On any error nothing changes and the
/// report lists the errors (unknown keys and out-of-range values name the key
/// and its allowed range when described).
ConfigStatus load_config_text(std::string_view text, FirmwareConfig& config, ConfigReport& report) noexcept;

/// Sets one key (the serial `set` command), then checks the cross-field rules;
/// on an error nothing changes.
ConfigStatus set_config_value(FirmwareConfig& config, std::string_view key, std::string_view value,
                              ConfigError& error) noexcept;

/// Checks the rules that involve several keys (each stage's own validation).
ConfigStatus validate_config(const FirmwareConfig& config, ConfigError& error) noexcept;

/// Writes one key's current value (the serial `get` command).
ConfigStatus write_config_value(const FirmwareConfig& config, std::string_view key, TextWriter& out) noexcept;

/// Writes every key as "key = value\n": loading this text gives the same configuration.
void write_config_text(const FirmwareConfig& config, TextWriter& out) noexcept;

/// One line of explanation, e.g. "line 3: samples_per_chirp = 300: out of
/// range, allowed 32..256, a power of two".
void describe_error(const ConfigError& error, TextWriter& out) noexcept;

}  // namespace radavoid::fw::config
