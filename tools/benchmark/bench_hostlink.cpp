// Host-link benchmarks on the emulated Cortex-M4F: one raw-frame record of
// the default 16 x 64 frame streamed into a port (the recording mode's cost
// per frame, the port's byte copies included), and one command frame decoded.
#include <cstdint>

#include "bench.hpp"
#include "firmware/hostlink/frame_record.hpp"
#include "firmware/hostlink/host_command.hpp"

namespace radavoid::bench {
namespace {

/// Takes every byte and forgets it (a USB ring with room to spare).
class SinkPort final : public hal::SerialPort {
 public:
  hal::SerialStatus write(std::span<const std::uint8_t> b) noexcept override {
    bytes += b.size();
    last = b.empty() ? 0 : b.back();
    return hal::SerialStatus::kOk;
  }
  [[nodiscard]] std::size_t tx_free() const noexcept override { return 1U << 20U; }
  std::size_t read(std::span<std::uint8_t>) noexcept override { return 0; }
  [[nodiscard]] hal::SerialStats stats() const noexcept override { return {}; }
  std::size_t bytes = 0;
  std::uint8_t last = 0;
};

std::uint16_t g_codes[16 * 64 * 4];

}  // namespace

void run_hostlink_benchmarks() noexcept {
  std::uint32_t x = 7;
  for (auto& c : g_codes) {
    x = x * 1664525U + 1013904223U;
    c = static_cast<std::uint16_t>(x >> 20U);
  }
  static SinkPort port;
  const hal::RawFrame f{g_codes, 16, 64, 1, 1000};
  std::uint16_t seq = 0;
  report("hostlink_record_16x64",
         instructions_per_call([&] { (void)fw::hostlink::send_frame_record(port, f, seq++); }, 20), "instr");
  port.bytes = 0;
  (void)fw::hostlink::send_frame_record(port, f, 0);
  report("hostlink_record_bytes_16x64", port.bytes, "bytes");

  static std::uint8_t frame[fw::hostlink::kMaxCommandFrameBytes];
  const std::size_t n = fw::hostlink::encode_command(1, "set pga_gain_code = 3", frame);
  static fw::hostlink::CommandDecoder decoder;
  report("hostlink_command_decode",
         instructions_per_call(
             [&] {
               for (std::size_t i = 0; i < n; ++i) (void)decoder.push(frame[i]);
             },
             100),
         "instr");
}

}  // namespace radavoid::bench
