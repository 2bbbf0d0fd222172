#include "board.hpp"

#include "../cortex_m4/startup.hpp"
#include "hal/xmc4700/clock_tree.hpp"

namespace radavoid::board {

void led_init() noexcept {
  hal::xmc4700::gpio_make_output(kLedPin, false);
}

void led_set(bool on) noexcept {
  hal::xmc4700::gpio_write(kLedPin, on);
}

void rf_force_off() noexcept {
  hal::xmc4700::gpio_write(kBgtPowerSwitchN, true);
  hal::xmc4700::gpio_write(kPllChipEnable, false);
  hal::xmc4700::gpio_write(kPgaLdoEnable, false);
  hal::xmc4700::gpio_write(kBgtLdoEnable, false);
}

// No console on the board: the line number is kept in the fault record.
void board_report_assert(const char* /*file*/, int /*line*/, const char* /*expression*/) noexcept {}

void board_fault_stop(const FaultRecord& /*record*/) noexcept {
  // Interrupts are already off, so no driver can transmit any more; the RF
  // chain loses its supplies (the PA cannot stay on). The fault pattern is a
  // 5 Hz blink; the watchdog (once started) resets the board, and the record
  // survives in .noinit.
  rf_force_off();
  for (;;) {
    led_set(true);
    hal::xmc4700::delay_us(100'000U);
    led_set(false);
    hal::xmc4700::delay_us(100'000U);
  }
}

}  // namespace radavoid::board
