// The host link end to end: the firmware's application on the emulated HAL
// records frames on its log port (the raw-frame mode, switched on by a
// command); the bytes go through a pseudo-terminal into `radavoid capture`,
// whose frame file `radavoid replay --format ifx-frames` plays back. The
// detections must equal those of the original frames replayed from an
// ifx-txt file (another writer and reader). And `radavoid config --port`
// talks to the application through a pty like it would to the board.
#include <fcntl.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "capture.hpp"
#include "config_command.hpp"
#include "firmware/app/application.hpp"
#include "firmware/hostlink/host_command.hpp"
#include "hal/emulated/emulated_clock.hpp"
#include "hal/emulated/emulated_config_flash.hpp"
#include "hal/emulated/emulated_radar_front_end.hpp"
#include "hal/emulated/emulated_serial_port.hpp"
#include "replay.hpp"
#include "sim/scene.hpp"
#include "tool_test_support.hpp"

namespace radavoid::tools {
namespace {

using test::run_tool;
using test::slurp;

/// The board: the application with a radar, an FC port nobody answers, the
/// log port and a configuration store.
struct Board {
  hal::emulated::EmulatedClock clock;
  std::unique_ptr<hal::emulated::EmulatedRadarFrontEnd> radar =
      std::make_unique<hal::emulated::EmulatedRadarFrontEnd>();
  hal::emulated::EmulatedSerialPort fc_port{512, 512};
  hal::emulated::EmulatedSerialPort log_port{64 * 1024, 1024};
  hal::emulated::EmulatedConfigFlash flash{16384, 256};
  fw::config::ConfigStore store{flash};
  std::unique_ptr<fw::Application> app;
  Board() {
    app = std::make_unique<fw::Application>(fw::AppPorts{*radar, fc_port, &log_port, clock, nullptr, nullptr, &store});
  }
};

int run_replay(const std::string& input, const std::string& out, const char* format) {
  return test::run_quietly(replay_main, {"radavoid", "replay", "--input", input, "--out", out, "--format", format});
}

TEST(HostLink, FramesRecordedOverThePortReplayToTheSameDetectionsAsTheOriginals) {
  const std::string dir = test::fresh_test_dir();
  Board b;
  fw::config::ConfigError error;
  ASSERT_EQ(b.app->init(fw::config::FirmwareConfig{}, error), fw::AppStatus::kOk);
  // 40 frames of two poles, also written as an ifx-txt recording.
  test::SceneFrames spec;
  spec.radar = b.radar->config();
  spec.seed = 5;
  spec.scene.poles.push_back(sim::Pole{4.0, -0.6, 0.25});
  spec.scene.poles.push_back(sim::Pole{7.0, 1.0, 0.25});
  spec.vehicle.position_m = {0.0, 0.0, 1.0};
  std::vector<std::vector<std::uint16_t>> frames;
  ASSERT_TRUE(test::synthesize_frames(spec, 40, frames));
  ASSERT_TRUE(test::write_ifx_txt_file(dir + "/original.txt", frames));
  // "record on" from the host, then the 40 frames, one every 50 ms.
  std::array<std::uint8_t, fw::hostlink::kMaxCommandFrameBytes> cmd{};
  const std::size_t n = fw::hostlink::encode_command(1, "record on", cmd);
  b.log_port.inject_rx(std::span<const std::uint8_t>(cmd.data(), n));
  std::vector<std::uint8_t> wire;
  std::size_t delivered = 0;
  for (int ms = 1; ms <= 2100; ++ms) {
    b.clock.advance_us(1000);
    if (ms % 50 == 0 && delivered < frames.size()) {
      ASSERT_EQ(b.radar->deliver(frames[delivered], b.clock.now_us()), hal::RadarStatus::kOk);
      ++delivered;
    }
    (void)b.app->step();
    const auto out = b.log_port.take_tx();
    wire.insert(wire.end(), out.begin(), out.end());
  }
  ASSERT_EQ(b.app->health().frames_recorded, 40U);

  // The board's bytes into capture through a pty.
  test::Pty pty;
  ASSERT_TRUE(pty.ok());
  const std::string recorded = dir + "/recorded.bin";
  std::thread capture([&] {
    const test::ToolRun r = run_tool(capture_main, {"radavoid", "capture", "--port", pty.slave_path(), "--out",
                                                    dir + "/capture", "--frames-out", recorded, "--duration-s", "20"});
    EXPECT_EQ(r.rc, 0) << r.err;
    EXPECT_NE(r.out.find("40 raw frames; 0 bad"), std::string::npos) << r.out;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_TRUE(pty.write_all(wire, 1024));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  pty.hang_up();
  capture.join();

  ASSERT_EQ(run_replay(recorded, dir + "/replay_recorded", "ifx-frames"), 0);
  ASSERT_EQ(run_replay(dir + "/original.txt", dir + "/replay_original", "ifx-txt"), 0);
  const std::string from_recorded = slurp(dir + "/replay_recorded/detections.csv");
  const std::string original = slurp(dir + "/replay_original/detections.csv");
  EXPECT_GE(std::count(original.begin(), original.end(), '\n'), 37);  // detections in nearly all 40 frames
  EXPECT_EQ(from_recorded, original);
  EXPECT_EQ(slurp(dir + "/replay_recorded/tracks.csv"), slurp(dir + "/replay_original/tracks.csv"));
}

/// Runs the board on the other end of a pty until `stop`.
void serve(Board& b, int master, const std::atomic<bool>& stop) {
  ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
  std::uint8_t buf[256];
  while (!stop) {
    const ssize_t got = ::read(master, buf, sizeof buf);
    if (got > 0) b.log_port.inject_rx(std::span<const std::uint8_t>(buf, static_cast<std::size_t>(got)));
    b.clock.advance_us(1000);
    (void)b.app->step();
    const auto out = b.log_port.take_tx();
    std::size_t off = 0;
    while (off < out.size() && !stop) {
      const ssize_t w = ::write(master, out.data() + off, out.size() - off);
      if (w > 0) off += static_cast<std::size_t>(w);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

test::ToolRun client(const std::string& port, const std::vector<std::string>& words) {
  std::vector<std::string> a = {"radavoid", "config", "--port", port, "--timeout-s", "10"};
  a.insert(a.end(), words.begin(), words.end());
  return run_tool(config_main, a);
}

TEST(HostLink, ConfigClientGetsSetsAndSavesThroughAPty) {
  Board b;
  fw::config::ConfigError error;
  ASSERT_EQ(b.app->init(fw::config::FirmwareConfig{}, error), fw::AppStatus::kOk);
  test::Pty pty;
  ASSERT_TRUE(pty.ok());
  std::atomic<bool> stop{false};
  std::thread board([&] { serve(b, pty.master(), stop); });
  test::ToolRun r = client(pty.slave_path(), {"get", "pga_gain_code"});
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out, "pga_gain_code = " + std::to_string(fw::config::FirmwareConfig{}.radar.pga_gain_code) + "\n");
  r = client(pty.slave_path(), {"set", "pga_gain_code", "=", "99"});
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.err.find("rejected"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("pga_gain_code"), std::string::npos) << r.err;
  r = client(pty.slave_path(), {"set", "pga_gain_code", "=", "3"});
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out, "applied\n");
  r = client(pty.slave_path(), {"save"});
  EXPECT_EQ(r.rc, 0) << r.err;
  r = client(pty.slave_path(), {"health"});
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("saves=1 "), std::string::npos) << r.out;
  stop = true;
  board.join();
  EXPECT_EQ(b.radar->config().pga_gain_code, 3);
  // What was saved comes back after a restart.
  fw::config::FirmwareConfig loaded{};
  std::array<char, 200> why{};
  TextWriter w(why);
  (void)b.store.load(loaded, w);
  EXPECT_EQ(loaded.radar.pga_gain_code, 3);
}

TEST(HostLink, ConfigClientWithoutAnAnswerTimesOutWithTwo) {
  test::Pty pty;
  ASSERT_TRUE(pty.ok());
  const test::ToolRun r =
      run_tool(config_main, {"radavoid", "config", "--port", pty.slave_path(), "--timeout-s", "0.3", "health"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("no reply"), std::string::npos);
}

}  // namespace
}  // namespace radavoid::tools
