#include "fcs/app/adaptation_status_sample.hpp"

#include <algorithm>
#include <cstdio>
#include <string>

namespace midaas::fcs {
namespace {

using Status = hal::AdaptationStatus;

template <std::size_t N>
void put_text(std::array<char, N>& to, const std::string& text) {
  std::snprintf(to.data(), N, "%s", text.c_str());
}

Status::Kind kind_of(adaptation::CycleOutcome o) {
  switch (o) {
    case adaptation::CycleOutcome::adopt:
      return Status::Kind::adopt;
    case adaptation::CycleOutcome::refused:
      return Status::Kind::refused;
    case adaptation::CycleOutcome::failed:
      break;
  }
  return Status::Kind::failed;
}

Status::TargetStatus target_status(synthesis::GoalStatus s) {
  switch (s) {
    case synthesis::GoalStatus::met:
      return Status::TargetStatus::met;
    case synthesis::GoalStatus::best_safe:
      return Status::TargetStatus::best_safe;
    case synthesis::GoalStatus::left_out:
      break;
  }
  return Status::TargetStatus::left_out;
}

// "(+N modes, +M targets not carried)" when the report holds more than the sample.
std::string cut_note(const adaptation::CycleReport& r) {
  const auto over = [](std::size_t have, std::size_t room) {
    return have > room ? have - room : 0;
  };
  const std::size_t modes = over(r.identified.size(), Status::kMaxModes);
  const std::size_t targets = over(r.targets.size(), Status::kMaxTargets);
  const std::size_t stages = over(r.stages.size(), Status::kMaxStages);
  if (modes + targets + stages == 0)
    return "";
  return "(not carried: " + std::to_string(modes) + " modes, " + std::to_string(targets) +
         " targets, " + std::to_string(stages) + " stages) ";
}

}  // namespace

Status status_sample(const adaptation::CycleReport& r, std::int64_t time_ns) {
  Status s;
  s.publish_time_ns = time_ns;
  s.kind = kind_of(r.outcome);
  s.cycle = r.cycle;
  s.gain_version = r.version;
  s.window_end_s = r.window_end_s;
  s.cycle_seconds = r.seconds;
  s.excitation_rms_rad = r.excitation_rms_rad;
  s.mean_vaf_percent = r.mean_vaf_percent;
  s.checks = static_cast<std::uint32_t>(r.checks);
  s.mode_count = static_cast<std::uint32_t>(std::min(r.identified.size(), Status::kMaxModes));
  for (std::size_t i = 0; i < s.mode_count; ++i) {
    s.mode_hz[i] = r.identified[i].frequency_hz;
    s.mode_damping[i] = r.identified[i].damping;
  }
  s.target_count = static_cast<std::uint32_t>(std::min(r.targets.size(), Status::kMaxTargets));
  for (std::size_t i = 0; i < s.target_count; ++i) {
    s.target_hz[i] = r.targets[i].frequency_hz;
    s.target_open_damping[i] = r.targets[i].open_damping;
    s.target_damping[i] = r.targets[i].reported_damping;
    s.target_status[i] = target_status(r.targets[i].status);
  }
  s.stage_count = static_cast<std::uint32_t>(std::min(r.stages.size(), Status::kMaxStages));
  for (std::size_t i = 0; i < s.stage_count; ++i) {
    put_text(s.stage_name[i], r.stages[i].stage);
    s.stage_seconds[i] = r.stages[i].seconds;
  }
  put_text(s.trigger, r.trigger);
  put_text(s.text,
           cut_note(r) + r.reason + (r.failed_checks.empty() ? "" : ": " + r.failed_checks));
  return s;
}

Status status_sample(const adaptation::GuardEvent& e, std::uint64_t last_cycle,
                     std::int64_t time_ns) {
  Status s;
  s.publish_time_ns = time_ns;
  s.kind = Status::Kind::rollback;
  s.cycle = last_cycle;
  s.gain_version = e.published_version;
  s.rolled_back_version = e.from_version;
  s.window_end_s = e.time_s;
  s.flexible_level_before = e.level_before;
  s.flexible_level_now = e.level_now;
  put_text(s.trigger, "guard");
  put_text(s.text, "set " + std::to_string(e.from_version) + " rolled back to " +
                       (e.to_version == 0 ? std::string("SAS only")
                                          : "set " + std::to_string(e.to_version)));
  return s;
}

}  // namespace midaas::fcs
