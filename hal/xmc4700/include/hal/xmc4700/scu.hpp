#pragma once
/// @file
/// Peripheral reset release and clock un-gating (SCU_RESET PRCLRn, SCU_CLK
/// CGATCLRn). XMC4700 peripherals come out of a system reset held in reset;
/// the gating bits use the same positions as the reset bits.

#include <cstdint>

namespace radavoid::hal::xmc4700 {

/// Register index (0..3) and bit of a peripheral in PRxxx / CGATxxx (docs/position2go.md).
struct PeripheralBit {
  std::uint8_t reg;
  std::uint8_t bit;
};

namespace peripheral {
inline constexpr PeripheralBit kVadc{0, 0};
inline constexpr PeripheralBit kCcu40{0, 2};
inline constexpr PeripheralBit kCcu80{0, 7};
inline constexpr PeripheralBit kUsic0{0, 11};
inline constexpr PeripheralBit kEru1{0, 16};
inline constexpr PeripheralBit kCcu43{1, 0};
inline constexpr PeripheralBit kUsic1{1, 7};
inline constexpr PeripheralBit kUsic2{1, 8};
inline constexpr PeripheralBit kPorts{1, 9};
inline constexpr PeripheralBit kWdt{2, 1};
inline constexpr PeripheralBit kGpdma0{2, 4};
inline constexpr PeripheralBit kGpdma1{2, 5};
}  // namespace peripheral

enum class [[nodiscard]] ScuStatus : std::uint8_t{
    kOk = 0,
    kStillInReset,  ///< PRSTATn still shows the reset after the bounded wait
};

/// Un-gates the clock, releases the reset, and waits (bounded) until PRSTAT
/// shows the peripheral out of reset.
ScuStatus peripheral_enable(PeripheralBit p) noexcept;

}  // namespace radavoid::hal::xmc4700
