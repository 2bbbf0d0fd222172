// The flight-controller model against the observed behaviour of docs/msp.md:
// replies byte for byte, one frame per 10 ms serial task, UART timing at the
// configured baud rate, channel map, override mask and switch, and the
// fallback timings of Betaflight and iNav when the stream stops. Requests are
// built here by hand (bitwise CRC, not the model's table or the firmware's
// encoder).
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "hal/emulated/emulated_serial_port.hpp"
#include "sim/fc_model.hpp"

namespace radavoid::sim {
namespace {

using Bytes = std::vector<std::uint8_t>;
constexpr std::uint64_t kMs = 1000;

Bytes v1(std::uint8_t cmd, const Bytes& payload) {
  Bytes f = {'$', 'M', '<', static_cast<std::uint8_t>(payload.size()), cmd};
  std::uint8_t x = static_cast<std::uint8_t>(payload.size()) ^ cmd;
  for (const auto b : payload) {
    f.push_back(b);
    x ^= b;
  }
  f.push_back(x);
  return f;
}

std::uint8_t crc8_dvb_s2(const Bytes& b, std::size_t from) {
  std::uint8_t c = 0;
  for (std::size_t i = from; i < b.size(); ++i) {
    c ^= b[i];
    for (int k = 0; k < 8; ++k) {
      const unsigned u = c;
      c = static_cast<std::uint8_t>((u & 0x80U) != 0U ? ((u << 1U) ^ 0xD5U) : (u << 1U));
    }
  }
  return c;
}

Bytes v2(std::uint16_t cmd, const Bytes& payload, std::uint8_t flag = 0) {
  Bytes f = {'$',
             'X',
             '<',
             flag,
             static_cast<std::uint8_t>(cmd),
             static_cast<std::uint8_t>(cmd >> 8U),
             static_cast<std::uint8_t>(payload.size()),
             static_cast<std::uint8_t>(payload.size() >> 8U)};
  for (const auto b : payload) f.push_back(b);
  f.push_back(crc8_dvb_s2(f, 3));
  return f;
}

Bytes channels(const std::vector<std::uint16_t>& us) {
  Bytes p;
  for (const auto v : us) {
    p.push_back(static_cast<std::uint8_t>(v));
    p.push_back(static_cast<std::uint8_t>(v >> 8U));
  }
  return p;
}

std::vector<std::uint16_t> u16s(const Bytes& reply, std::size_t header) {
  std::vector<std::uint16_t> v;
  for (std::size_t i = header; i + 2 < reply.size(); i += 2) {
    v.push_back(static_cast<std::uint16_t>(reply[i] | (reply[i + 1] << 8U)));
  }
  return v;
}

struct Bench {
  explicit Bench(const FcModelConfig& c) : port(4096, 4096), fc(port, c) {}
  explicit Bench(FcKind k) : port(4096, 4096), fc(port, k) {}
  void send(const Bytes& b) { EXPECT_EQ(port.write(b), hal::SerialStatus::kOk); }
  void run_ms(std::uint64_t ms) {
    for (std::uint64_t i = 0; i < ms * 10; ++i) {
      now_us += 100;
      fc.tick(now_us);
      std::uint8_t buf[256];
      const std::size_t n = port.read(buf);
      for (std::size_t k = 0; k < n; ++k) {
        rx.push_back(buf[k]);
        rx_t_us.push_back(now_us);
      }
    }
  }
  // Sends one request, waits for the serial task and the reply; returns the reply bytes.
  Bytes ask(const Bytes& req, std::uint64_t wait_ms = 40) {
    rx.clear();
    rx_t_us.clear();
    send(req);
    run_ms(wait_ms);
    return rx;
  }
  hal::emulated::EmulatedSerialPort port;
  FcModel fc;
  std::uint64_t now_us = 0;
  Bytes rx;
  std::vector<std::uint64_t> rx_t_us;
};

const std::vector<std::uint16_t> kAetr = {1600, 1450, 1100, 1700, 1000, 1000, 1000, 1000};

// --- replies of docs/msp.md, byte for byte ------------------------------------------

TEST(FcModelReplies, SetRawRcAckV1AndV2) {
  for (const FcKind k : {FcKind::kBetaflight, FcKind::kInav}) {
    Bench b(k);
    EXPECT_EQ(b.ask(v1(200, channels(kAetr))), (Bytes{0x24, 0x4d, 0x3e, 0x00, 0xc8, 0xc8}));
    EXPECT_EQ(b.ask(v2(200, channels(kAetr))), (Bytes{0x24, 0x58, 0x3e, 0x00, 0xc8, 0x00, 0x00, 0x00, 0xcb}));
  }
}

TEST(FcModelReplies, IdentificationBetaflight) {
  Bench b(FcKind::kBetaflight);
  EXPECT_EQ(b.ask(v1(1, {})), (Bytes{'$', 'M', '>', 3, 1, 0x00, 0x01, 0x31, 3 ^ 1 ^ 0x01 ^ 0x31}));
  EXPECT_EQ(b.ask(v1(2, {})), (Bytes{'$', 'M', '>', 4, 2, 'B', 'T', 'F', 'L', 4 ^ 2 ^ 'B' ^ 'T' ^ 'F' ^ 'L'}));
  const Bytes ver = b.ask(v1(3, {}));
  ASSERT_EQ(ver.size(), 6U + 19U);  // Betaflight's FC_VERSION is 19 bytes now
  EXPECT_EQ(ver[3], 19);
  EXPECT_EQ(std::string(ver.begin() + 9, ver.end() - 1), "2026.12.0-alpha");
}

TEST(FcModelReplies, IdentificationInav) {
  Bench b(FcKind::kInav);
  EXPECT_EQ(b.ask(v1(1, {})), (Bytes{'$', 'M', '>', 3, 1, 0x00, 0x02, 0x05, 3 ^ 1 ^ 0x02 ^ 0x05}));
  EXPECT_EQ(b.ask(v1(2, {})), (Bytes{'$', 'M', '>', 4, 2, 'I', 'N', 'A', 'V', 4 ^ 2 ^ 'I' ^ 'N' ^ 'A' ^ 'V'}));
  EXPECT_EQ(b.ask(v1(3, {})), (Bytes{'$', 'M', '>', 3, 3, 9, 1, 0, 3 ^ 3 ^ 9 ^ 1}));
}

bool box_listed(const Bytes& reply) {
  for (std::size_t i = 5; i + 1 < reply.size(); ++i) {
    if (reply[i] == 50) return true;
  }
  return false;
}

TEST(FcModelReplies, OverrideBoxListedAsObserved) {
  Bench inav(FcKind::kInav);
  EXPECT_TRUE(box_listed(inav.ask(v1(119, {}))));
  Bench bf(FcKind::kBetaflight);
  EXPECT_TRUE(box_listed(bf.ask(v1(119, {}))));
  FcModelConfig c;
  c.bf_override_mask_set = false;  // Betaflight lists the box only with a non-zero mask
  Bench bare(c);
  EXPECT_FALSE(box_listed(bare.ask(v1(119, {}))));
}

TEST(FcModelReplies, StatusFlagFollowsThePilotsSwitch) {
  Bench b(FcKind::kInav);
  const Bytes ids = b.ask(v1(119, {}));
  std::size_t pos = 0;
  while (ids[5 + pos] != 50) ++pos;
  const auto flags = [&] {
    const Bytes st = b.ask(v1(101, {}));
    return static_cast<std::uint32_t>(st[11] | (st[12] << 8U) | (st[13] << 16U) | (st[14] << 24U));
  };
  EXPECT_NE(flags() & (1U << pos), 0U);
  b.fc.set_override_switch(false);
  EXPECT_EQ(flags() & (1U << pos), 0U);
}

TEST(FcModelReplies, AttitudeAndAltitudeFromTheVehicle) {
  Bench bf(FcKind::kBetaflight);
  bf.fc.attitude = {-12.5, 3.0, 271.0, 1.23, -0.05};
  // roll -125 (0.1 deg), pitch 30, heading 271 deg
  EXPECT_EQ(bf.ask(v1(108, {})), (Bytes{'$', 'M', '>', 6, 108, 0x83, 0xFF, 0x1E, 0x00, 0x0F, 0x01,
                                        6 ^ 108 ^ 0x83 ^ 0xFF ^ 0x1E ^ 0x0F ^ 0x01}));
  EXPECT_EQ(bf.ask(v1(109, {})),
            (Bytes{'$', 'M', '>', 6, 109, 0x7B, 0, 0, 0, 0xFB, 0xFF, 6 ^ 109 ^ 0x7B ^ 0xFB ^ 0xFF}));
  Bench inav(FcKind::kInav);
  inav.fc.attitude = {0.0, 0.0, -90.0, 1.23, -0.05};  // heading wraps to 270
  const Bytes att = inav.ask(v1(108, {}));
  ASSERT_EQ(att.size(), 12U);
  EXPECT_EQ(att[9] | (att[10] << 8U), 270);
  const Bytes alt = inav.ask(v1(109, {}));  // iNav appends a baro altitude
  ASSERT_EQ(alt.size(), 16U);
  EXPECT_EQ(alt[11], 0x7B);
}

TEST(FcModelReplies, ErrorRepliesForUnknownCommandsAndTooManyChannels) {
  Bench bf(FcKind::kBetaflight);
  EXPECT_EQ(bf.ask(v1(77, {})), (Bytes{'$', 'M', '!', 0, 77, 77}));
  EXPECT_EQ(bf.ask(v2(0x3001, {})), (Bytes{'$', 'X', '!', 0, 0x01, 0x30, 0, 0, crc8_dvb_s2({0, 0x01, 0x30, 0, 0}, 0)}));
  EXPECT_EQ(bf.ask(v1(200, channels(std::vector<std::uint16_t>(18, 1500)))), (Bytes{'$', 'M', '>', 0, 200, 200}));
  EXPECT_EQ(bf.ask(v1(200, channels(std::vector<std::uint16_t>(19, 1500)))), (Bytes{'$', 'M', '!', 0, 200, 200}));
  Bench inav(FcKind::kInav);
  EXPECT_EQ(inav.ask(v2(200, channels(std::vector<std::uint16_t>(34, 1500))))[2], '>');
  EXPECT_EQ(inav.ask(v2(200, channels(std::vector<std::uint16_t>(35, 1500))))[2], '!');
}

TEST(FcModelReplies, RepliesFollowTheRequestsFraming) {
  Bench b(FcKind::kInav);
  // v2 over v1: a v1 frame, cmd 255, carrying the v2 header, payload and CRC.
  const Bytes inner = v2(1, {});
  const Bytes wrapped = v1(255, Bytes(inner.begin() + 3, inner.end()));
  const Bytes r = b.ask(wrapped);
  ASSERT_EQ(r.size(), 6U + 6U + 3U);
  EXPECT_EQ(r[4], 255);
  EXPECT_EQ(r[6], 1);  // v2 cmd inside
  EXPECT_EQ(r[11], 0x02);
  EXPECT_EQ(b.ask(v2(1, {}))[1], 'X');
}

TEST(FcModelReplies, BadChecksumIsDroppedWithoutReply) {
  Bench b(FcKind::kBetaflight);
  Bytes f = v1(1, {});
  f.back() ^= 0x55U;
  EXPECT_TRUE(b.ask(f).empty());
  EXPECT_EQ(b.fc.decoder.bad_frames, 1U);
  EXPECT_TRUE(b.fc.handled.empty());
}

TEST(FcModelReplies, DontReplyFlagHonouredByInavOnly) {
  Bench inav(FcKind::kInav);
  EXPECT_TRUE(inav.ask(v2(200, channels(kAetr), 1)).empty());
  Bench bf(FcKind::kBetaflight);
  EXPECT_FALSE(bf.ask(v2(200, channels(kAetr), 1)).empty());
}

TEST(FcModelReplies, NoReceiverGivesAnEmptyRcReply) {
  FcModelConfig c;
  c.receiver = FcReceiver::kNone;
  Bench b(c);
  EXPECT_EQ(b.ask(v1(200, channels(kAetr))), (Bytes{0x24, 0x4d, 0x3e, 0x00, 0xc8, 0xc8}));  // acked anyway
  EXPECT_EQ(b.ask(v1(105, {})), (Bytes{'$', 'M', '>', 0, 105, 105}));
}

// --- channel map, mask, switch ------------------------------------------------

TEST(FcModelChannels, RcReadsBackInInternalOrder) {
  Bench b(FcKind::kBetaflight);
  (void)b.ask(v1(200, channels(kAetr)));
  const auto rc = u16s(b.ask(v1(105, {})), 5);
  ASSERT_EQ(rc.size(), 8U);
  EXPECT_EQ(rc[0], 1600);  // roll  (raw CH1)
  EXPECT_EQ(rc[1], 1450);  // pitch (raw CH2)
  EXPECT_EQ(rc[2], 1700);  // yaw   (raw CH4)
  EXPECT_EQ(rc[3], 1300);  // throttle stays the pilot's (not in the mask)
  EXPECT_EQ(rc[4], 1800);  // the pilot's override switch
}

TEST(FcModelChannels, ChannelMapTaer) {
  const auto map = parse_channel_map("TAER");
  ASSERT_TRUE(map.has_value());
  FcModelConfig c;
  c.kind = FcKind::kInav;
  c.channel_map = *map;
  c.override_mask = 0xF;  // all four functions (internal positions on iNav)
  Bench b(c);
  // TAER: raw CH1 throttle, CH2 roll, CH3 pitch, CH4 yaw.
  for (int i = 0; i < 40; ++i) (void)b.ask(v1(200, channels({1200, 1610, 1420, 1730})), 20);
  const auto rc = u16s(b.ask(v1(105, {})), 5);
  EXPECT_EQ(rc[0], 1610);
  EXPECT_EQ(rc[1], 1420);
  EXPECT_EQ(rc[2], 1730);
  EXPECT_EQ(rc[3], 1200);
  EXPECT_FALSE(parse_channel_map("AETX").has_value());
  EXPECT_FALSE(parse_channel_map("AAER").has_value());
}

TEST(FcModelChannels, SwitchChannelIsNeverOverridden) {
  FcModelConfig c;
  c.override_mask = 0xFF;  // even with every channel in the mask (raw positions on Betaflight)
  Bench b(c);
  (void)b.ask(v1(200, channels({1600, 1450, 1100, 1700, 1000, 1000, 1000, 1000})));
  const auto rc = u16s(b.ask(v1(105, {})), 5);
  EXPECT_EQ(rc[4], 1800);
  EXPECT_EQ(rc[3], 1100);  // throttle is in this mask
}

TEST(FcModelChannels, SwitchOffMeansThePilot) {
  Bench b(FcKind::kBetaflight);
  b.fc.set_override_switch(false);
  (void)b.ask(v1(200, channels(kAetr)));
  const auto rc = u16s(b.ask(v1(105, {})), 5);
  EXPECT_EQ(rc[0], 1500);
  EXPECT_EQ(rc[1], 1500);
}

// --- timing --------------------------------------------------------------------

TEST(FcModelTiming, OneFramePerSerialTaskRun) {
  Bench b(FcKind::kBetaflight);
  for (int i = 0; i < 10; ++i) b.send(v1(1, {}));
  b.run_ms(200);
  ASSERT_EQ(b.rx.size(), 10U * 9U);
  for (std::size_t i = 1; i < 10; ++i) {
    const std::uint64_t dt = b.rx_t_us[i * 9] - b.rx_t_us[(i - 1) * 9];
    EXPECT_GE(dt, 9900U);
    EXPECT_LE(dt, 10100U);
  }
  EXPECT_GE(b.fc.max_backlog, 5U);
}

TEST(FcModelTiming, UartCarriesTenBitsPerByte) {
  for (const std::uint32_t baud : {115200U, 19200U}) {
    FcModelConfig c;
    c.baud = baud;
    Bench b(c);
    const Bytes req = v1(200, channels(kAetr));  // 22 bytes
    b.send(req);
    b.run_ms(100);
    ASSERT_EQ(b.fc.arrived.size(), 1U);
    const double expected_us = 22.0 * 10.0 * 1e6 / baud;
    EXPECT_NEAR(static_cast<double>(b.fc.arrived[0].t_us), expected_us, 100.0 + 1e6 * 10.0 / baud);
    // The 6-byte ack leaves at the same rate: its last byte 6 byte times after its first.
    ASSERT_EQ(b.rx.size(), 6U);
    EXPECT_NEAR(static_cast<double>(b.rx_t_us[5] - b.rx_t_us[0]), 5.0 * 10.0 * 1e6 / baud, 150.0);
  }
}

// Streams SET_RAW_RC at 50 Hz for stream_ms, then stops; returns the times at
// which the FC stopped using MSP (relative to the last frame's handling).
struct StreamResult {
  std::uint64_t last_msp_us = 0;
  std::uint64_t back_to_pilot_us = 0;
};
StreamResult stream_then_stop(Bench& b, std::uint64_t stream_ms) {
  const Bytes f = v1(200, channels(kAetr));
  for (std::uint64_t t = 0; t < stream_ms; t += 20) {
    b.send(f);
    b.run_ms(20);
  }
  StreamResult r;
  r.last_msp_us = b.fc.handled.back().t_us;
  for (int i = 0; i < 3000 && r.back_to_pilot_us == 0; ++i) {
    b.run_ms(1);
    if (!b.fc.msp_in_control(b.now_us)) r.back_to_pilot_us = b.now_us;
  }
  return r;
}

TEST(FcModelTiming, BetaflightReturnsToThePilotAfter370ms) {
  Bench b(FcKind::kBetaflight);
  const auto r = stream_then_stop(b, 1000);
  // handled up to 10 ms after arrival: 370 ms after the last handled frame, 1 ms resolution
  const double after_ms = static_cast<double>(r.back_to_pilot_us - r.last_msp_us) / 1000.0;
  EXPECT_NEAR(after_ms, 370.0, 12.0);
  EXPECT_EQ(b.fc.internal_rc(b.now_us)[0], 1500);
}

TEST(FcModelTiming, InavHoldsTheLastValuesFor880ms) {
  Bench b(FcKind::kInav);
  const auto r = stream_then_stop(b, 2000);
  const double after_ms = static_cast<double>(r.back_to_pilot_us - r.last_msp_us) / 1000.0;
  EXPECT_NEAR(after_ms, 880.0, 12.0);
}

TEST(FcModelTiming, InavAcceptsMspAfter720msOfGoodFrames) {
  Bench b(FcKind::kInav);
  const Bytes f = v1(200, channels(kAetr));
  std::uint64_t first_us = 0;
  std::uint64_t accepted_us = 0;
  for (int i = 0; i < 100 && accepted_us == 0; ++i) {
    b.send(f);
    for (int k = 0; k < 20 && accepted_us == 0; ++k) {
      b.run_ms(1);
      if (first_us == 0 && !b.fc.handled.empty()) first_us = b.fc.handled.front().t_us;
      if (b.fc.msp_in_control(b.now_us)) accepted_us = b.now_us;
    }
  }
  ASSERT_NE(accepted_us, 0U);
  // The frame that completes 720 ms of good frames arrives on the 20 ms grid.
  EXPECT_NEAR(static_cast<double>(accepted_us - first_us) / 1000.0, 720.0, 21.0);
  EXPECT_GE(accepted_us - first_us, 720U * kMs);
}

TEST(FcModelTiming, InavGapLongerThan200msRestartsTheRecovery) {
  Bench b(FcKind::kInav);
  const Bytes f = v1(200, channels(kAetr));
  for (int i = 0; i < 30; ++i) {  // 600 ms of frames: not yet accepted
    b.send(f);
    b.run_ms(20);
  }
  EXPECT_FALSE(b.fc.msp_in_control(b.now_us));
  b.run_ms(300);                  // gap
  for (int i = 0; i < 30; ++i) {  // another 600 ms: still not, the streak restarted
    b.send(f);
    b.run_ms(20);
  }
  EXPECT_FALSE(b.fc.msp_in_control(b.now_us));
  for (int i = 0; i < 10; ++i) {
    b.send(f);
    b.run_ms(20);
  }
  EXPECT_TRUE(b.fc.msp_in_control(b.now_us));
}

TEST(FcModelTiming, BetaflightShortGapChangesNothing) {
  Bench b(FcKind::kBetaflight);
  const Bytes f = v1(200, channels(kAetr));
  for (int i = 0; i < 20; ++i) {
    b.send(f);
    b.run_ms(20);
  }
  b.run_ms(100);  // docs/msp.md: a 100 ms gap does nothing
  EXPECT_TRUE(b.fc.msp_in_control(b.now_us));
  EXPECT_EQ(b.fc.internal_rc(b.now_us)[0], 1600);
}

}  // namespace
}  // namespace radavoid::sim
