// LogWriter (firmware/app/log_writer.hpp): the frame's records by their keys,
// all or nothing on a full port, the handshake's outcome once, the health
// period.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "firmware/app/application.hpp"
#include "firmware/app/log_writer.hpp"
#include "hal/emulated/emulated_serial_port.hpp"

namespace radavoid::fw {
namespace {

std::vector<log::DecodedRecord> decode(hal::emulated::EmulatedSerialPort& port) {
  std::vector<log::DecodedRecord> out;
  log::LogDecoder decoder;
  log::DecodedRecord r;
  for (std::uint8_t b : port.take_tx()) {
    if (decoder.push(b, r)) out.push_back(r);
  }
  return out;
}

struct LogRig {
  hal::emulated::EmulatedSerialPort port{4096, 16};
  config::AppConfig config{};
  AppHealth health;
  LogWriter log{&port, config, health};
  dsp::DetectionList detections{};
  tracking::TrackList tracks{};
  log::CommandRecord sent{};
  LogRig() {
    detections.count = 2;
    detections.items[0].range_m = 2.5F;
    detections.items[1].range_m = 4.0F;
  }
};

TEST(LogWriter, WritesTheFramesRecordsWhoseKeysAreOn) {
  LogRig r;
  r.log.frame(7, r.detections, r.tracks, r.sent);
  std::vector<log::DecodedRecord> records = decode(r.port);
  ASSERT_EQ(records.size(), 3U);
  EXPECT_EQ(records[0].header.type, log::RecordType::kDetections);
  EXPECT_EQ(records[0].detections.count, 2U);
  EXPECT_EQ(records[1].header.type, log::RecordType::kTracks);
  EXPECT_EQ(records[1].header.frame, 7U);
  EXPECT_EQ(records[2].header.type, log::RecordType::kCommand);
  EXPECT_EQ(r.health.log_records, 3U);
  r.config.log_detections = false;  // the configuration in force, as re-configured
  r.config.log_commands = false;
  r.log.frame(8, r.detections, r.tracks, r.sent);
  records = decode(r.port);
  ASSERT_EQ(records.size(), 1U);
  EXPECT_EQ(records[0].header.type, log::RecordType::kTracks);
  EXPECT_EQ(records[0].header.sequence, 3U);  // one sequence across the records
}

TEST(LogWriter, AFullPortDropsWholeRecords) {
  hal::emulated::EmulatedSerialPort small{64, 16};  // room for the tracks and command records only
  config::AppConfig config{};
  AppHealth health;
  LogWriter log{&small, config, health};
  dsp::DetectionList d{};
  d.count = 3;  // 16 + 1 + 3 x 20 + 16 bytes and more: more than the port holds
  log.frame(1, d, tracking::TrackList{}, log::CommandRecord{});
  EXPECT_EQ(health.log_dropped, 1U);
  EXPECT_EQ(health.log_records, 2U);
  const std::vector<log::DecodedRecord> records = decode(small);
  ASSERT_EQ(records.size(), 2U);  // no part of the dropped one
  EXPECT_EQ(records[0].header.type, log::RecordType::kTracks);
}

TEST(LogWriter, ReportsEachNewHandshakeOutcomeOnce) {
  LogRig r;
  msp::HandshakeInfo hs{};
  r.log.handshake(hs, 1, 1000);  // pending: nothing
  EXPECT_TRUE(decode(r.port).empty());
  hs.status = msp::HandshakeStatus::kNoReply;
  r.log.handshake(hs, 2, 2000);
  r.log.handshake(hs, 3, 3000);  // the same failure: once
  std::vector<log::DecodedRecord> records = decode(r.port);
  ASSERT_EQ(records.size(), 1U);
  EXPECT_EQ(records[0].header.type, log::RecordType::kEvent);
  EXPECT_EQ(records[0].event.severity, log::Severity::kError);
  EXPECT_EQ(std::string(records[0].event.text.data()), "FC handshake failed: no reply");
  hs.status = msp::HandshakeStatus::kOk;
  hs.completed = 1;
  hs.override_box_present = true;
  hs.variant_text = {'I', 'N', 'A', 'V', '\0'};
  hs.version.major = 7;
  hs.api.major = 2;
  hs.api.minor = 5;
  r.log.handshake(hs, 4, 4000);
  r.log.handshake(hs, 5, 5000);
  records = decode(r.port);
  ASSERT_EQ(records.size(), 1U);
  EXPECT_EQ(records[0].event.severity, log::Severity::kInfo);
  EXPECT_EQ(std::string(records[0].event.text.data()), "FC INAV 7.0.0, MSP API 2.5, override mode listed");
  EXPECT_EQ(records[0].header.frame, 4U);
  EXPECT_EQ(records[0].header.timestamp_us, 4000U);
  hs.completed = 2;  // found again after a loss: reported again
  r.log.handshake(hs, 6, 6000);
  EXPECT_EQ(decode(r.port).size(), 1U);
  EXPECT_EQ(r.health.events, 3U);
}

TEST(LogWriter, WithoutAPortCountsEventsAndWritesNothing) {
  config::AppConfig config{};
  AppHealth health;
  LogWriter log{nullptr, config, health};
  EXPECT_FALSE(log.enabled());
  log.event(log::Severity::kWarning, "configuration: defaults (no store)", 0, 0);
  log.frame(1, dsp::DetectionList{}, tracking::TrackList{}, log::CommandRecord{});
  EXPECT_EQ(health.events, 1U);
  EXPECT_EQ(health.log_records, 0U);
  EXPECT_EQ(health.log_dropped, 0U);
}

TEST(LogWriter, HealthIsDueOncePerPeriod) {
  LogRig r;
  r.config.log_health_period_ms = 200;
  r.log.start(1'000'000);
  EXPECT_FALSE(r.log.health_due(1'199'999));
  EXPECT_TRUE(r.log.health_due(1'200'000));
  EXPECT_FALSE(r.log.health_due(1'300'000));  // the period starts again when due
  EXPECT_TRUE(r.log.health_due(1'400'000));
  log::HealthRecord h;
  h.counters[h.count++] = {kHealthFrames, 42};
  r.log.health(h, 9, 1'400'000);
  const std::vector<log::DecodedRecord> records = decode(r.port);
  ASSERT_EQ(records.size(), 1U);
  EXPECT_EQ(records[0].header.type, log::RecordType::kHealth);
  ASSERT_EQ(records[0].health.count, 1U);
  EXPECT_EQ(records[0].health.counters[0].value, 42U);
}

}  // namespace
}  // namespace radavoid::fw
