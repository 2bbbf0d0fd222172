// The public Position2Go recordings (giocic2/Position2Go, P2G_raw-data_C/raw-data.txt,
// five versions; 27 frames of 16 x 64 written by Infineon's ComLib example,
// values = code / 4095) as a regression test. The files carry no licence, so
// they are never in the repository: the test runs when RADAVOID_P2G_RECORDINGS
// names a directory holding them as <commit>.txt (docs/simulation.md says how
// to make it) and is skipped otherwise.
//
// The figures are the (16), checked first by an independent float
// analysis (per-chirp DC removal, Hann, zero padding, summed power): the main
// echo of each recording, the secondary static echoes of cb2db2dd, the echo of
// the one unsaturated frame (f763d0d2); four recordings saturate inside the
// ADC range (flat tops at codes 12..15 and 4048..4052, 18 to 47 % of the codes).
// One figure is not the issue's: d8580731's main echo is at 3.40 m (3.39 to
// 3.41 per frame: the float analysis, Hann, 256x zero padding), not 3.45 m;
// its peak is broad and flat (within 0.1 dB from 3.28 to 3.56 m, and the
// window moves it: 3.05 m rectangular, 3.47 m Blackman), and 3.45 m was the
// detector's own figure when its range refinement stopped short (a single
// coarse step from the three-point value, 3.56 m).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "dsp/detector.hpp"
#include "firmware/config/config.hpp"
#include "replay.hpp"
#include "sim/ifx_txt.hpp"
#include "tool_test_support.hpp"

namespace radavoid::tools {
namespace {

struct Recording {
  const char* commit;
  std::size_t frames;
  float main_echo_m;                      // the strongest echo, every frame
  bool saturated;                         // flat tops in every frame
  std::vector<float> secondary_echoes_m;  // static echoes also found
};

const Recording kRecordings[] = {
    {"cb2db2dd", 10, 3.07F, true, {5.67F, 8.13F}},
    {"51a42d64", 10, 2.20F, true, {}},
    {"d8580731", 5, 3.40F, true, {}},
    {"f763d0d2", 1, 2.20F, false, {}},
    {"66fb6426", 1, 3.00F, true, {}},
};

constexpr float kMainTolerance_m = 0.05F;       // the recording's mean
constexpr float kFrameSpread_m = 0.10F;         // one frame
constexpr float kSecondaryTolerance_m = 0.10F;  // "found": within a seventh of a range bin (0.75 m)

std::string recordings_dir() {
  const char* d = std::getenv("RADAVOID_P2G_RECORDINGS");
  return d == nullptr ? std::string{} : std::string(d);
}

#define SKIP_WITHOUT_RECORDINGS()                                                                            \
  if (recordings_dir().empty())                                                                              \
  GTEST_SKIP() << "RADAVOID_P2G_RECORDINGS is not set: the public Position2Go recordings were not replayed " \
                  "(docs/simulation.md, \"Real recordings\")"

std::string path_of(const Recording& r) {
  return recordings_dir() + "/" + r.commit + ".txt";
}

struct Row {
  float range_m;
  float snr_db;
  float velocity_mps;
};

// `radavoid replay` as a user runs it on the file: detections.csv by frame.
std::map<int, std::vector<Row>> replayed(const Recording& r) {
  const std::string out = test::fresh_test_dir() + "/" + r.commit;
  // The row scan: the detector for several obstacles at one Doppler (the secondary static echoes).
  std::filesystem::create_directories(out);
  { std::ofstream(out + ".cfg") << "cfar_kind = row\n"; }
  const test::ToolRun run = test::run_tool(replay_main, {"radavoid", "replay", "--input", path_of(r), "--config",
                                                         out + ".cfg", "--out", out, "--fc", "none"});
  EXPECT_EQ(run.rc, 0) << run.err;
  std::map<int, std::vector<Row>> frames;
  for (const auto& f : test::csv_rows(out + "/detections.csv")) {
    if (f.size() < 6) continue;
    frames[std::stoi(f[0])].push_back({std::stof(f[2]), std::stof(f[5]), std::stof(f[4])});
  }
  return frames;
}

// The detector as replay runs it (the row scan), frame by frame, with each
// detection's cell power in the power map: the main echo is a power, not an
// SNR. The row scan's snr_db is over its own row's median, and in a saturated
// frame the rows of strong echoes carry their harmonics across Doppler: a
// weaker near echo (d8580731 frame 1: 1.34 m, 7 dB below the echo at 3.4 m)
// can have the higher SNR.
struct Hit {
  float range_m;
  float velocity_mps;
  float power_db;  // 10 log10 of the cell's power (LSB^2)
  std::uint16_t doppler_bin;
};

dsp::DetectorConfig replay_detector_config() {
  dsp::DetectorConfig config = fw::config::FirmwareConfig{}.derived().detector;
  config.cfar_kind = dsp::CfarKind::kDopplerRow;
  return config;
}

std::vector<std::vector<Hit>> detected(const Recording& r) {
  const dsp::DetectorConfig config = replay_detector_config();
  std::vector<std::uint32_t> samples(dsp::required_sample_words(config));
  std::vector<float> cells(dsp::required_cells(config));
  dsp::Detector detector;
  EXPECT_EQ(detector.init(config, {samples, cells}), dsp::DetectorStatus::kOk);
  const std::uint32_t dn = detector.derived().doppler_fft_points;
  const std::uint32_t first_bin = detector.derived().first_bin;
  std::ifstream in(path_of(r), std::ios::binary);
  EXPECT_TRUE(in) << path_of(r);
  sim::IfxTxtReader reader(in);
  std::vector<std::uint16_t> codes(std::size_t{16} * 64 * 4);
  std::vector<std::vector<Hit>> frames;
  while (reader.read_frame(codes) == sim::IfxTxtStatus::kOk) {
    dsp::DetectionList out;
    EXPECT_EQ(detector.process({codes, 16, 64, static_cast<std::uint32_t>(frames.size()), 0}, out),
              dsp::DetectorStatus::kOk);
    std::vector<Hit>& hits = frames.emplace_back();
    for (std::size_t i = 0; i < out.count; ++i) {
      const dsp::Detection& d = out.items[i];
      const float p = detector.power_map()[(d.range_bin - first_bin) * dn + d.doppler_bin];
      hits.push_back({d.range_m, d.radial_velocity_mps, 10.0F * std::log10(p), d.doppler_bin});
    }
  }
  return frames;
}

// The four saturated recordings (the unsaturated one has its own test below).
// The main echo of a frame: its strongest static echo (Doppler bin 0), by
// the cell's power. Static: the scenes are static, and the figures are the
// float analysis's strongest zero-Doppler echo; 51a42d64's frame 7 also holds
// a near mover (0.66 m, +0.93 m/s) about as strong as its echo at 2.2 m.
TEST(PublicRecordings, TheMainEchoOfEachAtItsRange) {
  SKIP_WITHOUT_RECORDINGS();
  for (const Recording& r : kRecordings) {
    if (!r.saturated) continue;
    ASSERT_TRUE(std::filesystem::exists(path_of(r))) << path_of(r) << " is missing";
    // What replay writes is what the detector gives here (the same configuration).
    const auto rows = replayed(r);
    const auto frames = detected(r);
    ASSERT_EQ(frames.size(), r.frames) << r.commit;
    EXPECT_EQ(rows.size(), r.frames) << r.commit << ": frames without any detection";
    double sum_m = 0.0;
    double min_m = 1e9;
    double max_m = -1e9;
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const auto replay_rows = rows.find(static_cast<int>(f));
      ASSERT_NE(replay_rows, rows.end()) << r.commit << " frame " << f;
      EXPECT_EQ(replay_rows->second.size(), frames[f].size()) << r.commit << " frame " << f;
      const Hit* main = nullptr;
      for (const Hit& h : frames[f]) {
        if (h.doppler_bin == 0U && (main == nullptr || h.power_db > main->power_db)) main = &h;
      }
      ASSERT_NE(main, nullptr) << r.commit << " frame " << f << ": no static echo";
      // The scene moves a little: the float analysis puts 51a42d64's echo at 2.19 to 2.27 m.
      EXPECT_NEAR(main->range_m, r.main_echo_m, kFrameSpread_m) << r.commit << " frame " << f;
      sum_m += static_cast<double>(main->range_m);
      min_m = std::min(min_m, static_cast<double>(main->range_m));
      max_m = std::max(max_m, static_cast<double>(main->range_m));
    }
    std::printf("%s: main echo %.3f m (mean of %zu frames, %.3f to %.3f; figure %.2f m)\n", r.commit,
                sum_m / static_cast<double>(frames.size()), frames.size(), min_m, max_m,
                static_cast<double>(r.main_echo_m));
    EXPECT_NEAR(sum_m / static_cast<double>(frames.size()), r.main_echo_m, kMainTolerance_m)
        << r.commit << ": the mean over its frames";
  }
}

// f763d0d2, the one frame that does not saturate: four static echoes of
// about equal power (2.20, 3.56, 4.68, 6.56 m in the float analysis, the first
// 37.7 dB over the median of the summed range profile); the one at 2.20 m found
// within the main echoes' 5 cm.
TEST(PublicRecordings, TheUnsaturatedFramesEchoAt2_20Found) {
  SKIP_WITHOUT_RECORDINGS();
  const Recording& r = kRecordings[3];
  const auto frames = replayed(r);
  ASSERT_EQ(frames.size(), r.frames) << "no detection at all in " << r.commit;
  const Row* nearest = nullptr;
  for (const Row& row : frames.begin()->second) {
    if (std::fabs(row.velocity_mps) < 0.2F &&
        (nearest == nullptr || std::fabs(row.range_m - r.main_echo_m) < std::fabs(nearest->range_m - r.main_echo_m)))
      nearest = &row;
  }
  ASSERT_NE(nearest, nullptr) << "no static detection in " << r.commit;
  std::printf("%s: the static detection nearest %.2f m at %.3f m\n", r.commit, static_cast<double>(r.main_echo_m),
              static_cast<double>(nearest->range_m));
  // A main echo: the 5 cm (the float analysis gives 2.22 m, Hann, zero padding).
  EXPECT_NEAR(nearest->range_m, r.main_echo_m, kMainTolerance_m) << r.commit;
}

TEST(PublicRecordings, TheSecondaryStaticEchoesOfCb2db2ddFound) {
  SKIP_WITHOUT_RECORDINGS();
  const Recording& r = kRecordings[0];
  const auto frames = replayed(r);
  ASSERT_EQ(frames.size(), r.frames) << "every frame has its main echo";
  for (const float echo_m : r.secondary_echoes_m) {
    std::size_t found = 0;
    for (const auto& [frame, rows] : frames) {
      for (const Row& row : rows) {
        if (std::fabs(row.range_m - echo_m) < kSecondaryTolerance_m && std::fabs(row.velocity_mps) < 0.2F) {
          ++found;
          break;
        }
      }
    }
    EXPECT_GE(found, r.frames - 1U) << "the static echo at " << echo_m << " m in " << found << " of " << r.frames
                                    << " frames";
  }
}

// Saturation flagged: the detector itself on each frame (the replay's
// configuration), flat tops counted apart from the rails.
TEST(PublicRecordings, SaturationFlaggedInTheFourSaturatedRecordings) {
  SKIP_WITHOUT_RECORDINGS();
  const dsp::DetectorConfig config = fw::config::FirmwareConfig{}.derived().detector;
  std::vector<std::uint32_t> samples(dsp::required_sample_words(config));
  std::vector<float> cells(dsp::required_cells(config));
  for (const Recording& r : kRecordings) {
    dsp::Detector detector;
    ASSERT_EQ(detector.init(config, {samples, cells}), dsp::DetectorStatus::kOk);
    std::ifstream in(path_of(r), std::ios::binary);
    ASSERT_TRUE(in) << path_of(r);
    sim::IfxTxtReader reader(in);
    std::vector<std::uint16_t> codes(std::size_t{16} * 64 * 4);
    std::uint32_t n = 0;
    while (reader.read_frame(codes) == sim::IfxTxtStatus::kOk) {
      dsp::DetectionList out;
      ASSERT_EQ(detector.process({codes, 16, 64, n, 0}, out), dsp::DetectorStatus::kOk) << r.commit << " " << n;
      EXPECT_EQ(out.saturated, r.saturated) << r.commit << " frame " << n;
      EXPECT_EQ(out.stats.clipped_samples, 0U) << "nothing on the rails";
      const float share = static_cast<float>(out.stats.flat_top_samples) / static_cast<float>(codes.size());
      if (r.saturated) {
        EXPECT_GT(share, 0.15F) << r.commit << " frame " << n;
        EXPECT_LT(share, 0.50F) << r.commit << " frame " << n;
        EXPECT_GE(out.count, 1U) << "a saturated frame still gives its nearest echo";
      } else {
        EXPECT_EQ(out.stats.flat_top_samples, 0U) << r.commit;
      }
      ++n;
    }
    EXPECT_EQ(n, r.frames) << r.commit;
  }
}

}  // namespace
}  // namespace radavoid::tools
