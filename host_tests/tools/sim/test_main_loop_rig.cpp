// The closed-loop rig (tools/rig): the order of a turn, the frame schedule,
// the relay to an FC on its own port, and the one-scenario loop of
// `radavoid sim` and the soak (sim::ScenarioLoop).
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "firmware/app/application.hpp"
#include "hal/emulated/emulated_clock.hpp"
#include "hal/emulated/emulated_radar_front_end.hpp"
#include "hal/emulated/emulated_serial_port.hpp"
#include "rig/loopback_fc_port.hpp"
#include "rig/main_loop_rig.hpp"
#include "rig/relay_fc_side.hpp"
#include "sim/fc_model.hpp"
#include "sim/scenario_loop.hpp"

namespace radavoid::rig {
namespace {

TEST(FrameSchedule, OneFrameAtTheFirstTurnAtOrAfterEachDueTime) {
  FrameSchedule s(50'000, 50'000);
  std::vector<std::uint64_t> due;
  for (std::uint64_t t = 1000; t <= 200'000; t += 1000) {
    if (s.due(t)) due.push_back(t);
  }
  EXPECT_EQ(due, (std::vector<std::uint64_t>{50'000, 100'000, 150'000, 200'000}));
  // Turns further apart than a period: one frame per call, the schedule catches up one period at a time.
  FrameSchedule late(10'000, 10'000);
  EXPECT_TRUE(late.due(35'000));
  EXPECT_EQ(late.next_us(), 20'000U);
  EXPECT_TRUE(late.due(35'000));
  EXPECT_TRUE(late.due(35'000));
  EXPECT_FALSE(late.due(35'000));
}

// Records the clock it sees when the rig advances it.
struct ClockWatcher final : FcSide {
  explicit ClockWatcher(const hal::Clock& c) : clock(c) {}
  void advance_to(std::uint64_t now_us) override {
    calls.push_back(now_us);
    seen_clock.push_back(clock.now_us());
  }
  const hal::Clock& clock;
  std::vector<std::uint64_t> calls;
  std::vector<std::uint64_t> seen_clock;
};

struct AppOnLoopback {
  hal::emulated::EmulatedClock clock;
  std::unique_ptr<hal::emulated::EmulatedRadarFrontEnd> radar =
      std::make_unique<hal::emulated::EmulatedRadarFrontEnd>();
  LoopbackFcPort fc_port;
  std::unique_ptr<fw::Application> app =
      std::make_unique<fw::Application>(fw::AppPorts{*radar, fc_port, nullptr, clock, nullptr});
};

TEST(MainLoopRig, TheClockIsSetBeforeTheFcSideAdvancesToTheTurn) {
  AppOnLoopback a;
  ClockWatcher fc(a.clock);
  MainLoopRig rig(a.clock, *a.app, fc);
  rig.begin_turn(5000);
  rig.begin_next_turn();
  (void)rig.turn(9000);
  EXPECT_EQ(fc.calls, (std::vector<std::uint64_t>{5000, 6000, 9000}));
  EXPECT_EQ(fc.seen_clock, fc.calls);
  EXPECT_EQ(rig.now_us(), 9000U);
}

TEST(MainLoopRig, TheApplicationOnTheLoopbackFcStreamsCommands) {
  AppOnLoopback a;
  LoopbackFcSide fc;
  MainLoopRig rig(a.clock, *a.app, fc);
  fw::config::ConfigError error;
  ASSERT_EQ(a.app->init(fw::config::FirmwareConfig{}, error), fw::AppStatus::kOk);
  // No frames: the FC is identified and answers; no frame was processed.
  for (int i = 0; i < 2000; ++i) EXPECT_FALSE(rig.turn(rig.now_us() + kTurnUs));
  EXPECT_NE(a.app->link().telemetry().stream, fw::msp::StreamState::kIdentifying);
  EXPECT_TRUE(a.app->link().telemetry().fc_answering);
  EXPECT_GT(a.fc_port.frames_written, 4U);
}

// Sees the FC's bytes per turn.
struct Tap final : FcBytesTap {
  void from_fc(std::uint64_t t_us, std::span<const std::uint8_t> bytes) override {
    times.push_back(t_us);
    sizes.push_back(bytes.size());
  }
  std::vector<std::uint64_t> times;
  std::vector<std::size_t> sizes;
};

TEST(RelayFcSide, BytesCrossOncePerTurnAndTheFcModelAnswersThroughIt) {
  hal::emulated::EmulatedClock clock;
  hal::emulated::EmulatedSerialPort firmware_port(512, 512);
  hal::emulated::EmulatedSerialPort model_port(4096, 4096);  // the FC model's own port
  sim::FcModel model(model_port, sim::FcKind::kBetaflight);
  Tap tap;
  RelayFcSide<hal::emulated::EmulatedSerialPort> relay(firmware_port, model_port, &model, &tap);
  // MSP_API_VERSION request, v1.
  const std::vector<std::uint8_t> request = {'$', 'M', '<', 0, 1, 1};
  ASSERT_EQ(firmware_port.write(request), hal::SerialStatus::kOk);
  for (std::uint64_t t = 1000; t <= 30'000; t += 1000) {
    clock.set_us(t);
    relay.advance_to(t);
  }
  EXPECT_EQ(relay.refused(), 0U);
  ASSERT_EQ(model.arrived.size(), 1U);
  EXPECT_EQ(model.arrived[0].cmd, 1U);
  // The reply (9 bytes at 115200 baud: about 1 ms on the line) reached the
  // firmware's port, seen by the tap at the turns it arrived in.
  std::array<std::uint8_t, 64> got{};
  const std::size_t n = firmware_port.read(got);
  EXPECT_EQ(n, 9U);
  EXPECT_EQ(got[0], '$');
  EXPECT_EQ(got[2], '>');
  std::size_t tapped = 0;
  for (const std::size_t s : tap.sizes) tapped += s;
  EXPECT_EQ(tapped, n);
  ASSERT_FALSE(tap.times.empty());
  for (const std::uint64_t t : tap.times) EXPECT_EQ(t % 1000, 0U);
}

TEST(ScenarioLoop, TheFirmwareFliesTheScenarioWithTheScenariosVehicle) {
  sim::Scenario scenario;  // an open arena, the goal 8 m ahead
  scenario.radius_m = 0.3;
  scenario.speed_mps = 0.7;
  sim::ScenarioLoop loop(scenario);
  fw::config::ConfigError error;
  ASSERT_EQ(loop.start(fw::config::FirmwareConfig{}, 1, error), sim::LoopStart::kOk);
  EXPECT_FLOAT_EQ(loop.config().planner.vehicle_radius_m, 0.3F);
  EXPECT_FLOAT_EQ(loop.config().app.cruise_speed_mps, 0.7F);
  std::uint32_t processed = 0;
  for (std::uint64_t t = kTurnUs; t <= 3'000'000; t += kTurnUs) {
    loop.begin_turn(t);
    EXPECT_EQ(loop.now_us(), t);
    if (loop.frame_due()) {
      sim::FrameStats stats;
      EXPECT_EQ(loop.deliver_frame(stats), sim::SimStatus::kOk);
    }
    if (loop.step()) ++processed;
    if (loop.finished()) break;
  }
  EXPECT_EQ(loop.frames(), 60);  // every 50 ms from 50 ms on
  EXPECT_EQ(processed, 60U);
  EXPECT_EQ(loop.app().health().frames_rejected, 0U);
  EXPECT_GT(loop.plant().fc().arrived_cmd(200).size(), 50U);  // the FC model got the RC stream
  EXPECT_EQ(loop.plant().fc().decoder.garbage, 0U);
}

TEST(ScenarioLoop, ARefusedConfigurationIsReported) {
  sim::ScenarioLoop loop(sim::Scenario{});
  fw::config::FirmwareConfig c{};
  c.detector.max_range_m = 60.0F;  // beyond the unambiguous range
  fw::config::ConfigError error;
  EXPECT_EQ(loop.start(c, 1, error), sim::LoopStart::kConfigRefused);
  EXPECT_EQ(error.kind, fw::config::ConfigErrorKind::kInconsistent);
}

}  // namespace
}  // namespace radavoid::rig
