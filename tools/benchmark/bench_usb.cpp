// Instruction counts of the USB CDC-ACM function's per-byte paths on the
// emulated Cortex-M4F: a log frame written by the main loop, the bulk IN
// interrupt taking two packets, a received packet, and a GET_DESCRIPTOR.
// (The DWC2 driver's register accesses are not counted: the RAM register
// bank cannot model the core; see the host tests.)
#include <array>

#include "bench.hpp"
#include "hal/usb/cdc_acm.hpp"

namespace radavoid::bench {

void run_usb_benchmarks() noexcept {
  using namespace hal::usb;
  static CdcAcm cdc;
  if (cdc.init(CdcAcmConfig{}, nullptr) != CdcStatus::kOk) return;
  std::array<std::uint8_t, 64> scratch{};
  const auto setup = [&](std::uint8_t type, std::uint8_t req, std::uint16_t value, std::uint16_t length) {
    const std::array<std::uint8_t, 8> raw{
        type, req, static_cast<std::uint8_t>(value),  static_cast<std::uint8_t>(value >> 8U),
        0,    0,   static_cast<std::uint8_t>(length), static_cast<std::uint8_t>(length >> 8U)};
    return cdc.control_setup(SetupPacket::parse(raw), scratch);
  };
  (void)setup(0x00, 9, 1, 0);
  (void)setup(0x21, 0x22, 1, 0);
  static std::array<std::uint8_t, 64> frame{};
  static std::array<std::uint8_t, 128> packets{};
  volatile std::size_t sink = 0;
  report("usb_cdc_write_64_bytes_and_take_in",
         instructions_per_call(
             [&] {
               (void)cdc.write(frame);
               sink = cdc.take_in(packets);
             },
             200),
         "instr");
  report("usb_cdc_put_out_64_and_read",
         instructions_per_call(
             [&] {
               cdc.put_out(frame);
               sink = cdc.read(packets);
             },
             200),
         "instr");
  report("usb_cdc_get_config_descriptor",
         instructions_per_call([&] { sink = setup(0x80, 6, 0x0200, 255).in.size(); }, 200), "instr");
  report("usb_cdc_ram_bytes", sizeof(CdcAcm), "bytes");
  (void)sink;
}

}  // namespace radavoid::bench
