// The adaptation thread's verdicts as the fixed-size status a ground station reads: every field
// carried, what does not fit cut and said so, texts always terminated, rollbacks named.
#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "fcs/app/adaptation_status_sample.hpp"

namespace midaas::fcs {
namespace {

using Status = hal::AdaptationStatus;

adaptation::CycleReport adopted_report() {
  adaptation::CycleReport r;
  r.cycle = 3;
  r.trigger = "flexible response grew";  // the longest trigger the thread names
  r.window_end_s = 40.0;
  r.outcome = adaptation::CycleOutcome::adopt;
  r.version = 5;
  r.seconds = 0.8;
  r.excitation_rms_rad = 0.0098;
  r.mean_vaf_percent = 92.7;
  r.checks = 33;
  for (int i = 0; i < 4; ++i) {
    lti::ModeRow m;
    m.frequency_hz = 5.0 + i;
    m.damping = 0.02 + 0.001 * i;
    r.identified.push_back(m);
  }
  r.targets.push_back({8.0, 0.0168, 0.0231, synthesis::GoalStatus::best_safe, "surface activity"});
  r.targets.push_back({5.58, 0.0246, 0.0246, synthesis::GoalStatus::left_out, "no damping gain"});
  r.targets.push_back({9.8, 0.0171, 0.10, synthesis::GoalStatus::met, ""});
  r.stages = {{"data", 0.0004}, {"ssid", 0.32}, {"synthesis", 0.58}};
  return r;
}

TEST(AdaptationStatusSample, AnAdoptedCycleCarriesItsModesTargetsAndStages) {
  const Status s = status_sample(adopted_report(), 40'000'000'000);
  EXPECT_EQ(s.kind, Status::Kind::adopt);
  EXPECT_EQ(s.cycle, 3u);
  EXPECT_EQ(s.gain_version, 5u);
  EXPECT_EQ(s.publish_time_ns, 40'000'000'000);
  EXPECT_EQ(s.checks, 33u);
  EXPECT_DOUBLE_EQ(s.excitation_rms_rad, 0.0098);
  ASSERT_EQ(s.mode_count, 4u);
  EXPECT_DOUBLE_EQ(s.mode_hz[3], 8.0);
  EXPECT_DOUBLE_EQ(s.mode_damping[3], 0.023);
  ASSERT_EQ(s.target_count, 3u);
  EXPECT_EQ(s.target_status[0], Status::TargetStatus::best_safe);
  EXPECT_EQ(s.target_status[1], Status::TargetStatus::left_out);
  EXPECT_EQ(s.target_status[2], Status::TargetStatus::met);
  EXPECT_DOUBLE_EQ(s.target_damping[0], 0.0231);
  EXPECT_DOUBLE_EQ(s.target_open_damping[0], 0.0168);
  ASSERT_EQ(s.stage_count, 3u);
  EXPECT_STREQ(s.stage_name[1].data(), "ssid");
  EXPECT_DOUBLE_EQ(s.stage_seconds[1], 0.32);
  EXPECT_STREQ(s.trigger.data(), "flexible response grew");
  EXPECT_STREQ(s.text.data(), "");
}

TEST(AdaptationStatusSample, WhatDoesNotFitIsCutAndSaid) {
  adaptation::CycleReport r = adopted_report();
  r.outcome = adaptation::CycleOutcome::refused;
  r.reason = "envelope: " + std::string(400, 'x');
  r.failed_checks = "spill-over";
  r.identified.resize(Status::kMaxModes + 3);
  r.stages.resize(Status::kMaxStages + 1, {"a stage name longer than sixteen", 0.1});
  const Status s = status_sample(r, 0);
  EXPECT_EQ(s.kind, Status::Kind::refused);
  EXPECT_EQ(s.mode_count, Status::kMaxModes);
  EXPECT_EQ(s.stage_count, Status::kMaxStages);
  EXPECT_EQ(std::strlen(s.text.data()), Status::kTextChars - 1);  // cut, terminated
  EXPECT_EQ(
      std::string(s.text.data()).rfind("(not carried: 3 modes, 0 targets, 1 stages) envelope: ", 0),
      0u)
      << s.text.data();
  EXPECT_EQ(std::strlen(s.stage_name[7].data()), Status::kNameChars - 1);
}

TEST(AdaptationStatusSample, AFailedCycleSaysWhy) {
  adaptation::CycleReport r;
  r.cycle = 7;
  r.outcome = adaptation::CycleOutcome::failed;
  r.reason = "ssid: not persistently exciting";
  const Status s = status_sample(r, 0);
  EXPECT_EQ(s.kind, Status::Kind::failed);
  EXPECT_EQ(s.gain_version, 0u);
  EXPECT_STREQ(s.text.data(), "ssid: not persistently exciting");
}

TEST(AdaptationStatusSample, ARefusedCycleNamesTheChecksItFailed) {
  adaptation::CycleReport r = adopted_report();
  r.outcome = adaptation::CycleOutcome::refused;
  r.reason = "envelope: 1 check failed";
  r.failed_checks = "spill-over";
  const Status s = status_sample(r, 0);
  EXPECT_EQ(s.kind, Status::Kind::refused);
  EXPECT_STREQ(s.text.data(), "envelope: 1 check failed: spill-over");
}

TEST(AdaptationStatusSample, ARollbackNamesBothSetsAndTheLevels) {
  adaptation::GuardEvent e;
  e.time_s = 26.0;
  e.from_version = 4;
  e.to_version = 0;
  e.published_version = 6;
  e.level_before = 0.025;
  e.level_now = 0.099;
  const Status s = status_sample(e, 2, 26'000'000'000);
  EXPECT_EQ(s.kind, Status::Kind::rollback);
  EXPECT_EQ(s.cycle, 2u);
  EXPECT_EQ(s.gain_version, 6u);
  EXPECT_EQ(s.rolled_back_version, 4u);
  EXPECT_DOUBLE_EQ(s.flexible_level_before, 0.025);
  EXPECT_DOUBLE_EQ(s.flexible_level_now, 0.099);
  EXPECT_STREQ(s.text.data(), "set 4 rolled back to SAS only");
  EXPECT_STREQ(s.trigger.data(), "guard");
}

}  // namespace
}  // namespace midaas::fcs
