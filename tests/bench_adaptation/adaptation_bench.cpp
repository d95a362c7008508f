// bench_adaptation: one whole adaptation cycle (adapt/adaptation run_cycle: data check, SSID,
// d2c, agreement, MIDAAS synthesis inside the envelope on the identified model and a library of
// two nominal models) on a 20 s window of the reference aircraft at 250 Hz (81 sensors, three
// surfaces), one core. The window is the identification scenario's flight (excitation at the
// surfaces, pilot task, light turbulence, sensor noise), simulated once at start-up; the library
// is the aircraft's full-stores export at 25,000 ft M 0.6 and 5,000 ft M 0.85, written to a
// temporary directory. Target (issue 12): <= 1 s per cycle.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <optional>

#include "adapt/adaptation/adaptation_cycle.hpp"
#include "platform/core/blas_threads.hpp"
#include "tests/support/reference_adaptation.hpp"
#include "tests/support/resident_benchmark_main.hpp"

namespace {

using namespace midaas;

const test::ReferenceAdaptation& setup() {
  static const test::ReferenceAdaptation s = [] {
    platform::set_blas_threads(1);
    return test::reference_adaptation(std::filesystem::temp_directory_path() /
                                      "midaas_bench_adaptation");
  }();
  return s;
}

void BM_AdaptationCycle(benchmark::State& state) {
  const test::ReferenceAdaptation& s = setup();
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

int main(int argc, char** argv) {
  return midaas::test::run_benchmarks_with_resident_heap(argc, argv);
}
