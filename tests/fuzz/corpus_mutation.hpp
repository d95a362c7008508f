#pragma once
// Deterministic fuzzing for ctest (label fuzz, gcc build): every file of a seed corpus through a
// target, then inputs made from them by seeded random edits of the kinds libFuzzer makes (bit
// flips, byte and number overwrites, inserted tokens, cut, repeated and spliced ranges).

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace midaas::test {

using FuzzTarget = std::string (*)(const std::uint8_t* data, std::size_t size);

// The corpus folder of a target in the source tree: tests/fuzz/corpus/<name>.
std::filesystem::path corpus_dir(const std::string& name);

// "" when every input kept the target's properties; else the first failure, with the input
// saved under the temp directory so it can be replayed (and added to the corpus).
std::string replay_and_mutate(FuzzTarget target, const std::filesystem::path& corpus,
                              std::uint64_t seed, int mutations);

}  // namespace midaas::test
