#include "firmware/app/application.hpp"

#include <cmath>
#include <limits>

namespace radavoid::fw {
namespace {

constexpr float kDegToRad = 0.017453292519943295F;
/// How far the vehicle's velocity may be from the commanded one (1 sigma).
constexpr float kCommandedVelocitySigma_mps = 0.3F;

/// Heading difference b - a in degrees, wrapped to (-180, 180].
float heading_delta_deg(float a, float b) noexcept {
  float d = b - a;
  while (d > 180.0F) d -= 360.0F;
  while (d <= -180.0F) d += 360.0F;
  return d;
}

bool finite(avoidance::Vec2 v) noexcept { return std::isfinite(v.x) && std::isfinite(v.y); }

}  // namespace

Application::Application(const AppPorts& ports) noexcept : ports_(ports), link_(ports.fc_port, ports.clock) {}

AppStatus Application::init(const config::FirmwareConfig& config, config::ConfigError& error) noexcept {
  running_ = false;
  ports_.radar.stop();
  if (config::validate_config(config, error) != config::ConfigStatus::kOk) return AppStatus::kInvalidConfig;
  config_ = config.derived();
  error = config::ConfigError{};
  error.kind = config::ConfigErrorKind::kInconsistent;
  // Each stage checks its own configuration again; the first refusal is reported.
  if (detector_.init(config_.detector, {samples_, cells_}) != dsp::DetectorStatus::kOk) {
    error.detail = "the detector refused its configuration (detection keys)";
    return AppStatus::kInvalidConfig;
  }
  if (tracker_.init(config_.tracker) != tracking::TrackerStatus::kOk) {
    error.detail = "the tracker refused its configuration (tracker.* keys)";
    return AppStatus::kInvalidConfig;
  }
  if (ego_.init(config_.ego) != tracking::EgoVelocityStatus::kOk) {
    error.detail = "the ego-velocity estimator refused its configuration (ego.* keys)";
    return AppStatus::kInvalidConfig;
  }
  if (planner_.init(config_.planner) != avoidance::PlannerStatus::kOk) {
    error.detail = "the planner refused its configuration (avoidance keys)";
    return AppStatus::kInvalidConfig;
  }
  if (shaper_.init(config_.shaper) != avoidance::ShaperStatus::kOk) {
    error.detail = "the command shaper refused its configuration (command shaping keys)";
    return AppStatus::kInvalidConfig;
  }
  if (link_.init(config_.link) != msp::LinkStatus::kOk) {
    error.detail = "the flight-controller link refused its configuration (msp_* and rc_* keys)";
    return AppStatus::kInvalidConfig;
  }
  if (agc_.init(config_.app.agc) != GainControlStatus::kOk) {
    error.detail = "the gain control refused its configuration (agc* keys)";
    return AppStatus::kInvalidConfig;
  }
  error = config::ConfigError{};
  if (ports_.radar.configure(config_.radar) != hal::RadarStatus::kOk || ports_.radar.start() != hal::RadarStatus::kOk) {
    return AppStatus::kRadarError;
  }
  const std::uint64_t now = ports_.clock.now_us();
  last_frame_us_ = now;
  last_health_us_ = now;
  radar_timed_out_ = false;
  const hal::RadarHealth rh = ports_.radar.health();
  seen_chip_faults_ = rh.chip_faults;
  seen_overruns_ = rh.overruns;
  radar_restart_pending_ = false;
  detector_recovery_ = DetectorRecovery::kNone;
  running_ = true;
  if (ports_.watchdog != nullptr) ports_.watchdog->start(500);
  return AppStatus::kOk;
}

bool Application::step() noexcept {
  if (!running_) return false;
  if (ports_.watchdog != nullptr) ports_.watchdog->kick();
  const std::uint64_t now = ports_.clock.now_us();
  service_host(now);
  if (quiesce_ != Quiesce::kNone) {
    // Re-configuring or saving: the link winds the stream down first.
    quiesce_step(now);
    return false;
  }
  bool processed = false;
  hal::RawFrame frame;
  const hal::RadarStatus acquired = ports_.radar.acquire_frame(frame);
  // A chip fault (read-back mismatch, frame without ramp) or an overrun shows
  // in the status or in the front end's counters (the board counts them from
  // its interrupts): that control step gets no command.
  const hal::RadarHealth rh = ports_.radar.health();
  const bool chip_fault = acquired == hal::RadarStatus::kChipFault || rh.chip_faults != seen_chip_faults_;
  const bool overrun = acquired == hal::RadarStatus::kOverrun || rh.overruns != seen_overruns_;
  seen_chip_faults_ = rh.chip_faults;
  seen_overruns_ = rh.overruns;
  if (chip_fault || overrun) {
    if (acquired == hal::RadarStatus::kOk) ports_.radar.release_frame();  // a frame of doubtful origin
    radar_fault(chip_fault, now);
    last_frame_us_ = now;
  } else if (radar_restart_pending_) {
    // Reprogramming was refused: try again every frame period.
    if (now - radar_restart_us_ >= config_.radar.frame_period_ms * 1000ULL) radar_fault(true, now);
    last_frame_us_ = now;
  } else if (acquired == hal::RadarStatus::kOk) {
    process_frame(frame);
    if (recording_) record_frame(frame);  // after the command went to the link
    ports_.radar.release_frame();
    last_frame_us_ = now;
    radar_timed_out_ = false;
    processed = true;
  } else if (now - last_frame_us_ > 2ULL * config_.radar.frame_period_ms * 1000ULL) {
    // No frame for two frame periods: the vehicle must not keep a command
    // computed from an old picture of the world.
    if (!radar_timed_out_) ++health_.radar_timeouts;
    radar_timed_out_ = true;
    avoidance::StickCommand none{};
    none.timestamp_us = now;
    link_.submit(none, msp::kFaultRadarTimeout);
    last_frame_us_ = now;  // once per frame period while the outage lasts
  }
  link_.service();
  const msp::HandshakeInfo& hs = link_.handshake();
  // Each new outcome once: a completed handshake, or a failure.
  if (hs.completed != handshakes_logged_ ||
      (hs.status != msp::HandshakeStatus::kPending && hs.status != handshake_status_logged_)) {
    log_handshake(hs, now);
  }
  if (now - last_health_us_ >= static_cast<std::uint64_t>(config_.app.log_health_period_ms) * 1000ULL) {
    write_health(now);
    last_health_us_ = now;
  }
  return processed;
}

void Application::radar_fault(bool chip_fault, std::uint64_t now_us) noexcept {
  if (!radar_restart_pending_ || !chip_fault) ++health_.radar_faults;
  avoidance::StickCommand none{};
  none.timestamp_us = now_us;
  link_.submit(none, msp::kFaultRadarFault);
  if (!chip_fault) return;  // an overrun: the next frame is a fresh one
  // A chip that reset lost its programming: program it again (the front end
  // stops, reprograms and restarts; TX is on only after a good read-back).
  radar_restart_us_ = now_us;
  if (ports_.radar.configure(config_.radar) == hal::RadarStatus::kOk &&
      ports_.radar.start() == hal::RadarStatus::kOk) {
    ++health_.radar_restarts;
    radar_restart_pending_ = false;
  } else {
    ++health_.radar_restart_failures;
    radar_restart_pending_ = true;
  }
  const hal::RadarHealth rh = ports_.radar.health();  // what reprogramming counted is not a new fault
  seen_chip_faults_ = rh.chip_faults;
  seen_overruns_ = rh.overruns;
}

void Application::nonfinite(FrameResult& r) noexcept {
  ++health_.nonfinite_outputs;
  r.nonfinite = true;
  r.faults |= msp::kFaultStageError;
}

void Application::process_frame(const hal::RawFrame& frame) noexcept {
  ++health_.frames;
  FrameResult& r = last_;
  r.faults = 0;
  r.stuck_channel = kNoStuckChannel;
  r.nonfinite = false;
  r.detector_status = detector_.process(
      {frame.codes, frame.chirps_per_frame, frame.samples_per_chirp, frame.sequence, frame.timestamp_us}, r.detections);
  if (r.detector_status != dsp::DetectorStatus::kOk) {
    ++health_.frames_rejected;
    r.faults |= msp::kFaultStageError;
  } else if ((r.stuck_channel = stuck_adc_channel(frame)) != kNoStuckChannel) {
    // Valid codes, but one channel never moves: its detections (bearing
    // from a dead receiver) would be silently wrong.
    ++health_.stuck_channel_frames;
    r.detections.count = 0;
    r.faults |= msp::kFaultRadarFault;
  }
  if (ports_.stage_tap != nullptr) ports_.stage_tap->detections(r.detections);
  if (!all_finite(r.detections)) {
    nonfinite(r);
    r.detections.count = 0;
    // Its clutter background may hold the same values: start it afresh.
    // reset() leaves the detector as a fresh init() would (bit for bit), without
    // designing its tables again (init() with OS-CFAR: about 7.9 M instructions).
    // Non-finite again in the very next frame: the tables themselves may be
    // damaged, so init() designs them again, once.
    switch (detector_recovery_) {
      case DetectorRecovery::kNone:
        detector_.reset();
        detector_recovery_ = DetectorRecovery::kReset;
        break;
      case DetectorRecovery::kReset:
        (void)detector_.init(config_.detector, {samples_, cells_});
        detector_recovery_ = DetectorRecovery::kInit;
        break;
      case DetectorRecovery::kInit:
        break;
    }
  } else if (r.detector_status == dsp::DetectorStatus::kOk) {
    detector_recovery_ = DetectorRecovery::kNone;
  }
  r.detections.frame_sequence = frame.sequence;
  r.detections.timestamp_us = frame.timestamp_us;
  control_gain(r);

  const float dt_s = last_frame_time_us_ != 0 && frame.timestamp_us > last_frame_time_us_
                         ? static_cast<float>(frame.timestamp_us - last_frame_time_us_) * 1e-6F
                         : static_cast<float>(config_.radar.frame_period_ms) * 1e-3F;
  if (last_frame_time_us_ != 0 && frame.timestamp_us > last_frame_time_us_) {
    // Frames that never arrived: the gap in whole frame periods, less one.
    const std::uint64_t period_us = config_.radar.frame_period_ms * 1000ULL;
    const std::uint64_t gap_us = frame.timestamp_us - last_frame_time_us_;
    if (2U * gap_us > 3U * period_us) {
      const std::uint64_t missed = (gap_us + period_us / 2U) / period_us - 1U;
      health_.frames_missed += static_cast<std::uint32_t>(missed > 1000000U ? 1000000U : missed);
    }
  }
  last_frame_time_us_ = frame.timestamp_us;

  // Own motion: velocity from the radar itself (static objects' Doppler),
  // yaw rate from the flight controller's heading.
  const msp::Telemetry& t = link_.telemetry();
  tracking::EgoMotion ego;
  tracking::EgoVelocityEstimate estimate;
  if (r.detector_status == dsp::DetectorStatus::kOk &&
      ego_.estimate(r.detections, estimate) == tracking::EgoVelocityStatus::kOk && estimate.valid) {
    ego.vx_mps = estimate.vx_mps;
    ego.vy_mps = estimate.vy_mps;
    ego.velocity_sigma_mps = std::sqrt(std::fmax(estimate.cov_m2ps2[0][0], estimate.cov_m2ps2[1][1]));
    ego.valid = true;
    own_velocity_mps_ = {estimate.vx_mps, estimate.vy_mps};
    ++health_.ego_from_radar;
  } else if (t.stream == msp::StreamState::kStreaming && r.command.valid) {  // still the previous frame's
    // Too few static objects for the radar's own estimate (the paper's arena
    // has one or two poles): while our commands are streamed the vehicle
    // follows the commanded velocity through the FC's velocity loop, a first
    // order lag of fc_velocity_lag_s. Taking the command itself would make a
    // static pole seem to move the way the vehicle is about to go, and the
    // planner would switch sides every few frames.
    const float alpha = std::fmin(1.0F, dt_s / config_.app.fc_velocity_lag_s);
    own_velocity_mps_.x += alpha * (r.command.vx_cmd_mps - own_velocity_mps_.x);
    own_velocity_mps_.y += alpha * (r.command.vy_cmd_mps - own_velocity_mps_.y);
    ego.vx_mps = own_velocity_mps_.x;
    ego.vy_mps = own_velocity_mps_.y;
    ego.velocity_sigma_mps = kCommandedVelocitySigma_mps;
    ego.valid = true;
  }
  const bool heading_fresh = t.attitude_us != 0 && frame.timestamp_us - t.attitude_us < 500'000U;
  if (heading_fresh && last_yaw_us_ != 0 && t.attitude_us > last_yaw_us_) {
    const float dt_yaw_s = static_cast<float>(t.attitude_us - last_yaw_us_) * 1e-6F;
    // MSP yaw is clockwise from north; the body frame's yaw rate is positive to the left.
    ego.yaw_rate_rps = -heading_delta_deg(last_yaw_deg_, t.attitude.yaw_deg) * kDegToRad / dt_yaw_s;
  }
  if (heading_fresh) {
    last_yaw_deg_ = t.attitude.yaw_deg;
    last_yaw_us_ = t.attitude_us;
  }

  const tracking::TrackerStatus ts = tracker_.process(r.detections, ego, r.tracks);
  if (ts == tracking::TrackerStatus::kNotInitialised || ts == tracking::TrackerStatus::kBadTimestep) {
    ++health_.stage_errors;
    r.faults |= msp::kFaultStageError;
  }
  if (ports_.stage_tap != nullptr) ports_.stage_tap->tracks(r.tracks);
  if (!all_finite(r.tracks)) {
    // Its filters hold the value: every track starts again. Track ids start
    // again too, so the planner's per-id side memory would belong to other
    // obstacles: it starts afresh with them.
    nonfinite(r);
    r.tracks.count = 0;
    (void)tracker_.init(config_.tracker);
    planner_.reset();
  }

  // Desired: straight ahead at the cruise speed, back onto the line the
  // vehicle was on when our commands took over (the paper's manoeuvre:
  // sideways, then resume). The sideways offset is dead-reckoned from the
  // own-velocity estimate while our commands stream; the pilot keeps
  // authority through the FC's override switch.
  if (t.stream == msp::StreamState::kStreaming) {
    lateral_offset_m_ += own_velocity_mps_.y * dt_s;
  } else {
    lateral_offset_m_ = 0.0F;
  }
  if (!std::isfinite(lateral_offset_m_)) lateral_offset_m_ = 0.0F;
  avoidance::VelocityCommand velocity;
  const float back_mps = std::fmax(-config_.app.cruise_speed_mps,
                                   std::fmin(config_.app.cruise_speed_mps,
                                             -config_.app.track_return_gain_per_s * lateral_offset_m_));
  const avoidance::Vec2 desired{config_.app.cruise_speed_mps, back_mps};
  const avoidance::Vec2 own = finite(own_velocity_mps_) ? own_velocity_mps_ : avoidance::Vec2{};
  if (r.faults == 0 &&
      planner_.process(r.tracks, own, desired, dt_s, velocity) != avoidance::PlannerStatus::kOk) {
    ++health_.stage_errors;
    r.faults |= msp::kFaultStageError;
  }
  if (r.faults == 0) {
    if (ports_.stage_tap != nullptr) ports_.stage_tap->velocity(velocity);
    if (!all_finite(velocity)) {
      // Its previous command (the acceleration limit's start) holds the value:
      // reset() forgets it with the remembered sides and any sidestep, as init()
      // does, and keeps the configuration, its direction table and counters.
      nonfinite(r);
      planner_.reset();
    }
  }
  r.command = avoidance::StickCommand{};
  if (r.faults == 0) {
    const avoidance::ShaperInput in{velocity, own, t.attitude.yaw_deg, heading_fresh, dt_s};
    if (shaper_.process(in, r.command) != avoidance::ShaperStatus::kOk) {
      ++health_.stage_errors;
      r.faults |= msp::kFaultStageError;
      r.command = avoidance::StickCommand{};
    } else {
      if (ports_.stage_tap != nullptr) ports_.stage_tap->sticks(r.command);
      if (!all_finite(r.command)) {
        nonfinite(r);
        r.command = avoidance::StickCommand{};
        shaper_.reset();
      }
    }
  } else {
    shaper_.reset();
  }
  r.command.timestamp_us = frame.timestamp_us;
  if (r.command.valid) {
    ++health_.commands;
    if (r.command.avoiding) ++health_.avoiding_frames;
  } else {
    ++health_.no_commands;
  }
  link_.submit(r.command, r.faults);
  r.sent.command = r.command;
  const auto rc = link_.last_rc_sent();
  r.sent.rc_count = static_cast<std::uint8_t>(rc.size());
  for (std::size_t i = 0; i < rc.size(); ++i) r.sent.rc_us[i] = rc[i];
  write_log(frame.sequence);
}

void Application::control_gain(FrameResult& r) noexcept {
  // Any clipped code distorts the spectrum, and past max_clipped_fraction
  // the frame is lost: the gain steps down at the first clipped codes.
  const bool accepted = r.detector_status == dsp::DetectorStatus::kOk;
  const bool clipped = r.detector_status == dsp::DetectorStatus::kClippedFrame ||
                       (accepted && r.detections.stats.clipped_samples > 0U);
  float nearest_m = std::numeric_limits<float>::infinity();
  if (accepted) {
    for (std::uint8_t i = 0; i < r.detections.count; ++i) nearest_m = std::fmin(nearest_m, r.detections.items[i].range_m);
  }
  const std::uint8_t gain = agc_.update(clipped, nearest_m);
  if (gain != config_.radar.pga_gain_code) {
    hal::RadarConfig radar = config_.radar;
    radar.pga_gain_code = gain;
    if (ports_.radar.configure(radar) == hal::RadarStatus::kOk && ports_.radar.start() == hal::RadarStatus::kOk) {
      config_.radar = radar;
      ++health_.gain_changes;
    } else {
      // configure() keeps the previous configuration on an error: run on
      // with it (the next clipped frame asks again).
      (void)ports_.radar.start();
      ++health_.stage_errors;
    }
  }
  r.pga_gain_code = config_.radar.pga_gain_code;
}

void Application::write_log_frame(std::size_t n) noexcept {
  if (ports_.log_port == nullptr || n == 0) return;
  // All or nothing: a full log port drops the record, never a part of it, and
  // never delays the pipeline or the flight-controller link.
  if (ports_.log_port->write(std::span<const std::uint8_t>(log_buffer_.data(), n)) == hal::SerialStatus::kOk) {
    ++health_.log_records;
  } else {
    ++health_.log_dropped;
  }
}

void Application::write_log(std::uint32_t frame) noexcept {
  if (ports_.log_port == nullptr) return;
  if (config_.app.log_detections) write_log_frame(log_.detections(last_.detections, log_buffer_));
  if (config_.app.log_tracks) write_log_frame(log_.tracks(frame, last_.tracks, log_buffer_));
  if (config_.app.log_commands) write_log_frame(log_.command(frame, last_.sent, log_buffer_));
}

void Application::log_handshake(const msp::HandshakeInfo& hs, std::uint64_t now_us) noexcept {
  // One line for the log: which flight controller answered, and whether it
  // lists the override mode (msp.md: without it the commands go nowhere).
  std::array<char, kMaxLogEventChars + 1> text{};
  TextWriter w(text);
  log::Severity severity = log::Severity::kInfo;
  if (hs.status == msp::HandshakeStatus::kOk || hs.status == msp::HandshakeStatus::kOverrideBoxMissing) {
    w.text("FC ").text(std::string_view(hs.variant_text.data()));
    w.text(" ").u64(hs.version.major).text(".").u64(hs.version.minor).text(".").u64(hs.version.patch);
    if (hs.version.text[0] != '\0') w.text(" (").text(std::string_view(hs.version.text.data())).text(")");
    w.text(", MSP API ").u64(hs.api.major).text(".").u64(hs.api.minor);
    if (hs.override_box_present) {
      w.text(", override mode listed");
    } else {
      w.text(", override mode NOT listed: check the FC's override settings");
      severity = log::Severity::kWarning;
    }
  } else {
    w.text("FC handshake failed: ");
    w.text(hs.status == msp::HandshakeStatus::kNoReply         ? "no reply"
           : hs.status == msp::HandshakeStatus::kErrorReply    ? "error reply"
           : hs.status == msp::HandshakeStatus::kMalformedReply ? "malformed reply"
                                                                : "unknown");
    severity = log::Severity::kError;
  }
  handshakes_logged_ = hs.completed;
  handshake_status_logged_ = hs.status;
  ++health_.events;
  write_log_frame(log_.event(last_.detections.frame_sequence, now_us, severity, w.view(), log_buffer_));
}

void Application::log_event(log::Severity severity, std::string_view text, std::uint64_t now_us) noexcept {
  ++health_.events;
  write_log_frame(log_.event(last_.detections.frame_sequence, now_us, severity, text, log_buffer_));
}

AppStatus Application::init_from_store(config::ConfigError& error) noexcept {
  std::array<char, kMaxLogEventChars + 1> text{};
  TextWriter w(text);
  config::FirmwareConfig loaded{};
  config_source_ = config::LoadSource::kDefaults;
  log::Severity severity = log::Severity::kWarning;
  if (ports_.config_store == nullptr) {
    w.text("configuration: defaults (no store)");
  } else {
    std::array<char, kMaxLogEventChars + 1> reason{};
    TextWriter why(reason);
    const config::LoadResult r = ports_.config_store->load(loaded, why);
    config_source_ = r.source;
    // The newest copy used with nothing wrong elsewhere is the normal case.
    // Info only for the normal case: the newest copy, the other one older.
    const bool normal = r.source != config::LoadSource::kDefaults &&
                        why.view().find("older copy") != std::string_view::npos;
    severity = normal ? log::Severity::kInfo : log::Severity::kWarning;
    if (r.source == config::LoadSource::kDefaults) w.text("configuration: ");
    w.text(why.view());
  }
  AppStatus st = init(loaded, error);
  if (st == AppStatus::kInvalidConfig && config_source_ != config::LoadSource::kDefaults) {
    // Stored text that its rules accept but a stage refuses: run the defaults.
    const config::ConfigError stored_error = error;
    w = TextWriter(text);
    w.text("configuration: stored copy refused (").text(stored_error.detail).text("), defaults");
    severity = log::Severity::kError;
    config_source_ = config::LoadSource::kDefaults;
    st = init(config::FirmwareConfig{}, error);
  }
  log_event(severity, w.view(), ports_.clock.now_us());
  return st;
}

void Application::write_health(std::uint64_t now_us) noexcept {
  if (ports_.log_port == nullptr) return;
  const hal::RadarHealth radar = ports_.radar.health();
  const msp::LinkCounters& link = link_.counters();
  log::HealthRecord h;
  for (const HealthCounterInfo& c : kHealthCounters) h.counters[h.count++] = {c.id, c.value(health_, radar, link)};
  write_log_frame(log_.health(last_.detections.frame_sequence, now_us, h, log_buffer_));
}

}  // namespace radavoid::fw
