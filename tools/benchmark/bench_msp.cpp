// MSP link benchmarks on the emulated Cortex-M4F: one control step (50 ms
// radar frame period) of the link in steady streaming against a loopback FC,
// and its parts. The loopback port's byte copies are included (what a UART
// driver's ring buffer would cost).
#include <cstdint>

#include "bench.hpp"
#include "firmware/msp/codec.hpp"
#include "firmware/msp/link.hpp"
#include "hal/emulated/emulated_clock.hpp"
#include "rig/loopback_fc_port.hpp"

namespace radavoid::bench {

void run_msp_benchmarks() noexcept {
  using namespace radavoid::fw::msp;
  static hal::emulated::EmulatedClock clock;
  static rig::LoopbackFcPort port;
  static FcLink link(port, clock);
  if (link.init(LinkConfig{}) != LinkStatus::kOk) return;
  avoidance::StickCommand cmd;
  cmd.valid = true;
  cmd.roll_us = 1600;
  cmd.pitch_us = 1450;
  cmd.yaw_us = 1500;
  // One control step: a submit, then the main loop's service() every 1 ms.
  const auto step = [&] {
    link.submit(cmd, kFaultNone);
    for (int ms = 0; ms < 50; ++ms) {
      clock.advance_us(1000U);
      link.service();
    }
  };
  for (int i = 0; i < 20; ++i) step();  // handshake done, streaming
  if (link.telemetry().stream != StreamState::kStreaming) return;
  report("frame_msp_step", instructions_per_call(step, 100), "instr");
  report("msp_link_ram_bytes", sizeof(FcLink), "bytes");

  // A service() call with nothing to read or send.
  report("msp_service_idle", instructions_per_call([&] { link.service(); }, 1000), "instr");

  std::uint8_t out[kMaxMspTxFrame] = {};
  const std::uint8_t payload[] = {0x40, 0x06, 0xaa, 0x05, 0xe8, 0x03, 0xdc, 0x05};
  volatile std::size_t sink = 0;
  report("msp_encode_raw_rc_v1",
         instructions_per_call([&] { sink = encode_request(Version::kV1, kMspSetRawRc, payload, out).size; }, 1000),
         "instr");
  report("msp_encode_raw_rc_v2",
         instructions_per_call([&] { sink = encode_request(Version::kV2, kMspSetRawRc, payload, out).size; }, 1000),
         "instr");
  Parser parser;
  const std::uint8_t ack[] = {0x24, 0x4d, 0x3e, 0x03, 0x01, 0x00, 0x01, 0x31, 0x32};
  report("msp_parse_9_byte_reply",
         instructions_per_call(
             [&] {
               for (const std::uint8_t b : ack) sink = static_cast<std::size_t>(parser.feed(b));
             },
             1000),
         "instr");
  (void)sink;
}

}  // namespace radavoid::bench
