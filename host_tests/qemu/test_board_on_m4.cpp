// The Position2Go drivers' arithmetic and interrupt paths on the emulated
// Cortex-M4F (registers in a RAM bank): the LMX2491 ramp programme with the
// M4's 64-bit division helpers, the UART divider, and one frame through the
// DMA acquisition's interrupt handlers.
#include <array>

#include "hal/chips/lmx2491.hpp"
#include "hal/frame_buffers.hpp"
#include "hal/xmc4700/adc_acquisition.hpp"
#include "hal/xmc4700/mmio_ram.hpp"
#include "hal/xmc4700/usic_uart.hpp"
#include "qtest.hpp"

namespace {
using namespace radavoid::hal::xmc4700;
using namespace radavoid::hal::chips;
using radavoid::hal::FrameBuffers;
using radavoid::hal::FrameHandOver;

void ramp_on_target() {
  // Default: 24.025 GHz + 200 MHz in 300 us at fPD = 40 MHz: 12 000 ramp
  // clocks; 200 MHz / 16 / 40 MHz * 2^24 = 5 242 880 units -> INC = 436.
  RampProgramme p{};
  QCHECK(plan_ramp(RampRequest{}, p) == Lmx2491Status::kOk);
  QCHECK(p.segments[3].length == 12000U);
  QCHECK(p.segments[3].increment == 436U);
  // Down: 436 * 12000 / 4000 = 1308 units per clock, negative.
  QCHECK(p.segments[1].increment == (1U << 30U) - 1308U);
  QCHECK(p.chirp_start_hz >= 24'025'000'000ULL && p.chirp_start_hz < 24'025'000'039ULL);
  QCHECK(p.chirp_end_hz <= 24'225'000'000ULL);
  // Base = start + down: N = floor(units / 2^24) = 37 (37.54 x 640 MHz = 24.025 GHz).
  QCHECK(p.pll_n == 37U);
  QCHECK(p.ramp_count == 65U);
  QCHECK(plan_ramp(RampRequest{24'100'000'000ULL, 200'000'000U, 300U, 500U, 16U}, p) == Lmx2491Status::kOutOfBand);
}

void uart_divider_on_target() {
  const UartDivider d = uart_divider(144'000'000U, 115200U);
  const std::uint32_t baud = uart_baud_hz(144'000'000U, d);
  QCHECK(baud > 115085U && baud < 115316U);  // within 0.1 %
}

void acquisition_on_target() {
  // Two chirps of 8 samples: the chirp interrupt's transfer-count check
  // and the frame interrupt's copy from the DMA planes into the frame
  // layout, with the DMA's writes and status played by the RAM bank.
  mmio_ram::reset();
  static std::array<std::uint16_t, 4 * 8 * 2> a{}, b{}, landing{};
  FrameBuffers fb(a, b);
  AdcAcquisition acq;
  const AcquisitionConfig cfg{
      {{{0, 4, {14, 4}}, {1, 6, {14, 14}}, {2, 3, {15, 3}}, {3, 0, {15, 8}}}}, 144'000'000U, 6U, 0U};
  QCHECK(acq.init(cfg, landing, fb) == AcquisitionStatus::kOk);
  QCHECK(acq.arm(8, 2, 675U) == AcquisitionStatus::kOk);
  acq.begin_frame();
  constexpr std::uintptr_t kDma = 0x50014000U;
  for (unsigned chirp = 0; chirp < 2U; ++chirp) {
    for (unsigned k = 0; k < 4U; ++k) mmio_ram::poke(kDma + 0x58U * k + 0x1CU, 8U * chirp);  // transfers so far
    acq.on_chirp_start();
    QCHECK(acq.frame_active());
    // The DMA's writes: plane k (group k), chirp after chirp.
    for (unsigned s = 0; s < 8U; ++s) {
      for (unsigned k = 0; k < 4U; ++k)
        landing[k * 16U + chirp * 8U + s] = static_cast<std::uint16_t>(100U * (k + 1U) + chirp * 8U + s);
    }
  }
  mmio_ram::poke(kDma + 0x2E8U, 0xFU);  // STATUSTFR: channels 0..3 done
  QCHECK(acq.on_dma_interrupt());
  QCHECK(fb.complete() == FrameHandOver::kWaiting);
  const auto frame = fb.acquire();
  QCHECK(frame.size() == a.size());
  // Layout: chirp 1, RX2 I (k = 2), sample 7 -> (1 * 4 + 2) * 8 + 7.
  QCHECK(frame[(1 * 4 + 2) * 8 + 7] == 300U + 8U + 7U);
  QCHECK(frame[0] == 100U);
  QCHECK(frame[8] == 200U);
  QCHECK(acq.health().frames == 1U && acq.health().broken_chirps == 0U);
  QCHECK(mmio_ram::dropped_writes() == 0U);
}

}  // namespace

extern "C" int app_main() {
  ramp_on_target();
  uart_divider_on_target();
  acquisition_on_target();
  radavoid::qtest::finish();
}
