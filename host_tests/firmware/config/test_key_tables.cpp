// Each stage checks its fields' ranges with its own key table: the defaults
// lie inside every range, and a value just outside either bound of any field
// is refused by the stage's own validation (not only by the key = value parser).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>

#include "avoidance/command_shaper_keys.hpp"
#include "avoidance/planner_keys.hpp"
#include "dsp/detector_keys.hpp"
#include "firmware/app/gain_control_keys.hpp"
#include "firmware/msp/link_keys.hpp"
#include "hal/emulated/emulated_clock.hpp"
#include "hal/emulated/emulated_serial_port.hpp"
#include "hal/radar_config_keys.hpp"
#include "tracking/ego_velocity_keys.hpp"
#include "tracking/tracker_keys.hpp"

namespace radavoid {
namespace {

using keys::KeyType;

std::uint64_t type_max(KeyType t) {
  switch (t) {
    case KeyType::kU8:
      return 0xFFU;
    case KeyType::kU16:
      return 0xFFFFU;
    case KeyType::kU32:
      return 0xFFFFFFFFU;
    default:
      return std::numeric_limits<std::uint64_t>::max();
  }
}

// Checks `table` against the stage's validation `accepts` (true: accepted).
template <class C, std::size_t N, class Accepts>
void check_table(const keys::Key<C> (&table)[N], Accepts accepts) {
  const C defaults{};
  ASSERT_TRUE(accepts(defaults));
  for (const keys::Key<C>& k : table) {
    const std::string name(k.info.name);
    EXPECT_TRUE(keys::in_range(k.info, keys::get(k, defaults))) << name;
    const auto refused = [&](keys::KeyValue v, const char* which) {
      C c = defaults;
      keys::set(k, c, v);
      EXPECT_FALSE(accepts(c)) << name << ": " << which;
    };
    keys::KeyValue v = keys::get(k, defaults);
    switch (k.info.type) {
      case KeyType::kF32:
        v.real = k.info.max_exclusive ? k.info.max_f32 : std::nextafter(k.info.max_f32, INFINITY);
        refused(v, "above the range");
        v.real = k.info.min_exclusive ? k.info.min_f32 : std::nextafter(k.info.min_f32, -INFINITY);
        refused(v, "below the range");
        v.real = NAN;
        refused(v, "NaN");
        break;
      case KeyType::kU8:
      case KeyType::kU16:
      case KeyType::kU32:
      case KeyType::kU64:
        if (static_cast<std::uint64_t>(k.info.max_int) < type_max(k.info.type)) {
          v.integer = static_cast<std::uint64_t>(k.info.max_int) + 1U;
          refused(v, "above the range");
        }
        if (k.info.min_int > 0) {
          v.integer = static_cast<std::uint64_t>(k.info.min_int) - 1U;
          refused(v, "below the range");
        }
        break;
      case KeyType::kEnum:
        v.integer = k.info.names.size();
        refused(v, "not one of the names");
        break;
      case KeyType::kChannelOrder:
        v.letters = {'A', 'E', 'T', 'A'};
        refused(v, "not a permutation");
        break;
      case KeyType::kBool:
        break;
    }
  }
}

TEST(KeyTables, TheRadarChecksItsKeysRanges) {
  check_table(hal::kRadarKeys, [](const hal::RadarConfig& c) { return hal::validate(c) == hal::RadarStatus::kOk; });
}

TEST(KeyTables, TheDetectorChecksItsKeysAndGeometryRanges) {
  const auto ok = [](const dsp::DetectorConfig& c) { return dsp::validate(c) == dsp::DetectorStatus::kOk; };
  check_table(dsp::kDetectorKeys, ok);
  check_table(dsp::kDetectorGeometryLimits, ok);
}

TEST(KeyTables, TheTrackerChecksItsKeysAndLimits) {
  const auto ok = [](const tracking::TrackerConfig& c) {
    const auto t = std::make_unique<tracking::Tracker>();
    return t->init(c) == tracking::TrackerStatus::kOk;
  };
  check_table(tracking::kTrackerKeys, ok);
  check_table(tracking::kTrackerLimits, ok);
}

TEST(KeyTables, TheEgoVelocityEstimatorChecksItsKeysAndLimits) {
  const auto ok = [](const tracking::EgoVelocityConfig& c) {
    const auto e = std::make_unique<tracking::EgoVelocityEstimator>();
    return e->init(c) == tracking::EgoVelocityStatus::kOk;
  };
  check_table(tracking::kEgoVelocityKeys, ok);
  check_table(tracking::kEgoVelocityLimits, ok);
}

TEST(KeyTables, ThePlannerChecksItsKeysAndLimits) {
  const auto ok = [](const avoidance::PlannerConfig& c) {
    const auto p = std::make_unique<avoidance::Planner>();
    return p->init(c) == avoidance::PlannerStatus::kOk;
  };
  check_table(avoidance::kPlannerKeys, ok);
  check_table(avoidance::kPlannerLimits, ok);
}

TEST(KeyTables, TheShaperChecksItsKeysAndLimits) {
  const auto ok = [](const avoidance::ShaperConfig& c) {
    avoidance::CommandShaper s;
    return s.init(c) == avoidance::ShaperStatus::kOk;
  };
  check_table(avoidance::kShaperKeys, ok);
  check_table(avoidance::kShaperLimits, ok);
}

TEST(KeyTables, TheGainControlChecksItsKeysAndLimits) {
  const auto ok = [](const fw::GainControlConfig& c) {
    fw::GainControl g;
    return g.init(c) == fw::GainControlStatus::kOk;
  };
  check_table(fw::kGainControlKeys, ok);
  check_table(fw::kGainControlLimits, ok);
}

TEST(KeyTables, TheFcLinkChecksItsKeysAndLimitsAndNamesTheField) {
  const auto ok = [](const fw::msp::LinkConfig& c) {
    hal::emulated::EmulatedSerialPort port;
    hal::emulated::EmulatedClock clock;
    fw::msp::FcLink link(port, clock);
    const bool accepted = link.init(c) == fw::msp::LinkStatus::kOk;
    EXPECT_EQ(accepted, link.invalid_field() == nullptr);
    return accepted;
  };
  check_table(fw::msp::kLinkKeys, ok);
  check_table(fw::msp::kLinkLimits, ok);
}

}  // namespace
}  // namespace radavoid
