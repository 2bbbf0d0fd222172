// The soak run (radavoid sim --soak): a short one here (the million-frame run
// is a README command), with every fault kind injected once, must find no
// invariant violation; and its checker must notice a frame the firmware did
// not send.
#include <gtest/gtest.h>

#include <string>

#include "soak.hpp"

namespace radavoid::tools {
namespace {

fw::config::FirmwareConfig sim_config() {
  fw::config::FirmwareConfig c{};
  c.shaper.fc_max_speed_mps = 2.0F;  // as `radavoid sim` sets it (the vehicle model's manual speed)
  return c;
}

TEST(Soak, EveryFaultKindIsDetectedAndNoInvariantIsViolated) {
  SoakOptions o;
  o.frames = 1800;      // at most 160 frames per trial: every fault kind at least once
  o.max_trial_s = 8.0;  // the fault is over by 5.7 s; streaming resumes within about 1.5 s
  o.seed = 3;
  SoakReport r;
  std::string error;
  ASSERT_TRUE(run_soak(o, sim_config(), r, error)) << error;
  EXPECT_EQ(r.violations, 0U) << format_soak_report(o, r);
  EXPECT_EQ(r.frames, o.frames);
  for (std::size_t k = 1; k < kSoakFaultKinds; ++k) {
    const char* name = soak_fault_name(static_cast<SoakFault>(k));
    EXPECT_GE(r.injected[k], 1U) << name;
    EXPECT_EQ(r.detected[k], r.injected[k]) << name;
    EXPECT_EQ(r.resumed[k] + r.resume_not_checked[k], r.injected[k]) << name;
  }
  EXPECT_GE(r.trials, kSoakFaultKinds);
  EXPECT_GT(r.rc_frames, 1000U);
  EXPECT_GT(r.neutral_frames, 0U);
}

TEST(Soak, OneTrialRunAloneIsTheSameTrialAsInTheWholeRun) {
  // Trial 7 (the FC stops answering) of a short run: its detection time
  // depends on where its random injection time falls among the polls.
  SoakOptions whole;
  whole.frames = 1800;
  whole.max_trial_s = 8.0;
  whole.seed = 3;
  SoakReport all;
  std::string error;
  ASSERT_TRUE(run_soak(whole, sim_config(), all, error)) << error;
  const auto k = static_cast<std::size_t>(SoakFault::kFcSilent);
  ASSERT_EQ(all.injected[k], 1U) << "the comparison needs trial 7 to be the only one of its kind";

  SoakOptions alone = whole;
  alone.only_trial = 7;
  SoakReport one;
  ASSERT_TRUE(run_soak(alone, sim_config(), one, error)) << error;
  EXPECT_EQ(one.trials, 1U);
  EXPECT_EQ(one.injected[k], 1U);
  EXPECT_EQ(one.detected[k], 1U);
  EXPECT_GT(one.worst_detection_us[k], 0U);
  EXPECT_EQ(one.worst_detection_us[k], all.worst_detection_us[k]);
  EXPECT_EQ(one.violations, 0U) << format_soak_report(alone, one);
}

TEST(Soak, AnRcFrameTheFirmwareDidNotComputeIsAViolation) {
  SoakOptions o;
  o.frames = 300;
  o.inject_faults = false;
  o.inject_foreign_rc_frame = true;
  SoakReport r;
  std::string error;
  ASSERT_TRUE(run_soak(o, sim_config(), r, error)) << error;
  EXPECT_EQ(r.violations, 1U) << format_soak_report(o, r);
  ASSERT_FALSE(r.first_violations.empty());
  EXPECT_NE(r.first_violations[0].find("stale or unknown command"), std::string::npos) << r.first_violations[0];
}

}  // namespace
}  // namespace radavoid::tools
