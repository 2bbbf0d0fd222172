// `radavoid sim` runs the whole closed loop and writes what docs/interfaces.md
// promises; the outcome itself is measured (README), not asserted here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "plot_command.hpp"
#include "sim_command.hpp"
#include "tool_test_support.hpp"

namespace radavoid::tools {
namespace {

using test::slurp;

int run(const std::vector<std::string>& args) {
  return test::run_quietly(sim_main, args);
}

TEST(SimCommand, OneScenarioWritesEveryOutputFile) {
  const std::string dir = test::fresh_test_dir() + "/run";
  const std::string scenario = test::test_dir_name() + "/scenario.json";
  ASSERT_TRUE(
      test::write_scenario_file(scenario, {.start_x_m = -4.0, .pole_x_m = 0.0, .pole_y_m = 1.5, .duration_s = 4.0}));
  ASSERT_EQ(run({"radavoid", "sim", "--scenario", scenario, "--out", dir, "--frames-out", dir + "/frames.txt"}), 0);
  for (const char* f : {"detections.csv", "tracks.csv", "commands.csv", "truth.csv", "summary.json", "msp.bin"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  }
  const std::string summary = slurp(dir + "/summary.json");
  EXPECT_NE(summary.find("\"collided\": false"), std::string::npos) << summary;  // the pole is 1.5 m off the path
  EXPECT_NE(summary.find("\"frames\": 80"), std::string::npos) << summary;       // 4 s at 50 ms
  // The vehicle flew: the last truth row is metres from the start.
  std::istringstream truth(slurp(dir + "/truth.csv"));
  std::string line, last;
  while (std::getline(truth, line)) last = line;
  EXPECT_GT(std::stod(last.substr(last.find(',') + 1)), -2.0);
  EXPECT_GT(std::filesystem::file_size(dir + "/frames.txt"), 80U * 4096U * 5U);  // 80 frames of 4096 values
  // The picture of the run: a PNG file.
  const std::string d = dir;
  const char* plot[] = {"radavoid", "plot", d.c_str()};
  testing::internal::CaptureStdout();
  EXPECT_EQ(plot_main(3, plot), 0);
  (void)testing::internal::GetCapturedStdout();
  const std::string png = slurp(dir + "/trajectory.png");
  ASSERT_GT(png.size(), 1000U);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  const char* missing[] = {"radavoid", "plot", "/nonexistent/run"};
  testing::internal::CaptureStderr();
  EXPECT_EQ(plot_main(3, missing), 2);
  (void)testing::internal::GetCapturedStderr();
}

// Writing an output never changes the run: the repository's two-pole scenario
// (its gain control steps the PGA down near the poles, from frame 117 on) gives
// the same detections, tracks, commands, health, events and MSP bytes with and
// without --frames-out and --map-frame, byte for byte.
TEST(SimCommand, OutputOptionsNeverChangeTheRun) {
  const std::string dir = test::fresh_test_dir();
  const std::string scenario = std::string(RADAVOID_SOURCE_DIR) + "/tools/scenarios/two_poles.json";
  ASSERT_EQ(run({"radavoid", "sim", "--scenario", scenario, "--out", dir + "/plain"}), 0);
  ASSERT_EQ(run({"radavoid", "sim", "--scenario", scenario, "--out", dir + "/recorded", "--frames-out",
                 dir + "/frames.txt", "--map-frame", "60"}),
            0);
  const std::string commands = slurp(dir + "/plain/commands.csv");
  // The run is the one that used to diverge: it avoids, and its gain changed.
  EXPECT_NE(commands.find(",velocity,1,"), std::string::npos) << "no avoiding command in the run";
  EXPECT_GT(test::lines(slurp(dir + "/plain/detections.csv")).size(), 150U);  // about 215 frames
  for (const char* f : {"detections.csv", "tracks.csv", "commands.csv", "health.csv", "events.csv", "truth.csv",
                        "msp.bin", "summary.json"}) {
    EXPECT_TRUE(slurp(dir + "/recorded/" + f) == slurp(dir + "/plain/" + f)) << f << " differs with --frames-out";
  }
  EXPECT_GT(std::filesystem::file_size(dir + "/frames.txt"), 300U * 4096U * 5U);  // every frame written
}

TEST(SimCommand, BatchWritesOneLinePerTrialAndBadInputExitsWithTwo) {
  const std::string dir = test::fresh_test_dir();
  ASSERT_EQ(run({"radavoid", "sim", "--batch", "3", "--scenario-set", "paper", "--seed", "5", "--out", dir}), 0);
  std::istringstream trials(slurp(dir + "/trials.csv"));
  int lines = 0;
  for (std::string l; std::getline(trials, l);) ++lines;
  EXPECT_EQ(lines, 4);  // header + 3 trials
  EXPECT_EQ(run({"radavoid", "sim", "--batch", "3", "--scenario-set", "forest", "--out", dir}), 2);
  EXPECT_EQ(run({"radavoid", "sim", "--out", dir}), 2);
  std::ofstream(dir + "/bad.json") << R"({"arena": {"x_min": -4.5}, "colour": 1})";
  EXPECT_EQ(run({"radavoid", "sim", "--scenario", dir + "/bad.json", "--out", dir}), 2);
}

// What the user sees for a bad scenario file: exit status 2 and one line
// naming the command, the file, the line and the field (the same reader
// serves `sim --scenario` and `plot` of a run's scenario.json).
TEST(SimCommand, ABadScenarioFileIsRefusedNamingTheFileTheLineAndTheField) {
  const std::string dir = test::fresh_test_dir();
  const std::string path = dir + "/scenario.json";
  ASSERT_TRUE(
      test::write_scenario_file(path, {.start_x_m = -4.0, .pole_x_m = 0.0, .pole_y_m = 1.5, .duration_s = 4.0}));
  std::string text = slurp(path);
  const std::string pole_x = "\"obstacles\": [{\"x\": 0,";
  ASSERT_NE(text.find(pole_x), std::string::npos) << text;
  text.replace(text.find(pole_x), pole_x.size(), "\"obstacles\": [{\"x\": 150,");  // line 4
  std::ofstream(path) << text;
  const std::string expected = path + ": line 4: key 'obstacles[0].x' = 150: out of range, allowed [-100..100]";
  test::ToolRun r = test::run_tool(sim_main, {"radavoid", "sim", "--scenario", path, "--out", dir + "/run"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_EQ(r.err, "radavoid sim: " + expected + "\n");
  EXPECT_FALSE(std::filesystem::exists(dir + "/run/summary.json"));
  r = test::run_tool(plot_main, {"radavoid", "plot", dir});  // dir holds scenario.json as a run would
  EXPECT_EQ(r.rc, 2);
  EXPECT_EQ(r.err, "radavoid plot: " + expected + "\n");

  std::ofstream(path) << text.substr(0, text.size() / 2);  // cut off in the middle
  r = test::run_tool(sim_main, {"radavoid", "sim", "--scenario", path, "--out", dir + "/run"});
  EXPECT_EQ(r.rc, 2);
  EXPECT_EQ(r.err.rfind("radavoid sim: " + path + ": line ", 0), 0U) << r.err;
  EXPECT_NE(r.err.find("the text ends inside a value"), std::string::npos) << r.err;
}

// Percentiles by linear interpolation between order statistics: for 1..101
// position (n - 1) p / 100 lands on whole ranks, so the value is 1 + p.
TEST(SimCommand, PercentileInterpolatesBetweenOrderStatistics) {
  std::vector<double> v;
  for (int i = 101; i >= 1; --i) v.push_back(static_cast<double>((i * 37) % 101 + 1));  // a permutation of 1..101
  EXPECT_DOUBLE_EQ(percentile(v, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(percentile(v, 5.0), 6.0);
  EXPECT_DOUBLE_EQ(percentile(v, 50.0), 51.0);
  EXPECT_DOUBLE_EQ(percentile(v, 95.0), 96.0);
  EXPECT_DOUBLE_EQ(percentile(v, 100.0), 101.0);
  // Between two values: a quarter of the way from 0 to 10.
  EXPECT_DOUBLE_EQ(percentile({10.0, 0.0}, 25.0), 2.5);
  EXPECT_DOUBLE_EQ(percentile({}, 50.0), 0.0);
}

TEST(SimCommand, BatchStatsCountOutcomesAndClearance) {
  const std::vector<TrialRow> rows = {
      {true, false, true, 0.40}, {false, true, false, -0.01}, {false, false, false, 0.90}, {true, false, true, 0.20}};
  const BatchStats s = batch_stats(rows);
  EXPECT_EQ(s.trials, 4U);
  EXPECT_EQ(s.succeeded, 2U);
  EXPECT_EQ(s.collisions, 1U);
  EXPECT_EQ(s.reached_goal, 2U);
  EXPECT_DOUBLE_EQ(s.clearance_min_m, -0.01);
  // Sorted -0.01, 0.20, 0.40, 0.90: the median lies halfway between 0.20 and 0.40.
  EXPECT_NEAR(s.clearance_p50_m, 0.30, 1e-12);
  EXPECT_NEAR(s.clearance_p5_m, -0.01 + 0.15 * 0.21, 1e-12);
  EXPECT_NEAR(s.clearance_p95_m, 0.40 + 0.85 * 0.50, 1e-12);
}

// On time: of the successful trials at the goal, those within 1.6x the
// straight flight's time; a dead end (goal unreachable) counts as stopped
// when it ended without contact; side switches summed over the trials.
TEST(SimCommand, BatchStatsCountOnTimeTrialsDeadEndsAndSideSwitches) {
  std::vector<TrialRow> rows(5);
  rows[0] = {true, false, true, 0.4, true, 1.2, 0};
  rows[1] = {true, false, true, 0.4, true, 1.7, 3};      // late
  rows[2] = {false, true, true, -0.01, true, 1.1, 1};    // at the goal after contact: not a success
  rows[3] = {true, false, false, 0.3, false, 0.0, 2};    // dead end, stopped
  rows[4] = {false, true, false, -0.02, false, 0.0, 0};  // dead end, contact
  // Waits (slower than 0.2 m/s after flying faster): the reachable goals' only.
  rows[0].wait_s = 0.5;
  rows[1].wait_s = 2.5;  // waited 1 s or more
  rows[3].wait_s = 9.0;  // a dead end's stop: not counted
  const BatchStats s = batch_stats(rows);
  EXPECT_DOUBLE_EQ(s.wait_s, 3.0);
  EXPECT_EQ(s.waited, 1U);
  EXPECT_EQ(s.succeeded_at_goal, 2U);
  EXPECT_EQ(s.on_time, 1U);
  EXPECT_EQ(s.side_switches, 6U);
  EXPECT_EQ(s.dead_ends, 2U);
  EXPECT_EQ(s.dead_ends_stopped, 1U);
  std::ostringstream os;
  write_batch_summary_json(os, "wall", "vo", 1, s);
  const std::string j = os.str();
  EXPECT_NE(j.find("\"on_time\": 1, \"on_time_pct\": 50.00"), std::string::npos) << j;
  EXPECT_NE(j.find("\"side_switches_per_trial\": 1.200"), std::string::npos) << j;
  EXPECT_NE(j.find("\"dead_ends\": 2, \"dead_ends_stopped\": 1, \"wait_s_per_trial\": 1.000, \"waited_1s\": 1}"),
            std::string::npos)
      << j;
}

// --trial I is trial I of the batch: the same scenario and radar seed give
// the same outcome, now with every output file; the batch's summary.json
// agrees with its trials.csv.
TEST(SimCommand, TrialReproducesTheBatchTrialAndSummaryAgreesWithTrials) {
  const std::string dir = test::fresh_test_dir();
  ASSERT_EQ(run({"radavoid", "sim", "--batch", "2", "--scenario-set", "crossing", "--seed", "7", "--mode", "sidestep",
                 "--out", dir + "/batch"}),
            0);
  std::istringstream trials(slurp(dir + "/batch/trials.csv"));
  std::string line;
  std::getline(trials, line);  // header
  std::vector<double> clearance;
  std::vector<std::string> rows;
  int switches = 0;
  while (std::getline(trials, line)) {
    rows.push_back(line);
    std::vector<std::string> f;
    std::istringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    ASSERT_EQ(f.size(), 14U);
    EXPECT_GE(std::stod(f[10]), 0.0) << line;  // wait_s
    clearance.push_back(std::stod(f[4]));
    switches += std::stoi(f[9]);
    EXPECT_EQ(f[8].empty(), f[3] == "0") << line;  // time_ratio only when the goal was reached
  }
  ASSERT_EQ(rows.size(), 2U);
  const std::string summary = slurp(dir + "/batch/summary.json");
  EXPECT_NE(summary.find("\"mode\": \"sidestep\""), std::string::npos);
  EXPECT_NE(summary.find("\"trials\": 2"), std::string::npos);
  char expected_min[64];
  std::snprintf(expected_min, sizeof expected_min, "\"min\": %.4f", std::min(clearance[0], clearance[1]));
  EXPECT_NE(summary.find(expected_min), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"side_switches\": " + std::to_string(switches) + ","), std::string::npos) << summary;

  ASSERT_EQ(run({"radavoid", "sim", "--trial", "1", "--scenario-set", "crossing", "--seed", "7", "--mode", "sidestep",
                 "--out", dir + "/one"}),
            0);
  for (const char* f : {"summary.json", "scenario.json", "truth.csv", "tracks.csv", "commands.csv"}) {
    EXPECT_TRUE(std::filesystem::exists(dir + "/one/" + f)) << f;
  }
  char expected_one[64];
  std::snprintf(expected_one, sizeof expected_one, "\"min_clearance_m\": %.4f", clearance[1]);
  EXPECT_NE(slurp(dir + "/one/summary.json").find(expected_one), std::string::npos);

  EXPECT_EQ(run({"radavoid", "sim", "--trial", "1", "--mode", "fast", "--out", dir + "/bad"}), 2);
  EXPECT_EQ(run({"radavoid", "sim", "--trial", "1", "--batch", "2", "--out", dir + "/bad"}), 2);
}

}  // namespace
}  // namespace radavoid::tools
