// The XMC4700 configuration-flash driver against a model of the PFLASH
// command interpreter on the emulated register file: the model accepts only
// the reference manual's command sequences (anything else sets SQER), keeps
// the two reserved sectors' contents, is busy for a number of status polls,
// and can be told to fail (protection, operation or verify errors) or to
// never finish. The tests check the exact writes, the status handling and
// the configuration store running on the driver.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "firmware/config/config_store.hpp"
#include "hal/xmc4700/config_flash.hpp"
#include "hal/xmc4700/emulator/flash_model.hpp"
#include "hal/xmc4700/emulator/register_file.hpp"
#include "hal/xmc4700/flash_sequences.hpp"

namespace radavoid::hal::xmc4700 {
namespace {
using emulator::Access;
using emulator::RegisterFile;
namespace f = flash;

constexpr std::uintptr_t kS14 = Xmc4700ConfigFlash::kBank0Address;
constexpr std::uintptr_t kS15 = Xmc4700ConfigFlash::kBank1Address;
constexpr std::size_t kWords = Xmc4700ConfigFlash::kBankBytes / 4U;

using emulator::FlashModel;

/// The writes that went to the flash's command area or the two sectors.
std::vector<std::pair<std::uintptr_t, std::uint32_t>> flash_writes() {
  std::vector<std::pair<std::uintptr_t, std::uint32_t>> w;
  for (const Access& a : RegisterFile::get().log) {
    if (a.kind != Access::Kind::kWrite) continue;
    if ((a.address >= f::kUncachedBase && a.address < f::kUncachedBase + 0x10000U) ||
        (a.address >= kS14 && a.address < kS15 + Xmc4700ConfigFlash::kBankBytes)) {
      w.emplace_back(a.address, a.value);
    }
  }
  return w;
}

class ConfigFlashTest : public ::testing::Test {
 protected:
  void SetUp() override {
    RegisterFile::get().reset();
    model.attach();
  }
  void TearDown() override { RegisterFile::get().reset(); }
  FlashModel model;
};

TEST_F(ConfigFlashTest, EraseOfSector14IsTheSixCycleSequenceThenAStatusClear) {
  Xmc4700ConfigFlash fl;
  ASSERT_EQ(fl.erase_bank(0), FlashStatus::kOk);
  const std::vector<std::pair<std::uintptr_t, std::uint32_t>> want = {
      {f::kCmd5554, 0xF5}, {f::kCmd5554, 0xAA}, {f::kCmdAAA8, 0x55}, {f::kCmd5554, 0x80},
      {f::kCmd5554, 0xAA}, {f::kCmdAAA8, 0x55}, {0x0C180000U, 0x30}, {f::kCmd5554, 0xF5}};
  EXPECT_EQ(flash_writes(), want);
  EXPECT_TRUE(std::all_of(model.sector[0].begin(), model.sector[0].end(), [](std::uint32_t v) { return v == 0U; }));
  EXPECT_EQ(model.sector[1][0], 0xFFFFFFFFU);  // the other sector untouched
  EXPECT_EQ(model.commands_while_busy, 0);
  // Interrupts masked around the operation, once.
  EXPECT_EQ(RegisterFile::get().irq_saves, 1);
  EXPECT_EQ(RegisterFile::get().irq_restores, 1);
}

TEST_F(ConfigFlashTest, ErasingBank1AddressesSector15) {
  Xmc4700ConfigFlash fl;
  ASSERT_EQ(fl.erase_bank(1), FlashStatus::kOk);
  EXPECT_EQ(RegisterFile::get().writes_to(0x0C1C0000U), std::vector<std::uint32_t>{0x30});
}

TEST_F(ConfigFlashTest, PageWriteEntersPageModeLoadsSixtyFourWordsAndWritesAtThePageAddress) {
  Xmc4700ConfigFlash fl;
  ASSERT_EQ(fl.erase_bank(1), FlashStatus::kOk);
  RegisterFile::get().log.clear();
  std::vector<std::uint8_t> page(256);
  for (std::size_t i = 0; i < page.size(); ++i) page[i] = static_cast<std::uint8_t>(i * 7U + 1U);
  ASSERT_EQ(fl.program_page(1, 0x300, page), FlashStatus::kOk);
  std::vector<std::pair<std::uintptr_t, std::uint32_t>> want = {{f::kCmd5554, 0xF5}, {f::kCmd5554, 0x50}};
  for (std::size_t i = 0; i < 256; i += 8) {
    const auto word = [&](std::size_t at) {
      return static_cast<std::uint32_t>(page[at]) | (static_cast<std::uint32_t>(page[at + 1]) << 8U) |
             (static_cast<std::uint32_t>(page[at + 2]) << 16U) | (static_cast<std::uint32_t>(page[at + 3]) << 24U);
    };
    want.emplace_back(f::kLoadLow, word(i));
    want.emplace_back(f::kLoadHigh, word(i + 4));
  }
  for (const auto& w : std::vector<std::pair<std::uintptr_t, std::uint32_t>>{
           {f::kCmd5554, 0xAA}, {f::kCmdAAA8, 0x55}, {f::kCmd5554, 0xA0}, {0x0C1C0300U, 0xAA}, {f::kCmd5554, 0xF5}}) {
    want.push_back(w);
  }
  EXPECT_EQ(flash_writes(), want);
  // Read back through the driver: the same bytes.
  std::vector<std::uint8_t> back(256);
  ASSERT_EQ(fl.read(1, 0x300, back), FlashStatus::kOk);
  EXPECT_EQ(back, page);
}

TEST_F(ConfigFlashTest, TheWatchdogIsServicedOnEveryBusyPoll) {
  model.busy_polls_per_op = 40;
  Xmc4700ConfigFlash fl;
  ASSERT_EQ(fl.erase_bank(0), FlashStatus::kOk);
  EXPECT_GE(model.wdt_services, 40);
  RegisterFile::get().reset();
  model = FlashModel{};
  model.busy_polls_per_op = 40;
  model.attach();
  ConfigFlashSettings quiet;
  quiet.service_watchdog = false;
  Xmc4700ConfigFlash fl2(quiet);
  ASSERT_EQ(fl2.erase_bank(0), FlashStatus::kOk);
  EXPECT_EQ(model.wdt_services, 0);
}

TEST_F(ConfigFlashTest, AnEraseThatNeverEndsTimesOutOnTheCycleCounterAndSendsNothingMore) {
  model.never_finish = true;
  ConfigFlashSettings s;
  s.erase_timeout_ms = 10;  // 1.44 M cycles: about 1 440 polls of the model's clock
  Xmc4700ConfigFlash fl(s);
  EXPECT_EQ(fl.erase_bank(0), FlashStatus::kTimeout);
  EXPECT_EQ(fl.diagnostics().timeouts, 1U);
  EXPECT_NE(fl.diagnostics().last_fsr & f::kFsrPbusy, 0U);
  EXPECT_EQ(model.commands_while_busy, 0);  // no command into a busy flash
  // The cycle counter was switched on (DEMCR.TRCENA, DWT_CTRL.CYCCNTENA).
  EXPECT_NE(RegisterFile::get().peek(f::kDemcr) & f::kDemcrTrcena, 0U);
  EXPECT_NE(RegisterFile::get().peek(f::kDwtCtrl) & f::kDwtCtrlCyccntena, 0U);
  const auto polls = std::count_if(RegisterFile::get().log.begin(), RegisterFile::get().log.end(),
                                   [](const Access& a) { return a.address == f::kFsr; });
  EXPECT_GT(polls, 1000);
  EXPECT_LT(polls, 2000);
}

TEST_F(ConfigFlashTest, ProtectedSectorReportsFailureAndTheSequenceIsAborted) {
  model.protect = true;
  Xmc4700ConfigFlash fl;
  EXPECT_EQ(fl.erase_bank(0), FlashStatus::kFailed);
  EXPECT_NE(fl.diagnostics().last_fsr & f::kFsrProer, 0U);
  EXPECT_EQ(fl.diagnostics().sequence_errors, 1U);  // ERASE never set
  const auto w = flash_writes();
  ASSERT_GE(w.size(), 2U);
  EXPECT_EQ(w[w.size() - 2], (std::pair<std::uintptr_t, std::uint32_t>{f::kCmd5554, 0xF0}));  // reset to read
  EXPECT_EQ(w.back(), (std::pair<std::uintptr_t, std::uint32_t>{f::kCmd5554, 0xF5}));         // clear status
  EXPECT_EQ(model.sector[0][0], 0xFFFFFFFFU);
}

TEST_F(ConfigFlashTest, VerifyOrOperationErrorAfterAPageWriteIsAFailure) {
  Xmc4700ConfigFlash fl;
  ASSERT_EQ(fl.erase_bank(0), FlashStatus::kOk);
  for (const std::uint32_t bit : {f::kFsrVer, f::kFsrPfoper}) {
    model.error_after = bit;
    std::vector<std::uint8_t> page(256, 0x5A);
    EXPECT_EQ(fl.program_page(0, 0, page), FlashStatus::kFailed);
    EXPECT_NE(fl.diagnostics().last_fsr & bit, 0U);
  }
  EXPECT_EQ(fl.diagnostics().operation_errors, 2U);
}

TEST_F(ConfigFlashTest, APageThatReadsBackWrongIsAFailure) {
  Xmc4700ConfigFlash fl;
  // Not erased: programming only sets bits, so 0xFF..FF stays and differs.
  std::vector<std::uint8_t> page(256, 0x01);
  EXPECT_EQ(fl.program_page(0, 0, page), FlashStatus::kFailed);
  EXPECT_EQ(fl.diagnostics().verify_errors, 1U);
}

TEST_F(ConfigFlashTest, BadBankOffsetOrSizeTouchesNoRegister) {
  Xmc4700ConfigFlash fl;
  std::vector<std::uint8_t> page(256);
  std::vector<std::uint8_t> small(255);
  EXPECT_EQ(fl.erase_bank(2), FlashStatus::kOutOfRange);
  EXPECT_EQ(fl.program_page(0, 128, page), FlashStatus::kOutOfRange);
  EXPECT_EQ(fl.program_page(0, Xmc4700ConfigFlash::kBankBytes, page), FlashStatus::kOutOfRange);
  EXPECT_EQ(fl.program_page(0, 0, small), FlashStatus::kOutOfRange);
  EXPECT_EQ(fl.read(1, Xmc4700ConfigFlash::kBankBytes - 10, page), FlashStatus::kOutOfRange);
  EXPECT_TRUE(RegisterFile::get().log.empty());
}

TEST_F(ConfigFlashTest, TheConfigurationStoreSavesAndLoadsThroughTheDriver) {
  Xmc4700ConfigFlash fl;
  // Sector 14 and 15 as they leave the factory: erased (0x00 on the XMC4700).
  std::fill(model.sector[0].begin(), model.sector[0].end(), 0U);
  std::fill(model.sector[1].begin(), model.sector[1].end(), 0U);
  fw::config::ConfigStore store(fl);
  fw::config::FirmwareConfig c{};
  c.radar.pga_gain_code = 6;
  c.app.cruise_speed_mps = 0.65F;
  ASSERT_EQ(store.save(c), fw::config::StoreStatus::kOk);
  c.app.cruise_speed_mps = 0.7F;
  ASSERT_EQ(store.save(c), fw::config::StoreStatus::kOk);  // into the other sector
  fw::config::FirmwareConfig back{};
  std::array<char, 200> why{};
  TextWriter w(why);
  const fw::config::LoadResult r = store.load(back, w);
  EXPECT_NE(r.source, fw::config::LoadSource::kDefaults) << w.view();
  EXPECT_EQ(back.radar.pga_gain_code, 6);
  EXPECT_FLOAT_EQ(back.app.cruise_speed_mps, 0.7F);
  EXPECT_EQ(model.commands_while_busy, 0);
}

}  // namespace
}  // namespace radavoid::hal::xmc4700
