#include "firmware/app/host_link.hpp"

#include <span>

#include "firmware/app/application.hpp"
#include "firmware/hostlink/frame_record.hpp"

namespace radavoid::fw {
namespace {

using hostlink::CommandStatus;

std::string_view trim(std::string_view s) noexcept {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

bool HostLink::write_reply() noexcept {
  return port_->write(std::span<const std::uint8_t>(reply_buffer_.data(), reply_length_)) == hal::SerialStatus::kOk;
}

HostRequest HostLink::service(std::uint64_t now_us, std::uint32_t frame) noexcept {
  if (port_ == nullptr) return HostRequest::kNone;
  if (reply_length_ != 0) {
    if (write_reply()) {
      reply_length_ = 0;
    } else if (++reply_attempts_ >= kMaxReplyAttempts) {
      reply_length_ = 0;
      ++health_.host_replies_dropped;
    }
  }
  // One command at a time: while one is being carried out or its reply waits,
  // the next stays in the port's receive buffer.
  if (request_ != HostRequest::kNone || reply_length_ != 0) return HostRequest::kNone;
  const std::uint32_t bad_before = commands_.stats().bad_frames + commands_.stats().overlong;
  for (std::size_t i = 0; i < kHostRxBytesPerStep; ++i) {
    std::uint8_t byte = 0;
    if (port_->read(std::span<std::uint8_t>(&byte, 1U)) == 0U) break;
    if (commands_.push(byte)) {
      ++health_.host_commands;
      handle_command(commands_.request_id(), commands_.text(), now_us, frame);
      break;
    }
  }
  health_.host_bad_frames += commands_.stats().bad_frames + commands_.stats().overlong - bad_before;
  return request_;
}

void HostLink::reply(std::uint16_t id, CommandStatus status, std::string_view text, std::uint64_t now_us,
                     std::uint32_t frame) noexcept {
  if (port_ == nullptr) return;
  reply_length_ = encoder_.reply(frame, now_us, id, static_cast<std::uint8_t>(status), text, reply_buffer_);
  reply_attempts_ = 0;
  if (reply_length_ != 0 && write_reply()) reply_length_ = 0;
}

void HostLink::end_request(CommandStatus status, std::string_view text, std::uint64_t now_us,
                           std::uint32_t frame) noexcept {
  request_ = HostRequest::kNone;
  reply(request_id_, status, text, now_us, frame);
}

void HostLink::handle_command(std::uint16_t id, std::string_view text, std::uint64_t now_us,
                              std::uint32_t frame) noexcept {
  std::array<char, kMaxHostReplyChars + 1> out{};
  TextWriter w(out);
  const hostlink::CommandWords words = hostlink::split_command(text);
  const std::string_view verb = words.verb;

  if (verb == "get") {
    if (words.rest.empty() || words.rest.find(' ') != std::string_view::npos) {
      reply(id, CommandStatus::kBadArguments, "usage: get KEY", now_us, frame);
      return;
    }
    w.text(words.rest).text(" = ");
    if (config::write_config_value(running_, words.rest, w) != config::ConfigStatus::kOk) {
      w = TextWriter(out);
      w.text("unknown key '").text(words.rest).text("'");
      reply(id, CommandStatus::kRejected, w.view(), now_us, frame);
      return;
    }
    reply(id, CommandStatus::kOk, w.view(), now_us, frame);
    return;
  }

  HostRequest request = HostRequest::kApply;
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
      reply(id, CommandStatus::kBadArguments, "usage: set KEY = VALUE", now_us, frame);
      return;
    }
    pending_config_ = running_;
    config::ConfigError error;
    if (config::set_config_value(pending_config_, key, value, error) != config::ConfigStatus::kOk) {
      config::describe_error(error, w);
      reply(id, CommandStatus::kRejected, w.view(), now_us, frame);
      return;
    }
  } else if (verb == "defaults") {
    if (!words.rest.empty()) {
      reply(id, CommandStatus::kBadArguments, "usage: defaults", now_us, frame);
      return;
    }
    pending_config_ = config::FirmwareConfig{};
  } else if (verb == "save") {
    if (!words.rest.empty()) {
      reply(id, CommandStatus::kBadArguments, "usage: save", now_us, frame);
      return;
    }
    if (!has_store_) {
      reply(id, CommandStatus::kNoStore, "no configuration store on this board", now_us, frame);
      return;
    }
    request = HostRequest::kSave;
  } else if (verb == "health" || verb == "status") {
    health_text_.write_health_text(w);
    reply(id, CommandStatus::kOk, w.view(), now_us, frame);
    return;
  } else if (verb == "record") {
    if (words.rest == "on" || words.rest == "off") {
      recording_ = words.rest == "on";
      reply(id, CommandStatus::kOk, recording_ ? "recording on" : "recording off", now_us, frame);
    } else {
      reply(id, CommandStatus::kBadArguments, "usage: record on|off", now_us, frame);
    }
    return;
  } else {
    w.text("unknown command '").text(verb).text("' (get, set, defaults, save, health, record)");
    reply(id, CommandStatus::kUnknownCommand, w.view(), now_us, frame);
    return;
  }
  // set, defaults, save: carried out once the RC stream has wound down.
  request_ = request;
  request_us_ = now_us;
  request_id_ = id;
}

void HostLink::record(const hal::RawFrame& frame) noexcept {
  if (!recording_ || port_ == nullptr) return;
  if (reply_length_ != 0) {  // a reply waits for room: it goes first
    ++health_.record_dropped;
    return;
  }
  switch (hostlink::send_frame_record(*port_, frame, record_sequence_)) {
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
