#include "firmware/app/gain_control.hpp"

#include <cmath>
#include <limits>

namespace radavoid::fw {
namespace {
constexpr float kUnknown_m = std::numeric_limits<float>::infinity();
}  // namespace

GainControlStatus GainControl::init(const GainControlConfig& c) noexcept {
  if (c.max_gain_code > kMaxGainCode || c.min_gain_code > c.max_gain_code || c.hold_frames == 0 ||
      c.hold_frames > 1000 || !(c.raise_range_factor > 1.0F && c.raise_range_factor <= 10.0F)) {
    return GainControlStatus::kInvalidConfig;
  }
  config_ = c;
  gain_ = c.max_gain_code;
  quiet_frames_ = 0;
  last_nearest_m_ = kUnknown_m;
  for (float& r : clip_range_m_) r = kUnknown_m;
  changes_ = 0;
  return GainControlStatus::kOk;
}

std::uint8_t GainControl::update(bool clipped, float nearest_range_m) noexcept {
  const bool have_range = std::isfinite(nearest_range_m) && nearest_range_m >= 0.0F;
  if (have_range) last_nearest_m_ = nearest_range_m;
  if (!config_.enabled) return gain_;
  if (clipped) {
    quiet_frames_ = 0;
    if (gain_ > config_.min_gain_code) {
      // A rejected frame has no detections: the last known nearest range.
      clip_range_m_[gain_] = have_range ? nearest_range_m : last_nearest_m_;
      --gain_;
      ++changes_;
    }
    return gain_;
  }
  if (quiet_frames_ < config_.hold_frames) ++quiet_frames_;
  if (gain_ < config_.max_gain_code && quiet_frames_ >= config_.hold_frames) {
    const float clip_m = clip_range_m_[gain_ + 1];
    // No detection at all: nothing near enough to clip is in view.
    const bool far = !have_range || !std::isfinite(clip_m) || nearest_range_m > config_.raise_range_factor * clip_m;
    if (far) {
      ++gain_;
      ++changes_;
      quiet_frames_ = 0;
    }
  }
  return gain_;
}

}  // namespace radavoid::fw
