#pragma once
// What an adaptation cycle on the reference aircraft needs, built once (for the benchmark and the
// timing test): a nominal library of two full-stores exports (25,000 ft M 0.6, 5,000 ft M 0.85)
// written to `dir`, and a 20 s window at 250 Hz of the identification scenario flown at
// 10,000 ft M 0.7 (excitation at the surfaces, pilot task, light turbulence, sensor noise; open
// loop, so the applied surface inputs are the excitation and the commands alike). Throws on a
// setup failure: a test without its inputs has nothing to measure.

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

#include "adapt/adaptation/adaptation_cycle.hpp"
#include "adapt/lti/model_file.hpp"
#include "plant_sim/aircraft/aircraft_model.hpp"
#include "plant_sim/aircraft/reference_aircraft.hpp"
#include "plant_sim/sim/scenario.hpp"

namespace midaas::test {

struct ReferenceAdaptation {
  adaptation::AdaptationConfig config;
  std::optional<adaptation::DesignLibrary> library;
  std::optional<adaptation::WindowSnapshot> window;
  double Ts = 0.004;
};

inline ReferenceAdaptation reference_adaptation(const std::filesystem::path& dir) {
  ReferenceAdaptation out;
  std::filesystem::create_directories(dir);
  const auto& aircraft = plant::reference_aircraft_config();
  for (const char* condition : {"low-q", "high-q"}) {
    auto m = plant::build_aircraft(aircraft, "full-stores", condition);
    if (!m.ok())
      throw std::runtime_error(m.error().message);
    const auto file = dir / (std::string("full-stores-") + condition + ".mat");
    if (auto w = lti::write_model(m->continuous, file, m->gust_disturbances(),
                                  m->rigid_body_outputs(), m->activity_model());
        !w.ok())
      throw std::runtime_error(w.error().message);
    out.config.nominal_models.push_back(file);
  }
  auto scenario =
      plant::load_scenario(MIDAAS_SOURCE_DIR "/plant_sim/scenarios/identification.json");
  if (!scenario.ok())
    throw std::runtime_error(scenario.error().message);
  auto runner = plant::ScenarioRunner::create(aircraft, scenario.value(), "full-stores", "ref");
  if (!runner.ok())
    throw std::runtime_error(runner.error().message);
  const Eigen::Index n = 5000, p = runner->simulator().model().continuous.outputs();
  out.window.emplace(n, 3, p);
  out.window->flagged_samples.setZero();
  for (Eigen::Index k = 0; k < n; ++k) {
    const plant::SensorFrame& f = runner->step({});
    const Eigen::VectorXd u = runner->simulator().applied_input();
    out.window->command.row(k) = u.head(3).transpose();
    out.window->excitation.row(k) = u.head(3).transpose();
    out.window->y.row(k) = f.values.transpose();
  }
  out.window->end_time_ns = static_cast<std::int64_t>(n * 4'000'000);
  auto lib = adaptation::DesignLibrary::load(out.config, 3, p);
  if (!lib.ok())
    throw std::runtime_error(lib.error().message);
  out.library.emplace(std::move(lib).value());
  return out;
}

}  // namespace midaas::test
