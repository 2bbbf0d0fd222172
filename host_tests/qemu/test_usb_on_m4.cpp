// The portable USB CDC-ACM function on the emulated Cortex-M4F: descriptor
// sizes and fields built by the target's code, the control requests of an
// enumeration, line coding, and the SerialPort's bytes through the bulk IN
// path (the DWC2 driver itself is checked against the host's core model).
#include <array>
#include <cstdint>

#include "hal/usb/cdc_acm.hpp"
#include "qtest.hpp"

namespace {
using namespace radavoid::hal;
using namespace radavoid::hal::usb;

ControlReply req(CdcAcm& c, std::array<std::uint8_t, 64>& scratch, std::uint8_t type, std::uint8_t request,
                 std::uint16_t value, std::uint16_t index, std::uint16_t length) {
  const std::array<std::uint8_t, 8> raw{type,
                                        request,
                                        static_cast<std::uint8_t>(value),
                                        static_cast<std::uint8_t>(value >> 8U),
                                        static_cast<std::uint8_t>(index),
                                        static_cast<std::uint8_t>(index >> 8U),
                                        static_cast<std::uint8_t>(length),
                                        static_cast<std::uint8_t>(length >> 8U)};
  return c.control_setup(SetupPacket::parse(raw), scratch);
}

CdcAcm g_cdc;

void descriptors_on_target() {
  QCHECK(g_cdc.init(CdcAcmConfig{}, nullptr) == CdcStatus::kOk);
  const auto d = g_cdc.device_descriptor();
  QCHECK(d.size() == 18U && d[0] == 18U && d[1] == 1U);
  QCHECK((d[8] | (d[9] << 8U)) == 0x1209);  // pid.codes test VID/PID
  QCHECK((d[10] | (d[11] << 8U)) == 0x0001);
  const auto c = g_cdc.configuration_descriptor();
  QCHECK(c.size() == 75U);
  QCHECK((c[2] | (c[3] << 8U)) == 75);
  // Walking the descriptors by bLength lands exactly on the end.
  std::size_t pos = 0;
  int endpoints = 0;
  for (int i = 0; i < 20 && pos < c.size(); ++i) {
    if (c[pos + 1U] == 5U) ++endpoints;
    pos += c[pos];
  }
  QCHECK(pos == c.size());
  QCHECK(endpoints == 3);
}

void enumeration_on_target() {
  std::array<std::uint8_t, 64> scratch{};
  QCHECK(req(g_cdc, scratch, 0x80, 6, 0x0100, 0, 64).in.size() == 18U);
  QCHECK(req(g_cdc, scratch, 0x00, 5, 12, 0, 0).set_address == 12);
  const ControlReply s = req(g_cdc, scratch, 0x80, 6, 0x0302, 0x0409, 255);
  QCHECK(s.kind == ControlKind::kIn && s.in.size() == 2U + 2U * 26U);  // "radavoid Position2Go radar"
  QCHECK(req(g_cdc, scratch, 0x00, 9, 1, 0, 0).configuration_changed);
  QCHECK(req(g_cdc, scratch, 0x21, 0x20, 0, 0, 7).kind == ControlKind::kOut);
  const std::array<std::uint8_t, 7> coding{0x00, 0x84, 0x03, 0x00, 0, 0, 8};  // 230 400 8N1
  QCHECK(g_cdc.control_out_done(coding));
  QCHECK(g_cdc.line_coding().rate_bps == 230400U);
  QCHECK(req(g_cdc, scratch, 0x21, 0x22, 1, 0, 0).kind == ControlKind::kNoData);
  QCHECK(g_cdc.host_connected());
  QCHECK(req(g_cdc, scratch, 0x40, 1, 0, 0, 0).kind == ControlKind::kStall);
}

void serial_on_target() {
  std::array<std::uint8_t, 300> msg{};
  for (std::size_t i = 0; i < msg.size(); ++i) msg[i] = static_cast<std::uint8_t>(i * 3U);
  QCHECK(g_cdc.write(msg) == SerialStatus::kOk);
  std::array<std::uint8_t, 128> pkt{};
  std::size_t got = 0;
  bool same = true;
  for (int i = 0; i < 5; ++i) {
    const std::size_t n = g_cdc.take_in(pkt);
    for (std::size_t k = 0; k < n; ++k) same = same && pkt[k] == msg[got + k];
    got += n;
  }
  QCHECK(got == msg.size());
  QCHECK(same);
  const std::array<std::uint8_t, 5> out{5, 4, 3, 2, 1};
  g_cdc.put_out(out);
  std::array<std::uint8_t, 8> rx{};
  QCHECK(g_cdc.read(rx) == 5U);
  QCHECK(rx[0] == 5U && rx[4] == 1U);
  g_cdc.disconnected();
  QCHECK(g_cdc.write(out) == SerialStatus::kWouldBlock);
}

}  // namespace

extern "C" int app_main() {
  descriptors_on_target();
  enumeration_on_target();
  serial_on_target();
  radavoid::qtest::finish();
}
