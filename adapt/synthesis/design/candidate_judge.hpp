#pragma once
// What the synthesis asks about each candidate while it searches for the best damping inside the
// safety envelope (ALGORITHM.md section 10, "Search"): the caller (adapt/envelope) judges the
// partial gain set, so the design does not know the envelope's rules.

#include <Eigen/Dense>

#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "adapt/synthesis/verdict/verdict.hpp"

namespace midaas::synthesis {

struct CandidateJudgement {
  bool safe = true;
  std::string binding;  // the first bound that fails: "spill-over 12.6 Hz: ...", ...
  // The margins behind the verdict (worst over the models judged), for the trade-off fronts:
  double spill_margin = std::numeric_limits<double>::infinity();    // zeta - required, >= 0 inside
  double activity_share = 0.0;                                      // share of the authority used
  double activity_bound = std::numeric_limits<double>::infinity();  // the share allowed
};

// A candidate partial set as the search builds it (m x p over the model's own inputs and
// outputs, u = -G y): the gains of the targets before this one, fixed while this target is
// searched, plus its rank-one K L. A judge may exploit that only K L changes between candidates.
struct PartialSet {
  Eigen::MatrixXd before;  // m x p
  Eigen::VectorXd K;       // m
  Eigen::RowVectorXd L;    // p
  Eigen::MatrixXd gain() const { return before + K * L; }
};

// Judges a partial set; structural: every structural mode of the model, open loop -> with the
// set (the design's rank-one tracking), targets flagged. Made from a judge of the summed gain
// G (G, structural) or of the partial set itself.
class CandidateJudge {
 public:
  using OnSet =
      std::function<CandidateJudgement(const PartialSet&, const std::vector<TrackedMode>&)>;

  CandidateJudge() = default;
  explicit CandidateJudge(OnSet judge) : judge_(std::move(judge)) {}
  // Implicit: a plain judge of the summed gain, judge(G, structural), stands for one.
  template <class F, class = std::enable_if_t<std::is_invocable_v<const F&, const Eigen::MatrixXd&,
                                                                  const std::vector<TrackedMode>&>>>
  CandidateJudge(F judge)
      : judge_([judge = std::move(judge)](const PartialSet& set,
                                          const std::vector<TrackedMode>& structural) {
          return judge(set.gain(), structural);
        }) {}

  explicit operator bool() const { return static_cast<bool>(judge_); }
  CandidateJudgement operator()(const PartialSet& set,
                                const std::vector<TrackedMode>& structural) const {
    return judge_(set, structural);
  }

 private:
  OnSet judge_;
};

}  // namespace midaas::synthesis
