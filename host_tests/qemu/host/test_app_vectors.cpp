// The comparison behind the host-versus-Cortex-M4F test must see every kind of
// difference it claims to check (every float bit for bit, every byte), and
// accept identical results.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "app_vectors.hpp"
#include "app_vectors_host.hpp"

namespace radavoid::test::app_vectors {
namespace {

void put_record(std::vector<std::uint8_t>& out, RecordKind kind, std::span<const std::uint8_t> payload) {
  struct Sink final : ByteSink {
    std::vector<std::uint8_t>& v;
    explicit Sink(std::vector<std::uint8_t>& b) : v(b) {}
    bool write(std::span<const std::uint8_t> b) noexcept override {
      v.insert(v.end(), b.begin(), b.end());
      return true;
    }
  } sink(out);
  ASSERT_TRUE(write_record(sink, kind, payload));
}

// A results file of one frame (two detections, one confirmed track, a
// command), one FC write, one log write and the health record.
struct Results {
  std::unique_ptr<fw::FrameResult> frame = std::make_unique<fw::FrameResult>();
  std::vector<std::uint8_t> fc = {0, 0, 0, 0, 0, 0, 0, 0, '$', 'M', '<', 0, 108, 108};
  std::vector<std::uint8_t> log = {0, 0, 0, 0, 0, 0, 0, 0, 0x05, 0x11, 0x22, 0x00};
  fw::AppHealth health{};
  Results() {
    fw::FrameResult& r = *frame;
    r.detections.count = 2;
    r.detections.items[0] = {3.0F, 0.1F, -0.8F, 25.0F, 4, 15};
    r.detections.items[1] = {6.5F, -0.3F, -0.7F, 18.0F, 9, 15};
    r.detections.frame_sequence = 7;
    r.detections.timestamp_us = 350'000;
    r.tracks.count = 1;
    r.tracks.items[0].id = 3;
    r.tracks.items[0].state = tracking::TrackState::kConfirmed;
    r.tracks.items[0].x_m = 2.9F;
    r.tracks.items[0].y_m = 0.3F;
    r.tracks.items[0].pos_cov_m2[0][0] = 0.01F;
    r.command.valid = true;
    r.command.avoiding = true;
    r.command.roll_us = 1620;
    r.command.vy_cmd_mps = -0.4F;
    health.frames = 8;
  }
  std::vector<std::uint8_t> bytes() const {
    std::vector<std::uint8_t> out = {0, 0, 0, 0};
    Writer m(out);
    m.u32(kResultsMagic);
    std::array<std::uint8_t, kMaxFrameResultBytes> buf{};
    Writer w(buf);
    encode_frame_result(*frame, w);
    put_record(out, RecordKind::kFrameResult, w.bytes());
    put_record(out, RecordKind::kFcTx, fc);
    put_record(out, RecordKind::kLogTx, log);
    Writer h(buf);
    encode_health(health, h);
    put_record(out, RecordKind::kHealth, h.bytes());
    return out;
  }
};

TEST(AppVectorsCompare, AFrameRecordDecodesToWhatWasEncoded) {
  Results a;
  std::array<std::uint8_t, kMaxFrameResultBytes> buf{};
  Writer w(buf);
  encode_frame_result(*a.frame, w);
  fw::FrameResult back;
  ASSERT_TRUE(decode_frame_result(w.bytes(), back));
  EXPECT_EQ(back.detections.count, 2U);
  EXPECT_EQ(back.detections.items[1].range_bin, 9U);
  EXPECT_EQ(back.tracks.items[0].x_m, 2.9F);
  EXPECT_EQ(back.command.roll_us, 1620U);
  EXPECT_FALSE(decode_frame_result(std::span<const std::uint8_t>(buf.data(), w.size() - 1), back));
}

TEST(AppVectorsCompare, IdenticalResultsAgree) {
  Results a;
  const CompareReport r = compare_results(a.bytes(), a.bytes());
  EXPECT_TRUE(r.equal);
  EXPECT_EQ(r.frames, 1U);
  EXPECT_EQ(r.detections, 2U);
  EXPECT_EQ(r.confirmed_track_frames, 1U);
}

TEST(AppVectorsCompare, ADetectionOneUlpApartIsAMismatch) {
  Results a;
  Results b;
  b.frame->detections.items[1].bearing_rad = std::nextafter(-0.3F, 0.0F);
  EXPECT_FALSE(compare_results(a.bytes(), b.bytes()).equal);
}

TEST(AppVectorsCompare, AnExtentFlagOrAMissingDetectionIsAMismatch) {
  Results a;
  a.frame->detections.items[1].extent = true;
  std::array<std::uint8_t, kMaxFrameResultBytes> buf{};
  Writer w(buf);
  encode_frame_result(*a.frame, w);
  fw::FrameResult back;
  ASSERT_TRUE(decode_frame_result(w.bytes(), back));
  EXPECT_FALSE(back.detections.items[0].extent);
  EXPECT_TRUE(back.detections.items[1].extent);
  const CompareReport same = compare_results(a.bytes(), a.bytes());
  EXPECT_TRUE(same.equal);
  EXPECT_EQ(same.extent_detections, 1U);
  Results peak;  // the same cell reported as a peak instead of an extent cell
  EXPECT_FALSE(compare_results(a.bytes(), peak.bytes()).equal);
  Results fewer = Results();
  fewer.frame->detections.items[1].extent = true;
  fewer.frame->detections.count = 1;  // one detection less
  EXPECT_FALSE(compare_results(a.bytes(), fewer.bytes()).equal);
  Results range = Results();
  range.frame->detections.items[1].extent = true;
  range.frame->detections.items[1].range_m = std::nextafter(6.5F, 7.0F);
  EXPECT_FALSE(compare_results(a.bytes(), range.bytes()).equal);
}

TEST(AppVectorsCompare, ATrackFloatOneUlpApartIsAMismatch) {
  Results a;
  Results b;
  b.frame->tracks.items[0].x_m = std::nextafter(2.9F, 3.0F);
  const CompareReport r = compare_results(a.bytes(), b.bytes());
  EXPECT_FALSE(r.equal);
  EXPECT_EQ(r.track_floats_not_bitwise, 1U);
  EXPECT_GT(r.max_track_diff, 0.0F);
}

TEST(AppVectorsCompare, ACommandFloatOneUlpApartIsAMismatch) {
  Results a;
  Results b;
  b.frame->command.vy_cmd_mps = std::nextafter(-0.4F, 0.0F);
  const CompareReport r = compare_results(a.bytes(), b.bytes());
  EXPECT_FALSE(r.equal);
  EXPECT_GT(r.max_command_diff, 0.0F);
}

TEST(AppVectorsCompare, NegativeZeroAgainstZeroIsAMismatch) {
  Results a;
  Results b;
  a.frame->tracks.items[0].vx_mps = 0.0F;
  b.frame->tracks.items[0].vx_mps = -0.0F;
  EXPECT_FALSE(compare_results(a.bytes(), b.bytes()).equal);
}

TEST(AppVectorsCompare, ADifferentTrackStateStickOrFcByteIsAMismatch) {
  Results a;
  Results state;
  state.frame->tracks.items[0].state = tracking::TrackState::kTentative;
  EXPECT_FALSE(compare_results(a.bytes(), state.bytes()).equal);
  Results stick;
  stick.frame->command.roll_us = 1621;
  EXPECT_FALSE(compare_results(a.bytes(), stick.bytes()).equal);
  Results fc;
  fc.fc.back() = 109;
  EXPECT_FALSE(compare_results(a.bytes(), fc.bytes()).equal);
}

TEST(AppVectorsCompare, ADifferentLogByteIsAMismatch) {
  Results a;
  Results b;
  b.log[9] = 0x12;
  const CompareReport r = compare_results(a.bytes(), b.bytes());
  EXPECT_FALSE(r.equal);
  EXPECT_FALSE(r.log_identical);
  EXPECT_TRUE(compare_results(a.bytes(), a.bytes()).log_identical);
}

TEST(AppVectorsCompare, AnUnfinishedRunIsAMismatch) {
  Results a;
  std::vector<std::uint8_t> cut = a.bytes();
  cut.resize(cut.size() - 8 - 44);  // without the health record
  EXPECT_FALSE(compare_results(a.bytes(), cut).equal);
  cut.resize(cut.size() - 3);  // and a truncated record
  EXPECT_FALSE(compare_results(a.bytes(), cut).equal);
}

TEST(AppVectorsHost, TheHostRunIsDeterministicAndSeesAPerturbedFrame) {
  GenerateOptions o;
  o.frames = 24;
  std::vector<std::uint8_t> stimulus;
  std::string error;
  ASSERT_TRUE(generate_stimulus(o, stimulus, error)) << error;
  std::vector<std::uint8_t> first;
  std::vector<std::uint8_t> second;
  ASSERT_TRUE(run_on_host(stimulus, first, error)) << error;
  ASSERT_TRUE(run_on_host(stimulus, second, error)) << error;
  const CompareReport same = compare_results(first, second);
  EXPECT_TRUE(same.equal);
  EXPECT_EQ(same.frames, 24U);
  EXPECT_GT(same.detections, 0U);
  EXPECT_EQ(same.saturated_frames, 1U);  // frame 12: flat tops at 14 and 4050
  std::vector<std::uint8_t> perturbed;
  ASSERT_TRUE(perturb_frame(stimulus, 10, perturbed, error)) << error;
  std::vector<std::uint8_t> third;
  ASSERT_TRUE(run_on_host(perturbed, third, error)) << error;
  EXPECT_FALSE(compare_results(first, third).equal);
}

// The row scan's stimulus (as qemu_app_row_matches_host makes it): the
// configuration in the stimulus says row with its keys, the saturated frame
// is there, and the wall gives extent cells (so the M4F run compares them).
TEST(AppVectorsHost, TheRowScanStimulusHasExtentCellsAndASaturatedFrame) {
  GenerateOptions o;
  o.frames = 24;
  o.cfar_kind = dsp::CfarKind::kDopplerRow;
  std::vector<std::uint8_t> stimulus;
  std::string error;
  ASSERT_TRUE(generate_stimulus(o, stimulus, error)) << error;
  Reader h(stimulus);
  ASSERT_EQ(h.u32(), kStimulusMagic);
  const std::uint32_t text_bytes = h.u32();
  ASSERT_LE(8U + text_bytes, stimulus.size());
  const std::string text(reinterpret_cast<const char*>(stimulus.data()) + 8, text_bytes);
  EXPECT_NE(text.find("cfar_kind = row"), std::string::npos);
  EXPECT_NE(text.find("tracker.birth_min_snr_db = 20"), std::string::npos);
  EXPECT_NE(text.find("world.occupancy_min_snr_db = 20"), std::string::npos);
  std::vector<std::uint8_t> first;
  std::vector<std::uint8_t> second;
  ASSERT_TRUE(run_on_host(stimulus, first, error)) << error;
  ASSERT_TRUE(run_on_host(stimulus, second, error)) << error;
  const CompareReport same = compare_results(first, second);
  EXPECT_TRUE(same.equal);
  EXPECT_EQ(same.frames, 24U);
  EXPECT_EQ(same.saturated_frames, 1U);
  EXPECT_GT(same.extent_detections, 0U);
}

}  // namespace
}  // namespace radavoid::test::app_vectors
