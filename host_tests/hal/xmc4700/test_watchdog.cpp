#include <gtest/gtest.h>

#include "hal/xmc4700/emulator/register_file.hpp"
#include "hal/xmc4700/registers.hpp"
#include "hal/xmc4700/watchdog.hpp"

namespace radavoid::hal::xmc4700 {
namespace {
using emulator::RegisterFile;

class Wdt : public ::testing::Test {
 protected:
  void SetUp() override { RegisterFile::get().reset(); }
};

TEST_F(Wdt, StartClocksReleasesAndSetsTheUpperBoundFromFofi) {
  Xmc4700Watchdog wd;
  wd.start(250);
  auto& rf = RegisterFile::get();
  ASSERT_TRUE(wd.started());
  EXPECT_EQ(rf.writes_to(0x50004604U), std::vector<std::uint32_t>{1U << 5U});  // CLKSET.WDTCEN
  EXPECT_EQ(rf.writes_to(0x5000442CU), std::vector<std::uint32_t>{1U << 1U});  // PRCLR2.WDTRS
  EXPECT_EQ(rf.peek(0x50004624U), 0U);                                         // WDTCLKCR: fOFI / 1
  EXPECT_EQ(rf.peek(0x50008014U), 250U * 24'000U);                             // WUB: 250 ms at 24 MHz
  EXPECT_EQ(rf.peek(0x50008010U), 0U);                                         // WLB: no window
  EXPECT_EQ(rf.peek(0x50008004U) & 1U, 1U);                                    // CTR.ENB
  // Enabled only after the bounds are written.
  EXPECT_LT(rf.first_write(0x50008014U), rf.first_write(0x50008004U));
}

TEST_F(Wdt, KickWritesTheServiceMagic) {
  Xmc4700Watchdog wd;
  wd.start(100);
  RegisterFile::get().log.clear();
  wd.kick();
  EXPECT_EQ(RegisterFile::get().writes_to(0x50008008U), std::vector<std::uint32_t>{0xABADCAFEU});
}

TEST_F(Wdt, KickBeforeStartTouchesNothing) {
  Xmc4700Watchdog wd;
  wd.kick();
  EXPECT_TRUE(RegisterFile::get().log.empty());
}

TEST_F(Wdt, ReportsAndClearsAWatchdogResetCause) {
  RegisterFile::get().poke(0x50004400U, 0x20U);  // RSTSTAT: WDT
  Xmc4700Watchdog wd;
  wd.capture_reset_cause();
  EXPECT_TRUE(wd.caused_last_reset());
  EXPECT_EQ(RegisterFile::get().writes_to(0x50004408U), std::vector<std::uint32_t>{1U});  // RSTCLR.RSCLR
}

TEST_F(Wdt, PowerOnResetIsNotAWatchdogReset) {
  RegisterFile::get().poke(0x50004400U, 0x01U);  // PORST
  Xmc4700Watchdog wd;
  wd.capture_reset_cause();
  EXPECT_FALSE(wd.caused_last_reset());
}

TEST_F(Wdt, StaysStoppedWhenItsResetIsNotReleased) {
  RegisterFile::get().peripherals_leave_reset = false;
  Xmc4700Watchdog wd;
  wd.start(100);
  EXPECT_FALSE(wd.started());
  EXPECT_TRUE(RegisterFile::get().writes_to(0x50008004U).empty());
}

}  // namespace
}  // namespace radavoid::hal::xmc4700
