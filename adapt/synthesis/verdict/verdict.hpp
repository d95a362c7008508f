#pragma once
// The structured verdict on a gain set: each check of the safety envelope (adapt/envelope) with
// its value, limit and whether it passed, and the damping goals beside them. A set is safe
// (valid) only when every check passes; a goal it misses does not make it unsafe (ALGORITHM.md
// section 8: target damping is a goal, not a safety check).

#include <Eigen/Dense>

#include <complex>
#include <string>
#include <vector>

#include "adapt/synthesis/model/frequency_response.hpp"

namespace midaas::synthesis {

struct Check {
  std::string name;  // e.g. "spill-over"
  bool passed = false;
  double value = 0.0;
  double limit = 0.0;
  std::string detail;  // "value >= limit" etc., in words
};

// -Re p / |p| (1 at the origin).
double damping_of(std::complex<double> pole);

struct TrackedMode {
  std::complex<double> open;
  std::complex<double> closed;  // followed through the gain homotopy
  bool target = false;
};

struct SurfaceActivityFigure {
  std::string surface;
  double position_rms = 0.0, rate_rms = 0.0;              // rad, rad/s, added by G
  double position_authority = 0.0, rate_authority = 0.0;  // rad, rad/s
};

struct Verdict {
  bool valid = false;
  std::vector<Check> checks;
  std::vector<Check> goals;             // "target damping <f> Hz": met or not, never unsafe
  std::vector<TrackedMode> structural;  // every structural pair, open -> closed
  double rigid_max_relative_change = 0.0;
  double gain_norm = 0.0;
  double closed_loop_abscissa = 0.0;            // over the non-rigid poles
  std::vector<LoopMargins> input_margins;       // per synthesis input (GainSet::synthesis_inputs)
  std::vector<SurfaceActivityFigure> activity;  // when the model declares its actuators
  // Failed checks, one per line ("" when valid).
  std::string failures() const;
  // The closed-loop damping of the structural mode whose open-loop pole is `open` (NaN when the
  // verdict did not track it).
  double closed_damping(std::complex<double> open) const;
  bool goals_met() const;
};

// Adds a check to a verdict (valid only while every check passes).
void add_check(Verdict& verdict, Check check);

// ||G||_2: what the verdict's `gain norm` check and the search's judge bound.
double gain_norm_of(const Eigen::MatrixXd& G);

// The spill-over rule's least closed-loop damping for a structural mode that is not a target
// (ALGORITHM.md section 10; judged by adapt/envelope/spill_over.hpp): `retained` of its open-loop
// damping, and at least `floor` when it met the floor in open loop.
double spill_over_least_damping(double zeta_open, double retained, double floor);
// Roundoff in a closed-loop damping, allowed by the spill-over rule: a mode the set leaves
// exactly at the floor passes (it failed by 4e-16 under qemu-aarch64's arithmetic).
inline constexpr double kDampingRoundoff = 1e-10;

}  // namespace midaas::synthesis
