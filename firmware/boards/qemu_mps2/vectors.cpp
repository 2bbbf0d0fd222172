// Vector table and reset handler of the QEMU mps2-an386 images.
#include "../cortex_m4/vectors.hpp"
#include "../cortex_m4/startup.hpp"

namespace {

// mps2-an386 wires 32 external interrupts (UARTs, timers, ...); the images use
// none of them, so every one is unexpected.
#define U Unexpected_IRQHandler
[[gnu::section(".vectors"), gnu::used]] constinit const radavoid::board::VectorTable<32> g_vectors = {
    __stack_top,
    RADAVOID_CORE_VECTORS,
    {U, U, U, U, U, U, U, U, U, U, U, U, U, U, U, U, U, U, U, U, U, U, U, U, U, U, U, U, U, U, U, U},
};
#undef U

}  // namespace

extern "C" void Reset_Handler() noexcept {
  radavoid::board::cortex_m4_reset(&g_vectors, app_main);
}
