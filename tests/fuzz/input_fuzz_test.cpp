// Deterministic fuzzing of every input target (ctest label fuzz): its corpus replayed, then
// seeded random mutations of it. The same properties as the libFuzzer binaries fuzz_<name>.
#include <gtest/gtest.h>

#include <cstdlib>

#include "tests/fuzz/corpus_mutation.hpp"
#include "tests/fuzz/input_targets.hpp"

namespace midaas::test {
namespace {

struct Target {
  const char* corpus;  // tests/fuzz/corpus/<corpus>, also the test's name
  FuzzTarget run;
};

// About a second per target (gcc -O2; a few under ASan). MIDAAS_FUZZ_MUTATIONS asks for more
// (a longer hunt on a workstation).
int mutations() {
  const char* asked = std::getenv("MIDAAS_FUZZ_MUTATIONS");
  return asked != nullptr ? std::atoi(asked) : 20000;
}

void PrintTo(const Target& t, std::ostream* os) {  // ctest lists the name, not the bytes
  *os << t.corpus;
}

class InputFuzz : public ::testing::TestWithParam<Target> {};

TEST_P(InputFuzz, CorpusAndMutations) {
  const Target& t = GetParam();
  const auto seed = std::hash<std::string>{}(t.corpus);  // each target its own sequence
  EXPECT_EQ(replay_and_mutate(t.run, corpus_dir(t.corpus), seed, mutations()), "");
}

INSTANTIATE_TEST_SUITE_P(
    Inputs, InputFuzz,
    ::testing::Values(Target{"model_mat", fuzz_model_mat}, Target{"model_json", fuzz_model_json},
                      Target{"run_csv", fuzz_run_csv}, Target{"run_mat", fuzz_run_mat},
                      Target{"gain_file", fuzz_gain_file}, Target{"fcs_config", fuzz_fcs_config},
                      Target{"scenario", fuzz_scenario},
                      Target{"aircraft_config", fuzz_aircraft_config},
                      Target{"identify_options", fuzz_identify_options},
                      Target{"dds_sample", fuzz_dds_sample}),
    [](const auto& info) { return std::string(info.param.corpus); });

}  // namespace
}  // namespace midaas::test
