// GPIO and the bit-banged SPI, checked at the register level: the bytes on
// the wire are decoded back from the sequence of port OMR writes.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "hal/xmc4700/bitbang_spi.hpp"
#include "hal/xmc4700/emulator/register_file.hpp"
#include "hal/xmc4700/gpio.hpp"
#include "hal/xmc4700/registers.hpp"

namespace radavoid::hal::xmc4700 {
namespace {
using chips::BusStatus;
using emulator::RegisterFile;

constexpr SpiPins kPins{{8, 5}, {8, 7}, {8, 6}, {1, 0}, true};

struct Wire {
  std::vector<std::uint8_t> bytes;
  bool clock_low_at_select = false;
  bool deselected_at_end = false;
  int clock_edges_outside_select = 0;
};

// Replays the OMR writes of ports 8 and the select, sampling the data line
// on each rising clock edge while the select is low (SPI mode 0, MSB first).
Wire decode(const RegisterFile& rf) {
  Wire w;
  std::uint32_t out8 = 0;
  bool cs = true;
  unsigned bits = 0;
  std::uint8_t cur = 0;
  for (const auto& a : rf.log) {
    if (a.kind != emulator::Access::Kind::kWrite || a.address != reg::port_base(8) + reg::kPortOmr) continue;
    const std::uint32_t before = out8;
    for (unsigned pin = 0; pin < 16U; ++pin) {
      if ((a.value >> pin) & 1U) out8 |= 1U << pin;
      if ((a.value >> (pin + 16U)) & 1U) out8 &= ~(1U << pin);
    }
    const bool cs_now = (out8 >> 6U) & 1U;
    if (cs && !cs_now) w.clock_low_at_select = ((out8 >> 5U) & 1U) == 0U;
    cs = cs_now;
    const bool rising = !((before >> 5U) & 1U) && ((out8 >> 5U) & 1U);
    if (rising) {
      if (cs) {
        ++w.clock_edges_outside_select;
        continue;
      }
      cur = static_cast<std::uint8_t>((static_cast<unsigned>(cur) << 1U) | ((out8 >> 7U) & 1U));
      if (++bits == 8U) {
        w.bytes.push_back(cur);
        bits = 0;
        cur = 0;
      }
    }
  }
  w.deselected_at_end = cs;
  return w;
}

class GpioSpi : public ::testing::Test {
 protected:
  void SetUp() override { RegisterFile::get().reset(); }
};

TEST_F(GpioSpi, OutputPinGetsLevelBeforePushPullMode) {
  gpio_make_output({7, 8}, false);
  auto& rf = RegisterFile::get();
  // P7.8: IOCR8 (+0x18) lowest byte, PC = 0x10 in bits 7:3.
  EXPECT_EQ(rf.peek(0x48028718U) & 0xF8U, 0x80U);
  const long omr = rf.first_write(0x48028704U);
  ASSERT_GE(omr, 0);
  EXPECT_LT(omr, rf.first_write(0x48028718U));
  EXPECT_EQ(rf.writes_to(0x48028704U).front(), 1U << (8U + 16U));  // PR8: reset
  gpio_write({7, 8}, true);
  EXPECT_EQ(rf.writes_to(0x48028704U).back(), 1U << 8U);  // PS8: set
  EXPECT_TRUE(gpio_read({7, 8}));
}

TEST_F(GpioSpi, SendsBytesMsbFirstInMode0) {
  BitBangSpi spi(kPins);
  spi.init();
  const std::array<std::uint8_t, 3> tx{0xA5, 0x3C, 0x01};
  ASSERT_EQ(spi.transfer(tx, {}), BusStatus::kOk);
  const Wire w = decode(RegisterFile::get());
  EXPECT_EQ(w.bytes, (std::vector<std::uint8_t>{0xA5, 0x3C, 0x01}));
  EXPECT_TRUE(w.clock_low_at_select);
  EXPECT_TRUE(w.deselected_at_end);
  EXPECT_EQ(w.clock_edges_outside_select, 0);
}

TEST_F(GpioSpi, ReadsTheDataInputOnRisingEdges) {
  BitBangSpi spi(kPins);
  spi.init();
  // The chip drives 0x5A then 0xC3, one bit per rising edge, MSB first.
  const std::array<std::uint8_t, 2> pattern{0x5A, 0xC3};
  int reads = 0;
  RegisterFile::get().input_level = [&](unsigned port, unsigned pin) {
    if (port != 1U || pin != 0U) return false;  // every input pin of the port is sampled on a read of IN
    const int i = reads++;
    return ((pattern[static_cast<std::size_t>(i / 8)] >> (7 - i % 8)) & 1) != 0;
  };
  const std::array<std::uint8_t, 2> tx{0x00, 0x00};
  std::array<std::uint8_t, 2> rx{};
  ASSERT_EQ(spi.transfer(tx, rx), BusStatus::kOk);
  EXPECT_EQ(rx, pattern);
}

TEST_F(GpioSpi, RefusesMismatchedBuffersWithoutTouchingThePins) {
  BitBangSpi spi(kPins);
  const std::array<std::uint8_t, 2> tx{1, 2};
  std::array<std::uint8_t, 1> rx{};
  EXPECT_EQ(spi.transfer(tx, rx), BusStatus::kInvalidLength);
  EXPECT_TRUE(RegisterFile::get().log.empty());
}

}  // namespace
}  // namespace radavoid::hal::xmc4700
