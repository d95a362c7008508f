#pragma once
// The safety envelope as the synthesis search's judge (synthesis::CandidateJudge): each candidate
// partial set is judged for stability, bounded spill-over and surface activity on the design
// model, and on each nominal model given (the whole envelope of validation.hpp there, with the
// structural poles matched open -> closed by proximity rather than followed through the gain
// homotopy, which would cost twenty eigenvalue problems per candidate). The loop margins are
// left to the final validation unless asked for (with_margins: each synthesis input of the
// design model on a coarser grid), for a set the final verdict refuses for a margin alone.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "adapt/envelope/surface_activity.hpp"
#include "adapt/envelope/validation.hpp"
#include "adapt/synthesis/design/candidate_judge.hpp"

namespace midaas::envelope {

class CandidateEnvelope {
 public:
  // sys: the design model (continuous) with its disturbances and declared activity model;
  // nominal: the other models a set is judged on (envelope_on).
  static Result<CandidateEnvelope> create(const lti::StateSpace& sys,
                                          const lti::Disturbances& disturbances,
                                          const lti::ActivityModel& activity,
                                          const std::vector<NominalModel>& nominal,
                                          const SynthesisOptions& options,
                                          bool with_margins = false);

  synthesis::CandidateJudgement operator()(
      const Eigen::MatrixXd& G, const std::vector<synthesis::TrackedMode>& structural) const;

  // A judge sharing this object's state (valid however this object is moved or destroyed). From
  // the second candidate on one base (the targets before, fixed while one target is searched) it
  // judges each model's surface activity by that base's rank-one path on the model
  // (rank_one_activity.hpp), once that path has reproduced the first candidate's dense figures.
  synthesis::CandidateJudge judge() const;

 private:
  struct Model {
    lti::StateSpace sys;
    std::string label;
    std::optional<SurfaceActivity> activity;
    std::vector<std::complex<double>> structural;  // open loop, Im > 0
    Eigen::VectorXcd open_poles;
    std::vector<Eigen::Index> rows;  // G's row k goes to input rows[k] (nominal models)
  };
  struct State {
    SynthesisOptions options;
    std::vector<double> margin_grid;  // empty: margins not judged
    std::vector<Model> models;        // the design model first
  };
  struct OnBase;  // a judge's rank-one activity path on its current base, one per model
  using ActivityFigures = Result<std::vector<synthesis::SurfaceActivityFigure>>;
  static void judge_model(synthesis::CandidateJudgement& judgement, const State& state,
                          const Model& m, const Eigen::MatrixXd& G,
                          const std::vector<synthesis::TrackedMode>* tracked,
                          double rigid_tolerance, const std::function<ActivityFigures()>& activity);
  static ActivityFigures activity_on_base(OnBase& on_base, const SurfaceActivity& activity,
                                          const synthesis::PartialSet& set,
                                          const SynthesisOptions& options);
  static synthesis::CandidateJudgement judge_all(
      const State& state, const synthesis::PartialSet& set,
      const std::vector<synthesis::TrackedMode>& structural, std::vector<OnBase>* on_bases);

  // Shared with the judges handed out, so a judge stays valid when this object moves.
  std::shared_ptr<const State> state_;
};

}  // namespace midaas::envelope
