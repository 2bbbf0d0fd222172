// The host link's command frames and the raw-frame records: exact layouts,
// checked against the firmware's own COBS, CRC-16 and frame-message encoder
// (independent, already tested implementations).
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "firmware/hostlink/frame_record.hpp"
#include "firmware/hostlink/host_command.hpp"
#include "firmware/hostlink/ifx_frame_message.hpp"
#include "firmware/log/cobs.hpp"
#include "firmware/log/crc16.hpp"
#include "hal/emulated/emulated_serial_port.hpp"

namespace radavoid::fw::hostlink {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes encode(std::uint16_t id, std::string_view text) {
  Bytes out(kMaxCommandFrameBytes);
  const std::size_t n = encode_command(id, text, out);
  out.resize(n);
  return out;
}

bool feed(CommandDecoder& d, const Bytes& bytes) {
  bool done = false;
  for (const std::uint8_t b : bytes) done = d.push(b) || done;
  return done;
}

TEST(HostCommand, FrameIsCobsOfVersionTypeIdTextAndCrc) {
  const Bytes frame = encode(0x1234, "get chirps_per_frame");
  ASSERT_FALSE(frame.empty());
  EXPECT_EQ(frame.back(), 0x00);
  // Decode with the log stream's COBS, check the layout byte by byte.
  Bytes payload(frame.size());
  const std::ptrdiff_t m = log::cobs_decode(std::span(frame.data(), frame.size() - 1U), payload);
  ASSERT_EQ(m, static_cast<std::ptrdiff_t>(4 + 20 + 2));
  payload.resize(static_cast<std::size_t>(m));
  EXPECT_EQ(payload[0], 1);
  EXPECT_EQ(payload[1], 0x80);
  EXPECT_EQ(payload[2], 0x34);  // request id, little-endian
  EXPECT_EQ(payload[3], 0x12);
  EXPECT_EQ(std::string(payload.begin() + 4, payload.end() - 2), "get chirps_per_frame");
  const std::uint16_t crc = log::crc16_ccitt_false(std::span(payload.data(), payload.size() - 2U));
  EXPECT_EQ(payload[payload.size() - 2], crc & 0xFF);
  EXPECT_EQ(payload[payload.size() - 1], crc >> 8);
}

TEST(HostCommand, DecoderReturnsTheIdAndText) {
  CommandDecoder d;
  ASSERT_TRUE(feed(d, encode(7, "set pga_gain_code = 4")));
  EXPECT_EQ(d.request_id(), 7);
  EXPECT_EQ(d.text(), "set pga_gain_code = 4");
  EXPECT_EQ(d.stats().commands, 1U);
}

TEST(HostCommand, CorruptedFrameIsCountedAndIgnoredThenTheNextIsDecoded) {
  CommandDecoder d;
  Bytes bad = encode(1, "health");
  bad[3] ^= 0x40U;  // one bit: the CRC must catch it
  EXPECT_FALSE(feed(d, bad));
  EXPECT_EQ(d.stats().bad_frames, 1U);
  EXPECT_TRUE(feed(d, encode(2, "health")));
  EXPECT_EQ(d.request_id(), 2);
}

TEST(HostCommand, LogRecordOnTheCommandDirectionIsNotACommand) {
  // A log event frame (type 5) with a valid CRC: right framing, wrong type.
  log::LogEncoder enc;
  std::array<std::uint8_t, log::kMaxFrameBytes> buf{};
  const std::size_t n = enc.event(0, 0, log::Severity::kInfo, "get x", buf);
  CommandDecoder d;
  EXPECT_FALSE(feed(d, Bytes(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n))));
  EXPECT_EQ(d.stats().bad_frames, 1U);
  EXPECT_EQ(d.stats().commands, 0U);
}

TEST(HostCommand, OverlongInputIsCountedOnceAndTheDecoderRecovers) {
  CommandDecoder d;
  EXPECT_FALSE(feed(d, Bytes(kMaxCommandFrameBytes + 50, 0x41)));
  EXPECT_FALSE(d.push(0x00));
  EXPECT_EQ(d.stats().overlong, 1U);
  EXPECT_TRUE(feed(d, encode(3, "save")));
  EXPECT_EQ(d.text(), "save");
}

TEST(HostCommand, TextLongerThanTheCapacityIsNotEncoded) {
  Bytes out(kMaxCommandFrameBytes);
  EXPECT_EQ(encode_command(1, std::string(kMaxHostCommandChars + 1, 'x'), out), 0U);
  EXPECT_GT(encode_command(1, std::string(kMaxHostCommandChars, 'x'), out), 0U);
}

TEST(HostCommand, SplitTrimsTheVerbAndTheRest) {
  const CommandWords w = split_command("  set   cfar_pfa = 1e-5 \r\n");
  EXPECT_EQ(w.verb, "set");
  EXPECT_EQ(w.rest, "cfar_pfa = 1e-5");
  EXPECT_EQ(split_command("save").rest, "");
}

// --- raw-frame records ----------------------------------------------------------

std::vector<std::uint16_t> random_codes(std::size_t n, std::uint32_t seed, std::uint16_t lo = 0,
                                        std::uint16_t hi = 4095) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> d(lo, hi);
  std::vector<std::uint16_t> codes(n);
  for (auto& c : codes) c = static_cast<std::uint16_t>(d(rng));
  return codes;
}

/// The expected wire bytes, built from the independent block encoders.
Bytes expected_record(const std::vector<std::uint16_t>& codes, std::uint16_t chirps, std::uint16_t samples,
                      std::uint32_t frame_no, std::uint64_t t_us, std::uint16_t seq) {
  Bytes message(frame_message_bytes(codes.size()));
  std::size_t n = 0;
  EXPECT_EQ(encode_frame_message(codes, {chirps, samples}, frame_no, kRecordEndpoint, message, n), MessageStatus::kOk);
  message.resize(n);
  Bytes payload = {1, 6, static_cast<std::uint8_t>(seq & 0xFF), static_cast<std::uint8_t>(seq >> 8)};
  for (int i = 0; i < 4; ++i) payload.push_back(static_cast<std::uint8_t>(frame_no >> (8 * i)));
  for (int i = 0; i < 8; ++i) payload.push_back(static_cast<std::uint8_t>(t_us >> (8 * i)));
  payload.insert(payload.end(), message.begin(), message.end());
  const std::uint16_t crc = log::crc16_ccitt_false(payload);
  payload.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  payload.push_back(static_cast<std::uint8_t>(crc >> 8));
  Bytes wire(log::cobs_max_encoded_size(payload.size()) + 1);
  const std::size_t m = log::cobs_encode(payload, wire);
  EXPECT_GT(m, 0U);
  wire.resize(m);
  wire.push_back(0x00);
  return wire;
}

Bytes send(const std::vector<std::uint16_t>& codes, std::uint16_t chirps, std::uint16_t samples, std::uint32_t frame_no,
           std::uint64_t t_us, std::uint16_t seq, RecordStatus& status, std::size_t port_bytes = 64 * 1024) {
  hal::emulated::EmulatedSerialPort port(port_bytes, 16);
  hal::RawFrame f{codes, chirps, samples, frame_no, t_us};
  status = send_frame_record(port, f, seq);
  return port.take_tx();
}

TEST(FrameRecord, StreamedRecordIsByteForByteTheBlockEncodersOutput) {
  const auto codes = random_codes(16 * 64 * 4, 11);
  RecordStatus st{};
  const Bytes got = send(codes, 16, 64, 0x01020304U, 0x1122334455667788ULL, 0xBEEF, st);
  ASSERT_EQ(st, RecordStatus::kOk);
  EXPECT_EQ(got, expected_record(codes, 16, 64, 0x01020304U, 0x1122334455667788ULL, 0xBEEF));
  EXPECT_LE(got.size(), frame_record_max_bytes(codes.size()));
}

TEST(FrameRecord, LongRunsWithoutZeroBytesSplitIntoCobsBlocksLikeTheBlockEncoder) {
  // Codes 0x111 pack into 0x11 bytes only: every block is a full 254-byte run.
  for (const std::uint16_t code : {std::uint16_t{0x111}, std::uint16_t{0xFFF}, std::uint16_t{0}}) {
    const std::vector<std::uint16_t> codes(8 * 32 * 4, code);
    RecordStatus st{};
    const Bytes got = send(codes, 8, 32, 5, 9, 1, st);
    ASSERT_EQ(st, RecordStatus::kOk);
    EXPECT_EQ(got, expected_record(codes, 8, 32, 5, 9, 1)) << "code " << code;
  }
}

TEST(FrameRecord, FrameThatDoesNotFitThePortsFreeSpaceIsNotSentAtAll) {
  const auto codes = random_codes(16 * 64 * 4, 3);
  RecordStatus st{};
  const Bytes got = send(codes, 16, 64, 1, 1, 1, st, frame_record_max_bytes(codes.size()) - 1);
  EXPECT_EQ(st, RecordStatus::kNoRoom);
  EXPECT_TRUE(got.empty());
}

TEST(FrameRecord, BadFramesAreRefusedBeforeAnyByteIsSent) {
  auto codes = random_codes(16 * 64 * 4, 4);
  codes[3000] = 4096;  // not a 12-bit code
  RecordStatus st{};
  EXPECT_TRUE(send(codes, 16, 64, 1, 1, 1, st).empty());
  EXPECT_EQ(st, RecordStatus::kBadFrame);
  EXPECT_TRUE(send(random_codes(100, 1), 16, 64, 1, 1, 1, st).empty());  // count does not match
  EXPECT_EQ(st, RecordStatus::kBadFrame);
  EXPECT_TRUE(send(random_codes(std::size_t{128} * 256 * 4, 1), 128, 256, 1, 1, 1, st).empty());
  EXPECT_EQ(st, RecordStatus::kTooLarge);
}

TEST(FrameRecord, TheStockMessageParserReadsTheRecordedCodesBack) {
  const auto codes = random_codes(32 * 128 * 4, 8);
  RecordStatus st{};
  const Bytes got = send(codes, 32, 128, 77, 5, 0, st);
  ASSERT_EQ(st, RecordStatus::kOk);
  Bytes payload(got.size());
  const std::ptrdiff_t m = log::cobs_decode(std::span(got.data(), got.size() - 1U), payload);
  ASSERT_GT(m, 18);
  auto parser = std::make_unique<FrameMessageParser>();
  int frames = 0;
  for (std::size_t i = 16; i + 2 < static_cast<std::size_t>(m); ++i) frames += parser->push(payload[i]) ? 1 : 0;
  ASSERT_EQ(frames, 1);
  EXPECT_EQ(parser->last_frame_number(), 77U);
  EXPECT_EQ(parser->last_geometry().chirps_per_frame, 32);
  EXPECT_EQ(parser->last_geometry().samples_per_chirp, 128);
  const auto back = parser->last_codes();
  EXPECT_TRUE(std::equal(back.begin(), back.end(), codes.begin(), codes.end()));
}

}  // namespace
}  // namespace radavoid::fw::hostlink
