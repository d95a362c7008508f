#pragma once
// What an adaptation cycle hands back: the set for the loop, the model it identified, and its
// report (outcome, reason, modes, targets, stage times). Types only, shared by the cycle, the
// thread that schedules it and the flight computer that logs and publishes it.

#include <Eigen/Dense>
#include <cstdint>
#include <string>
#include <vector>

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

}  // namespace midaas::adaptation
