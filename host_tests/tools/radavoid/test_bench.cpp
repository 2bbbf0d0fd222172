// `radavoid bench --fc tcp:HOST:PORT` against a flight controller played by
// the test: a small scripted MSP responder on a local TCP socket, written here
// from the MSP facts (docs/msp.md), not from the firmware's codec. It answers
// like Betaflight (API 1.49, "BTFL", the override box at index 4 of MSP_BOXIDS,
// MSP_RC in the internal order roll, pitch, yaw, throttle) and can ignore the
// values, leave the override box out or say nothing. Every byte it receives
// and sends is kept, so the test checks the wire itself: whole frames only,
// neutral frames then silence at the end, and fc.bin equal to what it sent (but for
// answers to the last requests that left after the bench stopped reading).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "bench_command.hpp"
#include "sim/scene.hpp"
#include "tool_test_support.hpp"

namespace radavoid::tools {
namespace {

using test::slurp;

struct FcScript {
  bool answer = true;       // false: accept the connection, never reply
  bool apply = true;        // MSP_RC echoes the last MSP_SET_RAW_RC; false: MSP_RC is empty
  bool pilot_rc = false;    // with !apply: MSP_RC carries the pilot's centred sticks instead of nothing
  bool box_listed = true;   // MSP_BOXIDS has the override box (50)
  bool switch_on = true;    // its bit in MSP_STATUS
  int sigint_after_rc = 0;  // > 0: SIGINT to this process after that many MSP_SET_RAW_RC
};

// One MSP v1 request as received, with its arrival time.
struct Request {
  double t_s = 0.0;
  std::uint8_t cmd = 0;
  std::vector<std::uint8_t> payload;
};

class ScriptedFc {
 public:
  explicit ScriptedFc(const FcScript& script) : script_(script) {
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    socklen_t len = sizeof a;
    if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::listen(listen_fd_, 1) != 0 ||
        ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
      return;
    }
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { run(); });
  }
  // On a pseudo-terminal's master instead (the bench opens its slave as a serial device).
  ScriptedFc(const FcScript& script, int master_fd) : script_(script), port_(-1) {
    thread_ = std::thread([this, master_fd] { serve(master_fd, std::chrono::steady_clock::now()); });
  }
  ~ScriptedFc() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
    ::close(listen_fd_);
  }
  ScriptedFc(const ScriptedFc&) = delete;
  ScriptedFc& operator=(const ScriptedFc&) = delete;

  [[nodiscard]] std::string where() const { return "tcp:127.0.0.1:" + std::to_string(port_); }
  [[nodiscard]] int port() const { return port_; }
  // After the bench has returned (the connection is closed by then).
  void finish() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  std::vector<std::uint8_t> received;  // every byte
  std::vector<std::uint8_t> sent;      // every byte
  std::vector<Request> requests;       // the whole frames
  std::size_t garbage = 0;             // bytes outside a valid frame
  std::size_t partial = 0;             // bytes of a frame cut off by the end of the stream

 private:
  void reply(int fd, std::uint8_t cmd, const std::vector<std::uint8_t>& payload) {
    std::vector<std::uint8_t> f = {'$', 'M', '>', static_cast<std::uint8_t>(payload.size()), cmd};
    std::uint8_t ck = static_cast<std::uint8_t>(payload.size()) ^ cmd;
    for (std::uint8_t b : payload) {
      f.push_back(b);
      ck ^= b;
    }
    f.push_back(ck);
    ssize_t n = ::send(fd, f.data(), f.size(), MSG_NOSIGNAL);
    if (n < 0 && errno == ENOTSOCK) n = ::write(fd, f.data(), f.size());
    if (n == static_cast<ssize_t>(f.size())) {
      sent.insert(sent.end(), f.begin(), f.end());
    }
  }
  static std::vector<std::uint8_t> u16s(const std::vector<std::uint16_t>& v) {
    std::vector<std::uint8_t> out;
    for (std::uint16_t x : v) {
      out.push_back(static_cast<std::uint8_t>(x & 0xFFU));
      out.push_back(static_cast<std::uint8_t>(x >> 8U));
    }
    return out;
  }
  void answer(int fd, const Request& r) {
    switch (r.cmd) {
      case 1:
        reply(fd, 1, {0, 1, 49});
        break;
      case 2:
        reply(fd, 2, {'B', 'T', 'F', 'L'});
        break;
      case 3:
        reply(fd, 3, {4, 5, 1});
        break;
      case 119:
        reply(fd, 119,
              script_.box_listed ? std::vector<std::uint8_t>{0, 1, 2, 27, 50} : std::vector<std::uint8_t>{0, 1, 2, 27});
        break;
      case 101: {  // cycle time, I2C errors, sensors, u32 mode flags (bit i = box i of MSP_BOXIDS), profile
        const std::uint8_t flags = script_.switch_on && script_.box_listed ? 0x11 : 0x01;  // ARM and box 4
        reply(fd, 101, {0xD0, 0x07, 0, 0, 0x23, 0, flags, 0, 0, 0, 0});
        break;
      }
      case 105:
        if (script_.apply && rc_.size() >= 4) {
          // Raw AETR to the internal order roll, pitch, yaw, throttle.
          std::vector<std::uint16_t> internal = {rc_[0], rc_[1], rc_[3], rc_[2]};
          for (std::size_t k = 4; k < 8; ++k) internal.push_back(k < rc_.size() ? rc_[k] : 1500);
          reply(fd, 105, u16s(internal));
        } else if (script_.pilot_rc) {
          reply(fd, 105, u16s({1500, 1500, 1500, 1000, 1000, 1000, 1000, 1000}));
        } else {
          reply(fd, 105, {});
        }
        break;
      case 108:
        reply(fd, 108, {0, 0, 0, 0, 90, 0});
        break;
      case 109:
        reply(fd, 109, {100, 0, 0, 0, 0, 0});
        break;
      case 200:
        rc_.clear();
        for (std::size_t k = 0; k + 1 < r.payload.size(); k += 2) {
          rc_.push_back(static_cast<std::uint16_t>(r.payload[k] | (r.payload[k + 1] << 8U)));
        }
        reply(fd, 200, {});
        if (script_.sigint_after_rc > 0 && ++rc_count_ == script_.sigint_after_rc) ::kill(::getpid(), SIGINT);
        break;
      default:
        break;
    }
  }
  // The bytes received so far, split into whole v1 requests.
  void parse(int fd, double t_s) {
    while (pos_ < received.size()) {
      const std::size_t left = received.size() - pos_;
      const std::uint8_t* p = received.data() + pos_;
      if (p[0] != '$' || (left >= 2 && p[1] != 'M') || (left >= 3 && p[2] != '<')) {
        ++garbage;
        ++pos_;
        continue;
      }
      if (left < 6 || left < 6U + p[3]) return;  // not complete yet
      const std::size_t n = p[3];
      std::uint8_t ck = static_cast<std::uint8_t>(n) ^ p[4];
      for (std::size_t k = 0; k < n; ++k) ck ^= p[5 + k];
      if (ck != p[5 + n]) {
        ++garbage;
        ++pos_;
        continue;
      }
      Request r{t_s, p[4], std::vector<std::uint8_t>(p + 5, p + 5 + n)};
      pos_ += 6 + n;
      if (script_.answer) answer(fd, r);
      requests.push_back(std::move(r));
    }
  }
  void run() {
    const auto t0 = std::chrono::steady_clock::now();
    int fd = -1;
    while (!stop_.load() && fd < 0) {
      pollfd p{listen_fd_, POLLIN, 0};
      if (::poll(&p, 1, 10) == 1) fd = ::accept(listen_fd_, nullptr, nullptr);
    }
    serve(fd, t0);
    if (fd >= 0) ::close(fd);
  }
  void serve(int fd, std::chrono::steady_clock::time_point t0) {
    // Until the bench closes the connection; when told to stop, once nothing is left to read.
    while (fd >= 0) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 5) != 1) {
        if (stop_.load()) break;
        continue;
      }
      std::uint8_t buf[512];
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n <= 0) break;  // the bench closed the connection
      received.insert(received.end(), buf, buf + n);
      parse(fd, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    partial = received.size() - pos_;
  }

  FcScript script_;
  int listen_fd_ = -1;
  int port_ = 0;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::size_t pos_ = 0;
  std::vector<std::uint16_t> rc_;
  int rc_count_ = 0;
};

struct BenchRun {
  std::string dir = test::fresh_test_dir();
  std::string scenario = dir + "/scenario.json";
  test::ToolRun run;
  BenchRun() {
    test::OnePoleScenario s;  // the vehicle held still 3.75 m in front of the pole
    s.duration_s = 20.0;
    EXPECT_TRUE(test::write_scenario_file(scenario, s));
  }
  test::ToolRun bench(const std::string& port, const std::vector<std::string>& more = {}) {
    std::vector<std::string> a = {"radavoid", "bench", "--fc", port, "--scenario", scenario, "--out", dir + "/out"};
    a.insert(a.end(), more.begin(), more.end());
    run = test::run_tool(bench_main, a);
    return run;
  }
};

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The MSP_SET_RAW_RC frames (AETR: roll, pitch, throttle, yaw).
std::vector<Request> rc_frames(const ScriptedFc& fc) {
  std::vector<Request> out;
  for (const Request& r : fc.requests) {
    if (r.cmd == 200) out.push_back(r);
  }
  return out;
}
std::uint16_t channel(const Request& r, std::size_t k) {
  return static_cast<std::uint16_t>(r.payload[2 * k] | (r.payload[2 * k + 1] << 8U));
}
bool neutral(const Request& r) {
  return r.payload.size() >= 8 && channel(r, 0) == 1500 && channel(r, 1) == 1500 && channel(r, 3) == 1500;
}

// The end of a run on the wire: deflected frames, then at least the neutral
// period's neutral frames and no deflected one after them, then no RC frame.
void expect_neutral_then_silence(const ScriptedFc& fc) {
  const std::vector<Request> rc = rc_frames(fc);
  ASSERT_GT(rc.size(), 10U);
  std::size_t last_deflected = 0;
  for (std::size_t i = 0; i < rc.size(); ++i) {
    if (!neutral(rc[i])) last_deflected = i;
  }
  ASSERT_GT(last_deflected, 0U) << "the values were never off centre";
  // 100 ms of neutral at 50 Hz from the failsafe, whose first slot comes up to one RC period after it: 4 or 5.
  EXPECT_GE(rc.size() - 1 - last_deflected, 4U) << "fewer neutral frames than the 100 ms neutral period";
  EXPECT_LE(rc.size() - 1 - last_deflected, 6U);
  // Silence: nothing but requests after the last neutral frame, for the rest of the run (>= 0.25 s).
  const double last_rc_s = rc.back().t_s;
  EXPECT_GE(fc.requests.back().t_s - last_rc_s, -0.001);
  EXPECT_EQ(fc.garbage, 0U);
  EXPECT_EQ(fc.partial, 0U) << "a frame was cut";
}

// fc.bin against what the FC sent: the same bytes, but for the FC's answers
// to the bench's last requests, which can leave it after the bench stopped
// reading (a pseudo-terminal's master takes them with its slave closed): at
// most one answer per request of a telemetry turn (101, 105, 108, 109), whole
// frames.
void expect_fc_bin_is_what_the_fc_sent(const std::string& fc_bin, const ScriptedFc& fc) {
  const std::string sent(fc.sent.begin(), fc.sent.end());
  ASSERT_LE(fc_bin.size(), sent.size());
  EXPECT_EQ(fc_bin, sent.substr(0, fc_bin.size()));
  std::size_t at = fc_bin.size();
  std::size_t late_frames = 0;
  while (at + 6 <= sent.size() && sent.compare(at, 3, "$M>") == 0) {
    at += 6U + static_cast<std::uint8_t>(sent[at + 3]);
    ++late_frames;
  }
  EXPECT_EQ(at, sent.size()) << "the bytes fc.bin lacks are not whole frames";
  EXPECT_LE(late_frames, 4U) << "fc.bin lacks more than the answers to one telemetry turn";
}

TEST(Bench, AnFcThatAppliesTheValuesGivesExitZeroWithTheHandshakeAndNeutralThenSilence) {
  ScriptedFc fc(FcScript{});
  ASSERT_GT(fc.port(), 0);
  BenchRun b;
  const test::ToolRun r = b.bench(fc.where(), {"--duration", "1.4"});
  fc.finish();
  EXPECT_EQ(r.rc, kBenchApplied) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "handshake: BTFL 4.5.1, MSP API 1.49")) << r.out;
  EXPECT_TRUE(contains(r.out, "override box 50: listed at index 4 of 5 boxes")) << r.out;
  EXPECT_TRUE(contains(r.out, "override switch: on")) << r.out;
  EXPECT_TRUE(contains(r.out, "the FC APPLIES the values")) << r.out;
  EXPECT_TRUE(contains(r.out, "then silence")) << r.out;
  expect_neutral_then_silence(fc);
  // The stream rate printed is the configured 50 Hz, and the wire agrees.
  const auto per_second = r.out.find(" per second");
  ASSERT_NE(per_second, std::string::npos) << r.out;
  const auto comma = r.out.rfind(", ", per_second);
  EXPECT_NEAR(std::stod(r.out.substr(comma + 2, per_second - comma - 2)), 50.0, 2.0) << r.out;
  const std::vector<Request> rc = rc_frames(fc);
  const double rate = static_cast<double>(rc.size() - 1) / (rc.back().t_s - rc.front().t_s);
  EXPECT_NEAR(rate, 50.0, 3.0);
  // The files: every byte the FC sent, every byte the firmware sent.
  expect_fc_bin_is_what_the_fc_sent(slurp(b.dir + "/out/fc.bin"), fc);
  EXPECT_EQ(slurp(b.dir + "/out/msp.bin"), std::string(fc.received.begin(), fc.received.end()));
  EXPECT_FALSE(slurp(b.dir + "/out/commands.csv").empty());
  EXPECT_TRUE(contains(slurp(b.dir + "/out/report.txt"), "APPLIES"));
}

TEST(Bench, AnFcWithoutAnRcSourceAcksButDoesNotApplyExitThreeWithTheSettingToChange) {
  FcScript s;
  s.apply = false;  // acks every MSP_SET_RAW_RC, MSP_RC empty (MSP is not its receiver)
  ScriptedFc fc(s);
  BenchRun b;
  const test::ToolRun r = b.bench(fc.where(), {"--duration", "1.4"});
  fc.finish();
  EXPECT_EQ(r.rc, kBenchNotApplied) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "MSP_RC is empty")) << r.out;
  EXPECT_TRUE(contains(r.out, "feature RX_MSP")) << r.out;
  expect_neutral_then_silence(fc);
}

TEST(Bench, AnFcWithoutTheOverrideBoxNamesTheBetaflightMask) {
  FcScript s;
  s.apply = false;
  s.pilot_rc = true;  // the pilot's sticks in MSP_RC, not ours
  s.box_listed = false;
  ScriptedFc fc(s);
  BenchRun b;
  const test::ToolRun r = b.bench(fc.where(), {"--duration", "1.4"});
  fc.finish();
  EXPECT_EQ(r.rc, kBenchNotApplied) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "override box 50: NOT listed")) << r.out;
  EXPECT_TRUE(contains(r.out, "set msp_override_channels_mask = 11")) << r.out;
}

TEST(Bench, TheOverrideSwitchOffIsTheReason) {
  FcScript s;
  s.apply = false;
  s.pilot_rc = true;
  s.switch_on = false;
  ScriptedFc fc(s);
  BenchRun b;
  const test::ToolRun r = b.bench(fc.where(), {"--duration", "1.4"});
  fc.finish();
  EXPECT_EQ(r.rc, kBenchNotApplied) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "override switch: off")) << r.out;
  EXPECT_TRUE(contains(r.out, "override switch is off")) << r.out;
}

TEST(Bench, CtrlCEndsWithNeutralFramesThenSilenceAndWholeFramesOnly) {
  FcScript s;
  s.sigint_after_rc = 30;  // 0.6 s into the stream
  ScriptedFc fc(s);
  BenchRun b;
  const auto t0 = std::chrono::steady_clock::now();
  const test::ToolRun r = b.bench(fc.where());  // the scenario's 20 s
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fc.finish();
  EXPECT_LT(took_s, 5.0);
  EXPECT_TRUE(contains(r.out, "interrupted")) << r.out;
  EXPECT_TRUE(contains(r.out, "end (Ctrl-C)")) << r.out;
  EXPECT_EQ(r.rc, kBenchApplied) << r.out << r.err;
  expect_neutral_then_silence(fc);
  EXPECT_EQ(slurp(b.dir + "/out/msp.bin"), std::string(fc.received.begin(), fc.received.end()));
}

TEST(Bench, ASerialDeviceCarriesTheLinkLikeTcp) {
  test::Pty pty;
  ASSERT_TRUE(pty.ok());
  ScriptedFc fc(FcScript{}, pty.master());
  BenchRun b;
  const test::ToolRun r = b.bench(pty.slave_path(), {"--baud", "115200", "--duration", "1.4"});
  fc.finish();
  EXPECT_EQ(r.rc, kBenchApplied) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "the FC APPLIES the values")) << r.out;
  expect_neutral_then_silence(fc);
  expect_fc_bin_is_what_the_fc_sent(slurp(b.dir + "/out/fc.bin"), fc);
}

TEST(Bench, ARecordingsFramesDriveTheLinkAtTheFramePeriodUntilItEnds) {
  BenchRun b;
  test::SceneFrames spec;
  spec.scene.poles.push_back(sim::Pole{3.0, 0.3, 0.25});
  std::vector<std::vector<std::uint16_t>> frames;
  ASSERT_TRUE(test::synthesize_frames(spec, 30, frames));  // 1.5 s
  ASSERT_TRUE(test::write_ifx_txt_file(b.dir + "/frames.txt", frames));
  ScriptedFc fc(FcScript{});
  const test::ToolRun r = test::run_tool(
      bench_main, {"radavoid", "bench", "--fc", fc.where(), "--input", b.dir + "/frames.txt", "--out", b.dir + "/out"});
  fc.finish();
  EXPECT_EQ(r.rc, kBenchApplied) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "30 radar frames")) << r.out;
  EXPECT_EQ(test::csv_rows(b.dir + "/out/commands.csv").size(), 30U);
  expect_neutral_then_silence(fc);
  // An unreadable recording is bad input, before any connection.
  EXPECT_EQ(test::run_quietly(bench_main, {"radavoid", "bench", "--fc", fc.where(), "--input", b.dir + "/none.txt",
                                           "--out", b.dir + "/out2"}),
            kBenchBadInput);
}

TEST(Bench, AnFcThatNeverAnswersIsNoConnection) {
  FcScript s;
  s.answer = false;
  ScriptedFc fc(s);
  BenchRun b;
  const test::ToolRun r = b.bench(fc.where(), {"--duration", "0.5"});
  fc.finish();
  EXPECT_EQ(r.rc, kBenchBadInput) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "NO REPLY")) << r.out;
  // Nothing but handshake requests went out.
  for (const Request& q : fc.requests) EXPECT_TRUE(q.cmd == 1) << int{q.cmd};
}

TEST(Bench, ARefusedConnectionIsExitTwo) {
  int port = 0;
  {
    ScriptedFc fc(FcScript{});  // a port that was free a moment ago, closed again
    port = fc.port();
  }
  BenchRun b;
  const test::ToolRun r = b.bench("tcp:127.0.0.1:" + std::to_string(port));
  EXPECT_EQ(r.rc, kBenchBadInput);
  EXPECT_TRUE(contains(r.err, "no connection to the FC")) << r.err;
}

TEST(Bench, BadPortStringsAndOptionsAreExitTwoWithAReason) {
  BenchRun b;
  for (const char* port : {"tcp:", "tcp:localhost", "tcp::5761", "tcp:localhost:0", "tcp:localhost:65536",
                           "tcp:localhost:57x", "tcp:localhost:-1", "ttyUSB0", ""}) {
    const test::ToolRun r = b.bench(port);
    EXPECT_EQ(r.rc, kBenchBadInput) << port;
    EXPECT_TRUE(contains(r.err, "--fc")) << port << ": " << r.err;
  }
  EXPECT_EQ(b.bench("tcp:127.0.0.1:5761", {"--baud", "115200"}).rc, kBenchBadInput);
  EXPECT_TRUE(contains(b.run.err, "--baud is for a serial device"));
  EXPECT_EQ(b.bench("/nonexistent/ttyUSB9").rc, kBenchBadInput);
  EXPECT_TRUE(contains(b.run.err, "no connection to the FC: /nonexistent/ttyUSB9")) << b.run.err;
  EXPECT_EQ(b.bench("/dev/ttyUSB0", {"--baud", "12345"}).rc, kBenchBadInput);
  EXPECT_EQ(test::run_quietly(bench_main, {"radavoid", "bench", "--fc", "tcp:127.0.0.1:5761", "--out", b.dir}),
            kBenchBadInput);  // no frames given
}

}  // namespace
}  // namespace radavoid::tools
