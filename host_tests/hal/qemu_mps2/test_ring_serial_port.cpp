// RingSerialPort: the heap-free serial port of the QEMU images must behave as
// the board's UART and the host's EmulatedSerialPort do: all-or-nothing
// writes, reads oldest first, overflow counted, across the rings' wrap.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <vector>

#include "hal/qemu_mps2/manual_clock.hpp"
#include "hal/qemu_mps2/ring_serial_port.hpp"

namespace radavoid::hal::qemu_mps2 {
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

TEST(ManualClock, TimeNeverGoesBack) {
  ManualClock clock;
  clock.set_us(5000);
  clock.set_us(4000);
  EXPECT_EQ(clock.now_us(), 5000U);
  clock.advance_us(1000);
  EXPECT_EQ(clock.now_us(), 6000U);
}

}  // namespace
}  // namespace radavoid::hal::qemu_mps2
