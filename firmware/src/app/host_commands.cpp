// The host link of fw::Application: configuration commands, the health
// query and the raw-frame recording mode, on the log port
// (firmware/hostlink/host_command.hpp, firmware/hostlink/frame_record.hpp).
#include <cstring>

#include "firmware/app/application.hpp"
#include "firmware/hostlink/frame_record.hpp"

namespace radavoid::fw {
namespace {

using hostlink::CommandStatus;

/// Longest wait for the link to wind the RC stream down (neutral period at
/// most 1000 ms, plus one RC period) before re-configuring or saving anyway.
constexpr std::uint64_t kQuiesceTimeout_us = 1'500'000U;
/// Main-loop turns a reply may wait for room on the port before it is dropped.
constexpr std::uint32_t kMaxReplyAttempts = 1000;

std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

const char* stream_name(msp::StreamState s) noexcept {
  switch (s) {
    case msp::StreamState::kIdentifying: return "identifying";
    case msp::StreamState::kSilent: return "silent";
    case msp::StreamState::kStreaming: return "streaming";
    case msp::StreamState::kNeutral: return "neutral";
  }
  return "?";
}

const char* source_name(config::LoadSource s) noexcept {
  switch (s) {
    case config::LoadSource::kBank0: return "flash_bank0";
    case config::LoadSource::kBank1: return "flash_bank1";
    case config::LoadSource::kDefaults: return "defaults";
  }
  return "?";
}

// The longest health reply: every counter at 10 digits, the longest state names.
constexpr std::size_t longest_health_text() noexcept {
  std::size_t n = std::string_view("recording=1 stream=identifying config=flash_bank0").size();
  for (const HealthCounterInfo& c : kHealthCounters) n += c.name.size() + 12;  // '=', 10 digits, ' '
  return n;
}
static_assert(longest_health_text() <= kMaxHostReplyChars, "the health reply fits in one reply");

}  // namespace

void Application::service_host(std::uint64_t now_us) noexcept {
  if (ports_.log_port == nullptr) return;
  if (reply_length_ != 0) {
    if (ports_.log_port->write(std::span<const std::uint8_t>(reply_buffer_.data(), reply_length_)) ==
        hal::SerialStatus::kOk) {
      reply_length_ = 0;
    } else if (++reply_attempts_ >= kMaxReplyAttempts) {
      reply_length_ = 0;
      ++health_.host_replies_dropped;
    }
  }
  // One command at a time: while one is being carried out or its reply waits,
  // the next stays in the port's receive buffer.
  if (quiesce_ != Quiesce::kNone || reply_length_ != 0) return;
  const std::uint32_t bad_before = commands_.stats().bad_frames + commands_.stats().overlong;
  for (std::size_t i = 0; i < kHostRxBytesPerStep; ++i) {
    std::uint8_t byte = 0;
    if (ports_.log_port->read(std::span<std::uint8_t>(&byte, 1U)) == 0U) break;
    if (commands_.push(byte)) {
      ++health_.host_commands;
      handle_command(commands_.request_id(), commands_.text(), now_us);
      break;
    }
  }
  health_.host_bad_frames += commands_.stats().bad_frames + commands_.stats().overlong - bad_before;
}

void Application::send_reply(std::uint16_t id, CommandStatus status, std::string_view text,
                             std::uint64_t now_us) noexcept {
  if (ports_.log_port == nullptr) return;
  reply_length_ = log_.reply(last_.detections.frame_sequence, now_us, id, static_cast<std::uint8_t>(status), text,
                             reply_buffer_);
  reply_attempts_ = 0;
  if (reply_length_ != 0 && ports_.log_port->write(std::span<const std::uint8_t>(reply_buffer_.data(),
                                                                                 reply_length_)) ==
                                hal::SerialStatus::kOk) {
    reply_length_ = 0;
  }
}

void Application::handle_command(std::uint16_t id, std::string_view text, std::uint64_t now_us) noexcept {
  std::array<char, kMaxHostReplyChars + 1> out{};
  TextWriter w(out);
  const hostlink::CommandWords words = hostlink::split_command(text);
  const std::string_view verb = words.verb;

  if (verb == "get") {
    if (words.rest.empty() || words.rest.find(' ') != std::string_view::npos) {
      send_reply(id, CommandStatus::kBadArguments, "usage: get KEY", now_us);
      return;
    }
    w.text(words.rest).text(" = ");
    if (config::write_config_value(config_, words.rest, w) != config::ConfigStatus::kOk) {
      w = TextWriter(out);
      w.text("unknown key '").text(words.rest).text("'");
      send_reply(id, CommandStatus::kRejected, w.view(), now_us);
      return;
    }
    send_reply(id, CommandStatus::kOk, w.view(), now_us);
    return;
  }

  if (verb == "set") {
    // "KEY = VALUE" (the file's form) or "KEY VALUE".
    std::string_view key;
    std::string_view value;
    const std::size_t eq = words.rest.find('=');
    if (eq != std::string_view::npos) {
      key = trim(words.rest.substr(0, eq));
      value = trim(words.rest.substr(eq + 1U));
    } else {
      const hostlink::CommandWords kv = hostlink::split_command(words.rest);
      key = kv.verb;
      value = kv.rest;
    }
    if (key.empty() || value.empty() || key.find(' ') != std::string_view::npos) {
      send_reply(id, CommandStatus::kBadArguments, "usage: set KEY = VALUE", now_us);
      return;
    }
    pending_config_ = config_;
    config::ConfigError error;
    if (config::set_config_value(pending_config_, key, value, error) != config::ConfigStatus::kOk) {
      config::describe_error(error, w);
      send_reply(id, CommandStatus::kRejected, w.view(), now_us);
      return;
    }
    quiesce_ = Quiesce::kApply;
  } else if (verb == "defaults") {
    if (!words.rest.empty()) {
      send_reply(id, CommandStatus::kBadArguments, "usage: defaults", now_us);
      return;
    }
    pending_config_ = config::FirmwareConfig{};
    quiesce_ = Quiesce::kApply;
  } else if (verb == "save") {
    if (!words.rest.empty()) {
      send_reply(id, CommandStatus::kBadArguments, "usage: save", now_us);
      return;
    }
    if (ports_.config_store == nullptr) {
      send_reply(id, CommandStatus::kNoStore, "no configuration store on this board", now_us);
      return;
    }
    quiesce_ = Quiesce::kSave;
  } else if (verb == "health" || verb == "status") {
    write_health_text(w);
    send_reply(id, CommandStatus::kOk, w.view(), now_us);
    return;
  } else if (verb == "record") {
    if (words.rest == "on" || words.rest == "off") {
      recording_ = words.rest == "on";
      send_reply(id, CommandStatus::kOk, recording_ ? "recording on" : "recording off", now_us);
    } else {
      send_reply(id, CommandStatus::kBadArguments, "usage: record on|off", now_us);
    }
    return;
  } else {
    w.text("unknown command '").text(verb).text("' (get, set, defaults, save, health, record)");
    send_reply(id, CommandStatus::kUnknownCommand, w.view(), now_us);
    return;
  }
  // set, defaults, save: the RC stream winds down first (quiesce_step).
  quiesce_start_us_ = now_us;
  quiesce_request_id_ = id;
  avoidance::StickCommand none{};
  none.timestamp_us = now_us;
  link_.submit(none, msp::kFaultNone);
}

void Application::quiesce_step(std::uint64_t now_us) noexcept {
  hal::RawFrame frame;
  if (ports_.radar.acquire_frame(frame) == hal::RadarStatus::kOk) {
    ports_.radar.release_frame();
    ++health_.reconfigure_frames_skipped;
    last_frame_us_ = now_us;
    avoidance::StickCommand none{};
    none.timestamp_us = now_us;
    link_.submit(none, msp::kFaultNone);
  }
  link_.service();
  const msp::StreamState s = link_.telemetry().stream;
  const bool quiet = s != msp::StreamState::kStreaming && s != msp::StreamState::kNeutral;
  if (quiet || now_us - quiesce_start_us_ >= kQuiesceTimeout_us) finish_quiesce(now_us);
}

void Application::finish_quiesce(std::uint64_t now_us) noexcept {
  const Quiesce what = quiesce_;
  quiesce_ = Quiesce::kNone;
  std::array<char, kMaxHostReplyChars + 1> out{};
  TextWriter w(out);
  if (what == Quiesce::kSave) {
    if (ports_.config_store->save(config_) == config::StoreStatus::kOk) {
      ++health_.saves;
      send_reply(quiesce_request_id_, CommandStatus::kOk, "saved", now_us);
    } else {
      send_reply(quiesce_request_id_, CommandStatus::kFlashError, "save failed: the previous stored copy is kept",
                 now_us);
    }
    return;
  }
  // Apply: every stage and the radar again, from the new configuration.
  // The link starts over (handshake, then the good commands it needs before
  // streaming), so nothing computed with the old geometry reaches the FC.
  const config::FirmwareConfig previous = config_;
  config::ConfigError error;
  if (init(pending_config_, error) == AppStatus::kOk) {
    ++health_.reconfigurations;
    send_reply(quiesce_request_id_, CommandStatus::kOk, "applied", now_us);
    return;
  }
  w.text("not applied: ");
  if (error.detail != nullptr && error.detail[0] != '\0') {
    w.text(error.detail);
  } else {
    w.text("the radar refused the configuration");
  }
  config::ConfigError again;
  if (init(previous, again) != AppStatus::kOk) w.text("; the previous configuration failed too: stopped");
  send_reply(quiesce_request_id_, CommandStatus::kApplyFailed, w.view(), now_us);
}

void Application::write_health_text(TextWriter& w) const noexcept {
  const hal::RadarHealth radar = ports_.radar.health();
  const msp::LinkCounters& link = link_.counters();
  // "name=value " per counter, in the order of kHealthCounters (the host tools read it), then whether
  // frames are being recorded, the stream state and the configuration's source.
  for (const HealthCounterInfo& c : kHealthCounters)
    w.text(c.name).text("=").u64(c.value(health_, radar, link)).text(" ");
  w.text("recording=").u64(recording_ ? 1U : 0U).text(" ");
  w.text("stream=").text(stream_name(link_.telemetry().stream));
  w.text(" config=").text(source_name(config_source_));
}

void Application::record_frame(const hal::RawFrame& frame) noexcept {
  if (ports_.log_port == nullptr) return;
  if (reply_length_ != 0) {  // a reply waits for room: it goes first
    ++health_.record_dropped;
    return;
  }
  switch (hostlink::send_frame_record(*ports_.log_port, frame, record_sequence_)) {
    case hostlink::RecordStatus::kOk:
      ++record_sequence_;
      ++health_.frames_recorded;
      break;
    case hostlink::RecordStatus::kNoRoom:
      ++health_.record_dropped;
      break;
    case hostlink::RecordStatus::kTooLarge:
    case hostlink::RecordStatus::kBadFrame:
    case hostlink::RecordStatus::kPortError:
      ++health_.record_errors;
      break;
  }
}

}  // namespace radavoid::fw
