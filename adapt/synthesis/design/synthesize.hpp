#pragma once
// MIDAAS gain synthesis for several modes (ALGORITHM.md sections 1-6): rigid-body split, target
// selection, one design per mode nested in increasing frequency (an unstable mode first), summed
// gain G = sum K_i L_i over ALL model inputs (zero rows for inputs not used), u = -G y.

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

#include "adapt/lti/state_space.hpp"
#include "adapt/synthesis/design/candidate_judge.hpp"
#include "adapt/synthesis/design/mode_design.hpp"
#include "adapt/synthesis/design/synthesis_options.hpp"
#include "platform/core/result.hpp"

namespace midaas::synthesis {

struct TargetMode {
  std::complex<double> pole;  // open loop, Im > 0
  double frequency_hz = 0.0;
  double damping = 0.0;
  double requested_hz = 0.0;  // the --modes entry it was picked for (0 when automatic)
  double peak = 0.0;  // modal peak (see select_targets); relative to the largest when automatic
};

// How a target fared: its damping goal reached; the best damping inside the envelope (or the
// gain bound), with the bound that binds; or left out of the set, with the reason.
enum class GoalStatus { met, best_safe, left_out };
const char* goal_status_name(GoalStatus s);  // "goal met", "best safe", "left out"

struct ModeGain {
  TargetMode target;
  ModeDesign design;     // K is over the synthesis inputs
  Eigen::VectorXd K;     // m x 1 over all model inputs
  Eigen::RowVectorXd L;  // 1 x p
  GoalStatus status = GoalStatus::met;
  std::string binding;  // best_safe: what stops more damping
};

struct LeftOutMode {
  TargetMode target;
  std::string reason;
};

struct StageTime {
  std::string stage;
  double seconds = 0.0;
};

struct GainSet {
  Eigen::MatrixXd G;  // m x p, u = -G y
  std::vector<std::string> input_names;
  std::vector<std::string> output_names;
  std::vector<Eigen::Index> synthesis_inputs;  // columns of B used
  std::vector<ModeGain> modes;                 // in design order (the modes in G)
  std::vector<LeftOutMode> left_out;           // targets that could not gain damping safely
  std::vector<StageTime> times;
  // What did not work but is not an error: a re-sweep that failed (G is then the last complete
  // sweep's, whose targets below the goal fail validation), with the reason.
  std::vector<std::string> notes;
};

// Inputs used for synthesis: every input whose name does not start with the excluded prefix
// (all inputs when the model carries no names).
Result<std::vector<Eigen::Index>> synthesis_inputs(const lti::StateSpace& sys,
                                                   const SynthesisOptions& options);

Result<std::vector<TargetMode>> select_targets(const lti::StateSpace& sys,
                                               const SynthesisOptions& options);

// The structural poles among `poles` (one of each pair, Im > 0): beyond the rigid-body radius,
// up to structural_max_hz. What the targets, the spill-over rule and the search all count.
std::vector<std::complex<double>> structural_poles(const Eigen::VectorXcd& poles,
                                                   const SynthesisOptions& options);

// disturbances: the model's unmeasured inputs (lti::Disturbances); every blend satisfies
// L Dw = 0 as well as L D = 0, so no disturbance feeds straight through G to the surfaces.
// rigid_outputs: the output directions of rigid-body motion (p x k, from the sensor positions,
// see lti/state_space.hpp); every blend satisfies L R = 0 as well, so the blended signals carry
// no rigid-body motion whatever the model's rigid modes look like. For an identified model, whose
// rigid-body eigenvectors are poorly determined by a short record, this is what keeps the rigid
// body unchanged; on an exact model its rigid modes are already kept out and R only takes freedom
// from the blends (adapt/synthesis/README.md).
// judge (optional): the safety envelope, asked about every candidate (candidate_judge.hpp). With
// it each target gets the most damping up to the goal that the judge calls safe: a candidate it
// refuses is redesigned with less gain (rho raised, bracketed on log rho), and a target that
// cannot gain damping safely is left out (GainSet::left_out) while the others are still designed.
// Without it the targets are designed for the goal alone (the best reachable when short of it).
Result<GainSet> synthesize(const lti::StateSpace& sys, const SynthesisOptions& options,
                           const lti::Disturbances& disturbances = {},
                           const Eigen::MatrixXd& rigid_outputs = {},
                           const CandidateJudge& judge = {});

// The trade-off front of each target (`midaas synth --tradeoff`): designed alone on the open
// loop along its design family, rho in half decades from a decade below the goal's until the
// target gains less than min_damping_gain (at most `points`), each point with its damping, ||K||
// and the judge's margins (spill-over, surface activity).
struct FrontPoint {
  double rho = 0.0;
  double zeta = 0.0;
  double gain_norm = 0.0;  // ||K||
  CandidateJudgement judgement;
};
struct TargetFront {
  TargetMode target;
  std::vector<FrontPoint> points;  // increasing rho (falling gain)
};
Result<std::vector<TargetFront>> tradeoff_fronts(const lti::StateSpace& sys,
                                                 const SynthesisOptions& options,
                                                 const lti::Disturbances& disturbances,
                                                 const Eigen::MatrixXd& rigid_outputs,
                                                 const CandidateJudge& judge, int points = 24);

}  // namespace midaas::synthesis
