// The bit-banged SPI on a recording GPIO driver, no MCU code: the wire is
// replayed from the sequence of pin levels (SPI mode 0, MSB first, chip
// select active low) and a chip model drives the data input.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "hal/chips/bitbang_spi.hpp"

namespace radavoid::hal::chips {
namespace {

/// A GpioDriver that records every level change and delay; pin `kMiso`
/// reads from `miso` (the chip's output), one bit per read.
struct RecordingGpio {
  using Pin = unsigned;
  struct Event {
    enum class Kind { kOutput, kInput, kWrite, kRead, kDelay } kind;
    Pin pin;
    std::uint32_t value;
  };
  static inline std::vector<Event> events;
  static inline std::vector<bool> miso;
  static inline std::size_t miso_reads = 0;

  static void make_output(Pin p, bool level) noexcept { events.push_back({Event::Kind::kOutput, p, level ? 1U : 0U}); }
  static void make_input(Pin p) noexcept { events.push_back({Event::Kind::kInput, p, 0U}); }
  static void write(Pin p, bool level) noexcept { events.push_back({Event::Kind::kWrite, p, level ? 1U : 0U}); }
  static bool read(Pin p) noexcept {
    events.push_back({Event::Kind::kRead, p, 0U});
    return miso_reads < miso.size() && miso[miso_reads++];
  }
  static void delay_us(std::uint32_t us) noexcept { events.push_back({Event::Kind::kDelay, 0U, us}); }
  static void reset() {
    events.clear();
    miso.clear();
    miso_reads = 0;
  }
};
static_assert(GpioDriver<RecordingGpio>);
static_assert(SpiDevice<BitBangSpi<RecordingGpio>>);

constexpr unsigned kClock = 1, kMosi = 2, kCs = 3, kMiso = 4;
constexpr SpiPins<RecordingGpio> kPins{kClock, kMosi, kCs, kMiso, true};

struct Wire {
  std::vector<std::uint8_t> bytes;
  bool clock_low_at_select = false;
  bool deselected_at_end = false;
  int clock_edges_outside_select = 0;
  int reads_not_on_a_high_clock = 0;
  std::uint32_t min_half_period_us = 0xFFFFFFFFU;
};

Wire decode() {
  Wire w;
  bool clock = false, mosi = false, cs = true;
  unsigned bits = 0;
  std::uint8_t cur = 0;
  std::uint32_t since_edge_us = 0;
  for (const auto& e : RecordingGpio::events) {
    using K = RecordingGpio::Event::Kind;
    if (e.kind == K::kDelay) {
      since_edge_us += e.value;
      continue;
    }
    if (e.kind == K::kRead) {
      if (!clock || cs) ++w.reads_not_on_a_high_clock;
      continue;
    }
    if (e.kind != K::kWrite && e.kind != K::kOutput) continue;
    const bool level = e.value != 0U;
    if (e.pin == kCs) {
      if (cs && !level) w.clock_low_at_select = !clock;
      cs = level;
    } else if (e.pin == kMosi) {
      mosi = level;
    } else if (e.pin == kClock) {
      if (level != clock) {
        if (e.kind == K::kWrite && !cs) w.min_half_period_us = std::min(w.min_half_period_us, since_edge_us);
        since_edge_us = 0;
      }
      if (!clock && level) {
        if (cs) {
          ++w.clock_edges_outside_select;
        } else {
          cur = static_cast<std::uint8_t>((static_cast<unsigned>(cur) << 1U) | (mosi ? 1U : 0U));
          if (++bits == 8U) {
            w.bytes.push_back(cur);
            bits = 0;
            cur = 0;
          }
        }
      }
      clock = level;
    }
  }
  w.deselected_at_end = cs;
  return w;
}

class BitBang : public ::testing::Test {
 protected:
  void SetUp() override { RecordingGpio::reset(); }
};

TEST_F(BitBang, InitLeavesTheSelectHighAndTheClockAndDataLow) {
  BitBangSpi<RecordingGpio> spi(kPins);
  spi.init();
  using K = RecordingGpio::Event::Kind;
  ASSERT_EQ(RecordingGpio::events.size(), 4U);
  EXPECT_EQ(RecordingGpio::events[0].kind, K::kOutput);
  EXPECT_EQ(RecordingGpio::events[0].pin, kCs);
  EXPECT_EQ(RecordingGpio::events[0].value, 1U);  // deselected before anything else moves
  EXPECT_EQ(RecordingGpio::events[1].pin, kClock);
  EXPECT_EQ(RecordingGpio::events[1].value, 0U);
  EXPECT_EQ(RecordingGpio::events[2].pin, kMosi);
  EXPECT_EQ(RecordingGpio::events[2].value, 0U);
  EXPECT_EQ(RecordingGpio::events[3].kind, K::kInput);
  EXPECT_EQ(RecordingGpio::events[3].pin, kMiso);
}

TEST_F(BitBang, SendsBytesMsbFirstInMode0WithTheGivenHalfPeriod) {
  BitBangSpi<RecordingGpio> spi(kPins, 3U);
  spi.init();
  const std::array<std::uint8_t, 3> tx{0xA5, 0x3C, 0x01};
  ASSERT_EQ(spi.transfer(tx, {}), BusStatus::kOk);
  const Wire w = decode();
  EXPECT_EQ(w.bytes, (std::vector<std::uint8_t>{0xA5, 0x3C, 0x01}));
  EXPECT_TRUE(w.clock_low_at_select);
  EXPECT_TRUE(w.deselected_at_end);
  EXPECT_EQ(w.clock_edges_outside_select, 0);
  EXPECT_EQ(w.min_half_period_us, 3U);
}

TEST_F(BitBang, SamplesTheDataInputWhileTheClockIsHigh) {
  BitBangSpi<RecordingGpio> spi(kPins);
  spi.init();
  const std::array<std::uint8_t, 2> pattern{0x5A, 0xC3};
  for (const std::uint8_t b : pattern) {
    for (int bit = 7; bit >= 0; --bit) RecordingGpio::miso.push_back(((b >> bit) & 1) != 0);
  }
  const std::array<std::uint8_t, 2> tx{0x00, 0x00};
  std::array<std::uint8_t, 2> rx{};
  ASSERT_EQ(spi.transfer(tx, rx), BusStatus::kOk);
  EXPECT_EQ(rx, pattern);
  EXPECT_EQ(RecordingGpio::miso_reads, 16U);
  EXPECT_EQ(decode().reads_not_on_a_high_clock, 0);
}

TEST_F(BitBang, WithoutADataInputNothingIsRead) {
  constexpr SpiPins<RecordingGpio> kWriteOnly{kClock, kMosi, kCs, 0U, false};
  BitBangSpi<RecordingGpio> spi(kWriteOnly);
  spi.init();
  const std::array<std::uint8_t, 1> tx{0xFF};
  std::array<std::uint8_t, 1> rx{0x77};
  ASSERT_EQ(spi.transfer(tx, rx), BusStatus::kOk);
  EXPECT_EQ(rx[0], 0U);
  EXPECT_EQ(RecordingGpio::miso_reads, 0U);
}

TEST_F(BitBang, RefusesMismatchedBuffersWithoutTouchingThePins) {
  BitBangSpi<RecordingGpio> spi(kPins);
  const std::array<std::uint8_t, 2> tx{1, 2};
  std::array<std::uint8_t, 1> rx{};
  EXPECT_EQ(spi.transfer(tx, rx), BusStatus::kInvalidLength);
  EXPECT_TRUE(RecordingGpio::events.empty());
}

}  // namespace
}  // namespace radavoid::hal::chips
