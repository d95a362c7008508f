#include "adapt/envelope/safe_design.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "adapt/envelope/candidate_envelope.hpp"

namespace midaas::envelope {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

bool refused_for_margins_alone(const synthesis::Verdict& v) {
  return !v.valid && std::all_of(v.checks.begin(), v.checks.end(), [](const auto& c) {
    return c.passed || c.name.rfind("gain margin", 0) == 0 || c.name.rfind("phase margin", 0) == 0;
  });
}

}  // namespace

Result<SafeDesign> design_inside_envelope(const lti::StateSpace& sys,
                                          const lti::Disturbances& disturbances,
                                          const Eigen::MatrixXd& rigid_outputs,
                                          const lti::ActivityModel& activity,
                                          const std::vector<NominalModel>& nominal,
                                          const synthesis::SynthesisOptions& options) {
  SafeDesign d;
  auto design = [&](bool margins) -> Status {
    auto judge = CandidateEnvelope::create(sys, disturbances, activity, nominal, options, margins);
    if (!judge.ok())
      return judge.error();
    auto t0 = Clock::now();
    auto g = synthesis::synthesize(sys, options, disturbances, rigid_outputs, judge->judge());
    if (!g.ok())
      return g.error();
    d.seconds_synthesis += seconds_since(t0);
    d.gains = std::move(g).value();
    t0 = Clock::now();
    d.verdict = validate(sys, d.gains, options, disturbances, rigid_outputs, activity);
    for (const NominalModel& n : nominal)
      envelope_on(d.verdict, n, d.gains, options);
    d.seconds_validation += seconds_since(t0);
    // A target designed to its goal that the later targets' closures took below it (the nesting
    // re-sweeps did not restore it) has not met its goal in the set: its status says so.
    for (synthesis::ModeGain& m : d.gains.modes) {
      const double zeta = d.verdict.closed_damping(m.target.pole);
      if (m.status == synthesis::GoalStatus::met && zeta < options.target_damping) {
        m.status = synthesis::GoalStatus::best_safe;
        char why[96];
        std::snprintf(why, sizeof why,
                      "goal met when designed; the later targets' closures took it to zeta %.3g",
                      zeta);
        m.binding = why;
      }
    }
    return {};
  };
  if (auto s = design(false); !s)
    return s.error();
  // The search leaves loop margins to the verdict (they cost a frequency sweep per candidate).
  if (refused_for_margins_alone(d.verdict)) {
    d.margin_retry_failures = d.verdict.failures();
    if (auto s = design(true); !s)
      return s.error();
  }
  return d;
}

}  // namespace midaas::envelope
