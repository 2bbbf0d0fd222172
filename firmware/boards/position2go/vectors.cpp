// Vector table and reset handler of the Position2Go firmware (XMC4700):
// 16 core entries and the 112 interrupt nodes 0..111 of the XMC4700.
//
// Every device interrupt has a weak handler IRQ<n>_Handler that aliases
// Unexpected_IRQHandler (records a fault); a driver takes interrupt n by
// defining IRQ<n>_Handler. The node numbers are in hal/xmc4700/irq.hpp.
#include "../cortex_m4/vectors.hpp"
#include "../cortex_m4/startup.hpp"

extern "C" {
// Branches (keeping LR = EXC_RETURN) to the common handler, which records
// the unexpected interrupt as a fault.
[[gnu::naked]] void default_device_handler() noexcept {
  asm volatile("b Unexpected_IRQHandler");
}
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ0_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ1_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ2_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ3_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ4_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ5_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ6_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ7_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ8_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ9_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ10_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ11_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ12_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ13_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ14_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ15_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ16_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ17_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ18_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ19_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ20_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ21_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ22_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ23_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ24_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ25_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ26_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ27_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ28_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ29_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ30_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ31_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ32_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ33_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ34_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ35_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ36_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ37_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ38_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ39_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ40_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ41_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ42_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ43_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ44_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ45_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ46_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ47_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ48_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ49_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ50_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ51_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ52_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ53_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ54_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ55_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ56_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ57_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ58_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ59_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ60_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ61_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ62_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ63_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ64_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ65_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ66_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ67_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ68_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ69_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ70_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ71_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ72_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ73_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ74_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ75_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ76_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ77_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ78_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ79_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ80_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ81_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ82_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ83_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ84_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ85_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ86_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ87_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ88_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ89_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ90_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ91_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ92_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ93_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ94_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ95_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ96_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ97_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ98_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ99_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ100_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ101_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ102_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ103_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ104_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ105_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ106_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ107_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ108_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ109_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ110_Handler() noexcept;
[[gnu::weak, gnu::alias("default_device_handler")]] void IRQ111_Handler() noexcept;
}

namespace {

[[gnu::section(".vectors"), gnu::used]] constinit const radavoid::board::VectorTable<112> g_vectors = {
    __stack_top,
    RADAVOID_CORE_VECTORS,
    {
        IRQ0_Handler,   IRQ1_Handler,   IRQ2_Handler,   IRQ3_Handler,   IRQ4_Handler,   IRQ5_Handler,   IRQ6_Handler,
        IRQ7_Handler,   IRQ8_Handler,   IRQ9_Handler,   IRQ10_Handler,  IRQ11_Handler,  IRQ12_Handler,  IRQ13_Handler,
        IRQ14_Handler,  IRQ15_Handler,  IRQ16_Handler,  IRQ17_Handler,  IRQ18_Handler,  IRQ19_Handler,  IRQ20_Handler,
        IRQ21_Handler,  IRQ22_Handler,  IRQ23_Handler,  IRQ24_Handler,  IRQ25_Handler,  IRQ26_Handler,  IRQ27_Handler,
        IRQ28_Handler,  IRQ29_Handler,  IRQ30_Handler,  IRQ31_Handler,  IRQ32_Handler,  IRQ33_Handler,  IRQ34_Handler,
        IRQ35_Handler,  IRQ36_Handler,  IRQ37_Handler,  IRQ38_Handler,  IRQ39_Handler,  IRQ40_Handler,  IRQ41_Handler,
        IRQ42_Handler,  IRQ43_Handler,  IRQ44_Handler,  IRQ45_Handler,  IRQ46_Handler,  IRQ47_Handler,  IRQ48_Handler,
        IRQ49_Handler,  IRQ50_Handler,  IRQ51_Handler,  IRQ52_Handler,  IRQ53_Handler,  IRQ54_Handler,  IRQ55_Handler,
        IRQ56_Handler,  IRQ57_Handler,  IRQ58_Handler,  IRQ59_Handler,  IRQ60_Handler,  IRQ61_Handler,  IRQ62_Handler,
        IRQ63_Handler,  IRQ64_Handler,  IRQ65_Handler,  IRQ66_Handler,  IRQ67_Handler,  IRQ68_Handler,  IRQ69_Handler,
        IRQ70_Handler,  IRQ71_Handler,  IRQ72_Handler,  IRQ73_Handler,  IRQ74_Handler,  IRQ75_Handler,  IRQ76_Handler,
        IRQ77_Handler,  IRQ78_Handler,  IRQ79_Handler,  IRQ80_Handler,  IRQ81_Handler,  IRQ82_Handler,  IRQ83_Handler,
        IRQ84_Handler,  IRQ85_Handler,  IRQ86_Handler,  IRQ87_Handler,  IRQ88_Handler,  IRQ89_Handler,  IRQ90_Handler,
        IRQ91_Handler,  IRQ92_Handler,  IRQ93_Handler,  IRQ94_Handler,  IRQ95_Handler,  IRQ96_Handler,  IRQ97_Handler,
        IRQ98_Handler,  IRQ99_Handler,  IRQ100_Handler, IRQ101_Handler, IRQ102_Handler, IRQ103_Handler, IRQ104_Handler,
        IRQ105_Handler, IRQ106_Handler, IRQ107_Handler, IRQ108_Handler, IRQ109_Handler, IRQ110_Handler, IRQ111_Handler,
    },
};
static_assert(sizeof(g_vectors) == (16 + 112) * 4, "16 core + 112 device entries");

}  // namespace

extern "C" void Reset_Handler() noexcept {
  radavoid::board::cortex_m4_reset(&g_vectors, app_main);
}
