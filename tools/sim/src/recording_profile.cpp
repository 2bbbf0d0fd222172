#include "sim/recording_profile.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>

namespace radavoid::sim {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kRadarHeightM = 1.0;
constexpr int kRoomObjects = 60;
constexpr double kRoomObjectRcsM2 = 0.15;  // at 3 m
constexpr double kSaturatedRoomScale = 4.0;

Scene::PointTarget object_at(double range_m, double az_deg, double rcs_m2) {
  Scene::PointTarget t{};
  t.position_m = {range_m * std::cos(az_deg * kDeg), range_m * std::sin(az_deg * kDeg), kRadarHeightM};
  t.rcs_m2 = rcs_m2;
  return t;
}
}  // namespace

SimParams recording_params() {
  SimParams p{};
  p.mount.tilt_up_deg = 0.0;
  p.mount.forward_offset_m = 0.0;
  p.receiver.leakage_range_m = 0.26;  // fitted to the near-range cell (sim_params.hpp)
  return p;
}

hal::RadarConfig recording_radar_config() {
  hal::RadarConfig r{};
  r.pga_gain_code = 4;  // x16
  return r;
}

std::uint8_t recording_pga_gain_code(RecordingScene kind) {
  return kind == RecordingScene::kSaturated ? 5 : 4;
}

Scene recording_scene(RecordingScene kind) {
  Scene s;
  Wall end{};
  end.x0_m = 6.6;  // a partition (cupboards) 2.4 m wide across the view
  end.y0_m = -1.2;
  end.x1_m = 6.6;
  end.y1_m = 1.2;
  end.reflection_coefficient = 0.4;
  s.walls = {end};
  // objects of about the 2.2 m echo's power (RCS ~ R^4 to keep it)
  s.points.push_back(object_at(2.2, 0.0, 0.3));
  s.points.push_back(object_at(3.5, 12.0, 2.2));
  s.points.push_back(object_at(4.7, -15.0, 7.7));
  // Room content: 60 objects (exponential RCS: Rayleigh amplitudes) of mean
  // 0.15 m^2 x (R / 3 m)^2 (surfaces: the beam's footprint grows as R^2),
  // evenly over 1.5 to 15 m of range, inside the beam
  // (azimuth +-38 deg, around the radar's height), fixed per index. Past the
  // end wall they are the room beyond its partition (seen around it).
  // The saturated recordings' rooms are fuller: their zero-Doppler column from
  // 9 to 15 m lies 6 to 10 dB higher over the noise than the unsaturated one's.
  const double room_scale = kind == RecordingScene::kSaturated ? kSaturatedRoomScale : 1.0;
  std::uint64_t state = 0x5EC0DE5ULL;
  const auto unit = [&state]() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11U) * (1.0 / 9007199254740992.0);
  };
  for (int i = 0; i < kRoomObjects; ++i) {
    const double range_m = 1.5 + 13.5 * (static_cast<double>(i) + unit()) / kRoomObjects;
    const double az_deg = -38.0 + 76.0 * unit();
    const double area = (range_m / 3.0) * (range_m / 3.0);  // the beam's footprint on surfaces grows as R^2
    const double rcs_m2 = -kRoomObjectRcsM2 * room_scale * area * std::log(1.0 - unit());
    Scene::PointTarget t = object_at(range_m, az_deg, rcs_m2);
    t.position_m.z += 0.6 * (unit() - 0.5);
    s.points.push_back(t);
  }
  if (kind == RecordingScene::kSaturated) {
    // cb2db2dd's secondary static echoes (5.67 and 8.13 m, 65 dB over its map
    // median at x32: 600 codes per channel), large flat surfaces
    s.points.push_back(object_at(5.67, 8.0, 25.0));
    s.points.push_back(object_at(8.13, -20.0, 110.0));  // seen past the partition
    s.points.push_back(object_at(kRecordingStrongReflectorRangeM, 0.0, kRecordingStrongReflectorRcsM2));
  }
  return s;
}

VehicleState recording_vehicle() {
  VehicleState v{};
  v.position_m = {0.0, 0.0, kRadarHeightM};
  return v;
}

}  // namespace radavoid::sim
