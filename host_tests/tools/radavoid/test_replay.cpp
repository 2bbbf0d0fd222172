// `radavoid replay` on recordings made here by the scene simulator, in the
// ifx-txt and the ifx-frames formats: the same frames through either format
// give the same CSV output, the pole shows at its range, and everything sent
// to the FC port is in msp.bin.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "replay.hpp"
#include "sim/scene.hpp"
#include "tool_test_support.hpp"

namespace radavoid::tools {
namespace {

using test::slurp;

// 40 frames of one pole, as ifx-txt and as ifx-frames, in the test's own
// directory (ctest runs the tests in parallel).
struct Recording {
  std::string dir = test::fresh_test_dir();
  std::string txt = dir + "/frames.txt";
  std::string bin = dir + "/frames.bin";
  Recording() {
    test::SceneFrames spec;
    spec.seed = 3;
    spec.scene.poles.push_back(sim::Pole{5.0, 0.5, 0.25});
    spec.vehicle.position_m = {0.0, 0.0, 1.0};
    std::vector<std::vector<std::uint16_t>> frames;
    EXPECT_TRUE(test::synthesize_frames(spec, 40, frames));
    EXPECT_TRUE(test::write_ifx_txt_file(txt, frames));
    EXPECT_TRUE(test::write_ifx_frames_file(bin, spec.radar, frames, 3));
  }
};

int replay(const std::string& input, const std::string& out, const char* format = nullptr) {
  std::vector<std::string> a = {"radavoid", "replay", "--input", input, "--out", out};
  if (format != nullptr) {
    a.push_back("--format");
    a.push_back(format);
  }
  return test::run_quietly(replay_main, a);
}

TEST(Replay, BothRecordingFormatsGiveTheSameDetectionsOfThePole) {
  Recording rec;
  ASSERT_EQ(replay(rec.txt, rec.dir + "/out_txt"), 0);  // format guessed: ifx-txt
  ASSERT_EQ(replay(rec.bin, rec.dir + "/out_bin", "ifx-frames"), 0);
  const std::string a = slurp(rec.dir + "/out_txt/detections.csv");
  EXPECT_EQ(a, slurp(rec.dir + "/out_bin/detections.csv"));
  EXPECT_EQ(slurp(rec.dir + "/out_txt/tracks.csv"), slurp(rec.dir + "/out_bin/tracks.csv"));
  // The pole's near surface: hypot(5, 0.5) - 0.25 = 4.77 m, bearing atan2(0.5, 5) = 5.7 deg (left).
  std::istringstream rows(a);
  std::string line;
  std::getline(rows, line);
  int near_pole = 0;
  while (std::getline(rows, line)) {
    std::istringstream r(line);
    std::string frame, t, range, bearing;
    std::getline(r, frame, ',');
    std::getline(r, t, ',');
    std::getline(r, range, ',');
    std::getline(r, bearing, ',');
    if (std::fabs(std::stod(range) - 4.77) < 0.25 && std::fabs(std::stod(bearing) - 5.7) < 4.0) ++near_pole;
  }
  EXPECT_GE(near_pole, 36);  // nearly every one of the 40 frames
  const std::string msp = slurp(rec.dir + "/out_txt/msp.bin");
  ASSERT_FALSE(msp.empty());
  EXPECT_EQ(msp[0], '$');  // MSP frames only
}

TEST(Replay, BadArgumentsAndUnreadableInputExitWithTwo) {
  Recording rec;
  const char* no_out[] = {"radavoid", "replay", "--input", rec.txt.c_str()};
  EXPECT_EQ(replay_main(4, no_out), 2);
  EXPECT_EQ(replay("/nonexistent/frames.txt", rec.dir + "/x"), 2);
  EXPECT_EQ(replay(rec.txt, rec.dir + "/y", "wav"), 2);
  std::ofstream(rec.dir + "/garbage.txt") << "not a radar recording\n";
  EXPECT_EQ(replay(rec.dir + "/garbage.txt", rec.dir + "/z"), 2);
}

}  // namespace
}  // namespace radavoid::tools
