#pragma once
// Validation before a gain set may fly (ALGORITHM.md section 8): a structured verdict naming
// each check, its value, its limit and whether it passed. A gain set is valid only when every
// check passes.

#include <complex>
#include <string>
#include <vector>

#include "adapt/lti/state_space.hpp"
#include "adapt/synthesis/frequency_response.hpp"
#include "adapt/synthesis/synthesize.hpp"

namespace midaas::synthesis {

struct Check {
  std::string name;  // e.g. "target damping 5.61 Hz"
  bool passed = false;
  double value = 0.0;
  double limit = 0.0;
  std::string detail;  // "value >= limit" etc., in words
};

struct TrackedMode {
  std::complex<double> open;
  std::complex<double> closed;  // followed through the gain homotopy
  bool target = false;
};

struct Verdict {
  bool valid = false;
  std::vector<Check> checks;
  std::vector<TrackedMode> structural;  // every structural pair, open -> closed
  double rigid_max_relative_change = 0.0;
  double gain_norm = 0.0;
  double closed_loop_abscissa = 0.0;       // over the non-rigid poles
  std::vector<LoopMargins> input_margins;  // per synthesis input (GainSet::synthesis_inputs)
  // Failed checks, one per line ("" when valid).
  std::string failures() const;
};

// With disturbances: also "disturbance feed-through", ||G Dw|| relative to ||G|| ||Dw||; with
// rigid_outputs (columns, lti::validate_rigid_outputs): also "rigid-body outputs", ||G Q||
// relative to ||G|| ||Q||, Q their orthonormal basis (so their scales do not matter).
Verdict validate(const lti::StateSpace& sys, const GainSet& gains, const SynthesisOptions& options,
                 const lti::Disturbances& disturbances = {},
                 const Eigen::MatrixXd& rigid_outputs = {});

// The gain set on another model of the aircraft over the same sensors (the nominal model, for a
// set designed on an identified one), as the check "closed-loop stability on <label>": the other
// model's non-rigid closed-loop poles must have Re <= -stability_margin (its rigid-body poles are
// not judged: they are the rigid-body output directions' business). A model identified from a
// band-limited record cannot show the structural modes above its band; the nominal model shows
// what G does to them. G's rows go to the other model's inputs of the same names (zero rows for
// its other inputs; both unnamed: in order). The check fails, saying why, for a gain input the
// model lacks, a name given twice, inputs named on one side only, a discrete model (convert it
// first) or a model with no non-rigid pole.
Check stability_on(const lti::StateSpace& other, const GainSet& gains,
                   const SynthesisOptions& options, const std::string& label);
// Adds a check to a verdict (valid only while every check passes).
void add_check(Verdict& verdict, Check check);

}  // namespace midaas::synthesis
