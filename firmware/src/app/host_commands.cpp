// What fw::Application does for the host link (firmware/app/host_link.hpp):
// carrying out `set`, `defaults` and `save` once the RC stream has wound
// down, and the `health` reply's text.
#include "firmware/app/application.hpp"

namespace radavoid::fw {
namespace {

using hostlink::CommandStatus;

/// Longest wait for the link to wind the RC stream down (neutral period at
/// most 1000 ms, plus one RC period) before re-configuring or saving anyway.
constexpr std::uint64_t kQuiesceTimeout_us = 1'500'000U;

const char* stream_name(msp::StreamState s) noexcept {
  switch (s) {
    case msp::StreamState::kIdentifying:
      return "identifying";
    case msp::StreamState::kSilent:
      return "silent";
    case msp::StreamState::kStreaming:
      return "streaming";
    case msp::StreamState::kNeutral:
      return "neutral";
  }
  return "?";
}

const char* source_name(config::LoadSource s) noexcept {
  switch (s) {
    case config::LoadSource::kBank0:
      return "flash_bank0";
    case config::LoadSource::kBank1:
      return "flash_bank1";
    case config::LoadSource::kDefaults:
      return "defaults";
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

void Application::quiesce_step(std::uint64_t now_us) noexcept {
  if (supervisor_.skip_frame(now_us)) {
    ++health_.reconfigure_frames_skipped;
    no_command(now_us);
  }
  link_.service();
  const msp::StreamState s = link_.telemetry().stream;
  const bool quiet = s != msp::StreamState::kStreaming && s != msp::StreamState::kNeutral;
  if (quiet || now_us - host_.request_us() >= kQuiesceTimeout_us) finish_quiesce(now_us);
}

void Application::finish_quiesce(std::uint64_t now_us) noexcept {
  const std::uint32_t frame = last_.detections.frame_sequence;
  std::array<char, kMaxHostReplyChars + 1> out{};
  TextWriter w(out);
  if (host_.request() == HostRequest::kSave) {
    if (ports_.config_store->save(config_) == config::StoreStatus::kOk) {
      ++health_.saves;
      host_.end_request(CommandStatus::kOk, "saved", now_us, frame);
    } else {
      host_.end_request(CommandStatus::kFlashError, "save failed: the previous stored copy is kept", now_us, frame);
    }
    return;
  }
  // Apply: every stage and the radar again, from the new configuration.
  // The link starts over (handshake, then the good commands it needs before
  // streaming), so nothing computed with the old geometry reaches the FC.
  const config::FirmwareConfig previous = config_;
  config::ConfigError error;
  if (init(host_.requested_config(), error) == AppStatus::kOk) {
    ++health_.reconfigurations;
    host_.end_request(CommandStatus::kOk, "applied", now_us, frame);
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
  host_.end_request(CommandStatus::kApplyFailed, w.view(), now_us, frame);
}

void Application::write_health_text(TextWriter& w) const noexcept {
  const hal::RadarHealth radar = ports_.radar.health();
  const msp::LinkCounters& link = link_.counters();
  // "name=value " per counter, in the order of kHealthCounters (the host tools read it), then whether
  // frames are being recorded, the stream state and the configuration's source.
  for (const HealthCounterInfo& c : kHealthCounters)
    w.text(c.name).text("=").u64(c.value(health_, radar, link)).text(" ");
  w.text("recording=").u64(host_.recording() ? 1U : 0U).text(" ");
  w.text("stream=").text(stream_name(link_.telemetry().stream));
  w.text(" config=").text(source_name(config_source_));
}

}  // namespace radavoid::fw
