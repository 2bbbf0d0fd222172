// Instruction counts of the Position2Go drivers' hot paths on the emulated
// Cortex-M4F (registers in a RAM bank, so peripheral wait states are not
// included): the DMA acquisition's interrupts over one frame and the
// LMX2491 ramp planner.
#include <array>

#include "bench.hpp"
#include "hal/chips/lmx2491.hpp"
#include "hal/frame_buffers.hpp"
#include "hal/xmc4700/adc_acquisition.hpp"
#include "hal/xmc4700/mmio.hpp"
#include "hal/xmc4700/mmio_ram.hpp"
#include "hal/xmc4700/regs/gpdma.hpp"

namespace radavoid::bench {

void run_board_benchmarks() noexcept {
  using namespace hal::xmc4700;
  using namespace hal::chips;
  using hal::FrameBuffers;
  mmio_ram::reset();
  // The DMA acquisition's interrupt work for the default 16 x 64 frame
  // (registers in the RAM bank; the transfer counts the chirp interrupt
  // checks and the DMA's completion status are poked in as the hardware
  // would set them).
  static std::array<std::uint16_t, 64U * 4U * 16U> a{}, b{}, landing{};
  FrameBuffers fb(a, b);
  AdcAcquisition acq;
  const AcquisitionConfig cfg{
      {{{0, 4, {14, 4}}, {1, 6, {14, 14}}, {2, 3, {15, 3}}, {3, 0, {15, 8}}}}, 144'000'000U, 6U, 0U};
  if (acq.init(cfg, landing, fb) != AcquisitionStatus::kOk || acq.arm(64, 16, 675U) != AcquisitionStatus::kOk) return;
  namespace dma = reg::gpdma;
  const auto counts = [](std::uint32_t transfers) {
    for (unsigned k = 0; k < 4U; ++k) mmio_ram::poke(dma::dma_channel(k) + dma::kCtlh, transfers);
  };
  volatile bool done = false;
  const auto frame = [&] {
    acq.begin_frame();
    for (std::uint32_t c = 0; c < 16U; ++c) {
      counts(c * 64U);
      acq.on_chirp_start();
    }
    mmio_ram::poke(dma::kDmaStatusTfr, 0xFU);
    done = acq.on_dma_interrupt();
  };
  const std::uint32_t accesses_before = mmio_ram::accesses();
  frame();
  const std::uint32_t accesses_per_frame = mmio_ram::accesses() - accesses_before;
  const std::uint64_t whole = instructions_per_call(frame, 20);
  const std::uint64_t setup_only = instructions_per_call(
      [&] {
        acq.begin_frame();
        counts(0U);
      },
      50);
  const std::uint64_t setup_and_chirp = instructions_per_call(
      [&] {
        acq.begin_frame();
        counts(0U);
        acq.on_chirp_start();
      },
      50);
  (void)done;
  report("acq_chirp_interrupt_on_ram_bank", setup_and_chirp > setup_only ? setup_and_chirp - setup_only : 0U, "instr");
  report("acq_frame_16x64_all_interrupts_on_ram_bank", whole, "instr");
  report("acq_register_accesses_per_frame_16x64", accesses_per_frame, "accesses");

  RampProgramme p{};
  volatile unsigned status = 0;
  report("lmx2491_plan_ramp",
         instructions_per_call([&] { status = static_cast<unsigned>(plan_ramp(RampRequest{}, p)); }, 200), "instr");
  (void)status;
}

}  // namespace radavoid::bench
