#include "adapt/synthesis/synthesize.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>

#include "adapt/synthesis/canonical_basis.hpp"
#include "adapt/synthesis/closed_loop.hpp"
#include "adapt/synthesis/eigenbasis.hpp"
#include "adapt/synthesis/rigid_body.hpp"

namespace midaas::synthesis {
namespace {

using cd = std::complex<double>;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string fmt(double v, int precision = 4) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

// One pass's gains: G = sum K_i L_i over the designed targets, and every target's pole after all
// closures.
struct Sweep {
  Eigen::MatrixXd G;
  std::vector<ModeGain> modes;
  std::vector<cd> tracked;
};

// One pass over the targets in order, each designed (for goal + its margin) on the closed loop
// of the ones before; appends its stage times. The tracked poles are the designed ones only if
// `final_poles` (a dense eigenvalue check).
Result<Sweep> design_sweep(const lti::StateSpace& model, const RigidBodySplit& split,
                           const std::vector<Eigen::Index>& inputs,
                           const std::vector<TargetMode>& targets,
                           const std::vector<double>& margins, const SynthesisOptions& options,
                           const std::string& label, bool final_poles,
                           std::vector<StageTime>& times) {
  lti::StateSpace current = model;  // nested closed loop, all inputs
  Sweep out;
  std::vector<cd>& tracked = out.tracked;
  for (const TargetMode& t : targets)
    tracked.push_back(t.pole);
  out.G = Eigen::MatrixXd::Zero(model.B.cols(), model.C.rows());
  for (size_t i = 0; i < targets.size(); ++i) {
    const auto t0 = Clock::now();
    std::vector<cd> later(tracked.begin() + static_cast<std::ptrdiff_t>(i) + 1, tracked.end());
    SynthesisOptions mode_options = options;
    mode_options.damping_margin = margins[i];
    auto design = design_mode(current, inputs, split, tracked[i], later, mode_options);
    if (!design.ok())
      return design.error();
    ModeGain mg;
    mg.target = targets[i];
    mg.design = design.value();
    mg.K = Eigen::VectorXd::Zero(model.B.cols());
    for (size_t j = 0; j < inputs.size(); ++j)
      mg.K(inputs[j]) = mg.design.K(static_cast<Eigen::Index>(j));
    mg.L = mg.design.L;
    tracked[i] = mg.design.pole_closed;
    for (size_t j = 0; j < later.size(); ++j)
      tracked[i + 1 + j] = mg.design.tracked_closed[j];
    auto next = close_loop(current, mg.K * mg.L);
    if (!next.ok())
      return next.error();
    current = std::move(next.value());
    out.G += mg.K * mg.L;
    out.modes.push_back(std::move(mg));
    times.push_back(
        {"design mode " + fmt(targets[i].frequency_hz, 3) + " Hz" + label, seconds_since(t0)});
  }
  // The designed targets after the later closures: the nearest closed-loop pole (they move by
  // a fraction of the gap to their neighbours; the validation tracks them exactly).
  if (final_poles && targets.size() > 1) {
    auto poles = eigenvalues_of(current.A);
    if (!poles.ok())
      return poles.error();
    for (size_t i = 0; i + 1 < targets.size(); ++i) {
      Eigen::Index k = 0;
      (poles.value().array() - tracked[i]).abs().minCoeff(&k);
      tracked[i] = poles.value()(k);
    }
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

Result<std::vector<TargetMode>> select_targets(const lti::StateSpace& sys,
                                               const SynthesisOptions& options) {
  auto basis = compute_eigenbasis(sys.A);
  if (!basis.ok())
    return make_error("target selection", basis.error().message);
  auto used = synthesis_inputs(sys, options);
  if (!used.ok())
    return used.error();
  // Modal peak: the mode's resonant contribution to the sensor response from the synthesis
  // inputs, ||Cn x|| ||y Bu|| / |Re lambda|, with the sensor rows of [C, D] normalised (unit-free,
  // as in the blend) and x y scale-free. A mode the sensors barely see or the surfaces barely
  // excite is not an aeroservoelastic problem, however lightly damped.
  Eigen::VectorXd row_scale(sys.C.rows());
  for (Eigen::Index i = 0; i < sys.C.rows(); ++i) {
    const double r = std::sqrt(sys.C.row(i).squaredNorm() + sys.D.row(i).squaredNorm());
    row_scale(i) = r > 0.0 ? 1.0 / r : 0.0;
  }
  const Eigen::MatrixXcd Cn = (row_scale.asDiagonal() * sys.C).cast<cd>();
  Eigen::MatrixXcd Bu(sys.B.rows(), static_cast<Eigen::Index>(used->size()));
  for (size_t j = 0; j < used->size(); ++j)
    Bu.col(static_cast<Eigen::Index>(j)) = sys.B.col((*used)[j]).cast<cd>();
  struct Candidate {
    cd pole;
    double f, zeta, peak;
  };
  std::vector<Candidate> structural;
  for (Eigen::Index i = 0; i < basis->lambda.size(); ++i) {
    const cd p = basis->lambda(i);
    if (p.imag() <= 0.0 || std::abs(p) < options.rigid_max_rad_s)
      continue;
    const double f = std::abs(p) / (2.0 * std::numbers::pi);
    if (f > options.structural_max_hz)
      continue;
    const double residue = (Cn * basis->X.col(i)).norm() * (basis->Y.row(i) * Bu).norm();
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
                                                fmt(t.damping_threshold) + ") in the band " +
                                                fmt(t.band_min_hz) + "-" + fmt(t.band_max_hz) +
                                                " Hz");
    }
  } else {
    for (double want : t.frequencies_hz) {
      const Candidate* best = nullptr;
      for (const Candidate& c : structural) {
        if (c.zeta >= t.damping_threshold)
          continue;
        if (!best || std::abs(c.f - want) < std::abs(best->f - want))
          best = &c;
      }
      if (!best) {
        return make_error("target selection", "no lightly damped structural mode (zeta < " +
                                                  fmt(t.damping_threshold) + ") near " + fmt(want) +
                                                  " Hz");
      }
      for (const TargetMode& m : out) {
        if (m.pole == best->pole) {
          return make_error("target selection",
                            "requested frequencies " + fmt(m.requested_hz) + " and " + fmt(want) +
                                " Hz pick the same mode at " + fmt(best->f) + " Hz");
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

Result<GainSet> synthesize(const lti::StateSpace& sys, const SynthesisOptions& options,
                           const lti::Disturbances& disturbances,
                           const Eigen::MatrixXd& rigid_outputs) {
  if (auto s = check_model_shapes(sys, "synthesis model"); !s.ok())
    return s.error();
  if (sys.is_discrete()) {
    return make_error("synthesis model",
                      "model is discrete (Ts = " + fmt(sys.Ts) + " s); convert with d2c first");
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
  const lti::StateSpace design_sys =
      disturbances.empty() && rigid_outputs.cols() == 0
          ? sys
          : lti::with_disturbance_inputs(sys, kept_out(disturbances, rigid_outputs, sys.states()));
  GainSet out;
  out.input_names = sys.input_names;
  out.output_names = sys.output_names;
  auto t0 = Clock::now();
  auto used = synthesis_inputs(sys, options);
  if (!used.ok())
    return used.error();
  out.synthesis_inputs = used.value();
  // In a canonical basis the design no longer depends on the model's state coordinates; G is
  // over the model's inputs and outputs, which a state transformation leaves alone.
  std::optional<CanonicalModel> canonical;  // none: design in the model's own coordinates
  if (options.state_basis != StateBasis::model) {
    auto c = canonical_basis(design_sys, out.synthesis_inputs, options.rigid_max_rad_s,
                             options.rank_tolerance, options.state_basis);
    if (!c.ok())
      return c.error();
    canonical.emplace(std::move(c).value());
    out.times.push_back({"canonical basis", seconds_since(t0)});
    t0 = Clock::now();
  }
  const lti::StateSpace& model = canonical ? canonical->sys : design_sys;
  auto split = canonical ? Result<RigidBodySplit>(canonical->split)
                         : split_rigid_body(sys.A, options.rigid_max_rad_s);
  if (!split.ok())
    return split.error();
  auto targets = select_targets(sys, options);  // poles do not depend on the basis
  if (!targets.ok())
    return targets.error();
  out.times.push_back({"modal analysis + targets", seconds_since(t0)});

  // Sweeps: a target that a later closure pulls below the goal is designed again with its own
  // nesting margin raised by its shortfall plus damping_margin, margin_i += (target_damping -
  // zeta_i) + damping_margin (the damping_margin guess corrected per mode by the measured pull).
  std::vector<double> margins(targets->size(), options.damping_margin);
  for (int sweep = 1;; ++sweep) {
    // A fixed rho does not depend on the margin: another sweep would repeat this one.
    const bool last = options.rho || sweep >= options.max_nesting_sweeps;
    const std::string label = sweep > 1 ? " (sweep " + std::to_string(sweep) + ")" : "";
    auto done = design_sweep(model, split.value(), out.synthesis_inputs, targets.value(), margins,
                             options, label, !last, out.times);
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
    if (last)
      break;
    bool short_of_goal = false;
    for (size_t i = 0; i < margins.size(); ++i) {
      const double zeta = damping_of(done->tracked[i]);
      if (zeta < options.target_damping) {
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

}  // namespace midaas::synthesis
