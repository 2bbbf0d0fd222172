// Issue 8: `radavoid replay` on the frames written by `radavoid sim` reproduces
// the detections and tracks of the closed-loop run that made them.
//
// What the firmware takes from outside besides the frames: the frame times, the
// configuration (sim sets the vehicle radius, cruise speed and the FC's speed
// at full deflection from the scenario) and the flight controller's replies
// (attitude for the yaw rate, the stream state that selects the commanded
// velocity as the own velocity). sim writes them (config.cfg,
// FILE.session.csv), replay --session feeds them back. The application is
// deterministic and both runs are the same binary on the same machine, so the
// comparison is exact (byte for byte), for the tracks as for the detections.
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "replay.hpp"
#include "sim_command.hpp"
#include "tool_test_support.hpp"

namespace radavoid::tools {
namespace {

using test::lines;
using test::run_quietly;
using test::slurp;

// One closed-loop run per test (ctest runs the tests in parallel, each in its
// own directory): a pole 2.2 m
// ahead, 0.3 m to the left of the path, 3 s of flight (60 frames). The
// vehicle is identified by the FC, streams, sees the pole and avoids it.
class ReplayOfSim : public ::testing::Test {
 protected:
  void SetUp() override {
    (void)test::fresh_test_dir();
    ASSERT_TRUE(test::write_scenario_file(dir() + "/scenario_in.json",
                                          {.start_x_m = -2.0, .pole_x_m = 0.2, .pole_y_m = 0.3, .duration_s = 3.0}));
    sim_rc_ = run_quietly(sim_main, {"radavoid", "sim", "--scenario", dir() + "/scenario_in.json", "--seed", "7",
                                     "--out", run(), "--frames-out", frames()});
  }
  static std::string dir() { return test::test_dir_name(); }
  static std::string run() { return dir() + "/run"; }
  static std::string frames() { return dir() + "/frames.txt"; }
  static std::string session() { return frames() + ".session.csv"; }
  int sim_rc_ = -1;
};

TEST_F(ReplayOfSim, TheSessionReplayGivesTheSameDetectionsTracksCommandsAndMspBytes) {
  ASSERT_EQ(sim_rc_, 0);
  const std::string out = dir() + "/replayed";
  ASSERT_EQ(run_quietly(replay_main, {"radavoid", "replay", "--input", frames(), "--config", run() + "/config.cfg",
                                      "--session", session(), "--out", out}),
            0);
  const std::string detections = slurp(run() + "/detections.csv");
  const std::string tracks = slurp(run() + "/tracks.csv");
  const std::string commands = slurp(run() + "/commands.csv");
  // The run is not trivial: the pole is detected in most frames, confirmed,
  // and our commands stream and avoid it (so the own velocity came from the
  // commands and the yaw rate from the FC's replies).
  EXPECT_GT(lines(detections).size(), 40U);
  EXPECT_NE(tracks.find(",confirmed,"), std::string::npos);
  EXPECT_NE(commands.find(",velocity,1,"), std::string::npos) << "no avoiding command in the run";
  EXPECT_EQ(slurp(out + "/detections.csv"), detections);
  EXPECT_EQ(slurp(out + "/tracks.csv"), tracks);
  EXPECT_EQ(slurp(out + "/commands.csv"), commands);
  const std::string msp = slurp(run() + "/msp.bin");
  ASSERT_GT(msp.size(), 100U);
  EXPECT_EQ(slurp(out + "/msp.bin"), msp);
}

// Without the session the FC model answers on its own time line (frames from
// 1 s on, after the handshake) and the tracks differ; the detections depend on
// the frames alone: the same rows but for the time column.
TEST_F(ReplayOfSim, WithoutTheSessionTheDetectionsStillAgreeButForTheirTimes) {
  ASSERT_EQ(sim_rc_, 0);
  const std::string out = dir() + "/replayed_fc_model";
  ASSERT_EQ(run_quietly(replay_main,
                        {"radavoid", "replay", "--input", frames(), "--config", run() + "/config.cfg", "--out", out}),
            0);
  const auto drop_time = [](const std::string& row) {
    const auto a = row.find(',');
    const auto b = row.find(',', a + 1);
    return row.substr(0, a) + row.substr(b);
  };
  const auto expected = lines(slurp(run() + "/detections.csv"));
  const auto got = lines(slurp(out + "/detections.csv"));
  ASSERT_EQ(got.size(), expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_EQ(drop_time(got[i]), drop_time(expected[i])) << "row " << i;
}

TEST_F(ReplayOfSim, ASessionThatDoesNotMatchTheRecordingIsRefused) {
  ASSERT_EQ(sim_rc_, 0);
  // The session lists 60 frames; a recording of the first 59 is too short.
  const auto all = lines(slurp(frames()));
  ASSERT_EQ(all.size(), 60U * 4096U);
  {
    std::ofstream shorter(dir() + "/frames59.txt");
    for (std::size_t i = 0; i < 59U * 4096U; ++i) shorter << all[i] << '\n';
  }
  EXPECT_EQ(run_quietly(replay_main, {"radavoid", "replay", "--input", dir() + "/frames59.txt", "--config",
                                      run() + "/config.cfg", "--session", session(), "--out", dir() + "/x"}),
            2);
  // --session and --fc exclude each other.
  EXPECT_EQ(run_quietly(replay_main, {"radavoid", "replay", "--input", frames(), "--session", session(), "--fc", "inav",
                                      "--out", dir() + "/y"}),
            2);
}

TEST(ReplaySession, MalformedSessionFilesAreRefusedNamingTheLine) {
  const std::string dir = test::fresh_test_dir();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"no_header.csv", "1000,frame,\n1000,end,\n"},
      {"bad_hex.csv", "t_us,event,data\n1000,fc,24zz\n2000,end,\n"},
      {"odd_hex.csv", "t_us,event,data\n1000,fc,244\n2000,end,\n"},
      {"back_in_time.csv", "t_us,event,data\n2000,frame,\n1000,frame,\n3000,end,\n"},
      {"unknown_event.csv", "t_us,event,data\n1000,gps,\n2000,end,\n"},
      {"truncated.csv", "t_us,event,data\n1000,frame,\n"},
      {"after_end.csv", "t_us,event,data\n1000,end,\n2000,frame,\n"},
  };
  for (const auto& [name, text] : cases) {
    std::ofstream(dir + "/" + name) << text;
    std::vector<SessionEvent> events;
    std::string error;
    EXPECT_FALSE(read_session(dir + "/" + name, events, error)) << name;
    EXPECT_NE(error.find("line "), std::string::npos) << name << ": " << error;
  }
  std::ofstream(dir + "/good.csv") << "t_us,event,data\n1000,fc,24583e00\n50000,frame,\n52000,end,\n";
  std::vector<SessionEvent> events;
  std::string error;
  ASSERT_TRUE(read_session(dir + "/good.csv", events, error)) << error;
  ASSERT_EQ(events.size(), 3U);
  EXPECT_EQ(events[0].kind, SessionEvent::Kind::kFc);
  EXPECT_EQ(events[0].bytes, (std::vector<std::uint8_t>{0x24, 0x58, 0x3e, 0x00}));
  EXPECT_EQ(events[1].t_us, 50000U);
  EXPECT_EQ(events[2].kind, SessionEvent::Kind::kEnd);
}

}  // namespace
}  // namespace radavoid::tools
