#pragma once
// The safety envelope a gain set must lie in before it may fly (ALGORITHM.md sections 8 and 10),
// as a structured verdict naming each check, its value, its limit and whether it passed:
//  - gain shape, finite entries, ||G|| bound; rigid-body output directions kept out (if given);
//  - rigid-body poles unchanged, non-rigid closed loop stable with margin;
//  - spill-over bounded: every non-target structural mode keeps 2/3 of its damping and the
//    MIL-A-8870C floor (spill_over.hpp);
//  - surface activity in turbulence and sensor noise within a share of each surface's authority,
//    when the model declares its actuators (surface_activity.hpp);
//  - loop margins at each synthesis input (MIL-F-9490D: 6 dB, 45 deg).
// The targets' damping are goals beside the checks (Verdict::goals): a set that misses a goal
// is still safe. Every number is an option (ValidationOptions).

#include <limits>
#include <string>
#include <vector>

#include "adapt/lti/activity_model.hpp"
#include "adapt/lti/state_space.hpp"
#include "adapt/synthesis/design/synthesize.hpp"
#include "adapt/synthesis/verdict/verdict.hpp"

namespace midaas::envelope {

using synthesis::Check;
using synthesis::GainSet;
using synthesis::SynthesisOptions;
using synthesis::Verdict;

synthesis::Verdict validate(const lti::StateSpace& sys, const GainSet& gains,
                            const SynthesisOptions& options,
                            const lti::Disturbances& disturbances = {},
                            const Eigen::MatrixXd& rigid_outputs = {},
                            const lti::ActivityModel& activity = {});

// Another model of the aircraft over the same sensors, with what it declares.
struct NominalModel {
  lti::StateSpace sys;  // continuous
  lti::Disturbances disturbances;
  lti::ActivityModel activity;
  std::string label;  // the file name, in the check names
};

// The whole envelope on a nominal model (a set designed on an identified model cannot show the
// modes outside the record's band; the nominal model shows what G does to them), its checks
// appended to `verdict` as "<check> on <label>". G's rows go to the other model's inputs of the
// same names (zero rows for its other inputs; both unnamed: in order). On it every structural
// mode is judged by the spill-over rule (its modes are not the design's targets) and the rigid
// poles within nominal_rigid_pole_tolerance. A model that cannot be judged (discrete, inputs that
// do not match, no non-rigid pole) fails with the reason.
void envelope_on(Verdict& verdict, const NominalModel& other, const GainSet& gains,
                 const SynthesisOptions& options);

// Building blocks the candidate judge and the activity share.
// An input's name in check names: its name, else "input k" (0-based, as the margins have said).
std::string input_label(const lti::StateSpace& sys, Eigen::Index k);
// Closed-loop poles against the open loop's: each open-loop rigid pole takes its nearest unused
// closed-loop pole (the largest relative move of those); the others are the non-rigid ones.
struct PoleComparison {
  double rigid_max_relative_change = 0.0;
  double nonrigid_abscissa = -std::numeric_limits<double>::infinity();
  Eigen::Index nonrigid = 0;
};
PoleComparison compare_poles(const Eigen::VectorXcd& open, const Eigen::VectorXcd& closed,
                             const SynthesisOptions& options);
// G (rows named `names`) over `other`'s inputs, its rows matched by name (neither side named: the
// same count, in order). Names must be unique and name every row.
Result<Eigen::MatrixXd> over_inputs_of(const lti::StateSpace& other,
                                       const std::vector<std::string>& names,
                                       const Eigen::MatrixXd& G, const std::string& label);

}  // namespace midaas::envelope
