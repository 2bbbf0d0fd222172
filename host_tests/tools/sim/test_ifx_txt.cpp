// The ifx-txt format: code / 4095 per line, frames back to back.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "sim/ifx_txt.hpp"
#include "sim_test_support.hpp"

namespace radavoid::sim::test {
namespace {

TEST(IfxTxt, SimulatedFramesRoundTripExactly) {
  Scene scene;
  scene.poles.push_back({3.0, 0.4, 0.25, 2.0, 1.0, 0.0, 0.0});
  const hal::RadarConfig radar{};
  IfSynthesizer synth;
  ASSERT_EQ(synth.configure(radar, SimParams{}, 11), SimStatus::kOk);
  std::vector<std::uint16_t> f1(hal::frame_code_count(radar));
  auto f2 = f1;
  FrameStats stats{};
  ASSERT_EQ(synth.synthesize(scene, vehicle_at_origin(), 0.0, f1, stats), SimStatus::kOk);
  ASSERT_EQ(synth.synthesize(scene, vehicle_at_origin(), 0.05, f2, stats), SimStatus::kOk);
  std::stringstream file;
  ASSERT_TRUE(write_ifx_txt_frame(file, f1));
  ASSERT_TRUE(write_ifx_txt_frame(file, f2));
  IfxTxtReader reader(file);
  std::vector<std::uint16_t> got(f1.size());
  ASSERT_EQ(reader.read_frame(got), IfxTxtStatus::kOk);
  EXPECT_EQ(got, f1);
  ASSERT_EQ(reader.read_frame(got), IfxTxtStatus::kOk);
  EXPECT_EQ(got, f2);
  EXPECT_EQ(reader.read_frame(got), IfxTxtStatus::kEndOfInput);
  EXPECT_EQ(reader.frames_read(), 2U);
}

TEST(IfxTxt, OneValuePerLineIsTheCodeOver4095) {
  const std::vector<std::uint16_t> codes = {0, 4095, 2048, 1};
  std::stringstream file;
  ASSERT_TRUE(write_ifx_txt_frame(file, codes));
  std::string line;
  for (const auto c : codes) {
    ASSERT_TRUE(std::getline(file, line));
    EXPECT_NEAR(std::stod(line), c / 4095.0, 1e-9);
  }
  EXPECT_FALSE(std::getline(file, line));
}

TEST(IfxTxt, WriterRefusesCodesAbove12Bits) {
  std::stringstream file;
  const std::vector<std::uint16_t> codes = {1, 4096};
  EXPECT_FALSE(write_ifx_txt_frame(file, codes));
  EXPECT_TRUE(file.str().empty());
}

IfxTxtStatus read_one(const std::string& text, std::size_t n, std::size_t* line = nullptr,
                      std::vector<std::uint16_t>* out = nullptr) {
  std::istringstream in(text);
  IfxTxtReader reader(in);
  std::vector<std::uint16_t> codes(n);
  const IfxTxtStatus s = reader.read_frame(codes);
  if (line != nullptr) *line = reader.line();
  if (out != nullptr) *out = codes;
  return s;
}

TEST(IfxTxt, ReaderReportsBadInputWithTheLine) {
  std::size_t line = 0;
  EXPECT_EQ(read_one("0.5\n0.25\n", 3), IfxTxtStatus::kTruncated);
  EXPECT_EQ(read_one("", 3), IfxTxtStatus::kEndOfInput);
  EXPECT_EQ(read_one("0.5\nabc\n0.1\n", 3, &line), IfxTxtStatus::kMalformed);
  EXPECT_EQ(line, 2U);
  EXPECT_EQ(read_one("0.5\n0.5x\n0.1\n", 3), IfxTxtStatus::kMalformed);
  EXPECT_EQ(read_one("0.5\n\n0.1\n", 3), IfxTxtStatus::kMalformed);
  EXPECT_EQ(read_one("nan\n0.1\n0.1\n", 3), IfxTxtStatus::kMalformed);
  EXPECT_EQ(read_one("0.1\n0.1\ninf\n", 3), IfxTxtStatus::kMalformed);
  EXPECT_EQ(read_one("0.1\n1.5\n0.1\n", 3, &line), IfxTxtStatus::kOutOfRange);
  EXPECT_EQ(line, 2U);
  EXPECT_EQ(read_one("-0.01\n0.1\n0.1\n", 3), IfxTxtStatus::kOutOfRange);
}

TEST(IfxTxt, ReaderAcceptsCrLfBlanksAndAnyDecimalForm) {
  std::vector<std::uint16_t> codes;
  ASSERT_EQ(read_one("0\r\n 1 \r\n5.0012210012e-01\n2.442e-4", 4, nullptr, &codes), IfxTxtStatus::kOk);
  EXPECT_EQ(codes, (std::vector<std::uint16_t>{0, 4095, 2048, 1}));
}

// The reader takes the input in 64 KiB blocks: lines that straddle a block's
// end, and a last line without its newline, read as any other.
TEST(IfxTxt, ReaderGivesTheSameCodesAcrossItsReadBlocks) {
  std::vector<std::uint16_t> frame(4096);
  std::stringstream file;
  std::vector<std::vector<std::uint16_t>> written;
  for (int f = 0; f < 12; ++f) {  // about 130 KiB per 10 frames: several blocks
    for (std::size_t i = 0; i < frame.size(); ++i) {
      frame[i] = static_cast<std::uint16_t>((i * 2654435761U + static_cast<std::size_t>(f) * 977U) % 4096U);
    }
    written.push_back(frame);
    ASSERT_TRUE(write_ifx_txt_frame(file, frame));
  }
  std::string text = file.str();
  ASSERT_GT(text.size(), 3U * 65536U);
  text.pop_back();  // no newline after the last value
  std::istringstream in(text);
  IfxTxtReader reader(in);
  std::vector<std::uint16_t> got(frame.size());
  for (const auto& w : written) {
    ASSERT_EQ(reader.read_frame(got), IfxTxtStatus::kOk);
    EXPECT_EQ(got, w);
  }
  EXPECT_EQ(reader.read_frame(got), IfxTxtStatus::kEndOfInput);
  EXPECT_EQ(reader.line(), 12U * 4096U);
}

}  // namespace
}  // namespace radavoid::sim::test
