#pragma once
// The file loaders read paths (libmatio opens files itself): a fuzz input becomes a file in a
// folder of this process's own, so parallel fuzzers and ctest jobs never share one.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

namespace midaas::test {

// <scratch folder>/<name>, whether or not it exists.
std::filesystem::path scratch_path(const std::string& name);
// Writes the bytes to <scratch folder>/<name> (replacing it) and returns the path.
std::filesystem::path scratch_file(const std::string& name, const std::uint8_t* data,
                                   std::size_t size);
// Removes <scratch folder>/<name> if it exists (an optional side file absent this time).
void remove_scratch_file(const std::string& name);

}  // namespace midaas::test
