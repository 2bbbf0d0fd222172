#pragma once
/// @file
/// The log writer: the application's records on the log port (its own port,
/// never the flight controller's): per frame the detections, tracks and
/// command (each when its log_* key is on), the health record every
/// log_health_period_ms, and events (the handshake's outcome, the
/// configuration's source). All or nothing: a full port drops a record,
/// never a part of it, and never delays the pipeline or the link; written
/// and dropped records are counted (log_records, log_dropped, events).
/// The host link's replies share its encoder (one record sequence).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/capacities.hpp"
#include "dsp/detection.hpp"
#include "firmware/config/config.hpp"
#include "firmware/log/log_records.hpp"
#include "firmware/msp/link.hpp"
#include "hal/serial_port.hpp"
#include "tracking/track.hpp"

namespace radavoid::fw {

struct AppHealth;

class LogWriter {
 public:
  /// `port`: the log port (nullptr: no log); `config`: the application's
  /// configuration in force (log_* keys).
  LogWriter(hal::SerialPort* port, const config::AppConfig& config, AppHealth& health) noexcept
      : port_(port), config_(config), health_(health) {}
  LogWriter(const LogWriter&) = delete;
  LogWriter& operator=(const LogWriter&) = delete;

  [[nodiscard]] bool enabled() const noexcept { return port_ != nullptr; }
  /// The health period starts at `now_us`.
  void start(std::uint64_t now_us) noexcept { last_health_us_ = now_us; }
  /// True once per log_health_period_ms (the period then starts again).
  /// Inline, as the outcome check in handshake(): every main-loop turn asks.
  [[nodiscard]] bool health_due(std::uint64_t now_us) noexcept {
    if (now_us - last_health_us_ < static_cast<std::uint64_t>(config_.log_health_period_ms) * 1000ULL) return false;
    last_health_us_ = now_us;
    return true;
  }

  /// Frame `frame`'s records, each when its key is on.
  void frame(std::uint32_t frame, const dsp::DetectionList& detections, const tracking::TrackList& tracks,
             const log::CommandRecord& sent) noexcept;
  /// The handshake's outcome as an event, once per new outcome (a completed
  /// handshake, or a failure); nothing when it is not new.
  void handshake(const msp::HandshakeInfo& handshake, std::uint32_t frame, std::uint64_t now_us) noexcept {
    if (handshake.completed != handshakes_logged_ ||
        (handshake.status != msp::HandshakeStatus::kPending && handshake.status != handshake_status_logged_)) {
      report_handshake(handshake, frame, now_us);
    }
  }
  void event(log::Severity severity, std::string_view text, std::uint32_t frame, std::uint64_t now_us) noexcept;
  void health(const log::HealthRecord& record, std::uint32_t frame, std::uint64_t now_us) noexcept;

  /// The encoder (the host link's replies share its record sequence).
  [[nodiscard]] log::LogEncoder& encoder() noexcept { return encoder_; }

 private:
  void write(std::size_t n) noexcept;
  void report_handshake(const msp::HandshakeInfo& handshake, std::uint32_t frame, std::uint64_t now_us) noexcept;

  hal::SerialPort* port_;
  const config::AppConfig& config_;
  AppHealth& health_;
  log::LogEncoder encoder_;
  std::uint64_t last_health_us_ = 0;
  std::uint32_t handshakes_logged_ = 0;  ///< handshakes already reported
  msp::HandshakeStatus handshake_status_logged_ = msp::HandshakeStatus::kPending;
  std::array<std::uint8_t, log::kMaxFrameBytes> buffer_{};
};

}  // namespace radavoid::fw
