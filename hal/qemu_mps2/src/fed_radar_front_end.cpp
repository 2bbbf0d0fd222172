#include "hal/qemu_mps2/fed_radar_front_end.hpp"

namespace radavoid::hal::qemu_mps2 {

FedRadarFrontEnd::FedRadarFrontEnd(std::span<std::uint16_t> buffer_a, std::span<std::uint16_t> buffer_b) noexcept
    : buffers_{buffer_a, buffer_b} {}

RadarStatus FedRadarFrontEnd::configure(const RadarConfig& config) noexcept {
  if (validate(config) != RadarStatus::kOk) return RadarStatus::kInvalidConfig;
  const std::size_t codes = frame_code_count(config);
  if (codes > buffers_[0].size() || codes > buffers_[1].size()) return RadarStatus::kInvalidConfig;
  stop();
  config_ = config;
  configured_ = true;
  return RadarStatus::kOk;
}

RadarStatus FedRadarFrontEnd::start() noexcept {
  if (!configured_) return RadarStatus::kNotConfigured;
  running_ = true;
  return RadarStatus::kOk;
}

void FedRadarFrontEnd::stop() noexcept {
  running_ = false;
  ready_ = false;
}

void FedRadarFrontEnd::set_frame_ready_callback(FrameReadyCallback callback, void* context) noexcept {
  callback_ = callback;
  callback_context_ = context;
}

RadarStatus FedRadarFrontEnd::deliver(std::span<const std::uint16_t> codes, std::uint64_t timestamp_us) noexcept {
  if (!running_) return RadarStatus::kNotConfigured;
  if (codes.size() != frame_code_count(config_)) return RadarStatus::kInvalidConfig;
  for (const std::uint16_t c : codes) {
    if (c > kAdcMaxCode) return RadarStatus::kInvalidConfig;
  }
  // Never write into the buffer the firmware is reading.
  if (held_ && held_index_ == fill_index_) fill_index_ = static_cast<std::uint8_t>(1U - fill_index_);
  std::span<std::uint16_t> dst = buffers_[fill_index_];
  for (std::size_t i = 0; i < codes.size(); ++i) dst[i] = codes[i];
  if (ready_) ++health_.overruns;  // the previous ready frame is lost
  ready_ = true;
  ready_sequence_ = next_sequence_++;
  ready_timestamp_us_ = timestamp_us;
  fill_index_ = static_cast<std::uint8_t>(1U - fill_index_);
  ++health_.frames_delivered;
  if (callback_ != nullptr) callback_(callback_context_);
  return RadarStatus::kOk;
}

RadarStatus FedRadarFrontEnd::acquire_frame(RawFrame& out) noexcept {
  if (!ready_) return RadarStatus::kNoFrame;
  const auto index = static_cast<std::uint8_t>(1U - fill_index_);
  out.codes = std::span<const std::uint16_t>(buffers_[index].data(), frame_code_count(config_));
  out.chirps_per_frame = config_.chirps_per_frame;
  out.samples_per_chirp = config_.samples_per_chirp;
  out.sequence = ready_sequence_;
  out.timestamp_us = ready_timestamp_us_;
  ready_ = false;
  held_ = true;
  held_index_ = index;
  return RadarStatus::kOk;
}

void FedRadarFrontEnd::release_frame() noexcept { held_ = false; }

}  // namespace radavoid::hal::qemu_mps2
