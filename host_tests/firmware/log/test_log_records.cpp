// The log stream: every record type survives encode -> wire -> decode, and a
// corrupted stream keeps its good frames, counts its bad ones, and never
// yields a wrong record.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "common/byte_io.hpp"
#include "firmware/log/crc16.hpp"
#include "firmware/log/log_records.hpp"

namespace radavoid::fw::log {
namespace {

using Bytes = std::vector<std::uint8_t>;

dsp::DetectionList full_detections() {
  dsp::DetectionList list;
  list.count = kMaxDetections;
  for (std::size_t i = 0; i < kMaxDetections; ++i) {
    list.items[i] = {0.5F + static_cast<float>(i),  -1.2F + 0.07F * static_cast<float>(i),  -6.1F, 33.5F,
                     static_cast<std::uint16_t>(i), static_cast<std::uint16_t>(15 - i % 16)};
  }
  list.frame_sequence = 0xDEADBEEFU;
  list.timestamp_us = 123'456'789'012ULL;
  list.stats = {-71.25F, 17U, 3U, 2U};
  return list;
}

tracking::TrackList full_tracks() {
  tracking::TrackList list;
  list.count = kMaxTracks;
  for (std::size_t i = 0; i < kMaxTracks; ++i) {
    tracking::Track& t = list.items[i];
    t.id = static_cast<std::uint16_t>(1000 + i);
    t.state = i % 2 ? tracking::TrackState::kConfirmed : tracking::TrackState::kTentative;
    t.x_m = 3.0F + static_cast<float>(i);
    t.y_m = -0.5F;
    t.vx_mps = -0.8F;
    t.vy_mps = 0.1F;
    t.vx_abs_mps = 0.0F;
    t.vy_abs_mps = 1.0F;
    t.pos_cov_m2[0][0] = 0.04F;
    t.pos_cov_m2[0][1] = t.pos_cov_m2[1][0] = 0.001F;
    t.pos_cov_m2[1][1] = 0.09F;
  }
  list.timestamp_us = 42;
  return list;
}

Bytes frame_of(std::size_t n, const std::array<std::uint8_t, kMaxFrameBytes>& buf) {
  EXPECT_GT(n, 0U);
  return Bytes(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
}

std::vector<DecodedRecord> decode_all(const Bytes& stream, LogDecoder& decoder) {
  std::vector<DecodedRecord> out;
  auto rec = std::make_unique<DecodedRecord>();
  for (const auto b : stream) {
    if (decoder.push(b, *rec)) out.push_back(*rec);
  }
  return out;
}

TEST(LogRecords, LargestFramesFitTheDeclaredBound) {
  LogEncoder enc;
  std::array<std::uint8_t, kMaxFrameBytes> buf{};
  EXPECT_GT(enc.detections(full_detections(), buf), 0U);
  EXPECT_GT(enc.tracks(7, full_tracks(), buf), 0U);
  std::array<std::uint8_t, 64> small{};
  EXPECT_EQ(enc.detections(full_detections(), small), 0U);  // refused, not cut
}

TEST(LogRecords, EveryRecordTypeRoundTrips) {
  LogEncoder enc;
  std::array<std::uint8_t, kMaxFrameBytes> buf{};
  Bytes stream;
  auto append = [&](std::size_t n) {
    const Bytes f = frame_of(n, buf);
    stream.insert(stream.end(), f.begin(), f.end());
  };
  const auto det = full_detections();
  const auto trk = full_tracks();
  append(enc.detections(det, buf));
  append(enc.tracks(9, trk, buf));
  CommandRecord cmd;
  cmd.command.valid = true;
  cmd.command.avoiding = true;
  cmd.command.mode = avoidance::CommandMode::kAttitude;
  cmd.command.vx_cmd_mps = 0.5F;
  cmd.command.vy_cmd_mps = -0.25F;
  cmd.command.yaw_rate_cmd_dps = 0.0F;
  cmd.command.timestamp_us = 777;
  cmd.rc_count = 8;
  for (std::size_t i = 0; i < 8; ++i) cmd.rc_us[i] = static_cast<std::uint16_t>(1100 + 100 * i);
  append(enc.command(10, cmd, buf));
  HealthRecord health;
  health.count = 3;
  health.counters[0] = {1, 5};
  health.counters[1] = {2, 0xFFFFFFFFU};
  health.counters[2] = {31, 0};
  append(enc.health(11, 888, health, buf));
  append(enc.event(12, 999, Severity::kWarning, "FC: INAV API 2.5, override box 50", buf));

  LogDecoder dec;
  const auto recs = decode_all(stream, dec);
  ASSERT_EQ(recs.size(), 5U);
  EXPECT_EQ(dec.stats().records, 5U);
  EXPECT_EQ(dec.stats().sequence_gaps, 0U);

  ASSERT_EQ(recs[0].header.type, RecordType::kDetections);
  EXPECT_EQ(recs[0].header.frame, 0xDEADBEEFU);
  EXPECT_EQ(recs[0].header.timestamp_us, 123'456'789'012ULL);
  ASSERT_EQ(recs[0].detections.count, kMaxDetections);
  for (std::size_t i = 0; i < kMaxDetections; ++i) {
    EXPECT_EQ(recs[0].detections.items[i].range_m, det.items[i].range_m);
    EXPECT_EQ(recs[0].detections.items[i].bearing_rad, det.items[i].bearing_rad);
    EXPECT_EQ(recs[0].detections.items[i].doppler_bin, det.items[i].doppler_bin);
  }
  EXPECT_EQ(recs[0].detections.stats.clipped_samples, 17U);
  EXPECT_EQ(recs[0].detections.stats.noise_floor_db, -71.25F);

  ASSERT_EQ(recs[1].header.type, RecordType::kTracks);
  ASSERT_EQ(recs[1].tracks.count, kMaxTracks);
  EXPECT_EQ(recs[1].tracks.items[15].id, 1015U);
  EXPECT_EQ(recs[1].tracks.items[15].state, tracking::TrackState::kConfirmed);
  EXPECT_EQ(recs[1].tracks.items[3].pos_cov_m2[1][0], 0.001F);

  ASSERT_EQ(recs[2].header.type, RecordType::kCommand);
  EXPECT_TRUE(recs[2].command.command.valid);
  EXPECT_TRUE(recs[2].command.command.avoiding);
  EXPECT_EQ(recs[2].command.command.mode, avoidance::CommandMode::kAttitude);
  EXPECT_EQ(recs[2].command.rc_count, 8U);
  EXPECT_EQ(recs[2].command.rc_us[7], 1800U);

  ASSERT_EQ(recs[3].header.type, RecordType::kHealth);
  EXPECT_EQ(recs[3].health.counters[1].value, 0xFFFFFFFFU);

  ASSERT_EQ(recs[4].header.type, RecordType::kEvent);
  EXPECT_EQ(std::string_view(recs[4].event.text.data()), "FC: INAV API 2.5, override box 50");
  EXPECT_EQ(recs[4].event.severity, Severity::kWarning);
}

TEST(LogRecords, CorruptedStreamKeepsGoodFramesAndCountsBadOnes) {
  LogEncoder enc;
  std::array<std::uint8_t, kMaxFrameBytes> buf{};
  std::vector<Bytes> frames;
  for (int i = 0; i < 200; ++i) {
    HealthRecord h;
    h.count = 1;
    h.counters[0] = {1, static_cast<std::uint32_t>(i)};
    frames.push_back(frame_of(enc.health(static_cast<std::uint32_t>(i), 0, h, buf), buf));
  }
  std::mt19937 rng(99);
  Bytes stream = {0x13, 0x37, 0x00};  // joined mid-frame: garbage, then a delimiter
  std::vector<std::uint32_t> intact;
  int flipped = 0;
  int truncated = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    Bytes f = frames[i];
    if (i % 10 == 3) {  // one bit flipped somewhere before the delimiter
      std::uniform_int_distribution<std::size_t> at(0, f.size() - 2);
      std::size_t k = at(rng);
      f[k] ^= 0x10U;
      if (f[k] == 0) f[k] = 0x55;  // keep it one frame
      ++flipped;
    } else if (i % 10 == 7) {  // cut short: its tail is lost, the delimiter survives
      f.erase(f.begin() + 3, f.end() - 1);
      ++truncated;
    } else {
      intact.push_back(static_cast<std::uint32_t>(i));
    }
    stream.insert(stream.end(), f.begin(), f.end());
  }
  LogDecoder dec;
  const auto recs = decode_all(stream, dec);
  ASSERT_EQ(recs.size(), intact.size());
  for (std::size_t i = 0; i < recs.size(); ++i) {
    EXPECT_EQ(recs[i].header.frame, intact[i]);
    EXPECT_EQ(recs[i].health.counters[0].value, intact[i]);
  }
  const auto& s = dec.stats();
  EXPECT_EQ(s.crc_errors + s.cobs_errors + s.malformed, static_cast<std::uint32_t>(flipped + truncated + 1));
  EXPECT_EQ(s.sequence_gaps, static_cast<std::uint32_t>(flipped + truncated));
}

TEST(LogRecords, RightCrcButWrongLengthIsMalformed) {
  // A payload framed correctly but one byte short of its declared health counter.
  Bytes payload;
  std::array<std::uint8_t, 64> p{};
  ByteWriter w(p);
  w.u8(kLogVersion).u8(4).u16(0).u32(0).u64(0).u8(1).u8(1).u16(0);  // counter value cut to 2 bytes
  payload.assign(w.written().begin(), w.written().end());
  const std::uint16_t crc = crc16_ccitt_false(payload);
  payload.push_back(static_cast<std::uint8_t>(crc));
  payload.push_back(static_cast<std::uint8_t>(crc >> 8));
  Bytes wire(cobs_max_encoded_size(payload.size()) + 1);
  const std::size_t n = cobs_encode(payload, wire);
  wire.resize(n);
  wire.push_back(0);
  LogDecoder dec;
  EXPECT_TRUE(decode_all(wire, dec).empty());
  EXPECT_EQ(dec.stats().malformed, 1U);
}

TEST(LogRecords, RandomBytesNeverDecodeToARecord) {
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> byte(0, 255);
  Bytes noise(1 << 20);
  for (auto& b : noise) b = static_cast<std::uint8_t>(byte(rng));
  LogDecoder dec;
  EXPECT_TRUE(decode_all(noise, dec).empty());
  EXPECT_EQ(dec.stats().bytes, noise.size());
  EXPECT_GT(dec.stats().crc_errors + dec.stats().cobs_errors + dec.stats().malformed, 1000U);
}

TEST(LogRecords, OverlongFrameIsCountedAndTheNextOneDecodes) {
  Bytes stream(kMaxFrameBytes + 50, 0x41);
  stream.push_back(0);
  LogEncoder enc;
  std::array<std::uint8_t, kMaxFrameBytes> buf{};
  const Bytes good = frame_of(enc.event(1, 2, Severity::kInfo, "ok", buf), buf);
  stream.insert(stream.end(), good.begin(), good.end());
  LogDecoder dec;
  const auto recs = decode_all(stream, dec);
  EXPECT_EQ(dec.stats().overlong_frames, 1U);
  ASSERT_EQ(recs.size(), 1U);
  EXPECT_EQ(std::string_view(recs[0].event.text.data()), "ok");
}

TEST(LogRecords, NonFiniteValuesAreRejectedByTheDecoder) {
  dsp::DetectionList list;
  list.count = 1;
  list.items[0].range_m = std::numeric_limits<float>::quiet_NaN();
  LogEncoder enc;
  std::array<std::uint8_t, kMaxFrameBytes> buf{};
  const Bytes f = frame_of(enc.detections(list, buf), buf);
  LogDecoder dec;
  EXPECT_TRUE(decode_all(f, dec).empty());
  EXPECT_EQ(dec.stats().malformed, 1U);
}

}  // namespace
}  // namespace radavoid::fw::log
