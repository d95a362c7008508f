#include "adapt/envelope/validation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "adapt/envelope/spill_over.hpp"
#include "adapt/envelope/surface_activity.hpp"
#include "adapt/synthesis/design/mode_design.hpp"
#include "adapt/synthesis/model/closed_loop.hpp"
#include "adapt/synthesis/model/eigenbasis.hpp"
#include "adapt/synthesis/model/pole_tracking.hpp"
#include "adapt/synthesis/verdict/report_text.hpp"

namespace midaas::envelope {
namespace {

using namespace synthesis;

using cd = std::complex<double>;

void add(Verdict& v, std::string name, bool passed, double value, double limit,
         std::string detail) {
  v.checks.push_back({std::move(name), passed, value, limit, std::move(detail)});
}

// Output directions every blend keeps out (columns of M): what G still passes of them, relative
// to ||G|| ||M|| (Frobenius).
void add_kept_out(Verdict& v, const char* name, const std::string& symbol, const Eigen::MatrixXd& G,
                  const Eigen::MatrixXd& M, double tolerance) {
  const double direct = (G * M).norm();
  const double scale = G.norm() * M.norm();
  const double rel = scale > 0.0 ? direct / scale : 0.0;
  add(v, name, rel <= tolerance, rel, tolerance,
      "||G " + symbol + "|| = " + significant(direct, 3) + " (relative " + significant(rel, 3) +
          ", tolerance " + significant(tolerance, 3) + ")");
}

// The envelope on one model: the checks every set must pass (gain shape, finite, gain norm,
// rigid outputs kept out, rigid-body poles, stability, spill-over, surface activity, margins),
// named with `suffix`. With target poles: their damping as goals; judge_targets: the spill-over
// rule for every structural mode (a nominal model, whose modes are not the design's targets).
struct ModelJudgement {
  const lti::StateSpace& sys;
  const Eigen::MatrixXd& G;
  const std::vector<Eigen::Index>& inputs;  // loops whose margins are judged
  const lti::Disturbances& disturbances;
  const lti::ActivityModel& activity;
  double rigid_pole_tolerance;
  std::string suffix;
  bool judge_targets;
};

void judge_model(Verdict& v, const ModelJudgement& m, const std::vector<cd>& targets,
                 const SynthesisOptions& options) {
  const ValidationOptions& vo = options.validation;
  const lti::StateSpace& sys = m.sys;
  const std::string& on = m.suffix;
  auto cl = close_loop(sys, m.G);
  if (!cl.ok()) {
    add(v, "closed loop" + on, false, 0, 0, cl.error().message);
    return;
  }
  auto open_poles = eigenvalues_of(sys.A);
  auto closed_poles = eigenvalues_of(cl->A);
  if (!open_poles.ok() || !closed_poles.ok()) {
    add(v, "closed loop" + on, false, 0, 0,
        (open_poles.ok() ? closed_poles : open_poles).error().message);
    return;
  }
  const Eigen::VectorXcd& open = open_poles.value();
  const Eigen::VectorXcd& closed = closed_poles.value();

  const PoleComparison poles = compare_poles(open, closed, options);
  if (on.empty())
    v.rigid_max_relative_change = poles.rigid_max_relative_change;
  add(v, "rigid-body poles" + on, poles.rigid_max_relative_change <= m.rigid_pole_tolerance,
      poles.rigid_max_relative_change, m.rigid_pole_tolerance,
      "max relative change " + significant(poles.rigid_max_relative_change, 3) + " (tolerance " +
          significant(m.rigid_pole_tolerance, 3) + ")");
  if (poles.nonrigid == 0) {
    add(v, "closed-loop stability" + on, false, 0, -vo.stability_margin,
        "no pole outside the rigid-body radius: nothing to judge");
    return;
  }
  // Stability with margin over the non-rigid poles (MIDAAS leaves rigid poles where they are).
  if (on.empty())
    v.closed_loop_abscissa = poles.nonrigid_abscissa;
  add(v, "closed-loop stability" + on, poles.nonrigid_abscissa <= -vo.stability_margin,
      poles.nonrigid_abscissa, -vo.stability_margin,
      "largest real part of the non-rigid closed-loop poles " +
          significant(poles.nonrigid_abscissa) +
          " (must be <= " + significant(-vo.stability_margin) + ")");

  // Structural modes followed through the homotopy G -> kappa G.
  const std::vector<cd> start = structural_poles(open, options);
  auto moved = track_poles_dense(sys, m.G, start, vo.homotopy_steps);
  if (!moved.ok()) {
    add(v, "pole tracking" + on, false, 0, 0, moved.error().message);
    return;
  }
  std::vector<TrackedMode> structural;
  for (size_t i = 0; i < start.size(); ++i) {
    TrackedMode t{start[i], (*moved)[i], false};
    for (cd target : targets)
      t.target = t.target || std::abs(target - start[i]) <= 1e-6 * std::abs(start[i]);
    structural.push_back(t);
  }
  for (cd target : targets) {
    const TrackedMode* t = nullptr;
    for (const TrackedMode& s : structural) {
      if (std::abs(target - s.open) <= 1e-6 * std::abs(s.open))
        t = &s;
    }
    if (!t) {
      v.goals.push_back({"target damping " + hz_of(target), false, 0, options.target_damping,
                         "target mode not found among the open-loop structural poles"});
      continue;
    }
    const double z = damping_of(t->closed);
    v.goals.push_back({"target damping " + hz_of(target), z >= options.target_damping, z,
                       options.target_damping,
                       "zeta " + significant(damping_of(t->open), 3) + " -> " + significant(z, 4) +
                           " (goal " + significant(options.target_damping, 3) + ")"});
  }
  const SpillOver spill =
      spill_over(structural, {vo.spillover_retained, vo.damping_floor}, m.judge_targets);
  add(v, "spill-over" + on, spill.worst_margin >= 0.0, spill.judged ? spill.worst_margin : 0.0, 0.0,
      "worst mode " + spill.worst + ", margin " +
          significant(spill.judged ? spill.worst_margin : 0.0, 3) + " (keeps " +
          significant(100.0 * vo.spillover_retained, 3) + " % of its damping, floor " +
          significant(vo.damping_floor, 3) + ")");
  if (on.empty())
    v.structural = std::move(structural);

  if (m.activity.has_actuators()) {
    auto activity =
        SurfaceActivity::create(sys, m.disturbances, m.activity, options.rigid_max_rad_s);
    auto figures = activity ? activity->evaluate(m.G)
                            : Result<std::vector<SurfaceActivityFigure>>(activity.error());
    if (!figures) {
      add(v, "surface activity" + on, false, 0, vo.activity_authority_share,
          figures.error().message);
    } else {
      const ActivityMargin a = activity_share(*figures, vo.activity_sigmas);
      add(v, "surface activity" + on, a.worst_share <= vo.activity_authority_share, a.worst_share,
          vo.activity_authority_share,
          significant(vo.activity_sigmas, 2) + " sigma uses " +
              significant(100.0 * a.worst_share, 3) + " % of the " +
              (a.binding.empty() ? "surfaces'" : a.binding) + " authority (bound " +
              significant(100.0 * vo.activity_authority_share, 3) + " %)");
      if (on.empty())
        v.activity = std::move(*figures);
    }
  }

  // Loop margins at each synthesis input, one loop broken at a time.
  const std::vector<double> w =
      log_grid(vo.margin_min_rad_s, vo.margin_max_rad_s, vo.margin_points);
  for (Eigen::Index k : m.inputs) {
    const std::string name = input_label(sys, k);
    auto margins = input_loop_margins(sys, m.G, k, w);
    if (!margins.ok()) {
      add(v, "margins " + name + on, false, 0, 0, margins.error().message);
      if (on.empty())
        v.input_margins.push_back({});
      continue;
    }
    if (on.empty())
      v.input_margins.push_back(margins.value());
    add(v, "gain margin " + name + on, margins->gain_margin_db >= vo.gain_margin_db,
        margins->gain_margin_db, vo.gain_margin_db,
        "GM " + significant(margins->gain_margin_db) +
            " dB (need >= " + significant(vo.gain_margin_db) + " dB)");
    add(v, "phase margin " + name + on, margins->phase_margin_deg >= vo.phase_margin_deg,
        margins->phase_margin_deg, vo.phase_margin_deg,
        "PM " + significant(margins->phase_margin_deg) +
            " deg (need >= " + significant(vo.phase_margin_deg) + " deg)");
  }
}

bool all_passed(const Verdict& v) {
  return std::all_of(v.checks.begin(), v.checks.end(), [](const Check& c) { return c.passed; });
}

}  // namespace

std::string input_label(const lti::StateSpace& sys, Eigen::Index k) {
  return static_cast<Eigen::Index>(sys.input_names.size()) > k ? sys.input_names[size_t(k)]
                                                               : "input " + std::to_string(k);
}

PoleComparison compare_poles(const Eigen::VectorXcd& open, const Eigen::VectorXcd& closed,
                             const SynthesisOptions& options) {
  PoleComparison out;
  std::vector<bool> used(static_cast<size_t>(closed.size()), false);
  for (Eigen::Index i = 0; i < open.size(); ++i) {
    if (std::abs(open(i)) >= options.rigid_max_rad_s)
      continue;
    Eigen::Index best = -1;
    double best_d = std::numeric_limits<double>::infinity();
    for (Eigen::Index j = 0; j < closed.size(); ++j) {
      if (used[size_t(j)])
        continue;
      const double d = std::abs(closed(j) - open(i));
      if (d < best_d) {
        best_d = d;
        best = j;
      }
    }
    if (best >= 0)
      used[size_t(best)] = true;
    const double rel =
        best_d / std::max(std::abs(open(i)), options.validation.rigid_pole_floor_rad_s);
    out.rigid_max_relative_change = std::max(out.rigid_max_relative_change, rel);
  }
  for (Eigen::Index j = 0; j < closed.size(); ++j) {
    if (used[size_t(j)])
      continue;
    // A non-finite pole is no stable pole (std::max would drop a NaN).
    const double re = std::isfinite(closed(j).real()) ? closed(j).real()
                                                      : std::numeric_limits<double>::infinity();
    out.nonrigid_abscissa = std::max(out.nonrigid_abscissa, re);
    ++out.nonrigid;
  }
  return out;
}

Result<Eigen::MatrixXd> over_inputs_of(const lti::StateSpace& other,
                                       const std::vector<std::string>& mine,
                                       const Eigen::MatrixXd& G_mine, const std::string& label) {
  const auto& theirs = other.input_names;
  const std::string where = "envelope on " + label;
  if (mine.empty() && theirs.empty()) {
    if (G_mine.rows() != other.inputs()) {
      return make_error(where, "G has " + std::to_string(G_mine.rows()) + " rows, the model " +
                                   std::to_string(other.inputs()) + " inputs");
    }
    return G_mine;
  }
  if (mine.empty() || theirs.empty() || static_cast<Eigen::Index>(mine.size()) != G_mine.rows()) {
    return make_error(where, "inputs cannot be matched by name (the gain set names " +
                                 std::to_string(mine.size()) + " of its " +
                                 std::to_string(G_mine.rows()) + " inputs, the model " +
                                 std::to_string(theirs.size()) +
                                 "; give both models input_names, or the same input count)");
  }
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(other.inputs(), G_mine.cols());
  std::vector<bool> taken(theirs.size(), false);
  for (std::size_t k = 0; k < mine.size(); ++k) {
    const auto first = std::find(theirs.begin(), theirs.end(), mine[k]);
    if (first == theirs.end())
      return make_error(where, "the gain input '" + mine[k] + "' is not an input of the model");
    if (std::find(first + 1, theirs.end(), mine[k]) != theirs.end())
      return make_error(where, "the model names two inputs '" + mine[k] + "'");
    const auto j = static_cast<std::size_t>(first - theirs.begin());
    if (taken[j])
      return make_error(where, "the gain set names two inputs '" + mine[k] + "'");
    taken[j] = true;
    G.row(static_cast<Eigen::Index>(j)) = G_mine.row(static_cast<Eigen::Index>(k));
  }
  return G;
}

Verdict validate(const lti::StateSpace& sys, const GainSet& gains, const SynthesisOptions& options,
                 const lti::Disturbances& disturbances, const Eigen::MatrixXd& rigid_outputs,
                 const lti::ActivityModel& activity) {
  Verdict v;
  const ValidationOptions& vo = options.validation;
  const bool shape_ok = gains.G.rows() == sys.B.cols() && gains.G.cols() == sys.C.rows();
  add(v, "gain shape", shape_ok, 0, 0,
      "G is " + std::to_string(gains.G.rows()) + "x" + std::to_string(gains.G.cols()) +
          ", model needs " + std::to_string(sys.B.cols()) + "x" + std::to_string(sys.C.rows()));
  const bool finite = gains.G.allFinite();
  add(v, "finite entries", finite, 0, 0, finite ? "all finite" : "G has NaN or Inf entries");
  if (!shape_ok || !finite)
    return v;
  v.gain_norm = gain_norm_of(gains.G);
  add(v, "gain norm", v.gain_norm <= vo.max_gain_norm, v.gain_norm, vo.max_gain_norm,
      "||G||_2 = " + significant(v.gain_norm) + " (bound " + significant(vo.max_gain_norm) + ")");
  if (!disturbances.empty()) {
    if (auto s = lti::validate(disturbances, sys, "disturbances"); !s.ok()) {
      add(v, "disturbances", false, 0, 0, s.error().message);
      return v;
    }
  }
  if (rigid_outputs.cols() > 0) {
    if (auto s = lti::validate_rigid_outputs(rigid_outputs, sys, "rigid outputs"); !s.ok()) {
      add(v, "rigid-body outputs", false, 0, 0, s.error().message);
      return v;
    }
    // Rigid-body motion in the blended signals feeds back into the rigid body, whatever the
    // model says its rigid modes look like.
    add_kept_out(v, "rigid-body outputs", "Q", gains.G, lti::rigid_output_basis(rigid_outputs),
                 vo.rigid_outputs_tolerance);
  }
  std::vector<cd> targets;
  for (const ModeGain& m : gains.modes)
    targets.push_back(m.target.pole);
  judge_model(v,
              {sys, gains.G, gains.synthesis_inputs, disturbances, activity,
               vo.rigid_pole_tolerance, "", false},
              targets, options);
  v.valid = all_passed(v);
  return v;
}

void envelope_on(Verdict& verdict, const NominalModel& other, const GainSet& gains,
                 const SynthesisOptions& options) {
  const std::string on = " on " + other.label;
  auto reject = [&](const std::string& why) {
    add(verdict, "envelope" + on, false, 0, 0, why);
    verdict.valid = false;
  };
  if (other.sys.is_discrete()) {
    reject(other.label + " is discrete (Ts = " + significant(other.sys.Ts) +
           " s); convert it with d2c first");
    return;
  }
  auto G = over_inputs_of(other.sys, gains.input_names, gains.G, other.label);
  if (!G.ok())
    return reject(G.error().message);
  std::vector<Eigen::Index> inputs;
  for (Eigen::Index k = 0; k < G->rows(); ++k) {
    if (G->row(k).norm() > 0.0)
      inputs.push_back(k);
  }
  judge_model(verdict,
              {other.sys, *G, inputs, other.disturbances, other.activity,
               options.validation.nominal_rigid_pole_tolerance, on, true},
              {}, options);
  verdict.valid = all_passed(verdict);
}

}  // namespace midaas::envelope
