// MSP codec: encoders byte-exact against frames worked out by hand, the
// CRC-8/DVB-S2 check value, the replies observed on real Betaflight and iNav
// (docs/msp.md), and a parser that survives garbage, truncation, oversize and
// corruption.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "firmware/msp/codec.hpp"
#include "firmware/msp/messages.hpp"

namespace radavoid::fw::msp {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes encode(Version v, std::uint16_t cmd, const Bytes& payload, std::uint8_t flags = 0) {
  Bytes out(kMaxMspTxFrame + 300, 0xEE);
  const EncodeResult r = encode_request(v, cmd, payload, out, flags);
  EXPECT_EQ(r.status, EncodeStatus::kOk);
  out.resize(r.size);
  return out;
}

// Feeds all bytes; returns the events other than kNone.
std::vector<ParseEvent> feed(Parser& p, const Bytes& bytes, std::vector<Frame>* frames = nullptr,
                             std::vector<Bytes>* payloads = nullptr) {
  std::vector<ParseEvent> events;
  for (const std::uint8_t b : bytes) {
    const ParseEvent e = p.feed(b);
    if (e == ParseEvent::kNone) continue;
    events.push_back(e);
    if ((e == ParseEvent::kFrame || e == ParseEvent::kErrorReply) && frames != nullptr) {
      frames->push_back(p.frame());
      if (payloads != nullptr) payloads->emplace_back(p.frame().payload.begin(), p.frame().payload.end());
    }
  }
  return events;
}

Bytes cat(std::initializer_list<Bytes> parts) {
  Bytes r;
  for (const auto& p : parts) r.insert(r.end(), p.begin(), p.end());
  return r;
}

const Bytes kV1Ack = {0x24, 0x4d, 0x3e, 0x00, 0xc8, 0xc8};                    // observed, docs/msp.md
const Bytes kV2Ack = {0x24, 0x58, 0x3e, 0x00, 0xc8, 0x00, 0x00, 0x00, 0xcb};  // observed, docs/msp.md

TEST(Crc8DvbS2, CheckValueOf123456789Is0xBC) {
  const std::string s = "123456789";
  const Bytes b(s.begin(), s.end());
  EXPECT_EQ(crc8_dvb_s2(b), 0xBC);
}

TEST(MspEncode, V1RequestWithoutPayload) {
  // '$' 'M' '<' size 0, cmd 1, xor = 0 ^ 1 = 1.
  EXPECT_EQ(encode(Version::kV1, kMspApiVersion, {}), (Bytes{0x24, 0x4d, 0x3c, 0x00, 0x01, 0x01}));
}

TEST(MspEncode, V1SetRawRcFourChannels) {
  // 1500 = 0x05dc, 1600 = 0x0640, 1000 = 0x03e8, 1400 = 0x0578; size 8, cmd 0xc8.
  // xor: 08^c8 = c0, ^dc = 1c, ^05 = 19, ^40 = 59, ^06 = 5f, ^e8 = b7, ^03 = b4, ^78 = cc, ^05 = c9.
  std::array<std::uint16_t, 4> ch = {1500, 1600, 1000, 1400};
  std::array<std::uint8_t, 8> payload{};
  ASSERT_EQ(encode_raw_rc(ch, payload), 8U);
  const Bytes p(payload.begin(), payload.end());
  EXPECT_EQ(encode(Version::kV1, kMspSetRawRc, p),
            (Bytes{0x24, 0x4d, 0x3c, 0x08, 0xc8, 0xdc, 0x05, 0x40, 0x06, 0xe8, 0x03, 0x78, 0x05, 0xc9}));
}

TEST(MspEncode, V2RequestMatchesObservedAckCrc) {
  // The observed v2 ack carries crc 0xcb over 00 c8 00 00 00; a request has the same body.
  EXPECT_EQ(encode(Version::kV2, kMspSetRawRc, {}), (Bytes{0x24, 0x58, 0x3c, 0x00, 0xc8, 0x00, 0x00, 0x00, 0xcb}));
}

TEST(MspEncode, V2OverV1WrapsHeaderPayloadAndCrc) {
  // v2 body 00 01 00 00 00, crc8 = 0x45 (bitwise CRC-8/DVB-S2 worked out apart
  // from the code); v1 size 6, cmd 255; xor = 06 ^ ff ^ 00 ^ 01 ^ 00 ^ 00 ^ 00 ^ 45 = bd.
  EXPECT_EQ(crc8_dvb_s2(Bytes{0x00, 0x01, 0x00, 0x00, 0x00}), 0x45);
  EXPECT_EQ(encode(Version::kV2OverV1, kMspApiVersion, {}),
            (Bytes{0x24, 0x4d, 0x3c, 0x06, 0xff, 0x00, 0x01, 0x00, 0x00, 0x00, 0x45, 0xbd}));
}

TEST(MspEncode, V2RangefinderPayloadLittleEndian) {
  // quality 200, 1234 mm = 0x000004d2.
  std::array<std::uint8_t, 5> p{};
  ASSERT_EQ(encode_rangefinder(200, 1234, p), 5U);
  EXPECT_EQ(Bytes(p.begin(), p.end()), (Bytes{200, 0xd2, 0x04, 0x00, 0x00}));
  ASSERT_EQ(encode_rangefinder(0, -1, p), 5U);
  EXPECT_EQ(Bytes(p.begin(), p.end()), (Bytes{0, 0xff, 0xff, 0xff, 0xff}));
}

TEST(MspEncode, RefusesWhatTheFramingCannotCarry) {
  std::array<std::uint8_t, 64> out{};
  EXPECT_EQ(encode_request(Version::kV1, 0x1F01, {}, out).status, EncodeStatus::kCommandTooLarge);
  EXPECT_EQ(encode_request(Version::kV1, 255, {}, out).status, EncodeStatus::kCommandTooLarge);
  const Bytes big(300, 0);
  EXPECT_EQ(encode_request(Version::kV1, 1, big, out).status, EncodeStatus::kPayloadTooLarge);
  const Bytes p(10, 0);
  std::array<std::uint8_t, 15> small{};  // 6 + 10 needed
  EXPECT_EQ(encode_request(Version::kV1, 1, p, small).status, EncodeStatus::kBufferTooSmall);
  std::array<std::uint8_t, 16> exact{};
  EXPECT_EQ(encode_request(Version::kV1, 1, p, exact).size, 16U);
}

TEST(MspEncode, RawRcRefusesMoreThan18Channels) {
  std::array<std::uint16_t, 19> ch{};
  std::array<std::uint8_t, 64> out{};
  EXPECT_EQ(encode_raw_rc(ch, out), 0U);
}

TEST(MspParse, ObservedV1AckDecodes) {
  Parser p;
  std::vector<Frame> f;
  std::vector<Bytes> pl;
  EXPECT_EQ(feed(p, kV1Ack, &f, &pl), (std::vector<ParseEvent>{ParseEvent::kFrame}));
  EXPECT_EQ(f[0].version, Version::kV1);
  EXPECT_EQ(f[0].direction, Direction::kReply);
  EXPECT_EQ(f[0].command, kMspSetRawRc);
  EXPECT_TRUE(pl[0].empty());
}

TEST(MspParse, ObservedV2AckDecodes) {
  Parser p;
  std::vector<Frame> f;
  EXPECT_EQ(feed(p, kV2Ack, &f), (std::vector<ParseEvent>{ParseEvent::kFrame}));
  EXPECT_EQ(f[0].version, Version::kV2);
  EXPECT_EQ(f[0].command, kMspSetRawRc);
}

TEST(MspParse, ObservedBetaflightApiVersion) {
  // "03 01 | 00 01 31": size 3, cmd 1, payload 00 01 31; xor = 03^01^00^01^31 = 0x32.
  Parser p;
  std::vector<Frame> f;
  std::vector<Bytes> pl;
  feed(p, {0x24, 0x4d, 0x3e, 0x03, 0x01, 0x00, 0x01, 0x31, 0x32}, &f, &pl);
  ASSERT_EQ(f.size(), 1U);
  ApiVersion v;
  ASSERT_EQ(decode_api_version(pl[0], v), DecodeStatus::kOk);
  EXPECT_EQ(v.protocol, 0);
  EXPECT_EQ(v.major, 1);
  EXPECT_EQ(v.minor, 49);
}

TEST(MspParse, ObservedInavApiVersion) {
  // 00 02 05: xor = 03^01^00^02^05 = 0x05.
  Parser p;
  std::vector<Frame> f;
  std::vector<Bytes> pl;
  feed(p, {0x24, 0x4d, 0x3e, 0x03, 0x01, 0x00, 0x02, 0x05, 0x05}, &f, &pl);
  ASSERT_EQ(f.size(), 1U);
  ApiVersion v;
  ASSERT_EQ(decode_api_version(pl[0], v), DecodeStatus::kOk);
  EXPECT_EQ(v.major, 2);
  EXPECT_EQ(v.minor, 5);
}

TEST(MspMessages, FcVariantNames) {
  FcVariant v{};
  std::array<char, 5> t{};
  ASSERT_EQ(decode_fc_variant(Bytes{'B', 'T', 'F', 'L'}, v, t), DecodeStatus::kOk);
  EXPECT_EQ(v, FcVariant::kBetaflight);
  EXPECT_STREQ(t.data(), "BTFL");
  ASSERT_EQ(decode_fc_variant(Bytes{'I', 'N', 'A', 'V'}, v, t), DecodeStatus::kOk);
  EXPECT_EQ(v, FcVariant::kInav);
  ASSERT_EQ(decode_fc_variant(Bytes{'A', 'R', 'D', 'U'}, v, t), DecodeStatus::kOk);
  EXPECT_EQ(v, FcVariant::kOther);
  EXPECT_EQ(decode_fc_variant(Bytes{'B', 'T'}, v, t), DecodeStatus::kTooShort);
}

TEST(MspMessages, BetaflightFcVersionOf19BytesKeepsTheString) {
  const std::string s = "2026.12.0-alpha";
  Bytes p = {26, 12, 0, static_cast<std::uint8_t>(s.size())};
  p.insert(p.end(), s.begin(), s.end());
  ASSERT_EQ(p.size(), 19U);
  FcVersion v;
  ASSERT_EQ(decode_fc_version(p, v), DecodeStatus::kOk);
  EXPECT_EQ(v.major, 26);
  EXPECT_EQ(v.minor, 12);
  EXPECT_STREQ(v.text.data(), s.c_str());
}

TEST(MspMessages, ThreeByteFcVersionAndLyingStringLength) {
  FcVersion v;
  ASSERT_EQ(decode_fc_version(Bytes{9, 1, 0}, v), DecodeStatus::kOk);
  EXPECT_EQ(v.major, 9);
  EXPECT_EQ(v.text[0], '\0');
  EXPECT_EQ(decode_fc_version(Bytes{9, 1, 0, 20, 'a'}, v), DecodeStatus::kBadValue);
  EXPECT_EQ(decode_fc_version(Bytes{9, 1}, v), DecodeStatus::kTooShort);
}

TEST(MspMessages, AttitudeAndAltitudeScaling) {
  Attitude a;
  // roll -125 (0xff83) = -12.5 deg, pitch 30 = 3.0 deg, yaw 271 deg.
  ASSERT_EQ(decode_attitude(Bytes{0x83, 0xFF, 0x1E, 0x00, 0x0F, 0x01}, a), DecodeStatus::kOk);
  EXPECT_FLOAT_EQ(a.roll_deg, -12.5F);
  EXPECT_FLOAT_EQ(a.pitch_deg, 3.0F);
  EXPECT_FLOAT_EQ(a.yaw_deg, 271.0F);
  Altitude h;
  // -1000 cm = 0xfffffc18, +25 cm/s; iNav's extra baro field is ignored.
  ASSERT_EQ(decode_altitude(Bytes{0x18, 0xFC, 0xFF, 0xFF, 0x19, 0x00, 1, 2, 3, 4}, h), DecodeStatus::kOk);
  EXPECT_FLOAT_EQ(h.altitude_m, -10.0F);
  EXPECT_FLOAT_EQ(h.vario_mps, 0.25F);
  EXPECT_EQ(decode_attitude(Bytes{1, 2, 3}, a), DecodeStatus::kTooShort);
}

TEST(MspMessages, StatusModeFlagsAtOffsetSix) {
  std::uint32_t flags = 0;
  // cycle 2000 us, 0 I2C errors, sensors 0x23, flags 0x00080001, profile 0.
  ASSERT_EQ(decode_status_mode_flags(Bytes{0xD0, 0x07, 0, 0, 0x23, 0, 0x01, 0x00, 0x08, 0x00, 0}, flags),
            DecodeStatus::kOk);
  EXPECT_EQ(flags, 0x00080001U);
  EXPECT_EQ(decode_status_mode_flags(Bytes{0xD0, 0x07, 0, 0, 0x23, 0, 1, 0, 0}, flags), DecodeStatus::kTooShort);
}

TEST(MspMessages, StatusBoxBitsBeyond32UseBetaflightsExtension) {
  // Betaflight: ... flags u32 @6, profile @10, load u16 @11, gyro cycle u16 @13,
  // u8 count @15 then the bytes for positions 32...; position 41 = byte 1 bit 1.
  const Bytes bf = {0xD0, 0x07, 0, 0, 0x23, 0, 0x01, 0, 0, 0, 0, 5, 0, 0, 0, 2, 0x00, 0x02};
  bool active = false;
  ASSERT_EQ(decode_status_box_active(bf, 41, true, active), DecodeStatus::kOk);
  EXPECT_TRUE(active);
  ASSERT_EQ(decode_status_box_active(bf, 40, true, active), DecodeStatus::kOk);
  EXPECT_FALSE(active);
  ASSERT_EQ(decode_status_box_active(bf, 0, true, active), DecodeStatus::kOk);
  EXPECT_TRUE(active);
  EXPECT_EQ(decode_status_box_active(bf, 48, true, active), DecodeStatus::kBadValue);   // only 2 extra bytes
  EXPECT_EQ(decode_status_box_active(bf, 41, false, active), DecodeStatus::kBadValue);  // iNav layout: 32 boxes
}

TEST(MspMessages, RcEmptyMeansNoSourceAndOddLengthIsRejected) {
  RcChannels rc;
  ASSERT_EQ(decode_rc({}, rc), DecodeStatus::kOk);
  EXPECT_EQ(rc.count, 0U);
  EXPECT_EQ(decode_rc(Bytes{0xdc, 0x05, 0x01}, rc), DecodeStatus::kBadValue);
  ASSERT_EQ(decode_rc(Bytes{0xdc, 0x05, 0xe8, 0x03}, rc), DecodeStatus::kOk);
  EXPECT_EQ(rc.count, 2U);
  EXPECT_EQ(rc.us[1], 1000);
}

TEST(MspParse, ErrorRepliesV1AndV2AreReportedNotFrames) {
  Parser p;
  std::vector<Frame> f;
  const Bytes v1err = {0x24, 0x4d, 0x21, 0x00, 0xc8, 0xc8};
  const Bytes v2err = {0x24, 0x58, 0x21, 0x00, 0xc8, 0x00, 0x00, 0x00, 0xcb};
  EXPECT_EQ(feed(p, cat({v1err, v2err}), &f),
            (std::vector<ParseEvent>{ParseEvent::kErrorReply, ParseEvent::kErrorReply}));
  EXPECT_EQ(f[0].direction, Direction::kError);
  EXPECT_EQ(f[1].command, kMspSetRawRc);
  EXPECT_EQ(p.counters().error_replies, 2U);
  EXPECT_EQ(p.counters().frames, 0U);
}

TEST(MspParse, V2OverV1ReplyDecodes) {
  // Reply to API_VERSION wrapped: v2 body 00 01 00 03 00 | 00 02 05 | crc, v1 cmd 255.
  Bytes body = {0x00, 0x01, 0x00, 0x03, 0x00, 0x00, 0x02, 0x05};
  body.push_back(crc8_dvb_s2(body));
  Bytes f = {0x24, 0x4d, 0x3e, static_cast<std::uint8_t>(body.size()), 0xff};
  f.insert(f.end(), body.begin(), body.end());
  std::uint8_t x = 0;
  for (std::size_t i = 3; i < f.size(); ++i) x ^= f[i];
  f.push_back(x);
  Parser p;
  std::vector<Frame> fr;
  std::vector<Bytes> pl;
  EXPECT_EQ(feed(p, f, &fr, &pl), (std::vector<ParseEvent>{ParseEvent::kFrame}));
  EXPECT_EQ(fr[0].version, Version::kV2OverV1);
  EXPECT_EQ(fr[0].command, kMspApiVersion);
  EXPECT_EQ(pl[0], (Bytes{0x00, 0x02, 0x05}));
}

Bytes jumbo(std::uint8_t cmd, std::size_t n) {
  Bytes f = {0x24, 0x4d, 0x3e, 0xff, cmd, static_cast<std::uint8_t>(n & 0xff), static_cast<std::uint8_t>(n >> 8)};
  for (std::size_t i = 0; i < n; ++i) f.push_back(static_cast<std::uint8_t>('A' + i % 26));
  std::uint8_t x = 0;
  for (std::size_t i = 3; i < f.size(); ++i) x ^= f[i];
  f.push_back(x);
  return f;
}

TEST(MspParse, JumboFrameWithinTheBoundDecodes) {
  Parser p;
  std::vector<Frame> f;
  std::vector<Bytes> pl;
  EXPECT_EQ(feed(p, jumbo(116, 150), &f, &pl), (std::vector<ParseEvent>{ParseEvent::kFrame}));
  EXPECT_TRUE(f[0].jumbo);
  EXPECT_EQ(f[0].command, 116);
  EXPECT_EQ(pl[0].size(), 150U);
  EXPECT_EQ(pl[0][27], 'B');
}

TEST(MspParse, JumboFrameAboveTheBoundIsRejectedAndTheNextFrameParses) {
  Parser p;
  std::vector<Frame> f;
  const auto ev = feed(p, cat({jumbo(116, 400), kV1Ack}), &f);
  ASSERT_FALSE(ev.empty());
  EXPECT_EQ(ev.front(), ParseEvent::kOversize);
  EXPECT_EQ(ev.back(), ParseEvent::kFrame);
  EXPECT_EQ(f.back().command, kMspSetRawRc);
  EXPECT_EQ(p.counters().oversize, 1U);
}

TEST(MspParse, OversizeV1AndV2AreRejectedBeforeAnyPayloadIsStored) {
  Parser p;
  // v1 size 200 (> 192), v2 size 0x1000.
  const Bytes v1 = {0x24, 0x4d, 0x3e, 200, 0x01};
  const Bytes v2 = {0x24, 0x58, 0x3e, 0x00, 0x01, 0x00, 0x00, 0x10};
  const auto ev = feed(p, cat({v1, v2, kV2Ack}));
  EXPECT_EQ(ev, (std::vector<ParseEvent>{ParseEvent::kOversize, ParseEvent::kOversize, ParseEvent::kFrame}));
  EXPECT_EQ(p.counters().oversize, 2U);
}

TEST(MspParse, CorruptedFramesAreCountedAndTheNextFrameParses) {
  Parser p;
  Bytes v1bad = {0x24, 0x4d, 0x3e, 0x03, 0x01, 0x00, 0x01, 0x31, 0x32};
  v1bad[6] ^= 0x10;  // payload bit flipped: xor no longer matches
  Bytes v2bad = kV2Ack;
  v2bad[4] = 0xc9;  // command changed: crc no longer matches
  std::vector<Frame> f;
  const auto ev = feed(p, cat({v1bad, v2bad, kV1Ack}), &f);
  EXPECT_EQ(ev, (std::vector<ParseEvent>{ParseEvent::kChecksumError, ParseEvent::kChecksumError, ParseEvent::kFrame}));
  EXPECT_EQ(p.counters().checksum_errors, 2U);
}

TEST(MspParse, BadHeadersAndGarbageResynchronise) {
  Parser p;
  std::vector<Frame> f;
  // "$Q", "$M?" and plain text before a valid ack; "$$M>" must still parse.
  const Bytes junk = {'R', 'e', 'b', 'o', 'o', 't', '$', 'Q', '$', 'M', '?', 0x00, '$'};
  const auto ev = feed(p, cat({junk, kV1Ack}), &f);
  ASSERT_EQ(f.size(), 1U);
  EXPECT_EQ(ev.back(), ParseEvent::kFrame);
  EXPECT_EQ(p.counters().bad_headers, 3U);  // "$Q", "$M?", "$$"
}

TEST(MspParse, TruncatedFrameIsDroppedAndALaterFrameParses) {
  // A frame cut short swallows the next bytes as payload (its length is
  // believed until the checksum fails); a later frame still parses.
  Parser p;
  std::vector<Frame> f;
  const Bytes cut = {0x24, 0x4d, 0x3e, 0x08, 0xc8, 0xdc, 0x05};
  feed(p, cat({cut, kV1Ack, kV1Ack, kV2Ack}), &f);
  ASSERT_GE(f.size(), 1U);
  EXPECT_EQ(f.back().version, Version::kV2);
  EXPECT_EQ(p.counters().checksum_errors, 1U);
}

TEST(MspParse, ResetAfterALineGapLosesNoFollowingFrame) {
  // The link resets the parser when a frame stops mid-way (a gap on the line):
  // then the very next frame parses.
  Parser p;
  std::vector<Frame> f;
  feed(p, {0x24, 0x4d, 0x3e, 0x08, 0xc8, 0xdc, 0x05});
  EXPECT_TRUE(p.in_frame());
  p.reset();
  EXPECT_FALSE(p.in_frame());
  EXPECT_EQ(feed(p, kV1Ack, &f), (std::vector<ParseEvent>{ParseEvent::kFrame}));
}

TEST(MspParse, RandomBytesNeverCrashAndAreCountedThenAValidFrameParses) {
  std::mt19937 rng(12345);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> pick(0, 9);
  for (int trial = 0; trial < 200; ++trial) {
    Parser p;
    Bytes noise(512);
    for (auto& b : noise) {
      // Bias towards header bytes so that many false starts happen.
      const int k = pick(rng);
      b = k == 0 ? '$' : k == 1 ? 'M' : k == 2 ? 'X' : k == 3 ? '>' : static_cast<std::uint8_t>(byte(rng));
    }
    feed(p, noise);
    // Whatever state the noise left behind: a frame longer than any declared
    // leftover (at most 192 + 6 bytes) of valid acks must come through.
    Bytes tail;
    for (int i = 0; i < 40; ++i) tail.insert(tail.end(), kV1Ack.begin(), kV1Ack.end());
    std::vector<Frame> f;
    feed(p, tail, &f);
    ASSERT_GE(f.size(), 1U) << "trial " << trial;
    EXPECT_EQ(f.back().command, kMspSetRawRc);
    const auto& c = p.counters();
    EXPECT_GT(c.garbage_bytes + c.bad_headers + c.checksum_errors + c.oversize, 0U);
  }
}

}  // namespace
}  // namespace radavoid::fw::msp
