#include "adapt/adaptation/report_json.hpp"

namespace midaas::adaptation {

nlohmann::json to_json(const CycleReport& r) {
  nlohmann::json modes = nlohmann::json::array();
  for (const auto& m : r.identified)
    modes.push_back({{"hz", m.frequency_hz}, {"zeta", m.damping}});
  nlohmann::json targets = nlohmann::json::array();
  for (const auto& t : r.targets) {
    targets.push_back({{"hz", t.frequency_hz},
                       {"zeta_open", t.open_damping},
                       {"zeta_reported", t.reported_damping},
                       {"status", synthesis::goal_status_name(t.status)},
                       {"binding", t.binding}});
  }
  nlohmann::json stages = nlohmann::json::object();
  for (const auto& s : r.stages)
    stages[s.stage] = s.seconds;
  return {{"event", "cycle"},
          {"cycle", r.cycle},
          {"trigger", r.trigger},
          {"window_end_s", r.window_end_s},
          {"outcome", outcome_name(r.outcome)},
          {"reason", r.reason},
          {"version", r.version},
          {"surfaces", r.surfaces_used},
          {"excluded_sensors", r.excluded_sensors},
          {"identified_modes", modes},
          {"mean_vaf_percent", r.mean_vaf_percent},
          {"targets", targets},
          {"checks", r.checks},
          {"failed_checks", r.failed_checks},
          {"stage_seconds", stages},
          {"seconds", r.seconds},
          {"excitation_rms_rad", r.excitation_rms_rad}};
}

nlohmann::json to_json(const GuardEvent& e) {
  return {{"event", "rollback"},
          {"time_s", e.time_s},
          {"from_version", e.from_version},
          {"to_version", e.to_version},
          {"published_version", e.published_version},
          {"level_before", e.level_before},
          {"level_now", e.level_now}};
}

}  // namespace midaas::adaptation
