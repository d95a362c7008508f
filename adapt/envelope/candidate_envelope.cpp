#include "adapt/envelope/candidate_envelope.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <optional>
#include <utility>

#include "adapt/envelope/rank_one_activity.hpp"
#include "adapt/envelope/spill_over.hpp"
#include "adapt/synthesis/model/closed_loop.hpp"
#include "adapt/synthesis/model/eigenbasis.hpp"
#include "adapt/synthesis/model/frequency_response.hpp"
#include "adapt/synthesis/verdict/report_text.hpp"

namespace midaas::envelope {
namespace {

using cd = std::complex<double>;
using synthesis::CandidateJudgement;
using synthesis::significant;
using synthesis::TrackedMode;

// Each open-loop structural pole's nearest unused closed-loop pole of positive frequency.
std::vector<TrackedMode> match_by_proximity(const std::vector<cd>& open,
                                            const Eigen::VectorXcd& closed) {
  std::vector<bool> used(static_cast<size_t>(closed.size()), false);
  std::vector<TrackedMode> out;
  for (cd p : open) {
    Eigen::Index best = -1;
    for (Eigen::Index j = 0; j < closed.size(); ++j) {
      if (used[size_t(j)] || closed(j).imag() <= 0.0)
        continue;
      if (best < 0 || std::abs(closed(j) - p) < std::abs(closed(best) - p))
        best = j;
    }
    if (best < 0)
      continue;
    used[size_t(best)] = true;
    out.push_back({p, closed(best), false});
  }
  return out;
}

// The rank-one path is used on a base only after it reproduced the dense figures of the base's
// first candidate to this: each RMS figure relative to its authority, the scale the check judges
// it by (a surface the set hardly moves has an RMS of roundoff, 1e-17, in both).
constexpr double kRankOneAgreement = 1e-8;

bool agree(const std::vector<synthesis::SurfaceActivityFigure>& a,
           const std::vector<synthesis::SurfaceActivityFigure>& b) {
  if (a.size() != b.size())
    return false;
  auto close = [](double x, double y, double authority) {
    return std::abs(x - y) <= kRankOneAgreement * authority;
  };
  for (size_t k = 0; k < a.size(); ++k) {
    if (!close(a[k].position_rms, b[k].position_rms, b[k].position_authority) ||
        !close(a[k].rate_rms, b[k].rate_rms, b[k].rate_authority))
      return false;
  }
  return true;
}

}  // namespace

// A judge's current base on one model: the targets before, its first candidate with the dense
// figures, and the base's rank-one path once trusted.
struct CandidateEnvelope::OnBase {
  std::mutex lock;  // the copies of one judge share it
  Eigen::MatrixXd base;
  // The base's first candidate whose dense figures exist (an unstable one has none) and those
  // figures: what the rank-one path must reproduce before it is trusted.
  std::optional<synthesis::PartialSet> reference;
  std::vector<synthesis::SurfaceActivityFigure> reference_figures;
  bool fast_tried = false;  // the path is built (and checked) once per base
  std::optional<RankOneActivity> fast;
};

// A model's activity for `set` (over its inputs): densely until a candidate on the base has dense
// figures (a target whose goal design is safe has no other candidate); at the next one the base's
// rank-one path is built and used from then on if it gives that candidate's figures again.
CandidateEnvelope::ActivityFigures CandidateEnvelope::activity_on_base(
    OnBase& on_base, const SurfaceActivity& activity, const synthesis::PartialSet& set,
    const SynthesisOptions& options) {
  const std::lock_guard<std::mutex> hold(on_base.lock);
  if (on_base.base.rows() != set.before.rows() || on_base.base.cols() != set.before.cols() ||
      on_base.base != set.before) {
    on_base.base = set.before;
    on_base.reference.reset();
    on_base.fast_tried = false;
    on_base.fast.reset();
  }
  if (on_base.reference && !on_base.fast_tried) {
    on_base.fast_tried = true;
    auto fast =
        RankOneActivity::create(activity, set.before, options.lqr.max_eigenvector_condition);
    if (fast.ok() && *fast) {
      auto check = (*fast)->evaluate(on_base.reference->K, on_base.reference->L);
      if (check.ok() && agree(*check, on_base.reference_figures))
        on_base.fast = std::move(*fast);
    }
  }
  if (on_base.fast)
    return on_base.fast->evaluate(set.K, set.L);
  ActivityFigures dense = activity.evaluate(set.gain());
  if (!on_base.reference && dense.ok()) {
    on_base.reference = set;
    on_base.reference_figures = *dense;
  }
  return dense;
}

Result<CandidateEnvelope> CandidateEnvelope::create(const lti::StateSpace& sys,
                                                    const lti::Disturbances& disturbances,
                                                    const lti::ActivityModel& activity,
                                                    const std::vector<NominalModel>& nominal,
                                                    const SynthesisOptions& options,
                                                    bool with_margins) {
  auto state = std::make_shared<State>();
  state->options = options;
  const synthesis::ValidationOptions& vo = options.validation;
  if (with_margins) {
    // The verdict's own grid, on every model, so a candidate passed here passes there: on a tenth
    // of its points a crossing was placed 0.4 dB off and the verdict refused the set the search
    // handed it (aileron GM 5.59 dB against 6). In the modal form a point costs O(n); the closed
    // loop's eigenvalue problem per input costs more.
    state->margin_grid =
        synthesis::log_grid(vo.margin_min_rad_s, vo.margin_max_rad_s, vo.margin_points);
  }
  auto add = [&](const lti::StateSpace& s, const lti::Disturbances& w, const lti::ActivityModel& a,
                 const std::string& label) -> Status {
    Model m;
    m.sys = s;
    m.label = label;
    if (a.has_actuators()) {
      auto act = SurfaceActivity::create(s, w, a, options.rigid_max_rad_s);
      if (!act)
        return make_error(label, act.error().message);
      m.activity = std::move(act).value();
    }
    auto poles = synthesis::eigenvalues_of(s.A);
    if (!poles)
      return make_error(label, poles.error().message);
    m.open_poles = std::move(poles).value();
    m.structural = synthesis::structural_poles(m.open_poles, options);
    state->models.push_back(std::move(m));
    return {};
  };
  if (Status s = add(sys, disturbances, activity, ""); !s)
    return s.error();
  for (const NominalModel& n : nominal) {
    if (n.sys.is_discrete())
      return make_error(n.label, "discrete; convert it with d2c first");
    if (Status s = add(n.sys, n.disturbances, n.activity, " on " + n.label); !s)
      return s.error();
    // The nominal model's inputs for the design model's rows, by name (as envelope_on maps G).
    const Eigen::Index m = sys.inputs();
    auto map = over_inputs_of(n.sys, sys.input_names, Eigen::MatrixXd::Identity(m, m), n.label);
    if (!map)
      return map.error();
    for (Eigen::Index k = 0; k < m; ++k) {
      Eigen::Index row = 0;
      map->col(k).maxCoeff(&row);
      state->models.back().rows.push_back(row);
    }
  }
  CandidateEnvelope out;
  out.state_ = std::move(state);
  return out;
}

// Every bound is evaluated (the fronts want the margins); the first that fails is the binding one.
// Except on the design model: there the search's figures need no eigenvalue problem (spill-over
// on the tracked poles, the activity from a Lyapunov solve), so they come first, and a candidate
// whose figures put it outside the envelope is refused without the closed loop's eigenvalues (the
// search judges many such candidates; the eigenvalue problem was two thirds of each judgement).
// An activity that cannot be evaluated (an unstable loop has none) waits for the stability check.
void CandidateEnvelope::judge_model(CandidateJudgement& j, const State& state, const Model& m,
                                    const Eigen::MatrixXd& G,
                                    const std::vector<TrackedMode>* tracked, double rigid_tolerance,
                                    const std::function<ActivityFigures()>& activity) {
  const synthesis::ValidationOptions& vo = state.options.validation;
  bool refused = false;  // by a bound of this model
  auto fail = [&j, &refused](std::string why) {
    if (j.safe)
      j.binding = std::move(why);
    j.safe = false;
    refused = true;
  };
  auto judge_spill_over = [&](const std::vector<TrackedMode>& matched) {
    const SpillOver spill =
        spill_over(matched, {vo.spillover_retained, vo.damping_floor}, tracked == nullptr);
    j.spill_margin = std::min(j.spill_margin, spill.worst_margin);
    if (spill.worst_margin < 0.0)
      fail("spill-over" + m.label + " " + spill.worst);
  };
  auto judge_activity = [&](const ActivityFigures& figures) {
    if (!figures)
      return fail("surface activity" + m.label + ": " + figures.error().message);
    const ActivityMargin a = activity_share(*figures, vo.activity_sigmas);
    j.activity_share = std::max(j.activity_share, a.worst_share);
    j.activity_bound = vo.activity_authority_share;
    if (a.worst_share > vo.activity_authority_share) {
      fail("surface activity" + m.label + " (" + a.binding + " " +
           significant(100.0 * a.worst_share) + " % of authority)");
    }
  };
  auto figures_of_set = [&] { return activity ? activity() : m.activity->evaluate(G); };
  std::optional<ActivityFigures> deferred;  // the design model's, not evaluable: judged last
  if (tracked) {
    judge_spill_over(*tracked);
    if (m.activity) {
      ActivityFigures figures = figures_of_set();
      if (figures)
        judge_activity(figures);
      else
        deferred = std::move(figures);
    }
    if (refused)
      return;
  }
  auto cl = synthesis::close_loop(m.sys, G);
  if (!cl)
    return fail("closed loop" + m.label + ": " + cl.error().message);
  auto closed = synthesis::eigenvalues_of(cl->A);
  if (!closed)
    return fail("closed loop" + m.label + ": " + closed.error().message);
  const PoleComparison poles = compare_poles(m.open_poles, *closed, state.options);
  if (poles.nonrigid == 0)
    fail("stability" + m.label + ": no pole outside the rigid-body radius");
  else if (!(poles.nonrigid_abscissa <= -vo.stability_margin))
    fail("stability" + m.label + " (abscissa " + significant(poles.nonrigid_abscissa) + ")");
  if (poles.rigid_max_relative_change > rigid_tolerance)
    fail("rigid-body poles" + m.label + " (" + significant(poles.rigid_max_relative_change) + ")");
  if (!tracked)
    judge_spill_over(match_by_proximity(m.structural, *closed));
  if (!state.margin_grid.empty()) {  // on every model, as the verdict (envelope_on) checks them
    for (Eigen::Index k = 0; k < G.rows(); ++k) {
      if (G.row(k).norm() == 0.0)
        continue;
      auto margins = synthesis::input_loop_margins(m.sys, G, k, state.margin_grid);
      const std::string name = input_label(m.sys, k);
      if (!margins)
        fail("margins " + name + ": " + margins.error().message);
      else if (!(margins->gain_margin_db >= vo.gain_margin_db))
        fail("gain margin " + name + " (" + significant(margins->gain_margin_db) + " dB)");
      else if (!(margins->phase_margin_deg >= vo.phase_margin_deg))
        fail("phase margin " + name + " (" + significant(margins->phase_margin_deg) + " deg)");
    }
  }
  if (deferred)
    judge_activity(*deferred);
  else if (!tracked && m.activity)
    judge_activity(figures_of_set());
}

CandidateJudgement CandidateEnvelope::judge_all(const State& state,
                                                const synthesis::PartialSet& set,
                                                const std::vector<TrackedMode>& structural,
                                                std::vector<OnBase>* on_bases) {
  const Eigen::MatrixXd G = set.gain();
  if (!G.allFinite())
    return {false, "the candidate gain has NaN or Inf entries"};
  CandidateJudgement j;
  // The verdict's bound on ||G||_2, judged here too: the search must not hand it a set it refuses
  // for the gain norm alone (a model with inputs in small units needs large gains).
  const double norm = synthesis::gain_norm_of(G);
  if (!(norm <= state.options.validation.max_gain_norm)) {
    j.safe = false;
    j.binding = "gain norm (||G||_2 = " + significant(norm) + ", bound " +
                significant(state.options.validation.max_gain_norm) + ")";
  }
  for (size_t i = 0; i < state.models.size(); ++i) {
    const Model& m = state.models[i];
    const bool design = m.rows.empty();
    // The candidate over this model's inputs (a nominal model's by name): still the base plus
    // a rank-one K L, so each model keeps a base of its own.
    synthesis::PartialSet on_model = set;
    if (!design) {
      on_model.before = Eigen::MatrixXd::Zero(m.sys.inputs(), set.before.cols());
      on_model.K = Eigen::VectorXd::Zero(m.sys.inputs());
      for (size_t k = 0; k < m.rows.size(); ++k) {
        on_model.before.row(m.rows[k]) = set.before.row(static_cast<Eigen::Index>(k));
        on_model.K(m.rows[k]) = set.K(static_cast<Eigen::Index>(k));
      }
    }
    const double rigid = design ? state.options.validation.rigid_pole_tolerance
                                : state.options.validation.nominal_rigid_pole_tolerance;
    std::function<ActivityFigures()> activity;
    if (m.activity && on_bases) {
      activity = [&] {
        return activity_on_base((*on_bases)[i], *m.activity, on_model, state.options);
      };
    }
    judge_model(j, state, m, design ? G : on_model.gain(), design ? &structural : nullptr, rigid,
                activity);
  }
  return j;
}

CandidateJudgement CandidateEnvelope::operator()(const Eigen::MatrixXd& G,
                                                 const std::vector<TrackedMode>& structural) const {
  const synthesis::PartialSet set{G, Eigen::VectorXd::Zero(G.rows()),
                                  Eigen::RowVectorXd::Zero(G.cols())};
  return judge_all(*state_, set, structural, nullptr);
}

synthesis::CandidateJudge CandidateEnvelope::judge() const {
  return synthesis::CandidateJudge(
      [state = state_, on_bases = std::make_shared<std::vector<OnBase>>(state_->models.size())](
          const synthesis::PartialSet& set, const std::vector<TrackedMode>& structural) {
        return judge_all(*state, set, structural, on_bases.get());
      });
}

}  // namespace midaas::envelope
