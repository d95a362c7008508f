// Synthesis and validation time on the reference aircraft (plant_sim, 106 states, 3 surface
// inputs, 81 outputs), single thread.
// Run: OPENBLAS_NUM_THREADS=1 build/bin/bench_synthesis
// Counters: the synthesis stage times of the last iteration (ms), the LQR solve count per mode;
// with the envelope, the judge's calls and time.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "adapt/envelope/candidate_envelope.hpp"
#include "adapt/envelope/validation.hpp"
#include "adapt/synthesis/design/synthesize.hpp"
#include "plant_sim/aircraft/reference_aircraft.hpp"
#include "tests/support/resident_benchmark_main.hpp"

namespace {

namespace syn = midaas::synthesis;

const midaas::lti::StateSpace& model() {
  return midaas::plant::reference_aircraft().continuous;
}

// modes empty: the automatic target selection (the defaults); rho unset: chosen per mode.
syn::SynthesisOptions options(std::vector<double> modes, std::optional<double> rho) {
  syn::SynthesisOptions o;
  o.targets.frequencies_hz = std::move(modes);
  o.rho = rho;
  return o;
}

void report(benchmark::State& state, const syn::GainSet& g) {
  for (const syn::StageTime& t : g.times)
    state.counters[t.stage + " [ms]"] = 1e3 * t.seconds;
  for (const syn::ModeGain& m : g.modes) {
    state.counters["LQR solves " +
                   std::to_string(std::lround(100.0 * m.target.frequency_hz) / 100.0).substr(0, 4) +
                   " Hz"] = m.design.lqr_solves;
  }
}

// Times `design` (one synthesis per iteration) and reports the last set's stage times.
template <class Design>
std::optional<syn::GainSet> timed(benchmark::State& state, const Design& design) {
  std::optional<syn::GainSet> last;
  for (auto _ : state) {
    auto g = design();
    if (!g.ok()) {
      state.SkipWithError(g.error().message.c_str());
      return std::nullopt;
    }
    benchmark::DoNotOptimize(g->G.data());
    last = std::move(g.value());
  }
  if (last)
    report(state, *last);
  return last;
}

void synthesis(benchmark::State& state, std::vector<double> modes,
               std::optional<double> rho = std::nullopt) {
  Eigen::setNbThreads(1);
  const syn::SynthesisOptions o = options(std::move(modes), rho);
  timed(state, [&] { return syn::synthesize(model(), o); });
}

// The synthesis as `midaas synth` runs it on the export: the gusts kept out and every candidate
// judged by the safety envelope (moderate turbulence, sensor noise, actuator authority).
void synthesis_in_envelope(benchmark::State& state, std::vector<double> modes) {
  Eigen::setNbThreads(1);
  const syn::SynthesisOptions o = options(std::move(modes), std::nullopt);
  const midaas::plant::AircraftModel& aircraft = midaas::plant::reference_aircraft();
  const midaas::lti::Disturbances gusts = aircraft.gust_disturbances();
  auto judge = midaas::envelope::CandidateEnvelope::create(aircraft.continuous, gusts,
                                                           aircraft.activity_model(), {}, o);
  if (!judge.ok()) {
    state.SkipWithError(judge.error().message.c_str());
    return;
  }
  // The judge's share: its calls and time over the last iteration.
  int calls = 0;
  double judge_seconds = 0.0;
  syn::CandidateJudge inner;
  const syn::CandidateJudge counted([&](const syn::PartialSet& set,
                                        const std::vector<syn::TrackedMode>& structural) {
    const auto t0 = std::chrono::steady_clock::now();
    auto j = inner(set, structural);
    ++calls;
    judge_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return j;
  });
  auto last = timed(state, [&] {
    calls = 0;
    judge_seconds = 0.0;
    inner = judge->judge();  // each synthesis its own judge, as `midaas synth` runs once
    return syn::synthesize(aircraft.continuous, o, gusts, {}, counted);
  });
  if (last) {
    state.counters["modes designed"] = static_cast<double>(last->modes.size());
    state.counters["judge calls"] = calls;
    state.counters["judge [ms]"] = 1e3 * judge_seconds;
  }
}

void validation(benchmark::State& state, std::vector<double> modes,
                std::optional<double> rho = std::nullopt) {
  Eigen::setNbThreads(1);
  const syn::SynthesisOptions o = options(std::move(modes), rho);
  const auto& sys = model();
  auto g = syn::synthesize(sys, o);
  if (!g.ok()) {
    state.SkipWithError(g.error().message.c_str());
    return;
  }
  bool valid = false;
  for (auto _ : state) {
    const syn::Verdict v = midaas::envelope::validate(sys, g.value(), o);
    benchmark::DoNotOptimize(v.valid);
    valid = v.valid;
  }
  state.counters["valid"] = valid ? 1.0 : 0.0;
}

// The 5.58 Hz mode (the one the default targets can design today).
void BM_SynthesisOneMode(benchmark::State& state) {
  synthesis(state, {5.6});
}
void BM_SynthesisFixedRhoOneMode(benchmark::State& state) {
  synthesis(state, {5.6}, 1.0);
}
// The default targets (5.58, 8.01, 9.80 Hz on this aircraft); reports the design error if any.
void BM_SynthesisDefaultTargets(benchmark::State& state) {
  synthesis(state, {});
}
// The default targets at a fixed rho = 1: every design completes (the 8.01 Hz mode is not damped
// to the goal, so the verdict is invalid; the time is still the three-mode time).
void BM_SynthesisDefaultTargetsFixedRho(benchmark::State& state) {
  synthesis(state, {}, 1.0);
}
void BM_EnvelopeSynthesisOneMode(benchmark::State& state) {
  synthesis_in_envelope(state, {5.6});
}
void BM_EnvelopeSynthesisDefaultTargets(benchmark::State& state) {
  synthesis_in_envelope(state, {});
}
void BM_ValidationOneMode(benchmark::State& state) {
  validation(state, {5.6});
}
void BM_ValidationDefaultTargets(benchmark::State& state) {
  validation(state, {});
}
void BM_ValidationDefaultTargetsFixedRho(benchmark::State& state) {
  validation(state, {}, 1.0);
}

}  // namespace

BENCHMARK(BM_SynthesisOneMode)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SynthesisFixedRhoOneMode)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SynthesisDefaultTargets)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SynthesisDefaultTargetsFixedRho)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EnvelopeSynthesisOneMode)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EnvelopeSynthesisDefaultTargets)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ValidationOneMode)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ValidationDefaultTargets)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ValidationDefaultTargetsFixedRho)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  setenv("OPENBLAS_NUM_THREADS", "1", 0);  // before the first BLAS call
  return midaas::test::run_benchmarks_with_resident_heap(argc, argv);
}
