// The MSP codec and link on the emulated Cortex-M4F: byte-exact frames worked
// out by hand, the CRC check value, and a link run against a loopback FC
// (handshake, streaming, the MSP_RC check, failsafe) with no heap.
#include <cstdint>

#include "firmware/msp/codec.hpp"
#include "firmware/msp/link.hpp"
#include "hal/emulated/emulated_clock.hpp"
#include "qtest.hpp"
#include "rig/loopback_fc_port.hpp"

namespace {
using namespace radavoid;
using namespace radavoid::fw::msp;

bool equal(const std::uint8_t* a, std::size_t na, const std::uint8_t* b, std::size_t nb) {
  if (na != nb) return false;
  for (std::size_t i = 0; i < na; ++i) {
    if (a[i] != b[i]) return false;
  }
  return true;
}

void codec_on_target() {
  const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  QCHECK(crc8_dvb_s2(check) == 0xBC);
  // SET_RAW_RC 1500, 1600, 1000, 1400 (see test_msp_codec.cpp for the XOR by hand).
  const std::uint8_t payload[] = {0xdc, 0x05, 0x40, 0x06, 0xe8, 0x03, 0x78, 0x05};
  const std::uint8_t want[] = {0x24, 0x4d, 0x3c, 0x08, 0xc8, 0xdc, 0x05, 0x40, 0x06, 0xe8, 0x03, 0x78, 0x05, 0xc9};
  std::uint8_t out[32] = {};
  const EncodeResult r = encode_request(Version::kV1, kMspSetRawRc, payload, out);
  QCHECK(r.status == EncodeStatus::kOk);
  QCHECK(equal(out, r.size, want, sizeof want));
  const std::uint8_t v2[] = {0x24, 0x58, 0x3c, 0x00, 0xc8, 0x00, 0x00, 0x00, 0xcb};
  const EncodeResult r2 = encode_request(Version::kV2, kMspSetRawRc, {}, out);
  QCHECK(equal(out, r2.size, v2, sizeof v2));
  // The observed v2 ack parses; a corrupted one is counted and skipped.
  Parser p;
  const std::uint8_t bad[] = {0x24, 0x58, 0x3e, 0x00, 0xc9, 0x00, 0x00, 0x00, 0xcb};
  const std::uint8_t ack[] = {0x24, 0x58, 0x3e, 0x00, 0xc8, 0x00, 0x00, 0x00, 0xcb};
  int frames = 0;
  for (const std::uint8_t b : bad) frames += p.feed(b) == ParseEvent::kFrame ? 1 : 0;
  for (const std::uint8_t b : ack) frames += p.feed(b) == ParseEvent::kFrame ? 1 : 0;
  QCHECK(frames == 1);
  QCHECK(p.counters().checksum_errors == 1U);
  QCHECK(p.frame().command == kMspSetRawRc);
}

void link_on_target() {
  hal::emulated::EmulatedClock clock;
  rig::LoopbackFcPort port;
  FcLink link(port, clock);
  QCHECK(link.init(LinkConfig{}) == LinkStatus::kOk);
  avoidance::StickCommand cmd;
  cmd.valid = true;
  cmd.roll_us = 1600;
  cmd.pitch_us = 1450;
  cmd.yaw_us = 1500;
  const auto run_ms = [&](std::uint32_t ms, std::uint8_t faults) {
    for (std::uint32_t i = 0; i < ms; ++i) {
      clock.advance_us(1000U);
      if (clock.now_us() % 50000U == 0U) link.submit(cmd, faults);
      link.service();
    }
  };
  run_ms(1000, kFaultNone);
  QCHECK(link.handshake().status == HandshakeStatus::kOk);
  QCHECK(link.telemetry().stream == StreamState::kStreaming);
  QCHECK(link.telemetry().applied == ApplyState::kApplied);
  QCHECK(link.handshake().override_box_index == 4U);
  QCHECK(link.telemetry().override_switch == OverrideSwitch::kOn);
  QCHECK_NEAR(link.telemetry().attitude.roll_deg, -12.5F, 1e-4F);
  // 50 Hz: about 25 RC frames in the 0.5 s since streaming began.
  QCHECK(port.rc_frames_written >= 20U && port.rc_frames_written <= 30U);
  // The last RC frame, AETR with the throttle placeholder 1000:
  // payload 40 06 aa 05 e8 03 dc 05; xor: 08^c8 = c0, ^40 = 80, ^06 = 86, ^aa = 2c,
  // ^05 = 29, ^e8 = c1, ^03 = c2, ^dc = 1e, ^05 = 1b.
  run_ms(20, kFaultNone);
  const std::uint32_t rc_before = port.rc_frames_written;
  // Wait for the next RC frame, then check its bytes.
  for (int i = 0; i < 25 && port.rc_frames_written == rc_before; ++i) run_ms(1, kFaultNone);
  const std::uint8_t want[] = {0x24, 0x4d, 0x3c, 0x08, 0xc8, 0x40, 0x06, 0xaa, 0x05, 0xe8, 0x03, 0xdc, 0x05, 0x1b};
  QCHECK(equal(port.last.data(), port.last_len, want, sizeof want));
  // A stage error: neutral within one control period, then silence.
  link.submit(cmd, kFaultStageError);
  const std::uint32_t at_fault = port.rc_frames_written;
  for (int i = 0; i < 50 && port.rc_frames_written == at_fault; ++i) run_ms(1, kFaultStageError);
  // Neutral: xor 08^c8 = c0, ^dc = 1c, ^05 = 19, ^dc = c5, ^05 = c0, ^e8 = 28, ^03 = 2b, ^dc = f7, ^05 = f2.
  const std::uint8_t neutral[] = {0x24, 0x4d, 0x3c, 0x08, 0xc8, 0xdc, 0x05, 0xdc, 0x05, 0xe8, 0x03, 0xdc, 0x05, 0xf2};
  QCHECK(equal(port.last.data(), port.last_len, neutral, sizeof neutral));
  run_ms(200, kFaultStageError);
  const std::uint32_t silent_from = port.rc_frames_written;
  QCHECK(silent_from - at_fault <= 6U);
  run_ms(500, kFaultStageError);
  QCHECK(port.rc_frames_written == silent_from);
  QCHECK(link.telemetry().stream == StreamState::kSilent);
}

}  // namespace

extern "C" int app_main() {
  codec_on_target();
  link_on_target();
  radavoid::qtest::finish();
}
