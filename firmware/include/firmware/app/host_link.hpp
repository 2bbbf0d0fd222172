#pragma once
/// @file
/// The host-link service: the command channel on the log port
/// (firmware/hostlink/host_command.hpp) and the raw-frame recording mode
/// (firmware/hostlink/frame_record.hpp).
///
/// One command at a time: `get`, `health` / `status` and `record` are
/// answered at once, and so is every refusal (usage, unknown key or
/// command, a value the rules refuse, `save` without a store); `set`,
/// `defaults` and `save` become the request in progress, which the
/// application carries out once the RC stream has wound down and then ends
/// with its reply (end_request()). While a request is in progress or a
/// reply waits for room on the port, the next command stays in the port's
/// receive buffer. A reply the port does not take is tried again each turn,
/// and dropped after kMaxReplyAttempts turns. Counted in the application's
/// health (host_commands, host_bad_frames, host_replies_dropped, and the
/// recording's frames_recorded, record_dropped, record_errors).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/capacities.hpp"
#include "common/text_writer.hpp"
#include "firmware/config/config.hpp"
#include "firmware/hostlink/host_command.hpp"
#include "firmware/log/log_records.hpp"
#include "hal/radar_front_end.hpp"
#include "hal/serial_port.hpp"

namespace radavoid::fw {

struct AppHealth;

/// Main-loop turns a reply may wait for room on the port before it is dropped.
inline constexpr std::uint32_t kMaxReplyAttempts = 1000;

/// What the application is asked to carry out (with the RC stream wound down first).
enum class HostRequest : std::uint8_t {
  kNone,
  kApply,  ///< re-initialise with requested_config() (`set`, `defaults`)
  kSave,   ///< save the running configuration (`save`)
};

/// Writes the `health` reply's text (the application's counters).
class HealthText {
 public:
  HealthText() = default;
  HealthText(const HealthText&) = delete;
  HealthText& operator=(const HealthText&) = delete;
  virtual void write_health_text(TextWriter& w) const noexcept = 0;

 protected:
  ~HealthText() = default;
};

class HostLink {
 public:
  /// `port`: the log port (nullptr: no host link); `has_store`: `save` is
  /// possible; `encoder`: the log's (the replies are log records); `running`:
  /// the application's configuration in force (`get`, the start of `set`).
  HostLink(hal::SerialPort* port, bool has_store, log::LogEncoder& encoder, const config::FirmwareConfig& running,
           const HealthText& health_text, AppHealth& health) noexcept
      : port_(port),
        encoder_(encoder),
        running_(running),
        health_text_(health_text),
        health_(health),
        has_store_(has_store) {}
  HostLink(const HostLink&) = delete;
  HostLink& operator=(const HostLink&) = delete;

  /// One main-loop turn: the waiting reply first, then at most
  /// kHostRxBytesPerStep bytes, up to one complete command. Returns the
  /// request that command made (kNone: none made this turn). `frame`: the
  /// radar frame number the replies carry.
  HostRequest service(std::uint64_t now_us, std::uint32_t frame) noexcept;
  /// The request in progress (kNone: none), since request_us().
  [[nodiscard]] HostRequest request() const noexcept { return request_; }
  [[nodiscard]] std::uint64_t request_us() const noexcept { return request_us_; }
  /// What kApply asks for.
  [[nodiscard]] const config::FirmwareConfig& requested_config() const noexcept { return pending_config_; }
  /// The request is carried out (or failed): no request in progress, the reply sent.
  void end_request(hostlink::CommandStatus status, std::string_view text, std::uint64_t now_us,
                   std::uint32_t frame) noexcept;

  /// The raw-frame recording mode (`record on|off`).
  [[nodiscard]] bool recording() const noexcept { return recording_; }
  /// When recording: `frame` (processed, its command given to the link) as a
  /// raw-frame record, unless a reply waits (it goes first) or the port has no room.
  void record(const hal::RawFrame& frame) noexcept;

 private:
  void handle_command(std::uint16_t id, std::string_view text, std::uint64_t now_us, std::uint32_t frame) noexcept;
  void reply(std::uint16_t id, hostlink::CommandStatus status, std::string_view text, std::uint64_t now_us,
             std::uint32_t frame) noexcept;
  [[nodiscard]] bool write_reply() noexcept;

  hal::SerialPort* port_;
  log::LogEncoder& encoder_;
  const config::FirmwareConfig& running_;
  const HealthText& health_text_;
  AppHealth& health_;
  hostlink::CommandDecoder commands_;
  config::FirmwareConfig pending_config_{};
  std::uint64_t request_us_ = 0;
  std::size_t reply_length_ = 0;  ///< a reply waiting for room on the port (0: none)
  std::uint32_t reply_attempts_ = 0;
  std::uint16_t request_id_ = 0;
  std::uint16_t record_sequence_ = 0;
  HostRequest request_ = HostRequest::kNone;
  bool has_store_;
  bool recording_ = false;
  std::array<std::uint8_t, log::kMaxFrameBytes> reply_buffer_{};
};

}  // namespace radavoid::fw
