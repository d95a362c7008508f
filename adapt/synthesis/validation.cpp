#include "adapt/synthesis/validation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "adapt/synthesis/closed_loop.hpp"
#include "adapt/synthesis/eigenbasis.hpp"
#include "adapt/synthesis/mode_design.hpp"
#include "adapt/synthesis/pole_tracking.hpp"

namespace midaas::synthesis {
namespace {

using cd = std::complex<double>;

std::string fmt(double v, int precision = 4) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

std::string hz(cd p) {
  return fmt(std::abs(p) / (2.0 * std::numbers::pi), 4) + " Hz";
}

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
      "||G " + symbol + "|| = " + fmt(direct, 3) + " (relative " + fmt(rel, 3) + ", tolerance " +
          fmt(tolerance, 3) + ")");
}

// Closed-loop poles against the open loop's: each open-loop rigid pole takes its nearest unused
// closed-loop pole (the largest relative move of those); the others are the non-rigid ones.
struct PoleComparison {
  double rigid_max_relative_change = 0.0;
  double nonrigid_abscissa = -std::numeric_limits<double>::infinity();
  Eigen::Index nonrigid = 0;
};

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
    out.nonrigid_abscissa = std::max(out.nonrigid_abscissa, closed(j).real());
    ++out.nonrigid;
  }
  return out;
}

// G over `other`'s inputs, its rows matched by name (neither side named: the same count, in
// order). Names must be unique and name every row.
Result<Eigen::MatrixXd> over_inputs_of(const lti::StateSpace& other, const GainSet& gains,
                                       const std::string& label) {
  const auto& mine = gains.input_names;
  const auto& theirs = other.input_names;
  const std::string where = "stability check on " + label;
  if (mine.empty() && theirs.empty()) {
    if (gains.G.rows() != other.inputs()) {
      return make_error(where, "G has " + std::to_string(gains.G.rows()) + " rows, the model " +
                                   std::to_string(other.inputs()) + " inputs");
    }
    return gains.G;
  }
  if (mine.empty() || theirs.empty() || static_cast<Eigen::Index>(mine.size()) != gains.G.rows()) {
    return make_error(where, "inputs cannot be matched by name (the gain set names " +
                                 std::to_string(mine.size()) + " of its " +
                                 std::to_string(gains.G.rows()) + " inputs, the model " +
                                 std::to_string(theirs.size()) + ")");
  }
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(other.inputs(), gains.G.cols());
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
    G.row(static_cast<Eigen::Index>(j)) = gains.G.row(static_cast<Eigen::Index>(k));
  }
  return G;
}

}  // namespace

std::string Verdict::failures() const {
  std::ostringstream s;
  for (const Check& c : checks) {
    if (!c.passed)
      s << c.name << ": " << c.detail << "\n";
  }
  return s.str();
}

Verdict validate(const lti::StateSpace& sys, const GainSet& gains, const SynthesisOptions& options,
                 const lti::Disturbances& disturbances, const Eigen::MatrixXd& rigid_outputs) {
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
  v.gain_norm = gains.G.jacobiSvd().singularValues()(0);
  add(v, "gain norm", v.gain_norm <= vo.max_gain_norm, v.gain_norm, vo.max_gain_norm,
      "||G||_2 = " + fmt(v.gain_norm) + " (bound " + fmt(vo.max_gain_norm) + ")");
  if (!disturbances.empty()) {
    if (auto s = lti::validate(disturbances, sys, "disturbances"); !s.ok()) {
      add(v, "disturbance feed-through", false, 0, 0, s.error().message);
      return v;
    }
    // A disturbance that reaches the blended signals directly commands the surfaces in proportion
    // to it (turbulence: the whole gust spectrum, no dynamics in between).
    add_kept_out(v, "disturbance feed-through", "Dw", gains.G, disturbances.Dw,
                 vo.disturbance_feedthrough_tolerance);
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
  auto cl = close_loop(sys, gains.G);
  if (!cl.ok()) {
    add(v, "closed loop", false, 0, 0, cl.error().message);
    return v;
  }
  auto open_poles = eigenvalues_of(sys.A);
  auto closed_poles = eigenvalues_of(cl->A);
  if (!open_poles.ok() || !closed_poles.ok()) {
    add(v, "closed loop", false, 0, 0,
        (open_poles.ok() ? closed_poles : open_poles).error().message);
    return v;
  }
  const Eigen::VectorXcd& open = open_poles.value();
  const Eigen::VectorXcd& closed = closed_poles.value();

  const PoleComparison poles = compare_poles(open, closed, options);
  v.rigid_max_relative_change = poles.rigid_max_relative_change;
  add(v, "rigid-body poles", v.rigid_max_relative_change <= vo.rigid_pole_tolerance,
      v.rigid_max_relative_change, vo.rigid_pole_tolerance,
      "max relative change " + fmt(v.rigid_max_relative_change, 3) + " (tolerance " +
          fmt(vo.rigid_pole_tolerance, 3) + ")");

  // Stability with margin over the non-rigid poles (MIDAAS leaves rigid poles where they are).
  v.closed_loop_abscissa = poles.nonrigid_abscissa;
  add(v, "closed-loop stability", v.closed_loop_abscissa <= -vo.stability_margin,
      v.closed_loop_abscissa, -vo.stability_margin,
      "largest real part of the non-rigid closed-loop poles " + fmt(v.closed_loop_abscissa) +
          " (must be <= " + fmt(-vo.stability_margin) + ")");

  // Structural modes followed through the homotopy G -> kappa G.
  std::vector<cd> start;
  for (Eigen::Index i = 0; i < open.size(); ++i) {
    const cd p = open(i);
    if (p.imag() <= 0.0 || std::abs(p) < options.rigid_max_rad_s)
      continue;
    if (std::abs(p) / (2.0 * std::numbers::pi) > options.structural_max_hz)
      continue;
    start.push_back(p);
  }
  auto moved = track_poles_dense(sys, gains.G, start, vo.homotopy_steps);
  if (!moved.ok()) {
    add(v, "pole tracking", false, 0, 0, moved.error().message);
    return v;
  }
  for (size_t i = 0; i < start.size(); ++i) {
    TrackedMode t{start[i], (*moved)[i], false};
    for (const ModeGain& m : gains.modes) {
      if (std::abs(m.target.pole - start[i]) <= 1e-6 * std::abs(start[i]))
        t.target = true;
    }
    v.structural.push_back(t);
  }
  for (const ModeGain& m : gains.modes) {
    const TrackedMode* t = nullptr;
    for (const TrackedMode& s : v.structural) {
      if (std::abs(m.target.pole - s.open) <= 1e-6 * std::abs(s.open))
        t = &s;
    }
    if (!t) {
      add(v, "target damping " + hz(m.target.pole), false, 0, options.target_damping,
          "target mode not found among the open-loop structural poles");
      continue;
    }
    const double z = damping_of(t->closed);
    add(v, "target damping " + hz(m.target.pole), z >= options.target_damping, z,
        options.target_damping,
        "zeta " + fmt(damping_of(t->open), 3) + " -> " + fmt(z, 4) + " (goal " +
            fmt(options.target_damping, 3) + ")");
  }
  double worst_drop = -std::numeric_limits<double>::infinity();
  std::string worst;
  for (const TrackedMode& s : v.structural) {
    if (s.target)
      continue;
    const double drop = damping_of(s.open) - damping_of(s.closed);
    if (drop > worst_drop) {
      worst_drop = drop;
      worst = hz(s.open) + ": zeta " + fmt(damping_of(s.open), 5) + " -> " +
              fmt(damping_of(s.closed), 5);
    }
  }
  if (worst.empty())
    worst = "no other structural mode";
  add(v, "spill-over", worst_drop <= vo.spillover_tolerance, worst_drop, vo.spillover_tolerance,
      "largest damping loss of another structural mode " + fmt(worst_drop, 3) + " (" + worst + ")");

  // Loop margins at each synthesis input, one loop broken at a time.
  const std::vector<double> w =
      log_grid(vo.margin_min_rad_s, vo.margin_max_rad_s, vo.margin_points);
  for (Eigen::Index k : gains.synthesis_inputs) {
    const std::string name = static_cast<Eigen::Index>(sys.input_names.size()) > k
                                 ? sys.input_names[size_t(k)]
                                 : "input " + std::to_string(k);
    auto m = input_loop_margins(sys, gains.G, k, w);
    if (!m.ok()) {
      add(v, "margins " + name, false, 0, 0, m.error().message);
      v.input_margins.push_back({});
      continue;
    }
    v.input_margins.push_back(m.value());
    add(v, "gain margin " + name, m->gain_margin_db >= vo.gain_margin_db, m->gain_margin_db,
        vo.gain_margin_db,
        "GM " + fmt(m->gain_margin_db) + " dB (need >= " + fmt(vo.gain_margin_db) + " dB)");
    add(v, "phase margin " + name, m->phase_margin_deg >= vo.phase_margin_deg, m->phase_margin_deg,
        vo.phase_margin_deg,
        "PM " + fmt(m->phase_margin_deg) + " deg (need >= " + fmt(vo.phase_margin_deg) + " deg)");
  }
  v.valid = true;
  for (const Check& c : v.checks)
    v.valid = v.valid && c.passed;
  return v;
}

Check stability_on(const lti::StateSpace& other, const GainSet& gains,
                   const SynthesisOptions& options, const std::string& label) {
  Check c;
  c.name = "closed-loop stability on " + label;
  c.limit = -options.validation.stability_margin;
  if (other.is_discrete()) {
    c.detail = label + " is discrete (Ts = " + fmt(other.Ts) + " s); convert it with d2c first";
    return c;
  }
  auto G = over_inputs_of(other, gains, label);
  if (!G.ok()) {
    c.detail = G.error().message;
    return c;
  }
  auto cl = close_loop(other, G.value());
  if (!cl.ok()) {
    c.detail = cl.error().message;
    return c;
  }
  auto open = eigenvalues_of(other.A);
  auto closed = eigenvalues_of(cl->A);
  if (!open.ok() || !closed.ok()) {
    c.detail = (open.ok() ? closed : open).error().message;
    return c;
  }
  const PoleComparison poles = compare_poles(open.value(), closed.value(), options);
  if (poles.nonrigid == 0) {
    c.detail = label + " has no pole outside the rigid-body radius: nothing to check";
    return c;
  }
  c.value = poles.nonrigid_abscissa;
  c.passed = c.value <= c.limit;
  c.detail = "largest real part of the non-rigid closed-loop poles " + fmt(c.value) +
             " (must be <= " + fmt(c.limit) + ")";
  return c;
}

void add_check(Verdict& verdict, Check check) {
  verdict.valid = verdict.valid && check.passed;
  verdict.checks.push_back(std::move(check));
}

}  // namespace midaas::synthesis
