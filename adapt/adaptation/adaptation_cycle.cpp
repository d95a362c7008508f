#include "adapt/adaptation/adaptation_cycle.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "adapt/envelope/nominal_model_file.hpp"
#include "adapt/envelope/safe_design.hpp"
#include "adapt/lti/discretize.hpp"
#include "adapt/ssid/fit_report.hpp"
#include "adapt/ssid/identify.hpp"

namespace midaas::adaptation {

namespace {

using Clock = std::chrono::steady_clock;
constexpr Eigen::Index kRigidBodyStates = 6;

// Times the stages of one report.
class Stages {
 public:
  explicit Stages(CycleReport& r) : report_(r), t0_(Clock::now()), start_(t0_) {}
  void done(const char* stage) {
    const auto now = Clock::now();
    report_.stages.push_back({stage, std::chrono::duration<double>(now - t0_).count()});
    report_.seconds = std::chrono::duration<double>(now - start_).count();
    t0_ = now;
  }

 private:
  CycleReport& report_;
  Clock::time_point t0_, start_;
};

// The cycle ends here, for this reason; the loop keeps its gains.
CycleReport& stop(CycleReport& r, CycleOutcome outcome, std::string reason) {
  r.outcome = outcome;
  r.reason = std::move(reason);
  return r;
}

// The model with only the inputs in `keep` (columns of B and D, and their names).
lti::StateSpace with_inputs(const lti::StateSpace& sys, const std::vector<Eigen::Index>& keep) {
  lti::StateSpace s = sys;
  s.B.resize(sys.states(), static_cast<Eigen::Index>(keep.size()));
  s.D.resize(sys.outputs(), static_cast<Eigen::Index>(keep.size()));
  s.input_names.clear();
  for (std::size_t k = 0; k < keep.size(); ++k) {
    s.B.col(static_cast<Eigen::Index>(k)) = sys.B.col(keep[k]);
    s.D.col(static_cast<Eigen::Index>(k)) = sys.D.col(keep[k]);
    if (!sys.input_names.empty())
      s.input_names.push_back(sys.input_names[static_cast<std::size_t>(keep[k])]);
  }
  return s;
}

// Design on `model` and judge; fills the report's targets, and the set on adopt.
void design(CycleReport& r, Stages& stages, const IdentifiedModel& model,
            const DesignLibrary& library, const AdaptationConfig& config, PublishedSet& set) {
  for (Eigen::Index s : model.surfaces)
    r.surfaces_used.push_back(library.surface_names[static_cast<std::size_t>(s)]);
  lti::Disturbances w;
  if (!library.disturbances.empty()) {
    auto b = envelope::borrowed_disturbances("adaptation " + library.nominal.front().label,
                                             library.disturbances, model.model);
    if (!b.ok()) {
      stop(r, CycleOutcome::failed, b.error().message);
      return;
    }
    w = std::move(b).value();
  }
  // The identified model knows nothing of the sensors' noise: the blends take the library's,
  // so they do not amplify it into surface activity.
  synthesis::SynthesisOptions options = config.synthesis;
  if (options.blend_noise_rms.size() == 0)
    options.blend_noise_rms = library.nominal.front().activity.sensor_noise;
  // Its C is known to the fit's accuracy, not to roundoff; and its rigid-body poles are
  // estimates, held to the tolerance of a nominal model's.
  if (options.blend_fit_tolerance == 0.0)
    options.blend_fit_tolerance = config.identified_fit_tolerance;
  options.validation.rigid_pole_tolerance = std::max(
      options.validation.rigid_pole_tolerance, options.validation.nominal_rigid_pole_tolerance);
  auto d = envelope::design_inside_envelope(model.model, w, library.rigid_outputs,
                                            lti::ActivityModel{}, library.nominal, options);
  stages.done("synthesis");
  if (!d.ok()) {
    stop(r, CycleOutcome::failed, "synthesis: " + d.error().message);
    return;
  }
  r.checks = d->verdict.checks.size();
  for (const auto& m : d->gains.modes) {
    TargetReport t{m.target.frequency_hz, m.target.damping, std::nan(""), m.status, m.binding};
    for (const auto& tr : d->verdict.structural) {
      if (std::abs(tr.open - m.target.pole) <= 1e-6 * std::abs(tr.open))
        t.reported_damping = synthesis::damping_of(tr.closed);
    }
    r.targets.push_back(t);
  }
  for (const auto& l : d->gains.left_out) {
    r.targets.push_back({l.target.frequency_hz, l.target.damping, l.target.damping,
                         synthesis::GoalStatus::left_out, l.reason});
  }
  if (d->gains.modes.empty()) {
    stop(r, CycleOutcome::refused, "envelope: no target can gain damping inside it");
    return;
  }
  if (!d->verdict.valid) {
    r.failed_checks = d->verdict.failures();
    stop(r, CycleOutcome::refused,
         "envelope: the set lies outside it on " +
             std::to_string(std::count(r.failed_checks.begin(), r.failed_checks.end(), '\n')) +
             " check(s)");
    return;
  }
  set.G = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(library.surface_names.size()),
                                model.model.outputs());
  for (std::size_t k = 0; k < model.surfaces.size(); ++k)
    set.G.row(model.surfaces[k]) = d->gains.G.row(static_cast<Eigen::Index>(k));
  set.targets = r.targets;
  r.outcome = CycleOutcome::adopt;
}

}  // namespace

CycleReport run_cycle(const WindowSnapshot& window, double Ts, std::uint32_t lost,
                      const DesignLibrary& library, const AdaptationConfig& config,
                      PublishedSet& set, std::optional<IdentifiedModel>& model) {
  CycleReport r;
  r.window_end_s = static_cast<double>(window.end_time_ns) * 1e-9;
  Stages stages(r);
  const Eigen::Index p = window.y.cols();

  // Data: a sensor flagged (by the loop's health checks: stale, not finite, out of range,
  // invalid, stuck, inconsistent) or non-finite anywhere in the window is never designed on.
  std::string bad;
  for (Eigen::Index j = 0; j < p; ++j) {
    const std::string& name = library.sensor_names.empty()
                                  ? std::to_string(j + 1)
                                  : library.sensor_names[static_cast<std::size_t>(j)];
    if (window.flagged_samples(j) > 0) {
      r.excluded_sensors.push_back(name);
      bad += " " + name + " (flagged or non-finite in " +
             std::to_string(window.flagged_samples(j)) + " samples)";
    }
  }
  std::vector<Eigen::Index> used;
  for (Eigen::Index s = 0; s < window.command.cols(); ++s) {
    if (((lost | window.surface_flags) >> s & 1u) == 0)
      used.push_back(s);
  }
  stages.done("data");
  if (!bad.empty())
    return stop(r, CycleOutcome::refused, "data: sensors not usable:" + bad);
  if (used.empty())
    return stop(r, CycleOutcome::refused, "data: no healthy surface in the window");

  // SSID: the excitation (when there was some) as instruments, the used surfaces' commands in.
  const auto k = static_cast<Eigen::Index>(used.size());
  Eigen::MatrixXd commands(window.samples(), k), excitation(window.samples(), k);
  for (Eigen::Index i = 0; i < k; ++i) {
    commands.col(i) = window.command.col(used[static_cast<std::size_t>(i)]);
    excitation.col(i) = window.excitation.col(used[static_cast<std::size_t>(i)]);
  }
  r.excitation_rms_rad =
      std::sqrt(excitation.squaredNorm() / static_cast<double>(excitation.size()));
  const bool excited = r.excitation_rms_rad > 0.0;
  Eigen::MatrixXd u = commands;
  if (excited) {
    u.resize(window.samples(), 2 * k);
    u << excitation, commands;
  }
  ssid::IdentifyOptions io = config.identify;
  io.excitation_channels = excited ? k : 0;
  // Unless configured: a pair of states per structural mode the library has in the target band,
  // and six for the closed loop's rigid-body motion (short period, Dutch roll, roll, spiral) --
  // the singular-value gap of closed-loop flight data picks the rigid body alone.
  if (io.order == 0)
    io.order = 2 * library.modes_in_band + kRigidBodyStates;
  auto id = ssid::identify(ssid::io_of(u, window.y), Ts, io);
  stages.done("ssid");
  if (!id.ok())
    return stop(r, CycleOutcome::refused, "ssid: " + id.error().message);

  IdentifiedModel m;
  m.surfaces = used;
  lti::StateSpace discrete = id->model;
  discrete.input_names.clear();
  for (Eigen::Index s : used)
    discrete.input_names.push_back(library.surface_names[static_cast<std::size_t>(s)]);
  discrete.output_names = library.sensor_names;
  auto fit = ssid::output_fit(discrete, ssid::io_of(commands, window.y), id->x0);
  auto cont = lti::d2c(discrete);
  stages.done("model");
  if (!cont.ok())
    return stop(r, CycleOutcome::refused,
                "model: no continuous equivalent: " + cont.error().message);
  m.model = std::move(cont).value();
  for (const lti::ModeRow& row : lti::modal_table(m.model)) {
    if (row.mode_class == lti::ModeClass::structural)
      m.structural.push_back(row);
  }
  r.identified = m.structural;

  // Agreement: the identified model must explain the window it came from.
  if (!fit.ok())
    return stop(r, CycleOutcome::refused, "agreement: " + fit.error().message);
  m.mean_vaf_percent = fit->mean_vaf;
  r.mean_vaf_percent = fit->mean_vaf;
  stages.done("agreement");
  if (!(fit->mean_vaf >= config.min_mean_vaf_percent)) {
    return stop(r, CycleOutcome::refused,
                "agreement: the identified model explains " + std::to_string(fit->mean_vaf) +
                    " % of the window (mean VAF), below " +
                    std::to_string(config.min_mean_vaf_percent) + " %");
  }
  model = m;
  design(r, stages, m, library, config, set);
  return r;
}

CycleReport redesign(const IdentifiedModel& model, std::uint32_t lost, const DesignLibrary& library,
                     const AdaptationConfig& config, PublishedSet& set) {
  CycleReport r;
  Stages stages(r);
  IdentifiedModel m = model;
  m.surfaces.clear();
  std::vector<Eigen::Index> keep;
  for (std::size_t i = 0; i < model.surfaces.size(); ++i) {
    if ((lost >> model.surfaces[i] & 1u) == 0) {
      m.surfaces.push_back(model.surfaces[i]);
      keep.push_back(static_cast<Eigen::Index>(i));
    }
  }
  r.identified = model.structural;
  r.mean_vaf_percent = model.mean_vaf_percent;
  if (keep.empty())
    return stop(r, CycleOutcome::refused, "data: no healthy surface left");
  m.model = with_inputs(model.model, keep);
  stages.done("data");
  design(r, stages, m, library, config, set);
  return r;
}

}  // namespace midaas::adaptation
