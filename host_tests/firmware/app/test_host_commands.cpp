// The application's host link on the emulated HAL: configuration commands
// and the health query on the log port, the start-up load from the flash
// store, and the raw-frame recording mode. Frames come from the scene
// simulator, the flight-controller model answers on the FC port.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "firmware/app/application.hpp"
#include "firmware/hostlink/frame_record.hpp"
#include "firmware/hostlink/host_command.hpp"
#include "firmware/hostlink/ifx_frame_message.hpp"
#include "firmware/log/crc16.hpp"
#include "firmware/log/log_records.hpp"
#include "hal/emulated/emulated_clock.hpp"
#include "hal/emulated/emulated_config_flash.hpp"
#include "hal/emulated/emulated_radar_front_end.hpp"
#include "hal/emulated/emulated_serial_port.hpp"
#include "rig/main_loop_rig.hpp"
#include "sim/fc_model.hpp"
#include "sim/if_synthesizer.hpp"
#include "sim/scene.hpp"

namespace radavoid::fw {
namespace {

using hostlink::CommandStatus;

struct Reply {
  std::uint16_t id = 0;
  std::uint8_t status = 0xFF;
  std::string text;
  std::uint64_t t_us = 0;
};

struct Rig {
  hal::emulated::EmulatedClock clock;
  std::unique_ptr<hal::emulated::EmulatedRadarFrontEnd> radar =
      std::make_unique<hal::emulated::EmulatedRadarFrontEnd>();
  hal::emulated::EmulatedSerialPort fc_port{512, 512};
  hal::emulated::EmulatedSerialPort log_port;
  sim::FcModel fc{fc_port, sim::FcKind::kInav};
  hal::emulated::EmulatedConfigFlash flash{16384, 256};
  config::ConfigStore store{flash};
  std::unique_ptr<Application> app;
  std::unique_ptr<rig::MainLoopRig> loop;
  sim::Scene scene;
  sim::IfSynthesizer synth;
  std::uint16_t synth_chirps = 0;
  std::uint16_t synth_samples = 0;
  sim::VehicleState vehicle;
  rig::FrameSchedule frames{100'000, 50'000};
  std::uint16_t next_id = 1;
  // What the host side received on the log port.
  log::LogDecoder decoder;
  std::unique_ptr<log::DecodedRecord> rec = std::make_unique<log::DecodedRecord>();
  std::vector<Reply> replies;
  std::vector<std::string> events;
  std::vector<std::vector<std::uint8_t>> raw_records;  ///< decoded payloads of type-6 records
  std::vector<std::vector<std::uint16_t>> delivered;   ///< every frame handed to the radar
  std::vector<std::uint8_t> wire_frame;
  std::size_t line_bytes_per_ms = 1'000'000;  ///< what the host side drains per millisecond

  explicit Rig(std::size_t log_tx_bytes = 256 * 1024) : log_port(log_tx_bytes, 2048) {
    app = std::make_unique<Application>(AppPorts{*radar, fc_port, &log_port, clock, nullptr, nullptr, &store});
    loop = std::make_unique<rig::MainLoopRig>(clock, *app, fc);
    scene.poles.push_back(sim::Pole{6.0, 0.0, 0.25});
    vehicle.position_m = {0.0, 0.0, 1.0};
  }
  bool start(const config::FirmwareConfig& c = config::FirmwareConfig{}) {
    config::ConfigError error;
    return app->init(c, error) == AppStatus::kOk;
  }
  bool start_from_store() {
    config::ConfigError error;
    return app->init_from_store(error) == AppStatus::kOk;
  }
  void drain() {
    for (const std::uint8_t b : log_port.take_tx(line_bytes_per_ms)) {
      if (b != 0) {
        wire_frame.push_back(b);
      } else {
        if (wire_frame.size() > log::kMaxFrameBytes) {
          std::vector<std::uint8_t> payload(wire_frame.size());
          const std::ptrdiff_t m = log::cobs_decode(wire_frame, payload);
          if (m > 18) {
            payload.resize(static_cast<std::size_t>(m));
            raw_records.push_back(payload);
          }
        }
        wire_frame.clear();
      }
      if (!decoder.push(b, *rec)) continue;
      if (rec->header.type == log::RecordType::kReply) {
        replies.push_back({rec->reply.request_id, rec->reply.status,
                           std::string(rec->reply.text.data(), rec->reply.length), clock.now_us()});
      } else if (rec->header.type == log::RecordType::kEvent) {
        events.emplace_back(rec->event.text.data());
      }
    }
  }
  void run_ms(int ms) {
    for (int i = 0; i < ms; ++i) {
      loop->begin_next_turn();
      const std::uint64_t now = clock.now_us();
      const hal::RadarConfig& rc = radar->config();
      if (rc.chirps_per_frame != synth_chirps || rc.samples_per_chirp != synth_samples) {
        // The application re-configured the radar: the scene follows.
        ASSERT_EQ(synth.configure(rc, sim::SimParams{}, 7), sim::SimStatus::kOk);
        synth_chirps = rc.chirps_per_frame;
        synth_samples = rc.samples_per_chirp;
      }
      if (frames.due(now)) {
        std::vector<std::uint16_t> codes(hal::frame_code_count(rc));
        sim::FrameStats stats;
        vehicle.position_m.x = 0.3 * static_cast<double>(now) * 1e-6;
        ASSERT_EQ(synth.synthesize(scene, vehicle, static_cast<double>(now) * 1e-6, codes, stats), sim::SimStatus::kOk);
        if (radar->deliver(codes, now) == hal::RadarStatus::kOk) delivered.push_back(codes);
      }
      (void)loop->step();
      drain();
    }
  }
  std::uint16_t send(std::string_view text) {
    std::array<std::uint8_t, hostlink::kMaxCommandFrameBytes> buf{};
    const std::uint16_t id = next_id++;
    const std::size_t n = hostlink::encode_command(id, text, buf);
    EXPECT_GT(n, 0U);
    log_port.inject_rx(std::span<const std::uint8_t>(buf.data(), n));
    return id;
  }
  /// Sends a command and runs until its reply (at most `max_ms`).
  Reply command(std::string_view text, int max_ms = 3000) {
    const std::uint16_t id = send(text);
    for (int t = 0; t < max_ms; ++t) {
      run_ms(1);
      for (const auto& r : replies) {
        if (r.id == id) return r;
      }
    }
    ADD_FAILURE() << "no reply to '" << text << "'";
    return {};
  }
  std::vector<sim::FcFrame> rc_frames_between(std::uint64_t from, std::uint64_t to) const {
    std::vector<sim::FcFrame> r;
    for (const auto& f : fc.arrived_cmd(200)) {
      if (f.t_us >= from && f.t_us < to) r.push_back(f);
    }
    return r;
  }
};

unsigned channel(const sim::FcFrame& f, std::size_t k) {
  return static_cast<unsigned>(f.payload[2 * k]) | (static_cast<unsigned>(f.payload[2 * k + 1]) << 8U);
}

TEST(HostCommands, GetAnswersTheRunningValueOfAKey) {
  Rig r;
  config::FirmwareConfig c{};
  c.radar.pga_gain_code = 5;
  ASSERT_TRUE(r.start(c));
  const Reply a = r.command("get pga_gain_code");
  EXPECT_EQ(a.status, 0);
  EXPECT_EQ(a.text, "pga_gain_code = 5");
  const Reply b = r.command("get no_such_key");
  EXPECT_EQ(b.status, static_cast<std::uint8_t>(CommandStatus::kRejected));
  EXPECT_NE(b.text.find("no_such_key"), std::string::npos);
}

TEST(HostCommands, OutOfRangeSetNamesTheKeyAndItsRangeAndChangesNothing) {
  Rig r;
  ASSERT_TRUE(r.start());
  const std::uint16_t before = r.app->config().radar.samples_per_chirp;
  const Reply a = r.command("set samples_per_chirp = 96");
  EXPECT_EQ(a.status, static_cast<std::uint8_t>(CommandStatus::kRejected));
  // The file parser's wording: the key, the value, the allowed range.
  EXPECT_NE(a.text.find("samples_per_chirp = 96"), std::string::npos) << a.text;
  EXPECT_NE(a.text.find("allowed 32..256"), std::string::npos) << a.text;
  EXPECT_EQ(r.app->config().radar.samples_per_chirp, before);
  EXPECT_EQ(r.app->health().reconfigurations, 0U);
  const Reply b = r.command("set samples_per_chirp");
  EXPECT_EQ(b.status, static_cast<std::uint8_t>(CommandStatus::kBadArguments));
}

TEST(HostCommands, UnknownCommandsAndCorruptFramesAreAnsweredOrCounted) {
  Rig r;
  ASSERT_TRUE(r.start());
  EXPECT_EQ(r.command("launch").status, static_cast<std::uint8_t>(CommandStatus::kUnknownCommand));
  std::array<std::uint8_t, hostlink::kMaxCommandFrameBytes> buf{};
  const std::size_t n = hostlink::encode_command(99, "health", buf);
  buf[2] ^= 0x01U;
  r.log_port.inject_rx(std::span<const std::uint8_t>(buf.data(), n));
  r.run_ms(20);
  EXPECT_EQ(r.app->health().host_bad_frames, 1U);
  for (const auto& rep : r.replies) EXPECT_NE(rep.id, 99);
}

TEST(HostCommands, GeometryChangeWhileStreamingSendsOnlyNeutralThenReinitialisesAndResumes) {
  Rig r;
  ASSERT_TRUE(r.start());
  r.run_ms(2500);
  ASSERT_EQ(r.app->link().telemetry().stream, msp::StreamState::kStreaming);
  const std::uint64_t sent_us = r.clock.now_us();
  const std::uint32_t processed_before = r.app->health().frames;
  const Reply a = r.command("set chirps_per_frame = 32");
  ASSERT_EQ(a.status, 0) << a.text;
  EXPECT_EQ(a.text, "applied");
  EXPECT_EQ(r.radar->config().chirps_per_frame, 32);
  EXPECT_EQ(r.app->config().radar.chirps_per_frame, 32);
  EXPECT_EQ(r.app->health().reconfigurations, 1U);
  EXPECT_GT(r.app->health().reconfigure_frames_skipped, 0U);
  EXPECT_EQ(r.app->health().frames, processed_before);  // no frame through the pipeline meanwhile
  // From one RC period after the command until the new configuration runs:
  // neutral sticks only (AETR: roll, pitch, yaw centred), then nothing.
  const auto during = r.rc_frames_between(sent_us + 20'000, a.t_us);
  for (const auto& f : during) {
    ASSERT_GE(f.payload.size(), 8U);
    EXPECT_EQ(channel(f, 0), 1500U);
    EXPECT_EQ(channel(f, 1), 1500U);
    EXPECT_EQ(channel(f, 3), 1500U);
  }
  EXPECT_LE(during.size(), 7U);  // the neutral period (100 ms at 50 Hz) and no more
  // The new geometry runs and the stream comes back.
  r.run_ms(3000);
  EXPECT_GT(r.app->health().frames, processed_before + 20U);
  EXPECT_EQ(r.app->last().detector_status, dsp::DetectorStatus::kOk);
  EXPECT_EQ(r.app->link().telemetry().stream, msp::StreamState::kStreaming);
}

TEST(HostCommands, SaveThenRestartLoadsTheSavedConfigurationAndLogsWhereFrom) {
  Rig r;
  ASSERT_TRUE(r.start());
  ASSERT_EQ(r.command("set cruise_speed_mps = 0.5").status, 0);
  const Reply s = r.command("save");
  ASSERT_EQ(s.status, 0) << s.text;
  EXPECT_EQ(r.app->health().saves, 1U);
  // A new start on the same flash (a power cycle).
  Rig again;
  again.flash.bank(0) = r.flash.bank(0);
  again.flash.bank(1) = r.flash.bank(1);
  ASSERT_TRUE(again.start_from_store());
  EXPECT_FLOAT_EQ(again.app->config().app.cruise_speed_mps, 0.5F);
  EXPECT_NE(again.app->config_source(), config::LoadSource::kDefaults);
  again.drain();
  ASSERT_FALSE(again.events.empty());
  EXPECT_NE(again.events[0].find("configuration from flash bank"), std::string::npos) << again.events[0];
}

TEST(HostCommands, CorruptNewestCopyFallsBackToTheOtherWithTheReasonLogged) {
  Rig r;
  ASSERT_TRUE(r.start());
  ASSERT_EQ(r.command("set cruise_speed_mps = 0.5").status, 0);
  ASSERT_EQ(r.command("save").status, 0);
  ASSERT_EQ(r.command("set cruise_speed_mps = 0.6").status, 0);
  ASSERT_EQ(r.command("save").status, 0);
  Rig again;
  again.flash.bank(0) = r.flash.bank(0);
  again.flash.bank(1) = r.flash.bank(1);
  // The newest copy (the second save went to bank 1) loses a byte of its text.
  again.flash.bank(1)[300] ^= 0x5AU;
  ASSERT_TRUE(again.start_from_store());
  EXPECT_FLOAT_EQ(again.app->config().app.cruise_speed_mps, 0.5F);
  EXPECT_EQ(again.app->config_source(), config::LoadSource::kBank0);
  again.drain();
  ASSERT_FALSE(again.events.empty());
  EXPECT_NE(again.events[0].find("CRC mismatch"), std::string::npos) << again.events[0];
}

TEST(HostCommands, BlankFlashStartsOnTheDefaultsAndSaysSo) {
  Rig r;
  ASSERT_TRUE(r.start_from_store());
  EXPECT_EQ(r.app->config_source(), config::LoadSource::kDefaults);
  r.drain();
  ASSERT_FALSE(r.events.empty());
  EXPECT_NE(r.events[0].find("defaults"), std::string::npos) << r.events[0];
  EXPECT_NE(r.events[0].find("blank"), std::string::npos) << r.events[0];
}

TEST(HostCommands, DefaultsPutsEveryKeyBack) {
  Rig r;
  config::FirmwareConfig c{};
  c.app.cruise_speed_mps = 1.5F;
  ASSERT_TRUE(r.start(c));
  ASSERT_EQ(r.command("defaults").status, 0);
  EXPECT_FLOAT_EQ(r.app->config().app.cruise_speed_mps, config::FirmwareConfig{}.app.cruise_speed_mps);
}

TEST(HostCommands, HealthReportsTheApplicationsCounters) {
  Rig r;
  ASSERT_TRUE(r.start());
  r.run_ms(1000);
  const Reply h = r.command("health");
  ASSERT_EQ(h.status, 0);
  // The frames counted when the reply was made (no frame since: same millisecond).
  const std::string expect = "frames=" + std::to_string(r.app->health().frames) + " ";
  EXPECT_EQ(h.text.rfind(expect, 0), 0U) << h.text;
  EXPECT_NE(h.text.find("host_commands=1 "), std::string::npos) << h.text;
  EXPECT_NE(h.text.find("stream="), std::string::npos);
}

const char* stream_text(msp::StreamState s) {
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

const char* source_text(config::LoadSource s) {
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

/// The health reply's documented text ("name=value " per counter, then the
/// stream state and the configuration's source) from the public accessors.
/// `commands_ahead`: host commands counted before the reply is written.
std::string expected_health_text(const Rig& r, std::uint32_t commands_ahead) {
  const AppHealth& h = r.app->health();
  const hal::RadarHealth radar = r.radar->health();
  const msp::LinkCounters& link = r.app->link().counters();
  std::string s;
  const auto pair = [&s](const char* name, std::uint64_t v) { s += std::string(name) + "=" + std::to_string(v) + " "; };
  // Every health counter, in id order (the table kHealthCounters, written out here by hand).
  pair("frames", h.frames);
  pair("rejected", h.frames_rejected);
  pair("stage_errors", h.stage_errors);
  pair("radar_timeouts", h.radar_timeouts);
  pair("commands", h.commands);
  pair("no_commands", h.no_commands);
  pair("avoiding", h.avoiding_frames);
  pair("log_dropped", h.log_dropped);
  pair("radar_overruns", radar.overruns);
  pair("chip_faults", radar.chip_faults);
  pair("msp_sent", link.frames_sent);
  pair("msp_replies", link.replies);
  pair("msp_failsafes", link.failsafe_entries);
  pair("frames_missed", h.frames_missed);
  pair("stuck_channel", h.stuck_channel_frames);
  pair("nonfinite", h.nonfinite_outputs);
  pair("radar_faults", h.radar_faults);
  pair("radar_restarts", h.radar_restarts);
  pair("msp_errors", link.error_replies);
  pair("msp_rc_rejected", link.rc_rejected);
  pair("msp_fc_lost", link.fc_lost);
  pair("msp_port_stalls", link.port_stalls);
  pair("msp_tx_refused", link.tx_refused);
  pair("host_commands", h.host_commands + commands_ahead);
  pair("reconfigurations", h.reconfigurations);
  pair("reconfig_skipped", h.reconfigure_frames_skipped);
  pair("recorded", h.frames_recorded);
  pair("record_dropped", h.record_dropped);
  pair("record_errors", h.record_errors);
  pair("ego_from_radar", h.ego_from_radar);
  pair("log_records", h.log_records);
  pair("events", h.events);
  pair("restart_failures", h.radar_restart_failures);
  pair("host_bad_frames", h.host_bad_frames);
  pair("replies_dropped", h.host_replies_dropped);
  pair("saves", h.saves);
  pair("gain_changes", h.gain_changes);
  pair("saturated", h.saturated_frames);  // part "sat" of issue 16
  // Part "movers" of issue 17.
  pair("extent_cells_skipped", h.tracker_extent_cells);
  pair("births_on_ridge", h.tracker_births_on_ridge);
  pair("recording", r.app->recording() ? 1U : 0U);
  return s + "stream=" + stream_text(r.app->link().telemetry().stream) +
         " config=" + source_text(r.app->config_source());
}

/// Sends "health" and runs one main-loop turn with no frame arriving: the
/// reply is written first in that turn, so the counters read just before it
/// (plus the command itself) are the ones it reports.
std::pair<Reply, std::string> health_now(Rig& r) {
  const std::uint16_t id = r.send("health");
  r.loop->begin_next_turn();
  std::string expect = expected_health_text(r, 1);
  (void)r.loop->step();
  r.drain();
  for (const auto& rep : r.replies) {
    if (rep.id == id) return {rep, expect};
  }
  ADD_FAILURE() << "no reply to 'health' in one turn";
  return {};
}

TEST(HostCommands, HealthTextIsEveryCounterInItsDocumentedOrder) {
  Rig r;
  ASSERT_TRUE(r.start());
  ASSERT_EQ(r.command("record on").status, 0);
  r.run_ms(1000);
  std::array<std::uint8_t, hostlink::kMaxCommandFrameBytes> buf{};
  const std::size_t n = hostlink::encode_command(99, "health", buf);
  buf[2] ^= 0x01U;  // one corrupt frame: host_bad_frames moves too
  r.log_port.inject_rx(std::span<const std::uint8_t>(buf.data(), n));
  r.run_ms(20);
  ASSERT_GT(r.app->health().frames, 10U);
  ASSERT_GT(r.app->health().frames_recorded, 10U);
  ASSERT_GT(r.app->link().counters().frames_sent, 0U);
  ASSERT_EQ(r.app->health().host_bad_frames, 1U);
  const auto [reply, expect] = health_now(r);
  EXPECT_EQ(reply.status, 0);
  EXPECT_EQ(reply.text, expect);
  EXPECT_NE(reply.text.find(" recording=1 "), std::string::npos);
  EXPECT_NE(reply.text.find(" host_commands=2 "), std::string::npos);
}

TEST(HostCommands, HealthTextNamesTheFlashBankTheConfigurationCameFrom) {
  Rig r;
  ASSERT_TRUE(r.start());
  ASSERT_EQ(r.command("save").status, 0);  // bank 0
  ASSERT_EQ(r.command("save").status, 0);  // bank 1, the newest
  for (const bool corrupt_newest : {false, true}) {
    Rig again;
    again.flash.bank(0) = r.flash.bank(0);
    again.flash.bank(1) = r.flash.bank(1);
    if (corrupt_newest) again.flash.bank(1)[300] ^= 0x5AU;
    ASSERT_TRUE(again.start_from_store());
    const auto [reply, expect] = health_now(again);
    EXPECT_EQ(reply.text, expect);
    const std::string tail = corrupt_newest ? " config=flash_bank0" : " config=flash_bank1";
    ASSERT_GE(reply.text.size(), tail.size());
    EXPECT_EQ(reply.text.substr(reply.text.size() - tail.size()), tail) << reply.text;
  }
}

TEST(HostCommands, RecordingSendsEachFrameAsTheStockMessageOfTheSameCodes) {
  Rig r;
  ASSERT_TRUE(r.start());
  ASSERT_EQ(r.command("record on").status, 0);
  EXPECT_TRUE(r.app->recording());
  const std::size_t first = r.delivered.size();
  r.run_ms(1000);
  ASSERT_EQ(r.command("record off").status, 0);
  const std::size_t frames = r.delivered.size() - first;
  ASSERT_GE(frames, 19U);
  EXPECT_EQ(r.app->health().frames_recorded, r.raw_records.size());
  ASSERT_GE(r.raw_records.size(), frames);
  EXPECT_EQ(r.app->health().record_dropped, 0U);
  // Each record: CRC right, type 6, and the stock parser gives back the codes delivered.
  auto parser = std::make_unique<hostlink::FrameMessageParser>();
  for (std::size_t k = 0; k < frames; ++k) {
    const auto& p = r.raw_records[k];
    const std::span<const std::uint8_t> body(p.data(), p.size() - 2U);
    EXPECT_EQ(log::crc16_ccitt_false(body), static_cast<std::uint16_t>(p[p.size() - 2] | (p[p.size() - 1] << 8U)));
    EXPECT_EQ(p[1], 6);
    int done = 0;
    for (std::size_t i = log::kHeaderBytes; i < body.size(); ++i) done += parser->push(body[i]) ? 1 : 0;
    ASSERT_EQ(done, 1);
    const auto codes = parser->last_codes();
    const auto& want = r.delivered[first + k];
    EXPECT_TRUE(std::equal(codes.begin(), codes.end(), want.begin(), want.end())) << "frame " << k;
  }
}

TEST(HostCommands, RecordingIntoASlowPortDropsFramesButNeverTheMspStream) {
  // A 115 200 Bd line (11.5 bytes per ms) cannot carry 6 KiB frames at 20 Hz.
  Rig r(8192);
  r.line_bytes_per_ms = 12;
  ASSERT_TRUE(r.start());
  r.run_ms(2500);
  ASSERT_EQ(r.app->link().telemetry().stream, msp::StreamState::kStreaming);
  ASSERT_EQ(r.command("record on").status, 0);
  const std::uint64_t from = r.clock.now_us();
  const std::uint32_t frames_before = r.app->health().frames;
  r.run_ms(2000);
  const AppHealth& h = r.app->health();
  EXPECT_GT(h.record_dropped, 20U);
  EXPECT_GE(h.frames - frames_before, 39U);  // every frame still processed
  EXPECT_EQ(r.app->link().telemetry().stream, msp::StreamState::kStreaming);
  // The RC stream kept its 50 Hz: 100 frames in 2 s (one more or less at the ends).
  EXPECT_GE(r.rc_frames_between(from, r.clock.now_us()).size(), 99U);
}

}  // namespace
}  // namespace radavoid::fw
