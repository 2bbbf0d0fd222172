// Planner::reset() in the application's recovery after a non-finite velocity:
// after it the planner gives the same commands, bit for bit, as one freshly
// initialised with the same configuration, on the same following steps
// (both modes: the sidestep mode's progress and the VO's remembered sides and
// previous command are what an earlier encounter leaves behind).
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <vector>

#include "avoidance/planner.hpp"

namespace radavoid::avoidance {
namespace {

using tracking::Track;
using tracking::TrackList;
using tracking::TrackState;

constexpr float kDt_s = 0.05F;

TrackList pole_at(std::uint16_t id, float x, float y) {
  TrackList l;
  Track t;
  t.id = id;
  t.state = TrackState::kConfirmed;
  t.x_m = x;
  t.y_m = y;
  t.pos_cov_m2[0][0] = 0.01F;
  t.pos_cov_m2[1][1] = 0.0025F;  // anisotropic: the exact ellipse check runs too
  l.items[l.count++] = t;
  return l;
}

void expect_same_bits(const VelocityCommand& a, const VelocityCommand& b, int step) {
  EXPECT_EQ(std::bit_cast<std::uint32_t>(a.vx_mps), std::bit_cast<std::uint32_t>(b.vx_mps)) << step;
  EXPECT_EQ(std::bit_cast<std::uint32_t>(a.vy_mps), std::bit_cast<std::uint32_t>(b.vy_mps)) << step;
  EXPECT_EQ(std::bit_cast<std::uint32_t>(a.min_ttc_s), std::bit_cast<std::uint32_t>(b.min_ttc_s)) << step;
  EXPECT_EQ(a.valid, b.valid) << step;
  EXPECT_EQ(a.avoiding, b.avoiding) << step;
  EXPECT_EQ(a.all_colliding, b.all_colliding) << step;
  EXPECT_EQ(a.threat_track_id, b.threat_track_id) << step;
}

// An earlier encounter (a pole slightly left, passed on one side), then the
// steps both planners see: a pole slightly right, approached head on.
struct PlannerRun {
  std::vector<VelocityCommand> used;
  std::vector<VelocityCommand> fresh;
  bool sidestep_active_after_history = false;
};

PlannerRun run(const PlannerConfig& c, bool reset) {
  PlannerRun r;
  Planner used;
  EXPECT_EQ(used.init(c), PlannerStatus::kOk);
  VelocityCommand out;
  Vec2 own{0.8F, 0.0F};
  for (int k = 0; k < 20; ++k) {
    (void)used.process(pole_at(3, 2.0F - 0.04F * static_cast<float>(k), 0.1F), own, {1.0F, 0.0F}, kDt_s, out);
    own = {out.vx_mps, out.vy_mps};
  }
  r.sidestep_active_after_history = used.sidestep_active();
  if (reset) used.reset();
  Planner fresh;
  EXPECT_EQ(fresh.init(c), PlannerStatus::kOk);
  for (int k = 0; k < 15; ++k) {
    const TrackList tracks = pole_at(3, 1.8F - 0.04F * static_cast<float>(k), -0.05F);
    VelocityCommand a;
    VelocityCommand b;
    EXPECT_EQ(used.process(tracks, {0.6F, 0.0F}, {1.0F, 0.0F}, kDt_s, a), PlannerStatus::kOk);
    EXPECT_EQ(fresh.process(tracks, {0.6F, 0.0F}, {1.0F, 0.0F}, kDt_s, b), PlannerStatus::kOk);
    r.used.push_back(a);
    r.fresh.push_back(b);
  }
  return r;
}

bool differ(const PlannerRun& r) {
  for (std::size_t k = 0; k < r.used.size(); ++k) {
    if (std::bit_cast<std::uint32_t>(r.used[k].vx_mps) != std::bit_cast<std::uint32_t>(r.fresh[k].vx_mps) ||
        std::bit_cast<std::uint32_t>(r.used[k].vy_mps) != std::bit_cast<std::uint32_t>(r.fresh[k].vy_mps)) {
      return true;
    }
  }
  return false;
}

TEST(PlannerReset, VelocityObstacleModeGivesTheCommandsOfAFreshInit) {
  const PlannerRun r = run(PlannerConfig{}, true);
  for (std::size_t k = 0; k < r.used.size(); ++k) expect_same_bits(r.used[k], r.fresh[k], static_cast<int>(k));
  EXPECT_TRUE(differ(run(PlannerConfig{}, false))) << "the history leaves nothing behind: the test proves nothing";
}

TEST(PlannerReset, SidestepModeGivesTheCommandsOfAFreshInit) {
  PlannerConfig c{};
  c.mode = PlannerMode::kSidestep;
  const PlannerRun r = run(c, true);
  EXPECT_TRUE(r.sidestep_active_after_history);
  for (std::size_t k = 0; k < r.used.size(); ++k) expect_same_bits(r.used[k], r.fresh[k], static_cast<int>(k));
  EXPECT_TRUE(differ(run(c, false))) << "the history leaves nothing behind: the test proves nothing";
}

}  // namespace
}  // namespace radavoid::avoidance
