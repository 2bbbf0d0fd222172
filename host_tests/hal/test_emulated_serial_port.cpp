#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "hal/emulated/emulated_serial_port.hpp"

namespace radavoid::hal::emulated {
namespace {

TEST(EmulatedSerialPort, WriteIsAllOrNothing) {
  EmulatedSerialPort port(8, 8);
  const std::array<std::uint8_t, 6> frame{1, 2, 3, 4, 5, 6};
  EXPECT_EQ(port.write(frame), SerialStatus::kOk);
  EXPECT_EQ(port.tx_free(), 2U);
  EXPECT_EQ(port.write(frame), SerialStatus::kWouldBlock);  // would split the frame
  EXPECT_EQ(port.stats().writes_refused, 1U);
  const auto sent = port.take_tx(4);
  EXPECT_EQ(sent, (std::vector<std::uint8_t>{1, 2, 3, 4}));
  EXPECT_EQ(port.write(frame), SerialStatus::kOk);
  EXPECT_EQ(port.take_tx(), (std::vector<std::uint8_t>{5, 6, 1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(port.stats().bytes_written, 12U);
}

TEST(EmulatedSerialPort, ReceiveOverflowIsCountedNotSilent) {
  EmulatedSerialPort port(8, 4);
  const std::array<std::uint8_t, 6> in{9, 8, 7, 6, 5, 4};
  port.inject_rx(in);
  EXPECT_EQ(port.stats().rx_overflows, 2U);
  std::array<std::uint8_t, 8> out{};
  EXPECT_EQ(port.read(out), 4U);
  EXPECT_EQ(out[0], 9);
  EXPECT_EQ(out[3], 6);
  EXPECT_EQ(port.read(out), 0U);
}

TEST(EmulatedSerialPort, StalledTransmitterHoldsBytesThenRefusesWholeFrames) {
  EmulatedSerialPort port(8, 8);
  const std::array<std::uint8_t, 3> frame{1, 2, 3};
  port.set_tx_stalled(true);
  EXPECT_EQ(port.write(frame), SerialStatus::kOk);
  EXPECT_TRUE(port.take_tx().empty());  // the line does not move
  EXPECT_EQ(port.write(frame), SerialStatus::kOk);
  EXPECT_EQ(port.write(frame), SerialStatus::kWouldBlock);  // 2 bytes left: never a partial frame
  EXPECT_EQ(port.tx_queued(), 6U);
  port.set_tx_stalled(false);
  EXPECT_EQ(port.take_tx(), (std::vector<std::uint8_t>{1, 2, 3, 1, 2, 3}));  // queued bytes leave late
  EXPECT_EQ(port.tx_queued(), 0U);
}

}  // namespace
}  // namespace radavoid::hal::emulated
