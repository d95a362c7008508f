#pragma once
// One adaptation cycle, stage by stage, each timed: the window's data checked -> SSID (the
// excitation as instruments, the healthy surfaces' commands as inputs) -> continuous model and
// its structural modes -> MIDAAS synthesis inside the safety envelope, judged on the identified
// model and every nominal model of the library -> the identified model's agreement with the
// window -> a set to publish, or the reason there is none. A redesign (a surface flagged) reuses
// the last identified model without the surfaces that were lost. Runs on the adaptation thread:
// it allocates freely and never touches the loop.

#include <Eigen/Dense>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "adapt/adaptation/adaptation_config.hpp"
#include "adapt/adaptation/design_library.hpp"
#include "adapt/adaptation/loop_data_window.hpp"
#include "adapt/lti/modal.hpp"
#include "adapt/lti/state_space.hpp"
#include "adapt/synthesis/design/synthesize.hpp"

namespace midaas::adaptation {

struct TargetReport {
  double frequency_hz = 0.0;
  double open_damping = 0.0;      // on the identified model
  double reported_damping = 0.0;  // closed loop, on the identified model
  synthesis::GoalStatus status = synthesis::GoalStatus::left_out;
  std::string binding;  // what bounds a target short of its goal
};

// A gain set ready for the loop: rows are the loop's surfaces in its order (a surface the design
// did not use has a zero row), columns its sensors; u = -G y. A zero G is SAS only.
struct PublishedSet {
  std::uint64_t version = 0;
  Eigen::MatrixXd G;
  std::vector<TargetReport> targets;
};

// The model a cycle identified, kept for redesigns.
struct IdentifiedModel {
  lti::StateSpace model;               // continuous; inputs: `surfaces`, named
  std::vector<Eigen::Index> surfaces;  // loop surface of each input
  std::vector<lti::ModeRow> structural;
  double mean_vaf_percent = 0.0;
};

enum class CycleOutcome { adopt, refused, failed };
const char* outcome_name(CycleOutcome o);

struct CycleReport {
  std::uint64_t cycle = 0;
  std::string trigger;
  double window_end_s = 0.0;
  CycleOutcome outcome = CycleOutcome::failed;
  std::string reason;  // refused or failed: why (the stage and what it found)
  std::vector<std::string> surfaces_used;
  std::vector<std::string> excluded_sensors;
  std::vector<lti::ModeRow> identified;  // structural modes of the identified model
  double mean_vaf_percent = 0.0;
  std::vector<TargetReport> targets;
  std::size_t checks = 0;
  std::string failed_checks;  // the envelope's failures, one per line
  std::vector<synthesis::StageTime> stages;
  double seconds = 0.0;
  std::uint64_t version = 0;  // the set published (adopt), else 0
  double excitation_rms_rad = 0.0;
};

// `lost`: surfaces not to use (bit i: surface i). Ts: the loop period. On adopt, `set` holds the
// gains (version left to the caller) and `model` the identified model.
CycleReport run_cycle(const WindowSnapshot& window, double Ts, std::uint32_t lost,
                      const DesignLibrary& library, const AdaptationConfig& config,
                      PublishedSet& set, std::optional<IdentifiedModel>& model);

// The synthesis again on `model` without the surfaces in `lost` (nothing identified anew).
CycleReport redesign(const IdentifiedModel& model, std::uint32_t lost, const DesignLibrary& library,
                     const AdaptationConfig& config, PublishedSet& set);

}  // namespace midaas::adaptation
