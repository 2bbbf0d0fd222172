// The CDC-ACM function alone: descriptors byte-exact against the field
// tables of USB 2.0 chapter 9, the IAD ECN, CDC 1.2 and PSTN 1.2 (the
// expected bytes are built here from those tables), the standard and class
// request state machine, and its hal::SerialPort rules.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "hal/usb/cdc_acm.hpp"

namespace radavoid::hal::usb {
namespace {

/// One field of a descriptor table: size in bytes and value (little-endian).
struct Field {
  const char* name;
  int size;
  std::uint32_t value;
};

std::vector<std::uint8_t> table(std::initializer_list<Field> fields) {
  std::vector<std::uint8_t> out;
  for (const Field& f : fields) {
    for (int i = 0; i < f.size; ++i) out.push_back(static_cast<std::uint8_t>(f.value >> (8 * i)));
  }
  return out;
}

void append(std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  a.insert(a.end(), b.begin(), b.end());
}

std::vector<std::uint8_t> bytes(std::span<const std::uint8_t> s) {
  return {s.begin(), s.end()};
}

std::array<std::uint8_t, 8> setup_bytes(std::uint8_t type, std::uint8_t req, std::uint16_t value, std::uint16_t index,
                                        std::uint16_t length) {
  return {type,
          req,
          static_cast<std::uint8_t>(value),
          static_cast<std::uint8_t>(value >> 8),
          static_cast<std::uint8_t>(index),
          static_cast<std::uint8_t>(index >> 8),
          static_cast<std::uint8_t>(length),
          static_cast<std::uint8_t>(length >> 8)};
}

class CdcAcmTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_EQ(cdc.init(CdcAcmConfig{}, nullptr), CdcStatus::kOk); }

  ControlReply request(std::uint8_t type, std::uint8_t req, std::uint16_t value, std::uint16_t index,
                       std::uint16_t length) {
    const auto raw = setup_bytes(type, req, value, index, length);
    return cdc.control_setup(SetupPacket::parse(raw), scratch);
  }
  void configure() {
    ASSERT_EQ(request(0x00, 5, 7, 0, 0).kind, ControlKind::kNoData);
    ASSERT_EQ(request(0x00, 9, 1, 0, 0).kind, ControlKind::kNoData);
  }
  void open_port() { ASSERT_EQ(request(0x21, 0x22, 0x3, 0, 0).kind, ControlKind::kNoData); }

  CdcAcm cdc;
  std::array<std::uint8_t, 64> scratch{};
};

TEST(CdcAcmDescriptors, DeviceDescriptorMatchesUsb20Table9_8) {
  CdcAcm cdc;
  CdcAcmConfig cfg;
  cfg.vendor_id = 0xABCD;
  cfg.product_id = 0x1234;
  cfg.device_release_bcd = 0x0213;
  ASSERT_EQ(cdc.init(cfg, nullptr), CdcStatus::kOk);
  const auto expected = table({{"bLength", 1, 18},
                               {"bDescriptorType DEVICE", 1, 1},
                               {"bcdUSB 2.00", 2, 0x0200},
                               {"bDeviceClass misc (IAD)", 1, 0xEF},
                               {"bDeviceSubClass common", 1, 0x02},
                               {"bDeviceProtocol IAD", 1, 0x01},
                               {"bMaxPacketSize0", 1, 64},
                               {"idVendor", 2, 0xABCD},
                               {"idProduct", 2, 0x1234},
                               {"bcdDevice", 2, 0x0213},
                               {"iManufacturer", 1, 1},
                               {"iProduct", 1, 2},
                               {"iSerialNumber", 1, 3},
                               {"bNumConfigurations", 1, 1}});
  EXPECT_EQ(expected.size(), 18U);
  EXPECT_EQ(bytes(cdc.device_descriptor()), expected);
}

TEST(CdcAcmDescriptors, DefaultIdentityIsThePidCodesTestPid) {
  CdcAcm cdc;
  ASSERT_EQ(cdc.init(CdcAcmConfig{}, nullptr), CdcStatus::kOk);
  const auto d = cdc.device_descriptor();
  EXPECT_EQ(d[8] | (d[9] << 8), 0x1209);
  EXPECT_EQ(d[10] | (d[11] << 8), 0x0001);
}

TEST(CdcAcmDescriptors, ConfigurationMatchesUsb20IadCdc12AndPstn12Tables) {
  CdcAcm cdc;
  CdcAcmConfig cfg;
  cfg.max_power_ma = 300;
  ASSERT_EQ(cdc.init(cfg, nullptr), CdcStatus::kOk);
  std::vector<std::uint8_t> body;
  // IAD ECN table 9-Z.
  append(body, table({{"bLength", 1, 8},
                      {"bDescriptorType IAD", 1, 0x0B},
                      {"bFirstInterface", 1, 0},
                      {"bInterfaceCount", 1, 2},
                      {"bFunctionClass CDC", 1, 0x02},
                      {"bFunctionSubClass ACM", 1, 0x02},
                      {"bFunctionProtocol none", 1, 0},
                      {"iFunction", 1, 0}}));
  // USB 2.0 table 9-12: communication interface.
  append(body, table({{"bLength", 1, 9},
                      {"bDescriptorType INTERFACE", 1, 4},
                      {"bInterfaceNumber", 1, 0},
                      {"bAlternateSetting", 1, 0},
                      {"bNumEndpoints", 1, 1},
                      {"bInterfaceClass CDC", 1, 0x02},
                      {"bInterfaceSubClass ACM", 1, 0x02},
                      {"bInterfaceProtocol", 1, 0},
                      {"iInterface", 1, 0}}));
  // CDC 1.2 table 15: header.
  append(body, table({{"bFunctionLength", 1, 5},
                      {"bDescriptorType CS_INTERFACE", 1, 0x24},
                      {"bDescriptorSubtype header", 1, 0x00},
                      {"bcdCDC 1.20", 2, 0x0120}}));
  // PSTN 1.2 table 3: call management (no call management; data on interface 1).
  append(body, table({{"bFunctionLength", 1, 5},
                      {"bDescriptorType CS_INTERFACE", 1, 0x24},
                      {"bDescriptorSubtype call management", 1, 0x01},
                      {"bmCapabilities", 1, 0},
                      {"bDataInterface", 1, 1}}));
  // PSTN 1.2 table 4: abstract control management (D1: line coding, control line state).
  append(body, table({{"bFunctionLength", 1, 4},
                      {"bDescriptorType CS_INTERFACE", 1, 0x24},
                      {"bDescriptorSubtype ACM", 1, 0x02},
                      {"bmCapabilities", 1, 0x02}}));
  // CDC 1.2 table 16: union.
  append(body, table({{"bFunctionLength", 1, 5},
                      {"bDescriptorType CS_INTERFACE", 1, 0x24},
                      {"bDescriptorSubtype union", 1, 0x06},
                      {"bControlInterface", 1, 0},
                      {"bSubordinateInterface0", 1, 1}}));
  // USB 2.0 table 9-13: notification endpoint 2 IN, interrupt.
  append(body, table({{"bLength", 1, 7},
                      {"bDescriptorType ENDPOINT", 1, 5},
                      {"bEndpointAddress 2 IN", 1, 0x82},
                      {"bmAttributes interrupt", 1, 0x03},
                      {"wMaxPacketSize", 2, 16},
                      {"bInterval ms", 1, 16}}));
  // Data interface.
  append(body, table({{"bLength", 1, 9},
                      {"bDescriptorType INTERFACE", 1, 4},
                      {"bInterfaceNumber", 1, 1},
                      {"bAlternateSetting", 1, 0},
                      {"bNumEndpoints", 1, 2},
                      {"bInterfaceClass CDC data", 1, 0x0A},
                      {"bInterfaceSubClass", 1, 0},
                      {"bInterfaceProtocol", 1, 0},
                      {"iInterface", 1, 0}}));
  append(body, table({{"bLength", 1, 7},
                      {"bDescriptorType ENDPOINT", 1, 5},
                      {"bEndpointAddress 1 OUT", 1, 0x01},
                      {"bmAttributes bulk", 1, 0x02},
                      {"wMaxPacketSize", 2, 64},
                      {"bInterval", 1, 0}}));
  append(body, table({{"bLength", 1, 7},
                      {"bDescriptorType ENDPOINT", 1, 5},
                      {"bEndpointAddress 1 IN", 1, 0x81},
                      {"bmAttributes bulk", 1, 0x02},
                      {"wMaxPacketSize", 2, 64},
                      {"bInterval", 1, 0}}));
  // USB 2.0 table 9-10: configuration, wTotalLength over everything.
  auto expected = table({{"bLength", 1, 9},
                         {"bDescriptorType CONFIGURATION", 1, 2},
                         {"wTotalLength", 2, static_cast<std::uint32_t>(9 + body.size())},
                         {"bNumInterfaces", 1, 2},
                         {"bConfigurationValue", 1, 1},
                         {"iConfiguration", 1, 0},
                         {"bmAttributes bus powered (D7 reserved 1)", 1, 0x80},
                         {"bMaxPower 2 mA units", 1, 300 / 2}});
  append(expected, body);
  EXPECT_EQ(bytes(cdc.configuration_descriptor()), expected);
}

TEST(CdcAcmDescriptors, StringsAreUtf16LeWithLanguageList) {
  CdcAcm cdc;
  CdcAcmConfig cfg;
  cfg.manufacturer = "Ab";
  cfg.product = "radar x";
  cfg.serial = "42";
  ASSERT_EQ(cdc.init(cfg, nullptr), CdcStatus::kOk);
  std::array<std::uint8_t, 64> out{};
  ASSERT_EQ(cdc.string_descriptor(0, out), 4U);
  EXPECT_EQ(std::vector<std::uint8_t>(out.begin(), out.begin() + 4), (std::vector<std::uint8_t>{4, 3, 0x09, 0x04}));
  for (const auto& [index, text] : {std::pair<int, std::string>{1, "Ab"}, {2, "radar x"}, {3, "42"}}) {
    std::vector<std::uint8_t> expected{static_cast<std::uint8_t>(2 + 2 * text.size()), 3};
    for (const char c : text) {
      expected.push_back(static_cast<std::uint8_t>(c));  // UTF-16LE code unit of an ASCII character
      expected.push_back(0);
    }
    const std::size_t n = cdc.string_descriptor(static_cast<std::uint8_t>(index), out);
    EXPECT_EQ(std::vector<std::uint8_t>(out.begin(), out.begin() + static_cast<long>(n)), expected) << index;
  }
  EXPECT_EQ(cdc.string_descriptor(4, out), 0U);
}

TEST(CdcAcmDescriptors, BadIdentityIsRefused) {
  CdcAcm cdc;
  CdcAcmConfig cfg;
  cfg.product = "";
  EXPECT_EQ(cdc.init(cfg, nullptr), CdcStatus::kBadString);
  cfg = CdcAcmConfig{};
  cfg.serial = std::string_view("0123456789012345678901234567890123");  // 34 > 31 characters
  EXPECT_EQ(cdc.init(cfg, nullptr), CdcStatus::kBadString);
  cfg = CdcAcmConfig{};
  cfg.manufacturer = "caf\xC3\xA9";  // not ASCII
  EXPECT_EQ(cdc.init(cfg, nullptr), CdcStatus::kBadString);
  cfg = CdcAcmConfig{};
  cfg.max_power_ma = 502;
  EXPECT_EQ(cdc.init(cfg, nullptr), CdcStatus::kBadPower);
  cfg = CdcAcmConfig{};
  cfg.vendor_id = 0;
  EXPECT_EQ(cdc.init(cfg, nullptr), CdcStatus::kBadVendorId);
}

TEST_F(CdcAcmTest, GetDescriptorIsCutToWLength) {
  const ControlReply r = request(0x80, 6, 0x0100, 0, 8);
  ASSERT_EQ(r.kind, ControlKind::kIn);
  EXPECT_EQ(r.in.size(), 8U);
  const ControlReply c = request(0x80, 6, 0x0200, 0, 0xFF);
  ASSERT_EQ(c.kind, ControlKind::kIn);
  EXPECT_EQ(c.in.size(), kConfigurationDescriptorBytes);
}

TEST_F(CdcAcmTest, DeviceQualifierAndUnknownDescriptorsStall) {
  EXPECT_EQ(request(0x80, 6, 0x0600, 0, 10).kind, ControlKind::kStall);  // full-speed only (9.6.2)
  EXPECT_EQ(request(0x80, 6, 0x0305, 0x0409, 255).kind, ControlKind::kStall);
  EXPECT_EQ(request(0x80, 6, 0x0201, 0, 255).kind, ControlKind::kStall);  // configuration index 1
  EXPECT_EQ(cdc.cdc_stats().stalled_requests, 3U);
}

TEST_F(CdcAcmTest, SetAddressRangeAndDirection) {
  ControlReply r = request(0x00, 5, 127, 0, 0);
  EXPECT_EQ(r.kind, ControlKind::kNoData);
  EXPECT_EQ(r.set_address, 127);
  EXPECT_EQ(request(0x00, 5, 128, 0, 0).kind, ControlKind::kStall);
  EXPECT_EQ(request(0x80, 5, 3, 0, 0).kind, ControlKind::kStall);
  EXPECT_EQ(request(0x00, 5, 3, 0, 1).kind, ControlKind::kStall);
}

TEST_F(CdcAcmTest, SetConfigurationOneAndBackToZero) {
  ControlReply r = request(0x00, 9, 1, 0, 0);
  ASSERT_EQ(r.kind, ControlKind::kNoData);
  EXPECT_TRUE(r.configuration_changed);
  EXPECT_EQ(r.configuration, 1);
  EXPECT_EQ(cdc.configuration(), 1);
  const ControlReply g = request(0x80, 8, 0, 0, 1);
  ASSERT_EQ(g.kind, ControlKind::kIn);
  EXPECT_EQ(g.in[0], 1);
  EXPECT_EQ(request(0x00, 9, 2, 0, 0).kind, ControlKind::kStall);
  r = request(0x00, 9, 0, 0, 0);
  EXPECT_TRUE(r.configuration_changed);
  EXPECT_EQ(cdc.configuration(), 0);
}

TEST_F(CdcAcmTest, ClassRequestsNeedTheConfiguredState) {
  EXPECT_EQ(request(0xA1, 0x21, 0, 0, 7).kind, ControlKind::kStall);
  configure();
  EXPECT_EQ(request(0xA1, 0x21, 0, 0, 7).kind, ControlKind::kIn);
}

TEST_F(CdcAcmTest, SetLineCodingThenGetLineCodingReturnsIt) {
  configure();
  const ControlReply r = request(0x21, 0x20, 0, 0, 7);
  ASSERT_EQ(r.kind, ControlKind::kOut);
  EXPECT_EQ(r.out_length, 7);
  // PSTN table 17: 921 600 bps, 2 stop bits, even parity, 7 data bits.
  const std::array<std::uint8_t, 7> coding{0x00, 0x10, 0x0E, 0x00, 2, 2, 7};
  EXPECT_TRUE(cdc.control_out_done(coding));
  EXPECT_EQ(cdc.line_coding().rate_bps, 921600U);
  const ControlReply g = request(0xA1, 0x21, 0, 0, 7);
  ASSERT_EQ(g.kind, ControlKind::kIn);
  EXPECT_EQ(bytes(g.in), bytes(coding));
}

TEST_F(CdcAcmTest, MalformedLineCodingIsRejectedAndKeepsTheOldOne) {
  configure();
  const LineCoding before = cdc.line_coding();
  EXPECT_EQ(request(0x21, 0x20, 0, 0, 6).kind, ControlKind::kStall);                                  // wrong wLength
  for (const std::array<std::uint8_t, 7> bad : {std::array<std::uint8_t, 7>{0, 0, 0, 0, 0, 0, 8},     // rate 0
                                                std::array<std::uint8_t, 7>{0, 1, 0, 0, 3, 0, 8},     // stop bits
                                                std::array<std::uint8_t, 7>{0, 1, 0, 0, 0, 5, 8},     // parity
                                                std::array<std::uint8_t, 7>{0, 1, 0, 0, 0, 0, 9}}) {  // data bits
    ASSERT_EQ(request(0x21, 0x20, 0, 0, 7).kind, ControlKind::kOut);
    EXPECT_FALSE(cdc.control_out_done(bad));
  }
  EXPECT_EQ(cdc.line_coding().rate_bps, before.rate_bps);
  EXPECT_EQ(cdc.line_coding().data_bits, before.data_bits);
  // Data without a pending SET_LINE_CODING is refused too.
  const std::array<std::uint8_t, 7> good{0x00, 0xC2, 0x01, 0x00, 0, 0, 8};
  EXPECT_FALSE(cdc.control_out_done(good));
}

TEST_F(CdcAcmTest, ControlLineStateSetsDtrAndRts) {
  configure();
  EXPECT_EQ(request(0x21, 0x22, 0x1, 0, 0).kind, ControlKind::kNoData);
  EXPECT_TRUE(cdc.dtr());
  EXPECT_FALSE(cdc.rts());
  EXPECT_EQ(request(0x21, 0x22, 0x2, 0, 0).kind, ControlKind::kNoData);
  EXPECT_FALSE(cdc.dtr());
  EXPECT_TRUE(cdc.rts());
  EXPECT_EQ(request(0x21, 0x22, 0x4, 0, 0).kind, ControlKind::kStall);  // reserved bits
  EXPECT_EQ(request(0x21, 0x22, 0x1, 1, 0).kind, ControlKind::kStall);  // data interface, not communication
}

TEST_F(CdcAcmTest, EndpointHaltSetClearAndStatus) {
  configure();
  ControlReply r = request(0x02, 3, 0, 0x81, 0);
  ASSERT_EQ(r.kind, ControlKind::kNoData);
  EXPECT_TRUE(r.halt_changed && r.halt);
  EXPECT_EQ(r.halt_endpoint, 0x81);
  ControlReply s = request(0x82, 0, 0, 0x81, 2);
  ASSERT_EQ(s.kind, ControlKind::kIn);
  EXPECT_EQ(s.in[0], 1);
  r = request(0x02, 1, 0, 0x81, 0);
  EXPECT_TRUE(r.halt_changed && !r.halt);
  s = request(0x82, 0, 0, 0x81, 2);
  EXPECT_EQ(s.in[0], 0);
  EXPECT_EQ(request(0x02, 3, 0, 0x83, 0).kind, ControlKind::kStall);  // no such endpoint
}

TEST_F(CdcAcmTest, WritesRefusedUntilConfiguredAndOpened) {
  const std::array<std::uint8_t, 3> msg{1, 2, 3};
  EXPECT_EQ(cdc.write(msg), SerialStatus::kWouldBlock);
  EXPECT_EQ(cdc.tx_free(), 0U);
  configure();
  EXPECT_EQ(cdc.write(msg), SerialStatus::kWouldBlock);  // DTR not yet set
  open_port();
  EXPECT_EQ(cdc.write(msg), SerialStatus::kOk);
  EXPECT_EQ(cdc.in_pending(), 3U);
  EXPECT_EQ(cdc.stats().writes_refused, 2U);
  EXPECT_EQ(cdc.stats().bytes_written, 3U);
}

TEST_F(CdcAcmTest, WithoutRequireDtrConfiguredIsEnough) {
  CdcAcmConfig cfg;
  cfg.require_dtr = false;
  ASSERT_EQ(cdc.init(cfg, nullptr), CdcStatus::kOk);
  configure();
  const std::array<std::uint8_t, 1> msg{7};
  EXPECT_EQ(cdc.write(msg), SerialStatus::kOk);
}

TEST_F(CdcAcmTest, WriteIsAllOrNothingWhenTheHostDoesNotRead) {
  configure();
  open_port();
  const std::size_t size = kUsbCdcTxBufferBytes * 2U / 5U;  // two fit, a third does not
  std::vector<std::uint8_t> chunk(size, 0x55);
  EXPECT_EQ(cdc.write(chunk), SerialStatus::kOk);
  EXPECT_EQ(cdc.write(chunk), SerialStatus::kOk);
  EXPECT_EQ(cdc.tx_free(), kUsbCdcTxBufferBytes - 2U * size);
  EXPECT_EQ(cdc.write(chunk), SerialStatus::kWouldBlock);  // no partial write
  EXPECT_EQ(cdc.in_pending(), 2U * size);
  std::array<std::uint8_t, 128> pkt{};
  EXPECT_EQ(cdc.take_in(pkt), 128U);
  EXPECT_EQ(cdc.in_pending(), 2U * size - 128U);
}

TEST_F(CdcAcmTest, BytesSurviveTheRingBuffersWrapAround) {
  configure();
  open_port();
  const std::size_t lead = kUsbCdcTxBufferBytes - 548U;
  std::vector<std::uint8_t> first(lead, 0x11);
  ASSERT_EQ(cdc.write(first), SerialStatus::kOk);
  std::vector<std::uint8_t> sink(lead);
  ASSERT_EQ(cdc.take_in(sink), lead);
  std::vector<std::uint8_t> second(1000);
  for (std::size_t i = 0; i < second.size(); ++i) second[i] = static_cast<std::uint8_t>(i * 13U + 1U);
  ASSERT_EQ(cdc.write(second), SerialStatus::kOk);  // crosses the end of the ring (548 bytes before it)
  std::vector<std::uint8_t> got(1000);
  ASSERT_EQ(cdc.take_in(std::span<std::uint8_t>(got).first(300)), 300U);
  ASSERT_EQ(cdc.take_in(std::span<std::uint8_t>(got).subspan(300)), 700U);
  EXPECT_EQ(got, second);
  // Receive side: 400 + 300 bytes through the 512-byte ring.
  std::vector<std::uint8_t> rx_a(400, 0x22), rx_b(300);
  for (std::size_t i = 0; i < rx_b.size(); ++i) rx_b[i] = static_cast<std::uint8_t>(i * 5U);
  cdc.put_out(rx_a);
  std::vector<std::uint8_t> tmp(400);
  ASSERT_EQ(cdc.read(tmp), 400U);
  cdc.put_out(rx_b);
  std::vector<std::uint8_t> rx_got(300);
  ASSERT_EQ(cdc.read(rx_got), 300U);
  EXPECT_EQ(rx_got, rx_b);
  const std::array<std::uint8_t, 0> none{};
  EXPECT_EQ(cdc.write(none), SerialStatus::kOk);
  EXPECT_EQ(cdc.read(std::span<std::uint8_t>{}), 0U);
}

TEST_F(CdcAcmTest, ClosingResetOrUnplugDropsQueuedBytes) {
  configure();
  open_port();
  const std::array<std::uint8_t, 10> msg{};
  ASSERT_EQ(cdc.write(msg), SerialStatus::kOk);
  ASSERT_EQ(request(0x21, 0x22, 0x0, 0, 0).kind, ControlKind::kNoData);  // DTR dropped: port closed
  EXPECT_EQ(cdc.in_pending(), 0U);
  open_port();
  ASSERT_EQ(cdc.write(msg), SerialStatus::kOk);
  cdc.disconnected();
  EXPECT_EQ(cdc.in_pending(), 0U);
  EXPECT_EQ(cdc.configuration(), 0);
  EXPECT_EQ(cdc.write(msg), SerialStatus::kWouldBlock);
  EXPECT_EQ(cdc.cdc_stats().bytes_dropped, 20U);
  EXPECT_EQ(cdc.cdc_stats().disconnects, 1U);
}

TEST_F(CdcAcmTest, SuspendRefusesWritesUntilResume) {
  configure();
  open_port();
  const std::array<std::uint8_t, 4> msg{};
  cdc.suspended();
  EXPECT_EQ(cdc.write(msg), SerialStatus::kWouldBlock);
  cdc.resumed();
  EXPECT_EQ(cdc.write(msg), SerialStatus::kOk);
}

TEST_F(CdcAcmTest, ReceivedBytesAreReadInOrderAndOverflowIsCounted) {
  std::vector<std::uint8_t> data(kUsbCdcRxBufferBytes + 10);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(i * 7U);
  cdc.put_out(std::span<const std::uint8_t>(data).first(64));
  EXPECT_EQ(cdc.out_room(), kUsbCdcRxBufferBytes - 64U);
  cdc.put_out(std::span<const std::uint8_t>(data).subspan(64));
  EXPECT_EQ(cdc.stats().rx_overflows, 10U);
  std::vector<std::uint8_t> got(kUsbCdcRxBufferBytes + 10);
  EXPECT_EQ(cdc.read(got), kUsbCdcRxBufferBytes);
  got.resize(kUsbCdcRxBufferBytes);
  data.resize(kUsbCdcRxBufferBytes);
  EXPECT_EQ(got, data);
}

}  // namespace
}  // namespace radavoid::hal::usb
