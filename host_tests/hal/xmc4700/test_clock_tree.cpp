// Register-level tests of the clock tree and peripheral enable against the
// emulated register file.
#include <gtest/gtest.h>

#include "hal/xmc4700/clock_tree.hpp"
#include "hal/xmc4700/emulator/register_file.hpp"
#include "hal/xmc4700/registers.hpp"
#include "hal/xmc4700/scu.hpp"

namespace radavoid::hal::xmc4700 {
namespace {
using emulator::RegisterFile;

class ClockTree : public ::testing::Test {
 protected:
  void SetUp() override { rf().reset(); }
  static RegisterFile& rf() { return RegisterFile::get(); }
};

// fPLL = fOSC * N / (P * K2), fields hold value - 1 (docs/xmc_clock.md).
std::uint32_t pllcon1_for(std::uint32_t p, std::uint32_t n, std::uint32_t k2) {
  return ((n - 1U) << 8U) | ((k2 - 1U) << 16U) | ((p - 1U) << 24U);
}

TEST_F(ClockTree, ReachesTheFinalDividersFor144MHz) {
  ASSERT_EQ(clock_tree_init(), ClockStatus::kOk);
  // 40 MHz * 36 / (5 * 2) = 144 MHz.
  EXPECT_EQ(rf().peek(reg::kScuPllPllcon1), pllcon1_for(5, 36, 2));
  EXPECT_EQ(40'000'000ULL * 36U / (5U * 2U), 144'000'000ULL);
  EXPECT_EQ(cpu_clock_hz(), 144'000'000U);
  EXPECT_EQ(rf().peek(reg::kScuClkSysclkcr), 1U << 16U);  // SYSSEL = PLL, SYSDIV = 0
  EXPECT_EQ(rf().peek(reg::kScuPllPllcon0) & reg::kPllcon0Vcobyp, 0U);
}

TEST_F(ClockTree, SetsFlashWaitStatesBeforeTouchingThePll) {
  ASSERT_EQ(clock_tree_init(), ClockStatus::kOk);
  EXPECT_EQ(rf().peek(reg::kFlash0Fcon) & 0xFU, 4U);
  const long fcon = rf().first_write(reg::kFlash0Fcon);
  ASSERT_GE(fcon, 0);
  EXPECT_LT(fcon, rf().first_write(reg::kScuPllPllcon0));
  EXPECT_LT(fcon, rf().first_write(reg::kScuClkSysclkcr));
}

TEST_F(ClockTree, ProgramsOscillatorForExternalClockAndWatchdogReference) {
  ASSERT_EQ(clock_tree_init(), ClockStatus::kOk);
  const std::uint32_t osc = rf().peek(reg::kScuOscOschpctrl);
  EXPECT_EQ((osc >> 4U) & 3U, 0U);                                // MODE 0
  EXPECT_EQ((osc >> 16U) & 0xFU, 40'000'000U / 2'500'000U - 1U);  // OSCVAL
  EXPECT_EQ(rf().peek(reg::kScuPllPllcon2) & 1U, 0U);             // PINSEL = OSC_HP
}

TEST_F(ClockTree, StepsTheFrequencyUpAtMostDoublingWith50usSettling) {
  ASSERT_EQ(clock_tree_init(), ClockStatus::kOk);
  std::vector<std::uint32_t> k2;
  for (std::uint32_t v : rf().writes_to(reg::kScuPllPllcon1)) k2.push_back(((v >> 16U) & 0x7FU) + 1U);
  ASSERT_GE(k2.size(), 2U);
  EXPECT_EQ(k2.back(), 2U);
  // The first output (PLL locked in bypass) is near the 24 MHz fOFI.
  EXPECT_NEAR(288.0 / k2.front(), 24.0, 0.5);
  for (std::size_t i = 1; i < k2.size(); ++i) {
    EXPECT_LE(k2[i], k2[i - 1]);
    EXPECT_LE(static_cast<double>(k2[i - 1]) / k2[i], 2.0);
  }
  // After the switch to the PLL every K2 write is followed by a >= 50 us wait.
  const long sys = rf().first_write(reg::kScuClkSysclkcr);
  for (std::size_t i = static_cast<std::size_t>(sys); i < rf().log.size(); ++i) {
    const auto& a = rf().log[i];
    if (a.kind == emulator::Access::Kind::kWrite && a.address == reg::kScuPllPllcon1) {
      ASSERT_LT(i + 1U, rf().log.size());
      EXPECT_EQ(rf().log[i + 1U].kind, emulator::Access::Kind::kDelay);
      EXPECT_GE(rf().log[i + 1U].value, 50U);
    }
  }
}

TEST_F(ClockTree, DeadOscillatorIsReportedAndSystemStaysOnInternalClock) {
  rf().oscillator_works = false;
  EXPECT_EQ(clock_tree_init(), ClockStatus::kOscillatorNotUsable);
  EXPECT_TRUE(rf().writes_to(reg::kScuClkSysclkcr).empty());
}

TEST_F(ClockTree, PllWithoutLockIsReportedAndSystemStaysOnInternalClock) {
  rf().pll_locks = false;
  EXPECT_EQ(clock_tree_init(), ClockStatus::kPllNoLock);
  EXPECT_TRUE(rf().writes_to(reg::kScuClkSysclkcr).empty());
}

TEST_F(ClockTree, PeripheralEnableUngatesAndReleasesReset) {
  EXPECT_EQ(peripheral_enable(peripheral::kGpdma0), ScuStatus::kOk);
  EXPECT_EQ(rf().writes_to(0x50004660U), std::vector<std::uint32_t>{1U << 4U});  // CGATCLR2
  EXPECT_EQ(rf().writes_to(0x5000442CU), std::vector<std::uint32_t>{1U << 4U});  // PRCLR2
  EXPECT_EQ(rf().peek(0x50004424U) & (1U << 4U), 0U);                            // PRSTAT2
}

TEST_F(ClockTree, PeripheralStuckInResetIsReported) {
  rf().peripherals_leave_reset = false;
  EXPECT_EQ(peripheral_enable(peripheral::kCcu43), ScuStatus::kStillInReset);
}

}  // namespace
}  // namespace radavoid::hal::xmc4700
