#include "tool_test_support.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "firmware/hostlink/ifx_frame_message.hpp"
#include "sim/ifx_txt.hpp"

namespace radavoid::tools::test {

std::string test_dir_name() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = "radavoid_" + std::string(info->test_suite_name()) + "." + info->name();
  std::replace(name.begin(), name.end(), '/', '_');  // parameterised tests' names
  return ::testing::TempDir() + name;
}

std::string fresh_test_dir() {
  const std::string d = test_dir_name();
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream s(line);
  for (std::string f; std::getline(s, f, ',');) out.push_back(f);
  return out;
}

std::vector<std::vector<std::string>> csv_rows(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  const auto all = lines(slurp(path));
  for (std::size_t i = 1; i < all.size(); ++i) rows.push_back(csv_fields(all[i]));
  return rows;
}

ToolRun run_tool(ToolMain tool_main, const std::vector<std::string>& args) {
  std::vector<const char*> argv;
  argv.reserve(args.size());
  for (const auto& a : args) argv.push_back(a.c_str());
  ToolRun r;
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  r.rc = tool_main(static_cast<int>(argv.size()), argv.data());
  r.out = ::testing::internal::GetCapturedStdout();
  r.err = ::testing::internal::GetCapturedStderr();
  return r;
}

int run_quietly(ToolMain tool_main, const std::vector<std::string>& args) {
  return run_tool(tool_main, args).rc;
}

Pty::Pty() {
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY);
  if (master_ < 0 || ::grantpt(master_) != 0 || ::unlockpt(master_) != 0) return;
  slave_path_ = ::ptsname(master_);
  slave_ = ::open(slave_path_.c_str(), O_RDWR | O_NOCTTY);
  if (slave_ < 0) return;
  termios t{};
  ::tcgetattr(slave_, &t);
  ::cfmakeraw(&t);
  ::tcsetattr(slave_, TCSANOW, &t);
}

Pty::~Pty() {
  hang_up();
}

void Pty::hang_up() {
  if (slave_ >= 0) ::close(slave_);
  slave_ = -1;
  if (master_ >= 0) ::close(master_);
  master_ = -1;
}

::testing::AssertionResult Pty::write_all(std::span<const std::uint8_t> bytes, std::size_t chunk) {
  for (std::size_t i = 0; i < bytes.size(); i += chunk) {
    const std::size_t n = std::min(chunk, bytes.size() - i);
    const ssize_t w = ::write(master_, bytes.data() + i, n);
    if (w != static_cast<ssize_t>(n)) {
      return ::testing::AssertionFailure() << "write of " << n << " bytes at " << i << " into the pty gave " << w;
    }
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult synthesize_frames(const SceneFrames& spec, std::size_t count,
                                             std::vector<std::vector<std::uint16_t>>& frames) {
  sim::IfSynthesizer synth;
  if (synth.configure(spec.radar, spec.params, spec.seed) != sim::SimStatus::kOk) {
    return ::testing::AssertionFailure() << "the synthesizer refuses the radar configuration or parameters";
  }
  frames.assign(count, std::vector<std::uint16_t>(hal::frame_code_count(spec.radar)));
  for (std::size_t f = 0; f < count; ++f) {
    sim::FrameStats stats;
    const double t_s = spec.frame_period_s * static_cast<double>(f);
    if (synth.synthesize(spec.scene, spec.vehicle, t_s, frames[f], stats) != sim::SimStatus::kOk) {
      return ::testing::AssertionFailure() << "frame " << f << " cannot be synthesized";
    }
  }
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult write_ifx_txt_file(const std::string& path,
                                              const std::vector<std::vector<std::uint16_t>>& frames) {
  std::ofstream out(path);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (!sim::write_ifx_txt_frame(out, frames[f])) {
      return ::testing::AssertionFailure() << path << ": frame " << f << " cannot be written";
    }
  }
  out.close();
  if (!out) return ::testing::AssertionFailure() << path << " cannot be written";
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult write_ifx_frames_file(const std::string& path, const hal::RadarConfig& radar,
                                                 const std::vector<std::vector<std::uint16_t>>& frames,
                                                 std::uint8_t endpoint) {
  std::ofstream out(path, std::ios::binary);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    std::vector<std::uint8_t> message(fw::hostlink::frame_message_bytes(frames[f].size()));
    std::size_t n = 0;
    if (fw::hostlink::encode_frame_message(frames[f], {radar.chirps_per_frame, radar.samples_per_chirp},
                                           static_cast<std::uint32_t>(f), endpoint, message,
                                           n) != fw::hostlink::MessageStatus::kOk) {
      return ::testing::AssertionFailure() << path << ": frame " << f << " cannot be encoded";
    }
    out.write(reinterpret_cast<const char*>(message.data()), static_cast<std::streamsize>(n));
  }
  out.close();
  if (!out) return ::testing::AssertionFailure() << path << " cannot be written";
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult write_scenario_file(const std::string& path, const OnePoleScenario& s) {
  char text[512];
  std::snprintf(text, sizeof text,
                "{\"arena\": {\"x_min\": -4.5, \"x_max\": 4.5, \"y_min\": -4.5, \"y_max\": 4.5},\n"
                " \"vehicle\": {\"x\": %.17g, \"y\": 0.0, \"yaw_deg\": 0.0, \"speed_mps\": 0.8, \"radius_m\": 0.15},\n"
                " \"goal\": {\"x\": 4.0, \"y\": 0.0},\n"
                " \"obstacles\": [{\"x\": %.17g, \"y\": %.17g, \"radius_m\": %.17g}],\n"
                " \"duration_s\": %.17g}\n",
                s.start_x_m, s.pole_x_m, s.pole_y_m, kOnePoleRadiusM, s.duration_s);
  std::ofstream out(path);
  out << text;
  out.close();
  if (!out) return ::testing::AssertionFailure() << path << " cannot be written";
  return ::testing::AssertionSuccess();
}

}  // namespace radavoid::tools::test
