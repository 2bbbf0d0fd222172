#include "hal/emulated/emulated_radar_front_end.hpp"

#include <algorithm>

namespace radavoid::hal::emulated {

RadarStatus FedRadarFrontEndBase::configure(const RadarConfig& config) noexcept {
  if (validate(config) != RadarStatus::kOk) return RadarStatus::kInvalidConfig;
  const std::size_t codes = frame_code_count(config);
  if (codes > buffers_[0].size() || codes > buffers_[1].size()) return RadarStatus::kInvalidConfig;
  stop();
  config_ = config;
  configured_ = true;
  chip_reset_ = false;  // programmed again
  chip_fault_pending_ = false;
  return RadarStatus::kOk;
}

RadarStatus FedRadarFrontEndBase::start() noexcept {
  if (!configured_) return RadarStatus::kNotConfigured;
  running_ = true;
  return RadarStatus::kOk;
}

void FedRadarFrontEndBase::stop() noexcept {
  running_ = false;
  ready_ = false;
}

void FedRadarFrontEndBase::set_frame_ready_callback(FrameReadyCallback callback, void* context) noexcept {
  callback_ = callback;
  callback_context_ = context;
}

RadarStatus FedRadarFrontEndBase::deliver(std::span<const std::uint16_t> codes, std::uint64_t timestamp_us) noexcept {
  if (!running_) return RadarStatus::kNotConfigured;
  if (codes.size() != frame_code_count(config_)) return RadarStatus::kInvalidConfig;
  for (const std::uint16_t c : codes) {
    if (c > kAdcMaxCode) return RadarStatus::kInvalidConfig;
  }
  if (fault_loses_frame()) return RadarStatus::kOk;
  // Never write into the buffer the firmware is reading.
  if (held_ && held_index_ == fill_index_) fill_index_ = static_cast<std::uint8_t>(1U - fill_index_);
  const std::span<std::uint16_t> frame = buffers_[fill_index_].first(codes.size());
  for (std::size_t i = 0; i < codes.size(); ++i) frame[i] = codes[i];
  fault_corrupt(frame);
  if (ready_) ++health_.overruns;  // the previous ready frame is lost
  ready_ = true;
  ready_sequence_ = next_sequence_++;
  ready_timestamp_us_ = timestamp_us;
  fill_index_ = static_cast<std::uint8_t>(1U - fill_index_);
  ++health_.frames_delivered;
  if (callback_ != nullptr) callback_(callback_context_);
  return RadarStatus::kOk;
}

RadarStatus FedRadarFrontEndBase::acquire_frame(RawFrame& out) noexcept {
  if (const RadarStatus st = fault_acquire(); st != RadarStatus::kOk) return st;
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

void FedRadarFrontEndBase::release_frame() noexcept {
  held_ = false;
}

// --- fault injection ---

// A missing frame, or chips without their programming: no frame completes.
bool FedRadarFrontEndBase::fault_loses_frame() noexcept {
  if (faults_.drop_frames > 0U) {
    --faults_.drop_frames;
    return true;
  }
  return chip_reset_;
}

void FedRadarFrontEndBase::fault_corrupt(std::span<std::uint16_t> frame) const noexcept {
  if (faults_.saturated) {
    for (std::uint16_t& code : frame) code = code >= 2048U ? kAdcMaxCode : 0U;
  }
  if (faults_.stuck_channel >= 0 && faults_.stuck_channel < static_cast<std::int8_t>(kNumAdcChannels)) {
    const std::size_t n = config_.samples_per_chirp;
    const auto ch = static_cast<std::size_t>(faults_.stuck_channel);
    const auto stuck = static_cast<std::uint16_t>(faults_.stuck_code & kAdcMaxCode);
    for (std::size_t c = 0; c < config_.chirps_per_frame; ++c) {
      std::fill_n(frame.begin() + static_cast<std::ptrdiff_t>((c * kNumAdcChannels + ch) * n),
                  static_cast<std::ptrdiff_t>(n), stuck);
    }
  }
}

RadarStatus FedRadarFrontEndBase::fault_acquire() noexcept {
  if (chip_fault_pending_) {
    chip_fault_pending_ = false;
    ++health_.chip_faults;
    return RadarStatus::kChipFault;
  }
  if (ready_ && faults_.overrun_frames > 0U) {
    // The buffer was written again while it was being taken: not one frame.
    --faults_.overrun_frames;
    ready_ = false;
    ++health_.overruns;
    return RadarStatus::kOverrun;
  }
  return RadarStatus::kOk;
}

void FedRadarFrontEndBase::set_faults(const RadarFaults& faults) noexcept {
  faults_ = faults;
}

void FedRadarFrontEndBase::inject_chip_reset() noexcept {
  chip_reset_ = true;
  chip_fault_pending_ = true;
  ready_ = false;  // the frame being acquired is lost with the programming
}

}  // namespace radavoid::hal::emulated
