// The real recording formats (issue 16, part 3): the Infineon Radar GUI /
// ComLib text (IFRT) and binary (IFRB) recordings and the ODA data set's
// radar.csv, each written here from simulated frames in the layout the
// format's own documentation gives (Infineon's Matlab parser of these files,
// the data set's conversion script; docs/interfaces.md), read back exactly,
// replayed without --format, refused or counted when they cannot be read.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

#include "firmware/config/config.hpp"
#include "ifrb_reader.hpp"
#include "ifrt_reader.hpp"
#include "oda_csv.hpp"
#include "replay.hpp"
#include "sim/scene.hpp"
#include "sim_command.hpp"
#include "tool_test_support.hpp"

namespace radavoid::tools {
namespace {

using Frames = std::vector<std::vector<std::uint16_t>>;

// The header of a Position2Go FMCW recording (16 x 64, the firmware's default timing).
struct Header {
  int modulation = 1;
  int data_format = 1;
  int interleaved = 0;
  int rx = 2;
  int chirps = 16;
  int samples = 64;
  double frame_period_s = 0.1;
  double sampling_khz = 213.333;
  double chirp_time_s = 0.0003;
  double prt_s = 0.0005;
  double lower_khz = 24025000.0;
  double upper_khz = 24225000.0;
};

// One chirp's values in the recording's layout, from the firmware's
// [RX1 I][RX1 Q][RX2 I][RX2 Q] codes: the index formulas of Infineon's parser.
std::vector<double> chirp_values(const Header& h, const std::uint16_t* fw) {
  const std::size_t n = static_cast<std::size_t>(h.samples);
  const std::size_t rx = static_cast<std::size_t>(h.rx);
  std::vector<double> v(n * rx * 2, 0.0);
  for (std::size_t a = 0; a < rx; ++a)
    for (std::size_t s = 0; s < n; ++s) {
      const double i = fw[(2 * a) * n + s] / 4095.0;
      const double q = fw[(2 * a + 1) * n + s] / 4095.0;
      if (h.interleaved != 0) {
        v[s * rx + a] = i;
        v[(n + s) * rx + a] = q;
      } else if (h.data_format == 1) {
        v[2 * a * n + s] = i;
        v[(2 * a + 1) * n + s] = q;
      } else {
        v[2 * a * n + 2 * s] = i;
        v[2 * a * n + 2 * s + 1] = q;
      }
    }
  return v;
}

std::string ifrt_text(const Header& h, const Frames& frames, std::uint32_t first_number) {
  std::ostringstream o;
  o.precision(9);
  o << "IFRT\n### Header must not be changed.\n## Modulation_Type_Enum_Def = {DOPPLER = 0, FMCW = 1}\n"
    << "# Version = 1.0\n# Num_Tx_Antennas = 1\n# Num_Rx_Antennas = " << h.rx << "\n# Mask_Tx_Antennas = 1\n"
    << "# Mask_Rx_Antennas = 3\n# Are_Rx_Antennas_Interleaved = " << h.interleaved
    << "\n# Modulation_Type_Enum = " << h.modulation
    << "\n# Chirp_Shape_Enum = 0\n# Lower_RF_Frequency_kHz = " << h.lower_khz
    << "\n# Upper_RF_Frequency_kHz = " << h.upper_khz << "\n# Sampling_Frequency_kHz = " << h.sampling_khz
    << "\n# ADC_Resolution_Bits = 12\n# Are_ADC_Samples_Normalized = 1\n# Data_Format_Enum = " << h.data_format
    << "\n# Chirps_per_Frame = " << h.chirps << "\n# Samples_per_Chirp = " << h.samples
    << "\n# Samples_per_Frame = " << h.chirps * h.samples * h.rx * 2 << "\n# Chirp_Time_sec = " << h.chirp_time_s
    << "\n# Pulse_Repetition_Time_sec = " << h.prt_s << "\n# Frame_Period_sec = " << h.frame_period_s << "\n\n";
  for (std::size_t f = 0; f < frames.size(); ++f) {
    o << "# Frame_Number = " << first_number + f << "\n";
    const std::size_t per_chirp = static_cast<std::size_t>(h.samples) * 4;
    for (int c = 0; c < h.chirps; ++c)
      for (const double v : chirp_values(h, frames[f].data() + static_cast<std::size_t>(c) * per_chirp)) o << v << "\n";
  }
  return o.str();
}

void put_be32(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<char>((v >> shift) & 0xFFU));
}
void put_i32(std::string& out, int v) {
  put_be32(out, static_cast<std::uint32_t>(v));
}
void put_f32(std::string& out, double v) {
  const auto f = static_cast<float>(v);
  std::uint32_t bits = 0;
  std::memcpy(&bits, &f, sizeof bits);
  put_be32(out, bits);
}

std::string ifrb_bytes(const Header& h, const Frames& frames, std::uint32_t first_number) {
  std::string b = "IFRB";
  put_f32(b, 1.0);
  put_i32(b, 76);
  put_i32(b, 1);
  put_i32(b, h.rx);
  put_i32(b, 1);
  put_i32(b, 3);
  put_i32(b, h.interleaved);
  put_i32(b, h.modulation);
  put_i32(b, 0);
  put_f32(b, h.lower_khz);
  put_f32(b, h.upper_khz);
  put_f32(b, h.sampling_khz);
  put_i32(b, 12);
  put_i32(b, 1);
  put_i32(b, h.data_format);
  put_i32(b, h.chirps);
  put_i32(b, h.samples);
  put_i32(b, h.chirps * h.samples * h.rx * 2);
  put_f32(b, h.chirp_time_s);
  put_f32(b, h.prt_s);
  put_f32(b, h.frame_period_s);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    put_be32(b, first_number + static_cast<std::uint32_t>(f));
    const std::size_t per_chirp = static_cast<std::size_t>(h.samples) * 4;
    for (int c = 0; c < h.chirps; ++c)
      for (const double v : chirp_values(h, frames[f].data() + static_cast<std::size_t>(c) * per_chirp)) put_f32(b, v);
  }
  return b;
}

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out << bytes;
}

// 20 frames of one pole 5 m ahead, 0.5 m to the left.
Frames pole_frames(std::size_t count = 20) {
  test::SceneFrames spec;
  spec.seed = 5;
  spec.scene.poles.push_back(sim::Pole{5.0, 0.5, 0.25});
  spec.vehicle.position_m = {0.0, 0.0, 1.0};
  Frames frames;
  EXPECT_TRUE(test::synthesize_frames(spec, count, frames));
  return frames;
}

test::ToolRun replay(const std::string& input, const std::string& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> a = {"radavoid", "replay", "--input", input, "--out", out};
  a.insert(a.end(), extra.begin(), extra.end());
  return test::run_tool(replay_main, a);
}

TEST(IfxRecordings, EveryDocumentedLayoutReadsBackTheSameCodesAndFrameNumbers) {
  const Frames frames = pole_frames(3);
  for (const auto& [format, interleaved] : {std::pair{1, 0}, std::pair{2, 0}, std::pair{1, 1}}) {
    Header h;
    h.data_format = format;
    h.interleaved = interleaved;
    std::istringstream text(ifrt_text(h, frames, 41));
    std::istringstream bin(ifrb_bytes(h, frames, 7));
    IfrtReader rt(text);
    IfrbReader rb(bin);
    std::string error;
    ASSERT_TRUE(rt.read_header(error)) << error;
    ASSERT_TRUE(rb.read_header(error)) << error;
    std::vector<std::uint16_t> codes;
    std::uint32_t number = 0;
    for (std::size_t f = 0; f < frames.size(); ++f) {
      ASSERT_EQ(rt.read_frame(codes, number), IfxReadStatus::kOk) << rt.detail();
      EXPECT_EQ(number, 41 + f);
      EXPECT_EQ(codes, frames[f]) << "IFRT format " << format << " interleaved " << interleaved;
      ASSERT_EQ(rb.read_frame(codes, number), IfxReadStatus::kOk) << rb.detail();
      EXPECT_EQ(number, 7 + f);
      EXPECT_EQ(codes, frames[f]) << "IFRB format " << format << " interleaved " << interleaved;
    }
    EXPECT_EQ(rt.read_frame(codes, number), IfxReadStatus::kEndOfInput);
    EXPECT_EQ(rb.read_frame(codes, number), IfxReadStatus::kEndOfInput);
    EXPECT_TRUE(rt.drops().empty());
    EXPECT_TRUE(rb.drops().empty());
  }
}

TEST(IfxRecordings, ReplayedWithoutFormatLikeTheSameFramesAsIfxTxtWithTheHeadersTiming) {
  const std::string dir = test::fresh_test_dir();
  const Frames frames = pole_frames();
  Header h;  // 0.1 s frame period: not the configuration's 50 ms
  write_file(dir + "/rec.raw.txt", ifrt_text(h, frames, 100));
  write_file(dir + "/rec.raw.bin", ifrb_bytes(h, frames, 100));
  ASSERT_TRUE(test::write_ifx_txt_file(dir + "/rec.txt", frames));
  const auto txt = replay(dir + "/rec.raw.txt", dir + "/ifrt");
  ASSERT_EQ(txt.rc, 0) << txt.err;
  ASSERT_EQ(replay(dir + "/rec.raw.bin", dir + "/ifrb").rc, 0);
  ASSERT_EQ(replay(dir + "/rec.txt", dir + "/plain", {"--config", dir + "/period.cfg"}).rc, 2);  // no such file
  write_file(dir + "/period.cfg", "frame_period_ms = 100\n");
  ASSERT_EQ(replay(dir + "/rec.txt", dir + "/plain", {"--config", dir + "/period.cfg"}).rc, 0);
  EXPECT_EQ(test::slurp(dir + "/ifrt/detections.csv"), test::slurp(dir + "/ifrb/detections.csv"));
  const auto ifrt = test::csv_rows(dir + "/ifrt/detections.csv");
  const auto plain = test::csv_rows(dir + "/plain/detections.csv");
  ASSERT_EQ(ifrt.size(), plain.size());
  ASSERT_GE(ifrt.size(), 18U);
  for (std::size_t i = 0; i < ifrt.size(); ++i) {
    // The frame column is the recording's Frame_Number (100, 101, ...), the
    // firmware's own count in ifx-txt (0, 1, ...); the rest is identical.
    EXPECT_EQ(std::stoul(ifrt[i][0]), std::stoul(plain[i][0]) + 100U);
    for (std::size_t c = 1; c < ifrt[i].size(); ++c) EXPECT_EQ(ifrt[i][c], plain[i][c]);
  }
  // Frames 0.1 s apart, as Frame_Period_sec says (a frame may have several detections).
  std::size_t next = 1;
  while (next < ifrt.size() && ifrt[next][0] == ifrt[0][0]) ++next;
  ASSERT_LT(next, ifrt.size());
  EXPECT_EQ(std::stoul(ifrt[next][0]), std::stoul(ifrt[0][0]) + 1U);
  EXPECT_NEAR(std::stod(ifrt[next][1]) - std::stod(ifrt[0][1]), 0.1, 1e-6);
  EXPECT_NE(txt.out.find("bad 0)"), std::string::npos) << txt.out;
  // health.csv and events.csv carry the application's records, frame = Frame_Number.
  const auto health = test::csv_rows(dir + "/ifrt/health.csv");
  ASSERT_FALSE(health.empty());
  EXPECT_GE(std::stoul(health.front()[0]), 100U);
  EXPECT_EQ(health.front()[3], "frames");
  EXPECT_FALSE(test::csv_rows(dir + "/ifrt/events.csv").empty());  // the FC handshake
}

TEST(IfxRecordings, PulsedDopplerRealOnlyAndOneRxRecordingsAreRefusedSayingWhy) {
  const std::string dir = test::fresh_test_dir();
  const Frames frames = pole_frames(1);
  const auto refused = [&](Header h, const char* name, const char* why) {
    write_file(dir + "/" + name + ".txt", ifrt_text(h, frames, 0));
    write_file(dir + "/" + name + ".bin", ifrb_bytes(h, frames, 0));
    for (const char* ext : {".txt", ".bin"}) {
      const auto r = replay(dir + "/" + name + ext, dir + "/out");
      EXPECT_EQ(r.rc, 2) << name << ext;
      EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
    }
  };
  Header doppler;
  doppler.modulation = 0;
  refused(doppler, "doppler", "pulsed-Doppler recording (Modulation_Type_Enum = 0)");
  Header real;
  real.data_format = 0;
  refused(real, "real", "real-only recording (Data_Format_Enum = 0");
  Header one_rx;
  one_rx.rx = 1;
  refused(one_rx, "one_rx", "Num_Rx_Antennas = 1");
  Header ambiguous;
  ambiguous.interleaved = 1;
  ambiguous.data_format = 2;
  refused(ambiguous, "ambiguous", "cannot be read unambiguously");
}

TEST(IfxRecordings, BadAndTruncatedFramesAreCountedPerReasonGarbageIsAClearError) {
  const std::string dir = test::fresh_test_dir();
  const Frames frames = pole_frames(6);
  Header h;
  std::string text = ifrt_text(h, frames, 0);
  // Frame 1: one value not a number; frame 3: a value above full scale; the last frame cut short.
  const auto nth_marker = [&](int k) {
    std::size_t at = 0;
    for (int i = 0; i <= k; ++i) at = text.find("# Frame_Number", at + 1);
    return text.find('\n', at) + 1;
  };
  text.replace(nth_marker(1), 4, "abc\n");
  text.insert(nth_marker(3), "1.5\n");
  text.resize(text.size() - 100);
  write_file(dir + "/bad.txt", text);
  const auto r = replay(dir + "/bad.txt", dir + "/out");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("3 frames (bad 3: "), std::string::npos) << r.out;
  for (const char* reason : {"1 not a number", "1 too many values", "1 truncated frame"}) {
    EXPECT_NE(r.out.find(reason), std::string::npos) << reason << ": " << r.out;
  }
  // IFRB: a value out of range in frame 2, the file cut inside frame 4.
  std::string bin = ifrb_bytes(h, frames, 0);
  const std::size_t frame_bytes = 4 + 16 * 64 * 4 * 4;
  const std::size_t header_bytes = 88;
  std::string big;
  put_f32(big, 3.0);
  bin.replace(header_bytes + 2 * frame_bytes + 40, 4, big);
  bin.resize(header_bytes + 4 * frame_bytes + 10);
  write_file(dir + "/bad.bin", bin);
  const auto b = replay(dir + "/bad.bin", dir + "/out_bin");
  ASSERT_EQ(b.rc, 0) << b.err;
  EXPECT_NE(b.out.find("3 frames (bad 2: 1 value out of range, 1 truncated frame)"), std::string::npos) << b.out;
  // Garbage after the magic, a header cut short: exit 2 with the reason, never a crash.
  write_file(dir + "/garbage.txt", "IFRT\n# Num_Rx_Antennas = two\n");
  auto g = replay(dir + "/garbage.txt", dir + "/g");
  EXPECT_EQ(g.rc, 2);
  EXPECT_NE(g.err.find("line 2: Num_Rx_Antennas = two: not a number"), std::string::npos) << g.err;
  write_file(dir + "/garbage.bin", std::string("IFRB\x3f\x80\x00\x00\x00\x00\x00\x4c\x00", 13));
  g = replay(dir + "/garbage.bin", dir + "/g");
  EXPECT_EQ(g.rc, 2);
  EXPECT_NE(g.err.find("the file ends inside the header"), std::string::npos) << g.err;
}

// radar.csv as the ODA data set's script writes it: a first line `time [ns]`,
// then per frame the time and rx1_re[L], rx1_im[L], rx2_re[L], rx2_im[L],
// each value = code / 4095 x 211.2 with every chirp's mean removed. The
// simulator's frames carry the board's TX-to-RX leakage (0.26 m): without
// the chirp means the leakage guard takes its scale from the fit of the near
// cells to the leakage's shape (dsp/range_stage.hpp, LeakageScale), so
// neither copy reports the leakage's remainder as an object.
TEST(IfxRecordings, OdaRadarCsvAsTheDataSetWroteItIsRecognisedAndAccepted) {
  const std::string dir = test::fresh_test_dir();
  const Frames frames = pole_frames();
  std::ostringstream o;
  o.precision(17);
  o << "time [ns]\n";
  for (std::size_t f = 0; f < frames.size(); ++f) {
    o << static_cast<double>(f) * 63.7e6;  // 15.7 frames per second
    for (std::size_t part = 0; part < 4; ++part)
      for (std::size_t c = 0; c < 16; ++c) {
        const std::uint16_t* chirp = frames[f].data() + c * 256 + part * 64;
        const double mean = std::accumulate(chirp, chirp + 64, 0.0) / 64.0;
        for (std::size_t n = 0; n < 64; ++n) o << "," << (chirp[n] - mean) / 4095.0 * 211.2;
      }
    o << "\n";
  }
  write_file(dir + "/radar.csv", o.str());
  ASSERT_TRUE(test::write_ifx_txt_file(dir + "/rec.txt", frames));
  const auto r = replay(dir + "/radar.csv", dir + "/oda");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("20 frames (bad 0), saturated 0, rejected by the detector 0;"), std::string::npos) << r.out;
  ASSERT_EQ(replay(dir + "/rec.txt", dir + "/plain").rc, 0);
  // The pole where the original codes put it: the same ranges to a fraction of a bin.
  const auto oda = test::csv_rows(dir + "/oda/detections.csv");
  const auto plain = test::csv_rows(dir + "/plain/detections.csv");
  ASSERT_GE(oda.size(), 18U);
  ASSERT_GE(plain.size(), 18U);
  EXPECT_NEAR(std::stod(oda[5][2]), std::stod(plain[5][2]), 0.02);
  EXPECT_NEAR(std::stod(oda[5][3]), std::stod(plain[5][3]), 1.0);
  // Nothing within 2 m but the leakage: no detection there in either copy.
  for (const auto* rows : {&oda, &plain}) {
    for (const auto& row : *rows) EXPECT_GT(std::stod(row[2]), 2.0) << (rows == &oda ? "oda" : "codes");
  }
}

// A 1 frame/s recording: detection and tracking run, the planner refuses
// steps that long, and replay says so.
TEST(IfxRecordings, AOneFramePerSecondRecordingSaysWhatRunsAndWhatDoesNot) {
  const std::string dir = test::fresh_test_dir();
  Header h;
  h.frame_period_s = 1.0;
  write_file(dir + "/slow.txt", ifrt_text(h, pole_frames(6), 0));
  const auto r = replay(dir + "/slow.txt", dir + "/out");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("5 of 6 frames came more than 0.2 s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("detection and tracking ran on every frame"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("gave no command"), std::string::npos) << r.out;
  EXPECT_GE(test::csv_rows(dir + "/out/detections.csv").size(), 5U);
  EXPECT_GE(test::csv_rows(dir + "/out/tracks.csv").size(), 5U);
  for (const auto& row : test::csv_rows(dir + "/out/commands.csv")) EXPECT_EQ(row[2], "none");
  // At 50 ms nothing of the kind is said.
  h.frame_period_s = 0.05;
  write_file(dir + "/fast.txt", ifrt_text(h, pole_frames(6), 0));
  const auto f = replay(dir + "/fast.txt", dir + "/fast");
  ASSERT_EQ(f.rc, 0);
  EXPECT_EQ(f.out.find("planner"), std::string::npos) << f.out;
}

TEST(IfxRecordings, AFramePeriodLongerThanTheTrackersLongestStepIsRefusedNamingBothKeys) {
  fw::config::FirmwareConfig config;
  fw::config::ConfigReport report;
  EXPECT_EQ(fw::config::load_config_text("frame_period_ms = 600\ntracker.max_dt_s = 0.5\n", config, report),
            fw::config::ConfigStatus::kRejected);
  ASSERT_GE(report.count, 1U);
  std::array<char, 512> line{};
  TextWriter w(line);
  fw::config::describe_error(report.errors[0], w);
  const std::string text(line.data());
  EXPECT_NE(text.find("frame_period_ms"), std::string::npos) << text;
  EXPECT_NE(text.find("tracker.max_dt_s"), std::string::npos) << text;
  EXPECT_EQ(fw::config::load_config_text("frame_period_ms = 500\ntracker.max_dt_s = 0.5\n", config, report),
            fw::config::ConfigStatus::kOk);
}

// ifx-frames: a status message, a payload that is not frame data, a frame in
// a layout the parser does not read and noise between messages are counted
// per reason in the summary, no longer dropped without a word.
TEST(IfxRecordings, IfxFramesMessagesThatAreNotReadAreCountedPerReason) {
  const std::string dir = test::fresh_test_dir();
  const Frames frames = pole_frames(4);
  ASSERT_TRUE(test::write_ifx_frames_file(dir + "/good.bin", hal::RadarConfig{}, frames, 3));
  std::string bytes = test::slurp(dir + "/good.bin");
  const std::size_t message = bytes.size() / frames.size();
  std::string unsupported = bytes.substr(message, message);
  unsupported[4 + 16] = 10;  // ADC resolution 10 bits
  const std::string status("\x5B\x03\x00\x00", 4);
  const std::string other("\x5A\x03\x02\x00\x07\x07\xDB\xE0", 8);
  bytes = bytes.substr(0, 2 * message) + status + other + "noise" + unsupported + bytes.substr(2 * message);
  write_file(dir + "/mixed.bin", bytes);
  const auto r = replay(dir + "/mixed.bin", dir + "/out", {"--format", "ifx-frames"});
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("4 frames"), std::string::npos) << r.out;
  for (const char* reason : {"2 not frame data", "1 unsupported layout", "5 bytes outside any message"}) {
    EXPECT_NE(r.out.find(reason), std::string::npos) << reason << ": " << r.out;
  }
  // The frame column: the messages' own frame numbers 0..3.
  const auto rows = test::csv_rows(dir + "/out/detections.csv");
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.back()[0], "3");
}

// sim writes health.csv and events.csv from the firmware's own records too.
TEST(IfxRecordings, SimWritesTheHealthCountersAndEvents) {
  const std::string dir = test::fresh_test_dir();
  ASSERT_TRUE(test::write_scenario_file(dir + "/s.json",
                                        {.start_x_m = -4.0, .pole_x_m = 0.0, .pole_y_m = 1.5, .duration_s = 1.5}));
  const auto r = test::run_tool(sim_main, {"radavoid", "sim", "--scenario", dir + "/s.json", "--out", dir + "/run"});
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto health = test::csv_rows(dir + "/run/health.csv");
  ASSERT_FALSE(health.empty());
  bool frames_counted = false;
  for (const auto& row : health) frames_counted |= row[3] == "frames" && std::stoul(row[4]) > 0;
  EXPECT_TRUE(frames_counted);
  const auto events = test::csv_rows(dir + "/run/events.csv");
  ASSERT_FALSE(events.empty());
  EXPECT_NE(test::slurp(dir + "/run/events.csv").find("MSP API"), std::string::npos);  // the FC handshake
}

}  // namespace
}  // namespace radavoid::tools
