// The stock firmware's frame-data messages: byte layout worked out by hand
// from docs/position2go.md, round trips, and a parser that survives noise.
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <vector>

#include "firmware/hostlink/ifx_frame_message.hpp"

namespace radavoid::fw::hostlink {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes encode(const std::vector<std::uint16_t>& codes, FrameGeometry g, std::uint32_t frame, std::uint8_t ep = 3) {
  Bytes out(frame_message_bytes(codes.size()));
  std::size_t n = 0;
  EXPECT_EQ(encode_frame_message(codes, g, frame, ep, out, n), MessageStatus::kOk);
  out.resize(n);
  return out;
}

std::vector<std::uint16_t> random_codes(std::size_t n, std::mt19937& rng) {
  std::uniform_int_distribution<int> code(0, 4095);
  std::vector<std::uint16_t> v(n);
  for (auto& c : v) c = static_cast<std::uint16_t>(code(rng));
  return v;
}

TEST(IfxFrameMessage, HeaderAndPackingByteExact) {
  const FrameGeometry g{8, 32};
  std::vector<std::uint16_t> codes(8 * 32 * 4, 0);
  codes[0] = 0x123;
  codes[1] = 0x456;
  codes[2] = 0xFFF;
  const Bytes m = encode(codes, g, 0x01020304U, 7);
  const std::size_t payload = 18 + 8 * 32 * 4 * 3 / 2;  // 1554
  ASSERT_EQ(m.size(), 4 + payload + 2);
  const Bytes head(m.begin(), m.begin() + 25);
  EXPECT_EQ(head, (Bytes{0x5A,
                         7,
                         payload & 0xFF,
                         payload >> 8,  // message start, endpoint, length
                         0x00,
                         0x04,
                         0x03,
                         0x02,
                         0x01,  // frame data, frame number
                         8,
                         0,
                         0,
                         0,
                         2,
                         32,
                         0,
                         0,
                         0,
                         0x03,
                         1,
                         12,
                         0,  // chirps, RX, samples, mask, format, bits, ilv
                         0x23,
                         0x61,
                         0x45}));  // 0x123, 0x456 packed LSB first
  EXPECT_EQ(m[25], 0xFF);          // 0xFFF low byte
  EXPECT_EQ(m[26], 0x0F);          // 0xFFF high nibble, next sample 0
  EXPECT_EQ(m[m.size() - 2], 0xDB);
  EXPECT_EQ(m[m.size() - 1], 0xE0);
}

TEST(IfxFrameMessage, RoundTripsThroughTheParserForSeveralGeometries) {
  std::mt19937 rng(8);
  auto parser = std::make_unique<FrameMessageParser>();
  for (const FrameGeometry g : {FrameGeometry{16, 64}, FrameGeometry{16, 128}, FrameGeometry{64, 64},
                                FrameGeometry{8, 32}, FrameGeometry{32, 256}}) {
    const auto codes = random_codes(static_cast<std::size_t>(g.chirps_per_frame) * g.samples_per_chirp * 4, rng);
    const Bytes m = encode(codes, g, 77);
    bool done = false;
    for (const auto b : m) {
      ASSERT_FALSE(done);
      done = parser->push(b);
    }
    ASSERT_TRUE(done);
    EXPECT_EQ(parser->last_geometry().chirps_per_frame, g.chirps_per_frame);
    EXPECT_EQ(parser->last_frame_number(), 77U);
    const auto got = parser->last_codes();
    ASSERT_EQ(got.size(), codes.size());
    EXPECT_TRUE(std::equal(got.begin(), got.end(), codes.begin()));
  }
}

TEST(IfxFrameMessage, EncoderRefusesWhatItCannotCarry) {
  std::vector<std::uint16_t> big(64 * 256 * 4, 0);  // 98 KB of samples > u16 length
  Bytes out(frame_message_bytes(big.size()));
  std::size_t n = 0;
  EXPECT_EQ(encode_frame_message(big, {64, 256}, 0, 0, out, n), MessageStatus::kTooLarge);
  std::vector<std::uint16_t> codes(16 * 64 * 4, 0);
  codes[5] = 4096;
  out.resize(frame_message_bytes(codes.size()));
  EXPECT_EQ(encode_frame_message(codes, {16, 64}, 0, 0, out, n), MessageStatus::kBadFrame);
  codes[5] = 0;
  EXPECT_EQ(encode_frame_message(codes, {16, 32}, 0, 0, out, n), MessageStatus::kBadFrame);  // wrong count
  EXPECT_EQ(encode_frame_message(codes, {12, 64}, 0, 0, out, n), MessageStatus::kBadFrame);  // not a power of two
  Bytes small(100);
  EXPECT_EQ(encode_frame_message(codes, {16, 64}, 0, 0, small, n), MessageStatus::kTooLarge);
}

TEST(IfxFrameMessage, ParserSkipsNoiseStatusOtherMessagesAndUnsupportedLayouts) {
  std::mt19937 rng(4);
  const FrameGeometry g{16, 64};
  const auto a = random_codes(16 * 64 * 4, rng);
  const auto b = random_codes(16 * 64 * 4, rng);
  Bytes stream = {0x01, 0x02, 0x03};                      // noise
  stream.insert(stream.end(), {0x5B, 0x00, 0x00, 0x00});  // a status message
  const Bytes fa = encode(a, g, 1);
  stream.insert(stream.end(), fa.begin(), fa.end());
  stream.insert(stream.end(), {0x5A, 0x01, 0x02, 0x00, 0x11, 0x22, 0xDB, 0xE0});  // a non-frame payload
  stream.insert(stream.end(), {0x5A, 0x00, 0x03, 0x00, 0x99, 0x99, 0x99, 0x77});  // bad trailer
  Bytes unsupported = encode(a, g, 2);
  unsupported[4 + 15] = 2;  // data format 2 (complex interleaved)
  stream.insert(stream.end(), unsupported.begin(), unsupported.end());
  const Bytes fb = encode(b, g, 3);
  stream.insert(stream.end(), fb.begin(), fb.end());

  auto parser = std::make_unique<FrameMessageParser>();
  std::vector<std::uint32_t> frames;
  for (const auto byte : stream) {
    if (parser->push(byte)) {
      frames.push_back(parser->last_frame_number());
      const auto& want = parser->last_frame_number() == 1 ? a : b;
      const auto got = parser->last_codes();
      EXPECT_TRUE(std::equal(got.begin(), got.end(), want.begin()));
    }
  }
  EXPECT_EQ(frames, (std::vector<std::uint32_t>{1, 3}));
  EXPECT_EQ(parser->stats().frames, 2U);
  EXPECT_EQ(parser->stats().other_messages, 2U);  // status + non-frame payload
  EXPECT_EQ(parser->stats().bad_trailer, 1U);
  EXPECT_EQ(parser->stats().unsupported, 1U);
  EXPECT_GE(parser->stats().skipped_bytes, 3U);
}

TEST(IfxFrameMessage, LengthThatDoesNotMatchTheGeometryIsRejected) {
  std::mt19937 rng(5);
  const auto a = random_codes(16 * 64 * 4, rng);
  Bytes m = encode(a, {16, 64}, 9);
  m[4 + 5] = 32;  // header says 32 chirps, the payload holds 16
  auto parser = std::make_unique<FrameMessageParser>();
  for (const auto byte : m) EXPECT_FALSE(parser->push(byte));
  EXPECT_EQ(parser->stats().bad_geometry, 1U);
}

TEST(IfxFrameMessage, RandomBytesNeverMakeAFrame) {
  std::mt19937 rng(6);
  std::uniform_int_distribution<int> byte(0, 255);
  auto parser = std::make_unique<FrameMessageParser>();
  for (int i = 0; i < 1 << 20; ++i) ASSERT_FALSE(parser->push(static_cast<std::uint8_t>(byte(rng))));
}

}  // namespace
}  // namespace radavoid::fw::hostlink
