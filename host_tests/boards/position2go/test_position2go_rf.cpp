// The RF chain's power-up order and delays (docs/position2go.md), configuration
// and fault handling, with the chips on mock buses and the pins on the
// emulated register file.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "hal/xmc4700/emulator/register_file.hpp"
#include "hal/xmc4700/registers.hpp"
#include "mock_bus.hpp"
#include "position2go/position2go_rf.hpp"

namespace radavoid::hal::xmc4700 {
namespace {
using emulator::Access;
using emulator::RegisterFile;
using testing::MockBus;

const RfPins kPins{{4, 3}, {7, 11}, {2, 3}, {2, 2}, {1, 1}, 1};
constexpr std::uintptr_t kMarker = 0xB0000000U;

class Rf : public ::testing::Test {
 protected:
  void SetUp() override {
    RegisterFile::get().reset();
    auto mark = [](std::uintptr_t id) {
      return [id](std::span<const std::uint8_t>) {
        RegisterFile::get().log.push_back({Access::Kind::kWrite, kMarker + id, 0});
      };
    };
    bgt.on_transfer = mark(1);
    pll.on_transfer = mark(2);
    pga.on_transfer = mark(3);
  }
  MockBus bgt, pll, pga;
};

// The log as a readable event list: "P4.3=1", "wait 1000", "BGT", "PLL", "PGA".
std::vector<std::string> events() {
  std::vector<std::string> out;
  for (const Access& a : RegisterFile::get().log) {
    if (a.kind == Access::Kind::kDelay) {
      out.push_back("wait " + std::to_string(a.value));
      continue;
    }
    if (a.kind != Access::Kind::kWrite) continue;
    if (a.address == kMarker + 1) out.push_back("BGT");
    if (a.address == kMarker + 2) out.push_back("PLL");
    if (a.address == kMarker + 3) out.push_back("PGA");
    for (unsigned port = 0; port < 10U; ++port) {
      if (a.address != reg::port_base(port) + reg::kPortOmr) continue;
      for (unsigned pin = 0; pin < 16U; ++pin) {
        const bool set = (a.value >> pin) & 1U;
        const bool clr = (a.value >> (pin + 16U)) & 1U;
        if (set) out.push_back("P" + std::to_string(port) + "." + std::to_string(pin) + "=1");
        if (clr) out.push_back("P" + std::to_string(port) + "." + std::to_string(pin) + "=0");
      }
    }
  }
  return out;
}

std::size_t find(const std::vector<std::string>& e, const std::string& what, std::size_t from = 0) {
  for (std::size_t i = from; i < e.size(); ++i) {
    if (e[i] == what) return i;
  }
  return e.size();
}

TEST_F(Rf, PowerUpFollowsTheDocumentedOrderAndDelays) {
  Position2GoRf rf(bgt, pll, pga, kPins);
  ASSERT_EQ(rf.power_up(), RadarStatus::kOk);
  const auto e = events();
  const std::size_t bgt_ldo = find(e, "P4.3=1");
  const std::size_t pga_ldo = find(e, "P7.11=1");
  const std::size_t sw = find(e, "P2.3=0");
  const std::size_t word = find(e, "BGT");
  const std::size_t ce = find(e, "P2.2=1");
  const std::size_t pll_first = find(e, "PLL");
  ASSERT_LT(pll_first, e.size());
  EXPECT_LT(bgt_ldo, pga_ldo);
  EXPECT_LT(pga_ldo, sw);
  EXPECT_LT(sw, word);
  EXPECT_LT(word, ce);
  EXPECT_LT(ce, pll_first);
  EXPECT_EQ(e[bgt_ldo + 1], "wait 1000");
  EXPECT_EQ(e[pga_ldo + 1], "wait 1000");
  EXPECT_EQ(e[sw + 1], "wait 100");
  EXPECT_EQ(e[word + 1], "wait 50");
  EXPECT_EQ(e[ce + 1], "wait 100");
  // The BGT switch is held off (high) until the LDOs are up.
  EXPECT_LT(find(e, "P2.3=1"), bgt_ldo);
  // First BGT word: PA off.
  EXPECT_EQ(bgt.transfers.front(), (std::vector<std::uint8_t>{0x10, 0x48}));
  EXPECT_FALSE(rf.tx_on());
}

TEST_F(Rf, ConfigureProgramsTheRampThenGainAndTurnsTxOnLast) {
  Position2GoRf rf(bgt, pll, pga, kPins);
  ASSERT_EQ(rf.power_up(), RadarStatus::kOk);
  RegisterFile::get().log.clear();
  RadarConfig c;
  c.pga_gain_code = 5;
  ASSERT_EQ(rf.configure(c), RadarStatus::kOk);
  const auto e = events();
  const std::size_t pga_at = find(e, "PGA");
  const std::size_t last_bgt = [&] {
    std::size_t at = e.size();
    for (std::size_t i = 0; i < e.size(); ++i)
      if (e[i] == "BGT") at = i;
    return at;
  }();
  EXPECT_LT(find(e, "PLL"), pga_at);
  EXPECT_LT(pga_at, last_bgt);
  EXPECT_EQ(bgt.transfers.back(), (std::vector<std::uint8_t>{0x00, 0x48}));  // PA on
  EXPECT_EQ(e[last_bgt + 1], "wait 1000");                                   // VCO settling
  EXPECT_EQ(pga.transfers.back(), (std::vector<std::uint8_t>{0x2A, 0x51}));  // x32 on channel 1
  EXPECT_TRUE(rf.tx_on());
}

TEST_F(Rf, InvalidConfigWritesNothing) {
  Position2GoRf rf(bgt, pll, pga, kPins);
  ASSERT_EQ(rf.power_up(), RadarStatus::kOk);
  const std::size_t before = bgt.transfers.size() + pll.transfers.size() + pga.transfers.size();
  RadarConfig c;
  c.start_frequency_hz = 24'100'000'000ULL;  // + 200 MHz leaves the band
  EXPECT_EQ(rf.configure(c), RadarStatus::kInvalidConfig);
  EXPECT_EQ(bgt.transfers.size() + pll.transfers.size() + pga.transfers.size(), before);
}

TEST_F(Rf, SilentPllResetIsAChipFaultAndCounted) {
  std::uint8_t r58 = 0x20;
  pll.respond = [&](std::span<const std::uint8_t>, std::span<std::uint8_t> rx) { rx[2] = r58; };
  Position2GoRf rf(bgt, pll, pga, kPins);
  ASSERT_EQ(rf.power_up(), RadarStatus::kOk);
  RadarConfig c;
  c.tx_enabled = false;
  ASSERT_EQ(rf.configure(c), RadarStatus::kOk);
  EXPECT_EQ(rf.check_chips(), RadarStatus::kOk);
  r58 = 0x00;
  EXPECT_EQ(rf.check_chips(), RadarStatus::kChipFault);
  EXPECT_EQ(rf.chip_faults(), 1U);
  EXPECT_EQ(rf.start_frame(), RadarStatus::kNotConfigured);  // must be reconfigured first
}

TEST_F(Rf, StartFrameArmsTheRampAndGivesOneRisingEdgeOnTrig2) {
  Position2GoRf rf(bgt, pll, pga, kPins);
  ASSERT_EQ(rf.power_up(), RadarStatus::kOk);
  ASSERT_EQ(rf.configure(RadarConfig{}), RadarStatus::kOk);
  RegisterFile::get().log.clear();
  ASSERT_EQ(rf.start_frame(), RadarStatus::kOk);
  EXPECT_EQ(pll.transfers.back(), (std::vector<std::uint8_t>{0x00, 58, 0x21}));
  const auto e = events();
  const std::size_t rise = find(e, "P1.1=1");
  ASSERT_LT(rise, e.size());
  EXPECT_LT(find(e, "PLL"), rise);
  EXPECT_EQ(e[rise + 1], "wait 1");  // the pulse lasts >= 1 us
  EXPECT_LT(rise, find(e, "P1.1=0", rise));
}

TEST_F(Rf, ShutdownTurnsTxOffBeforeCuttingSupplies) {
  Position2GoRf rf(bgt, pll, pga, kPins);
  ASSERT_EQ(rf.power_up(), RadarStatus::kOk);
  ASSERT_EQ(rf.configure(RadarConfig{}), RadarStatus::kOk);
  RegisterFile::get().log.clear();
  rf.shutdown();
  const auto e = events();
  EXPECT_EQ(e.front(), "BGT");
  EXPECT_EQ(bgt.transfers.back(), (std::vector<std::uint8_t>{0x10, 0x48}));
  EXPECT_LT(find(e, "P2.2=0"), find(e, "P4.3=0"));
  EXPECT_LT(find(e, "P2.3=1"), find(e, "P4.3=0"));
  EXPECT_LT(find(e, "P7.11=0"), e.size());
}

TEST_F(Rf, BusFailureDuringPowerUpIsAChipFault) {
  bgt.fail = true;
  Position2GoRf rf(bgt, pll, pga, kPins);
  EXPECT_EQ(rf.power_up(), RadarStatus::kChipFault);
  EXPECT_EQ(rf.configure(RadarConfig{}), RadarStatus::kNotConfigured);
}

}  // namespace
}  // namespace radavoid::hal::xmc4700
