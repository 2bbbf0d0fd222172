#pragma once
/// @file
/// Board composition (the Position2Go, not the MCU): the RF chain, BGT24MTR12 + LMX2491 + PGA112 behind their
/// supply switches, brought up in the order and with the delays of
/// docs/position2go.md, configured from a hal::RadarConfig, watched for a silent
/// chip reset, and shut down (TX first) on request or on a fault.
///
/// Power-up: BGT LDO on, 1 ms; PGA LDO on, 1 ms; BGT power switch on (active
/// low), 100 us; BGT control word (PA off), 50 us; PLL chip enable, 100 us;
/// PLL ramp programme; PGA gain. TX on waits 1 ms for the VCO to settle.

#include <cstdint>

#include "hal/chips/bgt24mtr12.hpp"
#include "hal/chips/lmx2491.hpp"
#include "hal/chips/pga112.hpp"
#include "hal/radar_front_end.hpp"
#include "hal/xmc4700/clock_tree.hpp"
#include "hal/xmc4700/gpio.hpp"

// Board code; the namespace is still the one the board's main.cpp names it by.
namespace radavoid::hal::xmc4700 {

struct RfPins {
  Pin bgt_ldo_enable;      ///< high = on
  Pin pga_ldo_enable;      ///< high = on
  Pin bgt_power_switch_n;  ///< low = BGT powered
  Pin pll_chip_enable;     ///< high = on
  Pin pll_trig2;           ///< MCU -> PLL: rising edge starts the ramp sequence
  std::uint8_t pga_channel;
};

struct RfTiming {
  std::uint32_t ldo_settle_us = 1000U;
  std::uint32_t bgt_switch_settle_us = 100U;
  std::uint32_t bgt_word_settle_us = 50U;
  std::uint32_t pll_enable_settle_us = 100U;
  std::uint32_t vco_settle_us = 1000U;
  std::uint32_t trigger_pulse_us = 1U;
};

template <chips::SpiDevice BgtBus, chips::SpiDevice PllBus, chips::SpiDevice PgaBus>
class Position2GoRf {
 public:
  Position2GoRf(BgtBus& bgt, PllBus& pll, PgaBus& pga, const RfPins& pins, const RfTiming& timing = {}) noexcept
      : bgt_(bgt), pll_(pll), pga_(pga), pins_(pins), timing_(timing) {}

  /// Supplies and chips up in the documented order, PA off, PLL reset and
  /// routed, no ramp yet. kChipFault when a chip write fails.
  RadarStatus power_up() noexcept {
    gpio_make_output(pins_.pll_trig2, false);
    gpio_make_output(pins_.pll_chip_enable, false);
    gpio_make_output(pins_.bgt_power_switch_n, true);
    gpio_make_output(pins_.bgt_ldo_enable, true);
    delay_us(timing_.ldo_settle_us);
    gpio_make_output(pins_.pga_ldo_enable, true);
    delay_us(timing_.ldo_settle_us);
    gpio_write(pins_.bgt_power_switch_n, false);
    delay_us(timing_.bgt_switch_settle_us);
    if (bgt_.init() != chips::Bgt24Status::kOk) return fault();
    delay_us(timing_.bgt_word_settle_us);
    gpio_write(pins_.pll_chip_enable, true);
    delay_us(timing_.pll_enable_settle_us);
    if (pll_.init() != chips::Lmx2491Status::kOk) return fault();
    powered_ = true;
    return RadarStatus::kOk;
  }

  /// Ramp programme, PGA gain and TX state for `config`. On kInvalidConfig
  /// nothing was written. TX stays off while reprogramming.
  RadarStatus configure(const RadarConfig& config) noexcept {
    if (!powered_) return RadarStatus::kNotConfigured;
    if (validate(config) != RadarStatus::kOk) return RadarStatus::kInvalidConfig;
    chips::RampProgramme programme{};
    const chips::RampRequest request{config.start_frequency_hz, config.bandwidth_hz, config.chirp_time_us,
                                     config.chirp_repetition_us, config.chirps_per_frame};
    if (chips::plan_ramp(request, programme) != chips::Lmx2491Status::kOk) return RadarStatus::kInvalidConfig;
    if (bgt_.set_tx(false) != chips::Bgt24Status::kOk) return fault();
    if (pll_.program(programme) != chips::Lmx2491Status::kOk) return fault();
    if (pga_.set_gain(config.pga_gain_code, pins_.pga_channel) != chips::Pga112Status::kOk) return fault();
    if (config.tx_enabled) {
      if (bgt_.set_tx(true) != chips::Bgt24Status::kOk) return fault();
      delay_us(timing_.vco_settle_us);
    }
    programme_ = programme;
    configured_ = true;
    return RadarStatus::kOk;
  }

  /// Arms the ramp generator and gives the TRIG2 edge: one frame of chirps.
  RadarStatus start_frame() noexcept {
    if (!configured_) return RadarStatus::kNotConfigured;
    if (pll_.enable_ramp(true) != chips::Lmx2491Status::kOk) return fault();
    gpio_write(pins_.pll_trig2, false);
    gpio_write(pins_.pll_trig2, true);   // rising edge: trigger A
    delay_us(timing_.trigger_pulse_us);  // many PFD cycles (25 ns each) wide
    gpio_write(pins_.pll_trig2, false);
    return RadarStatus::kOk;
  }

  /// Routes the BGT24MTR12's analog output (temperature, TX power).
  RadarStatus set_analog_output(chips::Bgt24Analog what) noexcept {
    if (!powered_) return RadarStatus::kNotConfigured;
    return bgt_.set_analog_output(what) == chips::Bgt24Status::kOk ? RadarStatus::kOk : fault();
  }

  /// Ramp generator off (the current sequence stops).
  RadarStatus stop_ramp() noexcept {
    if (!powered_) return RadarStatus::kNotConfigured;
    return pll_.enable_ramp(false) == chips::Lmx2491Status::kOk ? RadarStatus::kOk : fault();
  }

  /// Read-back of the LMX2491's key register: kChipFault (and a count) when
  /// the chip lost its programme.
  RadarStatus check_chips() noexcept {
    if (!configured_) return RadarStatus::kNotConfigured;
    return pll_.check_alive() == chips::Lmx2491Status::kOk ? RadarStatus::kOk : fault();
  }

  /// TX off first, then PGA shutdown, PLL disabled, BGT and LDOs off.
  void shutdown() noexcept {
    (void)bgt_.set_tx(false);
    (void)pga_.shutdown();
    gpio_write(pins_.pll_chip_enable, false);
    gpio_write(pins_.bgt_power_switch_n, true);
    gpio_write(pins_.pga_ldo_enable, false);
    gpio_write(pins_.bgt_ldo_enable, false);
    powered_ = false;
    configured_ = false;
  }

  [[nodiscard]] std::uint32_t chip_faults() const noexcept { return chip_faults_; }
  [[nodiscard]] bool tx_on() const noexcept { return bgt_.tx_on(); }
  [[nodiscard]] const chips::RampProgramme& programme() const noexcept { return programme_; }

 private:
  RadarStatus fault() noexcept {
    ++chip_faults_;
    configured_ = false;
    return RadarStatus::kChipFault;
  }

  chips::Bgt24mtr12<BgtBus> bgt_;
  chips::Lmx2491<PllBus> pll_;
  chips::Pga112<PgaBus> pga_;
  RfPins pins_;
  RfTiming timing_;
  chips::RampProgramme programme_{};
  bool powered_ = false;
  bool configured_ = false;
  std::uint32_t chip_faults_ = 0;
};

}  // namespace radavoid::hal::xmc4700
