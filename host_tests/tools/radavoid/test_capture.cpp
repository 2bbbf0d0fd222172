// `radavoid capture` through a pseudo-terminal: the board's side writes a
// log stream with injected corruption into the pty master; capture reads the
// slave like a real serial port and must keep exactly the good frames.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cstdint>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "capture.hpp"
#include "firmware/log/log_records.hpp"
#include "tool_test_support.hpp"

namespace radavoid::tools {
namespace {

using test::lines;
using test::slurp;

TEST(Capture, DecodesACorruptedStreamFromAPtyAndKeepsTheGoodFrames) {
  test::Pty pty;
  ASSERT_TRUE(pty.ok());
  const std::string out = test::fresh_test_dir() + "/capture";

  // The stream: 30 frames of detections, each with one detection whose range
  // is the frame number; every 5th frame is corrupted (one byte changed).
  fw::log::LogEncoder enc;
  std::array<std::uint8_t, fw::log::kMaxFrameBytes> buf{};
  std::vector<std::uint8_t> stream = {'g', 'a', 'r', 'b', 0x00};  // noise before the first frame
  std::vector<int> good;
  for (int f = 0; f < 30; ++f) {
    dsp::DetectionList list;
    list.count = 1;
    list.frame_sequence = static_cast<std::uint32_t>(f);
    list.timestamp_us = static_cast<std::uint64_t>(f) * 50'000U;
    list.items[0].range_m = static_cast<float>(f);
    list.items[0].bearing_rad = 0.1F;
    const std::size_t n = enc.detections(list, buf);
    ASSERT_GT(n, 0U);
    std::vector<std::uint8_t> frame(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
    if (f % 5 == 2) {
      frame[n / 2] = static_cast<std::uint8_t>(frame[n / 2] == 0x21 ? 0x22 : 0x21);
    } else {
      good.push_back(f);
    }
    stream.insert(stream.end(), frame.begin(), frame.end());
  }

  std::thread capture([&] {
    const std::string port = pty.slave_path();
    const char* argv[] = {"radavoid", "capture", "--port", port.c_str(), "--out", out.c_str(), "--duration-s", "20"};
    EXPECT_EQ(capture_main(8, argv), 0);
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // capture opens and configures the port
  EXPECT_TRUE(pty.write_all(stream, 64));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  pty.hang_up();  // capture sees EIO and finishes
  capture.join();

  const auto rows = lines(slurp(out + "/detections.csv"));
  ASSERT_EQ(rows.size(), good.size() + 1);
  EXPECT_EQ(rows[0], "frame,t_s,range_m,bearing_deg,radial_velocity_mps,snr_db");
  for (std::size_t i = 0; i < good.size(); ++i) {
    std::istringstream row(rows[i + 1]);
    std::string frame, t, range;
    std::getline(row, frame, ',');
    std::getline(row, t, ',');
    std::getline(row, range, ',');
    EXPECT_EQ(std::stoi(frame), good[i]);
    EXPECT_DOUBLE_EQ(std::stod(t), good[i] * 0.05);
    EXPECT_DOUBLE_EQ(std::stod(range), good[i]);
  }
  EXPECT_EQ(lines(slurp(out + "/tracks.csv")).size(), 1U);  // header only
}

TEST(Capture, BadArgumentsAndUnopenablePortsExitWithTwo) {
  const std::string out = test::fresh_test_dir() + "/x";
  const char* no_port[] = {"radavoid", "capture", "--out", out.c_str()};
  EXPECT_EQ(capture_main(4, no_port), 2);
  const char* bad_baud[] = {"radavoid", "capture", "--port", "/dev/null", "--baud", "12", "--out", out.c_str()};
  EXPECT_EQ(capture_main(8, bad_baud), 2);
  const char* missing[] = {"radavoid", "capture", "--port", "/nonexistent/tty", "--out", out.c_str()};
  EXPECT_EQ(capture_main(6, missing), 2);
  const char* not_a_tty[] = {"radavoid", "capture", "--port", "/dev/null", "--out", out.c_str()};
  EXPECT_EQ(capture_main(6, not_a_tty), 2);
  const char* unknown[] = {"radavoid", "capture", "--colour"};
  EXPECT_EQ(capture_main(3, unknown), 2);
}

}  // namespace
}  // namespace radavoid::tools
