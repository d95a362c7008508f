#pragma once
// What the synthesis asks about each candidate while it searches for the best damping inside the
// safety envelope (ALGORITHM.md section 10, "Search"): the caller (adapt/envelope) judges the
// partial gain set, so the design does not know the envelope's rules.

#include <Eigen/Dense>

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "adapt/synthesis/verdict/verdict.hpp"

namespace midaas::synthesis {

struct CandidateJudgement {
  bool safe = true;
  std::string binding;  // the first bound that fails: "spill-over 12.6 Hz: ...", ...
  // The margins behind the verdict (worst over the models judged), for the trade-off fronts:
  double spill_margin = std::numeric_limits<double>::infinity();  // zeta - required, >= 0 inside
  double activity_share = 0.0;  // share of the authority used (bound: activity_authority_share)
};

// G: the partial set over the model's own inputs and outputs (m x p, u = -G y); structural: every
// structural mode of the model, open loop -> with G (the design's rank-one tracking), targets
// flagged.
using CandidateJudge = std::function<CandidateJudgement(
    const Eigen::MatrixXd& G, const std::vector<TrackedMode>& structural)>;

}  // namespace midaas::synthesis
