#include "firmware/app/application.hpp"

namespace radavoid::fw {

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
  if (own_motion_.init() != tracking::EgoVelocityStatus::kOk) {
    error.detail = "the ego-velocity estimator refused its configuration (ego.* keys)";
    return AppStatus::kInvalidConfig;
  }
  if (world_.init(config_.world) != tracking::WorldModelStatus::kOk) {
    error.detail = "the world model refused its configuration (world.* keys)";
    return AppStatus::kInvalidConfig;
  }
  clipped_run_s_ = 0.0F;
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
  if (supervisor_.init(config_.app.agc) != GainControlStatus::kOk) {
    error.detail = "the gain control refused its configuration (agc* keys)";
    return AppStatus::kInvalidConfig;
  }
  error = config::ConfigError{};
  if (ports_.radar.configure(config_.radar) != hal::RadarStatus::kOk || ports_.radar.start() != hal::RadarStatus::kOk) {
    return AppStatus::kRadarError;
  }
  const std::uint64_t now = ports_.clock.now_us();
  supervisor_.start(now);
  log_.start(now);
  guard_.start();
  running_ = true;
  if (ports_.watchdog != nullptr) ports_.watchdog->start(500);
  return AppStatus::kOk;
}

bool Application::step() noexcept {
  if (!running_ || !supervisor_.radar_up()) return false;
  if (ports_.watchdog != nullptr) ports_.watchdog->kick();
  const std::uint64_t now = ports_.clock.now_us();
  // A new `set`, `defaults` or `save`: "no command", so that the RC stream winds down (quiesce_step).
  if (host_.service(now, last_.detections.frame_sequence) != HostRequest::kNone) no_command(now);
  if (host_.request() != HostRequest::kNone) {
    // Re-configuring or saving: the link winds the stream down first.
    quiesce_step(now);
    return false;
  }
  hal::RawFrame frame;
  const bool processed = supervisor_.acquire(frame, now);
  if (processed) {
    process_frame(frame);
    host_.record(frame);  // after the command went to the link
    supervisor_.release(now);
  }
  link_.service();
  log_.handshake(link_.handshake(), last_.detections.frame_sequence, now);
  if (log_.health_due(now)) write_health(now);
  return processed;
}

void Application::no_command(std::uint64_t now_us) noexcept {
  avoidance::StickCommand none{};
  none.timestamp_us = now_us;
  link_.submit(none, msp::kFaultNone);
}

void Application::process_frame(const hal::RawFrame& frame) noexcept {
  ++health_.frames;
  FrameResult& r = last_;
  detect(frame, r);
  const bool accepted = r.detector_status == dsp::DetectorStatus::kOk;
  if (!guard_.detections(r.detections, accepted)) nonfinite(r);
  r.detections.frame_sequence = frame.sequence;
  r.detections.timestamp_us = frame.timestamp_us;
  r.pga_gain_code = supervisor_.control_gain(r.detector_status, r.detections);

  const msp::Telemetry& t = link_.telemetry();
  const bool streaming = t.stream == msp::StreamState::kStreaming;
  // r.world is still the last frame's view here (part "staticdop": its movers' returns are not static).
  const OwnMotionFrame motion = own_motion_.update(r.detections, accepted, t, r.command, frame.timestamp_us, &r.world);
  // A clipped frame is evidence of something strong close ahead: for up to
  // world.near_hold_s of clipping in a row the planner brakes on it (the
  // stream goes on); longer, it is a fault of the front end (no command).
  // A saturated frame the detector accepted is the same evidence, with the
  // range of its nearest detection (saturation keeps the beat frequency); it
  // is no fault, so the planner brakes on it for as long as it lasts.
  const bool clipped = r.detector_status == dsp::DetectorStatus::kClippedFrame;
  const bool saturated = accepted && r.detections.saturated;
  r.near_obstacle = clipped || saturated;
  clipped_run_s_ = clipped ? clipped_run_s_ + motion.dt_s : 0.0F;
  // VO on the world model; the paper's sidestep baseline on the confirmed tracks in view, as published
  // (a clipped frame is a fault there, as it was).
  const bool baseline = config_.planner.mode == avoidance::PlannerMode::kSidestep;
  const bool near = !baseline && ((clipped && clipped_run_s_ <= config_.world.near_hold_s) || saturated);
  float near_range_m = 0.0F;  // unknown
  if (saturated) {
    for (std::size_t i = 0; i < r.detections.count; ++i) {
      const float range_m = r.detections.items[i].range_m;
      if (near_range_m == 0.0F || range_m < near_range_m) near_range_m = range_m;
    }
  }
  if (near) r.faults &= static_cast<std::uint8_t>(~msp::kFaultStageError);
  const std::uint32_t extent_before = tracker_.counters().extent_cells_skipped;
  const std::uint32_t ridge_before = tracker_.counters().births_on_ridge;
  const tracking::TrackerStatus ts = tracker_.process(r.detections, motion.ego, r.tracks);
  // Part "movers": the tracker's counters in the health table, as this frame's increments.
  const tracking::TrackerCounters& tc = tracker_.counters();
  health_.tracker_extent_cells += tc.extent_cells_skipped - extent_before;
  health_.tracker_births_on_ridge += tc.births_on_ridge - ridge_before;
  if (ts == tracking::TrackerStatus::kNotInitialised || ts == tracking::TrackerStatus::kBadTimestep) stage_error(r);
  if (!guard_.tracks(r.tracks)) nonfinite(r);
  const tracking::WorldInput world_in{motion.ego, motion.dt_s, accepted, near, near_range_m};
  if (world_.process(r.tracks, r.detections, world_in, r.world) != tracking::WorldModelStatus::kOk) stage_error(r);

  const bool switch_off = t.override_switch == msp::OverrideSwitch::kOff;
  const MissionLink who{streaming && !switch_off && t.applied != msp::ApplyState::kNotApplied, switch_off};
  // Part "wallend": the mission's line frame is the held heading's; the planner's look requests turn the
  // nose off it (the wall follow), so the own velocity goes into that frame and the desired one comes back.
  const float nose_rad = motion.heading_fresh ? shaper_.nose_offset_rad(t.attitude.yaw_deg) : 0.0F;
  const avoidance::Vec2 desired = avoidance::rotated(
      mission_.desired_mps(who, avoidance::rotated(own_motion_.velocity_mps(), nose_rad), motion.dt_s), -nose_rad);
  const avoidance::Vec2 own = own_motion_.finite_velocity_mps();
  avoidance::VelocityCommand velocity;
  if (r.faults == 0 &&
      (baseline ? planner_.process(r.tracks, own, desired, motion.dt_s, velocity)
                : planner_.process(r.world, own, desired, motion.dt_s, velocity)) != avoidance::PlannerStatus::kOk) {
    stage_error(r);
  }
  if (r.faults == 0 && !guard_.velocity(velocity)) nonfinite(r);
  r.command = avoidance::StickCommand{};
  if (r.faults != 0) {
    shaper_.reset();  // no command this frame: the next one starts afresh
  } else if (shaper_.process({velocity, own, t.attitude.yaw_deg, motion.heading_fresh, motion.dt_s}, r.command) !=
             avoidance::ShaperStatus::kOk) {
    stage_error(r);
    r.command = avoidance::StickCommand{};
  } else if (!guard_.sticks(r.command)) {
    nonfinite(r);
  }
  r.command.timestamp_us = frame.timestamp_us;
  hand_over(r);
  log_.frame(frame.sequence, r.detections, r.tracks, r.sent);
}

void Application::detect(const hal::RawFrame& frame, FrameResult& r) noexcept {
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
}

void Application::stage_error(FrameResult& r) noexcept {
  ++health_.stage_errors;
  r.faults |= msp::kFaultStageError;
}

void Application::nonfinite(FrameResult& r) noexcept {
  r.nonfinite = true;
  r.faults |= msp::kFaultStageError;
}

void Application::hand_over(FrameResult& r) noexcept {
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
}

bool Application::bring_up() noexcept {
  if (!supervisor_.chips_ready()) return false;
  config::ConfigError error{};
  if (!supervisor_.started_once()) return init_from_store(error) == AppStatus::kOk;
  return init(config_, error) == AppStatus::kOk;
}

bool Application::start_checked(ChipCheck& chips, bool front_end_ok) noexcept {
  supervisor_.watch_chips(chips, front_end_ok);
  const bool up = front_end_ok && bring_up();
  supervisor_.brought_up(up, ports_.clock.now_us());
  return up;
}

bool Application::check_chips(std::uint64_t now_us) noexcept {
  const ChipCheckTurn turn = supervisor_.check_chips(now_us);
  if (turn == ChipCheckTurn::kBringUp) supervisor_.brought_up(bring_up(), now_us);
  return turn != ChipCheckTurn::kNotDue;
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
    const bool normal =
        r.source != config::LoadSource::kDefaults && why.view().find("older copy") != std::string_view::npos;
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
  log_.event(severity, w.view(), last_.detections.frame_sequence, ports_.clock.now_us());
  return st;
}

void Application::write_health(std::uint64_t now_us) noexcept {
  if (ports_.log_port == nullptr) return;
  const hal::RadarHealth radar = ports_.radar.health();
  const msp::LinkCounters& link = link_.counters();
  log::HealthRecord h;
  for (const HealthCounterInfo& c : kHealthCounters) h.counters[h.count++] = {c.id, c.value(health_, radar, link)};
  log_.health(h, last_.detections.frame_sequence, now_us);
}

}  // namespace radavoid::fw
