// RingSerialPort: the heap-free serial port (the QEMU images', and the core of
// the host's EmulatedSerialPort) must behave as the board's UART does:
// all-or-nothing writes, reads oldest first, overflow counted, across the
// rings' wrap.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "hal/emulated/ring_serial_port.hpp"

namespace radavoid::hal::emulated {
namespace {

std::vector<std::uint8_t> counting(std::size_t n, std::uint8_t first) {
  std::vector<std::uint8_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint8_t>(first + i);
  return v;
}

TEST(RingSerialPort, AWriteThatDoesNotFitWritesNothingAndIsCounted) {
  RingSerialPort<8, 8> port;
  ASSERT_EQ(port.write(counting(5, 0)), SerialStatus::kOk);
  EXPECT_EQ(port.tx_free(), 3U);
  EXPECT_EQ(port.write(counting(4, 10)), SerialStatus::kWouldBlock);
  EXPECT_EQ(port.tx_free(), 3U);
  EXPECT_EQ(port.stats().writes_refused, 1U);
  EXPECT_EQ(port.stats().bytes_written, 5U);
  std::array<std::uint8_t, 8> out{};
  ASSERT_EQ(port.take_tx(out), 5U);
  EXPECT_EQ(std::vector<std::uint8_t>(out.begin(), out.begin() + 5), counting(5, 0));
}

TEST(RingSerialPort, BytesComeOutInOrderAcrossTheWrapOfTheRing) {
  RingSerialPort<7, 7> port;
  std::vector<std::uint8_t> sent;
  std::vector<std::uint8_t> got;
  std::array<std::uint8_t, 3> out{};
  // 5 bytes in, 3 out, repeatedly: head and tail wrap many times.
  for (std::uint8_t round = 0; round < 20; ++round) {
    const auto bytes = counting(round % 2 == 0 ? std::size_t{3} : std::size_t{2}, static_cast<std::uint8_t>(round * 7));
    if (port.write(bytes) == SerialStatus::kOk) sent.insert(sent.end(), bytes.begin(), bytes.end());
    const std::size_t n = port.take_tx(out);
    got.insert(got.end(), out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n));
  }
  for (std::size_t n = port.take_tx(out); n > 0; n = port.take_tx(out)) {
    got.insert(got.end(), out.begin(), out.begin() + static_cast<std::ptrdiff_t>(n));
  }
  EXPECT_EQ(got, sent);
  EXPECT_EQ(port.tx_free(), 7U);
}

TEST(RingSerialPort, ReceivedBytesBeyondTheRingAreLostAndCounted) {
  RingSerialPort<4, 4> port;
  EXPECT_EQ(port.inject_rx(counting(6, 1)), 4U);
  EXPECT_EQ(port.stats().rx_overflows, 2U);
  std::array<std::uint8_t, 8> out{};
  ASSERT_EQ(port.read(out), 4U);
  EXPECT_EQ(std::vector<std::uint8_t>(out.begin(), out.begin() + 4), counting(4, 1));
  EXPECT_EQ(port.stats().bytes_read, 4U);
  EXPECT_EQ(port.read(out), 0U);
}

TEST(RingSerialPort, AStalledTransmitterMovesNothingUntilCleared) {
  RingSerialPort<4, 4> port;
  port.set_tx_stalled(true);
  ASSERT_EQ(port.write(counting(3, 1)), SerialStatus::kOk);
  std::array<std::uint8_t, 4> out{};
  EXPECT_EQ(port.take_tx(out), 0U);
  EXPECT_EQ(port.tx_queued(), 3U);
  EXPECT_EQ(port.write(counting(2, 9)), SerialStatus::kWouldBlock);  // 1 byte left: never a partial frame
  port.set_tx_stalled(false);
  ASSERT_EQ(port.take_tx(out), 3U);
  EXPECT_EQ(std::vector<std::uint8_t>(out.begin(), out.begin() + 3), counting(3, 1));
}

TEST(RingSerialPort, AZeroByteRingRefusesEveryByteButAcceptsEmptyWrites) {
  RingSerialPort<0, 0> port;
  EXPECT_EQ(port.write({}), SerialStatus::kOk);
  EXPECT_EQ(port.write(counting(1, 0)), SerialStatus::kWouldBlock);
  EXPECT_EQ(port.inject_rx(counting(2, 0)), 0U);
  EXPECT_EQ(port.stats().rx_overflows, 2U);
  std::array<std::uint8_t, 1> out{};
  EXPECT_EQ(port.read(out), 0U);
}

}  // namespace
}  // namespace radavoid::hal::emulated
