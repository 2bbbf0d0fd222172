#pragma once
/// @file
/// The firmware application: one piece of code for the board and the host.
/// Per radar frame: acquire, detect, estimate the own velocity, track, plan,
/// shape the command, hand it to the flight-controller link; between frames:
/// service the link, watch for a missing radar, kick the watchdog; and write
/// the log stream to its own port (never the flight controller's).
///
/// Faults never leave a stale or invalid command with the vehicle: a stage
/// error, a frame that is rejected (by the detector, or for a stuck ADC
/// channel), a non-finite value in any stage's output, a chip fault or an
/// overrun reported by the front end, or no frame for two frame periods gives
/// the link "no command" with the fault bit, and the link sends neutral
/// values, then stops streaming (firmware/msp/link.hpp). A chip fault also
/// programs the front end again; a stage that produced a non-finite value is
/// started afresh within that frame: the detector and the planner by their
/// reset() (the state init() would clear, bit for bit, without designing the
/// detector's tables again; init() once if the very next frame is non-finite
/// too), the tracker by init() (it only clears state), the shaper by reset().
/// Each is counted (AppHealth, the log's health records).
///
/// The caller owns the object (a static on the board: about 160 KiB with the
/// detector's workspace at full capacity) and calls step() from its main loop.

#include <array>
#include <cstdint>

#include "avoidance/command_shaper.hpp"
#include "avoidance/planner.hpp"
#include "dsp/detector.hpp"
#include "firmware/app/gain_control.hpp"
#include "firmware/app/health_counters.hpp"
#include "firmware/app/stage_checks.hpp"
#include "firmware/config/config.hpp"
#include "firmware/config/config_store.hpp"
#include "firmware/hostlink/host_command.hpp"
#include "firmware/log/log_records.hpp"
#include "firmware/msp/link.hpp"
#include "hal/clock.hpp"
#include "hal/radar_front_end.hpp"
#include "hal/serial_port.hpp"
#include "hal/watchdog.hpp"
#include "tracking/ego_velocity.hpp"
#include "tracking/tracker.hpp"

namespace radavoid::fw {

/// What the application runs on (references to the board's or the emulated HAL).
struct AppPorts {
  hal::RadarFrontEnd& radar;
  hal::SerialPort& fc_port;         ///< MSP only
  hal::SerialPort* log_port;        ///< the log stream; nullptr: no log
  const hal::Clock& clock;
  hal::Watchdog* watchdog;          ///< nullptr: none (host)
  StageTap* stage_tap = nullptr;    ///< host fault injection only; nullptr on the board
  /// The configuration kept in flash (init_from_store, the `save` command);
  /// nullptr: none (then `save` answers kNoStore).
  config::ConfigStore* config_store = nullptr;
};

enum class [[nodiscard]] AppStatus : std::uint8_t {
  kOk = 0,
  kInvalidConfig,  ///< the configuration (or a stage's init) was refused: see the ConfigError
  kRadarError,     ///< the front end refused its configuration or did not start
};

/// The results of the last processed frame (what replay writes to its CSVs).
struct FrameResult {
  dsp::DetectionList detections{};
  dsp::DetectorStatus detector_status = dsp::DetectorStatus::kOk;
  tracking::TrackList tracks{};
  avoidance::StickCommand command{};
  std::uint8_t faults = 0;  ///< msp::LinkFault bits handed to the link with the command
  std::int8_t stuck_channel = kNoStuckChannel;  ///< the ADC channel found stuck (the frame was rejected)
  bool nonfinite = false;   ///< a stage's output was not finite (no command)
  std::uint8_t pga_gain_code = 0;  ///< the IF gain code in force after this frame (the AGC's choice)
  log::CommandRecord sent{};  ///< the command and the RC channels last sent to the FC (none: not streaming)
};

class Application {
 public:
  explicit Application(const AppPorts& ports) noexcept;
  Application(const Application&) = delete;
  Application& operator=(const Application&) = delete;

  /// Configures every stage and the radar, and starts acquisition. On an
  /// error nothing runs, and `error` says which key or rule.
  AppStatus init(const config::FirmwareConfig& config, config::ConfigError& error) noexcept;
  /// Start-up on the board: the newest valid configuration in the store (the
  /// other copy, or the defaults, when it is not usable), then init(). If the
  /// stored configuration passes its rules but a stage refuses it, the
  /// defaults. The outcome and its reason go to the log as an event. Without
  /// a store: the defaults.
  AppStatus init_from_store(config::ConfigError& error) noexcept;
  /// One turn of the main loop (bounded work): at most one frame through the
  /// pipeline, the link serviced, the radar watched, the watchdog kicked.
  /// Returns true when a frame was processed (then see last()).
  bool step() noexcept;

  [[nodiscard]] const FrameResult& last() const noexcept { return last_; }
  [[nodiscard]] const AppHealth& health() const noexcept { return health_; }
  [[nodiscard]] const msp::FcLink& link() const noexcept { return link_; }
  [[nodiscard]] const dsp::Detector& detector() const noexcept { return detector_; }
  [[nodiscard]] const config::FirmwareConfig& config() const noexcept { return config_; }
  [[nodiscard]] bool recording() const noexcept { return recording_; }
  /// Where init_from_store() took the configuration from.
  [[nodiscard]] config::LoadSource config_source() const noexcept { return config_source_; }

 private:
  void process_frame(const hal::RawFrame& frame) noexcept;
  void radar_fault(bool chip_fault, std::uint64_t now_us) noexcept;
  void nonfinite(FrameResult& r) noexcept;
  void control_gain(FrameResult& r) noexcept;
  void write_log(std::uint32_t frame) noexcept;
  void write_log_frame(std::size_t n) noexcept;
  void write_health(std::uint64_t now_us) noexcept;
  void log_handshake(const msp::HandshakeInfo& handshake, std::uint64_t now_us) noexcept;
  void log_event(log::Severity severity, std::string_view text, std::uint64_t now_us) noexcept;

  // The host link (firmware/src/app/host_commands.cpp).
  enum class Quiesce : std::uint8_t { kNone, kApply, kSave };
  void service_host(std::uint64_t now_us) noexcept;
  void handle_command(std::uint16_t id, std::string_view text, std::uint64_t now_us) noexcept;
  void quiesce_step(std::uint64_t now_us) noexcept;
  void finish_quiesce(std::uint64_t now_us) noexcept;
  void write_health_text(TextWriter& w) const noexcept;
  void send_reply(std::uint16_t id, hostlink::CommandStatus status, std::string_view text,
                  std::uint64_t now_us) noexcept;
  void record_frame(const hal::RawFrame& frame) noexcept;

  AppPorts ports_;
  config::FirmwareConfig config_{};
  bool running_ = false;

  dsp::Detector detector_;
  std::array<std::uint32_t, dsp::kMaxDetectorSampleWords> samples_{};
  std::array<float, dsp::kMaxDetectorCells> cells_{};
  tracking::Tracker tracker_;
  tracking::EgoVelocityEstimator ego_;
  avoidance::Planner planner_;
  avoidance::CommandShaper shaper_;
  msp::FcLink link_;
  GainControl agc_;
  log::LogEncoder log_;
  std::array<std::uint8_t, log::kMaxFrameBytes> log_buffer_{};

  FrameResult last_{};
  AppHealth health_{};
  std::uint64_t last_frame_us_ = 0;     ///< arrival (clock) of the last frame
  std::uint64_t last_frame_time_us_ = 0;  ///< the last frame's own timestamp
  std::uint64_t last_health_us_ = 0;
  float last_yaw_deg_ = 0.0F;
  std::uint64_t last_yaw_us_ = 0;
  avoidance::Vec2 own_velocity_mps_{};
  float lateral_offset_m_ = 0.0F;  ///< body y since our commands took over (dead-reckoned)
  bool radar_timed_out_ = false;
  std::uint32_t seen_chip_faults_ = 0;   ///< the front end's counters last looked at
  std::uint32_t seen_overruns_ = 0;
  /// How far the detector's recovery from non-finite detections has gone:
  /// reset() first; init() (its tables designed again) when the very next
  /// frame is non-finite too; nothing more until a finite frame (a fault the
  /// detector's own memory does not explain must not cost init() per frame).
  enum class DetectorRecovery : std::uint8_t { kNone, kReset, kInit };
  DetectorRecovery detector_recovery_ = DetectorRecovery::kNone;
  bool radar_restart_pending_ = false;   ///< reprogramming after a chip fault was refused
  std::uint64_t radar_restart_us_ = 0;   ///< last attempt
  std::uint32_t handshakes_logged_ = 0;   ///< handshakes already reported on the log
  msp::HandshakeStatus handshake_status_logged_ = msp::HandshakeStatus::kPending;

  // Host link state.
  hostlink::CommandDecoder commands_;
  std::array<std::uint8_t, log::kMaxFrameBytes> reply_buffer_{};
  std::size_t reply_length_ = 0;        ///< a reply waiting for room on the port (0: none)
  std::uint32_t reply_attempts_ = 0;
  Quiesce quiesce_ = Quiesce::kNone;    ///< re-configuring or saving: no frames processed, no command to the FC
  std::uint64_t quiesce_start_us_ = 0;
  std::uint16_t quiesce_request_id_ = 0;
  config::FirmwareConfig pending_config_{};
  bool recording_ = false;
  std::uint16_t record_sequence_ = 0;
  config::LoadSource config_source_ = config::LoadSource::kDefaults;
};

}  // namespace radavoid::fw
