// The USB0 device driver and the CDC-ACM class against the emulated DWC2
// core (dwc2_model.hpp): core set-up, FIFO sizes, enumeration from bus
// reset to configured as a host performs it, bulk data both ways through
// the class's hal::SerialPort, flow control, suspend/resume, unplug and
// re-plug.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "firmware/log/log_records.hpp"
#include "hal/cortex_m/system_registers.hpp"
#include "hal/usb/cdc_acm.hpp"
#include "hal/xmc4700/emulator/dwc2_model.hpp"
#include "hal/xmc4700/emulator/register_file.hpp"
#include "hal/xmc4700/regs/usb0.hpp"
#include "hal/xmc4700/usb0_device.hpp"
#include "hal/xmc4700/usb_clock.hpp"

namespace radavoid::hal::xmc4700 {
namespace {

using emulator::Dwc2Model;
using emulator::RegisterFile;
using Handshake = Dwc2Model::Handshake;

std::array<std::uint8_t, 8> setup(std::uint8_t type, std::uint8_t req, std::uint16_t value, std::uint16_t index,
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

class Usb0Test : public ::testing::Test {
 protected:
  Usb0Test() : model((RegisterFile::get().reset(), RegisterFile::get())) {}

  void SetUp() override {
    ASSERT_EQ(cdc.init(cdc_config, &dev), usb::CdcStatus::kOk);
    model.plug();
    Usb0Config cfg;
    cfg.enable_irq = false;
    ASSERT_EQ(dev.init(cfg, cdc), Usb0Status::kOk);
    irq();
  }

  /// The USB0 interrupt is level-triggered: it is taken again while an
  /// enabled event is pending (bounded here).
  void irq() {
    auto& rf = RegisterFile::get();
    for (int i = 0; i < 8; ++i) {
      dev.on_interrupt();
      if ((rf.read(0x50040014U) & rf.read(0x50040018U)) == 0U) return;
    }
    ADD_FAILURE() << "interrupt still pending after 8 entries";
  }

  /// A control read as a host does it: SETUP, IN packets until a short one
  /// (or wLength), then the zero-length OUT status. nullopt on STALL.
  std::optional<std::vector<std::uint8_t>> control_in(const std::array<std::uint8_t, 8>& s) {
    EXPECT_TRUE(model.setup(s));
    irq();
    const std::size_t w_length = static_cast<std::size_t>(s[6] | (s[7] << 8));
    std::vector<std::uint8_t> data;
    for (int i = 0; i < 40; ++i) {
      const auto r = model.in(0);
      irq();
      if (r.handshake == Handshake::kStall) return std::nullopt;
      if (r.handshake == Handshake::kNak) {
        ADD_FAILURE() << "EP0 IN NAK during the data stage";
        return std::nullopt;
      }
      data.insert(data.end(), r.data.begin(), r.data.end());
      if (r.data.size() < 64U || data.size() >= w_length) break;
    }
    EXPECT_EQ(model.out(0, {}), Handshake::kAck) << "status stage";
    irq();
    return data;
  }
  /// A control write: SETUP, OUT data, then the zero-length IN status. False on STALL.
  bool control_out(const std::array<std::uint8_t, 8>& s, std::span<const std::uint8_t> data) {
    EXPECT_TRUE(model.setup(s));
    irq();
    const Handshake h = model.out(0, data);
    irq();
    if (h == Handshake::kStall) return false;
    EXPECT_EQ(h, Handshake::kAck);
    const auto st = model.in(0);
    irq();
    if (st.handshake == Handshake::kStall) return false;
    EXPECT_EQ(st.handshake, Handshake::kAck);
    EXPECT_TRUE(st.data.empty());
    return true;
  }
  /// A request without data: SETUP, zero-length IN status. False on STALL.
  bool control_nodata(const std::array<std::uint8_t, 8>& s) {
    EXPECT_TRUE(model.setup(s));
    irq();
    const auto st = model.in(0);
    irq();
    if (st.handshake == Handshake::kStall) return false;
    EXPECT_EQ(st.handshake, Handshake::kAck);
    EXPECT_TRUE(st.data.empty());
    return true;
  }

  /// What Linux does when the device appears and a terminal opens the port.
  void enumerate_and_open(std::uint8_t address = 9) {
    model.bus_reset();
    irq();
    const auto head = control_in(setup(0x80, 6, 0x0100, 0, 64));
    ASSERT_TRUE(head.has_value());
    ASSERT_EQ(head->size(), 18U);
    model.bus_reset();
    irq();
    ASSERT_TRUE(control_nodata(setup(0x00, 5, address, 0, 0)));
    ASSERT_EQ(model.address(), address);
    ASSERT_TRUE(control_in(setup(0x80, 6, 0x0100, 0, 18)).has_value());
    ASSERT_TRUE(control_in(setup(0x80, 6, 0x0200, 0, 9)).has_value());
    const auto config = control_in(setup(0x80, 6, 0x0200, 0, 255));
    ASSERT_TRUE(config.has_value());
    ASSERT_EQ(config->size(), usb::kConfigurationDescriptorBytes);
    ASSERT_TRUE(control_in(setup(0x80, 6, 0x0300, 0, 255)).has_value());
    ASSERT_TRUE(control_in(setup(0x80, 6, 0x0302, 0x0409, 255)).has_value());
    ASSERT_TRUE(control_nodata(setup(0x00, 9, 1, 0, 0)));
    ASSERT_EQ(dev.state(), Usb0State::kConfigured);
    const std::array<std::uint8_t, 7> coding{0x00, 0xC2, 0x01, 0x00, 0, 0, 8};  // 115200 8N1
    ASSERT_TRUE(control_out(setup(0x21, 0x20, 0, 0, 7), coding));
    ASSERT_TRUE(control_nodata(setup(0x21, 0x22, 0x3, 0, 0)));  // DTR | RTS
    ASSERT_TRUE(cdc.host_connected());
  }

  /// Bulk IN packets until the endpoint NAKs (interrupts served in between).
  std::vector<std::vector<std::uint8_t>> drain_in(int max_packets = 100) {
    std::vector<std::vector<std::uint8_t>> packets;
    for (int i = 0; i < max_packets; ++i) {
      const auto r = model.in(1);
      irq();
      if (r.handshake != Handshake::kAck) break;
      packets.push_back(r.data);
    }
    return packets;
  }

  usb::CdcAcmConfig cdc_config{};
  Dwc2Model model;
  usb::CdcAcm cdc;
  Usb0Device dev;
};

TEST_F(Usb0Test, InitResetsTheCoreAndForcesFullSpeedDeviceMode) {
  auto& rf = RegisterFile::get();
  EXPECT_EQ(model.core_resets, 1U);
  EXPECT_EQ(rf.peek(0x5004000CU) & ((1U << 30) | (1U << 6)), (1U << 30) | (1U << 6));  // ForceDevMode, PHYSel
  EXPECT_EQ(rf.peek(0x50040800U) & 3U, 3U);                                            // DevSpd full speed 48 MHz
  // 25 ms for the forced device mode to take effect, after GUSBCFG and before DCFG.
  long gusbcfg = rf.first_write(0x5004000CU), dcfg = rf.first_write(0x50040800U), waited = -1;
  for (long i = gusbcfg; i < dcfg && i >= 0; ++i) {
    const auto& a = rf.log[static_cast<std::size_t>(i)];
    if (a.kind == emulator::Access::Kind::kDelay && a.value >= 25000U) waited = i;
  }
  EXPECT_NE(waited, -1);
  EXPECT_EQ(rf.peek(0x50040008U) & 1U, 1U);         // global interrupt mask
  EXPECT_EQ(rf.peek(0x50040008U) & (1U << 5), 0U);  // no DMA: slave mode
  EXPECT_TRUE(model.pulled_up());
  EXPECT_EQ(dev.state(), Usb0State::kPowered);
  // USB0 released from reset (PR2 bit 7) and the PHY and VBUS comparators powered.
  EXPECT_NE(rf.first_write(0x5000442CU), -1);
  EXPECT_EQ(rf.peek(0x50004424U) & (1U << 7), 0U);
  EXPECT_EQ(rf.peek(0x50004204U) & ((1U << 16) | (1U << 17)), (1U << 16) | (1U << 17));
}

TEST_F(Usb0Test, FifosAreDisjointAndInsideTheFifoRam) {
  EXPECT_EQ(model.fifo_layout_error(), "");
  EXPECT_EQ(model.tx_fifo_depth(1) * 4U, 128U);  // two bulk packets
  EXPECT_EQ(model.tx_fifo_depth(0) * 4U, 64U);
  enumerate_and_open();
  EXPECT_EQ(model.fifo_layout_error(), "");  // also with endpoints 1 and 2 active
}

TEST(Usb0Init, RefusesACoreWithTooLittleFifoRam) {
  RegisterFile::get().reset();
  Dwc2Model small(RegisterFile::get(), 100);
  usb::CdcAcm cdc;
  Usb0Device dev;
  ASSERT_EQ(cdc.init(usb::CdcAcmConfig{}, &dev), usb::CdcStatus::kOk);
  Usb0Config cfg;
  cfg.enable_irq = false;
  EXPECT_EQ(dev.init(cfg, cdc), Usb0Status::kFifoRamTooSmall);
  EXPECT_EQ(dev.state(), Usb0State::kOff);
  dev.on_interrupt();  // harmless
}

TEST(Usb0Init, CoreResetThatNeverEndsIsATimeoutNotAHang) {
  RegisterFile::get().reset();
  RegisterFile::get().read_hook = [](std::uintptr_t a) -> std::optional<std::uint32_t> {
    if (a == 0x50040010U) return (1U << 31) | 1U;  // AHB idle, CSftRst stuck
    return std::nullopt;
  };
  usb::CdcAcm cdc;
  Usb0Device dev;
  ASSERT_EQ(cdc.init(usb::CdcAcmConfig{}, &dev), usb::CdcStatus::kOk);
  Usb0Config cfg;
  cfg.enable_irq = false;
  EXPECT_EQ(dev.init(cfg, cdc), Usb0Status::kCoreResetTimeout);
  RegisterFile::get().reset();
}

TEST_F(Usb0Test, EnumerationFromResetToConfigured) {
  enumerate_and_open(42);
  auto& rf = RegisterFile::get();
  EXPECT_EQ(model.address(), 42);
  // Endpoint 1 IN: active bulk, 64 bytes, TX FIFO 1; 1 OUT: active bulk; 2 IN: active interrupt, TX FIFO 2.
  const std::uint32_t in1 = rf.peek(0x50040920U);
  EXPECT_NE(in1 & (1U << 15), 0U);
  EXPECT_EQ((in1 >> 18) & 3U, 2U);
  EXPECT_EQ(in1 & 0x7FFU, 64U);
  EXPECT_EQ((in1 >> 22) & 0xFU, 1U);
  const std::uint32_t out1 = rf.peek(0x50040B20U);
  EXPECT_NE(out1 & (1U << 15), 0U);
  EXPECT_EQ((out1 >> 18) & 3U, 2U);
  EXPECT_NE(out1 & (1U << 31), 0U);  // armed for the host's data
  const std::uint32_t in2 = rf.peek(0x50040940U);
  EXPECT_EQ((in2 >> 18) & 3U, 3U);
  EXPECT_EQ(in2 & 0x7FFU, 16U);
  EXPECT_EQ((in2 >> 22) & 0xFU, 2U);
  EXPECT_EQ(cdc.line_coding().rate_bps, 115200U);
  EXPECT_EQ(dev.stats().bus_resets, 2U);
  EXPECT_EQ(model.tx_overflows, 0U);
  EXPECT_EQ(model.rx_underflows, 0U);
}

TEST_F(Usb0Test, DescriptorsArriveAsTheClassBuildsThem) {
  model.bus_reset();
  irq();
  const auto dev_desc = control_in(setup(0x80, 6, 0x0100, 0, 18));
  ASSERT_TRUE(dev_desc.has_value());
  EXPECT_EQ(*dev_desc, std::vector<std::uint8_t>(cdc.device_descriptor().begin(), cdc.device_descriptor().end()));
  const auto conf = control_in(setup(0x80, 6, 0x0200, 0, 255));  // 75 bytes: a 64-byte and an 11-byte packet
  ASSERT_TRUE(conf.has_value());
  EXPECT_EQ(*conf,
            std::vector<std::uint8_t>(cdc.configuration_descriptor().begin(), cdc.configuration_descriptor().end()));
}

TEST_F(Usb0Test, ControlReadEndingOnAPacketBoundaryGetsAZeroLengthPacket) {
  cdc_config.product = "0123456789012345678901234567890";  // 31 characters: a 64-byte descriptor
  ASSERT_EQ(cdc.init(cdc_config, &dev), usb::CdcStatus::kOk);
  model.bus_reset();
  irq();
  ASSERT_TRUE(model.setup(setup(0x80, 6, 0x0302, 0x0409, 255)));
  irq();
  const auto first = model.in(0);
  irq();
  ASSERT_EQ(first.handshake, Handshake::kAck);
  EXPECT_EQ(first.data.size(), 64U);
  const auto zlp = model.in(0);
  irq();
  ASSERT_EQ(zlp.handshake, Handshake::kAck);
  EXPECT_TRUE(zlp.data.empty());
  EXPECT_EQ(model.out(0, {}), Handshake::kAck);
  irq();
  // With wLength 64 exactly, no zero-length packet: the status stage follows.
  ASSERT_TRUE(model.setup(setup(0x80, 6, 0x0302, 0x0409, 64)));
  irq();
  EXPECT_EQ(model.in(0).data.size(), 64U);
  irq();
  EXPECT_EQ(model.in(0).handshake, Handshake::kNak);
  EXPECT_EQ(model.out(0, {}), Handshake::kAck);
  irq();
}

TEST_F(Usb0Test, UnknownRequestStallsAndTheNextSetupWorks) {
  model.bus_reset();
  irq();
  EXPECT_FALSE(control_in(setup(0x80, 6, 0x0600, 0, 10)).has_value());  // device qualifier
  EXPECT_FALSE(control_nodata(setup(0x40, 0x55, 0, 0, 0)));             // vendor request
  EXPECT_EQ(dev.stats().ep0_stalls, 2U);
  EXPECT_TRUE(control_in(setup(0x80, 6, 0x0100, 0, 18)).has_value());
}

TEST_F(Usb0Test, BadLineCodingStallsTheStatusStage) {
  enumerate_and_open();
  const std::array<std::uint8_t, 7> bad{0x00, 0xC2, 0x01, 0x00, 7, 0, 8};  // bCharFormat 7
  EXPECT_FALSE(control_out(setup(0x21, 0x20, 0, 0, 7), bad));
  EXPECT_EQ(cdc.line_coding().stop_bits, 0);
  const auto got = control_in(setup(0xA1, 0x21, 0, 0, 7));
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ((*got)[4], 0);
}

TEST_F(Usb0Test, WrittenBytesArriveInBulkInPackets) {
  enumerate_and_open();
  std::vector<std::uint8_t> msg(200);
  for (std::size_t i = 0; i < msg.size(); ++i) msg[i] = static_cast<std::uint8_t>(i ^ 0x5A);
  ASSERT_EQ(cdc.write(msg), SerialStatus::kOk);
  const auto packets = drain_in();
  std::vector<std::uint8_t> got;
  for (const auto& p : packets) {
    EXPECT_LE(p.size(), 64U);
    got.insert(got.end(), p.begin(), p.end());
  }
  EXPECT_EQ(got, msg);
  ASSERT_EQ(packets.size(), 4U);  // 64 + 64 + 64 + 8: the short packet ends the transfer
  EXPECT_EQ(packets.back().size(), 8U);
  EXPECT_EQ(model.tx_overflows, 0U);
}

TEST_F(Usb0Test, TransferOfWholePacketsEndsWithAZeroLengthPacket) {
  enumerate_and_open();
  const std::vector<std::uint8_t> msg(128, 0xA5);
  ASSERT_EQ(cdc.write(msg), SerialStatus::kOk);
  const auto packets = drain_in();
  ASSERT_EQ(packets.size(), 3U);
  EXPECT_EQ(packets[0].size(), 64U);
  EXPECT_EQ(packets[1].size(), 64U);
  EXPECT_TRUE(packets[2].empty());
}

TEST_F(Usb0Test, BulkOutPacketsAreReadInOrder) {
  enumerate_and_open();
  std::vector<std::uint8_t> sent;
  for (int p = 0; p < 5; ++p) {
    std::vector<std::uint8_t> pkt(p == 4 ? 13U : 64U);
    for (std::size_t i = 0; i < pkt.size(); ++i) pkt[i] = static_cast<std::uint8_t>(p * 64 + static_cast<int>(i));
    ASSERT_EQ(model.out(1, pkt), Handshake::kAck) << p;
    irq();
    sent.insert(sent.end(), pkt.begin(), pkt.end());
  }
  std::vector<std::uint8_t> got(400);
  got.resize(cdc.read(got));
  EXPECT_EQ(got, sent);
  EXPECT_EQ(cdc.stats().rx_overflows, 0U);
}

TEST_F(Usb0Test, BulkOutNaksWhenTheReaderFallsBehindAndLosesNothing) {
  enumerate_and_open();
  int acked = 0;
  std::vector<std::uint8_t> pkt(64, 0x33);
  for (int i = 0; i < 20 && model.out(1, pkt) == Handshake::kAck; ++i) {
    ++acked;
    irq();
  }
  irq();
  EXPECT_EQ(static_cast<std::size_t>(acked) * 64U, kUsbCdcRxBufferBytes);  // NAK once the buffer is full
  EXPECT_EQ(cdc.stats().rx_overflows, 0U);
  std::vector<std::uint8_t> buf(64);
  EXPECT_EQ(cdc.read(buf), 64U);  // room for one packet only: still NAK (armed for two)
  EXPECT_EQ(model.out(1, pkt), Handshake::kNak);
  buf.resize(192);
  EXPECT_EQ(cdc.read(buf), 192U);  // room for two packets again: re-armed
  EXPECT_EQ(model.out(1, pkt), Handshake::kAck);
  irq();
  EXPECT_EQ(cdc.stats().rx_overflows, 0U);
}

TEST_F(Usb0Test, HostNotReadingRefusesWritesWithoutBlocking) {
  enumerate_and_open();
  std::vector<std::uint8_t> chunk(512, 1);
  int accepted = 0;
  const int tries = static_cast<int>(kUsbCdcTxBufferBytes / 512U) + 10;
  for (int i = 0; i < tries; ++i) accepted += cdc.write(chunk) == SerialStatus::kOk ? 1 : 0;
  // 128 bytes wait in the IN FIFO for the host, the rest in the buffer: the
  // 512-byte writes stop when fewer than 512 bytes are free.
  const std::size_t fits = (kUsbCdcTxBufferBytes + 128U) / 512U;
  EXPECT_EQ(static_cast<std::size_t>(accepted), fits);
  EXPECT_EQ(cdc.stats().writes_refused, static_cast<std::uint32_t>(tries - accepted));
  const auto packets = drain_in(static_cast<int>(kUsbCdcTxBufferBytes / 64U) + 10);
  std::size_t total = 0;
  for (const auto& p : packets) total += p.size();
  EXPECT_EQ(total, static_cast<std::size_t>(accepted) * 512U);
}

TEST_F(Usb0Test, AWholeDefaultRawFrameMessageGoesInOneWrite) {
  enumerate_and_open();
  // The stock firmware's frame-data message of a 16 x 64 frame, 2 RX, I/Q, 12 bits:
  // 0x5A, endpoint, length u16, 18-byte header + 6144 sample bytes, 0xDB 0xE0.
  const std::size_t payload = 18U + 16U * 64U * 4U * 12U / 8U;
  std::vector<std::uint8_t> msg(4U + payload + 2U);
  for (std::size_t i = 0; i < msg.size(); ++i) msg[i] = static_cast<std::uint8_t>((i * 31U) >> 3U);
  ASSERT_EQ(cdc.write(msg), SerialStatus::kOk);
  std::vector<std::uint8_t> got;
  std::size_t packets = 0;
  for (const auto& p : drain_in(200)) {
    got.insert(got.end(), p.begin(), p.end());
    ++packets;
  }
  EXPECT_EQ(got, msg);
  EXPECT_EQ(packets, (msg.size() + 63U) / 64U);
}

TEST_F(Usb0Test, SuspendAndResume) {
  enumerate_and_open();
  model.suspend();
  irq();
  EXPECT_EQ(dev.state(), Usb0State::kSuspended);
  const std::array<std::uint8_t, 5> msg{1, 2, 3, 4, 5};
  EXPECT_EQ(cdc.write(msg), SerialStatus::kWouldBlock);
  model.resume();
  irq();
  EXPECT_EQ(dev.state(), Usb0State::kConfigured);
  ASSERT_EQ(cdc.write(msg), SerialStatus::kOk);
  const auto packets = drain_in();
  ASSERT_EQ(packets.size(), 1U);
  EXPECT_EQ(packets[0], std::vector<std::uint8_t>(msg.begin(), msg.end()));
}

TEST_F(Usb0Test, UnplugAndReplug) {
  enumerate_and_open();
  const std::array<std::uint8_t, 300> big{};
  ASSERT_EQ(cdc.write(big), SerialStatus::kOk);
  model.unplug();
  irq();
  EXPECT_EQ(dev.state(), Usb0State::kDetached);
  EXPECT_FALSE(cdc.host_connected());
  EXPECT_EQ(cdc.in_pending(), 0U);
  const std::array<std::uint8_t, 3> msg{9, 8, 7};
  EXPECT_EQ(cdc.write(msg), SerialStatus::kWouldBlock);
  EXPECT_EQ(dev.stats().disconnects, 1U);
  model.plug();
  irq();
  EXPECT_EQ(dev.state(), Usb0State::kPowered);
  enumerate_and_open(3);
  ASSERT_EQ(cdc.write(msg), SerialStatus::kOk);
  const auto packets = drain_in();
  ASSERT_EQ(packets.size(), 1U);
  EXPECT_EQ(packets[0], std::vector<std::uint8_t>(msg.begin(), msg.end()));
  EXPECT_EQ(model.fifo_layout_error(), "");
}

TEST_F(Usb0Test, HaltedBulkInStallsUntilCleared) {
  enumerate_and_open();
  ASSERT_TRUE(control_nodata(setup(0x02, 3, 0, 0x81, 0)));  // SET_FEATURE(ENDPOINT_HALT) 0x81
  EXPECT_EQ(model.in(1).handshake, Handshake::kStall);
  const std::array<std::uint8_t, 2> msg{4, 2};
  ASSERT_EQ(cdc.write(msg), SerialStatus::kOk);
  ASSERT_TRUE(control_nodata(setup(0x02, 1, 0, 0x81, 0)));  // CLEAR_FEATURE
  const auto packets = drain_in();
  ASSERT_EQ(packets.size(), 1U);
  EXPECT_EQ(packets[0], std::vector<std::uint8_t>(msg.begin(), msg.end()));
}

TEST_F(Usb0Test, WritesMaskOnlyTheUsbInterrupt) {
  auto& rf = RegisterFile::get();
  Usb0Config cfg;
  cfg.enable_irq = true;
  ASSERT_EQ(dev.init(cfg, cdc), Usb0Status::kOk);
  enumerate_and_open();
  rf.log.clear();
  const std::array<std::uint8_t, 1> msg{1};
  ASSERT_EQ(cdc.write(msg), SerialStatus::kOk);
  // USB0 is node 107: bit 11 of the NVIC's fourth ICER / ISER word.
  const long disable = rf.first_write(cortex_m::nvic_icer(usb0::kUsbIrq));
  const long fifo = rf.first_write(0x50042000U);  // the byte reaches the bulk IN FIFO inside the section
  const long enable = rf.first_write(cortex_m::nvic_iser(usb0::kUsbIrq));
  ASSERT_NE(disable, -1);
  ASSERT_NE(fifo, -1);
  ASSERT_NE(enable, -1);
  EXPECT_LT(disable, fifo);
  EXPECT_LT(fifo, enable);
  EXPECT_EQ(rf.writes_to(cortex_m::nvic_icer(usb0::kUsbIrq)).back(), cortex_m::nvic_bit(usb0::kUsbIrq));
  EXPECT_EQ(rf.writes_to(cortex_m::nvic_iser(usb0::kUsbIrq)).back(), cortex_m::nvic_bit(usb0::kUsbIrq));
  EXPECT_EQ(rf.irq_saves, 0);  // PRIMASK untouched: acquisition interrupts stay live
}

}  // namespace
}  // namespace radavoid::hal::xmc4700

// --- USB clock (USB PLL to 48 MHz) ------------------------------------------------

namespace radavoid::hal::xmc4700 {
namespace {

TEST(UsbClock, PllFieldsGiveExactly48MHzFromThe40MHzReference) {
  auto& rf = RegisterFile::get();
  rf.reset();
  rf.read_hook = [](std::uintptr_t a) -> std::optional<std::uint32_t> {
    if (a == 0x50004720U) return 1U << 2;  // USBPLLSTAT.VCOLOCK
    return std::nullopt;
  };
  ASSERT_EQ(usb_clock_init(), UsbClockStatus::kOk);
  const std::uint32_t con = rf.peek(0x50004724U);
  const std::uint32_t ndiv = (con >> 8) & 0x7FU;
  const std::uint32_t pdiv = (con >> 24) & 0xFU;
  const std::uint32_t usbdiv = rf.peek(0x50004618U) & 0x7U;
  EXPECT_EQ(con & ((1U << 0) | (1U << 1) | (1U << 4) | (1U << 16)), 0U);  // not bypassed, powered, input connected
  EXPECT_EQ(rf.peek(0x50004618U) & (1U << 16), 0U);                       // USBSEL: the USB PLL
  const double vco_hz = 40e6 * (ndiv + 1) / (pdiv + 1);
  EXPECT_GE(vco_hz, 260e6);
  EXPECT_LE(vco_hz, 520e6);
  EXPECT_DOUBLE_EQ(vco_hz / 2.0 / (usbdiv + 1), 48e6);
  const auto clkset = rf.writes_to(0x50004604U);
  ASSERT_FALSE(clkset.empty());
  EXPECT_EQ(clkset.back() & 1U, 1U);  // USBCEN
  // The lock was waited for before the clock was enabled.
  EXPECT_LT(rf.first_write(0x50004724U), rf.first_write(0x50004604U));
  rf.reset();
}

TEST(UsbClock, NoLockIsReportedAndTheClockStaysOff) {
  auto& rf = RegisterFile::get();
  rf.reset();
  EXPECT_EQ(usb_clock_init(), UsbClockStatus::kPllNoLock);
  EXPECT_TRUE(rf.writes_to(0x50004604U).empty());
  rf.reset();
}

}  // namespace
}  // namespace radavoid::hal::xmc4700

// --- The firmware's log stream over the USB port, unchanged ----------------------------

namespace radavoid::hal::xmc4700 {
namespace {

TEST_F(Usb0Test, LogStreamRecordsDecodeOnTheHostSide) {
  enumerate_and_open();
  fw::log::LogEncoder encoder;
  std::array<std::uint8_t, fw::log::kMaxFrameBytes> frame{};
  fw::log::LogDecoder decoder;
  std::vector<std::string> received;
  for (std::uint32_t i = 0; i < 40; ++i) {
    const std::string text = "frame " + std::to_string(i) + " over usb";
    const std::size_t n = encoder.event(i, 1000U * i, fw::log::Severity::kInfo, text, frame);
    ASSERT_GT(n, 0U);
    ASSERT_EQ(cdc.write(std::span<const std::uint8_t>(frame.data(), n)), SerialStatus::kOk);
    if (i % 4U == 3U) {  // the host reads now and then
      for (const auto& p : drain_in()) {
        for (const std::uint8_t b : p) {
          fw::log::DecodedRecord rec;
          if (decoder.push(b, rec)) received.emplace_back(rec.event.text.data());
        }
      }
    }
  }
  ASSERT_EQ(received.size(), 40U);
  EXPECT_EQ(received.front(), "frame 0 over usb");
  EXPECT_EQ(received.back(), "frame 39 over usb");
  EXPECT_EQ(decoder.stats().crc_errors, 0U);
  EXPECT_EQ(decoder.stats().sequence_gaps, 0U);
}

}  // namespace
}  // namespace radavoid::hal::xmc4700
