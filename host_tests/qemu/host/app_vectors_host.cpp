#include "app_vectors_host.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

#include "app_vectors.hpp"
#include "common/text_writer.hpp"
#include "hal/emulated/emulated_clock.hpp"
#include "hal/emulated/emulated_radar_front_end.hpp"
#include "hal/emulated/emulated_serial_port.hpp"
#include "rig/main_loop_rig.hpp"
#include "rig/relay_fc_side.hpp"
#include "sim/flight_plant.hpp"
#include "sim/if_synthesizer.hpp"
#include "sim/scenario.hpp"

namespace radavoid::test::app_vectors {
namespace {

void put_event(std::vector<std::uint8_t>& out, EventKind kind, std::uint64_t t_us,
               std::span<const std::uint8_t> payload) {
  std::array<std::uint8_t, 16> h{};
  Writer w(h);
  w.u8(static_cast<std::uint8_t>(kind));
  w.u8(0);
  w.u8(0);
  w.u8(0);
  w.u32(static_cast<std::uint32_t>(payload.size()));
  w.u64(t_us);
  out.insert(out.end(), h.begin(), h.end());
  out.insert(out.end(), payload.begin(), payload.end());
}

class VectorSource final : public ByteSource {
 public:
  explicit VectorSource(const std::vector<std::uint8_t>& bytes) : bytes_(bytes) {}
  bool read_exact(std::span<std::uint8_t> out) noexcept override {
    if (bytes_.size() - pos_ < out.size()) return false;
    std::copy_n(bytes_.begin() + static_cast<std::ptrdiff_t>(pos_), out.size(), out.begin());
    pos_ += out.size();
    return true;
  }

 private:
  const std::vector<std::uint8_t>& bytes_;
  std::size_t pos_ = 0;
};

class VectorSink final : public ByteSink {
 public:
  explicit VectorSink(std::vector<std::uint8_t>& bytes) : bytes_(bytes) {}
  bool write(std::span<const std::uint8_t> b) noexcept override {
    bytes_.insert(bytes_.end(), b.begin(), b.end());
    return true;
  }

 private:
  std::vector<std::uint8_t>& bytes_;
};

struct HostEnv {
  hal::emulated::EmulatedClock clock;
  std::unique_ptr<hal::emulated::EmulatedRadarFrontEnd> radar =
      std::make_unique<hal::emulated::EmulatedRadarFrontEnd>();
  hal::emulated::EmulatedSerialPort fc_port{512, 512};  // the same sizes as the QEMU image's rings
  hal::emulated::EmulatedSerialPort log_port{4096, 16};

  void set_time_us(std::uint64_t t) noexcept { clock.set_us(t); }
  bool deliver(std::span<const std::uint16_t> codes, std::uint64_t t) noexcept {
    return radar->deliver(codes, t) == hal::RadarStatus::kOk;
  }
  void inject_fc(std::span<const std::uint8_t> bytes) noexcept { fc_port.inject_rx(bytes); }
  static std::size_t take(hal::emulated::EmulatedSerialPort& port, std::span<std::uint8_t> out) {
    const std::vector<std::uint8_t> b = port.take_tx(out.size());
    std::copy(b.begin(), b.end(), out.begin());
    return b.size();
  }
  std::size_t take_fc(std::span<std::uint8_t> out) noexcept { return take(fc_port, out); }
  std::size_t take_log(std::span<std::uint8_t> out) noexcept { return take(log_port, out); }
};

struct Record {
  RecordKind kind;
  std::vector<std::uint8_t> payload;
};

bool parse_results(const std::vector<std::uint8_t>& bytes, std::vector<Record>& out, std::string& error) {
  Reader r(bytes);
  if (bytes.size() < 4 || r.u32() != kResultsMagic) {
    error = "not a results file (magic)";
    return false;
  }
  std::size_t pos = 4;
  while (pos < bytes.size()) {
    if (bytes.size() - pos < 8) {
      error = "truncated record header at byte " + std::to_string(pos);
      return false;
    }
    Reader h(std::span<const std::uint8_t>(bytes.data() + pos, 8));
    const auto kind = static_cast<RecordKind>(h.u8());
    (void)h.u8();
    (void)h.u8();
    (void)h.u8();
    const std::uint32_t n = h.u32();
    pos += 8;
    if (bytes.size() - pos < n) {
      error = "truncated record at byte " + std::to_string(pos);
      return false;
    }
    out.push_back({kind, std::vector<std::uint8_t>(bytes.begin() + static_cast<std::ptrdiff_t>(pos),
                                                   bytes.begin() + static_cast<std::ptrdiff_t>(pos + n))});
    pos += n;
  }
  return true;
}

class Comparer {
 public:
  explicit Comparer(CompareReport& report) : rep_(report) {}

  void mismatch(const std::string& what) {
    rep_.equal = false;
    if (rep_.mismatches.size() < 20) rep_.mismatches.push_back(what);
  }
  void bits(const std::string& where, float a, float b) {
    if (std::bit_cast<std::uint32_t>(a) != std::bit_cast<std::uint32_t>(b)) {
      mismatch(where + ": host " + std::to_string(a) + ", m4 " + std::to_string(b) + " (must be bit-identical)");
    }
  }
  // Bit for bit, and the size of a difference kept for the report.
  void exact(const std::string& where, float a, float b, float& max_diff) {
    if (std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b)) return;
    bits(where, a, b);
    const float d = std::fabs(a - b);
    if (std::isfinite(d)) max_diff = std::fmax(max_diff, d);
  }
  template <class T>
  void same(const std::string& where, T a, T b) {
    if (a != b) mismatch(where + ": host " + std::to_string(a) + ", m4 " + std::to_string(b));
  }
  void stick(const std::string& where, std::uint16_t a, std::uint16_t b) {
    if (a != b) mismatch(where + ": host " + std::to_string(a) + " us, m4 " + std::to_string(b) + " us");
  }
  void command(const std::string& where, const avoidance::StickCommand& a, const avoidance::StickCommand& b) {
    stick(where + " roll", a.roll_us, b.roll_us);
    stick(where + " pitch", a.pitch_us, b.pitch_us);
    stick(where + " yaw", a.yaw_us, b.yaw_us);
    same(where + " valid", static_cast<int>(a.valid), static_cast<int>(b.valid));
    same(where + " avoiding", static_cast<int>(a.avoiding), static_cast<int>(b.avoiding));
    same(where + " mode", static_cast<int>(a.mode), static_cast<int>(b.mode));
    exact(where + " vx", a.vx_cmd_mps, b.vx_cmd_mps, rep_.max_command_diff);
    exact(where + " vy", a.vy_cmd_mps, b.vy_cmd_mps, rep_.max_command_diff);
    exact(where + " yaw rate", a.yaw_rate_cmd_dps, b.yaw_rate_cmd_dps, rep_.max_command_diff);
    same(where + " timestamp", a.timestamp_us, b.timestamp_us);
  }

  void frame(const fw::FrameResult& a, const fw::FrameResult& b) {
    const std::string f = "frame " + std::to_string(a.detections.frame_sequence);
    same(f + " sequence", a.detections.frame_sequence, b.detections.frame_sequence);
    same(f + " timestamp", a.detections.timestamp_us, b.detections.timestamp_us);
    same(f + " detector status", static_cast<int>(a.detector_status), static_cast<int>(b.detector_status));
    same(f + " faults", static_cast<int>(a.faults), static_cast<int>(b.faults));
    // Detections: bit for bit.
    bits(f + " noise floor", a.detections.stats.noise_floor_db, b.detections.stats.noise_floor_db);
    same(f + " clipped", a.detections.stats.clipped_samples, b.detections.stats.clipped_samples);
    same(f + " overflows", a.detections.stats.overflow_events, b.detections.stats.overflow_events);
    same(f + " dropped", a.detections.stats.detections_dropped, b.detections.stats.detections_dropped);
    same(f + " flat tops", a.detections.stats.flat_top_samples, b.detections.stats.flat_top_samples);
    same(f + " coarse ranges", a.detections.stats.coarse_ranges, b.detections.stats.coarse_ranges);
    same(f + " saturated", static_cast<int>(a.detections.saturated), static_cast<int>(b.detections.saturated));
    if (a.detections.saturated) ++rep_.saturated_frames;
    same(f + " detections", static_cast<int>(a.detections.count), static_cast<int>(b.detections.count));
    const std::size_t nd = std::min(a.detections.count, b.detections.count);
    for (std::size_t i = 0; i < nd; ++i) {
      const dsp::Detection& x = a.detections.items[i];
      const dsp::Detection& y = b.detections.items[i];
      const std::string d = f + " detection " + std::to_string(i);
      bits(d + " range_m", x.range_m, y.range_m);
      bits(d + " bearing_rad", x.bearing_rad, y.bearing_rad);
      bits(d + " radial_velocity_mps", x.radial_velocity_mps, y.radial_velocity_mps);
      bits(d + " snr_db", x.snr_db, y.snr_db);
      same(d + " range_bin", x.range_bin, y.range_bin);
      same(d + " doppler_bin", x.doppler_bin, y.doppler_bin);
      same(d + " extent", static_cast<int>(x.extent), static_cast<int>(y.extent));
      if (x.extent) ++rep_.extent_detections;
    }
    rep_.detections += a.detections.count;
    // Tracks: the same tracks, bit for bit.
    same(f + " tracks timestamp", a.tracks.timestamp_us, b.tracks.timestamp_us);
    same(f + " tracks", static_cast<int>(a.tracks.count), static_cast<int>(b.tracks.count));
    const std::size_t nt = std::min(a.tracks.count, b.tracks.count);
    for (std::size_t i = 0; i < nt; ++i) {
      const tracking::Track& x = a.tracks.items[i];
      const tracking::Track& y = b.tracks.items[i];
      const std::string t = f + " track " + std::to_string(x.id);
      same(t + " id", x.id, y.id);
      same(t + " state", static_cast<int>(x.state), static_cast<int>(y.state));
      same(t + " abs_velocity_valid", static_cast<int>(x.abs_velocity_valid), static_cast<int>(y.abs_velocity_valid));
      same(t + " age", x.age_frames, y.age_frames);
      same(t + " misses", x.misses, y.misses);
      const float xa[] = {x.x_m,
                          x.y_m,
                          x.vx_mps,
                          x.vy_mps,
                          x.vx_abs_mps,
                          x.vy_abs_mps,
                          x.pos_cov_m2[0][0],
                          x.pos_cov_m2[0][1],
                          x.pos_cov_m2[1][0],
                          x.pos_cov_m2[1][1],
                          x.vel_cov_m2ps2[0][0],
                          x.vel_cov_m2ps2[0][1],
                          x.vel_cov_m2ps2[1][0],
                          x.vel_cov_m2ps2[1][1]};
      const float ya[] = {y.x_m,
                          y.y_m,
                          y.vx_mps,
                          y.vy_mps,
                          y.vx_abs_mps,
                          y.vy_abs_mps,
                          y.pos_cov_m2[0][0],
                          y.pos_cov_m2[0][1],
                          y.pos_cov_m2[1][0],
                          y.pos_cov_m2[1][1],
                          y.vel_cov_m2ps2[0][0],
                          y.vel_cov_m2ps2[0][1],
                          y.vel_cov_m2ps2[1][0],
                          y.vel_cov_m2ps2[1][1]};
      static const char* const kNames[] = {"x_m",        "y_m",        "vx_mps",     "vy_mps",     "vx_abs_mps",
                                           "vy_abs_mps", "pos_cov_xx", "pos_cov_xy", "pos_cov_yx", "pos_cov_yy",
                                           "vel_cov_xx", "vel_cov_xy", "vel_cov_yx", "vel_cov_yy"};
      for (std::size_t k = 0; k < std::size(xa); ++k) {
        if (std::bit_cast<std::uint32_t>(xa[k]) != std::bit_cast<std::uint32_t>(ya[k])) ++rep_.track_floats_not_bitwise;
        exact(t + " " + kNames[k], xa[k], ya[k], rep_.max_track_diff);
      }
      if (x.state == tracking::TrackState::kConfirmed) ++rep_.confirmed_track_frames;
    }
    // The command, and what went to the FC.
    command(f + " command", a.command, b.command);
    command(f + " sent", a.sent.command, b.sent.command);
    same(f + " rc_count", static_cast<int>(a.sent.rc_count), static_cast<int>(b.sent.rc_count));
    for (std::size_t i = 0; i < std::min(a.sent.rc_count, b.sent.rc_count); ++i) {
      stick(f + " rc[" + std::to_string(i) + "]", a.sent.rc_us[i], b.sent.rc_us[i]);
    }
    if (a.command.valid) ++rep_.valid_commands;
    if (a.command.avoiding) ++rep_.avoiding_frames;
  }

 private:
  CompareReport& rep_;
};

}  // namespace

bool generate_stimulus(const GenerateOptions& options, std::vector<std::uint8_t>& stimulus, std::string& error) {
  // The paper's two poles, the vehicle starting 2.8 m before the first at
  // 0.8 m/s: detections from the first frame, confirmed tracks and an
  // avoidance within the first two seconds.
  sim::Scenario scenario;
  scenario.start_x_m = -2.8;
  scenario.obstacles.push_back({sim::PoleObstacle{0.0, 0.0, 0.25, 0.0, 0.0}, sim::ObstacleType::kPole});
  scenario.obstacles.push_back({sim::PoleObstacle{1.5, -0.6, 0.25, 0.0, 0.0}, sim::ObstacleType::kPole});
  auto config = std::make_unique<fw::config::FirmwareConfig>();
  if (options.cfar_kind == dsp::CfarKind::kDopplerRow) {
    // The row scan with the keys docs/method.md runs it with, and a wall
    // across the view 6.3 m ahead of the start: its ridge gives extent cells.
    config->detector.cfar_kind = dsp::CfarKind::kDopplerRow;
    config->tracker.birth_min_snr_db = 20.0F;
    config->world.occupancy_min_snr_db = 20.0F;
    scenario.walls.push_back(sim::WallObstacle{3.5, -2.5, 3.5, 2.5, 0.1});
    scenario.goal_reachable = false;  // the goal (4, 0) lies behind it
  } else {
    config->detector.cfar_kind = options.cfar_kind;
  }
  // As `radavoid sim`: the FC model's velocity mode, the scenario's vehicle.
  config->shaper.fc_max_speed_mps = static_cast<float>(sim::VehicleConfig{}.manual_speed_mps);
  config->planner.vehicle_radius_m = static_cast<float>(scenario.radius_m);
  config->app.cruise_speed_mps = static_cast<float>(scenario.speed_mps);

  hal::emulated::EmulatedClock clock;
  auto radar = std::make_unique<hal::emulated::EmulatedRadarFrontEnd>();
  hal::emulated::EmulatedSerialPort app_port(512, 512);
  // The FC model's own end of the wire; the bytes between the two are moved
  // (and recorded) once per millisecond, as the 1 ms main loop sees them.
  hal::emulated::EmulatedSerialPort fc_side(1 << 16, 1 << 16);
  sim::FlightPlantConfig plant_config;
  plant_config.vehicle.radius_m = scenario.radius_m;
  auto plant = std::make_unique<sim::FlightPlant>(fc_side, scenario, plant_config);
  auto app = std::make_unique<fw::Application>(fw::AppPorts{*radar, app_port, nullptr, clock, nullptr});
  // The FC's bytes of each turn become the stimulus's FC events.
  struct Recorder final : rig::FcBytesTap {
    explicit Recorder(std::vector<std::uint8_t>& out) : stimulus(out) {}
    void from_fc(std::uint64_t t_us, std::span<const std::uint8_t> bytes) override {
      put_event(stimulus, EventKind::kFcRx, t_us, bytes);
    }
    std::vector<std::uint8_t>& stimulus;
  } recorder(stimulus);
  rig::RelayFcSide<hal::emulated::EmulatedSerialPort> relay(app_port, fc_side, plant.get(), &recorder);
  rig::MainLoopRig loop(clock, *app, relay);
  fw::config::ConfigError cerr;
  if (app->init(*config, cerr) != fw::AppStatus::kOk) {
    error = "the application refused the configuration";
    return false;
  }
  sim::IfSynthesizer synth;
  if (synth.configure(radar->config(), sim::SimParams{}, options.seed) != sim::SimStatus::kOk) {
    error = "the radar simulator refused the configuration";
    return false;
  }
  const sim::Scene scene = sim::to_scene(scenario);

  std::vector<char> text(kMaxConfigTextBytes, '\0');
  TextWriter tw(text);
  fw::config::write_config_text(*config, tw);
  const std::string_view config_text = tw.view();
  stimulus.clear();
  {
    std::array<std::uint8_t, 8> h{};
    Writer w(h);
    w.u32(kStimulusMagic);
    w.u32(static_cast<std::uint32_t>(config_text.size()));
    stimulus.insert(stimulus.end(), h.begin(), h.end());
    stimulus.insert(stimulus.end(), config_text.begin(), config_text.end());
  }

  const std::uint64_t period_us = static_cast<std::uint64_t>(config->radar.frame_period_ms) * 1000U;
  rig::FrameSchedule schedule(period_us, period_us);
  std::uint32_t frames = 0;
  std::vector<std::uint16_t> codes(hal::frame_code_count(radar->config()));
  std::vector<std::uint8_t> frame_bytes(codes.size() * 2);
  std::uint64_t t = 0;
  while (frames < options.frames) {
    t += kTickUs;
    loop.begin_turn(t);  // the firmware's bytes to the FC model, the plant, the FC's bytes back (recorded)
    if (relay.refused() != 0U) {
      error = "the FC model's input overflowed";
      return false;
    }
    if (schedule.due(t)) {
      sim::FrameStats stats;
      if (synth.synthesize(scene, plant->vehicle().scene_state(), static_cast<double>(t) * 1e-6, codes, stats) !=
          sim::SimStatus::kOk) {
        error = "the radar simulator failed";
        return false;
      }
      // Every 20th frame (from frame 12) saturated as the real board does:
      // flat tops at codes 14 and 4050 (the detector's saturated path, bit for
      // bit on both builds too).
      if (frames % 20U == 12U) {
        for (auto& code : codes) {
          const std::int32_t v = 2048 + 64 * (static_cast<std::int32_t>(code) - 2048);
          code = static_cast<std::uint16_t>(std::clamp(v, 14, 4050));
        }
      }
      for (std::size_t i = 0; i < codes.size(); ++i) {
        frame_bytes[2 * i] = static_cast<std::uint8_t>(codes[i] & 0xFFU);
        frame_bytes[2 * i + 1] = static_cast<std::uint8_t>(codes[i] >> 8U);
      }
      put_event(stimulus, EventKind::kFrame, t, frame_bytes);
      (void)radar->deliver(codes, t);
      ++frames;
    }
    (void)loop.step();
  }
  // One more frame period of main loop: the last command's MSP frames leave.
  put_event(stimulus, EventKind::kEnd, t + period_us, {});
  return true;
}

bool run_on_host(const std::vector<std::uint8_t>& stimulus, std::vector<std::uint8_t>& results, std::string& error) {
  auto env = std::make_unique<HostEnv>();
  auto app =
      std::make_unique<fw::Application>(fw::AppPorts{*env->radar, env->fc_port, &env->log_port, env->clock, nullptr});
  auto ws = std::make_unique<Workspace>();
  VectorSource in(stimulus);
  results.clear();
  VectorSink out(results);
  RunCounts counts;
  const RunStatus s = run_stimulus(in, out, *env, *app, *ws, counts);
  if (s != RunStatus::kOk) {
    error = "the host run failed with status " + std::to_string(static_cast<int>(s));
    return false;
  }
  return true;
}

bool perturb_frame(const std::vector<std::uint8_t>& stimulus, std::uint32_t frame_index,
                   std::vector<std::uint8_t>& perturbed, std::string& error) {
  perturbed = stimulus;
  if (stimulus.size() < 8) {
    error = "not a stimulus";
    return false;
  }
  Reader h(stimulus);
  if (h.u32() != kStimulusMagic) {
    error = "not a stimulus (magic)";
    return false;
  }
  std::size_t pos = 8 + h.u32();
  std::uint32_t frame = 0;
  while (pos + 16 <= stimulus.size()) {
    Reader e(std::span<const std::uint8_t>(stimulus.data() + pos, 16));
    const auto kind = static_cast<EventKind>(e.u8());
    (void)e.u8();
    (void)e.u8();
    (void)e.u8();
    const std::uint32_t n = e.u32();
    pos += 16;
    if (kind == EventKind::kFrame && frame++ == frame_index) {
      // Flip bit 0 of every code (a 12-bit code stays a 12-bit code).
      for (std::size_t i = 0; i + 1 < n; i += 2)
        perturbed[pos + i] = static_cast<std::uint8_t>(perturbed[pos + i] ^ 0x01U);
      return true;
    }
    pos += n;
  }
  error = "the stimulus has no frame " + std::to_string(frame_index);
  return false;
}

CompareReport compare_results(const std::vector<std::uint8_t>& expected, const std::vector<std::uint8_t>& actual) {
  CompareReport rep;
  rep.equal = true;
  Comparer c(rep);
  std::vector<Record> a;
  std::vector<Record> b;
  std::string error;
  if (!parse_results(expected, a, error)) {
    c.mismatch("host results: " + error);
    return rep;
  }
  if (!parse_results(actual, b, error)) {
    c.mismatch("m4 results: " + error);
    return rep;
  }
  const auto split = [](const std::vector<Record>& records, RecordKind kind) {
    std::vector<const Record*> out;
    for (const Record& r : records) {
      if (r.kind == kind) out.push_back(&r);
    }
    return out;
  };
  const auto fa = split(a, RecordKind::kFrameResult);
  const auto fb = split(b, RecordKind::kFrameResult);
  c.same("frame records", fa.size(), fb.size());
  for (std::size_t i = 0; i < std::min(fa.size(), fb.size()); ++i) {
    auto ra = std::make_unique<fw::FrameResult>();
    auto rb = std::make_unique<fw::FrameResult>();
    if (!decode_frame_result(fa[i]->payload, *ra) || !decode_frame_result(fb[i]->payload, *rb)) {
      c.mismatch("frame record " + std::to_string(i) + " is malformed");
      continue;
    }
    c.frame(*ra, *rb);
    ++rep.frames;
  }
  // The FC's bytes, with the millisecond each left: identical.
  const auto ma = split(a, RecordKind::kFcTx);
  const auto mb = split(b, RecordKind::kFcTx);
  c.same("FC write records", ma.size(), mb.size());
  for (std::size_t i = 0; i < std::min(ma.size(), mb.size()); ++i) {
    rep.fc_bytes += ma[i]->payload.size() - 8;
    if (ma[i]->payload != mb[i]->payload) c.mismatch("FC bytes of write record " + std::to_string(i) + " differ");
  }
  // The log stream (detections, tracks, commands, health as the board logs them): identical.
  std::vector<std::uint8_t> la;
  std::vector<std::uint8_t> lb;
  for (const Record* r : split(a, RecordKind::kLogTx)) la.insert(la.end(), r->payload.begin() + 8, r->payload.end());
  for (const Record* r : split(b, RecordKind::kLogTx)) lb.insert(lb.end(), r->payload.begin() + 8, r->payload.end());
  rep.log_bytes = la.size();
  rep.log_identical = la == lb;
  if (!rep.log_identical) c.mismatch("the log streams differ");
  const auto ha = split(a, RecordKind::kHealth);
  const auto hb = split(b, RecordKind::kHealth);
  if (ha.size() != 1 || hb.size() != 1) {
    c.mismatch("a results file without its health record (the run did not finish)");
  } else if (ha[0]->payload != hb[0]->payload) {
    c.mismatch("the health counters differ");
  }
  return rep;
}

}  // namespace radavoid::test::app_vectors
