// Gain files (fcs/app/gain_file): G.mat and, after a separator line, the G.json beside it.
#include <algorithm>
#include <cmath>
#include <string_view>

#include "fcs/app/gain_file.hpp"
#include "fcs/config/dimensions.hpp"
#include "tests/fuzz/input_targets.hpp"
#include "tests/fuzz/loader_verdict.hpp"
#include "tests/fuzz/scratch_file.hpp"

namespace midaas::test {
namespace {

constexpr std::string_view kSideFileSeparator = "\n--G.json--\n";
constexpr std::size_t kSensors = 4;  // the loop's sensor count these inputs are read for

std::string check_gain_file(const std::uint8_t* data, std::size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const std::size_t cut = all.find(kSideFileSeparator);
  const std::size_t mat_size = std::min(cut, size);
  const std::filesystem::path mat = scratch_file("G.mat", data, mat_size);
  if (cut == std::string_view::npos) {
    remove_scratch_file("G.json");
  } else {
    const std::size_t from = cut + kSideFileSeparator.size();
    scratch_file("G.json", data + from, size - from);
  }
  auto read = fcs::read_gain_file(mat, kSensors, 7);
  if (!read) {
    // An error about the side file names it, not G.mat: both start with the folder and "G.".
    std::filesystem::path stem = mat;
    return unclear_error(read.error(), stem.replace_extension("").string() + ".");
  }
  const fcs::GainFile& f = *read;
  if (f.G.rows() != static_cast<Eigen::Index>(fcs::kInputs) ||
      f.G.cols() != static_cast<Eigen::Index>(kSensors) || !f.G.allFinite())
    return "G is not kInputs x sensors and finite";
  if (!f.set.valid || f.set.version != 7 || f.set.inputs != fcs::kInputs ||
      f.set.sensors != kSensors)
    return "gain set header does not describe G";
  for (std::size_t i = 0; i < fcs::kInputs; ++i) {
    for (std::size_t j = 0; j < kSensors; ++j) {
      if (f.set.at(i, j) != f.G(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)))
        return "gain set entry differs from G";
    }
  }
  if (!f.output_names.empty() && f.output_names.size() != kSensors)
    return "output_names do not match the sensors";
  if (!std::all_of(f.mode_hz.begin(), f.mode_hz.end(), [](double hz) { return std::isfinite(hz); }))
    return "a design frequency is not finite";
  return "";
}

}  // namespace

std::string fuzz_gain_file(const std::uint8_t* data, std::size_t size) {
  return without_throwing([&] { return check_gain_file(data, size); });
}

}  // namespace midaas::test
