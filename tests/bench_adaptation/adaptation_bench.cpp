// bench_adaptation: one whole adaptation cycle (adapt/adaptation run_cycle: data check, SSID,
// d2c, agreement, MIDAAS synthesis inside the envelope on the identified model and a library of
// two nominal models) on a 20 s window of the reference aircraft at 250 Hz (81 sensors, three
// surfaces), one core. The window is the identification scenario's flight (excitation at the
// surfaces, pilot task, light turbulence, sensor noise), simulated once at start-up; the library
// is the aircraft's full-stores export at 25,000 ft M 0.6 and 5,000 ft M 0.85, written to a
// temporary directory. Target (issue 12): <= 1 s per cycle.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <optional>

#include "adapt/adaptation/adaptation_cycle.hpp"
#include "adapt/lti/model_file.hpp"
#include "plant_sim/aircraft/aircraft_model.hpp"
#include "plant_sim/aircraft/reference_aircraft.hpp"
#include "plant_sim/sim/scenario.hpp"
#include "platform/core/blas_threads.hpp"

namespace {

using namespace midaas;

struct Setup {
  adaptation::AdaptationConfig config;
  std::optional<adaptation::DesignLibrary> library;
  std::optional<adaptation::WindowSnapshot> window;
  double Ts = 0.004;
};

const Setup& setup() {
  static const Setup s = [] {
    Setup out;
    platform::set_blas_threads(1);
    const auto dir = std::filesystem::temp_directory_path() / "midaas_bench_adaptation";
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
      // Open loop: the applied surface inputs are the excitation and the commands alike.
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
  }();
  return s;
}

void BM_AdaptationCycle(benchmark::State& state) {
  const Setup& s = setup();
  adaptation::CycleReport last;
  for (auto _ : state) {
    adaptation::PublishedSet set;
    std::optional<adaptation::IdentifiedModel> model;
    last = adaptation::run_cycle(*s.window, s.Ts, 0, *s.library, s.config, set, model);
    benchmark::DoNotOptimize(set.G.data());
  }
  for (const auto& st : last.stages)
    state.counters[st.stage + "_ms"] = 1e3 * st.seconds;
  state.counters["adopted"] = last.outcome == adaptation::CycleOutcome::adopt ? 1 : 0;
  state.SetLabel(adaptation::outcome_name(last.outcome) +
                 (last.reason.empty() ? std::string() : ": " + last.reason));
}
BENCHMARK(BM_AdaptationCycle)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
