#pragma once
/// @file
/// Board composition: hal::RadarFrontEnd on the Position2Go, from the
/// XMC4700 drivers and the chip drivers (hal/chips): the RF chain (Position2GoRf), the
/// chirp-synchronous DMA acquisition (AdcAcquisition, which owns the DMA
/// landing buffer) and the double-buffered hand-over (FrameBuffers). Frames
/// are started by poll() every frame_period_ms; the DMA interrupt that
/// completes a frame hands it over and calls the frame-ready callback; a
/// frame that does not complete in time (no ramp flags: PLL unlocked, reset
/// or absent) is abandoned and counted as a chip fault; a frame the
/// acquisition's checks dropped (wrong sample count, lost results, DMA
/// error) is counted in acquisition_health() and the next one starts on
/// schedule.
///
/// Interrupt wiring (the board's handlers): ERU1.SR2 (node 7) ->
/// on_chirp_start(), GPDMA0 (node 105) -> on_dma_interrupt().

#include <cstdint>
#include <span>

#include "hal/clock.hpp"
#include "hal/frame_buffers.hpp"
#include "hal/radar_front_end.hpp"
#include "hal/xmc4700/adc_acquisition.hpp"
#include "hal/xmc4700/cpu.hpp"
#include "position2go/position2go_rf.hpp"

// Board code; the namespace is still the one the board's main.cpp names it by.
namespace radavoid::hal::xmc4700 {

template <chips::SpiDevice BgtBus, chips::SpiDevice PllBus, chips::SpiDevice PgaBus>
class Xmc4700RadarFrontEnd final : public RadarFrontEnd {
 public:
  /// Time from the TRIG2 edge to the first up-chirp: ramp down + hold.
  static constexpr std::uint64_t kFirstChirpDelay_us = chips::lmx2491::kRampDown_us + chips::lmx2491::kHold_us;

  Xmc4700RadarFrontEnd(BgtBus& bgt, PllBus& pll, PgaBus& pga, const RfPins& pins, const Clock& clock,
                       std::span<std::uint16_t> buffer_a, std::span<std::uint16_t> buffer_b,
                       std::span<std::uint16_t> dma_landing) noexcept
      : rf_(bgt, pll, pga, pins), clock_(clock), buffers_(buffer_a, buffer_b), landing_(dma_landing) {}

  /// RF chain power-up and acquisition set-up (ADC calibration included).
  RadarStatus init(const AcquisitionConfig& acquisition) noexcept {
    timer_clock_hz_ = acquisition.timer_clock_hz;
    min_ticks_ = min_ticks_per_sample(acquisition);
    if (acquisition_.init(acquisition, landing_, buffers_) != AcquisitionStatus::kOk) {
      ++acquisition_faults_;
      return RadarStatus::kChipFault;
    }
    return rf_.power_up();
  }

  RadarStatus configure(const RadarConfig& config) noexcept override {
    if (validate(config) != RadarStatus::kOk || config.sample_rate_hz > kMaxSampleRate_hz) {
      return RadarStatus::kInvalidConfig;
    }
    const std::uint32_t ticks = ticks_per_sample(timer_clock_hz_, config.sample_rate_hz);
    if (ticks < min_ticks_) return RadarStatus::kInvalidConfig;  // faster than one VADC conversion
    // The sample instants with the rounded period, after the chirp
    // interrupt's latency and checks, must still lie in the chirp.
    const std::uint64_t window_ticks =
        static_cast<std::uint64_t>(config.samples_per_chirp - 1U) * ticks + kChirpStartLatency_ticks;
    if (window_ticks * 1'000'000ULL > static_cast<std::uint64_t>(config.chirp_time_us) * timer_clock_hz_) {
      return RadarStatus::kInvalidConfig;
    }
    if (frame_code_count(config) > buffers_.fill_buffer().size() || frame_code_count(config) > landing_.size()) {
      return RadarStatus::kInvalidConfig;
    }
    stop();
    const RadarStatus s = rf_.configure(config);
    if (s != RadarStatus::kOk) return s;
    {
      const IrqLock lock;
      buffers_.reset();
      if (acquisition_.arm(config.samples_per_chirp, config.chirps_per_frame, ticks) != AcquisitionStatus::kOk) {
        return RadarStatus::kInvalidConfig;
      }
    }
    config_ = config;
    configured_ = true;
    return RadarStatus::kOk;
  }

  RadarStatus start() noexcept override {
    if (!configured_) return RadarStatus::kNotConfigured;
    running_ = true;
    next_frame_us_ = clock_.now_us();
    return RadarStatus::kOk;
  }

  void stop() noexcept override {
    running_ = false;
    {
      const IrqLock lock;
      acquisition_.abort_frame();
      frame_in_progress_ = false;
    }
    (void)rf_.stop_ramp();
  }

  /// From the main loop: starts the next frame when it is due, abandons a
  /// frame that did not complete in time.
  void poll() noexcept {
    if (!running_) return;
    const std::uint64_t now = clock_.now_us();
    {
      const IrqLock lock;
      if (acquisition_.take_dropped_frames() != 0U) frame_in_progress_ = false;  // counted by the acquisition
    }
    if (frame_in_progress_) {
      const std::uint64_t active_us =
          static_cast<std::uint64_t>(config_.chirps_per_frame) * config_.chirp_repetition_us;
      if (now - frame_start_us_ <= 2U * (active_us + kFirstChirpDelay_us) + kFrameTimeoutMargin_us) return;
      {
        const IrqLock lock;
        acquisition_.abort_frame();
        frame_in_progress_ = false;
      }
      ++health_.chip_faults;
    }
    if (now < next_frame_us_) return;
    next_frame_us_ = now + static_cast<std::uint64_t>(config_.frame_period_ms) * 1000U;
    {
      const IrqLock lock;
      acquisition_.begin_frame();
      frame_start_us_ = now;
      frame_in_progress_ = true;
    }
    if (rf_.start_frame() != RadarStatus::kOk) {
      ++health_.chip_faults;
      const IrqLock lock;
      acquisition_.abort_frame();
      frame_in_progress_ = false;
    }
  }

  RadarStatus acquire_frame(RawFrame& out) noexcept override {
    const IrqLock lock;
    const std::span<const std::uint16_t> codes = buffers_.acquire();
    if (codes.empty()) return RadarStatus::kNoFrame;
    out.codes = codes.first(frame_code_count(config_));
    out.chirps_per_frame = config_.chirps_per_frame;
    out.samples_per_chirp = config_.samples_per_chirp;
    out.sequence = waiting_sequence_;
    out.timestamp_us = waiting_timestamp_us_;
    return RadarStatus::kOk;
  }

  void release_frame() noexcept override {
    const IrqLock lock;
    buffers_.release();
  }

  void set_frame_ready_callback(FrameReadyCallback callback, void* context) noexcept override {
    const IrqLock lock;
    callback_ = callback;
    callback_context_ = context;
  }

  [[nodiscard]] RadarHealth health() const noexcept override {
    RadarHealth h = health_;
    h.overruns = buffers_.overruns();
    h.chip_faults += rf_.chip_faults() + acquisition_faults_;
    return h;
  }

  /// BGT24MTR12 temperature through its analog output (VADC `analog`),
  /// between frames only. `adc_reference_mv`: the VADC's full-scale voltage.
  /// False while a frame is being acquired or when the ADC gave no result.
  [[nodiscard]] bool read_temperature_c(const AdcChannel& analog, float adc_reference_mv, float& out_c) noexcept {
    if (frame_in_progress_) return false;
    if (rf_.set_analog_output(chips::Bgt24Analog::kTemperature) != RadarStatus::kOk) return false;
    std::uint16_t code = 0;
    bool ok = false;
    {
      const IrqLock lock;
      ok = acquisition_.read_single(analog.group, analog.channel, code);
    }
    (void)rf_.set_analog_output(chips::Bgt24Analog::kTxPower);
    if (!ok) return false;
    const float millivolts = static_cast<float>(code) * adc_reference_mv / static_cast<float>(kAdcMaxCode);
    out_c = chips::bgt24::temperature_c(millivolts);
    return true;
  }

  /// Chip read-back (from the main loop, e.g. once a second).
  RadarStatus check_chips() noexcept { return rf_.check_chips(); }

  // Interrupt handlers.
  void on_chirp_start() noexcept { acquisition_.on_chirp_start(); }
  void on_dma_interrupt() noexcept {
    if (!acquisition_.on_dma_interrupt()) return;
    frame_in_progress_ = false;
    const FrameHandOver h = buffers_.complete();
    if (h == FrameHandOver::kDroppedNew) return;
    waiting_sequence_ = sequence_++;
    waiting_timestamp_us_ = frame_start_us_ + kFirstChirpDelay_us;
    ++health_.frames_delivered;
    if (callback_ != nullptr) callback_(callback_context_);
  }

  [[nodiscard]] AcquisitionHealth acquisition_health() const noexcept { return acquisition_.health(); }
  [[nodiscard]] bool tx_on() const noexcept { return rf_.tx_on(); }

 private:
  static constexpr std::uint64_t kFrameTimeoutMargin_us = 10'000U;
  /// Allowance (timer clocks, 1 us at 144 MHz) from the ramp flag's edge to
  /// sample 0: interrupt entry, the overrun and transfer-count reads, and
  /// the timer start (about 25 bus accesses; to be measured on a board).
  static constexpr std::uint64_t kChirpStartLatency_ticks = 144U;

  Position2GoRf<BgtBus, PllBus, PgaBus> rf_;
  const Clock& clock_;
  FrameBuffers buffers_;
  std::span<std::uint16_t> landing_;
  AdcAcquisition acquisition_{};
  RadarConfig config_{};
  std::uint32_t timer_clock_hz_ = 144'000'000U;
  std::uint32_t min_ticks_ = 0xFFFFFFFFU;
  bool configured_ = false;
  bool running_ = false;
  volatile bool frame_in_progress_ = false;
  std::uint64_t next_frame_us_ = 0;
  std::uint64_t frame_start_us_ = 0;
  std::uint32_t sequence_ = 0;
  std::uint32_t waiting_sequence_ = 0;
  std::uint64_t waiting_timestamp_us_ = 0;
  std::uint32_t acquisition_faults_ = 0;
  RadarHealth health_{};
  FrameReadyCallback callback_ = nullptr;
  void* callback_context_ = nullptr;
};

}  // namespace radavoid::hal::xmc4700
