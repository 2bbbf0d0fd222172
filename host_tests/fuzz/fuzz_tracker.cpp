// The tracker on arbitrary detection streams and ego motion (any floats,
// including NaN, infinities and huge values, any counts and timestamps):
// no crash, and its output never holds a non-finite number or more tracks
// than its capacity.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "fuzz_check.hpp"
#include "tracking/tracker.hpp"

namespace {

struct Cursor {
  const std::uint8_t* p;
  std::size_t n;
  template <class T>
  T take() {
    T v{};
    if (n >= sizeof(T)) {
      std::memcpy(&v, p, sizeof(T));
      p += sizeof(T);
      n -= sizeof(T);
    } else {
      n = 0;
    }
    return v;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace radavoid;
  static tracking::Tracker tracker;
  Cursor c{data, size};
  tracking::TrackerConfig config;
  config.motion_model = (c.take<std::uint8_t>() & 1U) != 0U ? tracking::MotionModel::kConstantAcceleration
                                                            : tracking::MotionModel::kConstantVelocity;
  FUZZ_CHECK(tracker.init(config) == tracking::TrackerStatus::kOk);
  std::uint64_t t_us = 1'000'000;
  for (int frame = 0; frame < 64 && c.n > 0; ++frame) {
    dsp::DetectionList in;
    in.count = c.take<std::uint8_t>();  // may exceed the capacity: must be rejected
    const std::size_t n = in.count < kMaxDetections ? in.count : kMaxDetections;
    for (std::size_t i = 0; i < n; ++i) {
      in.items[i].range_m = c.take<float>();
      in.items[i].bearing_rad = c.take<float>();
      in.items[i].radial_velocity_mps = c.take<float>();
      in.items[i].snr_db = c.take<float>();
    }
    const auto dt = c.take<std::int16_t>();  // ms, backwards too
    t_us = static_cast<std::uint64_t>(static_cast<std::int64_t>(t_us) + dt * 1000);
    in.timestamp_us = t_us;
    tracking::EgoMotion ego;
    ego.valid = (c.take<std::uint8_t>() & 1U) != 0U;
    ego.vx_mps = c.take<float>();
    ego.vy_mps = c.take<float>();
    ego.yaw_rate_rps = c.take<float>();
    tracking::TrackList out;
    (void)tracker.process(in, ego, out);
    FUZZ_CHECK(out.count <= kMaxTracks);
    for (std::size_t i = 0; i < out.count; ++i) {
      const auto& t = out.items[i];
      FUZZ_CHECK(std::isfinite(t.x_m) && std::isfinite(t.y_m) && std::isfinite(t.vx_mps) && std::isfinite(t.vy_mps));
      FUZZ_CHECK(std::isfinite(t.vx_abs_mps) && std::isfinite(t.vy_abs_mps));
      for (const auto& row : t.pos_cov_m2) FUZZ_CHECK(std::isfinite(row[0]) && std::isfinite(row[1]));
      FUZZ_CHECK(t.pos_cov_m2[0][0] >= 0.0F && t.pos_cov_m2[1][1] >= 0.0F);
    }
  }
  return 0;
}
