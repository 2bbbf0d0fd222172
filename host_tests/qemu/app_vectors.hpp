#pragma once
/// @file
/// The host-versus-Cortex-M4F check of the whole application (issue 8): one
/// driver, compiled for both, runs fw::Application on a recorded stimulus and
/// writes what the application produced, so the two builds can be compared.
///
/// Stimulus file (little-endian, written by the host's `radavoid_app_vectors
/// generate` from a closed-loop run):
///   u32 kStimulusMagic, u32 n, n bytes of configuration text (key = value,
///   the firmware's own format: both builds load it with load_config_text),
///   then events, each `u8 kind, u8 0, u8 0, u8 0, u32 length, u64 t_us` and
///   `length` bytes:
///     kFcRx  bytes the flight controller sent at t_us (injected on the FC port)
///     kFrame the frame's ADC codes (u16 each) delivered at t_us
///     kEnd   (length 0) run the main loop until t_us, then stop.
///   Every t_us is a multiple of 1000 and events are in time order; at one
///   time the FC's bytes come before the frame.
///
/// The driver's main loop, 1 ms per turn exactly as `radavoid sim` and
/// `radavoid replay` run the application: the clock moves to t; the events of
/// t are applied; Application::step(); the FC and log ports' transmitted
/// bytes are taken.
///
/// Results file: u32 kResultsMagic, then records `u8 kind, u8 0, u8 0, u8 0,
/// u32 length` and `length` bytes:
///   kFrameResult  one processed frame (encode_frame_result)
///   kFcTx         u64 t_us + the bytes the application wrote to the FC port
///   kLogTx        u64 t_us + the bytes of the log stream
///   kHealth       the AppHealth counters at the end (11 x u32)
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <span>
#include <string_view>

#include "common/capacities.hpp"
#include "firmware/app/application.hpp"
#include "firmware/config/config.hpp"

namespace radavoid::test::app_vectors {

inline constexpr std::uint32_t kStimulusMagic = 0x31535652U;  // "RVS1"
inline constexpr std::uint32_t kResultsMagic = 0x31525652U;   // "RVR1"
inline constexpr std::uint32_t kTickUs = 1000U;
/// Largest payload of one event or record (a frame of kMaxFrameCodes codes).
inline constexpr std::size_t kMaxPayloadBytes = kMaxFrameCodes * 2U;
/// Largest frame result record (every detection and track, the command).
inline constexpr std::size_t kMaxFrameResultBytes =
    64U + kMaxDetections * 21U + kMaxTracks * 70U + 64U + kMaxRcChannels * 2U;
/// The driver stops after this many 1 ms turns whatever the stimulus says.
inline constexpr std::uint64_t kMaxTurns = 3'600'000U;

enum class EventKind : std::uint8_t { kFcRx = 1, kFrame = 2, kEnd = 3 };
enum class RecordKind : std::uint8_t { kFrameResult = 'F', kFcTx = 'M', kLogTx = 'L', kHealth = 'H' };

enum class [[nodiscard]] RunStatus : std::uint8_t{
    kOk = 0,
    kBadStimulus,    ///< wrong magic, truncated header or event, event out of time order, payload too large
    kBadConfig,      ///< the configuration text was refused
    kAppInitFailed,  ///< Application::init() refused
    kFrameRefused,   ///< the front end refused a frame (size, codes)
    kWriteFailed,    ///< the results could not be written
    kTooLong,        ///< more than kMaxTurns turns
};

// --- bytes in, bytes out ------------------------------------------------------

class ByteSource {
 public:
  /// Fills `out` completely, or returns false (end of input or an error).
  virtual bool read_exact(std::span<std::uint8_t> out) noexcept = 0;

 protected:
  ~ByteSource() = default;
};

class ByteSink {
 public:
  /// Writes every byte, or returns false.
  virtual bool write(std::span<const std::uint8_t> bytes) noexcept = 0;

 protected:
  ~ByteSink() = default;
};

/// Little-endian serialiser into a fixed buffer; overflow is remembered.
class Writer {
 public:
  explicit Writer(std::span<std::uint8_t> buffer) noexcept : buf_(buffer) {}
  void u8(std::uint8_t v) noexcept {
    if (n_ < buf_.size()) {
      buf_[n_++] = v;
    } else {
      overflow_ = true;
    }
  }
  void u16(std::uint16_t v) noexcept {
    u8(static_cast<std::uint8_t>(v & 0xFFU));
    u8(static_cast<std::uint8_t>(v >> 8U));
  }
  void u32(std::uint32_t v) noexcept {
    u16(static_cast<std::uint16_t>(v & 0xFFFFU));
    u16(static_cast<std::uint16_t>(v >> 16U));
  }
  void u64(std::uint64_t v) noexcept {
    u32(static_cast<std::uint32_t>(v & 0xFFFFFFFFU));
    u32(static_cast<std::uint32_t>(v >> 32U));
  }
  void f32(float v) noexcept { u32(std::bit_cast<std::uint32_t>(v)); }
  [[nodiscard]] std::size_t size() const noexcept { return n_; }
  [[nodiscard]] bool overflow() const noexcept { return overflow_; }
  [[nodiscard]] std::span<const std::uint8_t> bytes() const noexcept { return {buf_.data(), n_}; }

 private:
  std::span<std::uint8_t> buf_;
  std::size_t n_ = 0;
  bool overflow_ = false;
};

/// Little-endian reader over a span; reading past the end is remembered.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> bytes) noexcept : buf_(bytes) {}
  std::uint8_t u8() noexcept {
    if (n_ < buf_.size()) return buf_[n_++];
    short_ = true;
    return 0;
  }
  std::uint16_t u16() noexcept {
    const std::uint16_t lo = u8();
    return static_cast<std::uint16_t>(lo | static_cast<std::uint16_t>(u8() << 8U));
  }
  std::uint32_t u32() noexcept {
    const std::uint32_t lo = u16();
    return lo | (static_cast<std::uint32_t>(u16()) << 16U);
  }
  std::uint64_t u64() noexcept {
    const std::uint64_t lo = u32();
    return lo | (static_cast<std::uint64_t>(u32()) << 32U);
  }
  float f32() noexcept { return std::bit_cast<float>(u32()); }
  [[nodiscard]] bool ok() const noexcept { return !short_; }
  [[nodiscard]] bool at_end() const noexcept { return n_ == buf_.size(); }

 private:
  std::span<const std::uint8_t> buf_;
  std::size_t n_ = 0;
  bool short_ = false;
};

// --- one processed frame --------------------------------------------------------

inline void encode_frame_result(const fw::FrameResult& r, Writer& w) noexcept {
  const dsp::DetectionList& d = r.detections;
  w.u32(d.frame_sequence);
  w.u64(d.timestamp_us);
  w.u8(static_cast<std::uint8_t>(r.detector_status));
  w.u8(r.faults);
  w.f32(d.stats.noise_floor_db);
  w.u32(d.stats.clipped_samples);
  w.u32(d.stats.overflow_events);
  w.u32(d.stats.detections_dropped);
  w.u32(d.stats.flat_top_samples);
  w.u32(d.stats.coarse_ranges);
  w.u8(d.saturated ? 1U : 0U);
  const std::uint8_t nd = d.count <= kMaxDetections ? d.count : static_cast<std::uint8_t>(kMaxDetections);
  w.u8(nd);
  for (std::size_t i = 0; i < nd; ++i) {
    const dsp::Detection& x = d.items[i];
    w.f32(x.range_m);
    w.f32(x.bearing_rad);
    w.f32(x.radial_velocity_mps);
    w.f32(x.snr_db);
    w.u16(x.range_bin);
    w.u16(x.doppler_bin);
    w.u8(x.extent ? 1U : 0U);
  }
  const tracking::TrackList& t = r.tracks;
  w.u64(t.timestamp_us);
  const std::uint8_t nt = t.count <= kMaxTracks ? t.count : static_cast<std::uint8_t>(kMaxTracks);
  w.u8(nt);
  for (std::size_t i = 0; i < nt; ++i) {
    const tracking::Track& x = t.items[i];
    w.u16(x.id);
    w.u8(static_cast<std::uint8_t>(x.state));
    w.u8(x.abs_velocity_valid ? 1U : 0U);
    w.f32(x.x_m);
    w.f32(x.y_m);
    w.f32(x.vx_mps);
    w.f32(x.vy_mps);
    w.f32(x.vx_abs_mps);
    w.f32(x.vy_abs_mps);
    for (const auto& row : x.pos_cov_m2)
      for (const float v : row) w.f32(v);
    for (const auto& row : x.vel_cov_m2ps2)
      for (const float v : row) w.f32(v);
    w.u32(x.age_frames);
    w.u32(x.misses);
  }
  const auto command = [&w](const avoidance::StickCommand& c) {
    w.u16(c.roll_us);
    w.u16(c.pitch_us);
    w.u16(c.yaw_us);
    w.u8(c.valid ? 1U : 0U);
    w.u8(c.avoiding ? 1U : 0U);
    w.u8(static_cast<std::uint8_t>(c.mode));
    w.f32(c.vx_cmd_mps);
    w.f32(c.vy_cmd_mps);
    w.f32(c.yaw_rate_cmd_dps);
    w.u64(c.timestamp_us);
  };
  command(r.command);
  command(r.sent.command);
  const std::uint8_t nrc =
      r.sent.rc_count <= kMaxRcChannels ? r.sent.rc_count : static_cast<std::uint8_t>(kMaxRcChannels);
  w.u8(nrc);
  for (std::size_t i = 0; i < nrc; ++i) w.u16(r.sent.rc_us[i]);
}

/// The inverse of encode_frame_result; false when the record is malformed.
inline bool decode_frame_result(std::span<const std::uint8_t> bytes, fw::FrameResult& r) noexcept {
  Reader rd(bytes);
  r = fw::FrameResult{};
  dsp::DetectionList& d = r.detections;
  d.frame_sequence = rd.u32();
  d.timestamp_us = rd.u64();
  r.detector_status = static_cast<dsp::DetectorStatus>(rd.u8());
  r.faults = rd.u8();
  d.stats.noise_floor_db = rd.f32();
  d.stats.clipped_samples = rd.u32();
  d.stats.overflow_events = rd.u32();
  d.stats.detections_dropped = rd.u32();
  d.stats.flat_top_samples = rd.u32();
  d.stats.coarse_ranges = rd.u32();
  d.saturated = rd.u8() != 0U;
  d.count = rd.u8();
  if (d.count > kMaxDetections) return false;
  for (std::size_t i = 0; i < d.count; ++i) {
    dsp::Detection& x = d.items[i];
    x.range_m = rd.f32();
    x.bearing_rad = rd.f32();
    x.radial_velocity_mps = rd.f32();
    x.snr_db = rd.f32();
    x.range_bin = rd.u16();
    x.doppler_bin = rd.u16();
    x.extent = rd.u8() != 0U;
  }
  tracking::TrackList& t = r.tracks;
  t.timestamp_us = rd.u64();
  t.count = rd.u8();
  if (t.count > kMaxTracks) return false;
  for (std::size_t i = 0; i < t.count; ++i) {
    tracking::Track& x = t.items[i];
    x.id = rd.u16();
    x.state = static_cast<tracking::TrackState>(rd.u8());
    x.abs_velocity_valid = rd.u8() != 0U;
    x.x_m = rd.f32();
    x.y_m = rd.f32();
    x.vx_mps = rd.f32();
    x.vy_mps = rd.f32();
    x.vx_abs_mps = rd.f32();
    x.vy_abs_mps = rd.f32();
    for (auto& row : x.pos_cov_m2)
      for (float& v : row) v = rd.f32();
    for (auto& row : x.vel_cov_m2ps2)
      for (float& v : row) v = rd.f32();
    x.age_frames = rd.u32();
    x.misses = rd.u32();
  }
  const auto command = [&rd](avoidance::StickCommand& c) {
    c.roll_us = rd.u16();
    c.pitch_us = rd.u16();
    c.yaw_us = rd.u16();
    c.valid = rd.u8() != 0U;
    c.avoiding = rd.u8() != 0U;
    c.mode = static_cast<avoidance::CommandMode>(rd.u8());
    c.vx_cmd_mps = rd.f32();
    c.vy_cmd_mps = rd.f32();
    c.yaw_rate_cmd_dps = rd.f32();
    c.timestamp_us = rd.u64();
  };
  command(r.command);
  command(r.sent.command);
  r.sent.rc_count = rd.u8();
  if (r.sent.rc_count > kMaxRcChannels) return false;
  for (std::size_t i = 0; i < r.sent.rc_count; ++i) r.sent.rc_us[i] = rd.u16();
  return rd.ok() && rd.at_end();
}

inline void encode_health(const fw::AppHealth& h, Writer& w) noexcept {
  for (const std::uint32_t v :
       {h.frames, h.frames_rejected, h.stage_errors, h.radar_timeouts, h.commands, h.no_commands, h.avoiding_frames,
        h.ego_from_radar, h.log_records, h.log_dropped, h.events}) {
    w.u32(v);
  }
}

// --- the driver -------------------------------------------------------------------

/// Memory the driver needs (static on the target, allocated by the host).
struct Workspace {
  std::array<std::uint8_t, kMaxPayloadBytes> payload{};
  std::array<std::uint16_t, kMaxFrameCodes> codes{};
  std::array<char, kMaxConfigTextBytes> config_text{};
  std::array<std::uint8_t, kMaxFrameResultBytes> record{};
  std::array<std::uint8_t, 4096 + 8> port_bytes{};
  fw::config::FirmwareConfig config{};
  fw::config::ConfigReport report{};
};

/// Counts of what one run produced (the image prints them).
struct RunCounts {
  std::uint32_t frames_delivered = 0;
  std::uint32_t frames_processed = 0;
  std::uint32_t fc_rx_events = 0;
  std::uint64_t fc_tx_bytes = 0;
  std::uint64_t log_bytes = 0;
  std::uint64_t turns = 0;
};

inline bool write_record(ByteSink& out, RecordKind kind, std::span<const std::uint8_t> payload) noexcept {
  std::array<std::uint8_t, 8> h{};
  Writer w(h);
  w.u8(static_cast<std::uint8_t>(kind));
  w.u8(0);
  w.u8(0);
  w.u8(0);
  w.u32(static_cast<std::uint32_t>(payload.size()));
  return out.write(w.bytes()) && (payload.empty() || out.write(payload));
}

/// Env is the platform's side of the ports:
///   void set_time_us(std::uint64_t);
///   bool deliver(std::span<const std::uint16_t> codes, std::uint64_t t_us);
///   void inject_fc(std::span<const std::uint8_t>);
///   std::size_t take_fc(std::span<std::uint8_t>);   // transmitted bytes, oldest first
///   std::size_t take_log(std::span<std::uint8_t>);
/// `app` must be built on Env's ports and not yet initialised.
template <class Env>
RunStatus run_stimulus(ByteSource& in, ByteSink& out, Env& env, fw::Application& app, Workspace& ws,
                       RunCounts& counts) noexcept {
  counts = RunCounts{};
  std::array<std::uint8_t, 16> head{};
  if (!in.read_exact(std::span<std::uint8_t>(head.data(), 8))) return RunStatus::kBadStimulus;
  Reader hr(std::span<const std::uint8_t>(head.data(), 8));
  if (hr.u32() != kStimulusMagic) return RunStatus::kBadStimulus;
  const std::uint32_t text_bytes = hr.u32();
  if (text_bytes > ws.config_text.size()) return RunStatus::kBadStimulus;
  if (!in.read_exact(std::span<std::uint8_t>(reinterpret_cast<std::uint8_t*>(ws.config_text.data()), text_bytes))) {
    return RunStatus::kBadStimulus;
  }
  ws.config = fw::config::FirmwareConfig{};
  if (fw::config::load_config_text(std::string_view(ws.config_text.data(), text_bytes), ws.config, ws.report) !=
      fw::config::ConfigStatus::kOk) {
    return RunStatus::kBadConfig;
  }
  fw::config::ConfigError error;
  if (app.init(ws.config, error) != fw::AppStatus::kOk) return RunStatus::kAppInitFailed;
  {
    std::array<std::uint8_t, 4> magic{};
    Writer w(magic);
    w.u32(kResultsMagic);
    if (!out.write(w.bytes())) return RunStatus::kWriteFailed;
  }

  // The next event, read ahead.
  EventKind kind = EventKind::kEnd;
  std::uint32_t length = 0;
  std::uint64_t event_us = 0;
  const auto next_event = [&]() -> bool {
    if (!in.read_exact(head)) return false;
    Reader r(head);
    kind = static_cast<EventKind>(r.u8());
    (void)r.u8();
    (void)r.u8();
    (void)r.u8();
    length = r.u32();
    const std::uint64_t t = r.u64();
    if (t < event_us || t % kTickUs != 0U || length > ws.payload.size()) return false;
    if (kind != EventKind::kFcRx && kind != EventKind::kFrame && kind != EventKind::kEnd) return false;
    if (kind == EventKind::kEnd && length != 0U) return false;
    if (kind == EventKind::kFrame && length % 2U != 0U) return false;
    event_us = t;
    return length == 0U || in.read_exact(std::span<std::uint8_t>(ws.payload.data(), length));
  };
  const auto drain = [&](RecordKind record, std::uint64_t now_us, auto take, std::uint64_t& total) -> bool {
    Writer w(ws.port_bytes);
    w.u64(now_us);
    const std::size_t n = take(std::span<std::uint8_t>(ws.port_bytes.data() + 8, ws.port_bytes.size() - 8));
    if (n == 0U) return true;
    total += n;
    return write_record(out, record, std::span<const std::uint8_t>(ws.port_bytes.data(), 8 + n));
  };

  if (!next_event()) return RunStatus::kBadStimulus;
  std::uint64_t now_us = 0;
  for (;;) {
    if (kind == EventKind::kEnd && now_us >= event_us) break;
    if (++counts.turns > kMaxTurns) return RunStatus::kTooLong;
    now_us += kTickUs;
    env.set_time_us(now_us);
    while (kind != EventKind::kEnd && event_us == now_us) {
      if (kind == EventKind::kFcRx) {
        env.inject_fc(std::span<const std::uint8_t>(ws.payload.data(), length));
        ++counts.fc_rx_events;
      } else {
        const std::size_t n = length / 2U;
        for (std::size_t i = 0; i < n; ++i) {
          ws.codes[i] = static_cast<std::uint16_t>(ws.payload[2 * i] | (ws.payload[2 * i + 1] << 8U));
        }
        if (!env.deliver(std::span<const std::uint16_t>(ws.codes.data(), n), now_us)) return RunStatus::kFrameRefused;
        ++counts.frames_delivered;
      }
      if (!next_event()) return RunStatus::kBadStimulus;
    }
    if (kind != EventKind::kEnd && event_us < now_us) return RunStatus::kBadStimulus;
    if (app.step()) {
      ++counts.frames_processed;
      Writer w(ws.record);
      encode_frame_result(app.last(), w);
      if (w.overflow() || !write_record(out, RecordKind::kFrameResult, w.bytes())) return RunStatus::kWriteFailed;
    }
    if (!drain(
            RecordKind::kFcTx, now_us, [&](std::span<std::uint8_t> b) { return env.take_fc(b); }, counts.fc_tx_bytes) ||
        !drain(
            RecordKind::kLogTx, now_us, [&](std::span<std::uint8_t> b) { return env.take_log(b); }, counts.log_bytes)) {
      return RunStatus::kWriteFailed;
    }
  }
  Writer w(ws.record);
  encode_health(app.health(), w);
  return write_record(out, RecordKind::kHealth, w.bytes()) ? RunStatus::kOk : RunStatus::kWriteFailed;
}

}  // namespace radavoid::test::app_vectors
