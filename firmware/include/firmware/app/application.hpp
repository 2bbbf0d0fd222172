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
/// The pieces, in the order a frame meets them (step(), process_frame()):
///   RadarSupervisor  frames, chip faults, restarts, timeouts, the gain control,
///                    the board's chip read-back
///   Detector         (+ stuck_adc_channel)   -> StageGuard::detections
///   OwnMotion        the frame interval and the own velocity and yaw rate
///   Tracker                                  -> StageGuard::tracks
///   Mission          the desired velocity
///   Planner                                  -> StageGuard::velocity
///   CommandShaper                            -> StageGuard::sticks
///   FcLink           the command (or "no command" with the fault bits)
///   LogWriter        the frame's records, events, the health record
///   HostLink         the command channel and the recording on the log port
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
#include "firmware/app/host_link.hpp"
#include "firmware/app/log_writer.hpp"
#include "firmware/app/mission.hpp"
#include "firmware/app/own_motion.hpp"
#include "firmware/app/radar_supervisor.hpp"
#include "firmware/app/stage_checks.hpp"
#include "firmware/app/stage_guard.hpp"
#include "firmware/config/config.hpp"
#include "firmware/config/config_store.hpp"
#include "firmware/hostlink/host_command.hpp"
#include "firmware/log/log_records.hpp"
#include "firmware/msp/link.hpp"
#include "hal/clock.hpp"
#include "hal/radar_front_end.hpp"
#include "hal/serial_port.hpp"
#include "hal/watchdog.hpp"
#include "tracking/tracker.hpp"
#include "tracking/world_model.hpp"

namespace radavoid::fw {

/// What the application runs on (references to the board's or the emulated HAL).
struct AppPorts {
  hal::RadarFrontEnd& radar;
  hal::SerialPort& fc_port;   ///< MSP only
  hal::SerialPort* log_port;  ///< the log stream; nullptr: no log
  const hal::Clock& clock;
  hal::Watchdog* watchdog;        ///< nullptr: none (host)
  StageTap* stage_tap = nullptr;  ///< host fault injection only; nullptr on the board
  /// The configuration kept in flash (init_from_store, the `save` command);
  /// nullptr: none (then `save` answers kNoStore).
  config::ConfigStore* config_store = nullptr;
};

enum class [[nodiscard]] AppStatus : std::uint8_t{
    kOk = 0,
    kInvalidConfig,  ///< the configuration (or a stage's init) was refused: see the ConfigError
    kRadarError,     ///< the front end refused its configuration or did not start
};

/// The results of the last processed frame (what replay writes to its CSVs).
struct FrameResult {
  dsp::DetectionList detections{};
  dsp::DetectorStatus detector_status = dsp::DetectorStatus::kOk;
  tracking::TrackList tracks{};
  tracking::WorldView world{};  ///< the world model's view the planner was given
  bool near_obstacle = false;   ///< this frame was evidence of an obstacle close ahead (clipped or saturated)
  avoidance::StickCommand command{};
  std::uint8_t faults = 0;                      ///< msp::LinkFault bits handed to the link with the command
  std::int8_t stuck_channel = kNoStuckChannel;  ///< the ADC channel found stuck (the frame was rejected)
  bool nonfinite = false;                       ///< a stage's output was not finite (no command)
  std::uint8_t pga_gain_code = 0;               ///< the IF gain code in force after this frame (the AGC's choice)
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

  /// The board's start-up with its chip read-back (RadarSupervisor): the
  /// chips programmed with the power amplifier off and read back, then
  /// init_from_store(). Unless `front_end_ok`, nothing starts. Returns true
  /// when the radar is up; step() does nothing while it is down.
  bool start_checked(ChipCheck& chips, bool front_end_ok) noexcept;
  /// Once per main-loop turn after start_checked(): every kChipCheckPeriod_us
  /// the chips are read back, and when the radar is down or a chip lost its
  /// programming, the radar is stopped (power amplifier off) and brought up
  /// again (the stored configuration until a first start succeeded, then the
  /// one running). Returns true when a check was due this turn.
  bool check_chips(std::uint64_t now_us) noexcept;

  [[nodiscard]] const FrameResult& last() const noexcept { return last_; }
  [[nodiscard]] const AppHealth& health() const noexcept { return health_; }
  [[nodiscard]] const msp::FcLink& link() const noexcept { return link_; }
  [[nodiscard]] const dsp::Detector& detector() const noexcept { return detector_; }
  [[nodiscard]] const tracking::WorldModel& world_model() const noexcept { return world_; }
  [[nodiscard]] const avoidance::Planner& planner() const noexcept { return planner_; }
  [[nodiscard]] const config::FirmwareConfig& config() const noexcept { return config_; }
  [[nodiscard]] const OwnMotion& own_motion() const noexcept { return own_motion_; }
  [[nodiscard]] const Mission& mission() const noexcept { return mission_; }
  [[nodiscard]] bool recording() const noexcept { return host_.recording(); }
  /// Where init_from_store() took the configuration from.
  [[nodiscard]] config::LoadSource config_source() const noexcept { return config_source_; }

 private:
  /// The `health` reply's text (write_health_text), for the host link.
  struct HealthReply final : HealthText {
    explicit HealthReply(const Application& app) noexcept : app_(app) {}
    void write_health_text(TextWriter& w) const noexcept override { app_.write_health_text(w); }
    const Application& app_;
  };

  void process_frame(const hal::RawFrame& frame) noexcept;
  void detect(const hal::RawFrame& frame, FrameResult& r) noexcept;
  void stage_error(FrameResult& r) noexcept;
  void nonfinite(FrameResult& r) noexcept;
  void hand_over(FrameResult& r) noexcept;
  void no_command(std::uint64_t now_us) noexcept;
  bool bring_up() noexcept;
  void write_health(std::uint64_t now_us) noexcept;

  // The host link's requests (firmware/src/app/host_commands.cpp).
  void quiesce_step(std::uint64_t now_us) noexcept;
  void finish_quiesce(std::uint64_t now_us) noexcept;
  void write_health_text(TextWriter& w) const noexcept;

  AppPorts ports_;
  config::FirmwareConfig config_{};
  bool running_ = false;
  config::LoadSource config_source_ = config::LoadSource::kDefaults;

  // The stages.
  dsp::Detector detector_;
  std::array<std::uint32_t, dsp::kMaxDetectorSampleWords> samples_{};
  std::array<float, dsp::kMaxDetectorCells> cells_{};
  tracking::Tracker tracker_;
  tracking::WorldModel world_;
  avoidance::Planner planner_;
  avoidance::CommandShaper shaper_;
  msp::FcLink link_;

  FrameResult last_{};
  AppHealth health_{};
  float clipped_run_s_ = 0.0F;  ///< time the frames have been clipping without a break

  // Around the stages (the application's diagram).
  RadarSupervisor supervisor_{ports_.radar, config_.radar, link_, health_};
  OwnMotion own_motion_{config_, health_};
  Mission mission_{config_.app};
  StageGuard guard_{{detector_, {samples_, cells_}, tracker_, planner_, shaper_}, config_, ports_.stage_tap, health_};
  LogWriter log_{ports_.log_port, config_.app, health_};
  HealthReply health_reply_{*this};
  HostLink host_{ports_.log_port, ports_.config_store != nullptr, log_.encoder(), config_, health_reply_, health_};
};

}  // namespace radavoid::fw
