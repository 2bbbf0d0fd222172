#include "firmware/config/config.hpp"

#include <cstring>
#include <iterator>
#include <type_traits>

#include "avoidance/command_shaper_keys.hpp"
#include "avoidance/planner_keys.hpp"
#include "common/assert.hpp"
#include "dsp/detector_keys.hpp"
#include "firmware/app/gain_control_keys.hpp"
#include "firmware/config/text_parse.hpp"
#include "firmware/msp/link_keys.hpp"
#include "hal/fc_uart_config.hpp"
#include "hal/radar_config_keys.hpp"
#include "tracking/ego_velocity_keys.hpp"
#include "tracking/tracker_keys.hpp"
#include "tracking/world_model_keys.hpp"

namespace radavoid::fw::config {
namespace {

// The application's own keys (AppConfig; its gain control's keys are kGainControlKeys).
inline constexpr keys::Key<AppConfig> kAppKeys[] = {
    keys::float_key("cruise_speed_mps", &AppConfig::cruise_speed_mps, 0.0F, false, 20.0F, false,
                    "desired speed straight ahead, m/s"),
    keys::integer_key("log_health_period_ms", &AppConfig::log_health_period_ms, 100, 60000,
                      "health record period on the log, ms"),
    keys::bool_key("log_detections", &AppConfig::log_detections, "detections on the log stream"),
    keys::bool_key("log_tracks", &AppConfig::log_tracks, "tracks on the log stream"),
    keys::bool_key("log_commands", &AppConfig::log_commands, "commands on the log stream"),
    keys::float_key("fc_velocity_lag_s", &AppConfig::fc_velocity_lag_s, 0.0F, true, 5.0F, false,
                    "the FC's velocity loop time constant, s"),
    keys::float_key("track_return_gain_per_s", &AppConfig::track_return_gain_per_s, 0.0F, false, 5.0F, false,
                    "return to the original line, m/s per m"),
    keys::float_key("goal_ahead_m", &AppConfig::goal_ahead_m, 0.0F, false, 1000.0F, false,
                    "mission goal ahead of the engagement point, m (0: none, fly the line)"),
    keys::float_key("goal_left_m", &AppConfig::goal_left_m, -1000.0F, false, 1000.0F, false,
                    "mission goal left of the engagement line, m"),
    keys::float_key("goal_radius_m", &AppConfig::goal_radius_m, 0.0F, false, 100.0F, false,
                    "the mission's goal counts as reached within this distance, m"),
    // Part "ownvel": the own velocity and the mission's position across the takeover.
    keys::bool_key("own_velocity_pilot", &AppConfig::own_velocity_pilot,
                   "velocity mode: the pilot's sticks (MSP_RC) through the FC's lag before our commands"),
    keys::bool_key("mission_from_engagement", &AppConfig::mission_from_engagement,
                   "the mission's position from the pilot's engagement, the flight before our stream included"),
    keys::bool_key("yaw_turn_per_frame", &AppConfig::yaw_turn_per_frame,
                   "the own yaw rate is the FC heading's turn since its last sample over this frame's interval, so the "
                   "frames integrate the whole turn (off: over the samples' interval, which integrates part of it)"),
};

// Where each stage's configuration lives in FirmwareConfig (each type once).
template <class C, class F>
constexpr auto& part(F& c) noexcept {
  if constexpr (std::is_same_v<C, hal::RadarConfig>)
    return c.radar;
  else if constexpr (std::is_same_v<C, dsp::DetectorConfig>)
    return c.detector;
  else if constexpr (std::is_same_v<C, tracking::TrackerConfig>)
    return c.tracker;
  else if constexpr (std::is_same_v<C, tracking::EgoVelocityConfig>)
    return c.ego;
  else if constexpr (std::is_same_v<C, tracking::WorldModelConfig>)
    return c.world;
  else if constexpr (std::is_same_v<C, avoidance::PlannerConfig>)
    return c.planner;
  else if constexpr (std::is_same_v<C, avoidance::ShaperConfig>)
    return c.shaper;
  else if constexpr (std::is_same_v<C, msp::LinkConfig>)
    return c.link;
  else if constexpr (std::is_same_v<C, AppConfig>)
    return c.app;
  else if constexpr (std::is_same_v<C, GainControlConfig>)
    return c.app.agc;
  else if constexpr (std::is_same_v<C, hal::FcUartConfig>)
    return c.fc_uart;
}

// One stage's key table, seen through FirmwareConfig.
struct Group {
  std::size_t count;
  const KeyInfo& (*info)(std::size_t i) noexcept;
  keys::KeyValue (*get)(std::size_t i, const FirmwareConfig& c) noexcept;
  void (*set)(std::size_t i, FirmwareConfig& c, const keys::KeyValue& v) noexcept;
};

template <const auto& Table>
constexpr Group group() noexcept {
  using C = typename std::remove_cvref_t<decltype(Table[0])>::Config;
  return {
      std::size(Table), [](std::size_t i) noexcept -> const KeyInfo& { return Table[i].info; },
      [](std::size_t i, const FirmwareConfig& c) noexcept { return keys::get(Table[i], part<C>(c)); },
      [](std::size_t i, FirmwareConfig& c, const keys::KeyValue& v) noexcept { keys::set(Table[i], part<C>(c), v); }};
}

// Every key, in the order `write_config_text` prints them: the stages' own
// tables, where each key's range is written once.
constexpr Group kGroups[] = {
    group<hal::kRadarKeys>(),
    group<dsp::kDetectorKeys>(),
    group<tracking::kTrackerKeys>(),
    group<tracking::kEgoVelocityKeys>(),
    group<tracking::kWorldModelKeys>(),
    group<avoidance::kPlannerKeys>(),
    group<avoidance::kShaperKeys>(),
    group<msp::kLinkKeys>(),
    group<kAppKeys>(),
    group<kGainControlKeys>(),
    group<hal::kFcUartKeys>(),
};

constexpr std::size_t count_keys() noexcept {
  std::size_t n = 0;
  for (const Group& g : kGroups) n += g.count;
  return n;
}
constexpr std::size_t kKeyCount = count_keys();
static_assert(kKeyCount <= 256, "the duplicate-key set below is 256 bits");

// The group and the index in it of key `index` (< kKeyCount).
struct Slot {
  const Group& group;
  std::size_t index;
};
Slot slot_of(std::size_t index) noexcept {
  RADAVOID_ASSERT(index < kKeyCount);
  std::size_t g = 0;
  while (g + 1 < std::size(kGroups) && index >= kGroups[g].count) index -= kGroups[g++].count;
  return {kGroups[g], index};
}

void copy_cut(std::string_view from, std::array<char, 40>& to) noexcept {
  const std::size_t n = from.size() < to.size() - 1 ? from.size() : to.size() - 1;
  if (n > 0) std::memcpy(to.data(), from.data(), n);  // an empty view may have a null data()
  to[n] = '\0';
}

int find_key(std::string_view name) noexcept {
  int index = 0;
  for (const Group& g : kGroups) {
    for (std::size_t j = 0; j < g.count; ++j, ++index) {
      if (g.info(j).name == name) return index;
    }
  }
  return -1;
}

ConfigError make_error(ConfigErrorKind kind, std::uint16_t line, int key_index, std::string_view key,
                       std::string_view value, const char* detail = "") noexcept {
  ConfigError e;
  e.kind = kind;
  e.line = line;
  e.key_index = static_cast<std::int16_t>(key_index);
  copy_cut(key, e.key);
  copy_cut(value, e.value);
  e.detail = detail;
  return e;
}

// Parses `value` for key `index` and stores it in `config`; false and the error kind if it is no value of
// the key's type or outside its range.
bool store(std::size_t index, std::string_view value, FirmwareConfig& config, ConfigErrorKind& kind) noexcept {
  const Slot at = slot_of(index);
  const KeyInfo& k = at.group.info(at.index);
  keys::KeyValue v;
  kind = ConfigErrorKind::kBadValue;
  switch (k.type) {
    case KeyType::kBool: {
      bool b = false;
      if (parse_bool(value, b) != ParseStatus::kOk) return false;
      v.integer = b ? 1U : 0U;
      break;
    }
    case KeyType::kEnum: {
      std::size_t i = 0;
      while (i < k.names.size() && k.names[i] != value) ++i;
      if (i == k.names.size()) return false;
      v.integer = i;
      break;
    }
    case KeyType::kChannelOrder:
      if (value.size() != v.letters.size()) return false;
      for (std::size_t i = 0; i < v.letters.size(); ++i) v.letters[i] = value[i];
      if (!keys::in_range(k, v)) return false;  // not a permutation of A E T R: not a value of this type
      break;
    case KeyType::kF32: {
      const ParseStatus s = parse_float(value, v.real);
      if (s != ParseStatus::kOk) {
        if (s != ParseStatus::kSyntax) kind = ConfigErrorKind::kOutOfRange;
        return false;
      }
      break;
    }
    case KeyType::kU8:
    case KeyType::kU16:
    case KeyType::kU32:
    case KeyType::kU64: {
      std::int64_t i = 0;
      const ParseStatus s = parse_i64(value, i);
      if (s != ParseStatus::kOk) {
        if (s != ParseStatus::kSyntax) kind = ConfigErrorKind::kOutOfRange;
        return false;
      }
      if (i < 0) {
        kind = ConfigErrorKind::kOutOfRange;
        return false;
      }
      v.integer = static_cast<std::uint64_t>(i);
      break;
    }
  }
  if (!keys::in_range(k, v)) {
    kind = ConfigErrorKind::kOutOfRange;
    return false;
  }
  at.group.set(at.index, config, v);  // the range check keeps every value inside its field's type
  return true;
}

void write_value(std::size_t index, const FirmwareConfig& config, TextWriter& out) noexcept {
  const Slot at = slot_of(index);
  const KeyInfo& k = at.group.info(at.index);
  const keys::KeyValue v = at.group.get(at.index, config);
  switch (k.type) {
    case KeyType::kU8:
    case KeyType::kU16:
    case KeyType::kU32:
    case KeyType::kU64:
      out.u64(v.integer);
      break;
    case KeyType::kF32: {
      // The fewest digits (6..9) that read back as the same float.
      std::array<char, 32> buf{};
      for (int digits = 6; digits <= 9; ++digits) {
        TextWriter w(buf);
        w.f32(v.real, digits);
        float back = 0.0F;
        if (digits == 9 || (parse_float(w.view(), back) == ParseStatus::kOk && back == v.real)) {
          out.text(w.view());
          break;
        }
      }
      break;
    }
    case KeyType::kBool:
      out.text(v.integer != 0U ? "true" : "false");
      break;
    case KeyType::kEnum:
      out.text(v.integer < k.names.size() ? k.names[static_cast<std::size_t>(v.integer)] : std::string_view("?"));
      break;
    case KeyType::kChannelOrder:
      out.text(std::string_view(v.letters.data(), v.letters.size()));
      break;
  }
}

void add_error(ConfigReport& report, const ConfigError& e) noexcept {
  ++report.errors_total;
  if (report.count < report.errors.size()) report.errors[report.count++] = e;
}

}  // namespace

std::size_t KeyList::size() const noexcept {
  return kKeyCount;
}

const KeyInfo& KeyList::operator[](std::size_t i) const noexcept {
  const Slot at = slot_of(i);
  return at.group.info(at.index);
}

KeyList keys() noexcept {
  return {};
}

FirmwareConfig FirmwareConfig::derived() const noexcept {
  FirmwareConfig d = *this;
  d.detector.chirps_per_frame = radar.chirps_per_frame;
  d.detector.samples_per_chirp = radar.samples_per_chirp;
  d.detector.sample_rate_hz = radar.sample_rate_hz;
  d.detector.chirp_time_us = radar.chirp_time_us;
  d.detector.chirp_repetition_us = radar.chirp_repetition_us;
  d.detector.start_frequency_hz = radar.start_frequency_hz;
  d.detector.bandwidth_hz = radar.bandwidth_hz;
  d.shaper.rc_min_us = link.rc_min_us;
  d.shaper.rc_max_us = link.rc_max_us;
  d.shaper.rc_centre_us = link.neutral_us;
  d.app.agc.max_gain_code = radar.pga_gain_code;
  d.world.fov_half_angle_rad = tracker.fov_half_angle_rad;
  d.world.min_range_m = tracker.min_range_m;
  d.world.max_range_m = tracker.max_range_m;
  return d;
}

ConfigStatus validate_config(const FirmwareConfig& config, ConfigError& error) noexcept {
  const FirmwareConfig d = config.derived();
  const char* problem = hal::radar_config_problem(d.radar);
  if (problem == nullptr && dsp::validate(d.detector) != dsp::DetectorStatus::kOk) {
    problem =
        "the detection keys do not fit together or with the radar keys (min_range_m < max_range_m <= "
        "c sample_rate_hz / (4 bandwidth_hz / chirp_time_us); samples_per_chirp x range_zero_padding <= 512)";
  }
  if (problem == nullptr && !(d.link.rc_min_us < d.link.neutral_us && d.link.neutral_us < d.link.rc_max_us)) {
    problem = "rc_min_us < rc_neutral_us < rc_max_us is required";
  }
  if (problem == nullptr && !(d.tracker.min_range_m < d.tracker.max_range_m)) {
    problem = "tracker.min_range_m must be below tracker.max_range_m";
  }
  // Frame rate (issue 16, part 6): frames further apart than the tracker's
  // longest step reset every track at every frame, so nothing is tracked and
  // nothing can be commanded.
  if (problem == nullptr && static_cast<float>(d.radar.frame_period_ms) > d.tracker.max_dt_s * 1000.0F) {
    problem =
        "frame_period_ms must not exceed tracker.max_dt_s x 1000: frames further apart than the tracker's longest "
        "step drop every track at every frame, so nothing is tracked or commanded";
  }
  if (problem == nullptr && d.app.agc.min_gain_code > d.radar.pga_gain_code) {
    problem = "agc_min_gain_code must not exceed pga_gain_code";
  }
  if (problem == nullptr && !(d.shaper.bank_limit_deg <= d.shaper.fc_max_angle_deg)) {
    problem = "bank_limit_deg must not exceed fc_max_angle_deg";
  }
  if (problem == nullptr) problem = hal::fc_uart_problem(d.fc_uart);
  if (problem != nullptr) {
    error = make_error(ConfigErrorKind::kInconsistent, 0, -1, "", "", problem);
    return ConfigStatus::kRejected;
  }
  return ConfigStatus::kOk;
}

ConfigStatus load_config_text(std::string_view text, FirmwareConfig& config, ConfigReport& report) noexcept {
  report = ConfigReport{};
  if (text.size() > kMaxConfigTextBytes) {
    add_error(report, make_error(ConfigErrorKind::kTextTooLong, 0, -1, "", ""));
    return ConfigStatus::kRejected;
  }
  FirmwareConfig candidate = config;
  std::uint32_t seen[(kKeyCount + 31) / 32] = {};
  std::uint16_t line_number = 0;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view raw = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_number;
    if (raw.size() > kMaxConfigLineChars) {
      add_error(report, make_error(ConfigErrorKind::kMalformedLine, line_number, -1, raw.substr(0, 16), ""));
      continue;
    }
    const KeyValueLine kv = split_line(raw);
    if (kv.kind == KeyValueLine::Kind::kBlank) continue;
    if (kv.kind == KeyValueLine::Kind::kMalformed) {
      add_error(report, make_error(ConfigErrorKind::kMalformedLine, line_number, -1, kv.key, kv.value));
      continue;
    }
    const int index = find_key(kv.key);
    if (index < 0) {
      add_error(report, make_error(ConfigErrorKind::kUnknownKey, line_number, -1, kv.key, kv.value));
      continue;
    }
    const auto bit = static_cast<std::uint32_t>(index);
    if ((seen[bit / 32U] >> (bit % 32U) & 1U) != 0U) {
      add_error(report, make_error(ConfigErrorKind::kDuplicateKey, line_number, index, kv.key, kv.value));
      continue;
    }
    seen[bit / 32U] |= 1U << (bit % 32U);
    ConfigErrorKind kind = ConfigErrorKind::kBadValue;
    if (!store(static_cast<std::size_t>(index), kv.value, candidate, kind)) {
      add_error(report, make_error(kind, line_number, index, kv.key, kv.value));
      continue;
    }
    ++report.keys_set;
  }
  if (report.errors_total == 0U) {
    ConfigError e;
    if (validate_config(candidate, e) != ConfigStatus::kOk) add_error(report, e);
  }
  if (report.errors_total != 0U) {
    report.keys_set = 0;
    return ConfigStatus::kRejected;
  }
  config = candidate;
  return ConfigStatus::kOk;
}

ConfigStatus set_config_value(FirmwareConfig& config, std::string_view key, std::string_view value,
                              ConfigError& error) noexcept {
  key = trim(key);
  value = trim(value);
  const int index = find_key(key);
  if (index < 0) {
    error = make_error(ConfigErrorKind::kUnknownKey, 0, -1, key, value);
    return ConfigStatus::kRejected;
  }
  FirmwareConfig candidate = config;
  ConfigErrorKind kind = ConfigErrorKind::kBadValue;
  if (!store(static_cast<std::size_t>(index), value, candidate, kind)) {
    error = make_error(kind, 0, index, key, value);
    return ConfigStatus::kRejected;
  }
  if (validate_config(candidate, error) != ConfigStatus::kOk) return ConfigStatus::kRejected;
  config = candidate;
  return ConfigStatus::kOk;
}

ConfigStatus write_config_value(const FirmwareConfig& config, std::string_view key, TextWriter& out) noexcept {
  const int index = find_key(trim(key));
  if (index < 0) return ConfigStatus::kRejected;
  write_value(static_cast<std::size_t>(index), config, out);
  return ConfigStatus::kOk;
}

void write_config_text(const FirmwareConfig& config, TextWriter& out) noexcept {
  for (std::size_t i = 0; i < kKeyCount; ++i) {
    out.text(keys()[i].name).text(" = ");
    write_value(i, config, out);
    out.text("\n");
  }
}

void describe_error(const ConfigError& error, TextWriter& out) noexcept {
  if (error.line != 0U) out.text("line ").u64(error.line).text(": ");
  const std::string_view key(error.key.data());
  const std::string_view value(error.value.data());
  switch (error.kind) {
    case ConfigErrorKind::kMalformedLine:
      out.text("not a 'key = value' line (or longer than ").u64(kMaxConfigLineChars).text(" characters)");
      return;
    case ConfigErrorKind::kUnknownKey:
      out.text("unknown key '").text(key).text("'");
      return;
    case ConfigErrorKind::kDuplicateKey:
      out.text("key '").text(key).text("' given twice");
      return;
    case ConfigErrorKind::kInconsistent:
      out.text("inconsistent configuration: ").text(error.detail);
      return;
    case ConfigErrorKind::kTextTooLong:
      out.text("configuration text longer than ").u64(kMaxConfigTextBytes).text(" bytes");
      return;
    case ConfigErrorKind::kBadValue:
    case ConfigErrorKind::kOutOfRange:
      break;
  }
  out.text(key).text(" = ").text(value).text(": ");
  out.text(error.kind == ConfigErrorKind::kBadValue ? "not a valid value" : "out of range");
  if (error.key_index < 0 || static_cast<std::size_t>(error.key_index) >= kKeyCount) return;
  const KeyInfo& k = keys()[static_cast<std::size_t>(error.key_index)];
  switch (k.type) {
    case KeyType::kBool:
      out.text(", allowed true or false");
      break;
    case KeyType::kF32:
      out.text(", allowed ").text(k.min_exclusive ? "(" : "[").f32(k.min_f32).text(", ").f32(k.max_f32);
      out.text(k.max_exclusive ? ")" : "]");
      break;
    case KeyType::kEnum:
      out.text(", allowed ");
      for (std::size_t i = 0; i < k.names.size(); ++i) out.text(i == 0 ? "" : " | ").text(k.names[i]);
      break;
    case KeyType::kChannelOrder:
      out.text(", allowed a permutation of AETR");
      break;
    default:
      out.text(", allowed ").i64(k.min_int).text("..").i64(k.max_int);
      if (k.power_of_two) out.text(", a power of two");
      break;
  }
}

}  // namespace radavoid::fw::config
