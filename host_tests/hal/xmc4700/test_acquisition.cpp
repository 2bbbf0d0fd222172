// The chirp-synchronous acquisition at the register level: set-up values,
// the sample sequence driven through its two interrupt handlers against a
// model of the VADC result registers, the frame layout, the double-buffered
// hand-over with overruns, and the front end's frame scheduling.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "hal/frame_buffers.hpp"
#include "hal/xmc4700/adc_acquisition.hpp"
#include "hal/xmc4700/emulator/register_file.hpp"
#include "hal/xmc4700/emulator/vadc_dma_model.hpp"
#include "mock_bus.hpp"
#include "position2go/radar_front_end.hpp"

namespace radavoid::hal::xmc4700 {
namespace {
using emulator::Access;
using emulator::RegisterFile;

const AcquisitionConfig kAcq{
    {{{0, 4, {14, 4}}, {1, 6, {14, 14}}, {2, 3, {15, 3}}, {3, 0, {15, 8}}}}, 144'000'000U, 6U, 0U};

constexpr std::uintptr_t group_base(unsigned g) {
  return 0x40004400U + 0x400U * g;
}

// --- AdcAcquisition -------------------------------------------------------------
using namespace emulator::vadc_dma;
using DmaModel = emulator::VadcDmaModel;

class Acquisition : public ::testing::Test {
 protected:
  void SetUp() override {
    RegisterFile::get().reset();
    RegisterFile::get().read_hook = [this](std::uintptr_t a) { return model.read(a); };
  }
  void TearDown() override {
    RegisterFile::get().read_hook = nullptr;
    EXPECT_EQ(model.stray_writes(), 0U) << "DMA writes outside the landing buffer";
  }
  /// Drives one chirp: the flag edge, then `samples` synchronous
  /// conversions, entering the DMA interrupt whenever it is pending.
  /// True when the DMA interrupt reported a complete frame.
  template <typename Target>
  bool chirp(Target& t, unsigned samples) {
    t.on_chirp_start();
    bool done = false;
    for (unsigned i = 0; i < samples; ++i) {
      model.convert();
      if (model.interrupt_pending()) done = dma_interrupt(t) || done;
    }
    return done;
  }
  static bool dma_interrupt(AdcAcquisition& a) { return a.on_dma_interrupt(); }
  template <typename FrontEndT>
  static bool dma_interrupt(FrontEndT& fe) {
    fe.on_dma_interrupt();
    return false;
  }
  std::vector<std::uint16_t> landing = std::vector<std::uint16_t>(16384);
  DmaModel model{landing};
};

TEST_F(Acquisition, InitSetsUpOneSynchronousConversionOfEachGroupsInput) {
  std::vector<std::uint16_t> a(256), b(256);
  FrameBuffers fb(a, b);
  AdcAcquisition acq;
  ASSERT_EQ(acq.init(kAcq, landing, fb), AcquisitionStatus::kOk);
  auto& rf = RegisterFile::get();
  // SUCAL written after DIVA = 6 - 1 (fADCI = 144 MHz / 6 = 24 MHz).
  const auto globcfg = rf.writes_to(0x40004080U);
  ASSERT_EQ(globcfg.size(), 2U);
  EXPECT_EQ(globcfg[0], (1U << 15U) | 5U);
  EXPECT_EQ(globcfg[1], (1U << 31U) | 5U);
  const std::array<std::uint32_t, 4> physical{4, 6, 3, 0};
  for (unsigned g = 0; g < 4U; ++g) {
    // Logical channel 0 aliased to the board's input (ALIAS0), result register 0, right-aligned.
    EXPECT_EQ(rf.peek(group_base(g) + 0xB0U) & 0x1FU, physical[g]) << g;
    EXPECT_EQ(rf.peek(group_base(g) + 0x200U) & ~(1U << 10U), (0U << 16U) | (1U << 21U)) << g;
    EXPECT_EQ(rf.peek(group_base(g) + 0x280U), 1U << 31U) << g;  // RCR0.SRGEN: result event
    EXPECT_EQ(rf.peek(group_base(g) + 0x1B0U) & 0xFU, 0U) << g;  // event -> the group's SR0
  }
  // G0 is the master: CHCTR0.SYNC, SYNCTR evaluates the ready signals of
  // its three slaves; the slaves take the master on CI1.
  EXPECT_EQ(rf.peek(group_base(0) + 0x200U) & (1U << 10U), 1U << 10U);
  EXPECT_EQ(rf.peek(group_base(0) + 0xC0U), 0x70U);
  for (unsigned g = 1; g < 4U; ++g) {
    EXPECT_EQ(rf.peek(group_base(g) + 0x200U) & (1U << 10U), 0U);
    EXPECT_EQ(rf.peek(group_base(g) + 0xC0U), 1U);
  }
  // The master's queue waits for trigger input F (CCU43.SR3), rising edge,
  // with one refilled entry of channel 0 that needs the trigger.
  EXPECT_EQ(rf.peek(group_base(0) + 0x100U), (1U << 15U) | (2U << 13U) | (5U << 8U));
  EXPECT_EQ(rf.peek(group_base(0) + 0x104U) & 0x7U, 1U | (1U << 2U));
  EXPECT_EQ(rf.peek(group_base(0) + 0x110U), 0U | (1U << 5U) | (1U << 7U));
  // Digital input off on the analog pins (PDISC of P14 / P15).
  EXPECT_EQ(rf.peek(0x48028E60U), (1U << 4U) | (1U << 14U));
  EXPECT_EQ(rf.peek(0x48028F60U), (1U << 3U) | (1U << 8U));
  // VADC, ERU1, CCU43 and GPDMA0 released from reset.
  EXPECT_EQ(rf.peek(0x5000440CU) & ((1U << 0U) | (1U << 16U)), 0U);
  EXPECT_EQ(rf.peek(0x50004418U) & 1U, 0U);
  EXPECT_EQ(rf.peek(0x50004424U) & (1U << 4U), 0U);
}

TEST_F(Acquisition, InitRoutesEachGroupsResultEventThroughTheLineRouterToItsDmaChannel) {
  std::vector<std::uint16_t> a(256), b(256);
  FrameBuffers fb(a, b);
  AdcAcquisition acq;
  ASSERT_EQ(acq.init(kAcq, landing, fb), AcquisitionStatus::kOk);
  auto& rf = RegisterFile::get();
  const std::uint32_t srsel = rf.peek(kDlrSrsel0);
  EXPECT_EQ((srsel >> (4U * 4U)) & 0xFU, 1U);   // line 4 <- VADC G0SR0
  EXPECT_EQ((srsel >> (4U * 1U)) & 0xFU, 3U);   // line 1 <- VADC G1SR0
  EXPECT_EQ((srsel >> (4U * 5U)) & 0xFU, 4U);   // line 5 <- VADC G2SR0
  EXPECT_EQ((srsel >> (4U * 6U)) & 0xFU, 13U);  // line 6 <- VADC G3SR0
  EXPECT_EQ(rf.peek(kDlrLnen) & 0x72U, 0x72U);
  EXPECT_EQ(rf.peek(kDmaBase + 0x398U), 1U);  // DMACFGREG.DMA_EN
  for (unsigned c = 0; c < 4U; ++c) {
    // Source: result register 0 of group c; hardware handshake on the source from its line.
    EXPECT_EQ(rf.peek(dma_ch(c) + 0x00U), group_base(c) + 0x300U) << c;
    EXPECT_EQ((rf.peek(dma_ch(c) + 0x44U) >> 7U) & 0xFU, kLine[c]) << c;
    EXPECT_EQ(rf.peek(dma_ch(c) + 0x40U) & (1U << 11U), 0U) << c;  // HS_SEL_SRC: hardware
  }
  // Transfer-complete and error interrupts of channels 0..3 unmasked (with their write enables).
  EXPECT_EQ(rf.peek(kDmaBase + 0x310U), 0x0F0FU);
  EXPECT_EQ(rf.peek(kDmaBase + 0x330U), 0x0F0FU);
}

TEST_F(Acquisition, InitMakesSliceZeroTheSampleClockStoppedBySliceOnesStatus) {
  std::vector<std::uint16_t> a(256), b(256);
  FrameBuffers fb(a, b);
  AdcAcquisition acq;
  ASSERT_EQ(acq.init(kAcq, landing, fb), AcquisitionStatus::kOk);
  auto& rf = RegisterFile::get();
  EXPECT_EQ(rf.peek(kCcu43Slice0 + 0x00U), (13U << 4U) | (1U << 18U));  // EV1: input N (CCU43.ST1), rising
  EXPECT_EQ(rf.peek(kCcu43Slice0 + 0x04U), 2U << 2U);                   // ENDS: event 1 stops
  EXPECT_EQ(rf.peek(kCcu43Slice0 + 0xA8U) & 0x3U, 3U);                  // period match -> SR3
  EXPECT_EQ(rf.peek(kCcu43Slice1 + 0x14U) & (1U << 1U), 1U << 1U);      // single shot
  // ERU1 ETL2: PE | RE | OCS = 2, input A (P1.3); OGU2 service request on trigger.
  EXPECT_EQ(rf.peek(0x40044018U), 1U | (1U << 2U) | (2U << 4U));
  EXPECT_EQ(rf.peek(0x40044028U), 1U << 4U);
}

TEST_F(Acquisition, CalibrationThatNeverEndsIsReported) {
  RegisterFile::get().read_hook = [](std::uintptr_t a) -> std::optional<std::uint32_t> {
    if (a == group_base(1) + 0x80U) return 1U << 28U;  // CAL stays set
    return std::nullopt;
  };
  std::vector<std::uint16_t> a(16), b(16);
  FrameBuffers fb(a, b);
  AdcAcquisition acq;
  EXPECT_EQ(acq.init(kAcq, landing, fb), AcquisitionStatus::kCalibrationTimeout);
}

TEST_F(Acquisition, InputsSharingAGroupAreRefused) {
  AcquisitionConfig c = kAcq;
  c.inputs[3].group = 2;  // two inputs in G2, none in G3: no synchronous set
  std::vector<std::uint16_t> a(16), b(16);
  FrameBuffers fb(a, b);
  AdcAcquisition acq;
  EXPECT_EQ(acq.init(c, landing, fb), AcquisitionStatus::kInvalidInputs);
}

TEST_F(Acquisition, ArmSetsTheSamplePeriodAndAWindowEndingHalfAPeriodAfterTheLastSample) {
  std::vector<std::uint16_t> a(4096), b(4096);
  FrameBuffers fb(a, b);
  AdcAcquisition acq;
  ASSERT_EQ(acq.init(kAcq, landing, fb), AcquisitionStatus::kOk);
  auto& rf = RegisterFile::get();
  // 213 333 Hz at 144 MHz: 675 clocks, PRS = 674; 64 samples: window 63.5 periods.
  ASSERT_EQ(acq.arm(64, 16, ticks_per_sample(144'000'000U, 213'333U)), AcquisitionStatus::kOk);
  EXPECT_EQ(rf.peek(kCcu43Slice0 + 0x34U), 674U);
  EXPECT_EQ(rf.peek(kCcu43Slice1 + 0x24U), 0U);
  EXPECT_EQ(rf.peek(kCcu43Slice1 + 0x3CU), 63U * 675U + 337U);
  EXPECT_EQ(rf.peek(kCcu43Slice1 + 0x34U), 63U * 675U + 338U);
  EXPECT_EQ(acq.blocks_per_frame(), 1U);
}

TEST_F(Acquisition, LongWindowUsesThePrescalerToFitSixteenBits) {
  std::vector<std::uint16_t> a(16384), b(16384);
  FrameBuffers fb(a, b);
  AdcAcquisition acq;
  ASSERT_EQ(acq.init(kAcq, landing, fb), AcquisitionStatus::kOk);
  // 256 samples of 675 clocks: 255.5 periods = 172 462 clocks -> / 4 = 43 115.
  ASSERT_EQ(acq.arm(256, 16, 675U), AcquisitionStatus::kOk);
  EXPECT_EQ(RegisterFile::get().peek(kCcu43Slice1 + 0x24U), 2U);
  EXPECT_EQ(RegisterFile::get().peek(kCcu43Slice1 + 0x3CU), (255U * 675U + 337U) / 4U);
}

TEST_F(Acquisition, ArmRefusesPeriodsShorterThanAConversionAndFramesLargerThanTheBuffers) {
  std::vector<std::uint16_t> a(256), b(256);
  FrameBuffers fb(a, b);
  AdcAcquisition acq;
  ASSERT_EQ(acq.init(kAcq, landing, fb), AcquisitionStatus::kOk);
  // (2 + 12 + 2) ADC clocks of 6 timer clocks + 2 = 98 timer clocks.
  EXPECT_EQ(acq.arm(8, 2, 97U), AcquisitionStatus::kInvalidGeometry);
  EXPECT_EQ(acq.arm(8, 2, 98U), AcquisitionStatus::kOk);
  EXPECT_EQ(acq.arm(64, 2, 675U), AcquisitionStatus::kBufferTooSmall);  // 512 codes > 256
}

TEST_F(Acquisition, ChirpEdgeStartsTheWindowThenTheSampleClockFromItsPeriodValue) {
  std::vector<std::uint16_t> a(64), b(64);
  FrameBuffers fb(a, b);
  AdcAcquisition acq;
  ASSERT_EQ(acq.init(kAcq, landing, fb), AcquisitionStatus::kOk);
  ASSERT_EQ(acq.arm(4, 2, 675U), AcquisitionStatus::kOk);
  acq.begin_frame();
  auto& rf = RegisterFile::get();
  rf.log.clear();
  acq.on_chirp_start();
  EXPECT_EQ(rf.writes_to(kCcu43Slice0 + 0x70U), std::vector<std::uint32_t>{674U});  // TIMER = PR: sample 0 at once
  EXPECT_EQ(rf.writes_to(0x48004014U), std::vector<std::uint32_t>{1U << 17U});      // GCSC: ST1 cleared
  const long window = rf.first_write(kCcu43Slice1 + 0x0CU);
  const long clock = rf.first_write(kCcu43Slice0 + 0x0CU);
  ASSERT_GE(window, 0);
  EXPECT_GT(clock, window);
  EXPECT_EQ(acq.health().chirps, 1U);
}

TEST_F(Acquisition, FillsTheFrameChirpMajorInRx1IRx1QRx2IRx2QOrder) {
  constexpr unsigned kSamples = 8;
  constexpr unsigned kChirps = 3;
  std::vector<std::uint16_t> a(kSamples * kChirps * 4), b(a.size());
  FrameBuffers fb(a, b);
  AdcAcquisition acq;
  ASSERT_EQ(acq.init(kAcq, landing, fb), AcquisitionStatus::kOk);
  ASSERT_EQ(acq.arm(kSamples, kChirps, 675U), AcquisitionStatus::kOk);
  acq.begin_frame();
  EXPECT_FALSE(chirp(acq, kSamples));
  EXPECT_FALSE(chirp(acq, kSamples));
  EXPECT_TRUE(chirp(acq, kSamples));  // the third chirp completes the frame
  // Frame layout: [chirp][RX1 I, RX1 Q, RX2 I, RX2 Q = groups 0..3][sample].
  for (unsigned c = 0; c < kChirps; ++c) {
    for (unsigned k = 0; k < 4U; ++k) {
      for (unsigned n = 0; n < kSamples; ++n) {
        EXPECT_EQ(a[(c * 4U + k) * kSamples + n], DmaModel::code(k, c * kSamples + n)) << c << " " << k << " " << n;
      }
    }
  }
  EXPECT_EQ(acq.health().frames, 1U);
  EXPECT_FALSE(acq.frame_active());
  // One block of 24 transfers per channel.
  EXPECT_EQ(RegisterFile::get().writes_to(dma_ch(2) + 0x1CU), std::vector<std::uint32_t>{24U});
}

TEST_F(Acquisition, FrameLargerThanOneDmaBlockIsMovedInBlocksOfWholeChirps) {
  // 64 chirps x 64 samples = 4096 transfers per channel > 4095: 63 + 1 chirps.
  std::vector<std::uint16_t> a(16384), b(16384);
  FrameBuffers fb(a, b);
  AdcAcquisition acq;
  ASSERT_EQ(acq.init(kAcq, landing, fb), AcquisitionStatus::kOk);
  ASSERT_EQ(acq.arm(64, 64, 675U), AcquisitionStatus::kOk);
  EXPECT_EQ(acq.blocks_per_frame(), 2U);
  acq.begin_frame();
  bool done = false;
  for (unsigned c = 0; c < 64U; ++c) {
    done = chirp(acq, 64);
    EXPECT_EQ(done, c == 63U) << c;
  }
  EXPECT_EQ(RegisterFile::get().writes_to(dma_ch(0) + 0x1CU), (std::vector<std::uint32_t>{63U * 64U, 64U}));
  // The second block starts right after the first in each plane: chirp 63's data is in place.
  for (unsigned k = 0; k < 4U; ++k) {
    EXPECT_EQ(a[(63U * 4U + k) * 64U + 5U], DmaModel::code(k, 63U * 64U + 5U)) << k;
    EXPECT_EQ(a[(62U * 4U + k) * 64U + 63U], DmaModel::code(k, 62U * 64U + 63U)) << k;
  }
  EXPECT_EQ(acq.health().frames, 1U);
}

TEST_F(Acquisition, ChirpWithAMissingSampleDropsTheFrameAtTheNextEdge) {
  std::vector<std::uint16_t> a(64), b(64);
  FrameBuffers fb(a, b);
  AdcAcquisition acq;
  ASSERT_EQ(acq.init(kAcq, landing, fb), AcquisitionStatus::kOk);
  ASSERT_EQ(acq.arm(4, 3, 675U), AcquisitionStatus::kOk);
  acq.begin_frame();
  (void)chirp(acq, 3);  // one sample short
  acq.on_chirp_start();
  EXPECT_EQ(acq.health().broken_chirps, 1U);
  EXPECT_FALSE(acq.frame_active());
  EXPECT_EQ(acq.take_dropped_frames(), 1U);
  EXPECT_EQ(acq.take_dropped_frames(), 0U);
}

TEST_F(Acquisition, ChirpWithAnExtraSampleDropsTheFrameAtTheNextEdge) {
  std::vector<std::uint16_t> a(64), b(64);
  FrameBuffers fb(a, b);
  AdcAcquisition acq;
  ASSERT_EQ(acq.init(kAcq, landing, fb), AcquisitionStatus::kOk);
  ASSERT_EQ(acq.arm(4, 3, 675U), AcquisitionStatus::kOk);
  acq.begin_frame();
  (void)chirp(acq, 5);
  acq.on_chirp_start();
  EXPECT_EQ(acq.health().broken_chirps, 1U);
  EXPECT_EQ(acq.health().frames, 0U);
}

TEST_F(Acquisition, BlockEndingBeforeTheLastChirpsEdgeDropsTheFrame) {
  std::vector<std::uint16_t> a(64), b(64);
  FrameBuffers fb(a, b);
  AdcAcquisition acq;
  ASSERT_EQ(acq.init(kAcq, landing, fb), AcquisitionStatus::kOk);
  ASSERT_EQ(acq.arm(4, 2, 675U), AcquisitionStatus::kOk);
  acq.begin_frame();
  EXPECT_FALSE(chirp(acq, 8));  // the sample clock ran on through both chirps' samples
  EXPECT_EQ(acq.health().early_frames, 1U);
  EXPECT_EQ(acq.health().frames, 0U);
}

TEST_F(Acquisition, ResultLostInTheLineRouterDropsTheFrame) {
  std::vector<std::uint16_t> a(64), b(64);
  FrameBuffers fb(a, b);
  AdcAcquisition acq;
  ASSERT_EQ(acq.init(kAcq, landing, fb), AcquisitionStatus::kOk);
  ASSERT_EQ(acq.arm(4, 2, 675U), AcquisitionStatus::kOk);
  acq.begin_frame();
  (void)chirp(acq, 4);
  RegisterFile::get().write(kChEnReg, 0x0F00U);  // the channels stall (e.g. a bus master hogging)
  model.convert();
  model.convert();  // second request on a line with one pending: overrun
  acq.on_chirp_start();
  EXPECT_EQ(acq.health().line_overruns, 1U);
  EXPECT_FALSE(acq.frame_active());
  // The overrun flags were cleared and the lines re-enabled.
  EXPECT_EQ(RegisterFile::get().writes_to(kDlrOvrclr).back(), 0x72U);
  EXPECT_EQ(RegisterFile::get().peek(kDlrLnen) & 0x72U, 0x72U);
}

TEST_F(Acquisition, DmaBusErrorDropsTheFrame) {
  std::vector<std::uint16_t> a(64), b(64);
  FrameBuffers fb(a, b);
  AdcAcquisition acq;
  ASSERT_EQ(acq.init(kAcq, landing, fb), AcquisitionStatus::kOk);
  ASSERT_EQ(acq.arm(4, 2, 675U), AcquisitionStatus::kOk);
  acq.begin_frame();
  (void)chirp(acq, 2);
  model.raise_error(1);
  EXPECT_FALSE(acq.on_dma_interrupt());
  EXPECT_EQ(acq.health().dma_errors, 1U);
  EXPECT_FALSE(acq.frame_active());
  EXPECT_EQ(RegisterFile::get().writes_to(kClearErr).back(), 1U << 1U);
}

TEST_F(Acquisition, ConversionAfterTheLastBlockDoesNotShiftTheNextFrame) {
  constexpr unsigned kSamples = 4;
  std::vector<std::uint16_t> a(kSamples * 2 * 4), b(a.size());
  FrameBuffers fb(a, b);
  AdcAcquisition acq;
  ASSERT_EQ(acq.init(kAcq, landing, fb), AcquisitionStatus::kOk);
  ASSERT_EQ(acq.arm(kSamples, 2, 675U), AcquisitionStatus::kOk);
  acq.begin_frame();
  (void)chirp(acq, kSamples);
  ASSERT_TRUE(chirp(acq, kSamples + 1U));  // one conversion too many after the frame: pending in the DLR
  ASSERT_EQ(fb.complete(), FrameHandOver::kWaiting);
  acq.begin_frame();  // resets the pending request
  (void)chirp(acq, kSamples);
  ASSERT_TRUE(chirp(acq, kSamples));
  // Frame 2 starts with the conversion after the stray one (number 2 x 4 + 1).
  EXPECT_EQ(b[0], DmaModel::code(0, 2U * kSamples + 1U));
  EXPECT_EQ(acq.health().broken_chirps, 0U);
}

TEST_F(Acquisition, ChirpEdgesOutsideAFrameAreIgnored) {
  std::vector<std::uint16_t> a(64), b(64);
  FrameBuffers fb(a, b);
  AdcAcquisition acq;
  ASSERT_EQ(acq.init(kAcq, landing, fb), AcquisitionStatus::kOk);
  ASSERT_EQ(acq.arm(4, 2, 675U), AcquisitionStatus::kOk);
  RegisterFile::get().log.clear();
  acq.on_chirp_start();
  EXPECT_TRUE(RegisterFile::get().writes_to(kCcu43Slice0 + 0x0CU).empty());
  EXPECT_EQ(acq.health().chirps, 0U);
}

// --- Front end -------------------------------------------------------------------
struct FakeClock final : Clock {
  std::uint64_t t = 0;
  [[nodiscard]] std::uint64_t now_us() const noexcept override { return t; }
};

class FrontEnd : public Acquisition {
 protected:
  testing::MockBus bgt, pll, pga;
  FakeClock clock;
  std::vector<std::uint16_t> a = std::vector<std::uint16_t>(4096), b = std::vector<std::uint16_t>(4096);
  std::span<std::uint16_t> dma = std::span<std::uint16_t>(landing).first(4096);
  const RfPins pins{{4, 3}, {7, 11}, {2, 3}, {2, 2}, {1, 1}, 1};
};

void on_ready(void* ctx) noexcept {
  ++*static_cast<int*>(ctx);
}

TEST_F(FrontEnd, DeliversAFrameWithTimestampAndCallback) {
  Xmc4700RadarFrontEnd fe(bgt, pll, pga, pins, clock, a, b, dma);
  ASSERT_EQ(fe.init(kAcq), RadarStatus::kOk);
  RadarConfig c;  // 16 chirps x 64 samples = 4096 codes
  c.tx_enabled = false;
  ASSERT_EQ(fe.configure(c), RadarStatus::kOk);
  int ready = 0;
  fe.set_frame_ready_callback(on_ready, &ready);
  clock.t = 1'000'000;
  ASSERT_EQ(fe.start(), RadarStatus::kOk);
  fe.poll();  // frame due: TRIG2 edge
  EXPECT_EQ(pll.transfers.back(), (std::vector<std::uint8_t>{0x00, 58, 0x21}));
  for (unsigned chirp_index = 0; chirp_index < 16U; ++chirp_index) {
    (void)chirp(fe, 64);
  }
  EXPECT_EQ(ready, 1);
  RawFrame f;
  ASSERT_EQ(fe.acquire_frame(f), RadarStatus::kOk);
  EXPECT_EQ(f.codes.size(), 4096U);
  EXPECT_EQ(f.chirps_per_frame, 16U);
  EXPECT_EQ(f.samples_per_chirp, 64U);
  EXPECT_EQ(f.sequence, 0U);
  EXPECT_EQ(f.timestamp_us, 1'000'000U + 200U);  // first up-chirp 200 us after the trigger
  EXPECT_EQ(f.codes[64], DmaModel::code(1, 0));  // chirp 0, RX1 Q, sample 0 = group 1's first conversion
  fe.release_frame();
  EXPECT_EQ(fe.acquire_frame(f), RadarStatus::kNoFrame);
  EXPECT_EQ(fe.health().frames_delivered, 1U);
}

TEST_F(FrontEnd, NextFrameStartsOnlyAfterTheFramePeriod) {
  Xmc4700RadarFrontEnd fe(bgt, pll, pga, pins, clock, a, b, dma);
  ASSERT_EQ(fe.init(kAcq), RadarStatus::kOk);
  RadarConfig c;
  c.tx_enabled = false;
  ASSERT_EQ(fe.configure(c), RadarStatus::kOk);
  ASSERT_EQ(fe.start(), RadarStatus::kOk);
  fe.poll();
  const std::size_t after_first = pll.transfers.size();
  for (unsigned chirp_index = 0; chirp_index < 16U; ++chirp_index) {
    (void)chirp(fe, 64);
  }
  clock.t += 49'999;
  fe.poll();
  EXPECT_EQ(pll.transfers.size(), after_first);
  clock.t += 1;
  fe.poll();  // 50 ms after the first
  EXPECT_GT(pll.transfers.size(), after_first);
}

TEST_F(FrontEnd, FrameWithoutRampFlagsTimesOutAsAChipFault) {
  Xmc4700RadarFrontEnd fe(bgt, pll, pga, pins, clock, a, b, dma);
  ASSERT_EQ(fe.init(kAcq), RadarStatus::kOk);
  RadarConfig c;
  c.tx_enabled = false;
  ASSERT_EQ(fe.configure(c), RadarStatus::kOk);
  ASSERT_EQ(fe.start(), RadarStatus::kOk);
  fe.poll();
  // 16 x 500 us of chirps: twice that plus margin passes without any flag.
  clock.t += 2U * (16U * 500U + 200U) + 10'000U + 1U;
  fe.poll();
  EXPECT_EQ(fe.health().chip_faults, 1U);
}

TEST_F(FrontEnd, UnreleasedFrameCausesCountedOverruns) {
  Xmc4700RadarFrontEnd fe(bgt, pll, pga, pins, clock, a, b, dma);
  ASSERT_EQ(fe.init(kAcq), RadarStatus::kOk);
  RadarConfig c;
  c.tx_enabled = false;
  ASSERT_EQ(fe.configure(c), RadarStatus::kOk);
  ASSERT_EQ(fe.start(), RadarStatus::kOk);
  RawFrame f;
  for (int frame = 0; frame < 3; ++frame) {
    fe.poll();
    for (unsigned chirp_index = 0; chirp_index < 16U; ++chirp_index) {
      (void)chirp(fe, 64);
    }
    if (frame == 0) {
      ASSERT_EQ(fe.acquire_frame(f), RadarStatus::kOk);  // held, never released
    }
    clock.t += 50'000;
  }
  EXPECT_EQ(fe.health().overruns, 2U);
  EXPECT_EQ(fe.health().frames_delivered, 1U);
  EXPECT_EQ(f.sequence, 0U);
}

TEST_F(FrontEnd, AcceptsOneMegasampleASecond) {
  Xmc4700RadarFrontEnd fe(bgt, pll, pga, pins, clock, a, b, dma);
  ASSERT_EQ(fe.init(kAcq), RadarStatus::kOk);
  RadarConfig c;
  c.sample_rate_hz = 1'000'000;  // 144 timer clocks per sample
  c.tx_enabled = false;
  ASSERT_EQ(fe.configure(c), RadarStatus::kOk);
  EXPECT_EQ(RegisterFile::get().peek(kCcu43Slice0 + 0x34U), 143U);
}

TEST_F(FrontEnd, RefusesSamplesThatWouldFallAfterTheChirpOnceTheStartLatencyIsAdded) {
  Xmc4700RadarFrontEnd fe(bgt, pll, pga, pins, clock, a, b, dma);
  ASSERT_EQ(fe.init(kAcq), RadarStatus::kOk);
  RadarConfig c;
  c.tx_enabled = false;
  // 63 periods of 685 clocks = 299.69 us of a 300 us chirp (valid for the
  // hal contract); with 1 us from the flag edge to sample 0 the last sample
  // would come 0.69 us after the chirp.
  c.sample_rate_hz = 210'350;
  ASSERT_EQ(validate(c), RadarStatus::kOk);
  EXPECT_EQ(fe.configure(c), RadarStatus::kInvalidConfig);
  c.sample_rate_hz = 212'000;  // 679 clocks: 63 x 679 + 144 = 42 921 <= 43 200
  EXPECT_EQ(fe.configure(c), RadarStatus::kOk);
}

TEST_F(FrontEnd, DroppedFrameIsNotAChipFaultAndTheNextFrameStartsOnSchedule) {
  Xmc4700RadarFrontEnd fe(bgt, pll, pga, pins, clock, a, b, dma);
  ASSERT_EQ(fe.init(kAcq), RadarStatus::kOk);
  RadarConfig c;
  c.tx_enabled = false;
  ASSERT_EQ(fe.configure(c), RadarStatus::kOk);
  ASSERT_EQ(fe.start(), RadarStatus::kOk);
  fe.poll();
  (void)chirp(fe, 63);  // one sample short
  (void)chirp(fe, 64);  // this edge finds it: frame dropped
  EXPECT_EQ(fe.acquisition_health().broken_chirps, 1U);
  clock.t += 50'000;
  fe.poll();
  for (unsigned chirp_index = 0; chirp_index < 16U; ++chirp_index) (void)chirp(fe, 64);
  EXPECT_EQ(fe.health().chip_faults, 0U);
  EXPECT_EQ(fe.health().frames_delivered, 1U);
}

TEST_F(FrontEnd, RefusesFramesLargerThanItsBuffersAndTooFastSampling) {
  Xmc4700RadarFrontEnd fe(bgt, pll, pga, pins, clock, a, b, dma);
  ASSERT_EQ(fe.init(kAcq), RadarStatus::kOk);
  RadarConfig c;
  c.chirps_per_frame = 32;  // 8192 codes > 4096
  c.chirp_repetition_us = 500;
  EXPECT_EQ(fe.configure(c), RadarStatus::kInvalidConfig);
  RadarConfig fast;
  fast.sample_rate_hz = 1'500'000;  // 96 timer clocks: shorter than one conversion (98)
  fast.samples_per_chirp = 64;
  EXPECT_EQ(fe.configure(fast), RadarStatus::kInvalidConfig);
  EXPECT_EQ(fe.start(), RadarStatus::kNotConfigured);
}

}  // namespace
}  // namespace radavoid::hal::xmc4700

namespace radavoid::hal::xmc4700 {
namespace {

TEST_F(FrontEnd, ReadsTheBgtTemperatureBetweenFrames) {
  Xmc4700RadarFrontEnd fe(bgt, pll, pga, pins, clock, a, b, dma);
  ASSERT_EQ(fe.init(kAcq), RadarStatus::kOk);
  // G3 CH5 (result register 5) reads code 1836 = 1479.6 mV of 3300 mV.
  RegisterFile::get().read_hook = [](std::uintptr_t addr) -> std::optional<std::uint32_t> {
    if (addr == group_base(3) + 0x300U + 4U * 5U) return (1U << 31U) | 1836U;
    return std::nullopt;
  };
  float t = 0.0f;
  ASSERT_TRUE(fe.read_temperature_c({3, 5, {15, 13}}, 3300.0f, t));
  const double mv = 1836.0 * 3300.0 / 4095.0;
  EXPECT_NEAR(t, 0.2629 * mv - 364.32, 0.01);
  // The BGT was switched to the temperature output and back.
  const auto n = bgt.transfers.size();
  EXPECT_EQ(bgt.transfers[n - 2], (std::vector<std::uint8_t>{0x30, 0x48}));
  EXPECT_EQ(bgt.transfers[n - 1], (std::vector<std::uint8_t>{0x10, 0x48}));
  // Conversion requested on channel 5 of group 3.
  EXPECT_EQ(RegisterFile::get().writes_to(group_base(3) + 0x110U).back(), 5U);
}

TEST_F(FrontEnd, TemperatureReadFailsWithoutAValidResult) {
  Xmc4700RadarFrontEnd fe(bgt, pll, pga, pins, clock, a, b, dma);
  ASSERT_EQ(fe.init(kAcq), RadarStatus::kOk);
  RegisterFile::get().read_hook = nullptr;  // result never valid
  float t = 0.0f;
  EXPECT_FALSE(fe.read_temperature_c({3, 5, {15, 13}}, 3300.0f, t));
}

}  // namespace
}  // namespace radavoid::hal::xmc4700
