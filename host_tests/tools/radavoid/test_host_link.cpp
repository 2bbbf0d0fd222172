// The host link end to end: the firmware's application on the emulated HAL
// records frames on its log port (the raw-frame mode, switched on by a
// command); the bytes go through a pseudo-terminal into `radavoid capture`,
// whose frame file `radavoid replay --format ifx-frames` plays back. The
// detections must equal those of the original frames replayed from an
// ifx-txt file (another writer and reader). And `radavoid config --port`
// talks to the application through a pty like it would to the board.
#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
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
#include "sim/if_synthesizer.hpp"
#include "sim/ifx_txt.hpp"
#include "sim/scene.hpp"

namespace radavoid::tools {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Pty {
  int master = -1;
  int slave = -1;
  std::string slave_path;
  Pty() {
    master = ::posix_openpt(O_RDWR | O_NOCTTY);
    if (master < 0 || ::grantpt(master) != 0 || ::unlockpt(master) != 0) return;
    slave_path = ::ptsname(master);
    slave = ::open(slave_path.c_str(), O_RDWR | O_NOCTTY);
    termios t{};
    ::tcgetattr(slave, &t);
    ::cfmakeraw(&t);
    ::tcsetattr(slave, TCSANOW, &t);
  }
  ~Pty() {
    if (slave >= 0) ::close(slave);
    if (master >= 0) ::close(master);
  }
};

/// The board: the application with a radar, an FC port nobody answers, the
/// log port and a configuration store.
struct Board {
  hal::emulated::EmulatedClock clock;
  std::unique_ptr<hal::emulated::EmulatedRadarFrontEnd> radar = std::make_unique<hal::emulated::EmulatedRadarFrontEnd>();
  hal::emulated::EmulatedSerialPort fc_port{512, 512};
  hal::emulated::EmulatedSerialPort log_port{64 * 1024, 1024};
  hal::emulated::EmulatedConfigFlash flash{16384, 256};
  fw::config::ConfigStore store{flash};
  std::unique_ptr<fw::Application> app;
  Board() { app = std::make_unique<fw::Application>(fw::AppPorts{*radar, fc_port, &log_port, clock, nullptr, nullptr, &store}); }
};

std::string test_dir() {
  const std::string d = ::testing::TempDir() + "/radavoid_hostlink_" +
                        ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

int run_replay(const std::string& input, const std::string& out, const char* format) {
  const char* argv[] = {"radavoid", "replay", "--input", input.c_str(), "--out", out.c_str(), "--format", format};
  testing::internal::CaptureStdout();
  const int rc = replay_main(8, argv);
  (void)testing::internal::GetCapturedStdout();
  return rc;
}

TEST(HostLink, FramesRecordedOverThePortReplayToTheSameDetectionsAsTheOriginals) {
  const std::string dir = test_dir();
  Board b;
  fw::config::ConfigError error;
  ASSERT_EQ(b.app->init(fw::config::FirmwareConfig{}, error), fw::AppStatus::kOk);
  sim::IfSynthesizer synth;
  ASSERT_EQ(synth.configure(b.radar->config(), sim::SimParams{}, 5), sim::SimStatus::kOk);
  sim::Scene scene;
  scene.poles.push_back(sim::Pole{4.0, -0.6, 0.25});
  scene.poles.push_back(sim::Pole{7.0, 1.0, 0.25});
  sim::VehicleState vehicle;
  vehicle.position_m = {0.0, 0.0, 1.0};
  // "record on" from the host, then 40 frames.
  std::array<std::uint8_t, fw::hostlink::kMaxCommandFrameBytes> cmd{};
  const std::size_t n = fw::hostlink::encode_command(1, "record on", cmd);
  b.log_port.inject_rx(std::span<const std::uint8_t>(cmd.data(), n));
  std::vector<std::uint8_t> wire;
  std::ofstream txt(dir + "/original.txt");
  int delivered = 0;
  for (int ms = 1; ms <= 2100; ++ms) {
    b.clock.advance_us(1000);
    if (ms % 50 == 0 && delivered < 40) {
      std::vector<std::uint16_t> codes(hal::frame_code_count(b.radar->config()));
      sim::FrameStats stats;
      ASSERT_EQ(synth.synthesize(scene, vehicle, 0.05 * delivered, codes, stats), sim::SimStatus::kOk);
      ASSERT_EQ(b.radar->deliver(codes, b.clock.now_us()), hal::RadarStatus::kOk);
      ASSERT_TRUE(sim::write_ifx_txt_frame(txt, codes));
      ++delivered;
    }
    (void)b.app->step();
    const auto out = b.log_port.take_tx();
    wire.insert(wire.end(), out.begin(), out.end());
  }
  txt.close();
  ASSERT_EQ(b.app->health().frames_recorded, 40U);

  // The board's bytes into capture through a pty.
  Pty pty;
  ASSERT_GE(pty.slave, 0);
  const std::string frames = dir + "/recorded.bin";
  std::thread capture([&] {
    const std::string port = pty.slave_path;
    const std::string out = dir + "/capture";
    const char* argv[] = {"radavoid", "capture", "--port", port.c_str(), "--out", out.c_str(),
                          "--frames-out", frames.c_str(), "--duration-s", "20"};
    testing::internal::CaptureStdout();
    EXPECT_EQ(capture_main(10, argv), 0);
    const std::string summary = testing::internal::GetCapturedStdout();
    EXPECT_NE(summary.find("40 raw frames; 0 bad"), std::string::npos) << summary;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  for (std::size_t i = 0; i < wire.size(); i += 1024) {
    const std::size_t k = std::min<std::size_t>(1024, wire.size() - i);
    ASSERT_EQ(::write(pty.master, wire.data() + i, k), static_cast<ssize_t>(k));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::close(pty.slave);
  pty.slave = -1;
  ::close(pty.master);
  pty.master = -1;
  capture.join();

  ASSERT_EQ(run_replay(frames, dir + "/replay_recorded", "ifx-frames"), 0);
  ASSERT_EQ(run_replay(dir + "/original.txt", dir + "/replay_original", "ifx-txt"), 0);
  const std::string recorded = slurp(dir + "/replay_recorded/detections.csv");
  const std::string original = slurp(dir + "/replay_original/detections.csv");
  EXPECT_GE(std::count(original.begin(), original.end(), '\n'), 37);  // detections in nearly all 40 frames
  EXPECT_EQ(recorded, original);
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

int client(const std::string& port, std::vector<std::string> words, std::string& out, std::string& err) {
  std::vector<std::string> a = {"radavoid", "config", "--port", port, "--timeout-s", "10"};
  a.insert(a.end(), words.begin(), words.end());
  std::vector<const char*> argv;
  for (const auto& s : a) argv.push_back(s.c_str());
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const int rc = config_main(static_cast<int>(argv.size()), argv.data());
  out = testing::internal::GetCapturedStdout();
  err = testing::internal::GetCapturedStderr();
  return rc;
}

TEST(HostLink, ConfigClientGetsSetsAndSavesThroughAPty) {
  Board b;
  fw::config::ConfigError error;
  ASSERT_EQ(b.app->init(fw::config::FirmwareConfig{}, error), fw::AppStatus::kOk);
  Pty pty;
  ASSERT_GE(pty.slave, 0);
  std::atomic<bool> stop{false};
  std::thread board([&] { serve(b, pty.master, stop); });
  std::string out, err;
  EXPECT_EQ(client(pty.slave_path, {"get", "pga_gain_code"}, out, err), 0) << err;
  EXPECT_EQ(out, "pga_gain_code = " + std::to_string(fw::config::FirmwareConfig{}.radar.pga_gain_code) + "\n");
  EXPECT_EQ(client(pty.slave_path, {"set", "pga_gain_code", "=", "99"}, out, err), 1);
  EXPECT_NE(err.find("rejected"), std::string::npos) << err;
  EXPECT_NE(err.find("pga_gain_code"), std::string::npos) << err;
  EXPECT_EQ(client(pty.slave_path, {"set", "pga_gain_code", "=", "3"}, out, err), 0) << err;
  EXPECT_EQ(out, "applied\n");
  EXPECT_EQ(client(pty.slave_path, {"save"}, out, err), 0) << err;
  EXPECT_EQ(client(pty.slave_path, {"health"}, out, err), 0) << err;
  EXPECT_NE(out.find("saves=1 "), std::string::npos) << out;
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
  Pty pty;
  ASSERT_GE(pty.slave, 0);
  std::string out, err;
  std::vector<std::string> a = {"radavoid", "config", "--port", pty.slave_path, "--timeout-s", "0.3", "health"};
  std::vector<const char*> argv;
  for (const auto& s : a) argv.push_back(s.c_str());
  testing::internal::CaptureStderr();
  EXPECT_EQ(config_main(static_cast<int>(argv.size()), argv.data()), 2);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("no reply"), std::string::npos);
}

}  // namespace
}  // namespace radavoid::tools
