// `radavoid sim` runs the whole closed loop and writes what interfaces.md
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

namespace radavoid::tools {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

int run(std::vector<std::string> a) {
  std::vector<const char*> argv;
  for (const auto& s : a) argv.push_back(s.c_str());
  testing::internal::CaptureStdout();
  const int rc = sim_main(static_cast<int>(argv.size()), argv.data());
  (void)testing::internal::GetCapturedStdout();
  return rc;
}

TEST(SimCommand, OneScenarioWritesEveryOutputFile) {
  const std::string dir = ::testing::TempDir() + "/radavoid_sim_one";
  std::filesystem::remove_all(dir);
  const std::string scenario = dir + ".json";
  std::ofstream(scenario) << R"({"arena": {"x_min": -4.5, "x_max": 4.5, "y_min": -4.5, "y_max": 4.5},
    "vehicle": {"x": -4.0, "y": 0.0, "yaw_deg": 0.0, "speed_mps": 0.8, "radius_m": 0.15},
    "goal": {"x": 4.0, "y": 0.0}, "obstacles": [{"x": 0.0, "y": 1.5, "radius_m": 0.25}], "duration_s": 4.0})";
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

TEST(SimCommand, BatchWritesOneLinePerTrialAndBadInputExitsWithTwo) {
  const std::string dir = ::testing::TempDir() + "/radavoid_sim_batch";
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

// --trial I is trial I of the batch: the same scenario and radar seed give
// the same outcome, now with every output file; the batch's summary.json
// agrees with its trials.csv.
TEST(SimCommand, TrialReproducesTheBatchTrialAndSummaryAgreesWithTrials) {
  const std::string dir = ::testing::TempDir() + "/radavoid_sim_trial";
  ASSERT_EQ(run({"radavoid", "sim", "--batch", "2", "--scenario-set", "crossing", "--seed", "7", "--mode",
                 "sidestep", "--out", dir + "/batch"}),
            0);
  std::istringstream trials(slurp(dir + "/batch/trials.csv"));
  std::string line;
  std::getline(trials, line);  // header
  std::vector<double> clearance;
  std::vector<std::string> rows;
  while (std::getline(trials, line)) {
    rows.push_back(line);
    std::vector<std::string> f;
    std::istringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    ASSERT_EQ(f.size(), 7U);
    clearance.push_back(std::stod(f[4]));
  }
  ASSERT_EQ(rows.size(), 2U);
  const std::string summary = slurp(dir + "/batch/summary.json");
  EXPECT_NE(summary.find("\"mode\": \"sidestep\""), std::string::npos);
  EXPECT_NE(summary.find("\"trials\": 2"), std::string::npos);
  char expected_min[64];
  std::snprintf(expected_min, sizeof expected_min, "\"min\": %.4f", std::min(clearance[0], clearance[1]));
  EXPECT_NE(summary.find(expected_min), std::string::npos) << summary;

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
