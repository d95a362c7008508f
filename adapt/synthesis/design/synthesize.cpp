#include "adapt/synthesis/design/synthesize.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "adapt/synthesis/design/crossing_search.hpp"
#include "adapt/synthesis/model/canonical_basis.hpp"
#include "adapt/synthesis/model/closed_loop.hpp"
#include "adapt/synthesis/model/eigenbasis.hpp"
#include "adapt/synthesis/model/rigid_body.hpp"
#include "adapt/synthesis/verdict/report_text.hpp"
#include "adapt/synthesis/verdict/verdict.hpp"
#include "platform/core/blas_threads.hpp"

namespace midaas::synthesis {
namespace {

using cd = std::complex<double>;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// One pass's gains: G = sum K_i L_i over the designed targets, the targets left out, and every
// target's pole after all closures.
struct Sweep {
  Eigen::MatrixXd G;
  std::vector<ModeGain> modes;
  std::vector<LeftOutMode> left_out;
  std::vector<cd> tracked;
  // Targets left out whose damping the designs before them took below the spill-over rule while
  // it spared them as targets still to come: the pass must run again with them guarded.
  std::vector<size_t> spared_below_rule;
};

// What one pass designs on: the (canonical) design model and what is fixed about it.
struct SweepProblem {
  const lti::StateSpace& model;
  const RigidBodySplit& split;
  const std::vector<Eigen::Index>& inputs;
  const std::vector<TargetMode>& targets;
  std::vector<cd> others;     // the other structural poles of the open loop (Im > 0)
  Eigen::Index model_inputs;  // the caller's inputs: G's rows the judge sees
  const CandidateJudge& judge;
  // Spill-over spares a target still to come (its own design will add damping) unless it is
  // guarded here: one that was left out after the designs before it had taken its damping below
  // the rule.
  std::vector<bool> guarded;
};

// The structural poles of the open loop (`poles`) that are not targets.
std::vector<cd> other_structural_poles(const Eigen::VectorXcd& poles,
                                       const std::vector<TargetMode>& targets,
                                       const SynthesisOptions& options) {
  std::vector<cd> out;
  for (cd p : structural_poles(poles, options)) {
    const bool target = std::any_of(targets.begin(), targets.end(), [&](const TargetMode& t) {
      return std::abs(t.pole - p) <= 1e-6 * std::abs(p);
    });
    if (!target)
      out.push_back(p);
  }
  return out;
}

// A design of target i on the current loop, judged: its rank-one tracking gives every structural
// pole after the closure (the other targets first, then the other modes).
struct JudgedDesign {
  ModeDesign design;
  CandidateJudgement judgement;
};

class TargetSearch {
 public:
  // left_out: the targets already left out (judged like any other mode); empty: none.
  TargetSearch(const SweepProblem& problem, const lti::StateSpace& current,
               const Eigen::MatrixXd& G, const std::vector<cd>& tracked,
               const std::vector<cd>& others_now, size_t i, const SynthesisOptions& options,
               const std::vector<bool>& left_out)
      : p_(problem),
        current_(current),
        G_(G),
        tracked_(tracked),
        i_(i),
        options_(options),
        left_out_(left_out) {
    for (size_t j = 0; j < tracked.size(); ++j) {
      if (j != i)
        track_.push_back(tracked[j]);
    }
    track_.insert(track_.end(), others_now.begin(), others_now.end());
  }

  const std::vector<cd>& track() const { return track_; }

  // At the automatic rho for the goal (rho unset) or at a given rho; with `blend`, that rule
  // only (the caller picks the family).
  Result<JudgedDesign> at(std::optional<double> rho,
                          std::optional<BlendRule> blend = std::nullopt) const {
    SynthesisOptions o = options_;
    if (rho)
      o.rho = rho;
    if (blend)
      o.blend_rule = *blend;
    if (!prepared_) {
      auto prepared = PreparedMode::create(current_, p_.inputs, p_.split, tracked_[i_], options_);
      if (!prepared.ok())
        return prepared.error();
      prepared_ = std::move(prepared.value());
    }
    auto design = designed(o, rho, blend);
    if (!design.ok())
      return design.error();
    JudgedDesign out{std::move(design.value()), {}};
    if (p_.judge)
      out.judgement = judge(out.design);
    return out;
  }

 private:
  // The design at rho (blend unset: the automatic rule), or the one of this family that the
  // automatic rule designed at this rho and did not choose.
  Result<ModeDesign> designed(const SynthesisOptions& o, std::optional<double> rho,
                              std::optional<BlendRule> blend) const {
    if (blend && other_family_ && other_family_->first == rho &&
        other_family_->second.blend == *blend)
      return std::move(std::exchange(other_family_, std::nullopt)->second);
    std::optional<ModeDesign> other;
    auto design = design_mode(*prepared_, current_, p_.split, track_, o, blend ? nullptr : &other);
    if (other)
      other_family_.emplace(rho, std::move(*other));
    return design;
  }

  CandidateJudgement judge(const ModeDesign& d) const {
    Eigen::VectorXd K = Eigen::VectorXd::Zero(p_.model.B.cols());
    for (size_t j = 0; j < p_.inputs.size(); ++j)
      K(p_.inputs[j]) = d.K(static_cast<Eigen::Index>(j));
    const PartialSet set{G_.topRows(p_.model_inputs), K.head(p_.model_inputs), d.L};
    std::vector<TrackedMode> structural;
    size_t k = 0;
    for (size_t j = 0; j < p_.targets.size(); ++j) {
      const cd closed = j == i_ ? d.pole_closed : d.tracked_closed[k++];
      const bool gone = j < left_out_.size() && left_out_[j];
      const bool spared = j < i_ ? !gone : j == i_ || !p_.guarded[j];
      structural.push_back({p_.targets[j].pole, closed, spared});
    }
    for (size_t j = 0; j < p_.others.size(); ++j)
      structural.push_back({p_.others[j], d.tracked_closed[k++], false});
    return p_.judge(set, structural);
  }

  const SweepProblem& p_;
  const lti::StateSpace& current_;
  const Eigen::MatrixXd& G_;
  const std::vector<cd>& tracked_;
  size_t i_;
  const SynthesisOptions& options_;
  const std::vector<bool>& left_out_;
  std::vector<cd> track_;
  // The target's set-up on this loop, shared by every rho the search probes.
  mutable std::optional<PreparedMode> prepared_;
  // The blend family the automatic rule designed at a rho and did not choose: what the first call
  // for that family at that rho gets (the same design).
  mutable std::optional<std::pair<std::optional<double>, ModeDesign>> other_family_;
};

// The figure a search for the best safe design interpolates to find where the envelope is met: the
// surface activity (log of its share over the bound) when the unsafe end fails it, else the
// spill-over margin when that fails, else (stability, loop margins have no figure here) the
// verdict alone. Only the interpolation depends on the choice: the verdict decides the sign.
enum class BoundFigure { activity, spill_over, verdict };

BoundFigure binding_figure(const CandidateJudgement& unsafe) {
  if (unsafe.activity_share > unsafe.activity_bound)
    return BoundFigure::activity;
  if (unsafe.spill_margin < 0.0 && std::isfinite(unsafe.spill_margin))
    return BoundFigure::spill_over;
  return BoundFigure::verdict;
}

// How far a judged design lies outside the envelope on `figure`: > 0 unsafe, < 0 safe (the
// verdict decides the sign whatever the figure says).
double figure_outside(BoundFigure figure, const CandidateJudgement& j) {
  constexpr double kTiny = 1e-12;
  double v = j.safe ? -1.0 : 1.0;
  if (figure == BoundFigure::activity && j.activity_share > 0.0 && std::isfinite(j.activity_bound))
    v = std::log(j.activity_share / j.activity_bound);
  else if (figure == BoundFigure::spill_over && std::isfinite(j.spill_margin))
    v = -j.spill_margin;
  return j.safe ? std::min(v, -kTiny) : std::max(v, kTiny);
}
// A candidate whose design failed: unsafe, by how much unknown.
constexpr double kFailedOutside = 1.0;

// Target i's design with the most damping up to the goal that the judge calls safe: the goal's
// design if safe; else rho raised by decades until safe, then the bracket narrowed on log rho to
// safe_rho_ratio, interpolating the binding bound (damping falls and the envelope's margins grow
// as rho rises along one design family); with a fixed rho, that design or none. Unset when no
// design gains damping safely; `why` then says what binds.
std::optional<JudgedDesign> best_safe_design(const TargetSearch& search, JudgedDesign goal,
                                             cd pole_now, const SynthesisOptions& options,
                                             std::string& why) {
  const auto gain_of = [&](const JudgedDesign& d) {
    return damping_of(d.design.pole_closed) - damping_of(pole_now);
  };
  // A safe design that gains less than min_damping_gain is no design (a stalled K/L iteration
  // can hand one back that gains nothing).
  const auto gains_enough = [&](const JudgedDesign& d) {
    if (gain_of(d) > options.min_damping_gain)
      return true;
    why += (why.empty() ? "" : "; ") + std::string("the safe design gains ") +
           significant(gain_of(d), 2) + " of damping, less than " +
           significant(options.min_damping_gain, 2);
    return false;
  };
  // Every safe design lies at a larger rho than an unsafe one, so gains less: once an unsafe
  // design whose K/L iteration converged gains too little, the search is over (a stalled one
  // proves nothing about the designs beyond it).
  const auto gains_too_little_unsafe = [&](const JudgedDesign& d) {
    if (!d.design.kl_converged || gain_of(d) > options.min_damping_gain)
      return false;
    why += "; a design that is not yet safe gains only " + significant(gain_of(d), 2) +
           " of damping, less than " + significant(options.min_damping_gain, 2);
    return true;
  };
  if (goal.judgement.safe) {
    if (!gains_enough(goal))
      return std::nullopt;
    return goal;
  }
  why = goal.judgement.binding;
  if (options.rho || gains_too_little_unsafe(goal))  // a rho the caller fixed is not changed
    return std::nullopt;
  // The two unsafe samples nearest the boundary, at rho and its judgement (unset: the design
  // failed): the narrowing's bracket end and the sample before it.
  using UnsafeSample = std::pair<double, std::optional<CandidateJudgement>>;
  UnsafeSample last{goal.design.rho, goal.judgement};
  std::optional<UnsafeSample> before_last;
  std::optional<JudgedDesign> safe;
  for (double rho = goal.design.rho * 10.0; rho <= options.rho_max; rho *= 10.0) {
    auto d = search.at(rho, goal.design.blend);
    if (d.ok() && d->judgement.safe) {
      safe = std::move(d.value());
      break;
    }
    if (d.ok()) {
      why = d->judgement.binding;
      if (gains_too_little_unsafe(*d))
        return std::nullopt;
    }
    before_last = std::move(last);
    last = {rho, d.ok() ? std::optional(d->judgement) : std::nullopt};
  }
  if (!safe)
    return std::nullopt;
  // The bracket narrowed like the goal's crossing (crossing_search.hpp), on how far each
  // candidate is outside the bound that binds nearest the boundary.
  const auto& [unsafe_rho, unsafe_judgement] = last;
  const BoundFigure figure =
      unsafe_judgement ? binding_figure(*unsafe_judgement) : BoundFigure::verdict;
  const auto outside = [&](const std::optional<CandidateJudgement>& j) {
    return j ? figure_outside(figure, *j) : kFailedOutside;
  };
  std::optional<CrossingSample> prior;
  if (before_last)
    prior = CrossingSample{before_last->first, outside(before_last->second)};
  bool too_little = false;
  auto narrowed = narrow_crossing(
      {{unsafe_rho, outside(unsafe_judgement)}, {safe->design.rho, outside(safe->judgement)}},
      prior, options.safe_rho_ratio, [&](double rho) -> Result<double> {
        auto d = search.at(rho, goal.design.blend);
        if (!d.ok())
          return kFailedOutside;  // a design that fails counts as unsafe
        const double v = outside(d->judgement);
        if (d->judgement.safe) {
          safe = std::move(d.value());
          return v;
        }
        why = d->judgement.binding;
        if (gains_too_little_unsafe(*d)) {
          too_little = true;
          return make_error("best safe design", why);
        }
        return v;
      });
  if (too_little)
    return std::nullopt;
  if (!narrowed.ok())  // the safe design in hand stands; the bracket did not close
    why += "; " + narrowed.error().message;
  if (!gains_enough(*safe))
    return std::nullopt;
  return safe;
}

// Each tracked pole moved to the nearest unused non-rigid pole of `sys` in its half plane, when
// that lies within kSnapWindow of it: the rank-one tracking drifts by roundoff over closures, it
// does not jump (a pole with nothing that near keeps its tracked value, and the next design's own
// check names it).
constexpr double kSnapWindow = 0.05;  // relative to |p|
Status snap_to_poles(const lti::StateSpace& sys, double rigid_max_rad_s, std::vector<cd>& targets,
                     std::vector<cd>& others) {
  auto poles = eigenvalues_of(sys.A);
  if (!poles.ok())
    return poles.error();
  std::vector<bool> used(static_cast<size_t>(poles->size()), false);
  for (std::vector<cd>* list : {&targets, &others}) {
    for (cd& p : *list) {
      Eigen::Index best = -1;
      for (Eigen::Index k = 0; k < poles->size(); ++k) {
        const cd q = (*poles)(k);
        if (used[size_t(k)] || (q.imag() > 0.0) != (p.imag() > 0.0) ||
            std::abs(q) < rigid_max_rad_s)
          continue;
        if (best < 0 || std::abs(q - p) < std::abs((*poles)(best)-p))
          best = k;
      }
      if (best >= 0 && std::abs((*poles)(best)-p) <= kSnapWindow * std::abs(p)) {
        used[size_t(best)] = true;
        p = (*poles)(best);
      }
    }
  }
  return {};
}

// One pass over the targets in order, each designed (for goal + its margin) on the closed loop
// of the ones before; appends its stage times.
Result<Sweep> design_sweep(const SweepProblem& problem, const std::vector<double>& margins,
                           const SynthesisOptions& options, const std::string& label,
                           std::vector<StageTime>& times) {
  const lti::StateSpace& model = problem.model;
  const std::vector<TargetMode>& targets = problem.targets;
  lti::StateSpace current = model;  // nested closed loop, all inputs
  Sweep out;
  std::vector<cd>& tracked = out.tracked;
  for (const TargetMode& t : targets)
    tracked.push_back(t.pole);
  std::vector<cd> others_now = problem.others;
  std::vector<bool> left_out(targets.size(), false);
  out.G = Eigen::MatrixXd::Zero(model.B.cols(), model.C.rows());
  for (size_t i = 0; i < targets.size(); ++i) {
    const auto t0 = Clock::now();
    // A target left out took its time too (a search that ends empty is often the longest).
    const auto leave_out = [&](std::string reason) {
      const ValidationOptions& vo = options.validation;
      if (!problem.guarded[i] &&
          damping_of(tracked[i]) + kDampingRoundoff <
              spill_over_least_damping(damping_of(targets[i].pole), vo.spillover_retained,
                                       vo.damping_floor))
        out.spared_below_rule.push_back(i);
      out.left_out.push_back({targets[i], std::move(reason)});
      left_out[i] = true;
      times.push_back(
          {"design mode " + significant(targets[i].frequency_hz, 3) + " Hz (left out)" + label,
           seconds_since(t0)});
    };
    SynthesisOptions mode_options = options;
    mode_options.damping_margin = margins[i];
    const TargetSearch search(problem, current, out.G, tracked, others_now, i, mode_options,
                              left_out);
    auto goal = search.at(options.rho);
    if (!goal.ok()) {
      if (!problem.judge)
        return goal.error();
      leave_out(goal.error().message);
      continue;
    }
    ModeGain mg;
    mg.target = targets[i];
    bool searched = false;  // the search chose it, not a goal design judged safe as it is
    std::string why;
    if (problem.judge) {
      const BlendRule family = goal->design.blend;
      searched = !goal->judgement.safe;
      auto safe = best_safe_design(search, std::move(goal.value()), tracked[i], options, why);
      if (!safe && options.blend_rule == BlendRule::automatic) {
        // Nothing safe on the goal design's blend family: the other family searched the same way
        // (the fit and the modal filter leak different modes and noise into the surfaces).
        auto other = search.at(options.rho,
                               family == BlendRule::fit ? BlendRule::modal_filter : BlendRule::fit);
        if (other.ok()) {
          searched = !other->judgement.safe;
          std::string other_why;
          safe = best_safe_design(search, std::move(other.value()), tracked[i], options, other_why);
          why = safe ? other_why : why + "; on the other blend family: " + other_why;
        } else {
          why += "; on the other blend family: " + other.error().message;
        }
      }
      if (!safe) {
        leave_out("no damping gain inside the envelope: " + why);
        continue;
      }
      mg.design = std::move(safe->design);
    } else {
      mg.design = std::move(goal->design);
    }
    if (searched) {
      mg.status = GoalStatus::best_safe;
      mg.binding = why;
      mg.design.rho_automatic = true;
    } else {
      mg.status = mg.design.goal_met ? GoalStatus::met : GoalStatus::best_safe;
      mg.binding = mg.design.shortfall;
    }
    mg.K = Eigen::VectorXd::Zero(model.B.cols());
    for (size_t j = 0; j < problem.inputs.size(); ++j)
      mg.K(problem.inputs[j]) = mg.design.K(static_cast<Eigen::Index>(j));
    mg.L = mg.design.L;
    // The search's track list: the other targets, then the other modes.
    size_t k = 0;
    for (size_t j = 0; j < tracked.size(); ++j)
      tracked[j] = j == i ? mg.design.pole_closed : mg.design.tracked_closed[k++];
    for (cd& p : others_now)
      p = mg.design.tracked_closed[k++];
    auto next = close_loop(current, mg.K * mg.L);
    if (!next.ok())
      return next.error();
    current = std::move(next.value());
    // The rank-one tracking is accurate to a fraction of the gap to the neighbours; anchoring on
    // the closed loop's poles keeps the next closure's tracking from drifting (after the last
    // closure there is none: its tracking is what the judge judged).
    if (i + 1 < targets.size()) {
      if (auto s = snap_to_poles(current, options.rigid_max_rad_s, tracked, others_now); !s.ok())
        return s.error();
    }
    out.G += mg.K * mg.L;
    out.modes.push_back(std::move(mg));
    times.push_back({"design mode " + significant(targets[i].frequency_hz, 3) + " Hz" + label,
                     seconds_since(t0)});
  }
  return out;
}

// The disturbance columns are never driven, so their scale is free: at unit ||Dw_j|| the blend's
// row normalisation and rank decisions do not depend on the disturbances' units.
lti::Disturbances unit_columns(lti::Disturbances w) {
  for (Eigen::Index j = 0; j < w.count(); ++j) {
    const double s = w.Dw.col(j).norm();
    if (s > 0.0) {
      w.Dw.col(j) /= s;
      w.Bw.col(j) /= s;
    }
  }
  return w;
}

// What the blends keep out besides D: the disturbances at unit columns, and an orthonormal basis
// of the rigid-body output directions as never-driven inputs (zero Bw). Every extra input is
// named when any is.
lti::Disturbances kept_out(const lti::Disturbances& disturbances, const Eigen::MatrixXd& rigid,
                           Eigen::Index states) {
  lti::Disturbances w = unit_columns(disturbances);
  if (rigid.cols() == 0)
    return w;
  const Eigen::MatrixXd basis = lti::rigid_output_basis(rigid);
  const Eigen::Index q = w.count();
  std::vector<std::string> names;
  for (Eigen::Index k = 0; k < q; ++k)
    names.push_back(lti::disturbance_name(w, k));
  for (Eigen::Index k = 0; k < basis.cols(); ++k)
    names.push_back("rigid output " + std::to_string(k + 1));
  w.Bw.conservativeResize(states, q + basis.cols());
  w.Bw.rightCols(basis.cols()).setZero();
  w.Dw.conservativeResize(rigid.rows(), q + basis.cols());
  w.Dw.rightCols(basis.cols()) = basis;
  w.names = std::move(names);
  return w;
}

// The design model carries the disturbances (and rigid-body output directions) as further
// inputs, which it never drives: the blends' L D = 0 over all inputs then holds for them as well.
// Their rows of G stay zero.
void drop_kept_out_rows(GainSet& gains, Eigen::Index inputs) {
  gains.G = gains.G.topRows(inputs).eval();
  for (ModeGain& mode : gains.modes)
    mode.K = mode.K.head(inputs).eval();
}

}  // namespace

Result<std::vector<Eigen::Index>> synthesis_inputs(const lti::StateSpace& sys,
                                                   const SynthesisOptions& options) {
  std::vector<Eigen::Index> used;
  for (Eigen::Index i = 0; i < sys.B.cols(); ++i) {
    const bool named = static_cast<Eigen::Index>(sys.input_names.size()) == sys.B.cols();
    if (named && !options.excluded_input_prefix.empty() &&
        sys.input_names[static_cast<size_t>(i)].rfind(options.excluded_input_prefix, 0) == 0) {
      continue;
    }
    used.push_back(i);
  }
  if (used.empty()) {
    return make_error("synthesis", "no input left after excluding names starting with '" +
                                       options.excluded_input_prefix + "'");
  }
  return used;
}

std::vector<cd> structural_poles(const Eigen::VectorXcd& poles, const SynthesisOptions& options) {
  std::vector<cd> out;
  for (cd p : poles) {
    if (p.imag() > 0.0 && std::abs(p) >= options.rigid_max_rad_s &&
        std::abs(p) / (2.0 * std::numbers::pi) <= options.structural_max_hz)
      out.push_back(p);
  }
  return out;
}

namespace {

// The targets of `sys` among its non-rigid modes' couplings (the sensor rows scaled by sys's own
// [C, D]).
Result<std::vector<TargetMode>> targets_of(const lti::StateSpace& sys, const ModalCouplings& modes,
                                           const SynthesisOptions& options) {
  // Modal peak: the mode's resonant contribution to the sensor response from the synthesis
  // inputs, ||Cn x|| ||y Bu|| / |Re lambda|, with the sensor rows of [C, D] normalised (unit-free,
  // as in the blend) and x y scale-free. A mode the sensors barely see or the surfaces barely
  // excite is not an aeroservoelastic problem, however lightly damped.
  Eigen::VectorXd row_scale(sys.C.rows());
  for (Eigen::Index i = 0; i < sys.C.rows(); ++i) {
    const double r = std::sqrt(sys.C.row(i).squaredNorm() + sys.D.row(i).squaredNorm());
    row_scale(i) = r > 0.0 ? 1.0 / r : 0.0;
  }
  struct Candidate {
    cd pole;
    double f, zeta, peak;
  };
  std::vector<Candidate> structural;
  for (Eigen::Index i = 0; i < modes.poles.size(); ++i) {
    const cd p = modes.poles(i);
    if (p.imag() <= 0.0 || std::abs(p) < options.rigid_max_rad_s)
      continue;
    const double f = std::abs(p) / (2.0 * std::numbers::pi);
    if (f > options.structural_max_hz)
      continue;
    const double residue =
        (row_scale.asDiagonal() * modes.Cx.col(i)).norm() * modes.yB.row(i).norm();
    const double decay = std::max(std::abs(p.real()), 1e-12 * std::abs(p));
    structural.push_back({p, f, damping_of(p), residue / decay});
  }
  std::vector<TargetMode> out;
  const TargetSelection& t = options.targets;
  if (t.frequencies_hz.empty()) {
    std::vector<const Candidate*> light;
    double largest = 0.0;
    for (const Candidate& c : structural) {
      if (c.f >= t.band_min_hz && c.f <= t.band_max_hz && c.zeta < t.damping_threshold) {
        light.push_back(&c);
        largest = std::max(largest, c.peak);
      }
    }
    for (const Candidate* c : light) {
      const double relative = largest > 0.0 ? c->peak / largest : 0.0;
      // An unstable (flutter) mode is always a target.
      if (c->pole.real() >= 0.0 || relative >= t.min_relative_peak)
        out.push_back({c->pole, c->f, c->zeta, 0.0, relative});
    }
    if (out.empty()) {
      return make_error("target selection", "no lightly damped structural mode (zeta < " +
                                                significant(t.damping_threshold) +
                                                ") in the band " + significant(t.band_min_hz) +
                                                "-" + significant(t.band_max_hz) + " Hz");
    }
  } else {
    // An explicit frequency names a mode: the nearest structural one, however damped (an
    // operator asks for 8.0 Hz because of that mode, not because of its damping).
    for (double want : t.frequencies_hz) {
      const Candidate* best = nullptr;
      for (const Candidate& c : structural) {
        if (!best || std::abs(c.f - want) < std::abs(best->f - want))
          best = &c;
      }
      if (!best || std::abs(best->f - want) > t.explicit_match_tolerance * want) {
        return make_error("target selection",
                          "no structural mode within " +
                              significant(100.0 * t.explicit_match_tolerance) + " % of " +
                              significant(want) + " Hz" +
                              (best ? " (nearest " + significant(best->f) + " Hz)" : ""));
      }
      for (const TargetMode& m : out) {
        if (m.pole == best->pole) {
          return make_error("target selection",
                            "requested frequencies " + significant(m.requested_hz) + " and " +
                                significant(want) + " Hz pick the same mode at " +
                                significant(best->f) + " Hz");
        }
      }
      out.push_back({best->pole, best->f, best->zeta, want, best->peak});
    }
  }
  // Unstable (flutter) targets first, then increasing frequency.
  std::stable_sort(out.begin(), out.end(), [](const TargetMode& a, const TargetMode& b) {
    const bool ua = a.pole.real() >= 0.0, ub = b.pole.real() >= 0.0;
    if (ua != ub)
      return ua;
    return a.frequency_hz < b.frequency_hz;
  });
  return out;
}

}  // namespace

Result<std::vector<TargetMode>> select_targets(const lti::StateSpace& sys,
                                               const SynthesisOptions& options) {
  auto basis = compute_eigenbasis(sys.A);
  if (!basis.ok())
    return make_error("target selection", basis.error().message);
  auto used = synthesis_inputs(sys, options);
  if (!used.ok())
    return used.error();
  Eigen::MatrixXcd Bu(sys.B.rows(), static_cast<Eigen::Index>(used->size()));
  for (size_t j = 0; j < used->size(); ++j)
    Bu.col(static_cast<Eigen::Index>(j)) = sys.B.col((*used)[j]).cast<cd>();
  return targets_of(sys, {basis->lambda, sys.C.cast<cd>() * basis->X, basis->Y * Bu}, options);
}

const char* goal_status_name(GoalStatus s) {
  switch (s) {
    case GoalStatus::met:
      return "goal met";
    case GoalStatus::best_safe:
      return "best safe";
    case GoalStatus::left_out:
      return "left out";
  }
  return "?";
}

namespace {

// What every design on `sys` starts from: the design model (disturbances and rigid-body output
// directions as never-driven inputs, in the canonical basis unless state_basis is model), its
// rigid-body split, the synthesis inputs and the targets.
struct Prepared {
  lti::StateSpace design_sys;
  std::optional<CanonicalModel> canonical;
  RigidBodySplit split;
  std::vector<Eigen::Index> inputs;
  std::vector<TargetMode> targets;
  std::vector<StageTime> times;
  const lti::StateSpace& model() const { return canonical ? canonical->sys : design_sys; }
};

Result<Prepared> prepare(const lti::StateSpace& sys, const SynthesisOptions& options,
                         const lti::Disturbances& disturbances,
                         const Eigen::MatrixXd& rigid_outputs) {
  platform::ensure_blas_threads();
  if (auto s = check_model_shapes(sys, "synthesis model"); !s.ok())
    return s.error();
  // The searches' loops end only for these (options_from_json checks them for files; a library
  // caller builds the options itself).
  if (!(options.rho_min > 0.0 && options.rho_max >= options.rho_min &&
        options.rho_ratio_tolerance > 1.0 && options.safe_rho_ratio > 1.0)) {
    return make_error("synthesis options",
                      "need 0 < rho_min <= rho_max, rho_ratio_tolerance > 1, safe_rho_ratio > 1");
  }
  if (sys.is_discrete()) {
    return make_error("synthesis model", "model is discrete (Ts = " + significant(sys.Ts) +
                                             " s); convert with d2c first");
  }
  if (!disturbances.empty()) {
    if (auto s = lti::validate(disturbances, sys, "synthesis disturbances"); !s.ok())
      return s.error();
  }
  if (rigid_outputs.cols() > 0) {
    if (auto s = lti::validate_rigid_outputs(rigid_outputs, sys, "synthesis rigid outputs");
        !s.ok())
      return s.error();
  }
  Prepared p;
  p.design_sys =
      disturbances.empty() && rigid_outputs.cols() == 0
          ? sys
          : lti::with_disturbance_inputs(sys, kept_out(disturbances, rigid_outputs, sys.states()));
  auto t0 = Clock::now();
  auto used = synthesis_inputs(sys, options);
  if (!used.ok())
    return used.error();
  p.inputs = used.value();
  // In a canonical basis the design no longer depends on the model's state coordinates; G is
  // over the model's inputs and outputs, which a state transformation leaves alone.
  if (options.state_basis != StateBasis::model) {
    auto c = canonical_basis(p.design_sys, p.inputs, options.rigid_max_rad_s,
                             options.rank_tolerance, options.state_basis);
    if (!c.ok())
      return c.error();
    p.canonical.emplace(std::move(c).value());
    p.split = p.canonical->split;
    p.times.push_back({"canonical basis", seconds_since(t0)});
    t0 = Clock::now();
  } else {
    auto split = split_rigid_body(sys.A, options.rigid_max_rad_s);
    if (!split.ok())
      return split.error();
    p.split = std::move(split).value();
  }
  // The canonical basis was built from the modes' couplings: the targets come from them (poles
  // and residues do not depend on the basis), else from an eigenbasis of the model.
  Result<std::vector<TargetMode>> targets =
      p.canonical ? targets_of(sys, p.canonical->modes, options) : select_targets(sys, options);
  if (!targets.ok())
    return targets.error();
  p.targets = std::move(targets).value();
  p.times.push_back({"modal analysis + targets", seconds_since(t0)});
  return p;
}

SweepProblem sweep_problem(const Prepared& pre, const lti::StateSpace& sys,
                           const SynthesisOptions& options, const CandidateJudge& judge) {
  return {pre.model(),
          pre.split,
          pre.inputs,
          pre.targets,
          other_structural_poles(pre.split.nonrigid_poles, pre.targets, options),
          sys.inputs(),
          judge,
          std::vector<bool>(pre.targets.size(), false)};
}

}  // namespace

Result<GainSet> synthesize(const lti::StateSpace& sys, const SynthesisOptions& options,
                           const lti::Disturbances& disturbances,
                           const Eigen::MatrixXd& rigid_outputs, const CandidateJudge& judge) {
  auto prepared = prepare(sys, options, disturbances, rigid_outputs);
  if (!prepared.ok())
    return prepared.error();
  const Prepared& pre = prepared.value();
  GainSet out;
  out.input_names = sys.input_names;
  out.output_names = sys.output_names;
  out.synthesis_inputs = pre.inputs;
  out.times = pre.times;

  // Sweeps: a target that a later closure pulls below the goal is designed again with its own
  // nesting margin raised by its shortfall plus damping_margin, margin_i += (target_damping -
  // zeta_i) + damping_margin (the damping_margin guess corrected per mode by the measured pull).
  SweepProblem problem = sweep_problem(pre, sys, options, judge);
  std::vector<double> margins(pre.targets.size(), options.damping_margin);
  for (int sweep = 1;; ++sweep) {
    // A fixed rho does not depend on the margin: another sweep would repeat this one.
    const bool last = options.rho || sweep >= options.max_nesting_sweeps;
    const std::string label = sweep > 1 ? " (sweep " + std::to_string(sweep) + ")" : "";
    auto done = design_sweep(problem, margins, options, label, out.times);
    // The pass's set lies outside the envelope for a target it left out: the pass again with that
    // target judged from the first design on. Each repeat guards one more target at least.
    for (int repeat = 1; done.ok() && !done->spared_below_rule.empty(); ++repeat) {
      for (size_t i : done->spared_below_rule)
        problem.guarded[i] = true;
      done = design_sweep(problem, margins, options,
                          label + " (guarded " + std::to_string(repeat) + ")", out.times);
    }
    if (!done.ok()) {
      if (sweep == 1)
        return done.error();
      // The previous sweep's gains are complete; the targets it left below the goal fail
      // validation (which says by how much), so they are kept with the reason instead of lost.
      out.notes.push_back("re-sweep " + std::to_string(sweep) + " failed, G is sweep " +
                          std::to_string(sweep - 1) + "'s: " + done.error().message);
      break;
    }
    out.G = std::move(done->G);
    out.modes = std::move(done->modes);
    out.left_out = std::move(done->left_out);
    if (last)
      break;
    // Only a target that met its goal and was pulled below it by later closures is redesigned
    // with a larger margin; one held back by the envelope or the gain bound would gain nothing.
    bool short_of_goal = false;
    for (size_t i = 0; i < margins.size(); ++i) {
      const double zeta = damping_of(done->tracked[i]);
      const auto designed =
          std::find_if(out.modes.begin(), out.modes.end(),
                       [&](const ModeGain& m) { return m.target.pole == pre.targets[i].pole; });
      if (designed != out.modes.end() && designed->status == GoalStatus::met &&
          zeta < options.target_damping) {
        short_of_goal = true;
        margins[i] += options.target_damping + options.damping_margin - zeta;
      }
    }
    if (!short_of_goal)
      break;
  }
  drop_kept_out_rows(out, sys.inputs());
  return out;
}

Result<std::vector<TargetFront>> tradeoff_fronts(const lti::StateSpace& sys,
                                                 const SynthesisOptions& options,
                                                 const lti::Disturbances& disturbances,
                                                 const Eigen::MatrixXd& rigid_outputs,
                                                 const CandidateJudge& judge, int points) {
  auto prepared = prepare(sys, options, disturbances, rigid_outputs);
  if (!prepared.ok())
    return prepared.error();
  const Prepared& pre = prepared.value();
  const lti::StateSpace& model = pre.model();
  const SweepProblem problem = sweep_problem(pre, sys, options, judge);
  std::vector<cd> open;
  for (const TargetMode& t : pre.targets)
    open.push_back(t.pole);
  const Eigen::MatrixXd none = Eigen::MatrixXd::Zero(model.B.cols(), model.C.rows());
  const std::vector<bool> kept(pre.targets.size(), false);  // each front on the open loop
  std::vector<TargetFront> out;
  for (size_t i = 0; i < pre.targets.size(); ++i) {
    TargetFront front{pre.targets[i], {}};
    const TargetSearch search(problem, model, none, open, problem.others, i, options, kept);
    // In half decades from a decade more gain than the goal needs (or the gain bound) until the
    // target gains less than min_damping_gain.
    auto goal = search.at(std::nullopt);
    const double rho0 = goal.ok() ? goal->design.rho : options.rho_initial;
    for (int k = 0; k < points; ++k) {
      const double rho =
          std::clamp(rho0 * std::pow(10.0, -1.0 + 0.5 * k), options.rho_min, options.rho_max);
      auto d = search.at(rho);
      if (!d.ok())
        continue;
      const double zeta = damping_of(d->design.pole_closed);
      front.points.push_back({d->design.rho, zeta, d->design.K.norm(), d->judgement});
      if (zeta < pre.targets[i].damping + options.min_damping_gain || rho >= options.rho_max)
        break;
    }
    out.push_back(std::move(front));
  }
  return out;
}

}  // namespace midaas::synthesis
