// HostLink (firmware/app/host_link.hpp): the command channel on the log
// port, one command at a time, the replies and the recording mode.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "firmware/app/application.hpp"
#include "firmware/app/host_link.hpp"
#include "hal/emulated/emulated_serial_port.hpp"

namespace radavoid::fw {
namespace {

using hostlink::CommandStatus;

struct FakeHealth final : HealthText {
  void write_health_text(TextWriter& w) const noexcept override { w.text("frames=3"); }
};

struct HostRig {
  hal::emulated::EmulatedSerialPort port{8192, 4096};
  log::LogEncoder encoder;
  config::FirmwareConfig running{};
  FakeHealth health_text;
  AppHealth health;
  HostLink host{&port, true, encoder, running, health_text, health};

  void send(std::uint16_t id, std::string_view text) {
    std::array<std::uint8_t, hostlink::kMaxCommandFrameBytes + 8> frame{};
    const std::size_t n = hostlink::encode_command(id, text, frame);
    ASSERT_GT(n, 0U);
    ASSERT_EQ(port.inject_rx(std::span<const std::uint8_t>(frame.data(), n)), n);
  }
  std::vector<log::ReplyRecord> replies() {
    std::vector<log::ReplyRecord> out;
    log::LogDecoder decoder;
    log::DecodedRecord r;
    for (std::uint8_t b : port.take_tx()) {
      if (decoder.push(b, r) && r.header.type == log::RecordType::kReply) out.push_back(r.reply);
    }
    return out;
  }
};

TEST(HostLinkService, AnswersGetAtOnce) {
  HostRig r;
  r.send(5, "get cruise_speed_mps");
  EXPECT_EQ(r.host.service(1000, 0), HostRequest::kNone);
  const std::vector<log::ReplyRecord> replies = r.replies();
  ASSERT_EQ(replies.size(), 1U);
  EXPECT_EQ(replies[0].request_id, 5U);
  EXPECT_EQ(replies[0].status, static_cast<std::uint8_t>(CommandStatus::kOk));
  EXPECT_EQ(std::string(replies[0].text.data()).rfind("cruise_speed_mps = ", 0), 0U);
  EXPECT_EQ(r.health.host_commands, 1U);
}

TEST(HostLinkService, SetBecomesARequestThatWaitsForItsEnd) {
  HostRig r;
  r.send(9, "set cruise_speed_mps = 1.25");
  EXPECT_EQ(r.host.service(2000, 0), HostRequest::kApply);
  EXPECT_EQ(r.host.request(), HostRequest::kApply);
  EXPECT_EQ(r.host.request_us(), 2000U);
  EXPECT_EQ(r.host.requested_config().app.cruise_speed_mps, 1.25F);
  EXPECT_EQ(r.running.app.cruise_speed_mps, config::FirmwareConfig{}.app.cruise_speed_mps);  // not applied here
  EXPECT_TRUE(r.replies().empty());
  // The next command stays in the port while the request is in progress.
  r.send(10, "get cruise_speed_mps");
  EXPECT_EQ(r.host.service(3000, 0), HostRequest::kNone);
  EXPECT_TRUE(r.replies().empty());
  r.host.end_request(CommandStatus::kOk, "applied", 4000, 12);
  std::vector<log::ReplyRecord> replies = r.replies();
  ASSERT_EQ(replies.size(), 1U);
  EXPECT_EQ(replies[0].request_id, 9U);
  EXPECT_EQ(std::string(replies[0].text.data()), "applied");
  EXPECT_EQ(r.host.request(), HostRequest::kNone);
  EXPECT_EQ(r.host.service(5000, 0), HostRequest::kNone);  // now the waiting `get`
  replies = r.replies();
  ASSERT_EQ(replies.size(), 1U);
  EXPECT_EQ(replies[0].request_id, 10U);
}

TEST(HostLinkService, RefusalsAreAnsweredAtOnceAndMakeNoRequest) {
  HostRig r;
  r.send(1, "set cruise_speed_mps = 99");
  EXPECT_EQ(r.host.service(1000, 0), HostRequest::kNone);
  r.send(2, "fly");
  EXPECT_EQ(r.host.service(2000, 0), HostRequest::kNone);
  r.send(3, "record sideways");
  EXPECT_EQ(r.host.service(3000, 0), HostRequest::kNone);
  const std::vector<log::ReplyRecord> replies = r.replies();
  ASSERT_EQ(replies.size(), 3U);
  EXPECT_EQ(replies[0].status, static_cast<std::uint8_t>(CommandStatus::kRejected));
  EXPECT_EQ(replies[1].status, static_cast<std::uint8_t>(CommandStatus::kUnknownCommand));
  EXPECT_EQ(replies[2].status, static_cast<std::uint8_t>(CommandStatus::kBadArguments));
  EXPECT_EQ(r.host.request(), HostRequest::kNone);
}

TEST(HostLinkService, SaveNeedsAStore) {
  hal::emulated::EmulatedSerialPort port{4096, 1024};
  log::LogEncoder encoder;
  config::FirmwareConfig running{};
  FakeHealth text;
  AppHealth health;
  HostLink host{&port, false, encoder, running, text, health};
  std::array<std::uint8_t, 64> frame{};
  const std::size_t n = hostlink::encode_command(4, "save", frame);
  (void)port.inject_rx(std::span<const std::uint8_t>(frame.data(), n));
  EXPECT_EQ(host.service(1000, 0), HostRequest::kNone);
  HostRig with_store;
  with_store.send(4, "save");
  EXPECT_EQ(with_store.host.service(1000, 0), HostRequest::kSave);
}

TEST(HostLinkService, HealthRepliesWithTheApplicationsText) {
  HostRig r;
  r.send(7, "health");
  EXPECT_EQ(r.host.service(1000, 0), HostRequest::kNone);
  const std::vector<log::ReplyRecord> replies = r.replies();
  ASSERT_EQ(replies.size(), 1U);
  EXPECT_EQ(std::string(replies[0].text.data()), "frames=3");
}

TEST(HostLinkService, CountsBadFramesAndDropsAReplyThePortNeverTakes) {
  HostRig r;
  const std::uint8_t junk[] = {0x12, 0x34, 0x56, 0x00};
  (void)r.port.inject_rx(junk);
  EXPECT_EQ(r.host.service(1000, 0), HostRequest::kNone);
  EXPECT_EQ(r.health.host_bad_frames, 1U);
  r.port.set_tx_stalled(true);
  (void)r.port.take_tx();
  // Fill the port so that the reply finds no room.
  std::vector<std::uint8_t> fill(8192, 0xAA);
  while (r.port.write(std::span<const std::uint8_t>(fill.data(), 64)) == hal::SerialStatus::kOk) {
  }
  r.send(8, "health");
  EXPECT_EQ(r.host.service(2000, 0), HostRequest::kNone);
  for (std::uint32_t i = 1; i < kMaxReplyAttempts; ++i) (void)r.host.service(2000 + i, 0);
  EXPECT_EQ(r.health.host_replies_dropped, 0U);  // still waiting
  (void)r.host.service(3000, 0);
  EXPECT_EQ(r.health.host_replies_dropped, 1U);
}

TEST(HostLinkService, RecordsFramesOnlyWhenSwitchedOn) {
  HostRig r;
  std::vector<std::uint16_t> codes(16U * 64U * kNumAdcChannels, 2048);
  hal::RawFrame frame;
  frame.codes = codes;
  frame.chirps_per_frame = 16;
  frame.samples_per_chirp = 64;
  r.host.record(frame);
  EXPECT_EQ(r.health.frames_recorded, 0U);
  r.send(3, "record on");
  (void)r.host.service(1000, 0);
  EXPECT_TRUE(r.host.recording());
  (void)r.replies();
  r.host.record(frame);
  EXPECT_EQ(r.health.frames_recorded, 1U);
  EXPECT_GT(r.port.take_tx().size(), codes.size());  // the raw frame went out
}

}  // namespace
}  // namespace radavoid::fw
