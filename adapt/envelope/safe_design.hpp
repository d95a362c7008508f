#pragma once
// The whole design step a set must pass before it may fly, shared by `midaas synth` and the
// adaptation thread: the synthesis searched inside the envelope (CandidateEnvelope on the design
// model and each nominal model), the final verdict by the whole envelope there, and, for a set
// that verdict refuses for loop margins alone, the search again with the margins judged.

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "adapt/envelope/validation.hpp"
#include "adapt/synthesis/design/synthesize.hpp"
#include "platform/core/result.hpp"

namespace midaas::envelope {

struct SafeDesign {
  synthesis::GainSet gains;
  synthesis::Verdict verdict;  // valid: the set may fly
  std::string
      margin_retry_failures;  // non-empty: the first search's margin failures, searched again
  double seconds_synthesis = 0.0;
  double seconds_validation = 0.0;
  // Every goal met and no target left out.
  bool goals_met() const { return verdict.goals_met() && gains.left_out.empty(); }
};

// sys: continuous design model; rigid_outputs: p x r (r may be 0). Error: the synthesis failed
// (not a refusal: a refused set is a SafeDesign whose verdict is not valid).
Result<SafeDesign> design_inside_envelope(const lti::StateSpace& sys,
                                          const lti::Disturbances& disturbances,
                                          const Eigen::MatrixXd& rigid_outputs,
                                          const lti::ActivityModel& activity,
                                          const std::vector<NominalModel>& nominal,
                                          const synthesis::SynthesisOptions& options);

}  // namespace midaas::envelope
