// Exact bytes of the BGT24MTR12, PGA112 and LMX2491 drivers on a mock bus.
#include <gtest/gtest.h>

#include "hal/chips/bgt24mtr12.hpp"
#include "hal/chips/lmx2491.hpp"
#include "hal/chips/pga112.hpp"
#include "mock_bus.hpp"

namespace radavoid::hal::chips {
namespace {
using testing::MockBus;
using Bytes = std::vector<std::uint8_t>;

TEST(Bgt24mtr12, InitWritesTheBaseWordWithThePaOff) {
  MockBus bus;
  Bgt24mtr12 bgt(bus);
  ASSERT_EQ(bgt.init(), Bgt24Status::kOk);
  // Bit 12 PA off, bit 6 /65536 off, bit 3 high TX buffer = 0x1048.
  EXPECT_EQ(bus.transfers, (std::vector<Bytes>{{0x10, 0x48}}));
  EXPECT_FALSE(bgt.tx_on());
}

TEST(Bgt24mtr12, TxOnClearsOnlyBit12) {
  MockBus bus;
  Bgt24mtr12 bgt(bus);
  ASSERT_EQ(bgt.init(), Bgt24Status::kOk);
  ASSERT_EQ(bgt.set_tx(true), Bgt24Status::kOk);
  EXPECT_EQ(bus.transfers.back(), (Bytes{0x00, 0x48}));
  ASSERT_EQ(bgt.set_tx(false), Bgt24Status::kOk);
  EXPECT_EQ(bus.transfers.back(), (Bytes{0x10, 0x48}));
}

TEST(Bgt24mtr12, LnaGainReductionIsBit15) {
  MockBus bus;
  Bgt24mtr12 bgt(bus);
  ASSERT_EQ(bgt.set_lna_gain_reduced(true), Bgt24Status::kOk);
  EXPECT_EQ(bus.transfers.back(), (Bytes{0x90, 0x48}));
}

TEST(Bgt24mtr12, TxPowerReductionInBits2To0AndRangeChecked) {
  MockBus bus;
  Bgt24mtr12 bgt(bus);
  ASSERT_EQ(bgt.set_tx_power_reduction(5), Bgt24Status::kOk);
  EXPECT_EQ(bus.transfers.back(), (Bytes{0x10, 0x4D}));
  EXPECT_EQ(bgt.set_tx_power_reduction(8), Bgt24Status::kInvalidArgument);
  EXPECT_EQ(bus.transfers.size(), 1U);
}

TEST(Bgt24mtr12, NeverSetsReservedBitsOrTurnsOffThePllFeedback) {
  MockBus bus;
  Bgt24mtr12 bgt(bus);
  (void)bgt.init();
  (void)bgt.set_tx(true);
  (void)bgt.set_lna_gain_reduced(true);
  (void)bgt.set_tx_power_reduction(7);
  for (const Bytes& t : bus.transfers) {
    const unsigned word = (static_cast<unsigned>(t[0]) << 8U) | t[1];
    EXPECT_EQ(word & ((1U << 10U) | (1U << 9U) | (1U << 5U)), 0U);
  }
}

TEST(Bgt24mtr12, BusErrorIsReported) {
  MockBus bus;
  bus.fail = true;
  Bgt24mtr12 bgt(bus);
  EXPECT_EQ(bgt.init(), Bgt24Status::kBusError);
}

TEST(Pga112, GainCommandIs2AThenGainAndChannelNibbles) {
  MockBus bus;
  Pga112 pga(bus);
  ASSERT_EQ(pga.set_gain(4, 1), Pga112Status::kOk);  // x16 on channel 1
  EXPECT_EQ(bus.transfers.back(), (Bytes{0x2A, 0x41}));
  ASSERT_EQ(pga.set_gain(7, 0), Pga112Status::kOk);
  EXPECT_EQ(bus.transfers.back(), (Bytes{0x2A, 0x70}));
  EXPECT_EQ(pga112::gain_for_code(7), 128U);
}

TEST(Pga112, RejectsOutOfRangeGainAndChannel) {
  MockBus bus;
  Pga112 pga(bus);
  EXPECT_EQ(pga.set_gain(8, 0), Pga112Status::kInvalidArgument);
  EXPECT_EQ(pga.set_gain(0, 2), Pga112Status::kInvalidArgument);
  EXPECT_TRUE(bus.transfers.empty());
}

TEST(Pga112, ShutdownAndWakeWords) {
  MockBus bus;
  Pga112 pga(bus);
  ASSERT_EQ(pga.shutdown(), Pga112Status::kOk);
  ASSERT_EQ(pga.wake(), Pga112Status::kOk);
  EXPECT_EQ(bus.transfers, (std::vector<Bytes>{{0xE1, 0xF1}, {0xE1, 0x00}}));
}

TEST(Lmx2491, InitResetsRoutesPinsAndSetsR) {
  MockBus bus;
  Lmx2491 pll(bus);
  ASSERT_EQ(pll.init(), Lmx2491Status::kOk);
  // MUX in 7:3, drive in 2:0: MUXout = read back (7) push-pull (2); MOD =
  // FLAG1 (31) push-pull; TRIG2 = input (MUX 2, drive 7); TRIG1 = FLAG0 (30).
  const std::vector<Bytes> expected{{0x00, 2, 0x04},
                                    {0x00, 2, 0x02},
                                    {0x00, 39, (7 << 3) | 2, (31 << 3) | 2, (2 << 3) | 7, (30 << 3) | 2, 0x41},
                                    {0x00, 26, 0x00, 0x01}};
  EXPECT_EQ(bus.transfers, expected);
}

TEST(Lmx2491, ReadSetsBit15AndTakesTheThirdByte) {
  MockBus bus;
  bus.respond = [](std::span<const std::uint8_t>, std::span<std::uint8_t> rx) { rx[2] = 0x5C; };
  Lmx2491 pll(bus);
  std::uint8_t v = 0;
  ASSERT_EQ(pll.read_one(58, v), Lmx2491Status::kOk);
  EXPECT_EQ(bus.transfers.back(), (Bytes{0x80, 58, 0x00}));
  EXPECT_EQ(v, 0x5C);
}

// A model of the chip's register array: bursts start at the address in the
// first two bytes and auto-decrement.
std::array<unsigned, 256> apply(const std::vector<Bytes>& transfers) {
  std::array<unsigned, 256> regs{};
  for (const Bytes& t : transfers) {
    if (t[0] & 0x80U) continue;  // read
    unsigned addr = (static_cast<unsigned>(t[0]) << 8U) | t[1];
    for (std::size_t i = 2; i < t.size(); ++i) regs[addr--] = t[i];
  }
  return regs;
}

TEST(Lmx2491, CheckAliveDetectsAChipThatLostItsRegisters) {
  MockBus bus;
  std::uint8_t chip_r58 = 0;
  bus.respond = [&](std::span<const std::uint8_t>, std::span<std::uint8_t> rx) { rx[2] = chip_r58; };
  Lmx2491 pll(bus);
  RampProgramme p{};
  ASSERT_EQ(plan_ramp(RampRequest{}, p), Lmx2491Status::kOk);
  ASSERT_EQ(pll.program(p), Lmx2491Status::kOk);
  ASSERT_EQ(pll.enable_ramp(true), Lmx2491Status::kOk);
  chip_r58 = static_cast<std::uint8_t>(apply(bus.transfers)[58]);
  EXPECT_EQ(chip_r58, 0x21);  // trigger A = TRIG2 rising (2 << 4) | RAMP_EN
  EXPECT_EQ(pll.check_alive(), Lmx2491Status::kOk);
  chip_r58 = 0x20;  // the ramp ran its count and switched itself off: still alive
  EXPECT_EQ(pll.check_alive(), Lmx2491Status::kOk);
  chip_r58 = 0x00;  // power-on default after a silent reset
  EXPECT_EQ(pll.check_alive(), Lmx2491Status::kReadBackMismatch);
}

TEST(Lmx2491, ProgramWritesTheFrequencyAndRampRegisters) {
  MockBus bus;
  Lmx2491 pll(bus);
  RampProgramme p{};
  ASSERT_EQ(plan_ramp(RampRequest{}, p), Lmx2491Status::kOk);
  ASSERT_EQ(pll.program(p), Lmx2491Status::kOk);
  // First the ramp generator off, last the global block from R84 down.
  EXPECT_EQ(bus.transfers.front(), (Bytes{0x00, 58, 0x00}));
  EXPECT_EQ(bus.transfers.back().size(), 2U + 27U);
  EXPECT_EQ(bus.transfers.back()[1], 84);
  const auto r = apply(bus.transfers);
  const std::uint32_t n = r[16] | (r[17] << 8U) | ((r[18] & 3U) << 16U);
  const std::uint32_t num = r[19] | (r[20] << 8U) | (r[21] << 16U);
  EXPECT_EQ(n, p.pll_n);
  EXPECT_EQ(num, p.frac_num);
  EXPECT_EQ(r[22], 0xFF);
  EXPECT_EQ(r[23], 0xFF);
  EXPECT_EQ(r[24], 0xFF);
  const unsigned count = r[83] | ((r[84] & 0x1FU) << 8U);
  EXPECT_EQ(count, 4U * 16U + 1U);
  EXPECT_NE(r[84] & 0x20U, 0U);  // RAMP_AUTO
  for (unsigned seg = 0; seg < 5U; ++seg) {
    const unsigned base = 86U + 7U * seg;
    const std::uint32_t inc = r[base] | (r[base + 1] << 8U) | (r[base + 2] << 16U) | ((r[base + 3] & 0x3FU) << 24U);
    const unsigned len = r[base + 4] | (r[base + 5] << 8U);
    EXPECT_EQ(inc, p.segments[seg].increment) << seg;
    EXPECT_EQ(len, p.segments[seg].length) << seg;
    EXPECT_EQ((r[base + 6] >> 5U) & 7U, p.segments[seg].next) << seg;
  }
}

}  // namespace
}  // namespace radavoid::hal::chips

namespace radavoid::hal::chips {
namespace {

TEST(Bgt24mtr12, AnalogOutputCodesUseBits7_8And13) {
  testing::MockBus bus;
  Bgt24mtr12 bgt(bus);
  ASSERT_EQ(bgt.init(), Bgt24Status::kOk);
  ASSERT_EQ(bgt.set_analog_output(Bgt24Analog::kTemperature), Bgt24Status::kOk);
  EXPECT_EQ(bus.transfers.back(), (std::vector<std::uint8_t>{0x30, 0x48}));  // 0x1048 | bit 13
  ASSERT_EQ(bgt.set_analog_output(Bgt24Analog::kTxPowerReference), Bgt24Status::kOk);
  EXPECT_EQ(bus.transfers.back(), (std::vector<std::uint8_t>{0x10, 0xC8}));  // 0x1048 | bit 7
  ASSERT_EQ(bgt.set_analog_output(Bgt24Analog::kTxPower), Bgt24Status::kOk);
  EXPECT_EQ(bus.transfers.back(), (std::vector<std::uint8_t>{0x10, 0x48}));
}

TEST(Bgt24mtr12, TemperatureFromTheDatasheetLine) {
  // T = 0.2629 * mV - 364.32: 1480 mV -> 24.77 degC, 1766 mV -> 99.96 degC.
  EXPECT_NEAR(bgt24::temperature_c(1480.0f), 0.2629 * 1480.0 - 364.32, 1e-3);
  EXPECT_NEAR(bgt24::temperature_c(1766.0f), 0.2629 * 1766.0 - 364.32, 1e-3);
}

}  // namespace
}  // namespace radavoid::hal::chips
