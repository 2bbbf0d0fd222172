#pragma once
/// @file
/// The firmware application: one piece of code for the board and the host.
/// Per radar frame: acquire, detect, estimate the own velocity, track, plan,
/// shape the command, hand it to the flight-controller link; between frames:
/// service the link, watch for a missing radar, kick the watchdog; and write
/// the log stream to its own port (never the flight controller's).
///
/// Faults never leave a stale or invalid command with the vehicle: a stage
/// error, a frame that is rejected, or no frame for two frame periods gives
/// the link "no command" with the fault bit, and the link sends neutral
/// values, then stops streaming (firmware/msp/link.hpp).
///
/// The caller owns the object (a static on the board: about 150 KiB with the
/// detector's workspace at full capacity) and calls step() from its main loop.

#include <array>
#include <cstdint>

#include "avoidance/command_shaper.hpp"
#include "avoidance/planner.hpp"
#include "dsp/detector.hpp"
#include "firmware/app/gain_control.hpp"
#include "firmware/config/config.hpp"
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
};

enum class [[nodiscard]] AppStatus : std::uint8_t {
  kOk = 0,
  kInvalidConfig,  ///< the configuration (or a stage's init) was refused: see the ConfigError
  kRadarError,     ///< the front end refused its configuration or did not start
};

/// Health counters (never reset while running); also sent as a health record.
struct AppHealth {
  std::uint32_t frames = 0;            ///< frames taken from the front end
  std::uint32_t frames_rejected = 0;   ///< the detector refused the frame (size, codes, clipped, silent)
  std::uint32_t stage_errors = 0;      ///< tracker, planner or shaper refused their input
  std::uint32_t radar_timeouts = 0;    ///< no frame for two frame periods (counted once per outage)
  std::uint32_t commands = 0;          ///< valid commands handed to the link
  std::uint32_t no_commands = 0;       ///< "no command" handed to the link
  std::uint32_t avoiding_frames = 0;
  std::uint32_t ego_from_radar = 0;    ///< frames whose own velocity came from the radar estimate
  std::uint32_t log_records = 0;       ///< log records written
  std::uint32_t log_dropped = 0;       ///< log records dropped (the log port was full)
  std::uint32_t events = 0;            ///< event records made (handshake results)
  std::uint32_t gain_changes = 0;      ///< IF gain changes by the AGC (radar reconfigured)
};

/// Health counter ids in the log's health records.
enum HealthId : std::uint8_t {
  kHealthFrames = 1,
  kHealthFramesRejected,
  kHealthStageErrors,
  kHealthRadarTimeouts,
  kHealthCommands,
  kHealthNoCommands,
  kHealthAvoiding,
  kHealthLogDropped,
  kHealthRadarOverruns,
  kHealthRadarChipFaults,
  kHealthMspFramesSent,
  kHealthMspRepliesOk,
  kHealthMspFailsafes,
};

/// The results of the last processed frame (what replay writes to its CSVs).
struct FrameResult {
  dsp::DetectionList detections{};
  dsp::DetectorStatus detector_status = dsp::DetectorStatus::kOk;
  tracking::TrackList tracks{};
  avoidance::StickCommand command{};
  std::uint8_t faults = 0;  ///< msp::LinkFault bits handed to the link with the command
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
  /// One turn of the main loop (bounded work): at most one frame through the
  /// pipeline, the link serviced, the radar watched, the watchdog kicked.
  /// Returns true when a frame was processed (then see last()).
  bool step() noexcept;

  [[nodiscard]] const FrameResult& last() const noexcept { return last_; }
  [[nodiscard]] const AppHealth& health() const noexcept { return health_; }
  [[nodiscard]] const msp::FcLink& link() const noexcept { return link_; }
  [[nodiscard]] const dsp::Detector& detector() const noexcept { return detector_; }

 private:
  void process_frame(const hal::RawFrame& frame) noexcept;
  void control_gain(FrameResult& r) noexcept;
  void write_log(std::uint32_t frame) noexcept;
  void write_log_frame(std::size_t n) noexcept;
  void write_health(std::uint64_t now_us) noexcept;
  void log_handshake(const msp::HandshakeInfo& handshake, std::uint64_t now_us) noexcept;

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
  std::uint32_t handshakes_logged_ = 0;   ///< handshakes already reported on the log
  msp::HandshakeStatus handshake_status_logged_ = msp::HandshakeStatus::kPending;
};

}  // namespace radavoid::fw
