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

TEST(EmulatedSerialPort, RecordsOnlyTheBytesItAccepted) {
  EmulatedSerialPort port(4, 3);
  std::vector<std::uint8_t> sent;
  std::vector<std::uint8_t> received;
  port.record_tx(&sent);
  port.record_rx(&received);
  const std::array<std::uint8_t, 3> frame{1, 2, 3};
  EXPECT_EQ(port.write(frame), SerialStatus::kOk);
  EXPECT_EQ(port.write(frame), SerialStatus::kWouldBlock);  // refused: not recorded
  EXPECT_EQ(sent, (std::vector<std::uint8_t>{1, 2, 3}));
  const std::array<std::uint8_t, 5> in{7, 8, 9, 10, 11};
  EXPECT_EQ(port.inject_rx(in), 3U);
  EXPECT_EQ(received, (std::vector<std::uint8_t>{7, 8, 9}));  // the overflowed 10, 11 are not
}

TEST(EmulatedSerialPort, TakesIntoASpanLikeTheRingPort) {
  EmulatedSerialPort port(8, 8);
  const std::array<std::uint8_t, 5> frame{1, 2, 3, 4, 5};
  ASSERT_EQ(port.write(frame), SerialStatus::kOk);
  std::array<std::uint8_t, 3> out{};
  EXPECT_EQ(port.take_tx(std::span<std::uint8_t>(out)), 3U);
  EXPECT_EQ(out, (std::array<std::uint8_t, 3>{1, 2, 3}));
  EXPECT_EQ(port.take_tx(), (std::vector<std::uint8_t>{4, 5}));
}

}  // namespace
}  // namespace radavoid::hal::emulated
