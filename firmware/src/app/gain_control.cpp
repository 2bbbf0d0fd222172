#include "firmware/app/gain_control.hpp"

#include <cmath>
#include <limits>

#include "firmware/app/gain_control_keys.hpp"

namespace radavoid::fw {
namespace {
constexpr float kUnknown_m = std::numeric_limits<float>::infinity();
}  // namespace

GainControlStatus GainControl::init(const GainControlConfig& c) noexcept {
  // Each field's own range: gain_control_keys.hpp; here only the rule joining fields.
  if (keys::first_out_of_range(kGainControlKeys, c) != nullptr ||
      keys::first_out_of_range(kGainControlLimits, c) != nullptr || c.min_gain_code > c.max_gain_code) {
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
